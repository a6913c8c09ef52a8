"""The checks random shapes cannot make (verify.oracles), and the faults only they catch."""

from __future__ import annotations

import inspect
import json
import subprocess
import sys

import numpy as np
import pytest
from faulty import under

from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.config import DEFAULT_BAND
from dualgrasp.verify import faults, oracles
from dualgrasp.verify.tally import _Tally


def run_oracles(seed: int = 0) -> _Tally:
    t = _Tally()
    oracles.run_all(t, seed, quick=True)
    return t


def failed_groups(t: _Tally) -> set[str]:
    return {c.group for c in t.checks if c.passed is False}


def test_oracle_checks_pass_on_the_real_code():
    t = run_oracles()
    assert failed_groups(t) == set() and t.unexplained == 0
    groups = {c.group for c in t.checks}
    assert groups == {
        "geometry", "boundary-ladder", "solver-status", "epsilon-qhull", "predicates",
        "validation", "gsi-invariants", "dual-origin", "dual-details", "fused-at-ties",
    }  # fmt: skip
    seen = next(c for c in t.checks if c.name == "solver-status:provoked").detail
    assert "AlmostSolved" in seen and "MaxIterations" in seen


def test_the_ladder_is_what_it_says():
    rng = np.random.default_rng(3)
    lad = oracles.ladder_pairs(30.0, rng)
    from dualgrasp import closure

    theta = np.radians(30.0)
    m = closure.nguyen_margins(lad["p1"], lad["n1"], lad["p2"], lad["n2"], theta)
    line = closure.sign_blind_margin(lad["p1"], lad["n1"], lad["p2"], lad["n2"], theta)
    designed = lad["margin"]
    sq, sp = lad["orientation"] == "squeeze", lad["orientation"] == "spread"
    # the closed forms measure the designed margin, to rounding
    assert np.allclose(m.squeeze[sq], designed[sq], atol=1e-12)
    assert np.allclose(m.spread[sp], designed[sp], atol=1e-12)
    assert np.allclose(line, designed, atol=1e-12)
    assert set(np.round(np.abs(designed), 9)) >= {2e-7, 5e-7, 2e-6}


# The other faults' oracles (edge-lp-cone-widened, mode-fingers-swapped and the cone shifts
# by the boundary ladder, ellipse-speed-swapped by the geometry checks) are read from the
# quick campaign's own probes in the slow tier (tests/test_verify.py,
# test_quick_campaign_catches_every_fault_and_says_how), not probed again here.
@pytest.mark.slow  # out of the 5-minute default tier (issue 28's checks made it 6 min)
@pytest.mark.parametrize(
    "fault, group",
    [
        ("lp-finger-may-pull", "boundary-ladder"),
        ("epsilon-cone-widened", "epsilon-qhull"),
        ("status-ignored", "solver-status"),
    ],
)
def test_each_new_fault_is_caught_by_its_oracle(fault, group):
    got = under(
        fault,
        """
        import json
        from dualgrasp.verify import oracles
        from dualgrasp.verify.tally import _Tally
        t = _Tally()
        oracles.run_all(t, 0, quick=True)
        print(json.dumps(sorted({c.group for c in t.checks if c.passed is False})))
    """,
    )
    assert group in got


@pytest.mark.slow  # out of the 5-minute default tier (issue 28's checks made it 6 min)
def test_a_band_widened_to_1e_5_would_hide_the_1e_6_shift():
    """The 1e-6 fault guards the band: caught at the default band, not at 1e-5."""
    got = under(
        "cone-shift-1e-6",
        """
        import json
        import numpy as np
        from dualgrasp.verify import oracles
        from dualgrasp.verify.tally import _Tally
        out = []
        for band in (None, 1e-5):
            t = _Tally()
            kw = {} if band is None else {"band": band}
            oracles.boundary_ladder(t, np.random.default_rng(0), quick=True, **kw)
            out.append([sorted({c.group for c in t.checks if c.passed is False}), t.unexplained])
        print(json.dumps(out))
    """,
    )
    (groups_default, unexplained_default), (groups_wide, unexplained_wide) = got
    assert "boundary-ladder" in groups_default and unexplained_default > 0
    assert groups_wide == [] and unexplained_wide == 0


def test_the_band_has_one_source(capsys):
    import dualgrasp.testing
    from dualgrasp.audit import run as audit_run
    from dualgrasp.audit import tasks
    from dualgrasp.cli import build_parser, main
    from dualgrasp.diagnosis import diagnose

    assert DEFAULT_BAND == 1e-7
    assert inspect.signature(crosscheck).parameters["band"].default is DEFAULT_BAND
    assert inspect.signature(diagnose.diagnose).parameters["band"].default is DEFAULT_BAND
    parser = build_parser()
    # --band not given is None (so --grasps can take GRASP_BAND), resolved to DEFAULT_BAND
    # by the pair check (its JSON's band_rad) and by the audit's tasks
    for argv in (["check", "square", "--angle", "30"], ["audit", "square", "--angle", "30", "--out", "x"]):  # fmt: skip
        assert parser.parse_args(argv).band is None, argv[0]
    assert main(["check", "square", "--angle", "30", "--samples", "8", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["band_rad"] == DEFAULT_BAND
    assert tasks._check_numbers(8, None, 5.0, 0) == DEFAULT_BAND
    assert tasks._check_numbers(8, 2e-7, 5.0, 0) == 2e-7
    src = inspect.getsource(dualgrasp.testing) + inspect.getsource(audit_run)
    assert "1e-7" not in src


def test_disagreements_among_force_closure_methods_are_never_orientation():
    """An LP that lets a finger pull agrees with the sign-blind dual test on mixed pairs:
    those pairs must be unexplained, not blamed on the dual test's sign-blindness."""
    got = under(
        "lp-finger-may-pull",
        """
        import json
        import numpy as np
        from dualgrasp import crosscheck
        from dualgrasp.compare.classify import CAUSES
        cc = crosscheck("comb", 30.0, samples=60, methods=["dual", "closed_form", "lp", "socp"])
        v = {k: mv.verdict for k, mv in cc.methods.items()}
        lp_alone = (v["lp"] == 1) & (v["closed_form"] == 0) & (v["socp"] == 0) & (v["dual"] == 1)
        clear = lp_alone & (np.abs(cc.margin_rad) > cc.band)
        print(json.dumps({"clear": int(clear.sum()), "unexplained": cc.unexplained,
                          "all_unexplained": bool(np.all(cc.cause[clear] == CAUSES.index("unexplained"))),
                          "problems": bool(cc.problems())}))
    """,
    )
    assert got["clear"] > 100 and got["all_unexplained"]
    assert got["problems"] and got["unexplained"] >= got["clear"]


@pytest.mark.slow  # out of the 5-minute default tier (issue 28's checks made it 6 min)
def test_check_exits_non_zero_under_an_injected_lp_fault():
    # `dualgrasp check` run on the faulty copy of the package
    code = "import sys\nfrom dualgrasp.cli import main\nsys.exit(main(['check', 'comb', '--angle', '30', '--samples', '80']))\n"  # fmt: skip
    r = faults.run_python("lp-finger-may-pull", code)
    assert r.returncode == 1, r.stderr
    assert "unexplained disagreements: exit status 1" in r.stderr.strip().splitlines()[-1]
    clean = subprocess.run(
        [sys.executable, "-m", "dualgrasp", "check", "comb", "--angle", "30", "--samples", "80"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert clean.returncode == 0, clean.stderr
