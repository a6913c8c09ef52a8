"""Benchmark scores (issue 29, Deliver 2; docs/method.md#scores).

The friction-list rule against a transcription of GraspNet's loop; exact scores on hand
cases and against the SOCP at each list entry; every re-implementation under
examples/flawed/ diagnosed with its own slips; a checkout loaded with placeholders for its
missing dependencies; the command line.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dualgrasp.config import GRASPNET_FRICTION
from dualgrasp.diagnosis.gate import Allow, judge
from dualgrasp.diagnosis.scores import (
    audit_scores,
    benchmark_score,
    check_friction_list,
    exact_verdicts,
    score_probes,
    score_steps,
)
from dualgrasp.errors import InputError
from dualgrasp.grasps.cases import off_midpoint_threshold, random_grasps, triangle_grasp
from dualgrasp.grasps.min_mu import min_mu
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.grasps.solve import program_verdicts
from dualgrasp.methods.checkouts import checkout_function, load_checkout
from examples.flawed import antipodal, pyramid_k

F = GRASPNET_FRICTION


def graspnet_loop(closes, friction):
    """GraspNet's scoring loop in our words: walk the list; when a "yes" is followed by a
    "no", the score is the entry of the "yes"; a "yes" at the last entry scores it; a "no"
    at the first ends with -1."""
    score, before = -1.0, False
    for i, mu in enumerate(friction):
        now = bool(closes[i])
        if before and not now:
            return friction[i - 1]
        if now and i == len(friction) - 1:
            return mu
        if i == 0 and not now:
            return -1.0
        before = now
    return score


# ---- the rule ---------------------------------------------------------------------------
@given(st.lists(st.lists(st.integers(0, 1), min_size=6, max_size=6), min_size=1, max_size=30))
def test_rule_is_graspnets_loop(rows):
    """Any verdicts, monotone or not: the vectorised rule gives the loop's score."""
    got = benchmark_score(np.array(rows), F)
    assert got.tolist() == [graspnet_loop(r, F) for r in rows]


def test_rule_by_hand():
    V = [[1, 1, 0, 0, 0, 0], [1] * 6, [0, 1, 1, 1, 1, 1], [1, -1, 0, 0, 0, 0], [1, 0, -1, -1, -1, -1]]  # fmt: skip
    got = benchmark_score(np.array(V), F)
    assert got[:3].tolist() == [1.0, 0.2, -1.0]
    assert math.isnan(got[3])  # undecided before the first "no": the rule cannot go on
    assert got[4] == 1.2  # undecided after it: never read
    assert score_steps([0.2, -1.0, 0.6], [0.6, 0.2, 0.6], F).tolist() == [-2, 6, 0]
    with pytest.raises(InputError, match="appears twice"):
        check_friction_list([0.4, 0.4])
    with pytest.raises(InputError, match="finite number in"):
        check_friction_list([1.0, 0.0])
    with pytest.raises(InputError, match="empty"):
        check_friction_list([])


# ---- exact scores -----------------------------------------------------------------------
def _pair(tan_a: float, dim: int = 2, contact: str = "hard") -> GraspBatch:
    """Two contacts on the x axis whose inward normals make angle a with the line."""
    c, s = 1 / math.sqrt(1 + tan_a**2), tan_a / math.sqrt(1 + tan_a**2)
    z = [0.0] if dim == 3 else []
    return GraspBatch.from_lists(
        [[[0, 0, *z], [1, 0, *z]]], [[[c, s, *z], [-c, s, *z]]], mu=1.0, contact=contact
    )


@pytest.mark.parametrize(
    ("tan_a", "dim", "contact", "score"),
    [
        (0.0, 2, "hard", 0.2),  # facing along the line: mu* = 0, any entry closes
        (0.5, 2, "hard", 0.6),  # mu* = tan a = 0.5: the smallest entry above it
        (0.7, 3, "soft", 0.8),  # coplanar soft pair: the line test is exact
        (1.3, 2, "hard", -1.0),  # mu* = 1.3 above the list
        (0.3, 3, "hard", -1.0),  # two hard 3-D contacts: rank 5, never closure
    ],
)
def test_exact_score_by_hand(tan_a, dim, contact, score):
    b = _pair(tan_a, dim, contact)
    assert benchmark_score(exact_verdicts(min_mu(b), F), F).tolist() == [score]


