"""The gate: one rule for what fails a run, for two contacts and for n.

Two kinds of failure, one rule for both stacks (``dualgrasp check SHAPE``, ``check --grasps``,
:func:`dualgrasp.testing.assert_methods_agree`, its n-contact twin, the pytest plugin and the
reports all ask this module):

- a **checker failure**: the project's own oracles disagree outside the known causes
  (``unexplained`` disagreements among the built-in methods);
- a **finding**: an audited method (a user's function) disagrees with the reference oracle
  on a pair or grasp outside the boundary band, whatever the diagnosis names, or never
  decides anything it is asked; and an audited method that raised.

Either fails: exit status 1 on the command line, an ``AssertionError`` in the helpers. A
finding whose named patterns the user accepts (:class:`Allow`: ``--allow squeeze-only``,
``allow=["mine=squeeze-only"]``) is ``allowed`` and passes; an ``unexplained`` one never
is. :class:`Finding` is the verdict on one audited method, built from its diagnosis
(:meth:`dualgrasp.diagnosis.diagnose.Diagnosis.finding`,
:meth:`dualgrasp.diagnosis.grasps.GraspDiagnosis.finding`) and judged by :func:`judge`.

Examples
--------
>>> f = Finding("mine", "pairs", "squeeze-only", explained=1.0, disagreements=348, compared=9900)
>>> f.verdict, f.fails
('finding', True)
>>> print(f.headline())
mine: squeeze-only: explains 100.0% of its 348 disagreements with the reference
>>> [g.verdict for g in judge([f], Allow.parse("squeeze-only"))]
['allowed']
>>> problems([f])
['method mine: squeeze-only (explains 100.0% of 348 disagreements)']
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Any

from dualgrasp.diagnosis.describe import pct
from dualgrasp.errors import InputError, token

__all__ = ["Allow", "Finding", "allowable", "judge", "problems", "EXAMPLES"]

#: Example pairs (grasps) a failure message shows per audited method.
EXAMPLES = 3


def allowable() -> tuple[str, ...]:
    """Every pattern ``--allow`` accepts: the named patterns of both diagnoses (not
    ``unexplained``: a behaviour nobody has named is not a documented one)."""
    from dualgrasp.diagnosis.patterns import GRASP_PATTERNS, PATTERNS, SCORE_PATTERNS

    names = [
        p
        for p in (*PATTERNS, *GRASP_PATTERNS, *SCORE_PATTERNS)
        if p not in ("unexplained", "agrees")
    ]
    return tuple(dict.fromkeys(names))


@dataclass(frozen=True)
class Allow:
    """Patterns a user accepts as known, documented behaviour of their code.

    ``rules`` holds ``(method, pattern)``; method None means every audited method.

    Examples
    --------
    >>> a = Allow.parse(["squeeze-only", "mine=tolerance"])
    >>> a.accepts("other", ["squeeze-only"]), a.accepts("other", ["tolerance"])
    (True, False)
    >>> a.accepts("mine", ["squeeze-only", "tolerance"]), a.to_list()
    (True, ['squeeze-only', 'mine=tolerance'])
    >>> Allow.parse("unexplained")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: --allow: 'unexplained' cannot be allowed (only a named pattern can be accepted; --exit-zero reports without failing)
    """

    rules: tuple[tuple[str | None, str], ...] = ()

    @classmethod
    def parse(cls, value: Allow | str | Iterable[str] | None) -> Allow:
        """From ``PATTERN`` or ``METHOD=PATTERN`` strings (one, or a list); refused with one
        line naming the known patterns when a pattern is unknown."""
        if value is None:
            return cls()
        if isinstance(value, Allow):
            return value
        items = [value] if isinstance(value, str) else list(value)
        known = allowable()
        rules: list[tuple[str | None, str]] = []
        for item in items:
            if not isinstance(item, str):
                raise InputError(f"--allow: expected PATTERN or METHOD=PATTERN, got {type(item).__name__}")  # fmt: skip
            method, _, pattern = item.strip().rpartition("=")
            pattern = pattern.strip()
            if pattern in ("unexplained", "agrees"):
                raise InputError(f"--allow: {pattern!r} cannot be allowed (only a named pattern can be accepted; --exit-zero reports without failing)")  # fmt: skip
            if pattern not in known:
                raise InputError(f"--allow: unknown pattern '{token(pattern)}' (known: {', '.join(known)})")  # fmt: skip
            rules.append((method.strip() or None, pattern))
        return cls(tuple(rules))

    def accepts(self, method: str, patterns: Iterable[str]) -> bool:
        """True when every pattern in ``patterns`` (at least one) is allowed for ``method``."""
        pats = list(patterns)
        ok = {p for m, p in self.rules if m is None or m == method}
        return bool(pats) and all(p in ok for p in pats)

    def to_list(self) -> list[str]:
        """As given: ``PATTERN`` or ``METHOD=PATTERN``."""
        return [p if m is None else f"{m}={p}" for m, p in self.rules]

    def __bool__(self) -> bool:
        return bool(self.rules)


@dataclass(frozen=True)
class Finding:
    """The verdict on one audited method (see the module docstring).

    Attributes
    ----------
    method : str
    source : {"pairs", "grasps"}
        What it was asked about.
    pattern : str or None
        None when it never disagrees with the reference; else the named pattern or
        ``unexplained``.
    parameter : str or None
        The pattern's parameter or form (``k = 4, inscribed``, ``0.00086 in signed
        epsilon``, ``angle compared with mu``).
    explained : float or None
        Share of its disagreements the named patterns explain (for ``unexplained``, the
        closest pattern's share).
    also : tuple of str
        Further patterns named beside ``pattern``.
    disagreements, compared, errors : int
        Disagreements with the reference; pairs (grasps) compared; sampled pairs (the
        user's grasps) on which it raised.
    closest : str or None
        For ``unexplained``: the closest pattern and why it is not named.
    examples : tuple of str
        Example disagreeing pairs (grasps), in words, the pattern's exceptions first.
    allowed : bool
        Every named pattern is one the user accepts (:func:`judge`).
    """

    method: str
    source: str
    pattern: str | None
    parameter: str | None = None
    explained: float | None = None
    also: tuple[str, ...] = ()
    disagreements: int = 0
    compared: int = 0
    errors: int = 0
    closest: str | None = None
    examples: tuple[str, ...] = ()
    allowed: bool = False

    @property
    def verdict(self) -> str:
        """``correct``, ``no verdict`` (it decided nothing it was asked), ``allowed`` or
        ``finding``."""
        if self.pattern is None:
            return "correct" if self.compared else "no verdict"
        return "allowed" if self.allowed else "finding"

    @property
    def fails(self) -> bool:
        """The rule: a finding (not allowed) or no verdict fails; raising fails too (see
        :func:`problems`)."""
        return self.verdict in ("finding", "no verdict") or self.errors > 0

    @property
    def named(self) -> tuple[str, ...]:
        """The named patterns (none for ``unexplained`` or without disagreements)."""
        if self.pattern in (None, "unexplained"):
            return ()
        return (str(self.pattern), *self.also)

    def _title(self) -> str:
        p = str(self.pattern)
        return p + (f" ({self.parameter})" if self.parameter else "")

    def headline(self) -> str:
        """The verdict in one line, as every report and the text output show it first."""
        raised = f"; it raised on {self.errors:,} {self.source}" if self.errors else ""
        return self._headline() + raised

    def _headline(self) -> str:
        m, v = self.method, self.verdict
        if v == "correct":
            return f"{m}: correct: agrees with the reference on all {self.compared:,} {self.source} compared"  # fmt: skip
        if v == "no verdict":
            return f"{m}: no verdict on any of the {self.source} it was asked about: nothing to compare"  # fmt: skip
        n = self.disagreements
        if self.pattern == "unexplained":
            hint = f"; closest: {self.closest}" if self.closest else ""
            return f"{m}: unexplained disagreements: {n:,} with the reference that no known pattern explains{hint}"  # fmt: skip
        also = "".join(f", with {a}" for a in self.also)
        allowed = " (allowed)" if self.allowed else ""
        return f"{m}: {self._title()}{also}{allowed}: explains {pct(self.explained)} of its {n:,} {_disagreements(n)} with the reference"  # fmt: skip

    def short(self) -> str:
        """The finding in a few words (the exit-status line on stderr)."""
        if self.verdict == "no verdict":
            return f"no verdict on any of the {self.source}"
        if self.pattern == "unexplained":
            return f"unexplained disagreements ({self.disagreements:,} with the reference)"
        n = self.disagreements
        also = "".join(f" + {a}" for a in self.also)  # a combination is named whole
        return (
            f"{self._title()}{also} (explains {pct(self.explained)} of {n:,} {_disagreements(n)})"
        )

    def lines(self, examples: int = EXAMPLES) -> list[str]:
        """The headline, then up to ``examples`` example pairs (grasps)."""
        return [self.headline(), *(f"  e.g. {e}" for e in self.examples[:examples])]

    def to_dict(self) -> dict[str, Any]:
        """Plain values (the ``findings`` entries of ``dualgrasp check --json``)."""
        return {
            "method": self.method,
            "source": self.source,
            "verdict": self.verdict,
            "fails": self.fails,
            "pattern": self.pattern,
            "parameter": self.parameter,
            "also": list(self.also),
            "explained": self.explained,
            "disagreements": self.disagreements,
            "compared": self.compared,
            "errors": self.errors,
            "closest": self.closest,
            "allowed": self.allowed,
            "headline": self.headline(),
            "examples": list(self.examples),
        }


def _disagreements(n: int) -> str:
    return "disagreement" if n == 1 else "disagreements"


def judge(findings: Sequence[Finding], allow: Allow | str | Iterable[str] | None = None) -> list[Finding]:  # fmt: skip
    """``findings`` with ``allowed`` set: every named pattern accepted for the method."""
    rules = Allow.parse(allow)
    return [replace(f, allowed=bool(f.named) and rules.accepts(f.method, f.named)) for f in findings]  # fmt: skip


def problems(findings: Sequence[Finding]) -> list[str]:
    """What a CI job must not pass among the audited methods, one phrase each: it raised,
    it has a finding that is not allowed, or it decided nothing."""
    out = []
    for f in findings:
        if f.errors:
            out.append(f"method {f.method} raised on {f.errors:,} {f.source}")
        if f.verdict in ("finding", "no verdict"):
            out.append(f"method {f.method}: {f.short()}")
    return out
