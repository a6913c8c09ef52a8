"""A kernel gives the same values interpreted and compiled, bit for bit (dualgrasp._jit).

A kernel runs as plain Python until its budget of elements is spent, then compiled (a small
job never imports numba). Both ways must agree on every bit of every output: this file runs
a corpus of jobs (every built-in shape, convex and not, pairs at corners and degenerate,
NaN normals, the paper's GSI curve, a mask outline, segment predicates at ties), records
each call of a kernel on arrays, and replays it interpreted and compiled, comparing every
array afterwards (outputs and arguments) and the return value.
"""

from __future__ import annotations

import copy
import importlib
import importlib.util
import pkgutil
import subprocess
import sys
import warnings
from collections import defaultdict
from typing import Any

import numpy as np
import pytest

import dualgrasp
from dualgrasp import _jit
from dualgrasp.config import KERNEL_INTERPRET_WORK

#: Calls kept per kernel: the first ones and then every 7th (the corpus makes thousands).
KEEP_FIRST, KEEP_EVERY, KEEP_MAX = 12, 7, 60


def same(a: Any, b: Any) -> bool:
    """Equal bit for bit: arrays by their bytes (NaN payloads, the sign of zero), else ==."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    return np.asarray(a).tobytes() == np.asarray(b).tobytes()


def all_kernels() -> dict[str, _jit._Kernel]:
    """Every kernel of the package, by ``module.name``."""
    found = {}
    for info in pkgutil.walk_packages(dualgrasp.__path__, "dualgrasp."):
        if info.name.startswith(("dualgrasp.cli", "dualgrasp.testing", "dualgrasp.__main__")):
            continue
        try:
            with warnings.catch_warnings():  # the deprecated names of moved modules
                warnings.simplefilter("ignore", DeprecationWarning)
                module = importlib.import_module(info.name)
        except ImportError:  # an optional extra (trimesh, dask) not installed
            continue
        for name, value in vars(module).items():
            if isinstance(value, _jit._Kernel) and value.py_func.__module__ == info.name:
                found[f"{info.name}.{name}"] = value
    return found


def corpus() -> None:
    """Small jobs over every kernel family (each far below the budget, so interpreted)."""
    from dualgrasp.closure.closed_form import closed_form, mode_margins, nguyen_margins
    from dualgrasp.closure.fused import closes_xy
    from dualgrasp.dual import construction as dual
    from dualgrasp.dual.gsi import gsi_curve
    from dualgrasp.geometry import contacts, shapes
    from dualgrasp.geometry.segments import segments_intersect
    from dualgrasp.io.mask import mask_to_shape

    rng = np.random.default_rng(7)
    for name in shapes.builtin_names():
        shape = shapes.builtin(name)
        c = contacts.sample(shape, 24)
        i, j = contacts.all_pairs(len(c))
        p1, n1, p2, n2 = c.gather(i, j)
        corners = {"corner_base": c.corner[i], "corner_other": c.corner[j]}
        for deg in (0.0, 20.0, 45.0, 89.0):
            th = np.radians(deg)
            dual.dual_verdicts(p1, n1, p2, n2, th, **corners)
            dual.dual_projective_verdicts(p1, n1, p2, n2, th, **corners)
            if deg in (20.0, 89.0):  # the detail (points and segments for plots)
                dual.dual_test(p1, n1, p2, n2, th, **corners)
                dual.dual_test(p1, n1, p2, n2, th, strict=True, detail=False, **corners)
                dual.dual_projective(p1, n1, p2, n2, th, **corners)
                # The paper's steps one by one (the public array wrappers of the test's kernels).
                P, nP = dual.place(p1, n1, p2, n2)
                dual.solve_translation(P, nP, th)
                dual.cone_segment(P, nP, th)
            nguyen_margins(p1, n1, p2, n2, th)
        if name in ("paper-quadrangle", "star", "blob", "disk"):  # the pipeline users run
            dualgrasp.crosscheck(
                shape, 30.0, samples=16, methods="dual,dual_projective,closed_form"
            )
    # Corners, ties and NaN: coincident points, parallel normals, a NaN normal.
    p = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    n = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [np.nan, 0.0], [-1.0, 0.0]])
    a, b = np.triu_indices(len(p), 1)
    corner = ~np.isfinite(n).all(axis=1)  # the NaN normal's contact is on a corner
    kw = {"corner_base": corner[a], "corner_other": corner[b]}
    for th in (0.0, 0.3, np.pi / 4):
        dual.dual_verdicts(p[a], n[a], p[b], n[b], th, **kw)  # NaN at a corner: its status
        dual.dual_test(p[a], n[a], p[b], n[b], th, **kw)
        ok = np.isfinite(n[a]).all(1) & np.isfinite(n[b]).all(1)  # nguyen_margins refuses NaN
        nguyen_margins(p[a][ok], n[a][ok], p[b][ok], n[b][ok], th)
    # The closed form's rules: the mode of its margins, its verdicts, and the sign test of
    # closes_xy (pairs exactly on a cone's edge, chords (1, 1), (2, 1), (1, 2) for mu = 1, 1/2,
    # 2: ties, which go to the margin).
    sq = shapes.builtin("square")
    c = contacts.sample(sq, 24)
    p1, n1, p2, n2 = c.gather(*contacts.all_pairs(24))
    nguyen_margins(p1, n1, p2, n2, 0.5).mode_margin("any")
    closed_form(p1, n1, p2, n2, 0.5, sq.centroid, sq.radius, epsilon=False)
    mode_margins(0.5, np.array([0.1, 0.5]), np.array([3.0, 2.0]), "any")
    z, one = np.zeros(3), np.ones(3)
    closes_xy(z, z, one, z, np.array([1.0, 2.0, 1.0]), np.array([1.0, 1.0, 2.0]), -one, z, np.arctan([1.0, 0.5, 2.0]))  # fmt: skip
    gsi_curve(shapes.builtin("paper-quadrangle"), np.radians(30.0), samples=40)
    gsi_curve(shapes.builtin("star"), np.radians(15.0), samples=40)
    yy, xx = np.mgrid[:48, :48]
    mask_to_shape(((xx - 23.3) ** 2 / 1.7 + (yy - 24.1) ** 2 < 150.0), outline="polygon")
    grid = rng.integers(-2, 3, size=(400, 8)).astype(float)  # collinear and touching segments
    # Collinear in floating point (overlapping, touching, apart) on random lines: the
    # projections onto the common line use hypot.
    t = rng.permuted(rng.uniform(-3, 3, size=(400, 4)), axis=1)  # overlapping or apart
    origin, d = rng.standard_normal((400, 1, 2)), rng.standard_normal((400, 1, 2))
    line = (origin + t[:, :, None] * d).reshape(400, 8)
    for pts in (grid, line, rng.standard_normal((400, 8))):
        segments_intersect(pts[:, 0:2], pts[:, 2:4], pts[:, 4:6], pts[:, 6:8])
    shapes.polygon(np.array([[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2.0]]), name="notch")
    if importlib.util.find_spec("trimesh") is not None:  # the mesh extra: the traced sections
        from dualgrasp.mesh import walk as _walk
        from dualgrasp.mesh.analysis import grasp_geometry
        from dualgrasp.mesh.jaw import JawGrasps
        from dualgrasp.mesh.load import load_mesh
        from dualgrasp.mesh.walk import edge_topology, section_loops

        a = rng.normal(size=(4, 3))
        box = load_mesh("box")
        grasp_geometry(box, JawGrasps.build(np.zeros((4, 3)), a, np.cross(a, rng.normal(size=(4, 3)))))  # fmt: skip
        section_loops(edge_topology(box), np.zeros(3), np.eye(3))  # one grasp's loops alone
        # A "C" turned by 45 degrees: its arms' boxes overlap, and they are no neighbours
        # (the gap test between segments).
        c_shape = np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4], [0, 4.0]])
        turn = np.array([[1.0, -1.0], [1.0, 1.0]]) / np.sqrt(2.0)
        _walk._plain_loop(np.ascontiguousarray(c_shape @ turn.T), 8, 1e-9, 10**6)


@pytest.fixture(scope="module")
def recorded() -> tuple[dict[str, list[tuple[_jit._Kernel, tuple[Any, ...]]]], set[str]]:
    """The kept calls on arrays by kernel, and every kernel called (scalar helpers included):
    the corpus runs interpreted throughout, so a helper's calls pass here too."""
    calls: dict[str, list[tuple[_jit._Kernel, tuple[Any, ...]]]] = defaultdict(list)
    seen: dict[str, int] = defaultdict(int)

    def record(self: _jit._Kernel, *args: Any) -> Any:
        key = repr(self)
        seen[key] += 1
        if any(isinstance(x, np.ndarray) for x in args):
            k = seen[key]
            if (k <= KEEP_FIRST or k % KEEP_EVERY == 0) and len(calls[key]) < KEEP_MAX:
                calls[key].append((self, copy.deepcopy(args)))
        with np.errstate(all="ignore"):  # the kernels' error model, as _Kernel.__call__
            return self.py_func(*args)

    mp = pytest.MonkeyPatch()
    mp.setattr(_jit._Kernel, "__call__", record)
    try:
        corpus()
    finally:
        mp.undo()
    return calls, set(seen)