def test_exact_score_of_the_off_midpoint_triangle():
    for shift, score in ((0.3, 0.4), (0.5, 0.6), (0.05, 0.2), (1.25, -1.0)):
        b = triangle_grasp(0.5, shift=shift)
        assert off_midpoint_threshold(shift, 1.0) == shift
        assert benchmark_score(exact_verdicts(min_mu(b), F), F).tolist() == [score]


def test_an_entry_on_mu_star_is_undetermined_but_a_designed_edge_is_not():
    b = GraspBatch.from_lists([[[0, 0], [1, 0.4]]], [[[1, 0], [-1, 0]]], mu=1.0)  # tan a = 0.4
    mm = min_mu(b)
    assert abs(mm.mu_star[0] - 0.4) < 1e-15
    assert exact_verdicts(mm, F)[0].tolist() == [1, 1, 1, 1, -1, 0]
    assert exact_verdicts(mm, F, closed=True)[0].tolist() == [1, 1, 1, 1, 1, 0]
    designed = exact_verdicts(mm, F, truth=np.array([0.4]))
    assert designed[0].tolist() == [1, 1, 1, 1, 0, 0]
    pb, truth = score_probes(2, F, "hard")
    assert pb.count == 4 * len(F) and np.isinf(truth[3::4]).all()
    assert np.allclose(min_mu(pb).mu_star, truth, rtol=1e-15, atol=0)


@pytest.mark.slow  # the SOCP at six entries on 300 grasps: about 4 s
def test_exact_scores_match_the_socp_at_each_entry():
    """mu* and its bracket give the same score as solving the SOCP at every entry."""
    b = random_grasps(300, seed=5, contact="soft", mu_range=(0.2, 1.0))
    exact = benchmark_score(exact_verdicts(min_mu(b), F), F)
    cols = [program_verdicts("socp", b.with_mu(np.full(b.count, m)))[0] for m in F]
    scan = benchmark_score(np.stack(cols, axis=1), F)
    both = np.isfinite(exact) & np.isfinite(scan)
    assert both.mean() > 0.99
    assert (exact[both] == scan[both]).all()


# ---- the flawed examples ----------------------------------------------------------------
def _jaws(count=80, seed=3, flip=0.1):
    """Two soft contacts on a sphere of radius 0.05, normals tilted, some reversed."""
    rng = np.random.default_rng(seed)
    P, N = [], []
    for _ in range(count):
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        tilt = [v / np.linalg.norm(v) for v in (d + rng.normal(size=3) * 0.6, -d + rng.normal(size=3) * 0.6)]  # fmt: skip
        if rng.random() < flip:
            tilt[1] = -tilt[1]
        P.append([-0.05 * d, 0.05 * d])
        N.append(tilt)
    return GraspBatch.from_lists(P, N, mu=1.0, contact="soft")


def _slips(a, probes):
    return set(a.pattern_counts(a._part(probes)))


def test_the_correct_line_test_is_exact_in_the_plane():
    b = random_grasps(200, dim=2, n_min=2, n_max=2, seed=2, mu_range=(0.2, 1.0))
    a = audit_scores(antipodal.line_test, b)
    f = a.finding()
    assert f.verdict == "correct" and f.compared > 200 and not a.differs.any()


def test_line_tests_on_soft_jaws_are_named_by_their_slips():
    b = _jaws()
    a = audit_scores(antipodal.line_test, b)
    assert a.named() == ("antipodal-only",) and _slips(a, True) == set()
    a = audit_scores(antipodal.line_test_abs, b)
    assert a.named() == ("antipodal-only", "sign-blind")
    assert _slips(a, True) == {"sign-blind"}  # the mixed probes
    a = audit_scores(antipodal.line_test_closed, b)
    assert a.named() == ("antipodal-only", "closed-cone")
    assert a.pattern_counts(a._part(True)) == {"closed-cone": 3 * len(F)}  # every edge probe
    assert a.finding().explained == 1.0 and not a.unexplained()


