"""``dualgrasp bench``: the throughput of every hot path, measured in one run.

:func:`run_bench` measures, on this machine and in this process:

- pairs/s of the vectorised methods over all ordered pairs of N contacts of the paper's
  quadrangle, as the cross-checker runs them (in slices on the machine's cores):
  ``dual`` (the literal dual test) and ``closed_form`` (the two-sided Nguyen test with its
  margins and t*), and as extras the projective dual test, the closed form with the
  epsilon-metric, the GSI map, and one-call one-thread figures over the whole array;
- pairs/s of the LP and SOCP programs with Clarabel called directly (``lp``, ``socp``: one
  thread, so one core) and through cvxpy (``lp_cvxpy``, ``socp_cvxpy``, after the one-off
  compilation);
- a plain numpy baseline on the same pairs (``benchmarks/baseline.py``: the two-sided Nguyen
  margin as one array expression, one arccos per pair) and every vectorised path as a ratio
  to it, on all pairs
  and on as many random pairs (issue 19), with the pairs where their verdicts differ;
- the bytes per pair a cross-check keeps;
- the throughput ratios ``dual/closed_form``, ``lp/lp_cvxpy`` and ``socp/socp_cvxpy``;
- audit shapes/s with 1 and 2 Dask worker processes (one angle, so tasks = shapes; the
  cluster's start-up is timed apart);
- section ``grasps`` (issue 16): grasps/s of every n-contact oracle at n = 2, 3, 4 in 2-D and
  3-D, direct Clarabel beside cvxpy in the same run and their ratios
  (:func:`dualgrasp.bench.grasps.bench_grasps`);
- section ``meshes`` (issue 17): grasps sampled and analysed per second on one core, all
  three analyses (:func:`dualgrasp.mesh.bench.mesh_throughput`);
- section ``startup`` (issue 25): whole-process seconds and peak memory of small commands
  (``dualgrasp --help``; ``dualgrasp gsi paper-quadrangle --angle 30`` warm, and cold: a
  fresh kernel cache, as on the first run after an install), each a fresh interpreter, the
  bare interpreter's start beside them (:func:`startup_times`);
- the goals of issue 7 (>= 10^7 pairs/s for the vectorised paths), of issue 19 (>= 50,000
  pairs/s for the direct solver on one core, <= 16 bytes a pair) and the ratios to the
  baseline of issues 25 and 31 (closed form >= 3.0 and dual >= 1.3 times it on all pairs,
  2.5 and 1.2 on random pairs), each with the measured value and whether it is met.

Every figure is the best of a few repeats (wall time, ``time.perf_counter``; five for the
vectorised paths, the baseline and the direct solvers, three for the rest).
"""

from __future__ import annotations

import json
import logging
import math
import os
import platform
import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "BenchResult",
    "GOALS",
    "MEMORY_GOAL",
    "RATIO_GOALS",
    "SECTIONS",
    "STARTUP_COMMANDS",
    "STARTUP_GOALS",
    "machine_info",
    "run_bench",
    "startup_times",
]

log = logging.getLogger(__name__)

#: Issue 7's goals, raised for the solvers by issue 19 (50,000 pairs/s on one core, from
#: 30,000): name in ``pairs_per_s`` (or ``extra_pairs_per_s``) -> pairs/s.
GOALS: dict[str, float] = {
    "dual": 1e7,
    "closed_form": 1e7,
    "gsi_map": 1e7,
    "lp": 5e4,
    "socp": 5e4,
}

#: Throughput ratios to the plain numpy baseline, on the same pairs: issue 25's on all
#: pairs, issue 31's on random pairs (issue 19's were 1.0 and 0.5). They were set against a
#: baseline of two arctan2 per pair on row-major pairs; the baseline is now one arccos per
#: pair on column-major pairs (faster), and the goals are held against it unchanged.
RATIO_GOALS: dict[str, float] = {
    "closed_form/baseline": 3.0,
    "closed_form/baseline@random": 2.5,
    "dual/baseline": 1.3,
    "dual/baseline@random": 1.2,
}
#: Issue 19's goal: bytes a cross-check of two methods keeps per pair (at most).
MEMORY_GOAL = 16.0
#: The keys of ``pairs_per_s``.
PAIRS_KEYS = ("dual", "closed_form", "baseline", "lp", "socp", "lp_cvxpy", "socp_cvxpy")

