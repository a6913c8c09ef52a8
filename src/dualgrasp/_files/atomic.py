"""Atomic writes: a file written beside its target and renamed over it, fsynced, never half-written.

Part of :mod:`dualgrasp._files` (its docstring states the rules).
"""

from __future__ import annotations

import errno
import json
import logging
import os
import tempfile
from pathlib import Path
from typing import Any

from dualgrasp.config import OUTPUT_MAX_FILES, OUTPUT_MAX_MARKER_BYTES, OUTPUT_MIN_FREE_BYTES

try:  # POSIX; elsewhere leftovers are cleaned by age only
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

log = logging.getLogger("dualgrasp._files")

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
    "mesh-scores": frozenset({"tasks", "index.json", ".lock", MARKER}),
}
_KIND_NAMES = {"audit": "an audit's results", "mesh-audit": "a mesh audit's results", "mesh-scores": "a mesh score audit's results", "report": "a report", "staging": "a report being written", "replaced": "a replaced report"}  # fmt: skip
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
