"""Checks that reach what random shapes do not: the boundary, the solvers, epsilon, geometry.

Random shapes almost never put a pair within 1e-6 rad of a cone edge, never make a solver
stop short, exercise the edge-wrench LP and epsilon only if asked, and cannot see a wrong
shape (every method reads the same wrong points). Each function here adds checks to a
campaign's tally, with values known by construction or computed independently:

- :func:`boundary_ladder` (in :mod:`dualgrasp.verify.ladder`, re-exported): pairs built at
  designed angular margins from a cone's edge, decided by every oracle in every mode;
- :func:`solver_statuses`: the solvers stopped by iteration limits and by tolerances they
  cannot meet, and an infeasible program: every status but Solved must read as undecided
  and become the cause ``inconclusive``, never a verdict;
- :func:`epsilon_against_qhull`: the Ferrari-Canny epsilon against the convex hull (qhull,
  through scipy) of cone-edge wrenches written here from their definition;
- :func:`shape_geometry`: perimeters by complete elliptic integrals, areas and centroids by
  Green's theorem on an independent sampling of the analytic curves, and the arc-length
  parametrisation by quadrature of the curve's speed;
- the designed pairs of the dual test and the GSI (:mod:`dualgrasp.verify.dual_checks`),
  run from :func:`run_all` in the same order and on the same random stream.
"""

from __future__ import annotations

import logging
import math
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp.closure.clarabel_backend import clarabel_status_code
from dualgrasp.closure.closed_form import nguyen_margins
from dualgrasp.closure.programs import SOLVED, STATUS_NAMES
from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.config import DEFAULT_BAND, SEGMENT_RTOL
from dualgrasp.errors import ShapeError
from dualgrasp.geometry import shapes
from dualgrasp.geometry.segments import segments_intersect
from dualgrasp.io.files import ContactPairs
from dualgrasp.verify.dual_checks import (
    coincident_scale,
    dual_details,
    dual_origin,
    dual_point_on_segments,
    fused_at_ties,
    gsi_optimum_dense,
    gsi_pair_inputs,
    gsi_sections_and_optimum,
    gsi_without_partner,
    zero_friction,
)
from dualgrasp.verify.ladder import boundary_ladder, ladder_pairs, rotated

__all__ = [
    "ladder_pairs",
    "boundary_ladder",
    "solver_statuses",
    "epsilon_against_qhull",
    "shape_geometry",
    "run_all",
]

Array = NDArray[np.float64]


def solver_statuses(tally: Any, rng: np.random.Generator) -> None:
    """Stop the solvers short and give them what they cannot solve: how is it read?"""

    lad = ladder_pairs(30.0, rng, copies=1)
    p1, n1, p2, n2 = lad["p1"], lad["n1"], lad["p2"], lad["n2"]
    center, rho = closure.pair_frames(p1, p2)
    seen: set[str] = set()
    attempts: list[tuple[str, str, dict[str, Any]]] = [
        (kind, backend, opts)
        for kind in ("socp", "lp", "edge_lp")
        for backend in ("direct", "cvxpy")
        for opts in (
            {"max_iter": 1},
            {"max_iter": 3},
            {
                "settings": {
                    "tol_gap_abs": 1e-30,
                    "tol_gap_rel": 1e-30,
                    "tol_feas": 1e-30,
                    "tol_ktratio": 1e-30,
                    "max_iter": 40,
                }
            },
        )  # fmt: skip
    ]
    # The count of inconclusive pairs the solve logs (INFO) must be the statuses' own.
    logged: list[tuple[Any, ...]] = []
    handler = logging.Handler(logging.INFO)
    handler.emit = lambda record: logged.append(tuple(record.args or ()))  # type: ignore[method-assign]
    log = logging.getLogger("dualgrasp.closure.solve")
    log.addHandler(handler)
    level = log.level
    log.setLevel(logging.INFO)
    counts = []
    try:
        for kind, backend, opts in [("socp", "direct", {}), *attempts]:
            sub = slice(None, None, 5) if backend == "cvxpy" else slice(None)
            logged.clear()
            r = closure.solve_pairs(kind, p1[sub], n1[sub], p2[sub], n2[sub], math.radians(30.0), center[sub], rho[sub], backend=backend, **opts)  # fmt: skip
            said = sum(int(a[2]) for a in logged if len(a) == 4)
            counts.append((f"{kind}:{backend}:{opts or 'defaults'}", said, int(np.count_nonzero(r.status != SOLVED))))  # fmt: skip
            if opts:
                _read_stopped(tally, kind, backend, opts, r, seen)
    finally:
        log.removeHandler(handler)
        log.setLevel(level)
    wrong = [c for c in counts if c[1] != c[2]]
    tally.check("solver-status:logged-count", "solver-status", not wrong and counts[0][2] == 0, f"{len(counts)} solves: the logged inconclusive counts equal the statuses' " + ("" if not wrong else f"except {wrong[0][0]}: logged {wrong[0][1]}, statuses {wrong[0][2]}"))  # fmt: skip
    _after_stopped(tally, seen, p1, n1, p2, n2)


def _read_stopped(tally: Any, kind: str, backend: str, opts: dict[str, Any], r: Any, seen: set[str]) -> None:  # fmt: skip
    """A solve stopped short: every status but Solved is undecided, with no optimum."""
    names = [STATUS_NAMES[c] for c in r.status]
    seen.update(names)
    off = r.status != SOLVED
    ok = bool(np.all(r.verdict[off] == -1) and np.all(np.isnan(r.t[off])))
    how = f"max_iter={opts['max_iter']}" if "max_iter" in opts else "tight-tolerances"
    tally.check(
        f"solver-status:{kind}:{backend}:{how}", "solver-status", ok,
        f"statuses {sorted(set(names))}: {int(off.sum())} not Solved, every one undecided" if ok
        else "a status other than Solved gave a verdict or an optimum",
    )  # fmt: skip


