"""Diagnosis of users' n-contact code: which known mistake its verdicts match best.

The external method's verdicts on the user's grasps plus probe grasps
(`dualgrasp.grasps.cases.random_grasps`, same dimension and contact model, n = 2..5)
are compared with references, each the correct answer to a *wrong* question:

- ``exact``: force closure with the batch's contact model and exact cones (SOCP): agreeing
  with it everywhere is the verdict ``agrees``;
- ``pyramid-k``: inscribed (or circumscribed) k-pyramids, k = 3..16 (LP): the k that fits
  best is reported;
- ``torque-blind``: force closure of the forces only (the torque rows of G dropped);
- ``hard-as-soft`` (hard batch, 3-D): the soft-contact answer (torsion the contacts cannot
  transmit); ``soft-as-hard`` (soft batch): the hard-contact answer (torsion forgotten);
- ``missing-atan``, ``mu-not-squared``, ``half-angle-as-full``: the exact cones at the
  friction coefficient of a flawed cone, μ' = tan θ'(μ), the same laws as for two contacts
  (:mod:`dualgrasp.diagnosis.friction`; grasps whose flawed cone is no cone, θ' ≥ 90°, are
  left out of that reference).

Agreement is the share of grasps, among those the method decided and whose reference is
not within GRASP_BAND of its boundary, with the same verdict. ``agrees`` when ``exact``
agrees on all. Otherwise the pattern is the best reference when it agrees on at least
``DIAGNOSIS_MATCH`` of them; a pyramid is named when it is the best and explains at least
``PYRAMID_EXPLAINS`` of the disagreements with ``exact``, because a user's pyramid laid out
in its own tangent frame (another phase of the edges) cannot match ours grasp by grasp,
only in how much of the cone it loses. A pyramid must also fit in *shape*: an inscribed
pyramid only loses grasps the exact cones hold, a circumscribed one only gains (at least
``DIAGNOSIS_MATCH`` of the disagreements with ``exact`` in that direction). Anything else is
``unexplained``, with the best reference as the closest. :meth:`GraspDiagnosis.finding` is
the verdict for the gate (:mod:`dualgrasp.diagnosis.gate`): any disagreement with the exact
cones outside the band is a finding.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import GRASP_BAND, GRASP_PROBES
from dualgrasp.config import GRASP_DIAGNOSIS_MATCH as DIAGNOSIS_MATCH
from dualgrasp.config import GRASP_HULL_MIN_GAINS as HULL_MIN_GAINS
from dualgrasp.config import GRASP_PYRAMID_EXPLAINS as PYRAMID_EXPLAINS
from dualgrasp.diagnosis.friction import FRICTION_PATTERNS, law_named
from dualgrasp.diagnosis.gate import EXAMPLES, Finding
from dualgrasp.diagnosis.hulls import HullFit, hull_fits, layout_distances, rank_deficient
from dualgrasp.diagnosis.patterns import GRASP_PATTERNS
from dualgrasp.grasps.base import GraspContext
from dualgrasp.grasps.min_mu import line_thresholds
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.grasps.solve import program_verdicts
from dualgrasp.methods.grasp_external import ExternalGraspMethod, GraspFunction

__all__ = ["DIAGNOSIS_MATCH", "GRASP_PATTERNS", "PYRAMID_KS", "GraspDiagnosis", "diagnose_grasp_function", "grasp_references", "probe_batch"]  # fmt: skip

#: Pyramid sizes tried by the ``pyramid-k`` pattern.
PYRAMID_KS = tuple(range(3, 17))
#: Failing grasps listed per method (all of them are in ``failures`` of the JSON).
FAILURES_SHOWN = 20


@dataclass(frozen=True)
class GraspDiagnosis:
    """What an external n-contact method's verdicts match (see the module docstring)."""

    name: str
    pattern: str
    agreement: dict[str, float]
    best: str
    k: int | None
    pyramid: str | None
    grasps: int
    disagree_with_exact: int
    examples: list[str] = field(default_factory=list)
    errors: int = 0
    #: Grasps compared with the exact cones (decided, outside the band), and how many of
    #: those differ: the gate's disagreements.
    compared: int = 0
    disagreements: int = 0
    #: Share of those disagreements the named reference explains (None: none to explain).
    explained: float | None = None
    #: Why the best reference is not named, for ``unexplained``.
    why: str | None = None
    #: Every grasp that differs from the exact cones outside the band, worst first (the
    #: largest |t| of the exact program): grasp, index, n, mu, method, exact, t, the best
    #: reference's name and verdict, and source (``grasp``: the user's, or ``probe``).
    failures: list[dict[str, Any]] = field(default_factory=list)
    #: Errors on the user's grasps (the rest on the probes).
    errors_given: int = 0
    #: The best reference other than the exact cones (the hint of ``unexplained``).
    closest: str | None = None
    #: Patterns named beside ``pattern`` (a hull test's combination: pyramid-k with
    #: pyramid-phase, closed-hull, rank-blind), and each named pattern's parameter.
    also: tuple[str, ...] = ()
    parameters: dict[str, str] = field(default_factory=dict)
    #: Its verdict on each of the user's grasps (None: undecided).
    verdicts: tuple[bool | None, ...] = ()

    def verdict_of(self, g: int) -> bool | None:
        """Its verdict on the user's grasp ``g`` (None: undecided)."""
        return self.verdicts[g]

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name, "pattern": self.pattern, "best": self.best, "k": self.k,
            "pyramid": self.pyramid, "grasps": self.grasps,
            "disagree_with_exact": self.disagree_with_exact, "examples": self.examples,
            "errors": self.errors, "agreement": self.agreement, "compared": self.compared,
            "disagreements": self.disagreements, "explained": self.explained, "why": self.why,
            "failures": self.failures, "closest": self.closest, "also": list(self.also),
            "parameters": dict(self.parameters), "finding": self.finding().to_dict(),
        }  # fmt: skip

    def _parameter(self) -> str | None:
        if self.parameters:
            return "; ".join(self.parameters[p] for p in (self.pattern, *self.also) if p in self.parameters) or None  # fmt: skip
        return f"k = {self.k}, {self.pyramid}" if self.pattern == "pyramid-k" else None

    def describe(self) -> str:
        if self.pattern == "agrees" and not self.compared:
            return f"{self.name}: no verdict on any of the {self.grasps:,} grasps outside the band"
        if self.pattern == "agrees":
            return f"{self.name}: agrees with the exact cones on all {self.grasps:,} grasps"
        extra = f" ({self._parameter()})" if self._parameter() else ""
        why = f"; not named: {self.why}" if self.why else ""
        return (
            f"{self.name}: {self.pattern}{extra}: matches {self.best} on "
            f"{self.agreement[self.best]:.1%} of the grasps, the exact cones on "
            f"{self.agreement['exact']:.1%} ({self.disagree_with_exact:,} differ; e.g. {', '.join(self.examples[:3])}){why}"
        )

    def finding(self) -> Finding:
        """The verdict on this method for the gate (:mod:`dualgrasp.diagnosis.gate`)."""
        closest = None
        near = self.best if self.best != "exact" else self.closest
        if self.pattern == "unexplained" and near is not None:
            closest = f"{near} agrees on {self.agreement[near]:.1%} of the grasps"
            closest += f", but {self.why}" if self.why else f", fewer than the {DIAGNOSIS_MATCH:.1%} a pattern needs"  # fmt: skip
        return Finding(
            method=self.name,
            source="grasps",
            pattern=None if self.pattern == "agrees" else self.pattern,
            parameter=self._parameter(),
            also=self.also,
            explained=self.explained,
            disagreements=self.disagreements,
            compared=self.compared,
            errors=self.errors_given,
            closest=closest,
            examples=tuple(_failure_words(f) for f in self.failures[:EXAMPLES]),
        )


