"""The rules of ``--out``: what may be written where, checked before any work.

Part of :mod:`dualgrasp._files` (its docstring states the rules).
"""

from __future__ import annotations

import contextlib
import logging
import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from dualgrasp.errors import InputError

try:  # POSIX; elsewhere leftovers are cleaned by age only
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]
from .atomic import _KIND_NAMES, _PROBE_BYTES, MARKER, MIN_FREE_BYTES, RESULTS_ENTRIES
from .markers import _entries, _looks_like_results, _token, output_kind, replace_problem

log = logging.getLogger("dualgrasp._files")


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
    if free is not None and free < MIN_FREE_BYTES and st.f_blocks == 0:
        # a file system of no blocks at all (/proc, /sys): not full, it holds no files
        raise InputError(f"{directory}: is on a virtual file system (no storage, as /proc or /sys); give an --out on a disk")  # fmt: skip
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
