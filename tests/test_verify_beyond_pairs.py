"""The campaign's checks beyond the planar pair: the n-contact oracles against an
independent HiGHS LP, the classifiers on designed rows, the mesh pipeline against brute-force
ray casting and hand sections, the robustness estimators against hand probabilities.

Each check module passes on the package (and says what it compared), the independent pieces
give hand values, and a check fails on the wrong answer it was written for (a fault's
effect passed in explicitly: nothing in ``src/`` is patched)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dualgrasp.grasps.model import GraspBatch
from dualgrasp.verify import classifier_checks, grasp_checks, robustness_checks
from dualgrasp.verify.tally import _Tally

pytest.importorskip("trimesh")
from dualgrasp.verify import mesh_checks


def _failed(t: _Tally) -> list[str]:
    return [f"{c.name}: {c.detail}" for c in t.checks if c.passed is False]


def test_independent_lp_decides_hand_grasps():
    # Two planar fingers face to face: force closure iff mu > 0 (2-D, hard).
    P = np.array([[0.0, 0.5], [1.0, 0.5]])
    N = np.array([[1.0, 0.0], [-1.0, 0.0]])
    assert grasp_checks.independent_verdict(grasp_checks.independent_wrenches(P, N, 0.3, "hard")) == 1  # fmt: skip
    assert grasp_checks.independent_verdict(grasp_checks.independent_wrenches(P, N, 0.0, "frictionless")) == 0  # fmt: skip
    # Fingers off the common normal by tan(a) = 0.5: closure iff mu > 0.5 (Nguyen).
    Q = np.array([[0.0, 0.0], [1.0, 0.5]])
    assert grasp_checks.independent_verdict(grasp_checks.independent_wrenches(Q, N, 0.6, "hard")) == 1  # fmt: skip
    assert grasp_checks.independent_verdict(grasp_checks.independent_wrenches(Q, N, 0.4, "hard")) == 0  # fmt: skip
    # 3-D: two hard fingers are never force closure (rank 5), two soft ones on the axis are.
    P3 = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    N3 = np.array([[1.0, 0, 0], [-1.0, 0, 0]])
    assert grasp_checks.independent_verdict(grasp_checks.independent_wrenches(P3, N3, 0.3, "hard")) == 0  # fmt: skip
    assert grasp_checks.independent_verdict(grasp_checks.independent_wrenches(P3, N3, 0.3, "soft", gamma=0.1)) == 1  # fmt: skip
    # The soft column count: 2 contacts x 8 edges x 2 torsions.
    assert grasp_checks.independent_wrenches(P3, N3, 0.3, "soft", gamma=0.1).shape == (6, 32)


def test_positive_span_value_is_the_lp_optimum_by_hand():
    # W = [e1, -e1, e2, -e2] in the plane (D = 2): lambda = 1/4 each, so s* = 1/4.
    W = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]])
    assert grasp_checks.positive_span(W) == pytest.approx(0.25, abs=1e-9)
    # All in a half-plane: no lambda > 0 balances (s* <= 0).
    assert grasp_checks.positive_span(np.array([[1.0, 1.0, 0.5], [0.0, 1.0, -1.0]])) <= 1e-12
    # Two independent columns in the plane: only lambda = 0 balances, which sums to 0, not 1.
    assert grasp_checks.positive_span(np.eye(2)) == -math.inf


def test_the_lps_solved_together_give_each_grasps_own_optimum():
    rng = np.random.default_rng(5)
    Ws = [rng.normal(size=(6, int(rng.integers(8, 300)))) + rng.normal(size=(6, 1)) * rng.uniform(0, 3) for _ in range(40)]  # fmt: skip
    alone = np.array([grasp_checks.positive_span(W) for W in Ws])
    assert 0 < (alone > 0).sum() < len(Ws)  # closures and not
    np.testing.assert_allclose(grasp_checks.positive_spans(Ws), alone, rtol=0, atol=1e-12)
    # An infeasible block (two independent columns in the plane): each grasp alone then.
    square = np.array([[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]])
    got = grasp_checks.positive_spans([square, np.eye(2), square])
    assert got[1] == -math.inf and got[0] == got[2] == pytest.approx(0.25, abs=1e-9)
    # The verdicts, as one grasp at a time: closure; two columns for D = 2 but no positive
    # balance, no; e1, -e1, e2 balance only with lambda_3 = 0, so s* = 0, a tie.
    Vs = [square, np.eye(2), square[:, :3]]
    assert grasp_checks.independent_verdicts(Vs).tolist() == [grasp_checks.independent_verdict(V) for V in Vs] == [1, 0, -1]  # fmt: skip


def test_grasp_checks_pass_and_compare_closures():
    t = _Tally()
    grasp_checks.check_grasp_oracles(t, np.random.default_rng(3), count=12)
    assert not _failed(t), _failed(t)[:5]
    names = {c.name for c in t.checks}
    for need in ("grasps:socp:d3-n3-hard", "grasps:lp_circumscribed:d3-n4-hard", "grasps:hull:d2-n3-hard",
                 "grasps:closed_form:d2-n2-hard", "grasps:rotation:socp:d3-n3-soft",
                 "grasps:pyramid-nesting:d3-n4-hard", "grasps:case:cube-two-hard-face-centres:socp",
                 "grasps:closed_form:d3-n3-hard", "grasps:closed_form:d2-n4-hard"):  # fmt: skip
        assert need in names, need
    decided = [c for c in t.checks if c.name.startswith("grasps:socp:") and c.passed]
    assert len(decided) == 8  # one per layout
    # the span closed form compared where it applies, the soft three not
    span = {c.name: c.passed for c in t.checks if c.name.startswith("grasps:closed_form:")}
    assert span["grasps:closed_form:d3-n3-hard"] and span["grasps:closed_form:d2-n3-hard"]
    assert "grasps:closed_form:d3-n3-soft" not in span  # applies to none of them: not compared


def test_the_independent_oracle_sees_a_wrong_cone():
    # The comparison a mu^2 cone would meet: verdicts of the exact cone at mu^2 against
    # the independent bracket at mu, on random 3-D grasps (the fault socp-cone-mu-squared).
    rng = np.random.default_rng(5)
    b = grasp_checks.random_batch(rng, 30, 3, 3, "hard")
    from dualgrasp.compare.grasps import evaluate_grasps

    wrong = evaluate_grasps(b.with_mu(b.mu**2), ["socp"])["socp"].verdict
    want = grasp_checks._independent(b, rng)["exact"]
    t = _Tally()
    grasp_checks._compare(t, "wrong-cone", wrong, want)
    assert t.checks[0].passed is False and "differ" in t.checks[0].detail


def test_classifier_rows_hold_and_name_each_rule():
    t = _Tally()
    classifier_checks.check_classifiers(t)
    assert not _failed(t)
    rows = classifier_checks.PAIR_ROWS, classifier_checks.GRASP_ROWS, classifier_checks.MESH_ROWS
    assert len(t.checks) == sum(map(len, rows)) + 1  # and the mesh's planar-vs-3-D count
    # Every cause of the three catalogues is some row's answer.
    from dualgrasp.compare.classify import CAUSES
    from dualgrasp.grasps.classify import GRASP_CAUSES
    from dualgrasp.mesh.causes import MESH_CAUSES

    assert {r[-1] for r in classifier_checks.PAIR_ROWS} - {None} == set(CAUSES)

    assert {r[-1] for r in classifier_checks.GRASP_ROWS} - {None} == set(GRASP_CAUSES)
    assert {r[-1] for r in classifier_checks.MESH_ROWS} - {None} == set(MESH_CAUSES)


def test_mesh_checks_pass_on_box_sphere_and_a_non_convex_prism():
    t = _Tally()
    mesh_checks.check_mesh_pipeline(t, np.random.default_rng(2), count=12, angles=(20.0,))
    assert not _failed(t), _failed(t)[:5]
    names = {c.name for c in t.checks}
    for obj in ("box", "sphere", "l-prism"):
        assert f"mesh:rays:{obj}" in names and f"mesh:socp_3d:{obj}@20" in names
    assert "mesh:sections:l-prism" in names


def test_a_column_with_nothing_to_compare_is_skipped_not_failed():
    # Ten sphere grasps at 12 degrees: the 3-D closed form decides none of them (the line
    # test is not exact there), which is no failure of it; every column is still compared
    # on some object and angle.
    t = _Tally()
    mesh_checks.check_mesh_pipeline(t, np.random.default_rng([0, 3]), count=10)
    by_name = {c.name: c for c in t.checks}
    assert by_name["mesh:closed_form_3d:sphere@12"].passed is None
    assert "0 grasps" in by_name["mesh:closed_form_3d:sphere@12"].detail
    assert by_name["mesh:analyses-coverage"].passed is True
    assert not _failed(t), _failed(t)[:5]


def test_l_prism_is_the_l_extruded():
    m = mesh_checks.l_prism()
    assert m.mesh.is_watertight
    # Area of the L (2 x 0.8 + 0.8 x 1.2 = 2.56) times the height 1.
    assert m.mesh.volume == pytest.approx(2.56, rel=1e-12)


def test_brute_force_ray_cast_by_hand():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 2], [1, 0, 2], [0, 1, 2]])
    F = np.array([[0, 1, 2], [3, 4, 5]])
    face, dist = mesh_checks.first_hit(V, F, np.array([[0.2, 0.2, -1.0], [0.2, 0.2, 3.0], [5, 5, -1.0]]),
                                       np.array([[0, 0, 1.0], [0, 0, -1.0], [0, 0, 1.0]]))  # fmt: skip
    assert face.tolist() == [0, 1, -1] and dist[:2].tolist() == [1.0, 1.0]
    # On the hypotenuse of the triangle: within EDGE_TOL of an edge, left out (-2).
    face, _ = mesh_checks.first_hit(V, F, np.array([[0.5, 0.5, -1.0]]), np.array([[0, 0, 1.0]]))
    assert face.tolist() == [-2]


def test_robustness_checks_pass_and_the_hand_band():
    t = _Tally()
    robustness_checks.check_robustness(t, np.random.default_rng(4), draws=6000, points=80)
    assert not _failed(t), _failed(t)
    assert robustness_checks.band(0.0, 1.0, 1 / math.sqrt(2)) == pytest.approx(0.682689492137, abs=1e-12)  # fmt: skip
    # Far outside the band: nothing; far inside: everything.
    assert robustness_checks.band(10.0, 1.0, 0.1) == pytest.approx(0.0, abs=1e-15)
    assert robustness_checks.band(0.0, 10.0, 0.1) == pytest.approx(1.0, abs=1e-15)
    assert sum(c.name.startswith("robustness:map-bounds:") for c in t.checks) == 3
    assert sum(c.name.startswith("robustness:contour-error:") for c in t.checks) == 2


def test_a_monte_carlo_off_the_hand_value_fails_its_check():
    # A pair on the rectangle's facing sides near the band's edge: its hand value, then a
    # wrong one (0.5) that the Monte Carlo estimate must be many standard errors from, with
    # fresh draws per pair and with common random numbers (two checks a value).
    from dualgrasp.geometry.shapes import builtin

    rect = builtin("rectangle")
    th = math.radians(30)
    w = 2 * math.tan(th)
    right = robustness_checks.band(0.9 * w, w, 0.15)
    t = _Tally()
    for want in (right, 0.5):
        robustness_checks._mc(t, "rect", rect, 2.0, 8.0 + 0.9 * w, th, 0.15, want, np.random.default_rng(1), 4000)  # fmt: skip
    assert [(c.name, c.passed) for c in t.checks] == [("rect", True), ("rect:common", True), ("rect", False), ("rect:common", False)]  # fmt: skip
    assert abs(right - 0.5) > 0.1


def test_a_soft_grasp_whose_line_leaves_a_cone_gets_one_verdict_from_both_oracles():
    # Two soft fingers whose line leaves a cone by a little: the verdict rests on the small
    # torsion (gamma = 1e-3), which the independent wrenches carry on their own.
    P = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    n2 = np.array([-1.0, 0.3, 0.0])
    N = np.array([[1.0, 0.0, 0.0], n2 / np.linalg.norm(n2)])
    small = grasp_checks.independent_verdict(grasp_checks.independent_wrenches(P, N, 0.25, "soft", gamma=1e-3, k=64))  # fmt: skip
    b = GraspBatch.from_lists([P], [N], mu=0.25, contact="soft", gamma=[1e-3])
    from dualgrasp.compare.grasps import evaluate_grasps

    assert small == int(evaluate_grasps(b, ["socp"])["socp"].verdict[0])
