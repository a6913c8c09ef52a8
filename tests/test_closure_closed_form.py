"""Closed-form closure oracles: hand-worked cases, the reference margins, ε against qhull."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from dualgrasp.closure import (
    CLOSURE,
    NO_CLOSURE,
    UNDECIDED,
    closed_form,
    edge_wrenches,
    epsilon_metric,
    grasp_matrix,
    grasp_rank,
    is_degenerate,
    nguyen_margins,
    pair_frames,
    program_optimum,
)
from dualgrasp.errors import ContactError, InputError

REFERENCE = Path(__file__).resolve().parent / "data"  # tests/data/README.md: provenance
L_SHAPE_CSV = REFERENCE / "l-shape-pairs.csv"
BAND = 1e-7  # docs/method.md#oracles: |margin| below this is "boundary"

# L-shape (0,0) (2,0) (2,1) (1,1) (1,2) (0,2): three unit squares, centroid (5/6, 5/6),
# farthest contour points (2, 0) and (0, 2).
L_CENTROID = np.array([5.0 / 6.0, 5.0 / 6.0])
L_RHO = float(np.hypot(2.0 - 5.0 / 6.0, 5.0 / 6.0))


def unit(angle):
    angle = np.asarray(angle, dtype=float)
    return np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def random_pairs(rng, m, flip=0.3):
    """Pairs with normals scattered about the pair line, a share flipped to spread."""
    p1 = rng.uniform(-1, 1, (m, 2))
    p2 = rng.uniform(-1, 1, (m, 2))
    d = p2 - p1
    phi = np.arctan2(d[:, 1], d[:, 0])
    n1 = unit(phi + rng.normal(0, 0.6, m))
    n2 = unit(phi + np.pi + rng.normal(0, 0.6, m))
    f = rng.random(m) < flip
    n1[f] *= -1
    n2[f] *= -1
    return p1, n1, p2, n2


def naive_margins(p1, n1, p2, n2, theta):
    """Straight from docs/method.md#oracles with arccos of normalised dots (fine away from 0 and π)."""
    d = (p2 - p1) / np.linalg.norm(p2 - p1, axis=1)[:, None]

    def ang(u, v):
        return np.arccos(np.clip((u * v).sum(axis=1), -1, 1))

    squeeze = theta - np.maximum(ang(d, n1), ang(-d, n2))
    spread = theta - np.maximum(ang(-d, n1), ang(d, n2))
    dual = theta - np.maximum(
        np.arccos(np.clip(np.abs((d * n1).sum(1)), 0, 1)),
        np.arccos(np.clip(np.abs((d * n2).sum(1)), 0, 1)),
    )
    return squeeze, spread, dual


# --- hand-worked cases -------------------------------------------------------------------


@pytest.mark.parametrize("theta_deg", [10.0, 30.0, 60.0])
def test_antipodal_pair_across_unit_square(theta_deg):
    theta = np.deg2rad(theta_deg)
    p1, n1, p2, n2 = [[0, 0.5]], [[1, 0]], [[1, 0.5]], [[-1, 0]]
    m = nguyen_margins(p1, n1, p2, n2, theta)
    assert m.squeeze[0] == pytest.approx(theta, abs=1e-15)
    assert m.spread[0] == pytest.approx(theta - np.pi, abs=1e-15)
    assert m.dual[0] == pytest.approx(theta, abs=1e-15)
    r = closed_form(p1, n1, p2, n2, theta, [0.5, 0.5], np.sqrt(0.5))
    assert r.verdict.tolist() == [CLOSURE]
    assert r.t_star[0] == pytest.approx(np.tan(theta) / np.sqrt(2), rel=1e-14)
    assert r.epsilon[0] > 0
    assert program_optimum("lp", p1, n1, p2, n2, theta)[0] == pytest.approx(np.tan(theta))
    assert program_optimum("edge_lp", p1, n1, p2, n2, theta)[0] == pytest.approx(0.25)


