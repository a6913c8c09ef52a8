"""Benchmark scores: the score a user's closure test gives a grasp, the exact score, and why
they differ (docs/method.md#scores).

A *friction-list score* (GraspNet-1Billion's, ``graspnetAPI.utils.eval_utils.get_grasp_score``)
tries a grasp's closure test at each friction coefficient of a list from the largest down,
1.2, 1.0, ..., 0.2 (`dualgrasp.config.GRASPNET_FRICTION`), and scores the grasp with the
last entry that still closes before the first that does not; -1 when the first fails
(:func:`benchmark_score`, the rule written once). The *exact score* is the same rule applied
to exact force closure under the stated contact model, which by monotonicity in mu is the
smallest entry above mu* (`dualgrasp.grasps.min_mu`): closure at mu iff mu > mu*.

Where the two differ, the difference is named by the *reference* that reproduces the user's
score: each reference is the exact answer to a wrong question, a set of named slips
(:data:`SCORE_PATTERNS`):

- ``antipodal-only``: the two-contact line test in place of the contact model's closure
  (the line p1 p2 strictly inside both cones, squeeze or spread). With soft contacts it
  misses the closures torsion gives off the line (the non-coplanar case of
  docs/method.md#n-contact-oracles); with hard 3-D contacts it accepts grasps of rank 5.
- ``sign-blind`` (with the line test): ``|n . d|``, so a finger that would pull counts;
- ``squeeze-only`` (with the line test): spread grasps are missed;
- ``closed-cone``: the cone's boundary counts as inside (``alpha <= atan(mu)``);
- ``pyramid-k``: a k-pyramid for the cone (k and inscribed/circumscribed fitted);
- ``torsion-model``: soft contacts with Dex-Net's torsion limit pi r^2 mu in place of the
  stated gamma;
- ``torque-blind``, ``hard-as-soft``, ``soft-as-hard``, ``missing-atan``,
  ``mu-not-squared``, ``half-angle-as-full``: the n-contact diagnosis's references
  (:mod:`dualgrasp.diagnosis.grasps`) at each list entry.

The references are combined: the line test with any of its modifiers, and closed-cone alone
(the exact cones, boundary included). The *model* is the reference that reproduces the
user's score on most differing grasps; each differing grasp gets the smallest set of the
model's slips that reproduces its score (any other reference's when none does), and
``antipodal-only`` is left out of a set whose other slips need it only as their carrier (the
line test alone gives that grasp its exact score). A grasp no reference reproduces is
``unexplained``, listed with its data. ``quantised`` is no slip: an exact score is an entry
of the list, above mu* by at most one list step, and how far is reported per grasp.

Examples
--------
>>> benchmark_score(np.array([[1, 1, 0, 0], [0, 0, 0, 0], [1, 1, 1, 1]]), (1.2, 1.0, 0.8, 0.6)).tolist()
[1.0, -1.0, 0.6]
"""

from __future__ import annotations

import itertools
import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.stats import binomtest

from dualgrasp.config import (
    DEXNET_FINGER_RADIUS,
    GRASPNET_FRICTION,
    SCORE_BOUNDARY_RTOL,
    SCORE_MATCH,
)
from dualgrasp.diagnosis.gate import EXAMPLES, Finding
from dualgrasp.diagnosis.grasps import grasp_references
from dualgrasp.diagnosis.patterns import SCORE_PATTERNS
from dualgrasp.errors import InputError
from dualgrasp.grasps.base import GraspContext
from dualgrasp.grasps.min_mu import MIN_MU_STATUS, MinMu, line_thresholds, min_mu
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.grasps.solve import program_verdicts
from dualgrasp.methods.grasp_external import ExternalGraspMethod, GraspFunction, as_grasp_function  # fmt: skip

__all__ = [
    "SCORE_PATTERNS",
    "ScoreAudit",
    "Reference",
    "audit_scores",
    "benchmark_score",
    "check_friction_list",
    "score_steps",
]

log = logging.getLogger(__name__)