def test_graspnet_style_checkout_file_is_three_slips():
    gf = checkout_function("examples/flawed/graspnet_style.py")
    a = audit_scores(gf, _jaws())
    f = a.finding()
    assert (f.pattern, f.also) == ("antipodal-only", ("sign-blind", "closed-cone"))
    assert f.explained == 1.0 and f.fails
    assert judge([f], Allow.parse(["antipodal-only", "sign-blind", "closed-cone"]))[0].verdict == "allowed"  # fmt: skip
    assert gf.source.startswith("graspnet ") and "PointGraspMetrics3D.force_closure" in gf.source


def test_squeeze_only_is_named_on_the_spread_probes():
    def squeeze(points, normals, mu):
        p, n = np.asarray(points), np.asarray(normals)
        d = p[1] - p[0]
        return antipodal._inside(n[0], d, mu) and antipodal._inside(n[1], -d, mu)

    a = audit_scores(squeeze, _jaws(40))
    assert _slips(a, True) == {"squeeze-only"}
    # the edge-spread probes but the one at the largest entry (exact score -1 there too)
    assert a.pattern_counts(a._part(True))["squeeze-only"] == len(F) - 1


@pytest.mark.slow  # 28 pyramid references: about 2 s
def test_pyramid_k_example_is_named_with_k_4():
    b = random_grasps(60, seed=11, n_min=3, n_max=4, mu_range=(0.2, 1.0))
    a = audit_scores(pyramid_k.force_closure, b, probes=False)
    f = a.finding()
    assert f.pattern == "pyramid-k" and f.parameter == "k = 4, inscribed", a.lines()


@pytest.mark.acceptance  # cvxpy per grasp and entry: about 15 s (the release tier: .ci/run within 15 minutes)
def test_torsion_model_example_is_named_with_its_radius():
    from examples.flawed import torsion_model

    a = audit_scores(torsion_model.force_closure, _jaws(120, seed=3, flip=0.0), finger_radius=0.2)  # fmt: skip
    f = a.finding()
    assert f.pattern == "torsion-model" and f.parameter == "pi r^2 mu, r = 0.2"
    assert f.explained >= 0.99


def test_a_test_that_ignores_the_grasp_is_unexplained_with_its_data():
    a = audit_scores(lambda p, n, mu: mu > 0.9, _jaws(30), probes=False)
    f = a.finding()
    assert f.pattern == "unexplained" and f.fails
    row = a.to_dict()["unexplained"][0]
    assert len(row["points"]) == 2 and row["causes"] == ["unexplained"]


# ---- checkouts --------------------------------------------------------------------------
QUALITY = """
import logging
import numpy as np
try:
    import pyhull.convex_hull as cvh          # missing here: a placeholder
except ImportError:
    logging.warning('Failed to import pyhull')
import cvxopt_not_installed_anywhere as cvx
from .grasp import PointGrasp                 # relative: a placeholder
from dexnet.grasping import GraspableObject3D
cvx.solvers.options['show_progress'] = False

class PointGraspMetrics3D:
    @staticmethod
    def force_closure(c1, c2, friction_coef, use_abs_value=True):
        n1 = -c1.normal                        # outward normals, negated back
        d = (c2.point - c1.point) / np.linalg.norm(c2.point - c1.point)
        return int(n1.dot(d) > np.cos(np.arctan(friction_coef)))

    @staticmethod
    def force_closure_qp(*a):
        return cvx.solvers.qp(*a)
"""


@pytest.fixture
def checkout(tmp_path):
    f = tmp_path / "graspnetAPI" / "graspnetAPI" / "utils" / "dexnet" / "grasping" / "quality.py"
    f.parent.mkdir(parents=True)
    f.write_text(textwrap.dedent(QUALITY))
    return tmp_path / "graspnetAPI"


