"""An audit's results directory: one record per task, the manifest, and their totals.

``RESULTS/tasks/<key>.json`` holds the record of each task, written atomically
(:func:`dualgrasp._files.atomic_write_json`: temporary file, fsync, ``os.replace``) as the
task completes; ``RESULTS/index.json`` (the manifest, :func:`index_document`) is written
atomically when an audit ends. :func:`summarise_records` totals any list of records.

Trust
    Each record carries ``checksum``, the SHA-256 of the rest of it
    (:func:`~dualgrasp.audit.tasks.record_checksum`), and its identity: the input's name,
    kind and file digest and every parameter, from which its key (and file name) is
    derived (:func:`~dualgrasp.audit.tasks.identity_key`). A record is trusted only when
    the checksum matches, the key matches its identity and file name, and every field has
    its type (:func:`record_problem`); a damaged record is named in a warning and redone by
    a resumed audit, and refused (one line) by ``dualgrasp report --from``.
Lock and marker
    ``RESULTS/.lock`` is held (``fcntl.flock``, released by the kernel when the process
    ends, however it ends) while an audit writes, so a second audit on the same RESULTS is
    refused in one line; ``RESULTS/.dualgrasp-output`` marks the directory as an audit's
    (:mod:`dualgrasp._files`), and a non-empty directory without it (other than an audit's
    results from before markers) is never written into.

Examples
--------
>>> summarise_records([])["pairs"], INDEX_FORMAT
(0, 'dualgrasp-audit-index/1')
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from dualgrasp import __version__
from dualgrasp._files import MARKER, atomic_write_json, output_kind, write_marker
from dualgrasp._plain import plain as _plain
from dualgrasp.audit.tasks import RECORD_FORMAT, AuditTask, identity_key, record_checksum
from dualgrasp.config import MAX_RECORD_BYTES
from dualgrasp.errors import InputError

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: no lock
    fcntl = None  # type: ignore[assignment]

__all__ = ["INDEX_FORMAT", "ResultsStore", "record_problem", "summarise_records", "index_document"]  # fmt: skip

INDEX_FORMAT = "dualgrasp-audit-index/1"


# --------------------------------------------------------------------------------------
# What a record must be
# --------------------------------------------------------------------------------------


def _is_int(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool) and x >= 0


def _is_num(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _counts(d: Any) -> bool:
    return isinstance(d, dict) and all(isinstance(k, str) and _is_int(v) for k, v in d.items())


_INPUT_FIELDS = {"spec": str, "kind": str, "name": str, "sha256": str}
#: A task key (:func:`~dualgrasp.audit.tasks.identity_key`): 32 hex digits, a file name.
_KEY = re.compile(r"[0-9a-f]{32}")


def _field_problem(record: dict[str, Any]) -> str | None:
    """The first field of a record that has not its type (what the totals and reports read)."""
    inp, params = record.get("input"), record.get("params")
    if not isinstance(inp, dict) or any(not isinstance(inp.get(k), t) for k, t in _INPUT_FIELDS.items()):  # fmt: skip
        return "input is not a shape's identity"
    if not isinstance(params, dict):
        return "params is not a mapping"
    angle = params.get("half_angle_deg")
    if not (_is_num(angle) and 0.0 <= float(angle or 0) < 90.0):
        return "params.half_angle_deg is not an angle in [0, 90)"
    for name in ("samples", "limit"):
        if not _is_int(params.get(name)):
            return f"params.{name} is not a count"
    if not all(_is_num(params.get(k)) for k in ("band", "base_height")):
        return "params.band or params.base_height is not a number"
    if not isinstance(params.get("mode"), str) or not isinstance(params.get("methods"), list):
        return "params.mode or params.methods has the wrong type"
    timing = record.get("timing")
    if timing is not None and (not isinstance(timing, dict) or not (timing.get("total_s") is None or _is_num(timing.get("total_s")))):  # fmt: skip
        return "timing is not wall times"
    if record.get("status") == "ok":
        cc = record.get("crosscheck")
        if not isinstance(cc, dict):
            return "crosscheck is missing"
        for name in ("pairs", "unexplained"):
            if not _is_int(cc.get(name)):
                return f"crosscheck.{name} is not a count"
        if not _counts(cc.get("causes")):
            return "crosscheck.causes are not counts"
        methods = cc.get("methods", {})
        if not isinstance(methods, dict) or not all(_counts(v) for v in methods.values()):
            return "crosscheck.methods are not counts"
        shape = record.get("shape")
        if shape is not None and (not isinstance(shape, dict) or not isinstance(shape.get("name"), str)):  # fmt: skip
            return "shape is not a shape's description"
        return None
    if record.get("status") == "error":
        err = record.get("error")
        if not isinstance(err, dict) or not all(isinstance(err.get(k), str) for k in ("type", "message")):  # fmt: skip
            return "error is not an error's description"
        if not isinstance(err.get("final"), bool):
            return "error.final is not true or false"
        return None
    return "status is neither ok nor error"


def record_problem(record: Any, key: str | None = None) -> str | None:
    """Why ``record`` is not a whole, untouched record (of ``key``, when given); None if it is.

    Checked in turn: the format, the key (the file's name, and the hash of the record's
    identity: :func:`~dualgrasp.audit.tasks.identity_key`), the checksum
    (:func:`~dualgrasp.audit.tasks.record_checksum`) and the type of every field read by
    the totals and the reports.

    Examples
    --------
    >>> record_problem({"format": "x"})
    'not a record of this format (dualgrasp-audit-record/2)'
    """
    if not isinstance(record, dict) or record.get("format") != RECORD_FORMAT:
        return f"not a record of this format ({RECORD_FORMAT})"
    if key is not None and record.get("key") != key:
        return "its key is not its file's name"
    if record.get("checksum") != record_checksum(record):
        return "its checksum does not match its content"
    problem = _field_problem(record)
    if problem:
        return problem
    version = record.get("version")
    if not isinstance(version, str) or record["key"] != identity_key(record["input"], record["params"], version):  # fmt: skip
        return "its key does not match its input and parameters"
    return None


class ResultsStore:
    """The results directory: ``tasks/<key>.json`` (one record per task) and ``index.json``.

    Records are written atomically, so a reader (or a resumed audit) sees a whole record or
    none; temporary files are hidden (``.<key>.json.*.tmp``) and never taken for records.
    Each is written with its checksum and read only if :func:`record_problem` finds none.

    Examples
    --------
    >>> import tempfile
    >>> from dualgrasp.audit.tasks import make_tasks, run_task
    >>> from dualgrasp.audit.inputs import discover_inputs
    >>> store = ResultsStore(tempfile.mkdtemp())
    >>> (task,) = make_tasks(discover_inputs(["square"]), [30.0], samples=10, methods="dual")
    >>> store.write(run_task(task.to_dict()))
    >>> store.load(task.key)["status"], store.keys() == [task.key], store.load("cd34")
    ('ok', True, None)
    >>> text = store.path(task.key).read_text().replace('"pairs": 90', '"pairs": 91')
    >>> _ = store.path(task.key).write_text(text)
    >>> store.check(task.key)[1]
    'its checksum does not match its content'
    """

    def __init__(self, root: str | os.PathLike[str]) -> None:
        self.root = Path(root)
        self.tasks_dir = self.root / "tasks"
        self.index_path = self.root / "index.json"

    def create(self) -> None:
        """Make the directories and the marker.

        Raises
        ------
        InputError
            RESULTS is a file, cannot be written, or is a non-empty directory that is not an
            audit's results (it is never written into).
        """
        if self.root.exists() and not self.root.is_dir():
            raise InputError(f"{self.root}: exists and is not a directory")
        if self.root.is_dir() and output_kind(self.root) != "audit":
            names = set(os.listdir(self.root))
            legacy = (self.tasks_dir.is_dir() and names <= {"tasks", "index.json", ".lock", MARKER})  # fmt: skip
            if names and not legacy:
                raise InputError(f"{self.root}: holds files that are not an audit's results; give a new or empty directory")  # fmt: skip
        try:
            self.tasks_dir.mkdir(parents=True, exist_ok=True)
            if output_kind(self.root) != "audit":
                write_marker(self.root, "audit")
        except OSError as exc:
            raise InputError(f"{self.root}: cannot write here: {exc.strerror or exc}") from None

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        """Hold ``RESULTS/.lock`` for the body: one audit at a time writes here.

        Raises
        ------
        InputError
            Another process holds it (the message names its pid).
        """
        path = self.root / ".lock"
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise InputError(f"{self.root}: cannot write here: {exc.strerror or exc}") from None
        try:
            if fcntl is not None:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except OSError:
                    other = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
                    raise InputError(f"{self.root}: another audit is running on it (pid {other}); wait for it or give another --out") from None  # fmt: skip
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            yield
        finally:
            os.close(fd)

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
        """A whole, untouched record of this format (and of ``key``): :func:`record_problem`."""
        return record_problem(record, key) is None

    def check(self, key: str) -> tuple[dict[str, Any] | None, str | None]:
        """``(record, None)`` for a trusted record of ``key``; ``(None, why)`` for a damaged
        one; ``(None, None)`` when there is none."""
        path = self.path(key)
        if not path.exists():
            return None, None
        try:
            if not path.is_file():  # a link to /dev/zero or a FIFO would be read without end
                return None, "not a regular file"
            if path.stat().st_size > MAX_RECORD_BYTES:
                return None, f"larger than {MAX_RECORD_BYTES:,} bytes"
            record = json.loads(path.read_text(encoding="utf-8"))
        except OSError as exc:
            return None, f"cannot be read: {exc.strerror or exc}"
        except (ValueError, RecursionError):  # UnicodeDecodeError is a ValueError
            return None, "not whole JSON"
        problem = record_problem(record, key)
        return (None, problem) if problem else (record, None)

    def load(self, key: str) -> dict[str, Any] | None:
        """The record of ``key``, or None if it is missing, unreadable, not whole or damaged."""
        return self.check(key)[0]

    @staticmethod
    def is_done(record: dict[str, Any] | None) -> bool:
        """A record a new run keeps: a result, or an error that would happen again."""
        if record is None:
            return False
        return record["status"] == "ok" or bool(record["error"].get("final"))

    def write(self, record: Mapping[str, Any]) -> None:
        """Write one record atomically under its key, with its checksum (``tasks/`` made as
        needed)."""
        rec = _plain(dict(record))
        rec["checksum"] = record_checksum(rec)
        atomic_write_json(self.path(str(record["key"])), rec)

    def records(self, keys: Iterable[str] | None = None) -> Iterator[dict[str, Any]]:
        """Every record (of ``keys``, or all present), in key order; missing ones skipped.

        Raises
        ------
        InputError
            A record is damaged (named, with why): it is never trusted.
        """
        for key in self.keys() if keys is None else keys:
            rec, problem = self.check(str(key))
            if problem:
                raise InputError(f"{self.path(str(key))}: damaged audit record ({problem}); run the audit again to redo it")  # fmt: skip
            if rec is not None:
                yield rec

    def write_index(self, index: Mapping[str, Any]) -> None:
        """Write the manifest atomically (RESULTS made as needed)."""
        atomic_write_json(self.index_path, _plain(dict(index)))

    def load_index(self) -> dict[str, Any] | None:
        """The manifest, or None when there is none (an audit that did not finish).

        Raises
        ------
        InputError
            ``index.json`` is there but damaged (not JSON, tasks that are not record keys,
            parameters that are not a mapping): a report must not guess which records count.
        """
        if not self.index_path.exists():
            return None
        problem = None
        try:
            if not self.index_path.is_file() or self.index_path.stat().st_size > MAX_RECORD_BYTES << 4:  # fmt: skip
                problem = "not a regular file of a manifest's size"
            else:
                index = json.loads(self.index_path.read_text(encoding="utf-8"))
        except OSError as exc:
            problem = f"cannot be read: {exc.strerror or exc}"
        except (ValueError, RecursionError):
            problem = "not whole JSON"
        if problem is None:
            if not isinstance(index, dict) or index.get("format") != INDEX_FORMAT:
                problem = f"not a manifest of this format ({INDEX_FORMAT})"
            elif not isinstance(index.get("tasks"), list) or not all(isinstance(r, dict) and isinstance(r.get("key"), str) and _KEY.fullmatch(r["key"]) for r in index["tasks"]):  # fmt: skip
                problem = "its tasks are not record keys"
            elif not isinstance(index.get("params"), dict):
                problem = "its params are not a mapping"
        if problem:
            raise InputError(f"{self.index_path}: damaged audit manifest ({problem}); run the audit again to rewrite it")  # fmt: skip
        return index

    def remove_stale_temporaries(self, older_than_s: float = 60.0) -> int:
        """Delete temporary files a killed audit left behind; return how many.

        Called with the lock held, so no other audit is writing: every temporary file is
        a leftover (``older_than_s`` guards writers that do not take the lock).
        """
        if not self.tasks_dir.is_dir():
            return 0
        now, removed = time.time(), 0
        for p in [*self.tasks_dir.glob(".*.tmp"), *self.root.glob(".index.json.*.tmp")]:
            try:
                if now - p.stat().st_mtime > older_than_s:
                    p.unlink()
                    removed += 1
            except OSError:
                pass
        return removed


# --------------------------------------------------------------------------------------
# Totals and the manifest
# --------------------------------------------------------------------------------------


def _error_entry(rec: Mapping[str, Any]) -> dict[str, Any]:
    return {
        "input": rec["input"]["spec"],
        "half_angle_deg": rec["params"]["half_angle_deg"],
        "key": rec["key"],
        **rec["error"],
    }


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
    pairs = unexplained = ok = 0
    angles: set[float] = set()
    errors = []
    per_shape: dict[str, dict[str, Any]] = {}
    cpu = 0.0
    for rec in records:
        inp = rec["input"]
        ident = f"{inp['kind']}:{inp['name']}:{inp['sha256']}"
        angles.add(float(rec["params"]["half_angle_deg"]))
        secs = float((rec.get("timing") or {}).get("total_s") or 0.0)
        cpu += secs
        entry = per_shape.setdefault(ident, {"input": inp["spec"], "tasks": 0, "seconds": 0.0})
        entry["tasks"] += 1
        entry["seconds"] += secs
        if rec["status"] != "ok":
            errors.append(_error_entry(rec))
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
        "shapes": len(per_shape),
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


def index_document(tasks: Sequence[AuditTask], store: ResultsStore, records: Mapping[str, dict[str, Any]], started: str) -> dict[str, Any]:  # fmt: skip
    """The manifest ``index.json`` of an audit: its tasks, their status and the totals."""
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
