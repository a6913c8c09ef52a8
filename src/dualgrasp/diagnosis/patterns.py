"""The bug patterns: what each predicts, how well it fits a method, and which one is named.

Each pattern (:data:`PATTERNS`, described in :mod:`dualgrasp.diagnosis.diagnose`) becomes one
or more :class:`Candidate` predictions of a method's verdicts, computed from the pairs'
:class:`~dualgrasp.diagnosis.geometry.PairAngles`; :func:`scored_candidates` scores them all
against a :class:`Comparison` of the method with the reference, and :func:`choose` names the
pattern (with up to two more) that explains the disagreements, or none.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.diagnosis.geometry import PairAngles, combine, decide

__all__ = [
    "PATTERNS",
    "EXPLAIN_MIN",
    "COVERAGE_MIN",
    "TOLERANCE_MAX",
    "Candidate",
    "Choice",
    "Comparison",
    "compare",
    "fixed_candidates",
    "tolerance_candidates",
    "scored_candidates",
    "choose",
    "fits",
]

#: Pattern names, in the order of preference when two predict the same verdicts.
PATTERNS: tuple[str, ...] = (
    "closed-cone",
    "tolerance",
    "sign-blind",
    "squeeze-only",
    "two-sided",
    "inverted-normals",
    "degrees-radians",
    "unexplained",
)
#: Share of the disagreements the named pattern(s) must explain.
EXPLAIN_MIN = 0.99
#: Share of a pattern's own predicted disagreements the method must have.
COVERAGE_MIN: dict[str, float] = {"closed-cone": 0.0}
_COVERAGE_DEFAULT = 0.9
#: Largest tolerance still called "small", per unit.
TOLERANCE_MAX: dict[str, float] = {"rad": 0.05, "epsilon": 0.05}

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
    # Keep one candidate per distinct prediction (the first, in order of preference).
    seen: list[Verdicts] = []
    unique = []
    for c in sorted(out, key=lambda c: PATTERNS.index(c.pattern)):
        if any(np.array_equal(c.prediction, s) for s in seen):
            continue
        seen.append(c.prediction)
        unique.append(c)
    return unique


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
        out.append(Candidate("tolerance", unit, pred.astype(np.int8), info))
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


def scored_candidates(g: PairAngles, mode: str, cmp: Comparison, kind: str) -> list[Candidate]:
    """Every candidate, scored; a ``tolerance`` candidate's ``extra`` lists both units'
    estimates under ``estimates``."""
    tol = tolerance_candidates(g, mode, cmp)
    # Equal fits in both units (max() keeps the first): a metric's tolerance in its own unit.
    preferred = "epsilon" if kind == "metric" else "rad"
    tol.sort(key=lambda c: c.variant != preferred)
    cands = fixed_candidates(g, mode) + tol
    for c in cands:
        _score(c, cmp)
    estimates = {
        c.variant: {
            "value": c.extra["value"],
            "upper": c.extra["upper"],
            "explained": c.explained,
            "coverage": c.coverage,
        }
        for c in tol
        if c.extra
    }
    for c in tol:
        if c.extra is not None:
            c.extra["estimates"] = estimates
    return cands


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
    primary: Candidate, eligible: list[Candidate], dis: BoolArray
) -> tuple[list[dict[str, Any]], BoolArray]:
    """Up to two more patterns for the disagreements ``primary`` leaves, by their gain."""
    nd = int(dis.sum())
    covered = dis & primary.matches
    also: list[dict[str, Any]] = []
    for _ in range(2):
        if covered.sum() >= nd:
            break
        rest = dis & ~covered
        gain = [(int((rest & c.matches).sum()), c) for c in eligible if c is not primary]
        gain = [(n, c) for n, c in gain if n > 0 and all(a["pattern"] != c.pattern for a in also)]
        if not gain:
            break
        n, c = max(gain, key=lambda t: (t[0], t[1].key()))
        also.append({"pattern": c.pattern, "variant": c.variant, "explained": n / nd})
        covered |= dis & c.matches
    return also, covered


def choose(cands: list[Candidate], dis: BoolArray) -> Choice:
    """The best eligible candidate, if it (with up to two more) explains the disagreements."""
    nd = int(dis.sum())
    if nd == 0:
        return Choice(0)
    eligible = [c for c in cands if c.eligible() and c.ok is not None and (dis & c.ok).any()]
    if not eligible:
        return Choice(nd, total=0.0)
    primary = max(eligible, key=Candidate.key)
    also, covered = _also(primary, eligible, dis)
    total = float(covered.sum() / nd)
    if total < EXPLAIN_MIN or primary.explained < 0.5:
        return Choice(nd, total=total)
    return Choice(nd, primary, also, total)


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
        }
    return {p: out[p] for p in PATTERNS if p in out}
