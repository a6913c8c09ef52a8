"""Audits of users' n-contact code: each flawed example is diagnosed with its own pattern."""

from __future__ import annotations

import numpy as np
import pytest

from dualgrasp.diagnosis.grasps import diagnose_grasp_function
from dualgrasp.grasps.cases import random_grasps
from dualgrasp.grasps.solve import program_verdicts
from dualgrasp.methods.grasp_external import (
    as_grasp_function,
    call_grasp_function,
    load_grasp_function,
)


def _diagnose(spec, contact, probes=400):
    batch = random_grasps(20, seed=99, contact=contact)
    return diagnose_grasp_function(load_grasp_function(spec), batch, probes=probes)


@pytest.mark.slow  # timed out of the default tier (test_gate runs pyramid_k there)
def test_pyramid_k_example_is_diagnosed_with_k_4():
    d = _diagnose("examples.flawed.pyramid_k:force_closure", "hard")
    assert d.pattern == "pyramid-k" and d.k == 4 and d.pyramid == "inscribed"
    assert (
        d.agreement["pyramid-4-inscribed"]
        > d.agreement["pyramid-8-inscribed"]
        > d.agreement["exact"] - 1e-12
    )


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_soft_as_hard_example():
    d = _diagnose("examples.flawed.soft_as_hard:force_closure", "soft", probes=200)
    assert d.pattern == "soft-as-hard" and d.disagree_with_exact > 0


@pytest.mark.acceptance  # the release tier: .ci/run within 15 minutes
def test_hard_as_soft_and_torque_blind_examples():
    assert (
        _diagnose("examples.flawed.hard_as_soft:force_closure", "hard", probes=200).pattern
        == "hard-as-soft"
    )
    assert (
        _diagnose("examples.flawed.torque_blind:force_closure", "hard", probes=200).pattern
        == "torque-blind"
    )


def test_a_correct_function_agrees():
    # Our own SOCP behind the external interface: must be 'agrees', never a pattern.
    from dualgrasp.grasps.model import GraspBatch

    def exact(points, normals, mu):
        b = GraspBatch.from_lists([points], [normals], mu)
        return bool(program_verdicts("socp", b)[0][0] == 1)

    d = diagnose_grasp_function(as_grasp_function(exact), random_grasps(20, seed=5), probes=200)
    assert d.pattern == "agrees" and d.disagree_with_exact == 0


def test_external_calls_vectorised_metric_and_errors():
    b = random_grasps(30, seed=8, n_min=2, n_max=3)

    def vec(points, normals, mu):  # (M, n, d): metric = n - 2.5
        return np.full(len(points), points.shape[1] - 2.5)

    from dualgrasp.methods.grasp_external import GraspFunction

    v, _, err = call_grasp_function(GraspFunction(vec, "vec", kind="metric", vectorized=True), b)
    assert np.array_equal(v, (b.sizes == 3).astype(np.int8)) and err == 0

    def boom(points, normals, mu):
        raise RuntimeError("bug")

    v, _, err = call_grasp_function(as_grasp_function(boom), b)
    assert (v == -1).all() and err == 30