def _after_stopped(tally: Any, seen: set[str], p1: Array, n1: Array, p2: Array, n2: Array) -> None:
    """The statuses provoked, a stopped solver through the cross-checker, an infeasible
    program."""
    stopped = seen - {"Solved", "Degenerate"}
    tally.check("solver-status:provoked", "solver-status", bool(stopped), f"statuses seen: {sorted(seen)}")  # fmt: skip
    # Through the cross-checker: a stopped solver is the cause `inconclusive`, never unexplained.
    cp = ContactPairs.from_arrays(p1, n1, p2, n2, source="ladder-30")
    cc = crosscheck(cp, 30.0, methods=["closed_form", "lp", "socp"], solver_options={"max_iter": 2}, probes=False, epsilon=False)  # fmt: skip
    causes = cc.causes()
    undecided = int(sum(np.count_nonzero(cc.methods[m].verdict < 0) for m in ("lp", "socp")))
    tally.check(
        "solver-status:crosscheck-inconclusive", "solver-status",
        undecided > 0 and cc.unexplained == 0 and causes["inconclusive"] > 0,
        f"max_iter 2: {undecided} undecided program verdicts, causes {causes}",
    )  # fmt: skip
    # An infeasible program, solved by Clarabel and read by the one status table.
    code = _infeasible_status()
    name = STATUS_NAMES[code] if code is not None else "none"
    v = closure.verdicts(np.array([0.5]), np.array([code if code is not None else SOLVED], dtype=np.int8))  # fmt: skip
    tally.check(
        "solver-status:infeasible", "solver-status",
        code is not None and "Infeasible" in name and int(v[0]) == -1,
        f"x >= 1, x <= 0 read as {name}, verdict {int(v[0])}",
    )  # fmt: skip


def _infeasible_status() -> int | None:
    try:
        import clarabel
        from scipy import sparse
    except ImportError:  # pragma: no cover - dependencies
        return None

    P = sparse.csc_matrix((1, 1))
    A = sparse.csc_matrix(np.array([[-1.0], [1.0]]))
    b = np.array([-1.0, 0.0])  # -x <= -1 and x <= 0
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(P, np.array([1.0]), A, b, [clarabel.NonnegativeConeT(2)], settings)  # fmt: skip
    return int(clarabel_status_code(solver.solve().status))


def _edge_wrenches_here(p: Array, n: Array, theta: float, center: Array, rho: Array) -> Array:
    """Unit cone-edge forces n rotated by +-theta, as wrenches (f, (p - c) x f / rho)."""
    out = []
    for sgn in (1.0, -1.0):
        f = rotated(n, np.full(len(n), sgn * theta))
        r = p - center
        out.append(np.stack([f[:, 0], f[:, 1], (r[:, 0] * f[:, 1] - r[:, 1] * f[:, 0]) / rho], axis=1))  # fmt: skip
    return np.stack(out, axis=1)  # (M, 2, 3)


def solver_progress(tally: Any) -> None:
    """What a long solve reports while it runs: the pairs done so far, never more than the
    pairs, never going back, ending at all of them, degenerate pairs counted as done first
    (closure.solve_pairs' ``progress``)."""
    p1 = np.array([[0.0, 0.0]] * 40)
    p2 = np.array([[1.0, 0.0]] * 37 + [[0.0, 0.0]] * 3)  # three coincident: degenerate
    n1, n2 = np.tile([1.0, 0.0], (40, 1)), np.tile([-1.0, 0.0], (40, 1))
    seen: list[int] = []
    for kind in ("lp", "socp"):
        seen.clear()
        closure.solve_pairs(kind, p1, n1, p2, n2, 0.3, np.zeros(2), np.ones(40), batch_size=8, progress=seen.append)  # fmt: skip
        ok = bool(seen) and seen[0] == 3 and seen[-1] == 40 and all(b >= a for a, b in zip(seen, seen[1:], strict=False)) and max(seen) <= 40  # fmt: skip
        tally.check(f"solver-status:progress:{kind}", "solver-status", ok, f"40 pairs (3 degenerate), progress reported {seen[:3]}...{seen[-2:]}")  # fmt: skip


