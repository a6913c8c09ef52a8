"""Moved: the random shape families are :mod:`dualgrasp.geometry.families` (a layer below the
robustness estimators, which draw from them, so that this package can check those estimators).

Every name is still found here, with a DeprecationWarning.
"""

from __future__ import annotations

from dualgrasp._moved import moved
from dualgrasp.geometry import families as _families

__getattr__ = moved(__name__, {name: "dualgrasp.geometry.families" for name in _families.__all__})
