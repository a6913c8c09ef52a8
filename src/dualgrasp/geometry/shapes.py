"""Closed planar contours parametrised by arc length.

A :class:`Shape` is a simple closed curve, counter-clockwise (CCW), interior on the left
(docs/method.md#conventions). Arc length ``s`` runs CCW from the shape's ``start`` point. Every
query is vectorised over an array of arc lengths.

Three kinds of geometry stand behind a shape:

- ``polygon``: straight edges; the normal jumps at the corners (vertices where consecutive
  edges are not collinear), which are reported as arc lengths;
- ``ellipse``, ``superellipse``: smooth closed curves with exact normals and curvature;
- ``spline``: a closed periodic cubic spline through given points (C2).

Examples
--------
>>> from dualgrasp.geometry.shapes import polygon
>>> sq = polygon([(0, 0), (2, 0), (2, 2), (0, 2)], name="sq")
>>> float(sq.perimeter), float(sq.area)
(8.0, 4.0)
>>> sq.point(1.0).tolist(), sq.normal(1.0).tolist()
([1.0, 0.0], [0.0, 1.0])
>>> sq.corners.tolist()
[0.0, 2.0, 4.0, 6.0]
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel
from dualgrasp.config import CORNER_WRAP_RTOL as _WRAP_RTOL
from dualgrasp.config import (
    MAX_CROSSING_PAIRS,
    MAX_SUPERELLIPSE_N,
    MAX_VERTICES,
)
from dualgrasp.errors import InputError, ShapeError
from dualgrasp.geometry.curves import (
    _EllipseCurve,
    _polygon_area_centroid,
    _PolygonGeometry,
    _rot90,
    _smooth_area_centroid,
    _SmoothGeometry,
    _SplineCurve,
    _SuperellipseCurve,
)
from dualgrasp.geometry.library import BUILTIN_DESCRIPTIONS, BUILTIN_SPECS, comb_vertices
from dualgrasp.geometry.parameters import _axes, _centre, _finite, check_magnitude
from dualgrasp.geometry.segments import RTOL, intersect1

__all__ = [
    "Shape",
    "polygon",
    "ellipse",
    "superellipse",
    "spline",
    "builtin",
    "builtin_names",
    "comb_vertices",
    "check_magnitude",
    "crossing_pairs",
    "BUILTIN_DESCRIPTIONS",
]

Array = NDArray[np.float64]

# --------------------------------------------------------------------------------------
# The public type
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Shape:
    """A simple closed CCW contour parametrised by arc length.

    Build shapes with :func:`polygon`, :func:`ellipse`, :func:`superellipse`,
    :func:`spline`, :func:`builtin` or :func:`dualgrasp.io.files.load_shape`; do not call the
    constructor directly.

    Attributes
    ----------
    name : str
        Display name.
    kind : str
        ``"polygon"``, ``"ellipse"``, ``"superellipse"`` or ``"spline"``.
    params : dict
        The defining parameters (vertices as CCW lists, semi-axes, ...), JSON-ready.
    start : float
        Arc length, CCW from the geometry's own origin (the first vertex for polygons,
        parameter 0 for smooth curves), of the point ``s = 0``.
    reoriented : bool
        True when the input was clockwise and was reversed to CCW.
    notes : tuple of str
        What the loader changed or noticed (reorientation, a dropped closing vertex...).
    source : dict
        Where the shape came from (``{"type": "builtin"}``, a file path, ...).
    """

    name: str
    kind: str
    params: dict[str, Any]
    start: float
    reoriented: bool = False
    notes: tuple[str, ...] = ()
    source: dict[str, Any] = field(default_factory=dict)
    _geometry: Any = field(default=None, repr=False, compare=False)

    # ---- global properties -----------------------------------------------------------
    @property
    def perimeter(self) -> float:
        """Total arc length."""
        return self._geometry.perimeter

    @cached_property
    def _outline(self) -> Array:
        if self.kind == "polygon":
            return self._geometry.vertices
        u = np.linspace(0.0, self.perimeter, 4096, endpoint=False)
        return self._geometry.evaluate(u)[0]

    @cached_property
    def _area_centroid(self) -> tuple[float, Array]:
        if self.kind == "polygon":
            return _polygon_area_centroid(self._geometry.vertices)
        return _smooth_area_centroid(self._geometry)

    @property
    def area(self) -> float:
        """Enclosed area (positive: the contour is CCW)."""
        return self._area_centroid[0]

    @property
    def centroid(self) -> Array:
        """Area centroid, shape (2,)."""
        return self._area_centroid[1].copy()

    @cached_property
    def corners(self) -> Array:
        """Arc lengths (from ``s = 0``, sorted, in [0, perimeter)) where the normal jumps.

        A corner a rounding below the perimeter (or above 0) is the corner at ``s = 0`` (the
        start stored as ``perimeter - 3e-14`` would otherwise sort last, and the default base
        point, the middle of the first edge, would land on the next corner).
        """
        per = self.perimeter
        c = np.mod(self._geometry.corner_u() - self.start, per)
        # A rounding either side of s = 0 (start = perimeter - 3e-14 gives 3e-14) is s = 0.
        c = np.where((c >= per * (1.0 - _WRAP_RTOL)) | (c <= per * _WRAP_RTOL), 0.0, c)
        return np.sort(c)

    @cached_property
    def convex(self) -> bool:
        """True when the contour bounds a convex region."""
        if self.kind == "polygon":
            v = self._geometry.vertices
            e = np.roll(v, -1, axis=0) - v
            e_next = np.roll(e, -1, axis=0)
            cross = e[:, 0] * e_next[:, 1] - e[:, 1] * e_next[:, 0]
            return bool(np.all(cross >= -1e-12 * np.max(self._geometry.lengths) ** 2))
        u = np.linspace(0.0, self.perimeter, 4096, endpoint=False)
        kappa = self._geometry.evaluate(u)[2]
        return bool(np.all(kappa >= -1e-9 * np.max(np.abs(kappa))))

    @cached_property
    def radius(self) -> float:
        """Largest distance from the centroid to the contour (the torque scale rho)."""
        if self.kind == "polygon":
            pts = self._geometry.vertices
        else:
            pts = self._geometry.evaluate(np.linspace(0.0, self.perimeter, 8192))[0]
        return float(np.max(np.linalg.norm(pts - self.centroid, axis=1)))

    @property
    def vertices(self) -> Array | None:
        """CCW vertices of a polygon (first vertex first), None for smooth shapes."""
        return self._geometry.vertices.copy() if self.kind == "polygon" else None

    # ---- pointwise queries -----------------------------------------------------------
    def _raw(self, s: ArrayLike) -> Array:
        s = np.asarray(s, dtype=float)
        if not np.all(np.isfinite(s)):
            raise ShapeError("arc length must be a finite number")
        return np.mod(s + self.start, self.perimeter)

    def evaluate(self, s: ArrayLike) -> tuple[Array, Array, Array]:
        """Position, inward unit normal and signed curvature at arc lengths ``s``.

        Parameters
        ----------
        s : array_like
            Arc lengths from ``s = 0``, any real values (taken modulo the perimeter).

        Returns
        -------
        point, normal : ndarray, shape ``s.shape + (2,)``
        curvature : ndarray, shape ``s.shape``; positive where the contour is convex.
            At a polygon corner the values are those of the edge leaving it.

        Examples
        --------
        >>> from dualgrasp.geometry.shapes import ellipse
        >>> e = ellipse(2.0, 1.0)
        >>> p, n, k = e.evaluate([0.0])
        >>> p.round(12).tolist(), n.round(12).tolist(), k.round(12).tolist()
        ([[2.0, 0.0]], [[-1.0, 0.0]], [2.0])
        """
        p, t, k = self._geometry.evaluate(self._raw(s))
        return p, _rot90(t), k

    def point(self, s: ArrayLike) -> Array:
        """Position at arc length(s) ``s``."""
        return self.evaluate(s)[0]

    def normal(self, s: ArrayLike) -> Array:
        """Inward unit normal at arc length(s) ``s``."""
        return self.evaluate(s)[1]

    def tangent(self, s: ArrayLike) -> Array:
        """CCW unit tangent at arc length(s) ``s``."""
        return self._geometry.evaluate(self._raw(s))[1]

    def curvature(self, s: ArrayLike) -> Array:
        """Signed curvature at arc length(s) ``s`` (0 on polygon edges)."""
        return self.evaluate(s)[2]

    def corner_distance(self, s: ArrayLike) -> Array:
        """Distance along the contour from ``s`` to the nearest corner (inf if none).

        Linear in ``len(s)`` and ``len(corners)`` (a binary search in the sorted corners, not
        an s x corners matrix: a polygon of 10^5 corners stays cheap).
        """
        return np.min(self._corner_candidates(s)[1], axis=-1)

    def nearest_corner(self, s: ArrayLike) -> Array:
        """The corner (its arc length) nearest to each ``s`` along the contour (NaN if none)."""
        cand, d = self._corner_candidates(s)
        return np.take_along_axis(cand, np.argmin(d, axis=-1)[..., None], -1)[..., 0]

    def _corner_candidates(self, s: ArrayLike) -> tuple[Array, Array]:
        """The corners just before and just after each ``s`` (circularly), and their distances."""
        u: Array = np.mod(np.asarray(s, dtype=float), self.perimeter)
        c, per = self.corners, self.perimeter
        if c.size == 0:
            return np.full(u.shape + (2,), np.nan), np.full(u.shape + (2,), np.inf)
        k = np.searchsorted(c, u)
        cand = np.stack([c[(k - 1) % c.size], c[k % c.size]], -1)
        return cand, np.abs(np.mod(cand - u[..., None] + per / 2, per) - per / 2)

    def is_corner(self, s: ArrayLike, tol: float | None = None) -> NDArray[np.bool_]:
        """True where ``s`` lies on a corner (within ``tol``, default 1e-9 * perimeter)."""
        tol = 1e-9 * self.perimeter if tol is None else tol
        return self.corner_distance(s) <= tol

    def outline(self) -> Array:
        """Points of the contour, CCW, for drawing (polygon vertices or a dense sampling)."""
        return self._outline.copy()

    def with_name(self, name: str) -> Shape:
        """The same shape under another name."""
        return Shape(
            name, self.kind, self.params, self.start, self.reoriented, self.notes, self.source,
            self._geometry,
        )  # fmt: skip

    def with_start(self, start: float) -> Shape:
        """The same contour with ``s = 0`` moved to arc length ``start`` of this shape."""
        new = float(np.mod(self.start + float(start), self.perimeter))
        return Shape(
            self.name, self.kind, self.params, new, self.reoriented, self.notes, self.source,
            self._geometry,
        )  # fmt: skip

    def definition(self) -> dict[str, Any]:
        """What decides the contour (name, kind, parameters): the digest of a shape that has
        no file is of this (:func:`dualgrasp._files.definition_digest`)."""
        return {"name": self.name, "kind": self.kind, "params": self.params}

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready description that :func:`dualgrasp.io.files.shape_from_dict` reads back."""
        return {"name": self.name, "kind": self.kind, **self.params, "start": float(self.start)}

    def info(self) -> dict[str, Any]:
        """The summary that ``dualgrasp info`` prints."""
        out: dict[str, Any] = {
            "name": self.name,
            "kind": self.kind,
            "perimeter": self.perimeter,
            "area": self.area,
            "centroid": self.centroid.tolist(),
            "corners": self.corners.tolist(),
            "convex": self.convex,
            "reoriented": self.reoriented,
            "start": float(self.start),
            "radius": self.radius,
            "notes": list(self.notes),
            "source": dict(self.source),
        }
        if self.kind == "polygon":
            out["vertices"] = self._geometry.vertices.tolist()
            out["vertex_count"] = int(len(self._geometry.vertices))
        return out


