"""Bug-pattern diagnosis: the flawed examples are named on the comb and the star, a correct
implementation gets no diagnosis, and the same answer comes from Python, the CLI and an
entry point."""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest

import dualgrasp
from dualgrasp import closure
from dualgrasp.diagnosis.diagnose import PATTERNS, diagnose, signed_epsilon
from dualgrasp.diagnosis.probes import probe_pairs
from dualgrasp.geometry import contacts, shapes
from dualgrasp.methods.external import MethodAdapter

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))  # examples/ is a directory of the repository, not installed

from examples.flawed import (  # noqa: E402
    closed_cone,
    correct,
    epsilon_tolerance,
    sign_blind,
    squeeze_only,
)

FLAWED = {
    "sign-blind": sign_blind.force_closure,
    "squeeze-only": squeeze_only.force_closure,
    "closed-cone": closed_cone.force_closure,
    "tolerance": MethodAdapter(epsilon_tolerance.epsilon, kind="metric"),
}
SAMPLES = 150


@pytest.fixture(scope="module", params=[("comb", 30.0), ("comb", 60.0), ("star", 30.0), ("star", 60.0)], ids=str)  # fmt: skip
def audited(request):
    shape, deg = request.param
    methods = {"closed_form": None, **{k: v for k, v in FLAWED.items()}, "correct": correct.force_closure}  # fmt: skip
    return dualgrasp.crosscheck(shape, deg, samples=SAMPLES, methods=methods)


@pytest.mark.parametrize("pattern", list(FLAWED))
def test_each_flawed_example_is_named_and_fully_explained(audited, pattern):
    d = audited.diagnosis[pattern]
    assert d.pattern == pattern, d.summary
    assert d.explained == 1.0 and d.explained_total == 1.0
    assert d.coverage is not None and d.coverage > 0.9
    assert d.disagreements > 0 and d.errors == 0
    assert audited.unexplained == 0
    entry = audited.to_dict()["diagnosis"][pattern]
    assert entry["pattern"] == pattern and entry["explained"] == 1.0 and entry["errors"] == 0
    assert entry["examples"] and all(e["explained"] for e in entry["examples"])


def test_a_correct_implementation_gets_no_diagnosis(audited):
    d = audited.diagnosis["correct"]
    assert d.pattern is None and d.explained is None and d.disagreements == 0
    assert d.probes["compared"] == len(probe_pairs()) and d.samples["compared"] == audited.pairs
    assert "agrees with the reference" in d.summary


def test_the_evidence_matches_each_pattern(audited):
    sb = audited.diagnosis["sign-blind"]
    assert sb.missing == 0 and sb.extra == sb.disagreements
    # Its extra verdicts are the mixed pairs: line inside both double cones, no closure.
    mixed = (audited.dual_margin_rad > audited.band) & (audited.margin_rad < -audited.band)
    assert sb.samples["extra"] == np.count_nonzero(mixed)
    assert sb.probes["by_family"]["mixed"]["disagreements"] == 12
    sq = audited.diagnosis["squeeze-only"]
    assert sq.extra == 0 and sq.missing == sq.disagreements
    ex = [e for e in sq.examples if e["source"] == "sample"]
    assert all(e["spread_margin_rad"] > 0 > e["squeeze_margin_rad"] for e in ex)
    cc = audited.diagnosis["closed-cone"]
    assert cc.probes["by_family"]["edge"]["disagreements"] == cc.disagreements == 48
    tol = audited.diagnosis["tolerance"]
    assert tol.variant == "epsilon" and tol.tolerance["unit"] == "epsilon"
    assert tol.tolerance["value"] <= epsilon_tolerance.TOL <= tol.tolerance["upper"]
    assert tol.tolerance["value"] > 0.5 * epsilon_tolerance.TOL
    assert tol.tolerance["upper"] < 1.5 * epsilon_tolerance.TOL


def test_epsilon_audit_of_the_metric(audited):
    e = audited.diagnosis["tolerance"].epsilon
    assert e["frame"].startswith("pair midpoint")
    s = e["samples"]
    assert s["closure_pairs"] > 0 and s["relative_error"]["abs_p99"] < 1e-10
    assert s["nonpositive_on_closure"] == 0
    assert e["probes"]["positive_on_non_closure"] > 0
    top = max(v for v in (s["max_positive_on_non_closure"], e["probes"]["max_positive_on_non_closure"]) if v)  # fmt: skip
    assert 0 < top <= epsilon_tolerance.TOL