def _failure_words(f: dict[str, Any]) -> str:
    """One failing grasp in words."""

    def yes(v: Any) -> str:
        return "-" if v is None else "yes" if v else "no"

    return (
        f"grasp {f['grasp']} (n = {f['n']}, mu = {f['mu']:.3g}): method {yes(f['method'])}, "
        f"exact cones {yes(f['exact'])}" + (f", {f['best_name']} {yes(f['best'])}" if f.get("best_name") else "")
    )  # fmt: skip


def probe_batch(batch: GraspBatch, count: int = 1500, seed: int = 0) -> GraspBatch:
    """Random probe grasps of the batch's dimension and contact model (n = 2..5)."""
    from dualgrasp.grasps.cases import random_grasps

    return random_grasps(
        count, dim=batch.dim, seed=seed, contact=batch.contact, mu_range=(0.2, 1.0)
    )


def _concat(a: GraspBatch, b: GraspBatch) -> GraspBatch:
    pts = [a.grasp(g)[0] for g in range(a.count)] + [b.grasp(g)[0] for g in range(b.count)]
    nrm = [a.grasp(g)[1] for g in range(a.count)] + [b.grasp(g)[1] for g in range(b.count)]
    names = list(a.names) + [f"probe-{g}" for g in range(b.count)]
    gamma = np.concatenate([a.gamma, b.gamma]) if a.contact == "soft" else None
    return GraspBatch.from_lists(pts, nrm, np.concatenate([a.mu, b.mu]), contact=a.contact, gamma=gamma, names=names)  # fmt: skip