# --------------------------------------------------------------------------------------
# Constructors with validation
# --------------------------------------------------------------------------------------


def _vertex_array(vertices: ArrayLike, what: str = "vertices") -> Array:
    try:
        v = np.asarray(vertices, dtype=float)
    except (TypeError, ValueError):
        raise ShapeError(f"{what} must be a list of [x, y] pairs of numbers") from None
    if v.ndim != 2 or v.shape[1] != 2:
        raise ShapeError(f"{what} must be a list of [x, y] pairs of numbers")
    if not np.all(np.isfinite(v)):
        bad = int(np.argwhere(~np.all(np.isfinite(v), axis=1))[0, 0])
        raise ShapeError(f"{what}: vertex {bad} has a non-finite number ({v[bad].tolist()})")
    if len(v) > MAX_VERTICES:
        raise ShapeError(
            f"{what}: {len(v):,} vertices, more than the {MAX_VERTICES:,} a shape may have "
            "(simplify the outline)"
        )
    check_magnitude(v, what)
    return v


def _sweep(lo: Array, hi: Array) -> tuple[NDArray[np.intp], NDArray[np.intp], int]:
    """Sweep and prune of the intervals ``[lo, hi]``: their order by ``lo``, where each one's
    candidates end in that order, and how many candidate pairs there are.

    The intervals after interval ``order[p]`` (in that order) that start before it ends are
    ``order[p + 1 : end[p]]``: every pair of overlapping intervals once. Counted in
    O(m log m), before any pair is tested.
    """
    order = np.argsort(lo, kind="stable")
    end = np.searchsorted(lo[order], hi[order], side="right")
    pairs = int(np.sum(np.maximum(end - np.arange(len(lo)) - 1, 0)))
    return order, end, pairs


