"""Contact regions and robust probabilities against hand-derived closed forms (issue 18).

The cases are those of verification/README.md ("Robustness: hand-derived cases"):

- the 4 x 2 rectangle's facing long sides: force-closure set = the band
  ``|x2 - x1| < H tan(theta)`` (H = 2) cut by the edge box, so the centred regions are
  ``r = (H tan(theta) - |x2 - x1|) / 2`` (capped by the edge ends) and the robust
  probability is ``Phi((w - D)/(sigma sqrt 2)) - Phi((-w - D)/(sigma sqrt 2))``;
- a disk of radius R: the band ``|s2 - s1 - pi R| < 2 theta R``, antipodal regions
  ``r = theta R``;
- the square's bottom and right edges at 60 degrees: the quadrilateral with vertices
  (0, 2/sqrt 3), (2, 0), (2 - 2/sqrt 3, 2), (0, 2) in edge-local coordinates.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import dblquad
from scipy.special import ndtr

from dualgrasp.closure.closed_form import nguyen_margins
from dualgrasp.geometry.shapes import builtin, ellipse, polygon
from dualgrasp.robustness.edges import edge_frames, halfplanes, polygon_vertices
from dualgrasp.robustness.kernel import fc_verdict
from dualgrasp.robustness.probability import (
    MuNormal,
    band_probability,
    polygon_probability,
    robust_probability_mc,
)
from dualgrasp.robustness.regions import map_regions, polygon_regions

RECT = builtin("rectangle")  # (-2,-1) (2,-1) (2,1) (-2,1); s = 0 at (-2, -1)
H = 2.0


def _rect_pair(x1: float, x2: float) -> tuple[float, float]:
    """Arc lengths of (x1, -1) on the bottom side and (x2, 1) on the top side."""
    return x1 + 2.0, 6.0 + (2.0 - x2)


def _sorted(points) -> np.ndarray:
    P = np.asarray(points, float)
    return P[np.lexsort((np.round(P[:, 1], 9), np.round(P[:, 0], 9)))]


# ---- the kernel --------------------------------------------------------------------


@pytest.mark.parametrize("theta", [0.05, 0.5, 1.2])
@pytest.mark.parametrize("mode", ["any", "squeeze", "spread"])
def test_kernel_equals_the_sign_of_the_nguyen_margin(theta: float, mode: str) -> None:
    rng = np.random.default_rng(3)
    M = 200_000
    p1, p2 = rng.normal(size=(M, 2)), rng.normal(size=(M, 2))
    a, b = rng.uniform(0, 2 * np.pi, (2, M))
    n1 = np.stack([np.cos(a), np.sin(a)], 1)
    n2 = np.stack([np.cos(b), np.sin(b)], 1)
    m = nguyen_margins(p1, n1, p2, n2, theta).mode_margin(mode)
    v = fc_verdict(p1, n1, p2, n2, theta, mode)
    assert v.sum() > 20  # both outcomes occur (0.005% of random pairs close at 0.05 rad)
    np.testing.assert_array_equal(v, m > 0)


# ---- the rectangle's facing sides --------------------------------------------------


@pytest.mark.parametrize("deg", [20.0, 30.0, 45.0])
def test_rectangle_fc_polygon_has_the_band_vertices(deg: float) -> None:
    w = H * math.tan(math.radians(deg))
    A, b = halfplanes(edge_frames(RECT.vertices), 0, 2, math.radians(deg), "squeeze")
    V = polygon_vertices(A, b)
    # |4 - s1 - t2| < w in the box [0, 4]^2 (t2 = arc length along the top side)
    expected = [(0, 4 - w), (4 - w, 0), (4, 0), (4, w), (w, 4), (0, 4)]
    np.testing.assert_allclose(_sorted(V), _sorted(expected), atol=1e-12)


@pytest.mark.parametrize(("x1", "x2", "deg"), [(0.0, 0.0, 30.0), (0.3, -0.2, 30.0), (-0.5, -0.1, 45.0), (1.5, 1.6, 40.0)])  # fmt: skip
def test_rectangle_regions_are_the_band_half_width(x1: float, x2: float, deg: float) -> None:
    th = math.radians(deg)
    s1, s2 = _rect_pair(x1, x2)
    reg = polygon_regions(RECT, [s1], [s2], th)
    band = (H * math.tan(th) - abs(x2 - x1)) / 2
    caps = min(x1 + 2, 2 - x1, x2 + 2, 2 - x2)  # the edge ends
    assert reg.radius[0] == pytest.approx(min(band, caps), abs=1e-9)
    # the product optimum: r1 + r2 <= H tan(theta) - |x2 - x1| with the caps; without a
    # binding cap the hyperbola touches the line at r1 = r2
    if band <= caps:
        assert reg.r1[0] == pytest.approx(band, abs=1e-9)
        assert reg.r2[0] == pytest.approx(band, abs=1e-9)
        assert reg.area[0] == pytest.approx(4 * band * band, abs=1e-9)


def test_rectangle_region_capped_by_a_corner_gives_the_product_optimum_off_diagonal() -> None:
    # x1 = 1.8 (0.2 from the corner), x2 = 1.8, theta = 45: band half-sum 2 (r1 + r2 <= 2),
    # caps r1 <= 0.2, r2 <= 0.2 -> r = 0.2 and the product optimum (0.2, 0.2)
    s1, s2 = _rect_pair(1.8, 1.8)
    reg = polygon_regions(RECT, [s1], [s2], math.radians(45))
    assert reg.radius[0] == pytest.approx(0.2, abs=1e-9)
    assert (reg.r1[0], reg.r2[0]) == pytest.approx((0.2, 0.2), abs=1e-9)
    # near a corner on one finger only: x1 = 1.8, x2 = 0.5, |dx| = 1.3, so r1 + r2 <= 0.7
    # with caps r1 <= 0.2, r2 <= 1.5: the hyperbola's tangency (0.35, 0.35) breaks the cap,
    # the optimum is the vertex (0.2, 0.5); the symmetric radius is min(0.35, 0.2)
    s1, s2 = _rect_pair(1.8, 0.5)
    reg = polygon_regions(RECT, [s1], [s2], math.radians(45))
    assert reg.radius[0] == pytest.approx(0.2, abs=1e-9)
    assert (reg.r1[0], reg.r2[0]) == pytest.approx((0.2, 0.5), abs=1e-9)


@pytest.mark.parametrize(("x1", "x2", "deg", "sigma"), [(0.0, 0.0, 30.0, 0.1), (0.3, -0.2, 30.0, 0.15), (0.0, 0.5, 20.0, 0.2)])  # fmt: skip
def test_rectangle_robust_probability_closed_form(x1: float, x2: float, deg: float, sigma: float) -> None:  # fmt: skip
    th = math.radians(deg)
    s1, s2 = _rect_pair(x1, x2)
    exact = float(band_probability(x2 - x1, H * math.tan(th), sigma))
    ex = polygon_probability(RECT, s1, s2, th, sigma)
    # every contact is >= 7.5 sigma from its edge's ends: leaving is below 1e-13
    assert ex.upper - ex.lower < 1e-12
    assert ex.lower == pytest.approx(exact, abs=1e-9)
    assert ex.quadrature_error < 1e-10
    p, se = robust_probability_mc(RECT, [s1], [s2], th, sigma, 200_000, np.random.default_rng(1))
    assert abs(p[0] - exact) <= 3 * max(se[0], 1e-6)


def test_rectangle_robust_probability_with_uncertain_mu() -> None:
    """mu ~ N(0.5, 0.08^2): P = E_mu[band probability with w = H mu] (Gauss-Hermite)."""
    s1, s2 = _rect_pair(0.5, -0.4)
    mu = MuNormal(0.5, 0.08)
    z, wts = np.polynomial.hermite_e.hermegauss(80)
    exact = float(np.sum(wts * band_probability(-0.9, H * (0.5 + 0.08 * z), 0.1)) / np.sqrt(2 * np.pi))  # fmt: skip
    p, se = robust_probability_mc(RECT, [s1], [s2], 0.3, 0.1, 200_000, np.random.default_rng(2), mu=mu)  # fmt: skip
    assert 0.2 < exact < 0.95
    assert abs(p[0] - exact) <= 3 * se[0]


# ---- the disk ----------------------------------------------------------------------


@pytest.mark.parametrize("deg", [15.0, 30.0, 45.0])
def test_disk_regions_from_the_cone_angle_within_the_map_bound(deg: float) -> None:
    R = 1.5
    disk = ellipse(R, R)
    th = math.radians(deg)
    n = 240
    m = map_regions(disk, th, n)
    h = disk.perimeter / n
    i = np.array([0, 0, 10, 30])
    j = np.array([120, 110, 125, 140])
    reg = m.at(i, j)
    ds = (j - i) * h
    exact = np.maximum(0.0, (2 * th * R - np.abs(ds - math.pi * R)) / 2)
    assert exact[0] == pytest.approx(th * R, abs=1e-12)  # antipodal: r = theta R
    assert np.all(reg.radius <= exact + 1e-12)
    assert np.all(exact <= reg.radius_upper + 1e-12)
    # the stated bound: the true radius is known to within about one grid step (plus the
    # Lipschitz band of the certificate)
    assert np.all(reg.radius_upper - reg.radius <= 2.5 * h)
    # product area: the band allows r1 + r2 <= 2 r, so the optimum is the square, 4 r^2
    area = 4 * exact**2
    assert np.all(reg.area <= area + 1e-12)
    assert np.all(area <= reg.area_upper + 1e-12)


def test_disk_robust_probability_closed_form() -> None:
    R, th, sigma = 1.0, math.radians(20), 0.12
    disk = builtin("disk")
    s1, s2 = 0.3, 0.3 + math.pi * R + 0.6
    exact = float(band_probability(0.6, 2 * th * R, sigma))
    p, se = robust_probability_mc(disk, [s1], [s2], th, sigma, 200_000, np.random.default_rng(4))
    assert 0.3 < exact < 0.99
    assert abs(p[0] - exact) <= 3 * se[0]


# ---- an edge pair whose force-closure set is a quadrilateral -----------------------


SQUARE = builtin("square")  # (-1,-1) (1,-1) (1,1) (-1,1)
R3 = math.sqrt(3.0)


def test_square_adjacent_edges_fc_polygon_vertices() -> None:
    """Bottom (s1) and right (t2) sides at 60 degrees: d = (2 - s1, t2) must point between
    30 and 60 degrees, i.e. (2 - s1)/sqrt 3 < t2 < sqrt 3 (2 - s1), in [0, 2]^2."""
    A, b = halfplanes(edge_frames(SQUARE.vertices), 0, 1, math.radians(60), "squeeze")
    V = polygon_vertices(A, b)
    expected = [(0, 2 / R3), (2, 0), (2 - 2 / R3, 2), (0, 2)]
    np.testing.assert_allclose(_sorted(V), _sorted(expected), atol=1e-12)
    A2, b2 = halfplanes(edge_frames(SQUARE.vertices), 0, 1, math.radians(60), "spread")
    assert len(polygon_vertices(A2, b2)) == 0  # d has no negative component: never spreads


@pytest.mark.parametrize("scale", [1.0, 1e3, 1e-3])
@pytest.mark.parametrize("kink", [0.55e-14, 0.75e-14, 0.95e-14, 1e-9, 1e-6])
def test_polygon_vertices_kink_below_parallel_tolerance_is_no_corner(
    kink: float, scale: float
) -> None:
    """The box [0, 4]^2 cut by x <= 2 and by a twin line through (2, 2) turned by ``kink``
    rad. Below ROBUST_PARALLEL_DET (1e-14) the two are parallel: four corners, none near
    (2, 2). Well above it (2, 2) is a corner (found to about 1e-16 / kink: the solve of two
    near-parallel lines is that ill-conditioned). The area is 8 - 2 kink, to 1e-12. Rows
    scaled by ``scale`` (A and b alike) are the same half-planes: the same polygon."""
    A = scale * np.array([[1.0, 0.0], [1.0, kink], [-1, 0], [1, 0], [0, -1], [0, 1]])
    b = scale * np.array([2.0, 2.0 + 2.0 * kink, 0.0, 4.0, 0.0, 4.0])
    V = polygon_vertices(A, b)
    corner = kink > 1e-14
    assert len(V) == (5 if corner else 4)
    assert bool(np.any(np.all(np.abs(V - [2.0, 2.0]) < 1e-5, axis=1))) == corner
    x, y = V[:, 0], V[:, 1]
    area = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    assert abs(area - (8.0 - 2.0 * kink)) < 1e-12


def test_square_adjacent_edges_regions_and_probability() -> None:
    th = math.radians(60)
    c1, c2 = 0.5, 1.5  # edge-local: (-0.5, -1) and (1, 0.5)
    reg = polygon_regions(SQUARE, [c1], [2.0 + c2], th)
    r = min((c2 - (2 - c1) / R3) / (1 + 1 / R3), (R3 * (2 - c1) - c2) / (1 + R3), c1, 2 - c2)
    assert reg.radius[0] == pytest.approx(r, abs=1e-9)
    # independent check of the exact probability: scipy's adaptive 2-D quadrature
    sigma = 0.3
    ex = polygon_probability(SQUARE, c1, 2.0 + c2, th, sigma)

    def density(t2: float, s1: float) -> float:
        return math.exp(-((s1 - c1) ** 2 + (t2 - c2) ** 2) / (2 * sigma**2)) / (2 * math.pi * sigma**2)  # fmt: skip

    ref, _ = dblquad(density, 0.0, 2.0, lambda s: (2 - s) / R3, lambda s: min(2.0, R3 * (2 - s)),
                     epsabs=1e-12, epsrel=1e-12)  # fmt: skip
    assert ex.lower == pytest.approx(ref, abs=1e-9)
    # MC on the real contour (contacts may slide past a corner) lies in [lower, upper]
    p, se = robust_probability_mc(SQUARE, [c1], [2.0 + c2], th, sigma, 400_000, np.random.default_rng(5))  # fmt: skip
    assert ex.lower - 3 * se[0] <= p[0] <= ex.upper + 3 * se[0]
    assert ex.upper - ex.lower > 0.01  # sigma = 0.3 from a corner 0.5 away: it matters


# ---- regions are maximal: a brute-force check on a non-trivial polygon ---------------


def test_polygon_regions_are_force_closure_and_maximal() -> None:
    shape = builtin("paper-quadrangle")
    th = math.radians(30)
    s1 = np.array([0.0, 1.0, 12.9])
    s2 = np.array([7.62, 8.0, 5.9])
    reg = polygon_regions(shape, s1, s2, th)
    assert reg.fc.all()
    g = np.linspace(-1, 1, 41)
    for k in range(3):
        for r1, r2 in ((reg.radius[k], reg.radius[k]), (reg.r1[k], reg.r2[k])):
            u1 = (s1[k] + 0.999 * r1 * g)[:, None] + 0 * g[None, :]
            u2 = (s2[k] + 0.999 * r2 * g)[None, :] + 0 * g[:, None]
            p1, n1, _ = shape.evaluate(u1)
            p2, n2, _ = shape.evaluate(u2)
            assert fc_verdict(p1, n1, p2, n2, th).all()
            # 0.2% larger: some corner fails, or leaves an edge (the region's other limit)
            u1 = s1[k] + 1.002 * r1 * np.array([-1, -1, 1, 1])
            u2 = s2[k] + 1.002 * r2 * np.array([-1, 1, -1, 1])
            p1, n1, _ = shape.evaluate(u1)
            p2, n2, _ = shape.evaluate(u2)
            corner = shape.corner_distance(np.concatenate([s1[k] + np.array([-1, 1]) * 1.002 * r1,
                                                           s2[k] + np.array([-1, 1]) * 1.002 * r2]))  # fmt: skip
            off_edge = bool(np.any(corner < 0.003 * max(r1, r2)))
            assert (not fc_verdict(p1, n1, p2, n2, th).all()) or off_edge
        assert reg.area[k] >= 4 * reg.radius[k] ** 2 - 1e-12


def test_non_fc_pairs_have_empty_regions() -> None:
    reg = polygon_regions(SQUARE, [0.5], [1.5], math.radians(10))  # same side
    assert not reg.fc[0] and reg.radius[0] == 0 and reg.area[0] == 0


def test_polygon_probability_zero_sigma_is_the_verdict() -> None:
    tri = polygon([(0, 0), (4, 0), (0, 3)])
    th = math.radians(30)
    ex = polygon_probability(tri, 1.0, 8.0, th, 0.0)
    p, n, _ = tri.evaluate(np.array([1.0, 8.0]))
    assert ex.lower == float(fc_verdict(p[:1], n[:1], p[1:], n[1:], th)[0])


def test_mc_standard_error_and_sigma_zero() -> None:
    p, se = robust_probability_mc(RECT, [2.0, 2.0], [8.0, 3.0], math.radians(30), 0.0, 50, np.random.default_rng(0))  # fmt: skip
    assert p.tolist() == [1.0, 0.0] and se.tolist() == [0.0, 0.0]
    # ndtr sanity for the band formula's argument convention
    assert float(band_probability(0.0, 1.0, 1.0)) == pytest.approx(ndtr(1 / math.sqrt(2)) - ndtr(-1 / math.sqrt(2)))  # fmt: skip


def test_map_regions_across_corners_are_certified_and_bound_the_edge_regions() -> None:
    """A 40-gon (a flattened circle): the map's lower-bound squares are force closure at
    every point (brute force), and its upper bound is at least the exact edge-limited region
    (a force-closure rectangle itself)."""
    k = 40
    ang = np.linspace(0, 2 * np.pi, k, endpoint=False)
    pg = polygon(np.c_[2 * np.cos(ang), 2 * np.sin(ang)])
    th = math.radians(25)
    n = 160
    m = map_regions(pg, th, n)
    i = np.array([0, 5, 17, 40])
    j = np.array([80, 83, 90, 125])
    reg = m.at(i, j)
    edge = polygon_regions(pg, m.s[i], m.s[j], th)
    assert reg.fc.all() and (reg.radius > 2 * edge.radius).any()  # regions cross corners
    assert np.all(reg.radius_upper >= edge.radius - 1e-12)
    g = np.linspace(-1, 1, 101)
    for q in range(len(i)):
        r = reg.radius[q]
        u1 = (m.s[i[q]] + r * g)[:, None] + 0 * g
        u2 = (m.s[j[q]] + r * g)[None, :] + 0 * g[:, None]
        p1, n1, _ = pg.evaluate(u1)
        p2, n2, _ = pg.evaluate(u2)
        assert fc_verdict(p1, n1, p2, n2, th).all()