ProgressFn = Callable[[str, int, int], None]

#: Sections a run may skip (``dualgrasp bench --skip``); the vectorised paths, the memory and
#: the solvers always run (every ratio needs them).
SECTIONS = ("audit", "grasps", "meshes", "startup")

#: Issue 25's start-up goals: whole-process seconds (best of the repeats) and the ``gsi``
#: command's peak resident memory, MB (at most each).
STARTUP_GOALS: dict[str, float] = {
    "help_s": 0.3,
    "gsi_warm_s": 0.6,
    "gsi_cold_s": 1.5,
    "gsi_peak_mb": 100.0,
}
#: The commands timed by section ``startup`` (arguments of ``python -m dualgrasp``).
STARTUP_COMMANDS: dict[str, tuple[str, ...]] = {
    "help": ("--help",),
    "gsi": ("gsi", "paper-quadrangle", "--angle", "30"),
}


@dataclass(frozen=True)
class BenchResult:
    """Figures of one benchmark run.

    Attributes
    ----------
    pairs_per_s : dict
        ``dual``, ``closed_form``, ``lp``, ``socp``, ``lp_cvxpy``, ``socp_cvxpy``.
    ratios : dict
        Throughput ratios ``dual/closed_form``, ``lp/lp_cvxpy``, ``socp/socp_cvxpy``, each
        vectorised path to the baseline (``*/baseline``, ``*/baseline@random``) and the closed
        form and dual to the earlier baseline (``*/baseline_arctan2``).
    audit_shapes_per_s : dict
        ``{"1": v, "2": v}``: shapes/s of an audit with that many worker processes.
    extra_pairs_per_s : dict
        ``dual_projective``, ``closed_form_with_epsilon``, ``gsi_map``, ``*_random`` (the
        random pairs, ``baseline_random`` among them), ``baseline_arctan2`` (the earlier
        baseline, two arctan2 a pair, on all pairs), ``dual_one_call``,
        ``nguyen_margins_one_call``, ``gsi_pairs_one_call``, ``lp_2threads``, ``socp_2threads``.
    goals : dict
        Per goal: ``goal``, ``measured``, ``met``.
    machine : dict
        Cores, CPU model, Python and library versions.
    config : dict
        The sizes measured.
    cluster_start_s : dict
        Seconds to start each LocalCluster (not in the shapes/s).
    seconds : float
        Wall time of the whole benchmark.
    memory_bytes_per_pair : dict
        Bytes a cross-check keeps per pair (:meth:`CrossCheck.nbytes`), by the methods run.
    checks : dict
        ``baseline_verdict_mismatches`` (and ``..._random``): pairs on which the baseline's
        sign and the closed form's verdict differ (the baseline's angle is an arccos, the
        closed form's an arctan2: only pairs a few ulps from a cone's edge may differ).
    grasps : dict
        Section ``grasps``: ``rows`` (method, dim, n, contact, grasps, seconds, grasps_per_s),
        ``ratios`` (direct / cvxpy per family, dim and n) and the sizes (``config``); empty
        when skipped.
    meshes : dict
        Section ``meshes``: :func:`dualgrasp.mesh.bench.mesh_throughput`'s dict; empty when
        skipped.
    startup : dict
        Section ``startup``: :func:`startup_times`'s dict; empty when skipped.
    skipped : list of str
        The sections not run.
    """

    pairs_per_s: dict[str, float]
    ratios: dict[str, float]
    audit_shapes_per_s: dict[str, float]
    extra_pairs_per_s: dict[str, float] = field(default_factory=dict)
    goals: dict[str, dict[str, Any]] = field(default_factory=dict)
    machine: dict[str, Any] = field(default_factory=dict)
    config: dict[str, Any] = field(default_factory=dict)
    cluster_start_s: dict[str, float] = field(default_factory=dict)
    seconds: float = 0.0
    memory_bytes_per_pair: dict[str, float] = field(default_factory=dict)
    checks: dict[str, Any] = field(default_factory=dict)
    grasps: dict[str, Any] = field(default_factory=dict)
    meshes: dict[str, Any] = field(default_factory=dict)
    startup: dict[str, Any] = field(default_factory=dict)
    skipped: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """Plain values for JSON."""
        return asdict(self)


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith(("model name", "hardware", "cpu model")):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_info() -> dict[str, Any]:
    """Cores, CPU model, OS, Python and library versions of this machine.

    Examples
    --------
    >>> sorted(machine_info())[:3]
    ['affinity_cores', 'clarabel', 'cores']
    >>> machine_info()["cores"] >= 1
    True
    """
    import clarabel
    import scipy

    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        affinity = os.cpu_count() or 1
    try:
        import distributed

        dist = distributed.__version__
    except ImportError:  # pragma: no cover - a dependency
        dist = None
    try:
        load = round(os.getloadavg()[0], 2)  # other work on the machine skews every figure
    except (AttributeError, OSError):  # not on Unix
        load = None
    return {
        "cores": os.cpu_count(),
        "load_average_1min": load,
        "affinity_cores": affinity,
        "cpu": _cpu_model(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "clarabel": getattr(clarabel, "__version__", "?"),
        "distributed": dist,
    }


def _best(repeats: int, fn: Callable[[], Any]) -> float:
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def _bench_shapes(folder: Path, count: int) -> list[str]:
    """``count`` shape files: built-in shapes' outlines and seeded random polygons."""
    rng = np.random.default_rng(7)
    names = []
    for k in range(count):
        m = int(rng.integers(5, 12))
        ang = np.sort(rng.uniform(0, 2 * np.pi, m))
        rad = rng.uniform(0.6, 1.4, m) if k % 2 else np.full(m, 1.0)  # convex and not
        pts = np.stack([rad * np.cos(ang), rad * np.sin(ang)], 1)
        path = folder / f"shape{k:03d}.json"
        path.write_text(json.dumps({"name": path.stem, "kind": "polygon", "vertices": pts.tolist()}))  # fmt: skip
        names.append(str(path))
    return names


def run_bench(
    *, quick: bool = False, progress: ProgressFn | None = None, skip: tuple[str, ...] = ()
) -> BenchResult:
    """Measure every figure (under a minute; ``quick``: a few seconds, for tests).

    Parameters
    ----------
    quick : bool
        Small sizes and one repeat: the keys and the code paths, not stable figures.
    progress : callable(step, done, total), optional
        Called before each step (``step`` is its name).
    skip : tuple of str
        Sections of `SECTIONS` not to run (their fields stay empty).

    Examples
    --------
    >>> run_bench(skip=("plots",))
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: unknown bench section 'plots' (choose from audit, grasps, meshes, startup)
    """
    from dualgrasp.errors import InputError
    from dualgrasp.geometry import shapes

    for name in skip:
        if name not in SECTIONS:
            raise InputError(f"unknown bench section {name!r} (choose from {', '.join(SECTIONS)})")
    t_all = time.perf_counter()
    machine = machine_info()  # before the benchmark adds its own load
    cfg = _bench_config(quick)
    steps = ["vectorised", "memory", "direct", "cvxpy"]
    steps += [] if "audit" in skip else ["audit 1 worker", "audit 2 workers"]
    steps += [name for name in ("grasps", "meshes", "startup") if name not in skip]
    step = _step_reporter(steps, progress)

    theta = math.radians(cfg["half_angle_deg"])
    shape = shapes.builtin(cfg["shape"])
    rate: dict[str, float] = {}
    extra: dict[str, float] = {}
    checks: dict[str, Any] = {}

    step("vectorised")
    n = cfg["vector_samples"]
    m = n * (n - 1)
    center, rho = shape.centroid, shape.radius
    _vector_rates(shape, n, theta, cfg["vector_repeats"], rate, extra, checks)

    step("memory")
    memory = _memory(shape, theta)

    step("direct")
    sp = _solver_pairs(shape, cfg["solver_pairs"])
    # As many tries as the vectorised paths: a shared machine's quiet moments come and go,
    # and each try is short (about 0.4 s).
    _solver_rates(sp, theta, center, rho, cfg["vector_repeats"], rate, extra)

    step("cvxpy")
    _cvxpy_rates(sp, cfg["cvxpy_pairs"], theta, center, rho, rate)

    audit_rate, starts = ({}, {}) if "audit" in skip else _audit_rates(cfg, step)
    grasps: dict[str, Any] = {}
    if "grasps" not in skip:
        step("grasps")
        grasps = _grasp_rates(cfg)
    meshes: dict[str, Any] = {}
    if "meshes" not in skip:
        step("meshes")
        meshes = _mesh_rates(cfg)
    startup: dict[str, Any] = {}
    if "startup" not in skip:
        step("startup")
        startup = startup_times(cfg["startup_repeats"])
    if progress is not None:
        progress("done", len(steps), len(steps))
    cfg.update({"vector_pairs": m, "solver_pairs": len(sp[0])})
    ratios = _ratios(rate, extra)
    return BenchResult(
        pairs_per_s={key: rate[key] for key in PAIRS_KEYS if key in rate},
        ratios=ratios,
        audit_shapes_per_s=audit_rate,
        extra_pairs_per_s=extra,
        goals=_goals(rate, extra, ratios, memory, startup),
        machine=machine,
        config=cfg,
        cluster_start_s=starts,
        seconds=time.perf_counter() - t_all,
        memory_bytes_per_pair=memory,
        checks=checks,
        grasps=grasps,
        meshes=meshes,
        startup=startup,
        skipped=[name for name in SECTIONS if name in skip],
    )


def _bench_config(quick: bool) -> dict[str, Any]:
    """The sizes measured (``quick``: small ones, one repeat)."""
    return {
        "quick": quick,
        "vector_samples": 300 if quick else 1000,
        "solver_pairs": 1000 if quick else 20000,
        "cvxpy_pairs": 40 if quick else 400,
        "audit_shapes": 4 if quick else 16,
        "audit_samples": 30 if quick else 100,
        "audit_methods": "dual,closed_form,lp"
        if quick
        else "dual,dual_projective,closed_form,lp,socp",  # fmt: skip
        "repeats": 1 if quick else 3,
        "vector_repeats": 1 if quick else 5,
        "half_angle_deg": 30.0,
        "shape": "paper-quadrangle",
        # Section grasps: grasps per oracle and (n, d); cvxpy and qhull get slow_count.
        "grasp_count": 100 if quick else 2000,
        "grasp_slow_count": 10 if quick else 200,
        "grasp_ns": (2, 3) if quick else (2, 3, 4),
        # Section meshes: grasps per object and the objects.
        "mesh_grasps": 20 if quick else 200,
        "mesh_objects": ("box",) if quick else ("box", "cylinder", "sphere"),
        # Section startup: fresh processes per command and state.
        "startup_repeats": 1 if quick else 5,
    }


def _grasp_rates(cfg: dict[str, Any]) -> dict[str, Any]:
    """Section ``grasps`` (issue 16): grasps/s of each n-contact oracle, direct beside cvxpy."""
    from dualgrasp.bench.grasps import bench_grasps, speed_ratios

    rows = bench_grasps(ns=cfg["grasp_ns"], count=cfg["grasp_count"], slow_count=cfg["grasp_slow_count"])  # fmt: skip
    return {
        "config": {
            "ns": list(cfg["grasp_ns"]),
            "dims": [2, 3],
            "count": cfg["grasp_count"],
            "slow_count": cfg["grasp_slow_count"],
        },  # fmt: skip
        "rows": rows,
        "ratios": speed_ratios(rows),
    }


def _mesh_rates(cfg: dict[str, Any]) -> dict[str, Any]:
    """Section ``meshes`` (issue 17): grasps sampled and analysed per second on one core."""
    from dualgrasp.mesh.bench import mesh_throughput

    return mesh_throughput(cfg["mesh_objects"], grasps=cfg["mesh_grasps"])


def _step_reporter(steps: list[str], progress: ProgressFn | None) -> Callable[[str], None]:
    """``step(name)``: log the step and report it to ``progress`` with its number."""
    step_no = 0

    def step(name: str) -> None:
        nonlocal step_no
        log.info("bench: %s", name)
        if progress is not None:
            progress(name, step_no, len(steps))
        step_no += 1

    return step


#: One set of contact pairs as four arrays ``(p1, n1, p2, n2)``, each ``(M, 2)``.
_Pairs = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _head(sp: _Pairs, k: int) -> _Pairs:
    """The first ``k`` pairs of ``sp``."""
    p1, n1, p2, n2 = sp
    return p1[:k], n1[:k], p2[:k], n2[:k]


def _solver_pairs(shape: Any, pairs: int) -> _Pairs:
    """``(p1, n1, p2, n2)`` of the first ``pairs`` unordered pairs of enough contacts."""
    from dualgrasp.geometry import contacts

    ns = int(math.ceil((1 + math.sqrt(1 + 8 * pairs)) / 2))
    cs = contacts.sample(shape, ns)
    a, b = np.triu_indices(ns, 1)
    a, b = a[:pairs], b[:pairs]
    return cs.gather(a, b)


def _solver_rates(sp: _Pairs, theta: float, center: Any, rho: float, reps: int, rate: dict[str, float], extra: dict[str, float]) -> None:  # fmt: skip
    """Pairs/s of the LP and SOCP with Clarabel called directly, on one and two threads."""
    from dualgrasp import closure

    k = len(sp[0])
    closure.solve_pairs("lp", *_head(sp, 200), theta, center, rho, workers=1)  # warm-up
    for kind in ("lp", "socp"):
        rate[kind] = k / _best(reps, partial(closure.solve_pairs, kind, *sp, theta, center, rho, workers=1))  # fmt: skip
        extra[f"{kind}_2threads"] = k / _best(1, partial(closure.solve_pairs, kind, *sp, theta, center, rho, workers=2))  # fmt: skip


def _cvxpy_rates(sp: _Pairs, kc: int, theta: float, center: Any, rho: float, rate: dict[str, float]) -> None:  # fmt: skip
    """Pairs/s of the LP and SOCP through cvxpy on the first ``kc`` pairs, after compiling."""
    from dualgrasp import closure

    spc = _head(sp, kc)
    for kind in ("lp", "socp"):
        closure.solve_pairs(kind, *_head(sp, 10), theta, center, rho, backend="cvxpy")  # compile  # fmt: skip
        rate[f"{kind}_cvxpy"] = kc / _best(1, partial(closure.solve_pairs, kind, *spc, theta, center, rho, backend="cvxpy"))  # fmt: skip


def _audit_rates(
    cfg: dict[str, Any], step: Callable[[str], None]
) -> tuple[dict[str, float], dict[str, float]]:
    """Audit shapes/s and cluster start-up seconds with 1 and 2 workers, by worker count."""
    audit_rate: dict[str, float] = {}
    starts: dict[str, float] = {}
    with tempfile.TemporaryDirectory(prefix="dualgrasp-bench-") as tmp:
        folder = Path(tmp) / "shapes"
        folder.mkdir()
        files = _bench_shapes(folder, cfg["audit_shapes"])
        for workers in (1, 2):
            step(f"audit {workers} worker{'s' if workers > 1 else ''}")
            audit_rate[str(workers)], starts[str(workers)] = _audit_rate(files, Path(tmp) / f"out{workers}", workers, cfg)  # fmt: skip
    return audit_rate, starts


def _ratios(rate: dict[str, float], extra: dict[str, float]) -> dict[str, float]:
    """Throughput ratios: each vectorised path to the baseline on the same pairs (all pairs,
    and ``@random`` for the random pairs), dual to closed form, direct Clarabel to cvxpy."""
    out = {
        "dual/closed_form": rate["dual"] / rate["closed_form"],
        "lp/lp_cvxpy": rate["lp"] / rate["lp_cvxpy"],
        "socp/socp_cvxpy": rate["socp"] / rate["socp_cvxpy"],
    }
    everything = {**rate, **extra}
    if "baseline" in rate:
        for name in ("closed_form", "dual", "dual_projective", "gsi_map"):
            out[f"{name}/baseline"] = everything[name] / rate["baseline"]
        for name in ("closed_form", "dual", "dual_projective"):
            out[f"{name}/baseline@random"] = extra[f"{name}_random"] / extra["baseline_random"]
        if "baseline_arctan2" in extra:  # the yardstick issues 19 and 25 set their ratios on
            for name in ("closed_form", "dual"):
                out[f"{name}/baseline_arctan2"] = everything[name] / extra["baseline_arctan2"]
    return out


def _goals(rate: dict[str, float], extra: dict[str, float], ratios: dict[str, float], memory: dict[str, float], startup: dict[str, Any]) -> dict[str, dict[str, Any]]:  # fmt: skip
    goals = {}
    for name, goal in GOALS.items():
        value = rate.get(name, extra.get(name))
        goals[name] = {"goal": goal, "measured": value, "met": bool(value is not None and value >= goal)}  # fmt: skip
    for name, goal in RATIO_GOALS.items():
        value = ratios.get(name)
        goals[name] = {"goal": goal, "measured": value, "met": bool(value is not None and value >= goal)}  # fmt: skip
    mem = memory.get("dual,closed_form")
    goals["bytes_per_pair"] = {"goal": MEMORY_GOAL, "measured": mem, "at_most": True, "met": bool(mem is not None and mem <= MEMORY_GOAL)}  # fmt: skip
    for name, value in _startup_measured(startup).items():
        goal = STARTUP_GOALS[name]
        goals[f"startup_{name}"] = {"goal": goal, "measured": value, "at_most": True, "met": bool(value <= goal)}  # fmt: skip
    return goals


#: Run in the child before the command: its own peak resident memory (VmHWM of its address
#: space, not the parent's pages a fork copies into ru_maxrss) on stderr at exit (Linux).
_PEAK_PROBE = """
import atexit, sys
def _peak():
    try:
        with open("/proc/self/status") as f:
            kb = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
    except (OSError, StopIteration, ValueError):
        return
    sys.stderr.write(f"\\nDUALGRASP-PEAK-KB {kb}\\n")
atexit.register(_peak)
"""


def _startup_measured(startup: dict[str, Any]) -> dict[str, float]:
    """The values :data:`STARTUP_GOALS` judges, from :func:`startup_times`' dict (empty when
    the section was skipped)."""
    if not startup:
        return {}
    seconds, peak = startup["seconds"], startup["peak_mb"]
    return {
        "help_s": seconds["help"],
        "gsi_warm_s": seconds["gsi_warm"],
        "gsi_cold_s": seconds["gsi_cold"],
        "gsi_peak_mb": max(peak["gsi_warm"], peak["gsi_cold"]),
    }


def _one_process(args: list[str] | None, env: dict[str, str]) -> tuple[float, float]:
    """Wall seconds and peak resident MB of ``python -m dualgrasp ARGS`` (``python -c pass``
    when ``args`` is None), in a fresh process, to its end."""
    import subprocess
    import sys

    if args is None:
        code = _PEAK_PROBE
    else:
        code = _PEAK_PROBE + f"import runpy\nsys.argv = ['dualgrasp', *{args!r}]\nrunpy.run_module('dualgrasp', run_name='__main__', alter_sys=True)\n"  # fmt: skip
    t = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)  # fmt: skip
    seconds = time.perf_counter() - t
    err = done.stderr.decode(errors="replace")
    if done.returncode != 0:
        raise RuntimeError(f"bench: {' '.join(args or ['-c pass'])} exited {done.returncode}: {err[-300:]}")  # fmt: skip
    found = [line.split()[1] for line in err.splitlines() if line.startswith("DUALGRASP-PEAK-KB ")]
    return seconds, (int(found[-1]) / 1024.0 if found else math.nan)