def _sweeps(v: Array) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
    """The edges' extents and :func:`_sweep` along x (exact) and along y (widened)."""
    a, b = v, np.roll(v, -1, axis=0)
    xlo, xhi = np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0])
    # The predicate lets the boxes of touching edges miss each other by its tolerance (RTOL
    # times the pair's largest coordinate; collinear edges within it of each other's line
    # come closer than 1.5 times it): widened by 4 RTOL times the largest coordinate, the y
    # extents of every pair it can call crossing overlap.
    slack = 4.0 * RTOL * float(np.max(np.abs(v)))
    ylo = np.minimum(a[:, 1], b[:, 1]) - slack
    yhi = np.maximum(a[:, 1], b[:, 1]) + slack
    return (xlo, xhi, *_sweep(xlo, xhi)), (ylo, yhi, *_sweep(ylo, yhi))


def crossing_pairs(vertices: ArrayLike) -> tuple[int, int]:
    """The pairs of edges the self-intersection check of a closed polygon would sweep: those
    whose extents overlap along x, and along y; it sweeps the axis of fewer, and refuses when
    that is more than ``config.MAX_CROSSING_PAIRS``.

    Examples
    --------
    >>> crossing_pairs([(0, 0), (4, 0), (4, 1), (1, 1), (1, 2), (4, 2), (4, 3), (0, 3)])
    (21, 15)
    """
    x, y = _sweeps(np.asarray(vertices, dtype=float))
    return x[-1], y[-1]


