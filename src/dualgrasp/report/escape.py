"""Deprecated: moved to :mod:`dualgrasp._escape` (its layer, ARCHITECTURE.md); this name goes in 0.3."""

from __future__ import annotations

import warnings

from dualgrasp._escape import *  # noqa: F403
from dualgrasp._escape import __all__  # noqa: F401

warnings.warn(
    "dualgrasp.report.escape moved to dualgrasp._escape (this name goes in 0.3)",
    DeprecationWarning,
    stacklevel=2,
)