def edge_lp_extreme_cones(tally: Any, rng: np.random.Generator, *, pairs: int = 600) -> None:
    """The edge LP at the ends of the half-angles where it decides (0.05° and 85°, and 1°),
    against the closed form's margins: random pairs, a third nearly antipodal (normals off
    the chord by 1e-6 to 0.1 rad), in every mode. Away from the band every verdict must be
    the margin's sign (with the threshold τ alone at 0.05°, not docs/method.md#tau's
    τ_edge, some were not); at 89.9°, outside, every pair must be undecided (there it said
    closure on pairs 0.2 rad outside the cones)."""
    p1 = rng.normal(size=(pairs, 2)) * rng.uniform(0.01, 10, size=(pairs, 1))
    p2 = rng.normal(size=(pairs, 2)) * rng.uniform(0.01, 10, size=(pairs, 1))
    d = (p2 - p1) / np.linalg.norm(p2 - p1, axis=1, keepdims=True)
    ang = rng.uniform(0, 2 * np.pi, size=(pairs, 2))
    n1, n2 = np.stack([np.cos(ang[:, 0]), np.sin(ang[:, 0])], 1), np.stack([np.cos(ang[:, 1]), np.sin(ang[:, 1])], 1)  # fmt: skip
    h = pairs // 3
    for n, sign in ((n1, 1.0), (n2, -1.0)):
        n[:h] = sign * d[:h] + rng.normal(size=(h, 2)) * 10.0 ** rng.uniform(-6, -1, size=(h, 1))
        n[:h] /= np.linalg.norm(n[:h], axis=1, keepdims=True)
    wrong: list[str] = []
    decided = 0
    outside = closure.solve_pairs("edge_lp", p1, n1, p2, n2, math.radians(89.9), np.zeros(2), np.full(pairs, 3.0))  # fmt: skip
    if not np.all(outside.verdict == -1):
        wrong.append(f"89.9 deg: {int(np.sum(outside.verdict >= 0))} pairs decided outside its half-angles")  # fmt: skip
    for deg in (0.05, 1.0, 85.0):
        th = math.radians(deg)
        mg = nguyen_margins(p1, n1, p2, n2, th)
        for mode, m in (("any", np.maximum(mg.squeeze, mg.spread)), ("squeeze", mg.squeeze), ("spread", mg.spread)):  # fmt: skip
            r = closure.solve_pairs("edge_lp", p1, n1, p2, n2, th, np.zeros(2), np.full(pairs, 3.0), mode=mode)  # fmt: skip
            far = (np.abs(m) > DEFAULT_BAND) & (r.verdict >= 0)
            decided += int(far.sum())
            bad = np.flatnonzero(far & (r.verdict != (m > 0)))
            wrong += [f"{deg:g} deg {mode}: margin {m[k]:.3g}, t* {r.t[k]:.3g}" for k in bad]
    # the threshold each verdict used, as docs/method.md#tau writes it: tau / (2 sin θ) below
    # 30 degrees, tau above (1e-8 / (2 sin 1°) = 2.8648e-7)
    for deg, want in ((1.0, 2.8648e-7), (45.0, 1e-8), (85.0, 1e-8)):
        used = closure.solve_pairs("edge_lp", p1[:2], n1[:2], p2[:2], n2[:2], math.radians(deg), np.zeros(2), np.full(2, 3.0)).tau  # fmt: skip
        if abs(used - want) > 1e-4 * want:
            wrong.append(f"{deg:g} deg: the threshold used {used:.6g}, documented {want:.6g}")
    tally.check("solver-status:edge-lp-extreme-cones", "solver-status", not wrong and decided > 4000, f"{decided} pair verdicts away from the band at 0.05, 1 and 85 deg, none at 89.9, thresholds as documented" + (f"; {len(wrong)} against the margin, first {wrong[0]}" if wrong else ", each the margin's sign"))  # fmt: skip


def epsilon_against_qhull(tally: Any, rng: np.random.Generator, *, pairs: int = 200) -> None:
    """epsilon (L1) = distance from the origin to the hull of the four edge wrenches."""
    from scipy.spatial import ConvexHull, QhullError

    worst = 0.0
    compared = 0
    for deg in (10.0, 30.0, 60.0):
        theta = math.radians(deg)
        lad = ladder_pairs(deg, rng, copies=1)
        k = min(pairs, len(lad["margin"]))
        p1, n1, p2, n2 = (lad[x][:k] for x in ("p1", "n1", "p2", "n2"))
        center = rng.uniform(-1, 1, (k, 2))
        rho = rng.uniform(0.5, 2.0, k)
        eps, deg_flag = closure.epsilon_metric(p1, n1, p2, n2, theta, center, rho)
        W = np.concatenate([_edge_wrenches_here(p1, n1, theta, center, rho), _edge_wrenches_here(p2, n2, theta, center, rho)], axis=1)  # fmt: skip
        for i in range(k):
            try:
                hull = ConvexHull(W[i])
            except QhullError:
                continue  # flat: the four wrenches span no volume (a degenerate pair)
            dist = -hull.equations[:, 3]  # outward unit normals: n . x + b <= 0 inside
            want = float(dist.min()) if np.all(dist > 0) else 0.0
            worst = max(worst, abs(want - float(eps[i])))
            compared += 1
    tally.check(
        "epsilon:qhull", "epsilon-qhull", compared > 0 and worst < 1e-9,
        f"{compared} pairs, largest |epsilon - qhull distance| {worst:.2e}",
    )  # fmt: skip


