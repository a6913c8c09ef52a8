"""``dualgrasp bench --quick --json``: every figure of issue 7 under its key."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("distributed")

PAIRS_KEYS = {"dual", "closed_form", "baseline", "lp", "socp", "lp_cvxpy", "socp_cvxpy"}
#: Issue 19: every vectorised path as a ratio to the plain baseline, on all and random pairs.
BASELINE_RATIOS = {
    f"{name}/baseline{suffix}"
    for name in ("closed_form", "dual", "dual_projective")
    for suffix in ("", "@random")
} | {"gsi_map/baseline", "closed_form/baseline_arctan2", "dual/baseline_arctan2"}


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_bench_quick_json_has_every_key(cli):
    r = cli("bench", "--quick", "--json", timeout=240)
    assert r.returncode == 0, r.stderr
    d = r.json()
    assert set(d["pairs_per_s"]) == PAIRS_KEYS
    assert (
        set(d["ratios"]) == {"dual/closed_form", "lp/lp_cvxpy", "socp/socp_cvxpy"} | BASELINE_RATIOS
    )
    assert set(d["audit_shapes_per_s"]) == {"1", "2"}
    values = [*d["pairs_per_s"].values(), *d["ratios"].values(), *d["audit_shapes_per_s"].values()]
    assert all(isinstance(v, float) and math.isfinite(v) and v > 0 for v in values)
    assert d["ratios"]["lp/lp_cvxpy"] == pytest.approx(
        d["pairs_per_s"]["lp"] / d["pairs_per_s"]["lp_cvxpy"]
    )
    assert d["ratios"]["closed_form/baseline"] == pytest.approx(
        d["pairs_per_s"]["closed_form"] / d["pairs_per_s"]["baseline"]
    )
    assert d["ratios"]["dual/baseline@random"] == pytest.approx(
        d["extra_pairs_per_s"]["dual_random"] / d["extra_pairs_per_s"]["baseline_random"]
    )
    assert d["ratios"]["dual/baseline_arctan2"] == pytest.approx(
        d["pairs_per_s"]["dual"] / d["extra_pairs_per_s"]["baseline_arctan2"]
    )
    # The baseline's sign and the closed form's verdict agree on the bench's pairs (an arccos
    # against arctan2: only pairs within a few ulps of a cone's edge could differ).
    assert d["checks"] == {
        "baseline_verdict_mismatches": 0,
        "baseline_verdict_mismatches_random": 0,
    }
    # Two methods keep 6 bytes a pair (14 with epsilon), at most the goal's 16.
    mem = d["memory_bytes_per_pair"]
    assert mem["dual,closed_form"] == pytest.approx(6.0, abs=0.01)
    assert mem["dual,closed_form+epsilon"] == pytest.approx(14.0, abs=0.01)
    assert d["goals"]["bytes_per_pair"]["met"] is True
    assert d["machine"]["cores"] >= 1 and d["machine"]["cpu"]
    assert set(d["goals"]) >= {"dual", "closed_form", "lp", "socp"}
    assert all(isinstance(g["met"], bool) for g in d["goals"].values())
    # Section grasps (issue 16): every oracle at every (d, n) measured, direct / cvxpy ratios
    # equal to the rates they come from.
    rows = d["grasps"]["rows"]
    assert {(r["dim"], r["n"]) for r in rows} == {(2, 2), (2, 3), (3, 2), (3, 3)}
    assert all(r["grasps_per_s"] > 0 and math.isfinite(r["grasps_per_s"]) for r in rows)
    rate = {(r["method"], r["dim"], r["n"]): r["grasps_per_s"] for r in rows}
    ratios = d["grasps"]["ratios"]
    assert {q["family"] for q in ratios} == {"lp", "socp"} and len(ratios) == 8
    for q in ratios:
        assert q["ratio"] == pytest.approx(rate[(q["family"], q["dim"], q["n"])] / rate[(q["family"] + "_cvxpy", q["dim"], q["n"])])  # fmt: skip
    # Section meshes (issue 17): 20 grasps on the box at 2 angles, sampled and analysed.
    mesh = d["meshes"]
    assert mesh["objects"] == ["box"] and mesh["grasps"] == 20 and len(mesh["angles"]) == 2
    assert mesh["grasps_per_second"]["end_to_end"] > 0
    # The plain slice pipeline decides the box's grasps as the planar closed form does.
    agree = mesh["plain_agreement"]
    assert agree["compared"] >= 30 and agree["same"] == agree["compared"]
    assert mesh["analysis_over_plain"] > 0 and {"mesh_end_to_end", "mesh_analysis_over_plain"} <= set(d["goals"])  # fmt: skip
    # Section startup (issue 25): whole-process figures, each judged against its goal.
    st = d["startup"]
    assert set(st["seconds"]) == {"interpreter", "help", "gsi_warm", "gsi_cold"}
    assert st["seconds"]["interpreter"] < st["seconds"]["gsi_warm"]  # gsi does work after start
    assert all(v > 0 for v in [*st["seconds"].values(), *st["peak_mb"].values()])
    sec, peak = st["seconds"], st["peak_mb"]
    measured = {"help_s": sec["help"], "gsi_warm_s": sec["gsi_warm"], "gsi_cold_s": sec["gsi_cold"],
                "gsi_peak_mb": max(peak["gsi_warm"], peak["gsi_cold"])}  # fmt: skip
    goal = {"help_s": 0.3, "gsi_warm_s": 0.6, "gsi_cold_s": 1.5, "gsi_peak_mb": 100.0}  # issue 25
    for name, value in measured.items():
        g = d["goals"][f"startup_{name}"]
        assert g["measured"] == value and g["goal"] == goal[name] and g["met"] is (value <= goal[name])  # fmt: skip
    assert d["skipped"] == []


@pytest.mark.slow  # kept in the slow tier to hold the default under 5 min
def test_bench_skip_leaves_sections_out(cli):
    r = cli("bench", "--quick", "--json", "--skip", "audit,grasps,meshes,startup", timeout=240)
    assert r.returncode == 0, r.stderr
    d = r.json()
    assert d["skipped"] == ["audit", "grasps", "meshes", "startup"]
    assert d["grasps"] == {} and d["meshes"] == {} and d["audit_shapes_per_s"] == {}
    assert d["startup"] == {} and not any(k.startswith("startup_") for k in d["goals"])
    assert set(d["pairs_per_s"]) == PAIRS_KEYS


def test_bench_unknown_section_is_one_line(cli):
    r = cli("bench", "--quick", "--skip", "plots", timeout=60)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().count("\n") == 0 and "unknown section 'plots'" in r.stderr


@pytest.mark.acceptance  # several CLI runs, 16 s: the release tier, for .ci/run within 15 minutes
def test_bench_table_names_the_machine(cli):
    r = cli(
        "bench", "--quick", "--skip", "grasps,meshes,startup", timeout=240
    )  # the JSON test runs them
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("machine: ") and "audit shapes/s" in r.stdout
    assert "lp/lp_cvxpy" in r.stdout
    assert "closed_form/baseline" in r.stdout and "bytes per pair" in r.stdout
