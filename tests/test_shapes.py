"""Shapes: arc length, normals, corners, measures, and validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ellipe

from dualgrasp.errors import ShapeError
from dualgrasp.geometry import shapes


def test_paper_quadrangle_perimeter_and_corners():
    # docs/method.md#paper-simulation: perimeter 19.330; corners CCW from R at 1.683, 6.000, 11.350, 17.459.
    q = shapes.builtin("paper-quadrangle")
    assert q.perimeter == pytest.approx(19.330, abs=5e-4)
    assert q.corners == pytest.approx([1.683, 6.000, 11.350, 17.459], abs=5e-4)
    assert q.point(0.0) == pytest.approx([0.0, 5.0])
    assert q.normal(0.0) == pytest.approx([1.0, 0.0])
    assert q.convex


def test_polygon_measures_by_hand():
    # A right triangle with legs 3 and 4: perimeter 12, area 6, centroid (1, 4/3).
    t = shapes.polygon([(0, 0), (3, 0), (0, 4)])
    assert t.perimeter == pytest.approx(12.0)
    assert t.area == pytest.approx(6.0)
    assert t.centroid == pytest.approx([1.0, 4.0 / 3.0])
    assert t.corners == pytest.approx([0.0, 3.0, 8.0])
    # On the hypotenuse (from (3,0) to (0,4)) the inward normal is -(4, 3)/5.
    assert t.normal(5.0) == pytest.approx([-0.8, -0.6])
    assert t.point(5.0) == pytest.approx([3 - 0.6 * 2, 0.8 * 2])


def test_l_shape_is_not_convex_and_has_six_corners():
    sh = shapes.builtin("L-shape")
    assert not sh.convex
    assert len(sh.corners) == 6
    assert sh.area == pytest.approx(3.0)
    assert sh.centroid == pytest.approx([5 / 6, 5 / 6])


def test_ellipse_perimeter_matches_complete_elliptic_integral():
    a, b = 3.0, 2.0
    e = shapes.ellipse(a, b)
    assert e.perimeter == pytest.approx(4 * a * ellipe(1 - (b / a) ** 2), rel=1e-12)
    assert e.area == pytest.approx(math.pi * a * b, rel=1e-10)
    assert e.corners.size == 0
    # Curvature at the end of the major axis is a / b^2; the inward normal is -x.
    p, n, k = e.evaluate(0.0)
    assert p == pytest.approx([3.0, 0.0]) and n == pytest.approx([-1.0, 0.0])
    assert k == pytest.approx(a / b**2)


def test_arc_length_parametrisation_is_unit_speed():
    for sh in (shapes.builtin("ellipse"), shapes.builtin("superellipse"), shapes.builtin("blob")):
        s = np.linspace(0, sh.perimeter, 2001)
        chords = np.linalg.norm(np.diff(sh.point(s), axis=0), axis=1)
        # Chords of a unit-speed curve are the step up to curvature terms (h^3 k^2 / 24).
        assert chords == pytest.approx(np.full(2000, sh.perimeter / 2000), rel=1e-4)
        # The normal is perpendicular to the chord direction and points inward.
        mid = 0.5 * (s[1:] + s[:-1])
        tangent = np.diff(sh.point(s), axis=0)
        assert np.abs(np.sum(sh.normal(mid) * tangent, axis=1)).max() < 1e-6


def test_superellipse_with_n_2_is_a_circle():
    c = shapes.superellipse(1.0, 1.0, 2.0)
    s = np.linspace(0, c.perimeter, 50)
    assert np.linalg.norm(c.point(s), axis=1) == pytest.approx(np.ones(50))
    assert c.curvature(s) == pytest.approx(np.ones(50))
    assert c.normal(s) == pytest.approx(-c.point(s))


def test_clockwise_input_is_reoriented_and_start_names_the_same_point():
    ccw = [(0, 0), (4, 0), (4, 2), (0, 2)]
    cw = [(0, 0), (0, 2), (4, 2), (4, 0)]
    a = shapes.polygon(ccw)
    b = shapes.polygon(cw, start=1.0)  # 1 along the given (CW) order: the point (0, 1)
    assert b.reoriented and not a.reoriented
    assert b.point(0.0) == pytest.approx([0.0, 1.0])
    assert b.area == pytest.approx(8.0)
    assert any("clockwise" in n for n in b.notes)


def test_start_moves_s_zero():
    sq = shapes.polygon([(0, 0), (2, 0), (2, 2), (0, 2)], start=1.0)
    assert sq.point(0.0) == pytest.approx([1.0, 0.0])
    assert sq.corners == pytest.approx([1.0, 3.0, 5.0, 7.0])


@pytest.mark.parametrize(
    ("vertices", "message"),
    [
        ([(0, 0), (1, 0)], "at least 3 distinct vertices"),
        ([(0, 0), (1, 0), (1, 0), (0, 1)], "repeated consecutive vertices"),
        ([(0, 0), (2, 2), (2, 0), (0, 2)], "self-intersection"),
        ([(0, 0), (1, 0), (2, 0)], "zero area"),
        ([(0, 0), (1, float("nan")), (0, 1)], "non-finite"),
        ([(0, 0), (2, 0), (2, 2), (1, 2), (1, -1), (0, 2)], "self-intersection"),
    ],
)
def test_invalid_polygons_are_refused_with_their_own_message(vertices, message):
    with pytest.raises(ShapeError, match=message):
        shapes.polygon(vertices)


def test_every_builtin_loads_and_is_ccw():
    for name in shapes.builtin_names():
        sh = shapes.builtin(name)
        assert sh.area > 0, name
        assert sh.perimeter > 0, name
    assert shapes.builtin("star").corners.size == 10
    assert not shapes.builtin("comb").convex


def test_dense_wavy_polygon_is_simple():
    # 20,000 nearly collinear edges with inflections: no false self-intersection.
    a = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    r = 2 + 0.3 * np.sin(7 * a)
    sh = shapes.polygon(np.stack([r * np.cos(a), r * np.sin(a)], 1))
    assert sh.area > 0


def _brute_force_simple(v):
    from dualgrasp.geometry.segments import segments_intersect

    m = len(v)
    a, b = v, np.roll(v, -1, axis=0)
    i, j = np.triu_indices(m, 2)
    keep = ~((i == 0) & (j == m - 1))
    i, j = i[keep], j[keep]
    hit, _ = segments_intersect(a[i], b[i], a[j], b[j], with_point=False)
    return not hit.any()


def test_self_intersection_sweep_equals_brute_force():
    rng = np.random.default_rng(5)
    verdicts = []
    for _ in range(300):
        m = int(rng.integers(4, 12))
        v = rng.uniform(-1, 1, (m, 2))
        if rng.uniform() < 0.5:  # a star-shaped (simple) one half the time
            v = v[np.argsort(np.arctan2(v[:, 1], v[:, 0]))]
        try:
            shapes.polygon(v)
            ok = True
        except ShapeError as exc:
            if "self-intersection" not in str(exc):
                continue
            ok = False
        assert ok == _brute_force_simple(v)
        verdicts.append(ok)
    assert 50 < sum(verdicts) < len(verdicts) - 50


def test_two_distinct_points_do_not_meet_and_two_equal_ones_do():
    # Both segments of zero length: no common line to project on. The predicate projected
    # on a zero direction and said every two points meet (found by verify's exact grid).
    from dualgrasp.geometry.segments import segments_intersect

    a = np.array([[1.0, -2.0], [0.0, 3.0], [2.0, 2.0], [5.0, 5.0]])
    b = np.array([[-1.0, 0.0], [0.0, 2.0], [2.0, 2.0], [5.0, 5.0 + 2e-12]])
    hit, point = segments_intersect(a, a, b, b)
    # the last two: the same point, and points 2e-12 apart at scale 5 (tolerance 5e-12)
    assert hit.tolist() == [False, False, True, True]
    assert np.isnan(point[:2]).all() and point[2].tolist() == [2.0, 2.0]
    # a point on a segment still meets it, a point on its line beyond the end does not
    hit, _ = segments_intersect([[1.0, 1.0], [3.0, 3.0]], [[1.0, 1.0], [3.0, 3.0]], [[0.0, 0.0], [0.0, 0.0]], [[2.0, 2.0], [2.0, 2.0]])  # fmt: skip
    assert hit.tolist() == [True, False]
