"""The GSI (Propositions 1-2, eqs. (5)-(7)), GsiCurve and GsiMap: the paper's numbers, the
reference implementation's curves and hand-worked cases."""

from __future__ import annotations

import doctest
import json
import math

import numpy as np
import pytest

from dualgrasp.dual import construction as dual
from dualgrasp.dual import gsi
from dualgrasp.dual.construction import PairStatus
from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts, shapes

QUAD = shapes.builtin("paper-quadrangle")


def random_pairs(seed: int, m: int = 4000, spread: float = 5.0):
    rng = np.random.default_rng(seed)
    p1, p2 = rng.uniform(-spread, spread, (m, 2)), rng.uniform(-spread, spread, (m, 2))
    a1, a2 = rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    n1 = np.stack([np.cos(a1), np.sin(a1)], 1)
    n2 = np.stack([np.cos(a2), np.sin(a2)], 1)
    return p1, n1, p2, n2


def fig2_rectangle():
    # R = (0, 5) with normal +x at s = 0; the opposite side x = 2 is 12 away CCW at C = (2, 5).
    return shapes.polygon([(0, 10), (0, 0), (2, 0), (2, 10)], name="fig2", start=5.0)


def test_module_doctests():
    from dualgrasp.dual.gsi import curve, pairs
    from dualgrasp.dual.gsi import map as all_pairs

    results = [
        doctest.testmod(m, optionflags=doctest.ELLIPSIS) for m in (gsi, pairs, curve, all_pairs)
    ]
    assert sum(r.attempted for r in results) > 10 and sum(r.failed for r in results) == 0


# ---- Proposition 1 -------------------------------------------------------------------


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("deg", [5.0, 20.0, 30.0, 45.0, 60.0, 80.0])
def test_traced_standardisation_equals_closed_form(seed, deg):
    th = math.radians(deg)
    p1, n1, p2, n2 = random_pairs(seed)
    tr = gsi.standardise_traced(p1, n1, p2, n2, th, 5.0)
    # The closed form in the traced frame: R at y_R + t (the object was translated).
    st = gsi.standardise(p1, n1, p2, n2, th, 1.0 / tr.b0)
    ok = ~st.wraps & np.isfinite(tr.translation)
    assert ok.sum() > 100
    np.testing.assert_allclose(tr.alpha[ok], st.alpha[ok], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(tr.delta[ok], st.delta[ok], rtol=1e-9, atol=1e-9)
    # The trace lines are lines through the dual origin that also pass through P''s ends.
    for k in (0, 1):
        a, b, p = tr.segment_a[ok, k], tr.segment_b[ok, k], tr.segment_p[ok, k]
        scale = np.hypot(*a.T) * np.hypot(*b.T)
        assert np.all(np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]) <= 1e-9 * scale)
        scale = np.hypot(*a.T) * np.hypot(*p.T)
        assert np.all(np.abs(a[:, 0] * p[:, 1] - a[:, 1] * p[:, 0]) <= 1e-9 * scale)


def test_standardised_ends_are_minus_b0_tan_psi_minus_plus_theta():
    th = math.radians(30)
    p1, n1, p2, n2 = random_pairs(7, 200)
    st = gsi.standardise(p1, n1, p2, n2, th, 4.0)
    np.testing.assert_allclose(st.alpha, -0.25 * np.tan(st.psi - th), rtol=1e-12)
    np.testing.assert_allclose(st.delta, -0.25 * np.tan(st.psi + th), rtol=1e-12)
    np.testing.assert_allclose(st.p, -0.25 * np.tan(st.phi_rp), rtol=1e-12)
    assert np.all(np.abs(st.psi) <= math.pi / 2) and np.all(np.abs(st.phi_rp) <= math.pi / 2)
    assert np.array_equal(st.wraps, np.abs(st.psi) + th >= math.pi / 2)


