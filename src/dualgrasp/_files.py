"""Writing files and directories safely: atomically, and never over what is not ours.

The one implementation behind every file and directory dualgrasp writes for others to read:
the report directories of every command (``report``, ``demo``, ``compare``, ``mesh report``:
:func:`atomic_directory`), the results directories of resumable commands (``audit``, ``mesh
audit``: :class:`dualgrasp._store.RecordStore`), single output files (``mesh sample --out``:
:func:`check_output_file`), all checked before any work by :func:`check_output_dir` or
:func:`check_output_file`.

Atomic writes
    A file is written to a hidden temporary name beside it (``.<name>.<random>.tmp``, never
    taken for a result: the stores remove such leftovers), made readable (``0o644``:
    ``mkstemp`` makes it private), flushed and fsynced, then renamed over the target with
    ``os.replace``; on any exception, KeyboardInterrupt included, the temporary file is
    removed and the target left as it was. A directory is built under a hidden temporary
    name (``.<name>.<random>.tmp``) and swapped in the same way (:func:`atomic_directory`).

Markers and manifests
    Every directory dualgrasp writes holds a marker, :data:`MARKER` (``.dualgrasp-output``,
    JSON with the kind: ``report``, ``audit`` or ``mesh-audit``). A report's marker is also
    its manifest: every file the run wrote, with its SHA-256 (:func:`manifest`).

What may be replaced (:func:`check_output_dir`, the rules of ``--out``)
    An existing report ``--out`` is replaced only when it is empty, or when it holds exactly
    the files its manifest lists, unchanged (:func:`replace_problem`); a file a user added,
    a file changed since, a marker without a manifest (an earlier format, or a marker copied
    into another folder) license nothing, and the run stops in one line naming the file.
    ``--force`` replaces such a directory. Replacing deletes only what the previous run
    wrote (with ``--force``, what was there). A results directory is written into only when
    it is new, empty, or holds that kind's marker and layout and nothing else
    (:func:`results_problem`). Never, even with ``--force``: ``/``, the home directory or a
    directory above it, the working directory or one above it, a mount point, a symbolic
    link, a file, a directory holding an input (or inside an input directory). Where the
    output goes must be writable, with :data:`MIN_FREE_BYTES` free: this is probed before
    any analysis runs.

Leftovers of a killed run
    The staging directory's marker names the directory itself and its target, and is locked
    (``fcntl.flock``) while it is built; a replaced output is moved into a ``.old`` directory
    whose marker says the same. The next :func:`atomic_directory` for the same target removes
    only such directories (a staging one only when its lock is free: its writer is gone); a
    directory of the same name without that marker, or with a marker copied from elsewhere,
    is left alone. Nothing outside ``--out`` is touched.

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
>>> output_kind(d / "rep"), list(manifest(d / "rep"))
('report', ['index.html'])
"""

from __future__ import annotations

import contextlib
import errno
import glob
import hashlib
import json
import logging
import os
import shutil
import stat
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from dualgrasp.config import OUTPUT_MAX_FILES, OUTPUT_MAX_MARKER_BYTES, OUTPUT_MIN_FREE_BYTES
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
    "REPORT_KINDS",
    "RESULTS_ENTRIES",
    "json_text",
    "atomic_write_bytes",
    "atomic_write_text",
    "atomic_write_json",
    "atomic_directory",
    "file_digest",
    "manifest",
    "output_kind",
    "write_marker",
    "replace_problem",
    "results_problem",
    "check_output_dir",
    "check_output_file",
    "describe_os_error",
]

log = logging.getLogger(__name__)

#: Permissions of what is written: results and reports are meant to be read.
FILE_MODE = 0o644
DIR_MODE = 0o755
#: The file inside every directory dualgrasp writes: its kind and, for a report, its manifest.
MARKER = ".dualgrasp-output"
MARKER_FORMAT = "dualgrasp-output/2"
#: Markers of earlier versions: read for their kind; they hold no manifest, so they license
#: no replacement.
_OLD_MARKER_FORMATS = ("dualgrasp-output/1",)
#: Kinds of output a report may replace (a results directory is never replaced).
REPORT_KINDS = frozenset({"report"})
#: What a results directory of each kind may hold: nothing else is ever written into.
RESULTS_ENTRIES: dict[str, frozenset[str]] = {
    "audit": frozenset({"tasks", "index.json", ".lock", MARKER}),
    "mesh-audit": frozenset({"tasks", "index.json", ".lock", MARKER}),
}
_KIND_NAMES = {"audit": "an audit's results", "mesh-audit": "a mesh audit's results", "report": "a report", "staging": "a report being written", "replaced": "a replaced report"}  # fmt: skip
#: Bounds of the manifest check (:data:`dualgrasp.config.OUTPUT_MAX_FILES`, ...).
MAX_OUTPUT_FILES = OUTPUT_MAX_FILES
MAX_MARKER_BYTES = OUTPUT_MAX_MARKER_BYTES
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
# Markers and manifests: what dualgrasp wrote
# --------------------------------------------------------------------------------------


