"""The campaign's results and the tally they are added up in.

:class:`Check` (one expected value or invariant), :class:`RunSummary` (one cross-check run),
:class:`ProbeOutcome` (the fault probe run once), :class:`FaultOutcome` (the probe under one
fault) and :class:`CampaignResult` (the whole campaign, the JSON document of
``dualgrasp verify --json``); ``_Tally`` collects runs and checks as the campaign goes.

Examples
--------
>>> t = _Tally()
>>> t.check("expected:demo:x", "expected:demo", True, "x = 1").to_dict()["passed"]
True
>>> t.unexplained, len(t.checks)
(0, 1)
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dualgrasp.errors import DualGraspError
from dualgrasp.geometry.shapes import Shape

__all__ = [
    "Check",
    "RunSummary",
    "ProbeOutcome",
    "FaultOutcome",
    "CampaignResult",
    "EXAMPLES",
]

log = logging.getLogger(__name__)

#: Disagreement examples kept per run with unexplained pairs (the reproducer).
EXAMPLES = 5


@dataclass(frozen=True)
class Check:
    """One expected value (or invariant) checked.

    Attributes
    ----------
    name : str
        ``<group>:<what>``, e.g. ``expected:paper-section5:gsi@60:optimal_gsi``.
    group : str
        What a fault report names: ``expected:<case>``, ``family:<kind>``,
        ``gsi-vs-closed-form``, ``crash``.
    passed : bool or None
        None: skipped (``detail`` says why).
    detail : str
    """

    name: str
    group: str
    passed: bool | None
    detail: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "name": self.name,
            "group": self.group,
            "passed": self.passed,
            "detail": self.detail,
        }


@dataclass(frozen=True)
class RunSummary:
    """One cross-check run (all pairs of a sampled shape, or an explicit pair list)."""

    name: str
    shape: str
    family: str
    half_angle_deg: float
    mode: str
    pairs: int
    methods: tuple[str, ...]
    causes: dict[str, int]
    unexplained: int
    seconds: float
    counted: bool = True
    examples: tuple[dict[str, Any], ...] = ()
    reproducer: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (only the causes that occur)."""
        d: dict[str, Any] = {
            "name": self.name,
            "shape": self.shape,
            "family": self.family,
            "half_angle_deg": self.half_angle_deg,
            "mode": self.mode,
            "pairs": self.pairs,
            "methods": list(self.methods),
            "causes": {k: v for k, v in self.causes.items() if v},
            "unexplained": self.unexplained,
            "seconds": round(self.seconds, 4),
        }
        if self.examples:
            d["examples"] = list(self.examples)
        if self.reproducer is not None:
            d["reproducer"] = self.reproducer
        return d


