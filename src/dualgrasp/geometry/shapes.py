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
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel
from dualgrasp.config import CORNER_WRAP_RTOL as _WRAP_RTOL
from dualgrasp.config import (
    MAX_AXIS_RATIO,
    MAX_COORDINATE,
    MAX_CROSSING_PAIRS,
    MAX_SUPERELLIPSE_N,
    MAX_VERTICES,
    MIN_EXTENT,
)
from dualgrasp.config import SHAPE_RESOLVABLE as _RESOLVABLE
from dualgrasp.errors import InputError, ShapeError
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

# Gauss-Legendre nodes for arc-length quadrature of smooth curves.
_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)
_TABLE_SIZE = 2048  # knots of the cumulative arc-length table of smooth curves


def _rot90(v: Array) -> Array:
    """Rotate vectors by +90 degrees: the inward normal of a CCW tangent."""
    # "+ 0.0" turns -0.0 into 0.0 so printed normals read as users expect.
    return np.stack([-v[..., 1], v[..., 0]], axis=-1) + 0.0


# --------------------------------------------------------------------------------------
# Geometry back-ends: each maps a raw arc length u in [0, perimeter) measured from its own
# origin (first vertex, or parameter 0) to position, unit tangent and curvature.
# --------------------------------------------------------------------------------------


class _PolygonGeometry:
    def __init__(self, vertices: Array) -> None:
        self.vertices = vertices
        edges = np.roll(vertices, -1, axis=0) - vertices
        self.lengths = np.hypot(edges[:, 0], edges[:, 1])
        self.tangents = edges / self.lengths[:, None]
        self.cum = np.concatenate([[0.0], np.cumsum(self.lengths)])
        self.perimeter = float(self.cum[-1])

    def edge_of(self, u: Array) -> NDArray[np.intp]:
        k = np.searchsorted(self.cum, u, side="right") - 1
        return np.clip(k, 0, len(self.lengths) - 1)

    def evaluate(self, u: Array) -> tuple[Array, Array, Array]:
        k = self.edge_of(u)
        local = (u - self.cum[k])[..., None]
        pos = self.vertices[k] + local * self.tangents[k]
        return pos, self.tangents[k], np.zeros(np.shape(u))

    def corner_u(self) -> Array:
        t_in = np.roll(self.tangents, 1, axis=0)  # edge arriving at vertex k
        cross = t_in[:, 0] * self.tangents[:, 1] - t_in[:, 1] * self.tangents[:, 0]
        dot = np.sum(t_in * self.tangents, axis=1)
        turn = np.arctan2(cross, dot)
        return self.cum[:-1][np.abs(turn) > 1e-12]


class _SmoothGeometry:
    """A regular closed parametric curve r(t), t in [0, 2*pi), with an arc-length table."""

    def __init__(self, curve: _Curve) -> None:
        self.curve = curve
        knots = np.linspace(0.0, 2.0 * math.pi, _TABLE_SIZE + 1)
        self.knots = knots
        seg = self._integrate(knots[:-1], knots[1:])
        self.cum = np.concatenate([[0.0], np.cumsum(seg)])
        self.perimeter = float(self.cum[-1])

    def _integrate(self, a: Array, b: Array) -> Array:
        half = 0.5 * (b - a)
        mid = 0.5 * (b + a)
        t = mid[..., None] + half[..., None] * _GL_X
        return half * np.sum(self.curve.speed(t) * _GL_W, axis=-1)

    def param_of(self, u: Array) -> Array:
        """Invert the arc length: t(u) by table look-up then Newton steps."""
        k = np.clip(np.searchsorted(self.cum, u, side="right") - 1, 0, _TABLE_SIZE - 1)
        t0 = self.knots[k]
        frac = (u - self.cum[k]) / (self.cum[k + 1] - self.cum[k])
        t = t0 + frac * (self.knots[k + 1] - t0)
        for _ in range(4):
            err = self.cum[k] + self._integrate(t0, t) - u
            t = t - err / self.curve.speed(t)
        return t

    def evaluate(self, u: Array) -> tuple[Array, Array, Array]:
        t = self.param_of(u)
        return self.curve.position(t), self.curve.unit_tangent(t), self.curve.curvature(t)

    def corner_u(self) -> Array:
        return np.empty(0)


