"""The shapes' geometry back-ends: each maps an arc length from its own origin to position,
unit tangent and curvature (polygons exactly, smooth curves through an arc-length table), and
gives its area and centroid. :class:`dualgrasp.geometry.shapes.Shape` is built on them.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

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