def shape_geometry(tally: Any, rng: np.random.Generator, *, points: int = 6) -> None:
    """The shapes' own geometry against independent formulas (every method shares it)."""
    from scipy import integrate, special

    for a, b, rot in ((3.0, 2.0, 0.0), (1.0, 1.0, 0.0), (5.0, 0.4, 37.0), (0.7, 2.5, -110.0)):
        sh = shapes.ellipse(a, b, center=(0.3, -1.2), rotation_deg=rot)
        big, small = max(a, b), min(a, b)
        per = 4 * big * float(special.ellipe(1 - (small / big) ** 2))
        t = np.linspace(0, 2 * np.pi, 20001)[:-1]
        c, s = math.cos(math.radians(rot)), math.sin(math.radians(rot))
        x, y = a * np.cos(t), b * np.sin(t)
        X, Y = 0.3 + c * x - s * y, -1.2 + s * x + c * y
        area, cx, cy = _green(X, Y)
        tag = f"geometry:ellipse({a:g},{b:g},{rot:g})"
        tally.check(f"{tag}:perimeter", "geometry", abs(sh.perimeter - per) < 1e-9 * per, f"{sh.perimeter:.12g} vs 4aE(e^2) = {per:.12g}")  # fmt: skip
        tally.check(f"{tag}:area", "geometry", abs(sh.area - math.pi * a * b) < 1e-9 * a * b and abs(area - sh.area) < 1e-6 * sh.area, f"{sh.area:.12g} vs pi a b = {math.pi * a * b:.12g}")  # fmt: skip
        tally.check(f"{tag}:centroid", "geometry", bool(np.allclose(sh.centroid, [cx, cy], atol=1e-6 * big)), f"{sh.centroid.tolist()} vs Green {cx:.9g}, {cy:.9g}")  # fmt: skip
        # s(t) by quadrature of the speed; the shape's point at s(t) must be r(t)
        ts = rng.uniform(0, 2 * np.pi, points)

        def speed(u: float, a: float = a, b: float = b) -> float:
            return math.hypot(a * math.sin(u), b * math.cos(u))

        s_of_t = np.array([integrate.quad(speed, 0.0, float(u), epsabs=1e-13, epsrel=1e-13, limit=200)[0] for u in ts])  # fmt: skip
        got = sh.point(np.mod(s_of_t - sh.start, sh.perimeter))
        want = np.stack([0.3 + c * a * np.cos(ts) - s * b * np.sin(ts), -1.2 + s * a * np.cos(ts) + c * b * np.sin(ts)], axis=1)  # fmt: skip
        err = float(np.max(np.abs(got - want)))
        tally.check(f"{tag}:arc-length", "geometry", err < 1e-8 * big, f"largest |r(s(t)) - r(t)| {err:.2e}")  # fmt: skip
    for n_exp, a, b in ((4.0, 2.0, 1.5), (2.5, 1.0, 3.0)):
        sh = shapes.superellipse(a, b, n_exp)
        area = 4 * a * b * special.gamma(1 + 1 / n_exp) ** 2 / special.gamma(1 + 2 / n_exp)
        tag = f"geometry:superellipse({a:g},{b:g},{n_exp:g})"
        tally.check(f"{tag}:area", "geometry", abs(sh.area - area) < 1e-7 * area, f"{sh.area:.12g} vs 4ab G(1+1/n)^2/G(1+2/n) = {area:.12g}")  # fmt: skip
        tt = np.linspace(0, 2 * np.pi, 40001 * points)[:-1]
        X = a * np.sign(np.cos(tt)) * np.abs(np.cos(tt)) ** (2 / n_exp)
        Y = b * np.sign(np.sin(tt)) * np.abs(np.sin(tt)) ** (2 / n_exp)
        per = float(np.sum(np.hypot(np.diff(X, append=X[:1]), np.diff(Y, append=Y[:1]))))
        tally.check(f"{tag}:perimeter", "geometry", abs(sh.perimeter - per) < 1e-6 * per, f"{sh.perimeter:.10g} vs polyline of {len(tt):,} points {per:.10g}")  # fmt: skip
    v = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [1.0, 1.0], [1.0, 3.0], [0.0, 3.0]])
    sh = shapes.polygon(v)
    # two rectangles: [0, 4] x [0, 1] (area 4, centroid (2, 0.5)) and [0, 1] x [1, 3] (2, (0.5, 2))
    ok = abs(sh.area - 6.0) < 1e-12 and bool(np.allclose(sh.centroid, [1.5, 1.0], atol=1e-12))
    tally.check("geometry:polygon:area-centroid", "geometry", ok, f"area {sh.area}, centroid {sh.centroid.tolist()} vs 6, (1.5, 1)")  # fmt: skip
    per = float(np.sum(np.hypot(*np.diff(np.vstack([v, v[:1]]), axis=0).T)))
    tally.check("geometry:polygon:perimeter", "geometry", abs(sh.perimeter - per) < 1e-12, f"{sh.perimeter} vs {per}")  # fmt: skip


def _green(X: Array, Y: Array) -> tuple[float, float, float]:
    """Area and centroid of a closed polyline by Green's theorem (the shoelace sums)."""
    Xn, Yn = np.roll(X, -1), np.roll(Y, -1)
    cross = X * Yn - Xn * Y
    area = 0.5 * float(cross.sum())
    cx = float(((X + Xn) * cross).sum()) / (6 * area)
    cy = float(((Y + Yn) * cross).sum()) / (6 * area)
    return area, cx, cy


