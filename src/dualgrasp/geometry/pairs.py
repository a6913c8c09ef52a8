"""Pair-level geometry shared by every method: when two contacts are one.

The one coincidence rule (tolerance :data:`dualgrasp.config.COINCIDENT_RTOL`): the dual
construction, the GSI, the closed forms and the programs all call :func:`coincident`, so a
pair is degenerate for all of them or for none.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import COINCIDENT_RTOL

__all__ = ["coincident"]


def coincident(p1: NDArray[np.float64], p2: NDArray[np.float64], rho: NDArray[np.float64] | float | None = None) -> NDArray[np.bool_]:
    """True where the two contacts of a pair coincide (degenerate, rank G < 3; docs/method.md section 7).

    The scale is the larger of ``rho`` and the coordinates' magnitude (max-norm): a pair whose
    difference is rounding noise of its coordinates is caught even when ``rho`` is itself that
    small, as `pair_frames` gives for nearly coincident contacts.

    Examples
    --------
    >>> coincident(np.array([[1.0, 1.0], [0, 0]]), np.array([[1.0, 1.0], [1, 0]])).tolist()
    [True, False]
    """
    dx = p2[:, 0] - p1[:, 0]
    dy = p2[:, 1] - p1[:, 1]
    dist2 = dx * dx + dy * dy
    scale = np.maximum(
        np.maximum(np.abs(p1[:, 0]), np.abs(p1[:, 1])),
        np.maximum(np.abs(p2[:, 0]), np.abs(p2[:, 1])),
    )
    if rho is not None:
        scale = np.maximum(scale, rho)
    return dist2 <= (COINCIDENT_RTOL * scale) ** 2
