"""The bug patterns: what each predicts, how well it fits a method, and which one is named.

Each pattern (:data:`PATTERNS`, described in :mod:`dualgrasp.diagnosis.diagnose`) becomes one
or more :class:`Candidate` predictions of a method's verdicts, computed from the pairs'
:class:`~dualgrasp.diagnosis.geometry.PairAngles`; :func:`scored_candidates` scores them all
against a :class:`Comparison` of the method with the reference, and :func:`choose` names the
pattern (with up to two more) that explains the disagreements, or none.

A pattern is named only when it fits in *shape* as well as in count. The pairs fall into
:class:`Groups`, one per source and cone (the sampled pairs at the check's angle, the probes
at each of their μ): in every group the named patterns together must explain the
disagreements (at least :data:`EXPLAIN_MIN` of them), each must have the disagreements it
predicts there (:data:`COVERAGE_MIN`), and a ``tolerance`` must widen the cone by the same
amount in every group (:func:`widening`): a slip whose widening grows with μ, such as a
missing ``atan``, is not a tolerance however well one threshold fits the count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import DIAGNOSIS_COVERAGE_MIN as _COVERAGE_DEFAULT
from dualgrasp.config import DIAGNOSIS_EXPLAIN_MIN as EXPLAIN_MIN
from dualgrasp.config import DIAGNOSIS_HINT_COVERAGE as _HINT_COVERAGE
from dualgrasp.config import DIAGNOSIS_ROUNDING as _ROUNDING
from dualgrasp.config import DIAGNOSIS_SAME_DEPTH as _SAME_DEPTH
from dualgrasp.diagnosis.friction import FRICTION_PATTERNS, LAWS
from dualgrasp.diagnosis.geometry import PairAngles, combine, decide

__all__ = [
    "PATTERNS",
    "GRASP_PATTERNS",
    "SCORE_PATTERNS",
    "EXPLAIN_MIN",
    "COVERAGE_MIN",
    "TOLERANCE_MAX",
    "GROUP_MIN",
    "Candidate",
    "Choice",
    "Comparison",
    "Groups",
    "compare",
    "groups_of",
    "fixed_candidates",
    "tolerance_candidates",
    "scored_candidates",
    "widening",
    "choose",
    "fits",
]

#: Pattern names, in the order of preference when two predict the same verdicts (a law
#: with no free parameter before the fitted tolerance).
PATTERNS: tuple[str, ...] = (
    "closed-cone",
    "missing-atan",
    "mu-not-squared",
    "half-angle-as-full",
    "tolerance",
    "sign-blind",
    "squeeze-only",
    "two-sided",
    "inverted-normals",
    "degrees-radians",
    "unexplained",
)
#: Every verdict of the n-contact diagnosis (``agrees``: no disagreement;
#: :mod:`dualgrasp.diagnosis.grasps` fits them): here, beside the planar ones, so that the
#: finding rule (:mod:`dualgrasp.diagnosis.gate`) knows every name without importing grasps.
GRASP_PATTERNS: tuple[str, ...] = (
    "agrees", "pyramid-k", "torque-blind", "hard-as-soft", "soft-as-hard", *FRICTION_PATTERNS,
    "closed-hull", "positive-on-boundary", "rank-blind", "free-torsion", "pyramid-phase",
    "antipodal-only", "sign-blind", "unexplained",
)  # fmt: skip
#: The slips a friction-list scorer's scores are explained by (dualgrasp.diagnosis.scores), in
#: the order they are tried and listed: the two-contact line test and its modifiers first,
#: then the cone, the torsion model and the n-contact diagnosis's wrong questions.
SCORE_PATTERNS: tuple[str, ...] = (
    "antipodal-only",
    "sign-blind",
    "squeeze-only",
    "closed-cone",
    "pyramid-k",
    "torsion-model",
    "torque-blind",
    "hard-as-soft",
    "soft-as-hard",
    *FRICTION_PATTERNS,
    "unexplained",
)
#: Share of a pattern's own predicted disagreements the method must have.
COVERAGE_MIN: dict[str, float] = {"closed-cone": 0.0}
#: Largest tolerance still called "small", per unit.
TOLERANCE_MAX: dict[str, float] = {"rad": 0.05, "epsilon": 0.05}
#: A group's coverage is judged where the pattern predicts at least this many disagreements
#: (fewer is one pair's rounding, not a shape).
GROUP_MIN = 3

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Verdicts = NDArray[np.int8]


# --------------------------------------------------------------------------------------
# The method beside the reference
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Comparison:
    """A method's verdicts beside the reference's, per row of a :class:`PairAngles`.

    Attributes
    ----------
    verdict : int8 (M,)
        The method's: 1 force closure, 0 not, -1 undecided.
    margin : float (M,)
        The reference's margin in the check's mode (radians).
    ref : int8 (M,)
        The reference's verdict; -1 within the band or NaN.
    boundary : bool (M,)
        Valid sampled pairs within the band of the reference's boundary.
    use : bool (M,)
        Pairs compared: valid, and both decide.
    dis : bool (M,)
        Compared pairs where the method and the reference differ.
    """

    verdict: Verdicts
    margin: FloatArray
    ref: Verdicts
    boundary: BoolArray
    use: BoolArray
    dis: BoolArray


def compare(g: PairAngles, verdict: Verdicts, mode: str) -> Comparison:
    """The method's ``verdict`` against the closed-form reference in ``mode``."""
    margin = combine(mode, g.squeeze, g.spread)
    ref = decide(margin, g.width)
    with np.errstate(invalid="ignore"):
        boundary = g.valid & ~g.probe & (np.abs(margin) < g.width)
    use = g.valid & (ref >= 0) & (verdict >= 0)
    return Comparison(verdict, margin, ref, boundary, use, use & (verdict != ref))