def startup_times(repeats: int = 5) -> dict[str, Any]:
    """Whole-process seconds and peak MB of the small commands (issue 25), fresh each time.

    Each command of :data:`STARTUP_COMMANDS` runs ``repeats`` times as
    ``python -m dualgrasp ...`` in a fresh interpreter: ``warm`` with the kernel cache as it
    is, and ``gsi`` also ``cold``, with an empty kernel cache of its own (``NUMBA_CACHE_DIR``),
    as on the first run after ``pip install``. ``python -c pass`` gives the interpreter's own
    start on this machine, in the same run. The peak memory is the child's own high-water
    mark (``VmHWM``, Linux; NaN elsewhere): ``ru_maxrss`` of a forked child starts at the
    parent's size.

    Returns
    -------
    dict
        ``seconds`` (best) and ``median_seconds`` per ``interpreter``, ``help``, ``gsi_warm``,
        ``gsi_cold``; ``peak_mb`` per the same (NaN where the child could not say);
        ``commands``; ``repeats``.
    """
    import statistics

    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_DISABLE_JIT", "DUALGRASP_JIT")}
    runs: dict[str, list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory(prefix="dualgrasp-startup-") as tmp:
        for r in range(repeats):
            runs.setdefault("interpreter", []).append(_one_process(None, env))
            runs.setdefault("help", []).append(_one_process(list(STARTUP_COMMANDS["help"]), env))
            gsi = list(STARTUP_COMMANDS["gsi"])
            runs.setdefault("gsi_warm", []).append(_one_process(gsi, env))
            cold = dict(env, NUMBA_CACHE_DIR=os.path.join(tmp, f"cold-{r}"))
            runs.setdefault("gsi_cold", []).append(_one_process(gsi, cold))
    seconds = {k: min(t for t, _ in v) for k, v in runs.items()}
    peak = {k: max((m for _, m in v if m == m), default=math.nan) for k, v in runs.items()}
    return {
        "seconds": seconds,
        "median_seconds": {k: statistics.median(t for t, _ in v) for k, v in runs.items()},
        "peak_mb": peak,
        "commands": {k: " ".join(v) for k, v in STARTUP_COMMANDS.items()},
        "repeats": repeats,
    }


def _load_baseline() -> Any:
    """The module ``benchmarks/baseline.py`` (None outside a checkout)."""
    import importlib.util

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "baseline.py"
    if not path.is_file():
        log.warning("bench: %s not found (not a source checkout): no baseline ratios", path)
        return None
    spec = importlib.util.spec_from_file_location("dualgrasp_bench_baseline", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _random_pairs(m: int) -> _Pairs:
    """``m`` seeded random pairs, normals scattered about the chord (about half closure)."""
    rng = np.random.default_rng(11)
    p1, p2 = rng.uniform(-1, 1, (m, 2)), rng.uniform(-1, 1, (m, 2))
    phi = np.arctan2(p2[:, 1] - p1[:, 1], p2[:, 0] - p1[:, 0])
    a1, a2 = phi + rng.normal(0, 0.6, m), phi + np.pi + rng.normal(0, 0.6, m)
    n1, n2 = np.stack([np.cos(a1), np.sin(a1)], 1), np.stack([np.cos(a2), np.sin(a2)], 1)
    return p1, n1, p2, n2


#: The vectorised methods timed as the cross-checker runs them.
_VECTOR_METHODS = "dual,dual_projective,closed_form"


def _vector_rates(shape: Any, n: int, theta: float, reps: int, rate: dict[str, float], extra: dict[str, float], checks: dict[str, Any]) -> None:  # fmt: skip
    """Pairs/s of the vectorised paths and of the plain baseline, on the same pairs.

    Two sets of pairs: all ordered pairs of ``n`` contacts of ``shape`` (keys without a
    suffix) and as many seeded random pairs (suffix ``_random``, an explicit contact list).
    ``dual``, ``dual_projective`` and ``closed_form`` are timed as the cross-checker runs
    them (in slices on the cores, contacts gathered per slice, the closed form without
    epsilon); the baseline (``benchmarks/baseline.py``) gets the pairs gathered, untimed,
    and runs as one expression on one thread. Each repeat runs the baseline, the
    cross-check and the GSI map one after the other, so a load that comes and goes hits
    them alike; every figure is the best of the repeats. ``checks`` gets the pairs on which
    the baseline's sign and the closed form's verdict differ (near-ties only: arccos against
    arctan2).
    """
    from dualgrasp import closure
    from dualgrasp.compare.crosscheck import crosscheck
    from dualgrasp.dual import construction as dual
    from dualgrasp.dual import gsi
    from dualgrasp.geometry import contacts
    from dualgrasp.io.files import ContactPairs

    deg = math.degrees(theta)
    m = contacts.pair_count(n)
    module = _load_baseline()
    baseline = None if module is None else module.nguyen_margin_baseline
    arctan2 = None if module is None else module.nguyen_margin_arctan2
    c = contacts.sample(shape, n)
    i, j = contacts.all_pairs(n)
    sets = {"": (shape, c.gather(i, j)), "_random": (None, _random_pairs(m))}
    target: dict[str, Any] = {
        "": shape,
        "_random": ContactPairs.from_arrays(*sets["_random"][1], source="bench-random"),
    }
    best: dict[str, float] = {}

    def keep(key: str, sec: float) -> None:
        best[key] = min(best.get(key, math.inf), sec)

    # The baseline's pairs in column-major arrays (untimed): contiguous coordinate columns, as
    # a user who gathers for numpy would lay them out.
    plain = {k: tuple(np.asfortranarray(a) for a in arrays) for k, (_, arrays) in sets.items()}
    crosscheck(shape, deg, samples=40, methods=_VECTOR_METHODS)  # warm-up
    gsi.gsi_map(shape, deg, samples=50)  # warm-up: scipy imports
    for _ in range(reps):
        for suffix in sets:
            # As many tries for the baseline as for each path (a best of more tries would
            # favour it on a loaded machine), each just before the cross-check on its pairs.
            if baseline is not None:
                keep("baseline" + suffix, _best(1, partial(baseline, *plain[suffix], theta)))
                if not suffix:  # the yardstick of issues 19 and 25 (two arctan2 a pair)
                    assert arctan2 is not None  # from the same module as baseline
                    keep("baseline_arctan2", _best(1, lambda: arctan2(*plain[""], theta)))
            cc = crosscheck(target[suffix], deg, samples=n, methods=_VECTOR_METHODS, epsilon=False)  # fmt: skip
            for k, v in cc.seconds().items():
                keep(k + suffix, v)
        keep("gsi_map", _best(1, lambda: gsi.gsi_map(shape, deg, samples=n)))
        keep("closed_form_with_epsilon", crosscheck(shape, deg, samples=n, methods="closed_form").seconds()["closed_form"])  # fmt: skip
    rate["dual"] = m / best["dual"]
    rate["closed_form"] = m / best["closed_form"]
    if baseline is not None:
        rate["baseline"] = m / best["baseline"]
        extra["baseline_random"] = m / best["baseline_random"]
        extra["baseline_arctan2"] = m / best["baseline_arctan2"]
    for key in ("dual_projective", "gsi_map", "closed_form_with_epsilon", "dual_random", "dual_projective_random", "closed_form_random"):  # fmt: skip
        extra[key] = m / best[key]
    if baseline is not None:
        for suffix in sets:
            cc = crosscheck(target[suffix], deg, samples=n, methods="closed_form", epsilon=False)
            verdict = cc.methods["closed_form"].verdict
            with np.errstate(invalid="ignore"):
                differ = (verdict >= 0) & ((baseline(*plain[suffix], theta) > 0) != (verdict == 1))
            checks["baseline_verdict_mismatches" + suffix] = int(np.count_nonzero(differ))

    p1, n1, p2, n2 = sets[""][1]
    extra["dual_one_call"] = m / _best(reps, lambda: dual.dual_test(p1, n1, p2, n2, theta))
    extra["nguyen_margins_one_call"] = m / _best(reps, lambda: closure.nguyen_margins(p1, n1, p2, n2, theta))  # fmt: skip
    extra["gsi_pairs_one_call"] = m / _best(reps, lambda: gsi.gsi_pairs(p1, n1, p2, n2, theta))


def _memory(shape: Any, theta: float) -> dict[str, float]:
    """Bytes per pair a cross-check keeps (:meth:`CrossCheck.nbytes`), by methods run."""
    from dualgrasp.compare.crosscheck import crosscheck

    deg = math.degrees(theta)
    out = {}
    for label, methods, eps in (("dual,closed_form", "dual,closed_form", False), ("dual,closed_form+epsilon", "dual,closed_form", True), (_VECTOR_METHODS, _VECTOR_METHODS, False)):  # fmt: skip
        cc = crosscheck(shape, deg, samples=300, methods=methods, epsilon=eps)
        out[label] = cc.nbytes() / cc.pairs
    return out


def _warm() -> None:
    import dualgrasp.audit.run  # imports numpy, scipy, clarabel on the worker
    import dualgrasp.closure.clarabel_backend  # noqa: F401


def _audit_rate(files: list[str], out: Path, workers: int, cfg: dict[str, Any]) -> tuple[float, float]:  # fmt: skip
    from dualgrasp.audit.run import open_client, run_audit

    t0 = time.perf_counter()
    client, close = open_client(workers=workers)
    try:
        client.wait_for_workers(workers)
        client.run(_warm)
        start = time.perf_counter() - t0
        t1 = time.perf_counter()
        res = run_audit(
            files, [cfg["half_angle_deg"]], out, samples=cfg["audit_samples"],
            methods=cfg["audit_methods"], client=client,
        )  # fmt: skip
        sec = time.perf_counter() - t1
    finally:
        close()
    if not res.complete or res.summary["errors"]:
        log.warning("bench audit with %d workers: %s", workers, res.summary)
    return res.ran / sec, start
