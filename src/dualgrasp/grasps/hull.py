"""The wrench-hull oracle: qhull on the primitive wrenches (docs/method.md#n-contact, eq. 13.6).

Force closure iff the origin lies strictly inside the convex hull of the primitive wrenches
of the k-pyramids (unit forces along the edges; the plane's two exact edges; frictionless:
the normals; soft: each edge with torsion ±gamma f_n). qhull (``scipy.spatial.ConvexHull``)
gives the facets as ``a . x + b <= 0`` with unit a, so the origin's distance to facet j is
``-b_j``; the *signed* facet distance ``min_j (-b_j)`` is the Ferrari-Canny epsilon (L1)
when positive, and negative outside (the oracle's value, 0 on the boundary).

The L-infinity epsilon is the same distance for the Minkowski sum over the contacts of the
hull of {0} and each contact's primitive wrenches: ``(e + 1)^n`` points, so only for
n <= GRASP_LINF_MAX_CONTACTS (config).

A point set of rank < D (fewer than D + 1 wrenches, or all in a hyperplane through the
origin) has no interior: *not* force closure, without calling qhull.

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[-1, 0], [1, 0]]], [[[1, 0], [-1, 0]]], mu=1.0)
>>> v, eps, _, _ = hull_verdicts(b)
>>> v.tolist(), round(float(eps[0]), 6), round(1 / 6**0.5, 6)
([1], 0.408248, 0.408248)
"""

from __future__ import annotations

import logging

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import (  # fmt: skip
    GRASP_HULL_TOL,
    GRASP_LINF_MAX_CONTACTS,
    GRASP_PYRAMID_EDGES,
    GRASP_RANK_RTOL,
)

from .cones import primitive_wrenches
from .matrix import model_groups
from .model import GraspBatch

__all__ = ["HULL_STATUS", "hull_verdicts", "signed_facet_distance", "minkowski_points"]

logger = logging.getLogger(__name__)

#: Statuses of the hull oracle.
HULL_STATUS: tuple[str, ...] = ("ok", "flat", "qhull_error")


def signed_facet_distance(points: NDArray[np.float64]) -> tuple[float, int]:
    """``min_j (-b_j)`` over the hull's facets, and a status index into `HULL_STATUS`.

    Examples
    --------
    >>> sq = np.array([[1.0, 0], [0, 1], [-1, 0], [0, -1]])
    >>> d, st = signed_facet_distance(sq)
    >>> round(d, 6), st
    (0.707107, 0)
    >>> signed_facet_distance(sq[:2])
    (0.0, 1)
    """
    from scipy.spatial import ConvexHull, QhullError  # ~80 ms to import: only when a hull is built

    D = points.shape[1]
    if points.shape[0] < D + 1:
        return 0.0, 1
    s = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    if s[-1] <= GRASP_RANK_RTOL * max(s[0], 1e-300):
        return 0.0, 1  # flat: no interior, the origin cannot be strictly inside
    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError) as exc:
        logger.debug("qhull failed: %s", exc)
        return float("nan"), 2
    return float(np.min(-hull.equations[:, -1])), 0


def minkowski_points(W: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """Points of the Minkowski sum over n contacts of conv({0} ∪ contact's wrenches).

    ``W`` (n * e, D) holds contact after contact, e wrenches each.
    """
    e = W.shape[0] // n
    per = [np.vstack([np.zeros((1, W.shape[1])), W[i * e : (i + 1) * e]]) for i in range(n)]
    out = per[0]
    for nxt in per[1:]:
        out = (out[:, None, :] + nxt[None, :, :]).reshape(-1, W.shape[1])
    return out


def hull_verdicts(
    batch: GraspBatch, *, k: int = GRASP_PYRAMID_EDGES, linf: bool = False
) -> tuple[NDArray[np.int8], NDArray[np.float64], NDArray[np.int16], NDArray[np.float64]]:
    """Verdicts, signed facet distances (eps L1 where positive), statuses and eps L-infinity.

    eps L-infinity is NaN where not computed (``linf`` False, n > GRASP_LINF_MAX_CONTACTS)
    and 0 where not force closure.
    """
    num = batch.count
    verdict = np.full(num, -1, dtype=np.int8)
    value = np.full(num, np.nan)
    code = np.zeros(num, dtype=np.int16)
    eps_inf = np.full(num, np.nan)
    for (n, model), idx in model_groups(batch).items():
        W = primitive_wrenches(batch, idx, model, k)
        for j, g in enumerate(idx):
            dist, st = signed_facet_distance(W[j])
            code[g] = st
            value[g] = dist
            if st == 2:
                continue
            verdict[g] = 1 if dist > GRASP_HULL_TOL else 0
            if linf and n <= GRASP_LINF_MAX_CONTACTS:
                if verdict[g] == 1:
                    d_inf, st_inf = signed_facet_distance(minkowski_points(W[j], n))
                    eps_inf[g] = max(d_inf, 0.0) if st_inf == 0 else np.nan
                else:
                    eps_inf[g] = 0.0
    return verdict, value, code, eps_inf