def test_other_patterns_inverted_normals_degrees_radians_two_sided_unexplained():
    def squeeze_outward(p1, n1, p2, n2, mu):  # written for outward normals
        return squeeze_only.force_closure(p1, -np.asarray(n1), p2, -np.asarray(n2), mu)

    def radians_twice(p1, n1, p2, n2, mu):
        return correct.force_closure(p1, n1, p2, n2, math.tan(math.radians(math.atan(mu))))

    def noisy(p1, n1, p2, n2, mu):
        return bool(int(abs(p1[0] * 7919 + p2[1] * 104729)) % 5 == 0)

    methods = {
        "closed_form": None,
        "outward": squeeze_outward,
        "declared": MethodAdapter(squeeze_outward, normals="outward"),
        "radians": radians_twice,
        "noisy": noisy,
    }
    cc = dualgrasp.crosscheck("comb", 30.0, samples=100, methods=methods)
    d = cc.diagnosis
    assert d["outward"].pattern == "inverted-normals" and "spread-only" in d["outward"].variant
    assert d["declared"].pattern == "squeeze-only"  # declared: back to its real flaw
    assert d["radians"].pattern == "degrees-radians" and d["radians"].variant == "theta*pi/180"
    assert d["radians"].explained == 1.0
    assert d["noisy"].pattern == "unexplained" and d["noisy"].explained < 0.99
    assert set(d["noisy"].fits) <= set(PATTERNS) and "no known pattern" in d["noisy"].summary
    sq = dualgrasp.crosscheck("comb", 30.0, samples=100, mode="squeeze", methods={"closed_form": None, "two": correct.force_closure})  # fmt: skip
    assert sq.diagnosis["two"].pattern == "two-sided" and sq.diagnosis["two"].explained == 1.0


def test_a_method_that_raises_is_reported_and_the_audit_completes():
    calls = {"n": 0}

    def fragile(p1, n1, p2, n2, mu):
        calls["n"] += 1
        if p1[0] > p2[0]:
            raise RuntimeError("cannot handle pairs right to left")
        return correct.force_closure(p1, n1, p2, n2, mu)

    cc = dualgrasp.crosscheck("star", 30.0, samples=80, methods={"closed_form": None, "fragile": fragile})  # fmt: skip
    d = cc.diagnosis["fragile"]
    c = contacts.sample(shapes.builtin("star"), 80)
    i, j = contacts.all_pairs(80)
    expected = int(np.count_nonzero(c.p[i, 0] > c.p[j, 0]))
    pr = probe_pairs()
    expected_probes = int(np.count_nonzero(pr.p1[:, 0] > pr.p2[:, 0]))
    assert d.samples["errors"] == expected > 0 and d.probes["errors"] == expected_probes
    assert d.errors == expected + expected_probes
    assert d.pattern is None  # the pairs it did answer are right
    assert "RuntimeError: cannot handle pairs right to left" in d.first_error
    assert "in fragile" in d.first_traceback
    entry = cc.to_dict()["diagnosis"]["fragile"]
    assert entry["errors"] == d.errors and "RuntimeError" in entry["first_traceback"]
    assert cc.method_counts()["fragile"]["inconclusive"] == expected
    assert "raised on" in " ".join(d.describe())


def test_diagnose_standalone_and_to_dict_is_json():
    c = contacts.sample(shapes.builtin("comb"), 50)
    i, j = contacts.all_pairs(50)
    d = diagnose(sign_blind.force_closure, *c.gather(i, j), 45.0, i=i, j=j, s1=c.s[i], s2=c.s[j])
    assert d.pattern == "sign-blind" and d.explained == 1.0
    text = json.dumps(d.to_dict(), allow_nan=False)
    ex = json.loads(text)["examples"]
    assert {"s1", "s2", "i", "j", "margin_rad", "source"} <= set(ex[0])
    none = diagnose(sign_blind.force_closure, *c.gather(i, j), 45.0, probes=False)
    assert none.probes == {"pairs": 0} and none.pattern == "sign-blind"


def test_plot_examples_draws_in_the_work_space():
    import matplotlib

    matplotlib.use("Agg")
    cc = dualgrasp.crosscheck("comb", 30.0, samples=60, methods={"closed_form": None, "sb": sign_blind.force_closure})  # fmt: skip
    ax = cc.diagnosis["sb"].plot_examples("comb")
    assert "sign-blind" in ax.get_title() and len(ax.lines) > 1
    import matplotlib.pyplot as plt

    plt.close("all")


