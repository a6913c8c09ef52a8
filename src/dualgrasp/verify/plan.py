"""The plan of the campaign's bulk: the units a seed draws (random shapes and members of the
closed-form families), quick, full, or the fault probe's few, always the same for a seed."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dualgrasp.geometry.families import (
    CLOSED_FORM_FAMILIES,
    FAMILIES,
    _random_angle,
    random_family_member,
    random_shape,
)
from dualgrasp.geometry.shapes import Shape

__all__ = ["Unit", "plan_units"]


@dataclass(frozen=True, eq=False)
class Unit:
    """One step of the bulk campaign.

    ``kind`` is ``"shape"`` (every pair of a random shape through the fast methods, a
    subset through the solvers) or ``"family"`` (a random member of a closed-form family,
    checked against its hand formula).
    """

    name: str
    kind: str
    family: str
    shape: Shape
    half_angle_deg: float
    mode: str
    samples: int
    solver_pairs: int = 0
    cvxpy_pairs: int = 0
    gsi_pairs: int = 0
    params: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, with the shape as a JSON shape (a reproducer)."""
        return {
            "name": self.name,
            "kind": self.kind,
            "family": self.family,
            "shape": self.shape.to_dict(),
            "half_angle_deg": self.half_angle_deg,
            "mode": self.mode,
            "samples": self.samples,
            "solver_pairs": self.solver_pairs,
            "cvxpy_pairs": self.cvxpy_pairs,
            "gsi_pairs": self.gsi_pairs,
            "params": dict(self.params),
        }

    @property
    def weight(self) -> int:
        """Work estimate in pairs (for the progress bar)."""
        return self.samples * (self.samples - 1) + 20 * self.solver_pairs + 500 * self.cvxpy_pairs


@dataclass(frozen=True)
class _Size:
    """How big a campaign is: random shapes, family members, contacts per shape (inclusive
    range), pairs per shape for the solvers, and every how many shapes how many go through
    cvxpy."""

    shapes: int
    members: int
    samples: tuple[int, int]
    solver_pairs: int
    cvxpy_every: int
    cvxpy_pairs: int


_QUICK = _Size(22, 10, (190, 320), 2000, 6, 12)
_FULL = _Size(150, 60, (300, 650), 6000, 5, 30)
#: The probe's shapes: (family, half-angle, mode), 120 contacts each, no solvers.
_PROBE = (
    ("convex", 35.0, "any"), ("star", 60.0, "squeeze"), ("ellipse", 10.0, "any"),
    ("comb", 45.0, "any"), ("superellipse", 80.0, "any"), ("spline", 2.0, "spread"),
)  # fmt: skip


def plan_units(seed: int, *, quick: bool, probe: bool = False) -> list[Unit]:
    """The deterministic list of bulk units for a seed (or the fault probe's few units).

    Quick: 22 random shapes of 190 to 320 contacts and 10 family members (about 2.2e6
    pairs); full: 150 random shapes of 300 to 650 contacts and 60 family members (about
    5.2e7 pairs). The probe: 6 random shapes of 120 contacts, no solvers.

    Examples
    --------
    >>> [u.name for u in plan_units(0, quick=True)][:2]
    ['u000-convex', 'u001-star']
    >>> [u.name for u in plan_units(0, quick=True)] == [u.name for u in plan_units(0, quick=True)]
    True
    """
    rng = np.random.default_rng([seed, 1 if probe else 0, 1 if quick else 0])
    if probe:
        return _probe_units(rng)
    size = _QUICK if quick else _FULL
    # One generator, drawn in this order: the random shapes, then the family members.
    shape_units = _shape_units(rng, size)
    return shape_units + _family_units(rng, size)


def _probe_units(rng: np.random.Generator) -> list[Unit]:
    units = []
    for k, (fam, ang, mode) in enumerate(_PROBE):
        shape = random_shape(rng, fam, f"probe{k}-{fam}")
        units.append(Unit(f"probe{k}-{fam}", "shape", fam, shape, ang, mode, 120, gsi_pairs=4000))  # fmt: skip
    return units


def _shape_units(rng: np.random.Generator, size: _Size) -> list[Unit]:
    lo, hi = size.samples
    units = []
    for k in range(size.shapes):
        fam = FAMILIES[k % len(FAMILIES)]
        name = f"u{k:03d}-{fam}"
        shape = random_shape(rng, fam, name)
        if k == 0:
            angle = 0.5  # the extremes always run
        elif k == 1:
            angle = 80.0
        else:
            angle = _random_angle(rng)
        mode = str(rng.choice(["any", "any", "any", "squeeze", "squeeze", "spread"]))
        samples = int(rng.integers(lo, hi + 1))
        cv = size.cvxpy_pairs if k % size.cvxpy_every == 0 else 0
        units.append(Unit(name, "shape", fam, shape, angle, mode, samples, size.solver_pairs, cv, 20000))  # fmt: skip
    return units


def _family_units(rng: np.random.Generator, size: _Size) -> list[Unit]:
    lo, hi = size.samples
    units = []
    for k in range(size.members):
        kind = CLOSED_FORM_FAMILIES[k % len(CLOSED_FORM_FAMILIES)]
        name = f"f{k:03d}-{kind}"
        angle = _random_angle(rng)
        mode = str(rng.choice(["any", "squeeze", "spread"]))
        shape, params = random_family_member(rng, kind, name)
        samples = int(rng.integers(lo, hi + 1))
        units.append(Unit(name, "family", kind, shape, angle, mode, samples, params=params))
    return units
