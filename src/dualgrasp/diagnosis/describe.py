"""A diagnosis in plain words: one line per finding, and one per example pair.

Examples
--------
>>> pct(0.5), pct(0.9996), pct(1.0), pct(None)
('50.0%', '99.96%', '100.0%', '-')
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from dualgrasp.diagnosis.diagnose import Diagnosis

__all__ = ["WHAT", "pct", "example_words", "describe"]

#: What each pattern means, in words (``tolerance`` is worded from its estimate).
WHAT = {
    "sign-blind": "its extra verdicts are the mixed pairs: the pair's line lies in both "
    "friction cones, but one finger would have to pull. It tests lines, not forces",
    "squeeze-only": "it misses the spread grasps (fingers pushing apart): it only tests squeezing",
    "closed-cone": "it accepts pairs exactly on a friction-cone edge: it tests |f_t| <= mu f_n, "
    "but force closure needs the internal force strictly inside both cones",
    "two-sided": "it accepts both finger orientations, but this check allows only one (mode)",
    "inverted-normals": "its verdicts are those of the test with the normals negated: check "
    "whether it expects outward normals (normals='outward', ',outward' on the command line)",
    "degrees-radians": "its verdicts are the reference's with the cone half-angle converted "
    "between degrees and radians wrongly",
    "missing-atan": "it uses mu as the cone half-angle in radians, where atan(mu) belongs: "
    "its cone is wider by mu - atan(mu), a widening that grows with mu",
    "mu-not-squared": "it tests the cone as a quadratic, f_t^2 < mu f_n^2, without squaring mu: "
    "its half-angle is atan(sqrt(mu)), wider below mu = 1 and narrower above",
    "half-angle-as-full": "it takes atan(mu) for the cone's full opening angle: its cone is "
    "half as wide as the friction cone",
    "antipodal-only": "it tests the two-contact line (the contacts' line strictly inside both "
    "friction cones) in place of the contact model's force closure: with soft fingers it misses "
    "the closures that torsion gives when the line leaves a cone, with hard 3-D contacts it "
    "accepts grasps that cannot resist a moment about their line",
    "pyramid-k": "it replaces each friction cone with a k-sided pyramid (k and inscribed or "
    "circumscribed fitted; any phase: an inscribed pyramid lies between the exact cones at "
    "mu cos(pi/k) and at mu)",
    "torsion-model": "its soft fingers bound the torsional moment by pi r^2 mu f_n (Dex-Net's "
    "grasp matrix) where the stated contact model bounds it by gamma f_n",
    "torque-blind": "it balances forces only, not moments",
    "hard-as-soft": "it gives hard contacts a torsional moment",
    "soft-as-hard": "it forgets the torsional moment of soft contacts",
    "closed-hull": "it accepts when the origin is within a tolerance of the wrench hull: the "
    "closed hull and points just outside it",
    "positive-on-boundary": "its metric is positive on grasps on the hull's boundary or just "
    "outside it, where force closure fails",
    "rank-blind": "it claims closure on grasps whose grasp matrix is rank-deficient (a flat "
    "hull that holds the origin)",
    "free-torsion": "its soft fingers' torsion columns carry no normal force, so every soft "
    "grasp's hull holds the origin",
    "pyramid-phase": "its pyramid edges are laid out in another tangent frame than dualgrasp's",
}


def pct(x: float | None) -> str:
    """A share as a percentage: one decimal, two just below 100%."""
    if x is None:
        return "-"
    return f"{100 * x:.1f}%" if x < 0.9995 or x == 1 else f"{100 * x:.2f}%"


def example_words(e: dict[str, Any]) -> str:
    """One example pair of :attr:`Diagnosis.examples` in words."""
    says = "yes" if e["method"] else "no"
    truth = "force closure" if e["reference"] else "not force closure"
    if e["source"] == "sample":
        if e.get("s1") is not None and math.isfinite(e["s1"]):
            where = f"pair ({e.get('i', '?')}, {e.get('j', '?')}) at s = ({e['s1']:.4g}, {e['s2']:.4g})"  # fmt: skip
        else:
            where = f"pair {e['pair']} of the list"
    else:
        where = f"probe {e['pair']} ({e['label']})"
    margins = (
        f"squeeze margin {e['squeeze_margin_rad']:.3g} rad, spread {e['spread_margin_rad']:.3g}, "
        f"line {e['dual_margin_rad']:.3g}"
    )
    return f"{where}: method {says}, {truth}; {margins}"


def _unexplained(d: Diagnosis, where: str) -> str:
    hint = ""
    c = d.closest
    if c is None:  # a Diagnosis built by hand: the best fit by share explained
        best = max(d.fits.items(), key=lambda kv: kv[1]["explained"], default=None)
        if best is not None:
            c = {"pattern": best[0], **best[1], "why": None}
    if c is not None:
        hint = f"; closest: {c['pattern']}" + (f" ({c['variant']})" if c.get("variant") else "")
        hint += f" explains {pct(c['explained'])} of them"
        if c.get("why"):
            hint += f", but {c['why']}"
        elif c.get("coverage") is not None:
            hint += (
                f" but predicts {c['predicted']:,} disagreements, of which the method has "
                f"{pct(c['coverage'])}"
            )
    return (
        f"{d.method}: {d.disagreements:,} disagreements ({d.extra:,} extra, {d.missing:,} "
        f"missing; {where}) that no known pattern explains{hint}"
    )


def _what(d: Diagnosis) -> str:
    """What the named pattern means for this method."""
    assert d.pattern is not None
    if d.pattern == "tolerance" and d.tolerance:
        t = d.tolerance
        unit = "rad of angular margin" if t["unit"] == "rad" else "in signed epsilon"
        upper = "" if t.get("upper") is None else f", rejecting from {t['upper']:.3g}"
        return (
            f"it accepts near misses, pairs up to {t['value']:.3g} {unit} outside force "
            f"closure{upper}: a tolerance of that size (deepest accepted miss "
            f"{t['deepest_rad']:.3g} rad)"
        )
    what = WHAT[d.pattern]
    if d.variant:
        what += f" ({d.variant})"
    return what


def _finding(d: Diagnosis) -> list[str]:
    """The first line (the pattern, or agreement), and the patterns under ``also``."""
    s, p = d.samples, d.probes
    where = f"{s.get('disagreements', 0):,} on the sampled pairs, {p.get('disagreements', 0):,} on the probes"  # fmt: skip
    if d.pattern is None and not (s.get("compared", 0) or p.get("compared", 0)):
        return [f"{d.method}: no verdict on any pair, nothing to compare"]
    if d.pattern is None:
        return [
            f"{d.method}: agrees with the reference on all {s.get('compared', 0):,} sampled pairs "
            f"and {p.get('compared', 0):,} probes compared"
        ]
    if d.pattern == "unexplained":
        return [_unexplained(d, where)]
    lines = [
        f"{d.method}: {d.pattern}: {_what(d)}. The pattern explains {pct(d.explained)} of its "
        f"{d.disagreements:,} disagreements ({where})"
    ]
    for a in d.also:
        lines.append(f"  also {a['pattern']}: explains {pct(a['explained'])} of them")
    return lines


def _epsilon(eps: dict[str, Any]) -> list[str]:
    """The ε audit of a metric, in words."""
    lines = []
    e = eps["samples"]
    rel = e.get("relative_error")
    if rel:
        lines.append(
            f"  epsilon vs closed form (pair frame), {e['closure_pairs']:,} force-closure pairs: "
            f"median |relative error| {rel['abs_p50']:.2g}, 99th percentile {rel['abs_p99']:.2g}"
        )
    pos = e["positive_on_non_closure"] + eps["probes"]["positive_on_non_closure"]
    if pos:
        mx = max(v for v in (e["max_positive_on_non_closure"], eps["probes"]["max_positive_on_non_closure"]) if v is not None)  # fmt: skip
        lines.append(f"  positive epsilon on {pos:,} pairs that are not force closure (up to {mx:.3g})")  # fmt: skip
    return lines


def describe(d: Diagnosis) -> list[str]:
    """The findings of ``d``, one line each: the pattern, errors, the ε audit."""
    lines = _finding(d)
    if d.errors:
        at = f" on pair {d.first_error_pair}" if d.first_error_pair is not None else ""
        lines.append(f"  raised on {d.errors:,} pairs (first{at}: {d.first_error}); those pairs are undecided")  # fmt: skip
    if d.epsilon:
        lines.extend(_epsilon(d.epsilon))
    return lines
