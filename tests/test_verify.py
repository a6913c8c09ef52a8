"""The verification campaign: the quick run's figures (run once per session), the cases'
expected values, the fault catalogue, the hand formulas, and the CLI.

The campaign's JSON, exit status, fault catalogue and control are tested on the full
``--quick`` campaign (``-m slow``, a few minutes), which carries the acceptance figures
(pairs, methods, seconds, every case); a reduced campaign without the faults (three cases,
the random bulk cut off by the budget) tests ``--cases`` and ``--budget-s``. Each fault is
also tested on its own in the default tier, on a copy of the package.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from faulty import under

from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.dual import construction as dual
from dualgrasp.errors import InputError
from dualgrasp.geometry import shapes
from dualgrasp.io.files import ContactPairs
from dualgrasp.verify import campaign as verify
from dualgrasp.verify import faults

CASES = verify.load_cases()
FAST = list(verify.FAST_METHODS)


def verify_json(*args: str) -> tuple[int, dict]:
    """``dualgrasp verify ARGS --json``: (exit status, JSON document)."""
    proc = subprocess.run(
        [sys.executable, "-m", "dualgrasp", "verify", *args, "--json"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert proc.stdout, proc.stderr[-2000:]
    return proc.returncode, json.loads(proc.stdout)


@pytest.fixture(scope="session")
def quick_run():
    """``dualgrasp verify --quick --json``, run once: (exit status, JSON document). The whole
    fault catalogue: the acceptance tier (``-m acceptance``)."""
    return verify_json("--quick")


#: The slow tier's faults: the dual construction's and one of each family beyond the pair
#: (n-contact, mesh, robustness, classifier), and one equivalent mutant. The GSI's, the
#: solvers', the shared enumeration's and the geometry's faults, with the rest of the
#: catalogue, run in the release tier (-m acceptance), for .ci/run's 15 minutes. The default
#: tier injects the dual faults one by one (test_each_dual_fault_...), the slow tier the
#: oracle faults (tests/test_oracles.py).
SAMPLE_FAULTS = (
    "line-to-point-sign", "socp-cone-mu-squared", "jaw-normal-outward",
    "mc-contacts-slide-together", "grasp-linearisation-any-sign", "cone-edges-relabelled",
)  # fmt: skip


@pytest.fixture(scope="session")
def sample_run():
    """``dualgrasp verify --quick`` on the faults of SAMPLE_FAULTS only, run once."""
    return verify_json("--quick", *[a for name in SAMPLE_FAULTS for a in ("--fault", name)])


#: The reduced campaign's cases: the paper's case, the L-shape table, docs/method.md's Fig. 2.
REDUCED_CASES = ("paper-section5.json", "reference-l-shape-pairs.json", "spec-fig2-fig4.json")


@pytest.fixture(scope="session")
def reduced_cases(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reduced-cases")
    for name in REDUCED_CASES:
        shutil.copy(verify.cases_dir() / name, folder / name)
    return folder


@pytest.fixture(scope="session")
def reduced_run(reduced_cases):
    """The quick campaign cut down, through the same CLI: three cases (``--cases``), no
    faults and no random bulk (a budget of 0.01 s)."""
    return verify_json(
        "--quick", "--cases", str(reduced_cases), "--budget-s", "0.01", "--no-faults"
    )


# In the slow tier: the quick campaign takes minutes. (A reduced run of three cases, the
# paper's, the L-shape table and docs/method.md's Fig. 2 numbers, caught every fault too:
# `verify --quick --cases DIR --budget-s 0.01`, 2:50 on 2 cores with the faults run on copies.)
@pytest.fixture(params=[pytest.param("sample", marks=pytest.mark.slow)])
def campaign(request):
    """The quick campaign on the sample of faults (slow tier)."""
    return request.getfixturevalue(f"{request.param}_run")


# ---- the quick campaign (acceptance) and the reduced one --------------------------------


def test_quick_campaign_json_keys_and_exit_status(campaign):
    code, doc = campaign
    for key in ("pairs", "causes", "unexplained", "faults", "seconds", "methods", "checks"):
        assert key in doc
    assert code == 0, doc["problems"]
    assert doc["ok"] is True
    assert set(doc["causes"]) == {
        "corner", "degenerate", "boundary", "inconclusive", "origin", "orientation", "unexplained",
    }  # fmt: skip
    for f in doc["faults"]:
        assert set(f) >= {"name", "caught", "caught_by"}


@pytest.mark.slow
def test_quick_campaign_meets_the_acceptance_figures(sample_run):
    _, doc = sample_run
    assert doc["pairs"] >= 10**6
    assert doc["unexplained"] == 0
    assert doc["causes"]["unexplained"] == 0
    assert doc["checks"]["failed"] == 0, doc["checks"]["failures"][:5]
    # Both solver paths ran: Clarabel directly on many pairs, through cvxpy on a few.
    m = doc["methods"]
    assert m["dual"] >= 10**6 and m["closed_form"] >= 10**6
    assert m["lp"] >= 10**4 and m["socp"] >= 10**4
    assert 0 < m["lp_cvxpy"] < 1000 and 0 < m["socp_cvxpy"] < 1000
    # no timed assertion: the machines are shared; the campaign's seconds are in the README


@pytest.mark.slow
def test_quick_campaign_catches_its_sample_of_faults_by_the_checks_written_for_them(campaign):
    _, doc = campaign
    by = {f["name"]: f["caught_by"] for f in doc["faults"]}
    assert set(by) == set(SAMPLE_FAULTS) - {f.name for f in faults.EQUIVALENT}
    assert all(by.values()), by
    assert by["line-to-point-sign"][0] == "crosscheck"
    for name, group in (("socp-cone-mu-squared", "grasps-independent"), ("jaw-normal-outward", "mesh-geometry"),
                        ("mc-contacts-slide-together", "robustness"), ("grasp-linearisation-any-sign", "classifier")):  # fmt: skip
        assert group in by[name], (name, by[name])
    assert doc["control"]["unexplained"] == 0 and doc["control"]["failed_checks"] == 0
    assert [f["name"] for f in doc["equivalent_faults"]] == ["cone-edges-relabelled"]
    assert not doc["equivalent_faults"][0]["caught"]


@pytest.mark.acceptance
def test_quick_campaign_catches_every_fault_and_says_how(quick_run):
    _, doc = quick_run
    names = [f["name"] for f in doc["faults"]]
    assert names == faults.fault_names()
    for f in doc["faults"]:
        assert f["caught"] and f["caught_by"], f
    by = {f["name"]: f["caught_by"] for f in doc["faults"]}
    # Faults in the dual test show as unexplained disagreements of the cross-checker...
    for name in ("line-to-point-sign", "swapped-cone-edges", "translation-direction",
                 "degrees-as-radians", "half-angle-as-full", "pair-index-off-by-one"):  # fmt: skip
        assert by[name][0] == "crosscheck", name
    # ...the GSI's wrapped segment by the GSI's expected values and the GSI-vs-closed-form
    # check, and the shared enumeration only by expected values (every method sees it).
    assert "crosscheck" not in by["wrapped-segment-naive"]
    assert "gsi-vs-closed-form" in by["wrapped-segment-naive"]
    assert "expected:paper-section5" in by["wrapped-segment-naive"]
    assert "crosscheck" not in by["pair-enumeration-off-by-one"]
    # Each oracle catches the faults it was written for (tests/test_oracles.py probes the
    # others of this kind in the default tier).
    for name, group in (
        ("edge-lp-cone-widened", "boundary-ladder"), ("mode-fingers-swapped", "boundary-ladder"),
        ("cone-shift-1e-6", "boundary-ladder"), ("cone-shift-1e-5", "boundary-ladder"),
        ("ellipse-speed-swapped", "geometry"), ("lp-finger-may-pull", "boundary-ladder"),
        ("epsilon-cone-widened", "epsilon-qhull"), ("status-ignored", "solver-status"),
        # The families beyond the pair, each by the independent code written for it.
        ("socp-cone-mu-squared", "grasps-independent"), ("jaw-normal-outward", "mesh-geometry"),
        ("mc-contacts-slide-together", "robustness"), ("grasp-linearisation-any-sign", "classifier"),
    ):  # fmt: skip
        assert group in by[name], (name, by[name])


@pytest.mark.acceptance
def test_quick_campaign_control_and_equivalent_mutants_flag_nothing(quick_run):
    _, doc = quick_run
    assert doc["control"]["unexplained"] == 0 and doc["control"]["failed_checks"] == 0
    assert doc["control"]["pairs"] > 0
    eq = {f["name"]: f for f in doc["equivalent_faults"]}
    assert set(eq) == {f.name for f in faults.EQUIVALENT}
    assert not any(f["caught"] for f in eq.values())


@pytest.mark.slow
@pytest.mark.parametrize("name", [c.name for c in CASES])
def test_every_case_holds_in_the_quick_campaign(sample_run, name):
    _, doc = sample_run
    row = next(c for c in doc["cases"] if c["name"] == name)
    assert row["checks"] > 0
    assert row["failed"] == 0 and row["skipped"] == 0, row


@pytest.mark.slow
def test_reduced_campaign_holds_its_cases_and_skips_the_bulk(reduced_run, reduced_cases):
    _, doc = reduced_run
    names = [c.name for c in verify.load_cases(reduced_cases)]
    assert [row["name"] for row in doc["cases"]] == names
    for row in doc["cases"]:
        assert row["checks"] > 0
        assert row["failed"] == 0 and row["skipped"] == 0, row
    assert doc["checks"]["failed"] == 0 and doc["unexplained"] == 0
    assert doc["pairs"] > 0 and doc["methods"]["lp"] > 0 and doc["methods"]["socp"] > 0
    # What makes it fast: the budget stops the random bulk before its first unit.
    assert doc["budget_hit"] is True and doc["units"]["run"] == 0 < doc["units"]["planned"]


# ---- the cases as data ------------------------------------------------------------------


def test_cases_cover_every_source_and_name_it():
    kinds = {c.source["kind"] for c in CASES}
    assert kinds == {"paper", "spec", "hand", "family", "reference"}
    for c in CASES:
        assert c.source.get("ref"), c.name
        assert c.expected, c.name


def test_paper_case_carries_the_paper_values_beside_the_reconstruction():
    case = next(c for c in CASES if c.name == "paper-section5")
    at60 = next(g for g in case.expected["gsi"] if g["angle"] == 60)
    assert at60["paper"]["optimal_gsi"] == 0.3808
    assert at60["expect"]["optimal_gsi"] == 0.3765  # 1.1% low, shown honestly


def test_spec_fig2_case_passes_in_full():
    case = next(c for c in CASES if c.name == "spec-fig2-fig4")
    checks = verify.run_case(case)
    assert checks and all(c.passed for c in checks), [c for c in checks if not c.passed]


def test_family_numbers_are_the_hand_formulas():
    """The counts and sections stored in the family cases are what the formulas give."""
    for case in CASES:
        if case.source["kind"] != "family":
            continue
        cc = case.expected.get("crosscheck", {})
        for key, want in cc.get("counts", {}).items():
            angle, mode = key.split("/")
            n = cc["samples"]
            if case.shape == "disk":
                got = verify.disk_counts(n, float(angle), mode=mode)
            else:
                w, h = (2.0, 2.0) if case.shape == "square" else (4.0, 2.0)
                got = verify.rectangle_counts(w, h, n, float(angle), mode=mode)
            assert got["ambiguous"] == 0
            assert want == {"closed_form": got["closure"], "dual": got["dual"], "dual_projective": got["dual"]}  # fmt: skip
        if case.name.startswith("family-regular-"):
            n = int(case.name.rsplit("-", 1)[1])
            for item in case.expected["pairs"]["items"]:  # midpoint chords of sides 0 and k
                k = int(item["name"].rsplit("mid", 1)[1])
                x = abs(math.pi - 2 * math.pi * k / n)
                m = math.radians(item["angle"]) - x / 2
                assert item["expect"]["margin_rad"] == pytest.approx(m, abs=1e-12)
                assert item["expect"]["closure"] == (x < 2 * math.radians(item["angle"]))
            for item in case.expected["gsi"]:
                hand = verify.regular_polygon_sections(n, 2.0, item["angle"])
                got = item["expect"]["graspable_sections"]
                assert np.allclose(got, hand["graspable_sections"], atol=1e-9) or got == []
                assert item["expect"]["degenerate_sections"] == hand["degenerate_sections"]


def test_case_files_reject_bad_data(tmp_path):
    (tmp_path / "bad.json").write_text('{"name": "x", "shape": "square"}')
    with pytest.raises(InputError, match="has no 'source'"):
        verify.load_cases(tmp_path)
    with pytest.raises(InputError, match="cases not found"):
        verify.cases_dir(tmp_path / "missing")


def test_a_failing_expected_value_is_reported_not_raised():
    case = verify.Case(
        name="wrong", source={"kind": "hand", "ref": "test"}, shape="square", angles=(20.0,),
        mode="any", expected={"crosscheck": {"samples": 40, "counts": {"20/any": {"closed_form": 1}}}},
    )  # fmt: skip
    (check,) = [c for c in verify.run_case(case) if c.name.endswith("closed_form_closure")]
    assert check.passed is False and "expected 1" in check.detail


def test_a_crosscheck_section_without_a_shape_is_a_failed_check_that_says_so(tmp_path, monkeypatch):  # fmt: skip
    # crosscheck() takes None for a shape's name: the case must say it has no shape, and no
    # file named "None" in the working directory is ever read.
    monkeypatch.chdir(tmp_path)
    (tmp_path / "None").write_text("not a shape")
    case = verify.Case(
        name="no-shape", source={"kind": "hand", "ref": "test"}, shape=None, angles=(20.0,),
        mode="any", expected={"crosscheck": {"samples": 40}},
    )  # fmt: skip
    (check,) = [c for c in verify.run_case(case) if c.name.endswith(":crosscheck:crash")]
    assert check.passed is False and "a crosscheck section needs a shape" in check.detail


# ---- hand formulas ------------------------------------------------------------------------


def test_the_square_is_the_regular_four_gon_and_the_rectangle_of_side_two():
    for deg in (10.0, 30.0, 50.0, 70.0):
        a = verify.regular_polygon_sections(4, math.sqrt(2.0), deg)
        b = verify.rectangle_sections(2.0, 2.0, deg)
        assert np.allclose(a["graspable_sections"], b["graspable_sections"])
        assert a["degenerate_sections"] == b["degenerate_sections"]


def test_disk_and_rectangle_gsi_formulas_at_their_optimum():
    for deg in (5.0, 30.0, 60.0):
        t = math.tan(math.radians(deg))
        assert float(verify.disk_gsi(deg, [math.pi])[0]) == pytest.approx(t)
        assert float(verify.rectangle_gsi(3.0, deg, [0.0])[0]) == pytest.approx(t)
    assert float(verify.disk_gsi(30.0, [math.pi / 3])[0]) == 0.0  # not graspable


def test_rectangle_counts_agree_with_the_closed_form_on_a_rotated_moved_copy():
    w, h, n, deg = 3.0, 1.3, 120, 57.0
    c, s = math.cos(0.7), math.sin(0.7)
    v = np.array([(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)])
    shape = shapes.polygon(v @ np.array([[c, s], [-s, c]]) + [4.0, -2.0])
    cc = crosscheck(shape, deg, samples=n, methods=FAST)
    want = verify.rectangle_counts(w, h, n, deg)
    assert cc.method_counts()["closed_form"]["closure"] == want["closure"]
    assert cc.method_counts()["dual"]["closure"] == want["dual"]


def test_ellipse_symmetric_margins_match_the_closed_form():
    t = np.array([0.4, 1.0])
    p, n = verify.ellipse_point(3.0, 2.0, np.concatenate([t, -t]))
    cc = crosscheck(ContactPairs.from_arrays(p[:2], n[:2], p[2:], n[2:]), 30.0, methods=FAST)
    want = verify.ellipse_symmetric_margin(3.0, 2.0, t, 30.0, "x")
    assert np.allclose(cc.margin_rad, want, atol=1e-12)


# ---- faults ----------------------------------------------------------------------------------

#: The faults of the dual test's construction: edits of the literal test, the steps it shares
#: with the projective one, or the projective one (dual/construction.py, steps.py,
#: projective.py).
_DUAL_FILES = {"dualgrasp/dual/construction.py", "dualgrasp/dual/steps.py", "dualgrasp/dual/projective.py"}  # fmt: skip
DUAL_FAULTS = [f.name for f in faults.FAULTS if set(f.targets) <= _DUAL_FILES]

#: The fast methods' verdicts on a random shape, printed as JSON (run under a fault).
VERDICTS_CODE = """
import json
import numpy as np
from dualgrasp import crosscheck
from dualgrasp.verify import campaign as verify
shape = verify.random_shape(np.random.default_rng(3), "{kind}")
cc = crosscheck(shape, 40.0, samples=60, methods={methods!r})
print(json.dumps({{"unexplained": cc.unexplained,
                  "verdicts": {{m: cc.methods[m].verdict.tolist() for m in {methods!r}}}}}))