FloatArray = NDArray[np.float64]
Verdicts = NDArray[np.int8]

_NON_MONOTONE = MIN_MU_STATUS.index("non-monotone")
#: Per-grasp cause lists shown in words (all of them are in the JSON).
SHOWN = 20


def check_friction_list(friction: ArrayLike) -> tuple[float, ...]:
    """The friction list as floats: finite, > 0, distinct, at least one (any order).

    Examples
    --------
    >>> check_friction_list([1.2, 1.0, 0.8])
    (1.2, 1.0, 0.8)
    >>> check_friction_list([0.4, 0.4])
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: friction list: 0.4 appears twice (the entries must be distinct)
    """
    try:
        values = [float(x) for x in np.atleast_1d(np.asarray(friction, dtype=float))]
    except (TypeError, ValueError):
        raise InputError(f"friction list: expected numbers, got {friction!r}") from None
    if not values:
        raise InputError("friction list: empty (give at least one friction coefficient)")
    for x in values:
        if not (math.isfinite(x) and x > 0):
            raise InputError(f"friction list: every entry must be a finite number > 0, got {x!r}")  # fmt: skip
    for x in values:
        if values.count(x) > 1:
            raise InputError(f"friction list: {x!r} appears twice (the entries must be distinct)")  # fmt: skip
    return tuple(values)


def benchmark_score(verdicts: ArrayLike, friction: Sequence[float]) -> FloatArray:
    """The friction-list score of each grasp from its verdicts at each entry (GraspNet's rule).

    Entries are tried in the order given (GraspNet: from the largest down). The score is -1
    when the first entry says no, else the entry before the first "no", else the last entry.
    NaN when an undecided verdict (< 0) comes before the first "no" (the rule cannot go on).

    Parameters
    ----------
    verdicts : array (M, L) of int
        1 closure, 0 none, < 0 undecided, column j at ``friction[j]``.
    friction : sequence of L floats

    Examples
    --------
    >>> benchmark_score([[1, 0, 1], [1, -1, 0], [-1, 0, 0]], (1.0, 0.5, 0.2)).tolist()
    [1.0, nan, nan]
    """
    V = np.asarray(verdicts)
    F = np.asarray(friction, dtype=float)
    if V.ndim != 2 or V.shape[1] != F.size:
        raise InputError(f"verdicts must be (M, {F.size}), got shape {V.shape}")
    no = V == 0
    first_no = np.where(no.any(axis=1), np.argmax(no, axis=1), F.size)
    before = np.arange(F.size)[None, :] < first_no[:, None]
    stuck = ((V < 0) & before).any(axis=1)
    score = np.where(first_no == 0, -1.0, F[np.maximum(first_no - 1, 0)])
    score = np.where(first_no == F.size, F[-1], score)
    return np.where(stuck, np.nan, score)


def score_steps(a: ArrayLike, b: ArrayLike, friction: Sequence[float]) -> NDArray[np.int64]:
    """How many list steps score ``a`` lies above ``b`` (-1, "no score", is one step above
    the largest entry).

    Examples
    --------
    >>> score_steps([0.2, -1.0, 0.6], [0.6, 0.2, 0.6], (1.2, 1.0, 0.8, 0.6, 0.4, 0.2)).tolist()
    [-2, 5, 0]
    """
    F = np.sort(np.asarray(friction, dtype=float))

    def rank(s: FloatArray) -> NDArray[np.int64]:
        s = np.asarray(s, dtype=float)
        return np.where(s < 0, F.size, np.searchsorted(F, s)).astype(np.int64)

    return rank(np.asarray(a, dtype=float)) - rank(np.asarray(b, dtype=float))


def _on_or_past(mu: FloatArray, threshold: FloatArray, closed: bool) -> Verdicts:
    """(M, L) verdicts of "mu above the threshold" (closed: or on it, within the rtol)."""
    m = mu[None, :]
    thr = threshold[:, None]
    with np.errstate(invalid="ignore"):
        if closed:
            yes = m >= thr * (1.0 - SCORE_BOUNDARY_RTOL)
        else:
            yes = m > thr * (1.0 + SCORE_BOUNDARY_RTOL)
    return yes.astype(np.int8)


