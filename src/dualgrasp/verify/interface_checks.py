"""What a user meets besides the verdicts: refusals, the built-in shapes, the figures' axes.

Written from the documents, not from the code (docs/method.md#verify-interface):

- **refusals** (docs/guide/safety.md, "Input bounds"): each bound of the planar core is
  probed through its public entry point on both sides where it has two (just inside is
  accepted, just outside refused) and the refusal is held to its class
  (:class:`~dualgrasp.errors.ShapeError`, ``ContactError`` or ``InputError``, never a bare
  ``TypeError`` or ``ValueError`` of numpy) and to the words and the number the guide's
  table gives. The numbers are written here as the guide states them (``512 MiB``, ``1e+50``,
  a factor ``1000``, ...), never read from :mod:`dualgrasp.config`, so a bound moved in
  ``config`` without the guide is caught;
- **the built-in shapes** (:data:`BUILTINS`): each is what its description says, checked on
  the shape itself: a polygon's vertices (as a set, in order up to rotation) and its area
  and perimeter by the shoelace formula here, an ellipse's and a superellipse's area by
  their closed forms, the spline through its seven points;
- **the GSI map's axes**: the image spans ``[0, P] x [0, P]``, P the perimeter;
- **the documented values** (:data:`DOCUMENTED`): each tolerance, default and bound whose
  value docs/method.md or the guides state, written here as they state it and compared with
  :mod:`dualgrasp.config` (the one place it is read from);
- **the registry**: each oracle is described with the backend it declares;
- **frozen results** (the package's habit, ARCHITECTURE.md): every dataclass of every module
  whose name is public is frozen, but the working states of :data:`MUTABLE` (each with its reason), so a
  result handed to a user cannot be changed behind another's back.

Examples
--------
>>> from dualgrasp.verify.tally import _Tally
>>> t = _Tally()
>>> check_builtins(t)
>>> all(c.passed for c in t.checks), len(t.checks) >= 13
(True, True)
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp import config
from dualgrasp.closure import grasp_matrix, grasp_rank, pair_frames, tangent
from dualgrasp.dual.gsi.map import gsi_map
from dualgrasp.dual.steps import origin_in_cone
from dualgrasp.errors import DualGraspError
from dualgrasp.geometry import shapes
from dualgrasp.geometry.checks import finite, normalised_rows
from dualgrasp.geometry.contacts import sample
from dualgrasp.methods.registry import ORACLES

from .refusal_probes import check_refusals

__all__ = [
    "MUTABLE",
    "check_frozen",
    "BUILTINS",
    "check_builtins",
    "check_figures",
    "check_array_helpers",
    "check_helpers",
    "check_interface",
    "check_refusals",
    "check_registry",
    "check_documented",
    "DOCUMENTED",
]

Array = NDArray[np.float64]
GROUP = "interface"


def check_crossing_pairs(tally: Any) -> None:
    """:func:`~dualgrasp.geometry.shapes.crossing_pairs` against every pair of edges whose
    closed extents overlap, counted pair by pair: integer vertices, so the y sweep's widening
    (a few RTOL of the largest coordinate) joins no extents the count would not."""
    rng = np.random.default_rng(5)
    polys = [np.array([(0, 0), (4, 0), (4, 1), (1, 1), (1, 2), (4, 2), (4, 3), (0, 3)], float)]
    polys += [rng.integers(-6, 7, size=(k, 2)).astype(float) for k in (5, 9, 17)]
    wrong = []
    for v in polys:
        b = np.roll(v, -1, axis=0)
        lo, hi = np.minimum(v, b), np.maximum(v, b)
        ii, jj = np.triu_indices(len(v), 1)
        want = tuple(int(np.count_nonzero(np.maximum(lo[ii, a], lo[jj, a]) <= np.minimum(hi[ii, a], hi[jj, a]))) for a in (0, 1))  # fmt: skip
        got = shapes.crossing_pairs(v)
        counts = isinstance(got, tuple) and all(isinstance(g, (int, np.integer)) for g in got)
        if not (counts and tuple(int(g) for g in got) == want):
            wrong.append(f"{len(v)} vertices: {got}, pair by pair {want}")
    tally.check("interface:crossing-pairs", GROUP, not wrong, f"{len(polys)} polygons" + (f"; {wrong[0]}" if wrong else ": the sweeps' counts are the pairs of overlapping extents"))  # fmt: skip


def _star(k: int, outer: float, inner: float) -> list[tuple[float, float]]:
    v = []
    for i in range(2 * k):
        r = outer if i % 2 == 0 else inner
        a = math.pi / 2 + math.pi * i / k
        v.append((r * math.cos(a), r * math.sin(a)))
    return v


#: The built-in shapes as their descriptions define them: ("polygon", vertices, area,
#: perimeter) with the area and perimeter worked by hand, ("ellipse", a, b, area),
#: ("superellipse", a, b, n, area), ("spline", points). Vertices are compared as a cyclic
#: sequence (the start and the winding are the library's choice).
BUILTINS: dict[str, tuple[Any, ...]] = {
    # docs/method.md#paper-simulation: the quadrangle reconstructed from the paper's numbers
    "paper-quadrangle": (
        "polygon",
        [(0.0, 6.8707), (0.0, 3.3166), (4.2417, 2.5158), (6.0722, 7.5428)],
        None,
        None,
    ),  # fmt: skip
    "square": ("polygon", [(-1, -1), (1, -1), (1, 1), (-1, 1)], 4.0, 8.0),
    "rectangle": ("polygon", [(-2, -1), (2, -1), (2, 1), (-2, 1)], 8.0, 12.0),
    # regular, circumradius 2: area (k/2) r^2 sin(2 pi / k), side 2 r sin(pi / k)
    "triangle": (
        "polygon",
        None,
        1.5 * 4 * math.sin(2 * math.pi / 3),
        3 * 4 * math.sin(math.pi / 3),
    ),  # fmt: skip
    "hexagon": ("polygon", None, 3 * 4 * math.sin(math.pi / 3), 6 * 4 * math.sin(math.pi / 6)),
    "ellipse": ("ellipse", 3.0, 2.0, math.pi * 6.0),
    "disk": ("ellipse", 1.0, 1.0, math.pi),
    # |x/a|^n + |y/b|^n = 1: area 4 a b Gamma(1 + 1/n)^2 / Gamma(1 + 2/n)
    "superellipse": (
        "superellipse",
        2.0,
        1.5,
        4.0,
        4 * 3.0 * math.gamma(1.25) ** 2 / math.gamma(1.5),
    ),  # fmt: skip
    "blob": (
        "spline",
        [(2.0, 0.0), (1.2, 1.3), (0.0, 0.9), (-1.3, 1.6), (-2.0, 0.0), (-1.0, -1.5), (1.0, -1.4)],
    ),  # fmt: skip
    "L-shape": ("polygon", [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)], 3.0, 8.0),
    # five points, radii 3 and 1.2: ten triangles of area (1/2) 3 1.2 sin(36 deg)
    "star": ("polygon", _star(5, 3.0, 1.2), 5 * 3.0 * 1.2 * math.sin(math.pi / 5), None),
    # verification/README.md: teeth [0, 1], [2, 3], [4, 5] on a base 1 high, 3 tall, perimeter 24
    "comb": (
        "polygon",
        [
            (0, 0),
            (5, 0),
            (5, 3),
            (4, 3),
            (4, 1),
            (3, 1),
            (3, 3),
            (2, 3),
            (2, 1),
            (1, 1),
            (1, 3),
            (0, 3),
        ],
        5.0 + 3 * 2.0,
        24.0,
    ),  # fmt: skip
}


def _shoelace(v: Array) -> tuple[float, float]:
    x, y = v[:, 0], v[:, 1]
    area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
    return area, float(np.sum(np.hypot(*(np.roll(v, -1, axis=0) - v).T)))


def _same_cycle(a: Array, b: Array) -> bool:
    """The same vertices in the same cyclic order, either winding."""
    if a.shape != b.shape:
        return False
    for seq in (b, b[::-1]):
        for k in range(len(seq)):
            if np.allclose(np.roll(seq, k, axis=0), a, atol=1e-9):
                return True
    return False


def _no_vertices(shape: Any) -> bool:
    """A smooth shape has no vertices (``Shape.vertices`` is None), and asking does not fail."""
    try:
        return shape.vertices is None
    except Exception:  # the bug this looks for, reported as a failed check
        return False


def check_builtins(tally: Any) -> None:
    """Each built-in shape against :data:`BUILTINS` (see the module docs)."""
    missing = sorted(set(shapes.builtin_names()) ^ set(BUILTINS))
    tally.check("interface:builtins:names", GROUP, not missing, f"differ: {missing}")
    for name, spec in BUILTINS.items():
        if name not in shapes.builtin_names():
            continue
        shape, kind = shapes.builtin(name), spec[0]
        label = f"interface:builtins:{name}"
        if kind == "polygon":
            _, want_v, area, perimeter = spec
            got = np.asarray(shape.vertices, dtype=float)
            a, p = _shoelace(got)
            ok = want_v is None or _same_cycle(got, np.asarray(want_v, dtype=float))
            ok = ok and (area is None or math.isclose(a, area, rel_tol=1e-12))
            ok = ok and (perimeter is None or math.isclose(p, perimeter, rel_tol=1e-12))
            ok = ok and math.isclose(shape.area, a, rel_tol=1e-12) and math.isclose(shape.perimeter, p, rel_tol=1e-12)  # fmt: skip
            tally.check(label, GROUP, ok, f"area {shape.area:.12g} (hand {area}), perimeter {shape.perimeter:.12g} (hand {perimeter}), {len(got)} vertices")  # fmt: skip
        elif kind in ("ellipse", "superellipse"):
            axes, area = spec[1:3], spec[-1]
            smooth = _no_vertices(shape)
            ok = smooth and math.isclose(shape.area, area, rel_tol=1e-6)
            # the outline reaches the axes' ends and no further
            out = shape.point(np.linspace(0.0, shape.perimeter, 4001))
            ok = ok and all(math.isclose(float(np.max(np.abs(out[:, i]))), axes[i], rel_tol=1e-6) for i in (0, 1))  # fmt: skip
            tally.check(label, GROUP, ok, f"area {shape.area:.10g}, hand {area:.10g}; extent {np.ptp(out, axis=0).tolist()}")  # fmt: skip
        else:  # the spline passes through its points
            pts = np.asarray(spec[1], dtype=float)
            out = shape.point(np.linspace(0.0, shape.perimeter, 200_001))
            gap = max(float(np.min(np.hypot(*(out - q).T))) for q in pts)
            tally.check(label, GROUP, gap < 1e-3 and _no_vertices(shape), f"farthest point from the outline: {gap:.3g}; vertices None: {_no_vertices(shape)}")  # fmt: skip


def check_comb(tally: Any) -> None:
    """``comb_vertices`` with teeth 1.5 wide, 0.5 apart, on a base 1 high, 2 deep (the
    built-in comb's teeth are 1 wide, where a width's product and power agree): the hand's
    CCW outline, width 2 x 1.5 + 0.5 = 3.5."""
    hand = [(0.0, 0.0), (3.5, 0.0), (3.5, 3.0), (2.0, 3.0), (2.0, 1.0), (1.5, 1.0), (1.5, 3.0), (0.0, 3.0)]  # fmt: skip
    got = shapes.comb_vertices(2, 1.5, 0.5, 1.0, 2.0)
    tally.check("interface:comb-vertices", GROUP, [tuple(map(float, v)) for v in got] == hand, f"{got}; by hand {hand}")  # fmt: skip


def check_figures(tally: Any) -> None:
    """The GSI map's image spans [0, P] x [0, P] (base s across, homologous s up)."""
    # A Figure of its own, not pyplot's: no backend chosen, no global state touched.
    from matplotlib.figure import Figure

    m = gsi_map(shapes.builtin("square"), 30.0, samples=6)
    ax = Figure().subplots()
    m.plot(ax)
    ext = [float(x) for x in ax.images[0].get_extent()]
    P = shapes.builtin("square").perimeter
    tally.check("interface:figures:gsi-map-extent", GROUP, np.allclose(ext, [0, P, 0, P]), f"extent {ext}, perimeter {P}")  # fmt: skip
    # Four samples on the square are its face centres s = 1, 3, 5, 7; the best pair is a
    # pair of opposite centres, the first found (1, 5): the base point is sample 0, and the
    # marker must be drawn there too.
    m4 = gsi_map(shapes.builtin("square"), 30.0, samples=4)
    ax4 = Figure().subplots()
    m4.plot(ax4)
    marks = [tuple(float(v) for v in np.concatenate(ln.get_data())) for ln in ax4.lines]
    tally.check("interface:figures:gsi-map-best-marker", GROUP, len(marks) == 1 and np.allclose(marks[0], (1.0, 5.0)), f"markers at {marks}, the best pair of opposite face centres (1, 5)")  # fmt: skip


