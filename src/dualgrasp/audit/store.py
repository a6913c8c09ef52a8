"""An audit's results directory: one record per task, the manifest, and their totals.

``RESULTS/tasks/<key>.json`` holds the record of each task, written atomically
(:func:`dualgrasp._files.atomic_write_json`: temporary file, fsync, ``os.replace``) as the
task completes; ``RESULTS/index.json`` (the manifest, :func:`index_document`) is written
atomically when an audit ends. :func:`summarise_records` totals any list of records.

Examples
--------
>>> summarise_records([])["pairs"], INDEX_FORMAT
(0, 'dualgrasp-audit-index/1')
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from dualgrasp import __version__
from dualgrasp._files import atomic_write_json
from dualgrasp._plain import plain as _plain
from dualgrasp.audit.tasks import RECORD_FORMAT, AuditTask
from dualgrasp.errors import InputError

__all__ = ["INDEX_FORMAT", "ResultsStore", "summarise_records", "index_document"]

INDEX_FORMAT = "dualgrasp-audit-index/1"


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
        """Write one record atomically under its key (``tasks/`` made as needed)."""
        atomic_write_json(self.path(str(record["key"])), _plain(dict(record)))

    def records(self, keys: Iterable[str] | None = None) -> Iterator[dict[str, Any]]:
        """Every valid record (of ``keys``, or all present), in key order."""
        for key in self.keys() if keys is None else keys:
            rec = self.load(key)
            if rec is not None:
                yield rec

    def write_index(self, index: Mapping[str, Any]) -> None:
        """Write the manifest atomically (RESULTS made as needed)."""
        atomic_write_json(self.index_path, _plain(dict(index)))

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
