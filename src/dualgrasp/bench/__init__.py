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

import logging
import math
import os
import platform
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .audit import _audit_rates
from .pairs import _cvxpy_rates, _memory, _solver_pairs, _solver_rates, _vector_rates
from .startup import STARTUP_COMMANDS, _startup_measured, startup_times

__all__ = [
    "BenchResult",
    "GOALS",
    "GRASP_GOALS",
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
#: Issue 31's mesh goals (section ``meshes``): grasps sampled and analysed per second end to
#: end (all three analyses at two friction values), and the analysis against the plain
#: slice pipeline on the same grasps (:func:`dualgrasp.mesh.bench.plain_slices`).
MESH_GOALS: dict[str, float] = {"end_to_end": 3000.0, "analysis_over_plain": 10.0}
#: Issue 31's n-contact goals (section ``grasps``, 3-D, n = 3, hard contacts): grasps/s of the
#: exact-cone SOCP solved on every grasp and of the triage (closed form where it decides,
#: the SOCP elsewhere), and each against the SOCP through cvxpy in the same run.
GRASP_GOALS: dict[str, float] = {
    "socp@d3n3": 50_000.0, "socp_triage@d3n3": 50_000.0,
    "socp@d3n3/socp_cvxpy": 40.0, "socp_triage@d3n3/socp_cvxpy": 40.0,
}  # fmt: skip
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
        goals=_goals(rate, extra, ratios, memory, startup, meshes, grasps),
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


def _grasp_measured(grasps: dict[str, Any]) -> dict[str, float]:
    """The measures of :data:`GRASP_GOALS` from the section's rows (those that ran)."""
    rate = {(r["method"], r["dim"], r["n"]): r["grasps_per_s"] for r in grasps.get("rows", [])}
    out = {}
    for name in ("socp", "socp_triage"):
        if (name, 3, 3) in rate:
            out[f"{name}@d3n3"] = rate[(name, 3, 3)]
            if ("socp_cvxpy", 3, 3) in rate:
                out[f"{name}@d3n3/socp_cvxpy"] = rate[(name, 3, 3)] / rate[("socp_cvxpy", 3, 3)]
    return out


def _goals(rate: dict[str, float], extra: dict[str, float], ratios: dict[str, float], memory: dict[str, float], startup: dict[str, Any], meshes: dict[str, Any], grasps: dict[str, Any] | None = None) -> dict[str, dict[str, Any]]:  # fmt: skip
    goals: dict[str, dict[str, Any]] = {}
    for name, measured_rate in _grasp_measured(grasps or {}).items():
        goals[f"grasps_{name}"] = {"goal": GRASP_GOALS[name], "measured": measured_rate, "met": bool(measured_rate >= GRASP_GOALS[name])}  # fmt: skip
    if meshes:
        measured = {"end_to_end": meshes["grasps_per_second"]["end_to_end"], "analysis_over_plain": meshes["analysis_over_plain"]}  # fmt: skip
        for name, goal in MESH_GOALS.items():
            goals[f"mesh_{name}"] = {"goal": goal, "measured": measured[name], "met": bool(measured[name] >= goal)}  # fmt: skip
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