def _read_marker(directory: Path) -> dict[str, Any] | None:
    """The marker of ``directory`` as a mapping of the current or an earlier format; None
    when there is none, or it is not a regular file, too large, or not a marker."""
    path = directory / MARKER
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_MARKER_BYTES:
            return None
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0))  # fmt: skip
        with os.fdopen(fd, "rb") as fh:
            data = json.loads(fh.read(MAX_MARKER_BYTES + 1))
    except (OSError, ValueError, RecursionError):
        return None
    if not isinstance(data, dict) or data.get("format") not in (
        MARKER_FORMAT,
        *_OLD_MARKER_FORMATS,
    ):
        return None
    return data if isinstance(data.get("kind"), str) else None


def output_kind(directory: str | os.PathLike[str]) -> str | None:
    """The kind in ``directory``'s marker (``"report"``, ``"audit"``, ``"mesh-audit"``), or
    None if it has none. The kind says what a directory claims to be; what licenses
    replacing it is its manifest (:func:`replace_problem`)."""
    data = _read_marker(Path(directory))
    return None if data is None else str(data["kind"])


def _marker_bytes(kind: str, **more: Any) -> bytes:
    from dualgrasp import __version__

    return json_text({"format": MARKER_FORMAT, "kind": kind, "version": __version__, **more}).encode()  # fmt: skip


def write_marker(directory: str | os.PathLike[str], kind: str) -> None:
    """Write the marker saying ``directory`` is a dualgrasp output of ``kind`` (a results
    directory, written into; a replaced output's marker holds its manifest, written by
    :func:`atomic_directory`)."""
    atomic_write_bytes(Path(directory) / MARKER, _marker_bytes(kind))


def _entries(directory: Path) -> list[str]:
    try:
        return os.listdir(directory)
    except OSError:
        return []


