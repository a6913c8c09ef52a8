"""An audit's tasks: one cross-check per (shape, angle), keyed, and the worker function.

:func:`make_tasks` checks the parameters once and makes one :class:`AuditTask` per (input,
angle), named by :func:`task_key`; :func:`run_task` is the function a Dask worker runs
(it loads the shape, runs :func:`crosscheck_summary` and returns the task's record, a plain
dict; a shape that fails to load or to check becomes a record with an ``error``).

The worker function is pickled by reference as ``dualgrasp.audit.run.run_task`` (the name
it always had, re-exported there), so workers import that path.

Examples
--------
>>> from dualgrasp.audit.inputs import discover_inputs
>>> rec = run_task(make_tasks(discover_inputs(["square"]), [30.0], samples=20,
...                           methods="dual,closed_form")[0].to_dict())
>>> rec["status"], rec["format"] == RECORD_FORMAT, list(rec["timing"])[:2]
('ok', True, ['worker', 'pid'])
"""

from __future__ import annotations

import math
import os
import socket
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from dualgrasp import __version__, _store, closure
from dualgrasp.audit.inputs import FileChangedError, ShapeInput, load_input_file
from dualgrasp.config import DEFAULT_BAND, DEFAULT_BASE_HEIGHT, check_band
from dualgrasp.errors import DualGraspError, InputError

__all__ = [
    "RECORD_FORMAT",
    "DEFAULT_LIMIT",
    "AuditTask",
    "task_key",
    "identity_key",
    "record_checksum",
    "make_tasks",
    "crosscheck_summary",
    "run_task",
]

#: Written into every record and part of every key: a new format means new keys.
#: /2: every record carries ``checksum`` (:func:`record_checksum`).
RECORD_FORMAT = "dualgrasp-audit-record/2"
#: Disagreements kept per record (the first ones in pair order).
DEFAULT_LIMIT = 20


@dataclass(frozen=True)
class AuditTask:
    """One (shape, angle) cross-check: the input, the parameters and the stable key."""

    key: str
    input: ShapeInput
    params: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """The task as sent to a worker (plain values only)."""
        return {"key": self.key, "input": self.input.to_dict(), "params": dict(self.params)}


def task_key(inp: ShapeInput, params: Mapping[str, Any]) -> str:
    """The stable name of a task: a hash of everything its record depends on.

    The file's base name (CSV shapes are named after it) and content hash, every parameter,
    the record format and the package version. Moving a file keeps its key; renaming or
    editing it, or upgrading dualgrasp, makes a new one.

    Examples
    --------
    >>> a = ShapeInput("x.json", "file", "x.json", "ab")
    >>> task_key(a, {"half_angle_deg": 30.0}) == task_key(a, {"half_angle_deg": 30.0})
    True
    >>> task_key(a, {"half_angle_deg": 30.0}) == task_key(a, {"half_angle_deg": 20.0})
    False
    """
    return identity_key({"kind": inp.kind, "name": inp.name, "sha256": inp.sha256}, params, __version__)  # fmt: skip


def identity_key(input_id: Mapping[str, Any], params: Mapping[str, Any], version: str, record_format: str = RECORD_FORMAT) -> str:  # fmt: skip
    """:func:`task_key` from plain values (:func:`dualgrasp._store.identity_key` in the
    planar record format): how a record's key is checked against the identity it carries."""
    return _store.identity_key(input_id, params, version, record_format)


#: SHA-256 of a record's content without ``checksum`` (:func:`dualgrasp._store.record_checksum`).
record_checksum = _store.record_checksum


# --------------------------------------------------------------------------------------
# Making the tasks
# --------------------------------------------------------------------------------------


def _check_numbers(samples: Any, band: float | None, base_height: float, limit: int) -> float:
    """The numeric parameters checked, in this order; the band (default filled in)."""
    band = check_band(DEFAULT_BAND if band is None else band)
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"an audit needs at least 2 samples per shape, got {samples!r}")
    if not (math.isfinite(base_height) and base_height != 0.0):
        raise InputError(f"base height must be a non-zero finite number, got {base_height!r}")
    if int(limit) < 0:
        raise InputError(f"limit must be >= 0, got {limit!r}")
    return band