class _Curve:
    """Interface of a smooth parametric closed curve, t in [0, 2*pi)."""

    def position(self, t: Array) -> Array:
        raise NotImplementedError

    def speed(self, t: Array) -> Array:
        raise NotImplementedError

    def unit_tangent(self, t: Array) -> Array:
        raise NotImplementedError

    def curvature(self, t: Array) -> Array:
        raise NotImplementedError


class _EllipseCurve(_Curve):
    # r(t) = c + Rot(phi) (a cos t, b sin t)
    def __init__(self, a: float, b: float, center: Array, rotation: float) -> None:
        self.a, self.b, self.center = a, b, center
        self.c, self.s = math.cos(rotation), math.sin(rotation)

    def _rot(self, x: Array, y: Array) -> Array:
        return np.stack([self.c * x - self.s * y, self.s * x + self.c * y], axis=-1)

    def position(self, t: Array) -> Array:
        return self.center + self._rot(self.a * np.cos(t), self.b * np.sin(t))

    def speed(self, t: Array) -> Array:
        return np.hypot(self.a * np.sin(t), self.b * np.cos(t))

    def unit_tangent(self, t: Array) -> Array:
        d = self._rot(-self.a * np.sin(t), self.b * np.cos(t))
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def curvature(self, t: Array) -> Array:
        return self.a * self.b / self.speed(t) ** 3


class _SuperellipseCurve(_Curve):
    """|x/a|^n + |y/b|^n = 1 in polar form r(t) (t the polar angle: a regular parameter).

    Position and arc length come from the polar form; the normal and curvature from the
    implicit function F = |x/a|^n + |y/b|^n, which is exact and C2 for n >= 2.
    """

    def __init__(self, a: float, b: float, n: float, center: Array, rotation: float) -> None:
        self.a, self.b, self.n, self.center = a, b, n, center
        self.c, self.s = math.cos(rotation), math.sin(rotation)

    def _rot(self, v: Array) -> Array:
        x, y = v[..., 0], v[..., 1]
        return np.stack([self.c * x - self.s * y, self.s * x + self.c * y], axis=-1)

    def _radius(self, t: Array) -> tuple[Array, Array]:
        # r = g^(-1/n), g = |cos t / a|^n + |sin t / b|^n, computed with m = max(|cos t / a|,
        # |sin t / b|) factored out (g = m^n h, h in [1, 2]): the same value without g's
        # overflow or underflow (|x|^n for n = 100 and x = 1e3 or 1e-3).
        n = self.n
        ca, sb = np.cos(t) / self.a, np.sin(t) / self.b
        m = np.maximum(np.abs(ca), np.abs(sb))
        u, v = np.abs(ca) / m, np.abs(sb) / m  # in [0, 1], one of them 1
        h = u**n + v**n
        # dg / m^n, with dg = n (|ca|^(n-1) sign(ca) (-sin t / a) + |sb|^(n-1) sign(sb) cos t / b)
        dgs = (
            n
            * (
                u ** (n - 1) * np.sign(ca) * (-np.sin(t) / self.a)
                + v ** (n - 1) * np.sign(sb) * (np.cos(t) / self.b)
            )
            / m
        )
        r = 1.0 / (m * h ** (1.0 / n))
        dr = -(1.0 / n) * h ** (-1.0 / n - 1.0) * dgs / m
        return r, dr

    def _local(self, t: Array) -> Array:
        r, _ = self._radius(t)
        return np.stack([r * np.cos(t), r * np.sin(t)], axis=-1)

    def position(self, t: Array) -> Array:
        return self.center + self._rot(self._local(t))

    def speed(self, t: Array) -> Array:
        r, dr = self._radius(t)
        return np.hypot(r, dr)

    def _gradient(self, t: Array) -> tuple[Array, Array, Array, Array]:
        n = self.n
        p = self._local(t)
        xa, yb = p[..., 0] / self.a, p[..., 1] / self.b
        fx = n / self.a * np.abs(xa) ** (n - 1) * np.sign(xa)
        fy = n / self.b * np.abs(yb) ** (n - 1) * np.sign(yb)
        fxx = n * (n - 1) / self.a**2 * np.abs(xa) ** (n - 2)
        fyy = n * (n - 1) / self.b**2 * np.abs(yb) ** (n - 2)
        return fx, fy, fxx, fyy

    def unit_tangent(self, t: Array) -> Array:
        fx, fy, _, _ = self._gradient(t)
        # grad F points outward; the CCW tangent is the outward normal rotated by +90.
        d = np.stack([-fy, fx], axis=-1)
        return self._rot(d / np.linalg.norm(d, axis=-1, keepdims=True))

    def curvature(self, t: Array) -> Array:
        fx, fy, fxx, fyy = self._gradient(t)
        return (fxx * fy**2 + fyy * fx**2) / np.hypot(fx, fy) ** 3


