"""Deprecated: moved to :mod:`dualgrasp.grasps.cases` (its layer, ARCHITECTURE.md); this name goes in 0.3."""

from __future__ import annotations

import warnings

from dualgrasp.grasps.cases import *  # noqa: F403
from dualgrasp.grasps.cases import __all__  # noqa: F401

warnings.warn(
    "dualgrasp.verify.grasp_cases moved to dualgrasp.grasps.cases (this name goes in 0.3)",
    DeprecationWarning,
    stacklevel=2,
)
