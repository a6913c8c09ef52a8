"""An audit's results directory: one record per task, the manifest, and their totals.

``RESULTS/tasks/<key>.json`` holds the record of each task, written atomically
(:func:`dualgrasp._files.atomic_write_json`: temporary file, fsync, ``os.replace``) as the
task completes; ``RESULTS/index.json`` (the manifest, :func:`index_document`) is written
atomically when an audit ends. :func:`summarise_records` totals any list of records.

Trust and lock
    The store is :class:`dualgrasp._store.RecordStore` with the planar audit's
    :data:`SCHEMA`: each record carries its checksum and identity, is trusted only when
    :func:`record_problem` finds nothing, and is named and redone when damaged; a run holds
    a lock on the directory itself, so a second audit on the same RESULTS is refused in one
    line even when ``.lock`` was deleted; ``RESULTS/.dualgrasp-output`` marks the directory
    as an audit's (:mod:`dualgrasp._files`), and a directory holding anything else is never
    written into. ``index.json`` lists the tasks of the last run (written when it starts
    and when it ends): a record it lists as written and that is gone is named by a report.

Examples
--------
>>> summarise_records([])["pairs"], INDEX_FORMAT
(0, 'dualgrasp-audit-index/1')
"""

from __future__ import annotations

import datetime as _dt
import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

from dualgrasp import __version__
from dualgrasp._store import RecordSchema, RecordStore
from dualgrasp.audit.tasks import RECORD_FORMAT, AuditTask

__all__ = ["INDEX_FORMAT", "SCHEMA", "ResultsStore", "record_problem", "summarise_records", "index_document", "utc_now"]  # fmt: skip

INDEX_FORMAT = "dualgrasp-audit-index/1"


# --------------------------------------------------------------------------------------
# What a record must be
# --------------------------------------------------------------------------------------


def utc_now() -> str:
    """The time now in UTC, ISO 8601 to the second (``2026-12-25T11:10:34Z``): the same
    clock reading gives the same text in every time zone."""
    return _dt.datetime.now(tz=_dt.UTC).replace(microsecond=0).isoformat().replace("+00:00", "Z")


def _is_int(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool) and x >= 0


def _is_num(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _counts(d: Any) -> bool:
    return isinstance(d, dict) and all(isinstance(k, str) and _is_int(v) for k, v in d.items())


_INPUT_FIELDS = {"spec": str, "kind": str, "name": str, "sha256": str}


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


#: The planar audit's records and manifest in the one record store.
SCHEMA = RecordSchema(kind="audit", record_format=RECORD_FORMAT, index_format=INDEX_FORMAT, fields=_field_problem, noun="audit")  # fmt: skip


def record_problem(record: Any, key: str | None = None) -> str | None:
    """Why ``record`` is not a whole, untouched record (of ``key``, when given); None if it is.

    Checked in turn (:meth:`dualgrasp._store.RecordSchema.problem`): the format, the key
    (the file's name, and the hash of the record's identity:
    :func:`~dualgrasp.audit.tasks.identity_key`), the checksum
    (:func:`~dualgrasp.audit.tasks.record_checksum`) and the type of every field read by
    the totals and the reports.

    Examples
    --------
    >>> record_problem({"format": "x"})
    'not a record of this format (dualgrasp-audit-record/2)'
    """
    return SCHEMA.problem(record, key)


class ResultsStore(RecordStore):
    """The planar audit's results directory: :class:`dualgrasp._store.RecordStore` with
    :data:`SCHEMA` (``tasks/<key>.json``, ``index.json``, the lock).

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
        super().__init__(root, SCHEMA)

    @staticmethod
    def valid(record: Any, key: str | None = None) -> bool:
        """A whole, untouched record of this format (and of ``key``): :func:`record_problem`."""
        return record_problem(record, key) is None

    @staticmethod
    def is_done(record: dict[str, Any] | None) -> bool:
        """A record a new run keeps: a result, or an error that would happen again."""
        if record is None:
            return False
        return record["status"] == "ok" or bool(record["error"].get("final"))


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


def index_document(tasks: Sequence[AuditTask], store: ResultsStore, records: Mapping[str, dict[str, Any]], started: str, *, finished: bool = True) -> dict[str, Any]:  # fmt: skip
    """The manifest ``index.json`` of an audit: its tasks, their status and the totals
    (a cache for people reading the file: reports recompute them from the records).
    ``finished=False`` for the manifest written when a run starts."""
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
        "finished": utc_now() if finished else None,
        "params": {k: v for k, v in first.items() if k != "half_angle_deg"},
        "tasks": rows,
        "summary": summarise_records([r for r in (records.get(t.key) for t in tasks) if r]),
    }
