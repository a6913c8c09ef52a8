"""n-contact grasps: model and input, oracles on hand-derived cases, classification, CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from dualgrasp import closure
from dualgrasp.compare.grasps import crosscheck_grasps, evaluate_grasps
from dualgrasp.errors import ContactError, InputError
from dualgrasp.grasps import GraspBatch, read_grasps
from dualgrasp.grasps.cases import (
    check_grasp_cases,
    grasp_cases,
    off_midpoint_threshold,
    pyramid_flip_grasp,
    random_grasps,
    triangle_grasp,
)
from dualgrasp.grasps.classify import GRASP_CAUSES
from dualgrasp.grasps.cones import edge_directions, facet_directions, facet_distance
from dualgrasp.grasps.hull import hull_verdicts, minkowski_points, signed_facet_distance
from dualgrasp.grasps.matrix import grasp_matrix, relative_sigma_min, tangent_frames
from dualgrasp.grasps.solve import program_verdicts
from dualgrasp.methods.registry import grasp_method_names

ALL = list(grasp_method_names())


# ---- model ------------------------------------------------------------------------------
def test_rho_default_is_largest_distance_from_centroid_and_stated():
    b = GraspBatch.from_lists([[[0, 0], [4, 0], [0, 3]]], [[[1, 0], [-1, 0], [0, -1]]], mu=0.3)
    c = np.array([4 / 3, 1.0])
    assert np.allclose(b.center[0], c)
    assert b.rho[0] == pytest.approx(
        max(np.hypot(*(np.array(p) - c)) for p in [[0, 0], [4, 0], [0, 3]])
    )
    cc = crosscheck_grasps(b, methods="socp")
    assert cc.results()[0]["rho_source"].startswith("largest contact distance")
    given = GraspBatch.from_lists([[[0, 0], [4, 0]]], [[[1, 0], [-1, 0]]], mu=0.3, rho=[7.0])
    assert (
        given.rho[0] == 7.0
        and crosscheck_grasps(given, methods="socp").results()[0]["rho_source"] == "given"
    )


def test_ragged_batch_offsets_and_groups():
    b = random_grasps(30, seed=4, n_min=2, n_max=5)
    assert b.offsets[-1] == len(b.points) and b.sizes.sum() == len(b.points)
    groups = b.groups()
    assert sum(idx.size for idx in groups.values()) == 30
    g = int(groups[4][0])
    P, N = b.stacked(groups[4])
    assert np.array_equal(P[0], b.grasp(g)[0])


@pytest.mark.parametrize(
    "points, normals, message",
    [
        ([[[0, 0]]], [[[1, 0]]], "at least 2"),
        ([[[0, 0], [1, 0]]], [[[0, 0], [-1, 0]]], "zero normal"),
        ([[[0, 0], [np.nan, 0]]], [[[1, 0], [-1, 0]]], "finite"),
        (
            [[[0, 0], [1, 0]], [[0, 0, 0], [1, 0, 0]]],
            [[[1, 0], [-1, 0]], [[1, 0, 0], [-1, 0, 0]]],
            "mixed dimensions",
        ),
    ],
)
def test_bad_grasps_are_one_line_errors(points, normals, message):
    with pytest.raises(ContactError, match=message):
        GraspBatch.from_lists(points, normals, mu=0.3)


def test_soft_contacts_need_3d():
    with pytest.raises(InputError, match="3-D"):
        GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[1, 0], [-1, 0]]], mu=0.3, contact="soft")


# ---- io ---------------------------------------------------------------------------------
def test_read_json_jsonl_and_csv_agree(tmp_path):
    objs = [
        {
            "name": "a",
            "points": [[0, 0, 0], [1, 0, 0]],
            "normals": [[2, 0, 0], [-1, 0, 0]],
            "mu": 0.4,
        },
        {
            "name": "b",
            "points": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
            "normals": [[1, 0, 0], [-1, 0, 0], [0, -1, 0]],
        },
    ]
    (tmp_path / "g.json").write_text(json.dumps({"contact": "soft", "grasps": objs}))
    (tmp_path / "g.jsonl").write_text("\n".join(json.dumps(o) for o in objs))
    rows = ["grasp,x,y,z,nx,ny,nz"]
    for o in objs:
        for p, n in zip(o["points"], o["normals"], strict=True):
            rows.append(",".join([o["name"], *map(str, p), *map(str, n)]))
    (tmp_path / "g.csv").write_text("\n".join(rows))
    # Grasp a gives its own mu beside mu=0.2 (from --angle): which wins must be said (issue 26)
    with pytest.raises(InputError, match="say which wins"):
        read_grasps(tmp_path / "g.json", mu=0.2)
    j = read_grasps(tmp_path / "g.json", mu=0.2, mu_from="file")
    assert j.contact == "soft" and j.mu.tolist() == [0.4, 0.2]
    assert read_grasps(tmp_path / "g.json", mu=0.2, mu_from="angle").mu.tolist() == [0.2, 0.2]
    assert any("normalised" in note for note in j.notes)
    for other in (read_grasps(tmp_path / "g.jsonl", mu=0.2, mu_from="file"), read_grasps(tmp_path / "g.csv", mu=0.2, mu_from="file")):  # fmt: skip
        assert np.allclose(other.points, j.points) and np.allclose(other.normals, j.normals)
        assert other.names == ("a", "b")


@pytest.mark.parametrize(
    "text, suffix, message",
    [
        ("grasp,x,y,nx,ny\na,0,0,1,0\n", ".csv", "at least 2"),
        ("grasp,x,y,nx,ny\na,0,0,0,0\na,1,0,-1,0\n", ".csv", "zero normal"),
        ("grasp,x,y,nx,ny\na,0,0,1,0\na,1,nan,-1,0\n", ".csv", "finite"),
        (
            '[{"points": [[0, 0], [1, 0, 0]], "normals": [[1, 0], [-1, 0, 0]]}]',
            ".json",
            "mixed dimensions",
        ),
        ("grasp,x,y\n", ".csv", "header"),
        ("{not json", ".json", "malformed JSON"),
    ],
)
def test_bad_files_name_the_file_and_problem(tmp_path, text, suffix, message):
    path = tmp_path / f"bad{suffix}"
    path.write_text(text)
    with pytest.raises(InputError, match=message) as info:
        read_grasps(path, mu=0.3)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


# ---- matrix and cones -------------------------------------------------------------------
def test_tangent_frames_are_orthonormal_and_right_handed():
    n = np.random.default_rng(0).normal(size=(50, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    T = tangent_frames(n)
    assert np.allclose((T[:, 0] * n).sum(1), 0) and np.allclose((T[:, 1] * n).sum(1), 0)
    assert np.allclose(np.linalg.norm(T, axis=-1), 1)
    assert np.allclose(np.cross(T[:, 0], T[:, 1]), n)


def test_rank_of_two_hard_3d_contacts_is_five_and_soft_six():
    b = random_grasps(20, seed=5, n_min=2, n_max=2)
    G = grasp_matrix(b, np.arange(20), "hard")
    assert (np.linalg.matrix_rank(G) == 5).all() and (relative_sigma_min(G) < 1e-12).all()
    Gs = grasp_matrix(b.with_contact("soft"), np.arange(20), "soft")
    assert (np.linalg.matrix_rank(Gs) == 6).all()


def test_pyramid_edges_lie_on_the_cone_and_facets_contain_them():
    n = np.array([[[0.0, 0.0, 1.0]]])
    mu = np.array([0.7])
    for k in (4, 8, 13):
        E = edge_directions(n, mu, k, "inscribed")[0, 0]
        # angle of each edge to the normal is exactly atan(mu)
        assert np.allclose(np.arctan2(np.linalg.norm(E[:, :2], axis=1), E[:, 2]), math.atan(0.7))
        T = tangent_frames(n)[0, 0]
        ft = np.stack([E @ T[0], E @ T[1]], axis=1) / E[:, 2:3]
        # every edge touches (max) but does not cross the facets: inscribed polygon
        s = ft @ facet_directions(k).T
        assert s.max() == pytest.approx(float(facet_distance(0.7, k, "inscribed")))
        Ec = edge_directions(n, mu, k, "circumscribed")[0, 0]
        ftc = np.stack([Ec @ T[0], Ec @ T[1]], axis=1) / Ec[:, 2:3]
        assert (ftc @ facet_directions(k).T).max() == pytest.approx(0.7)


# ---- hand-derived cases -----------------------------------------------------------------
def test_every_hand_case_every_method():
    assert check_grasp_cases(ALL) == []


def test_hand_cases_cover_the_issue():
    names = {c.name for c in grasp_cases()}
    assert {"cube-two-soft-face-centres", "cube-two-hard-face-centres", "triangle-midpoints-mu0",
            "tetrahedron-four-frictionless", "pyramid-flip-k4", "pyramid-flip-k8"} <= names  # fmt: skip


@pytest.mark.parametrize("mu", [1e-3, 0.05, 0.3, 5.0])
def test_triangle_midpoints_close_for_every_positive_mu(mu):
    v, t, _ = program_verdicts("socp", triangle_grasp(mu))
    # the internal force f_n = 1/3 each: t* = mu / 3 exactly (tangential force 0)
    assert v.tolist() == [1] and t[0] == pytest.approx(mu / 3, rel=1e-6, abs=1e-8)


@pytest.mark.parametrize("s", [0.2, 0.5, -0.8])
def test_off_midpoint_threshold_on_both_sides(s):
    mu_star = off_midpoint_threshold(s, 1.0)
    for method in ("socp", "lp"):
        assert program_verdicts(method, triangle_grasp(mu_star * 0.98, s))[0].tolist() == [0]
        assert program_verdicts(method, triangle_grasp(mu_star * 1.02, s))[0].tolist() == [1]
    assert hull_verdicts(triangle_grasp(mu_star * 0.98, s))[0].tolist() == [0]
    assert hull_verdicts(triangle_grasp(mu_star * 1.02, s))[0].tolist() == [1]


def test_off_midpoint_socp_optimum_vanishes_at_the_threshold():
    # symmetric internal force: t* = (mu f_n - |f_t|) with f_n = 1/3, f_t = -(s/r) f_n
    s, mu = 0.5, 0.8
    t = program_verdicts("socp", triangle_grasp(mu, s))[1][0]
    assert t == pytest.approx((mu - s) / 3, rel=1e-6, abs=1e-8)


def test_pyramid_flip_is_linearisation_with_the_right_sign():
    b = pyramid_flip_grasp()
    cc4 = crosscheck_grasps(b, cone="pyramid:4")
    r = cc4.results()[0]
    assert (
        r["verdicts"]["socp"] is True
        and r["verdicts"]["lp"] is False
        and r["verdicts"]["hull"] is False
    )
    assert r["verdicts"]["lp_circumscribed"] is True and r["cause"] == "linearisation"
    cc8 = crosscheck_grasps(b, cone="pyramid:8")
    assert cc8.results()[0]["cause"] is None and cc8.results()[0]["verdicts"]["lp"] is True


def test_wrong_sign_disagreement_is_unexplained_not_linearisation():
    # Feed the classifier an inscribed 'yes' against an exact 'no': a bug, never linearisation.
    from dualgrasp.grasps.classify import classify_grasps
    from dualgrasp.methods.registry import get_grasp_method

    b = pyramid_flip_grasp()
    runs = evaluate_grasps(b, "socp,lp", k=4)
    socp, lp = runs["socp"], runs["lp"]
    swapped = [(get_grasp_method("socp"), lp), (get_grasp_method("lp"), socp)]
    cause = classify_grasps(swapped, np.array([1.0]), 3)
    assert GRASP_CAUSES[cause[0]] == "unexplained"
    right = classify_grasps(
        [(get_grasp_method("socp"), socp), (get_grasp_method("lp"), lp)], np.array([1.0]), 3
    )
    assert GRASP_CAUSES[right[0]] == "linearisation"


def test_rank_cause_on_a_near_rank_deficient_grasp():
    from dualgrasp.grasps.classify import classify_grasps
    from dualgrasp.methods.registry import get_grasp_method

    b = pyramid_flip_grasp()
    runs = evaluate_grasps(b, "socp,lp", k=4)
    cause = classify_grasps(
        [(get_grasp_method(n), mv) for n, mv in runs.items()], np.array([1e-8]), 3
    )
    assert GRASP_CAUSES[cause[0]] == "rank"


def test_two_hard_3d_contacts_never_close_by_every_method():
    b = random_grasps(40, seed=6, n_min=2, n_max=2)
    cc = crosscheck_grasps(b, methods=ALL)
    for name, mv in cc.methods.items():
        assert (mv.verdict[mv.applies] == 0).all(), name
    assert cc.unexplained == 0


def test_soft_two_contacts_line_test_is_sufficient_not_necessary():
    # Line outside both cones (angle theta + 0.02), normals tilted in different planes: the
    # torsions balance an out-of-line tilt that brings the force inside both cones.
    th = math.radians(20)
    a = th + 0.02
    b = GraspBatch.from_lists([[[0, 0, 0], [1, 0, 0]]],
                              [[[math.cos(a), math.sin(a), 0], [-math.cos(a), 0, math.sin(a)]]],
                              mu=math.tan(th), contact="soft", gamma=0.1)  # fmt: skip
    cc = crosscheck_grasps(b, methods=ALL)
    r = cc.results()[0]
    assert r["verdicts"]["socp"] is True and r["verdicts"]["hull"] is True
    assert (
        r["verdicts"]["closed_form"] is None
    )  # not applicable: outside the line test, not coplanar
    assert cc.unexplained == 0


# ---- against the pair oracles -----------------------------------------------------------
def test_planar_pairs_keep_the_pair_oracles_numbers():
    rng = np.random.default_rng(7)
    M = 800
    th = math.radians(25)
    p1, p2 = rng.uniform(-1, 1, (M, 2)), rng.uniform(-1, 1, (M, 2))
    base = np.arctan2(*(p2 - p1).T[::-1])
    # normals within 2 theta of the line (either way round): both verdicts well represented
    flip = np.pi * rng.integers(0, 2, M)  # squeeze or spread
    a1 = base + rng.uniform(-2 * th, 2 * th, M) + flip
    a2 = base + np.pi + rng.uniform(-2 * th, 2 * th, M) + flip
    n1, n2 = np.c_[np.cos(a1), np.sin(a1)], np.c_[np.cos(a2), np.sin(a2)]
    b = GraspBatch.from_lists(
        list(np.stack([p1, p2], 1)), list(np.stack([n1, n2], 1)), math.tan(th)
    )
    cc = crosscheck_grasps(b, methods=ALL)
    cf = closure.closed_form(p1, n1, p2, n2, th, b.center, b.rho)
    eps, _ = closure.epsilon_metric(p1, n1, p2, n2, th, b.center, b.rho)
    outside = np.abs(cf.margin) > 1e-6
    assert 100 < int((cf.verdict == 1).sum()) < 700  # both verdicts well represented
    for name, mv in cc.methods.items():
        assert np.array_equal(mv.verdict[outside], cf.verdict[outside]), name
    assert np.allclose(cc.methods["hull"].extra["epsilon_l1"], eps, atol=1e-12)
    assert cc.unexplained == 0


# ---- random grasps: only named causes ---------------------------------------------------
@pytest.mark.parametrize(
    "contact",
    [
        pytest.param("hard", marks=pytest.mark.slow),
        pytest.param("soft", marks=pytest.mark.slow),
        "frictionless",
    ],  # fmt: skip
)
def test_random_3d_grasps_have_no_unexplained_disagreement(contact):
    b = random_grasps(1000 if contact != "soft" else 300, seed=11, contact=contact)
    cc = crosscheck_grasps(b)
    assert cc.unexplained == 0, cc.disagreements(3)
    if contact == "hard":
        assert cc.causes()["linearisation"] > 0  # k = 8 does lose some grasps
        assert 100 < cc.method_counts()["socp"]["closure"] < 900


@pytest.mark.slow  # out of the 5-minute default tier (issue 28's checks made it 6 min)
def test_random_2d_grasps_agree_exactly():
    b = random_grasps(1000, dim=2, seed=12, n_min=2, n_max=5)
    cc = crosscheck_grasps(b, methods=ALL)
    assert cc.unexplained == 0
    assert cc.causes()["linearisation"] == 0  # in the plane the pyramids are the cones


def test_cvxpy_and_direct_give_the_same_optimum():
    b = random_grasps(60, seed=13, n_min=3, n_max=4, contact="soft")
    for kind in ("socp", "lp"):
        _, t_d, _ = program_verdicts(kind, b, backend="direct")
        _, t_c, _ = program_verdicts(kind, b, backend="cvxpy")
        assert np.allclose(t_d, t_c, atol=1e-6)


@pytest.mark.acceptance  # the release tier; 1,000 random grasps (300 soft) stay in the suite
def test_100k_random_3d_grasps_only_named_causes():
    b = random_grasps(100_000, seed=2026, contact="hard")
    cc = crosscheck_grasps(b, methods="socp,lp,lp_circumscribed,closed_form")
    assert cc.unexplained == 0


# ---- epsilon ------------------------------------------------------------------------------
def test_signed_facet_distance_of_a_cube_and_the_linf_sum():
    cube = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    assert signed_facet_distance(cube)[0] == pytest.approx(1.0)
    assert signed_facet_distance(cube + 2.0)[0] == pytest.approx(-1.0)  # outside: signed
    # Minkowski sum of two segments [0, e1] and [0, e2]: the unit square
    pts = minkowski_points(np.array([[1.0, 0], [0, 1.0]]), 2)
    assert sorted(map(tuple, pts.tolist())) == [(0, 0), (0, 1), (1, 0), (1, 1)]


def test_linf_epsilon_of_antipodal_planar_pair():
    # Square half-width 1, theta = 45 deg, rho = 1: edge wrenches (±c, ±c, ...); the sum of
    # the two contacts' hulls {0, e1+, e1-} + {0, e2+, e2-}: its facet distance by hand.
    b = GraspBatch.from_lists([[[-1, 0], [1, 0]]], [[[1, 0], [-1, 0]]], mu=1.0)
    v, _, _, eps_inf = hull_verdicts(b, linf=True)
    c = math.sqrt(0.5)
    e = np.array([[c, c, c], [c, -c, -c], [-c, c, -c], [-c, -c, c]])
    pts = minkowski_points(e, 2)
    assert v.tolist() == [1] and eps_inf[0] == pytest.approx(signed_facet_distance(pts)[0])
    assert eps_inf[0] >= hull_verdicts(b)[1][0] - 1e-12  # L-infinity >= L1


# ---- CLI --------------------------------------------------------------------------------
def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "dualgrasp", *args], capture_output=True, text=True
    )


def test_cli_check_grasps_json(tmp_path):
    path = tmp_path / "cube.json"
    path.write_text(
        json.dumps(
            [
                {
                    "name": "cube",
                    "points": [[-1, 0, 0], [1, 0, 0]],
                    "normals": [[1, 0, 0], [-1, 0, 0]],
                }
            ]
        )
    )
    out = _cli("check", "--grasps", str(path), "--angle", "20", "--contact", "soft", "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert {"methods", "causes", "unexplained", "results"} <= set(d)
    assert d["unexplained"] == 0 and d["results"][0]["verdicts"]["socp"] is True
    hard = json.loads(
        _cli("check", "--grasps", str(path), "--angle", "20", "--contact", "hard", "--json").stdout
    )
    assert all(v is False for v in hard["results"][0]["verdicts"].values() if v is not None)


def test_cli_bad_grasp_file_exits_2_with_one_line(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("grasp,x,y,nx,ny\na,0,0,1,0\n")
    out = _cli("check", "--grasps", str(path), "--angle", "20")
    assert out.returncode == 2 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1 and "at least 2" in out.stderr


def test_cli_bad_cone_exits_2(tmp_path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps([{"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]]}]))
    out = _cli("check", "--grasps", str(path), "--angle", "20", "--cone", "pyramid:2")
    assert out.returncode == 2 and "pyramid:K" in out.stderr


def test_rank_cause_on_three_nearly_collinear_contacts():
    # Three contacts on a line have rank 5 (free rotation about it). 3e-9 off the line,
    # sigma_min / sigma_max = 1.4e-9: the SVD (1e-9) calls it full rank, the hull's facet
    # distance (~1e-10) does not; the grasp is flagged, with cause `rank`.
    def grasp(eps):
        return GraspBatch.from_lists([[[-1, 0, 0], [1, 0, 0], [0, eps, 0]]],
                                     [[[1, 0, 0], [-1, 0, 0], [0, 1, 0]]], mu=0.5)  # fmt: skip

    near = crosscheck_grasps(grasp(3e-9)).results()[0]
    assert near["sigma_rel"] < 1e-6 and near["cause"] == "rank"
    far = crosscheck_grasps(grasp(1e-3)).results()[0]
    assert far["cause"] is None and far["verdicts"]["socp"] is True
    on_line = crosscheck_grasps(grasp(0.0)).results()[0]
    assert on_line["cause"] is None and not any(
        on_line["verdicts"][m] for m in ("socp", "lp", "hull")
    )


def test_boundary_cause_just_above_the_off_midpoint_threshold():
    # mu = mu* (1 + 3e-8): t* = 5e-9 < tau for the programs, the hull's facet distance 1.2e-8
    # clears its 1e-10: they disagree, and every value is within the band: `boundary`.
    r = crosscheck_grasps(triangle_grasp(0.5 * (1 + 3e-8), 0.5)).results()[0]
    assert r["verdicts"]["hull"] is True and r["verdicts"]["socp"] is False
    assert r["cause"] == "boundary"
    assert crosscheck_grasps(triangle_grasp(0.5 * 1.01, 0.5)).results()[0]["cause"] is None


def test_inconclusive_cause_when_the_solver_stops_early():
    cc = crosscheck_grasps(triangle_grasp(0.5), methods="socp,hull", solver_options={"max_iter": 1})
    r = cc.results()[0]
    assert r["verdicts"]["socp"] is None and r["verdicts"]["hull"] is True
    assert r["cause"] == "inconclusive" and cc.methods["socp"].status_counts() == {
        "MaxIterations": 1
    }


def test_a_batch_with_a_grasp_far_from_closure_gives_each_grasp_its_own_t():
    """A block-diagonal batch stops on the gap of its summed objective: with a grasp of
    t* = -2.8e5 in it (two soft 3-D contacts whose normal forces cancel, mu = 1e4), the
    others' t* came out 12% low (0.0430 for 0.0491), still Solved. The blocks the batch's gap
    does not certify are re-solved without the others: every grasp gets the t* it has alone."""
    from dualgrasp.grasps.cases import random_grasps
    from dualgrasp.grasps.solve import program_verdicts

    b = random_grasps(1184, contact="soft", n_min=2, n_max=2, seed=3).with_mu(1e4).subset(range(1168, 1184))  # fmt: skip
    _, t16, s16 = program_verdicts("socp", b, solver_options={"batch_size": 16, "workers": 1})
    _, t1, s1 = program_verdicts("socp", b, solver_options={"batch_size": 1, "workers": 1})
    assert t1.min() < -1e5 and (t1 > 0.03).sum() >= 8  # the case: one far grasp, many close ones
    small = np.abs(t1) < 1
    assert np.abs(t16 - t1)[small].max() < 1e-6, np.c_[t16, t1][small]
    assert (s16 == s1).all()


def test_moved_names_and_the_old_solver_argument_still_work_with_a_warning():
    import dualgrasp.grasps as g

    b = random_grasps(6, dim=2, seed=3)
    with pytest.warns(DeprecationWarning, match="moved to dualgrasp.compare.grasps"):
        old = g.crosscheck_grasps
    assert old is crosscheck_grasps
    with pytest.warns(DeprecationWarning, match="backend="):
        a = crosscheck_grasps(b, methods="socp", solver="cvxpy")
    c = crosscheck_grasps(b, methods="socp", backend="cvxpy")
    assert list(a.methods) == list(c.methods) == ["socp_cvxpy"]
    assert np.array_equal(a.methods["socp_cvxpy"].verdict, c.methods["socp_cvxpy"].verdict)
    with pytest.raises(AttributeError):
        g.no_such_name  # noqa: B018


def test_a_batch_of_one_size_is_built_as_grasp_by_grasp_to_the_bit(monkeypatch):
    # The all-at-once checks and normalisation of GraspBatch.from_lists against its loop
    # (forced by declining the batch as one array): the same arrays, bit for bit, and the
    # same notes; a bad grasp is named the same way by both.
    from dualgrasp.grasps import model

    rng = np.random.default_rng(31)
    cases = []
    for d, n, contact in ((2, 2, "hard"), (3, 3, "soft"), (3, 4, "frictionless")):
        p = rng.normal(size=(40, n, d))
        nr = rng.normal(size=(40, n, d)) * np.where(rng.random((40, 1, 1)) < 0.5, 1.0, 1e-3)
        nr[::3] /= np.linalg.norm(nr[::3], axis=2, keepdims=True)  # some unit already
        cases.append((p, nr, contact))
    for p, nr, contact in cases:
        fast = GraspBatch.from_lists(p, nr, mu=0.4, contact=contact)
        with monkeypatch.context() as m:
            m.setattr(model, "_same_shape", lambda *a: None)
            slow = GraspBatch.from_lists(p, nr, mu=0.4, contact=contact)
        for f in ("points", "normals", "offsets", "rho", "gamma", "center"):
            assert np.array_equal(getattr(fast, f), getattr(slow, f)), f
        assert fast.notes == slow.notes and len(fast.notes) > 0
    p, nr, _ = cases[1]
    nr[7, 1] = 0.0
    with pytest.raises(ContactError, match="grasp 7 normals: contact 1 is a zero normal"):
        GraspBatch.from_lists(p, nr, mu=0.4)


# ---- the span closed form (docs/method.md#closed-form-span) -----------------------------
from dualgrasp.grasps.closed_form import CLOSED_FORM_STATUS, closed_form_verdicts, span_margin  # noqa: E402


def _three_fingers(tilt: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Three contacts at 120 degrees on the unit circle of the xy plane, normals to the
    centre; contact 0's normal tilted out of the plane by ``tilt`` (rad)."""
    a = np.pi / 2 + 2 * np.pi * np.arange(3) / 3
    P = np.stack([np.cos(a), np.sin(a), np.zeros(3)], axis=1)
    N = -P.copy()
    N[0] = math.cos(tilt) * N[0] + math.sin(tilt) * np.array([0.0, 0.0, 1.0])
    return P, N