def test_probes_are_exact_for_common_arithmetic():
    """Strict tests in six common styles answer every probe right; closed ones accept edges."""
    pr = probe_pairs()
    truth = np.isin(np.array(pr.family), ["inside", "near-inside"])
    edge = np.array(pr.family) == "edge"

    def styles(strict: bool):
        lt = (lambda a, b: a < b) if strict else (lambda a, b: a <= b)

        def cross_dot(norm):
            def f(p1, n1, p2, n2, mu):
                d = p2 - p1
                d = d / np.linalg.norm(d) if norm else d
                ok = lambda n, g: lt(abs(g[0] * n[1] - g[1] * n[0]), mu * (g @ n))  # noqa: E731
                return (ok(n1, d) and ok(n2, -d)) or (ok(n1, -d) and ok(n2, d))

            return f

        def angles(acos):
            def f(p1, n1, p2, n2, mu):
                d = (p2 - p1) / np.linalg.norm(p2 - p1)
                th = math.atan(mu)

                def ang(n, g):
                    if acos:
                        return math.acos(max(-1.0, min(1.0, g @ n)))
                    return math.atan2(abs(g[0] * n[1] - g[1] * n[0]), g @ n)

                ok = lambda n, g: lt(ang(n, g), th)  # noqa: E731
                return (ok(n1, d) and ok(n2, -d)) or (ok(n1, -d) and ok(n2, d))

            return f

        def cosines(f_cos):
            def f(p1, n1, p2, n2, mu):
                d = (p2 - p1) / np.linalg.norm(p2 - p1)
                c = f_cos(mu)
                ok = lambda n, g: lt(c, g @ n)  # noqa: E731
                return (ok(n1, d) and ok(n2, -d)) or (ok(n1, -d) and ok(n2, d))

            return f

        return [cross_dot(False), cross_dot(True), angles(False), angles(True),
                cosines(lambda mu: 1 / math.sqrt(1 + mu * mu)), cosines(lambda mu: math.cos(math.atan(mu)))]  # fmt: skip

    for strict in (True, False):
        for k, f in enumerate(styles(strict)):
            got = np.array([bool(f(pr.p1[q], pr.n1[q], pr.p2[q], pr.n2[q], pr.mu[q])) for q in range(len(pr))])  # fmt: skip
            if strict:
                assert np.array_equal(got, truth), k
            else:
                assert np.array_equal(got[~edge], truth[~edge]), k
                assert got[edge].any(), k  # rounding decides which edges a closed test sees
                if k in (0, 1, 4):
                    assert got[edge].all(), k


def test_signed_epsilon_is_epsilon_inside_and_negative_outside():
    rng = np.random.default_rng(11)
    m = 400
    p1, p2 = rng.normal(size=(m, 2)), rng.normal(size=(m, 2))
    a1, a2 = rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    n1 = np.stack([np.cos(a1), np.sin(a1)], 1)
    n2 = np.stack([np.cos(a2), np.sin(a2)], 1)
    theta = math.radians(35)
    center, rho = closure.pair_frames(p1, p2)
    eps, _ = closure.epsilon_metric(p1, n1, p2, n2, theta, center, rho)
    s = signed_epsilon(p1, n1, p2, n2, theta)
    inside = eps > 0
    assert inside.any() and (~inside).any()
    assert np.allclose(s[inside], eps[inside], rtol=1e-9)
    assert (s[~inside & np.isfinite(s)] <= 1e-12).all()


# --------------------------------------------------------------------------------------
# The same diagnosis from the CLI, from Python and through an entry point
# --------------------------------------------------------------------------------------


