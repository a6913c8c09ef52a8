"""The comparison (issue 18): its statistics, the corpus, ``dualgrasp compare`` and the demo section."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.stats import spearmanr

from dualgrasp import config
from dualgrasp.errors import InputError
from dualgrasp.geometry.shapes import builtin
from dualgrasp.robustness.comparison import evaluate_task, summarise
from dualgrasp.robustness.corpus import corpus_shapes
from dualgrasp.robustness.demo import quadrangle_robustness, robustness_section
from dualgrasp.robustness.probability import polygon_probability
from dualgrasp.robustness.regions import polygon_regions
from dualgrasp.robustness.stats import bootstrap_mean, regret, spearman


def test_spearman_matches_scipy_with_ties() -> None:
    rng = np.random.default_rng(0)
    x = rng.integers(0, 5, 50).astype(float)
    y = x + rng.normal(size=50)
    assert spearman(x, y) == pytest.approx(spearmanr(x, y).statistic, abs=1e-12)
    assert math.isnan(spearman(np.ones(10), y[:10]))


def test_regret_and_bootstrap_by_hand() -> None:
    assert regret(np.array([3.0, 1.0, 2.0]), np.array([0.5, 0.9, 0.7])) == pytest.approx(0.4)
    b = bootstrap_mean([0.0, 1.0] * 50, np.random.default_rng(1))
    assert b["mean"] == 0.5 and b["low"] < 0.5 < b["high"] and b["high"] - b["low"] < 0.25


def test_task_regions_are_the_exact_polygon_regions_and_the_stats_follow() -> None:
    shape = builtin("paper-quadrangle")
    r = evaluate_task(shape, 30.0, samples=16, draws=64)
    reg = polygon_regions(shape, r.s[r.i], r.s[r.j], math.radians(30))
    np.testing.assert_allclose(r.radius * r.perimeter, np.where(r.fc, reg.radius, 0.0), atol=1e-12)
    assert r.regions_exact and r.fc.sum() > 10
    s = summarise([r])
    row = s["per_task"][0]
    fc = r.fc
    assert row["rho"]["gsi:radius"] == pytest.approx(spearmanr(r.gsi[fc], r.radius[fc]).statistic, abs=1e-12)  # fmt: skip
    # the pair epsilon ranks first: the first of those within TIE_RTOL of its maximum (pairs
    # a rounding apart are a tie, and the first in the sampling order wins)
    top = float(np.max(r.epsilon))
    k = int(np.flatnonzero(r.epsilon >= top - config.TIE_RTOL * max(1.0, abs(top)))[0])
    assert row["regret"]["epsilon:probability"] == pytest.approx(r.probability.max() - r.probability[k])  # fmt: skip
    assert s["counts"]["fc_pairs"] == int(fc.sum())
    assert s["counts"]["gsi_positive_not_fc"] == int(np.sum((r.gsi > 0) & ~fc))


def test_smooth_task_regions_carry_bounds() -> None:
    r = evaluate_task(builtin("ellipse"), 30.0, samples=12, draws=32, map_factor=4)
    assert not r.regions_exact and r.resolution == pytest.approx(r.perimeter / 48)
    assert np.all(r.radius <= r.radius_upper + 1e-15)
    assert np.all(r.radius_upper[~r.fc] == 0)


def test_corpus_items() -> None:
    shapes = corpus_shapes(["square", "random:3:7", "random:comb:2"])
    assert [s.name for s in shapes] == ["square", "convex-000", "star-001", "ellipse-002", "comb-000", "comb-001"]  # fmt: skip
    again = corpus_shapes(["random:3:7"])
    assert again[1].params == shapes[2].params  # a seed gives the same shapes
    for bad in ("random:x", "random:0", "random:nosuch:3", "no-such-shape"):
        with pytest.raises(InputError):
            corpus_shapes([bad])


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_cli_compare_writes_a_report(cli, tmp_path) -> None:
    out = tmp_path / "rep"
    r = cli("compare", "square", "disk", "--angle", "30", "--angle", "45", "--samples", "12",
            "--draws", "32", "--out", out)  # fmt: skip
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["counts"]["tasks"] == 4 and s["counts"]["shapes"] == 2
    assert s["settings"]["angles"] == [30.0, 45.0]
    md = (out / "report.md").read_text()
    assert "Headline" in md and "GSI - epsilon" in md
    assert (out / "index.html").read_text().startswith("<!DOCTYPE html>")
    assert all((out / "figures" / f["png"]).is_file() for f in s["figures"].values())


def test_cli_compare_bad_input_is_one_line_and_writes_nothing(cli, tmp_path) -> None:
    out = tmp_path / "rep"
    r = cli("compare", "no-such-shape", "--angle", "30", "--out", out)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()
    r = cli("compare", "square", "--angle", "30", "--sigma", "2", "--out", out)
    assert r.returncode == 2 and not out.exists()


def test_demo_section_at_the_paper_ogps() -> None:
    sec = quadrangle_robustness(angles=(30.0,), samples=24)
    shape = builtin("paper-quadrangle")
    grasps = {g["chosen_by"]: g for g in sec["angles"][0]["grasps"]}
    ogp = grasps["paper OGP (base R)"]
    assert (ogp["s1"], ogp["s2"]) == (0.0, 7.62)
    assert ogp["gsi"] == pytest.approx(0.1354, abs=5e-5)  # the paper's printed GSI
    ex = polygon_probability(shape, 0.0, 7.62, math.radians(30), sec["sigma"])
    assert ogp["probability"] == ex.lower
    sampled = [g for k, g in grasps.items() if k != "paper OGP (base R)"]
    assert grasps["robust probability"]["probability"] == max(g["probability"] for g in sampled)
    assert grasps["region radius"]["radius"] == max(g["radius"] for g in sampled)
    table = [b for b in robustness_section({"robustness": sec}) if b[0] == "table"][0]
    assert table[2][0][:3] == ["paper OGP (base R)", "0", "7.62"]
    assert robustness_section({}) == []


def test_task_with_certain_mu_equals_the_nominal_angle() -> None:
    """mu ~ N(tan theta, 0): the same draws of the slides, the same angle: the same numbers;
    a spread in mu lowers the robust probability of the most robust pairs."""
    sh = builtin("rectangle")
    a = evaluate_task(sh, 30.0, samples=10, draws=64)
    b = evaluate_task(sh, 30.0, samples=10, draws=64, mu_sd=0.0)
    np.testing.assert_allclose(a.probability, b.probability, atol=1e-15)
    c = evaluate_task(sh, 30.0, samples=10, draws=64, mu_sd=0.3)
    assert c.probability.max() < a.probability.max() or c.probability.mean() < a.probability.mean()


@pytest.mark.acceptance  # the release tier: .ci/run within 15 minutes
def test_cli_compare_refuses_a_foreign_directory_before_the_work(cli, tmp_path) -> None:
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep")
    r = cli("compare", "square", "--angle", "30", "--samples", "8", "--draws", "8", "--out", out)
    assert r.returncode == 2 and "--force" in r.stderr
    assert (out / "notes.txt").read_text() == "keep"
    r = cli("compare", "square", "--angle", "30", "--samples", "8", "--draws", "8", "--out", out, "--force")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert (out / "summary.json").is_file() and not (out / "notes.txt").exists()
    # a previous report is replaced without --force
    r = cli("compare", "disk", "--angle", "30", "--samples", "8", "--draws", "8", "--out", out)
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "summary.json").read_text())["per_task"][0]["shape"] == "disk"


def test_the_headline_calls_no_score_better_on_too_few_tasks() -> None:
    # the helper audit of stop 47: one task gave "is a better predictor than epsilon
    # (difference 0.026 [0.026, 0.026])", a bootstrap interval of zero width
    from dualgrasp.report.comparison import headline

    one = [evaluate_task(builtin("paper-quadrangle"), 30.0, samples=16, draws=64)]
    lines = headline(summarise(one))
    assert lines and all("better predictor" not in x and "worse predictor" not in x for x in lines)
    assert all(f"on 1 task (an interval needs at least {config.COMPARE_MIN_TASKS}), from" in x for x in lines)  # fmt: skip