# --------------------------------------------------------------------------------------
# Candidates: one prediction each
# --------------------------------------------------------------------------------------


@dataclass
class Candidate:
    """One pattern's (or one variant's) predicted verdicts, and its fit once scored."""

    pattern: str
    variant: str | None
    prediction: Verdicts
    extra: dict[str, Any] | None = None
    explained: float = 0.0
    coverage: float | None = None
    fit: float = 0.0
    predicted: int = 0
    ok: BoolArray | None = None
    #: Why the candidate does not fit in shape (None: it does); see :func:`shape_problem`.
    shape: str | None = None
    #: For ``tolerance``: its unit's depth per pair (positive outside force closure).
    depth: FloatArray | None = None

    def key(self) -> tuple[float, float, float, int]:
        return (
            self.explained,
            -1.0 if self.coverage is None else self.coverage,
            self.fit,
            -PATTERNS.index(self.pattern),
        )

    def eligible(self) -> bool:
        need = COVERAGE_MIN.get(self.pattern, _COVERAGE_DEFAULT)
        return self.coverage is not None and self.predicted > 0 and self.coverage >= need

    @property
    def matches(self) -> BoolArray:
        """Pairs where the prediction is open or equals the method's verdict (once scored)."""
        if self.ok is None:
            raise RuntimeError(f"candidate {self.pattern} is not scored")
        return self.ok


def fixed_candidates(g: PairAngles, mode: str) -> list[Candidate]:
    """Every pattern but ``tolerance``, one candidate per distinct prediction."""
    th, a1, a2, w = g.theta, g.a1, g.a2, g.width
    b1, b2 = np.pi - a1, np.pi - a2
    ref_margin = combine(mode, g.squeeze, g.spread)
    out = [
        Candidate("sign-blind", None, decide(g.dual, w)),
        Candidate("squeeze-only", None, decide(g.squeeze, w)),
        Candidate("closed-cone", None, decide(ref_margin, w, closed=True)),
    ]
    if mode != "any":
        out.append(Candidate("two-sided", None, decide(np.maximum(g.squeeze, g.spread), w)))
    # Negated normals: angle(d, -n) = π - angle(d, n).
    first_sq, first_sp = th - np.maximum(b1, b2), th - np.maximum(a1, a2)
    inverted = (
        ("both normals", combine(mode, g.spread, g.squeeze)),
        ("both normals, squeeze test (a spread-only test)", g.spread),
        ("normal of contact 1", combine(mode, first_sq, first_sp)),
        ("normal of contact 2", combine(mode, first_sp, first_sq)),
        ("normal of contact 1, squeeze test", first_sq),
        ("normal of contact 2, squeeze test", first_sp),
    )
    for variant, margin in inverted:
        out.append(Candidate("inverted-normals", variant, decide(margin, w)))
    for variant, new in (
        ("theta*pi/180", th * (np.pi / 180.0)),
        ("theta*180/pi capped at 90 deg", np.minimum(th * (180.0 / np.pi), np.pi / 2)),
        ("theta*180/pi", th * (180.0 / np.pi)),
    ):
        margin = combine(mode, g.squeeze - th + new, g.spread - th + new)
        out.append(Candidate("degrees-radians", variant, decide(margin, w)))
    out += friction_candidates(g, mode)
    # Keep one candidate per distinct prediction (the first, in order of preference).
    seen: list[Verdicts] = []
    unique = []
    for c in sorted(out, key=lambda c: PATTERNS.index(c.pattern)):
        if any(np.array_equal(c.prediction, s) for s in seen):
            continue
        seen.append(c.prediction)
        unique.append(c)
    return unique


