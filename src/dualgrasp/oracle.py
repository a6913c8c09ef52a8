"""The one oracle interface: what every way of deciding grasps declares about itself.

Every oracle (the paper's dual test, a closed form, a conic program on a solver backend, qhull,
a user's function behind an adapter) is an :class:`Oracle`. It declares, as cvxpy's solvers
do, what it can decide and for which grasps (:class:`Capabilities`), its cost tier, its
family and backend, whether it is installed, and how each of its native statuses reads in
the one neutral status set :data:`NEUTRAL_STATUSES`. The two batch interfaces build on it:
:class:`dualgrasp.methods.base.Method` evaluates planar contact pairs (the n = 2, d = 2
grasps, on the fast pair paths) and :class:`dualgrasp.grasps.base.GraspMethod` evaluates
batches of n-contact grasps in 2-D and 3-D. :mod:`dualgrasp.methods.registry` lists every
oracle in one registry; the cross-checkers, the classifier, the CLI and ``dualgrasp methods``
read these declarations and never branch on a name.

This module imports nothing but the standard library and :mod:`dualgrasp.config`, so that
every layer can declare oracles.

Examples
--------
>>> caps = Capabilities(decides=("force_closure",), dims=(2, 3), contacts=(2, None))
>>> caps.supports(dim=3, contacts=4), caps.supports(dim=3, contacts=1)
(True, False)
>>> caps.info()["contacts"]
{'min': 2, 'max': None}
"""

from __future__ import annotations

import importlib.util
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from dualgrasp.config import DEFAULT_GRASP_METHODS, DEFAULT_METHODS

__all__ = [
    "DECIDES",
    "CONTACT_MODELS",
    "CONES",
    "TIERS",
    "INPUTS",
    "NEUTRAL_STATUSES",
    "DEFAULTS",
    "Capabilities",
    "Oracle",
    "solver_neutral",
]

#: What an oracle can decide: force closure (in a mode, for pairs), the sign-blind
#: intersection of the pair's line with both double cones (the dual test: it cannot see which
#: way a finger pushes), and the Ferrari-Canny epsilon (a measure beside a verdict).
DECIDES: tuple[str, ...] = ("force_closure", "sign_blind", "epsilon")
#: Contact models: point contact with friction, soft finger (torsion), frictionless.
CONTACT_MODELS: tuple[str, ...] = ("hard", "soft", "frictionless")
#: What a verdict is about: the exact cones, or k-pyramids inside / around them.
CONES: tuple[str, ...] = ("exact", "inscribed", "circumscribed")
#: Cost tiers, cheapest first: vectorised numpy or compiled loops (millions a second), a
#: solver called directly (tens of thousands), a solver through cvxpy (hundreds), a user's
#: function (unknown).
TIERS: tuple[str, ...] = ("fast", "solver", "cvxpy", "external")
#: The batch an oracle's ``evaluate`` takes: planar contact pairs
#: (:class:`~dualgrasp.geometry.pairs.PairBatch`, the n = 2, d = 2 grasps of a shape's
#: samples) or n-contact grasps (:class:`~dualgrasp.grasps.model.GraspBatch`, which also
#: carries the mesh layer's jaw contacts: two soft contacts in 3-D).
INPUTS: tuple[str, ...] = ("pairs", "grasps")
#: The neutral statuses every native status maps to (``Oracle.neutral``):
#:
#: - ``ok``: a verdict (1 or 0) was given;
#: - ``undecided``: the oracle ran and its own rule gives no verdict (the literal dual test's
#:   unresolved origin, a user's function returning "undecided");
#: - ``ill_posed``: the input has no answer for this oracle (a contact on a corner, coincident
#:   contacts, a zero half-angle);
#: - ``failed``: the computation did not finish (a solver status other than Solved, a qhull
#:   error, a user's function that raised);
#: - ``not_applicable``: outside the oracle's domain by design (a closed form for n > 2).
NEUTRAL_STATUSES: tuple[str, ...] = ("ok", "undecided", "ill_posed", "failed", "not_applicable")

#: Per input, the built-in oracles run when the user names none (``config``'s lists).
DEFAULTS: Mapping[str, tuple[str, ...]] = MappingProxyType(
    {"pairs": DEFAULT_METHODS, "grasps": DEFAULT_GRASP_METHODS}
)


def solver_neutral(
    names: tuple[str, ...],
    *,
    decided: tuple[str, ...] = ("Solved",),
    ill_posed: tuple[str, ...] = ("Degenerate",),
    not_run: tuple[str, ...] = ("NotSolved",),
) -> dict[str, str]:
    """Neutral statuses of a solver oracle's status names.

    ``decided`` ones read ``ok``, ``ill_posed`` ones (never sent to the solver: the grasp
    has no answer) ``ill_posed``, ``not_run`` ones (the solver was not asked) ``undecided``,
    every other one ``failed``.

    Examples
    --------
    >>> solver_neutral(("Solved", "MaxIterations", "Degenerate"))
    {'Solved': 'ok', 'MaxIterations': 'failed', 'Degenerate': 'ill_posed'}
    """
    return {
        s: "ok"
        if s in decided
        else "ill_posed"
        if s in ill_posed
        else "undecided"
        if s in not_run
        else "failed"
        for s in names
    }