def check_helpers(tally: Any) -> None:
    """Public helpers on cases worked by hand, with their defaults."""
    # a cone's line at Q passes through the origin iff angle(OQ, n) <= theta (margin 0)
    got = origin_in_cone([[1.0, 0.0], [0.0, 1.0], [1.0, 0.29], [1.0, 0.31]], [[1.0, 0.0]] * 4, 0.3).tolist()  # fmt: skip
    want = [True, False, math.atan(0.29) <= 0.3, math.atan(0.31) <= 0.3]
    tally.check("interface:helpers:origin-in-cone", GROUP, got == want, f"{got}, by hand {want}")
    # the square's corners are at s = 0, 2, 4, 6 (perimeter 8): nearest, circularly, for one
    # s and for an array of any shape
    sq = shapes.builtin("square")
    try:
        near = [float(sq.nearest_corner(0.9)), float(sq.nearest_corner(7.9)), sq.nearest_corner(np.array([[0.9, 1.1], [5.2, 3.1]])).tolist()]  # fmt: skip
    except (ValueError, IndexError) as exc:  # an axis that does not exist for one s
        near = [repr(exc)]
    tally.check("interface:helpers:nearest-corner", GROUP, near == [0.0, 0.0, [[0.0, 2.0], [6.0, 4.0]]], f"{near}, by hand [0, 0, [[0, 2], [6, 4]]]")  # fmt: skip
    # a corner within CORNER_WRAP_RTOL (10^-12, docs/method.md 9.15) of the perimeter below
    # it is the corner at s = 0, one twice as far is not: the square of side 2 and of side
    # 0.1 (a perimeter below 1), started 0.5 and 2 tolerances past its corner at u = 0
    wraps = []
    for side in (2.0, 0.1):
        base = shapes.polygon([(0, 0), (side, 0), (side, side), (0, side)])
        per = base.perimeter
        near_c = base.with_start(0.5e-12 * per).corners
        far_c = base.with_start(2e-12 * per).corners
        wraps.append(bool(near_c[0] == 0.0 and len(near_c) == 4 and far_c[0] > 0.0 and per * (1 - 3e-12) < far_c[-1] < per))  # fmt: skip
    tally.check("interface:helpers:corner-wrap", GROUP, all(wraps), f"perimeters 8 and 0.4: the corner 0.5 tolerances below the perimeter is at s = 0, 2 tolerances below it stays there: {wraps}")  # fmt: skip
    # samples that would land on a corner are moved CORNER_CLEARANCE (1e-7, docs/method.md
    # 9.7) of the perimeter past it, counter-clockwise: the square of side 2 (perimeter 8)
    # and of side 0.1 (0.4) sampled 4 times from its corner, 8e-7 and 4e-8 past each one
    moved = []
    for side in (2.0, 0.1):
        sq_s = shapes.polygon([(0, 0), (side, 0), (side, side), (0, side)])
        c = sample(sq_s, 4, offset=0.0)
        past = sq_s.corners + 1e-7 * sq_s.perimeter
        moved.append(bool(np.allclose(c.s, past, rtol=1e-12, atol=0.0) and not c.corner.any()))
    tally.check("interface:helpers:corner-clearance", GROUP, all(moved), f"samples on the corners of squares of perimeter 8 and 0.4 moved 1e-7 of the perimeter past them: {moved}")  # fmt: skip
    # two contacts at one point give no torque of their own (rank 2); apart, rank 3
    G = grasp_matrix([[0, 0], [1, 1]], [[1, 0], [1, 0]], [[2, 0], [1, 1]], [[-1, 0], [-1, 0]], [1, 0], 1.0)  # fmt: skip
    # ... at any scale of G: the rank's tolerance is relative to the largest singular value
    ranks = [grasp_rank(G * k).tolist() for k in (1.0, 1e-9, 1e9)]
    tally.check("interface:helpers:grasp-rank", GROUP, ranks == [[3, 2]] * 3, f"ranks of G, 1e-9 G and 1e9 G: {ranks}, by hand [3, 2] each")  # fmt: skip
    # a normal is scaled (with a note) only when its length is off 1 by more than 1e-6
    _, changed = normalised_rows("n", np.array([[1.0, 0.0], [0.0, 1.0 + 5e-7], [0.0, 1.0 + 5e-6], [3.0, 4.0]]))  # fmt: skip
    tally.check("interface:helpers:normals-noted", GROUP, changed.tolist() == [False, False, True, True], f"noted {changed.tolist()}, by hand [False, False, True, True]")  # fmt: skip
    # a polygon given closed (its first vertex repeated last) is the open one, with a note
    try:
        sq = shapes.polygon([(0, 0), (1, 0), (1, 1), (0, 1), (0, 0)])
        k = 0 if sq.vertices is None else len(sq.vertices)
        ok, detail = k == 4 and sq.perimeter == 4.0, f"{k} vertices, perimeter {sq.perimeter}"
    except DualGraspError as exc:
        ok, detail = False, f"refused: {exc}"
    tally.check("interface:helpers:closed-polygon", GROUP, ok, detail)