@dataclass(frozen=True)
class ProbeOutcome:
    """The probe (every case, a few random shapes, fast methods) run once."""

    pairs: int
    unexplained: int
    failed: tuple[Check, ...]
    crosscheck_runs_flagged: int
    seconds: float

    @property
    def flagged(self) -> bool:
        """Something fired: unexplained pairs or a failed check."""
        return self.unexplained > 0 or bool(self.failed)

    def groups(self) -> list[str]:
        """The checks that fired, by group (``crosscheck`` for unexplained disagreements)."""
        out = ["crosscheck"] if self.unexplained else []
        for c in self.failed:
            if c.group not in out:
                out.append(c.group)
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "pairs": self.pairs,
            "unexplained": self.unexplained,
            "failed_checks": len(self.failed),
            "fired": self.groups(),
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class FaultOutcome:
    """What the probe saw with one fault injected."""

    name: str
    description: str
    caught: bool
    caught_by: tuple[str, ...]
    unexplained: int
    failed_checks: int
    seconds: float
    first_failures: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """``{name, caught, caught_by, ...}`` as in ``dualgrasp verify --json``."""
        return {
            "name": self.name,
            "caught": self.caught,
            "caught_by": list(self.caught_by),
            "description": self.description,
            "unexplained": self.unexplained,
            "failed_checks": self.failed_checks,
            "first_failures": list(self.first_failures),
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class CampaignResult:
    """The whole campaign.

    Attributes
    ----------
    pairs : int
        Distinct pairs cross-checked (sampled subsets re-checked by the solvers are not
        counted again; see ``pair_checks``).
    pair_checks : int
        Pairs summed over every cross-check run.
    methods : dict
        Pairs each method saw.
    causes : dict
        Disagreements per cause, summed over every run.
    unexplained : int
    checks : tuple of Check
        Every expected value and invariant checked (unfaulted).
    faults, equivalent : tuple of FaultOutcome
        The catalogue (each must be caught) and the equivalent mutants (none may be).
    control : ProbeOutcome
        The unfaulted probe: it must flag nothing, so each catch is the fault's doing.
    runs : tuple of RunSummary
    """

    seed: int
    quick: bool
    budget_s: float | None
    budget_hit: bool
    units_planned: int
    units_run: int
    pairs: int
    pair_checks: int
    methods: dict[str, int]
    causes: dict[str, int]
    unexplained: int
    checks: tuple[Check, ...]
    faults: tuple[FaultOutcome, ...]
    equivalent: tuple[FaultOutcome, ...]
    control: ProbeOutcome | None
    runs: tuple[RunSummary, ...]
    cases: tuple[dict[str, Any], ...]
    gsi_available: bool
    seconds: float
    phase_seconds: dict[str, float] = field(default_factory=dict)

    @property
    def failed_checks(self) -> list[Check]:
        """Expected values that did not hold."""
        return [c for c in self.checks if c.passed is False]

    @property
    def skipped_checks(self) -> list[Check]:
        """Checks that could not run (with the reason)."""
        return [c for c in self.checks if c.passed is None]

    @property
    def faults_caught(self) -> int:
        """Faults of the catalogue that were flagged."""
        return sum(f.caught for f in self.faults)

    @property
    def ok(self) -> bool:
        """0 unexplained, every expected value holds, every fault caught, no false alarm."""
        control_ok = self.control is None or not self.control.flagged
        return (
            self.unexplained == 0
            and not self.failed_checks
            and all(f.caught for f in self.faults)
            and not any(f.caught for f in self.equivalent)
            and control_ok
        )

    def to_dict(self, *, runs: bool = True) -> dict[str, Any]:
        """The JSON document of ``dualgrasp verify --json``."""
        d: dict[str, Any] = {
            "ok": self.ok,
            "seed": self.seed,
            "quick": self.quick,
            "budget_s": self.budget_s,
            "budget_hit": self.budget_hit,
            "units": {"planned": self.units_planned, "run": self.units_run},
            "pairs": self.pairs,
            "pair_checks": self.pair_checks,
            "methods": dict(self.methods),
            "causes": dict(self.causes),
            "unexplained": self.unexplained,
            "checks": {
                "total": len(self.checks),
                "passed": sum(c.passed is True for c in self.checks),
                "failed": len(self.failed_checks),
                "skipped": len(self.skipped_checks),
                "failures": [c.to_dict() for c in self.failed_checks],
                "skipped_reasons": sorted({c.detail for c in self.skipped_checks}),
            },
            "faults": [f.to_dict() for f in self.faults],
            "faults_caught": self.faults_caught,
            "equivalent_faults": [f.to_dict() for f in self.equivalent],
            "control": None if self.control is None else self.control.to_dict(),
            "cases": list(self.cases),
            "gsi_available": self.gsi_available,
            "seconds": round(self.seconds, 3),
            "phase_seconds": {k: round(v, 3) for k, v in self.phase_seconds.items()},
        }
        if runs:
            d["runs"] = [r.to_dict() for r in self.runs]
        return d


# ======================================================================================
# The tally: what every run and check adds up to
# ======================================================================================


class _Tally:
    """What every run and check adds up to: pairs, pairs per method, causes, the runs and
    the checks (in the order they were made)."""

    def __init__(self) -> None:
        self.pairs = 0
        self.pair_checks = 0
        self.methods: dict[str, int] = {}
        self.causes: dict[str, int] = {}
        self.runs: list[RunSummary] = []
        self.checks: list[Check] = []

    @property
    def unexplained(self) -> int:
        return sum(r.unexplained for r in self.runs)

    def add_run(self, cc: Any, *, name: str, family: str, counted: bool = True, shape: Shape | None = None) -> RunSummary:  # fmt: skip
        causes = cc.causes()
        examples: tuple[dict[str, Any], ...] = ()
        reproducer = None
        if cc.unexplained:
            examples = _unexplained_examples(cc)
            if shape is not None:
                reproducer = {
                    "shape": shape.to_dict(),
                    "half_angle_deg": cc.half_angle_deg,
                    "mode": cc.mode,
                    "samples": cc.samples,
                }
        r = RunSummary(
            name=name,
            shape=cc.shape,
            family=family,
            half_angle_deg=float(cc.half_angle_deg),
            mode=cc.mode,
            pairs=cc.pairs,
            methods=tuple(cc.methods),
            causes=causes,
            unexplained=cc.unexplained,
            seconds=float(sum(cc.seconds().values())),
            counted=counted,
            examples=examples,
            reproducer=reproducer,
        )
        self.runs.append(r)
        if counted:
            self.pairs += cc.pairs
        self.pair_checks += cc.pairs
        for m in cc.methods:
            self.methods[m] = self.methods.get(m, 0) + cc.pairs
        for k, v in causes.items():
            self.causes[k] = self.causes.get(k, 0) + v
        if cc.unexplained:
            log.debug("%s: %d unexplained disagreements", name, cc.unexplained)
        return r

    def add_summary(self, r: RunSummary) -> None:
        """A run summarised elsewhere (the control probe's random shapes), counted."""
        self.runs.append(r)
        self.pairs += r.pairs
        self.pair_checks += r.pairs
        for m in r.methods:
            self.methods[m] = self.methods.get(m, 0) + r.pairs
        for k, v in r.causes.items():
            self.causes[k] = self.causes.get(k, 0) + v

    def check(self, name: str, group: str, passed: bool | None, detail: str = "") -> Check:
        c = Check(name, group, None if passed is None else bool(passed), detail)
        self.checks.append(c)
        if c.passed is False:
            log.debug("check failed: %s (%s)", name, detail)
        return c


def _unexplained_examples(cc: Any, limit: int = EXAMPLES) -> tuple[dict[str, Any], ...]:
    """The first unexplained pairs: indices, arc lengths, every method's verdict, margins."""
    from dualgrasp.compare.crosscheck import CAUSES

    def num(x: float) -> float | None:
        return float(x) if math.isfinite(x) else None

    out = []
    for k in np.flatnonzero(cc.cause == CAUSES.index("unexplained"))[:limit].tolist():
        out.append({
            "pair": k,
            "i": int(cc.i[k]),
            "j": int(cc.j[k]),
            "s1": num(cc.s1[k]),
            "s2": num(cc.s2[k]),
            "verdicts": {m: int(mv.verdict[k]) for m, mv in cc.methods.items()},
            "margin_rad": num(cc.margin_rad[k]),
            "dual_margin_rad": num(cc.dual_margin_rad[k]),
        })  # fmt: skip
    return tuple(out)


def check_refusal(tally: Any, name: str, group: str, call: Any, error: type[Exception] | None, words: tuple[str, ...] = ()) -> None:  # fmt: skip
    """One probe of an input policy: ``call()`` must be accepted (``error`` None) or refused
    with a :class:`~dualgrasp.errors.DualGraspError` of class ``error`` whose message holds
    every one of ``words``. Any other exception escaping is a failure: it would reach the
    user as an internal error.

    Examples
    --------
    >>> from dualgrasp.errors import InputError
    >>> t = _Tally()
    >>> def refuse():
    ...     raise InputError("mu must be a number")
    >>> check_refusal(t, "mu", "inputs", refuse, InputError, ("mu must",))
    >>> check_refusal(t, "none", "inputs", lambda: None, InputError)
    >>> [c.passed for c in t.checks]
    [True, False]
    """
    try:
        call()
    except DualGraspError as exc:
        ok = error is not None and isinstance(exc, error) and all(w in str(exc) for w in words)
        want = "accepted" if error is None else f"{error.__name__} saying {' / '.join(words)}"
        tally.check(name, group, ok, f"{type(exc).__name__}: {exc} (want {want})")
    except Exception as exc:  # any other exception is the bug this finds
        tally.check(name, group, False, f"{type(exc).__name__} escaped: {exc}")
    else:
        tally.check(name, group, error is None, "accepted" + ("" if error is None else f" (want a {error.__name__})"))  # fmt: skip