def file_digest(path: str | os.PathLike[str]) -> str:
    """SHA-256 (hex) of a file's bytes, read in blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _tree(directory: Path) -> tuple[dict[str, str], list[str]]:
    """Every regular file under ``directory`` (relative POSIX path -> digest), marker left
    out; and what else is there: folders that hold no file (shown with a final ``/``), what
    is neither a regular file nor a directory (links, FIFOs, ...), or entries beyond
    :data:`MAX_OUTPUT_FILES`."""
    files: dict[str, str] = {}
    other: list[str] = []
    folders: list[str] = []
    seen = 0
    for root, dirs, names in os.walk(directory, followlinks=False):
        rel_root = Path(root).relative_to(directory)
        for name in [*dirs, *names]:
            seen += 1
            if seen > MAX_OUTPUT_FILES:
                other.append(f"more than {MAX_OUTPUT_FILES:,} entries")
                return files, other
            p = Path(root) / name
            rel = (rel_root / name).as_posix()
            if p.is_symlink():
                other.append(rel)
            elif name in dirs:
                folders.append(rel)
            elif name in names:
                if not p.is_file():
                    other.append(rel)
                elif rel != MARKER:
                    files[rel] = file_digest(p)
        dirs[:] = [d for d in dirs if not (Path(root) / d).is_symlink()]
    holding = {str(Path(f).parent.as_posix()) for f in files}
    holding = {a for h in holding for a in [h, *(p.as_posix() for p in Path(h).parents)]}
    other += [f + "/" for f in folders if f not in holding]
    return files, other


def manifest(directory: str | os.PathLike[str]) -> dict[str, str]:
    """What a directory holds, as its marker lists it: relative path -> SHA-256 of each file.

    Raises
    ------
    InputError
        It holds a symbolic link or a special file (an output holds regular files only).
    """
    files, other = _tree(Path(directory))
    if other:
        raise InputError(f"{directory}: holds {other[0]}, which is not a regular file; an output holds regular files only")  # fmt: skip
    return dict(sorted(files.items()))


def replace_problem(directory: str | os.PathLike[str]) -> str | None:
    """Why ``directory`` is not exactly a previous report's files; None if it is.

    A directory may be replaced without ``--force`` only when it is empty, or its marker
    is a report's and lists, with their SHA-256, exactly the files it holds: a file added
    by a user, a file changed since, a marker of an earlier format (no manifest) or a marker
    copied into another directory all license nothing.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_directory(d / "rep") as tmp:
    ...     atomic_write_text(tmp / "index.html", "<p>hi</p>")
    >>> replace_problem(d / "rep") is None
    True
    >>> _ = (d / "rep" / "notes.txt").write_text("mine")
    >>> replace_problem(d / "rep")
    'holds files dualgrasp did not write (notes.txt)'
    """
    directory = Path(directory)
    names = _entries(directory)
    if not names:
        return None
    data = _read_marker(directory)
    if data is None:
        if _looks_like_results(directory, "audit"):
            return "holds an audit's results"
        return "holds files dualgrasp did not write (no dualgrasp manifest)"
    if data["kind"] not in REPORT_KINDS:
        return f"holds {_KIND_NAMES.get(data['kind'], 'an output that is not a report')}"
    listed = data.get("files")
    if data.get("format") != MARKER_FORMAT or not isinstance(listed, dict):
        return "is marked as a report by an earlier dualgrasp, without the manifest that says which files it wrote"  # fmt: skip
    files, other = _tree(directory)
    extra = sorted({*other, *(f for f in files if f not in listed)})
    if extra:
        shown = ", ".join(_token(x) for x in extra[:3]) + (f" and {len(extra) - 3} more" if len(extra) > 3 else "")  # fmt: skip
        return f"holds files dualgrasp did not write ({shown})"
    changed = sorted(f for f, digest in files.items() if listed.get(f) != digest)
    if changed:
        return f"its file {_token(changed[0])} was changed after dualgrasp wrote it"
    return None


def _token(name: str, limit: int = 60) -> str:
    """A file name for a message: control characters escaped, long names cut."""
    safe = "".join(c if c.isprintable() else repr(c)[1:-1] for c in name)
    return safe if len(safe) <= limit else safe[: limit - 1] + "…"


# --------------------------------------------------------------------------------------
# The rules of --out
# --------------------------------------------------------------------------------------


def _is_within(path: Path, root: Path) -> bool:
    """``path`` is ``root`` or below it (both resolved)."""
    return path == root or root in path.parents


def _protected(target: Path) -> str | None:
    """Why ``target`` must never be written, whatever the options; None if it may be."""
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


def _looks_like_results(directory: Path, kind: str) -> bool:
    """``directory`` holds only what a results directory of ``kind`` holds, and its layout:
    an audit's from before markers (``tasks/`` and nothing foreign) counts as one."""
    names = set(_entries(directory))
    return (directory / "tasks").is_dir() and names <= RESULTS_ENTRIES[kind] and not (directory / "tasks").is_symlink()  # fmt: skip


def results_problem(directory: str | os.PathLike[str], kind: str) -> str | None:
    """Why a results directory of ``kind`` (``"audit"``, ``"mesh-audit"``) may not be
    written into; None if it may (new, empty, or that kind's marker and layout only)."""
    directory = Path(directory)
    if os.path.lexists(directory) and not directory.is_dir():
        return "exists and is not a directory"
    names = set(_entries(directory))
    if not names:
        return None
    found = output_kind(directory)
    if found is not None and found != kind:
        return f"holds {_KIND_NAMES.get(found, 'another output')}; give another --out"
    if not names <= RESULTS_ENTRIES[kind]:
        foreign = sorted(names - RESULTS_ENTRIES[kind])
        return f"holds files that are not {_KIND_NAMES[kind]} ({', '.join(_token(x) for x in foreign[:3])}); give a new or empty directory"  # fmt: skip
    if found is None and not (kind == "audit" and _looks_like_results(directory, kind)):
        return f"is not marked as {_KIND_NAMES[kind]}; give a new or empty directory"
    for name in names - {MARKER}:
        if (directory / name).is_symlink():
            return f"its {name} is a symbolic link"
    return None