def friction_candidates(g: PairAngles, mode: str) -> list[Candidate]:
    """The laws of :mod:`dualgrasp.diagnosis.friction` (``missing-atan``, ``mu-not-squared``,
    ``half-angle-as-full``): the squeeze and spread margins with each contact's margin read
    at the flawed cone, at each pair's own μ = tan θ.

    Squeezing, contact 1 pushes along the chord d (angle a1 from its normal) and contact 2
    along -d (angle π - a2); spreading, the reverse.
    """
    mu = np.tan(g.theta)
    b1, b2 = np.pi - g.a1, np.pi - g.a2
    width = np.maximum(g.width, _ROUNDING)
    out = []
    with np.errstate(invalid="ignore"):
        for law in LAWS:
            sq = np.minimum(law.contact_margin(g.a1, mu), law.contact_margin(b2, mu))
            sp = np.minimum(law.contact_margin(b1, mu), law.contact_margin(g.a2, mu))
            out.append(Candidate(law.pattern, law.variant, decide(combine(mode, sq, sp), width)))
    return out


def _depths(g: PairAngles, mode: str, ref: Verdicts) -> dict[str, FloatArray]:
    """How far outside force closure each pair is, per unit (positive outside)."""
    rad = -combine(mode, g.squeeze, g.spread)
    eps = -g.seps.copy()
    if mode != "any":
        # The hull contains the origin, but the mode forbids the orientation: not a near miss.
        with np.errstate(invalid="ignore"):
            eps[(ref == 0) & (g.seps > 0)] = np.inf
    return {"rad": rad, "epsilon": eps}


def tolerance_candidates(g: PairAngles, mode: str, cmp: Comparison) -> list[Candidate]:
    """``tolerance`` in each unit in which the method accepts small misses."""
    ref, verdict, use = cmp.ref, cmp.verdict, cmp.use
    out = []
    extra = use & (verdict == 1) & (ref == 0)
    for unit, depth in _depths(g, mode, ref).items():
        with np.errstate(invalid="ignore"):
            near = extra & np.isfinite(depth) & (depth > 0) & (depth <= TOLERANCE_MAX[unit])
        if not near.any():
            continue
        tau = float(depth[near].max())
        with np.errstate(invalid="ignore"):
            deeper = use & (ref == 0) & (verdict == 0) & (depth > tau)
            upper = float(depth[deeper].min()) if deeper.any() else None
            pred = ref.copy()
            miss = ref == 0
            pred[miss & (depth > 0) & (depth <= tau)] = 1
            pred[miss & (depth == 0)] = -1
            pred[miss & ~np.isfinite(depth)] = 0
            rad_depth = -combine(mode, g.squeeze, g.spread)
        info = {
            "unit": unit,
            "value": tau,
            "upper": upper,
            "accepted_misses": int(near.sum()),
            "deepest_rad": float(np.nanmax(rad_depth[near])),
        }
        out.append(Candidate("tolerance", unit, pred.astype(np.int8), info, depth=depth))
    return out


def _score(c: Candidate, cmp: Comparison) -> None:
    p, verdict, ref, use, dis = c.prediction, cmp.verdict, cmp.ref, cmp.use, cmp.dis
    ok = (p == -1) | (p == verdict)
    nd = int(dis.sum())
    c.explained = float((dis & ok).sum() / nd) if nd else 1.0
    pred = use & (p >= 0) & (p != ref)
    c.predicted = int(pred.sum())
    c.coverage = float((pred & (verdict == p)).sum() / c.predicted) if c.predicted else None
    nu = int(use.sum())
    c.fit = float((use & ok).sum() / nu) if nu else 1.0
    c.ok = ok


