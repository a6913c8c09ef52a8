"""The force-closure set of two straight edges: a convex polygon in (s1, s2) (docs/method.md#fc-set-two-edges).

Contact i slides on edge i: ``p_i = a_i + s_i t_i`` (``a_i`` the edge's first vertex, ``t_i``
its unit CCW tangent, ``s_i`` in ``[0, L_i]`` the arc length along it), with the constant
inward normal ``n_i``. The chord ``d = a2 - a1 - s1 t1 + s2 t2`` is **affine** in (s1, s2),
and each cone-containment condition of Nguyen's closed form is a pair of **linear**
inequalities in d (a cone of half-angle theta < 90 degrees is the intersection of two
half-planes through its apex). So, for one orientation (squeeze or spread), the set of
(s1, s2) in force closure is the intersection of four open half-planes with the edge box
``[0, L1] x [0, L2]``: a convex polygon, written here as ``A s < b`` (8 rows). The two
orientations give two disjoint polygons (they cannot both close, theta < 90 degrees).

The cone of n of half-angle theta is ``{d : w_+ . d > 0, w_- . d > 0}`` with
``w_± = sin(theta) n ± cos(theta) t`` (t = rot90(n); w_± are the inward normals of the
cone's edges ``cos(theta) n ∓ sin(theta) t``): ``w_± . d = q sin ± (d . t) cos`` and
``|d . t| = |d x n|``, so both positive is ``q sin > |d x n| cos``, the test of
:mod:`dualgrasp.robustness.kernel`. For -d in the cone the signs of w flip.

Examples
--------
Two facing sides of the 4 x 2 rectangle, bottom s1 (x = -2 + s1), top s2 (x = 2 - s2): the
squeeze set is the band ``|x2 - x1| < 2 tan(theta)`` cut by the box:

>>> import numpy as np
>>> e = edge_frames(np.array([[-2.0, -1], [2, -1], [2, 1], [-2, 1]]))
>>> A, b = halfplanes(e, 0, 2, np.radians(45), "squeeze")
>>> (np.round(polygon_vertices(A, b), 9) + 0.0).tolist()
[[0.0, 2.0], [2.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 4.0], [0.0, 4.0]]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import ROBUST_PARALLEL_DET, ROBUST_VERTEX_MERGE
from dualgrasp.errors import InputError

__all__ = ["EdgeFrames", "edge_frames", "halfplanes", "polygon_vertices", "locate"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class EdgeFrames:
    """The edges of a CCW polygon: first vertex ``a``, unit tangent ``t``, inward normal
    ``n``, length ``L`` and the arc length ``start`` (from the first vertex) of each edge."""

    a: Array
    t: Array
    n: Array
    L: Array
    start: Array

    @property
    def perimeter(self) -> float:
        return float(self.L.sum())


def edge_frames(vertices: Array | None) -> EdgeFrames:
    """Edge frames of a CCW polygon's vertices (first vertex first; None: not a polygon)."""
    if vertices is None:
        raise InputError("edge frames need a polygon's vertices")
    v = np.asarray(vertices, dtype=float)
    e = np.roll(v, -1, axis=0) - v
    L = np.hypot(e[:, 0], e[:, 1])
    t = e / L[:, None]
    n = np.stack([-t[:, 1], t[:, 0]], axis=1)  # rot90(t): the interior is to the left (CCW)
    start = np.concatenate([[0.0], np.cumsum(L)[:-1]])
    return EdgeFrames(v, t, n, L, start)


def locate(frames: EdgeFrames, u: Array) -> tuple[NDArray[np.intp], Array]:
    """Edge index and position along it of arc lengths ``u`` counted from the first vertex."""
    u = np.mod(np.asarray(u, dtype=float), frames.perimeter)
    k = np.clip(np.searchsorted(frames.start, u, side="right") - 1, 0, len(frames.L) - 1)
    return k, u - frames.start[k]


