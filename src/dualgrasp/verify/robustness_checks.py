"""The robustness estimators against closed forms derived by hand (docs/method.md#verify-robustness).

- **disk**: two contacts at angles ``phi1``, ``phi2`` of a circle of radius r are in force
  closure iff ``|dphi - pi| < 2 theta`` (the chord meets each inward normal at
  ``|pi - dphi| / 2``); slides of ``N(0, sigma^2)`` in arc length move ``dphi`` by
  ``N(0, 2 sigma^2 / r^2)``, so the robust probability is
  ``Phi((2 theta - e) / s) - Phi((-2 theta - e) / s)`` with ``e = dphi - pi`` and
  ``s = sigma sqrt(2) / r`` (arguments wrapped to one turn);
- **rectangle**: on the facing long sides of the 4 x 2 rectangle the pair closes iff the
  horizontal offset of the contacts is below ``2 tan theta``, the band
  ``|s1 + s2 - 10| < 2 tan theta`` in arc length: the same closed form with ``e`` the
  nominal offset and ``s = sigma sqrt(2)``;
- **regions**: on random edge pairs of the built-in non-convex polygons, a point of the
  edge box is inside the exact region ``A s < b`` iff the pair there passes the squeeze (or
  spread) test written here on the contour's own points and normals; the map's bounds
  (any shape, from a grid of contacts) bracket those exact regions on polygons;
- **polygons**: the force-closure polygons of the square's adjacent sides and the
  rectangle's facing sides against their vertices derived by hand, in the documented order;
- **the contour table**: on a disk its stated interpolation error is the chord's sagitta
  ``r (1 - cos(pi / N))``.

The Monte Carlo estimate must lie within 4.5 standard errors of the closed form, and the
exact polygon integral's bracket ``[lower, upper]`` must hold it within its stated error.

Examples
--------
>>> round(band(0.0, 1.0, 1 / 2**0.5), 12)  # P(|Z| < 1)
0.682689492137
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dualgrasp.config import VERIFY_MC_SE_LIMIT
from dualgrasp.geometry.shapes import builtin
from dualgrasp.robustness.edges import edge_frames, halfplanes, polygon_vertices
from dualgrasp.robustness.probability import (
    band_probability,
    contour,
    gaussian_polygon_integral,
    leave_probability,
    polygon_probability,
    robust_probability_mc,
)
from dualgrasp.robustness.regions import _corner_jumps, map_regions, pair_polygons, polygon_regions

__all__ = ["band", "check_robustness"]

GROUP = "robustness"
#: Monte Carlo against a closed form: within this many standard errors (config).
SE_LIMIT = VERIFY_MC_SE_LIMIT


def _phi(x: float) -> float:
    """The standard normal CDF by hand, from ``math.erf``."""
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


def band(e: float, w: float, sigma: float) -> float:
    """P(|e + sigma sqrt(2) Z| < w), Z standard normal (sigma > 0)."""
    s = sigma * math.sqrt(2.0)
    return _phi((w - e) / s) - _phi((-w - e) / s)


def _mc(tally: Any, label: str, shape: Any, s1: float, s2: float, th: float, sigma: float, want: float, rng: np.random.Generator, draws: int) -> None:  # fmt: skip
    # with fresh draws per pair and with common random numbers (the same draws for every
    # pair): one hand value, one standard error
    for common, tag in ((False, ""), (True, ":common")):
        p, se = robust_probability_mc(shape, [s1, s1], [s2, s2], th, sigma, draws, rng, common=common)  # fmt: skip
        z = max(abs(float(q) - want) / max(float(e), 1.0 / draws) for q, e in zip(p, se, strict=True))  # fmt: skip
        tally.check(label + tag, GROUP, z <= SE_LIMIT, f"Monte Carlo {float(p[0]):.4f} ± {float(se[0]):.4f} and {float(p[1]):.4f}, hand {want:.4f} (up to {z:.1f} standard errors)")  # fmt: skip


def _leave(tally: Any) -> None:
    """P(x + sigma Z leaves [0, L]) by hand (math.erf): 1 - (Phi((L - x) / sigma) - Phi(-x / sigma))."""
    cases = ((0.3, 1.0, 0.2), (0.9, 2.0, 0.5), (0.05, 0.5, 0.03), (1.0, 1.0, 2.0))
    want = [1.0 - (_phi((L - x) / sg) - _phi(-x / sg)) for x, L, sg in cases]
    got = [float(leave_probability(x, L, sg)) for x, L, sg in cases]
    worst = max(abs(g - w) for g, w in zip(got, want, strict=True))
    tally.check("robustness:leave-probability", GROUP, worst <= 1e-12, f"4 contacts on edges, sigma 0.03 to 2: {[round(g, 6) for g in got]}, by hand {[round(w, 6) for w in want]}")  # fmt: skip


def _jumps(tally: Any) -> None:
    """The corners' turns summed over each contact's cell, by hand on the square (corners at
    0, 2, 4, 6, each a quarter turn): 300 contacts s = 8 k / 300, cells of half-width
    h / 2 = 4 / 300; more than 256 contacts, so the sums run in several blocks."""
    sq = builtin("square")
    s = 8.0 * np.arange(300) / 300
    h = 8.0 / 300
    corners = np.array([0.0, 2.0, 4.0, 6.0])
    d = np.abs(np.mod(s[:, None] - corners[None, :] + 4.0, 8.0) - 4.0)
    want = (d <= 0.5 * h + 1e-12).sum(axis=1) * (math.pi / 2)
    got = _corner_jumps(sq, s, h)
    ok = (
        got.shape == want.shape
        and bool(np.allclose(got, want, atol=1e-9))
        and int(np.count_nonzero(want)) >= 4
    )
    tally.check("robustness:corner-jumps", GROUP, ok, f"{int(np.count_nonzero(want))} of 300 contacts within h/2 of a corner of the square, each a quarter turn: {'the same' if ok else 'sums differ'}")  # fmt: skip


def _disk(tally: Any, rng: np.random.Generator, draws: int) -> None:
    disk = builtin("disk")
    r = disk.perimeter / (2.0 * math.pi)
    for _ in range(3):
        th = math.radians(float(rng.uniform(10, 40)))
        s1 = float(rng.uniform(0, disk.perimeter))
        # dphi - pi near the band's edge and a spread of the band's order: 0 < P < 1
        e = float(rng.choice([-1.0, 1.0]) * rng.uniform(0.7, 1.3)) * 2 * th
        s2 = (s1 + (math.pi + e) * r) % disk.perimeter
        sigma = float(rng.uniform(0.2, 0.5)) * th * r
        want = band(e, 2 * th, sigma / r)
        _mc(tally, f"robustness:disk-mc@{math.degrees(th):.1f}", disk, s1, s2, th, sigma, want, rng, draws)  # fmt: skip


def _rectangle(tally: Any, rng: np.random.Generator, draws: int) -> None:
    rect = builtin("rectangle")
    for _ in range(3):
        th = math.radians(float(rng.uniform(15, 40)))
        w = 2.0 * math.tan(th)
        offset = float(rng.choice([-1.0, 1.0]) * rng.uniform(0.8, 1.2)) * w  # near the band's edge
        s1 = 2.0 + float(rng.uniform(-0.3, 0.3))
        s2 = 10.0 - s1 + offset
        sigma = float(rng.uniform(0.05, 0.2))
        want = band(offset, w, sigma)
        _mc(tally, f"robustness:rectangle-mc@{math.degrees(th):.1f}", rect, s1, s2, th, sigma, want, rng, draws)  # fmt: skip
        e = polygon_probability(rect, s1, s2, th, sigma)
        ok = e.lower - e.quadrature_error - 1e-9 <= want <= e.upper + e.quadrature_error + 1e-9
        tally.check(f"robustness:rectangle-exact@{math.degrees(th):.1f}", GROUP, ok, f"exact bracket [{e.lower:.6f}, {e.upper:.6f}] (error {e.quadrature_error:.1g}), hand {want:.6f}")  # fmt: skip


def _closes(d: np.ndarray, n1: np.ndarray, n2: np.ndarray, th: float, sign: float) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Whether sign * d is inside cone 1 and -sign * d inside cone 2; and the worst margin."""
    u = sign * d / np.linalg.norm(d, axis=1, keepdims=True)
    a1 = np.arccos(np.clip((u * n1).sum(1), -1, 1))
    a2 = np.arccos(np.clip((-u * n2).sum(1), -1, 1))
    worst = np.maximum(a1, a2)
    return worst < th, np.abs(worst - th)