def exact_verdicts(mm: MinMu, friction: Sequence[float], *, closed: bool = False) -> Verdicts:
    """Exact force closure at each list entry, from mu* and its certified bracket.

    Closure holds at mu iff mu > mu* (docs/method.md#min-mu). A closed form decides every
    entry (an entry on mu*, within `SCORE_BOUNDARY_RTOL`, is "no"; ``closed`` makes it "yes",
    the ``closed-cone`` reference); a bisection decides the entries outside its bracket
    (yes from ``upper``, no up to ``lower``) and leaves those inside undecided.
    """
    F = np.asarray(friction, dtype=float)
    exact = mm.lower == mm.upper
    V = _on_or_past(F, np.where(exact, mm.mu_star, np.nan), closed)
    with np.errstate(invalid="ignore"):
        yes = F[None, :] >= mm.upper[:, None]
        no = F[None, :] <= mm.lower[:, None]
    V = np.where(exact[:, None], V, np.where(yes, 1, np.where(no, 0, -1))).astype(np.int8)
    V[mm.status_code == _NON_MONOTONE] = -1
    V[~np.isfinite(mm.lower) & ~exact] = -1
    return V


@dataclass(frozen=True)
class Reference:
    """One wrong question's scores: its slips (in :data:`SCORE_PATTERNS` order), its
    parameter, and the score it gives each compared grasp."""

    slips: tuple[str, ...]
    parameter: str | None
    scores: FloatArray = field(repr=False)

    @property
    def name(self) -> str:
        return " + ".join(self.slips)


def _order(slips: Sequence[str]) -> tuple[str, ...]:
    return tuple(sorted(set(slips), key=SCORE_PATTERNS.index))


def _line_references(batch: GraspBatch, friction: Sequence[float]) -> list[Reference]:
    """The line test and its modifiers (two-contact grasps; NaN scores elsewhere)."""
    F = np.asarray(friction, dtype=float)
    two = np.flatnonzero(batch.sizes == 2)
    thr = {k: np.full(batch.count, np.inf) for k in ("either", "squeeze", "axis")}
    if two.size:
        P, N = batch.stacked(two)
        t = line_thresholds(P, N)
        thr["either"][two] = np.minimum(t["squeeze"], t["spread"])
        thr["squeeze"][two] = t["squeeze"]
        thr["axis"][two] = t["axis"]
    out = []
    for rule, extra in (("either", ()), ("axis", ("sign-blind",)), ("squeeze", ("squeeze-only",))):  # fmt: skip
        for closed in (False, True):
            V = _on_or_past(F, thr[rule], closed)
            V[batch.sizes != 2] = -1
            slips = _order(("antipodal-only", *extra, *(("closed-cone",) if closed else ())))
            out.append(Reference(slips, None, benchmark_score(V, friction)))
    return out


def _program_references(batch: GraspBatch, friction: Sequence[float], finger_radius: float) -> list[Reference]:  # fmt: skip
    """The n-contact diagnosis's references and the torsion model, at each list entry."""
    per: dict[str, list[Verdicts]] = {}
    for mu in friction:
        at = batch.with_mu(np.full(batch.count, mu))
        for name, (v, _) in grasp_references(at).items():
            if name != "exact":
                per.setdefault(name, []).append(v)
        if batch.contact == "soft":
            soft = at.with_contact("soft", gamma=np.full(batch.count, math.pi * finger_radius**2 * mu))  # fmt: skip
            v, _, _ = program_verdicts("socp", soft)
            per.setdefault("torsion-model", []).append(v)
    out = []
    for name, cols in per.items():
        scores = benchmark_score(np.stack(cols, axis=1), friction)
        if name.startswith("pyramid-"):
            _, k, kind = name.split("-")
            out.append(Reference(("pyramid-k",), f"k = {k}, {kind}", scores))
        elif name == "torsion-model":
            out.append(Reference((name,), f"pi r^2 mu, r = {finger_radius:g}", scores))
        else:
            out.append(Reference((name,), None, scores))
    return out