@kernel
def _first_crossing(ax, ay, bx, by, lo, hi, edge, end, key, ranked, rtol):
    """The crossing edges ``(i, j)``, i < j, that the x-sweep meets first, or ``(-1, -1)``.

    Every array is in the order of a :func:`_sweep` (position ``p`` holds edge ``edge[p]``,
    whose candidates are the positions ``p + 1 .. end[p] - 1``), so the inner loop reads
    memory in order. ``lo`` and ``hi`` are the extents on the other axis: a pair whose
    extents do not overlap there is skipped before the predicate (no crossing is lost: the y
    extents are widened by more than the predicate's tolerance, the x extents are exact as
    the x-sweep's). ``ranked`` False: the x-sweep, whose first crossing is returned as soon as
    it is met; True: the y-sweep, which finds every crossing and returns the one of smallest
    ``(key[i], key[j])``, the x-sweep positions: the pair the x-sweep would have met first.
    """
    m = len(ax)
    best_i, best_j, best_p, best_q = -1, -1, m, m
    for p in range(m):
        for q in range(p + 1, end[p]):
            if max(lo[p], lo[q]) > min(hi[p], hi[q]):
                continue
            i, j, u, w = edge[p], edge[q], p, q
            if i > j:
                i, j, u, w = j, i, q, p
            if j == i + 1 or (i == 0 and j == m - 1):  # adjacent edges share a vertex
                continue
            hit, _, _ = intersect1(ax[u], ay[u], bx[u], by[u], ax[w], ay[w], bx[w], by[w], rtol, False)  # fmt: skip
            if hit:
                if not ranked:
                    return i, j
                ki, kj = min(key[p], key[q]), max(key[p], key[q])
                if ki < best_p or (ki == best_p and kj < best_q):
                    best_i, best_j, best_p, best_q = i, j, ki, kj
    return best_i, best_j