def check_array_helpers(tally: Any) -> None:
    """Public helpers on inputs of any layout (one vector, rows, stacks, scalars, empty
    arrays) and the small values users read back (contacts' identity, byte counts in
    messages, a pair's frame), each on a case worked by hand."""
    # the contact tangent rot90(n) = (-n_y, n_x) (docs/method.md#conventions) of one normal,
    # of rows and of a stack of rows: the last axis is the vector's, whatever comes before it
    try:
        one = tangent([0.6, 0.8]).tolist()
        stack = tangent([[[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]], [[-1.0, 0.0], [0.0, -1.0], [-0.6, 0.8]]]).tolist()  # fmt: skip
    except (ValueError, IndexError) as exc:  # an axis that does not exist for one normal
        one, stack = [repr(exc)], []
    hand = [[[-0.0, 1.0], [-1.0, 0.0], [0.8, 0.6]], [[-0.0, -1.0], [1.0, 0.0], [-0.8, -0.6]]]
    tally.check("interface:helpers:tangent", GROUP, one == [-0.8, 0.6] and stack == hand, f"one normal (0.6, 0.8): {one}, by hand [-0.8, 0.6]; a (2, 3, 2) stack: {stack}, by hand {hand}")  # fmt: skip
    # a shape is evaluated elementwise whatever the shape of s (the robustness maps read a
    # (contacts, 9) grid): a (2, 3) grid gives the points, normals and curvatures of its
    # 6 values, laid out as the grid, on every built-in shape
    uneven = []
    for name in shapes.builtin_names():
        sh = shapes.builtin(name)
        grid = np.linspace(0.013, 0.987, 6).reshape(2, 3) * sh.perimeter
        try:
            got3 = sh.evaluate(grid)
            flat = sh.evaluate(grid.ravel())
            same = all(np.array_equal(a, b.reshape(a.shape)) and a.shape[:2] == (2, 3) for a, b in zip(got3, flat, strict=True))  # fmt: skip
        except (ValueError, IndexError) as exc:
            same = False
            name = f"{name} ({type(exc).__name__})"
        if not same:
            uneven.append(name)
    tally.check("interface:helpers:any-shape-s", GROUP, not uneven, f"{len(shapes.builtin_names())} built-in shapes at a (2, 3) grid of s: " + (f"not as at the same 6 values in a row: {uneven}" if uneven else "as at the same 6 values in a row"))  # fmt: skip
    # contacts compare and hash by identity (eq=False): their fields are arrays, whose ==
    # has no single truth value, and a user keys dicts and sets by them
    c_a, c_b = sample(shapes.builtin("square"), 8), sample(shapes.builtin("square"), 8)
    ident: list[object]
    try:
        ident = [len({c_a, c_b, c_a}), c_a == c_a, c_a == c_b]
    except (TypeError, ValueError) as exc:
        ident = [type(exc).__name__]
    tally.check("interface:helpers:contacts-identity", GROUP, ident == [2, True, False], f"two samples of the same 8 contacts: a set of both holds {ident[0]}, a == a and a == b give {ident[1:]}; by hand 2, [True, False]")  # fmt: skip
    # byte counts in the memory caps' messages: powers of 1024, the unit changing at exactly
    # 1024 of the one below, 4 significant digits, TB the largest unit
    sizes = [1023, 1024, 1536, 2**20, 512 * 2**20, 3 * 2**40, 2**50]
    words = [config.format_bytes(n) for n in sizes]
    said = ["1023 B", "1 KB", "1.5 KB", "1 MB", "512 MB", "3 TB", "1024 TB"]
    tally.check("interface:helpers:format-bytes", GROUP, words == said, f"{sizes}: {words}, by hand {said}")  # fmt: skip
    # a pair's frame: the midpoint of its contacts and half their distance (docs/method.md#oracles)
    centre, half = pair_frames([[0.0, 0.0], [1.0, 3.0]], [[2.0, 0.0], [-3.0, 6.0]])
    frames_ok = centre.tolist() == [[1.0, 0.0], [-1.0, 4.5]] and half.tolist() == [1.0, 2.5]
    tally.check("interface:helpers:pair-frames", GROUP, frames_ok, f"centres {centre.tolist()}, rho {half.tolist()}; by hand [[1, 0], [-1, 4.5]], [1, 2.5]")  # fmt: skip
    # the one contact check reads a scalar as one row and an array of no coordinates as no
    # row (geometry/checks.py): a NaN scalar is refused naming row 0, the others pass as given
    seen = []
    for value in (5.0, math.nan, np.zeros((3, 0)), np.zeros((0, 2))):
        try:
            seen.append(str(np.shape(finite("x", value))))
        except DualGraspError as exc:
            seen.append(str(exc))
        except (ValueError, IndexError) as exc:
            seen.append(f"{type(exc).__name__} (not a refusal)")
    want_seen = ["()", "x: row 0 has a non-finite number", "(3, 0)", "(0, 2)"]
    tally.check("interface:helpers:finite-rows", GROUP, seen == want_seen, f"5, NaN, (3, 0) and (0, 2) arrays: {seen}, by hand {want_seen}")  # fmt: skip


