"""The one input policy (dualgrasp.geometry.checks): every entry point gives one answer, with
one message, to a NaN, a zero normal and a normal of the wrong length."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dualgrasp import closure
from dualgrasp.config import UNIT_NORMAL_TOL
from dualgrasp.dual import construction as dual
from dualgrasp.errors import ContactError
from dualgrasp.geometry import checks
from dualgrasp.geometry.contacts import ContactPairs
from dualgrasp.grasps.model import GraspBatch

TH = math.radians(20)
P1, P2, N2 = [[0.0, 5.0]], [[2.0, 5.0]], [[-1.0, 0.0]]

#: The planar pair computations that take arrays (normals must be unit vectors).
ARRAY_APIS = {
    "dual_test": lambda n1: dual.dual_test(P1, n1, P2, N2, TH),
    "dual_verdicts": lambda n1: dual.dual_verdicts(P1, n1, P2, N2, TH),
    "dual_projective": lambda n1: dual.dual_projective(P1, n1, P2, N2, TH),
    "dual_projective_verdicts": lambda n1: dual.dual_projective_verdicts(P1, n1, P2, N2, TH),
    "nguyen_margins": lambda n1: closure.nguyen_margins(P1, n1, P2, N2, TH),
    "closed_form": lambda n1: closure.closed_form(P1, n1, P2, N2, TH, [1.0, 5.0], 1.0),
    "solve_pairs": lambda n1: closure.solve_pairs("lp", P1, n1, P2, N2, TH, [1.0, 5.0], 1.0),
}
#: Where the message names the base normal.
NAME = {"dual_test": "n_base", "dual_verdicts": "n_base", "dual_projective": "n_base", "dual_projective_verdicts": "n_base"}  # fmt: skip


@pytest.mark.parametrize("api", list(ARRAY_APIS))
@pytest.mark.parametrize(
    ("n1", "message"),
    [
        ([[math.nan, 0.0]], "{name}: row 0 has a non-finite number"),
        ([[math.inf, 0.0]], "{name}: row 0 has a non-finite number"),
        ([[0.0, 0.0]], "{name}: row 0 is a zero normal"),
        ([[2.0, 0.0]], "{name} must be unit vectors (inward normals); row 0 has length 2"),
        ([[1.0 + 3 * UNIT_NORMAL_TOL, 0.0]], "{name} must be unit vectors"),
    ],
)
def test_array_apis_refuse_bad_normals_with_one_message(api, n1, message):
    with pytest.raises(ContactError) as info:
        ARRAY_APIS[api](n1)
    assert message.format(name=NAME.get(api, "n1")) in str(info.value)


@pytest.mark.parametrize("api", list(ARRAY_APIS))
def test_array_apis_accept_normals_within_the_tolerance(api):
    # within UNIT_NORMAL_TOL of unit length a normal is used as given
    ARRAY_APIS[api]([[1.0 + 0.5 * UNIT_NORMAL_TOL, 0.0]])
    ARRAY_APIS[api]([[math.sqrt(0.5), math.sqrt(0.5)]])


def test_a_nan_normal_no_longer_passes_the_dual_test_as_ok():
    # issue 24: dual_test checked nothing (status "ok", verdict False on a NaN normal)
    with pytest.raises(ContactError, match="non-finite"):
        dual.dual_test(P1, [[math.nan, 0.0]], P2, N2, TH)
    with pytest.raises(ContactError, match="p_other: row 1 has a non-finite number"):
        dual.dual_verdicts(P1 * 2, [[1.0, 0.0]] * 2, [[2.0, 5.0], [math.nan, 1.0]], N2 * 2, TH)


def test_files_and_lists_normalise_and_refuse_the_same_way():
    cp = ContactPairs.from_arrays(P1, [[3.0, 4.0]], P2, [[-2.0, 0.0]])
    assert np.allclose(cp.n1, [[0.6, 0.8]]) and np.allclose(cp.n2, [[-1.0, 0.0]])
    b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[3.0, 4.0], [-1.0, 0.0]]], mu=0.3)
    assert np.allclose(b.normals[0], [0.6, 0.8]) and "non-unit normals normalised" in " ".join(b.notes)  # fmt: skip
    for bad, msg in (([math.nan, 0.0], "has a non-finite number"), ([0.0, 0.0], "is a zero normal")):  # fmt: skip
        with pytest.raises(ContactError, match=f"n1: pair 0 {msg}"):
            ContactPairs.from_arrays(P1, [bad], P2, N2)
        with pytest.raises(ContactError, match=f"grasp 0 normals: contact 0 {msg}"):
            GraspBatch.from_lists([[[0, 0], [1, 0]]], [[bad, [-1.0, 0.0]]], mu=0.3)


def test_normalised_keeps_the_direction_of_huge_and_tiny_normals():
    n, changed = checks.normalised("n", [[3e200, 4e200], [3e-200, -4e-200], [0.0, 1.0]])
    assert np.allclose(n, [[0.6, 0.8], [0.6, -0.8], [0.0, 1.0]], rtol=0, atol=1e-15) and changed
    n, changed = checks.normalised("n", [[0.0, 1.0], [1.0, 0.0]])  # unit already
    assert not changed
    # 3-D rows, as the grasps' normals
    n, changed = checks.normalised("n", [[0.0, 0.0, 2.0]])
    assert n.tolist() == [[0.0, 0.0, 1.0]] and changed


def test_finite_counts_rows_of_any_shape():
    a = np.zeros((2, 3, 2))
    a[1, 2, 0] = np.nan  # row 5 of the (6, 2) rows
    with pytest.raises(ContactError, match="p: row 5 has a non-finite number"):
        checks.finite("p", a)
    assert checks.finite("p", np.empty((0, 2))).shape == (0, 2)
