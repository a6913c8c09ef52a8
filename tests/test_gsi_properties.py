"""Property tests: the GSI does not depend on y_R, on rigid motions or on uniform scaling.

Seeds are fixed by the hypothesis profile in conftest.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from dualgrasp.dual import gsi
from dualgrasp.errors import ShapeError
from dualgrasp.geometry import shapes

angles = st.floats(2.0, 85.0)
heights = st.one_of(st.floats(0.05, 60.0), st.floats(-60.0, -0.05))


def random_pairs(seed: int, m: int = 500):
    rng = np.random.default_rng(seed)
    p1, p2 = rng.uniform(-5, 5, (m, 2)), rng.uniform(-5, 5, (m, 2))
    a1, a2 = rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    return p1, np.stack([np.cos(a1), np.sin(a1)], 1), p2, np.stack([np.cos(a2), np.sin(a2)], 1)


def motion(rot: float, shift: tuple[float, float], scale: float):
    c, s = math.cos(rot), math.sin(rot)
    Q = np.array([[c, -s], [s, c]])

    def points(p):
        return scale * (np.asarray(p) @ Q.T) + np.asarray(shift)

    def normals(n):
        return np.asarray(n) @ Q.T

    return points, normals


@given(seed=st.integers(0, 2**32 - 1), deg=angles, y_r=heights)
def test_gsi_does_not_depend_on_the_base_height(seed, deg, y_r):
    th = math.radians(deg)
    p1, n1, p2, n2 = random_pairs(seed)
    ref = gsi.gsi_pairs(p1, n1, p2, n2, th, 5.0)
    other = gsi.gsi_pairs(p1, n1, p2, n2, th, y_r)
    np.testing.assert_allclose(other.gsi, ref.gsi, rtol=1e-9, atol=1e-12)
    assert np.array_equal(other.graspable, ref.graspable)
    assert np.array_equal(other.wrapped, ref.wrapped)
    # The lengths themselves scale with |b0| = 1 / |y_R|.
    k = ref.graspable & ~ref.wrapped
    np.testing.assert_allclose(other.L0[k] * abs(y_r), ref.L0[k] * 5.0, rtol=1e-9, atol=1e-12)


@given(
    seed=st.integers(0, 2**32 - 1),
    deg=angles,
    rot=st.floats(-math.pi, math.pi),
    shift=st.tuples(st.floats(-100, 100), st.floats(-100, 100)),
    scale=st.floats(0.01, 100.0),
)
def test_pair_gsi_is_invariant_to_rigid_motion_and_scaling(seed, deg, rot, shift, scale):
    th = math.radians(deg)
    p1, n1, p2, n2 = random_pairs(seed)
    pts, nrm = motion(rot, shift, scale)
    a = gsi.gsi_pairs(p1, n1, p2, n2, th)
    b = gsi.gsi_pairs(pts(p1), nrm(n1), pts(p2), nrm(n2), th)
    np.testing.assert_allclose(b.gsi, a.gsi, atol=1e-9)
    clear = np.abs(a.margin) > 1e-9
    assert np.array_equal(a.graspable[clear], b.graspable[clear])
    far = clear & (np.abs(np.abs(a.standardised.psi) + th - math.pi / 2) > 1e-9)
    assert np.array_equal(a.wrapped[far], b.wrapped[far])


@st.composite
def star_polygons(draw):
    """Simple polygons: sorted angles around the origin with positive radii."""
    k = draw(st.integers(3, 9))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    gaps = rng.uniform(0.3, 1.0, k)
    ang = np.cumsum(gaps) / np.sum(gaps) * 2 * np.pi
    r = rng.uniform(1.0, 3.0, k)
    return np.stack([r * np.cos(ang), r * np.sin(ang)], 1)


@pytest.mark.slow  # out of the 5-minute default tier (issue 28's checks made it 6 min)
@given(
    v=star_polygons(),
    deg=st.floats(10.0, 70.0),
    rot=st.floats(-math.pi, math.pi),
    shift=st.tuples(st.floats(-50, 50), st.floats(-50, 50)),
    scale=st.floats(0.05, 20.0),
    frac=st.floats(0.2, 0.8),
)
def test_curve_is_invariant_to_rigid_motion_and_scaling_of_the_shape(
    v, deg, rot, shift, scale, frac
):
    try:
        a_shape = shapes.polygon(v)
    except ShapeError:
        assume(False)
    pts, _ = motion(rot, shift, scale)
    b_shape = shapes.polygon(pts(v))
    assert b_shape.perimeter == pytest.approx(scale * a_shape.perimeter, rel=1e-12)
    base = frac * float(np.hypot(*(a_shape.vertices[1] - a_shape.vertices[0])))
    s = np.linspace(0.0, a_shape.perimeter, 203)[1:-1]
    a = gsi.gsi_curve(a_shape, deg, base=base, s=s)
    b = gsi.gsi_curve(b_shape, deg, base=scale * base, s=scale * s)
    np.testing.assert_allclose(b.gsi, a.gsi, atol=1e-8)
    assert b.optimal_gsi == pytest.approx(a.optimal_gsi, rel=1e-7, abs=1e-9)
    assert len(a.graspable_sections) == len(b.graspable_sections)
    np.testing.assert_allclose(
        np.reshape(b.graspable_sections, -1),
        scale * np.reshape(a.graspable_sections, -1),
        atol=1e-7 * scale,
    )
    assert len(a.discontinuities) == len(b.discontinuities)


@given(
    ab=st.tuples(st.floats(0.5, 4.0), st.floats(0.5, 4.0)),
    deg=st.floats(10.0, 70.0),
    rot=st.floats(-180.0, 180.0),
    scale=st.floats(0.1, 10.0),
    frac=st.floats(0.0, 1.0),
)
@pytest.mark.slow  # kept in the slow tier to hold the default under 5 min
def test_curve_of_an_ellipse_is_invariant_to_scaling_and_rotation(ab, deg, rot, scale, frac):
    a_shape = shapes.ellipse(*ab)
    b_shape = shapes.ellipse(
        scale * ab[0], scale * ab[1], rotation_deg=rot, center=(3.0 * scale, -1.0)
    )
    base = frac * a_shape.perimeter
    s = np.linspace(0.0, a_shape.perimeter, 153)[1:-1]
    a = gsi.gsi_curve(a_shape, deg, base=base, s=s)
    b = gsi.gsi_curve(b_shape, deg, base=scale * base, s=scale * s)
    # The arc-length table of a smooth curve is accurate to ~1e-10 of the perimeter.
    np.testing.assert_allclose(b.gsi, a.gsi, atol=1e-6)
    assert b.optimal_gsi == pytest.approx(a.optimal_gsi, abs=1e-7)