#: The tolerances, defaults and bounds the documents state, as they state them (the
#: section that does in the comment). A constant moved in config without its document
#: fails here; a constant the documents do not give a value for is not listed.
DOCUMENTED: dict[str, float | tuple[float, ...] | tuple[str, ...]] = {
    # docs/method.md
    "DEFAULT_BAND": 1e-7,  # 9.4 the boundary band
    "TAU": 1e-8,  # 9.5 the threshold on t*
    "COINCIDENT_RTOL": 1e-9,  # 9.6 coincident contacts
    "CORNER_CLEARANCE": 1e-7,  # 9.7 corners and sampling
    "DEFAULT_BASE_HEIGHT": 5.0,  # 2 the dual map: the paper's y_R
    "VERDICT_GUARD": 1e-12,  # the fused sign path
    "GRASP_BAND": 1e-6,  # the n-contact band
    "GRASP_RANK_BAND": 1e-6,  # the rank cause
    "GRASP_RANK_RTOL": 1e-9,  # rank G
    "GRASP_SOLVER_BATCH": 16,  # n-contact batches
    "MIN_MU_BAND": 2e-8,  # mu*: a step's band
    "MIN_MU_FLOOR": 1e-6,  # mu*: the floor
    "MIN_MU_MAX": 1e4,  # mu*: the cap
    "MIN_MU_RTOL": 1e-5,  # mu*: the bisection's rtol
    "MIN_MU_SOLVER_BATCH": 1,  # mu*: each grasp alone
    "COMPARE_EXACT_MAX_VERTICES": 32,  # the comparison's exact polygons
    # 9.14 the other numbers of the planar core (and 9.1, 9.9, 9.12 where they state them)
    "MODES": ("any", "squeeze", "spread"),
    "SOLVER_CHOICES": ("direct", "cvxpy", "both"),
    "DEFAULT_METHODS": ("dual", "dual_projective", "closed_form", "lp", "socp"),
    "DEFAULT_SAMPLES": 200,
    "DEFAULT_SLICE": 2**15,
    "MAX_PAIRS": 150_000_000,
    "PAIR_BYTES_BASE": 3,
    "PAIR_BYTES_FAST": 3,
    "PAIR_BYTES_SOLVER": 11,
    "PAIR_BYTES_EPSILON": 8,
    "CONTACT_BYTES": 400.0,
    "MAX_WORKERS": 2,
    "MAX_SOLVER_WORKERS": 4,
    "SOLVER_LANES": 4,
    "PAIR_SOLVER_BATCH": 16,
    "SEGMENT_RTOL": 1e-12,
    "HYPOT_FILTER_BAND": 16 * 2.0**-53,
    "CORNER_WRAP_RTOL": 1e-12,
    "SHAPE_RESOLVABLE": 1e-6,
    "GSI_ANGLE_TOL": 1e-12,
    "GSI_CORNER_SIDE": 1e-10,
    "GSI_JUMP_TOL": 1e-7,
    "GSI_SNAP": 1e-9,
    "GSI_ZOOM_XATOL": 1e-12,
    "GSI_ZOOM_POINTS": 17,
    "GSI_CURVE_SAMPLES": 2000,
    "GSI_MAP_SAMPLES": 400,
    "GSI_BISECTIONS": 48,
    "GSI_OPTIMUM_CANDIDATES": 8,
    "GSI_ZOOM_PIECES": 16,
    "DUAL_ORIGIN_TRIGGER": 1e-3,
    "DUAL_ORIGIN_TARGET": 0.05,
    # 9.15 the numbers of the other layers
    "DEFAULT_GRASP_METHODS": ("socp", "lp", "lp_circumscribed", "hull", "closed_form"),
    "EDGE_LP_HALF_ANGLES": (0.05, 85.0),
    "OUTPUT_MIN_FREE_BYTES": 524288,
    "OUTPUT_MAX_FILES": 100000,
    "OUTPUT_MAX_MARKER_BYTES": 16777216,
    "MAX_SVG_USE_DEPTH": 16,
    "MAX_SVG_NESTING": 256,
    "GRASP_CONTACTS": ("frictionless", "hard", "soft"),
    "GRASP_HULL_TOL": 1e-10,
    "GRASP_PYRAMID_EDGES": 8,
    "GRASP_COPLANAR_RTOL": 1e-09,
    "GRASP_SPAN_PARALLEL": 1e-12,
    "GRASP_SPAN_CHUNK": 16384,
    "GRASP_SOFT_GAMMA_REL": 0.1,
    "GRASP_PROBES": 1500,
    "GRASP_LINF_MAX_CONTACTS": 4,
    "MESH_SUFFIXES": (".obj", ".stl", ".ply", ".off", ".glb"),
    "REPORT_DIGITS": 8,
    "TIE_RTOL": 1e-09,
    "QUADRATURE_ERROR_FLOOR": 1e-12,
    "MESH_GRASPS": 200,
    "MESH_SAMPLING_MU": 0.8,
    "MESH_SEED": 0,
    "MESH_ON_CONTOUR_RTOL": 1e-06,
    "MESH_CERT_GAP_RTOL": 1e-09,
    "MESH_CERT_REVERSAL_SIN": 1e-06,
    "MESH_CERT_AREA_RTOL": 1e-06,
    "MESH_CERT_TOL_MARGIN": 1e-06,
    "MESH_PERP_TOL": 1e-06,
    "MESH_IN_PLANE_MIN": 1e-09,
    "MESH_ORACLES": ("socp", "lp", "closed_form"),
    "ROBUST_SIGMA_FRACTION": 0.01,
    "ROBUST_DRAWS": 256,
    "ROBUST_PARALLEL_DET": 1e-14,
    "ROBUST_VERTEX_MERGE": 1e-09,
    "COMPARE_SAMPLES": 40,
    "COMPARE_MAP_FACTOR": 4,
    "BOOTSTRAP_RESAMPLES": 2000,
    "CONFIDENCE_LEVEL": 0.95,
    "COMPARE_SEED": 0,
    "COMPARE_MAX_MAP_FACTOR": 64,
    "COMPARE_MAX_MU_SD": 1000.0,
    "COMPARE_PAIR_BYTES": 64,
    "GAUSS_NODES": 64,
    "CONTOUR_TABLE_POINTS": 32768,
    "MC_CHUNK": 1048576,
    "MIN_MU_MAX_ROUNDS": 100,
    "GRASPNET_FRICTION": (1.2, 1.0, 0.8, 0.6, 0.4, 0.2),
    "SCORE_BOUNDARY_RTOL": 1e-09,
    "DEXNET_FINGER_RADIUS": 0.005,
    "SCORE_MATCH": 0.99,
    "SCORE_MAX_ENTRIES": 100,
    "MESH_SCORE_RECORD_BYTES": 205848576,
    "MESH_DEGENERATE_FACE_RTOL": 1e-12,
    "DIAGNOSIS_EXPLAIN_MIN": 0.99,
    "DIAGNOSIS_COVERAGE_MIN": 0.9,
    "DIAGNOSIS_ROUNDING": 1e-09,
    "DASK_CONNECT_TIMEOUT_S": 20.0,
    "COMPARE_MIN_TASKS": 5,
    "DIAGNOSIS_SAME_DEPTH": 1e-06,
    "DIAGNOSIS_HINT_COVERAGE": 0.25,
    "PROBE_SNAP": 1e-12,
    "GRASP_DIAGNOSIS_MATCH": 0.995,
    "GRASP_PYRAMID_EXPLAINS": 0.5,
    "GRASP_HULL_MIN_GAINS": 3,
    "MASK_TOLERANCE_PX_BINARY": 1.0,
    "MASK_TOLERANCE_PX_GREY": 0.5,
    "MASK_SMOOTH_TURN_DEG": 40.0,
    # docs/guide/safety.md, "Input bounds"
    "MAX_COORDINATE": 1e50,
    "MIN_EXTENT": 1e-6,
    "MAX_AXIS_RATIO": 1000.0,
    "MAX_BASE_HEIGHT": 1e100,
    "MAX_FILE_BYTES": 64 * 1024 * 1024,
    "MAX_JSON_DEPTH": 64,
    "MAX_JSON_VALUES": 800_000,
    "MAX_CSV_LINES": 400_000,
    "MAX_VERTICES": 200_000,
    "MAX_CROSSING_PAIRS": 30_000_000,
    "MAX_SUPERELLIPSE_N": 100.0,
    "MAX_CONTACT_PAIRS": 20_000,
    "MAX_WORK_BYTES": 512 * 1024 * 1024,
    "MIN_SPACING_TOLERANCES": 10.0,
    "MAX_MASK_PIXELS": 4096 * 4096,
    "MAX_MASK_CONTOUR_CELLS": 100_000,
    "MAX_SVG_ELEMENTS": 100_000,
    "MAX_SVG_SEGMENTS": 200_000,
    "MAX_RECORD_BYTES": 16 * 1024 * 1024,
    "MESH_MAX_RECORD_BYTES": 52_248_576,
    "GRASP_MAX_FILE_BYTES": 16 * 1024 * 1024,
    "GRASP_MAX_GRASP_CONTACTS": 200,
    "GRASP_MAX_CONTACTS": 200_000,
    "GRASP_MAX_MU": 1e12,
    "GRASP_MAX_PYRAMID_EDGES": 64,
    "COMPARE_MAX_RANDOM": 10_000,
    "COMPARE_MAX_DRAWS": 1_000_000,
    "MESH_MAX_BYTES": 64 * 1024 * 1024,
    "MESH_MAX_FACES": 400_000,
    "MESH_MAX_VERTICES": 400_000,
    "MESH_MAX_GRASPS": 50_000,
    "UNIT_NORMAL_TOL": 1e-6,
    # docs/guide/performance.md
    "KERNEL_INTERPRET_WORK": 30_000,
    # docs/guide/planar.md, SVG outlines: curves flattened within 1e-4 of the diagonal
    "SVG_RELATIVE_TOLERANCE": 1e-4,
}