def halfplanes(
    frames: EdgeFrames,
    i: int | NDArray[np.intp],
    j: int | NDArray[np.intp],
    theta: float,
    orientation: str,  # fmt: skip
) -> tuple[Array, Array]:
    """The force-closure polygon of edges i, j as ``A s < b`` (docs/method.md#fc-set-two-edges).

    Parameters
    ----------
    frames : EdgeFrames
    i, j : int or int arrays (M,)
        Edge of contact 1 and of contact 2.
    theta : float
        Friction half-angle, radians, in (0, pi/2).
    orientation : {"squeeze", "spread"}

    Returns
    -------
    A : ndarray (..., 8, 2), b : ndarray (..., 8)
        Rows 0-3 the cone conditions, rows 4-7 the edge box ``0 <= s_i <= L_i``.
    """
    if orientation not in ("squeeze", "spread"):
        raise InputError(f"orientation must be 'squeeze' or 'spread', got {orientation!r}")
    i = np.asarray(i)
    j = np.asarray(j)
    sign = 1.0 if orientation == "squeeze" else -1.0
    c, s = np.cos(theta), np.sin(theta)
    t1, t2 = frames.t[i], frames.t[j]
    D0 = frames.a[j] - frames.a[i]
    rows_A, rows_b = [], []
    # squeeze: d in cone 1, -d in cone 2; spread: -d in cone 1, d in cone 2
    for n, sg in ((frames.n[i], sign), (frames.n[j], -sign)):
        tt = np.stack([-n[..., 1], n[..., 0]], axis=-1)
        for pm in (1.0, -1.0):
            w = sg * (s * n + pm * c * tt)  # the condition is w . d > 0
            # w . (D0 - s1 t1 + s2 t2) > 0  <=>  s1 (w . t1) - s2 (w . t2) < w . D0
            wt1 = (w * t1).sum(-1)
            wt2 = (w * t2).sum(-1)
            rows_A.append(np.stack([wt1, -wt2], axis=-1))
            rows_b.append((w * D0).sum(-1))
    zero = np.zeros_like(frames.L[i])
    one = np.ones_like(zero)
    rows_A += [np.stack([-one, zero], -1), np.stack([one, zero], -1),
               np.stack([zero, -one], -1), np.stack([zero, one], -1)]  # fmt: skip
    rows_b += [zero, frames.L[i] + zero, zero, frames.L[j] + zero]
    return np.stack(rows_A, axis=-2), np.stack(rows_b, axis=-1)


def polygon_vertices(A: Array, b: Array, tol: float = 1e-12) -> Array:
    """Vertices (CCW) of the bounded convex polygon ``A s <= b`` of one pair (empty: (0, 2)).

    Box rows keep it bounded; every intersection of two boundary lines that satisfies all
    rows (to ``tol`` relative) is a vertex; duplicates (config.ROBUST_VERTEX_MERGE) are
    merged. Lines within config.ROBUST_PARALLEL_DET of parallel meet in no vertex: a kink
    that small is not a corner.
    """
    A = np.asarray(A, float)
    b = np.asarray(b, float)
    scale = max(1.0, float(np.max(np.abs(b))))
    pts = []
    K = len(b)
    for k in range(K):
        for m in range(k + 1, K):
            M = np.array([A[k], A[m]])
            det = M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
            if abs(det) < ROBUST_PARALLEL_DET * (np.abs(M).max() ** 2 + 1e-300):
                continue
            x = np.linalg.solve(M, [b[k], b[m]])
            if np.all(A @ x <= b + tol * scale):
                pts.append(x)
    if not pts:
        return np.zeros((0, 2))
    P = np.array(pts)
    keep: list[Array] = []
    for p in P:
        if all(np.max(np.abs(p - q)) > ROBUST_VERTEX_MERGE * scale for q in keep):
            keep.append(p)
    P = np.array(keep)
    if len(P) < 3:
        return np.zeros((0, 2))
    c = P.mean(axis=0)
    order = np.argsort(np.arctan2(P[:, 1] - c[1], P[:, 0] - c[0]))
    P = P[order]
    # start at the lowest-x, then lowest-y vertex, so vertex lists are canonical
    first = int(np.lexsort((P[:, 1], P[:, 0]))[0])
    return np.roll(P, -first, axis=0) + 0.0  # + 0.0: no negative zeros
