"""dualgrasp in your own test suite: copy this file next to your tests and adapt it.

Installing dualgrasp registers its pytest plugin (entry point ``dualgrasp``): the fixtures
``dualgrasp_shape``, ``dualgrasp_crosscheck``, ``dualgrasp_assert_agree``,
``dualgrasp_assert_grasps_agree`` and the options ``--dualgrasp-samples``,
``--dualgrasp-mode``, ``--dualgrasp-strict``, ``--dualgrasp-solver``, ``--dualgrasp-allow``
are available without any conftest.py. Run it with::

    pytest test_my_grasps.py                       # as it is
    pytest -W error test_my_grasps.py              # every warning an error: it still passes
    pytest test_my_grasps.py --dualgrasp-samples 200   # denser sampling for the fixtures

Your own force-closure function joins as ``methods={"closed_form": None, "mine": f}``: any
pair where it disagrees with the closed form (a *finding*) fails the test, with the bug's
pattern named, unless ``allow=`` accepts that pattern as known behaviour.

The hypothesis tests need ``pip install hypothesis`` (dualgrasp's ``test`` extra).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

from dualgrasp.testing import (
    assert_methods_agree,
    combs,
    contact_pairs,
    convex_polygons,
    half_angles,
)

# A part of your own, as a JSON shape (a file path such as "parts/bracket.json" works too).
BRACKET = {
    "name": "bracket",
    "kind": "polygon",
    "vertices": [[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [0, 3]],
}

FAST = "dual,dual_projective,closed_form"  # no solver: millions of pairs per second


def my_force_closure(p1, n1, p2, n2, mu):
    """Your code under test: two-finger force closure (Nguyen), both finger orientations."""
    d = np.asarray(p2, dtype=float) - np.asarray(p1, dtype=float)

    def inside(n, f):  # f strictly inside the friction cone about the inward normal n
        return abs(f[0] * n[1] - f[1] * n[0]) < mu * (f[0] * n[0] + f[1] * n[1])

    return bool((inside(n1, d) and inside(n2, -d)) or (inside(n1, -d) and inside(n2, d)))


def my_squeeze_test(p1, n1, p2, n2, mu):
    """Code that only handles fingers squeezing, on purpose (a gripper that cannot spread)."""
    d = np.asarray(p2, dtype=float) - np.asarray(p1, dtype=float)
    along1, along2 = d @ n1, -d @ n2
    return bool(abs(d[0] * n1[1] - d[1] * n1[0]) < mu * along1 and abs(d[0] * n2[1] - d[1] * n2[0]) < mu * along2)  # fmt: skip


@pytest.mark.parametrize("angle", [10, 30, 60])
def test_convex_object_every_method_agrees(angle):
    # On a convex shape the dual test equals force closure: every method must agree on
    # every pair (strict), LP and SOCP solved by Clarabel included.
    assert_methods_agree("paper-quadrangle", angle, samples=50, strict=True)


def test_my_part_every_disagreement_is_explained(dualgrasp_shape):
    part = dualgrasp_shape(BRACKET)
    cc = assert_methods_agree(part, 30, samples=60)  # strict=False: explained causes pass
    # The bracket is not convex: the sign-blind dual test accepts pairs where one finger
    # would have to pull. The cross-checker explains them as "orientation".
    assert cc.causes()["orientation"] > 0
    assert cc.unexplained == 0


def test_my_force_closure_code_agrees_with_the_reference():
    # Audited on every sampled pair and on probe pairs: a sign-blind, closed-cone or
    # squeeze-only slip would fail here, the message naming it with three example pairs.
    cc = assert_methods_agree("comb", 30, samples=40, methods={"closed_form": None, "mine": my_force_closure})  # fmt: skip
    assert cc.findings()[0].verdict == "correct"


def test_known_behaviour_is_accepted_explicitly():
    # Squeeze-only on purpose: without allow= this test fails on the spread grasps it misses.
    with pytest.raises(AssertionError, match="squeeze-only"):
        assert_methods_agree("comb", 30, samples=30, methods={"closed_form": None, "sq": my_squeeze_test})  # fmt: skip
    assert_methods_agree("comb", 30, samples=30, methods={"closed_form": None, "sq": my_squeeze_test}, allow="squeeze-only")  # fmt: skip


def test_strict_mode_fails_on_the_comb_and_says_why():
    with pytest.raises(AssertionError, match="orientation"):
        assert_methods_agree("comb", 30, samples=40, strict=True)


@pytest.mark.dualgrasp(samples=40, mode="squeeze")
def test_fixtures_follow_the_marker(dualgrasp_crosscheck, dualgrasp_assert_agree):
    cc = dualgrasp_crosscheck("ellipse", 25)
    assert cc.pairs == 40 * 39 and cc.mode == "squeeze"
    dualgrasp_assert_agree("L-shape", 45)  # explained disagreements only


@settings(max_examples=20, deadline=None, derandomize=True)
@given(shape=convex_polygons(), angle=half_angles(1, 80))
def test_random_convex_polygons(shape, angle):
    assert_methods_agree(shape, angle, samples=30, methods=FAST)


@settings(max_examples=10, deadline=None, derandomize=True)
@given(shape=combs(), angle=half_angles(5, 75))
def test_random_combs_only_explained_disagreements(shape, angle):
    assert_methods_agree(shape, angle, samples=30, mode="squeeze", methods=FAST)


@settings(max_examples=20, deadline=None, derandomize=True)
@given(pairs=contact_pairs(max_size=30), angle=half_angles())
def test_random_contact_pairs_with_the_solvers(pairs, angle):
    assert_methods_agree(pairs, angle)  # explicit pairs: dual, closed form, LP and SOCP