def grasp_references(batch: GraspBatch, *, pyramids: bool = True, laws: bool = True) -> dict[str, tuple[NDArray[np.int8], NDArray[np.float64]]]:  # fmt: skip
    """Each reference's verdicts and signed values on ``batch`` at its own mu: ``exact``,
    then the wrong questions of the module docstring (the score audit asks them at each
    entry of a friction list, `dualgrasp.diagnosis.scores`, and derives the pyramids' and the
    friction laws' from mu* instead: ``pyramids`` and ``laws`` False leave them out)."""
    refs: dict[str, tuple[NDArray[np.int8], NDArray[np.float64]]] = {}
    v, t, _ = program_verdicts("socp", batch)
    refs["exact"] = (v, t)
    if pyramids and batch.dim == 3 and batch.contact != "frictionless":
        for kind in ("inscribed", "circumscribed"):
            for k in PYRAMID_KS:
                v, t, _ = program_verdicts("lp", batch, k=k, pyramid=kind)
                refs[f"pyramid-{k}-{kind}"] = (v, t)
    v, t, _ = program_verdicts("socp", batch, force_only=True)
    refs["torque-blind"] = (v, t)
    if batch.dim == 3 and batch.contact == "hard":
        v, t, _ = program_verdicts("socp", batch.with_contact("soft"))
        refs["hard-as-soft"] = (v, t)
    if batch.dim == 3 and batch.contact == "soft":
        v, t, _ = program_verdicts("socp", batch.with_contact("hard"))
        refs["soft-as-hard"] = (v, t)
    if laws and batch.contact != "frictionless":
        for pattern in FRICTION_PATTERNS:
            refs[pattern] = _flawed_cones(batch, pattern)
    return refs


def _flawed_cones(batch: GraspBatch, pattern: str) -> tuple[NDArray[np.int8], NDArray[np.float64]]:  # fmt: skip
    """The exact cones at a flawed cone's μ' (undecided where that cone is no cone)."""
    mu = law_named(pattern).mu(batch.mu)
    cone = np.isfinite(mu)
    v, t, _ = program_verdicts("socp", batch.with_mu(np.where(cone, mu, batch.mu)))
    v = np.where(cone, v, -1).astype(np.int8)
    return v, np.where(cone, t, np.nan)


def _ask(user: ExternalGraspMethod, batch: GraspBatch) -> tuple[NDArray[np.int8], int]:
    """The user's verdicts on ``batch`` and how many grasps raised."""
    r = user.evaluate(GraspContext(batch))
    return r.verdict, int(np.count_nonzero(r.status_code == r.status.index("raised")))


