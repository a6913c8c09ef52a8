"""Checks of the dual test and the GSI that random shapes cannot make: designed pairs.

Each function adds checks to a campaign's tally (run by
:func:`dualgrasp.verify.oracles.run_all`), with values known by construction:

- :func:`gsi_without_partner` and :func:`gsi_optimum_dense`: the GSI curve where no partner
  exists, its optimum on dense samples, and a disk's sections at coarse samples against
  :func:`dualgrasp.verify.closed_forms.disk_sections`;
- :func:`gsi_pair_inputs`: single pairs by hand, one given as flat vectors, one wrapped;
- :func:`zero_friction` and :func:`dual_origin`: theta = 0 undecided (``degenerate``), the
  translation trigger, and a pair on the y-axis with the vertical in its cone;
- :func:`dual_details`, :func:`fused_at_ties`, :func:`coincident_scale` and
  :func:`dual_point_on_segments`: the dual base image, the fused sign path at ties, the
  coincidence rule's closed boundary, and the dual point on both reported segments.

Examples
--------
>>> from dualgrasp.verify.tally import _Tally
>>> t = _Tally()
>>> zero_friction(t)
>>> all(c.passed for c in t.checks), len(t.checks) >= 1
(True, True)
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp.closure.closed_form import closed_form
from dualgrasp.closure.fused import closes_xy, closure_verdicts, contact_columns
from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.config import (
    COINCIDENT_RTOL,
    DEFAULT_BAND,
    DEFAULT_BASE_HEIGHT,
    GSI_SNAP,
    GSI_ZOOM_POINTS,
)
from dualgrasp.dual import construction as dual
from dualgrasp.dual import gsi
from dualgrasp.dual.gsi.curve import _zoom_maximum  # its documented rounds, held by a check
from dualgrasp.dual.projective import dual_projective
from dualgrasp.geometry import contacts as contacts_mod
from dualgrasp.geometry import shapes
from dualgrasp.geometry.pairs import coincident
from dualgrasp.verify.closed_forms import disk_sections
from dualgrasp.verify.ladder import ladder_pairs, rotated

__all__ = [
    "gsi_without_partner",
    "gsi_pair_inputs",
    "gsi_sections_and_optimum",
    "gsi_optimum_dense",
    "zero_friction",
    "dual_origin",
    "dual_details",
    "fused_at_ties",
    "coincident_scale",
    "dual_point_on_segments",
]

Array = NDArray[np.float64]


def gsi_without_partner(tally: Any) -> None:
    """A base point with no graspable partner: GSI 0 everywhere, no OGP, no section.

    The middle of an edge of the equilateral triangle at 1 degree: the line along its normal
    meets the opposite corner, every other line leaves some cone by more than a degree."""

    tri = shapes.builtin("triangle")
    base = 0.5 * float(np.diff(tri.corners[:2])[0]) if len(tri.corners) > 1 else tri.perimeter / 6
    curve = gsi.gsi_curve(tri, 1.0, base=base, samples=400)
    no_partner = curve.optimal_gsi == 0.0 and math.isnan(curve.optimal_s) and not curve.gsi_sections and float(np.max(curve.gsi)) == 0.0 and curve.to_dict()["optimal"]["s"] is None  # fmt: skip
    # what a curve reports of its base is the shape's own point and normal there
    sq = shapes.builtin("square")
    c2 = gsi.gsi_curve(sq, 30.0, base=0.7, samples=200)
    p, n = sq.point(0.7), sq.normal(0.7)
    same = np.allclose(c2.base_point, p, atol=1e-12) and np.allclose(c2.base_normal, n, atol=1e-12)
    tally.check("gsi:base-point", "gsi-invariants", bool(same), f"reported {c2.base_point}, {c2.base_normal}; the shape's {p.tolist()}, {n.tolist()}")  # fmt: skip
    # slicing is bookkeeping: one pair per slice gives the same map and the same cross-check
    m1, m2 = gsi.gsi_map(sq, 30.0, samples=12, chunk=1), gsi.gsi_map(sq, 30.0, samples=12)

    k1 = crosscheck("L-shape", 40.0, samples=12, methods="dual,closed_form", chunk=1, epsilon=False)
    k2 = crosscheck("L-shape", 40.0, samples=12, methods="dual,closed_form", epsilon=False)
    same = bool(np.array_equal(m1.best_other, m2.best_other) and np.array_equal(m1.best_other_gsi, m2.best_other_gsi) and np.array_equal(k1.cause, k2.cause) and all(np.array_equal(k1.methods[x].verdict, k2.methods[x].verdict) for x in k1.methods))  # fmt: skip
    tally.check("gsi:slices", "gsi-invariants", same, "GSI map and cross-check with one pair per slice equal the default slicing")  # fmt: skip
    # the map's best partner is -1 (none) where no pair of the base is graspable
    m = gsi.gsi_map(tri, 1.0, samples=48)
    tally.check("gsi:map-no-partner", "gsi-invariants", bool(np.all(m.best_other == -1)) and float(np.max(m.best_other_gsi)) == 0.0, f"best partners {sorted(set(m.best_other.tolist()))[:3]}")  # fmt: skip
    # the best pair a map reports is its matrix's largest GSI, and none without a partner
    top = float(np.max(m2.gsi))
    bp, none = m2.best_pair, m.best_pair
    at = (bp["s1"] is not None and bp["s2"] is not None) and float(m2.gsi[int(np.flatnonzero(m2.s == bp["s1"])[0]), int(np.flatnonzero(m2.s == bp["s2"])[0])])  # fmt: skip
    ok = (
        top > 0.0
        and bp["gsi"] == top
        and at == top
        and none == {"s1": None, "s2": None, "gsi": 0.0}
    )
    tally.check("gsi:map-best-pair", "gsi-invariants", ok, f"square at 30 deg: {bp}, largest GSI {top:.6g}; no partner: {none}")  # fmt: skip
    _coarse_sections(tally)
    # the default base moves off a corner at s = 0 to the middle of the first edge
    half = gsi.default_base(tri)
    tally.check("gsi:default-base", "gsi-invariants", abs(half - tri.perimeter / 6) < 1e-12, f"{half} vs half the first edge {tri.perimeter / 6}")  # fmt: skip
    tally.check("gsi:no-partner", "gsi-invariants", no_partner, f"optimal GSI {curve.optimal_gsi}, OGP {curve.optimal_s} (JSON {curve.to_dict()['optimal']['s']}), {len(curve.gsi_sections)} GSI sections, {int(curve.graspable.sum())} graspable samples")  # fmt: skip


def gsi_pair_inputs(tally: Any) -> None:
    """The GSI of single pairs worked by hand: one pair given as flat vectors (as the
    (1, 2) rows it broadcasts to) and a wrapped pair (graspable, GSI a plain 0)."""
    # one pair given as four flat 2-vectors is the pair as (1, 2) rows (they broadcast):
    # Fig. 2's edge case B, touching, graspable with GSI 0, and a wider pair at 20 degrees
    th20 = math.radians(20.0)
    flat_rows: list[object] = []
    for other in ([2.0, 5.0 + 2 * math.tan(th20)], [2.0, 5.3]):
        try:
            a = gsi.gsi_pairs([0.0, 5.0], [1.0, 0.0], other, [-1.0, 0.0], th20)
            b = gsi.gsi_pairs([[0.0, 5.0]], [[1.0, 0.0]], [other], [[-1.0, 0.0]], th20)
            flat_rows.append(bool(a.graspable[0] == b.graspable[0] and a.gsi[0] == b.gsi[0] and a.margin[0] == b.margin[0]))  # fmt: skip
        except (ValueError, IndexError) as exc:
            flat_rows.append(type(exc).__name__)
    tally.check("gsi:one-pair-flat", "gsi-invariants", flat_rows == [True, True], f"Fig. 2's case B and a pair 0.3 higher, as flat vectors and as rows: {flat_rows}")  # fmt: skip
    # a wrapped pair (theta 45 deg, P's normal line at 60 deg to R's, line RP at 30 deg) is
    # graspable but scores no GSI (docs/method.md#gsi: the dual segments wrap)
    w60 = math.radians(60.0)
    wrapped = gsi.gsi_pairs([[0.0, 0.0]], [[1.0, 0.0]], [[2.0, 2.0 * math.tan(math.radians(30.0))]], [[-math.cos(w60), -math.sin(w60)]], math.radians(45.0))  # fmt: skip
    # (a plain 0, never the -0.0 a scored wrapped pair's formula gives, which the JSON prints)
    seen_w = (bool(wrapped.graspable[0]), bool(wrapped.wrapped[0]), float(wrapped.gsi[0]))
    plain_zero = seen_w[2] == 0.0 and math.copysign(1.0, seen_w[2]) == 1.0
    tally.check("gsi:wrapped-pair", "gsi-invariants", seen_w[:2] == (True, True) and plain_zero, f"graspable, wrapped, GSI: {seen_w}; by hand (True, True, 0)")  # fmt: skip


def _coarse_sections(tally: Any) -> None:
    """A disk's graspable section reaches beyond the first and last samples at large
    friction (from ``pi - 2 theta`` to ``pi + 2 theta`` radians of arc): its ends are found
    between R (which counts as not graspable) and those samples, on the contour; the hand
    sections of :func:`~dualgrasp.verify.closed_forms.disk_sections`."""
    worst, wrong = 0.0, []
    for r in (1.0, 3.0):
        disk = shapes.ellipse(r, r)
        per = disk.perimeter
        for deg in (60.0, 80.0, 85.0):
            hand = disk_sections(r, deg)["graspable_sections"]
            for n in (8, 12):
                got = gsi.gsi_curve(disk, deg, base=0.0, samples=n).graspable_sections
                if len(got) != len(hand) or not all(0.0 <= a <= b <= per for a, b in got):
                    wrong.append(f"r {r:g}, {deg:g} deg, {n} samples: {got}")
                    continue
                worst = max(worst, max(abs(x - y) / per for g, h in zip(got, hand, strict=True) for x, y in zip(g, h, strict=True)))  # fmt: skip
    ok = not wrong and worst <= 1e-7
    tally.check("gsi:sections-coarse", "gsi-invariants", ok, f"disks of radius 1 and 3 at 60, 80, 85 deg, 8 and 12 samples: ends within {worst:.1e} of the perimeter of the hand's" + (f"; {len(wrong)} wrong, first {wrong[0]}" if wrong else ""))  # fmt: skip


def _optimum_on_a_fine_polygon(tally: Any) -> None:
    """A regular 1000-gon at 200 samples (five edges a sample step): from the middle of an
    edge, the opposite edge is parallel, so its middle is the OGP with GSI tan θ (the two
    dual segments coincide and p is at their middle, docs/method.md#gsi), half the
    perimeter away, on an edge no sample falls on."""
    n, r = 1000, 10.0
    a = 2 * np.pi * np.arange(n) / n + np.pi / n
    poly = shapes.polygon(np.stack([r * np.cos(a), r * np.sin(a)], 1), name="1000-gon")
    base = 0.5 * float(poly.corners[1] - poly.corners[0]) + float(poly.corners[0])
    wrong = []
    for deg in (20.0, 45.0):
        c = gsi.gsi_curve(poly, deg, base=base, samples=200)
        want = math.tan(math.radians(deg))
        if not (abs(c.optimal_gsi - want) <= 1e-9 and abs(c.optimal_s - poly.perimeter / 2) <= 1e-6 * poly.perimeter):  # fmt: skip
            wrong.append(f"{deg:g} deg: OGP {c.optimal_s:.9g}, GSI {c.optimal_gsi:.9g}; by hand {poly.perimeter / 2:.9g}, {want:.9g}")  # fmt: skip
        # the same OGP in the JSON users read (``dualgrasp gsi --json``), not only the attributes
        told = c.to_dict()["optimal"]
        if not (isinstance(told["s"], float) and abs(told["s"] - poly.perimeter / 2) <= 1e-6 * poly.perimeter and abs(told["gsi"] - want) <= 1e-9):  # fmt: skip
            wrong.append(f"{deg:g} deg: the JSON's optimal {told}; by hand s {poly.perimeter / 2:.9g}, GSI {want:.9g}")  # fmt: skip
    tally.check("gsi:ogp-fine-polygon", "gsi-invariants", not wrong, "a regular 1000-gon at 200 samples, 20 and 45 deg: the OGP is the opposite edge's middle, GSI tan θ, in the attributes and in the JSON" + (f"; {wrong[0]}" if wrong else ""))  # fmt: skip


def _sections_at_corners(tally: Any) -> None:
    """Section ends within ``GSI_SNAP`` times the perimeter of a corner are that corner,
    exactly (docs/method.md#gsi-numerics): the quadrangle of the paper at 20 and 45 degrees
    from seven base points, where the graspable and positive-GSI sections end at corners
    both from below and from above (the bisection lands within its tolerance of a corner,
    on either side)."""
    quad = shapes.builtin("paper-quadrangle")
    per = quad.perimeter
    ends = off = 0
    first = ""
    for deg in (20.0, 45.0):
        for base in np.linspace(0.1, per - 0.1, 7) + 0.0123:
            c = gsi.gsi_curve(quad, deg, base=float(base), samples=200)
            for e in (x for sec in (*c.graspable_sections, *c.gsi_sections) for x in sec):
                near = c.corners[np.abs(c.corners - e) <= GSI_SNAP * per]
                if near.size:
                    ends += 1
                    if e != float(near[0]):
                        off += 1
                        first = first or f"{deg:g} deg, base {base:.4g}: end {e!r}, corner {float(near[0])!r}"  # fmt: skip
    tally.check("gsi:sections-snap-to-corners", "gsi-invariants", ends >= 20 and not off, f"{ends} section ends within GSI_SNAP of a corner" + (f"; {off} not on it, first {first}" if off else ", each exactly the corner"))  # fmt: skip


def _zoom_rounds(tally: Any) -> None:
    """The OGP's bracket search (docs/method.md 9.12) keeps the two intervals beside the
    best of its GSI_ZOOM_POINTS points, so an interior maximum of [0, 1] is found to 1e-12
    in 1 + ceil(12 / log10((Z - 1) / 2)) evaluations (15 for Z = 17), at the maximum."""
    calls: list[int] = []
    peak = math.pi / 10

    def evaluate(x: Any) -> Any:
        calls.append(len(x))
        return SimpleNamespace(gsi=-((np.asarray(x) - peak) ** 2))

    at = _zoom_maximum(cast(Any, evaluate), 0.0, 1.0, 1e-12)  # any callable of the GSI pairs' shape
    want = 1 + math.ceil(12 / math.log10((GSI_ZOOM_POINTS - 1) / 2))
    rounds = len(calls)
    ok = abs(at - peak) <= 1e-12 and rounds == want and set(calls) == {GSI_ZOOM_POINTS}
    # A maximum at either end of the bracket (the GSI falling or rising across it) is kept
    # by the one interval beside it: the end itself, in no more evaluations.
    ends = []
    for slope, end in ((-1.0, 0.0), (1.0, 1.0)):

        def line(x: Any, s: float = slope) -> Any:
            calls.append(len(x))
            return SimpleNamespace(gsi=s * np.asarray(x))

        n0 = len(calls)
        got = _zoom_maximum(cast(Any, line), 0.0, 1.0, 1e-12)
        ends.append((got, len(calls) - n0))
        ok = ok and abs(got - end) <= 1e-12 and len(calls) - n0 <= want
    tally.check("gsi:zoom-rounds", "gsi-invariants", ok, f"maximum at {at!r} (pi / 10 = {peak!r}) after {rounds} evaluations of {sorted(set(calls))} points (by the rule {want} of {GSI_ZOOM_POINTS}); a falling and a rising GSI: at {[g for g, _ in ends]} (0 and 1) after {[k for _, k in ends]}")  # fmt: skip


def _best_pair_at_start(tally: Any) -> None:
    """The map's best pair is reported wherever it lies on the grid, its first sample
    included: a square of side 2 sampled 40 times (step 0.2) from arcs 1.0 and 1.4 is the
    same grid of points cyclically shifted by two, so the best GSI is the same; from 1.4 the
    first maximum is the first sample (best_i = 0), and best_pair gives its arcs and GSI."""
    got = []
    for start in (1.0, 1.4):
        sq = shapes.polygon([[-1, -1], [1, -1], [1, 1], [-1, 1]], start=start)
        m = gsi.gsi_map(sq, 20.0, samples=40)
        got.append((start, int(m.best_i), m.best_pair, float(m.gsi.max())))
    (_, _, b0, g0), (_, i1, b1, g1) = got
    ok = i1 == 0 and b0["gsi"] == b1["gsi"] == g0 == g1 > 0 and b1["s1"] == 0.1 and b1["s2"] is not None  # fmt: skip
    tally.check("gsi:best-pair-at-first-sample", "gsi-invariants", ok, f"best pairs from arcs 1.0 and 1.4: {[(st, i, b) for st, i, b, _ in got]}, largest GSI {g0:.6g} and {g1:.6g}")  # fmt: skip


def gsi_sections_and_optimum(tally: Any) -> None:
    """The curve's section ends at corners, the zoom's rounds and its OGP on a fine polygon
    (run above the probe level: a few seconds)."""
    _sections_at_corners(tally)
    _zoom_rounds(tally)
    _best_pair_at_start(tally)
    _optimum_on_a_fine_polygon(tally)


def gsi_optimum_dense(tally: Any, rng: np.random.Generator) -> None:
    """The OGP against the GSI on 20,001 points of the contour.

    The OGP is refined on the continuous contour from the samples' best local maxima, so it
    must reach the largest GSI of any dense point of the sections its samples see, and its
    GSI must be the GSI of its point. The dense points are scored by :func:`gsi_pairs`
    directly, outside the curve's candidates, brackets and zoom. Two families:

    - thin ellipses (5 x 0.2 and 5 x 0.05) with R near a tip and coarse curves (8 to 24
      samples), where the best sample is often the one beside R's far side, the edge of
      the samples' range;
    - every built-in shape at the default sampling, two random bases each.
    """

    def one(shape: shapes.Shape, deg: float, base: float, samples: int) -> tuple[float, float, float] | None:  # fmt: skip
        curve = gsi.gsi_curve(shape, deg, base=base, samples=samples)
        if not np.any(curve.gsi > 0):
            return None  # the samples see no section: nothing to refine
        p0, n0, _ = shape.evaluate(np.array([base]))
        dense = np.linspace(0.0, shape.perimeter, 20003)[1:-1]
        p, n, _ = shape.evaluate(base + dense)
        best = float(np.max(gsi.gsi_pairs(p0, n0, p, n, math.radians(deg)).gsi))
        q, m, _ = shape.evaluate(np.array([base + curve.optimal_s]))
        at = float(gsi.gsi_pairs(p0, n0, q, m, math.radians(deg)).gsi[0])
        return curve.optimal_gsi, best, at

    rows = []
    for b_ax, angles in ((0.2, (15.0, 30.0)), (0.05, (30.0,))):
        thin = shapes.ellipse(5.0, b_ax)
        for f in np.linspace(0.005, 0.205, 21):
            for deg in angles:
                for samples in (8, 12, 16, 24):
                    r = one(thin, deg, float(f * thin.perimeter), samples)
                    if r is not None:
                        rows.append((f"ellipse 5x{b_ax} R at {f:.3f}P, {deg:g} deg, {samples} samples", *r))  # fmt: skip
    tips = len(rows)
    for name in shapes.builtin_names():
        sh = shapes.builtin(name)
        for f in rng.uniform(0.0, 1.0, 2):
            base = float(f * sh.perimeter)
            if bool(sh.is_corner(base)):
                continue
            for deg in (10.0, 30.0):
                r = one(sh, deg, base, 400)
                if r is not None:
                    rows.append((f"{name} R at {base:.4g}, {deg:g} deg", *r))
    short = [(w, best - og) for w, og, best, _ in rows if og < best - 1e-12]
    worst = max(short, key=lambda x: x[1]) if short else None
    tally.check("gsi:ogp-dense", "gsi-invariants", tips >= 20 and not short, f"{len(rows)} curves ({tips} coarse ones near a thin tip); " + (f"{len(short)} OGPs below the dense maximum, the worst by {worst[1]:.3g} ({worst[0]})" if worst else "every OGP reaches the dense maximum"))  # fmt: skip
    off = max((abs(og - at) for _, og, _, at in rows), default=0.0)
    tally.check("gsi:ogp-value", "gsi-invariants", off <= 1e-12, f"largest |OGP GSI - GSI at the OGP| {off:.1e} over {len(rows)} curves")  # fmt: skip
    # The corner whose limit the OGP is: the corner within GSI_SNAP * P of the OGP along the
    # closed contour (the shorter way round), else None. Three curves whose supremum is a
    # corner's limit, and the built-in shapes at two bases, 30 deg.
    wrong, limits, seen = [], 0, 0
    designed = (("paper-quadrangle", 12.312, 30.0), ("paper-quadrangle", 0.792, 60.0), ("star", 6.417, 30.0))  # fmt: skip
    others = [(n, float(f), 30.0) for n in shapes.builtin_names() for f in (0.21, 0.83)]
    for name, at, deg in designed + tuple(others):
        sh = shapes.builtin(name)
        base = at if (name, at, deg) in designed else at * sh.perimeter
        if bool(sh.is_corner(base)):
            continue
        c = gsi.gsi_curve(sh, deg, base=base, samples=400)
        seen += 1
        want = None
        if math.isfinite(c.optimal_s) and len(c.corners):
            gap = np.abs(np.asarray(c.corners) - c.optimal_s) % c.perimeter
            gap = np.minimum(gap, c.perimeter - gap)
            k = int(np.argmin(gap))
            want = float(c.corners[k]) if gap[k] <= GSI_SNAP * c.perimeter else None
        limits += want is not None
        if c.optimal_corner != want:
            wrong.append(f"{name} R at {base:.4g}, {deg:g} deg: {c.optimal_corner}, by the contour {want}")  # fmt: skip
    tally.check("gsi:ogp-corner", "gsi-invariants", not wrong and limits >= 3, f"{seen} curves, {limits} whose OGP is a corner's limit" + (f"; {len(wrong)} report another corner, first {wrong[0]}" if wrong else ": each reports its corner, the others none"))  # fmt: skip


def zero_friction(tally: Any) -> None:
    """theta = 0: a frictionless pair's cones are lines, every pair is degenerate (the edge
    wrenches cannot span the plane, docs/method.md#coincident-contacts and the statuses):
    each method leaves it undecided and the cause is `degenerate`."""
    cc = crosscheck("L-shape", 0.0, samples=12, methods="dual,dual_projective,closed_form,lp,socp", epsilon=False)  # fmt: skip
    verdicts = {m: sorted({int(x) for x in v.verdict}) for m, v in cc.methods.items()}
    causes = cc.causes()
    ok = all(v == [-1] for v in verdicts.values()) and causes["degenerate"] == cc.pairs > 0
    tally.check("zero-friction:degenerate", "dual-details", ok, f"{cc.pairs} pairs at 0 deg: verdicts {verdicts}, causes {causes}")  # fmt: skip


def _translation_clearance(tally: Any, rng: np.random.Generator) -> None:
    """The translation lands Q's line the documented clearance beyond the cone's edge
    (docs/method.md#translation-rule): 0.05 rad, or (180° - 2θ) / 4 for very wide cones (θ
    above about 84.3°), on P whose cone holds the line through the origin, where the
    vertical leaves room (the other cap, half way to it, does not bind)."""
    from dualgrasp.dual.construction import solve_translation

    worst, n = 0.0, 0
    for deg in (30.0, 86.0, 88.0):
        th = math.radians(deg)
        target = min(0.05, (math.pi - 2 * th) / 4)
        for _ in range(6):
            ang, r = rng.uniform(0.3, 1.2), rng.uniform(1.0, 4.0)
            P = np.array([[r * math.cos(ang), r * math.sin(ang)]])
            phi = ang + rng.uniform(-0.4, 0.4) * min(1.0, th)
            t, unresolved, _ = solve_translation(P, np.array([[math.cos(phi), math.sin(phi)]]), th)
            if unresolved[0] or not np.isfinite(t[0]):
                continue
            q = P[0] + np.array([0.0, t[0]])
            a_q = math.atan(q[1] / q[0])
            if math.pi / 2 - abs(a_q) < 2 * target:  # the vertical's cap may bind: not this rule
                continue
            beyond = abs((a_q - phi + math.pi / 2) % math.pi - math.pi / 2) - th
            worst, n = max(worst, abs(beyond - target)), n + 1
    tally.check("dual-origin:clearance", "dual-origin", n >= 12 and worst <= 1e-9, f"{n} translations at 30, 86 and 88 deg: Q's line within {worst:.1e} rad of the documented clearance beyond the cone's edge")  # fmt: skip


def _translation_push(tally: Any) -> None:
    """Where the paper's way would put R exactly at the origin (y_R + t = 0), the target is
    pushed a little further (docs/method.md#translation-rule): t still goes the paper's way
    (toward +y here: the normal points down, P_x > 0), further than the first aim, with
    Q's line still between the cone's edge and the vertical and R off the origin. Built by
    hand: the first aim is the documented clearance min(0.05, (180° - 2θ)/4, half the room
    to the vertical) beyond the edge n + θ, and P is placed where that aim gives t = -y_R;
    rooms of 0.004 to 0.2 rad, where a push of a fixed size would cross the vertical, and P
    on lines inside the cone."""
    from dualgrasp.dual.construction import solve_translation

    wrong, n = [], 0
    for deg in (20.0, 45.0, 60.0):
        th = math.radians(deg)
        target = min(0.05, (math.pi - 2.0 * th) / 4.0)
        for room in (0.004, 0.01, 0.02, 0.2):
            line = math.pi / 2 - th - room  # the normal's line angle; the normal itself points down
            nv = np.array([[-math.cos(line), -math.sin(line)]])
            aim = line + th + min(target, room / 2)
            for f in (-0.5, 0.0, 0.5):  # P's line at f theta from the normal's: inside the cone
                y_r = -DEFAULT_BASE_HEIGHT
                x = -y_r / (math.tan(aim) - math.tan(line + f * th))
                P = np.array([[x, x * math.tan(aim) + y_r]])
                t, unresolved, insufficient = solve_translation(P, nv, th, y_r)
                a_q = math.atan2(P[0, 1] + t[0], x)
                n += 1
                if unresolved[0] or insufficient[0] or not (t[0] > -y_r and line + th < a_q < math.pi / 2 and abs(y_r + t[0]) > 1e-6):  # fmt: skip
                    wrong.append(f"{deg:g} deg, room {room:g}, P {f:g} theta off the normal: t {t[0]:.4g} (first aim {-y_r:g}), Q's line {a_q - line - th:.3g} rad beyond the edge")  # fmt: skip
    tally.check("dual-origin:push", "dual-origin", n == 36 and not wrong, f"{n} pairs whose first aim puts R at the origin" + (f"; {len(wrong)} not pushed the paper's way short of the vertical, first {wrong[0]}" if wrong else ": each pushed further the paper's way, short of the vertical"))  # fmt: skip


def dual_origin(tally: Any, rng: np.random.Generator) -> None:
    """The dual construction where the origin constraint bites: R at the origin with normal
    +x (so placement is a pure translation to (0, y_R)), P on a grid around it, some exactly
    on the y-axis and one placed exactly at the origin. Decided verdicts must equal the
    closed-form line test wherever it is clear of the band, and translation must be needed."""
    _translation_clearance(tally, rng)
    _translation_push(tally)

    xs = np.array([-6.0, -3.0, -1.0, 0.0, 1.0, 2.0, 5.0, 8.0])
    ys = np.array([-DEFAULT_BASE_HEIGHT, -7.0, -2.0, 0.5, 3.0, 6.0])
    gx, gy = np.meshgrid(xs, ys)
    po = np.stack([gx.ravel(), gy.ravel()], axis=1)
    po = po[np.hypot(po[:, 0], po[:, 1]) > 0]
    reps = 6
    po = np.repeat(po, reps, axis=0)
    ang = rng.uniform(0, 2 * np.pi, len(po))
    to_r = -po / np.hypot(po[:, 0], po[:, 1])[:, None]  # every other normal faces R
    no = np.where((np.arange(len(po)) % 2 == 0)[:, None], to_r, np.stack([np.cos(ang), np.sin(ang)], axis=1))  # fmt: skip
    pb = np.zeros_like(po)
    nb = np.tile([1.0, 0.0], (len(po), 1))
    worst, moved, undecided, compared = 0, 0, 0, 0
    # 0.1 and 89.9 deg: where the translation's trigger is capped (by 1e-3 rad, by the
    # admissible arc (pi - 2 theta) / 8)
    for deg in (0.1, 10.0, 45.0, 70.0, 89.9):
        theta = math.radians(deg)
        want = closure.sign_blind_margin(pb, nb, po, no, theta)
        for literal, fn in ((True, dual.dual_test), (False, dual.dual_projective)):
            r = fn(pb, nb, po, no, theta)
            ok = r.decided & (np.abs(want) > DEFAULT_BAND)
            worst += int(np.count_nonzero(ok & (r.verdict != (want > 0))))
            compared += int(np.count_nonzero(ok))
            undecided += int(np.count_nonzero(~r.decided))
            if literal:  # only the literal test translates
                moved += int(np.count_nonzero(np.abs(r.translation) > 0))
    tally.check("dual-origin:verdicts", "dual-origin", worst == 0 and compared > 0, f"{compared} decided pairs compared with the line test, {worst} differ; {undecided} undecided")  # fmt: skip
    tally.check("dual-origin:translated", "dual-origin", moved > 0, f"{moved} pairs translated off the origin constraint")  # fmt: skip
    # The trigger as docs/method.md#translation-rule states it: a translation when a line
    # through the origin lies within min(1e-3, (pi - 2 theta) / 8) rad of P's cone. P'
    # (placed: R at the origin with normal +x is moved to (0, y_R)) sees the origin at
    # theta + delta from its normal line; within the trigger (0.5 and 0.9 of it) it must
    # translate, beyond it (1.1 and 2 times) not.
    wrong, tried = [], 0
    for deg in (0.1, 30.0, 89.9):
        theta = math.radians(deg)
        trig = min(1e-3, (math.pi - 2.0 * theta) / 8.0)
        for placed in ((3.0, 2.0), (-2.0, 7.0), (4.0, -1.5)):
            q = np.array([placed])
            u = -q / np.linalg.norm(q)
            for frac in (0.5, 0.9, 1.1, 2.0):
                for sign in (1.0, -1.0):
                    n = rotated(u, np.array([sign * (theta + frac * trig)]))
                    r = dual.dual_test(np.zeros((1, 2)), np.array([[1.0, 0.0]]), q - [0.0, DEFAULT_BASE_HEIGHT], n, theta)  # fmt: skip
                    tried += 1
                    if (abs(float(r.translation[0])) > 0) != (frac < 1.0):
                        wrong.append(f"{deg:g} deg, P' {placed}, {frac:g} x trigger: translation {float(r.translation[0]):.3g}")  # fmt: skip
    tally.check("dual-origin:trigger", "dual-origin", not wrong, f"{tried} pairs at 0.5, 0.9, 1.1 and 2 times the trigger from the origin's line" + (f"; {len(wrong)} against the rule, first {wrong[0]}" if wrong else ": translated exactly within it"))  # fmt: skip
    # P' on the y-axis with the vertical in its cone: Q's direction is vertical for every
    # t, so no translation is admissible (docs/method.md#translation-rule): unresolved, the
    # status ORIGIN_UNRESOLVED and no verdict, in dual_test and in the cross-checker's loop
    wrong, tried = [], 0
    for deg in (10.0, 45.0):
        theta = math.radians(deg)
        for y in (3.0, -2.0, 7.0):
            q = np.array([[0.0, y]])
            for nv in ((0.0, 1.0), (0.0, -1.0), (math.sin(0.5 * theta), math.cos(0.5 * theta))):
                args = (np.zeros((1, 2)), np.array([[1.0, 0.0]]), q - [0.0, DEFAULT_BASE_HEIGHT], np.array([nv]), theta)  # fmt: skip
                r = dual.dual_test(*args)
                v, st, _ = dual.dual_verdicts(*args)
                tried += 1
                if not (int(r.status[0]) == int(st[0]) == dual.PairStatus.ORIGIN_UNRESOLVED and int(v[0]) == -1 and not r.decided[0]):  # fmt: skip
                    wrong.append(f"{deg:g} deg, P' (0, {y:g}), normal {nv}: status {int(r.status[0])}, {int(st[0])}, verdict {int(v[0])}")  # fmt: skip
    tally.check("dual-origin:unresolved", "dual-origin", not wrong, f"{tried} pairs on the y-axis with the vertical in the cone" + (f"; {len(wrong)} not unresolved, first {wrong[0]}" if wrong else ": each unresolved, no verdict"))  # fmt: skip


def _touching_tolerance(tally: Any) -> None:
    """Touching counts, within the predicates' relative tolerance (docs/method.md#fact-1-tolerances):
    R at the origin with normal +x, P on the line at theta + RTOL / 2 from it (both sides),
    P's normal back along the chord, at distances 0.5 to 10: both dual tests say graspable;
    1e-9 rad outside, neither. (Measured: the projective test touches up to about 1-3 RTOL
    here and the literal up to about 10.)"""
    from dualgrasp.geometry.segments import RTOL

    wrong = []
    R, nR = np.zeros((2, 2)), np.tile([1.0, 0.0], (2, 1))
    for deg in (10.0, 30.0, 45.0, 60.0):
        theta = math.radians(deg)
        for off, want in ((0.5 * RTOL, True), (1e-9, False)):
            a = np.array([1.0, -1.0]) * (theta + off)
            for length in (0.5, 1.0, 3.0, 10.0):
                P = length * np.column_stack([np.cos(a), np.sin(a)])
                nP = -P / np.linalg.norm(P, axis=1, keepdims=True)
                for f in (dual.dual_test, dual_projective):
                    v = f(R, nR, P, nP, theta).verdict
                    if not (v.all() if want else not v.any()):
                        wrong.append(f"{f.__name__} at {deg:g} deg, {off:g} rad outside, length {length:g}")  # fmt: skip
    tally.check("dual-details:touching-tolerance", "dual-details", not wrong, "chords RTOL/2 outside a cone edge touch, 1e-9 rad outside do not, in both dual tests, 4 angles x 4 lengths" + (f"; {len(wrong)} wrong, first {wrong[0]}" if wrong else ""))  # fmt: skip


def _corner_flags(tally: Any) -> None:
    """A contact flagged as on a corner has no normal (docs/method.md, the statuses): both
    dual tests and dual_verdicts give its pair the status `corner` and no verdict, whatever
    normal is passed for it (NaN included, which is refused anywhere else), for the base
    contact, the other or both; unflagged pairs keep their verdict (a squeezing pair)."""
    p1, p2 = np.array([[0.0, 0.0]] * 4), np.array([[1.0, 0.0]] * 4)
    n1 = np.array([[np.nan, np.nan], [1.0, 0.0], [np.nan, np.nan], [1.0, 0.0]])
    n2 = np.array([[-1.0, 0.0], [np.nan, np.nan], [np.nan, np.nan], [-1.0, 0.0]])
    c1, c2 = np.array([True, False, True, False]), np.array([False, True, True, False])
    corner = int(dual.PairStatus.CORNER)
    got = []
    try:
        for f in (dual.dual_test, dual.dual_projective):
            r = f(p1, n1, p2, n2, 0.3, corner_base=c1, corner_other=c2)
            got.append((f.__name__, r.status.tolist(), r.verdict.tolist()))
        v, st, _ = dual.dual_verdicts(p1, n1, p2, n2, 0.3, corner_base=c1, corner_other=c2)
        got.append(("dual_verdicts", st.tolist(), v.tolist()))
    except Exception as exc:  # a refusal of the corners' NaN normals is what this check is for
        tally.check("dual-details:corner-flags", "dual-details", False, f"{type(exc).__name__}: {exc}")  # fmt: skip
        return
    ok = all(st[:3] == [corner] * 3 and st[3] == 0 and bool(v[3]) and not any(v[k] == 1 for k in range(3)) for _, st, v in got)  # fmt: skip
    tally.check("dual-details:corner-flags", "dual-details", ok, f"pairs with the base, the other and both contacts on a corner, then none: {got}")  # fmt: skip


def dual_details(tally: Any, rng: np.random.Generator) -> None:
    """What the dual construction reports besides its verdict, and its exact edges.

    - Proposition 1 traced as Fig. 5(b) draws it (trace lines through the dual origin)
      equals the closed form u = -b0 tan(phi);
    - where the literal test needed no translation, its intersection point is the projective
      test's;
    - pairs exactly on a cone edge in floating point (integer coordinates, axis-aligned
      normals, chords (1, 1), (2, 1), (1, 2) for mu = 1, 1/2, 2): Fact 1 is closed (touching
      segments meet), so both dual tests must say yes, and agree."""
    _touching_tolerance(tally)
    _corner_flags(tally)

    lad = ladder_pairs(30.0, rng, copies=1)
    p1, n1, p2, n2 = lad["p1"], lad["n1"], lad["p2"], lad["n2"]
    theta = math.radians(30.0)
    tr = gsi.standardise_traced(p1, n1, p2, n2, theta, 5.0)
    st = gsi.standardise(p1, n1, p2, n2, theta, 1.0 / tr.b0)
    ok = ~st.wraps & np.isfinite(tr.translation)
    # the standardised segment as a set (which end is alpha depends only on edge labels),
    # relative to its size
    got = np.sort(np.stack([tr.alpha[ok], tr.delta[ok]], axis=1), axis=1)
    want = np.sort(np.stack([st.alpha[ok], st.delta[ok]], axis=1), axis=1)
    err = float(np.max(np.abs(got - want) / np.maximum(1.0, np.abs(want)))) if ok.any() else math.inf  # fmt: skip
    tally.check("dual:traced-standardisation", "dual-details", err < 1e-7, f"{int(ok.sum())} pairs, largest relative |traced - closed form| {err:.1e}")  # fmt: skip
    lit = dual.dual_test(p1, n1, p2, n2, theta)
    proj = dual.dual_projective(p1, n1, p2, n2, theta)
    both = lit.decided & proj.decided & lit.verdict & proj.verdict & (lit.translation == 0)
    gap = float(np.max(np.abs(lit.point[both] - proj.point[both]))) if both.any() else math.inf
    tally.check("dual:points", "dual-details", gap < 1e-9, f"{int(both.sum())} untranslated graspable pairs, largest |literal - projective point| {gap:.1e}")  # fmt: skip
    rows = []
    for mu, (cx, cy) in ((1.0, (1, 1)), (0.5, (2, 1)), (2.0, (1, 2))):
        for ox, oy in ((0, 0), (3, -2), (-5, 4)):
            # contact 1 at the origin, normal +x; the chord (cx, cy) is on its cone's edge;
            # contact 2 straight across (normal along -chord's x)
            rows.append(((ox, oy), (1.0, 0.0), (ox + cx, oy + cy), (-1.0, 0.0), mu))
    worst = 0
    for a, na, b, nb, mu in rows:
        th = math.atan(mu)
        args = (np.array([a], float), np.array([na]), np.array([b], float), np.array([nb]))
        v1 = dual.dual_test(*args, th)
        v2 = dual.dual_projective(*args, th)
        if not (bool(v1.verdict[0]) and bool(v2.verdict[0])):
            worst += 1
    tally.check("dual:exact-edges", "dual-details", worst == 0, f"{len(rows)} pairs exactly on a cone edge; {worst} not graspable by both dual tests")  # fmt: skip


def fused_at_ties(tally: Any, rng: np.random.Generator) -> None:
    """The cross-checker's fused sign path gives the margins' verdicts bit for bit, also on
    pairs within a few ulps of a cone's edge, where its dots and crosses cannot tell and the
    margin must decide (docs/method.md#fc-dots-crosses)."""
    theta = 0.3
    # pairs on the x axis; one normal at theta + d from the chord (d from -1e-13 to 1e-13 and
    # a few ulps), the other turned by a random angle well inside its cone
    d = np.concatenate([np.array([0.0, 5e-17, -5e-17, 2e-16, -2e-16, 1e-15, -1e-15, 1e-13, -1e-13]), rng.uniform(-1e-14, 1e-14, 40)])  # fmt: skip
    m = 2 * d.size
    a = theta + d
    P = np.vstack([np.zeros((m, 2)), np.column_stack([np.ones(m), np.zeros(m)])])
    turn = rng.uniform(-0.5 * theta, 0.5 * theta, d.size)
    inside = np.column_stack([np.cos(turn), np.sin(turn)])
    edge = np.column_stack([np.cos(a), np.sin(a)])
    # first contact 1 on its cone's edge, then contact 2 on its own (the chord reversed)
    N = np.vstack([edge, inside, -inside, -edge])
    i, j = np.arange(m), np.arange(m, 2 * m)
    for mode in ("any", "squeeze", "spread"):
        v, dg = np.empty(m, np.int8), np.empty(m, bool)
        near = closure_verdicts(contact_columns(P, N), i, j, theta, 0.5, mode=mode, verdict=v, degenerate=dg)  # fmt: skip
        ref = closed_form(P[i], N[i], P[j], N[j], theta, 0.5 * (P[i] + P[j]), 0.5, mode=mode, epsilon=False).verdict  # fmt: skip
        bad = int(np.count_nonzero(v != ref))
        # the robustness estimators' test (closes_xy) takes the same way at the same ties,
        # on the pairs moved off the origin by (-3, 0.5) (exact: the chords are the same
        # bits), so that a chord read from one contact's position alone shows
        Q = P + np.array([-3.0, 0.5])
        xy = closes_xy(Q[i, 0], Q[i, 1], N[i, 0], N[i, 1], Q[j, 0], Q[j, 1], N[j, 0], N[j, 1], theta, mode)  # fmt: skip
        bad += int(np.count_nonzero(xy != (ref == 1)))
        # the spread mode's pairs here are far from its edge: nothing for the margin to decide
        tally.check(f"fused-at-ties:{mode}", "fused-at-ties", bad == 0 and (near > 0 or mode == "spread"), f"{m} pairs within 1e-13 of a cone edge, {near} decided by the margin; {bad} verdicts (fused loop and closes_xy) differ from the closed form's (values {sorted(set(v.tolist()))})")  # fmt: skip
    # The band is relative to |q| + c, so the object's units never change which pairs the
    # margin decides: the same pairs (and some 3e-12 to 1e-11 off the edge, outside the band
    # at unit size) scaled by 2**-20 and 2**20, exact in floating point, send the same
    # pairs to the margin and get the same verdicts.
    ds = np.concatenate([d, [3e-12, -3e-12, 1e-11, -1e-11]])
    ms = 2 * ds.size
    as_ = theta + ds
    turn_s = np.concatenate([turn, [0.1, -0.1, 0.05, -0.05]])
    ins = np.column_stack([np.cos(turn_s), np.sin(turn_s)])
    eds = np.column_stack([np.cos(as_), np.sin(as_)])
    Ns = np.vstack([eds, ins, -ins, -eds])
    Ps = np.vstack([np.zeros((ms, 2)), np.column_stack([np.ones(ms), np.zeros(ms)])])
    si, sj = np.arange(ms), np.arange(ms, 2 * ms)
    seen = []
    for scale in (1.0, 2.0**-20, 2.0**20):
        v, dg = np.empty(ms, np.int8), np.empty(ms, bool)
        near = closure_verdicts(contact_columns(scale * Ps, Ns), si, sj, theta, 0.5 * scale, mode="squeeze", verdict=v, degenerate=dg)  # fmt: skip
        seen.append((near, v.copy()))
    same = all(n == seen[0][0] and np.array_equal(v, seen[0][1]) for n, v in seen)
    tally.check("fused-at-ties:scale", "fused-at-ties", same and 0 < seen[0][0] < ms, f"{ms} pairs at sizes 1, 2**-20 and 2**20: {[n for n, _ in seen]} decided by the margin" + (", verdicts equal" if same else ", not the same pairs or verdicts (the band must scale with the pair)"))  # fmt: skip
    # The band is relative to |q| + c (docs/method.md#fc-dots-crosses): at a half-angle near
    # 90 deg with chords 10 long, q = d . n is about 0.01 and c = |d x n| about 10, and the
    # same ties must still go to the margin.
    wide = 1.5697
    aw = wide + d
    Pw = np.vstack([np.zeros((m, 2)), np.column_stack([10.0 * np.ones(m), np.zeros(m)])])
    Nw = np.vstack([np.column_stack([np.cos(aw), np.sin(aw)]), inside, -inside, -np.column_stack([np.cos(aw), np.sin(aw)])])  # fmt: skip
    v, dg = np.empty(m, np.int8), np.empty(m, bool)
    near = closure_verdicts(contact_columns(Pw, Nw), i, j, wide, 5.0, mode="squeeze", verdict=v, degenerate=dg)  # fmt: skip
    ref = closed_form(Pw[i], Nw[i], Pw[j], Nw[j], wide, 0.5 * (Pw[i] + Pw[j]), 5.0, mode="squeeze", epsilon=False).verdict  # fmt: skip
    bad = int(np.count_nonzero(v != ref))
    tally.check("fused-at-ties:wide-cone", "fused-at-ties", bad == 0 and near > 0, f"{m} pairs within 1e-13 of the edge of a cone of {math.degrees(wide):.2f} deg, chords 10 long: {near} decided by the margin; {bad} verdicts differ from the closed form's")  # fmt: skip
    # Pairs clear of every cone edge are the dots' and crosses' to decide: the margin, the
    # slow path, decides none of them (a three-valued "and" that lost a "no" would send them).
    Q = rng.normal(size=(400, 2))
    M = rng.normal(size=(400, 2))
    M /= np.linalg.norm(M, axis=1, keepdims=True)
    k = np.arange(200)
    cf = closed_form(Q[k], M[k], Q[k + 200], M[k + 200], theta, 0.5 * (Q[k] + Q[k + 200]), 1.0, epsilon=False)  # fmt: skip
    clear = np.flatnonzero((np.abs(cf.squeeze_margin) > 1e-6) & (np.abs(cf.spread_margin) > 1e-6))
    v, dg = np.empty(clear.size, np.int8), np.empty(clear.size, bool)
    near = closure_verdicts(contact_columns(Q, M), k[clear], k[clear] + 200, theta, 1.0, mode="any", verdict=v, degenerate=dg)  # fmt: skip
    tally.check("fused-at-ties:clear-pairs", "fused-at-ties", near == 0 and bool(np.array_equal(v, cf.verdict[clear])), f"{clear.size} pairs clear of every edge: {near} sent to the margin (none may be), verdicts equal: {bool(np.array_equal(v, cf.verdict[clear]))}")  # fmt: skip


def coincident_scale(tally: Any) -> None:
    """The coincidence rule's scale is the larger of the pair's length scale rho and its
    coordinates' max-norm (docs/method.md#coincident-contacts): two contacts 1e-10 apart
    near the origin coincide for rho = 1 (1e-10 <= 1e-9 x 1) and do not for rho = 1e-12
    (1e-10 > 1e-9 x 1e-10), in the cross-checker's fused loop and in the closed form."""
    P = np.array([[1e-11, 0.0], [1e-11 + 1e-10, 0.0]])
    N = np.array([[1.0, 0.0], [-1.0, 0.0]])  # facing: a squeeze that closes unless coincident
    i, j = np.array([0]), np.array([1])
    got = {}
    for rho in (1.0, 1e-12):
        v, dg = np.empty(1, np.int8), np.empty(1, bool)
        closure_verdicts(contact_columns(P, N), i, j, 0.3, rho, mode="any", verdict=v, degenerate=dg)  # fmt: skip
        cf = closed_form(P[i], N[i], P[j], N[j], 0.3, 0.5 * (P[i] + P[j]), rho, epsilon=False)
        got[rho] = (int(v[0]), bool(dg[0]), int(cf.verdict[0]))
    # The rule's boundary is closed: at exactly the tolerance (1e-9 x scale 1: the same
    # float, squared the same way on both sides) the contacts coincide, one ulp beyond not.
    tol = COINCIDENT_RTOL * 1.0
    edge = coincident(np.array([[0.0, 1.0], [0.0, 1.0]]), np.array([[tol, 1.0], [np.nextafter(tol, 1.0), 1.0]]))  # fmt: skip
    ok = got[1.0] == (-1, True, -1) and got[1e-12] == (1, False, 1) and edge.tolist() == [True, False]  # fmt: skip
    tally.check("predicates:coincident-scale", "predicates", ok, f"pair 1e-10 apart near the origin: (fused verdict, degenerate, closed form) {got}; want (-1, True, -1) at rho 1, (1, False, 1) at rho 1e-12; at the tolerance and one ulp beyond {edge.tolist()}, want [True, False]")  # fmt: skip


def dual_point_on_segments(tally: Any) -> None:
    """Where a dual test says yes, its dual point lies on the lines of both reported
    segments (the projective one's segments may pass through infinity: docs/method.md,
    the projective dual), and for the translated construction inside both finite segments."""

    def off_line(p: Array, a: Array, b: Array) -> Array:
        e, v = b - a, p - a
        return np.abs(e[:, 0] * v[:, 1] - e[:, 1] * v[:, 0]) / (np.hypot(*e.T) * np.maximum(np.hypot(*v.T), 1.0))  # fmt: skip

    def off_segment(p: Array, a: Array, b: Array) -> Array:
        e = b - a
        t = np.clip(np.einsum("ij,ij->i", p - a, e) / np.maximum(np.einsum("ij,ij->i", e, e), 1e-300), 0.0, 1.0)  # fmt: skip
        return np.hypot(*(a + t[:, None] * e - p).T) / np.maximum(np.abs(p).max(axis=1), 1.0)

    for name in ("paper-quadrangle", "L-shape", "ellipse"):
        c = contacts_mod.sample(shapes.builtin(name), 40)
        i, j = np.triu_indices(40, 1)
        for f in (dual.dual_test, dual_projective):
            r = f(c.p[i], c.n[i], c.p[j], c.n[j], math.radians(25.0))
            fin = r.verdict & np.isfinite(r.base_segment).all(axis=(1, 2)) & np.isfinite(r.other_segment).all(axis=(1, 2)) & np.isfinite(r.point).all(axis=1)  # fmt: skip
            seg = (r.base_segment[fin], r.other_segment[fin])
            worst = max(float(off_line(r.point[fin], s_[:, 0], s_[:, 1]).max(initial=0.0)) for s_ in seg)  # fmt: skip
            if f is dual.dual_test:
                worst = max(worst, max(float(off_segment(r.point[fin], s_[:, 0], s_[:, 1]).max(initial=0.0)) for s_ in seg))  # fmt: skip
            tally.check(f"dual-point-on-segments:{f.__name__}:{name}", "dual-details", int(fin.sum()) > 0 and worst <= 1e-12, f"{int(fin.sum())} pairs with a finite dual point, farthest {worst:.2g} (relative) off a reported segment")  # fmt: skip
            # R' is [(a, b0), (-a, b0)] with |a| = |b0| tan(theta) (docs/method.md#dual-map)
            ok = r.status == 0
            b0, ends = r.b0[ok][:, None], r.base_segment[ok]
            off = max(float(np.max(np.abs(ends[:, :, 1] - b0) / np.abs(b0), initial=0.0)), float(np.max(np.abs(np.abs(ends[:, :, 0]) - np.abs(b0) * math.tan(math.radians(25.0))) / np.abs(b0), initial=0.0)))  # fmt: skip
            tally.check(f"dual-base-image:{f.__name__}:{name}", "dual-details", int(ok.sum()) > 0 and off <= 1e-12, f"{int(ok.sum())} pairs: R' ends (+-a, b0) with |a| = |b0| tan theta to {off:.2g} relative")  # fmt: skip
            # what `dualgrasp dual --json` prints of a pair is the result's own numbers
            mism = []
            for k in range(0, len(i), 7):
                d = r.pair(k)

                def same(x: Any, v: Array) -> bool:
                    return (x is None and not np.all(np.isfinite(v))) or (x is not None and np.array_equal(np.asarray(x), v))  # fmt: skip

                fields = (same(d["point"], r.point[k]), *(same(d[key][e], getattr(r, key)[k, e]) for key in ("base_segment", "other_segment") for e in (0, 1)), d["b0"] == float(r.b0[k]) or (math.isnan(d["b0"]) and math.isnan(r.b0[k])), d["translation"] == float(r.translation[k]))  # fmt: skip
                # its verdict where the status is ok, null where it is not (`dualgrasp dual --json`)
                told = d["intersect"]
                fields += ((told is None) == (int(r.status[k]) != 0) and (told is None or told == bool(r.verdict[k])),)  # fmt: skip
                if not all(fields):
                    mism.append(k)
            tally.check(f"dual-json:{f.__name__}:{name}", "dual-details", not mism, f"{len(range(0, len(i), 7))} pairs' JSON against the result's arrays" + (f"; {len(mism)} differ, first pair {mism[0]}" if mism else ": the same numbers"))  # fmt: skip