def _check_simple(v: Array) -> None:
    """Raise ShapeError when the closed polygon v crosses or touches itself.

    The pairs of edges whose x extents overlap are the candidates (sweep and prune), those
    whose y extents do not overlap skipped; or, when there are fewer, the pairs whose y
    extents overlap, those whose x extents do not skipped: the same pairs are tested, and
    the same crossing reported, either way. Either count can grow as the square of the edges
    (long teeth side by side along x, a square spiral along both): the smaller is checked
    against ``config.MAX_CROSSING_PAIRS`` before any pair is tested (an InputError past it).
    """
    m = len(v)
    a, b = v, np.roll(v, -1, axis=0)
    scale = float(np.max(np.ptp(v, axis=0)))
    tol = 1e-12 * scale * scale
    # Consecutive edges share a vertex; they overlap only if the second doubles back.
    t1, t2 = b - a, np.roll(b - a, -1, axis=0)
    cross = t1[:, 0] * t2[:, 1] - t1[:, 1] * t2[:, 0]
    dot = np.sum(t1 * t2, axis=1)
    back = (np.abs(cross) <= tol) & (dot < 0)
    if np.any(back):
        k = int(np.argmax(back))
        raise ShapeError(
            f"self-intersection: the contour doubles back on itself at vertex {(k + 1) % m}"
        )
    (xlo, xhi, x_order, x_end, x_pairs), (ylo, yhi, y_order, y_end, y_pairs) = _sweeps(v)
    if min(x_pairs, y_pairs) > MAX_CROSSING_PAIRS:
        raise InputError(
            f"the self-intersection check of these {m:,} edges would test "
            f"{min(x_pairs, y_pairs):,} pairs of edges side by side (their extents overlap: "
            f"{x_pairs:,} along x, {y_pairs:,} along y), more than the {MAX_CROSSING_PAIRS:,} "
            "it may test (MAX_CROSSING_PAIRS; long edges side by side, as in a dense spiral); "
            "simplify the outline"
        )
    if x_pairs <= y_pairs:
        o, end, lo, hi, key, ranked = x_order, x_end, ylo, yhi, x_order, False
    else:
        rank = np.empty(m, dtype=np.intp)
        rank[x_order] = np.arange(m)
        o, end, lo, hi, key, ranked = y_order, y_end, xlo, xhi, rank[y_order], True
    i, j = _first_crossing(
        a[o, 0], a[o, 1], b[o, 0], b[o, 1], lo[o], hi[o], o, end, key, ranked, RTOL
    )
    if i >= 0:
        raise ShapeError(
            f"self-intersection: edge {i} ({a[i].tolist()} -> {b[i].tolist()}) "
            f"crosses edge {j} ({a[j].tolist()} -> {b[j].tolist()})"
        )