def test_the_image_of_line_rp_is_the_dual_intersection_point():
    # Where the literal test finds R' and P' meeting, the point is (p, b0).
    th = math.radians(40)
    p1, n1, p2, n2 = random_pairs(3)
    lit = dual.dual_test(p1, n1, p2, n2, th, 5.0)
    st = gsi.standardise(p1, n1, p2, n2, th, 1.0 / lit.b0)
    hit = lit.verdict & (lit.status == PairStatus.OK)
    assert hit.sum() > 100
    np.testing.assert_allclose(lit.point[hit, 0], st.p[hit], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(lit.point[hit, 1], lit.b0[hit], rtol=1e-12)


# ---- eqs. (5)-(7) --------------------------------------------------------------------


def test_fig2_c_has_gsi_tan_20_and_b_d_touch_with_gsi_0():
    th = math.radians(20)
    R, nR, nP = [[0.0, 5.0]], [[1.0, 0.0]], [[-1.0, 0.0]]
    c = gsi.gsi_pairs(R, nR, [[2.0, 5.0]], nP, th)
    assert c.gsi[0] == pytest.approx(math.tan(th), abs=1e-12)
    assert c.gsi[0] == pytest.approx(0.3640, abs=5e-5)
    assert c.L0[0] == pytest.approx(c.L1[0]) and c.L2[0] == pytest.approx(c.L1[0])
    assert c.Lp1[0] == pytest.approx(c.L1[0] / 2) and c.Lp2[0] == pytest.approx(c.L2[0] / 2)
    yb = 5.0 + 2.0 * math.tan(th)  # B, with D symmetric: (2, 5.73), (2, 4.27)
    bd = gsi.gsi_pairs(R * 2, nR * 2, [[2.0, yb], [2.0, 10.0 - yb]], nP * 2, th)
    assert bd.graspable.tolist() == [True, True]
    assert np.all(np.abs(bd.gsi) < 1e-12)
    out = gsi.gsi_pairs(R, nR, [[2.0, yb + 0.01]], nP, th)
    assert not out.graspable[0] and out.gsi[0] == 0.0


@pytest.mark.parametrize("deg", [1.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 85.0])
def test_parallel_opposite_side_straight_across_is_tan_theta(deg):
    c = gsi.gsi_curve(fig2_rectangle(), deg, s=[12.0])
    assert c.gsi[0] == pytest.approx(math.tan(math.radians(deg)), rel=1e-12)
    # ... and it is the OGP, the supremum of eq. (5).
    full = gsi.gsi_curve(fig2_rectangle(), deg)
    assert full.optimal_s == pytest.approx(12.0, abs=1e-6)
    assert full.optimal_gsi == pytest.approx(math.tan(math.radians(deg)), rel=1e-9, abs=1e-10)


def test_fig2_c_on_the_curve_at_20_degrees():
    c = gsi.gsi_curve(fig2_rectangle(), 20.0)
    assert c.optimal_gsi == pytest.approx(0.3640, abs=5e-5)
    # Graspable from B to D on the far side: 12 -/+ 2 tan 20.
    h = 2 * math.tan(math.radians(20))
    assert np.array(c.graspable_sections) == pytest.approx(np.array([[12 - h, 12 + h]]), abs=1e-9)


@pytest.mark.parametrize("deg", [10.0, 30.0, 60.0, 80.0])
def test_lengths_follow_eq_6_and_gsi_is_bounded(deg):
    th = math.radians(deg)
    p1, n1, p2, n2 = random_pairs(11)
    r = gsi.gsi_pairs(p1, n1, p2, n2, th, 5.0)
    st = r.standardised
    np.testing.assert_allclose(r.L1, 2 * 0.2 * math.tan(th), rtol=1e-12)
    flat = ~st.wraps
    expect = 0.2 * np.abs(np.tan(st.psi + th) - np.tan(st.psi - th))
    np.testing.assert_allclose(r.L2[flat], expect[flat], rtol=1e-9)
    assert np.all(np.isinf(r.L2[st.wraps]))
    assert np.all((r.gsi >= 0) & (r.gsi <= math.tan(th) + 1e-15))
    assert np.all(r.gsi[~r.graspable | r.wrapped] == 0.0)
    assert np.all(r.graspable[r.wrapped])
    assert np.array_equal(r.wrapped, r.graspable & st.wraps)
    # Eq. (5) by hand on the scored pairs.
    k = r.graspable & flat
    hand = (r.L0 / 0.4) * (r.Lp1 / (r.L1 / 2)) * (r.Lp2 / (r.L2 / 2))
    np.testing.assert_allclose(r.gsi[k], np.clip(hand[k], 0, None), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("deg", [10.0, 30.0, 60.0, 80.0])
def test_graspable_is_p_in_both_segments_where_not_wrapped(deg):
    th = math.radians(deg)
    p1, n1, p2, n2 = random_pairs(5)
    r = gsi.gsi_pairs(p1, n1, p2, n2, th)
    st = r.standardised
    lo2, hi2 = np.minimum(st.alpha, st.delta), np.maximum(st.alpha, st.delta)
    p_in_both = (np.abs(st.p) <= st.b0 * math.tan(th)) & (st.p >= lo2) & (st.p <= hi2)
    k = ~st.wraps & (np.abs(r.margin) > 1e-9)
    assert np.array_equal(r.graspable[k], p_in_both[k])
    assert (r.gsi[k] > 0).sum() == (r.graspable[k]).sum()


@pytest.mark.parametrize("name", ["paper-quadrangle", "ellipse", "L-shape", "star", "blob"])
@pytest.mark.parametrize("deg", [20.0, 45.0, 60.0])
def test_graspable_equals_the_dual_test_verdicts(name, deg):
    th = math.radians(deg)
    c = contacts.sample(shapes.builtin(name), 150)
    i, j = contacts.all_pairs(150)
    p1, n1, p2, n2 = c.gather(i, j)
    r = gsi.gsi_pairs(p1, n1, p2, n2, th)
    lit = dual.dual_test(p1, n1, p2, n2, th)
    proj = dual.dual_projective(p1, n1, p2, n2, th)
    outside = np.abs(r.margin) > 1e-9
    ok = (lit.status == PairStatus.OK) & outside
    assert np.array_equal(r.graspable[ok], lit.verdict[ok])
    assert np.array_equal(r.graspable[outside], proj.verdict[outside])
    assert r.graspable.any()


def test_theta_zero_and_coincident_contacts_score_zero():
    r = gsi.gsi_pairs([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], 0.0)
    assert r.gsi[0] == 0.0
    r = gsi.gsi_pairs([[1.0, 1.0]], [[1.0, 0.0]], [[1.0, 1.0]], [[-1.0, 0.0]], 0.3)
    assert not r.graspable[0] and r.gsi[0] == 0.0


def test_bad_arguments_are_input_errors():
    with pytest.raises(InputError):
        gsi.gsi_pairs([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], math.radians(90))
    with pytest.raises(InputError):
        gsi.gsi_pairs([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], 0.3, 0.0)
    with pytest.raises(InputError):
        gsi.gsi_curve(QUAD)
    with pytest.raises(InputError):
        gsi.gsi_curve(QUAD, 30.0, mu=0.5)
    with pytest.raises(InputError):
        gsi.gsi_curve(QUAD, 30.0, samples=2)
    with pytest.raises(InputError):
        gsi.gsi_curve(QUAD, 30.0, s=[0.0, 1.0])
    with pytest.raises(InputError):
        gsi.gsi_curve(QUAD, 30.0, base=float("nan"))
    with pytest.raises(InputError):
        gsi.gsi_map(QUAD, 30.0, samples=1)


def test_base_point_on_a_corner_is_an_error_naming_it():
    corner = float(QUAD.corners[0])
    with pytest.raises(InputError, match="on a corner.*normal is undefined"):
        gsi.gsi_curve(QUAD, 30.0, base=corner)
    # Arc lengths are taken modulo the perimeter.
    with pytest.raises(InputError, match="on a corner"):
        gsi.gsi_curve(QUAD, 30.0, base=corner + QUAD.perimeter)


# ---- the paper's Fig. 8 (docs/method.md#paper-simulation) ------------------------------------------


def test_fig8_theta_30():
    c = gsi.gsi_curve(QUAD, 30.0)
    assert c.perimeter == pytest.approx(19.33, abs=5e-4)
    assert c.optimal_s == pytest.approx(7.62, abs=0.01)
    assert c.optimal_gsi == pytest.approx(0.1354, abs=5e-4)
    assert len(c.graspable_sections) == 1
    assert c.graspable_sections[0] == pytest.approx((6.03, 9.67), abs=0.02)
    assert np.array(c.gsi_sections) == pytest.approx(np.array(c.graspable_sections), abs=1e-9)
    assert c.discontinuities == ()


def test_fig8_theta_60():
    c = gsi.gsi_curve(QUAD, 60.0)
    assert c.optimal_s == pytest.approx(6.54, abs=0.01)
    assert c.optimal_gsi == pytest.approx(0.3765, abs=5e-4)  # the paper prints 0.3808
    assert np.array(c.graspable_sections) == pytest.approx(
        np.array([[2.79, 4.24], [6.00, 11.35], [14.45, 16.30]]), abs=0.02
    )
    # The outer two are graspable with GSI degenerate (wrapped); only the middle scores.
    assert c.degenerate_sections() == [True, False, True]
    assert np.array(c.gsi_sections) == pytest.approx(np.array([[6.00, 11.35]]), abs=0.02)
    jumps = np.array([(d.s, d.before, d.after) for d in c.discontinuities])
    assert jumps == pytest.approx(np.array([(6.00, 0.0, 0.372), (11.35, 0.126, 0.0)]), abs=5e-4)
    # The middle section's ends are the corners themselves, not a sample near them.
    assert c.gsi_sections[0][0] in c.corners and c.gsi_sections[0][1] in c.corners
    outer = c.graspable_sections[0] + c.graspable_sections[2]
    in_outer = ((c.s > outer[0]) & (c.s < outer[1])) | ((c.s > outer[2]) & (c.s < outer[3]))
    assert c.wrapped[in_outer].all() and not c.wrapped[~in_outer].any()


@pytest.mark.parametrize("deg", [30.0, 60.0])
def test_refinement_does_not_depend_on_the_sampling(deg):
    fine = gsi.gsi_curve(QUAD, deg, samples=8000)
    for n in (40, 333):
        coarse = gsi.gsi_curve(QUAD, deg, samples=n)
        assert np.array(coarse.graspable_sections) == pytest.approx(
            np.array(fine.graspable_sections), abs=1e-9
        )
        assert np.array(coarse.gsi_sections) == pytest.approx(np.array(fine.gsi_sections), abs=1e-9)
        assert coarse.optimal_s == pytest.approx(fine.optimal_s, abs=1e-6)
        assert coarse.optimal_gsi == pytest.approx(fine.optimal_gsi, abs=1e-10)
        # The refined OGP beats (or ties) every sample.
        assert coarse.optimal_gsi >= coarse.gsi.max()
    # Even at 8000 samples the refinement moves the OGP off the grid.
    step = QUAD.perimeter / 8000
    assert fine.optimal_gsi >= fine.gsi.max()
    assert 0 < abs(fine.optimal_s - fine.s[np.argmax(fine.gsi)]) < step


def test_section_ends_are_where_the_state_changes():
    c = gsi.gsi_curve(QUAD, 60.0)
    eps = 1e-7
    for a, b in c.graspable_sections:
        inside = gsi.gsi_curve(QUAD, 60.0, s=[a + eps, b - eps])
        outside = gsi.gsi_curve(QUAD, 60.0, s=[a - eps, b + eps])
        assert inside.graspable.all() and not outside.graspable.any()


def test_curve_matches_the_reference_implementation(reference_dir):
    ref = json.loads((reference_dir / "paper-quadrangle-gsi.json").read_text())
    assert ref["vertices"] == QUAD.vertices.tolist()
    assert ref["start"] == pytest.approx(QUAD.start)
    assert len(ref["curves"]) == 4
    for entry in ref["curves"]:
        s = np.array(entry["s"])
        c = gsi.gsi_curve(QUAD, entry["half_angle_deg"], s=s)
        step = s[1] - s[0]
        far = np.min(np.abs(s[:, None] - c.corners[None, :]), axis=1) > step
        assert far.sum() >= 60
        np.testing.assert_allclose(c.gsi[far], np.array(entry["gsi"])[far], atol=1e-6)
        assert np.array_equal(c.graspable[far], np.array(entry["graspable"])[far])
        assert np.array_equal(c.wrapped[far], np.array(entry["wrapped"])[far])
        # The default curve (other samples) agrees with it through the refined OGP too.
        full = gsi.gsi_curve(QUAD, entry["half_angle_deg"])
        assert full.optimal_gsi >= max(entry["gsi"])


def test_base_is_an_arc_length_from_the_shape_origin():
    base = 3.0
    c = gsi.gsi_curve(QUAD, 45.0, base=base)
    moved = gsi.gsi_curve(QUAD.with_start(base), 45.0, base=0.0)
    np.testing.assert_allclose(c.gsi, moved.gsi, atol=1e-12)
    assert np.array(c.graspable_sections) == pytest.approx(
        np.array(moved.graspable_sections), abs=1e-9
    )
    assert c.optimal_s == pytest.approx(moved.optimal_s, abs=1e-7)
    assert c.base_point == pytest.approx(tuple(QUAD.point(base)))
    assert c.base_normal == pytest.approx(tuple(QUAD.normal(base)))
    # The curve's corners are CCW distances from the base.
    assert c.corners == pytest.approx(np.sort(np.mod(QUAD.corners - base, QUAD.perimeter)))


def test_mu_is_the_same_as_its_angle():
    a = gsi.gsi_curve(QUAD, 30.0)
    b = gsi.gsi_curve(QUAD, mu=math.tan(math.radians(30.0)))
    assert b.half_angle_deg == pytest.approx(30.0)
    assert b.optimal_gsi == pytest.approx(a.optimal_gsi, rel=1e-12)


def test_smooth_shape_has_no_jumps_and_a_symmetric_optimum():
    # From the end of the long axis of an ellipse, the best point is straight across.
    e = shapes.builtin("ellipse")
    c = gsi.gsi_curve(e, 30.0)
    assert c.corners.size == 0 and c.discontinuities == ()
    assert c.optimal_s == pytest.approx(e.perimeter / 2, abs=1e-6)
    assert c.optimal_gsi == pytest.approx(math.tan(math.radians(30)), rel=1e-9)
    (sec,) = c.graspable_sections
    assert sec[0] + sec[1] == pytest.approx(e.perimeter, abs=1e-9)


def test_no_graspable_point_gives_no_ogp():
    # Equilateral triangle, 20 deg: no line lies within 20 deg of two side normals.
    tri = shapes.builtin("triangle")
    base = float(tri.corners[0] + 1.0)
    c = gsi.gsi_curve(tri, 20.0, base=base)
    assert c.graspable_sections == () and c.gsi_sections == ()
    assert math.isnan(c.optimal_s) and c.optimal_gsi == 0.0
    assert c.optimal == {"s": None, "gsi": 0.0, "limit_at_corner": None}
    json.dumps(c.to_dict())


def test_curve_to_dict_keys_and_plot():
    c = gsi.gsi_curve(QUAD, 60.0, samples=200)
    d = c.to_dict()
    for key in ("half_angle_deg", "optimal", "graspable_sections", "gsi_sections"):
        assert key in d
    assert set(d["curve"]) >= {"s", "gsi", "graspable", "wrapped"}
    assert set(d["optimal"]) == {"s", "gsi", "limit_at_corner"}
    assert d["discontinuities"][0].keys() == {"s", "before", "after"}
    assert all(type(x) is float for x in d["curve"]["gsi"])
    json.dumps(d, allow_nan=False)
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = c.plot()
    assert ax.get_xlabel().startswith("CCW distance")
    m = gsi.gsi_map(QUAD, 60.0, samples=30)
    m.plot(ax=plt.subplots()[1])
    plt.close("all")


# ---- GsiMap --------------------------------------------------------------------------


def test_map_equals_pairwise_gsi_and_finds_the_best_pair():
    n = 120
    m = gsi.gsi_map(QUAD, 45.0, samples=n)
    c = contacts.sample(QUAD, n)
    i, j = contacts.all_pairs(n)
    r = gsi.gsi_pairs(*c.gather(i, j), math.radians(45.0))
    assert m.gsi.shape == (n, n) and m.gsi.dtype == np.float64
    np.testing.assert_array_equal(m.gsi[i, j], r.gsi)
    np.testing.assert_array_equal(m.graspable[i, j], r.graspable)
    assert np.all(np.diag(m.gsi) == 0) and not np.diag(m.graspable).any()
    best = m.best_pair
    assert best["gsi"] == pytest.approx(m.gsi.max())
    assert m.gsi[m.best_i, m.best_j] == m.gsi.max()
    assert best["s1"] == m.s[m.best_i] and best["s2"] == m.s[m.best_j]
    np.testing.assert_array_equal(m.best_other_gsi, m.gsi.max(axis=1))
    has = m.best_other >= 0
    assert np.array_equal(has, m.gsi.max(axis=1) > 0)
    assert np.all(m.gsi[np.flatnonzero(has), m.best_other[has]] == m.best_other_gsi[has])
    assert np.all(np.isnan(m.best_other_s[~has]))
    # Searching over the base point can only beat the paper's fixed R.
    assert best["gsi"] >= gsi.gsi_curve(QUAD, 45.0, samples=n).gsi.max()


def test_map_chunking_does_not_change_anything():
    a = gsi.gsi_map(QUAD, 30.0, samples=60)
    b = gsi.gsi_map(QUAD, 30.0, samples=60, chunk=97)
    np.testing.assert_array_equal(a.gsi, b.gsi)
    assert a.best_pair == b.best_pair


def test_map_row_is_the_curve_of_that_base_point():
    n = 200
    m = gsi.gsi_map(QUAD, 60.0, samples=n)
    k = 17
    others = np.delete(np.arange(n), k)
    s_rel = np.mod(m.s[others] - m.s[k], QUAD.perimeter)
    order = np.argsort(s_rel)
    c = gsi.gsi_curve(QUAD, 60.0, base=float(m.s[k]), s=s_rel[order])
    np.testing.assert_allclose(c.gsi, m.gsi[k, others[order]], atol=1e-12)


def test_map_of_a_rectangle_finds_straight_across():
    m = gsi.gsi_map(shapes.builtin("rectangle"), 20.0, samples=48)
    assert m.best_pair["gsi"] == pytest.approx(math.tan(math.radians(20)), rel=1e-12)
    d = m.to_dict()
    assert set(d["best_pair"]) == {"s1", "s2", "gsi"} and "gsi" not in d
    assert len(m.to_dict(matrix=True)["gsi"]) == 48


def test_the_ogp_of_a_fine_polygon_lies_on_an_edge_no_sample_falls_on():
    # Found by a hostile-input audit: a regular 1000-gon at 200 samples reported GSI 0.343
    # where the opposite edge's middle, parallel to the base's edge, has tan 20 deg = 0.364:
    # the search stayed on the best sample's own edge. The pieces between its neighbours are
    # searched too.
    n, r = 1000, 10.0
    a = 2 * np.pi * np.arange(n) / n + np.pi / n
    poly = shapes.polygon(np.stack([r * np.cos(a), r * np.sin(a)], 1))
    base = float(poly.corners[0]) + 0.5 * float(poly.corners[1] - poly.corners[0])
    c = gsi.gsi_curve(poly, 20.0, base=base, samples=200)
    assert c.optimal_gsi == pytest.approx(np.tan(np.radians(20.0)), abs=1e-9)
    assert c.optimal_s == pytest.approx(poly.perimeter / 2, abs=1e-6)
