"""The paper's dual-space test: worked numbers of Figs. 2 and 4, and agreement with the
sign-blind closed form (docs/method.md#fact-1) on every pair of many shapes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dualgrasp import closure
from dualgrasp.dual import construction as dual
from dualgrasp.dual.construction import PairStatus
from dualgrasp.geometry import contacts, shapes

TH20 = math.radians(20.0)


def one(x):
    return np.array([x], dtype=float)


def test_fig4_base_segment_and_h_ratio():
    # Fig. 4: theta = 30 deg. y_R = 1: R' ends at (+-0.5774, 1); y_R = 5: (+-0.1155, 0.2).
    th = math.radians(30.0)
    for y_r, a, b in ((1.0, 0.5774, 1.0), (5.0, 0.1155, 0.2)):
        seg = dual.cone_segment(one([0.0, y_r]), one([1.0, 0.0]), th)[0]
        assert seg[:, 0] == pytest.approx([a, -a], abs=5e-5)
        assert seg[:, 1] == pytest.approx([b, b])
        assert seg[0, 0] / seg[0, 1] == pytest.approx(0.5774, abs=5e-5)  # h of eq. (3)
    # The same through the whole test: dual_test reports R' for y_R = 1.
    # (P = (2, 3) keeps its cone clear of the origin, so no translation changes b0.)
    r = dual.dual_test(one([0, 1]), one([1, 0]), one([2, 3]), one([-1, 0]), th, 1.0)
    assert r.translation[0] == 0.0
    assert r.base_segment[0, :, 0] == pytest.approx([0.57735, -0.57735], abs=1e-5)


def fig2(y, th=TH20):
    """R = (0, 5), normal +x; homologous points on the opposite side x = 2 (normal -x)."""
    y = np.atleast_1d(np.asarray(y, float))
    m = len(y)
    R, nR = np.tile([0.0, 5.0], (m, 1)), np.tile([1.0, 0.0], (m, 1))
    P, nP = np.stack([np.full(m, 2.0), y], 1), np.tile([-1.0, 0.0], (m, 1))
    return R, nR, P, nP


def test_fig2_b_and_d_touch_the_ends_and_c_bisects():
    # Fig. 2: B = (2, 5.73) and D = (2, 4.27) are the edges of R's cone on x = 2.
    h = 2.0 * math.tan(TH20)
    assert 5 + h == pytest.approx(5.73, abs=5e-3) and 5 - h == pytest.approx(4.27, abs=5e-3)
    for method in (dual.dual_test, dual.dual_projective):
        r = method(*fig2([5 + h, 5.0, 5 - h]), TH20)
        assert r.verdict.tolist() == [True, True, True]
        a_end = 5.0**-1 * math.tan(TH20)
        # B' and D' touch the ends of R' (the intersection is an end point), C' bisects it.
        assert r.point[:, 0] == pytest.approx([-a_end, 0.0, a_end], abs=1e-12)
        assert r.point[:, 1] == pytest.approx([0.2, 0.2, 0.2])
        beyond = method(*fig2([5 + h + 1e-6, 5 - h - 1e-6, 7.0, 3.0]), TH20)
        assert not beyond.verdict.any()


def test_placement_puts_r_on_the_y_axis_with_normal_plus_x():
    rng = np.random.default_rng(1)
    ang = rng.uniform(0, 2 * np.pi, 50)
    nb = np.stack([np.cos(ang), np.sin(ang)], 1)
    pb = rng.normal(size=(50, 2))
    P, nP = dual.place(pb, nb, pb, nb, 5.0)  # placing R itself
    assert P == pytest.approx(np.tile([0.0, 5.0], (50, 1)))
    assert nP == pytest.approx(np.tile([1.0, 0.0], (50, 1)))


def test_translation_follows_the_paper_direction_and_frees_the_cone():
    th = math.radians(30.0)
    # A point whose cone contains the origin, normal pointing up (+y): paper moves -y.
    P, nP = one([2.0, 1.0]), one([0.8944, 0.4472])
    assert dual.origin_in_cone(P, nP, th)[0]
    t, unresolved, insufficient = dual.solve_translation(P, nP, th, 5.0)
    assert t[0] < 0 and not unresolved[0] and not insufficient[0]
    Q = P + np.array([0.0, t[0]])
    assert not dual.origin_in_cone(Q, nP, th, margin=0.04)[0]
    # Normal pointing down: the paper moves +y.
    t2, _, _ = dual.solve_translation(one([2.0, 1.0]), one([-0.8944, -0.4472]), th, 5.0)
    assert t2[0] > 0


def test_paper_rule_insufficient_pairs_are_moved_the_other_way_or_unresolved_if_strict():
    # Q = (1, -1), normal along (-1, 1)/sqrt2 (points up: the paper moves down). The cone
    # of lines within 60 deg of the -45 deg line spans [-105, 15] deg: moving down turns
    # OQ toward the vertical, which stays inside; moving up frees it at 15 deg.
    th = math.radians(60.0)
    P, nP = one([1.0, -1.0]), one([-1.0, 1.0]) / math.sqrt(2)
    t, unresolved, insufficient = dual.solve_translation(P, nP, th, 5.0)
    assert insufficient[0] and not unresolved[0] and t[0] > 0
    # Smallest |t| with the clearance: OQ at 15 deg + ORIGIN_TARGET.
    assert t[0] == pytest.approx(math.tan(math.radians(15.0) + dual.ORIGIN_TARGET) + 1.0)
    t_s, unresolved_s, _ = dual.solve_translation(P, nP, th, 5.0, strict=True)
    assert unresolved_s[0] and np.isnan(t_s[0])


def test_point_on_the_y_axis_with_vertical_in_cone_is_unresolved():
    # Base R = (0, 5); P = (0, 2) with normal (0, 1): the line RP is vertical, in P's cone.
    r = dual.dual_test(one([0, 5]), one([1, 0]), one([0, 2]), one([0, 1]), TH20)
    assert r.status.tolist() == [PairStatus.ORIGIN_UNRESOLVED]
    assert not r.verdict[0]


def test_degenerate_cases():
    # theta = 0 (frictionless) and coincident contacts: status degenerate, no exception.
    r0 = dual.dual_test(*fig2([5.0]), 0.0)
    assert r0.status.tolist() == [PairStatus.DEGENERATE]
    rc = dual.dual_test(one([1, 1]), one([0, 1]), one([1, 1]), one([0, 1]), TH20)
    assert rc.status.tolist() == [PairStatus.DEGENERATE]
    rp = dual.dual_projective(one([1, 1]), one([0, 1]), one([1, 1]), one([0, 1]), TH20)
    assert rp.status.tolist() == [PairStatus.DEGENERATE]


def test_corner_flags_become_corner_status():
    r = dual.dual_test(*fig2([5.0]), TH20, corner_other=[True])
    assert r.status.tolist() == [PairStatus.CORNER]
    # The verdict field stays the geometric one (C = (2, 5) is graspable); the coded verdict,
    # as dual_verdicts gives it, is refused.
    assert r.verdict.tolist() == [True] and r.coded()[0].tolist() == [-1]
    v, status, _ = dual.dual_verdicts(*fig2([5.0]), TH20, corner_other=[True])
    assert v.tolist() == [-1] and status.tolist() == [PairStatus.CORNER]


def test_an_unresolved_pair_reports_no_translation_point_or_homologous_segment():
    # As test_point_on_the_y_axis_with_vertical_in_cone_is_unresolved, next to a graspable pair.
    r = dual.dual_test(
        np.array([[0.0, 5.0]] * 2), np.array([[1.0, 0.0]] * 2),
        np.array([[0.0, 2.0], [2.0, 5.0]]), np.array([[0.0, 1.0], [-1.0, 0.0]]), TH20,
    )  # fmt: skip
    assert r.status.tolist() == [PairStatus.ORIGIN_UNRESOLVED, PairStatus.OK]
    assert r.verdict.tolist() == [False, True]
    assert np.isnan(r.translation[0]) and r.translation[1] == 0.0
    assert r.b0.tolist() == [0.2, 0.2]  # 1 / y_R, untranslated
    assert np.isnan(r.other_segment[0]).all() and np.isfinite(r.other_segment[1]).all()
    assert np.isnan(r.point[0]).all() and r.point[1] == pytest.approx([0.0, 0.2])
    assert r.base_segment[0].tolist() == r.base_segment[1].tolist()


def test_detail_false_leaves_out_the_points_only():
    th = math.radians(30.0)
    p1, n1, p2, n2 = pairs_of("L-shape", 60)
    full, brief = dual.dual_test(p1, n1, p2, n2, th), dual.dual_test(p1, n1, p2, n2, th, detail=False)  # fmt: skip
    assert np.isnan(brief.point).all() and brief.point.shape == full.point.shape
    assert np.isfinite(full.point[full.verdict]).all() and full.verdict.any()
    for f in ("verdict", "status", "translation", "b0", "base_segment", "other_segment", "paper_rule_insufficient"):  # fmt: skip
        assert np.array_equal(getattr(full, f), getattr(brief, f), equal_nan=True), f


CONVEX = [
    "paper-quadrangle",
    "square",
    "rectangle",
    "triangle",
    "hexagon",
    "ellipse",
    "disk",
    "superellipse",
]
NONCONVEX = ["L-shape", "star", "comb", "blob"]


def pairs_of(name, n=200):
    sh = shapes.builtin(name)
    c = contacts.sample(sh, n)
    i, j = contacts.all_pairs(n)
    return c.gather(i, j)


@pytest.mark.parametrize("name", CONVEX)
@pytest.mark.parametrize("deg", [20.0, 30.0, 60.0])
def test_literal_and_projective_agree_on_every_pair_of_convex_shapes(name, deg):
    th = math.radians(deg)
    p1, n1, p2, n2 = pairs_of(name)
    lit = dual.dual_test(p1, n1, p2, n2, th)
    proj = dual.dual_projective(p1, n1, p2, n2, th)
    assert (lit.status == PairStatus.OK).all()
    assert np.array_equal(lit.verdict, proj.verdict)
    margin = closure.sign_blind_margin(p1, n1, p2, n2, th)
    outside = np.abs(margin) > 1e-9
    assert np.array_equal(lit.verdict[outside], margin[outside] > 0)
    if name == "triangle" and deg < 30:
        # By hand: the sides of an equilateral triangle meet at 60 deg, so no line lies
        # within 20 deg of two side normals.
        assert not lit.verdict.any()
    else:
        assert 0 < lit.verdict.sum() < len(lit.verdict)  # the test is not trivially constant


@pytest.mark.parametrize("name", NONCONVEX)
@pytest.mark.parametrize("deg", [20.0, 45.0, 60.0])
def test_literal_and_projective_agree_on_non_convex_shapes_where_decided(name, deg):
    th = math.radians(deg)
    p1, n1, p2, n2 = pairs_of(name)
    lit = dual.dual_test(p1, n1, p2, n2, th)
    proj = dual.dual_projective(p1, n1, p2, n2, th)
    ok = lit.status == PairStatus.OK
    assert np.array_equal(lit.verdict[ok], proj.verdict[ok])
    margin = closure.sign_blind_margin(p1, n1, p2, n2, th)
    outside = ok & (np.abs(margin) > 1e-9)
    assert np.array_equal(lit.verdict[outside], margin[outside] > 0)


def test_reference_dual_margins_match_the_independent_implementation(reference_dir):
    import csv

    rows = list(csv.DictReader(open(reference_dir / "l-shape-pairs.csv")))
    a = np.array([[float(r[k]) for k in ("x1", "y1", "nx1", "ny1", "x2", "y2", "nx2", "ny2", "half_angle_deg", "dual_margin_rad")] for r in rows])  # fmt: skip
    p1, n1, p2, n2 = a[:, 0:2], a[:, 2:4], a[:, 4:6], a[:, 6:8]
    for deg in np.unique(a[:, 8]):
        k = a[:, 8] == deg
        th = math.radians(deg)
        margin = closure.sign_blind_margin(p1[k], n1[k], p2[k], n2[k], th)
        assert margin == pytest.approx(a[k, 9], abs=1e-9)
        lit = dual.dual_test(p1[k], n1[k], p2[k], n2[k], th)
        ok = (lit.status == PairStatus.OK) & (np.abs(a[k, 9]) > 1e-9)
        assert np.array_equal(lit.verdict[ok], a[k, 9][ok] > 0)


@given(
    seed=st.integers(0, 2**32 - 1),
    deg=st.floats(1.0, 85.0),
    y_r=st.sampled_from([0.5, 1.0, 5.0, -3.0, 40.0]),
)
def test_random_pairs_literal_equals_closed_form_outside_the_band(seed, deg, y_r):
    rng = np.random.default_rng(seed)
    m = 400
    p1, p2 = rng.uniform(-5, 5, (m, 2)), rng.uniform(-5, 5, (m, 2))
    a1, a2 = rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    n1 = np.stack([np.cos(a1), np.sin(a1)], 1)
    n2 = np.stack([np.cos(a2), np.sin(a2)], 1)
    th = math.radians(deg)
    lit = dual.dual_test(p1, n1, p2, n2, th, y_r)
    proj = dual.dual_projective(p1, n1, p2, n2, th, y_r)
    margin = closure.sign_blind_margin(p1, n1, p2, n2, th)
    ok = (lit.status == PairStatus.OK) & (np.abs(margin) > 1e-9)
    assert np.array_equal(lit.verdict[ok], margin[ok] > 0)
    assert np.array_equal(proj.verdict[np.abs(margin) > 1e-9], margin[np.abs(margin) > 1e-9] > 0)


def test_dual_test_does_not_depend_on_the_inputs_memory_layout():
    # Issue 19: the construction works on column-major copies of its inputs; C-order,
    # Fortran-order and strided views of the same pairs must give the same bits.
    from dualgrasp.dual.construction import dual_test as literal

    rng = np.random.default_rng(5)
    m = 2000
    p1, p2 = rng.uniform(-1, 1, (m, 2)), rng.uniform(-1, 1, (m, 2))
    a1, a2 = rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    n1, n2 = np.stack([np.cos(a1), np.sin(a1)], 1), np.stack([np.cos(a2), np.sin(a2)], 1)
    wide = np.concatenate([p1, n1, p2, n2], axis=1)  # (m, 8): views with a stride of 64 bytes
    layouts = [
        (p1, n1, p2, n2),
        tuple(np.asfortranarray(x) for x in (p1, n1, p2, n2)),
        (wide[:, 0:2], wide[:, 2:4], wide[:, 4:6], wide[:, 6:8]),
    ]
    fields = ("verdict", "status", "point", "translation", "b0", "base_segment", "other_segment")
    ref = literal(*layouts[0], 0.4)
    assert 0 < ref.verdict.sum() < m and (ref.translation != 0).any()  # both verdicts, translations
    for arrays in layouts[1:]:
        r = literal(*arrays, 0.4)
        for f in fields:
            assert np.array_equal(getattr(r, f), getattr(ref, f), equal_nan=True), f


@pytest.mark.parametrize("name", ["paper-quadrangle", "star", "comb", "disk"])
def test_verdicts_read_in_place_are_those_of_the_gathered_pairs(name):
    # Issue 25: the cross-checker reads pairs (i, j) of the contacts in place
    # (dual_verdicts_at); the values must be dual_verdicts' on the gathered pairs, bit for
    # bit: corners (one with a NaN normal), coincident contacts and pairs that need a
    # translation.
    c = contacts.sample(shapes.builtin(name), 90)
    p, n, corner = c.p.copy(), c.n.copy(), c.corner.copy()
    corner[::11] = True
    n[5], corner[5] = np.nan, True  # a corner has no normal
    p[7] = p[8]
    c = contacts.Contacts(c.s, p, n, corner)
    i, j = contacts.all_pairs(len(c))
    for deg in (0.0, 12.0, 30.0, 80.0):
        th = np.radians(deg)
        kw = {"corner_base": corner[i], "corner_other": corner[j]}
        for strict in (False, True):
            want = dual.dual_verdicts(*c.gather(i, j), th, 5.0, strict=strict, **kw)
            got = dual.dual_verdicts_at(c.columns(), corner, i, j, th, 5.0, strict=strict)
            for w, g in zip(want, got, strict=True):
                assert w.dtype == g.dtype and w.tobytes() == g.tobytes()
        want = dual.dual_projective_verdicts(*c.gather(i, j), th, 5.0, **kw)
        got = dual.dual_projective_verdicts_at(c.columns(), corner, i, j, th, 5.0)
        for w, g in zip(want, got, strict=True):
            assert w.dtype == g.dtype and w.tobytes() == g.tobytes()
    assert (want[1] == dual.PairStatus.CORNER).any()


@pytest.mark.parametrize("deg", [10.0, 30.0, 45.0, 60.0])
def test_a_chord_half_an_rtol_outside_a_cone_edge_touches_in_both_dual_tests(deg):
    # docs/method.md#fact-1-tolerances: touching counts, within the predicates' relative
    # tolerance (RTOL = 1e-12). R at the origin with normal +x, P on the line at theta + d
    # from it (d = RTOL / 2, both sides), P's normal back along the chord (well inside its
    # cone): both dual tests must call it graspable, at any distance. Measured: the
    # projective test touches up to about 1-3 RTOL here and the literal up to about 10; a
    # norm of its tolerance that lost a term (a mutant, seed 47) touched only below 0.5.
    from dualgrasp.dual.projective import dual_projective
    from dualgrasp.geometry.segments import RTOL

    theta = math.radians(deg)
    a = np.array([1.0, -1.0]) * (theta + 0.5 * RTOL)
    for length in (0.5, 1.0, 3.0, 10.0):
        P = length * np.column_stack([np.cos(a), np.sin(a)])
        nP = -P / np.linalg.norm(P, axis=1, keepdims=True)
        R, nR = np.zeros((2, 2)), np.tile([1.0, 0.0], (2, 1))
        assert dual_projective(R, nR, P, nP, theta).verdict.all()
        assert dual.dual_test(R, nR, P, nP, theta).verdict.all()
    # and beyond the tolerance, 1e-9 rad outside, neither touches
    a = np.array([1.0, -1.0]) * (theta + 1e-9)
    P = np.column_stack([np.cos(a), np.sin(a)])
    nP = -P
    assert not dual_projective(
        np.zeros((2, 2)), np.tile([1.0, 0.0], (2, 1)), P, nP, theta
    ).verdict.any()
    assert not dual.dual_test(
        np.zeros((2, 2)), np.tile([1.0, 0.0], (2, 1)), P, nP, theta
    ).verdict.any()


@pytest.mark.parametrize(
    "rows, base_height", [("0,-1,0,1,0,1,0,-1", 1e10), ("0,0,1,0,3e-9,0,-1,0", 5.0)]
)
def test_a_pair_coincident_only_at_the_dual_scale_is_degenerate_not_unexplained(tmp_path, capsys, rows, base_height):  # fmt: skip
    # Found by two audits: contacts 2 apart with y_R = 1e10, or 3e-9 apart with y_R = 5, are
    # coincident in the dual tests' placed frame (y_R among the coordinates) and not in the
    # closed form's; the cross-checker took 'degenerate' from the closed form only, so the
    # pair was 'unexplained' and the gate failed on a correct pair.
    import json

    from dualgrasp.cli import main

    f = tmp_path / "c.csv"
    f.write_text(f"x1,y1,nx1,ny1,x2,y2,nx2,ny2\n{rows}\n")
    assert main(["check", "--contacts", str(f), "--angle", "20", "--base-height", repr(base_height), "--json"]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    assert out["causes"]["degenerate"] == 1 and out["unexplained"] == 0


@pytest.mark.parametrize(
    "deg, target", [(30.0, 0.05), (88.0, (math.pi - 2 * math.radians(88.0)) / 4)]
)
def test_the_translation_lands_the_documented_clearance_beyond_the_cone(deg, target):
    # docs/method.md#translation-rule: 0.05 rad beyond the cone's edge, (180 - 2 theta) / 4
    # for very wide cones; a P at 45 degrees whose normal is along OP (the line through the
    # origin is in its cone), far from the vertical's cap.
    from dualgrasp.dual.construction import solve_translation

    th = math.radians(deg)
    P = np.array([[2.0, 2.0]])
    t, unresolved, _ = solve_translation(P, P / np.linalg.norm(P), th)
    assert not unresolved[0]
    a_q = math.atan((2.0 + t[0]) / 2.0)
    beyond = abs((a_q - math.pi / 4 + math.pi / 2) % math.pi - math.pi / 2) - th
    assert beyond == pytest.approx(target, abs=1e-12)
