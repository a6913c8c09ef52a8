"""Directories built under a hidden name and swapped in, and the leftovers of killed runs.

Part of :mod:`dualgrasp._files` (its docstring states the rules).
"""

from __future__ import annotations

import contextlib
import glob
import logging
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from dualgrasp.errors import InputError

try:  # POSIX; elsewhere leftovers are cleaned by age only
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]
from .atomic import DIR_MODE, FILE_MODE, MARKER, atomic_write_bytes
from .markers import _entries, _marker_bytes, _read_marker, file_digest, manifest, replace_problem
from .rules import _protected

log = logging.getLogger("dualgrasp._files")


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