def _check_angles(angles: Iterable[float]) -> list[float]:
    """The half-angles in degrees, checked, in the order given, each once."""
    degs: list[float] = []
    for a in angles:
        deg = float(a)
        if not (math.isfinite(deg) and 0.0 <= deg < 90.0):
            raise InputError(f"half-angle must be in [0, 90) degrees, got {a!r}")
        if deg not in degs:
            degs.append(deg)
    if not degs:
        raise InputError("give at least one --angle")
    return degs


def make_tasks(
    inputs: Sequence[ShapeInput],
    angles: Iterable[float],
    *,
    samples: int = 200,
    mode: str = "any",
    methods: Sequence[str] | str | None = None,
    solver: str = "direct",
    band: float | None = None,
    base_height: float = DEFAULT_BASE_HEIGHT,
    limit: int = DEFAULT_LIMIT,
) -> list[AuditTask]:
    """One task per (input, angle), parameters checked once here, duplicates dropped.

    Raises
    ------
    InputError
        An angle outside [0, 90), samples < 2, an unknown mode or method, a bad band.
    """
    from dualgrasp.compare.crosscheck import resolve_methods

    band = _check_numbers(samples, band, base_height, limit)
    mode = closure.common.check_mode(mode)
    names = resolve_methods(methods, solver)
    degs = _check_angles(angles)
    tasks: list[AuditTask] = []
    seen: set[str] = set()
    for inp in inputs:
        for deg in degs:
            params = {
                "half_angle_deg": deg,
                "samples": int(samples),
                "mode": mode,
                "methods": list(names),
                "band": band,
                "base_height": float(base_height),
                "limit": int(limit),
            }
            key = task_key(inp, params)
            if key not in seen:
                seen.add(key)
                tasks.append(AuditTask(key=key, input=inp, params=params))
    return tasks


# --------------------------------------------------------------------------------------
# A task's cross-check
# --------------------------------------------------------------------------------------


def crosscheck_summary(
    shape: Any,
    half_angle_deg: float,
    *,
    samples: int = 200,
    mode: str = "any",
    methods: Sequence[str] | str | None = None,
    solver: str = "direct",
    base_height: float = DEFAULT_BASE_HEIGHT,
    band: float | None = None,
    solver_options: Mapping[str, Any] | None = None,
    limit: int | None = DEFAULT_LIMIT,
    chunk: int | None = None,
) -> dict[str, Any]:
    """A task's cross-check: :func:`~dualgrasp.compare.crosscheck.crosscheck` as a JSON-ready dict.

    The cross-check works through the pairs in slices (``chunk`` pairs at a time), so its
    memory is the per-pair verdicts (about 90 bytes a pair) plus one slice in flight. One
    thread: on a cluster each worker process runs one task at a time.

    Parameters
    ----------
    shape : Shape, str or Path
        A shape, built-in name or shape file.
    half_angle_deg, samples, mode, methods, solver, base_height, band, solver_options
        As for :func:`~dualgrasp.compare.crosscheck.crosscheck`.
    limit : int or None
        Keep the first ``limit`` disagreements in pair order (None: all of them).
    chunk : int, optional
        Pairs per slice (default :data:`dualgrasp.compare.crosscheck.DEFAULT_CHUNK`).

    Examples
    --------
    >>> d = crosscheck_summary("L-shape", 45.0, samples=30, methods="dual,closed_form", limit=2)
    >>> d["pairs"], d["unexplained"], len(d["disagreements"]), d["causes"]["orientation"] > 0
    (870, 0, 2, True)
    """
    from dualgrasp.compare.crosscheck import DEFAULT_CHUNK, crosscheck

    cc = crosscheck(
        shape, half_angle_deg, samples=samples, mode=mode, methods=methods, backend=solver,
        base_height=base_height, band=DEFAULT_BAND if band is None else float(band),
        solver_options=solver_options, chunk=DEFAULT_CHUNK if chunk is None else int(chunk),
        workers=1, epsilon=False,
    )  # fmt: skip
    return cc.to_dict(limit=limit)


# --------------------------------------------------------------------------------------
# The worker function and its records
# --------------------------------------------------------------------------------------


def _shape_info(sh: Any) -> dict[str, Any]:
    return {
        "name": sh.name,
        "kind": sh.kind,
        "perimeter": float(sh.perimeter),
        "area": float(sh.area),
        "convex": bool(sh.convex),
        "corners": int(len(sh.corners)),
        "reoriented": bool(sh.reoriented),
    }