def check_output_dir(
    target: str | os.PathLike[str],
    *,
    kind: str = "report",
    inputs: Iterable[str | os.PathLike[str]] = (),
    force: bool = False,
) -> Path:
    """Check, before any work, that ``target`` may be written as an output of ``kind``.

    ``kind="report"`` replaces ``target`` (:func:`atomic_directory`); ``"audit"`` and
    ``"mesh-audit"`` write into it (:class:`~dualgrasp._store.RecordStore`). The rules are
    the module's ("What may be replaced"); ``force`` lets a report replace a directory that
    holds other files (never a protected one). Where the output goes is probed: writable,
    :data:`MIN_FREE_BYTES` free.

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
    dualgrasp.errors.InputError: ...: holds files dualgrasp did not write (no dualgrasp manifest); give a new directory, or --force to replace it
    """
    path = Path(os.path.abspath(target))
    name = str(target)
    results = kind in RESULTS_ENTRIES
    if path.is_symlink():
        raise InputError(f"{name}: is a symbolic link; give the directory itself")
    if path.exists() and not path.is_dir():
        raise InputError(f"{name}: exists and is not a directory")
    # an audit's RESULTS may be inside an input directory: discovery leaves it out
    why = _protected(path) or _input_conflict(path, inputs, inside=not results)
    if why:
        verb = "writes into" if results else "replaces"
        raise InputError(f"{name}: {why}; dualgrasp never {verb} it, give another --out")
    if results:
        why = results_problem(path, kind)
        if why:
            raise InputError(f"{name}: {why}")
    elif path.is_dir() and not force:
        why = replace_problem(path)
        if why:
            raise InputError(f"{name}: {why}; give a new directory, or --force to replace it")
    where = _nearest_existing(path if results else path.parent)
    if not where.is_dir():
        raise InputError(f"{name}: {where} is not a directory")
    _probe(where)
    if not results and path.is_dir() and not os.access(path, os.W_OK):
        raise InputError(f"{name}: cannot replace it: permission denied")
    return path


def check_output_file(target: str | os.PathLike[str], *, inputs: Iterable[str | os.PathLike[str]] = (), force: bool = False) -> Path:  # fmt: skip
    """Check, before any work, that the file ``target`` may be written (atomically).

    A new file in an existing directory, or with ``force`` an existing regular file (never a
    symbolic link, a directory, an input, or a file in a protected directory's place).
    The directory is probed as for :func:`check_output_dir`.

    Raises
    ------
    InputError
        One line naming ``target`` and the reason.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> check_output_file(d / "g.json").name
    'g.json'
    >>> _ = (d / "g.json").write_text("{}")
    >>> check_output_file(d / "g.json")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: ...: exists; give a new file name, or --force to replace it
    """
    path = Path(os.path.abspath(target))
    name = str(target)
    if path.is_symlink():
        raise InputError(f"{name}: is a symbolic link; give a new file name")
    if path.is_dir():
        raise InputError(f"{name}: is a directory; give a file name")
    if not path.parent.is_dir():
        raise InputError(f"{name}: the directory {path.parent} does not exist")
    why = _input_conflict(path, inputs, inside=False)
    if why:
        raise InputError(f"{name}: {why}; dualgrasp never replaces it")
    if os.path.lexists(path):
        if not path.is_file():
            raise InputError(f"{name}: exists and is not a regular file")
        if not force:
            raise InputError(f"{name}: exists; give a new file name, or --force to replace it")
    _probe(path.parent)
    return path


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


def _own_leftover(p: Path, target: Path, what: str) -> bool:
    """``p`` is a staging (``what="staging"``) or replaced (``"replaced"``) directory of
    ``target`` made by dualgrasp: its marker names ``p`` itself and ``target``, so a marker
    copied elsewhere, or a user's directory of the same name, is never taken for one."""
    if not p.is_dir() or p.is_symlink():
        return False
    data = _read_marker(p)
    leftover = (data or {}).get("leftover")
    return (
        data is not None
        and data.get("kind") == what
        and isinstance(leftover, dict)
        and leftover.get("dir") == str(p)
        and leftover.get("target") == str(target)
    )


def _remove_leftovers(parent: Path, name: str) -> int:
    """Remove what killed runs left beside ``parent/name``: staging directories whose
    writer is gone (their marker's lock is free) and replaced outputs not yet deleted. Only
    directories whose marker says they are that, here: nothing else is touched."""
    removed = 0
    target = parent / name
    for p in parent.glob(f".{glob.escape(name)}.*.old"):
        if _own_leftover(p, target, "replaced") and set(_entries(p)) <= {MARKER, "previous"}:
            shutil.rmtree(p, ignore_errors=True)
            removed += 1
    for p in parent.glob(f".{glob.escape(name)}.*.tmp"):
        if not _own_leftover(p, target, "staging"):
            continue
        try:
            fd = os.open(p / MARKER, os.O_RDONLY)
        except OSError:
            continue
        try:
            free = _lock(fd)
        finally:
            os.close(fd)
        if free:
            shutil.rmtree(p, ignore_errors=True)
            removed += 1
    return removed


