"""Writing files and directories safely: atomically, and never over what is not ours.

The one implementation behind every file dualgrasp writes for others to read: the audit's
records and manifest (:mod:`dualgrasp.audit.store`), the report directories
(:mod:`dualgrasp.report.writer`) and the command line's output files
(:mod:`dualgrasp.cli._common`).

Atomic writes
    A file is written to a hidden temporary name beside it (``.<name>.<random>.tmp``, never
    taken for a result: the audit's store removes such leftovers), made readable (``0o644``:
    ``mkstemp`` makes it private), flushed and fsynced, then renamed over the target with
    ``os.replace``; on any exception, KeyboardInterrupt included, the temporary file is
    removed and the target left as it was. A directory is built under a hidden temporary
    name (``.<name>.<random>.tmp``) and swapped in the same way (:func:`atomic_directory`).

What may be replaced (:func:`check_output_dir`, the rules of ``--out``)
    Every directory dualgrasp writes holds a marker, :data:`MARKER` (``.dualgrasp-output``,
    JSON with the kind: ``report`` or ``audit``). An existing ``--out`` is replaced only
    when it holds a report marker or is empty; anything else is refused in one line
    (``--force`` replaces it: the marker is written into it just before the swap). Never,
    even with ``--force``: ``/``, the home directory or a directory above it, the working
    directory or one above it, a mount point, a symbolic link, a directory holding an input
    (or inside an input directory). Where the output goes must be writable, with
    :data:`MIN_FREE_BYTES` free: this is probed before any analysis runs.

Leftovers of a killed run
    The temporary directory's marker is locked (``fcntl.flock``) while it is built, so the
    next :func:`atomic_directory` for the same target removes every ``.<name>.*.tmp`` whose
    lock is free (its writer is gone) and every ``.<name>.*.old`` (a replaced output a
    killed run had not yet deleted).

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> atomic_write_json(d / "sub" / "a.json", {"x": [1, 2.5]})
>>> print((d / "sub" / "a.json").read_text(), end="")
{
 "x": [
  1,
  2.5
 ]
}
>>> with atomic_directory(d / "rep") as tmp:
...     atomic_write_text(tmp / "index.html", "<p>hi</p>")
>>> sorted(p.name for p in (d / "rep").iterdir()), sorted(p.name for p in d.iterdir())
(['.dualgrasp-output', 'index.html'], ['rep', 'sub'])
>>> output_kind(d / "rep"), output_kind(d / "sub")
('report', None)
"""

from __future__ import annotations

import contextlib
import errno
import glob
import json
import os
import shutil
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from dualgrasp.config import OUTPUT_MIN_FREE_BYTES
from dualgrasp.errors import InputError

try:  # POSIX; elsewhere leftovers are cleaned by age only
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

__all__ = [
    "FILE_MODE",
    "DIR_MODE",
    "MARKER",
    "MARKER_FORMAT",
    "MIN_FREE_BYTES",
    "json_text",
    "atomic_write_bytes",
    "atomic_write_text",
    "atomic_write_json",
    "atomic_directory",
    "output_kind",
    "write_marker",
    "check_output_dir",
    "adopt_output_dir",
    "describe_os_error",
]

#: Permissions of what is written: results and reports are meant to be read.
FILE_MODE = 0o644
DIR_MODE = 0o755
#: The file inside every directory dualgrasp writes: what makes it replaceable.
MARKER = ".dualgrasp-output"
MARKER_FORMAT = "dualgrasp-output/1"
#: Kinds of output a report may replace (an audit's results are never replaced).
REPORT_KINDS = frozenset({"report"})
#: Free space required where an output goes (:data:`dualgrasp.config.OUTPUT_MIN_FREE_BYTES`).
MIN_FREE_BYTES = OUTPUT_MIN_FREE_BYTES
#: Bytes written and fsynced by the probe (a full file system refuses them).
_PROBE_BYTES = 4096


def json_text(data: Any) -> str:
    """The JSON text of every file dualgrasp writes: indent 1, keys in order, a final newline.

    Non-finite numbers are refused (ValueError): convert them first
    (:func:`dualgrasp._plain.plain` makes them null).
    """
    return json.dumps(data, indent=1, allow_nan=False) + "\n"


def describe_os_error(exc: OSError) -> str:
    """An OSError as one line: ``<path>: <reason>`` (the reason alone when no path)."""
    reason = exc.strerror or (errno.errorcode.get(exc.errno or 0) if exc.errno else None) or str(exc) or type(exc).__name__  # fmt: skip
    where = exc.filename if exc.filename is not None else None
    if where is not None and exc.filename2 is not None:
        where = f"{where} -> {exc.filename2}"
    return f"{where}: {reason}" if where is not None else reason