def _regions(tally: Any, rng: np.random.Generator, points: int) -> None:
    for name in ("L-shape", "star", "paper-quadrangle"):
        shape = builtin(name)
        fr = edge_frames(shape.vertices)
        done = 0
        for _ in range(200):  # edge pairs whose nominal pair closes (the region is not empty)
            if done == 3:
                break
            th = math.radians(float(rng.uniform(10, 45)))
            e1, e2 = rng.choice(len(fr.L), 2, replace=False)
            x = rng.uniform(0.05, 0.95, 2) * fr.L[[e1, e2]]
            s = (fr.start[[e1, e2]] + x - shape.start) % shape.perimeter
            fc, A, b, c, _, _ = pair_polygons(shape, [s[0]], [s[1]], th)
            if not fc[0]:
                continue
            done += 1
            pts = rng.uniform(0, 1, (points, 2)) * fr.L[[e1, e2]]
            inside = np.all(pts @ A[0].T < b[0], axis=1)
            P1, N1, _ = shape.evaluate((fr.start[e1] + pts[:, 0] - shape.start) % shape.perimeter)
            P2, N2, _ = shape.evaluate((fr.start[e2] + pts[:, 1] - shape.start) % shape.perimeter)
            d = P2 - P1
            # The region is of the orientation that closes at the nominal pair (d . n1 > 0: squeeze).
            pn1, pn2, _ = shape.evaluate(np.array(s))
            sign = 1.0 if float((pn1[1] - pn1[0]) @ pn2[0]) > 0 else -1.0
            hand, gap = _closes(d, N1, N2, th, sign)
            firm = gap > 1e-9
            bad = int(np.count_nonzero(firm & (hand != inside)))
            tally.check(f"robustness:regions:{name}:edges{e1}-{e2}@{math.degrees(th):.1f}", GROUP, bad == 0 and inside.any(), f"{int(firm.sum())} points of the edge box, {int(inside.sum())} inside; {bad} differ from the hand test")  # fmt: skip