def test_line_just_outside_the_cone_is_not_closure():
    theta = np.deg2rad(20)
    n1 = unit([theta + 0.01])
    r = closed_form([[0, 0]], n1, [[1, 0]], [[-1, 0]], theta, [0.5, 0], 0.5)
    assert r.squeeze_margin[0] == pytest.approx(-0.01, abs=1e-12)
    assert r.verdict.tolist() == [NO_CLOSURE]
    assert r.t_star.tolist() == [0.0]
    assert r.epsilon.tolist() == [0.0]
    inside = closed_form([[0, 0]], unit([theta - 0.01]), [[1, 0]], [[-1, 0]], theta, [0.5, 0], 0.5)
    assert inside.verdict.tolist() == [CLOSURE]


def test_spread_pair_in_a_notch():
    theta = np.deg2rad(25)
    args = ([[0, 0]], [[-1, 0]], [[1, 0]], [[1, 0]], theta, [0.5, 0], 0.5)
    got = {mode: closed_form(*args, mode=mode) for mode in ("any", "squeeze", "spread")}
    assert got["any"].verdict.tolist() == [CLOSURE]
    assert got["spread"].verdict.tolist() == [CLOSURE]
    assert got["squeeze"].verdict.tolist() == [NO_CLOSURE]
    assert got["any"].spread_margin[0] == pytest.approx(theta)
    assert got["any"].squeeze_margin[0] == pytest.approx(theta - np.pi)
    assert got["squeeze"].t_star.tolist() == [0.0]
    assert got["squeeze"].epsilon.tolist() == [0.0]
    assert got["spread"].epsilon[0] == pytest.approx(got["any"].epsilon[0])


def test_mixed_pair_passes_the_dual_test_but_is_not_closure():
    # docs/method.md#fact-1: normals both along +x, one finger would have to pull.
    m = nguyen_margins([[0, 0]], [[1, 0]], [[1, 0]], [[1, 0]], 0.3)
    assert m.dual[0] == pytest.approx(0.3)
    assert m.mode_margin("any")[0] < 0


def test_theta_zero_and_coincident_contacts_are_degenerate():
    p1 = np.array([[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]])
    p2 = np.array([[1.0, 0.0], [1.0, 1.0], [1.0, 1e-13]])
    n1 = np.array([[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]])
    n2 = -n1
    c, rho = pair_frames(p1, p2)
    r = closed_form(p1, n1, p2, n2, 0.3, c, rho)
    assert r.degenerate.tolist() == [False, True, False]
    assert r.verdict.tolist() == [CLOSURE, UNDECIDED, CLOSURE]
    assert np.isnan(r.t_star[1]) and np.isnan(r.epsilon[1]) and np.isnan(r.margin[1])
    r0 = closed_form(p1, n1, p2, n2, 0.0, c, rho)
    assert r0.degenerate.all()
    assert (r0.verdict == UNDECIDED).all()
    # JSON-safe: NaN of degenerate pairs becomes None
    d = json.loads(json.dumps(r.to_dict(), allow_nan=False))
    assert d["t_star"][1] is None and d["verdict"] == [1, -1, 1] and d["mode"] == "any"


def test_nearly_coincident_contacts_far_from_the_origin_are_degenerate():
    # the difference is rounding noise of the coordinates, though rho (half of it) is "fine"
    p1 = np.array([[1e6, 1e6]])
    p2 = p1 + 1e-8
    _, rho = pair_frames(p1, p2)
    assert is_degenerate(p1, p2, 0.3, rho).tolist() == [True]


def test_grasp_matrix_columns_and_rank():
    p1, n1, p2, n2 = [[0, 0]], [[1, 0]], [[2, 0]], [[-1, 0]]
    G = grasp_matrix(p1, n1, p2, n2, [1, 0], 1.0)
    assert G.shape == (1, 3, 4)
    # columns: n1, t1 = rot90(n1), n2, t2; torque (p - c) × e / rho
    expected = np.array([[1, 0, -1, 0], [0, 1, 0, -1], [0, -1, 0, -1]], dtype=float)
    np.testing.assert_allclose(G[0], expected, atol=1e-15)
    rng = np.random.default_rng(3)
    q1, m1, q2, m2 = random_pairs(rng, 200)
    c, rho = pair_frames(q1, q2)
    assert (grasp_rank(grasp_matrix(q1, m1, q2, m2, c, rho)) == 3).all()
    assert (grasp_rank(edge_wrenches(grasp_matrix(q1, m1, q2, m2, c, rho), 0.2)) == 3).all()
    assert (grasp_rank(edge_wrenches(grasp_matrix(q1, m1, q2, m2, c, rho), 0.0)) == 2).all()
    same = grasp_matrix(q1, m1, q1, m2, q1, 1.0)
    assert (grasp_rank(same) == 2).all()


