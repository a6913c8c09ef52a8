"""Causes of the n-contact oracles' disagreements (docs/method.md#n-contact-causes).

A grasp is *flagged* when the verdicts of the methods that apply to it are not all equal or
one is undecided. Every flagged grasp gets the first cause whose condition holds:

1. ``rank``: sigma_min(G) / sigma_max(G) < GRASP_RANK_BAND: G is (near) rank-deficient, and
   the SVD's tolerance and qhull's precision may judge its rank differently;
2. ``inconclusive``: some method is undecided (solver status not Solved, qhull error);
3. ``boundary``: some method's signed value (t*, facet distance, margin) is within
   GRASP_BAND of 0;
4. ``linearisation`` (3-D only): the methods of each cone agree among themselves and the
   verdicts are ordered inscribed <= exact <= circumscribed. An inscribed pyramid can only
   lose closure and a circumscribed one only gain it, so a disagreement of the other sign
   is *not* this cause; in the plane the pyramids are exact and it never applies;
5. ``unexplained``: anything else, a bug. It must be 0.

Examples
--------
>>> GRASP_CAUSES
('rank', 'inconclusive', 'boundary', 'linearisation', 'unexplained')
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from dualgrasp.causes import causes_of
from dualgrasp.config import GRASP_BAND, GRASP_RANK_BAND

from .base import GraspMethod, GraspVerdicts

__all__ = ["GRASP_CAUSES", "classify_grasps"]

#: Causes in the order they are tried: from the one catalogue, :mod:`dualgrasp.causes`.
GRASP_CAUSES: tuple[str, ...] = causes_of("grasps")


def _group_verdict(V: NDArray[np.int8], A: NDArray[np.bool_]) -> tuple[NDArray[np.int8], NDArray[np.bool_]]:  # fmt: skip
    """A cone group's common verdict (-2 where it has no applicable member) and whether its
    applicable members agree."""
    hi = np.where(A, V, -3).max(axis=0)
    lo = np.where(A, V, 3).min(axis=0)
    present = A.any(axis=0)
    return np.where(present, hi, -2).astype(np.int8), ~present | (hi == lo)


def classify_grasps(
    runs: Sequence[tuple[GraspMethod, GraspVerdicts]],
    sigma_rel: NDArray[np.float64],
    dim: int,
    band: float = GRASP_BAND,
) -> NDArray[np.int8]:
    """Index into `GRASP_CAUSES` per grasp, -1 where the applicable methods all agree."""
    num = len(sigma_rel)
    cause = np.full(num, -1, dtype=np.int8)
    if not runs:
        return cause
    V = np.stack([mv.verdict for _, mv in runs])
    A = np.stack([mv.applies for _, mv in runs])
    val = np.stack([mv.value for _, mv in runs])
    hi = np.where(A, V, -3).max(axis=0)
    lo = np.where(A, V, 3).min(axis=0)
    any_applies = A.any(axis=0)
    flagged = any_applies & ((hi != lo) | (lo == -1))
    undecided = (A & (V == -1)).any(axis=0)
    with np.errstate(invalid="ignore"):
        near = (A & np.isfinite(val) & (np.abs(val) < band)).any(axis=0)
    groups = {}
    for cone in ("inscribed", "exact", "circumscribed"):
        sel = np.array([m.cone == cone for m, _ in runs])
        if sel.any():
            groups[cone] = _group_verdict(V[sel], A[sel])
        else:
            groups[cone] = (np.full(num, -2, dtype=np.int8), np.ones(num, dtype=bool))
    consistent = np.ones(num, dtype=bool)
    for _, ok in groups.values():
        consistent &= ok
    order = [groups[c][0] for c in ("inscribed", "exact", "circumscribed")]
    for x in range(3):  # present groups must be ordered: inscribed <= exact <= circumscribed
        for y in range(x + 1, 3):
            both = (order[x] >= 0) & (order[y] >= 0)
            consistent &= ~both | (order[x] <= order[y])
    linear = consistent & (dim == 3)
    rules = [
        sigma_rel < GRASP_RANK_BAND,
        undecided,
        near,
        linear,
        np.ones(num, dtype=bool),
    ]
    todo = flagged.copy()
    for k, rule in enumerate(rules):
        hit = todo & rule
        cause[hit] = k
        todo &= ~hit
    return cause
