"""Markers and manifests: what dualgrasp wrote, and whether a directory may be replaced.

Part of :mod:`dualgrasp._files` (its docstring states the rules).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import stat
from pathlib import Path
from typing import Any

from dualgrasp.errors import InputError

try:  # POSIX; elsewhere leftovers are cleaned by age only
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]
from .atomic import (
    _KIND_NAMES,
    _OLD_MARKER_FORMATS,
    MARKER,
    MARKER_FORMAT,
    MAX_MARKER_BYTES,
    MAX_OUTPUT_FILES,
    REPORT_KINDS,
    RESULTS_ENTRIES,
    atomic_write_bytes,
    json_text,
)

log = logging.getLogger("dualgrasp._files")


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


def kind_name(kind: str) -> str:
    """What an output of ``kind`` is, in words (``"audit"``: "an audit's results").

    Examples
    --------
    >>> kind_name("mesh-audit")
    "a mesh audit's results"
    """
    return _KIND_NAMES.get(kind, f"a dualgrasp output of kind {kind!r}")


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


def definition_digest(definition: Any) -> str:
    """SHA-256 (hex) of a definition's canonical JSON (sorted keys, no spaces): the digest of
    an input that has no file (a built-in shape or mesh), the same on any machine.

    Examples
    --------
    >>> definition_digest({"b": 1, "a": [1.5]}) == definition_digest({"a": [1.5], "b": 1})
    True
    """
    text = json.dumps(definition, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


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
    >>> from dualgrasp._files import atomic_directory, atomic_write_text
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


def _looks_like_results(directory: Path, kind: str) -> bool:
    """``directory`` holds only what a results directory of ``kind`` holds, and its layout:
    an audit's from before markers (``tasks/`` and nothing foreign) counts as one."""
    names = set(_entries(directory))
    return (directory / "tasks").is_dir() and names <= RESULTS_ENTRIES[kind] and not (directory / "tasks").is_symlink()  # fmt: skip