def test_pair_frames():
    c, rho = pair_frames([[0, 0], [1, 1]], [[2, 0], [1, 1]])
    np.testing.assert_allclose(c, [[1, 0], [1, 1]])
    np.testing.assert_allclose(rho, [1, 0])


# --- input errors ------------------------------------------------------------------------


def test_invalid_inputs_raise_input_errors():
    ok = ([[0, 0]], [[1, 0]], [[1, 0]], [[-1, 0]])
    with pytest.raises(InputError, match="mode must be one of"):
        closed_form(*ok, 0.3, [0, 0], 1.0, mode="pinch")
    with pytest.raises(InputError, match="theta"):
        nguyen_margins(*ok, np.pi / 2)
    with pytest.raises(InputError, match="theta"):
        nguyen_margins(*ok, -0.1)
    with pytest.raises(InputError, match="scalar"):
        nguyen_margins(*ok, [0.1, 0.2])
    with pytest.raises(ContactError, match="n1: row 0 is a zero normal"):
        nguyen_margins([[0, 0]], [[0, 0]], [[1, 0]], [[-1, 0]], 0.3)
    with pytest.raises(ContactError, match="unit vectors"):
        nguyen_margins([[0, 0]], [[0, 2]], [[1, 0]], [[-1, 0]], 0.3)
    with pytest.raises(ContactError, match="non-finite"):
        nguyen_margins([[np.nan, 0]], [[1, 0]], [[1, 0]], [[-1, 0]], 0.3)
    with pytest.raises(InputError, match="rows"):
        nguyen_margins([[0, 0], [1, 1]], [[1, 0]], [[1, 0]], [[-1, 0]], 0.3)
    with pytest.raises(InputError, match="rho must be positive"):
        epsilon_metric(*ok, 0.3, [0, 0], 0.0)
    with pytest.raises(InputError, match="kind"):
        program_optimum("qp", *ok, 0.3)
    with pytest.raises(InputError, match="center"):
        closed_form(*ok, 0.3, [0, 0, 0], 1.0)


def test_empty_input():
    z = np.zeros((0, 2))
    r = closed_form(z, z, z, z, 0.3, [0, 0], 1.0)
    assert r.verdict.shape == (0,) and r.verdict.dtype == np.int8
    assert r.to_dict()["verdict"] == []


# --- against independent definitions -----------------------------------------------------


def test_margins_match_the_arccos_definition_on_random_pairs():
    rng = np.random.default_rng(11)
    p1, n1, p2, n2 = random_pairs(rng, 20_000)
    theta = np.deg2rad(35)
    m = nguyen_margins(p1, n1, p2, n2, theta)
    squeeze, spread, dual = naive_margins(p1, n1, p2, n2, theta)
    # arccos loses ~1e-8 rad near 0 and π; arctan2 does not
    np.testing.assert_allclose(m.squeeze, squeeze, atol=1e-7)
    np.testing.assert_allclose(m.spread, spread, atol=1e-7)
    np.testing.assert_allclose(m.dual, dual, atol=1e-7)
    assert not m.degenerate.any()


def test_margins_are_accurate_near_zero_angle():
    # d along n1 up to 1e-12 rad: arccos would say ~1e-8, arctan2 keeps 1e-12
    n1 = unit([1e-12])
    m = nguyen_margins([[0, 0]], n1, [[1, 0]], [[-1, 0]], 0.2)
    assert m.squeeze[0] == pytest.approx(0.2 - 1e-12, abs=1e-17)