def predicates(tally: Any, rng: np.random.Generator) -> None:
    """The segment-intersection predicate on configurations whose answer is known exactly:
    crossing, touching, disjoint, collinear overlapping and collinear disjoint (along x, along
    y and tilted), each under random rigid motions that keep them exact or nearly so."""

    base = [  # (a1, a2, b1, b2, meet)
        ((0, 0), (2, 0), (1, -1), (1, 1), True),  # crossing
        ((0, 0), (2, 0), (2, 0), (3, 5), True),  # touching end on end
        ((0, 0), (2, 0), (1, 0), (1, 3), True),  # T: an end on the other segment
        ((0, 0), (2, 0), (3, -1), (3, 1), False),  # disjoint, beyond the end
        ((0, 0), (2, 0), (1, 0.5), (1, 3), False),  # disjoint, above
        ((0, 0), (2, 0), (1, 0), (3, 0), True),  # collinear overlap along x
        ((0, 0), (2, 0), (2.5, 0), (4, 0), False),  # collinear disjoint along x
        ((0, 0), (0, 2), (0, 2.5), (0, 4), False),  # collinear disjoint along y
        ((0, 0), (0, 2), (0, 1), (0, 3), True),  # collinear overlap along y
        ((0, 0), (1, 1), (1.5, 1.5), (3, 3), False),  # collinear disjoint, tilted
        ((0, 0), (1, 1), (0.5, 0.5), (3, 3), True),  # collinear overlap, tilted
        ((0, 0), (2, 0), (1, 0), (1, 0), True),  # a point on the segment
        ((0, 0), (2, 0), (3, 0), (3, 0), False),  # a point on its line, beyond its end
        ((0, 0), (1, 1), (-1, -1), (-1, -1), False),  # the same, tilted
    ]
    a1, a2, b1, b2, want = (np.array([c[k] for c in base], float) for k in range(5))
    hit, _ = segments_intersect(a1, a2, b1, b2)
    bad = [k for k in range(len(base)) if bool(hit[k]) != bool(want[k])]
    # integer shifts keep every configuration exact; swapping the segments or their ends
    # must not change the answer
    shift = rng.integers(-50, 50, size=(len(base), 2)).astype(float)
    for args in ((a1 + shift, a2 + shift, b1 + shift, b2 + shift), (b1, b2, a1, a2), (a2, a1, b2, b1)):  # fmt: skip
        h, _ = segments_intersect(*args)
        bad += [k for k in range(len(base)) if bool(h[k]) != bool(want[k])]
    tally.check("predicates:segments", "predicates", not bad, f"{len(base)} configurations x 4 placements; wrong: {sorted(set(bad))}")  # fmt: skip
    # the common point of a collinear overlap is the middle of the overlap, whichever
    # segment is the longer and in whichever order the ends come
    a1c, a2c = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [5.0, 5.0]]), np.array([[4.0, 0.0], [0.0, 4.0], [2.0, 0.0], [1.0, 1.0]])  # fmt: skip
    b1c, b2c = np.array([[1.0, 0.0], [0.0, 3.0], [1.0, 0.0], [2.0, 2.0]]), np.array([[6.0, 0.0], [0.0, 1.0], [9.0, 0.0], [0.0, 0.0]])  # fmt: skip
    middle = np.array([[2.5, 0.0], [0.0, 2.0], [1.5, 0.0], [1.5, 1.5]])
    worst = 0.0
    for args in ((a1c, a2c, b1c, b2c), (b1c, b2c, a1c, a2c), (a2c, a1c, b2c, b1c)):
        h, pt = segments_intersect(*args)
        worst = max(worst, float(np.max(np.abs(pt - middle))) if bool(np.all(h)) else math.inf)
    tally.check("predicates:collinear-point", "predicates", worst < 1e-12, f"largest distance from the overlap's middle {worst:.1e}")  # fmt: skip
    _segments_at_tolerance(tally)
    _length_filter(tally, rng)


def _orient(ax: int, ay: int, bx: int, by: int, cx: int, cy: int) -> int:
    v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (v > 0) - (v < 0)


def _exact_meet(a1: tuple[int, int], a2: tuple[int, int], b1: tuple[int, int], b2: tuple[int, int]) -> tuple[bool, tuple[Fraction, Fraction] | None]:  # fmt: skip
    """Do the closed segments of integer points meet, in exact arithmetic, and where: the
    crossing (or the shared point), the middle of a collinear overlap. Written from the
    definition, not from the predicate: the signs of integer cross products."""
    (x1, y1), (x2, y2), (u1, v1), (u2, v2) = a1, a2, b1, b2
    d1, d2 = _orient(u1, v1, u2, v2, x1, y1), _orient(u1, v1, u2, v2, x2, y2)
    d3, d4 = _orient(x1, y1, x2, y2, u1, v1), _orient(x1, y1, x2, y2, u2, v2)
    if d1 == d2 == d3 == d4 == 0:  # on one line (or points)
        la2, lb2 = (x2 - x1) ** 2 + (y2 - y1) ** 2, (u2 - u1) ** 2 + (v2 - v1) ** 2
        ex, ey = (x2 - x1, y2 - y1) if la2 >= lb2 else (u2 - u1, v2 - v1)
        if ex == ey == 0:  # two points
            return a1 == b1, (Fraction(x1), Fraction(y1))
        lo_a, hi_a = sorted((x1 * ex + y1 * ey, x2 * ex + y2 * ey))
        lo_b, hi_b = sorted((u1 * ex + v1 * ey, u2 * ex + v2 * ey))
        if lo_a > hi_b or lo_b > hi_a:
            return False, None
        t = (Fraction(max(lo_a, lo_b) + min(hi_a, hi_b), 2) - (x1 * ex + y1 * ey)) / (ex * ex + ey * ey)  # fmt: skip
        return True, (x1 + t * ex, y1 + t * ey)
    if d1 * d2 > 0 or d3 * d4 > 0:
        return False, None
    den = (x2 - x1) * (v2 - v1) - (y2 - y1) * (u2 - u1)
    if den == 0:  # a point on the other segment, off a common line
        return True, (Fraction(x1), Fraction(y1)) if (x1, y1) == (x2, y2) else (Fraction(u1), Fraction(v1))  # fmt: skip
    u = Fraction((u1 - x1) * (v2 - v1) - (v1 - y1) * (u2 - u1), den)
    return True, (x1 + u * (x2 - x1), y1 + u * (y2 - y1))


