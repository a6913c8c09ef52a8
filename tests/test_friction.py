"""One friction value (dualgrasp.friction.Friction): accepted wherever a half-angle is, and used
as given, with the same numbers as the half-angle or mu it stands for."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import dualgrasp
from dualgrasp.compare.grasps import crosscheck_grasps
from dualgrasp.dual import gsi
from dualgrasp.errors import InputError
from dualgrasp.friction import Friction
from dualgrasp.geometry.shapes import builtin
from dualgrasp.grasps.cases import random_grasps


def test_each_constructor_keeps_its_value_and_derives_the_others():
    f = Friction.from_deg(30.0)
    assert f.deg == 30.0 and f.theta == math.radians(30.0) and f.mu == math.tan(math.radians(30.0))
    g = Friction.from_mu(0.5)
    assert g.mu == 0.5 and g.theta == math.atan(0.5) and g.deg == math.degrees(math.atan(0.5))
    h = Friction.from_rad(0.25)
    assert h.theta == 0.25 and h.deg == math.degrees(0.25)
    assert Friction.from_deg(0).mu == 0.0  # frictionless
    assert Friction.of(g) is g and Friction.of(30.0) == f  # a half-angle, or a Friction as it is


@pytest.mark.parametrize(
    "make, value, message",
    [
        (Friction.from_deg, 90.0, "half-angle must be in [0, 90) degrees"),
        (Friction.from_deg, -1.0, "half-angle must be in [0, 90) degrees"),
        (Friction.from_deg, float("nan"), "half-angle must be in [0, 90) degrees, got nan"),
        (
            Friction.from_rad,
            math.pi / 2,
            "theta is the friction half-angle in radians and must lie in [0, pi/2)",
        ),
        (Friction.from_mu, -0.1, "mu must be a finite number >= 0"),
        (Friction.from_mu, float("inf"), "mu must be a finite number >= 0"),
        (Friction.from_mu, "lots", "mu must be a number"),
        (Friction.from_mu, True, "mu must be a number"),
    ],
)
def test_bad_friction_is_refused_with_its_name(make, value, message):
    with pytest.raises(InputError, match=re.escape(message)):
        make(value)


def test_the_pair_cross_check_gives_the_same_answers_for_degrees_and_friction():
    a = dualgrasp.crosscheck("comb", 30.0, samples=24, methods="dual,closed_form,lp", epsilon=False)
    b = dualgrasp.crosscheck("comb", Friction.from_deg(30.0), samples=24, methods="dual,closed_form,lp", epsilon=False)  # fmt: skip
    for name in a.methods:
        assert np.array_equal(a.methods[name].verdict, b.methods[name].verdict)
    assert np.array_equal(np.asarray(a.margin_rad), np.asarray(b.margin_rad), equal_nan=True)


def test_the_grasp_cross_check_uses_mu_as_given():
    batch = random_grasps(40, seed=3)
    a = crosscheck_grasps(batch.with_mu(0.5), methods="socp,hull")
    b = crosscheck_grasps(batch, Friction.from_mu(0.5), methods="socp,hull")
    for name in a.methods:
        assert np.array_equal(a.methods[name].verdict, b.methods[name].verdict)
        assert np.array_equal(a.methods[name].value, b.methods[name].value, equal_nan=True)
    # as degrees, mu comes back as tan(radians(degrees(atan(0.5)))): not always 0.5 exactly
    assert math.tan(math.radians(Friction.from_mu(0.5).deg)) == pytest.approx(0.5, abs=1e-15)


def test_the_gsi_takes_a_friction_for_its_half_angle():
    c = gsi.gsi_curve(builtin("paper-quadrangle"), Friction.from_deg(30.0))
    assert round(c.optimal_gsi, 4) == 0.1354  # the paper's example, as with 30.0