@pytest.mark.slow  # the corpus compiles every kernel (20 s): out of the 5-minute tier
def test_the_corpus_reaches_every_kernel(recorded: tuple[dict[str, list[Any]], set[str]]) -> None:
    calls, seen = recorded
    missing = sorted(repr(k) for k in all_kernels().values() if repr(k) not in seen)
    assert not missing, f"no call of {missing} in the corpus"
    assert calls, "no call on arrays to replay"


@pytest.mark.slow  # the corpus compiles every kernel (20 s): out of the 5-minute tier
def test_every_recorded_call_is_the_same_interpreted_and_compiled(recorded: tuple[dict[str, list[Any]], set[str]]) -> None:  # fmt: skip
    differ = []
    for key, calls in recorded[0].items():
        for kern, args in calls:
            a_py, a_jit = copy.deepcopy(args), copy.deepcopy(args)
            with np.errstate(all="ignore"):
                r_py = kern.py_func(*a_py)
            r_jit = kern.compiled()(*a_jit)
            if not same(r_py, r_jit) or not all(
                same(x, y) for x, y in zip(a_py, a_jit, strict=True)
            ):
                differ.append(key)
                break
    assert not differ, f"interpreted and compiled differ in {differ}"


def test_a_kernel_is_interpreted_within_its_budget_and_compiled_past_it() -> None:
    @_jit.kernel
    def twice(x, out):
        for k in range(len(x)):
            out[k] = 2.0 * x[k]

    small = np.arange(10.0)
    twice(small, np.empty(10))
    assert twice._compiled is None  # within the budget: numba was not needed
    big = np.arange(float(KERNEL_INTERPRET_WORK))
    out = np.empty_like(big)
    twice(big, out)  # past it (20 + 2 * budget elements)
    assert twice._compiled is not None
    assert out[-1] == 2.0 * (KERNEL_INTERPRET_WORK - 1)


