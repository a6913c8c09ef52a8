"""Independent contact regions of two-finger grasps (Nguyen 1988; docs/method.md#contact-regions).

A region is a pair of arc-length intervals **centred on the two contacts**,
``[s1 - r1, s1 + r1] x [s2 - r2, s2 + r2]``, such that every pair in the product is in force
closure: the tolerance ``± r_i`` each finger may be placed with, independently of the other.
Two sizes are reported:

- the **symmetric radius** r: the largest ``r1 = r2 = r``;
- the **product-area optimum**: the ``(r1, r2)`` of largest area ``4 r1 r2``.

**Polygons: exact.** On straight edges the force-closure set of the pair's orientation is the
convex polygon ``A s < b`` of :func:`dualgrasp.robustness.edges.halfplanes`. A centred
rectangle lies in it iff its four corners do, i.e. ``|A_k1| r1 + |A_k2| r2 <= h_k`` for every
row, with the slack ``h_k = b_k - A_k . c``. Hence ``r = min_k h_k / (|A_k1| + |A_k2|)``, and
the product optimum is at a vertex of that 2-variable polygon or at the midpoint
``(h/2|A_k1|, h/2|A_k2|)`` of one of its edges (the tangency of a hyperbola r1 r2 = const):
all candidates are enumerated, vectorised. **Decision: regions stop at the corners of the
contacts' own edges** (the box rows), so on a polygon they are exact for that definition and
a lower bound on regions allowed to run across corners.

**Smooth shapes (and flattened curves): on the force-closure map**, a grid of ``n`` contacts (step h = perimeter/n)
with the closed-form margin m at every grid pair. The margin is Lipschitz in arc length:
``|dm/ds_i| <= kappa_i + 1/|d|`` (the normal turns by the curvature, the chord by at most
``ds/|d|``), so over the cell of a grid pair ``|m - m_g| <= delta_g = L_g h / 2`` with
``L_g = kappa_1 + kappa_2 + 2/(|d_g| - h)``, plus the normal's turn at any corner inside
a contact's cell. A block of grid pairs all with ``m > delta_g``
certifies the rectangle it covers (lower bound); a grid pair with ``m <= 0`` inside a
rectangle refutes it (upper bound). Both bounds are returned.

Examples
--------
The 4 x 2 rectangle at 45 degrees, fingers across its middle: the band |x2 - x1| < 2 gives
r = 1 (and r1 = r2 = 1):

>>> from dualgrasp.geometry.shapes import builtin
>>> import numpy as np
>>> reg = polygon_regions(builtin("rectangle"), [2.0], [8.0], np.radians(45))
>>> reg.radius.round(12).tolist(), reg.r1.round(12).tolist(), reg.area.round(12).tolist()
([1.0], [1.0], [4.0])
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._plain import field_lists
from dualgrasp.config import check_mode, check_theta
from dualgrasp.errors import InputError
from dualgrasp.geometry.shapes import Shape
from dualgrasp.robustness.edges import edge_frames, halfplanes, locate
from dualgrasp.robustness.kernel import fc_verdict

__all__ = ["Regions", "centred_regions", "polygon_regions", "map_regions", "MapRegions"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Regions:
    """Contact regions of M pairs (arc-length units; 0 for pairs not in force closure).

    Attributes
    ----------
    fc : bool ndarray (M,)
    radius : ndarray (M,)
        Symmetric half-width r (lower bound when not exact).
    r1, r2 : ndarray (M,)
        Half-widths of the product-area optimum; ``area = 4 r1 r2``.
    area : ndarray (M,)
    radius_upper, area_upper : ndarray (M,)
        Upper bounds (equal to radius, area when exact).
    exact : bool
    resolution : float
        Grid step h of the map (0 when exact).
    """

    fc: NDArray[np.bool_]
    radius: Array
    r1: Array
    r2: Array
    area: Array
    radius_upper: Array
    area_upper: Array
    exact: bool
    resolution: float

    def to_dict(self) -> dict[str, Any]:
        """Plain lists for JSON."""
        return field_lists(self)


def centred_regions(A: Array, b: Array, c: Array) -> tuple[Array, Array, Array]:
    """Symmetric radius and product optimum (r, r1, r2) of centred rectangles in ``A s < b``.

    Parameters
    ----------
    A : ndarray (M, K, 2), b : ndarray (M, K), c : ndarray (M, 2)
        One polygon per pair (docs/method.md#contact-regions) and its centre (the contacts).

    Examples
    --------
    The triangle s1 >= 0, s2 >= 0, s1 + 2 s2 <= 4 around (1, 1): r = min(1, 1, 1/3) and the
    product optimum on the slanted edge, r1 = 1/2, r2 = 1/4:

    >>> A = np.array([[[-1.0, 0], [0, -1], [1, 2]]]); b = np.array([[0.0, 0, 4]])
    >>> [np.round(x, 9).tolist() for x in centred_regions(A, b, np.array([[1.0, 1]]))]
    [[0.333333333], [0.5], [0.25]]
    """
    h = b - np.einsum("mkj,mj->mk", A, c)
    al, be = np.abs(A[..., 0]), np.abs(A[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.min(np.where(al + be > 0, h / (al + be), np.inf), axis=1)
        cands1, cands2 = [], []
        both = (al > 0) & (be > 0)
        cands1.append(np.where(both, h / (2 * al), 0.0))
        cands2.append(np.where(both, h / (2 * be), 0.0))
        K = A.shape[1]
        ks, ls = zip(*itertools.combinations(range(K), 2), strict=True)
        ks_a, ls_a = np.array(ks), np.array(ls)
        det = al[:, ks_a] * be[:, ls_a] - al[:, ls_a] * be[:, ks_a]
        x1 = (h[:, ks_a] * be[:, ls_a] - h[:, ls_a] * be[:, ks_a]) / det
        x2 = (al[:, ks_a] * h[:, ls_a] - al[:, ls_a] * h[:, ks_a]) / det
        ok = np.abs(det) > 1e-15
        cands1.append(np.where(ok, x1, 0.0))
        cands2.append(np.where(ok, x2, 0.0))
    R1 = np.concatenate(cands1, axis=1)
    R2 = np.concatenate(cands2, axis=1)
    scale = np.maximum(1.0, np.max(np.abs(h), axis=1))
    lhs = al[:, None, :] * R1[:, :, None] + be[:, None, :] * R2[:, :, None]
    feas = np.all(lhs <= h[:, None, :] + 1e-12 * scale[:, None, None], axis=2)
    feas &= (R1 >= 0) & (R2 >= 0) & np.isfinite(R1) & np.isfinite(R2)
    prod = np.where(feas, R1 * R2, -1.0)
    best = np.argmax(prod, axis=1)
    idx = np.arange(A.shape[0])
    r1, r2 = R1[idx, best], R2[idx, best]
    none = prod[idx, best] < 0
    r1 = np.where(none, 0.0, r1)
    r2 = np.where(none, 0.0, r2)
    return np.maximum(r, 0.0), np.maximum(r1, 0.0), np.maximum(r2, 0.0)


def _polygon_frames(shape: Shape) -> Any:
    if shape.kind != "polygon":
        raise InputError(f"{shape.name}: exact regions need a polygon, got a {shape.kind}")
    return edge_frames(shape.vertices)


def pair_polygons(
    shape: Shape, s1: ArrayLike, s2: ArrayLike, theta: float, mode: str = "any"
) -> tuple[NDArray[np.bool_], Array, Array, Array, NDArray[np.intp], NDArray[np.intp]]:
    """For pairs at arc lengths (s1, s2) of a polygon: force closure, the half-planes ``A s < b``
    of the orientation that closes (edge-local coordinates), the edge-local contacts (M, 2)
    and the two edges."""
    th = check_theta(theta)
    mode = check_mode(mode)
    fr = _polygon_frames(shape)
    u1 = np.atleast_1d(np.asarray(s1, float)) + shape.start
    u2 = np.atleast_1d(np.asarray(s2, float)) + shape.start
    e1, x1 = locate(fr, u1)
    e2, x2 = locate(fr, u2)
    p1 = fr.a[e1] + x1[:, None] * fr.t[e1]
    p2 = fr.a[e2] + x2[:, None] * fr.t[e2]
    fc = fc_verdict(p1, fr.n[e1], p2, fr.n[e2], th, mode)
    q1 = ((p2 - p1) * fr.n[e1]).sum(-1)
    Asq, bsq = halfplanes(fr, e1, e2, th, "squeeze")
    Asp, bsp = halfplanes(fr, e1, e2, th, "spread")
    sq = q1 > 0  # squeezing closes only with d . n1 > 0
    A = np.where(sq[:, None, None], Asq, Asp)
    b = np.where(sq[:, None], bsq, bsp)
    return fc, A, b, np.stack([x1, x2], axis=1), e1, e2


def polygon_regions(
    shape: Shape, s1: ArrayLike, s2: ArrayLike, theta: float, mode: str = "any"
) -> Regions:
    """Exact contact regions of pairs on a polygon (docs/method.md#contact-regions).

    Parameters
    ----------
    shape : Shape (a polygon)
    s1, s2 : array_like (M,)
        Arc lengths of the two contacts (from the shape's s = 0, off corners).
    theta : float
        Friction half-angle in radians.
    mode : {"any", "squeeze", "spread"}
    """
    fc, A, b, c, _, _ = pair_polygons(shape, s1, s2, theta, mode)
    r, r1, r2 = centred_regions(A, b, c)
    r, r1, r2 = (np.where(fc, x, 0.0) for x in (r, r1, r2))
    area = 4.0 * r1 * r2
    return Regions(fc, r, r1, r2, area, r.copy(), area.copy(), True, 0.0)


@dataclass(frozen=True, eq=False)
class MapRegions:
    """Regions at every pair of a grid of ``n`` contacts of a smooth shape (arrays (n, n)).

    ``regions`` holds the flattened (row-major, pair (i, j) at ``i * n + j``) lower bounds
    and upper bounds; ``s`` the grid's arc lengths; ``margin`` the closed-form margin map.
    """

    s: Array
    margin: Array
    regions: Regions

    def at(self, i: NDArray[np.intp], j: NDArray[np.intp]) -> Regions:
        """The regions of grid pairs (i, j)."""
        n = len(self.s)
        k = np.asarray(i) * n + np.asarray(j)
        g = self.regions
        return Regions(
            g.fc[k], g.radius[k], g.r1[k], g.r2[k], g.area[k], g.radius_upper[k],
            g.area_upper[k], False, g.resolution,
        )  # fmt: skip


def _chessboard(mask: NDArray[np.bool_]) -> NDArray[np.int64]:
    """Periodic chessboard distance (in cells) from each True cell to the nearest False one."""
    from scipy.ndimage import distance_transform_cdt

    n0, n1 = mask.shape
    tiled = np.tile(mask, (3, 3))
    d = distance_transform_cdt(tiled, metric="chessboard")
    return np.asarray(d[n0 : 2 * n0, n1 : 2 * n1], dtype=np.int64)


def _run_distance(mask: NDArray[np.bool_]) -> NDArray[np.int64]:
    """Periodic distance along axis 1 from each cell to the nearest False cell (0 on False)."""
    n = mask.shape[1]
    t = np.concatenate([mask, mask, mask], axis=1)
    idx = np.arange(3 * n)
    last = np.where(~t, idx, -(10 * n))
    last = np.maximum.accumulate(last, axis=1)
    nxt = np.where(~t, idx, 10 * n)
    nxt = np.minimum.accumulate(nxt[:, ::-1], axis=1)[:, ::-1]
    d = np.minimum(idx - last, nxt - idx)
    return np.asarray(d[:, n : 2 * n], dtype=np.int64)


def _product_bounds(good: NDArray[np.bool_], inner: float) -> tuple[Array, Array, Array]:
    """Best centred block of True cells: the area factor ``max (a + inner)(b + inner)`` over
    blocks of half-widths (a, b) cells, and its (a + inner, b + inner)."""
    n = good.shape[0]
    best = np.full(good.shape, -1.0)
    ba = np.zeros(good.shape)
    bb = np.zeros(good.shape)
    E = good.copy()
    for a in range(n // 2 + 1):
        if a > 0:
            E = E & np.roll(good, a, axis=0) & np.roll(good, -a, axis=0)
        if not E.any():
            break
        B = _run_distance(E)  # block half-width B - 1 along s2
        val = np.where(B >= 1, (a + inner) * (B - 1 + inner), -1.0)
        better = val > best
        best = np.where(better, val, best)
        ba = np.where(better, a + inner, ba)
        bb = np.where(better, B - 1 + inner, bb)
    return np.maximum(best, 0.0), ba, bb


def _corner_jumps(shape: Shape, s: Array, h: float) -> Array:
    """Sum of the normal's turns (radians) at the corners within h/2 of each contact."""
    out = np.zeros(len(s))
    cs = shape.corners
    if cs.size == 0:
        return out
    eps = 1e-9 * shape.perimeter
    before = shape.normal(cs - eps)
    after = shape.normal(cs + eps)
    turn = np.arccos(np.clip((before * after).sum(-1), -1.0, 1.0))
    per = shape.perimeter
    for lo in range(0, len(s), 256):
        d = np.abs(np.mod(s[lo : lo + 256, None] - cs[None, :] + per / 2, per) - per / 2)
        out[lo : lo + 256] = np.where(d <= 0.5 * h, turn[None, :], 0.0).sum(axis=1)
    return out


def map_regions(shape: Shape, theta: float, n: int, mode: str = "any") -> MapRegions:
    """Contact regions with bounds at every pair of ``n`` contacts (docs/method.md#contact-regions).

    The grid is :func:`dualgrasp.geometry.contacts.sample` with ``n`` contacts (step
    h = perimeter/n). Returns lower bounds (certified) and upper bounds; the true region of
    the grid pair lies between them. On smooth shapes the certificate is the Lipschitz bound
    of the margin; at a corner the normal turns at once, and the turn is added to the bound
    of every cell that holds the corner, so maps also serve polygons with many small turns
    (flattened curves), where regions may run across corners (:func:`polygon_regions` stops
    at the contacts' own edges).

    Examples
    --------
    A unit disk at 30 degrees: antipodal pairs have r = theta R = 0.5236 (docs/method.md#robustness-checks), inside the map's bounds:

    >>> from dualgrasp.geometry.shapes import builtin
    >>> m = map_regions(builtin("disk"), np.radians(30), 120)
    >>> reg = m.at(np.array([0]), np.array([60]))
    >>> bool(reg.radius[0] <= np.pi / 6 <= reg.radius_upper[0])
    True
    """
    from dualgrasp.closure.closed_form import nguyen_margins
    from dualgrasp.geometry import contacts

    th = check_theta(theta)
    mode = check_mode(mode)
    c = contacts.sample(shape, n)
    h = shape.perimeter / n
    gi, gj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    p1, n1, p2, n2 = c.gather(gi.ravel(), gj.ravel())
    m = nguyen_margins(p1, n1, p2, n2, th).mode_margin(mode)
    m = np.where(np.isnan(m), -np.inf, m).reshape(n, n)
    # local curvature bound over each contact's cell, from 9 points across it
    off = np.linspace(-0.5, 0.5, 9) * h
    kap = np.max(np.abs(shape.curvature(c.s[:, None] + off[None, :])), axis=1) * 1.05
    jump = _corner_jumps(shape, c.s, h)
    dist = np.hypot(p2[:, 0] - p1[:, 0], p2[:, 1] - p1[:, 1]).reshape(n, n)
    with np.errstate(divide="ignore"):
        L = kap[:, None] + kap[None, :] + np.where(dist > h, 2.0 / (dist - h), np.inf)
    # a corner in a contact's cell turns its normal by the corner's angle at once: the
    # margin jumps by at most that much (docs/method.md#contact-regions)
    delta = 0.5 * L * h + jump[:, None] + jump[None, :]
    good = m > 0
    sure = m > delta
    d0 = _chessboard(good)
    dd = _chessboard(sure)
    r_up = np.asarray(d0 * h, dtype=float)
    r_lo = np.where(dd >= 1, (dd - 0.5) * h, 0.0)
    a_up, _, _ = _product_bounds(good, 1.0)
    a_lo, ka, kb = _product_bounds(sure, 0.5)
    r1 = np.where(a_lo > 0, ka * h, 0.0)
    r2 = np.where(a_lo > 0, kb * h, 0.0)
    regions = Regions(
        fc=good.ravel(), radius=r_lo.ravel(), r1=r1.ravel(), r2=r2.ravel(),
        area=(4.0 * r1 * r2).ravel(), radius_upper=r_up.ravel(),
        area_upper=(4.0 * a_up * h * h).ravel(), exact=False, resolution=h,
    )  # fmt: skip
    return MapRegions(c.s, m, regions)