def scored_candidates(
    g: PairAngles, mode: str, cmp: Comparison, kind: str, groups: Groups | None = None
) -> list[Candidate]:
    """Every candidate, scored and tested in shape (:func:`shape_problem`, over ``groups``,
    default :func:`groups_of`); a ``tolerance`` candidate's ``extra`` lists both units'
    estimates under ``estimates`` and its widening per group under ``widening``."""
    groups = groups_of(g) if groups is None else groups
    tol = tolerance_candidates(g, mode, cmp)
    # Equal fits in both units (max() keeps the first): a metric's tolerance in its own unit.
    preferred = "epsilon" if kind == "metric" else "rad"
    tol.sort(key=lambda c: c.variant != preferred)
    cands = fixed_candidates(g, mode) + tol
    for c in cands:
        _score(c, cmp)
        c.shape = shape_problem(c, cmp, groups)
    estimates = {
        c.variant: {
            "value": c.extra["value"],
            "upper": c.extra["upper"],
            "explained": c.explained,
            "coverage": c.coverage,
            "shape": c.shape,
            "widening": c.extra.get("widening"),
        }
        for c in tol
        if c.extra
    }
    for c in tol:
        if c.extra is not None:
            c.extra["estimates"] = estimates
    return cands


# --------------------------------------------------------------------------------------
# Shape: the same fit in every group of pairs
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Groups:
    """The rows of a :class:`PairAngles` by source and cone: ``ids`` (M,) numbers each row's
    group, ``labels`` names each group (``sampled pairs at mu 0.577``, ``probes at mu 2``)."""

    ids: NDArray[np.intp]
    labels: tuple[str, ...]

    def masks(self) -> list[tuple[str, BoolArray]]:
        """Each group's label and rows."""
        return [(label, self.ids == k) for k, label in enumerate(self.labels)]


def groups_of(g: PairAngles) -> Groups:
    """One group per (source, cone half-angle): the sampled pairs, then the probes by μ.

    Examples
    --------
    >>> from dualgrasp.diagnosis.probes import probe_pairs
    >>> pr = probe_pairs()
    >>> rows = PairAngles.concat([_angles(pr, mu) for mu in (0.5, 1.0)])
    >>> groups_of(rows).labels
    ('probes at mu 0.5', 'probes at mu 1')
    """
    keys = sorted(set(zip(g.probe.tolist(), np.round(g.theta, 12).tolist(), strict=True)))
    ids = np.empty(len(g.theta), dtype=np.intp)
    labels = []
    rounded = np.round(g.theta, 12)
    for k, (probe, theta) in enumerate(keys):
        ids[(g.probe == probe) & (rounded == theta)] = k
        where = "probes" if probe else "sampled pairs"
        labels.append(f"{where} at mu {math.tan(theta):.3g}")
    return Groups(ids, tuple(labels))


def _angles(pr: Any, mu: float) -> PairAngles:
    """The probes of one μ as :class:`PairAngles` (for the examples)."""
    from dualgrasp.diagnosis.geometry import pair_angles

    k = np.flatnonzero(pr.mu == mu)
    return pair_angles(pr.p1[k], pr.n1[k], pr.p2[k], pr.n2[k], math.atan(mu), width=0.0, probe=True)  # fmt: skip


def widening(
    depth: FloatArray, cmp: Comparison, groups: Groups, accepted: BoolArray | None = None
) -> tuple[bool, dict[str, tuple[float, float]]]:
    """Is there one tolerance, the same in every group, that explains the accepted misses?

    In each group the widening lies between the deepest accepted miss (``lo``) and the
    shallowest rejected one (``hi``); one widening fits every group when the largest ``lo``
    is at most the smallest ``hi`` (up to rounding: the same depth accepted in one group and
    rejected in another is not evidence). ``accepted`` restricts the accepted misses (those a
    primary pattern leaves, when the tolerance comes under ``also``).

    Returns
    -------
    (bool, dict)
        Whether one widening fits, and ``(lo, hi)`` per group that has misses.
    """
    with np.errstate(invalid="ignore"):
        miss = cmp.use & (cmp.ref == 0) & np.isfinite(depth) & (depth > 0)
    acc = miss & (cmp.verdict == 1)
    if accepted is not None:
        acc &= accepted
    rej = miss & (cmp.verdict == 0)
    per: dict[str, tuple[float, float]] = {}
    for label, sel in groups.masks():
        a, r = acc & sel, rej & sel
        if a.any() or r.any():
            per[label] = (float(depth[a].max()) if a.any() else 0.0, float(depth[r].min()) if r.any() else math.inf)  # fmt: skip
    if not per:
        return True, per
    lo = max(v[0] for v in per.values())
    hi = min(v[1] for v in per.values())
    return lo <= hi * (1.0 + _SAME_DEPTH), per


