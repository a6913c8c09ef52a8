"""Benchmark scores: the score a user's closure test gives a grasp, the exact score, and why
they differ (docs/method.md#scores).

A *friction-list score* (GraspNet-1Billion's, ``graspnetAPI.utils.eval_utils.get_grasp_score``)
tries a grasp's closure test at each friction coefficient of a list from the largest down,
1.2, 1.0, ..., 0.2 (`dualgrasp.config.GRASPNET_FRICTION`), and scores the grasp with the
last entry that still closes before the first that does not; -1 when the first fails
(:func:`benchmark_score`, the rule written once, in :mod:`dualgrasp.diagnosis.score_rule`). The *exact score* is the same rule applied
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
from dualgrasp.diagnosis.friction import FRICTION_PATTERNS, law_named
from dualgrasp.diagnosis.gate import EXAMPLES, Finding
from dualgrasp.diagnosis.grasps import PYRAMID_KS, grasp_references
from dualgrasp.diagnosis.patterns import SCORE_PATTERNS
from dualgrasp.diagnosis.score_rule import (  # fmt: skip
    benchmark_score,
    check_friction_list,
    exact_verdicts,
    on_or_past,
    score_rank,
    score_steps,
)
from dualgrasp.errors import InputError
from dualgrasp.grasps.base import GraspContext
from dualgrasp.grasps.min_mu import MinMu, line_thresholds, min_mu
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.grasps.solve import program_verdicts
from dualgrasp.methods.grasp_external import (  # fmt: skip
    ExternalGraspMethod,
    GraspFunction,
    as_grasp_function,
)

__all__ = [
    "SCORE_PATTERNS",
    "ScoreAudit",
    "Reference",
    "audit_probes",
    "audit_scores",
    "benchmark_score",
    "check_friction_list",
    "exact_verdicts",
    "score_probes",
    "score_steps",
    "wilson_interval",
]

log = logging.getLogger(__name__)

FloatArray = NDArray[np.float64]
Verdicts = NDArray[np.int8]

#: Per-grasp cause lists shown in words (all of them are in the JSON).
SHOWN = 20


def score_probes(dim: int, friction: Sequence[float], contact: str) -> tuple[GraspBatch, FloatArray]:  # fmt: skip
    """Designed two-contact grasps, and their mu* exact by construction (inf: none).

    Per list entry m, in the plane z = 0 for 3-D: contact 1 at the origin with normal e_x
    and contact 2 at (1, m), whose line makes an angle of exactly atan(m) with e_x (the
    coordinates are the floats given; no rounding enters the geometry):

    - ``edge-squeeze``: contact 2's normal along the line: mu* = m (contact 1 on its edge);
    - ``edge-both``: contact 2's normal -e_x: mu* = m, both contacts on their edges;
    - ``edge-spread``: both normals reversed (the fingers push apart): mu* = m;
    - ``mixed``: contact 2 at (1, m/2) with its normal pointing *away* from contact 1 (it
      would have to pull): never force closure, but its line lies in both double cones from
      mu = m/2 on (a sign-blind test accepts it).

    Two contacts of a line and normals in one plane are exact for the line test (planar, or
    soft, docs/method.md#min-mu), so the edges are where an open cone says no and a closed
    cone yes. Hard 3-D contacts (rank 5) and frictionless pairs never close: mu* = inf.

    Examples
    --------
    >>> b, truth = score_probes(2, (1.0, 0.5), "hard")
    >>> b.names[:4], truth.tolist()
    (('probe:edge-squeeze:1', 'probe:edge-both:1', 'probe:edge-spread:1', 'probe:mixed:1'), [1.0, 1.0, 1.0, inf, 0.5, 0.5, 0.5, inf])
    """
    pts, nrm, names, truth = [], [], [], []
    closes = contact != "frictionless" and not (dim == 3 and contact == "hard")

    def unit(v: list[float]) -> list[float]:
        n = math.hypot(*v)
        return [x / n for x in v]

    for m in friction:
        line, half = [1.0, m], [1.0, m / 2]
        cases = (
            ("edge-squeeze", line, [1.0, 0.0], [-x for x in unit(line)], m),
            ("edge-both", line, [1.0, 0.0], [-1.0, 0.0], m),
            ("edge-spread", line, [-1.0, 0.0], unit(line), m),
            ("mixed", half, [1.0, 0.0], unit(half), math.inf),
        )
        for family, p2, n1, n2, star in cases:
            z = [0.0] if dim == 3 else []
            pts.append([[0.0, 0.0, *z], [*p2, *z]])
            nrm.append([[*n1, *z], [*n2, *z]])
            names.append(f"probe:{family}:{m:g}")
            truth.append(star if closes else math.inf)
    batch = GraspBatch.from_lists(pts, nrm, mu=1.0, contact=contact, names=names)
    return batch, np.array(truth)


@dataclass(frozen=True)
class Reference:
    """One wrong question's scores: its slips (in :data:`SCORE_PATTERNS` order), its
    parameter, and the score it gives each compared grasp; or, with ``other``, the range of
    scores it allows (a k-pyramid in an unknown phase lies between two exact cones)."""

    slips: tuple[str, ...]
    parameter: str | None
    scores: FloatArray = field(repr=False)
    other: FloatArray | None = field(default=None, repr=False)
    #: Order among variants of one fitted slip (pyramids: the larger k, the more specific).
    fit: int = 0

    @property
    def name(self) -> str:
        return " + ".join(self.slips)

    def matches(self, user: FloatArray, friction: Sequence[float]) -> NDArray[np.bool_]:
        """Per grasp: does this reference give (or allow) the user's score?"""
        if self.other is None:
            return self.scores == user
        ok = np.isfinite(self.scores) & np.isfinite(self.other) & np.isfinite(user)
        r, a, b = (score_rank(np.where(ok, x, 1.0), friction) for x in (user, self.scores, self.other))  # fmt: skip
        return ok & (np.minimum(a, b) <= r) & (r <= np.maximum(a, b))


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
            V = on_or_past(F, thr[rule], closed)
            V[batch.sizes != 2] = -1
            slips = _order(("antipodal-only", *extra, *(("closed-cone",) if closed else ())))
            out.append(Reference(slips, None, benchmark_score(V, friction)))
    return out


def _derived_references(mm: MinMu, truth: FloatArray, friction: Sequence[float], exact: FloatArray, contact: str, dim: int) -> list[Reference]:  # fmt: skip
    """References that follow from mu* alone: the closed cone, k-pyramids in any phase (an
    inscribed one lies between the exact cones at mu cos(pi/k) and at mu; a circumscribed
    one between mu and mu / cos(pi/k)), and the friction laws (the exact cones at mu')."""
    F = np.asarray(friction, dtype=float)

    def at(entries: FloatArray, closed: bool = False) -> FloatArray:  # scores labelled by F
        return benchmark_score(exact_verdicts(mm, entries, closed=closed, truth=truth), friction)

    out = [Reference(("closed-cone",), None, at(F, closed=True))]
    if dim == 3 and contact != "frictionless":
        for k in PYRAMID_KS:
            c = math.cos(math.pi / k)
            out.append(Reference(("pyramid-k",), f"k = {k}, inscribed", exact, at(F * c), fit=-k))
            out.append(Reference(("pyramid-k",), f"k = {k}, circumscribed", exact, at(F / c), fit=-k))  # fmt: skip
    if contact != "frictionless":
        for pattern in FRICTION_PATTERNS:
            out.append(Reference((pattern,), None, at(law_named(pattern).mu(F))))
    return out


def _program_references(batch: GraspBatch, friction: Sequence[float], finger_radius: float) -> list[Reference]:  # fmt: skip
    """The wrong questions that need their own programs at each entry: forces only, the
    other contact model, Dex-Net's torsion limit."""
    per: dict[str, list[Verdicts]] = {}
    for mu in friction:
        at = batch.with_mu(np.full(batch.count, mu))
        for name, (v, _) in grasp_references(at, pyramids=False, laws=False).items():
            if name != "exact":
                per.setdefault(name, []).append(v)
        if batch.contact == "soft":
            soft = at.with_contact("soft", gamma=np.full(batch.count, math.pi * finger_radius**2 * mu))  # fmt: skip
            v, _, _ = program_verdicts("socp", soft)
            per.setdefault("torsion-model", []).append(v)
    params = {"torsion-model": f"pi r^2 mu, r = {finger_radius:g}"}
    return [Reference((name,), params.get(name), benchmark_score(np.stack(cols, axis=1), friction)) for name, cols in per.items()]  # fmt: skip


def _simplest(r: Reference) -> tuple[int, bool, list[int], int]:
    """Fewer slips first; then a reference with nothing fitted (a pyramid's k and kind are
    chosen among 28, so it matches a few grasps by chance more easily); then catalogue
    order; then the most specific variant (the largest k)."""
    return len(r.slips), "pyramid-k" in r.slips, [SCORE_PATTERNS.index(s) for s in r.slips], r.fit


def _choose(refs: list[Reference], hits: list[NDArray[np.bool_]]) -> tuple[Reference | None, int]:
    """The reference reproducing the user's scores on most grasps (ties: the simplest)."""
    best, most = None, -1
    for k in sorted(range(len(refs)), key=lambda k: _simplest(refs[k])):
        h = int(np.count_nonzero(hits[k]))
        if h > most:
            best, most = refs[k], h
    return best, most


def _attribute(refs: list[Reference], hits: list[NDArray[np.bool_]], model: Reference | None, exact: FloatArray) -> list[tuple[tuple[str, ...], Reference | None, bool]]:  # fmt: skip
    """Per differing grasp, the smallest set of slips that reproduces its score, and the
    reference that gives it (and whether it is one of the model's): the model's own slips
    first, then any reference."""

    def inside(r: Reference) -> bool:
        return model is not None and set(r.slips) <= set(model.slips) and (r.parameter in (None, model.parameter))  # fmt: skip

    ks = sorted(range(len(refs)), key=lambda k: (not inside(refs[k]), _simplest(refs[k])))
    base = next((r for r in refs if r.slips == ("antipodal-only",)), None)
    out: list[tuple[tuple[str, ...], Reference | None, bool]] = []
    for g in range(exact.size):
        found: tuple[tuple[str, ...], Reference | None, bool] = (("unexplained",), None, False)
        for k in ks:
            if hits[k][g]:
                r, slips = refs[k], refs[k].slips
                # the line test only carries its modifiers here: alone it gives the exact score
                if len(slips) > 1 and "antipodal-only" in slips and base is not None and base.scores[g] == exact[g]:  # fmt: skip
                    slips = tuple(s for s in slips if s != "antipodal-only")
                found = (slips, r, inside(r))
                break
        out.append(found)
    return out


def wilson_interval(k: int, n: int) -> list[float] | None:
    """The 95% Wilson interval of a share k/n (scipy's binomtest), None when n = 0.

    Examples
    --------
    >>> [round(x, 4) for x in wilson_interval(17, 1200)]
    [0.0089, 0.0226]
    """
    if n == 0:
        return None
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    return [float(ci.low), float(ci.high)]


@dataclass(frozen=True, eq=False)
class ScoreAudit:
    """A user's friction-list scores against the exact scores (see the module docstring).

    Attributes
    ----------
    name, source : str
        The audited function, and where it came from.
    friction : tuple of float
        The list, in the order tried.
    user, exact : ndarray (M,)
        Scores (-1: no score; NaN: undetermined: the user's test undecided, or an entry on
        mu* or inside its bisection bracket).
    min_mu : MinMu
        mu* of every grasp under the stated contact model (exact cones).
    causes : tuple of tuple of str
        Per grasp, the slips that explain its difference (``()`` where the scores agree or
        one is undetermined).
    in_model : ndarray of bool
        Per grasp, its slips are (some of) the model's: only those count as explained.
    model : Reference or None
        The reference reproducing most differences.
    parameters : dict
        The parameter of each parametrised slip named (``pyramid-k``, ``torsion-model``).
    errors : int
        The user's grasps on which the user's function raised (at any entry).
    given : int
        The first ``given`` grasps are the user's; the rest are the designed probes
        (`score_probes`).
    batch : GraspBatch
        All grasps, the user's then the probes.
    """

    name: str
    source: str
    friction: tuple[float, ...]
    user: FloatArray
    exact: FloatArray
    min_mu: MinMu
    causes: tuple[tuple[str, ...], ...]
    in_model: NDArray[np.bool_]
    model: Reference | None
    parameters: dict[str, str]
    errors: int
    given: int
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

    def _part(self, probes: bool) -> NDArray[np.bool_]:
        mask = np.zeros(self.count, dtype=bool)
        mask[self.given :] = True
        return mask if probes else ~mask

    def pattern_counts(self, mask: NDArray[np.bool_] | None = None) -> dict[str, int]:
        """Differing grasps per slip (a grasp with two slips counts for both)."""
        out: dict[str, int] = {}
        for g, slips in enumerate(self.causes):
            if mask is None or mask[g]:
                for s in slips:
                    out[s] = out.get(s, 0) + 1
        return {p: out[p] for p in SCORE_PATTERNS if p in out}

    def named(self) -> tuple[str, ...]:
        """The slips named on any differing grasp (not ``unexplained``), in catalogue order."""
        return tuple(p for p in self.pattern_counts() if p != "unexplained")

    def quantisation(self) -> dict[str, Any]:
        """How far above mu* the exact scores of the user's grasps lie (not a slip: the
        list's resolution)."""
        mine = self._part(False)
        ok = mine & np.isfinite(self.exact) & (self.exact > 0) & np.isfinite(self.min_mu.upper)
        gap = self.exact[ok] - self.min_mu.upper[ok]
        strictly = gap > SCORE_BOUNDARY_RTOL * self.exact[ok]
        above = mine & np.isfinite(self.exact) & (self.exact < 0) & np.isfinite(self.min_mu.mu_star)  # fmt: skip
        return {
            "scored": int(ok.sum()),
            "between_entries": int(strictly.sum()),
            "median_gap": float(np.median(gap)) if gap.size else None,
            "max_gap": float(gap.max()) if gap.size else None,
            "above_list": int(above.sum()),
        }

    def steps(self, mask: NDArray[np.bool_] | None = None) -> dict[int, int]:
        """Differing grasps by list steps, user minus exact (positive: the user's is worse)."""
        d = self.differs & (True if mask is None else mask)
        s = score_steps(self.user[d], self.exact[d], self.friction)
        vals, counts = np.unique(s, return_counts=True)
        return {int(v): int(c) for v, c in zip(vals, counts, strict=True)}

    def unexplained(self) -> list[int]:
        return [g for g, c in enumerate(self.causes) if c == ("unexplained",)]

    def finding(self) -> Finding:
        """The verdict on the audited function for the gate (:mod:`dualgrasp.diagnosis.gate`):
        over the user's grasps and the probes, as the n-contact diagnosis. The model's slips
        are named when they explain at least `SCORE_MATCH` of the differences; a grasp that
        only another reference reproduces is listed with it but not counted as explained (a
        few grasps can be matched by some wrong question by chance)."""
        n = int(self.differs.sum())
        hits = int(np.count_nonzero(self.differs & self.in_model))
        explained = hits / n if n else None
        named = tuple(p for p in self.pattern_counts(self.in_model) if p != "unexplained")
        pattern: str | None = None
        if n:
            pattern = named[0] if named and explained is not None and explained >= SCORE_MATCH else "unexplained"  # fmt: skip
        closest = None
        if pattern == "unexplained" and self.model is not None:
            closest = f"{self.model.name} reproduces {hits:,} of the {n:,} differing scores"
        params = [self.parameters[p] for p in named if p in self.parameters]
        order = [g for g in np.flatnonzero(self.differs).tolist()]  # the user's grasps first
        return Finding(
            method=self.name, source="grasps", pattern=pattern,
            parameter="; ".join(params) or None, explained=explained,
            also=named[1:] if pattern not in (None, "unexplained") else (),
            disagreements=n, compared=int(self.compared.sum()), errors=self.errors,
            closest=closest, examples=tuple(self._words(g) for g in order[:EXAMPLES]),
        )  # fmt: skip

    def _words(self, g: int) -> str:
        def s(x: float) -> str:
            return "undetermined" if not math.isfinite(x) else ("none" if x < 0 else f"{x:g}")

        return (
            f"grasp {self.batch.names[g]}: score {s(self.user[g])}, exact {s(self.exact[g])} "
            f"(mu* = {self.min_mu.mu_star[g]:.6g}): {' + '.join(self.causes[g]) or 'same'}"
        )

    def result(self, g: int) -> dict[str, Any]:
        """Grasp ``g`` as JSON-ready values."""

        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        out: dict[str, Any] = {
            "grasp": self.batch.names[g], "index": g, "n": int(self.batch.sizes[g]),
            "source": "grasp" if g < self.given else "probe",
            "score": num(self.user[g]), "exact_score": num(self.exact[g]),
            "min_mu": self.min_mu.result(g), "differs": bool(self.differs[g]),
            "causes": list(self.causes[g]),
        }  # fmt: skip
        star = float(self.min_mu.mu_star[g])
        if math.isfinite(self.exact[g]) and self.exact[g] > 0 and math.isfinite(star):
            out["quantised"] = float(self.exact[g]) - star  # how far the list rounds mu* up
        if self.differs[g]:
            out["steps"] = int(score_steps([self.user[g]], [self.exact[g]], self.friction)[0])
        if self.causes[g] == ("unexplained",):
            P, N = self.batch.grasp(g)
            out["points"], out["normals"] = P.tolist(), N.tolist()
        return out

    def _counts(self, mask: NDArray[np.bool_]) -> dict[str, Any]:
        c = self.compared & mask
        n, d = int(c.sum()), int((self.differs & mask).sum())
        per = self.pattern_counts(mask)
        return {
            "count": int(mask.sum()), "compared": n, "differ": d,
            "differ_share": d / n if n else None, "differ_ci95": wilson_interval(d, n),
            "undetermined_user": int(np.count_nonzero(mask & ~np.isfinite(self.user))),
            "undetermined_exact": int(np.count_nonzero(mask & ~np.isfinite(self.exact))),
            "patterns": per, "pattern_ci95": {p: wilson_interval(k, n) for p, k in per.items()},
            "steps": {str(k): v for k, v in self.steps(mask).items()},
        }  # fmt: skip

    def summary(self) -> dict[str, Any]:
        """Counts for the user's grasps (``grasps``) and the probes (``probes``), and overall."""
        return {
            "grasps": self._counts(self._part(False)),
            "probes": self._counts(self._part(True)),
            "parameters": dict(self.parameters),
            "model": None if self.model is None else self.model.name,
            "unexplained": len(self.unexplained()),
            "quantised": self.quantisation(),
            "errors": self.errors,
        }

    def to_dict(self, *, limit: int | None = None) -> dict[str, Any]:
        """Plain values: settings, summary, the finding, every user grasp (the first ``limit``),
        every differing probe, and every unexplained grasp with its data."""
        rows = list(range(self.given))[:limit] if limit else list(range(self.given))
        probes = [g for g in np.flatnonzero(self.differs).tolist() if g >= self.given]
        return {
            "method": self.name, "source": self.source, "friction": list(self.friction),
            "rule": "graspnet: tried from the first entry; the entry before the first no, -1 when the first is no",  # fmt: skip
            "contact": self.min_mu.contact, "torsion": self.min_mu.torsion,
            "min_mu": self.min_mu.settings(), "summary": self.summary(),
            "finding": self.finding().to_dict(),
            "results": [self.result(g) for g in rows],
            "probes": [self.result(g) for g in probes],
            "unexplained": [self.result(g) for g in self.unexplained()],
        }  # fmt: skip

    def lines(self, limit: int = SHOWN) -> list[str]:
        """The audit in words: the finding first, then counts, steps and examples."""
        s = self.summary()
        out = self.finding().lines()
        for part, label in (("grasps", "your grasps"), ("probes", "designed probes")):
            c = s[part]
            if not c["count"]:
                continue
            ci = c["differ_ci95"]
            share = f" ({100 * c['differ_share']:.1f}%, 95% CI {100 * ci[0]:.1f}-{100 * ci[1]:.1f}%)" if ci else ""  # fmt: skip
            out.append(f"  {label}: {c['compared']:,} of {c['count']:,} compared, {c['differ']:,} scores differ{share}")  # fmt: skip
            for p, k in c["patterns"].items():
                par = f" ({self.parameters[p]})" if p in self.parameters else ""
                out.append(f"    {p}{par}: {k:,}")
            if c["steps"]:
                out.append("    list steps (score minus exact): " + ", ".join(f"{int(k):+d}: {v:,}" for k, v in c["steps"].items()))  # fmt: skip
            if c["undetermined_user"] or c["undetermined_exact"]:
                out.append(f"    undetermined: {c['undetermined_user']:,} scores of the test (undecided or raised), {c['undetermined_exact']:,} exact (an entry on mu* or inside its bracket)")  # fmt: skip
        q = s["quantised"]
        if q["scored"]:
            out.append(
                f"  quantised (not a slip): {q['between_entries']:,} of {q['scored']:,} exact scores lie above mu* "
                f"(median {q['median_gap']:.3g}, at most {q['max_gap']:.3g}); {q['above_list']:,} grasps have mu* above the list"  # fmt: skip
            )
        for g in np.flatnonzero(self.differs)[:limit]:
            out.append("  " + self._words(int(g)))
        return out


def _ask(gf: GraspFunction, batch: GraspBatch, friction: Sequence[float]) -> tuple[Verdicts, NDArray[np.intp]]:  # fmt: skip
    """The user's verdicts (M, L) at each entry, and per grasp the calls that raised."""
    user = ExternalGraspMethod(gf)
    cols, raised = [], np.zeros(batch.count, dtype=np.intp)
    for mu in friction:
        r = user.evaluate(GraspContext(batch.with_mu(np.full(batch.count, mu))))
        cols.append(r.verdict)
        raised += r.status_code == r.status.index("raised")
    return np.stack(cols, axis=1).astype(np.int8), raised


def audit_scores(
    fn: Any,
    batch: GraspBatch,
    *,
    friction: ArrayLike = GRASPNET_FRICTION,
    finger_radius: float = DEXNET_FINGER_RADIUS,
    probes: bool = True,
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
    probes : bool
        Also score the designed grasps of `score_probes` (edges, spread, mixed), where a
        closed cone, a squeeze-only or a sign-blind test shows whatever the user's grasps.
    min_mu_result : MinMu, optional
        mu* of ``batch`` when already computed.
    backend : {"direct", "cvxpy"}
        The SOCP's solver path for mu* and the references.

    Examples
    --------
    >>> from dualgrasp.grasps.model import GraspBatch
    >>> b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[1, 0], [-0.6, 0.8]]], mu=0.5)
    >>> a = audit_scores(lambda p, n, mu: mu > 1.1, b, probes=False)  # ignores the grasp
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
    given = batch.count
    truth = np.full(given, np.nan)
    if probes:
        pb, pt = score_probes(batch.dim, F, batch.contact)
        batch = batch.joined(pb)
        mm = _stack(mm, min_mu(pb, backend=backend))
        truth = np.concatenate([truth, pt])
    return _audit(gf, batch, mm, truth, given, F, finger_radius)