def read_reference():
    if not L_SHAPE_CSV.is_file():
        raise AssertionError(f"reference data missing from the repository: {L_SHAPE_CSV}")
    data = np.genfromtxt(L_SHAPE_CSV, delimiter=",", names=True)
    p1 = np.stack([data["x1"], data["y1"]], axis=1)
    n1 = np.stack([data["nx1"], data["ny1"]], axis=1)
    p2 = np.stack([data["x2"], data["y2"]], axis=1)
    n2 = np.stack([data["nx2"], data["ny2"]], axis=1)
    return data, p1, n1, p2, n2


def test_margins_match_the_reference_l_shape_pairs():
    data, p1, n1, p2, n2 = read_reference()
    thetas = np.unique(data["half_angle_deg"])
    assert set(thetas) == {20.0, 45.0}
    for deg in thetas:
        sel = data["half_angle_deg"] == deg
        m = nguyen_margins(p1[sel], n1[sel], p2[sel], n2[sel], np.deg2rad(deg))
        np.testing.assert_allclose(m.squeeze, data["squeeze_margin_rad"][sel], rtol=0, atol=1e-9)
        np.testing.assert_allclose(m.spread, data["spread_margin_rad"][sel], rtol=0, atol=1e-9)
        np.testing.assert_allclose(m.dual, data["dual_margin_rad"][sel], rtol=0, atol=1e-9)
        r = closed_form(p1[sel], n1[sel], p2[sel], n2[sel], np.deg2rad(deg), L_CENTROID, L_RHO)
        ref_any = np.maximum(data["squeeze_margin_rad"][sel], data["spread_margin_rad"][sel])
        out = np.abs(ref_any) >= BAND
        assert (r.verdict[out] == (ref_any[out] > 0)).all()


def hull_epsilon(W):
    """Distance from the origin to the nearest facet of qhull's hull of the 4 wrenches."""
    hull = ConvexHull(W.T)
    # equations: unit outward normal a and offset b with a·x + b = 0 on the facet, <= 0 inside
    return float(np.min(-hull.equations[:, -1]))


def test_epsilon_matches_convex_hull_facets():
    rng = np.random.default_rng(5)
    p1, n1, p2, n2 = random_pairs(rng, 3000)
    theta = np.deg2rad(30)
    center = np.array([0.1, -0.2])
    rho = 1.5
    r = closed_form(p1, n1, p2, n2, theta, center, rho)
    closure = np.flatnonzero(r.verdict == CLOSURE)
    assert closure.size > 200
    W = edge_wrenches(grasp_matrix(p1, n1, p2, n2, center, rho), theta)
    for i in closure[:300]:
        assert r.epsilon[i] == pytest.approx(hull_epsilon(W[i]), rel=1e-9, abs=1e-12)
    not_closure = r.verdict == NO_CLOSURE
    assert (r.epsilon[not_closure] == 0).all()
    # the origin outside the hull: qhull's nearest facet offset is >= 0 from the outside
    for i in np.flatnonzero(not_closure)[:50]:
        assert hull_epsilon(W[i]) <= 1e-12


def test_closed_form_t_star_is_the_socp_formula():
    rng = np.random.default_rng(8)
    p1, n1, p2, n2 = random_pairs(rng, 5000)
    theta = np.deg2rad(40)
    c, rho = pair_frames(p1, p2)
    for mode in ("any", "squeeze", "spread"):
        r = closed_form(p1, n1, p2, n2, theta, c, rho, mode=mode)
        np.testing.assert_allclose(
            r.t_star, program_optimum("socp", p1, n1, p2, n2, theta, mode=mode), atol=1e-15
        )
        np.testing.assert_array_equal(r.verdict == CLOSURE, r.t_star > 0)


def _fused(p1, n1, p2, n2, theta, rho, mode, slice_size=257):
    """verdict_margins over the pairs (contacts = the pairs' rows), in slices of one scratch."""
    from dualgrasp.closure.fused import MarginScratch, contact_columns, verdict_margins

    m = len(p1)
    cols = contact_columns(np.concatenate([p1, p2]), np.concatenate([n1, n2]))
    out = np.empty(m), np.empty(m), np.empty(m, np.int8), np.empty(m, bool)
    scratch = MarginScratch(slice_size)
    for a in range(0, m, slice_size):
        b = min(a + slice_size, m)
        k = np.arange(a, b)
        r = rho[a:b] if np.ndim(rho) else rho
        verdict_margins(cols, k, k + m, theta, r, mode=mode, margin=out[0][a:b], dual=out[1][a:b],
                        verdict=out[2][a:b], degenerate=out[3][a:b], scratch=scratch)  # fmt: skip
    return out


