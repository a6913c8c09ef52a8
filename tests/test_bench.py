"""``dualgrasp bench --quick --json``: every figure of issue 7 under its key."""

from __future__ import annotations

import math

import pytest

pytest.importorskip("distributed")

PAIRS_KEYS = {"dual", "closed_form", "lp", "socp", "lp_cvxpy", "socp_cvxpy"}


def test_bench_quick_json_has_every_key(cli):
    r = cli("bench", "--quick", "--json", timeout=240)
    assert r.returncode == 0, r.stderr
    d = r.json()
    assert set(d["pairs_per_s"]) == PAIRS_KEYS
    assert set(d["ratios"]) == {"dual/closed_form", "lp/lp_cvxpy", "socp/socp_cvxpy"}
    assert set(d["audit_shapes_per_s"]) == {"1", "2"}
    values = [*d["pairs_per_s"].values(), *d["ratios"].values(), *d["audit_shapes_per_s"].values()]
    assert all(isinstance(v, float) and math.isfinite(v) and v > 0 for v in values)
    assert d["ratios"]["lp/lp_cvxpy"] == pytest.approx(
        d["pairs_per_s"]["lp"] / d["pairs_per_s"]["lp_cvxpy"]
    )
    assert d["machine"]["cores"] >= 1 and d["machine"]["cpu"]
    assert set(d["goals"]) >= {"dual", "closed_form", "lp", "socp"}
    assert all(isinstance(g["met"], bool) for g in d["goals"].values())


def test_bench_table_names_the_machine(cli):
    r = cli("bench", "--quick", timeout=240)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("machine: ") and "audit shapes/s" in r.stdout
    assert "lp/lp_cvxpy" in r.stdout
