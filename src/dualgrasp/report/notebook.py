"""Deprecated: moved to :mod:`dualgrasp.notebook` (its layer, ARCHITECTURE.md); this name goes in 0.3."""

from __future__ import annotations

import warnings

from dualgrasp.notebook import *  # noqa: F403
from dualgrasp.notebook import __all__  # noqa: F401

warnings.warn(
    "dualgrasp.report.notebook moved to dualgrasp.notebook (this name goes in 0.3)",
    DeprecationWarning,
    stacklevel=2,
)