def _env(extra_path: Path | None = None) -> dict[str, str]:
    env = dict(os.environ)
    paths = [str(REPO)] + ([str(extra_path)] if extra_path else [])
    env["PYTHONPATH"] = os.pathsep.join(paths + [env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return env


def _run(*args: str, env: dict[str, str], cwd: Path) -> tuple[int, str, str]:
    import subprocess

    proc = subprocess.run(
        [sys.executable, "-m", "dualgrasp", *args], capture_output=True, text=True, env=env,
        cwd=cwd, timeout=300,
    )  # fmt: skip
    return proc.returncode, proc.stdout, proc.stderr


@pytest.mark.acceptance  # the release tier: .ci/run within 15 minutes
def test_same_diagnosis_from_the_cli_python_and_an_entry_point(tmp_path):
    py = dualgrasp.crosscheck("comb", 30.0, samples=200, methods={"force_closure": sign_blind.force_closure})  # fmt: skip
    want = py.to_dict()["diagnosis"]["force_closure"]
    assert want["pattern"] == "sign-blind" and want["explained"] == 1.0

    rc, out, err = _run("check", "comb", "--angle", "30", "--method", "examples.flawed.sign_blind:force_closure", "--json", env=_env(), cwd=tmp_path)  # fmt: skip
    assert rc == 1 and "method force_closure: sign-blind" in err, err  # a finding fails (issue 26)
    cli = json.loads(out)
    got = cli["diagnosis"]["force_closure"]
    for key in ("pattern", "explained", "disagreements", "extra", "missing", "errors", "samples"):
        assert got[key] == want[key], key
    assert cli["methods"]["force_closure"] == py.to_dict()["methods"]["force_closure"]
    assert cli["unexplained"] == 0

    # A tiny installed package: a .dist-info whose entry_points.txt publishes the method.
    pkg = tmp_path / "site"
    pkg.mkdir()
    (pkg / "dg_audit_demo.py").write_text(
        "from examples.flawed.sign_blind import force_closure\n"
        "from dualgrasp.methods.external import MethodAdapter\n"
        "from examples.flawed.epsilon_tolerance import epsilon\n"
        "eps = MethodAdapter(epsilon, kind='metric')\n"
    )
    info = pkg / "dg_audit_demo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: dg-audit-demo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[dualgrasp.methods]\nforce_closure = dg_audit_demo:force_closure\n"
        "demo_eps = dg_audit_demo:eps\n"
    )
    rc, out, err = _run("check", "comb", "--angle", "30", "--method", "force_closure", "--method", "demo_eps", "--json", env=_env(pkg), cwd=tmp_path)  # fmt: skip
    assert rc == 1 and "demo_eps: tolerance" in err, err
    ep = json.loads(out)["diagnosis"]
    for key in ("pattern", "explained", "disagreements", "extra", "missing", "errors", "samples"):
        assert ep["force_closure"][key] == want[key], key
    assert ep["demo_eps"]["pattern"] == "tolerance" and ep["demo_eps"]["kind"] == "metric"
    assert ep["force_closure"]["adapter"]["source"].startswith("entry point")

    # The text output says it in plain words.
    rc, out, err = _run("check", "comb", "--angle", "30", "--samples", "40", "--method", "sb=examples/flawed/sign_blind.py:force_closure", env=_env(), cwd=REPO)  # fmt: skip
    assert rc == 1, err
    assert "sb: sign-blind" in out and "mixed pairs" in out and "(audited)" in out
    assert out.index("sb: sign-blind: explains 100.0%") < out.index("(audited)")  # verdict first


@pytest.mark.parametrize(
    "spec, message",
    [
        ("examples.flawed.nothing:force_closure", "cannot import module"),
        ("examples.flawed.sign_blind:nothing", "has no attribute"),
        ("examples.flawed.epsilon_tolerance:TOL", "not a callable"),
        ("no_such_entry_point_xyz", "entry-point group"),
    ],
)
def test_cli_bad_method_is_one_line_and_exit_2(spec, message, tmp_path):
    rc, out, err = _run("check", "comb", "--angle", "30", "--samples", "10", "--method", spec, env=_env(), cwd=tmp_path)  # fmt: skip
    assert rc == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and message in err


def test_cli_json_survives_a_method_that_prints_and_always_raises(tmp_path):
    f = tmp_path / "chatty.py"
    f.write_text("def fc(p1, n1, p2, n2, mu):\n    print('debug', p1)\n    raise ValueError('always')\n")  # fmt: skip
    rc, out, err = _run("check", "square", "--angle", "30", "--samples", "8", "--methods", "closed_form", "--method", f"{f}:fc", "--json", env=_env(), cwd=tmp_path)  # fmt: skip
    # a method that raised fails the run (exit 1, for CI), and the JSON is still whole
    assert rc == 1 and "method fc raised on 56 pairs" in err.strip().splitlines()[-1], err
    rc0, out0, _ = _run("check", "square", "--angle", "30", "--samples", "8", "--methods", "closed_form", "--method", f"{f}:fc", "--json", "--exit-zero", env=_env(), cwd=tmp_path)  # fmt: skip
    assert rc0 == 0 and json.loads(out0)["pairs"] == 56
    d = json.loads(out)["diagnosis"]["fc"]
    assert d["pattern"] is None and d["errors"] == 8 * 7 + len(probe_pairs())
    assert d["first_error"] == "ValueError: always" and "no verdict on any pair" in d["summary"]
    assert "debug" in err