"""


def test_the_dual_faults_are_the_six_of_the_construction():
    assert DUAL_FAULTS == ["line-to-point-sign", "swapped-cone-edges", "translation-direction",
                           "degrees-as-radians", "half-angle-as-full", "pair-index-off-by-one"]  # fmt: skip


@pytest.mark.parametrize("name", DUAL_FAULTS)
def test_each_dual_fault_makes_unexplained_disagreements(name):
    # The fault is an edit of the fused path's source (what crosscheck runs), in a copy.
    got = under(name, VERDICTS_CODE.format(kind="convex", methods=FAST))
    assert got["unexplained"] > 0
    shape = verify.random_shape(np.random.default_rng(3), "convex")
    assert crosscheck(shape, 40.0, samples=60, methods=FAST).unexplained == 0


@pytest.mark.parametrize("name", [f.name for f in faults.EQUIVALENT])
def test_equivalent_mutants_change_no_verdict(name):
    shape = verify.random_shape(np.random.default_rng(3), "star")
    base = crosscheck(shape, 40.0, samples=60, methods=FAST)
    got = under(name, VERDICTS_CODE.format(kind="star", methods=FAST))
    for m in FAST:
        assert got["verdicts"][m] == base.methods[m].verdict.tolist()


def test_a_fault_edits_a_copy_and_never_the_package(tmp_path):
    construction = Path(dual.__file__)
    before = construction.read_bytes()
    with faults.mutated("degrees-as-radians") as root:
        # the cone's constants of the literal test and the projective test's, one edit each
        for name in ("construction.py", "projective.py"):
            edited = (root / "dualgrasp" / "dual" / name).read_text()
            assert edited.count("math.cos(math.degrees(theta))") == 1, name
        assert not any(root.rglob("__pycache__"))  # no compiled code of the package copied
    assert not root.exists() and construction.read_bytes() == before
    with pytest.raises(InputError, match="unknown fault"):
        with faults.mutated("no-such-fault"):
            pass
    # An edit whose snippet left the source fails loudly instead of testing nothing.
    stale = faults.Fault("stale", "a snippet no longer there", (faults.Edit("dual/construction.py", "no such line", ""),))  # fmt: skip
    with pytest.raises(faults.FaultError, match="matches 0 places"):
        faults.apply(stale, tmp_path)


def test_every_fault_still_applies_to_the_source(tmp_path):
    for f in faults.FAULTS + faults.EQUIVALENT:
        faults.apply(f, tmp_path / f.name)


@pytest.mark.slow  # compiles the copy's kernels (11 s): out of the 5-minute tier
def test_a_fault_in_a_kernel_is_caught_on_the_compiled_path():
    # Issue 25: the fault reaches the fused kernels as users run them, compiled.
    code = VERDICTS_CODE.format(kind="convex", methods=["dual", "closed_form"]) + (
        "import sys\n"
        "from dualgrasp.dual import construction\n"
        "assert 'numba' in sys.modules and construction._verdicts_kernel._compiled is not None\n"
        "print(json.dumps({'unexplained': cc.unexplained}))\n"
    )
    got = under("line-to-point-sign", code, interpreted=False, env={"DUALGRASP_JIT": "always"})
    assert got["unexplained"] > 0


@pytest.mark.slow  # compiles the copies' kernels (17 s): out of the 5-minute tier
def test_a_seeded_copy_reuses_only_the_kernels_its_edits_cannot_reach(tmp_path):
    # The faulty copies of the campaign take the unedited copy's compiled kernels where the
    # edits cannot reach them; the fault still runs compiled, and is still caught.
    code = VERDICTS_CODE.format(kind="convex", methods=["dual", "closed_form"]) + (
        "from dualgrasp.dual import construction\n"
        "assert construction._verdicts_kernel._compiled is not None\n"
    )
    always = {"DUALGRASP_JIT": "always"}
    base = tmp_path / "base"
    base.mkdir()
    done = faults.compile_kernels(base, code, env=always)
    assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(done.stdout)["unexplained"] == 0

    def cached(root):
        return {p.name.split("-")[0] for p in root.rglob("*.nbi")}

    assert {"construction._verdicts_kernel", "fused._sign_verdicts_kernel"} <= cached(base)
    with faults.mutated("line-to-point-sign", kernels_from=base) as root:
        seeded = cached(root)
    # the edited file's kernels (and those of its importers) compile afresh; the rest are reused
    assert "fused._sign_verdicts_kernel" in seeded
    assert not any(name.startswith("construction.") for name in seeded)
    done = faults.run_python("line-to-point-sign", code, interpreted=False, env=always, kernels_from=base)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    assert json.loads(done.stdout)["unexplained"] > 0
    # an edit of a file every kernel module imports leaves nothing to reuse from it
    stale = faults.stale_files(["dualgrasp/_jit.py"])
    assert {"dual/construction.py", "closure/closed_form.py", "geometry/segments.py"} <= stale


def test_wrapped_fault_reports_wrapped_pairs_ungraspable():
    from dualgrasp.dual import gsi

    th = math.radians(60.0)
    w = math.radians(40.0)  # normal lines 40 degrees apart, 40 + 60 >= 90: wrapped, graspable
    args = ([[0.0, 0.0]], [[1.0, 0.0]], [[2.0, 0.0]], [[-math.cos(w), math.sin(w)]], th)
    assert bool(gsi.gsi_pairs(*args).graspable[0]) and bool(gsi.gsi_pairs(*args).wrapped[0])
    got = under(
        "wrapped-segment-naive",
        f"""
        import json
        from dualgrasp.dual import gsi
        r = gsi.gsi_pairs(*{args!r})
        print(json.dumps([bool(r.graspable[0]), bool(r.wrapped[0])]))
    """,
    )
    assert got == [False, False]


# ---- plan, determinism, budget -----------------------------------------------------------------


def test_plan_is_deterministic_for_a_seed():
    a, b = verify.plan_units(5, quick=True), verify.plan_units(5, quick=True)
    assert [(u.name, u.half_angle_deg, u.mode, u.samples) for u in a] == [
        (u.name, u.half_angle_deg, u.mode, u.samples) for u in b
    ]
    assert [verify.shape_to_dict(u.shape) for u in a] == [verify.shape_to_dict(u.shape) for u in b]
    c = verify.plan_units(6, quick=True)
    assert [u.half_angle_deg for u in a] != [u.half_angle_deg for u in c]
    angles = [u.half_angle_deg for u in a]
    assert min(angles) == 0.5 and max(angles) == 80.0
    assert {u.family for u in a} >= set(verify.FAMILIES) | {"rectangle", "disk", "regular"}


def test_random_shapes_are_valid_for_every_family():
    rng = np.random.default_rng(11)
    for fam in verify.FAMILIES:
        for _ in range(5):
            s = verify.random_shape(rng, fam)
            assert s.perimeter > 0 and s.area > 0
    with pytest.raises(InputError):
        verify.random_shape(rng, "torus")


@pytest.mark.slow  # out of the 5-minute default tier (issue 28's checks made it 6 min)
def test_budget_bounds_the_bulk_and_says_so():
    r = verify.run_campaign(quick=True, cases=[], faults=False, budget_s=0.01)
    assert r.budget_hit and r.units_run < r.units_planned
    d = r.to_dict(runs=False)
    assert d["budget_hit"] is True and d["units"]["planned"] == r.units_planned
    with pytest.raises(InputError, match="budget"):
        verify.run_campaign(quick=True, cases=[], faults=False, budget_s=0)


def test_one_unit_gives_the_same_figures_twice():
    unit = verify.plan_units(2, quick=True)[3]
    figures = []
    for _ in range(2):
        tally = verify._Tally()
        verify._run_unit(unit, tally, solvers=True, counted=True, seed=2)
        figures.append([(r.name, r.pairs, r.causes) for r in tally.runs])
    assert figures[0] == figures[1]


# ---- CLI -------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, message",
    [
        (["--seed", "-1"], "seed must be an integer >= 0"),
        (["--budget-s", "0"], "budget must be a positive number"),
        (["--cases", "/no/such/dir"], "verification cases not found"),
        (["--fault", "nope"], "unknown fault 'nope'"),
    ],
)
def test_cli_errors_are_one_line_exit_2(cli, args, message):
    r = cli("verify", "--quick", *args)
    assert r.returncode == 2
    assert message in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_cli_lists_the_fault_catalogue(cli):
    r = cli("verify", "--list-faults", "--json")
    assert r.returncode == 0
    rows = r.json()["faults"]
    assert [x["name"] for x in rows if x["must_catch"]] == faults.fault_names()
    assert all(x["targets"] and x["description"] for x in rows)