def test_a_checkout_runs_with_placeholders(checkout):
    co = load_checkout(checkout, "graspnet")
    assert co.commit is None and co.file.name == "quality.py"
    with pytest.raises(InputError, match="not installed here"):
        co.metrics.force_closure_qp(1, 2)
    gf = checkout_function(checkout)
    c = 1 / math.sqrt(1 + 0.3**2)
    pts, nrm = [[0, 0, 0], [1, 0, 0]], [[c, 0.3 * c, 0], [-1, 0, 0]]
    assert gf.fn(pts, nrm, 0.31) is True and gf.fn(pts, nrm, 0.29) is False
    assert gf.fn(pts * 2, nrm * 2, 0.5) is None  # four contacts: not a two-contact test


def test_a_git_checkout_names_its_commit(checkout):
    run = {"cwd": checkout, "capture_output": True, "check": True}
    subprocess.run(["git", "init", "-q"], **run)
    subprocess.run(["git", "-c", "user.email=a@b", "-c", "user.name=a", "add", "."], **run)
    subprocess.run(["git", "-c", "user.email=a@b", "-c", "user.name=a", "commit", "-qm", "x"], **run)  # fmt: skip
    head = subprocess.run(["git", "rev-parse", "HEAD"], text=True, **run).stdout.strip()
    assert load_checkout(checkout).commit == head


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("x = (", "cannot be read as Python"),
        ("raise RuntimeError('boom')", "running it failed: RuntimeError: boom"),
        ("class Other: pass", "defines no PointGraspMetrics3D.force_closure"),
    ],
)
def test_a_bad_checkout_is_one_line(tmp_path, text, message):
    f = tmp_path / "quality.py"
    f.write_text(text)
    with pytest.raises(InputError, match=message):
        load_checkout(f)


