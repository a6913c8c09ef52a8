"""The record store of every resumable command: one checksummed JSON record per task.

``RESULTS/tasks/<key>.json`` holds the record of each task, written atomically
(:func:`dualgrasp._files.atomic_write_json`) as the task completes; ``RESULTS/index.json``
lists the tasks of the last run (the manifest of expected records), written when a run
starts and again when it ends. The planar audit (:mod:`dualgrasp.audit.store`) and the mesh
audit (:mod:`dualgrasp.mesh.audit`) are two :class:`RecordSchema` of this one store.

Trust
    Each record carries ``checksum``, the SHA-256 of the rest of it (:func:`record_checksum`),
    and its identity (the input's kind, name and digest, every parameter, the version), from
    which its key, and so its file name, is derived (:func:`identity_key`). A record is
    trusted only when its file is a regular file of bounded size, its JSON is whole and
    holds no ``NaN`` or ``Infinity``, the checksum matches, the key matches its identity and
    file name, and every field the reports read has its type (:meth:`RecordSchema.problem`).
    A damaged record is named in a warning and redone by a resumed run, and refused (one
    line) by a report. A swapped record fails its key; a deleted one that the index lists as
    done is named (:meth:`RecordStore.expected`). The index carries its own checksum and is
    a list of what to expect, never a source of totals: those are recomputed from the
    verified records.
Lock
    While a run writes, it holds an exclusive ``flock`` on the results directory itself (and
    writes its pid to ``RESULTS/.lock`` for the message): the kernel releases it when the
    process ends, however it ends, and deleting ``.lock`` does not defeat it.

Examples
--------
>>> import tempfile
>>> schema = RecordSchema(kind="audit", record_format="demo-record/1", index_format="demo-index/1")
>>> store = RecordStore(tempfile.mkdtemp(), schema)
>>> store.create()
>>> rec = schema.new_record({"kind": "builtin", "name": "box", "sha256": ""}, {"deg": 30.0}, "0")
>>> store.write({**rec, "status": "ok"})
>>> store.check(rec["key"])[0]["status"], store.check("0" * 32)
('ok', (None, None))
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import stat
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dualgrasp._files import (
    atomic_write_json,
    kind_name,
    output_kind,
    results_problem,
    write_marker,
)
from dualgrasp._plain import plain as _plain
from dualgrasp.config import MAX_RECORD_BYTES
from dualgrasp.errors import InputError

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: no lock
    fcntl = None  # type: ignore[assignment]

__all__ = ["RecordSchema", "RecordStore", "record_checksum", "identity_key", "read_json_file"]

#: A task key (:func:`identity_key`): 32 hex digits, a file name.
KEY = re.compile(r"[0-9a-f]{32}")


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)


def identity_key(input_id: Mapping[str, Any], params: Mapping[str, Any], version: str, record_format: str) -> str:  # fmt: skip
    """The key of a task: a hash of the input's ``kind``, ``name`` and ``sha256``, the
    parameters, the version and the record format (the same task always has the same key;
    a record's key is checked against the identity it carries).

    Examples
    --------
    >>> k = identity_key({"kind": "builtin", "name": "box", "sha256": ""}, {"deg": 30}, "0", "f/1")
    >>> len(k), k == identity_key({"kind": "builtin", "name": "box", "sha256": ""}, {"deg": 31}, "0", "f/1")
    (32, False)
    """
    ident = {
        "format": record_format,
        "version": version,
        "input": {k: input_id[k] for k in ("kind", "name", "sha256")},
        "params": dict(params),
    }
    return hashlib.sha256(_canonical(ident).encode()).hexdigest()[:32]


def record_checksum(record: Mapping[str, Any]) -> str:
    """SHA-256 of a record's content: its canonical JSON (keys sorted) without ``checksum``.

    Written into each record by :meth:`RecordStore.write` and checked whenever a record is
    read: an edited number or type changes it. It detects damage and hand edits, not a
    forger (who can recompute it), so records are also checked field by field.

    Examples
    --------
    >>> a = record_checksum({"x": 1.5, "y": [1, 2]})
    >>> a == record_checksum({"y": [1, 2], "x": 1.5, "checksum": "old"})
    True
    >>> a == record_checksum({"x": 1.25, "y": [1, 2]})
    False
    """
    body = {k: v for k, v in record.items() if k != "checksum"}
    return hashlib.sha256(_canonical(body).encode()).hexdigest()


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def read_json_file(path: Path, limit: int) -> tuple[Any, str | None]:
    """``(data, None)`` for a regular file of at most ``limit`` bytes holding whole JSON
    without ``NaN``/``Infinity``; ``(None, why)`` otherwise. A link to ``/dev/zero`` or a
    FIFO is never read (the file is checked with ``lstat`` and opened non-blocking, without
    following a link)."""
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode):
            return None, "not a regular file"
        if st.st_size > limit:
            return None, f"larger than {limit:,} bytes"
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0))  # fmt: skip
        with os.fdopen(fd, "rb") as fh:
            raw = fh.read(limit + 1)
    except OSError as exc:
        return None, f"cannot be read: {exc.strerror or exc}"
    if len(raw) > limit:
        return None, f"larger than {limit:,} bytes"
    try:
        return json.loads(raw.decode("utf-8"), parse_constant=_no_constant), None
    except (ValueError, RecursionError):  # UnicodeDecodeError is a ValueError
        return None, "not whole JSON"


@dataclass(frozen=True)
class RecordSchema:
    """What one resumable command's records and index are.

    Attributes
    ----------
    kind : str
        The results directory's kind (its marker, :data:`dualgrasp._files.RESULTS_ENTRIES`).
    record_format, index_format : str
        The ``format`` of each record and of ``index.json``.
    fields : callable(record) -> str or None, optional
        The first field the reports read that has not its type (None: all have).
    noun : str
        What the messages call a run (``"audit"``, ``"mesh audit"``).
    max_bytes : int
        A record file larger than this is damaged and is not read.
    """

    kind: str
    record_format: str
    index_format: str
    fields: Callable[[dict[str, Any]], str | None] | None = None
    noun: str = "audit"
    max_bytes: int = MAX_RECORD_BYTES

    def key_of(self, input_id: Mapping[str, Any], params: Mapping[str, Any], version: str) -> str:
        """:func:`identity_key` in this schema's record format."""
        return identity_key(input_id, params, version, self.record_format)

    def new_record(self, input_id: Mapping[str, Any], params: Mapping[str, Any], version: str) -> dict[str, Any]:  # fmt: skip
        """The identity part of a record: format, version, key, input and params."""
        return {
            "format": self.record_format,
            "version": version,
            "key": self.key_of(input_id, params, version),
            "input": dict(input_id),
            "params": dict(params),
        }

    def problem(self, record: Any, key: str | None = None) -> str | None:
        """Why ``record`` is not a whole, untouched record (of ``key``, when given); None if
        it is. Checked in turn: the format, the key against the file's name, the checksum,
        the fields (:attr:`fields`), the key against the identity the record carries."""
        if not isinstance(record, dict) or record.get("format") != self.record_format:
            return f"not a record of this format ({self.record_format})"
        if key is not None and record.get("key") != key:
            return "its key is not its file's name"
        if record.get("checksum") != record_checksum(record):
            return "its checksum does not match its content"
        problem = self.fields(record) if self.fields is not None else None
        if problem:
            return problem
        inp, params, version = record.get("input"), record.get("params"), record.get("version")
        if not isinstance(inp, dict) or not all(isinstance(inp.get(k), str) for k in ("kind", "name", "sha256")):  # fmt: skip
            return "input is not an input's identity"
        if not isinstance(params, dict):
            return "params is not a mapping"
        if not isinstance(version, str):
            return "its key does not match its input and parameters"
        if record.get("key") != self.key_of(inp, params, version):
            return "its key does not match its input and parameters"
        return None


class RecordStore:
    """A results directory: ``tasks/<key>.json`` (one record per task) and ``index.json``.

    Records are written atomically, so a reader (or a resumed run) sees a whole record or
    none; temporary files are hidden (``.<key>.json.*.tmp``) and never taken for records.
    Each is written with its checksum and read only if :meth:`RecordSchema.problem` finds
    none.

    Parameters
    ----------
    root : path
        The results directory.
    schema : RecordSchema
    """

    def __init__(self, root: str | os.PathLike[str], schema: RecordSchema) -> None:
        self.root = Path(root)
        self.schema = schema
        self.tasks_dir = self.root / "tasks"
        self.index_path = self.root / "index.json"

    # -- the directory ------------------------------------------------------------------

    def require(self) -> None:
        """Raise InputError unless the results directory exists (for reading it).

        Examples
        --------
        >>> import tempfile
        >>> f = Path(tempfile.mkdtemp()) / "r.json"
        >>> _ = f.write_text("{}")
        >>> RecordStore(f, RecordSchema("audit", "t", "i")).require()
        Traceback (most recent call last):
        ...
        dualgrasp.errors.InputError: ...r.json: is a file, not a results directory (the directory a run wrote with --out)
        """
        if self.root.is_dir():
            found = output_kind(self.root)
            if found is not None and found != self.schema.kind:  # not damaged: another kind
                raise InputError(f"{self.root}: holds {kind_name(found)}, not {kind_name(self.schema.kind)}")  # fmt: skip
            return
        if self.root.exists() or self.root.is_symlink():
            what = "a file" if self.root.is_file() else "not a directory"
            raise InputError(f"{self.root}: is {what}, not a results directory (the directory a run wrote with --out)")  # fmt: skip
        raise InputError(f"{self.root}: no such results directory")

    def create(self) -> None:
        """Make the directories and the marker.

        Raises
        ------
        InputError
            RESULTS is a file, cannot be written, or is a non-empty directory that is not
            this kind's results (:func:`dualgrasp._files.results_problem`: never written into).
        """
        why = results_problem(self.root, self.schema.kind)
        if why:
            raise InputError(f"{self.root}: {why}")
        try:
            self.tasks_dir.mkdir(parents=True, exist_ok=True)
            if output_kind(self.root) != self.schema.kind:
                write_marker(self.root, self.schema.kind)
        except OSError as exc:
            raise InputError(f"{self.root}: cannot write here: {exc.strerror or exc}") from None

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        """Hold an exclusive lock on RESULTS for the body: one run at a time writes here.

        The lock is on the directory itself (``flock``), so a deleted ``.lock`` file does
        not let a second run in; ``.lock`` holds the pid of the holder, for the message.

        Raises
        ------
        InputError
            Another process holds it (the message names its pid).
        """
        try:
            dir_fd = os.open(self.root, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        except OSError as exc:
            raise InputError(f"{self.root}: cannot write here: {exc.strerror or exc}") from None
        try:
            if fcntl is not None:
                try:
                    fcntl.flock(dir_fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except OSError:
                    raise InputError(f"{self.root}: another {self.schema.noun} is running on it (pid {self._holder()}); wait for it or give another --out") from None  # fmt: skip
            try:
                fd = os.open(self.root / ".lock", os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o644)  # fmt: skip
            except OSError as exc:
                raise InputError(f"{self.root}: cannot write here: {exc.strerror or exc}") from None
            try:
                os.ftruncate(fd, 0)
                os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            finally:
                os.close(fd)
            yield
        finally:
            os.close(dir_fd)

    def _holder(self) -> str:
        """The pid holding the lock: the kernel's (``/proc/locks``, by the directory's
        device and inode), else what ``.lock`` says, else ``?``."""
        with contextlib.suppress(OSError, ValueError):
            st = os.stat(self.root)
            me = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
            with open("/proc/locks", encoding="ascii", errors="replace") as fh:
                for line in fh:
                    f = line.split()
                    if len(f) > 5 and f[1] == "FLOCK" and f[5] == me:
                        return f[4]
        data = None
        with contextlib.suppress(OSError):
            st = os.lstat(self.root / ".lock")
            if stat.S_ISREG(st.st_mode):
                with open(self.root / ".lock", "rb") as fh:
                    data = fh.read(32).decode(errors="replace").strip()
        return data if data and data.isdigit() else "?"

    # -- records ------------------------------------------------------------------------

    def path(self, key: str) -> Path:
        """Where the record of ``key`` lives."""
        return self.tasks_dir / f"{key}.json"

    def keys(self) -> list[str]:
        """Keys of the record files present (sorted; not checked)."""
        if not self.tasks_dir.is_dir():
            return []
        return sorted(p.stem for p in self.tasks_dir.glob("*.json") if not p.name.startswith("."))

    def check(self, key: str) -> tuple[dict[str, Any] | None, str | None]:
        """``(record, None)`` for a trusted record of ``key``; ``(None, why)`` for a damaged
        one; ``(None, None)`` when there is none."""
        path = self.path(key)
        if not os.path.lexists(path):
            return None, None
        record, why = read_json_file(path, self.schema.max_bytes)
        if why:
            return None, why
        problem = self.schema.problem(record, key)
        return (None, problem) if problem else (record, None)

    def load(self, key: str) -> dict[str, Any] | None:
        """The record of ``key``, or None if it is missing, unreadable, not whole or damaged."""
        return self.check(key)[0]

    def write(self, record: Mapping[str, Any]) -> None:
        """Write one record atomically under its key, with its checksum."""
        rec = _plain(dict(record))
        rec["checksum"] = record_checksum(rec)
        atomic_write_json(self.path(str(record["key"])), rec)

    def damaged(self, key: str, problem: str) -> InputError:
        """The one-line error of a damaged record."""
        noun = self.schema.noun
        return InputError(f"{self.path(key)}: damaged {noun} record ({problem}); run the {noun} again to redo it")  # fmt: skip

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
                raise self.damaged(str(key), problem)
            if rec is not None:
                yield rec

    # -- the index ----------------------------------------------------------------------

    def write_index(self, index: Mapping[str, Any]) -> None:
        """Write the index atomically, with its checksum."""
        doc = _plain(dict(index))
        doc["checksum"] = record_checksum(doc)
        atomic_write_json(self.index_path, doc)

    def load_index(self) -> dict[str, Any] | None:
        """The index, or None when there is none.

        Raises
        ------
        InputError
            ``index.json`` is there but damaged (not whole JSON, a checksum that does not
            match, tasks that are not record keys): a report must not guess which records
            count.
        """
        if not os.path.lexists(self.index_path):
            return None
        index, problem = read_json_file(self.index_path, MAX_RECORD_BYTES << 4)
        if problem is None:
            if not isinstance(index, dict) or index.get("format") != self.schema.index_format:
                problem = f"not a manifest of this format ({self.schema.index_format})"
            elif "checksum" in index and index["checksum"] != record_checksum(index):
                problem = "its checksum does not match its content"
            elif not isinstance(index.get("tasks"), list) or not all(isinstance(r, dict) and isinstance(r.get("key"), str) and KEY.fullmatch(r["key"]) for r in index["tasks"]):  # fmt: skip
                problem = "its tasks are not record keys"
            elif not isinstance(index.get("params"), dict):
                problem = "its params are not a mapping"
        if problem:
            noun = self.schema.noun
            raise InputError(f"{self.index_path}: damaged {noun} manifest ({problem}); run the {noun} again to rewrite it")  # fmt: skip
        return index

    def expected(self, index: Mapping[str, Any]) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:  # fmt: skip
        """The records the index lists, verified; and its rows with no record yet.

        Raises
        ------
        InputError
            A listed record is damaged, or is missing although the index says the run
            wrote it (deleted since): named, never skipped.
        """
        found, unfinished = [], []
        for row in index["tasks"]:
            rec, problem = self.check(row["key"])
            if problem:
                raise self.damaged(row["key"], problem)
            if rec is None:
                if row.get("status") is not None:
                    what = row.get("input", "a task")
                    noun = self.schema.noun
                    raise InputError(f"{self.path(row['key'])}: the record of {what} is missing, though the {noun}'s manifest lists it as written; run the {noun} again to redo it")  # fmt: skip
                unfinished.append(dict(row))
            else:
                found.append(rec)
        return found, unfinished

    def remove_stale_temporaries(self, older_than_s: float = 60.0) -> int:
        """Delete temporary files a killed run left behind; return how many.

        Called with the lock held, so no other run is writing: every temporary file is a
        leftover (``older_than_s`` guards writers that do not take the lock).
        """
        if not self.tasks_dir.is_dir():
            return 0
        now, removed = time.time(), 0
        for p in [*self.tasks_dir.glob(".*.tmp"), *self.root.glob(".index.json.*.tmp")]:
            try:
                st = os.lstat(p)
                if stat.S_ISREG(st.st_mode) and now - st.st_mtime > older_than_s:
                    p.unlink()
                    removed += 1
            except OSError:
                pass
        return removed
