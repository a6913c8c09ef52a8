"""The probability that a pair stays in force closure under contact and friction uncertainty.

Model (docs/method.md#robust-probability): each contact slides along the contour by an independent
Gaussian ``N(0, sigma^2)`` in arc length (sigma in the shape's length units); optionally mu
is uncertain, ``mu ~ N(mean, sd^2)`` clipped at 0 (theta = arctan mu). The robust probability
of a pair is ``P(the perturbed pair is in force closure)``.

- :func:`robust_probability_mc`: Monte Carlo through the closed form
  (:func:`dualgrasp.robustness.kernel.fc_verdict`), vectorised over pairs x draws, with its
  standard error ``sqrt(p (1 - p) / draws)``.
- :func:`polygon_probability`: exact on two straight edges. With both contacts kept on their
  edges the event is the convex polygon ``A s < b`` of :mod:`dualgrasp.robustness.edges`, and
  its probability is ``∫ phi(x) [Phi(hi(x)) - Phi(lo(x))] dx`` over the polygon's s1-range
  (the s2-section of a convex polygon is an interval), analytic between vertices:
  Gauss-Legendre per piece, with the difference to half the nodes as the stated error. A
  contact that leaves its edge is counted as failing, so the exact value is a lower bound
  and ``+ P(a contact leaves its edge)`` (normal tails, exact) an upper bound.
- :func:`band_probability`: the closed form ``P(|delta + sigma sqrt(2) Z| < w)`` of a band
  ``|s2 - s1 - c| < w`` (a rectangle's facing sides, a disk).

Examples
--------
>>> round(float(band_probability(0.0, 1.0, 1 / 2**0.5)), 12)  # P(|Z| < 1)
0.682689492137
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.special import ndtr

from dualgrasp.config import CONTOUR_TABLE_POINTS, GAUSS_NODES, MC_CHUNK, check_mode, check_theta
from dualgrasp.errors import InputError
from dualgrasp.geometry.shapes import Shape
from dualgrasp.robustness.kernel import fc_verdict_xy

__all__ = [
    "MuNormal",
    "Contour",
    "contour",
    "robust_probability_mc",
    "polygon_probability",
    "band_probability",
    "leave_probability",
    "gaussian_polygon_integral",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class MuNormal:
    """An uncertain friction coefficient: ``mu ~ N(mean, sd^2)``, clipped at 0.

    Examples
    --------
    >>> MuNormal(0.5, 0.0).thetas(np.random.default_rng(0), (2,)).round(6).tolist()
    [0.463648, 0.463648]
    """

    mean: float
    sd: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mean) and self.mean > 0 and math.isfinite(self.sd) and self.sd >= 0):  # fmt: skip
            raise InputError(f"mu distribution needs mean > 0 and sd >= 0, got {self.mean}, {self.sd}")  # fmt: skip

    def thetas(self, rng: np.random.Generator, size: tuple[int, ...]) -> Array:
        """Half-angles arctan(mu) of ``size`` draws."""
        mu = self.mean + self.sd * rng.standard_normal(size)
        return np.arctan(np.maximum(mu, 0.0))


@dataclass(frozen=True, eq=False)
class Contour:
    """Fast evaluation of positions and inward normals at arc lengths (the Monte Carlo's).

    Polygons are evaluated exactly, edge by edge. Smooth shapes use linear interpolation in
    a table of :data:`CONTOUR_TABLE_POINTS` points of positions and normals (the normals are
    not renormalised: the force-closure test does not need unit normals); ``error`` is the
    measured worst deviation at the table's midpoints, in length units (normals scaled by
    the shape's radius).
    """

    shape: Shape
    start: Array  # polygons: arc length (from s = 0) where each edge starts; smooth: table s
    p: Array  # polygons: edge first vertices; smooth: table positions
    n: Array  # inward normals of the edges, or of the table points
    t: Array | None  # polygons: unit tangents
    error: float

    def components(self, s: Array) -> tuple[Array, Array, Array, Array]:
        """``x, y, nx, ny`` at arc lengths ``s`` (arrays of the shape of ``s``)."""
        per = self.shape.perimeter
        u = np.mod(s, per)
        if self.t is not None:
            k = np.searchsorted(self.start, u, side="right") - 1
            f = u - self.start[k]
            x = self.p[k, 0] + f * self.t[k, 0]
            y = self.p[k, 1] + f * self.t[k, 1]
            return x, y, self.n[k, 0], self.n[k, 1]
        h = per / (len(self.start) - 1)
        w = u / h
        k = np.minimum(w.astype(np.int64), len(self.start) - 2)
        f = w - k
        out = []
        for col in (self.p[:, 0], self.p[:, 1], self.n[:, 0], self.n[:, 1]):
            lo = col[k]
            out.append(lo + f * (col[k + 1] - lo))
        return out[0], out[1], out[2], out[3]

    def evaluate(self, s: Array) -> tuple[Array, Array]:
        """Positions and (unit) inward normals at arc lengths ``s``."""
        x, y, a, b = self.components(np.asarray(s, float))
        r = np.hypot(a, b)
        return np.stack([x, y], axis=-1), np.stack([a / r, b / r], axis=-1)


def contour(shape: Shape, points: int = CONTOUR_TABLE_POINTS) -> Contour:
    """The :class:`Contour` of a shape (a table for smooth shapes).

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> c = contour(builtin("square"))
    >>> [(v.round(12) + 0.0).tolist() for v in c.components(np.array([0.5]))]
    [[-0.5], [-1.0], [0.0], [1.0]]
    >>> contour(builtin("disk")).error < 1e-8
    True
    """
    if shape.kind == "polygon":
        from dualgrasp.robustness.edges import edge_frames

        fr = edge_frames(shape.vertices)
        # edge k starts at arc length start_k - shape.start from s = 0; rotate so the table
        # is sorted from s = 0 (the edge containing s = 0 appears at both ends)
        st = np.mod(fr.start - shape.start, shape.perimeter)
        order = np.argsort(st)
        st, a, t, n = st[order], fr.a[order], fr.t[order], fr.n[order]
        if st[0] > 0:  # s = 0 lies inside the last edge: prepend it, shifted back
            st = np.concatenate([[st[-1] - shape.perimeter], st])
            a, t, n = (np.vstack([v[-1:], v]) for v in (a, t, n))
        return Contour(shape, st, a, n, t, 0.0)
    s = np.linspace(0.0, shape.perimeter, points + 1)
    p, n, _ = shape.evaluate(s)
    table = Contour(shape, s, p, n, None, 0.0)
    mid = 0.5 * (s[1:] + s[:-1])
    pt, nt = table.evaluate(mid)
    pe, ne, _ = shape.evaluate(mid)
    err = float(max(np.max(np.hypot(*(pt - pe).T)), np.max(np.hypot(*(nt - ne).T)) * shape.radius))  # fmt: skip
    return Contour(shape, s, p, n, None, err)


def robust_probability_mc(
    shape: Shape | Contour,
    s1: ArrayLike,
    s2: ArrayLike,
    theta: float,
    sigma: float,
    draws: int,
    rng: np.random.Generator,
    *,
    mu: MuNormal | None = None,
    mode: str = "any",
    chunk: int = MC_CHUNK,
    common: bool = False,
) -> tuple[Array, Array]:
    """Monte Carlo robust probability and its standard error for pairs (s1, s2).

    Parameters
    ----------
    shape : Shape or Contour
    s1, s2 : array_like (M,)
        Nominal arc lengths.
    theta : float
        Nominal half-angle (radians); ignored when ``mu`` is given.
    sigma : float
        Standard deviation of each contact's slide along the contour (length units, >= 0).
    draws : int
        Draws per pair.
    rng : numpy Generator
    mu : MuNormal, optional
        Uncertain friction (one mu per draw, shared by both contacts).
    common : bool
        Use the same draws for every pair (common random numbers: differences between
        pairs are estimated with less noise; each pair's estimate is unchanged in law).

    Returns
    -------
    p, se : ndarray (M,)

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> p, se = robust_probability_mc(builtin("rectangle"), [2.0], [8.0], np.radians(45), 0.0,
    ...                               10, np.random.default_rng(0))
    >>> p.tolist(), se.tolist()
    ([1.0], [0.0])
    """
    c = shape if isinstance(shape, Contour) else contour(shape)
    th = check_theta(theta)
    mode = check_mode(mode)
    if not (math.isfinite(sigma) and sigma >= 0):
        raise InputError(f"sigma must be a finite number >= 0, got {sigma!r}")
    if draws < 1:
        raise InputError(f"draws must be >= 1, got {draws!r}")
    a1 = np.atleast_1d(np.asarray(s1, float))
    a2 = np.atleast_1d(np.asarray(s2, float))
    M = len(a1)
    hits = np.zeros(M)
    rows = max(1, int(chunk) // int(draws))
    if common:
        z1, z2 = rng.standard_normal((1, draws)), rng.standard_normal((1, draws))
        th_c: Any = th if mu is None else mu.thetas(rng, (1, draws))
    for lo in range(0, M, rows):
        hi = min(M, lo + rows)
        shp = (hi - lo, int(draws))
        if common:
            u1, u2, th_d = a1[lo:hi, None] + sigma * z1, a2[lo:hi, None] + sigma * z2, th_c
        else:
            u1 = a1[lo:hi, None] + sigma * rng.standard_normal(shp)
            u2 = a2[lo:hi, None] + sigma * rng.standard_normal(shp)
            th_d = th if mu is None else mu.thetas(rng, shp)
        x1, y1, a1_, b1_ = c.components(u1)
        x2, y2, a2_, b2_ = c.components(u2)
        hits[lo:hi] = fc_verdict_xy(x1, y1, a1_, b1_, x2, y2, a2_, b2_, th_d, mode).sum(axis=1)
    p = hits / draws
    return p, np.sqrt(p * (1.0 - p) / draws)


def band_probability(delta: ArrayLike, width: ArrayLike, sigma: float) -> Array:
    """``P(|delta + sigma (Z2 - Z1)| < width)``: a band ``|s2 - s1 - c| < width`` whose
    nominal offset is ``delta`` (docs/method.md#robustness-checks).

    Examples
    --------
    >>> band_probability([0.0, 10.0], 1.0, 0.01).round(12).tolist()
    [1.0, 0.0]
    """
    s = sigma * math.sqrt(2.0)
    d = np.asarray(delta, float)
    w = np.asarray(width, float)
    if s == 0:
        return np.asarray(np.abs(d) < w, float)
    return np.asarray(ndtr((w - d) / s) - ndtr((-w - d) / s), float)


def leave_probability(x: ArrayLike, L: ArrayLike, sigma: float) -> Array:
    """``P(x + sigma Z not in [0, L])``: a contact at ``x`` on an edge of length ``L`` leaves it."""
    x = np.asarray(x, float)
    L = np.asarray(L, float)
    if sigma == 0:
        return np.zeros(np.broadcast(x, L).shape)
    return np.asarray(1.0 - (ndtr((L - x) / sigma) - ndtr(-x / sigma)), float)


def _section(A: Array, b: Array, x: Array) -> tuple[Array, Array]:
    """s2-interval [lo, hi] of the polygon ``A s <= b`` at s1 = x (empty: lo >= hi)."""
    lo = np.full(x.shape, -np.inf)
    hi = np.full(x.shape, np.inf)
    for (a1, a2), bk in zip(A, b, strict=True):
        rhs = bk - a1 * x
        if a2 > 0:
            hi = np.minimum(hi, rhs / a2)
        elif a2 < 0:
            lo = np.maximum(lo, rhs / a2)
        else:
            bad = rhs < 0
            hi = np.where(bad, -np.inf, hi)
    return lo, hi


def gaussian_polygon_integral(
    A: Array, b: Array, vertices: Array, c: Array, sigma: float, nodes: int = GAUSS_NODES
) -> tuple[float, float]:
    """``P(c + sigma Z in polygon)`` for a 2-D standard normal Z, and its quadrature error.

    Parameters
    ----------
    A, b : the polygon ``A s <= b``; vertices : its vertices (for the pieces); c : (2,)

    Examples
    --------
    The square [-1, 1]^2 about the origin with sigma = 1: (Phi(1) - Phi(-1))^2:

    >>> A = np.array([[-1.0, 0], [1, 0], [0, -1], [0, 1]]); b = np.ones(4)
    >>> V = np.array([[-1.0, -1], [1, -1], [1, 1], [-1, 1]])
    >>> p, err = gaussian_polygon_integral(A, b, V, np.zeros(2), 1.0)
    >>> round(p, 12), round(0.682689492137086**2, 12), bool(err < 1e-13)
    (0.466064942674, 0.466064942674, True)
    """
    if len(vertices) < 3:
        return 0.0, 0.0
    if sigma == 0:
        return float(np.all(A @ c < b)), 0.0
    xs = np.unique(np.asarray(vertices)[:, 0])

    def quad(k: int) -> float:
        t, w = np.polynomial.legendre.leggauss(k)
        total = 0.0
        for x0, x1 in zip(xs[:-1], xs[1:], strict=True):
            if x1 - x0 <= 0:
                continue
            x = 0.5 * (x1 - x0) * t + 0.5 * (x1 + x0)
            lo, hi = _section(A, b, x)
            hi = np.maximum(hi, lo)
            g = np.exp(-0.5 * ((x - c[0]) / sigma) ** 2) / (sigma * math.sqrt(2 * math.pi))
            f = g * (ndtr((hi - c[1]) / sigma) - ndtr((lo - c[1]) / sigma))
            total += 0.5 * (x1 - x0) * float(np.dot(w, f))
        return float(total)

    full, half = quad(nodes), quad(max(2, nodes // 2))
    return full, abs(full - half)


@dataclass(frozen=True)
class ExactProbability:
    """Exact robust probability of one pair on two edges: ``lower <= P <= upper``.

    ``lower`` is the probability of staying in force closure on the two edges (a Gaussian
    integral over the convex polygon, to ``quadrature_error``); ``upper`` adds the
    probability that a contact leaves its edge (where the polygon model no longer applies).
    """

    lower: float
    upper: float
    quadrature_error: float
    vertices: Array

    @property
    def value(self) -> float:
        return self.lower


def polygon_probability(
    shape: Shape, s1: float, s2: float, theta: float, sigma: float, mode: str = "any"
) -> ExactProbability:
    """Exact robust probability of a pair on a polygon (docs/method.md#robust-probability).

    Examples
    --------
    Facing long sides of the 4 x 2 rectangle at 45 degrees, fingers across the middle: the
    band |s1 + s2 - 10| < 2 (in arc length) with sigma = 0.2 gives the closed form
    Phi(2 / (0.2 sqrt 2)) - Phi(-2 / (0.2 sqrt 2)):

    >>> from dualgrasp.geometry.shapes import builtin
    >>> e = polygon_probability(builtin("rectangle"), 2.0, 8.0, np.radians(45), 0.2)
    >>> bool(abs(e.lower - float(band_probability(0.0, 2.0, 0.2))) < 1e-9)
    True
    """
    from dualgrasp.robustness.edges import edge_frames, polygon_vertices
    from dualgrasp.robustness.regions import pair_polygons

    fc, A, b, c, e1, e2 = pair_polygons(shape, [s1], [s2], theta, mode)
    fr = edge_frames(shape.vertices)
    V = polygon_vertices(A[0], b[0])
    if not fc[0] and sigma == 0:
        return ExactProbability(0.0, 0.0, 0.0, V)
    p, err = gaussian_polygon_integral(A[0], b[0], V, c[0], sigma)
    leave = float(leave_probability(c[0, 0], fr.L[e1[0]], sigma)) + float(
        leave_probability(c[0, 1], fr.L[e2[0]], sigma)
    )
    return ExactProbability(p, min(1.0, p + leave), err, V)
