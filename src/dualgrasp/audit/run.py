"""Audits of many shapes: one cross-check per (shape, angle), on Dask, resumable.

An audit takes shape files, directories of shape files, globs and built-in shape names,
and runs the cross-checker (:mod:`dualgrasp.crosscheck`) on every shape at every friction
angle. The pieces, each usable alone:

:func:`discover_inputs`
    INPUT arguments to a sorted, de-duplicated list of :class:`ShapeInput` (files keep their
    content hash, which names their tasks).
:func:`make_tasks`
    One task per (shape, angle), keyed by :func:`task_key`: a hash of the shape file's name
    and content, the angle, samples, mode, methods and every other parameter that changes
    the result, so the same task always has the same key.
:func:`run_task`
    The worker function (module level, so Dask workers import it): load the shape, run
    :func:`crosscheck_summary`, return the task's record (a plain dict). A shape that fails
    to load becomes a record with an ``error``.
:func:`crosscheck_summary`
    The task's :func:`~dualgrasp.compare.crosscheck.crosscheck` (which works through the pairs in
    slices of bounded memory) as :meth:`CrossCheck.to_dict`, disagreements capped.
:class:`ResultsStore`
    One JSON file per task under ``RESULTS/tasks/<key>.json``, each written atomically
    (temporary file, fsync, ``os.replace``) as its task completes, plus ``RESULTS/index.json``
    (the manifest) written atomically at the end.
:func:`run_audit`
    Skips every task whose record exists and is valid, submits the others to Dask
    (``client.submit`` + ``as_completed``, a bounded number in flight) and writes each record
    as it arrives. A killed audit loses nothing finished; run again, it does only what is
    missing.

Records are deterministic: whatever the scheduler, the same task gives the same record,
except under the key ``timing`` (wall times and the worker's name).

Examples
--------
>>> rec = run_task(make_tasks(discover_inputs(["square"]), [30.0], samples=20,
...                           methods="dual,closed_form")[0].to_dict())
>>> rec["status"], rec["crosscheck"]["pairs"], rec["crosscheck"]["unexplained"]
('ok', 380, 0)
"""

from __future__ import annotations

import glob
import hashlib
import json
import logging
import math
import os
import socket
import tempfile
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp import __version__, closure
from dualgrasp._plain import plain as _plain
from dualgrasp.config import DEFAULT_BAND, DEFAULT_BASE_HEIGHT, available_cores
from dualgrasp.errors import DualGraspError, InputError

__all__ = [
    "RECORD_FORMAT",
    "INDEX_FORMAT",
    "SHAPE_SUFFIXES",
    "DEFAULT_LIMIT",
    "ShapeInput",
    "AuditTask",
    "AuditResult",
    "ResultsStore",
    "discover_inputs",
    "make_tasks",
    "task_key",
    "run_task",
    "crosscheck_summary",
    "summarise_records",
    "run_audit",
    "open_client",
]

log = logging.getLogger(__name__)

#: Written into every record and part of every key: a new format means new keys.
RECORD_FORMAT = "dualgrasp-audit-record/1"
INDEX_FORMAT = "dualgrasp-audit-index/1"
#: Files taken from a directory (or a glob) by their suffix.
SHAPE_SUFFIXES: tuple[str, ...] = (".json", ".csv", ".svg", ".png", ".npy")
#: Disagreements kept per record (the first ones in pair order).
DEFAULT_LIMIT = 20
_GLOB_CHARS = frozenset("*?[")
ProgressFn = Callable[[str, int, int], None]