def _segments_exact_grid(tally: Any, rng: np.random.Generator, pairs: int = 6000) -> None:
    """The predicate against exact arithmetic on segments of a 7 x 7 integer grid, a quarter
    of them on one line and a tenth of the second ones points: every answer (and the point,
    within 1e-12 of the scale) must be the exact one, scaled by powers of two and shifted,
    which keeps the coordinates exact (the tolerance then never decides: a point off a line
    is at least 1 / |e| from it)."""
    P = rng.integers(-3, 4, size=(pairs, 4, 2))
    on = rng.random(pairs) < 0.25
    e = P[:, 1] - P[:, 0]
    P[on, 2] = P[on, 0] + rng.integers(-2, 3, size=(int(on.sum()), 1)) * e[on]
    P[on, 3] = P[on, 0] + rng.integers(-2, 3, size=(int(on.sum()), 1)) * e[on]
    pt = rng.random(pairs) < 0.1
    P[pt, 3] = P[pt, 2]
    exact = [_exact_meet(*(tuple(int(v) for v in P[i, j]) for j in range(4))) for i in range(pairs)]  # type: ignore[arg-type]  # fmt: skip
    want = np.array([h for h, _ in exact])
    wrong, worst = [], 0.0
    for scale, shift in ((1.0, 0.0), (2.0**-20, 0.0), (2.0**10, 3.0 * 2**10), (0.5, -7.0)):
        Q = P * scale + shift
        hit, point = segments_intersect(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3])
        assert point is not None
        wrong += [f"{P[i].tolist()} x {scale:g} + {shift:g}: {bool(hit[i])}" for i in np.flatnonzero(hit != want)]  # fmt: skip
        for i in np.flatnonzero(want & hit):
            q = exact[i][1]
            assert q is not None
            err = np.abs(point[i] - (np.array([float(q[0]), float(q[1])]) * scale + shift))
            worst = max(worst, float(err.max()) / float(np.abs(Q[i]).max() or 1.0))
    ok = not wrong and worst <= 1e-12
    tally.check("predicates:exact-grid", "predicates", ok, f"{pairs} grid pairs ({int(want.sum())} meet) x 4 scalings against exact arithmetic: points within {worst:.1e} of the scale" + (f"; {len(wrong)} wrong, first {wrong[0]}" if wrong else ""))  # fmt: skip


def _length_filter(tally: Any, rng: np.random.Generator, cases: int = 200) -> None:
    """The predicate's tolerance ``hypot(e) * tol`` is read through a square-root filter
    (`_length_times`) whose every comparison with the two orientations must be hypot's: on
    ``cases`` random edges where ``sqrt(ex^2 + ey^2)`` and ``hypot`` differ in the last bit,
    an orientation exactly at hypot's tolerance and one ulp either side of it, given as
    either of the two (the other far), compares with the returned tolerance as with hypot's."""
    from dualgrasp.geometry.segments import _length_times

    wrong, found, tried = 0, 0, 0
    while found < cases and tried < 100 * cases:
        tried += 1
        ex, ey = rng.uniform(-10.0, 10.0, 2) * 10.0 ** rng.uniform(-3, 3)
        zh = float(np.hypot(ex, ey)) * SEGMENT_RTOL
        if float(np.sqrt(ex * ex + ey * ey)) * SEGMENT_RTOL == zh:
            continue
        found += 1
        for o in (zh, float(np.nextafter(zh, 0.0)), float(np.nextafter(zh, np.inf))):
            for oa, ob in ((o, 1e3 * zh), (1e3 * zh, o), (-o, -1e3 * zh)):
                r = _length_times(float(ex), float(ey), SEGMENT_RTOL, oa, ob)
                wrong += int((abs(oa) <= r) != (abs(oa) <= zh) or (abs(ob) <= r) != (abs(ob) <= zh))
    tally.check("predicates:length-filter", "predicates", bool(found == cases and wrong == 0), f"{found} edges whose square root and hypot differ, 9 orientations each at and one ulp beside the tolerance: {wrong} compare otherwise than with hypot's")  # fmt: skip


def _segments_at_tolerance(tally: Any) -> None:
    """The predicate's tolerance is closed (docs/method.md#fact-1-tolerances): segments
    apart by exactly ``SEGMENT_RTOL * scale`` touch, one ulp further they do not. Two
    configurations with the scale 1 (so the tolerance is the constant itself and every sum
    below is exact): a slanted segment whose line passes through the other's end (the
    bounding boxes decide) and a collinear one (the projections on the common line decide);
    each mirrored, turned a quarter, with the segments and their ends swapped; and collinear
    segments on a diagonal, where only the projection decides."""
    wrong = []
    for gap, want in ((SEGMENT_RTOL, True), (float(np.nextafter(SEGMENT_RTOL, 1.0)), False)):
        for name, b1 in (("slanted", (gap, 0.5 * SEGMENT_RTOL)), ("collinear", (gap, 0.0))):
            b2 = (1.0, 0.5) if name == "slanted" else (1.0, 0.0)
            ends = ((-1.0, 0.0), (0.0, 0.0), b1, b2)
            for turn, f in enumerate((lambda x, y: (x, y), lambda x, y: (-x, y), lambda x, y: (y, x), lambda x, y: (-y, x))):  # fmt: skip
                a1, a2, c1, c2 = (np.array([f(*q)]) for q in ends)
                for order, args in enumerate(((a1, a2, c1, c2), (c1, c2, a1, a2), (a2, a1, c2, c1))):  # fmt: skip
                    if bool(segments_intersect(*args)[0][0]) != want:
                        wrong.append(f"{name}, gap {gap!r}, turn {turn}, order {order}")
    # Collinear on a diagonal, where the bounding boxes (the tolerance per axis) let a gap
    # of up to sqrt(2) tolerances through and only the projection on the line decides: a
    # gap of 0.6 tolerance per axis (0.85 along the line) touches, of 0.8 (1.13) does not.
    # Every orientation is exactly 0 here.
    for per_axis, want in ((0.6, True), (0.8, False)):
        g = per_axis * SEGMENT_RTOL
        for turn, f in enumerate((lambda x, y: (x, y), lambda x, y: (-x, y))):
            a1, a2, c1, c2 = (np.array([f(*q)]) for q in ((-1.0, -1.0), (0.0, 0.0), (g, g), (1.0, 1.0)))  # fmt: skip
            for order, args in enumerate(((a1, a2, c1, c2), (c1, c2, a1, a2), (a2, a1, c2, c1))):  # fmt: skip
                if bool(segments_intersect(*args)[0][0]) != want:
                    wrong.append(f"diagonal, {per_axis} tolerance per axis, turn {turn}, order {order}")  # fmt: skip
    tally.check("predicates:closed-at-tolerance", "predicates", not wrong, "48 pairs apart by exactly the tolerance (touch) and one ulp more (miss), 12 collinear on a diagonal 0.85 and 1.13 tolerances apart" + (f"; wrong: {len(wrong)}, first {wrong[0]}" if wrong else ""))  # fmt: skip