def _closed_exact(mm: MinMu, friction: Sequence[float]) -> Reference:
    return Reference(("closed-cone",), None, benchmark_score(exact_verdicts(mm, friction, closed=True), friction))  # fmt: skip


def _choose(refs: list[Reference], user: FloatArray) -> tuple[Reference | None, int]:
    """The reference reproducing ``user`` on most grasps (ties: fewer slips, then order)."""
    best, hits = None, -1
    for r in sorted(refs, key=lambda r: (len(r.slips), [SCORE_PATTERNS.index(s) for s in r.slips])):  # fmt: skip
        h = int(np.count_nonzero(r.scores == user))
        if h > hits:
            best, hits = r, h
    return best, hits


def _attribute(refs: list[Reference], model: Reference | None, user: FloatArray, exact: FloatArray) -> list[tuple[tuple[str, ...], Reference | None]]:  # fmt: skip
    """Per differing grasp, the smallest set of slips that reproduces its score, and the
    reference that gives it: the model's own slips first, then any reference."""

    def key(r: Reference) -> tuple[int, list[int]]:
        return len(r.slips), [SCORE_PATTERNS.index(s) for s in r.slips]

    def inside(r: Reference) -> bool:
        return model is not None and set(r.slips) <= set(model.slips) and r.parameter in (None, model.parameter)  # fmt: skip

    order = sorted((r for r in refs if inside(r)), key=key) + sorted((r for r in refs if not inside(r)), key=key)  # fmt: skip
    base = next((r for r in refs if r.slips == ("antipodal-only",)), None)
    out: list[tuple[tuple[str, ...], Reference | None]] = []
    for g in range(user.size):
        found: tuple[tuple[str, ...], Reference | None] = (("unexplained",), None)
        for r in order:
            if r.scores[g] == user[g]:
                slips = r.slips
                # the line test only carries its modifiers here: alone it gives the exact score
                if len(slips) > 1 and "antipodal-only" in slips and base is not None and base.scores[g] == exact[g]:  # fmt: skip
                    slips = tuple(s for s in slips if s != "antipodal-only")
                found = (slips, r)
                break
        out.append(found)
    return out


def _wilson(k: int, n: int) -> list[float] | None:
    if n == 0:
        return None
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    return [float(ci.low), float(ci.high)]