def _widening_words(unit: str, per: dict[str, tuple[float, float]]) -> str:
    u = " rad" if unit == "rad" else " in signed epsilon"
    parts = []
    for label, (lo, hi) in per.items():
        if lo > 0:
            top = "" if math.isinf(hi) else f" to {hi:.3g}"
            parts.append(f"{lo:.3g}{top}{u} for the {label}")
    return "its widening is not the same at every mu and angle: " + "; ".join(parts)


def shape_problem(c: Candidate, cmp: Comparison, groups: Groups, accepted: BoolArray | None = None) -> str | None:  # fmt: skip
    """Why ``c`` does not fit in shape, or None.

    In each group where ``c`` predicts at least :data:`GROUP_MIN` disagreements the method
    must have its share :data:`COVERAGE_MIN` of them; a ``tolerance`` must also pass
    :func:`widening` (on the accepted misses ``accepted``, default all).
    """
    if c.ok is None:
        raise RuntimeError(f"candidate {c.pattern} is not scored")
    if c.pattern == "tolerance" and c.depth is not None:  # first: the tolerance's own shape
        ok, per = widening(c.depth, cmp, groups, accepted)
        if c.extra is not None and accepted is None:
            c.extra["widening"] = {k: [v[0], None if math.isinf(v[1]) else v[1]] for k, v in per.items()}  # fmt: skip
        if not ok:
            return _widening_words(str(c.variant), per)
    need = COVERAGE_MIN.get(c.pattern, _COVERAGE_DEFAULT)
    p, verdict = c.prediction, cmp.verdict
    pred = cmp.use & (p >= 0) & (p != cmp.ref)
    for label, sel in groups.masks():
        n = int((pred & sel).sum())
        if n >= GROUP_MIN:
            has = int((pred & sel & (verdict == p)).sum())
            if has < need * n:
                return f"for the {label} it predicts {n:,} disagreements, of which the method has {has:,}"  # fmt: skip
    return None


# --------------------------------------------------------------------------------------
# Choosing
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Choice:
    """The named pattern, the ones under ``also``, and the share they explain together."""

    disagreements: int
    chosen: Candidate | None = None
    also: list[dict[str, Any]] = field(default_factory=list)
    #: Share of the disagreements explained with ``also`` (None without disagreements;
    #: the best share found when nothing is named).
    total: float | None = None
    #: When nothing is named: the closest pattern, and why it was not named.
    closest: Candidate | None = None
    why: str | None = None

    @property
    def pattern(self) -> str | None:
        """None without disagreements, else the chosen pattern or ``unexplained``."""
        if self.disagreements == 0:
            return None
        return "unexplained" if self.chosen is None else self.chosen.pattern

    @property
    def variant(self) -> str | None:
        return None if self.chosen is None or not self.disagreements else self.chosen.variant

    @property
    def explained(self) -> float | None:
        if not self.disagreements:
            return None
        return self.chosen.explained if self.chosen is not None else self.total

    @property
    def coverage(self) -> float | None:
        if not self.disagreements or self.chosen is None:
            return None
        return self.chosen.coverage

    @property
    def tolerance(self) -> dict[str, Any] | None:
        """The named ``tolerance`` candidate's estimate (None for any other pattern)."""
        c = self.chosen
        named = c is not None and c.pattern == "tolerance" and self.disagreements
        return c.extra if named and c is not None else None

    @property
    def hint(self) -> dict[str, Any] | None:
        """The closest pattern when none is named: its name, variant, share and reason."""
        c = self.closest
        if c is None or self.chosen is not None or not self.disagreements:
            return None
        return {
            "pattern": c.pattern,
            "variant": c.variant,
            "explained": c.explained,
            "coverage": c.coverage,
            "predicted": c.predicted,
            "why": self.why,
        }

    @property
    def prefer_unexplained(self) -> bool:
        """Show the disagreements the pattern does not explain first, in the examples."""
        return self.pattern == "unexplained" or (
            self.chosen is not None and self.chosen.explained < 1.0
        )

    def explained_by(self, dis: BoolArray) -> BoolArray:
        """Disagreements the chosen pattern explains."""
        if self.chosen is not None and self.disagreements:
            return dis & self.chosen.matches
        return np.zeros_like(dis)