@pytest.mark.parametrize("mode", ["any", "squeeze", "spread"])
@pytest.mark.parametrize("theta_deg", [0.0, 0.5, 30.0, 80.0])
def test_fused_path_is_closed_form_bit_for_bit(mode, theta_deg):
    # Issue 19: the cross-checker's fused path (gather, scratch, no t*) must give the very
    # bits of closed_form, coincident contacts and exact boundary pairs included.
    rng = np.random.default_rng(19)
    p1, n1, p2, n2 = random_pairs(rng, 3000)
    p2[:40] = p1[:40]  # coincident
    p2[40:80] = p1[40:80] + 1e-15  # within rounding: coincident by the scale test
    # on the boundary: the chord at exactly theta from n1 and from -n2 (a square's opposite sides)
    p1[80:120] = [0.0, 0.5]
    n1[80:120] = [1.0, 0.0]
    p2[80:120] = [1.0, 0.5]
    n2[80:120] = [-1.0, 0.0]
    theta = np.deg2rad(theta_deg)
    c, rho = pair_frames(p1, p2)
    for r in (rho, 1.3):
        ref = closed_form(p1, n1, p2, n2, theta, c, r, mode=mode, epsilon=False)
        margin, dual, verdict, degenerate = _fused(p1, n1, p2, n2, theta, r, mode)
        assert np.array_equal(margin, ref.margin, equal_nan=True)
        assert np.array_equal(dual, ref.dual_margin, equal_nan=True)
        assert np.array_equal(verdict, ref.verdict) and np.array_equal(degenerate, ref.degenerate)
    assert degenerate[:40].all() and (theta_deg == 0 or not degenerate[120:].any())


def test_fused_path_reads_index_progressions_and_lists_alike():
    # Issue 19: an explicit pair list puts pair k at contacts (2k, 2k + 1); the same pairs
    # with the contacts shuffled must give the same bits from the fused kernel's gather.
    from dualgrasp.closure.fused import MarginScratch, contact_columns, verdict_margins

    rng = np.random.default_rng(23)
    m = 4000
    p1, n1, p2, n2 = random_pairs(rng, m)
    p2[:30] = p1[:30]  # coincident
    P, N = np.empty((2 * m, 2)), np.empty((2 * m, 2))
    P[0::2], P[1::2], N[0::2], N[1::2] = p1, p2, n1, n2
    perm = rng.permutation(2 * m)
    where = np.empty(2 * m, dtype=np.intp)
    where[perm] = np.arange(2 * m)  # contact c sits at row where[c] of the shuffled list
    k = np.arange(m)
    theta = np.deg2rad(27)
    c, rho = pair_frames(p1, p2)

    def run(cols, i, j):
        out = np.empty(m), np.empty(m), np.empty(m, np.int8), np.empty(m, bool)
        verdict_margins(cols, i, j, theta, rho, mode="any", margin=out[0], dual=out[1],
                        verdict=out[2], degenerate=out[3], scratch=MarginScratch(m))  # fmt: skip
        return out

    strided = run(contact_columns(P, N), 2 * k, 2 * k + 1)
    taken = run(contact_columns(P[perm], N[perm]), where[2 * k], where[2 * k + 1])
    for a, b in zip(strided, taken, strict=True):
        assert np.array_equal(a, b, equal_nan=True)
    ref = closed_form(p1, n1, p2, n2, theta, c, rho, epsilon=False)
    assert np.array_equal(strided[2], ref.verdict) and strided[3][:30].all()


