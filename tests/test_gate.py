"""The gate (issue 26): an audited method with a finding fails every way a user runs it.

The acceptance matrix: a sign-blind, a closed-cone, a squeeze-only, a missing-atan and a
pyramid-k function each fail ``dualgrasp check``, ``check --grasps``, the assertion helpers
and a pytest file using the plugin, with the pattern named; a correct function passes all
of them; ``--allow squeeze-only`` (``allow=``) lets the squeeze-only one pass. Where a
pattern belongs to one kind of input only, the matrix uses the commands of that kind:
sign-blind, closed-cone and squeeze-only are two-contact (planar pair) patterns, checked
with ``check SHAPE``, ``assert_methods_agree`` and ``dualgrasp_assert_agree``; pyramid-k is a
3-D n-contact pattern (in the plane a cone is its two edges, a pyramid is exact), checked
with ``check --grasps``, ``assert_grasps_agree`` and ``dualgrasp_assert_grasps_agree``;
missing-atan and the correct function are checked with both.

Then the rule's other promises: findings first in the text output and the reports, the
strict grasp files, a diagnosis that says when a pattern does not fit in shape, and the new
patterns (missing-atan, mu-not-squared, half-angle-as-full) named from both stacks.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import dualgrasp
from dualgrasp.cli import main
from dualgrasp.diagnosis.gate import Allow, Finding, allowable, judge, problems
from dualgrasp.errors import InputError
from dualgrasp.grasps import read_grasps
from dualgrasp.grasps.cases import random_grasps
from dualgrasp.testing import (  # fmt: skip
    GraspsDisagree,
    MethodsDisagree,
    assert_grasps_agree,
    assert_methods_agree,
)

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))  # examples/ is a directory of the repository, not installed

from examples.flawed import (  # noqa: E402
    closed_cone,
    correct,
    half_angle_as_full,
    missing_atan,
    mu_not_squared,
    pyramid_k,
    sign_blind,
    squeeze_only,
)

#: The two-contact patterns of the matrix, by their example's import path.
PAIR = {
    "sign-blind": "examples.flawed.sign_blind:force_closure",
    "closed-cone": "examples.flawed.closed_cone:force_closure",
    "squeeze-only": "examples.flawed.squeeze_only:force_closure",
    "missing-atan": "examples.flawed.missing_atan:force_closure",
}
PAIR_FN = {
    "sign-blind": sign_blind.force_closure,
    "closed-cone": closed_cone.force_closure,
    "squeeze-only": squeeze_only.force_closure,
    "missing-atan": missing_atan.force_closure,
}
SHAPE, ANGLE, SAMPLES = "comb", 30.0, 30
PAIR_CLI = ["check", SHAPE, "--angle", "30", "--samples", str(SAMPLES), "--methods", "closed_form"]


def _clean_env() -> dict[str, str]:
    """This process's environment without pytest-xdist's worker variables: a user's pytest
    run is not an xdist worker (pytest-benchmark warns in one, an error under -W error)."""
    return {k: v for k, v in os.environ.items() if not k.startswith("PYTEST_XDIST")}


def _run(capsys, args):
    rc = main([str(a) for a in args])
    out = capsys.readouterr()
    return rc, out.out, out.err


def _grasp_file(path: Path, batch) -> Path:
    objs = [{"name": batch.names[g], "points": batch.grasp(g)[0].tolist(), "normals": batch.grasp(g)[1].tolist()} for g in range(batch.count)]  # fmt: skip
    path.write_text(json.dumps(objs))
    return path


@pytest.fixture(scope="module")
def grasp_files(tmp_path_factory):
    """3-D hard grasps on which the 4-pyramid example is named pyramid-k (k = 4) from the
    file alone at 35 degrees, and 2-D grasps for the missing-atan and correct functions at
    40 degrees (the seeds fixed: the file is the same on every run)."""
    root = tmp_path_factory.mktemp("grasps")
    return {
        "3d": _grasp_file(
            root / "hard3d.json", random_grasps(40, dim=3, seed=4, contact="hard", n_min=3, n_max=5)
        ),  # fmt: skip
        "2d": _grasp_file(root / "planar.json", random_grasps(60, dim=2, seed=1, n_min=2, n_max=4)),
    }


# --------------------------------------------------------------------------------------
# The matrix: check SHAPE and assert_methods_agree (two-contact patterns)
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("pattern", list(PAIR))
def test_check_shape_exits_1_naming_the_pattern(capsys, pattern):
    rc, out, err = _run(capsys, [*PAIR_CLI, "--method", f"mine={PAIR[pattern]}"])
    assert rc == 1, err
    last = err.strip().splitlines()[-1]
    assert (
        last.startswith("dualgrasp check: method mine: ")
        and pattern in last
        and "exit status 1" in last
    )
    # findings first: the verdict is above the table of methods
    head = out.index(f"mine: {pattern}")
    assert head < out.index("closure no closure") and "explains 100.0% of its" in out[head:]
    assert out[head:].split("\n", 4)[1].strip().startswith("e.g. ")  # its examples under it


def test_check_shape_correct_passes_and_allow_accepts_squeeze_only(capsys):
    rc, out, err = _run(
        capsys, [*PAIR_CLI, "--method", "mine=examples.flawed.correct:force_closure"]
    )
    assert rc == 0 and err == "", err
    assert "mine: correct: agrees with the reference on all" in out
    allowed = [*PAIR_CLI, "--method", f"mine={PAIR['squeeze-only']}", "--allow", "squeeze-only", "--json"]  # fmt: skip
    rc, out, _ = _run(capsys, allowed)
    f = json.loads(out)["findings"]
    assert rc == 0 and f[0]["verdict"] == "allowed" and f[0]["pattern"] == "squeeze-only"
    assert json.loads(out)["allow"] == ["squeeze-only"]
    # An allow names the pattern it accepts, no other: a sign-blind method still fails.
    rc, _, err = _run(capsys, [*PAIR_CLI, "--method", f"mine={PAIR['sign-blind']}", "--allow", "squeeze-only"])  # fmt: skip
    assert rc == 1 and "sign-blind" in err
    rc, _, err = _run(capsys, [*PAIR_CLI, "--method", f"mine={PAIR['sign-blind']}", "--allow", "squeez-only"])  # fmt: skip
    assert rc == 2 and "unknown pattern 'squeez-only'" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("pattern", list(PAIR))
@pytest.mark.parametrize("strict", [False, True])
def test_assert_methods_agree_raises_with_pattern_share_and_three_examples(pattern, strict):
    methods = {"closed_form": None, "mine": PAIR_FN[pattern]}
    with pytest.raises(MethodsDisagree) as info:
        assert_methods_agree(SHAPE, ANGLE, samples=SAMPLES, methods=methods, strict=strict)
    lines = str(info.value).splitlines()
    assert (
        lines[0] == f"audited method disagrees with the reference on {SHAPE} at 30 deg (mode any):"
    )
    assert lines[1].startswith(f"  mine: {pattern}") and "explains 100.0% of its" in lines[1]
    assert [x.strip()[:5] for x in lines[2:5]] == ["e.g. "] * 3
    f = info.value.findings[0]
    assert f.pattern == pattern and f.explained == 1.0 and f.disagreements > 0 and f.fails


def test_assert_methods_agree_passes_a_correct_function_and_an_allowed_one():
    cc = assert_methods_agree(SHAPE, ANGLE, samples=SAMPLES, methods={"closed_form": None, "mine": correct.force_closure}, strict=True)  # fmt: skip
    assert [f.verdict for f in cc.findings()] == ["correct"] and cc.problems() == []
    cc = assert_methods_agree(SHAPE, ANGLE, samples=SAMPLES, methods={"closed_form": None, "mine": squeeze_only.force_closure}, allow="squeeze-only")  # fmt: skip
    assert cc.findings()[0].verdict == "allowed"


# --------------------------------------------------------------------------------------
# The matrix: check --grasps and assert_grasps_agree (n-contact patterns)
# --------------------------------------------------------------------------------------


def test_check_grasps_pyramid_k_exits_1_and_lists_the_failing_grasps(capsys, grasp_files):
    spec = "mine=examples.flawed.pyramid_k:force_closure"
    rc, out, err = _run(capsys, ["check", "--grasps", grasp_files["3d"], "--angle", "35", "--no-probes", "--method", spec])  # fmt: skip
    assert rc == 1, err
    assert "method mine: pyramid-k (k = 4, inscribed)" in err.strip().splitlines()[-1]
    assert out.index("mine: pyramid-k (k = 4, inscribed): explains") < out.index(
        "closure no closure"
    )
    assert "failing grasps of mine (worst 4 of 4" in out
    assert out.count("method no, exact cones yes, pyramid-4-inscribed no") == 4 + 3  # 3 examples


def test_check_grasps_missing_atan_fails_and_correct_passes(capsys, grasp_files):
    base = ["check", "--grasps", grasp_files["2d"], "--angle", "40", "--no-probes", "--json"]
    rc, out, err = _run(capsys, [*base, "--method", "mine=examples.flawed.missing_atan:grasp_force_closure"])  # fmt: skip
    d = json.loads(out)
    assert rc == 1 and "missing-atan" in err
    assert (
        d["findings"][0]["pattern"] == "missing-atan" and d["findings"][0]["verdict"] == "finding"
    )
    failing = d["diagnosis"]["mine"]["failures"]
    assert len(failing) == d["findings"][0]["disagreements"] == 7
    assert all(r["method"] is True and r["exact"] is False for r in failing)  # a wider cone: extra
    by_name = {r["grasp"]: r for r in d["results"]}
    assert all(by_name[r["grasp"]]["audited"]["mine"] is True for r in failing)
    rc, out, err = _run(capsys, [*base, "--method", "mine=examples.flawed.correct:grasp_force_closure"])  # fmt: skip
    assert rc == 0, err
    assert json.loads(out)["findings"][0]["verdict"] == "correct"


def test_assert_grasps_agree(grasp_files):
    with pytest.raises(GraspsDisagree) as info:
        assert_grasps_agree(
            grasp_files["3d"], 35, methods={"mine": pyramid_k.force_closure}, probes=0
        )
    lines = str(info.value).splitlines()
    assert lines[1].startswith(
        "  mine: pyramid-k (k = 4, inscribed): explains 100.0% of its 4 disagreements"
    )
    assert [x.strip()[:5] for x in lines[2:5]] == ["e.g. "] * 3
    with pytest.raises(GraspsDisagree, match="missing-atan"):
        assert_grasps_agree(grasp_files["2d"], 40, methods={"mine": missing_atan.grasp_force_closure}, probes=0)  # fmt: skip
    cc = assert_grasps_agree(grasp_files["2d"], 40, methods={"mine": correct.grasp_force_closure}, probes=0)  # fmt: skip
    assert cc.findings()[0].verdict == "correct"
    cc = assert_grasps_agree(grasp_files["2d"], 40, methods={"mine": missing_atan.grasp_force_closure}, probes=0, allow="mine=missing-atan")  # fmt: skip
    assert cc.findings()[0].verdict == "allowed"


# --------------------------------------------------------------------------------------
# The matrix: a pytest file using the plugin
# --------------------------------------------------------------------------------------

USER_TESTS = """
import pytest