def _also(
    primary: Candidate, eligible: list[Candidate], cmp: Comparison, groups: Groups
) -> tuple[list[dict[str, Any]], BoolArray]:
    """Up to two more patterns for the disagreements ``primary`` leaves, by their gain; a
    tolerance among them must widen the cone alike in every group on what is left."""
    dis = cmp.dis
    nd = int(dis.sum())
    covered = dis & primary.matches
    also: list[dict[str, Any]] = []
    for _ in range(2):
        if covered.sum() >= nd:
            break
        rest = dis & ~covered
        gain = [(int((rest & c.matches).sum()), c) for c in eligible if c is not primary]
        gain = [(n, c) for n, c in gain if n > 0 and all(a["pattern"] != c.pattern for a in also)]
        gain = [(n, c) for n, c in gain if c.pattern != "tolerance" or shape_problem(c, cmp, groups, accepted=rest) is None]  # fmt: skip
        if not gain:
            break
        n, c = max(gain, key=lambda t: (t[0], t[1].key()))
        also.append({"pattern": c.pattern, "variant": c.variant, "explained": n / nd})
        covered |= dis & c.matches
    return also, covered


def _group_gap(covered: BoolArray, dis: BoolArray, groups: Groups) -> str | None:
    """The first group whose disagreements the named patterns do not explain (all but a
    share 1 - EXPLAIN_MIN of them, rounded down: none, in a group of probes)."""
    for label, sel in groups.masks():
        n = int((dis & sel).sum())
        left = int((dis & sel & ~covered).sum())
        if left > math.floor((1.0 - EXPLAIN_MIN) * n + 1e-9):
            return f"it leaves {left:,} of the {n:,} disagreements of the {label}"
    return None


def _why(c: Candidate) -> str:
    need = COVERAGE_MIN.get(c.pattern, _COVERAGE_DEFAULT)
    if c.coverage is None or c.predicted == 0:
        return "it predicts no disagreement"
    if c.coverage < need:
        return f"it predicts {c.predicted:,} disagreements, of which the method has {100 * c.coverage:.1f}%"  # fmt: skip
    if c.shape is not None:
        return c.shape
    return f"it explains only {100 * c.explained:.1f}% of them"


def choose(cands: list[Candidate], cmp: Comparison, groups: Groups) -> Choice:
    """The best candidate that fits in count and shape, if it (with up to two more) explains
    the disagreements in every group; else nothing, with the closest candidate as a hint."""
    dis = cmp.dis
    nd = int(dis.sum())
    if nd == 0:
        return Choice(0)
    scored = [c for c in cands if c.ok is not None]
    # The hint: the pattern explaining most, among those whose own predictions the method
    # has at least in part (one that covers the disagreements only by predicting far more
    # is no hint).
    plausible = [c for c in scored if c.coverage is not None and c.coverage >= _HINT_COVERAGE]
    closest = max(plausible or scored, key=Candidate.key) if scored else None
    eligible = [c for c in scored if c.eligible() and (dis & c.matches).any()]
    fitting = [c for c in eligible if c.shape is None]
    if not fitting:
        why = _why(closest) if closest is not None else None
        return Choice(nd, total=0.0, closest=closest, why=why)
    primary = max(fitting, key=Candidate.key)
    others = [c for c in eligible if c.shape is None or c.pattern == "tolerance"]
    also, covered = _also(primary, others, cmp, groups)
    total = float(covered.sum() / nd)
    gap = _group_gap(covered, dis, groups)
    if total >= EXPLAIN_MIN and primary.explained >= 0.5 and gap is None:
        return Choice(nd, primary, also, total)
    if total >= EXPLAIN_MIN and primary.explained >= 0.5:  # the count fits, the shape not
        return Choice(nd, total=total, closest=primary, why=gap)
    best = closest if closest is not None and closest.key() > primary.key() else primary
    why = _why(best)
    if best is primary and also:
        why = f"with {', '.join(a['pattern'] for a in also)} it explains only {100 * total:.1f}% of them"  # fmt: skip
    return Choice(nd, total=total, closest=best, why=why)


def fits(cands: list[Candidate]) -> dict[str, dict[str, Any]]:
    """Each pattern's best candidate's fit, in the order of :data:`PATTERNS`."""
    out: dict[str, dict[str, Any]] = {}
    for c in sorted(cands, key=Candidate.key, reverse=True):
        if c.pattern in out:
            continue
        out[c.pattern] = {
            "variant": c.variant,
            "explained": c.explained,
            "coverage": c.coverage,
            "fit": c.fit,
            "predicted": c.predicted,
            "shape": c.shape,
        }
        if c.extra is not None and "estimates" in c.extra:  # a tolerance: both units' fits
            out[c.pattern]["estimates"] = c.extra["estimates"]
    return {p: out[p] for p in PATTERNS if p in out}