def _write(path: str | os.PathLike[str], data: bytes | str, mode: int) -> None:
    """Write ``data`` (text as UTF-8) to a temporary file beside ``path``, fsync, rename it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        if hasattr(os, "fchmod"):
            os.fchmod(fd, mode)  # mkstemp makes it private
        else:  # pragma: no cover - Windows before Python 3.13
            os.chmod(tmp, mode)
        binary = isinstance(data, bytes)
        with os.fdopen(fd, "wb" if binary else "w", encoding=None if binary else "utf-8") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes, *, mode: int = FILE_MODE) -> None:  # fmt: skip
    """Write ``data`` to ``path`` atomically (parent directories made as needed).

    Raises
    ------
    OSError
        The directory cannot be made or written; ``path`` is then unchanged.
    """
    _write(path, bytes(data), mode)


def atomic_write_text(path: str | os.PathLike[str], text: str, *, mode: int = FILE_MODE) -> None:  # fmt: skip
    """Write ``text`` (UTF-8) to ``path`` atomically (parent directories made as needed).

    Raises
    ------
    OSError
        The directory cannot be made or written; ``path`` is then unchanged.
    """
    _write(path, str(text), mode)


def atomic_write_json(path: str | os.PathLike[str], data: Any, *, mode: int = FILE_MODE) -> None:  # fmt: skip
    """Write ``data`` as :func:`json_text` to ``path`` atomically.

    Raises
    ------
    ValueError
        ``data`` holds a non-finite number (nothing is written).
    OSError
        The directory cannot be made or written; ``path`` is then unchanged.
    """
    _write(path, json_text(data), mode)


# --------------------------------------------------------------------------------------
# Markers: what dualgrasp wrote
# --------------------------------------------------------------------------------------


def output_kind(directory: str | os.PathLike[str]) -> str | None:
    """The kind in ``directory``'s marker (``"report"``, ``"audit"``), or None if unmarked
    (a report written before markers, by its files and summary, is ``"report"``)."""
    try:
        with open(Path(directory) / MARKER, "rb") as fh:
            data = json.loads(fh.read(4096))
    except (OSError, ValueError):
        return "report" if Path(directory).is_dir() and _legacy_report(Path(directory)) else None
    if not isinstance(data, dict) or data.get("format") != MARKER_FORMAT:
        return None
    kind = data.get("kind")
    return kind if isinstance(kind, str) else None


#: What a report held before markers existed (dualgrasp 0.1.0's reports, e.g. the committed
#: ``reports/paper``): recognised as a previous report by these names and its summary.
_LEGACY_REPORT = frozenset({"index.html", "report.md", "summary.json", "figures"})


def _legacy_report(directory: Path) -> bool:
    """A report written before markers: only a report's files, and dualgrasp's summary."""
    names = set(_entries(directory))
    if not names or not names <= _LEGACY_REPORT or "summary.json" not in names:
        return False
    try:
        with open(directory / "summary.json", "rb") as fh:
            data = json.loads(fh.read(32 << 20))
    except (OSError, ValueError, RecursionError):
        return False
    return isinstance(data, dict) and any(
        str(data.get(k, "")).startswith("dualgrasp") for k in ("generator", "title")
    )


def _marker_bytes(kind: str) -> bytes:
    from dualgrasp import __version__

    return json_text({"format": MARKER_FORMAT, "kind": kind, "version": __version__}).encode()


def write_marker(directory: str | os.PathLike[str], kind: str) -> None:
    """Write the marker saying ``directory`` is a dualgrasp output of ``kind``."""
    atomic_write_bytes(Path(directory) / MARKER, _marker_bytes(kind))


def _entries(directory: Path) -> list[str]:
    try:
        return os.listdir(directory)
    except OSError:
        return []


# --------------------------------------------------------------------------------------
# The rules of --out
# --------------------------------------------------------------------------------------


def _is_within(path: Path, root: Path) -> bool:
    """``path`` is ``root`` or below it (both resolved)."""
    return path == root or root in path.parents


def _protected(target: Path) -> str | None:
    """Why ``target`` must never be replaced, whatever the options; None if it may be."""
    real = target.resolve()
    if real == Path(real.anchor):
        return "is the root directory"
    cwd = Path.cwd().resolve()
    if _is_within(cwd, real):
        return "is the working directory" if real == cwd else "holds the working directory"
    try:
        home = Path.home().resolve()
    except (KeyError, RuntimeError):  # pragma: no cover - no home directory
        home = None
    if home is not None and _is_within(home, real):
        return "is the home directory" if real == home else "holds the home directory"
    if target.exists() and os.path.ismount(real):
        return "is a mount point"
    return None


def _nearest_existing(path: Path) -> Path:
    """``path`` or the closest of its ancestors that exists."""
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def _probe(directory: Path) -> None:
    """Write, fsync and remove a small file in ``directory``; InputError if that fails or if
    less than :data:`MIN_FREE_BYTES` is free."""
    try:
        st = os.statvfs(directory)
        free = st.f_bavail * st.f_frsize
    except (OSError, AttributeError):  # pragma: no cover - no statvfs
        free = None
    if free is not None and free < MIN_FREE_BYTES:
        raise InputError(f"{directory}: no space left for the output ({free:,} bytes free, {MIN_FREE_BYTES:,} needed)")  # fmt: skip
    try:
        fd, tmp = tempfile.mkstemp(prefix=".dualgrasp-probe.", suffix=".tmp", dir=directory)
    except OSError as exc:
        raise InputError(f"{directory}: cannot write here: {exc.strerror or exc}") from None
    try:
        os.write(fd, b"\0" * _PROBE_BYTES)
        os.fsync(fd)
    except OSError as exc:
        raise InputError(f"{directory}: cannot write here: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def _input_conflict(target: Path, inputs: Iterable[str | os.PathLike[str]], inside: bool = True) -> str | None:  # fmt: skip
    real = target.resolve()
    for inp in inputs:
        p = Path(inp)
        if not os.path.lexists(p):
            continue  # a built-in name or a glob
        rp = p.resolve()
        if _is_within(rp, real):
            return f"holds the input {inp}" if rp != real else f"is the input {inp}"
        if inside and rp.is_dir() and _is_within(real, rp):
            return f"is inside the input directory {inp}"
    return None


def _looks_like_audit_results(directory: Path) -> bool:
    """An audit results directory written before markers existed: tasks/ and nothing foreign."""
    names = set(_entries(directory))
    return (directory / "tasks").is_dir() and names <= {"tasks", "index.json", ".lock", MARKER}


def check_output_dir(
    target: str | os.PathLike[str],
    *,
    kind: str = "report",
    inputs: Iterable[str | os.PathLike[str]] = (),
    force: bool = False,
) -> Path:
    """Check, before any work, that ``target`` may be written as an output of ``kind``.

    ``kind="report"`` replaces ``target`` (:func:`atomic_directory`); ``kind="audit"``
    writes into it (:class:`~dualgrasp.audit.store.ResultsStore`). The rules are the
    module's ("What may be replaced"); ``force`` lets a report replace a directory that
    holds other files (never one of the protected ones). Where the output goes is probed:
    writable, :data:`MIN_FREE_BYTES` free.

    Returns
    -------
    Path
        ``target`` as an absolute path.

    Raises
    ------
    InputError
        One line naming ``target`` and the reason.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> (d / "mine.txt").write_text("keep")
    4
    >>> check_output_dir(d / "new").name
    'new'
    >>> check_output_dir(d)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: ...: holds files dualgrasp did not write (not a previous report); give a new directory, or --force to replace it
    """
    path = Path(os.path.abspath(target))
    name = str(target)
    if path.is_symlink():
        raise InputError(f"{name}: is a symbolic link; give the directory itself")
    if path.exists() and not path.is_dir():
        raise InputError(f"{name}: exists and is not a directory")
    # an audit's RESULTS may be inside an input directory: discovery leaves it out
    why = _protected(path) or _input_conflict(path, inputs, inside=kind != "audit")
    if why:
        verb = "writes into" if kind == "audit" else "replaces"
        raise InputError(f"{name}: {why}; dualgrasp never {verb} it, give another --out")
    if path.is_dir() and _entries(path):
        found = output_kind(path)
        if kind == "audit":
            if found != "audit" and not _looks_like_audit_results(path):
                raise InputError(f"{name}: holds files that are not an audit's results; give a new or empty directory")  # fmt: skip
        elif found not in REPORT_KINDS and not force:
            what = "an audit's results" if found == "audit" or _looks_like_audit_results(path) else "files dualgrasp did not write (not a previous report)"  # fmt: skip
            raise InputError(f"{name}: holds {what}; give a new directory, or --force to replace it")  # fmt: skip
    where = _nearest_existing(path if kind == "audit" else path.parent)
    if not where.is_dir():
        raise InputError(f"{name}: {where} is not a directory")
    _probe(where)
    if kind != "audit" and path.is_dir() and not os.access(path, os.W_OK):
        raise InputError(f"{name}: cannot replace it: permission denied")
    return path


def adopt_output_dir(target: str | os.PathLike[str], kind: str = "report") -> None:
    """Mark an existing, unmarked ``target`` as an output of ``kind`` (what ``--force`` does,
    just before the new output is swapped in); nothing if it is missing or marked."""
    path = Path(target)
    if path.is_dir() and not path.is_symlink() and output_kind(path) is None:
        write_marker(path, kind)


# --------------------------------------------------------------------------------------
# Directories
# --------------------------------------------------------------------------------------


def _lock(fd: int) -> bool:
    """Take an exclusive lock on ``fd`` without waiting; False if another holds it."""
    if fcntl is None:  # pragma: no cover - Windows
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return False
    return True


def _remove_leftovers(parent: Path, name: str) -> int:
    """Remove what killed runs left beside ``parent/name``: temporary directories whose
    writer is gone (their marker's lock is free) and replaced outputs not yet deleted."""
    removed = 0
    for p in parent.glob(f".{glob.escape(name)}.*.old"):
        if p.is_dir() and not p.is_symlink() and set(_entries(p)) <= {"previous"}:
            shutil.rmtree(p, ignore_errors=True)
            removed += 1
    for p in parent.glob(f".{glob.escape(name)}.*.tmp"):
        if not p.is_dir() or p.is_symlink():
            continue
        try:
            fd = os.open(p / MARKER, os.O_RDONLY)
        except OSError:
            continue  # not one of ours, or not yet marked: leave it
        try:
            free = _lock(fd)
        finally:
            os.close(fd)
        if free:
            shutil.rmtree(p, ignore_errors=True)
            removed += 1
    return removed


def _check_replaceable(target: Path) -> None:
    """The rules :func:`atomic_directory` itself enforces (it knows no inputs or --force)."""
    if target.is_symlink():
        raise InputError(f"{target}: is a symbolic link; give the directory itself")
    if target.exists() and not target.is_dir():
        raise InputError(f"{target}: exists and is not a directory")
    why = _protected(target)
    if why:
        raise InputError(f"{target}: {why}; dualgrasp never replaces it")
    if target.is_dir() and _entries(target) and output_kind(target) not in REPORT_KINDS:
        raise InputError(f"{target}: holds files dualgrasp did not write (not a previous report); give a new directory, or --force to replace it")  # fmt: skip


@contextlib.contextmanager
def atomic_directory(target: str | os.PathLike[str], *, kind: str = "report") -> Iterator[Path]:
    """Build a directory under a temporary name beside ``target``, then swap it in.

    The body writes into the yielded path (which already holds the marker of ``kind``). On
    success the old ``target`` (if any) is moved aside, the new one renamed into place, and
    the old one deleted; on any exception (including KeyboardInterrupt) the temporary
    directory is removed and ``target`` is left as it was. What a killed run left beside
    ``target`` is removed first (module docstring, "Leftovers").

    Raises
    ------
    InputError
        ``target`` may not be replaced (a protected directory, a symbolic link, a file, a
        directory of files dualgrasp did not write) or its parent cannot be written.
    OSError
        Writing failed (a full disk, a vanished directory); ``target`` is then unchanged.
    """
    target = Path(os.path.abspath(target))
    _check_replaceable(target)
    parent = target.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        _remove_leftovers(parent, target.name)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=parent))
    except OSError as exc:
        raise InputError(f"{target}: cannot write here: {exc.strerror or exc}") from None
    lock_fd = -1
    try:
        tmp.chmod(DIR_MODE)  # mkdtemp makes it private
        # the marker, locked from its creation until the swap is done: a run that starts
        # meanwhile leaves this directory alone (_remove_leftovers)
        lock_fd = os.open(tmp / MARKER, os.O_RDWR | os.O_CREAT | os.O_EXCL, FILE_MODE)
        _lock(lock_fd)
        os.write(lock_fd, _marker_bytes(kind))
        yield tmp
        _check_replaceable(target)  # again: it may have changed while the body ran
        _swap(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        if lock_fd >= 0:
            os.close(lock_fd)


def _swap(tmp: Path, target: Path) -> None:
    """Rename ``tmp`` to ``target``, moving an existing ``target`` aside first (restored if
    the rename fails) and deleting it after."""
    old = None
    if os.path.lexists(target):
        token = tmp.name[len(target.name) + 2 : -len(".tmp")]
        old = target.parent / f".{target.name}.{token}.old"
        old.mkdir(mode=DIR_MODE)
        try:
            os.replace(target, old / "previous")
        except BaseException:
            with contextlib.suppress(OSError):
                old.rmdir()
            raise
    try:
        os.replace(tmp, target)
    except BaseException:
        if old is not None:
            with contextlib.suppress(OSError):
                os.replace(old / "previous", target)
                old.rmdir()
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