class _SplineCurve(_Curve):
    """Closed periodic cubic spline through points, parametrised on [0, 2*pi)."""

    def __init__(self, points: Array) -> None:
        from scipy.interpolate import CubicSpline

        closed = np.vstack([points, points[:1]])
        chord = np.hypot(*np.diff(closed, axis=0).T)
        knots = np.concatenate([[0.0], np.cumsum(chord)])
        knots *= 2.0 * math.pi / knots[-1]
        self.spline = CubicSpline(knots, closed, bc_type="periodic", axis=0)
        self.d1 = self.spline.derivative(1)
        self.d2 = self.spline.derivative(2)

    def position(self, t: Array) -> Array:
        return self.spline(np.mod(t, 2.0 * math.pi))

    def speed(self, t: Array) -> Array:
        d = self.d1(np.mod(t, 2.0 * math.pi))
        return np.hypot(d[..., 0], d[..., 1])

    def unit_tangent(self, t: Array) -> Array:
        d = self.d1(np.mod(t, 2.0 * math.pi))
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def curvature(self, t: Array) -> Array:
        tm = np.mod(t, 2.0 * math.pi)
        d1, d2 = self.d1(tm), self.d2(tm)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        return cross / np.hypot(d1[..., 0], d1[..., 1]) ** 3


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


def _polygon_area_centroid(v: Array) -> tuple[float, Array]:
    # Shoelace formula about the first vertex (reduces cancellation far from the origin).
    o = v[0]
    x, y = (v - o).T
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * float(np.sum(cross))
    if area == 0.0:
        return 0.0, np.mean(v, axis=0)
    cx = np.sum((x + xn) * cross) / (6.0 * area)
    cy = np.sum((y + yn) * cross) / (6.0 * area)
    return area, np.array([cx, cy]) + o


def _smooth_area_centroid(geom: _SmoothGeometry) -> tuple[float, Array]:
    # Green's theorem with Gauss-Legendre in arc length: A = 1/2 oint (x dy - y dx).
    m = 4096
    edges = np.linspace(0.0, geom.perimeter, m + 1)
    half = 0.5 * (edges[1:] - edges[:-1])
    u = (0.5 * (edges[1:] + edges[:-1]))[:, None] + half[:, None] * _GL_X
    p, t, _ = geom.evaluate(u.ravel())
    w = (half[:, None] * _GL_W).ravel()
    o = p[0]
    x, y = (p - o).T
    tx, ty = t.T
    area = 0.5 * float(np.sum(w * (x * ty - y * tx)))
    cx = float(np.sum(w * x * x * ty)) / (2.0 * area)
    cy = float(-np.sum(w * y * y * tx)) / (2.0 * area)
    return area, np.array([cx, cy]) + o


# --------------------------------------------------------------------------------------
# Constructors with validation
# --------------------------------------------------------------------------------------