@pytest.mark.parametrize("tilt_deg, closes", [(0.0, True), (15.0, True), (19.0, True), (21.0, False), (40.0, False)])  # fmt: skip
def test_three_fingers_close_iff_each_cone_meets_their_plane(tilt_deg, closes):
    # Equilibrium forces of three contacts lie in their plane; contact 0's 20-degree cone
    # meets it iff its normal is tilted less than 20 degrees out of it (by hand). The SOCP
    # (the program, solved) says the same.
    P, N = _three_fingers(math.radians(tilt_deg))
    b = GraspBatch.from_lists([P], [N], mu=math.tan(math.radians(20.0)))
    v, margin, code, applies = closed_form_verdicts(b)
    assert applies[0] and CLOSED_FORM_STATUS[code[0]] == "span"
    assert v[0] == int(closes)
    socp, _, _ = program_verdicts("socp", b)
    assert socp[0] == int(closes)
    if not closes:  # the margin is the cone's shortfall: 20 degrees less the tilt
        assert margin[0] == pytest.approx(math.radians(20.0 - tilt_deg), abs=1e-12)


def test_collinear_three_contacts_are_never_closure_by_rank():
    P = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]])
    N = np.array([[1.0, 0, 0], [0, 1.0, 0], [-1.0, 0, 0]])
    v, _, code, applies = closed_form_verdicts(GraspBatch.from_lists([P], [N], mu=0.8))
    assert applies[0] and v[0] == 0 and CLOSED_FORM_STATUS[code[0]] == "rank"


