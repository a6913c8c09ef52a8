"""LP / SOCP / edge-LP oracles on both solver paths against the closed forms (docs/method.md#oracles)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from dualgrasp.closure import (
    CLOSURE,
    NO_CLOSURE,
    STATUS_NAMES,
    UNDECIDED,
    build_program,
    clarabel_backend,
    nguyen_margins,
    pair_frames,
    program_optimum,
    solve_pairs,
)
from dualgrasp.closure.cvxpy_backend import ParametrisedProgram
from dualgrasp.config import TAU
from dualgrasp.errors import InputError

REFERENCE = Path(__file__).resolve().parent / "data"  # tests/data/README.md: provenance
L_SHAPE_CSV = REFERENCE / "l-shape-pairs.csv"
L_CENTROID = np.array([5.0 / 6.0, 5.0 / 6.0])
L_RHO = float(np.hypot(2.0 - 5.0 / 6.0, 5.0 / 6.0))
BAND = 1e-7  # docs/method.md#oracles: |margin| below this is "boundary", not a disagreement
MODES = ("any", "squeeze", "spread")
KINDS = ("socp", "lp", "edge_lp")
SOLVED = STATUS_NAMES.index("Solved")


def unit(angle):
    angle = np.asarray(angle, dtype=float)
    return np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def random_pairs(seed, m, flip=0.3):
    """Pairs with normals scattered about the pair line, a share flipped to spread; a
    torque frame away from the pairs so that the torque rows are not trivial."""
    rng = np.random.default_rng(seed)
    p1 = rng.uniform(-1, 1, (m, 2))
    p2 = rng.uniform(-1, 1, (m, 2))
    d = p2 - p1
    phi = np.arctan2(d[:, 1], d[:, 0])
    n1 = unit(phi + rng.normal(0, 0.6, m))
    n2 = unit(phi + np.pi + rng.normal(0, 0.6, m))
    f = rng.random(m) < flip
    n1[f] *= -1
    n2[f] *= -1
    center = np.array([0.2, -0.1])
    rho = 1.6
    return p1, n1, p2, n2, center, rho


THETA = np.deg2rad(28)


# --- optimum values ----------------------------------------------------------------------


def test_direct_socp_optimum_equals_closed_form_on_10k_pairs():
    p1, n1, p2, n2, c, rho = random_pairs(1, 10_000)
    r = solve_pairs("socp", p1, n1, p2, n2, THETA, c, rho)
    assert (r.status == SOLVED).all()
    ref = program_optimum("socp", p1, n1, p2, n2, THETA)
    np.testing.assert_allclose(r.t, ref, rtol=0, atol=1e-6)
    assert 0.2 < (ref > 0).mean() < 0.8  # a real mix of closure and not


@pytest.mark.parametrize("kind", ["lp", "edge_lp"])
def test_direct_lp_optima_equal_their_closed_forms(kind):
    p1, n1, p2, n2, c, rho = random_pairs(2, 3000)
    for mode in MODES:
        r = solve_pairs(kind, p1, n1, p2, n2, THETA, c, rho, mode=mode)
        assert (r.status == SOLVED).all()
        ref = program_optimum(kind, p1, n1, p2, n2, THETA, mode=mode)
        np.testing.assert_allclose(r.t, ref, rtol=0, atol=1e-6)


def test_cvxpy_optima_equal_closed_forms():
    p1, n1, p2, n2, c, rho = random_pairs(3, 300)
    for kind in KINDS:
        r = solve_pairs(kind, p1, n1, p2, n2, THETA, c, rho, backend="cvxpy")
        assert (r.status == SOLVED).all()
        assert r.backend == "cvxpy"
        ref = program_optimum(kind, p1, n1, p2, n2, THETA)
        np.testing.assert_allclose(r.t, ref, rtol=0, atol=1e-6)


def test_optimum_does_not_depend_on_the_torque_frame():
    p1, n1, p2, n2, _, _ = random_pairs(4, 500)
    c, rho = pair_frames(p1, p2)
    a = solve_pairs("socp", p1, n1, p2, n2, THETA, c, rho)
    b = solve_pairs("socp", p1, n1, p2, n2, THETA, [3.0, -2.0], 5.0)
    np.testing.assert_allclose(a.t, b.t, atol=1e-7)


# --- verdicts ----------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("mode", MODES)
def test_direct_verdicts_equal_closed_form_outside_band(kind, mode):
    p1, n1, p2, n2, c, rho = random_pairs(10, 2000)
    r = solve_pairs(kind, p1, n1, p2, n2, THETA, c, rho, mode=mode)
    margin = nguyen_margins(p1, n1, p2, n2, THETA).mode_margin(mode)
    out = np.abs(margin) >= BAND
    assert (r.verdict[out] == np.where(margin[out] > 0, CLOSURE, NO_CLOSURE)).all()
    assert r.verdict.dtype == np.int8


@pytest.mark.parametrize("kind", KINDS)
def test_cvxpy_verdicts_equal_closed_form_outside_band(kind):
    p1, n1, p2, n2, c, rho = random_pairs(12, 120)
    m = nguyen_margins(p1, n1, p2, n2, THETA)
    for mode in MODES:
        r = solve_pairs(kind, p1, n1, p2, n2, THETA, c, rho, mode=mode, backend="cvxpy")
        margin = m.mode_margin(mode)
        out = np.abs(margin) >= BAND
        assert (r.verdict[out] == (margin[out] > 0)).all()


def near_boundary_pairs(seed, m, theta):
    """Pairs whose worse contact sits 1e-7 to 1e-4 rad inside or outside its cone."""
    rng = np.random.default_rng(seed)
    phi = rng.uniform(0, 2 * np.pi, m)
    p1 = rng.uniform(-1, 1, (m, 2))
    p2 = p1 + rng.uniform(0.1, 3, m)[:, None] * unit(phi)
    delta = rng.choice([-1, 1], m) * 10 ** rng.uniform(-7, -4, m)
    worst = rng.integers(0, 2, m)
    spare = rng.uniform(0, theta - np.abs(delta))
    a1 = np.where(worst == 0, theta - delta, spare)
    a2 = np.where(worst == 1, theta - delta, spare)
    n1 = unit(phi + rng.choice([-1, 1], m) * a1)
    n2 = unit(phi + np.pi + rng.choice([-1, 1], m) * a2)
    f = rng.random(m) < 0.5
    n1[f] *= -1
    n2[f] *= -1
    return p1, n1, p2, n2


@pytest.mark.parametrize("theta_deg", [3.0, 45.0, 85.0])
def test_tau_separates_pairs_just_outside_the_band(theta_deg):
    # the hardest honest case for TAU: margins of 1e-7..1e-4 rad on either side
    theta = np.deg2rad(theta_deg)
    p1, n1, p2, n2 = near_boundary_pairs(int(theta_deg), 1500, theta)
    margin = nguyen_margins(p1, n1, p2, n2, theta).mode_margin("any")
    out = np.abs(margin) >= BAND
    for kind in KINDS:
        r = solve_pairs(kind, p1, n1, p2, n2, theta, [0.0, 0.0], 2.0)
        decided = out & (r.verdict != UNDECIDED)
        assert (r.verdict[decided] == (margin[decided] > 0)).all(), kind
        assert (r.verdict == UNDECIDED).mean() < 0.01, kind


def read_reference():
    if not L_SHAPE_CSV.is_file():
        raise AssertionError(f"reference data missing from the repository: {L_SHAPE_CSV}")
    data = np.genfromtxt(L_SHAPE_CSV, delimiter=",", names=True)
    p1 = np.stack([data["x1"], data["y1"]], axis=1)
    n1 = np.stack([data["nx1"], data["ny1"]], axis=1)
    p2 = np.stack([data["x2"], data["y2"]], axis=1)
    n2 = np.stack([data["nx2"], data["ny2"]], axis=1)
    return data, p1, n1, p2, n2


@pytest.mark.parametrize("backend", ["direct", "cvxpy"])
def test_solver_verdicts_match_the_reference_l_shape_pairs(backend):
    data, p1, n1, p2, n2 = read_reference()
    for deg in np.unique(data["half_angle_deg"]):
        sel = data["half_angle_deg"] == deg
        ref = np.maximum(data["squeeze_margin_rad"][sel], data["spread_margin_rad"][sel])
        out = np.abs(ref) >= BAND
        kinds = KINDS if backend == "direct" else ("socp", "edge_lp")
        for kind in kinds:
            r = solve_pairs(
                kind,
                p1[sel],
                n1[sel],
                p2[sel],
                n2[sel],
                np.deg2rad(deg),
                L_CENTROID,
                L_RHO,
                backend=backend,
            )
            assert (r.status[out] == SOLVED).all()
            assert (r.verdict[out] == (ref[out] > 0)).all(), (kind, deg)


# --- hand-worked cases on the solvers ----------------------------------------------------


@pytest.mark.parametrize("backend", ["direct", "cvxpy"])
def test_hand_worked_pairs(backend):
    theta = np.deg2rad(30)
    square = ([[0, 0.5]], [[1, 0]], [[1, 0.5]], [[-1, 0]], theta, [0.5, 0.5], np.sqrt(0.5))
    r = solve_pairs("socp", *square, backend=backend)
    assert r.t[0] == pytest.approx(np.tan(theta) / np.sqrt(2), abs=1e-7)
    t_lp = solve_pairs("lp", *square, backend=backend).t[0]
    assert t_lp == pytest.approx(np.tan(theta), abs=1e-7)
    t_edge = solve_pairs("edge_lp", *square, backend=backend).t[0]
    assert t_edge == pytest.approx(0.25, abs=1e-7)
    outside = ([[0, 0]], unit([theta + 0.01]), [[1, 0]], [[-1, 0]], theta, [0.5, 0], 0.5)
    notch = ([[0, 0]], [[-1, 0]], [[1, 0]], [[1, 0]], theta, [0.5, 0], 0.5)
    for kind in KINDS:
        assert solve_pairs(kind, *outside, backend=backend).verdict.tolist() == [NO_CLOSURE]
        got = {m: solve_pairs(kind, *notch, mode=m, backend=backend).verdict[0] for m in MODES}
        assert got == {"any": CLOSURE, "spread": CLOSURE, "squeeze": NO_CLOSURE}, kind


# --- undecided and degenerate ------------------------------------------------------------


@pytest.mark.parametrize("backend", ["direct", "cvxpy"])
@pytest.mark.parametrize("kind", KINDS)
def test_max_iter_one_gives_undecided_never_a_verdict(kind, backend):
    p1, n1, p2, n2, c, rho = random_pairs(20, 250 if backend == "direct" else 20)
    r = solve_pairs(kind, p1, n1, p2, n2, THETA, c, rho, backend=backend, max_iter=1)
    assert (r.verdict == UNDECIDED).all()
    assert np.isnan(r.t).all()  # an unfinished iterate is not reported as an optimum
    assert "Solved" not in set(r.status_names)
    expected = "MaxIterations" if backend == "direct" else "UserLimit"
    assert set(r.status_names) == {expected}


def test_one_hard_pair_does_not_make_its_batch_undecided():
    # Find an iteration limit at which some pairs converge and others do not: batched solves
    # (a batch needs at least as many iterations as its hardest block) must then fall back
    # to pair-by-pair solves and give exactly the per-pair statuses.
    p1, n1, p2, n2, c, rho = random_pairs(21, 300)
    for max_iter in range(3, 20):
        each = solve_pairs(
            "socp", p1, n1, p2, n2, THETA, c, rho, strategy="per_pair", max_iter=max_iter
        )
        solved = (each.status == SOLVED).mean()
        if 0.5 < solved < 1.0:
            break
    else:
        pytest.fail("no iteration limit gave a mix of solved and unsolved pairs")
    batched = solve_pairs("socp", p1, n1, p2, n2, THETA, c, rho, batch_size=100, max_iter=max_iter)
    np.testing.assert_array_equal(batched.status, each.status)
    ok = each.status == SOLVED
    np.testing.assert_allclose(batched.t[ok], each.t[ok], atol=1e-7)


def test_failed_batch_is_resolved_pair_by_pair(monkeypatch):
    # Make every multi-pair solve report MaxIterations: each pair must still come out Solved.
    real = clarabel_backend._Worker._solve

    class Failed:
        status = "MaxIterations"
        x = None

    def fake(self, lay, data, reuse):
        return Failed() if lay.size > 1 else real(self, lay, data, reuse)

    monkeypatch.setattr(clarabel_backend._Worker, "_solve", fake)
    p1, n1, p2, n2, c, rho = random_pairs(22, 250)
    r = solve_pairs("lp", p1, n1, p2, n2, THETA, c, rho, batch_size=100, workers=1)
    assert (r.status == SOLVED).all()
    np.testing.assert_allclose(r.t, program_optimum("lp", p1, n1, p2, n2, THETA), atol=1e-6)


@pytest.mark.parametrize("backend", ["direct", "cvxpy"])
def test_theta_zero_and_coincident_contacts_are_degenerate(backend):
    p1 = np.array([[0.0, 0.0], [1.0, 1.0]])
    n1 = np.array([[1.0, 0.0], [1.0, 0.0]])
    p2 = np.array([[1.0, 0.0], [1.0, 1.0]])
    n2 = -n1
    c, rho = pair_frames(p1, p2)
    for kind in KINDS:
        r = solve_pairs(kind, p1, n1, p2, n2, 0.3, c, rho, backend=backend)
        assert r.degenerate.tolist() == [False, True]
        assert r.verdict.tolist() == [CLOSURE, UNDECIDED]
        assert r.status_names == ["Solved", "Degenerate"]
        r0 = solve_pairs(kind, p1, n1, p2, n2, 0.0, c, rho, backend=backend)
        assert r0.degenerate.all() and (r0.verdict == UNDECIDED).all()
        assert np.isnan(r0.t).all()


# --- API behaviour -----------------------------------------------------------------------


def test_strategies_and_threads_agree():
    p1, n1, p2, n2, c, rho = random_pairs(30, 1000)
    base = solve_pairs("socp", p1, n1, p2, n2, THETA, c, rho, workers=1)
    for kwargs in ({"workers": 2}, {"strategy": "per_pair"}, {"batch_size": 7, "workers": 2}):
        other = solve_pairs("socp", p1, n1, p2, n2, THETA, c, rho, **kwargs)
        np.testing.assert_array_equal(other.verdict, base.verdict)
        np.testing.assert_allclose(other.t, base.t, atol=1e-7)


def test_progress_callback_counts_pairs():
    p1, n1, p2, n2, c, rho = random_pairs(31, 250)
    p2[0] = p1[0]  # one degenerate pair, counted first
    for backend in ("direct", "cvxpy"):
        seen = []
        pairs = (p1[:250], n1[:250], p2[:250], n2[:250])
        solve_pairs("lp", *pairs, THETA, c, rho, backend=backend, progress=seen.append)
        assert seen == sorted(seen) and seen[0] == 1 and seen[-1] == 250


def test_result_to_dict_is_json():
    p1, n1, p2, n2 = [[0, 0], [1, 1]], [[1, 0], [1, 0]], [[1, 0], [1, 1]], [[-1, 0], [-1, 0]]
    r = solve_pairs("socp", p1, n1, p2, n2, 0.3, [0.5, 0.5], 1.0)
    d = json.loads(json.dumps(r.to_dict(), allow_nan=False))
    assert d["verdict"] == [1, -1]
    assert d["status"] == ["Solved", "Degenerate"]
    assert d["t"][1] is None and isinstance(d["t"][0], float)
    assert d["kind"] == "socp" and d["backend"] == "direct"


def test_invalid_arguments_raise_input_errors():
    ok = ([[0, 0]], [[1, 0]], [[1, 0]], [[-1, 0]], 0.3, [0.5, 0], 0.5)
    with pytest.raises(InputError, match="mode"):
        solve_pairs("lp", *ok, mode="pinch")
    with pytest.raises(InputError, match="kind"):
        solve_pairs("qp", *ok)
    with pytest.raises(InputError, match="backend"):
        solve_pairs("lp", *ok, backend="gurobi")
    with pytest.raises(InputError, match="unknown Clarabel setting"):
        solve_pairs("lp", *ok, settings={"no_such_setting": 1})
    with pytest.raises(InputError, match="strategy"):
        solve_pairs("lp", *ok, strategy="magic")
    with pytest.raises(InputError, match="rho must be positive"):
        solve_pairs("lp", [[0, 0]], [[1, 0]], [[1, 0]], [[-1, 0]], 0.3, [0.5, 0], 0.0)
    with pytest.raises(InputError, match="max_iter"):
        solve_pairs("lp", *ok, max_iter=0)


def test_settings_reach_the_solver():
    p1, n1, p2, n2, c, rho = random_pairs(32, 50)
    r = solve_pairs("socp", p1, n1, p2, n2, THETA, c, rho, settings={"max_iter": 1})
    assert (r.verdict == UNDECIDED).all()


# --- the one definition ------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("mode", MODES)
def test_program_definition_shape_and_dpp(kind, mode):
    p1, n1, p2, n2, c, rho = random_pairs(40, 5)
    rho = np.full(5, rho)
    prog = build_program(kind, p1, n1, p2, n2, THETA, np.broadcast_to(c, (5, 2)), rho, mode=mode)
    m, n = prog.shape
    assert n == 5 and prog.t_index == 4
    assert sum(d for _, d in prog.cones) == m
    assert [k for k, _ in prog.cones][0] == "zero"
    # nothing outside the pattern, and the pattern is in CSC order
    mask = np.zeros((m, n), dtype=bool)
    mask[prog.rows, prog.cols] = True
    assert not prog.A[:, ~mask].any()
    order = np.lexsort((prog.rows, prog.cols))
    np.testing.assert_array_equal(order, np.arange(order.size))
    assert ParametrisedProgram(prog).problem.is_dpp()


@pytest.mark.parametrize("mode", MODES)
def test_program_rows_are_the_definitions_by_hand(mode):
    # socp: G f = 0 (3), mu f_n +- f_t >= t (4) and the mode's row, (1, f) in Q5 (5); lp: the
    # same 3 + 4 (+1), and -1 <= f_c <= 1 (8); edge_lp: W k = 0 (3), 1'k <= 1, k_c >= t (4)
    # (+1). Every row holds a coefficient or a right-hand side (the socp's 1 of (1, f) in Q5
    # has only the latter): no zero rows for the solver to carry.
    p1, n1, p2, n2, c, rho = random_pairs(41, 5)
    extra = int(mode != "any")
    for kind, rows in (("socp", 12 + extra), ("lp", 15 + extra), ("edge_lp", 8 + extra)):
        prog = build_program(kind, p1, n1, p2, n2, THETA, np.broadcast_to(c, (5, 2)), np.full(5, rho), mode=mode)  # fmt: skip
        assert prog.shape[0] == rows, kind
        held = set(prog.rows.tolist()) | set(np.flatnonzero(prog.b).tolist())
        assert held == set(range(rows)), kind


@pytest.mark.parametrize("kind", ["lp", "edge_lp"])
def test_lps_without_iterative_refinement_keep_their_verdicts(kind):
    # Issue 19: programs without a second-order cone are solved without Clarabel's
    # iterative refinement by default (1.6x faster); with it forced back on, the verdicts,
    # statuses and optima are the same (t to well within tau).
    from dualgrasp.closure.programs import build_program

    p1, n1, p2, n2, center, rho = random_pairs(41, 3000)
    fast = solve_pairs(kind, p1, n1, p2, n2, THETA, center, rho, workers=1)
    refined = solve_pairs(kind, p1, n1, p2, n2, THETA, center, rho, workers=1,
                          settings={"iterative_refinement_enable": True})  # fmt: skip
    assert np.array_equal(fast.verdict, refined.verdict)
    assert np.array_equal(fast.status, refined.status)
    np.testing.assert_allclose(fast.t, refined.t, rtol=0, atol=1e-9)
    args = (p1[:1], n1[:1], p2[:1], n2[:1], THETA, np.array([center]), np.array([rho]))
    assert build_program(kind, *args).solver_settings == {"iterative_refinement_enable": False}
    assert build_program("socp", *args).solver_settings == {"static_regularization_enable": False}


@pytest.mark.parametrize("mode", ["any", "squeeze", "spread"])
def test_the_socp_without_static_regularisation_keeps_its_verdicts(mode):
    # Issue 19: the SOCP runs without static regularisation (its friction rows one
    # non-negative block): with it forced back on, the verdicts and statuses are the same,
    # the optima within a few tau, and both agree with the closed-form optimum's sign.
    from dualgrasp.closure.closed_form import program_optimum

    p1, n1, p2, n2, center, rho = random_pairs(43, 3000)
    fast = solve_pairs("socp", p1, n1, p2, n2, THETA, center, rho, mode=mode, workers=1)
    regular = solve_pairs("socp", p1, n1, p2, n2, THETA, center, rho, mode=mode, workers=1,
                          settings={"static_regularization_enable": True})  # fmt: skip
    assert np.array_equal(fast.verdict, regular.verdict)
    assert np.array_equal(fast.status, regular.status)
    np.testing.assert_allclose(fast.t, regular.t, rtol=0, atol=1e-7)
    exact = program_optimum("socp", p1, n1, p2, n2, THETA, mode=mode)
    decided = fast.verdict >= 0
    assert decided.mean() > 0.99
    assert np.array_equal(fast.verdict[decided] == 1, exact[decided] > TAU)


# ---- solver options: one check, before any work -----------------------------------------
@pytest.mark.parametrize(
    "options, message",
    [
        ({"max_iters": 3}, "unknown solver option 'max_iters'"),
        ({"max_iter": 0}, "'max_iter': Clarabel's iteration limit, a positive integer; got 0"),
        ({"max_iter": True}, "'max_iter'"),
        ({"batch_size": 2.5}, "'batch_size'"),
        ({"settings": [1]}, "'settings'"),
        ({"strategy": "fast"}, "'strategy'"),
        ({"tau": float("nan")}, "'tau'"),
        ([("max_iter", 3)], "solver_options must be a mapping"),
    ],
)
def test_bad_solver_options_are_refused_by_both_cross_checkers(options, message):
    import dualgrasp
    from dualgrasp.compare.grasps import crosscheck_grasps
    from dualgrasp.grasps.cases import random_grasps

    with pytest.raises(InputError, match=re.escape(message)):
        dualgrasp.crosscheck("square", 30, samples=6, methods="lp", solver_options=options)
    if "tau" not in str(options):
        with pytest.raises(InputError, match=re.escape(message)):
            crosscheck_grasps(random_grasps(3, seed=1), methods="socp", solver_options=options)


def test_an_option_a_backend_would_ignore_is_refused_and_a_hint_is_not():
    import dualgrasp
    from dualgrasp.compare.grasps import crosscheck_grasps
    from dualgrasp.grasps.cases import random_grasps

    b = random_grasps(3, seed=1)
    for run in (
        lambda o, s: dualgrasp.crosscheck("square", 30, samples=6, methods="lp", backend=s, solver_options=o),
        lambda o, s: crosscheck_grasps(b, methods="socp", backend=s, solver_options=o),
    ):  # fmt: skip
        with pytest.raises(InputError, match="'strategy' does nothing on the cvxpy backend"):
            run({"strategy": "per_pair"}, "both")
        run({"strategy": "per_pair"}, "direct")  # the direct path uses it
        run({"workers": 1}, "cvxpy")  # a thread count is a hint: the audit passes it to every path
    # the n-contact programs have no tau: refused, not ignored
    with pytest.raises(InputError, match="unknown solver option 'tau'"):
        crosscheck_grasps(b, methods="socp", solver_options={"tau": 1e-9})


def test_the_direct_path_gives_the_same_bits_on_any_number_of_threads():
    # A reused solver's last bits depend on what it solved before: batches go to fixed lanes
    # (config.SOLVER_LANES), so t* is the same on 1, 2 and 3 threads and on every run.
    from dualgrasp.geometry import contacts, shapes
    from dualgrasp.grasps.cases import random_grasps
    from dualgrasp.grasps.solve import program_verdicts

    shape = shapes.builtin("comb")
    c = contacts.sample(shape, 60)
    a, b = np.triu_indices(60, 1)
    p1, n1, p2, n2 = c.gather(a, b)
    runs = [solve_pairs("socp", p1, n1, p2, n2, 0.5, shape.centroid, 1.0, workers=w) for w in (1, 2, 3, 2)]  # fmt: skip
    assert all(np.array_equal(r.t, runs[0].t, equal_nan=True) for r in runs)
    assert all(np.array_equal(r.status, runs[0].status) for r in runs)
    g = random_grasps(600, seed=5)
    grasp_runs = [program_verdicts("socp", g, solver_options={"workers": w}) for w in (1, 2, 2)]
    assert all(np.array_equal(r[1], grasp_runs[0][1], equal_nan=True) for r in grasp_runs)


def test_the_edge_lp_threshold_scales_with_its_cones_conditioning():
    # docs/method.md#tau: tau_edge = tau * max(1, 1 / (2 sin θ)): tau from 30 degrees up, and
    # the SOCP's and LP's threshold is tau at every angle.
    from dualgrasp.closure.programs import decision_threshold

    assert decision_threshold("edge_lp", np.radians(30.0)) == pytest.approx(TAU, rel=1e-12)
    assert decision_threshold("edge_lp", np.radians(85.0)) == TAU
    assert decision_threshold("edge_lp", np.radians(0.05)) == pytest.approx(TAU / (2 * np.sin(np.radians(0.05))))  # fmt: skip
    assert {decision_threshold(k, np.radians(0.05)) for k in ("socp", "lp")} == {TAU}


def _audit_pairs(m=2000, seed=0):
    # random pairs, a third nearly antipodal (normals off the chord by 1e-6 to 0.1 rad)
    rng = np.random.default_rng(seed)
    p1, p2 = rng.normal(size=(m, 2)), rng.normal(size=(m, 2))
    d = (p2 - p1) / np.linalg.norm(p2 - p1, axis=1, keepdims=True)
    n1, n2 = unit(rng.uniform(0, 2 * np.pi, m)), unit(rng.uniform(0, 2 * np.pi, m))
    h = m // 3
    for n, sign in ((n1, 1.0), (n2, -1.0)):
        n[:h] = sign * d[:h] + rng.normal(size=(h, 2)) * 10.0 ** rng.uniform(-6, -1, size=(h, 1))
        n[:h] /= np.linalg.norm(n[:h], axis=1, keepdims=True)
    return p1, n1, p2, n2


def test_the_edge_lp_is_not_run_near_ninety_degrees():
    # Found by an independent audit: at 89.9 degrees the edge LP said closure on pairs whose
    # margin was below -0.2 rad (its edges almost opposite, t* up to 3.8e-7 with the exact
    # optimum 0). Outside its half-angles every pair is NotSolved, so undecided.
    p1, n1, p2, n2 = _audit_pairs(200)
    r = solve_pairs("edge_lp", p1, n1, p2, n2, np.radians(89.9), np.zeros(2), np.ones(200), mode="squeeze")  # fmt: skip
    assert (r.verdict == -1).all() and set(r.status_names) == {"NotSolved"}
    inside = solve_pairs("edge_lp", p1, n1, p2, n2, np.radians(85.0), np.zeros(2), np.ones(200), mode="squeeze")  # fmt: skip
    assert (inside.verdict >= 0).mean() > 0.99


@pytest.mark.parametrize("mode", MODES)
def test_the_edge_lp_at_narrow_cones_says_what_the_margin_says(mode):
    # 0.05 degrees, the lowest it decides: with tau alone some nearly antipodal pairs read
    # as closure 1e-4 rad outside the cones; with tau_edge every verdict away from the band
    # is the margin's sign.
    p1, n1, p2, n2 = _audit_pairs(3000, seed=3)
    theta = np.radians(0.05)
    mg = nguyen_margins(p1, n1, p2, n2, theta)
    margin = {"any": np.maximum(mg.squeeze, mg.spread), "squeeze": mg.squeeze, "spread": mg.spread}[mode]  # fmt: skip
    r = solve_pairs("edge_lp", p1, n1, p2, n2, theta, np.zeros(2), np.full(3000, 3.0), mode=mode)
    far = (np.abs(margin) > BAND) & (r.verdict >= 0)
    assert far.sum() > 2900
    assert np.array_equal(r.verdict[far], (margin[far] > 0).astype(np.int8))