def diagnose_grasp_function(gf: GraspFunction, batch: GraspBatch, *, probes: int = GRASP_PROBES, seed: int = 0) -> GraspDiagnosis:  # fmt: skip
    """Run ``gf`` on ``batch`` and the probes; name the pattern its verdicts follow."""
    extra = probe_batch(batch, probes, seed) if probes else None
    full = _concat(batch, extra) if extra is not None else batch
    # The user's grasps and the probes asked apart: errors on the user's grasps are named.
    user = ExternalGraspMethod(gf)  # the user's code under the oracle interface
    mine, errors_given = _ask(user, batch)
    errors = errors_given
    if extra is not None:
        more, e = _ask(user, extra)
        mine, errors = np.concatenate([mine, more]), errors + e
    refs = grasp_references(full)
    decided = mine >= 0
    agreement: dict[str, float] = {}
    clear_of: dict[str, NDArray[np.bool_]] = {}
    for name, (v, t) in refs.items():
        with np.errstate(invalid="ignore"):
            clear = decided & (v >= 0) & ~(np.abs(t) < GRASP_BAND)
        clear_of[name] = clear
        agreement[name] = float(np.mean(mine[clear] == v[clear])) if clear.any() else float("nan")
    order = list(refs)  # exact first: a tie goes to "agrees"
    best = max(order, key=lambda n: (np.nan_to_num(agreement[n], nan=-1.0), -order.index(n)))
    ex_v, ex_t = refs["exact"]
    differ = np.flatnonzero(decided & (ex_v >= 0) & (mine != ex_v))
    wrong = clear_of["exact"] & (mine != ex_v)  # the gate's disagreements
    # The closest wrong question (not the right one): the hint when nothing is named.
    others = [n for n in order if n != "exact"]
    closest = max(others, key=lambda n: (np.nan_to_num(agreement[n], nan=-1.0), -order.index(n)))  # fmt: skip
    why = None
    if not wrong.any():
        pattern = "agrees"
        best = "exact"
    elif best != "exact" and agreement[best] >= DIAGNOSIS_MATCH:
        pattern = "pyramid-k" if best.startswith("pyramid-") else best
    elif best.startswith("pyramid-") and (agreement[best] - agreement["exact"]) >= PYRAMID_EXPLAINS * (1.0 - agreement["exact"]):  # fmt: skip
        pattern = "pyramid-k"
    else:
        pattern = "unexplained"
    if pattern == "pyramid-k":
        why = _pyramid_shape(best, mine, ex_v, wrong)
        pattern = "unexplained" if why else pattern
    also: tuple[str, ...] = ()
    parameters: dict[str, str] = {}
    if pattern == "unexplained":  # the wrench hull's wrong questions, fitted only when needed
        hull = _hull_step(full, mine, decided, gf.kind == "metric", refs, agreement, clear_of, order)  # fmt: skip
        if hull is not None:
            best, pattern, also, parameters = hull
            why = None
    k = pyr = None
    if best.startswith("pyramid-") and not parameters:
        _, ks, pyr = best.split("-")
        k = int(ks)
    bv = refs[best][0]
    explained = None
    if wrong.any() and pattern != "agrees":
        explained = float(np.mean(mine[wrong] == bv[wrong]))
    return GraspDiagnosis(
        name=gf.name, pattern=pattern, agreement=agreement, best=best, k=k, pyramid=pyr,
        grasps=full.count, disagree_with_exact=int(differ.size),
        examples=[full.names[g] for g in differ[:5]], errors=errors,
        compared=int(clear_of["exact"].sum()), disagreements=int(wrong.sum()),
        explained=explained, why=why, errors_given=errors_given, closest=closest,
        failures=_failures(full, batch.count, mine, ex_v, ex_t, best, bv, wrong),
        verdicts=tuple(None if x < 0 else bool(x) for x in mine[: batch.count].tolist()),
        also=also, parameters=parameters,
    )  # fmt: skip


