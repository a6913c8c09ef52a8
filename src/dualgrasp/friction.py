"""One friction value: the cone's half-angle and the coefficient mu = tan(half-angle), together.

The API takes friction in the unit each method's literature uses: the planar methods a
half-angle in degrees (``half_angle_deg``), the pair-level functions radians (``theta``), the
n-contact oracles mu. A :class:`Friction` is accepted wherever ``half_angle_deg`` is, and keeps
the value it was given exactly: ``Friction.from_mu(0.5)`` gives the n-contact oracles mu = 0.5
itself (not the tangent of a half-angle in degrees rounded back), ``Friction.from_deg(30)`` the
planar methods radians(30), as a number does.

Examples
--------
>>> f = Friction.from_mu(0.5)
>>> f.mu, round(f.deg, 6)
(0.5, 26.565051)
>>> g = Friction.from_deg(30.0)
>>> g.theta == math.radians(30.0), round(g.mu, 12)
(True, 0.57735026919)
>>> Friction.from_mu(-1)
Traceback (most recent call last):
...
dualgrasp.errors.InputError: mu must be a finite number >= 0, got -1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from dualgrasp.errors import InputError

__all__ = ["Friction", "check_half_angle_deg", "check_theta"]


@dataclass(frozen=True)
class Friction:
    """A friction cone's half-angle in degrees (``deg``) and radians (``theta``) and its ``mu``.

    Build one with :meth:`from_deg`, :meth:`from_rad` or :meth:`from_mu`: the value given is
    kept exactly and the other two are computed from it once.
    """

    deg: float
    theta: float
    mu: float

    @classmethod
    def of(cls, value: Any) -> Friction:
        """``value`` itself if it is a Friction, else :meth:`from_deg` of it (a half-angle)."""
        return value if isinstance(value, Friction) else cls.from_deg(value)

    @classmethod
    def from_deg(cls, half_angle_deg: Any) -> Friction:
        """From a half-angle in degrees, in [0, 90) (:func:`check_half_angle_deg`)."""
        deg = check_half_angle_deg(half_angle_deg)
        theta = math.radians(deg)
        return cls(deg, theta, math.tan(theta))

    @classmethod
    def from_rad(cls, theta: Any) -> Friction:
        """From a half-angle in radians, in [0, pi/2) (:func:`check_theta`)."""
        th = check_theta(theta)
        return cls(math.degrees(th), th, math.tan(th))

    @classmethod
    def from_mu(cls, mu: Any) -> Friction:
        """From the friction coefficient mu >= 0."""
        m = _number(mu, "mu")
        if m < 0.0:
            raise InputError(f"mu must be a finite number >= 0, got {m!r}")
        theta = math.atan(m)
        return cls(math.degrees(theta), theta, m)


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool):
        raise InputError(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise InputError(f"{name} must be a finite number >= 0, got {x!r}")
    return x


def check_half_angle_deg(value: Any, name: str = "half-angle") -> float:
    """The friction-cone half-angle in degrees, as a float in [0, 90); 0 is frictionless.

    A :class:`dualgrasp.friction.Friction` gives its half-angle in degrees.
    """
    if isinstance(value, Friction):
        return value.deg
    try:
        deg = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be in [0, 90) degrees, got {value!r}") from None
    if not (math.isfinite(deg) and 0.0 <= deg < 90.0):
        raise InputError(f"{name} must be in [0, 90) degrees, got {value!r}")
    return deg


def check_theta(theta: Any) -> float:
    """The friction half-angle theta in radians, as a float in [0, pi/2).

    theta = 0 is accepted: its pairs are reported degenerate, not rejected.

    Examples
    --------
    >>> check_theta(0.5)
    0.5
    >>> check_theta(2.0)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: theta is the friction half-angle in radians and must lie in [0, pi/2), got 2.0
    """
    shape = getattr(theta, "shape", None)
    if isinstance(theta, list | tuple):
        shape = (len(theta),)
    if shape:  # () is a scalar array
        raise InputError(f"theta must be a scalar half-angle in radians, got shape {tuple(shape)}")
    try:
        value = float(theta)
    except (TypeError, ValueError):
        raise InputError("theta must be a number (half-angle in radians)") from None
    if not (math.isfinite(value) and 0.0 <= value < math.pi / 2):
        raise InputError(
            f"theta is the friction half-angle in radians and must lie in [0, pi/2), got {value!r}"
        )
    return value
