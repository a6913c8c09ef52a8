"""The exact minimal friction coefficient mu* (issue 29, Deliver 1; docs/method.md#min-mu).

Hand cases to 1e-9 where a closed form applies and inside the certified bracket where the
bisection runs; the bracket against a fine scan of mu with the SOCP on random grasps (a few
hundred here, 10,000 in the slow tier); the command line.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from dualgrasp.config import (
    MIN_MU_FLOOR,
    MIN_MU_MAX,
    MIN_MU_RTOL,
    MIN_MU_SOLVER_BATCH,
    MIN_MU_SOLVER_SETTINGS,
    TAU,
)
from dualgrasp.errors import InputError
from dualgrasp.grasps import GraspBatch, MinMu, min_mu
from dualgrasp.grasps.cases import (
    off_midpoint_threshold,
    pyramid_flip_grasp,
    random_grasps,
    triangle_grasp,
)
from dualgrasp.grasps.min_mu import MIN_MU_METHODS, MIN_MU_STATUS, line_test_mu
from dualgrasp.grasps.solve import program_verdicts

EXACT = 1e-9


def _pair2d(a1: float, a2: float, *, spread: bool = False) -> GraspBatch:
    """Contacts (0, 0) and (1, 0); the inward normals make angles a1, a2 (rad) with the line
    towards the other contact, on opposite sides (``spread``: both normals turned away)."""
    n1 = [math.cos(a1), math.sin(a1)]
    n2 = [-math.cos(a2), -math.sin(a2)]
    if spread:
        n1, n2 = [-n1[0], -n1[1]], [-n2[0], -n2[1]]
    return GraspBatch.from_lists([[[0, 0], [1, 0]]], [[n1, n2]], mu=0.1)


def _one(r: MinMu) -> dict:
    assert r.count == 1
    return r.result(0)


def _inside(r: dict, value: float) -> bool:
    """The certificate: no closure at lower (so mu* >= lower), closure at upper (mu* < upper)."""
    return r["lower"] <= value < r["upper"]


# ---- closed forms, to 1e-9 -----------------------------------------------------------------
def test_facing_planar_pair_is_zero_as_an_infimum():
    r = _one(min_mu(_pair2d(0.0, 0.0)))
    assert r["mu_star"] == 0.0 and r["lower"] == r["upper"] == 0.0
    assert r["attained"] is False  # at mu = 0 two planar contacts have rank 2: never closure
    assert r["method"].startswith("closed form") and r["status"] == "exact"
    # any mu > 0 closes it (the SOCP agrees), mu = 0 does not
    assert program_verdicts("socp", _pair2d(0, 0).with_mu(1e-3))[0].tolist() == [1]
    assert program_verdicts("socp", _pair2d(0, 0).with_mu(0.0))[0].tolist() == [0]


@pytest.mark.parametrize("deg", [5.0, 20.0, 45.0, 70.0, 89.0])
@pytest.mark.parametrize("spread", [False, True])
def test_pair_at_angle_a_with_both_normals_is_tan_a(deg, spread):
    a = math.radians(deg)
    r = _one(min_mu(_pair2d(a, a, spread=spread)))
    assert r["mu_star"] == pytest.approx(math.tan(a), rel=EXACT, abs=EXACT)
    assert r["lower"] == r["upper"] == r["mu_star"] and r["attained"] is False


def test_unequal_angles_take_the_larger_and_the_smaller_would_fail():
    a1, a2 = math.radians(10), math.radians(25)
    r = _one(min_mu(_pair2d(a1, a2)))
    assert abs(r["mu_star"] - math.tan(a2)) < EXACT
    # a wrong closed form (tan of the smaller angle) misses the hand value by far more than 1e-9
    assert abs(math.tan(a1) - r["mu_star"]) > 0.2
    # and the bisection, without the closed form, brackets tan(25 deg), not tan(10 deg)
    b = _one(min_mu(_pair2d(a1, a2), closed_forms=False))
    assert b["method"] == "bisection on the SOCP" and b["status"] == "converged"
    assert _inside(b, math.tan(a2)) and not _inside(b, math.tan(a1))
    assert b["upper"] - b["lower"] <= MIN_MU_RTOL * b["upper"]


def test_line_outside_a_cone_at_90_degrees_or_more_is_infinite():
    c, s = math.cos(0.1), math.sin(0.1)
    for n1, n2 in [([0, 1], [-c, s]), ([c, s], [0.4, 0.9]), ([0, 1], [0, -1]), ([0, 1], [0, 1])]:
        b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[n1, n2]], mu=0.1)
        r = _one(min_mu(b))
        assert r["mu_star"] == math.inf and r["status"] == "exact", (n1, n2)
        assert r["method"] == "closed form: two planar contacts, line test"
    # just inside 90 degrees the value is finite and large, as the geometry says
    assert _one(min_mu(_pair2d(math.pi / 2 - 1e-6, 0.1)))["mu_star"] == pytest.approx(1e6, rel=1e-6)


def test_line_test_formula_against_arctan():
    rng = np.random.default_rng(3)
    P = rng.normal(size=(500, 2, 2))
    N = rng.normal(size=(500, 2, 2))
    N /= np.linalg.norm(N, axis=-1, keepdims=True)
    d = P[:, 1] - P[:, 0]
    d /= np.linalg.norm(d, axis=1, keepdims=True)

    def ang(u, v):
        return np.arctan2(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]), (u * v).sum(axis=1))

    a = np.minimum(np.maximum(ang(d, N[:, 0]), ang(-d, N[:, 1])), np.maximum(ang(-d, N[:, 0]), ang(d, N[:, 1])))  # fmt: skip
    want = np.where(a < np.pi / 2, np.tan(a), np.inf)
    got = line_test_mu(P, N)
    fin = np.isfinite(want) & (a < 1.5)  # tan is ill-conditioned near 90 deg
    assert np.array_equal(np.isinf(got), np.isinf(want))
    assert np.allclose(got[fin], want[fin], rtol=1e-12, atol=0)


def test_two_hard_3d_contacts_are_infinite_by_rank_soft_are_not():
    cube = GraspBatch.from_lists([[[-1, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.5)
    r = _one(min_mu(cube))
    assert r["mu_star"] == math.inf and r["method"] == "closed form: rank G < D"
    s = _one(min_mu(cube, contact="soft"))
    assert s["mu_star"] == 0.0 and s["attained"] is False and "soft" in s["method"]
    assert s["status"] == "exact"
    # the bisection agrees: closure at every mu down to the floor, none at 0
    sb = _one(min_mu(cube, contact="soft", closed_forms=False))
    assert sb["status"] == "below floor" and sb["lower"] == 0.0
    assert sb["upper"] <= MIN_MU_FLOOR * (1 + MIN_MU_RTOL)


@pytest.mark.parametrize("tau", [0.1, 0.42, 0.9])
def test_soft_coplanar_line_is_exact_and_the_bisection_agrees(tau):
    b = pyramid_flip_grasp(tau=tau)  # parallel normals, line at tan(angle) = tau
    r = _one(min_mu(b))
    assert r["method"] == "closed form: two soft contacts, coplanar line test"
    assert abs(r["mu_star"] - tau) < EXACT
    assert _inside(_one(min_mu(b, closed_forms=False)), tau)


def test_soft_non_coplanar_pair_is_bisected_below_its_line_test():
    # docs/method.md section 13.4: closure at theta = 20 deg although the line is at 20 deg + 0.02
    th = math.radians(20)
    a = th + 0.02
    b = GraspBatch.from_lists([[[0, 0, 0], [1, 0, 0]]],
                              [[[math.cos(a), math.sin(a), 0], [-math.cos(a), 0, math.sin(a)]]],
                              mu=0.3, contact="soft", gamma=0.1)  # fmt: skip
    r = _one(min_mu(b))
    assert r["method"] == "bisection on the SOCP" and r["status"] == "converged"
    assert r["upper"] < math.tan(th) < math.tan(a)  # the line test would be wrong here
    assert float(line_test_mu(*b.stacked(np.array([0])))[0]) == pytest.approx(
        math.tan(a), rel=1e-12
    )


def _square(**kw) -> GraspBatch:
    # four planar fingers, torques +1 and -1 per unit pair of normal forces: frictionless closure
    return GraspBatch.from_lists([[[1, 0.5], [-1, -0.5], [0.5, 1], [-0.5, -1]]],
                                 [[[-1, 0], [1, 0], [0, -1], [0, 1]]], mu=0.3, **kw)  # fmt: skip


def test_frictionless_closure_is_zero_attained():
    r = _one(min_mu(_square()))
    assert r == {
        **r,
        "mu_star": 0.0,
        "lower": 0.0,
        "upper": 0.0,
        "attained": True,
        "status": "exact",
    }
    assert r["method"] == "program at mu = 0: frictionless closure"
    f = _one(min_mu(_square(), contact="frictionless"))
    assert f["mu_star"] == 0.0 and f["attained"] is True
    assert f["method"] == "frictionless contacts: program at mu = 0"
    # three frictionless planar contacts never close: mu does not enter, so mu* = inf
    tri = _one(min_mu(triangle_grasp(0.5), contact="frictionless"))
    assert tri["mu_star"] == math.inf and tri["attained"] is False


# ---- the bisection: three fingers off the midpoints, mu* = |s| / r (section 13.6) -----------
@pytest.mark.parametrize(("s", "r"), [(0.2, 1.0), (0.5, 1.0), (-0.8, 1.0), (0.5, 2.0), (3.0, 1.0)])
def test_off_midpoint_triangle_is_bracketed_around_s_over_r(s, r):
    want = off_midpoint_threshold(s, r)
    res = _one(min_mu(triangle_grasp(0.1, shift=s, inradius=r)))
    assert res["method"] == "bisection on the SOCP" and res["status"] == "converged"
    assert _inside(res, want)
    assert res["upper"] - res["lower"] <= MIN_MU_RTOL * res["upper"]
    assert abs(res["mu_star"] - want) <= MIN_MU_RTOL * want
    # the certificate, read back: the SOCP says no at lower (t* < 0) and yes at upper
    v, t, _ = program_verdicts("socp", triangle_grasp(res["lower"], s, r))
    assert v.tolist() == [0] and t[0] < 0
    v, t, _ = program_verdicts("socp", triangle_grasp(res["upper"], s, r))
    assert v.tolist() == [1] and t[0] > TAU


def test_a_tighter_rtol_gives_a_tighter_bracket_around_the_same_value():
    b = triangle_grasp(0.1, shift=0.5)
    wide = _one(min_mu(b, rtol=1e-3))
    tight = _one(min_mu(b, rtol=1e-7))
    assert wide["upper"] - wide["lower"] <= 1e-3 * wide["upper"] and wide["status"] == "converged"
    # 1e-7 is below the solver's resolution here (|t*| <= band over ~1.2e-7 of mu): the
    # bracket stops there and says so
    assert tight["status"] in ("converged", "solver resolution")
    assert tight["upper"] - tight["lower"] <= 1e-6 * tight["upper"]
    assert _inside(wide, 0.5) and _inside(tight, 0.5)
    assert wide["probes"] < tight["probes"]


def test_midpoint_triangle_closes_for_every_positive_mu():
    res = _one(min_mu(triangle_grasp(0.3)))  # section 13.6: t* = mu / 3 for every mu > 0
    assert res["status"] == "below floor" and res["lower"] == 0.0
    assert res["upper"] <= MIN_MU_FLOOR * (1 + MIN_MU_RTOL) and res["attained"] is False


def test_closed_forms_lie_in_the_bisection_brackets_on_random_planar_pairs():
    b = random_grasps(150, dim=2, n_min=2, n_max=2, seed=21)
    cf = min_mu(b)
    bi = min_mu(b, closed_forms=False)
    assert (
        cf.method_code == MIN_MU_METHODS.index("closed form: two planar contacts, line test")
    ).all()
    fin = np.isfinite(cf.mu_star) & (cf.mu_star > MIN_MU_FLOOR) & (cf.mu_star < MIN_MU_MAX)
    assert fin.sum() > 50
    ok = (bi.lower[fin] <= cf.mu_star[fin]) & (cf.mu_star[fin] < bi.upper[fin])
    assert ok.all(), np.flatnonzero(fin)[~ok]
    inf = np.isinf(cf.mu_star)
    assert (bi.status_code[inf] == MIN_MU_STATUS.index("no closure up to the cap")).all()


def test_results_do_not_depend_on_the_other_grasps_of_the_batch():
    b = random_grasps(40, dim=3, contact="soft", seed=5)
    whole = min_mu(b)
    for g in (0, 7, 19, 33):
        alone = min_mu(b.subset([g]))
        assert alone.result(0) == whole.result(g)


def test_the_batch_mu_is_ignored_and_settings_are_stated():
    b = random_grasps(20, dim=3, seed=2)
    r1, r2 = min_mu(b), min_mu(b.with_mu(0.9))
    assert np.array_equal(r1.lower, r2.lower) and np.array_equal(r1.upper, r2.upper)
    s = r1.settings()
    assert s["cone"] == "exact" and s["contact"] == "hard" and s["rtol"] == MIN_MU_RTOL
    assert s["mu_max"] == MIN_MU_MAX and sum(s["status"].values()) == 20
    soft = min_mu(b, contact="soft", gamma=0.05)
    assert "|m| <= gamma f_n" in soft.torsion and np.allclose(soft.gamma, 0.05)


def test_solver_statuses_never_become_a_verdict():
    # one iteration: Clarabel stops at MaxIterations everywhere; no bracket may claim anything
    b = triangle_grasp(0.1, shift=0.5)
    r = _one(min_mu(b, solver_options={"max_iter": 1}))
    assert r["status"] == "inconclusive" and r["solver_status"] == "MaxIterations"
    assert r["lower"] == 0.0 and r["upper"] == math.inf and math.isnan(r["mu_star"])
    # the closed forms need no solver
    assert _one(min_mu(_pair2d(0.3, 0.3), solver_options={"max_iter": 1}))["status"] == "exact"


@pytest.mark.parametrize("kw", [{"rtol": 0.0}, {"rtol": 1.0}, {"mu_max": 0.5, "floor": 1.0},
                                {"max_rounds": 0}, {"band": -1.0}, {"contact": "sticky"}])  # fmt: skip
def test_bad_settings_are_refused(kw):
    with pytest.raises(InputError):
        min_mu(triangle_grasp(0.1), **kw)


# ---- the bracket against a fine scan of mu (the property) ------------------------------------
SCAN = np.geomspace(1e-4, 1e4, 41)


def scan_violations(batch: GraspBatch, r: MinMu) -> tuple[list[tuple], int, int]:
    """Where the SOCP's verdict on a grid of mu contradicts the bracket: closure below lower,
    or none above upper. Each grasp is solved alone (batch_size 1), like min_mu's programs.
    Grid points within 1e-6 of an exact value are skipped (at its threshold the SOCP's verdict
    is that of t* ~ 0 against TAU). Returns (violations, undecided points, points checked)."""
    opts = {"batch_size": MIN_MU_SOLVER_BATCH}
    bad: list[tuple] = []
    undecided = checked = 0
    exact = r.status_code == MIN_MU_STATUS.index("exact")
    ref = np.where(np.isfinite(r.mu_star), r.mu_star, 0.0)
    for mu in SCAN:
        v, t, _ = program_verdicts("socp", batch.with_mu(mu), solver_options=opts)
        guard = exact & (np.abs(mu - ref) <= 1e-6 * ref)
        below, above = (mu < r.lower) & ~guard, (mu > r.upper) & ~guard
        undecided += int(((below | above) & (v == -1)).sum())
        checked += int((below | above).sum())
        bad += [
            (int(g), mu, "closure below lower", float(t[g]))
            for g in np.flatnonzero(below & (v == 1))
        ]
        bad += [
            (int(g), mu, "no closure above upper", float(t[g]))
            for g in np.flatnonzero(above & (v == 0))
        ]
    # and just outside the bracket of every bisected grasp
    for f, end, want in ((1 - 1e-4, r.lower, 0), (1 + 1e-4, r.upper, 1)):
        g = np.flatnonzero(~exact & np.isfinite(end) & (end * f >= 1e-4) & (end * f <= MIN_MU_MAX))
        if g.size:
            v, t, _ = program_verdicts(
                "socp", batch.subset(g).with_mu(end[g] * f), solver_options=opts
            )
            undecided += int((v == -1).sum())
            checked += g.size
            bad += [(int(g[k]), float(end[g[k]] * f), f"want {want} near the bracket", float(t[k])) for k in np.flatnonzero(v == 1 - want)]  # fmt: skip
    return bad, undecided, checked


def _random(count: int, seed: int, kind: str) -> GraspBatch:
    dim, contact = {"2d-hard": (2, "hard"), "3d-hard": (3, "hard"), "3d-soft": (3, "soft")}[kind]
    return random_grasps(count, dim=dim, contact=contact, n_min=2, n_max=5, seed=seed)


@pytest.mark.parametrize("kind", ["2d-hard", "3d-hard", "3d-soft"])
def test_bracket_holds_against_a_fine_scan(kind, seed=20261223):
    # 150 grasps in the default tier (the slow tier scans 1,500)
    b = _random(50, seed, kind)
    r = min_mu(b)
    bad, undecided, checked = scan_violations(b, r)
    assert bad == [], bad[:5]
    assert undecided <= 0.01 * checked
    # and every bisected bracket is certified at both ends and narrow unless it says why
    bis = r.method_code == MIN_MU_METHODS.index("bisection on the SOCP")
    conv = bis & (r.status_code == MIN_MU_STATUS.index("converged"))
    assert (r.upper[conv] - r.lower[conv] <= MIN_MU_RTOL * r.upper[conv]).all()


def test_a_plateau_of_t_at_zero_is_not_closure():
    # a contact at its cone's apex: t*(mu) = 0 on about [0.6157, 0.75]. Clarabel's default
    # tolerances gave t* = 1.1e-7 at 0.61565 (a wrong "closure"); the confirmation of upper
    # with tight tolerances moves it past the plateau
    b = random_grasps(3333, dim=3, n_min=2, n_max=5, seed=102).subset([1276])
    r = _one(min_mu(b))
    # no closure is claimed on the plateau, and none of it is claimed "no" either: the
    # bracket spans it and says why it is wide
    assert 0.6 < r["lower"] < 0.6157 and r["upper"] > 0.75
    assert r["status"] in ("solver resolution", "inconclusive")
    for mu in (0.63, 0.75):
        v, t, _ = program_verdicts("socp", b.with_mu(mu), solver_options={"batch_size": 1, "settings": MIN_MU_SOLVER_SETTINGS})  # fmt: skip
        assert v.tolist() == [0] and abs(t[0]) < 1e-10


@pytest.mark.acceptance  # the release tier
def test_bracket_holds_against_a_fine_scan_on_1500_random_grasps():
    # 1,500 grasps: 10,000 took 118 s of .ci/run's 15 minutes; they passed on 2026-12-23
    # with the same seeds.
    total = {"grasps": 0, "checked": 0, "undecided": 0}
    for seed, kind, count in [
        (101, "2d-hard", 500),
        (102, "3d-hard", 500),
        (103, "3d-soft", 500),
    ]:
        b = _random(count, seed, kind)
        r = min_mu(b)
        bad, undecided, checked = scan_violations(b, r)
        assert bad == [], (kind, bad[:5])
        total["grasps"] += b.count
        total["checked"] += checked
        total["undecided"] += undecided
    assert total["grasps"] == 1_500
    assert total["undecided"] <= 0.01 * total["checked"]


# ---- the command line ---------------------------------------------------------------------
def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "dualgrasp", *args], capture_output=True, text=True
    )


@pytest.fixture
def grasp_file(tmp_path):
    c, s = math.cos(math.radians(25)), math.sin(math.radians(25))
    path = tmp_path / "g.json"
    path.write_text(json.dumps([
        {"name": "pair25", "points": [[0, 0, 0], [1, 0, 0]], "normals": [[c, s, 0], [-c, s, 0]]},
        {"name": "tri", "points": [[0, -1, 0], [0.866025403784, 0.5, 0], [-0.866025403784, 0.5, 0]],
         "normals": [[0, 1, 0], [-0.866025403784, -0.5, 0], [0.866025403784, -0.5, 0]], "mu": 0.2},
    ]))  # fmt: skip
    return path


def test_cli_min_mu_json_with_a_friction_keeps_every_key(grasp_file):
    out = _cli("check", "--grasps", str(grasp_file), "--angle", "20", "--contact", "soft",
               "--mu-from", "file", "--min-mu", "--json")  # fmt: skip
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert {"methods", "causes", "unexplained", "results", "disagreements", "min_mu"} <= set(d)
    assert d["min_mu"]["cone"] == "exact" and d["min_mu"]["contact"] == "soft"
    assert "|m| <= gamma f_n" in d["min_mu"]["torsion"]
    pair, tri = (row["min_mu"] for row in d["results"])
    assert {"mu_star", "lower", "upper", "attained", "method", "status"} <= set(pair)
    assert abs(pair["mu_star"] - math.tan(math.radians(25))) < EXACT and pair["status"] == "exact"
    assert d["results"][0]["verdicts"]["socp"] is False  # 20 deg < 25 deg: the check still runs
    assert tri["method"] == "bisection on the SOCP" and tri["lower"] < 1e-5  # midpoints: mu* = 0


def test_cli_min_mu_alone_needs_no_friction(grasp_file):
    out = _cli("check", "--grasps", str(grasp_file), "--min-mu", "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert "methods" not in d and d["cone"] == "exact" and d["contact"] == "hard"
    first = d["results"][0]["min_mu"]
    # two hard 3-D contacts: mu* = inf, written as null
    assert first["mu_star"] is None and first["method"] == "closed form: rank G < D"
    assert any("does not depend on mu" in n for n in d["notes"])
    text = _cli("check", "--grasps", str(grasp_file), "--min-mu", "--contact", "soft")
    assert text.returncode == 0, text.stderr
    assert "grasp pair25 (n=2): mu* = 0.4663076582" in text.stdout and "by status:" in text.stdout


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--mu-from", "file"], "--mu-from needs a friction"),
        (["--cone", "pyramid:4"], "exact cones only"),
        (["--linf"], "--linf needs a friction"),
    ],
)
def test_cli_min_mu_alone_refuses_options_of_the_check(grasp_file, extra, message):
    out = _cli("check", "--grasps", str(grasp_file), "--min-mu", *extra)
    assert out.returncode == 2 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1 and message in out.stderr


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_cli_bad_combinations_exit_2_in_one_line(grasp_file):
    for args, message in [
        (["check", "circle", "--angle", "20", "--min-mu"], "--min-mu needs --grasps"),
        (
            ["check", "--grasps", str(grasp_file), "--min-mu-rtol", "1e-3", "--angle", "20"],
            "--min-mu-rtol needs --min-mu",
        ),  # fmt: skip
        (["check", "--grasps", str(grasp_file)], "--angle --mu is required"),
        (["check", "circle"], "--angle --mu is required"),
        (["check", "--grasps", str(grasp_file), "--min-mu", "--min-mu-rtol", "0"], "--min-mu-rtol"),
    ]:
        out = _cli(*args)
        assert out.returncode == 2 and out.stdout == "", args
        assert len(out.stderr.strip().splitlines()) == 1 and message in out.stderr, (
            args,
            out.stderr,
        )