def polygon(
    vertices: ArrayLike,
    *,
    name: str = "polygon",
    start: float = 0.0,
    source: dict[str, Any] | None = None,
    notes: tuple[str, ...] = (),
) -> Shape:
    """A polygon from its vertices, validated and oriented CCW.

    Parameters
    ----------
    vertices : array_like, shape (m, 2)
        Vertices in order, either orientation. A closing vertex equal to the first is
        dropped (with a note).
    name : str
        Display name.
    start : float
        Arc length of ``s = 0`` measured from the first vertex in the *given* order.
        Clockwise input is reversed with its first vertex kept first, so the point that
        ``start`` names stays the same.

    Raises
    ------
    ShapeError
        Fewer than 3 distinct vertices, repeated consecutive vertices, non-finite
        numbers, zero area, or a self-intersecting contour.

    Examples
    --------
    >>> cw = polygon([(0, 0), (0, 1), (1, 1), (1, 0)])
    >>> cw.reoriented, cw.vertices.tolist()
    (True, [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> polygon([(0, 0), (1, 0), (2, 0)])
    Traceback (most recent call last):
    ...
    dualgrasp.errors.ShapeError: zero area: the vertices are collinear (each within 0 of one line, at most 1e-12 of the shape's 2 extent)
    """
    v = _vertex_array(vertices)
    notes = tuple(notes)
    start = _finite("start", start)
    if len(v) >= 2 and np.array_equal(v[0], v[-1]):
        v = v[:-1]
        notes += ("the closing vertex (equal to the first) was dropped",)
    distinct = np.unique(v, axis=0) if len(v) else v
    if len(distinct) < 3:
        raise ShapeError(f"a polygon needs at least 3 distinct vertices, got {len(distinct)}")
    same = np.all(v == np.roll(v, -1, axis=0), axis=1)
    if np.any(same):
        k = int(np.argmax(same))
        raise ShapeError(
            f"repeated consecutive vertices: vertex {k} and vertex {(k + 1) % len(v)} "
            f"are both {v[k].tolist()}"
        )
    scale = float(np.max(np.ptp(v, axis=0)))
    # All vertices on one line: zero area (checked before self-intersection, which a
    # degenerate polygon would also trip).
    d = v - v[0]
    far = d[np.argmax(np.hypot(d[:, 0], d[:, 1]))]
    off_line = np.abs(d[:, 0] * far[1] - d[:, 1] * far[0]) / np.hypot(far[0], far[1])
    if np.max(off_line) <= 1e-12 * scale:
        # said with the numbers: a thin shape far out (1 wide, 1e15 long) is one line to
        # this resolution, which "collinear" alone would seem to deny
        raise ShapeError(f"zero area: the vertices are collinear (each within {np.max(off_line):.3g} of one line, at most 1e-12 of the shape's {scale:.3g} extent)")  # fmt: skip
    _check_simple(v)
    area, _ = _polygon_area_centroid(v)
    if abs(area) <= 1e-12 * scale * scale:
        raise ShapeError("zero area: the contour encloses no area")
    reoriented = area < 0
    if reoriented:
        perimeter = float(np.sum(np.hypot(*(np.roll(v, -1, axis=0) - v).T)))
        v = np.vstack([v[:1], v[:0:-1]])
        start = perimeter - start
        notes += ("the vertices were clockwise and were reversed to counter-clockwise",)
    geom = _PolygonGeometry(v)
    params = {"vertices": v.tolist()}
    return Shape(
        name, "polygon", params, float(np.mod(start, geom.perimeter)), reoriented, notes,
        dict(source or {}), geom,
    )  # fmt: skip


def ellipse(
    a: float,
    b: float,
    *,
    center: ArrayLike = (0.0, 0.0),
    rotation_deg: float = 0.0,
    name: str = "ellipse",
    start: float = 0.0,
    source: dict[str, Any] | None = None,
) -> Shape:
    """An ellipse with semi-axes ``a`` (along the rotated x-axis) and ``b``.

    ``s = 0`` is the end of the ``a`` axis (parameter 0) unless ``start`` moves it.

    Examples
    --------
    >>> round(ellipse(1.0, 1.0).perimeter, 12) == round(2 * 3.141592653589793, 12)
    True
    """
    a, b = _axes(a, b)
    c = _centre(center, max(a, b))
    rot = _finite("rotation_deg", rotation_deg)
    geom = _SmoothGeometry(_EllipseCurve(a, b, c, math.radians(rot)))
    params = {"a": a, "b": b, "center": c.tolist(), "rotation_deg": rot}
    start = float(np.mod(_finite("start", start), geom.perimeter))
    return Shape(name, "ellipse", params, start, False, (), dict(source or {}), geom)


