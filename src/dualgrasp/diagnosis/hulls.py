"""Wrong questions about the wrench hull: the patterns of Dex-Net-style closure tests
(docs/method.md#closed-hull).

A test that asks whether the origin is in the convex hull of primitive wrenches answers
another question than force closure in four ways, each a pattern with its parameter:

- ``closed-hull``: the origin in the *closed* hull, or within a tolerance tau of it (a
  QP's ``min_norm < wrench_norm_thresh``). The reference: the Euclidean distance d of the
  origin to the hull in the code's wrench layout (`dualgrasp.grasps.conventions`), closure
  iff d <= tau, tau fitted (reported with the interval the verdicts leave it).
- ``positive-on-boundary``: the same for a metric (an epsilon > 0 where exact closure fails).
- ``rank-blind``: closure claimed on a grasp whose grasp matrix is rank-deficient (two hard
  3-D contacts: rank 5), whose hull is flat and may still hold the origin.
- ``free-torsion``: soft contacts' torsion entered as ±(0, c n) columns with no normal force
  behind them: their midpoint is the origin, so every soft grasp "closes".
- ``pyramid-phase``: the k-pyramid laid out in another tangent frame than dualgrasp's
  (``x-aligned``: Dex-Net's), found by fitting the layout.

The layout is fitted among :data:`LAYOUTS` (Dex-Net's and dualgrasp's): the one whose
fitted tolerance agrees with the code on most grasps.

Examples
--------
>>> fit_tolerance(np.array([0.0, 1e-4, 5e-4, 2e-3, 1e-2]), np.array([1, 1, 1, 0, 0], np.int8))
(0.0005, 0.002, 1.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from dualgrasp.grasps.conventions import (
    DEXNET_LAYOUT,
    WrenchLayout,
    layout_wrenches,
    min_norm_distance,
)
from dualgrasp.grasps.matrix import full_rank, grasp_matrix, model_groups
from dualgrasp.grasps.model import GraspBatch

__all__ = [
    "HULL_PATTERNS",
    "LAYOUTS",
    "HullFit",
    "fit_tolerance",
    "hull_fits",
    "layout_distances",
    "rank_deficient",
]

FloatArray = NDArray[np.float64]

HULL_PATTERNS = ("closed-hull", "positive-on-boundary", "rank-blind", "free-torsion", "pyramid-phase")  # fmt: skip

#: The layouts tried: Dex-Net's (x-aligned frame, edges n + mu t, torques x 0.01, k = 8, as
#: its configuration states) and dualgrasp's own (unit edges, torques / rho).
LAYOUTS: tuple[WrenchLayout, ...] = (
    DEXNET_LAYOUT,
    WrenchLayout(edges=8, frame="dualgrasp", unit_edges=True, torque_scale=None),
)


def fit_tolerance(d: FloatArray, mine: NDArray[np.int8]) -> tuple[float, float, float]:
    """The threshold tau with "d <= tau" closest to the decided verdicts ``mine``: the
    largest accepted d and the smallest rejected one above it (tau lies between), and the
    agreement at tau.
    """
    ok = (mine >= 0) & np.isfinite(d)
    dd, mm = d[ok], mine[ok]
    if dd.size == 0:
        return 0.0, float("inf"), float("nan")
    order = np.argsort(dd, kind="stable")
    dd, mm = dd[order], mm[order]
    # accepting the first j grasps: agreement = yes among them + no after them
    yes_before = np.concatenate([[0], np.cumsum(mm == 1)])
    no_after = np.concatenate([np.cumsum((mm == 0)[::-1])[::-1], [0]])
    score = yes_before + no_after
    j = int(np.argmax(score))
    lo = float(dd[j - 1]) if j > 0 else 0.0
    hi = float(dd[j]) if j < dd.size else float("inf")
    return lo, hi, float(score[j] / dd.size)


def rank_deficient(batch: GraspBatch) -> NDArray[np.bool_]:
    """Grasps whose grasp matrix has rank below D (no mu closes them)."""
    out = np.zeros(batch.count, dtype=bool)
    for (_, model), idx in model_groups(batch).items():
        out[idx] = ~full_rank(grasp_matrix(batch, idx, model))
    return out


@dataclass(frozen=True)
class HullFit:
    """One layout's fitted closed-hull reference: verdicts (d <= threshold), the distances,
    the interval the code's verdicts leave tau, the threshold taken in it (its roundest
    number) and the agreement with the code."""

    layout: WrenchLayout
    distance: FloatArray
    verdict: NDArray[np.int8]
    tau: tuple[float, float]
    threshold: float
    agreement: float

    @property
    def name(self) -> str:
        return f"closed-hull: {self.layout.describe()}"

    def tolerance(self) -> str:
        lo, hi = self.tau
        return f"tolerance {self.threshold:.3g} (any in [{lo:.3g}, {hi:.3g}))"


#: Round tolerances, smallest first: the one reported is the first the verdicts allow.
_ROUND = sorted(m * 10.0**e for e in range(-12, 3) for m in (1, 2, 5))


def _round_between(lo: float, hi: float) -> float:
    """The roundest number in [lo, hi) (1e-3 rather than 0.000973), else the midpoint."""
    for r in _ROUND:
        if lo <= r < hi:
            return r
    return lo if hi == float("inf") else (lo + hi) / 2


def layout_distances(batch: GraspBatch, layouts: tuple[WrenchLayout, ...] = LAYOUTS) -> list[tuple[WrenchLayout, FloatArray]]:  # fmt: skip
    """Each layout (soft contacts: torsion bounded, dualgrasp's model; the free torsion is a
    pattern of its own) with the origin's distance to every grasp's hull in it."""
    out = []
    groups = model_groups(batch)
    for layout in layouts:
        if batch.dim == 2 and layout.frame != "dualgrasp":
            continue  # in the plane a cone is its two edges: the frame does not enter
        lay = WrenchLayout(layout.edges, layout.frame, layout.unit_edges, layout.torque_scale, "bounded" if batch.contact == "soft" else "none")  # fmt: skip
        d = np.full(batch.count, np.nan)
        for (_, _model), idx in groups.items():
            d[idx] = min_norm_distance(layout_wrenches(batch, idx, lay))
        out.append((lay, d))
    return out


def hull_fits(distances: list[tuple[WrenchLayout, FloatArray]], mine: NDArray[np.int8]) -> list[HullFit]:  # fmt: skip
    """Every layout's closed-hull reference fitted to the code's verdicts ``mine``, best first."""
    out = []
    for lay, d in distances:
        lo, hi, agree = fit_tolerance(d, mine)
        tau = _round_between(lo, hi)
        verdict = np.where(np.isfinite(d), (d <= tau).astype(np.int8), -1).astype(np.int8)
        out.append(HullFit(lay, d, verdict, (lo, hi), tau, agree))
    return sorted(out, key=lambda f: -np.nan_to_num(f.agreement, nan=-1.0))