def test_division_by_zero_interpreted_is_inf_and_nan_silently_as_compiled() -> None:
    @_jit.kernel
    def ratio(x, y, out):
        for k in range(len(x)):
            out[k] = x[k] / y[k]

    x, y = np.array([1.0, -1.0, 0.0]), np.zeros(3)
    out = np.empty(3)
    with np.errstate(all="raise"):  # the kernel's own error model, whatever the caller's
        ratio(x, y, out)
    assert out[0] == np.inf and out[1] == -np.inf and np.isnan(out[2])


@_jit.kernel
def _pick(x, k):
    return x[k]


@_jit.kernel
def _inverse(v):
    return 1.0 / v


@_jit.kernel
def _inverses(x, out):
    for k in range(len(x)):
        out[k] = _inverse(_pick(x, k))


def test_an_interpreted_kernel_calls_its_kernels_interpreted_even_once_they_are_compiled() -> None:
    # A callee given an array (`_pick`) that is compiled already would hand the interpreted
    # loop Python floats, and the next helper's 1.0 / 0.0 would raise ZeroDivisionError.
    _pick.compiled()
    out = np.empty(2)
    _inverses(np.array([0.0, -0.0]), out)
    assert _inverses._compiled is None
    assert out.tolist() == [np.inf, -np.inf]


def test_frictionless_pairs_after_the_steps_are_compiled_are_undecided_not_a_crash() -> None:
    # Found by `verify`'s zero-friction check after other checks had compiled the dual
    # test's front step: theta = 0 on the L-shape puts P on the y-axis with m . X = 0.
    from dualgrasp import crosscheck
    from dualgrasp.dual import steps

    steps._front1.compiled()
    cc = crosscheck("L-shape", 0.0, samples=12, methods="dual,dual_projective", epsilon=False)
    assert cc.pairs == 132 and cc.causes()["degenerate"] == 132
    assert all(set(v.verdict.tolist()) == {-1} for v in cc.methods.values())


def test_the_paper_example_imports_no_numba() -> None:
    # The whole `gsi` command on the paper's example stays within every kernel's budget.
    code = (
        "import sys\n"
        "from dualgrasp.cli import main\n"
        "try:\n    main(['gsi', 'paper-quadrangle', '--angle', '30'])\n"
        "except SystemExit as e:\n    assert not e.code, e.code\n"
        "assert 'numba' not in sys.modules, 'numba was imported'\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "OGP  s = 7.6200   GSI = 0.1354" in done.stdout