from examples.flawed import closed_cone, correct, missing_atan, pyramid_k, sign_blind, squeeze_only

PAIR = {"sign_blind": sign_blind.force_closure, "closed_cone": closed_cone.force_closure,
        "squeeze_only": squeeze_only.force_closure, "missing_atan": missing_atan.force_closure,
        "correct": correct.force_closure}

@pytest.mark.dualgrasp(samples=30)
@pytest.mark.parametrize("name", sorted(PAIR))
def test_pairs(dualgrasp_assert_agree, name):
    dualgrasp_assert_agree("comb", 30, methods={"closed_form": None, name: PAIR[name]})

@pytest.mark.dualgrasp(samples=30, allow=["squeeze-only"])
def test_squeeze_only_on_purpose(dualgrasp_assert_agree):
    dualgrasp_assert_agree("comb", 30, methods={"closed_form": None, "sq": squeeze_only.force_closure})

GRASPS = {"pyramid_k": (pyramid_k.force_closure, "3d", 35), "missing_atan": (missing_atan.grasp_force_closure, "2d", 40),
          "correct": (correct.grasp_force_closure, "2d", 40)}

@pytest.mark.parametrize("name", sorted(GRASPS))
def test_grasps(dualgrasp_assert_grasps_agree, name):
    fn, which, angle = GRASPS[name]
    dualgrasp_assert_grasps_agree(FILES[which], angle, methods={name: fn}, probes=0)