def _check_replaceable(target: Path, force: bool) -> None:
    """The rules :func:`atomic_directory` itself enforces (it knows no inputs)."""
    if target.is_symlink():
        raise InputError(f"{target}: is a symbolic link; give the directory itself")
    if target.exists() and not target.is_dir():
        raise InputError(f"{target}: exists and is not a directory")
    why = _protected(target)
    if why:
        raise InputError(f"{target}: {why}; dualgrasp never replaces it")
    if target.is_dir() and not force:
        why = replace_problem(target)
        if why:
            raise InputError(f"{target}: {why}; give a new directory, or --force to replace it")


@contextlib.contextmanager
def atomic_directory(target: str | os.PathLike[str], *, kind: str = "report", force: bool = False) -> Iterator[Path]:  # fmt: skip
    """Build a directory under a temporary name beside ``target``, then swap it in.

    The body writes into the yielded path. On success the manifest of what it wrote goes
    into the marker, the old ``target`` (if any) is moved aside, the new one renamed into
    place, and the old one's files deleted: only those its manifest lists (with ``force``,
    all of them). On any exception (KeyboardInterrupt included) the temporary directory is
    removed and ``target`` left as it was. What a killed run left beside ``target`` is
    removed first (module docstring, "Leftovers").

    Parameters
    ----------
    target : path
    kind : str
        The kind in the marker (``"report"``).
    force : bool
        Replace ``target`` even if it holds files dualgrasp did not write (``--force``;
        never a protected directory).

    Raises
    ------
    InputError
        ``target`` may not be replaced (a protected directory, a symbolic link, a file, a
        directory that is not exactly a previous report) or its parent cannot be written.
    OSError
        Writing failed (a full disk, a vanished directory); ``target`` is then unchanged.
    """
    target = Path(os.path.abspath(target))
    _check_replaceable(target, force)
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
        # the staging marker, locked from its creation until the swap is done: a run that
        # starts meanwhile leaves this directory alone (_remove_leftovers)
        lock_fd = os.open(tmp / MARKER, os.O_RDWR | os.O_CREAT | os.O_EXCL, FILE_MODE)
        _lock(lock_fd)
        os.write(lock_fd, _marker_bytes("staging", leftover={"dir": str(tmp), "target": str(target)}))  # fmt: skip
        yield tmp
        files = manifest(tmp)
        os.ftruncate(lock_fd, 0)
        os.pwrite(lock_fd, _marker_bytes(kind, files=files), 0)
        os.fsync(lock_fd)
        # again: it may have changed while the body ran; what is replaced is what was
        # checked now
        _check_replaceable(target, force)
        _swap(tmp, target, force)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        if lock_fd >= 0:
            os.close(lock_fd)


def _swap(tmp: Path, target: Path, force: bool) -> None:
    """Rename ``tmp`` to ``target``, moving an existing ``target`` aside first (restored if
    the rename fails), then delete what the old one's manifest lists (all of it if
    ``force``)."""
    old = None
    if os.path.lexists(target):
        token = tmp.name[len(target.name) + 2 : -len(".tmp")]
        old = target.parent / f".{target.name}.{token}.old"
        old.mkdir(mode=DIR_MODE)
        try:
            atomic_write_bytes(old / MARKER, _marker_bytes("replaced", leftover={"dir": str(old), "target": str(target)}))  # fmt: skip
            os.replace(target, old / "previous")
        except BaseException:
            shutil.rmtree(old, ignore_errors=True)
            raise
    try:
        os.replace(tmp, target)
    except BaseException:
        if old is not None:
            with contextlib.suppress(OSError):
                os.replace(old / "previous", target)
                shutil.rmtree(old, ignore_errors=True)
        raise
    if old is not None:
        _delete_previous(old, force)


def _delete_previous(old: Path, force: bool) -> None:
    """Delete a replaced output: with ``force`` all of it; otherwise the files its manifest
    lists with their digest, and the folders they emptied. Anything else (a file added while
    the run worked) is kept where it is, and said in a warning."""
    previous = old / "previous"
    if not force and previous.is_dir():
        listed = (_read_marker(previous) or {}).get("files") or {}
        for rel, digest in listed.items():
            p = previous / rel
            with contextlib.suppress(OSError, ValueError):
                if p.is_file() and not p.is_symlink() and file_digest(p) == digest:
                    p.unlink()
        with contextlib.suppress(OSError):
            (previous / MARKER).unlink()
        for root, dirs, _names in sorted(os.walk(previous, topdown=False), key=lambda t: -len(t[0])):  # fmt: skip
            for d in dirs:
                with contextlib.suppress(OSError):
                    (Path(root) / d).rmdir()
        with contextlib.suppress(OSError):
            previous.rmdir()
        if previous.exists():
            log.warning("%s: files that were added while this run worked are kept there", previous)  # fmt: skip
            return
    shutil.rmtree(old, ignore_errors=True)