# --------------------------------------------------------------------------------------
# Inputs and tasks
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ShapeInput:
    """One shape to audit: a file (named by its content hash) or a built-in shape.

    Attributes
    ----------
    spec : str
        As the user named it: the file path (as found) or the built-in name.
    kind : {"file", "builtin"}
    name : str
        The file's base name, or the built-in name.
    sha256 : str
        Hash of the file's bytes (of the name for built-in shapes); empty if unreadable.
    read_error : str or None
        Why the file could not be read (its task records this error).
    """

    spec: str
    kind: str
    name: str
    sha256: str
    read_error: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain values for JSON."""
        return asdict(self)


def _sha256_file(path: Path) -> tuple[str, str | None]:
    h = hashlib.sha256()
    try:
        with path.open("rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
    except OSError as exc:
        return "", f"{path}: cannot read file: {exc.strerror or exc}"
    return h.hexdigest(), None


def _file_input(path: Path) -> ShapeInput:
    digest, err = _sha256_file(path)
    return ShapeInput(spec=str(path), kind="file", name=path.name, sha256=digest, read_error=err)


def _is_shape_file(path: Path) -> bool:
    return path.is_file() and path.suffix.lower() in SHAPE_SUFFIXES and not path.name.startswith(".")  # fmt: skip


def discover_inputs(
    inputs: Sequence[str | os.PathLike[str]],
    *,
    exclude: Sequence[str | os.PathLike[str]] = (),
) -> list[ShapeInput]:
    """Shape files, directories, globs and built-in names to a list of inputs.

    Parameters
    ----------
    inputs : sequence of str or path
        Each one is, in this order of precedence: an existing file (taken whatever its
        suffix: a file the loaders do not know becomes an error record); an existing
        directory (its files with a suffix in :data:`SHAPE_SUFFIXES`, not recursive,
        hidden files skipped); a built-in shape name; a glob (``*``, ``?``, ``[...]``, and
        ``**`` across directories), whose matches are taken like files and directories
        (matched files need a shape suffix).
    exclude : sequence of path
        Directories whose files are never taken (the audit's own results directory).

    Returns
    -------
    list of ShapeInput
        In the order given, each directory's and glob's files sorted, duplicates (the same
        resolved file, the same built-in name) dropped.

    Raises
    ------
    InputError
        An input that is none of these, or a glob or directory with no shape files.

    Examples
    --------
    >>> [s.spec for s in discover_inputs(["square", "disk", "square"])]
    ['square', 'disk']
    >>> discover_inputs(["no/such/*.json"])
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: no shape files match 'no/such/*.json'
    """
    from dualgrasp.geometry.shapes import BUILTIN_DESCRIPTIONS

    excluded = [Path(e).resolve() for e in exclude]

    def is_excluded(p: Path) -> bool:
        r = p.resolve()
        return any(r == e or e in r.parents for e in excluded)

    out: list[ShapeInput] = []
    seen: set[str] = set()

    def add(item: ShapeInput, ident: str) -> None:
        if ident not in seen:
            seen.add(ident)
            out.append(item)

    def add_dir(d: Path, label: str) -> int:
        files = sorted(p for p in d.iterdir() if _is_shape_file(p) and not is_excluded(p))
        for p in files:
            add(_file_input(p), str(p.resolve()))
        return len(files)

    for raw in inputs:
        text = os.fspath(raw)
        path = Path(text)
        if path.is_file():
            add(_file_input(path), str(path.resolve()))
        elif path.is_dir():
            if is_excluded(path):
                raise InputError(f"{text}: is the results directory, not an input")
            if add_dir(path, text) == 0:
                raise InputError(
                    f"{text}: no shape files in this directory (suffixes {', '.join(SHAPE_SUFFIXES)})"
                )
        elif text in BUILTIN_DESCRIPTIONS:
            digest = hashlib.sha256(f"builtin:{text}".encode()).hexdigest()
            add(ShapeInput(spec=text, kind="builtin", name=text, sha256=digest), f"builtin:{text}")
        elif _GLOB_CHARS & set(text):
            found = 0
            for match in sorted(glob.glob(text, recursive=True)):
                m = Path(match)
                if is_excluded(m):
                    continue
                if m.is_dir():
                    found += add_dir(m, match)
                elif _is_shape_file(m):
                    add(_file_input(m), str(m.resolve()))
                    found += 1
            if not found:
                raise InputError(f"no shape files match {text!r}")
        else:
            raise InputError(
                f"{text!r}: no such file or directory, built-in shape or glob "
                "(see `dualgrasp shapes` for the built-in names)"
            )
    if not out:
        raise InputError("no inputs to audit")
    return out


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
    ident = {
        "format": RECORD_FORMAT,
        "version": __version__,
        "input": {"kind": inp.kind, "name": inp.name, "sha256": inp.sha256},
        "params": dict(params),
    }
    text = json.dumps(ident, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:32]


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

    band = DEFAULT_BAND if band is None else float(band)
    if not (math.isfinite(band) and band >= 0):
        raise InputError(f"band must be a finite number >= 0, got {band!r}")
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"an audit needs at least 2 samples per shape, got {samples!r}")
    if not (math.isfinite(base_height) and base_height != 0.0):
        raise InputError(f"base height must be a non-zero finite number, got {base_height!r}")
    if int(limit) < 0:
        raise InputError(f"limit must be >= 0, got {limit!r}")
    mode = closure.common.check_mode(mode)
    names = resolve_methods(methods, solver)
    degs: list[float] = []
    for a in angles:
        deg = float(a)
        if not (math.isfinite(deg) and 0.0 <= deg < 90.0):
            raise InputError(f"half-angle must be in [0, 90) degrees, got {a!r}")
        if deg not in degs:
            degs.append(deg)
    if not degs:
        raise InputError("give at least one --angle")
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
        shape, half_angle_deg, samples=samples, mode=mode, methods=methods, solver=solver,
        base_height=base_height, band=DEFAULT_BAND if band is None else float(band),
        solver_options=solver_options, chunk=DEFAULT_CHUNK if chunk is None else int(chunk),
        workers=1, epsilon=False,
    )  # fmt: skip
    return cc.to_dict(limit=limit)


# --------------------------------------------------------------------------------------
# The worker function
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


def _replace_text(obj: Any, old: str, new: str) -> Any:
    """``obj`` with ``old`` replaced by ``new`` in every string (temporary paths)."""
    if isinstance(obj, str):
        return obj.replace(old, new)
    if isinstance(obj, dict):
        return {k: _replace_text(v, old, new) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_replace_text(v, old, new) for v in obj]
    return obj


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
    from dualgrasp.io.files import load_shape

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
        if inp["kind"] == "builtin":
            shape = load_shape(inp["name"])
        else:
            shape = _load_file(inp, task.get("content"))
    except DualGraspError as exc:
        msg = " ".join(str(exc).split()) or type(exc).__name__
        return _error_record(task, "load", type(exc).__name__, msg, True, done())
    except _Changed as exc:
        return _error_record(task, "load", "InputError", str(exc), False, done())
    except Exception as exc:  # a loader's bug: recorded, retried by the next run
        return _error_record(task, "load", type(exc).__name__, str(exc), False, done())
    t_load = time.perf_counter() - t_start
    options: dict[str, Any] = {"workers": int(solver_threads)}
    try:
        summary = crosscheck_summary(
            shape, params["half_angle_deg"], samples=params["samples"], mode=params["mode"],
            methods=params["methods"], solver="direct", base_height=params["base_height"],
            band=params["band"], solver_options=options, limit=params["limit"], chunk=chunk,
        )  # fmt: skip
    except DualGraspError as exc:
        msg = " ".join(str(exc).split()) or type(exc).__name__
        return _error_record(task, "check", type(exc).__name__, msg, True, done(load_s=t_load))
    except Exception as exc:
        return _error_record(task, "check", type(exc).__name__, str(exc), False, done(load_s=t_load))  # fmt: skip
    seconds = summary.pop("seconds")
    summary["source"] = {**summary.get("source", {}), "path": inp["spec"]} if inp["kind"] == "file" else summary.get("source", {})  # fmt: skip
    return {
        "format": RECORD_FORMAT,
        "key": task["key"],
        "version": __version__,
        "input": dict(inp),
        "params": dict(params),
        "status": "ok",
        "error": None,
        "shape": _shape_info(shape),
        "crosscheck": summary,
        "timing": done(load_s=t_load, methods_s=seconds),
    }


class _Changed(Exception):
    """The file's bytes are not those the task was keyed with."""


def _load_file(inp: Mapping[str, Any], data: bytes | None = None) -> Any:
    """Load a shape file through a private copy of the bytes that were hashed.

    The copy keeps the file's base name (CSV shapes are named after it); the copy's path is
    replaced by the original's in every message and in the shape's source.
    """
    from dualgrasp.io.files import load_shape

    path = Path(inp["spec"])
    if data is None:
        try:
            data = path.read_bytes()
        except OSError as exc:
            raise InputError(f"{path}: cannot read file: {exc.strerror or exc}") from None
    if hashlib.sha256(data).hexdigest() != inp["sha256"]:
        raise _Changed(f"{path}: the file changed during the audit")
    with tempfile.TemporaryDirectory(prefix="dualgrasp-audit-") as tmp:
        copy = Path(tmp) / inp["name"]
        copy.write_bytes(data)
        try:
            shape = load_shape(copy)
        except DualGraspError as exc:
            raise type(exc)(_replace_text(str(exc), str(copy), str(path))) from None
        source = _replace_text(dict(shape.source), str(copy), str(path))
        notes = tuple(_replace_text(list(shape.notes), str(copy), str(path)))
    import dataclasses

    return dataclasses.replace(shape, source=source, notes=notes)


# --------------------------------------------------------------------------------------
# The results store
# --------------------------------------------------------------------------------------


def _atomic_write_json(path: Path, data: Any) -> None:
    """Write JSON through a hidden temporary file, fsync and ``os.replace``: all or nothing."""
    text = json.dumps(data, indent=1, sort_keys=False, allow_nan=False) + "\n"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644)  # mkstemp makes it private; results are meant to be read
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class ResultsStore:
    """The results directory: ``tasks/<key>.json`` (one record per task) and ``index.json``.

    Records are written atomically, so a reader (or a resumed audit) sees a whole record or
    none; temporary files are hidden (``.<key>.json.*.tmp``) and never taken for records.

    Examples
    --------
    >>> import tempfile
    >>> store = ResultsStore(tempfile.mkdtemp())
    >>> store.write({"format": RECORD_FORMAT, "key": "ab12", "status": "ok", "crosscheck": {}})
    >>> store.load("ab12")["status"], store.keys(), store.load("cd34")
    ('ok', ['ab12'], None)
    """

    def __init__(self, root: str | os.PathLike[str]) -> None:
        self.root = Path(root)
        self.tasks_dir = self.root / "tasks"
        self.index_path = self.root / "index.json"

    def create(self) -> None:
        """Make the directories (InputError if RESULTS is a file or cannot be written)."""
        if self.root.exists() and not self.root.is_dir():
            raise InputError(f"{self.root}: exists and is not a directory")
        try:
            self.tasks_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"{self.root}: cannot write here: {exc.strerror or exc}") from None

    def path(self, key: str) -> Path:
        """Where the record of ``key`` lives."""
        return self.tasks_dir / f"{key}.json"

    def keys(self) -> list[str]:
        """Keys of the record files present (sorted; not checked)."""
        if not self.tasks_dir.is_dir():
            return []
        return sorted(p.stem for p in self.tasks_dir.glob("*.json") if not p.name.startswith("."))

    @staticmethod
    def valid(record: Any, key: str | None = None) -> bool:
        """A whole record of this format (and of ``key``, when given)."""
        if not isinstance(record, dict) or record.get("format") != RECORD_FORMAT:
            return False
        if key is not None and record.get("key") != key:
            return False
        if record.get("status") == "ok":
            return isinstance(record.get("crosscheck"), dict)
        return record.get("status") == "error" and isinstance(record.get("error"), dict)

    def load(self, key: str) -> dict[str, Any] | None:
        """The record of ``key``, or None if it is missing, unreadable or not whole."""
        try:
            record = json.loads(self.path(key).read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return record if self.valid(record, key) else None

    @staticmethod
    def is_done(record: dict[str, Any] | None) -> bool:
        """A record a new run keeps: a result, or an error that would happen again."""
        if record is None:
            return False
        return record["status"] == "ok" or bool(record["error"].get("final"))

    def write(self, record: Mapping[str, Any]) -> None:
        """Write one record atomically under its key."""
        key = str(record["key"])
        self.tasks_dir.mkdir(parents=True, exist_ok=True)
        _atomic_write_json(self.path(key), _plain(dict(record)))

    def records(self, keys: Iterable[str] | None = None) -> Iterator[dict[str, Any]]:
        """Every valid record (of ``keys``, or all present), in key order."""
        for key in self.keys() if keys is None else keys:
            rec = self.load(key)
            if rec is not None:
                yield rec

    def write_index(self, index: Mapping[str, Any]) -> None:
        """Write the manifest atomically."""
        self.root.mkdir(parents=True, exist_ok=True)
        _atomic_write_json(self.index_path, _plain(dict(index)))

    def load_index(self) -> dict[str, Any] | None:
        """The manifest, or None when there is none (an audit that did not finish)."""
        try:
            index = json.loads(self.index_path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        return index if isinstance(index, dict) and index.get("format") == INDEX_FORMAT else None

    def remove_stale_temporaries(self, older_than_s: float = 60.0) -> int:
        """Delete temporary files a killed audit left behind; return how many."""
        if not self.tasks_dir.is_dir():
            return 0
        now, removed = time.time(), 0
        for p in self.tasks_dir.glob(".*.tmp"):
            try:
                if now - p.stat().st_mtime > older_than_s:
                    p.unlink()
                    removed += 1
            except OSError:
                pass
        return removed


# --------------------------------------------------------------------------------------
# Summaries
# --------------------------------------------------------------------------------------


def summarise_records(records: Sequence[Mapping[str, Any]], *, slowest: int = 5) -> dict[str, Any]:
    """Totals over task records: shapes, tasks, pairs, causes, unexplained, errors, slowest.

    Everything but ``slowest`` and ``seconds`` is deterministic.

    Examples
    --------
    >>> summarise_records([])["tasks"]
    0
    """
    from dualgrasp.compare.crosscheck import CAUSES

    causes = dict.fromkeys(CAUSES, 0)
    pairs = unexplained = 0
    shapes_seen: set[str] = set()
    angles: set[float] = set()
    errors = []
    ok = 0
    per_shape: dict[str, dict[str, Any]] = {}
    cpu = 0.0
    for rec in records:
        inp = rec["input"]
        ident = f"{inp['kind']}:{inp['name']}:{inp['sha256']}"
        shapes_seen.add(ident)
        angles.add(float(rec["params"]["half_angle_deg"]))
        secs = float((rec.get("timing") or {}).get("total_s") or 0.0)
        cpu += secs
        entry = per_shape.setdefault(ident, {"input": inp["spec"], "tasks": 0, "seconds": 0.0})
        entry["tasks"] += 1
        entry["seconds"] += secs
        if rec["status"] != "ok":
            errors.append(
                {
                    "input": inp["spec"],
                    "half_angle_deg": rec["params"]["half_angle_deg"],
                    "key": rec["key"],
                    **rec["error"],
                }
            )
            continue
        ok += 1
        cc = rec["crosscheck"]
        pairs += int(cc["pairs"])
        unexplained += int(cc["unexplained"])
        for k, v in cc["causes"].items():
            causes[k] = causes.get(k, 0) + int(v)
    errors.sort(key=lambda e: (e["input"], e["half_angle_deg"]))
    slow = sorted(per_shape.values(), key=lambda e: -e["seconds"])[:slowest]
    return {
        "shapes": len(shapes_seen),
        "angles": sorted(angles),
        "tasks": ok + len(errors),
        "ok": ok,
        "errors": len(errors),
        "error_list": errors,
        "pairs": pairs,
        "causes": causes,
        "unexplained": unexplained,
        "slowest": slow,
        "task_seconds": cpu,
    }


# --------------------------------------------------------------------------------------
# Running an audit
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class AuditResult:
    """What one run of :func:`run_audit` did.

    Attributes
    ----------
    out : str
        The results directory.
    tasks : int
        Tasks of this audit (inputs x angles, duplicates dropped).
    skipped : int
        Tasks whose record was already there and kept.
    ran : int
        Tasks run and recorded by this run.
    failed : list of dict
        Tasks that did not come back (a worker died, the cluster went away): no record was
        written, a new run does them.
    summary : dict
        :func:`summarise_records` over this audit's records.
    seconds : float
        Wall time of the run.
    scheduler : str
        Address of the Dask scheduler used ("" when nothing had to run).
    """

    out: str
    tasks: int
    skipped: int
    ran: int
    failed: list[dict[str, Any]] = field(default_factory=list)
    summary: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    scheduler: str = ""

    @property
    def complete(self) -> bool:
        """Every task of the audit has a record."""
        return not self.failed

    def to_dict(self) -> dict[str, Any]:
        """Plain values for JSON."""
        return {**asdict(self), "complete": self.complete}


def open_client(scheduler: str | None = None, workers: int | None = None) -> tuple[Any, Callable[[], None]]:  # fmt: skip
    """A ``dask.distributed.Client`` and the function that closes what was opened.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``); the client connects to it.
    workers : int, optional
        Without ``scheduler``: a ``LocalCluster`` of this many worker processes (default
        one per available CPU), one thread each: the solvers have threads of their own.

    Raises
    ------
    InputError
        dask.distributed is not installed, or the scheduler cannot be reached.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - a dependency
        raise InputError("dask.distributed is not installed: pip install 'dask[distributed]'") from None  # fmt: skip
    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise InputError(f"cannot connect to the Dask scheduler at {scheduler}: {exc}") from None  # fmt: skip
        return client, client.close
    n = available_cores() if workers is None else int(workers)
    if n < 1:
        raise InputError(f"workers must be >= 1, got {workers!r}")
    cluster = LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)

    def close() -> None:
        client.close()
        cluster.close()

    return client, close


def _index(tasks: Sequence[AuditTask], store: ResultsStore, records: Mapping[str, dict[str, Any]], started: str) -> dict[str, Any]:  # fmt: skip
    rows = []
    for t in tasks:
        rec = records.get(t.key)
        rows.append(
            {
                "key": t.key,
                "record": str(store.path(t.key).relative_to(store.root)),
                "input": t.input.spec,
                "half_angle_deg": t.params["half_angle_deg"],
                "status": None if rec is None else rec["status"],
            }
        )
    first = tasks[0].params if tasks else {}
    return {
        "format": INDEX_FORMAT,
        "version": __version__,
        "started": started,
        "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "params": {k: v for k, v in first.items() if k != "half_angle_deg"},
        "tasks": rows,
        "summary": summarise_records([r for r in (records.get(t.key) for t in tasks) if r]),
    }


def run_audit(
    inputs: Sequence[str | os.PathLike[str]],
    angles: Iterable[float],
    out: str | os.PathLike[str],
    *,
    samples: int = 200,
    mode: str = "any",
    methods: Sequence[str] | str | None = None,
    solver: str = "direct",
    band: float | None = None,
    base_height: float = DEFAULT_BASE_HEIGHT,
    limit: int = DEFAULT_LIMIT,
    client: Any = None,
    scheduler: str | None = None,
    workers: int | None = None,
    chunk: int | None = None,
    solver_threads: int = 1,
    max_in_flight: int | None = None,
    progress: ProgressFn | None = None,
) -> AuditResult:
    """Audit every input at every angle; resume what an earlier run left.

    Parameters
    ----------
    inputs : sequence of str or path
        Shape files, directories, globs, built-in names (:func:`discover_inputs`).
    angles : iterable of float
        Cone half-angles in degrees.
    out : path
        The results directory (:class:`ResultsStore`).
    samples, mode, methods, solver, band, base_height, limit
        The cross-check of each task (:func:`make_tasks`).
    client : dask.distributed.Client, optional
        Use this client (it is not closed).
    scheduler : str, optional
        Else connect to this scheduler address; else start a ``LocalCluster`` of
        ``workers`` processes (:func:`open_client`). Nothing is started when every task
        already has its record.
    chunk, solver_threads
        Passed to :func:`run_task`.
    max_in_flight : int, optional
        Tasks submitted at once (default 4 per worker thread, at least 8): bounds the memory
        of the shapes' bytes in flight.
    progress : callable(task, done, total), optional
        Called as ``("audit", done, total)`` after each record, counting kept records.

    Returns
    -------
    AuditResult
    """
    t_start = time.perf_counter()
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    store = ResultsStore(out)
    found = discover_inputs(inputs, exclude=[store.root])
    tasks = make_tasks(
        found, angles, samples=samples, mode=mode, methods=methods, solver=solver, band=band,
        base_height=base_height, limit=limit,
    )  # fmt: skip
    store.create()
    stale = store.remove_stale_temporaries()
    if stale:
        log.info("removed %d temporary files left by an earlier run", stale)
    records: dict[str, dict[str, Any]] = {}
    todo: list[AuditTask] = []
    for t in tasks:
        rec = store.load(t.key)
        if store.is_done(rec):
            records[t.key] = rec  # type: ignore[assignment]
        else:
            if store.path(t.key).exists() and rec is None:
                log.warning("%s: not a whole record; redoing it", store.path(t.key))
            todo.append(t)
    skipped = len(records)
    total = len(tasks)
    if progress is not None:
        progress("audit", skipped, total)
    log.info("%d tasks: %d recorded already, %d to run", total, skipped, len(todo))
    failed: list[dict[str, Any]] = []
    address = ""
    if todo:
        close: Callable[[], None] | None = None
        if client is None:
            client, close = open_client(scheduler, workers)
        try:
            address = str(getattr(client.scheduler, "address", "") or "")
            failed = _submit_all(client, todo, store, records, total, chunk, solver_threads, max_in_flight, progress)  # fmt: skip
        finally:
            if close is not None:
                close()
    store.write_index(_index(tasks, store, records, started))
    ran = len(records) - skipped
    return AuditResult(
        out=str(store.root),
        tasks=total,
        skipped=skipped,
        ran=ran,
        failed=failed,
        summary=summarise_records([records[t.key] for t in tasks if t.key in records]),
        seconds=time.perf_counter() - t_start,
        scheduler=address,
    )


def _with_content(task: AuditTask) -> dict[str, Any]:
    d = task.to_dict()
    if task.input.kind == "file" and not task.input.read_error:
        try:
            d["content"] = Path(task.input.spec).read_bytes()
        except OSError:
            pass  # the worker reports the error
    return d


def _submit_all(
    client: Any,
    todo: Sequence[AuditTask],
    store: ResultsStore,
    records: dict[str, dict[str, Any]],
    total: int,
    chunk: int,
    solver_threads: int,
    max_in_flight: int | None,
    progress: ProgressFn | None,
) -> list[dict[str, Any]]:
    from distributed import as_completed

    if max_in_flight is None:
        try:
            threads = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())  # fmt: skip
        except Exception:
            threads = 1
        max_in_flight = max(8, 4 * max(threads, 1))
    pending = iter(todo)
    by_future: dict[Any, AuditTask] = {}

    def submit_next() -> Any:
        t = next(pending, None)
        if t is None:
            return None
        fut = client.submit(
            run_task, _with_content(t), chunk=chunk, solver_threads=solver_threads,
            key=f"dualgrasp-audit-{t.key}", pure=False, retries=1,
        )  # fmt: skip
        by_future[fut] = t
        return fut

    first = [f for f in (submit_next() for _ in range(max_in_flight)) if f is not None]
    failed: list[dict[str, Any]] = []
    done = len(records)
    ac = as_completed(first)
    for fut in ac:
        t = by_future.pop(fut)
        try:
            rec = fut.result()
        except Exception as exc:  # the task never came back: no record, the next run redoes it
            log.error("%s at %g deg: task failed: %s: %s", t.input.spec, t.params["half_angle_deg"], type(exc).__name__, exc)  # fmt: skip
            failed.append({"key": t.key, "input": t.input.spec, "half_angle_deg": t.params["half_angle_deg"], "error": f"{type(exc).__name__}: {exc}"})  # fmt: skip
        else:
            store.write(rec)
            records[t.key] = _plain(rec)
            done += 1
        fut.release()
        nxt = submit_next()
        if nxt is not None:
            ac.add(nxt)
        if progress is not None:
            progress("audit", done, total)
    return failed
