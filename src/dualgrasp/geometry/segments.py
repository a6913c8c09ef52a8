"""Robust predicates of plane geometry, vectorised: the one segment-intersection test.

The dual test decides Fact 1 with it (in the dual plane) and shape validation finds
self-intersections with it (in the work space).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel, nan_max, nan_min
from dualgrasp.config import HYPOT_FILTER_BAND as _FILTER_BAND
from dualgrasp.config import SEGMENT_RTOL as RTOL

__all__ = ["segments_intersect", "RTOL"]

Array = NDArray[np.float64]


def segments_intersect(
    a1: ArrayLike, a2: ArrayLike, b1: ArrayLike, b2: ArrayLike, rtol: float = RTOL,
    *, with_point: bool = True,
) -> tuple[NDArray[np.bool_], Array | None]:  # fmt: skip
    """Do the closed segments [a1, a2] and [b1, b2] meet? Touching counts.

    Orientation predicates decide: the ends of each segment must not lie strictly on one
    side of the other's line. A point within ``rtol * scale`` of a line (``scale`` the
    largest coordinate of the four points) counts as on it, so segments that touch end
    on end are found whatever the angle between them.

    Returns
    -------
    hit : bool (M,)
    point : (M, 2) or None
        A common point (the crossing, or the middle of a collinear overlap); NaN where
        they do not meet. None when ``with_point`` is False (verdicts only, faster).

    Examples
    --------
    >>> hit, pt = segments_intersect([[0, 0], [0, 0]], [[2, 0], [2, 0]],
    ...                              [[1, -1], [3, -1]], [[1, 1], [3, 1]])
    >>> hit.tolist(), pt[0].tolist()
    ([True, False], [1.0, 0.0])
    >>> segments_intersect([[0, 0]], [[1, 0]], [[1, 0]], [[2, 5]])[0].tolist()  # touching
    [True]
    >>> segments_intersect([[0, 0]], [[2, 0]], [[1, 0]], [[3, 0]])[1].tolist()  # collinear
    [[1.5, 0.0]]
    """
    a1, a2 = np.asarray(a1, float).reshape(-1, 2), np.asarray(a2, float).reshape(-1, 2)
    b1, b2 = np.asarray(b1, float).reshape(-1, 2), np.asarray(b2, float).reshape(-1, 2)
    m = np.broadcast_shapes(a1.shape, a2.shape, b1.shape, b2.shape)[0]
    a1, a2, b1, b2 = (np.broadcast_to(v, (m, 2)) for v in (a1, a2, b1, b2))
    hit = np.empty(m, dtype=bool)
    point = np.empty((m, 2)) if with_point else None
    px = point[:, 0] if point is not None else np.empty(0)
    py = point[:, 1] if point is not None else np.empty(0)
    _intersect_kernel(
        a1[:, 0], a1[:, 1], a2[:, 0], a2[:, 1], b1[:, 0], b1[:, 1], b2[:, 0], b2[:, 1],
        float(rtol), with_point, hit, px, py,
    )  # fmt: skip
    return hit, point


@kernel
def _length_times(ex: float, ey: float, tol: float, oa: float, ob: float) -> float:
    """``hypot(ex, ey) * tol`` as far as comparisons of it with ``|oa|`` and ``|ob|`` can tell.

    libm's correctly scaled ``hypot`` takes about ten times as long as a square root, and the
    predicate only compares the tolerance with two orientations. So the square root is used
    where no comparison can come out otherwise (both orientations further than
    :data:`_FILTER_BAND` from it), and ``hypot`` itself near a tie, on overflow, underflow
    and NaN: every verdict is the one ``hypot`` gives.
    """
    s = ex * ex + ey * ey
    if 1e-290 <= s <= 1e290:  # no overflow or underflow in the squares (NaN fails too)
        z = np.sqrt(s) * tol
        if z >= 1e-290 or z == 0.0:  # normal (relative error bounds hold), or exactly 0
            band = _FILTER_BAND * z
            if abs(abs(oa) - z) > band and abs(abs(ob) - z) > band:
                return z
    return np.hypot(ex, ey) * tol


@kernel
def _intersect_kernel(ax, ay, a2x, a2y, bx, by, b2x, b2y, rtol, with_point, hit, px, py):
    for k in range(len(ax)):
        hit[k], qx, qy = intersect1(ax[k], ay[k], a2x[k], a2y[k], bx[k], by[k], b2x[k], b2y[k], rtol, with_point)  # fmt: skip
        if with_point:
            px[k], py[k] = qx, qy


# Long on purpose: the whole predicate, for one pair.
@kernel
def intersect1(x1, y1, x2, y2, u1, v1, u2, v2, rtol, with_point):
    """One pair of :func:`segments_intersect`: ``(hit, x, y)``, the point NaN unless asked
    for and found (a kernel: the dual test's fused kernel calls it too)."""
    # The max and min propagate NaN, as np.maximum and np.minimum do: a pair with a NaN
    # coordinate gets a NaN tolerance, so every comparison with it is False.
    nan = math.nan
    eax, eay, ebx, eby = x2 - x1, y2 - y1, u2 - u1, v2 - v1
    wx, wy = u1 - x1, v1 - y1  # b1 - a1
    scale = abs(x1)
    for v in (y1, x2, y2, u1, v1, u2, v2):
        scale = nan_max(scale, abs(v))
    tol = rtol * scale
    o1 = eax * wy - eay * wx  # b1 against a's line
    o2 = eax * (wy + eby) - eay * (wx + ebx)  # b2 against a's line
    o3 = ebx * (-wy) - eby * (-wx)  # a1 against b's line
    o4 = ebx * (eay - wy) - eby * (eax - wx)  # a2 against b's line
    # |orient| / |segment| is the distance of a point from the segment's line: the
    # tolerances are hypot(e) * tol, compared with the o's only.
    za = _length_times(eax, eay, tol, o1, o2)
    zb = _length_times(ebx, eby, tol, o3, o4)
    # Segments that meet have overlapping bounding boxes: this also keeps nearly collinear
    # but disjoint segments (each end within the tolerance of the other's line) apart.
    ok = True
    for lo1, hi1, lo2, hi2 in ((x1, x2, u1, u2), (u1, u2, x1, x2), (y1, y2, v1, v2), (v1, v2, y1, y2)):  # fmt: skip
        ok = ok and (nan_min(lo1, hi1) <= nan_max(lo2, hi2) + tol)
    # Not both ends strictly on the same side of the other's line.
    ok = ok and not ((o1 > za) and (o2 > za)) and not ((o1 < -za) and (o2 < -za))
    ok = ok and not ((o3 > zb) and (o4 > zb)) and not ((o3 < -zb) and (o4 < -zb))
    # Collinear: every end within the tolerance of the other's line.
    collinear = abs(o1) <= za and abs(o2) <= za and abs(o3) <= zb and abs(o4) <= zb
    qx, qy = nan, nan
    if collinear:
        # The segments meet when their projections on the common line overlap.
        if np.hypot(eax, eay) >= np.hypot(ebx, eby):
            dx, dy = eax, eay
        else:
            dx, dy = ebx, eby
        if dx == 0.0 and dy == 0.0:
            # Two points: no common line to project on. They meet when they coincide within
            # the tolerance, which is the bounding boxes' test above.
            if ok and with_point:
                qx, qy = x1, y1
        else:
            norm = nan_max(np.hypot(dx, dy), 1e-300)
            dx, dy = dx / norm, dy / norm
            pa1, pa2 = x1 * dx + y1 * dy, x2 * dx + y2 * dy
            pb1, pb2 = u1 * dx + v1 * dy, u2 * dx + v2 * dy
            lo_a, hi_a = min(pa1, pa2), max(pa1, pa2)
            lo_b, hi_b = min(pb1, pb2), max(pb1, pb2)
            ok = (lo_a <= hi_b + tol) and (lo_b <= hi_a + tol)
            if ok and with_point:  # the middle of the overlap
                mid = 0.5 * (max(lo_a, lo_b) + min(hi_a, hi_b)) - pa1
                qx, qy = x1 + mid * dx, y1 + mid * dy
    elif ok and with_point:  # the crossing, clamped onto segment a
        u = (wx * eby - wy * ebx) / (eax * eby - eay * ebx)
        if u == u:
            u = 0.0 if u < 0.0 else (1.0 if u > 1.0 else u)
        qx, qy = x1 + u * eax, y1 + u * eay
    return ok, qx + 0.0, qy + 0.0  # -0.0 to 0.0