def check_documented(tally: Any) -> None:
    """Each constant of :data:`DOCUMENTED` has the value its document states."""
    off = [f"{k} = {getattr(config, k, None)!r}, documented {v!r}" for k, v in DOCUMENTED.items() if getattr(config, k, None) != v]  # fmt: skip
    tally.check("interface:documented-values", GROUP, not off, f"{len(DOCUMENTED)} constants" + (f"; {len(off)} differ from their documents, first {off[0]}" if off else ", each as documented"))  # fmt: skip


def check_registry(tally: Any) -> None:
    """What ``dualgrasp methods`` says of each oracle agrees with what it declares: an
    oracle solved by Clarabel directly says "directly", one through cvxpy says "through
    cvxpy", one with no solver names neither."""
    wrong = []
    for o in ORACLES:
        text = o.description
        says = "direct" if "directly" in text else ("cvxpy" if "through cvxpy" in text else None)
        if says != o.backend:
            wrong.append(f"{o.name} ({o.backend or 'no solver'}): {text!r}")
    tally.check("interface:registry:backend-described", GROUP, not wrong and len(ORACLES) > 10, f"{len(ORACLES)} oracles" + (f"; {len(wrong)} described against their backend, first {wrong[0]}" if wrong else ", each described with its backend"))  # fmt: skip