def audit_probes(fn: Any, *, dim: int = 3, contact: str = "soft", friction: ArrayLike = GRASPNET_FRICTION, finger_radius: float = DEXNET_FINGER_RADIUS, backend: str = "direct") -> ScoreAudit:  # fmt: skip
    """The designed probes alone (`score_probes`): what an object set's report adds once to
    its per-object audits, the probes not depending on the object.

    Examples
    --------
    >>> def sign_blind(p, n, mu):  # |n . d| against mu, strict
    ...     d = np.subtract(p[1], p[0])
    ...     return all(abs(v[0] * d[1] - v[1] * d[0]) < mu * abs(np.dot(v, d)) for v in n)
    >>> a = audit_probes(sign_blind, dim=2, contact="hard", friction=(1.0, 0.5))
    >>> a.given, a.count, a.finding().pattern
    (0, 8, 'sign-blind')
    """
    F = check_friction_list(friction)
    gf = as_grasp_function(fn)
    pb, truth = score_probes(dim, F, contact)
    return _audit(gf, pb, min_mu(pb, backend=backend), truth, 0, F, finger_radius)


def _audit(gf: GraspFunction, batch: GraspBatch, mm: MinMu, truth: FloatArray, given: int, F: tuple[float, ...], finger_radius: float) -> ScoreAudit:  # fmt: skip
    """The scores of ``batch`` (its first ``given`` grasps the user's), their differences
    and the slips behind them."""
    U, raised = _ask(gf, batch, F)
    user = benchmark_score(U, F)
    exact = benchmark_score(exact_verdicts(mm, F, truth=truth), F)
    differ = np.flatnonzero(np.isfinite(user) & np.isfinite(exact) & (user != exact))
    causes: list[tuple[str, ...]] = [()] * batch.count
    in_model = np.zeros(batch.count, dtype=bool)
    model = None
    parameters: dict[str, str] = {}
    if differ.size:
        sub, u, e = batch.subset(differ), user[differ], exact[differ]
        # the line tests and what follows from mu* are closed forms; the references that
        # need their own programs are solved only when those leave a difference unexplained
        refs = _line_references(sub, F) + _derived_references(_rows(mm, differ), truth[differ], F, e, batch.contact, batch.dim)  # fmt: skip
        hits = [r.matches(u, F) for r in refs]
        model, most = _choose(refs, hits)
        found = _attribute(refs, hits, model, e)
        if most < SCORE_MATCH * differ.size or any(r is None for _, r, _ in found):
            more = _program_references(sub, F, finger_radius)
            refs, hits = refs + more, hits + [r.matches(u, F) for r in more]
            model, most = _choose(refs, hits)
            found = _attribute(refs, hits, model, e)
        used: dict[str, list[str]] = {}
        for g, (slips, r, own) in zip(differ.tolist(), found, strict=True):
            causes[g], in_model[g] = slips, own
            if r is not None and r.parameter is not None:
                used.setdefault(r.slips[0], []).append(r.parameter)
        for slip, params in used.items():  # the parameter that explains most of its grasps
            parameters[slip] = max(dict.fromkeys(params), key=params.count)
    log.info("scores of %s: %d grasps (%d probes), %d differ", gf.name, batch.count, batch.count - given, differ.size)  # fmt: skip
    return ScoreAudit(
        name=gf.name, source=gf.source, friction=F, user=user, exact=exact, min_mu=mm,
        causes=tuple(causes), in_model=in_model, model=model, parameters=parameters,
        errors=int(np.count_nonzero(raised[:given])), given=given, batch=batch,
    )  # fmt: skip


_PER_GRASP = ("mu_star", "lower", "upper", "attained", "method_code", "status_code", "probes", "solver_status", "gamma")  # fmt: skip


def _rows(mm: MinMu, idx: NDArray[np.intp]) -> MinMu:
    """mu* of the grasps ``idx`` only."""
    per: dict[str, Any] = {k: getattr(mm, k)[idx] for k in _PER_GRASP}
    return replace(mm, names=tuple(mm.names[i] for i in idx), **per)


def _stack(a: MinMu, b: MinMu) -> MinMu:
    """mu* of ``a``'s grasps then ``b``'s (``a``'s settings)."""
    per: dict[str, Any] = {k: np.concatenate([getattr(a, k), getattr(b, k)]) for k in _PER_GRASP}
    return replace(a, names=a.names + b.names, **per)