def _finite(name: str, value: Any) -> float:
    if isinstance(value, bool | np.bool_):
        raise ShapeError(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ShapeError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ShapeError(f"{name} must be finite, got {value!r}")
    return x


def _positive(name: str, value: Any) -> float:
    x = _finite(name, value)
    if x <= 0:
        raise ShapeError(f"{name} must be positive, got {value!r}")
    return x


def _length(name: str, value: Any) -> float:
    """A positive length within [MIN_EXTENT, MAX_COORDINATE] (config: overflow bounds)."""
    x = _positive(name, value)
    if not MIN_EXTENT <= x <= MAX_COORDINATE:
        raise ShapeError(
            f"{name} = {x:g} is outside [{MIN_EXTENT:g}, {MAX_COORDINATE:g}]: products of "
            "lengths would overflow, or contacts be coincident at y_R = 5; rescale the shape "
            "(another unit)"
        )
    return x


def _axes(a: Any, b: Any) -> tuple[float, float]:
    """Semi-axes within the length bounds and MAX_AXIS_RATIO of each other."""
    a, b = _length("a", a), _length("b", b)
    if max(a, b) / min(a, b) > MAX_AXIS_RATIO:
        raise ShapeError(
            f"axes a = {a:g} and b = {b:g} differ by more than a factor {MAX_AXIS_RATIO:g}: "
            "the arc-length table cannot resolve so elongated a curve (use a polygon)"
        )
    return a, b


def check_magnitude(v: Array, what: str) -> None:
    """Refuse coordinates whose squares or products would overflow, or a vanishing extent.

    Examples
    --------
    >>> check_magnitude(np.array([[0.0, 0.0], [1e60, 1.0]]), "vertices")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.ShapeError: vertices: vertex 1 ([1e+60, 1.0]) has a coordinate beyond 1e+50 in magnitude: lengths and areas would overflow; rescale the shape (another unit)
    """
    big = float(np.max(np.abs(v))) if v.size else 0.0
    if big > MAX_COORDINATE:
        k = int(np.argmax(np.max(np.abs(v), axis=1)))
        raise ShapeError(
            f"{what}: vertex {k} ({v[k].tolist()}) has a coordinate beyond {MAX_COORDINATE:g} "
            "in magnitude: lengths and areas would overflow; rescale the shape (another unit)"
        )
    extent = float(np.max(np.ptp(v, axis=0))) if len(v) else 0.0
    if 0.0 < extent < MIN_EXTENT:
        raise ShapeError(
            f"{what}: the shape is {extent:g} across, below {MIN_EXTENT:g}: the dual "
            "construction places R at y_R = 5, where such contacts are coincident; rescale "
            "the shape (another unit)"
        )
    if 0.0 < extent < _RESOLVABLE * big:
        raise ShapeError(
            f"{what}: the shape is {extent:g} across but {big:g} from the origin: its points "
            "differ only in their last digits; move the origin near the shape"
        )


def _point2(name: str, value: Any) -> Array:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ShapeError(f"{name} must be a pair of numbers [x, y]") from None
    if arr.shape != (2,):
        raise ShapeError(f"{name} must be a pair of numbers [x, y]")
    if not np.all(np.isfinite(arr)):
        raise ShapeError(f"{name} has a non-finite number")
    return arr


def _centre(value: Any, size: float) -> Array:
    """A centre point within the coordinate bound, not so far that the shape is rounding noise."""
    c = _point2("center", value)
    far = float(np.max(np.abs(c)))
    if far > MAX_COORDINATE:
        raise ShapeError(
            f"center {c.tolist()} is beyond {MAX_COORDINATE:g} in magnitude: coordinates "
            "would overflow; rescale the shape (another unit)"
        )
    if far > size / _RESOLVABLE:
        raise ShapeError(
            f"center {c.tolist()} is more than {1 / _RESOLVABLE:g} times the shape's size "
            f"({size:g}) from the origin: its points would be rounding noise; move the origin"
        )
    return c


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
    dualgrasp.errors.ShapeError: zero area: the vertices are collinear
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
        raise ShapeError("zero area: the vertices are collinear")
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


# --------------------------------------------------------------------------------------
# The built-in library
# --------------------------------------------------------------------------------------


def _star_vertices(points: int, outer: float, inner: float) -> list[tuple[float, float]]:
    out = []
    for k in range(2 * points):
        r = outer if k % 2 == 0 else inner
        a = math.pi / 2 + k * math.pi / points
        out.append((r * math.cos(a), r * math.sin(a)))
    return out


def comb_vertices(
    teeth: int, tooth: float, gap: float, base: float, depth: float
) -> list[tuple[float, float]]:
    """CCW vertices of a comb: a base strip of height ``base`` with ``teeth`` teeth of width
    ``tooth`` and height ``depth`` above it, ``gap`` apart (the notches between them).

    Examples
    --------
    >>> comb_vertices(2, 1.0, 1.0, 1.0, 2.0)
    [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (2.0, 3.0), (2.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)]
    """
    width = teeth * tooth + (teeth - 1) * gap
    v: list[tuple[float, float]] = [(0.0, 0.0), (float(width), 0.0)]
    for i in range(teeth - 1, -1, -1):
        xl = i * (tooth + gap)
        v += [(xl + tooth, base + depth), (float(xl), base + depth)]
        if i > 0:
            v += [(float(xl), base), (xl - gap, base)]
    return v


def _regular(k: int, r: float) -> list[tuple[float, float]]:
    return [
        (r * math.cos(2 * math.pi * i / k), r * math.sin(2 * math.pi * i / k)) for i in range(k)
    ]


BUILTIN_DESCRIPTIONS: dict[str, str] = {
    "paper-quadrangle": "the paper's Fig. 7 object reconstructed (docs/method.md#paper-simulation); s = 0 is R",
    "square": "square of side 2 centred on the origin",
    "rectangle": "4 x 2 rectangle centred on the origin",
    "triangle": "equilateral triangle, circumradius 2",
    "hexagon": "regular hexagon, circumradius 2",
    "ellipse": "ellipse with semi-axes 3 and 2",
    "disk": "circle of radius 1",
    "superellipse": "superellipse |x/2|^4 + |y/1.5|^4 = 1",
    "blob": "closed periodic spline through 7 points (smooth, non-convex)",
    "L-shape": "L-shaped hexagon (0,0) (2,0) (2,1) (1,1) (1,2) (0,2) (non-convex)",
    "star": "five-pointed star, radii 3 and 1.2 (non-convex)",
    "comb": "comb with three teeth and two notches (non-convex)",
}


def builtin_names() -> list[str]:
    """Names of the built-in shapes, in the order ``dualgrasp shapes`` lists them."""
    return list(BUILTIN_DESCRIPTIONS)


def builtin(name: str) -> Shape:
    """A built-in shape by name (see :func:`builtin_names`).

    Examples
    --------
    >>> q = builtin("paper-quadrangle")
    >>> round(q.perimeter, 3), q.point(0.0).round(6).tolist(), q.normal(0.0).round(6).tolist()
    (19.33, [0.0, 5.0], [1.0, 0.0])
    """
    src = {"type": "builtin", "name": name}
    if name == "paper-quadrangle":
        # docs/method.md#paper-simulation: reconstructed from the paper's numbers; R = (0, 5), normal +x.
        v = [(0.0, 6.8707), (0.0, 3.3166), (4.2417, 2.5158), (6.0722, 7.5428)]
        return polygon(v, name=name, start=1.8707, source=src)
    if name == "square":
        return polygon([(-1, -1), (1, -1), (1, 1), (-1, 1)], name=name, source=src)
    if name == "rectangle":
        return polygon([(-2, -1), (2, -1), (2, 1), (-2, 1)], name=name, source=src)
    if name == "triangle":
        return polygon(_regular(3, 2.0), name=name, source=src)
    if name == "hexagon":
        return polygon(_regular(6, 2.0), name=name, source=src)
    if name == "ellipse":
        return ellipse(3.0, 2.0, name=name, source=src)
    if name == "disk":
        return ellipse(1.0, 1.0, name=name, source=src)
    if name == "superellipse":
        return superellipse(2.0, 1.5, 4.0, name=name, source=src)
    if name == "blob":
        pts = [
            (2.0, 0.0),
            (1.2, 1.3),
            (0.0, 0.9),
            (-1.3, 1.6),
            (-2.0, 0.0),
            (-1.0, -1.5),
            (1.0, -1.4),
        ]
        return spline(pts, name=name, source=src)
    if name == "L-shape":
        return polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)], name=name, source=src)
    if name == "star":
        return polygon(_star_vertices(5, 3.0, 1.2), name=name, source=src)
    if name == "comb":
        return polygon(comb_vertices(3, 1.0, 1.0, 1.0, 2.0), name=name, source=src)
    known = ", ".join(builtin_names())
    raise ShapeError(f"unknown built-in shape {name!r} (known: {known})")
