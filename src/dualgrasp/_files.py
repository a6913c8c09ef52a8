"""Writing files and directories atomically: a reader sees the old content or the new, never half.

The one implementation behind every file dualgrasp writes for others to read: the audit's
records and manifest (:mod:`dualgrasp.audit.store`), the report directories
(:mod:`dualgrasp.report.writer`) and the command line's output files
(:mod:`dualgrasp.cli._common`).

A file is written to a hidden temporary name beside it (``.<name>.<random>.tmp``, never
taken for a result: the audit's store removes such leftovers), made readable (``0o644``:
``mkstemp`` makes it private), flushed and fsynced, then renamed over the target with
``os.replace``; on any exception, KeyboardInterrupt included, the temporary file is
removed and the target left as it was. A directory is built under a hidden temporary name
and swapped in the same way (:func:`atomic_directory`).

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
(['index.html'], ['rep', 'sub'])
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from dualgrasp.errors import InputError

__all__ = [
    "FILE_MODE",
    "DIR_MODE",
    "json_text",
    "atomic_write_bytes",
    "atomic_write_text",
    "atomic_write_json",
    "atomic_directory",
]

#: Permissions of what is written: results and reports are meant to be read.
FILE_MODE = 0o644
DIR_MODE = 0o755


def json_text(data: Any) -> str:
    """The JSON text of every file dualgrasp writes: indent 1, keys in order, a final newline.

    Non-finite numbers are refused (ValueError): convert them first
    (:func:`dualgrasp._plain.plain` makes them null).
    """
    return json.dumps(data, indent=1, allow_nan=False) + "\n"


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


@contextlib.contextmanager
def atomic_directory(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Build a directory under a temporary name beside ``target``, then swap it in.

    The body writes into the yielded path. On success the old ``target`` (if any) is moved
    aside, the new one renamed into place, and the old one deleted; on any exception
    (including KeyboardInterrupt) the temporary directory is removed and ``target`` is left
    as it was.

    Raises
    ------
    InputError
        ``target`` exists and is not a directory, or its parent cannot be written.
    """
    target = Path(target)
    if target.exists() and not target.is_dir():
        raise InputError(f"{target}: exists and is not a directory")
    parent = target.parent if str(target.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=parent))
        tmp.chmod(DIR_MODE)  # mkdtemp makes it private
    except OSError as exc:
        raise InputError(f"{target}: cannot write here: {exc.strerror or exc}") from None
    try:
        yield tmp
        old = None
        if target.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".old", dir=parent))
            os.replace(target, old / "previous")
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