#: The public dataclasses that are working state, not results, and why they may change.
MUTABLE: dict[str, str] = {
    "dualgrasp.diagnosis.patterns.Candidate": "a pattern's prediction, scored in place by the search that ranks the candidates",  # fmt: skip
}


def check_frozen(tally: Any) -> None:
    """Every dataclass of the package with a public name is frozen, but :data:`MUTABLE`."""
    import dataclasses
    import importlib
    import pkgutil

    import dualgrasp

    loose, frozen = [], 0
    for info in pkgutil.walk_packages(dualgrasp.__path__, "dualgrasp."):
        if info.name.endswith("__main__") or info.name.startswith(("dualgrasp.cli", "dualgrasp.verify")):  # fmt: skip
            continue  # __main__ runs the command line; the CLI and verify hand out no results
        try:
            mod = importlib.import_module(info.name)
        except ImportError:  # an optional dependency (trimesh, numba) missing
            continue
        for name, obj in vars(mod).items():  # public by name, listed in __all__ or not
            if not name.startswith("_") and isinstance(obj, type) and dataclasses.is_dataclass(obj) and obj.__module__ == mod.__name__:  # fmt: skip
                qual = f"{mod.__name__}.{name}"
                if obj.__dataclass_params__.frozen:  # type: ignore[attr-defined]
                    frozen += 1
                elif qual not in MUTABLE:
                    loose.append(qual)
    tally.check("interface:frozen-results", GROUP, not loose and frozen > 50, f"{frozen} public dataclasses frozen, {len(MUTABLE)} working states apart" + (f"; not frozen: {', '.join(loose[:5])}" if loose else ""))  # fmt: skip


def check_interface(tally: Any) -> None:
    """Every check of this module."""
    check_frozen(tally)
    check_refusals(tally)
    check_crossing_pairs(tally)
    check_comb(tally)
    check_registry(tally)
    check_documented(tally)
    check_helpers(tally)
    check_array_helpers(tally)
    check_builtins(tally)
    check_figures(tally)