"""


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_a_pytest_file_using_the_plugin_fails_on_each_finding(tmp_path, grasp_files):
    files = {k: str(v) for k, v in grasp_files.items()}
    (tmp_path / "test_user.py").write_text(f"FILES = {files!r}\n" + textwrap.dedent(USER_TESTS))
    env = {
        **_clean_env(),
        "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]),
    }
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-W", "error::DeprecationWarning", "-rfE", "test_user.py"],  # fmt: skip
        capture_output=True, text=True, cwd=tmp_path, timeout=300, env=env,
    )  # fmt: skip
    out = r.stdout
    assert r.returncode == 1, out[-3000:] + r.stderr[-2000:]
    failed = sorted(
        x.split(" ")[1].split("::")[1] for x in out.splitlines() if x.startswith("FAILED ")
    )
    assert failed == [
        "test_grasps[missing_atan]", "test_grasps[pyramid_k]", "test_pairs[closed_cone]",
        "test_pairs[missing_atan]", "test_pairs[sign_blind]", "test_pairs[squeeze_only]",
    ], out[-3000:]  # fmt: skip
    assert (
        "6 failed, 3 passed" in out
    )  # correct (pairs and grasps), squeeze-only allowed on purpose
    for name, pattern in (("sign_blind", "sign-blind"), ("closed_cone", "closed-cone"), ("squeeze_only", "squeeze-only"), ("missing_atan", "missing-atan")):  # fmt: skip
        assert f"{name}: {pattern}: explains 100.0% of its" in out
    assert "pyramid_k: pyramid-k (k = 4, inscribed)" in out


# --------------------------------------------------------------------------------------
# The rule itself
# --------------------------------------------------------------------------------------


def test_the_rule_in_one_place():
    f = Finding("mine", "pairs", "squeeze-only", explained=1.0, disagreements=12, compared=900)
    ok = Finding("ok", "pairs", None, compared=900)
    silent = Finding("silent", "pairs", None, compared=0)
    raised = Finding("raiser", "pairs", None, compared=10, errors=5)
    odd = Finding("odd", "grasps", "unexplained", explained=0.4, disagreements=3, compared=50)
    assert [x.verdict for x in (f, ok, silent, raised, odd)] == ["finding", "correct", "no verdict", "correct", "finding"]  # fmt: skip
    assert [x.fails for x in (f, ok, silent, raised, odd)] == [True, False, True, True, True]
    assert problems([f, ok, silent, raised, odd]) == [
        "method mine: squeeze-only (explains 100.0% of 12 disagreements)",
        "method silent: no verdict on any of the pairs",
        "method raiser raised on 5 pairs",
        "method odd: unexplained disagreements (3 with the reference)",
    ]
    # An allow accepts named patterns only, for every method or one.
    assert [x.verdict for x in judge([f, odd], ["squeeze-only"])] == ["allowed", "finding"]
    assert judge([f], "other=squeeze-only")[0].verdict == "finding"
    assert judge([f], "mine=squeeze-only")[0].verdict == "allowed"
    both = Finding("both", "pairs", "sign-blind", also=("closed-cone",), explained=1.0, disagreements=9, compared=90)  # fmt: skip
    assert judge([both], "sign-blind")[0].fails and not judge([both], ["sign-blind", "closed-cone"])[0].fails  # fmt: skip
    with pytest.raises(InputError, match="cannot be allowed"):
        Allow.parse("unexplained")
    assert {"missing-atan", "mu-not-squared", "half-angle-as-full", "pyramid-k", "squeeze-only"} <= set(allowable())  # fmt: skip


def test_the_package_s_own_deprecation_warnings_are_errors_in_its_suite():
    """pyproject's filterwarnings: a DeprecationWarning raised from a dualgrasp module is an
    error here; one a test provokes on purpose (attributed to the test) stays a warning."""
    code = "import warnings\nwarnings.warn('old name', DeprecationWarning)"
    with pytest.raises(DeprecationWarning, match="old name"):
        exec(code, {"__name__": "dualgrasp.some_module"})
    with pytest.warns(DeprecationWarning, match="use backend"):
        dualgrasp.crosscheck("square", 30, samples=6, methods="closed_form", solver="direct")


def test_a_method_that_raises_everywhere_fails(capsys, tmp_path):
    f = tmp_path / "boom.py"
    f.write_text("def fc(p1, n1, p2, n2, mu):\n    raise ValueError('no')\n")
    rc, out, err = _run(capsys, ["check", "square", "--angle", "30", "--samples", "8", "--methods", "closed_form", "--method", f"{f}:fc"])  # fmt: skip
    assert (
        rc == 1 and "method fc raised on 56 pairs; method fc: no verdict on any of the pairs" in err
    )
    assert "fc: no verdict on any of the pairs it was asked about" in out


@pytest.mark.parametrize("code", [0, 1])
def test_a_method_that_calls_sys_exit_fails_the_gate_and_does_not_end_the_run(
    capsys, tmp_path, code
):
    # A SystemExit(0) in the user's function ended `check` silently with status 0: a green
    # gate on code that never answered. It is the method's failure on those pairs.
    f = tmp_path / "exits.py"
    f.write_text(f"def fc(p1, n1, p2, n2, mu):\n    raise SystemExit({code})\n")
    rc, out, err = _run(capsys, ["check", "square", "--angle", "30", "--samples", "8", "--methods", "closed_form", "--method", f"{f}:fc"])  # fmt: skip
    assert rc == 1 and "method fc raised on 56 pairs" in err
    assert "SystemExit" in out and "fc: no verdict on any of the pairs it was asked about" in out


def test_a_grasp_method_that_calls_sys_exit_is_a_failure_on_its_grasps(capsys, tmp_path):
    f = tmp_path / "exits.py"
    f.write_text("def fc(points, normals, mu):\n    raise SystemExit(0)\n")
    g = tmp_path / "g.json"
    g.write_text(json.dumps({"grasps": [{"name": "sq", "points": [[0, -1], [0, 1]], "normals": [[0, 1], [0, -1]]}]}))  # fmt: skip
    rc, out, err = _run(
        capsys, ["check", "--grasps", str(g), "--angle", "30", "--method", f"{f}:fc"]
    )
    assert rc == 1 and "raised on 1 grasp" in (out + err)


# --------------------------------------------------------------------------------------
# Reports: the verdicts first
# --------------------------------------------------------------------------------------


def test_the_report_names_every_audited_verdict_first():
    from dualgrasp.compare.analysis import analyse
    from dualgrasp.report.document import summarise, to_markdown

    methods = {"closed_form": None, "sb": sign_blind.force_closure, "ma": missing_atan.force_closure, "ok": correct.force_closure}  # fmt: skip
    a = analyse("comb", [30.0], samples=24, methods=methods)
    s = summarise([a], {}, timings=False)
    md = to_markdown(s)
    sections = [x for x in md.splitlines() if x.startswith("## ")]
    assert sections[0] == "## Verdicts of the audited methods"
    first = md.split("## Verdicts of the audited methods", 1)[1].split("\n## ", 1)[0]
    assert "sb: finding: **sign-blind**: explains 100.0% of its" in first
    assert "ma: finding: **missing-atan (angle compared with mu)**: explains 100.0% of its" in first
    assert "ok: **correct**: agrees with the reference on all" in first
    assert "2 of 3 audited results fail" in first
    keys = md.split("## Key findings", 1)[1].split("\n## ", 1)[0]
    assert "audited method sb: finding: **sign-blind**" in keys
    assert "Audited methods with a finding that fails: 2 of 3." in keys
    assert "explains 1.0 of" not in md
    # In the shape's section the audited method comes before the figures' numbers.
    body = md.split("### Half-angle 30.0 degrees", 1)[1]
    assert body.index("#### Audited method: sb") < body.index("Spearman rank correlation")
    assert [f["verdict"] for f in s["findings"]] == ["finding", "finding", "correct"]


# --------------------------------------------------------------------------------------
# Strict grasp files
# --------------------------------------------------------------------------------------

G = {"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]]}


@pytest.mark.parametrize(
    "name, text, fragment",
    [
        ("key.json", json.dumps([{**G, "contact": "soft"}]), "grasp 0: unknown key 'contact'"),
        (
            "keys.jsonl",
            json.dumps({**G, "friction": 0.3, "Mu": 1}) + "\n",
            "unknown keys 'friction', 'Mu'",
        ),  # fmt: skip
        (
            "doc.json",
            json.dumps({"contact": "hard", "grasps": [G], "units": "mm"}),
            "document: unknown key 'units'",
        ),  # fmt: skip
        (
            "col.csv",
            "grasp,x,y,nx,ny,contact\na,0,0,1,0,soft\na,1,0,-1,0,soft\n",
            "CSV header: unknown column 'contact'",
        ),  # fmt: skip
    ],
)
def test_unknown_keys_and_columns_are_errors_naming_them(capsys, tmp_path, name, text, fragment):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(InputError, match=fragment) as info:
        read_grasps(path, mu=0.3)
    assert "--lenient" in str(info.value) and "\n" not in str(info.value)
    b = read_grasps(path, mu=0.3, lenient=True)
    assert b.count == 1 and any("ignored (--lenient)" in n for n in b.notes)
    rc, _, err = _run(capsys, ["check", "--grasps", path, "--angle", "20"])
    assert rc == 2 and fragment in err and len(err.strip().splitlines()) == 1
    rc, out, err = _run(capsys, ["check", "--grasps", path, "--angle", "20", "--lenient"])
    assert rc == 0 and "ignored (--lenient)" in out, err


def test_a_grasp_mu_beside_angle_needs_mu_from(capsys, tmp_path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps([{**G, "name": "own", "mu": 0.8}, {**G, "name": "none"}]))
    with pytest.raises(InputError, match="1 of 2 grasps give their own mu, and --angle/--mu gives another"):  # fmt: skip
        read_grasps(path, mu=0.3)
    assert read_grasps(path, mu=0.3, mu_from="file").mu.tolist() == [0.8, 0.3]
    assert read_grasps(path, mu=0.3, mu_from="angle").mu.tolist() == [0.3, 0.3]
    with pytest.raises(InputError, match="no 'mu' and no --angle"):  # no --angle: no conflict
        read_grasps(path)
    rc, _, err = _run(capsys, ["check", "--grasps", path, "--angle", "20"])
    assert rc == 2 and "--mu-from" in err
    rc, out, _ = _run(capsys, ["check", "--grasps", path, "--angle", "20", "--mu-from", "angle", "--json"])  # fmt: skip
    mus = [g["mu"] for g in json.loads(out)["results"]]
    assert rc == 0 and mus == pytest.approx([math.tan(math.radians(20))] * 2)
    rc, out, _ = _run(capsys, ["check", "--grasps", path, "--angle", "20", "--mu-from", "file", "--json"])  # fmt: skip
    assert rc == 0 and [g["mu"] for g in json.loads(out)["results"]] == pytest.approx([0.8, math.tan(math.radians(20))])  # fmt: skip


def test_csv_reads_gamma_and_rho_per_grasp(tmp_path):
    path = tmp_path / "g.csv"
    path.write_text("grasp,x,y,z,nx,ny,nz,gamma,rho\na,0,0,0,1,0,0,0.05,2\na,1,0,0,-1,0,0,,\n")
    b = read_grasps(path, mu=0.3, contact="soft")
    assert b.gamma.tolist() == [0.05] and b.rho.tolist() == [2.0] and bool(b.rho_given[0])


# --------------------------------------------------------------------------------------
# The diagnosis says when a pattern does not fit in shape
# --------------------------------------------------------------------------------------


def _angle_test(widening):
    """A two-contact test whose cone is atan(mu) + widening(mu) wide (angles via acos)."""

    def f(p1, n1, p2, n2, mu):
        d = np.asarray(p2, float) - np.asarray(p1, float)
        u = d / math.hypot(*d)
        th = math.atan(mu) + widening(mu)
        a = lambda n, g: math.acos(max(-1.0, min(1.0, float(g @ n))))  # noqa: E731
        return (a(n1, u) < th and a(n2, -u) < th) or (a(n1, -u) < th and a(n2, u) < th)

    return f


def test_a_widening_that_grows_with_mu_is_no_tolerance():
    """0.02 mu^2 rad wider: 0.005 at mu = 0.5, 0.02 at 1, 0.08 at 2. Fitting one threshold to
    the count explains all of it (the diagnosis before issue 26 named it a tolerance); the
    widening per mu says it is none, and the diagnosis says so."""
    grows = _angle_test(lambda mu: 0.02 * mu * mu)
    fixed = _angle_test(lambda mu: 0.02)
    cc = dualgrasp.crosscheck("comb", 30, samples=60, methods={"closed_form": None, "grows": grows, "fixed": fixed})  # fmt: skip
    d = cc.diagnosis["grows"]
    assert d.pattern == "unexplained" and d.closest is not None and d.closest["why"]
    best = d.fits["tolerance"]
    assert best["explained"] == 1.0 and best["shape"] is not None  # the count fits, the shape not
    tol = best["estimates"]["rad"]
    assert "not the same at every mu" in tol["shape"]
    for mu in (0.5, 1.0, 2.0):
        lo, hi = tol["widening"][f"probes at mu {mu:g}"]
        assert lo < 0.02 * mu * mu < hi  # the widening, bracketed at each mu
    assert "closest: " in cc.findings()[0].headline() and cc.findings()[0].fails
    # A tolerance of 0.02 rad at every mu is named, with its size.
    t = cc.diagnosis["fixed"]
    assert t.pattern == "tolerance" and t.variant == "rad" and 0.0177 < t.tolerance["value"] < 0.02
    assert all(lo < 0.02 < (hi or 1) for lo, hi in t.tolerance["widening"].values())


def test_missing_atan_written_with_tan_is_named_not_a_tolerance():
    """The issue's case: |f_t| < tan(mu) f_n was named "a tolerance of 0.036 rad" on the comb
    at 30 degrees; its widening (mu - atan mu) grows with mu, and it is named missing-atan."""

    def tan_style(p1, n1, p2, n2, mu):
        d = np.asarray(p2, float) - np.asarray(p1, float)
        k = math.tan(mu)

        def inside(n, f):
            return abs(f[0] * n[1] - f[1] * n[0]) < k * (f @ n)

        return bool((inside(n1, d) and inside(n2, -d)) or (inside(n1, -d) and inside(n2, d)))

    cc = dualgrasp.crosscheck(
        "comb", 30, samples=60, methods={"closed_form": None, "tan": tan_style}
    )
    d = cc.diagnosis["tan"]
    assert (d.pattern, d.variant, d.explained) == (
        "missing-atan",
        "tan(mu) as the coefficient",
        1.0,
    )
    assert d.fits["tolerance"]["shape"] is not None and "not the same at every mu" in d.fits["tolerance"]["shape"]  # fmt: skip


def test_the_new_patterns_are_named_from_both_stacks():
    cc = dualgrasp.crosscheck("star", 45, samples=40, methods={"closed_form": None, "ma": missing_atan.force_closure, "ns": mu_not_squared.force_closure, "ha": half_angle_as_full.force_closure})  # fmt: skip
    assert {k: (d.pattern, d.explained) for k, d in cc.diagnosis.items()} == {
        "ma": ("missing-atan", 1.0), "ns": ("mu-not-squared", 1.0), "ha": ("half-angle-as-full", 1.0),
    }  # fmt: skip
    # mu-not-squared is wider below mu = 1 and narrower above: extra and missing verdicts
    # only on the probes at mu 0.5 and mu 2 (the star at 45 degrees has mu = 1, the exact cone)
    ns = cc.diagnosis["ns"]
    assert ns.samples["disagreements"] == 0 and ns.extra > 0
    ha = cc.diagnosis["ha"]
    assert ha.extra == 0 and ha.missing == ha.disagreements > 0  # half as wide: it only misses
    from dualgrasp.diagnosis.grasps import diagnose_grasp_function
    from dualgrasp.methods.grasp_external import as_grasp_function

    b = random_grasps(20, dim=2, seed=7)  # with 100 probes (mu from 0.2 to 1): the laws apart
    for name, fn in (("missing-atan", missing_atan), ("mu-not-squared", mu_not_squared), ("half-angle-as-full", half_angle_as_full)):  # fmt: skip
        g = diagnose_grasp_function(as_grasp_function(fn.grasp_force_closure, name), b, probes=100)
        assert g.pattern == name and g.agreement[name] == 1.0 and g.explained == 1.0, (name, g.describe())  # fmt: skip


def test_the_friction_laws_by_hand():
    from dualgrasp.diagnosis.friction import law_named

    mu = np.array([0.5, 1.0, 2.0])
    assert law_named("missing-atan").half_angle(mu).tolist() == [0.5, 1.0, 2.0]
    assert law_named("missing-atan").mu(mu)[:2] == pytest.approx([math.tan(0.5), math.tan(1.0)])
    assert np.isnan(law_named("missing-atan").mu(mu)[2])  # 2 rad is past 90 degrees: no cone
    assert law_named("mu-not-squared").mu(mu) == pytest.approx(np.sqrt(mu))
    assert law_named("half-angle-as-full").half_angle(mu) == pytest.approx(np.arctan(mu) / 2)
    tan = law_named("missing-atan", "tan(mu) as the coefficient")
    # at mu = 2 the test |f_t| < tan(2) f_n accepts forces more than 2 rad from the normal
    assert tan.contact_margin(np.array([2.5, 1.5]), np.array([2.0, 2.0])).tolist() == pytest.approx([0.5, -0.5])  # fmt: skip
