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
  parametrisation by quadrature of the curve's speed.
"""

from __future__ import annotations

import logging
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp.closure.clarabel_backend import clarabel_status_code
from dualgrasp.closure.closed_form import closed_form
from dualgrasp.closure.fused import closes_xy, closure_verdicts, contact_columns
from dualgrasp.closure.programs import SOLVED, STATUS_NAMES
from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.config import COINCIDENT_RTOL, DEFAULT_BAND, DEFAULT_BASE_HEIGHT, GSI_SNAP
from dualgrasp.dual import construction as dual
from dualgrasp.dual import gsi
from dualgrasp.dual.projective import dual_projective
from dualgrasp.errors import ShapeError
from dualgrasp.geometry import contacts as contacts_mod
from dualgrasp.geometry import shapes
from dualgrasp.geometry.pairs import coincident
from dualgrasp.geometry.segments import segments_intersect
from dualgrasp.io.files import ContactPairs
from dualgrasp.verify.closed_forms import disk_sections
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


#: Designed margins of the ladder (radians), each used inside (+) and outside (-).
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


def gsi_without_partner(tally: Any) -> None:
    """A base point with no graspable partner: GSI 0 everywhere, no OGP, no section.

    The middle of an edge of the equilateral triangle at 1 degree: the line along its normal
    meets the opposite corner, every other line leaves some cone by more than a degree."""

    tri = shapes.builtin("triangle")
    base = 0.5 * float(np.diff(tri.corners[:2])[0]) if len(tri.corners) > 1 else tri.perimeter / 6
    curve = gsi.gsi_curve(tri, 1.0, base=base, samples=400)
    ok = curve.optimal_gsi == 0.0 and math.isnan(curve.optimal_s) and not curve.gsi_sections and float(np.max(curve.gsi)) == 0.0  # fmt: skip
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
    tally.check("gsi:no-partner", "gsi-invariants", ok, f"optimal GSI {curve.optimal_gsi}, OGP {curve.optimal_s}, {len(curve.gsi_sections)} GSI sections, {int(curve.graspable.sum())} graspable samples")  # fmt: skip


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


def dual_origin(tally: Any, rng: np.random.Generator) -> None:
    """The dual construction where the origin constraint bites: R at the origin with normal
    +x (so placement is a pure translation to (0, y_R)), P on a grid around it, some exactly
    on the y-axis and one placed exactly at the origin. Decided verdicts must equal the
    closed-form line test wherever it is clear of the band, and translation must be needed."""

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


def dual_details(tally: Any, rng: np.random.Generator) -> None:
    """What the dual construction reports besides its verdict, and its exact edges.

    - Proposition 1 traced as Fig. 5(b) draws it (trace lines through the dual origin)
      equals the closed form u = -b0 tan(phi);
    - where the literal test needed no translation, its intersection point is the projective
      test's;
    - pairs exactly on a cone edge in floating point (integer coordinates, axis-aligned
      normals, chords (1, 1), (2, 1), (1, 2) for mu = 1, 1/2, 2): Fact 1 is closed (touching
      segments meet), so both dual tests must say yes, and agree."""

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
        # the robustness estimators' test (closes_xy) takes the same way at the same ties
        xy = closes_xy(P[i, 0], P[i, 1], N[i, 0], N[i, 1], P[j, 0], P[j, 1], N[j, 0], N[j, 1], theta, mode)  # fmt: skip
        bad += int(np.count_nonzero(xy != (ref == 1)))
        # the spread mode's pairs here are far from its edge: nothing for the margin to decide
        tally.check(f"fused-at-ties:{mode}", "fused-at-ties", bad == 0 and (near > 0 or mode == "spread"), f"{m} pairs within 1e-13 of a cone edge, {near} decided by the margin; {bad} verdicts (fused loop and closes_xy) differ from the closed form's (values {sorted(set(v.tolist()))})")  # fmt: skip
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
    if level != "probe":
        gsi_optimum_dense(tally, rng)
    dual_origin(tally, rng)
    zero_friction(tally)
    dual_details(tally, rng)
    boundary_ladder(tally, rng, level=level)
    solver_statuses(tally, rng)
    epsilon_against_qhull(tally, rng)
    fused_at_ties(tally, rng)
    coincident_scale(tally)
    dual_point_on_segments(tally)