def _map_bounds(tally: Any, rng: np.random.Generator, n: int, pairs: int) -> None:
    """The map's bounds bracket the exact regions on polygons: radius <= exact <= upper, and
    the same for the area (the map's boxes are made of grid cells inside and around the
    exact set)."""
    for name in ("square", "L-shape", "paper-quadrangle"):
        shape = builtin(name)
        th = math.radians(float(rng.uniform(15, 40)))
        m = map_regions(shape, th, n)
        R = m.regions
        cand = np.flatnonzero(R.fc & (R.radius > 0))
        pick = rng.choice(cand, min(pairs, cand.size), replace=False) if cand.size else cand
        ex = polygon_regions(shape, m.s[pick // n], m.s[pick % n], th)
        tol = 1e-12 * shape.perimeter
        # read as users read a grid pair (i, j), through MapRegions.at
        A = m.at(pick // n, pick % n)
        bad = int(np.count_nonzero(
            (A.radius > ex.radius + tol) | (ex.radius > A.radius_upper + tol)
            | (A.area > ex.area + tol**2) | (ex.area > A.area_upper + tol**2) | ~ex.fc | ~A.fc
        ))  # fmt: skip
        tally.check(f"robustness:map-bounds:{name}@{math.degrees(th):.1f}", GROUP, bad == 0 and pick.size > 0, f"{pick.size} pairs of {n} contacts; {bad} outside the map's bounds")  # fmt: skip
        # what each says of itself: the map gives bounds at its grid step, the polygon exact
        flags = (R.exact, R.resolution, ex.exact, ex.resolution)
        ok = flags[0] is False and flags[1] > 0 and flags[2] is True and flags[3] == 0
        tally.check(f"robustness:exactness:{name}", GROUP, ok, f"map exact={flags[0]} at step {flags[1]:.3g} (bounds), polygon exact={flags[2]} at step {flags[3]:g}")  # fmt: skip
        # The map's force-closure flags at every pair of its grid: the hand test, either way.
        P, N, _ = shape.evaluate(m.s)
        i, j = np.divmod(np.arange(n * n), n)
        d = P[j] - P[i]
        ok = np.linalg.norm(d, axis=1) > 1e-9 * shape.perimeter
        sq, gap1 = _closes(np.where(ok[:, None], d, 1.0), N[i], N[j], th, 1.0)
        sp, gap2 = _closes(np.where(ok[:, None], d, 1.0), N[i], N[j], th, -1.0)
        hand = ok & (sq | sp)
        firm = ok & (gap1 > 1e-9) & (gap2 > 1e-9)
        wrong = int(np.count_nonzero(firm & (hand != R.fc)))
        tally.check(f"robustness:map-fc:{name}@{math.degrees(th):.1f}", GROUP, wrong == 0, f"{int(firm.sum())} pairs ({int(hand[firm].sum())} closure); {wrong} flags differ from the hand test")  # fmt: skip


def _map_scale(tally: Any, n: int) -> None:
    """The map's bounds do not depend on the unit: a regular 24-gon of radius 1 with one
    vertex cut by an edge 2**-12 long (two corners of 7.5 deg where one of 15 was), and the
    same scaled by 2**-19 (exact in floating point; the short edge is then under 1e-9
    long), give the same radii, areas and upper bounds, in units of the size. The corners'
    turns are read within a fraction of the perimeter of each corner, never a length."""
    from dualgrasp.geometry.shapes import polygon

    a = 2 * np.pi * np.arange(24) / 24
    V = np.column_stack([np.cos(a), np.sin(a)])
    cut = 2.0**-12
    ends = [V[0] + cut * (V[k] - V[0]) / np.linalg.norm(V[k] - V[0]) for k in (1, -1)]
    V = np.vstack([ends[0], V[1:], ends[1]])
    th = math.radians(25.0)
    got = []
    for k in (1.0, 2.0**-19):
        R = map_regions(polygon(V * k, name="cut 24-gon"), th, n).regions
        got.append([R.radius / k, R.radius_upper / k, R.area / k**2, R.area_upper / k**2])
    worst = max(float(np.max(np.abs(x - y), initial=0.0)) for x, y in zip(*got, strict=True))
    # nor on where the shape is or how it is turned: the L-shape moved by (8, -4) and turned
    # a quarter (both exact in floating point) has the same bounds, cell for cell
    L = builtin("L-shape")
    V0 = L.vertices
    assert V0 is not None
    base = map_regions(L, th, 80).regions
    moved = []
    for name, W in (
        ("moved", V0 + [8.0, -4.0]),
        ("turned", np.column_stack([-V0[:, 1], V0[:, 0]])),
    ):
        R = map_regions(polygon(W, name=name), th, 80).regions
        moved.append(sum(int(np.count_nonzero(getattr(R, k) != getattr(base, k))) for k in ("fc", "radius", "radius_upper", "area", "area_upper")))  # fmt: skip
    tally.check("robustness:map-invariance", GROUP, moved == [0, 0], f"the L-shape's map (80 contacts) moved by (8, -4) and turned a quarter: {moved} cells differ (none may)")  # fmt: skip
    tally.check("robustness:map-scale", GROUP, worst <= 1e-9 and bool(np.any(got[0][0] > 0)), f"a cut 24-gon at sizes 1 and 2**-19, {n} contacts: bounds differ by at most {worst:.2g} in units of the size (none may)")  # fmt: skip


def _contour_table(tally: Any) -> None:
    """The disk's contour table interpolates chords: its stated error is their sagitta."""
    disk = builtin("disk")
    r = disk.perimeter / (2.0 * math.pi)
    for points in (64, 500):
        want = r * (1.0 - math.cos(math.pi / points))
        got = contour(disk, points).error
        tally.check(f"robustness:contour-error:{points}", GROUP, abs(got - want) <= 1e-9 * want, f"stated {got:.6g}, the sagitta r (1 - cos(pi / {points})) {want:.6g}")  # fmt: skip


def _band_probability(tally: Any) -> None:
    """The band probability against :func:`band` (``math.erf``) on offsets and widths around
    the band's edges, sigma 0.05 to 1."""
    deltas, widths, sigmas = (-1.3, -0.2, 0.0, 0.4, 0.9, 2.5), (0.3, 1.0), (0.05, 0.3, 1.0)
    worst, crash = 0.0, ""
    for w in widths:
        for sig in sigmas:
            try:
                got = band_probability(np.array(deltas), w, sig)
            except Exception as exc:  # a crash is a failure of this check, named
                crash = f"; {type(exc).__name__}: {exc}"
                continue
            worst = max(worst, max(abs(float(g) - band(e, w, sig)) for g, e in zip(got, deltas, strict=True)))  # fmt: skip
    tally.check("robustness:band-probability", GROUP, worst <= 1e-12 and not crash, f"{len(deltas) * len(widths) * len(sigmas)} offsets, widths and sigmas: largest difference from erf's {worst:.2g}{crash}")  # fmt: skip


def _contour_start(tally: Any) -> None:
    """A polygon's contour table where s = 0 falls inside an edge (the square started 0.7,
    1.3 and 7.9 along its perimeter): positions and normals on a grid of s, the first
    edge's piece before its first corner included, are the shape's own (exact on a
    polygon)."""
    off = 0.0
    for start in (0.7, 1.3, 7.9):
        sq = builtin("square").with_start(start)
        grid = np.linspace(0.0, sq.perimeter, 97)[:-1]
        p, n = contour(sq).evaluate(grid)
        pw, nw, _ = sq.evaluate(grid)
        off = max(off, float(np.max(np.abs(p - pw))), float(np.max(np.abs(n - nw))))
    tally.check("robustness:contour-start", GROUP, off <= 1e-12, f"the square started 0.7, 1.3 and 7.9 in: contour table against the shape at 96 arc lengths, largest difference {off:.2g}")  # fmt: skip


def _map_start(tally: Any) -> None:
    """The map of contact regions is periodic in s: the disk and the ellipse started k cells
    further (k = 20 and 37 of 80) give the same bounds, rolled by k in both axes, cell for
    cell (the regions that wrap across s = 0 are measured across it)."""
    off = []
    for name, n, k in (("disk", 80, 20), ("ellipse", 80, 37)):
        sh = builtin(name)
        a = map_regions(sh, math.radians(30.0), n).regions
        b = map_regions(sh.with_start(k * sh.perimeter / n), math.radians(30.0), n).regions
        rolled = [np.roll(np.roll(v.reshape(n, n), -k, 0), -k, 1) for v in (a.radius, a.radius_upper, a.area, a.area_upper)]  # fmt: skip
        theirs = [v.reshape(n, n) for v in (b.radius, b.radius_upper, b.area, b.area_upper)]
        off.append(max(float(np.max(np.abs(x - y))) for x, y in zip(rolled, theirs, strict=True)))
    tally.check("robustness:map-start", GROUP, max(off) == 0.0, f"the disk and the ellipse started 20 and 37 cells of 80 further: bounds rolled by the same, largest difference {off}")  # fmt: skip


def _polygons(tally: Any, rng: np.random.Generator) -> None:
    """Force-closure polygons of two edges against their vertices derived by hand, in the
    documented order: counter-clockwise from the vertex of least s1 (then least t2).

    - the square's bottom (s1) and right (t2) sides at 60 degrees: d = (2 - s1, t2) must
      point between 30 and 60 degrees, (2 - s1) / sqrt 3 < t2 < sqrt 3 (2 - s1) in
      [0, 2]^2: vertices (0, 2 / sqrt 3), (2, 0), (2 - 2 / sqrt 3, 2), (0, 2), not
      symmetric in s1 and t2;
    - the rectangle's facing long sides: |4 - s1 - t2| < w = 2 tan theta in [0, 4]^2.
    """
    r3 = math.sqrt(3.0)
    th = math.radians(float(rng.uniform(15, 40)))
    w = 2.0 * math.tan(th)
    cases = (
        (
            "square-adjacent@60",
            "square",
            0,
            1,
            math.radians(60.0),
            [(0, 2 / r3), (2, 0), (2 - 2 / r3, 2), (0, 2)],
        ),  # fmt: skip
        (
            f"rectangle-facing@{math.degrees(th):.1f}",
            "rectangle",
            0,
            2,
            th,
            [(0, 4 - w), (4 - w, 0), (4, 0), (4, w), (w, 4), (0, 4)],
        ),  # fmt: skip
    )
    for label, name, e1, e2, angle, want in cases:
        A, b = halfplanes(edge_frames(builtin(name).vertices), e1, e2, angle, "squeeze")
        V = polygon_vertices(A, b)
        W = np.array(want, float)
        same = V.shape == W.shape and bool(np.allclose(V[np.lexsort(V.T[::-1])], W[np.lexsort(W.T[::-1])], atol=1e-12))  # fmt: skip
        first = len(V) > 0 and bool(np.array_equal(V[0], V[np.lexsort((V[:, 1], V[:, 0]))[0]]))
        x, y = (V[:, 0], V[:, 1]) if len(V) else (np.zeros(0), np.zeros(0))
        ccw = float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) > 0
        tally.check(f"robustness:polygon:{label}", GROUP, same and first and ccw, f"vertices {np.round(V, 6).tolist()}, by hand {np.round(W, 6).tolist()} (any order); starts at the least (s1, t2): {first}; counter-clockwise: {ccw}")  # fmt: skip
    # The orientation as a command line gives it (a string made at run time, not the
    # literal): the same rows; and the Gaussian integral over pieces that reach past the
    # polygon (past its box rows, whose s2-coefficient is 0): the same probability, the
    # sections there being empty.
    frames = edge_frames(builtin("square").vertices)
    same_rows = all(
        all(
            np.array_equal(x, y)
            for x, y in zip(
                halfplanes(frames, 0, 1, th, o),
                halfplanes(frames, 0, 1, th, "".join(o)),
                strict=True,
            )
        )  # fmt: skip
        for o in ("squeeze", "spread")
    )
    A, b = halfplanes(frames, 0, 1, math.radians(60.0), "squeeze")
    V = polygon_vertices(A, b)
    centre, sigma = np.array([1.0, 1.0]), 0.7
    p, err = gaussian_polygon_integral(A, b, V, centre, sigma)
    wide = np.vstack([V, [[-1.5, 1.0], [3.5, 1.0]]])
    p_wide, err_wide = gaussian_polygon_integral(A, b, wide, centre, sigma)
    ok = same_rows and 0.0 < p < 1.0 and abs(p - p_wide) <= 1e-12 + err + err_wide
    tally.check("robustness:polygon:run-time-orientation-and-wide-pieces", GROUP, ok, f"rows of a run-time 'squeeze'/'spread' equal the literal's: {same_rows}; P = {p:.12f} on the polygon's pieces, {p_wide:.12f} on pieces from s1 = -1.5 to 3.5 (must be equal)")  # fmt: skip
    # Two boundary lines within ROBUST_PARALLEL_DET of parallel meet in no vertex, at any
    # scale of the rows: the box [0, 4]^2 cut by x <= 2 and its twin turned by 7.5e-15 rad
    # has the four corners (0, 0), (2, 0), (2, 4), (0, 4); turned by 1e-9, (2, 2) too.
    for c in (1.0, 1e3, 1e-3):
        counts = []
        for kink in (7.5e-15, 1e-9):
            A = c * np.array([[1.0, 0.0], [1.0, kink], [-1, 0], [1, 0], [0, -1], [0, 1]])
            b = c * np.array([2.0, 2.0 + 2.0 * kink, 0.0, 4.0, 0.0, 4.0])
            counts.append(len(polygon_vertices(A, b)))
        tally.check(f"robustness:polygon:parallel-lines@{c:g}", GROUP, counts == [4, 5], f"rows scaled by {c:g}: {counts[0]} vertices with a kink of 7.5e-15 rad (4 by hand), {counts[1]} with 1e-9 (5)")  # fmt: skip


def check_robustness(tally: Any, rng: np.random.Generator, *, draws: int = 20000, points: int = 300) -> None:  # fmt: skip
    """Every check of the module docs."""
    _disk(tally, rng, draws)
    _rectangle(tally, rng, draws)
    _polygons(tally, rng)
    _regions(tally, rng, points)
    _map_bounds(tally, rng, 120 if points >= 300 else 80, 40)
    _map_scale(tally, 96)
    _leave(tally)
    _jumps(tally)
    _contour_table(tally)
    _band_probability(tally)
    _contour_start(tally)
    _map_start(tally)