def test_a_missing_checkout_is_one_line(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        load_checkout(tmp_path / "nothing")
    with pytest.raises(InputError, match="is it a dexnet checkout"):
        load_checkout(tmp_path, "dexnet")
    with pytest.raises(InputError, match="kind must be one of"):
        load_checkout(tmp_path, "other")


# ---- the command line -------------------------------------------------------------------
def _cli(*args):
    return subprocess.run([sys.executable, "-m", "dualgrasp", "score", *args], capture_output=True, text=True)  # fmt: skip


@pytest.fixture
def jaw_file(tmp_path):
    b = _jaws(30)
    path = tmp_path / "jaws.json"
    grasps = [{"points": b.grasp(g)[0].tolist(), "normals": b.grasp(g)[1].tolist()} for g in range(b.count)]  # fmt: skip
    path.write_text(json.dumps({"grasps": grasps}))
    return path


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_cli_names_the_slips_and_fails(jaw_file):
    r = _cli("--grasps", str(jaw_file), "--graspnet", "examples/flawed/graspnet_style.py", "--json")
    assert r.returncode == 1, r.stderr
    doc = json.loads(r.stdout)
    assert doc["contact"] == "soft" and doc["friction"] == list(F)
    assert doc["finding"]["pattern"] == "antipodal-only"
    assert doc["finding"]["also"] == ["sign-blind", "closed-cone"]
    assert {"grasps", "probes", "quantised", "parameters"} <= set(doc["summary"])
    assert len(doc["results"]) == 30 and doc["results"][0]["source"] == "grasp"
    assert "antipodal-only" in r.stderr
    ok = _cli("--grasps", str(jaw_file), "--method", "examples.flawed.antipodal:line_test_abs",
              "--allow", "antipodal-only", "--allow", "sign-blind")  # fmt: skip
    assert ok.returncode == 0, ok.stderr
    assert "antipodal-only, with sign-blind (allowed)" in ok.stdout


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_cli_refuses_bad_input_in_one_line(jaw_file, tmp_path):
    for args, message in (
        (["--friction", "0.4,0.4"], "appears twice"),
        (["--friction", "a,b"], "comma-separated numbers"),
        (["--graspnet", str(tmp_path / "none")], "no such file"),
        (["--allow", "nonsense"], "unknown pattern"),
    ):
        extra = [] if any(a.startswith("--graspnet") for a in args) else ["--method", "examples.flawed.antipodal:line_test"]  # fmt: skip
        r = _cli("--grasps", str(jaw_file), *extra, *args)
        assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
    r = _cli("--grasps", str(jaw_file))
    assert (
        r.returncode == 2
        and "one of the arguments --method --graspnet --dexnet --graspnet-qp --dexnet-qp is required"
        in r.stderr
    )


# ---- the QP of a checkout ---------------------------------------------------------------
QP_QUALITY = """
import numpy as np
from dexnet.grasping import PointGrasp, GraspableObject3D, GraspQualityConfig   # absent here

class PointGraspMetrics3D:
    @staticmethod
    def force_closure(c1, c2, friction_coef, use_abs_value=True):
        return 0

    @staticmethod
    def grasp_quality(grasp, obj, params, vis=False):
        if not isinstance(grasp, PointGrasp) or not isinstance(params, GraspQualityConfig):
            raise ValueError("wrong types")
        found, contacts = grasp.close_fingers(obj)
        print("noise on stdout")                 # must not reach the user's output
        total = np.zeros(3)
        for c in contacts:
            ok, cone, normal = c.friction_cone(params.num_cone_faces, params.friction_coef)
            ok2, torques = c.torques(cone)
            total += -normal
        # a stand-in for the QP: closure iff the inward normals cancel and mu > 0.5
        return int(np.linalg.norm(total) < 1e-9 and params.friction_coef > 0.5 and 'torque_scaling' in params.keys())
"""

QP_CONTACTS = """
import numpy as np
import IPython_not_here

class Contact3D:
    def __init__(self, graspable, contact_point, in_direction=None):
        raise RuntimeError("needs an SDF")

    def friction_cone(self, num_cone_faces=8, friction_coef=0.5):
        return True, np.tile(-self.normal_[:, None], (1, num_cone_faces)), self.normal_

    def torques(self, forces):
        arm = self.graspable_.moment_arm(self.point_)
        return True, np.cross(arm, forces.T).T
"""


def test_the_qp_of_a_checkout_runs_on_its_own_contacts(tmp_path, capsys):
    from dualgrasp.methods.checkouts import checkout_qp_function

    d = tmp_path / "src" / "dexnet" / "grasping"
    d.mkdir(parents=True)
    (d / "quality.py").write_text(textwrap.dedent(QP_QUALITY))
    (d / "contacts.py").write_text(textwrap.dedent(QP_CONTACTS))
    gf = checkout_qp_function(tmp_path, "dexnet")
    assert "force_closure_qp" in gf.source and "wrench_norm_thresh=0.001" in gf.source
    pts, nrm = [[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]]
    assert gf.kind == "verdict"
    assert gf.fn(pts, nrm, 0.6) == 1.0 and gf.fn(pts, nrm, 0.4) == 0.0
    assert gf.fn(pts, [[1, 0, 0], [0, 1, 0]], 0.6) == 0.0
    assert "noise" not in capsys.readouterr().out


# ---- an object set ----------------------------------------------------------------------
def test_mesh_scores_resume_and_report(tmp_path):
    pytest.importorskip("trimesh")
    from dualgrasp.diagnosis.scores import audit_probes
    from dualgrasp.mesh.scores import ScoreSpec, load_score_records, run_scores
    from dualgrasp.report.scores import write_score_report

    spec = ScoreSpec(objects=("box", "cylinder"), scorers=("method=examples.flawed.antipodal:line_test_abs",), grasps=12)  # fmt: skip
    out = tmp_path / "res"
    first = run_scores(spec, out, scheduler="sync")
    again = run_scores(spec, out, scheduler="sync")
    assert (first.done, first.skipped, again.skipped) == (2, 0, 2)
    recs = load_score_records(out)
    assert [r["status"] for r in recs] == ["ok", "ok"] and all(r["grasps"] > 0 for r in recs)
    probes = {spec.scorers[0]: audit_probes(antipodal.line_test_abs)}
    s = write_score_report(tmp_path / "rep", recs, probes, friction=F, results=str(out), reproducible=True)  # fmt: skip
    assert s["scorers"][spec.scorers[0]]["probes"]["patterns"] == {"sign-blind": len(F)}
    md = (tmp_path / "rep" / "report.md").read_text()
    assert md.index("## Key findings") < md.index("## How to read") < md.index("## Glossary")
    assert "sign-blind" in md and (tmp_path / "rep" / "figures" / "score-differences.svg").is_file()


def test_the_pytest_helper_names_the_slip_and_passes_an_allowed_one():
    from dualgrasp.testing import ScoresDiffer, assert_scores_exact

    b = _jaws(30)
    with pytest.raises(ScoresDiffer, match="antipodal-only, with sign-blind") as err:
        assert_scores_exact(antipodal.line_test_abs, b)
    assert err.value.audit.finding().disagreements > 0
    a = assert_scores_exact(antipodal.line_test_abs, b, allow=["antipodal-only", "sign-blind"])
    assert a.named() == ("antipodal-only", "sign-blind")
    plane = random_grasps(40, dim=2, n_min=2, n_max=2, seed=4, mu_range=(0.2, 1.0))
    assert not assert_scores_exact(antipodal.line_test, plane).differs.any()


def test_a_checkout_file_changed_since_its_commit_says_so(checkout):
    run = {"cwd": checkout, "capture_output": True, "check": True}
    subprocess.run(["git", "init", "-q"], **run)
    subprocess.run(["git", "-c", "user.email=a@b", "-c", "user.name=a", "add", "."], **run)
    subprocess.run(["git", "-c", "user.email=a@b", "-c", "user.name=a", "commit", "-qm", "x"], **run)  # fmt: skip
    f = checkout / "graspnetAPI" / "utils" / "dexnet" / "grasping" / "quality.py"
    f.write_text(f.read_text() + "\n# edited\n")
    assert load_checkout(checkout).commit.endswith("with local changes to the file")


@pytest.mark.slow  # a subprocess: about 2 s
def test_mesh_scores_refuses_a_report_inside_its_results_before_any_work(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "dualgrasp", "mesh", "scores", str(tmp_path), "--method",
         "examples.flawed.antipodal:line_test", "--out", str(tmp_path / "res"), "--report", str(tmp_path / "res" / "rep")],
        capture_output=True, text=True,
    )  # fmt: skip
    assert r.returncode == 2 and "must be apart" in r.stderr and not (tmp_path / "res").exists()