@dataclass(frozen=True)
class Capabilities:
    """What an oracle can decide, and for which grasps.

    Attributes
    ----------
    decides : tuple of str
        Subset of :data:`DECIDES`.
    dims : tuple of int
        Dimensions it accepts (2, 3).
    contacts : (int, int or None)
        Fewest and most contacts per grasp (None: any number).
    contact_models : tuple of str
        Subset of :data:`CONTACT_MODELS`.
    cones : tuple of str
        The cones its verdict is about (subset of :data:`CONES`).
    modes : tuple of str
        Finger-sign modes it decides (``any``, ``squeeze``, ``spread``; the n-contact oracles
        decide plain force closure, ``any``).
    """

    decides: tuple[str, ...]
    dims: tuple[int, ...] = (2,)
    contacts: tuple[int, int | None] = (2, 2)
    contact_models: tuple[str, ...] = ("hard",)
    cones: tuple[str, ...] = ("exact",)
    modes: tuple[str, ...] = ("any",)

    def __post_init__(self) -> None:
        # A declaration outside the vocabulary is a programming error in the oracle's class.
        for name, values, allowed in (
            ("decides", self.decides, DECIDES),
            ("contact_models", self.contact_models, CONTACT_MODELS),
            ("cones", self.cones, CONES),
        ):
            if not values or not set(values) <= set(allowed):
                raise ValueError(f"Capabilities.{name} {values!r} is not a subset of {allowed}")
        if not self.dims or not set(self.dims) <= {2, 3}:
            raise ValueError(f"Capabilities.dims {self.dims!r} must be a subset of (2, 3)")
        lo, hi = self.contacts
        if lo < 1 or (hi is not None and hi < lo):
            raise ValueError(f"Capabilities.contacts {self.contacts!r} is not a range")

    def supports(
        self,
        *,
        dim: int | None = None,
        contacts: int | None = None,
        contact_model: str | None = None,
    ) -> bool:
        """True when the grasps described (None: any) are within the declared domain."""
        lo, hi = self.contacts
        return (
            (dim is None or dim in self.dims)
            and (contacts is None or (contacts >= lo and (hi is None or contacts <= hi)))
            and (contact_model is None or contact_model in self.contact_models)
        )

    def info(self) -> dict[str, Any]:
        """The declaration, JSON-ready."""
        return {
            "decides": list(self.decides),
            "dims": list(self.dims),
            "contacts": {"min": self.contacts[0], "max": self.contacts[1]},
            "contact_models": list(self.contact_models),
            "cones": list(self.cones),
            "modes": list(self.modes),
        }


class Oracle:
    """The declarations every oracle carries; the batch interfaces add ``evaluate``.

    :class:`~dualgrasp.methods.base.Method` (planar pairs) and
    :class:`~dualgrasp.grasps.base.GraspMethod` (n-contact grasps) derive from it. Subclasses
    set these as class attributes, or in ``__init__`` for parametrised families.

    Attributes
    ----------
    name : str
        Unique among the oracles of its input (the JSON key, the ``--methods`` word).
    input : {"pairs", "grasps"}
        The batch its ``evaluate`` takes (:data:`INPUTS`).
    family : str
        Oracles of one family answer the same question by different means; ``(family,
        backend)`` (and the cone, for the n-contact programs) identifies a member: ``--solver``
        picks one that way, never by its name.
    backend : str or None
        The solver path (``direct``: Clarabel called directly; ``cvxpy``), None for none.
    tier : str
        One of :data:`TIERS`.
    capabilities : Capabilities
    status_labels : tuple of str
        The native status names its results' ``status_code`` indexes.
    neutral_statuses : mapping of str to str
        Native status -> neutral status (:data:`NEUTRAL_STATUSES`), one entry per native
        status (the registry's contract test holds every oracle to it).
    requires : tuple of str
        Python modules it needs beyond the core dependencies (:meth:`installed` checks them).
    builtin : bool
        Part of dualgrasp (a user's function behind an adapter is not).
    description : str
        One line for reports, ``--help`` and ``dualgrasp methods``.
    """

    name: str = ""
    input: str = "pairs"
    family: str = ""
    backend: str | None = None
    tier: str = "fast"
    status_labels: tuple[str, ...] = ("ok",)
    neutral_statuses: Mapping[str, str] = MappingProxyType({"ok": "ok"})
    requires: tuple[str, ...] = ()
    builtin: bool = True
    description: str = ""

    @property
    def capabilities(self) -> Capabilities:
        """What it decides and for which grasps (subclasses derive it from their declarations)."""
        return Capabilities(decides=("force_closure",))

    @property
    def default(self) -> bool:
        """Run when the user names no oracle (:data:`DEFAULTS`, from ``config``)."""
        return self.builtin and self.name in DEFAULTS.get(self.input, ())

    @property
    def key(self) -> tuple[str, str]:
        """``(input, name)``: what identifies an oracle in the one registry."""
        return (self.input, self.name)

    def neutral(self, status: str) -> str:
        """The neutral status (:data:`NEUTRAL_STATUSES`) of one of this oracle's native statuses."""
        try:
            return self.neutral_statuses[status]
        except KeyError:
            raise ValueError(f"{self.name}: {status!r} is not one of its statuses") from None

    def neutral_codes(self) -> tuple[int, ...]:
        """Per native status code, the index of its neutral status in :data:`NEUTRAL_STATUSES`."""
        return tuple(NEUTRAL_STATUSES.index(self.neutral(s)) for s in self.status_labels)

    def installed(self) -> bool:
        """True when every module of ``requires`` can be imported here."""
        return all(importlib.util.find_spec(m) is not None for m in self.requires)

    def oracle_info(self) -> dict[str, Any]:
        """Every declaration, JSON-ready: the same keys for every oracle."""
        return {
            "name": self.name,
            "input": self.input,
            "family": self.family or self.name,
            "backend": self.backend,
            "tier": self.tier,
            **self.capabilities.info(),
            "statuses": {s: self.neutral(s) for s in self.status_labels},
            "installed": self.installed(),
            "default": self.default,
            "builtin": self.builtin,
            "description": self.description,
        }
