"""The wrench hull's wrong questions (issue 33; docs/method.md#closed-hull).

Other codes' wrench layouts against dualgrasp's own primitive wrenches; the origin's distance
to a hull against an independent NNLS; the tolerance fit by hand; every re-implementation
under examples/dexnet/ diagnosed with its patterns and parameters; the command line.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import nnls

from dualgrasp.diagnosis.grasps import diagnose_grasp_function
from dualgrasp.diagnosis.hulls import fit_tolerance, rank_deficient
from dualgrasp.grasps.cases import random_grasps
from dualgrasp.grasps.cones import primitive_wrenches
from dualgrasp.grasps.conventions import (
    WrenchLayout,
    _x_aligned,
    layout_wrenches,
    min_norm_distance,
)
from dualgrasp.methods.checkouts import checkout_qp_function


def _nnls_distance(W):
    """The origin's distance to conv(rows of W), with sum-to-one as a heavy penalty row."""
    w = 1e4
    A = np.vstack([W.T, w * np.ones((1, W.shape[0]))])
    lam, _ = nnls(A, np.concatenate([np.zeros(W.shape[1]), [w]]), maxiter=5000)
    return float(np.linalg.norm(W.T @ lam))


def test_dualgrasps_layout_is_the_hull_oracles_wrenches():
    for contact in ("hard", "soft"):
        b = random_grasps(30, seed=2, n_min=3, n_max=3, contact=contact)
        idx = np.arange(b.count)
        lay = WrenchLayout(edges=8, torsion="bounded" if contact == "soft" else "none")
        assert np.allclose(layout_wrenches(b, idx, lay), primitive_wrenches(b, idx, contact, 8), atol=1e-12)  # fmt: skip


def test_min_norm_distance_against_nnls():
    rng = np.random.default_rng(0)
    W = rng.normal(size=(60, 16, 6)) + rng.normal(size=(60, 1, 6)) * 1.5
    d = min_norm_distance(W)
    ref = np.array([_nnls_distance(w) for w in W])
    assert np.max(np.abs(d - ref)) < 1e-5
    assert (d[ref < 1e-6] < 1e-6).all() and (d[ref > 1e-3] > 0).all()
    square = np.array([[[2.0, 1.0], [2.0, -1.0], [4.0, 1.0], [4.0, -1.0]]])
    assert abs(min_norm_distance(square)[0] - 2.0) < 1e-7  # its nearest point is (2, 0)


def test_the_x_aligned_frame():
    n = random_grasps(20, seed=1).normals
    T = _x_aligned(n)
    assert np.allclose((T[:, 0] * n).sum(axis=1), 0, atol=1e-12)
    assert np.allclose(np.linalg.norm(T[:, 0], axis=1), 1)
    proj = np.array([1.0, 0, 0]) - n[:, 0:1] * n
    proj /= np.linalg.norm(proj, axis=1, keepdims=True)
    assert (np.arccos(np.clip((T[:, 0] * proj).sum(axis=1), -1, 1)) <= np.pi / 1000 + 1e-9).all()


def test_the_tolerance_fit_by_hand():
    d = np.array([0.0, 2e-4, 9e-4, 1.1e-3, 3e-2, 0.5])
    lo, hi, agree = fit_tolerance(d, np.array([1, 1, 1, 0, 0, 0], np.int8))
    assert (lo, hi, agree) == (9e-4, 1.1e-3, 1.0)
    lo, hi, agree = fit_tolerance(d, np.array([1, 0, 1, 0, 0, 0], np.int8))
    assert agree == pytest.approx(5 / 6)


def test_two_hard_contacts_are_rank_deficient():
    b = random_grasps(40, seed=3, n_min=2, n_max=3)
    assert (rank_deficient(b) == (b.sizes == 2)).all()


def _diagnose(quality, contact, **params):
    b = random_grasps(30, seed=7, n_min=2, n_max=4, contact=contact, mu_range=(0.3, 0.8))
    gf = checkout_qp_function("examples/dexnet", "dexnet", quality_method=quality, approach="none", soft_fingers=int(contact == "soft"), **params)  # fmt: skip
    return diagnose_grasp_function(gf, b, probes=200)


@pytest.mark.slow  # out of the 5-minute default tier
def test_the_qp_with_hard_fingers_is_the_closed_hull_combination():
    d = _diagnose("force_closure_qp", "hard")
    f = d.finding()
    assert (f.pattern, f.also) == ("pyramid-k", ("pyramid-phase", "closed-hull", "rank-blind"))
    assert f.explained >= 0.99 and "tolerance 0.001" in f.parameter and "k = 8" in f.parameter
    assert "x-aligned" in f.parameter and "torques x 0.01" in f.parameter