def _error_record(task: Mapping[str, Any], kind: str, exc_type: str, message: str, final: bool, timing: dict[str, Any]) -> dict[str, Any]:  # fmt: skip
    return {
        "format": RECORD_FORMAT,
        "key": task["key"],
        "version": __version__,
        "input": dict(task["input"]),
        "params": dict(task["params"]),
        "status": "error",
        "error": {"stage": kind, "type": exc_type, "message": message, "final": final},
        "shape": None,
        "crosscheck": None,
        "timing": timing,
    }


def _describe_error(exc: Exception) -> tuple[str, str, bool]:
    """An exception as the record's ``(type, message, final)``.

    ``final``: the error would happen again (the shape cannot be loaded or checked), so a
    new run keeps the record. A changed file and anything unexpected (a bug) are retried.
    """
    if isinstance(exc, DualGraspError):
        return type(exc).__name__, " ".join(str(exc).split()) or type(exc).__name__, True
    if isinstance(exc, FileChangedError):
        return "InputError", str(exc), False
    return type(exc).__name__, str(exc), False


def _load_task_shape(inp: Mapping[str, Any], content: bytes | None) -> Any:
    from dualgrasp.io.files import load_shape

    if inp["kind"] == "builtin":
        return load_shape(inp["name"])
    return load_input_file(inp, content)


def _ok_record(task: Mapping[str, Any], shape: Any, summary: dict[str, Any], timing: Callable[..., dict[str, Any]], load_s: float) -> dict[str, Any]:  # fmt: skip
    """The record of a task that ran; ``timing(**more)`` closes its wall times."""
    inp = task["input"]
    seconds = summary.pop("seconds")
    summary["source"] = {**summary.get("source", {}), "path": inp["spec"]} if inp["kind"] == "file" else summary.get("source", {})  # fmt: skip
    return {
        "format": RECORD_FORMAT,
        "key": task["key"],
        "version": __version__,
        "input": dict(inp),
        "params": dict(task["params"]),
        "status": "ok",
        "error": None,
        "shape": _shape_info(shape),
        "crosscheck": summary,
        "timing": timing(load_s=load_s, methods_s=seconds),
    }


def run_task(
    task: Mapping[str, Any],
    *,
    chunk: int | None = None,
    solver_threads: int = 1,
) -> dict[str, Any]:
    """Run one audit task and return its record (the worker function).

    A file's bytes come with the task (``task["content"]``, added at submission, so workers
    need no access to the files) or are read from its path; either way they are checked
    against the hash the task was keyed with.

    Parameters
    ----------
    task : mapping
        :meth:`AuditTask.to_dict`.
    chunk : int, optional
        Pairs per slice of the cross-check (:func:`crosscheck_summary`).
    solver_threads : int
        Threads of the direct Clarabel path (1: the cluster's processes are the parallelism).

    Returns
    -------
    dict
        ``status`` ``"ok"`` with ``shape`` and ``crosscheck``, or ``"error"`` with ``error``
        (``final`` False for errors that a new run should retry: anything but a shape that
        cannot be loaded or checked); ``timing`` holds every wall time.
    """
    t_start = time.perf_counter()
    inp, params = task["input"], task["params"]
    timing: dict[str, Any] = {"worker": socket.gethostname(), "pid": os.getpid()}

    def done(**more: Any) -> dict[str, Any]:
        timing.update(more)
        timing["total_s"] = time.perf_counter() - t_start
        return timing

    if inp.get("read_error"):
        return _error_record(task, "load", "InputError", inp["read_error"], False, done())
    try:
        shape = _load_task_shape(inp, task.get("content"))
    except Exception as exc:  # a loader's bug too: recorded, retried by the next run
        return _error_record(task, "load", *_describe_error(exc), done())
    t_load = time.perf_counter() - t_start
    try:
        summary = crosscheck_summary(
            shape, params["half_angle_deg"], samples=params["samples"], mode=params["mode"],
            methods=params["methods"], solver="direct", base_height=params["base_height"],
            band=params["band"], solver_options={"workers": int(solver_threads)},
            limit=params["limit"], chunk=chunk,
        )  # fmt: skip
    except Exception as exc:
        return _error_record(task, "check", *_describe_error(exc), done(load_s=t_load))
    return _ok_record(task, shape, summary, done, t_load)


# Pickled by reference under the name workers have always imported (re-exported there).
run_task.__module__ = "dualgrasp.audit.run"