def _hull_step(
    full: GraspBatch, mine: NDArray[np.int8], decided: NDArray[np.bool_], metric: bool,
    refs: dict[str, tuple[NDArray[np.int8], NDArray[np.float64]]], agreement: dict[str, float],
    clear_of: dict[str, NDArray[np.bool_]], order: list[str],
) -> tuple[str, str, tuple[str, ...], dict[str, str]] | None:  # fmt: skip
    """The hull patterns (:mod:`dualgrasp.diagnosis.hulls`) when they explain the verdicts:
    (best reference, pattern, also, parameters), the references added to ``refs``."""
    new: list[tuple[str, NDArray[np.int8], NDArray[np.float64], HullFit | None]] = []
    two = full.sizes == 2
    if two.any() and not decided[~two].any():  # a two-contact test: the line test's questions
        P, N = full.stacked(np.flatnonzero(two))
        thr = line_thresholds(P, N)
        for name, t_line in (("antipodal-only", np.minimum(thr["squeeze"], thr["spread"])), ("antipodal-only+sign-blind", thr["axis"])):  # fmt: skip
            v = np.full(full.count, -1, dtype=np.int8)
            v[two] = (full.mu[two] >= t_line).astype(
                np.int8
            )  # their closed cone (alpha <= atan mu)
            new.append((name, v, np.ones(full.count), None))
    if full.contact == "soft" and full.dim == 3:
        new.append(("free-torsion", np.ones(full.count, dtype=np.int8), np.ones(full.count), None))
    flat = rank_deficient(full)
    distances = layout_distances(full)
    for fit in hull_fits(distances, mine)[:1]:
        t = np.where(np.isfinite(fit.distance), fit.threshold - fit.distance, np.nan)
        new.append(("closed-hull", fit.verdict, t, fit))
    # the same test where a flat hull (rank G < D) is refused: fitted on the full-rank grasps
    for fit in hull_fits(distances, np.where(flat, -1, mine).astype(np.int8))[:1]:
        t = np.where(np.isfinite(fit.distance), fit.threshold - fit.distance, np.nan)
        new.append(
            ("closed-hull-full-rank", np.where(flat, 0, fit.verdict).astype(np.int8), t, fit)
        )
    for name, v, t, _ in new:
        refs[name] = (v, t)
        clear = decided & (v >= 0)
        clear_of[name] = clear
        agreement[name] = float(np.mean(mine[clear] == v[clear])) if clear.any() else float("nan")
        order.append(name)
    name, v, _, chosen = max(new, key=lambda x: np.nan_to_num(agreement[x[0]], nan=-1.0))
    if not agreement[name] >= DIAGNOSIS_MATCH:
        return None
    # each of these patterns *gains* grasps (a tolerance, a flat hull, free torsion, a line):
    # named only on the evidence of a few that the code accepts and the exact cones refuse
    ex_v, ex_t = refs["exact"]
    with np.errstate(invalid="ignore"):
        gains = decided & (mine == 1) & (ex_v == 0) & ~(np.abs(ex_t) < GRASP_BAND)
    if np.count_nonzero(gains & (v == 1)) < HULL_MIN_GAINS:
        return None
    accepted_flat = bool(np.any((mine == 1) & flat))
    if name.startswith("antipodal-only"):
        parts, params = name.split("+"), {"antipodal-only": "the two contacts' line inside both cones, in place of force closure"}  # fmt: skip
    elif chosen is None:
        parts, params = ["free-torsion"], {"free-torsion": "torsion columns without normal force: every soft grasp closes"}  # fmt: skip
    else:
        lay = chosen.layout
        parts, params = [], {}
        if full.dim == 3 and full.contact != "frictionless":
            parts.append("pyramid-k")
            params["pyramid-k"] = f"k = {lay.edges}, inscribed"
            if lay.frame != "dualgrasp":
                parts.append("pyramid-phase")
                params["pyramid-phase"] = f"the {lay.frame} tangent frame"
        word = "positive-on-boundary" if metric else "closed-hull"
        parts.append(word)
        edges = "edges n + mu t" if not lay.unit_edges else "unit edges"
        scale = "torques / rho" if lay.torque_scale is None else f"torques x {lay.torque_scale:g}"
        params[word] = f"{chosen.tolerance()}, {edges}, {scale}"
    if accepted_flat:
        parts.append("rank-blind")
        params["rank-blind"] = "closure on grasps whose grasp matrix has rank < D"
    return name, parts[0], tuple(parts[1:]), params


def _pyramid_shape(best: str, mine: NDArray[np.int8], exact: NDArray[np.int8], wrong: NDArray[np.bool_]) -> str | None:  # fmt: skip
    """None when the disagreements with the exact cones go the pyramid's way (an inscribed
    pyramid loses grasps, a circumscribed one gains them), else why not."""
    if not wrong.any():
        return None
    inscribed = best.endswith("inscribed")
    lost = float(np.mean(mine[wrong] == 0))
    share = lost if inscribed else 1.0 - lost
    if share >= DIAGNOSIS_MATCH:
        return None
    way = "lost grasps (an inscribed pyramid only loses)" if inscribed else "gained grasps (a circumscribed pyramid only gains)"  # fmt: skip
    return f"only {share:.1%} of its disagreements with the exact cones are {way}"


def _failures(
    full: GraspBatch,
    given: int,
    mine: NDArray[np.int8],
    exact: NDArray[np.int8],
    t: NDArray[np.float64],
    best: str,
    bv: NDArray[np.int8],
    wrong: NDArray[np.bool_],
) -> list[dict[str, Any]]:
    """The grasps that differ from the exact cones outside the band, worst first (the
    largest |t|: where the exact answer is least in doubt)."""
    idx = np.flatnonzero(wrong)
    idx = idx[np.argsort(-np.abs(np.nan_to_num(t[idx])), kind="stable")]

    def verdict(x: int) -> bool | None:
        return None if x < 0 else bool(x)

    return [
        {
            "grasp": full.names[g], "index": int(g), "n": int(full.sizes[g]), "mu": float(full.mu[g]),
            "method": verdict(int(mine[g])), "exact": verdict(int(exact[g])), "t": float(t[g]),
            "best_name": None if best == "exact" else best, "best": None if best == "exact" else verdict(int(bv[g])),
            "source": "grasp" if g < given else "probe",
        }
        for g in idx.tolist()
    ]  # fmt: skip