@dataclass(frozen=True, eq=False)
class ScoreAudit:
    """A user's friction-list scores against the exact scores (see the module docstring).

    Attributes
    ----------
    name : str
        The audited function.
    friction : tuple of float
        The list, in the order tried.
    user, exact : ndarray (M,)
        Scores (-1: no score; NaN: undetermined: the user's test undecided, or a list entry
        inside mu*'s bisection bracket).
    min_mu : MinMu
        mu* of every grasp under the stated contact model (exact cones).
    causes : tuple of tuple of str
        Per grasp, the slips that explain its difference (``()`` where the scores agree or
        one is undetermined).
    model : Reference or None
        The reference reproducing most differences.
    errors : int
        Calls on which the user's function raised (grasp x list entry).
    """

    name: str
    friction: tuple[float, ...]
    user: FloatArray
    exact: FloatArray
    min_mu: MinMu
    causes: tuple[tuple[str, ...], ...]
    model: Reference | None
    parameters: dict[str, str]
    errors: int
    names: tuple[str, ...]
    batch: GraspBatch = field(repr=False)

    @property
    def count(self) -> int:
        return int(self.user.size)

    @property
    def compared(self) -> NDArray[np.bool_]:
        return np.isfinite(self.user) & np.isfinite(self.exact)

    @property
    def differs(self) -> NDArray[np.bool_]:
        return self.compared & (self.user != self.exact)

    def pattern_counts(self) -> dict[str, int]:
        """Differing grasps per slip (a grasp with two slips counts for both)."""
        out: dict[str, int] = {}
        for slips in self.causes:
            for s in slips:
                out[s] = out.get(s, 0) + 1
        return {p: out[p] for p in SCORE_PATTERNS if p in out}

    def named(self) -> tuple[str, ...]:
        """The slips named on any differing grasp (not ``unexplained``), in catalogue order."""
        return tuple(p for p in self.pattern_counts() if p != "unexplained")

    def quantisation(self) -> dict[str, Any]:
        """How far above mu* the exact scores lie (not a slip: the list's resolution)."""
        ok = np.isfinite(self.exact) & (self.exact > 0) & np.isfinite(self.min_mu.upper)
        gap = self.exact[ok] - self.min_mu.upper[ok]
        strictly = gap > SCORE_BOUNDARY_RTOL * self.exact[ok]
        above = np.isfinite(self.exact) & (self.exact < 0) & np.isfinite(self.min_mu.mu_star)
        return {
            "scored": int(ok.sum()),
            "between_entries": int(strictly.sum()),
            "median_gap": float(np.median(gap)) if gap.size else None,
            "max_gap": float(gap.max()) if gap.size else None,
            "above_list": int(above.sum()),
        }

    def steps(self) -> dict[int, int]:
        """Differing grasps by list steps, user minus exact (positive: the user's is worse)."""
        d = self.differs
        s = score_steps(self.user[d], self.exact[d], self.friction)
        vals, counts = np.unique(s, return_counts=True)
        return {int(v): int(c) for v, c in zip(vals, counts, strict=True)}

    def unexplained(self) -> list[int]:
        return [g for g, c in enumerate(self.causes) if c == ("unexplained",)]

    def finding(self) -> Finding:
        """The verdict on the audited function for the gate (:mod:`dualgrasp.diagnosis.gate`)."""
        n = int(self.differs.sum())
        named = self.named()
        explained = None
        if n:
            explained = 1.0 - len(self.unexplained()) / n
        pattern: str | None
        if not n:
            pattern = None
        elif named and explained is not None and explained >= SCORE_MATCH:
            pattern = named[0]
        else:
            pattern = "unexplained"
        closest = None
        if pattern == "unexplained" and self.model is not None:
            closest = f"{self.model.name} reproduces {explained:.1%} of the differing scores" if explained is not None else None  # fmt: skip
        params = [self.parameters[p] for p in named if p in self.parameters]
        return Finding(
            method=self.name, source="grasps", pattern=pattern,
            parameter="; ".join(params) or None, explained=explained,
            also=named[1:] if pattern not in (None, "unexplained") else (),
            disagreements=n, compared=int(self.compared.sum()), errors=self.errors,
            closest=closest, examples=tuple(self._words(g) for g in np.flatnonzero(self.differs)[:EXAMPLES]),
        )  # fmt: skip

    def _words(self, g: int) -> str:
        def s(x: float) -> str:
            return "undetermined" if not math.isfinite(x) else ("none" if x < 0 else f"{x:g}")

        return (
            f"grasp {self.names[g]}: score {s(self.user[g])}, exact {s(self.exact[g])} "
            f"(mu* = {self.min_mu.mu_star[g]:.6g}): {' + '.join(self.causes[g])}"
        )

    def result(self, g: int) -> dict[str, Any]:
        """Grasp ``g`` as JSON-ready values."""

        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        out: dict[str, Any] = {
            "grasp": self.names[g], "index": g, "n": int(self.batch.sizes[g]),
            "score": num(self.user[g]), "exact_score": num(self.exact[g]),
            "min_mu": self.min_mu.result(g), "differs": bool(self.differs[g]),
            "causes": list(self.causes[g]),
        }  # fmt: skip
        if self.differs[g]:
            out["steps"] = int(score_steps([self.user[g]], [self.exact[g]], self.friction)[0])
        if self.causes[g] == ("unexplained",):
            P, N = self.batch.grasp(g)
            out["points"], out["normals"] = P.tolist(), N.tolist()
        return out

    def summary(self) -> dict[str, Any]:
        n = int(self.compared.sum())
        d = int(self.differs.sum())
        per = self.pattern_counts()
        return {
            "grasps": self.count, "compared": n, "differ": d,
            "differ_share": d / n if n else None, "differ_ci95": _wilson(d, n),
            "undetermined_user": int(np.count_nonzero(~np.isfinite(self.user))),
            "undetermined_exact": int(np.count_nonzero(~np.isfinite(self.exact))),
            "patterns": per,
            "pattern_ci95": {p: _wilson(c, n) for p, c in per.items()},
            "parameters": {p: self.parameters[p] for p in per if p in self.parameters},
            "model": None if self.model is None else self.model.name,
            "steps": {str(k): v for k, v in self.steps().items()},
            "unexplained": len(self.unexplained()), "quantised": self.quantisation(),
            "errors": self.errors,
        }  # fmt: skip

    def to_dict(self, *, per_grasp: bool = True, limit: int | None = None) -> dict[str, Any]:
        """Plain values: settings, summary, the finding, and the grasps (all, or the differing
        ones when ``per_grasp`` is False; every unexplained grasp in any case)."""
        rows = range(self.count) if per_grasp else np.flatnonzero(self.differs).tolist()
        shown = list(rows)[:limit] if limit else list(rows)
        doc = {
            "method": self.name,
            "friction": list(self.friction),
            "rule": "graspnet: tried from the first entry; the entry before the first no, -1 when the first is no",  # fmt: skip
            "contact": self.min_mu.contact, "torsion": self.min_mu.torsion,
            "min_mu": self.min_mu.settings(),
            "summary": self.summary(),
            "finding": self.finding().to_dict(),
            "results": [self.result(int(g)) for g in shown],
            "unexplained": [self.result(g) for g in self.unexplained()],
        }  # fmt: skip
        return doc

    def lines(self, limit: int = SHOWN) -> list[str]:
        """The audit in words: the finding first, then counts, steps and examples."""
        s = self.summary()
        out = self.finding().lines()
        out.append(
            f"  {s['compared']:,} grasps compared, {s['differ']:,} scores differ"
            + (f" ({100 * s['differ_share']:.1f}%, 95% CI {100 * s['differ_ci95'][0]:.1f}-{100 * s['differ_ci95'][1]:.1f}%)" if s["differ_share"] is not None else "")  # fmt: skip
        )
        for p, c in s["patterns"].items():
            par = f" ({s['parameters'][p]})" if p in s["parameters"] else ""
            out.append(f"    {p}{par}: {c:,}")
        if s["steps"]:
            out.append("  list steps (score minus exact): " + ", ".join(f"{k:+d}: {v:,}" for k, v in self.steps().items()))  # fmt: skip
        q = s["quantised"]
        if q["scored"]:
            out.append(
                f"  quantised (not a slip): {q['between_entries']:,} of {q['scored']:,} exact scores lie above mu* "
                f"(median {q['median_gap']:.3g}, at most {q['max_gap']:.3g}); {q['above_list']:,} grasps have mu* above the list"  # fmt: skip
            )
        if s["undetermined_user"] or s["undetermined_exact"]:
            out.append(f"  undetermined: {s['undetermined_user']:,} user scores (undecided or raised), {s['undetermined_exact']:,} exact (an entry inside mu*'s bracket)")  # fmt: skip
        for g in np.flatnonzero(self.differs)[:limit]:
            out.append("  " + self._words(int(g)))
        return out