def superellipse(
    a: float,
    b: float,
    n: float = 4.0,
    *,
    center: ArrayLike = (0.0, 0.0),
    rotation_deg: float = 0.0,
    name: str = "superellipse",
    start: float = 0.0,
    source: dict[str, Any] | None = None,
) -> Shape:
    """The superellipse ``|x/a|^n + |y/b|^n = 1`` (``n >= 2`` keeps it smooth).

    Examples
    --------
    >>> sup = superellipse(1.0, 1.0, 2.0)  # n = 2 is the unit circle
    >>> round(sup.perimeter, 9) == round(2 * 3.141592653589793, 9)
    True
    """
    a, b = _axes(a, b)
    n = _finite("n", n)
    if n < 2:
        raise ShapeError(f"superellipse exponent n must be >= 2 (smooth), got {n!r}")
    if n > MAX_SUPERELLIPSE_N:
        raise ShapeError(
            f"superellipse exponent n = {n:g} is above {MAX_SUPERELLIPSE_N:g}: |cos t|^n "
            "underflows and the corners' curvature is beyond the arc-length table (use a "
            "polygon, or a smaller n)"
        )
    c = _centre(center, max(a, b))
    rot = _finite("rotation_deg", rotation_deg)
    geom = _SmoothGeometry(_SuperellipseCurve(a, b, n, c, math.radians(rot)))
    params = {"a": a, "b": b, "n": n, "center": c.tolist(), "rotation_deg": rot}
    start = float(np.mod(_finite("start", start), geom.perimeter))
    return Shape(name, "superellipse", params, start, False, (), dict(source or {}), geom)


def spline(
    points: ArrayLike,
    *,
    name: str = "spline",
    start: float = 0.0,
    source: dict[str, Any] | None = None,
) -> Shape:
    """A closed periodic cubic spline through ``points`` (either orientation).

    The same validation as :func:`polygon` applies to the control points, and the
    resulting curve is checked for self-intersection on a dense sampling.

    Examples
    --------
    >>> sp = spline([(1, 0), (0, 1), (-1, 0), (0, -1)])
    >>> sp.kind, sp.convex, len(sp.corners)
    ('spline', True, 0)
    """
    pts_shape = polygon(points, name=name)  # validates the control polygon
    pts = np.asarray(pts_shape.params["vertices"])
    notes = pts_shape.notes
    geom = _SmoothGeometry(_SplineCurve(pts))
    dense = geom.evaluate(np.linspace(0.0, geom.perimeter, 1024, endpoint=False))[0]
    try:
        _check_simple(dense)
    except ShapeError:
        raise ShapeError(
            "self-intersection: the spline through these points crosses itself"
        ) from None
    if _polygon_area_centroid(dense)[0] <= 0:
        raise ShapeError("self-intersection: the spline through these points loops backwards")
    params = {"points": pts.tolist()}
    start = float(np.mod(_finite("start", start), geom.perimeter))
    return Shape(
        name, "spline", params, start, pts_shape.reoriented, notes, dict(source or {}), geom
    )


def builtin_names() -> list[str]:
    """Names of the built-in shapes, in the order ``dualgrasp shapes`` lists them."""
    return list(BUILTIN_DESCRIPTIONS)


def builtin(name: str) -> Shape:
    """A built-in shape by name (see :func:`builtin_names`; the table is
    :data:`dualgrasp.geometry.library.BUILTIN_SPECS`).

    Examples
    --------
    >>> q = builtin("paper-quadrangle")
    >>> round(q.perimeter, 3), q.point(0.0).round(6).tolist(), q.normal(0.0).round(6).tolist()
    (19.33, [0.0, 5.0], [1.0, 0.0])
    """
    spec = BUILTIN_SPECS.get(name) if isinstance(name, str) else None
    if spec is None:
        known = ", ".join(builtin_names())
        raise ShapeError(f"unknown built-in shape {name!r} (known: {known})")
    kind, args, options = spec
    makers: dict[str, Callable[..., Shape]] = {"polygon": polygon, "ellipse": ellipse, "superellipse": superellipse, "spline": spline}  # fmt: skip
    make = makers[kind]
    return make(*args, name=name, source={"type": "builtin", "name": name}, **options)