@pytest.mark.slow  # three diagnoses through the checkout: about 15 s
def test_the_qp_tolerance_is_fitted():
    f = _diagnose("force_closure_qp", "hard", wrench_norm_thresh=5e-4).finding()
    assert "closed-hull" in f.also and "tolerance 0.0005" in f.parameter, f.parameter
    # a tolerance beyond the torques' scale (x 0.01) leaves the forces alone: torque-blind
    assert _diagnose("force_closure_qp", "hard", wrench_norm_thresh=0.02).pattern == "torque-blind"


@pytest.mark.slow  # about 9 s
def test_the_qp_with_soft_fingers_is_free_torsion():
    f = _diagnose("force_closure_qp", "soft").finding()
    assert f.pattern == "free-torsion" and f.explained == 1.0


@pytest.mark.slow  # out of the 5-minute default tier
def test_ferrari_canny_is_positive_on_the_boundary():
    f = _diagnose("ferrari_canny_L1", "hard").finding()
    assert f.pattern == "pyramid-k" and "positive-on-boundary" in f.also and f.explained >= 0.99
    assert "closed-hull" not in f.also


@pytest.mark.acceptance  # its 1500 probes through the checkout: about 25 s (the release tier: .ci/run within 15 minutes)
def test_cli_audits_a_checkout_directory(tmp_path):
    b = random_grasps(40, seed=7, n_min=2, n_max=4, mu_range=(0.3, 0.8))
    path = tmp_path / "g.json"
    path.write_text(json.dumps([{"points": b.grasp(g)[0].tolist(), "normals": b.grasp(g)[1].tolist()} for g in range(b.count)]))  # fmt: skip
    r = subprocess.run(
        [sys.executable, "-m", "dualgrasp", "check", "--grasps", str(path), "--angle", "25",
         "--checkout", "dexnet-qp=examples/dexnet", "--methods", "socp", "--json"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert r.returncode == 1, r.stderr
    f = next(
        x for x in json.loads(r.stdout)["findings"] if x["method"] == "dexnet.force_closure_qp"
    )
    assert f["pattern"] == "pyramid-k" and "closed-hull" in f["also"] and "rank-blind" in f["also"]
    bad = subprocess.run(
        [sys.executable, "-m", "dualgrasp", "check", "--grasps", str(path), "--angle", "25", "--checkout", "dexnet-qp=" + str(tmp_path)],
        capture_output=True, text=True,
    )  # fmt: skip
    assert bad.returncode == 2 and "is it a dexnet checkout" in bad.stderr


@pytest.mark.slow  # about 2 s
def test_a_code_that_only_refuses_fits_no_tolerance():
    b = random_grasps(20, seed=5, n_min=3, n_max=4, mu_range=(0.3, 0.8))
    from dualgrasp.methods.grasp_external import as_grasp_function

    d = diagnose_grasp_function(as_grasp_function(lambda p, n, mu: False, "no"), b, probes=100)
    assert d.pattern == "unexplained" and "closed-hull" not in d.also


def test_free_torsion_puts_the_origin_in_every_soft_hull():
    b = random_grasps(40, seed=9, n_min=2, n_max=4, contact="soft", mu_range=(0.3, 0.8))
    idx = np.arange(b.count)
    free = WrenchLayout(edges=8, frame="x-aligned", unit_edges=False, torque_scale=0.01, torsion="free")  # fmt: skip
    none = WrenchLayout(edges=8, frame="x-aligned", unit_edges=False, torque_scale=0.01)
    assert (min_norm_distance(layout_wrenches(b, idx, free)) < 1e-7).all()
    assert (min_norm_distance(layout_wrenches(b, idx, none)) > 1e-4).any()


def test_the_free_torsion_columns_by_hand():
    b = random_grasps(5, seed=9, n_min=2, n_max=2, contact="soft", mu_range=(0.3, 0.8))
    W = layout_wrenches(b, np.arange(b.count), WrenchLayout(edges=8, torque_scale=0.01, torsion="free"))  # fmt: skip
    _, N = b.stacked(np.arange(b.count))
    c = np.pi * 0.005**2 * b.mu * 0.01
    expect = np.concatenate([np.zeros_like(N), c[:, None, None] * N], axis=-1)  # (M, 2, 6)
    # per contact +c n then -c n, after the edges
    assert np.allclose(W[:, -4::2], expect) and np.allclose(W[:, -3::2], -expect)