def _near_ties(rng, k, theta):
    """Pairs whose chord makes theta +- 0 to 1e-11 rad with n1 and with -n2 (either side)."""
    off = rng.choice([-1.0, 1.0], (2, k)) * rng.choice([0.0, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11], (2, k))  # fmt: skip
    d = rng.normal(size=(k, 2)) * rng.uniform(0.1, 3.0, (k, 1))
    u = d / np.linalg.norm(d, axis=1, keepdims=True)

    def turn(v, ang):
        return np.c_[np.cos(ang) * v[:, 0] - np.sin(ang) * v[:, 1], np.sin(ang) * v[:, 0] + np.cos(ang) * v[:, 1]]  # fmt: skip

    side = rng.choice([-1.0, 1.0], (2, k))
    p1 = rng.uniform(-1, 1, (k, 2))
    n1, n2 = turn(u, side[0] * (theta + off[0])), turn(-u, side[1] * (theta + off[1]))
    flip = rng.random(k) < 0.5  # spreading pairs: both normals reversed
    n1[flip], n2[flip] = -n1[flip], -n2[flip]
    return p1, n1, p1 + d, n2


@pytest.mark.parametrize("mode", ["any", "squeeze", "spread"])
@pytest.mark.parametrize("theta_deg", [0.0, 10.0, 30.0, 60.0, 89.0])
def test_verdicts_without_margins_are_the_margins_signs(mode, theta_deg):
    # Issue 25: the cross-checker's verdicts come from dots and crosses (closure_verdicts) and
    # must be the signs of the margins bit for bit, pairs a few ulps from a tie included:
    # those within VERDICT_GUARD are handed to the margin, and some must be.
    from dualgrasp.closure.fused import closes_xy, closure_verdicts, contact_columns

    rng = np.random.default_rng(25)
    theta = np.deg2rad(theta_deg)
    sets = [random_pairs(rng, 3000), _near_ties(rng, 6000, theta)]
    p1, n1, p2, n2 = (np.concatenate(v) for v in zip(*sets, strict=True))
    p2[:40] = p1[:40]  # coincident
    p2[40:80] = p1[40:80] + 1e-15
    c, rho = pair_frames(p1, p2)
    m = len(p1)
    ref = closed_form(p1, n1, p2, n2, theta, c, rho, mode=mode, epsilon=False)
    cols = contact_columns(np.concatenate([p1, p2]), np.concatenate([n1, n2]))
    v, d = np.empty(m, np.int8), np.empty(m, bool)
    k = np.arange(m)
    near = closure_verdicts(cols, k, k + m, theta, rho, mode=mode, verdict=v, degenerate=d)
    np.testing.assert_array_equal(v, ref.verdict)
    np.testing.assert_array_equal(d, ref.degenerate)
    if theta_deg > 0:
        assert 100 < near < 6000  # the margin decided the ties, and only them
        assert (ref.verdict[3000:] == CLOSURE).any() and (ref.verdict[3000:] == 0).any()
    # The robustness estimators' form of the same test (theta per pair), ties included.
    x = closes_xy(p1[:, 0], p1[:, 1], n1[:, 0], n1[:, 1], p2[:, 0], p2[:, 1], n2[:, 0], n2[:, 1],
                  np.full(m, theta), mode)  # fmt: skip
    ok = ~ref.degenerate
    np.testing.assert_array_equal(x[ok], ref.verdict[ok] == CLOSURE)
    # Normals need not be unit (scaling one changes the margin's last bits, so away from ties).
    x3 = closes_xy(p1[:, 0], p1[:, 1], 3 * n1[:, 0], 3 * n1[:, 1], p2[:, 0], p2[:, 1], n2[:, 0], n2[:, 1],
                   theta, mode)  # fmt: skip
    np.testing.assert_array_equal(x3[80:3000], ref.verdict[80:3000] == CLOSURE)


def test_closes_xy_broadcasts_and_is_false_on_coincident_contacts():
    from dualgrasp.closure.fused import closes_xy

    z = np.zeros((3, 1))
    got = closes_xy(z, z, 1.0, 0.0, np.ones((1, 4)), np.array([0.0, 0.2, 0.9, 0.0]), -1.0, 0.0, 0.3)
    assert got.shape == (3, 4)
    # tan(0.3) = 0.309: a chord 0.2 off the normal line closes, 0.9 does not
    assert got.tolist() == [[True, True, False, True]] * 3
    assert closes_xy(0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.3).tolist() is False
