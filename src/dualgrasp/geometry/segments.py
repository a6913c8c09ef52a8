"""Robust predicates of plane geometry, vectorised: the one segment-intersection test.

The dual test decides Fact 1 with it (in the dual plane) and shape validation finds
self-intersections with it (in the work space).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["segments_intersect", "RTOL"]

Array = NDArray[np.float64]

#: Relative tolerance: a point within ``RTOL * scale`` of a line is on it, ``scale`` the
#: largest coordinate of the points compared.
RTOL = 1e-12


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
    ax, ay, bx, by = a1[:, 0], a1[:, 1], b1[:, 0], b1[:, 1]
    a2x, a2y, b2x, b2y = a2[:, 0], a2[:, 1], b2[:, 0], b2[:, 1]
    m = len(ax)
    # Every step writes into preallocated buffers (out=): the same operations in the same
    # order as the plain expressions in the comments, so the same bits, without the page
    # faults of fresh temporaries on every call.
    eax, eay = np.subtract(a2x, ax), np.subtract(a2y, ay)
    ebx, eby = np.subtract(b2x, bx), np.subtract(b2y, by)
    wx, wy = np.subtract(bx, ax), np.subtract(by, ay)  # b1 - a1
    buf, buf2 = np.empty(m), np.empty(m)
    scale = np.abs(ax)
    for v in (ay, a2x, a2y, bx, by, b2x, b2y):
        np.maximum(scale, np.abs(v, out=buf), out=scale)
    tol = np.multiply(rtol, scale, out=scale)  # the scale is not needed after this
    # |orient| / |segment| is the distance of a point from the segment's line.
    za = np.hypot(eax, eay)
    za *= tol  # tol * hypot(eax, eay)
    zb = np.hypot(ebx, eby)
    zb *= tol
    # o1 = eax * wy - eay * wx: b1 against a's line
    o1 = np.multiply(eax, wy)
    o1 -= np.multiply(eay, wx, out=buf)
    # o2 = eax * (wy + eby) - eay * (wx + ebx): b2 against a's line
    o2 = np.add(wy, eby)
    o2 *= eax
    np.add(wx, ebx, out=buf)
    buf *= eay
    o2 -= buf
    # o3 = ebx * (-wy) - eby * (-wx): a1 against b's line
    o3 = np.negative(wy)
    o3 *= ebx
    np.negative(wx, out=buf)
    buf *= eby
    o3 -= buf
    # o4 = ebx * (eay - wy) - eby * (eax - wx): a2 against b's line
    o4 = np.subtract(eay, wy)
    o4 *= ebx
    np.subtract(eax, wx, out=buf)
    buf *= eby
    o4 -= buf
    hit = np.empty(m, dtype=bool)
    side, side2 = np.empty(m, dtype=bool), np.empty(m, dtype=bool)

    def overlap_1d(lo1: Array, hi1: Array, lo2: Array, hi2: Array) -> None:
        # hit &= min(lo1, hi1) <= max(lo2, hi2) + tol
        np.minimum(lo1, hi1, out=buf)
        np.maximum(lo2, hi2, out=buf2)
        np.add(buf2, tol, out=buf2)
        np.logical_and(hit, np.less_equal(buf, buf2, out=side), out=hit)

    def straddle(p: Array, q: Array, z: Array) -> None:
        # hit &= not both strictly on the same side: ~(((p > z) & (q > z)) | ((p < -z) & (q < -z)))
        np.logical_and(np.greater(p, z, out=side), np.greater(q, z, out=side2), out=side)
        np.logical_and(hit, np.logical_not(side, out=side), out=hit)
        np.negative(z, out=buf)
        np.logical_and(np.less(p, buf, out=side), np.less(q, buf, out=side2), out=side)
        np.logical_and(hit, np.logical_not(side, out=side), out=hit)

    # Segments that meet have overlapping bounding boxes: this also keeps nearly collinear
    # but disjoint segments (each end within the tolerance of the other's line) apart.
    hit[:] = True
    overlap_1d(ax, a2x, bx, b2x)
    overlap_1d(bx, b2x, ax, a2x)
    overlap_1d(ay, a2y, by, b2y)
    overlap_1d(by, b2y, ay, a2y)
    straddle(o1, o2, za)
    straddle(o3, o4, zb)
    # Collinear: every end within the tolerance of the other's line. Few pairs pass the
    # first test, so the other three are evaluated on those only (same values, less work).
    c = np.flatnonzero(np.less_equal(np.abs(o1, out=buf), za, out=side))
    if c.size:
        c = c[(np.abs(o2[c]) <= za[c]) & (np.abs(o3[c]) <= zb[c]) & (np.abs(o4[c]) <= zb[c])]
    collinear = np.zeros(m, dtype=bool)
    collinear[c] = True
    point: Array | None = np.full((len(ax), 2), np.nan) if with_point else None

    k = np.flatnonzero(hit & ~collinear) if with_point else np.empty(0, dtype=np.intp)
    if point is not None and k.size:  # k is empty whenever point is None
        denom = eax[k] * eby[k] - eay[k] * ebx[k]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.clip((wx[k] * eby[k] - wy[k] * ebx[k]) / denom, 0.0, 1.0)
        point[k, 0] = ax[k] + u * eax[k]
        point[k, 1] = ay[k] + u * eay[k]

    c = np.flatnonzero(collinear)
    if c.size:
        # Collinear: the segments meet when their projections on the common line overlap.
        longer_a = np.hypot(eax[c], eay[c]) >= np.hypot(ebx[c], eby[c])
        dx = np.where(longer_a, eax[c], ebx[c])
        dy = np.where(longer_a, eay[c], eby[c])
        norm = np.maximum(np.hypot(dx, dy), 1e-300)
        dx, dy = dx / norm, dy / norm

        def proj(x: Array, y: Array) -> Array:
            return x * dx + y * dy

        pa1, pa2 = proj(ax[c], ay[c]), proj(a2[c, 0], a2[c, 1])
        pb1, pb2 = proj(bx[c], by[c]), proj(b2[c, 0], b2[c, 1])
        lo_a, hi_a = np.minimum(pa1, pa2), np.maximum(pa1, pa2)
        lo_b, hi_b = np.minimum(pb1, pb2), np.maximum(pb1, pb2)
        overlap = (lo_a <= hi_b + tol[c]) & (lo_b <= hi_a + tol[c])
        hit[c] = overlap
        if point is not None:
            mid = 0.5 * (np.maximum(lo_a, lo_b) + np.minimum(hi_a, hi_b)) - pa1
            point[c, 0] = np.where(overlap, ax[c] + mid * dx, np.nan)
            point[c, 1] = np.where(overlap, ay[c] + mid * dy, np.nan)
    return hit, (None if point is None else point + 0.0)
