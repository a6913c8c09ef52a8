"""Friction laws of common bugs: the cone a flawed test really uses, as a function of μ.

One table for both stacks, so that a pattern means the same thing for two contacts and for
n: the pair diagnosis predicts a method's verdicts from the pair's chord angles at the
law's per-contact margin (:mod:`dualgrasp.diagnosis.patterns`), and the n-contact diagnosis
runs the exact-cone SOCP at the law's friction coefficient μ' = tan θ'
(:mod:`dualgrasp.diagnosis.grasps`). docs/method.md#audited-code derives each law.

``missing-atan``
    μ used as the half-angle: the test compares the angle between force and normal with μ
    itself (θ' = μ, radians), where ``atan(μ)`` belongs. Written as ``|f_t| < tan(μ) f_n``
    the same slip gives the same cone for μ < π/2 and a reversed test above (variant
    ``tan(mu) as the coefficient``).
``mu-not-squared``
    the cone as a quadratic, ``f_t² < μ f_n²``, with μ not squared: θ' = atan(√μ) (wider for
    μ < 1, narrower for μ > 1, exact at μ = 1).
``half-angle-as-full``
    atan(μ) taken as the cone's full opening angle: edges at ±atan(μ)/2, θ' = atan(μ)/2.

Examples
--------
>>> law = LAWS[0]
>>> law.pattern, round(float(law.half_angle(np.array([0.5]))[0]), 4)
('missing-atan', 0.5)
>>> [round(float(x), 4) for x in law_named("mu-not-squared").mu(np.array([0.25, 1.0, 4.0]))]
[0.5, 1.0, 2.0]
>>> float(law_named("half-angle-as-full").contact_margin(np.array([0.2]), np.array([1.0]))[0]) > 0
True
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["FrictionLaw", "LAWS", "law_named", "FRICTION_PATTERNS"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FrictionLaw:
    """A flawed test's cone: its half-angle θ'(μ), and how one contact's margin is read.

    Attributes
    ----------
    pattern, variant : str, str or None
        The pattern's name (and the form of it, when it has several).
    formula : str
        θ'(μ) in words, for the documentation and the diagnosis.
    theta : callable
        μ (array) to θ' (array, radians).
    reversed_above : bool
        The ``tan(μ)`` form: for μ mod π in [π/2, π) the test ``|f_t| < tan(μ) f_n``
        accepts the forces *more* than μ mod π from the normal.
    """

    pattern: str
    variant: str | None
    formula: str
    theta: Callable[[FloatArray], FloatArray]
    reversed_above: bool = False

    def half_angle(self, mu: FloatArray) -> FloatArray:
        """θ'(μ) in radians (for the ``tan(μ)`` form: μ mod π)."""
        t = np.asarray(self.theta(np.asarray(mu, dtype=np.float64)), dtype=np.float64)
        return np.mod(t, math.pi) if self.reversed_above else t

    def contact_margin(self, angle: FloatArray, mu: FloatArray) -> FloatArray:
        """One contact's margin: positive where the flawed test accepts a force ``angle``
        radians from the normal (θ' - angle, or angle - θ' where the test is reversed)."""
        t = self.half_angle(mu)
        m = t - angle
        if self.reversed_above:
            m = np.where(t < math.pi / 2, m, -m)
        return m

    def mu(self, mu: FloatArray) -> FloatArray:
        """μ' = tan θ'(μ) where the flawed cone is a cone (θ' < π/2), NaN elsewhere."""
        t = self.half_angle(mu)
        with np.errstate(invalid="ignore"):
            ok = (t >= 0) & (t < math.pi / 2 - 1e-9)
        return np.where(ok, np.tan(np.where(ok, t, 0.0)), np.nan)


#: Every law, in the order of preference when two predict the same verdicts.
LAWS: tuple[FrictionLaw, ...] = (
    FrictionLaw("missing-atan", "angle compared with mu", "θ' = μ", lambda mu: mu),
    FrictionLaw(
        "missing-atan",
        "tan(mu) as the coefficient",
        "θ' = μ mod π, test reversed from π/2",
        lambda mu: mu,
        reversed_above=True,
    ),
    FrictionLaw("mu-not-squared", None, "θ' = atan(√μ)", lambda mu: np.arctan(np.sqrt(mu))),
    FrictionLaw("half-angle-as-full", None, "θ' = atan(μ) / 2", lambda mu: 0.5 * np.arctan(mu)),
)
#: The patterns of :data:`LAWS`, once each.
FRICTION_PATTERNS: tuple[str, ...] = tuple(dict.fromkeys(law.pattern for law in LAWS))


def law_named(pattern: str, variant: str | None = None) -> FrictionLaw:
    """The first law of ``pattern`` (and ``variant``, when given)."""
    for law in LAWS:
        if law.pattern == pattern and (variant is None or law.variant == variant):
            return law
    raise KeyError(pattern)