def test_steps_and_quantisation_counts_by_hand():
    a = audit_scores(antipodal.line_test_abs, _jaws(60))
    for probes in (False, True):
        mask = a._part(probes)
        d = a.differs & mask
        want: dict[int, int] = {}
        for g in np.flatnonzero(d):
            k = int(score_steps([a.user[g]], [a.exact[g]], F)[0])
            want[k] = want.get(k, 0) + 1
        assert a.steps(mask) == want
    assert sum(a.steps().values()) == int(a.differs.sum())
    q = a.quantisation()
    mine = np.arange(a.count) < a.given
    ok = mine & np.isfinite(a.exact) & (a.exact > 0) & np.isfinite(a.min_mu.upper)
    assert q["scored"] == int(ok.sum()) > 0
    gaps = a.exact[ok] - a.min_mu.upper[ok]
    assert q["max_gap"] == pytest.approx(gaps.max()) and 0 < q["max_gap"] <= 0.2 + 1e-12


def test_the_text_and_the_list_overflow_by_hand():
    a = audit_scores(antipodal.line_test_abs, _jaws(60))
    text = "\n".join(a.lines())
    assert "your grasps: " in text and "95% CI" in text and "designed probes: " in text
    mine = np.arange(a.count) < a.given
    above = mine & np.isfinite(a.exact) & (a.exact < 0) & np.isfinite(a.min_mu.mu_star)
    assert a.quantisation()["above_list"] == int(above.sum()) > 0  # mu* beyond 1.2: no score