def test_frictionless_up_to_d_contacts_never_close():
    # 3 normals cannot span the planar wrench space R^3 positively; 6 cannot span R^6
    tri = GraspBatch.from_lists([[[0, 0], [1, 0], [0, 1]]], [[[1, 0], [-1, 0], [0, -1]]], mu=0.0)
    v, _, code, applies = closed_form_verdicts(tri)
    assert applies[0] and v[0] == 0 and CLOSED_FORM_STATUS[code[0]] == "rank"
    five = GraspBatch.from_lists([np.eye(3).tolist() + (-np.eye(3))[:2].tolist()], [(-np.eye(3)).tolist() + np.eye(3)[:2].tolist()], mu=0.0)  # fmt: skip
    assert closed_form_verdicts(five)[0][0] == 0
    four_planar = GraspBatch.from_lists([[[0, 0], [1, 0], [1, 1], [0, 1]]], [[[1, 0], [-1, 0], [0, -1], [0, 1]]], mu=0.0)  # fmt: skip
    assert not closed_form_verdicts(four_planar)[3][0]  # n = 4 > 3: not this rule's


def test_span_margin_by_hand():
    E = np.vstack([np.eye(3), -np.eye(3)])[None]
    # the octahedron's six rows: every plane through two has a row at 90 degrees each side
    assert span_margin(E)[0] == pytest.approx(math.pi / 2)
    # all in the closed half-space z >= 0 (three on its plane): no span, margin 0
    assert span_margin(np.abs(E))[0] == pytest.approx(0.0, abs=1e-15)
    # five of them without -z: z >= 0 holds all; tilting +x up by 0.1 rad keeps them in it
    tilted = np.array([[math.cos(0.1), 0, math.sin(0.1)], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0]])[None]  # fmt: skip
    assert span_margin(tilted)[0] <= 0
    # one row repeated: no two independent rows, no verdict
    assert np.isnan(span_margin(np.tile([[1.0, 0, 0]], (4, 1))[None]))[0]