def _polygon_accepted(vertices: Any) -> str:
    """ "accepted" or "refused": what shape validation says of these vertices."""

    try:
        shapes.polygon(vertices)
    except ShapeError:
        return "refused"
    return "accepted"


def validation(tally: Any, *, long: bool = True) -> None:
    """A self-intersecting polygon is refused whichever of its edges crosses (every rotation
    of the vertex list), and a simple one is accepted."""

    bowtie = [(0.0, 0.0), (2.0, 0.0), (0.0, 1.0), (2.0, 1.0), (1.0, 3.0)]
    refused = 0
    for k in range(len(bowtie)):
        try:
            shapes.polygon(bowtie[k:] + bowtie[:k])
        except ShapeError:
            refused += 1
    simple = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 3.0), (0.0, 1.0)]
    accepted = 0
    for k in range(len(simple)):
        try:
            shapes.polygon(simple[k:] + simple[:k])
            accepted += 1
        except ShapeError:
            pass
    n = len(bowtie)
    tally.check("validation:self-intersection", "validation", refused == n and accepted == n, f"self-intersecting refused {refused}/{n} rotations, simple accepted {accepted}/{n}")  # fmt: skip
    # A long wavy polygon (the sweep over edges works in budgeted chunks) with one crossing
    # far from the start is refused, and the same polygon without it accepted.
    k = 4000
    t = np.linspace(0, 2 * np.pi, k, endpoint=False)
    r = 3.0 + 0.2 * np.sin(40 * t)
    wavy = np.stack([r * np.cos(t), r * np.sin(t)], axis=1)
    crossed = wavy.copy()
    crossed[[2 * k // 3, 2 * k // 3 + 1]] = crossed[
        [2 * k // 3 + 1, 2 * k // 3]
    ]  # swap two: a bow tie
    results = [_polygon_accepted(v) for v in (wavy, crossed)]
    tally.check("validation:long-polygon", "validation", results == ["accepted", "refused"], f"{k} vertices: simple {results[0]}, one crossing {results[1]}")  # fmt: skip
    if long:
        # A comb of 600 horizontal teeth: every tooth's edges overlap every other's along x,
        # so the sweep hands out its candidate edge pairs in several budgeted chunks; a
        # crossing in the last teeth must still be found.
        comb = np.array(shapes.comb_vertices(600, 1.0, 1.0, 1.0, 5.0))[:, ::-1] * [1.0, -1.0]
        bad = comb.copy()
        bad[[8, 9]] = bad[[9, 8]]  # the first listed teeth are the far end of the sweep
        out = [_polygon_accepted(v) for v in (comb, bad)]
        tally.check("validation:chunked-sweep", "validation", out == ["accepted", "refused"], f"{len(comb)}-vertex comb: simple {out[0]}, one crossing {out[1]}")  # fmt: skip
    expect = {"square": True, "ellipse": True, "hexagon": True, "superellipse": True, "L-shape": False, "star": False, "comb": False, "blob": False}  # fmt: skip
    wrong = [n for n, c in expect.items() if shapes.builtin(n).convex != c]
    tally.check("validation:convexity", "validation", not wrong, f"convexity of {len(expect)} built-ins; wrong: {wrong}")  # fmt: skip
    messages = []
    for v, want in (([(0, 0), (1, 0), (1, 1), (float("nan"), 2.0), (0, 1)], "vertex 3"), ([(0, 0), (1, 1), (2, 2), (3, 3)], "collinear")):  # fmt: skip
        try:
            shapes.polygon(v)
            messages.append("accepted")
        except ShapeError as exc:
            messages.append(str(exc) if want in str(exc) else f"wrong message: {exc}")
    tally.check("validation:messages", "validation", all("wrong" not in m and m != "accepted" for m in messages), "; ".join(messages))  # fmt: skip


def normals_and_curvature(tally: Any, rng: np.random.Generator) -> None:
    """Normals against the analytic gradient of the implicit curve; curvature against second
    differences of the positions along s (neither uses the shape's own formulas)."""

    # exponents 4, 3, 5 and 2.5: n - 1, n - 2 and n // 2 differ for some of them
    params = ((3.0, 2.0, 2.0), (2.0, 1.5, 4.0), (1.0, 2.0, 3.0), (1.5, 1.0, 5.0), (2.0, 1.2, 2.5))
    for a, b, n_exp in params:
        sh = shapes.ellipse(a, b) if n_exp == 2.0 else shapes.superellipse(a, b, n_exp)
        s = rng.uniform(0, sh.perimeter, 40)
        p = sh.point(s)
        x, y = p[:, 0] / a, p[:, 1] / b
        on_curve = float(np.max(np.abs(np.abs(x) ** n_exp + np.abs(y) ** n_exp - 1)))
        g = np.stack([n_exp / a * np.abs(x) ** (n_exp - 1) * np.sign(x), n_exp / b * np.abs(y) ** (n_exp - 1) * np.sign(y)], axis=1)  # fmt: skip
        inward = -g / np.linalg.norm(g, axis=1, keepdims=True)
        nerr = float(np.max(np.linalg.norm(sh.normal(s) - inward, axis=1)))
        h = 1e-4 * sh.perimeter
        pm, pp = sh.point(np.mod(s - h, sh.perimeter)), sh.point(np.mod(s + h, sh.perimeter))
        d1, d2 = (pp - pm) / (2 * h), (pp - 2 * p + pm) / h**2
        kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.linalg.norm(d1, axis=1) ** 3
        kerr = float(np.max(np.abs(sh.curvature(s) - kappa) / np.maximum(1.0, np.abs(kappa))))
        tag = f"geometry:{sh.kind}({a:g},{b:g},{n_exp:g})"
        tally.check(f"{tag}:on-curve", "geometry", on_curve < 1e-9, f"largest | |x/a|^n + |y/b|^n - 1 | {on_curve:.1e}")  # fmt: skip
        tally.check(f"{tag}:normal", "geometry", nerr < 1e-7, f"largest |normal - analytic gradient| {nerr:.1e}")  # fmt: skip
        tally.check(f"{tag}:curvature", "geometry", kerr < 1e-4, f"largest relative |curvature - second difference| {kerr:.1e}")  # fmt: skip
    # the periodic spline: its normal is the finite-difference tangent turned left, it
    # passes through its knots, and it closes (s and s + perimeter are one point)
    blob = shapes.builtin("blob")
    s = rng.uniform(0, blob.perimeter, 40)
    h = 1e-5 * blob.perimeter
    d1 = (blob.point(np.mod(s + h, blob.perimeter)) - blob.point(np.mod(s - h, blob.perimeter))) / (2 * h)  # fmt: skip
    left = np.stack([-d1[:, 1], d1[:, 0]], axis=1) / np.linalg.norm(d1, axis=1, keepdims=True)
    nerr = float(np.max(np.linalg.norm(blob.normal(s) - left, axis=1)))
    knots = np.asarray(blob.params.get("points", []), float)
    outline = blob.point(np.linspace(0, blob.perimeter, 20001))
    kerr = float(max(np.min(np.linalg.norm(outline - k, axis=1)) for k in knots)) if len(knots) else math.inf  # fmt: skip
    closes = float(np.max(np.abs(blob.point(np.array([0.0, blob.perimeter - 1e-12])) - blob.point(np.array([0.0, 0.0])))))  # fmt: skip
    tally.check("geometry:spline:normal", "geometry", nerr < 1e-6, f"largest |normal - rot90(tangent by differences)| {nerr:.1e}")  # fmt: skip
    # its curvature against second differences of its positions, as for the ellipses above
    h = 1e-4 * blob.perimeter
    p, pm, pp = blob.point(s), blob.point(np.mod(s - h, blob.perimeter)), blob.point(np.mod(s + h, blob.perimeter))  # fmt: skip
    d1, d2 = (pp - pm) / (2 * h), (pp - 2 * p + pm) / h**2
    kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.linalg.norm(d1, axis=1) ** 3
    kerr = float(np.max(np.abs(blob.curvature(s) - kappa) / np.maximum(1.0, np.abs(kappa))))
    tally.check("geometry:spline:curvature", "geometry", kerr < 1e-4, f"largest relative |curvature - second difference| {kerr:.1e}")  # fmt: skip
    tally.check("geometry:spline:knots", "geometry", kerr < 1e-3 and closes < 1e-9, f"farthest knot from the curve {kerr:.1e}; closure gap {closes:.1e}")  # fmt: skip


def run_all(tally: Any, seed: int, *, quick: bool = True, level: str | None = None) -> None:
    """Every check of this module, seeded. ``level``: ``probe`` (the lightest, run under
    every fault), ``quick`` or ``full`` (default from ``quick``)."""
    level = level or ("quick" if quick else "full")
    rng = np.random.default_rng([seed, 0x0DAC1E])
    shape_geometry(tally, rng, points=2 if level == "probe" else 6)
    normals_and_curvature(tally, rng)
    predicates(tally, rng)
    validation(tally, long=level != "probe")
    gsi_without_partner(tally)
    gsi_pair_inputs(tally)
    if level != "probe":
        gsi_optimum_dense(tally, rng)
        gsi_sections_and_optimum(tally)
        _segments_exact_grid(tally, rng)
    dual_origin(tally, rng)
    zero_friction(tally)
    dual_details(tally, rng)
    boundary_ladder(tally, rng, level=level)
    solver_statuses(tally, rng)
    epsilon_against_qhull(tally, rng)
    if level != "probe":
        edge_lp_extreme_cones(tally, rng)
    solver_progress(tally)
    fused_at_ties(tally, rng)
    coincident_scale(tally)
    dual_point_on_segments(tally)