def _ask(gf: GraspFunction, batch: GraspBatch, friction: Sequence[float]) -> tuple[Verdicts, int]:  # fmt: skip
    user = ExternalGraspMethod(gf)
    cols, errors = [], 0
    for mu in friction:
        r = user.evaluate(GraspContext(batch.with_mu(np.full(batch.count, mu))))
        cols.append(r.verdict)
        errors += int(np.count_nonzero(r.status_code == r.status.index("raised")))
    return np.stack(cols, axis=1).astype(np.int8), errors


def audit_scores(
    fn: Any,
    batch: GraspBatch,
    *,
    friction: ArrayLike = GRASPNET_FRICTION,
    finger_radius: float = DEXNET_FINGER_RADIUS,
    min_mu_result: MinMu | None = None,
    backend: str = "direct",
) -> ScoreAudit:
    """Score every grasp of ``batch`` with the user's closure test and with exact closure.

    Parameters
    ----------
    fn : callable, GraspFunction or specification
        The user's test, ``f(points (n, d), normals (n, d), mu) -> bool`` (inward normals
        unless declared ``outward``; see `dualgrasp.methods.grasp_external`).
    batch : GraspBatch
        The grasps and the stated contact model (soft: its gamma) of the exact scores.
    friction : sequence of float
        The list, tried in order (default GraspNet's, from 1.2 down).
    finger_radius : float
        r of the ``torsion-model`` reference (pi r^2 mu).
    min_mu_result : MinMu, optional
        mu* of ``batch`` when already computed.

    Examples
    --------
    >>> from dualgrasp.grasps.model import GraspBatch
    >>> b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[1, 0], [-0.6, 0.8]]], mu=0.5)
    >>> a = audit_scores(lambda p, n, mu: mu > 1.1, b)  # a test that ignores the grasp
    >>> a.user.tolist(), a.exact.tolist(), a.causes
    ([1.2], [-1.0], (('unexplained',),))
    """
    F = check_friction_list(friction)
    if not (math.isfinite(finger_radius) and finger_radius > 0):
        raise InputError(f"finger radius must be a finite number > 0, got {finger_radius!r}")
    gf = as_grasp_function(fn)
    mm = min_mu_result if min_mu_result is not None else min_mu(batch, backend=backend)
    if mm.count != batch.count:
        raise InputError(f"min_mu_result holds {mm.count} grasps, the batch {batch.count}")
    U, errors = _ask(gf, batch, F)
    user = benchmark_score(U, F)
    exact = benchmark_score(exact_verdicts(mm, F), F)
    differ = np.flatnonzero(np.isfinite(user) & np.isfinite(exact) & (user != exact))
    causes: list[tuple[str, ...]] = [()] * batch.count
    model = None
    parameters: dict[str, str] = {}
    if differ.size:
        sub, u, e = batch.subset(differ), user[differ], exact[differ]
        # the line tests and the closed cone are closed forms; the programs' references are
        # solved only when those leave a difference unexplained
        refs = _line_references(sub, F) + [_closed_exact(_take(mm, differ), F)]
        model, hits = _choose(refs, u)
        found = _attribute(refs, model, u, e)
        if hits < SCORE_MATCH * differ.size or any(r is None for _, r in found):
            refs += _program_references(sub, F, finger_radius)
            model, hits = _choose(refs, u)
            found = _attribute(refs, model, u, e)
        used: dict[str, list[str]] = {}
        for g, (slips, r) in zip(differ.tolist(), found, strict=True):
            causes[g] = slips
            if r is not None and r.parameter is not None:
                used.setdefault(r.slips[0], []).append(r.parameter)
        for slip, params in used.items():  # the parameter that explains most of its grasps
            parameters[slip] = max(dict.fromkeys(params), key=params.count)
    log.info("scores of %s: %d grasps, %d differ", gf.name, batch.count, differ.size)
    return ScoreAudit(
        name=gf.name, friction=F, user=user, exact=exact, min_mu=mm, causes=tuple(causes),
        model=model, parameters=parameters, errors=errors, names=tuple(batch.names), batch=batch,
    )  # fmt: skip


def _take(mm: MinMu, idx: NDArray[np.intp]) -> MinMu:
    """mu* of the grasps ``idx`` only."""
    per = ("mu_star", "lower", "upper", "attained", "method_code", "status_code", "probes", "solver_status", "gamma")  # fmt: skip
    return replace(mm, **{k: getattr(mm, k)[idx] for k in per}, names=tuple(mm.names[i] for i in idx))  # fmt: skip