@pytest.mark.parametrize("dim, n", [(2, 3), (2, 4), (3, 3)])
def test_span_closed_form_agrees_with_the_socp_on_random_grasps(dim, n):
    b = random_grasps(600, dim=dim, n_min=n, n_max=n, seed=31, contact="hard", mu_range=(0.05, 1.2))  # fmt: skip
    r = evaluate_grasps(b, ["socp", "closed_form"])
    s, c = r["socp"], r["closed_form"]
    assert c.applies.all()
    both = (s.verdict >= 0) & (c.verdict >= 0)
    assert both.mean() > 0.99
    assert np.array_equal(s.verdict[both], c.verdict[both])
    # both verdicts occur: the sample is not one-sided
    assert 0.05 < (c.verdict == 1).mean() < 0.95


def test_triage_gives_the_socps_verdicts_and_solves_only_where_it_must():
    from dualgrasp.methods.registry import get_grasp_method

    triage = get_grasp_method("socp_triage")
    assert not triage.default and triage.cone == "exact" and triage.family == "triage"
    b = random_grasps(400, dim=3, n_min=3, n_max=4, seed=7, contact="hard", mu_range=(0.05, 1.2))
    r = evaluate_grasps(b, ["socp", "socp_triage"])
    assert np.array_equal(r["socp"].verdict, r["socp_triage"].verdict)
    names = np.array(r["socp_triage"].status)[r["socp_triage"].status_code]
    # three contacts by the closed form, four by the SOCP (no closed form applies)
    assert set(names[b.sizes == 3]) == {"closed_form"} and set(names[b.sizes == 4]) == {"Solved"}
    # within the band of the closed form's boundary the SOCP decides
    P, N = _three_fingers(math.radians(20.0) - 1e-8)
    near = GraspBatch.from_lists([P, P], [N, N], mu=[math.tan(math.radians(20.0)), 0.5])
    t = evaluate_grasps(near, ["socp_triage"])["socp_triage"]
    assert [t.status[c] for c in t.status_code] == ["Solved", "closed_form"]
    # at a margin of 1e-8 rad the exact answer is a tie: the SOCP's verdict (t* against tau)
    assert t.verdict[0] == program_verdicts("socp", near.subset([0]))[0][0] and t.verdict[1] == 1
    # the closed form's value (rad) is at most the tilted cone's own margin, theta - alpha
    assert 0 < t.value[1] <= math.atan(0.5) - (math.radians(20.0) - 1e-8) + 1e-15
