"""An audit's inputs: shape files, directories, globs and built-in names, hashed and loaded.

:func:`discover_inputs` turns INPUT arguments into a sorted, de-duplicated list of
:class:`ShapeInput` (a file keeps the hash of its bytes, which names its tasks);
:func:`load_input_file` loads a file's shape from exactly the bytes that were hashed.

Examples
--------
>>> [(s.kind, s.name) for s in discover_inputs(["square", "disk", "square"])]
[('builtin', 'square'), ('builtin', 'disk')]
"""

from __future__ import annotations

import dataclasses
import glob
import hashlib
import os
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from dualgrasp._files import definition_digest, file_digest
from dualgrasp.errors import DualGraspError, InputError
from dualgrasp.geometry.shapes import builtin

__all__ = [
    "SHAPE_SUFFIXES",
    "ShapeInput",
    "discover_inputs",
    "load_input_file",
    "FileChangedError",
]

#: Files taken from a directory (or a glob) by their suffix.
SHAPE_SUFFIXES: tuple[str, ...] = (".json", ".csv", ".svg", ".png", ".npy")
_GLOB_CHARS = frozenset("*?[")


@dataclass(frozen=True)
class ShapeInput:
    """One shape to audit: a file (named by its content hash) or a built-in shape.

    Attributes
    ----------
    spec : str
        As the user named it: the file path (as found) or the built-in name.
    kind : {"file", "builtin"}
    name : str
        The file's base name, or the built-in name.
    sha256 : str
        Hash of the file's bytes (of the name for built-in shapes); empty if unreadable.
    read_error : str or None
        Why the file could not be read (its task records this error).
    """

    spec: str
    kind: str
    name: str
    sha256: str
    read_error: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """Plain values for JSON."""
        return asdict(self)


# --------------------------------------------------------------------------------------
# Discovery
# --------------------------------------------------------------------------------------


def _sha256_file(path: Path) -> tuple[str, str | None]:
    try:
        return file_digest(path), None
    except OSError as exc:
        return "", f"{path}: cannot read file: {exc.strerror or exc}"


def _file_input(path: Path) -> ShapeInput:
    digest, err = _sha256_file(path)
    return ShapeInput(spec=str(path), kind="file", name=path.name, sha256=digest, read_error=err)


def _builtin_input(name: str) -> ShapeInput:
    # the digest of its definition, as every report gives it: a built-in that changes
    # changes its digest (and its tasks' keys)
    digest = definition_digest(builtin(name).definition())
    return ShapeInput(spec=name, kind="builtin", name=name, sha256=digest)


def _is_shape_file(path: Path) -> bool:
    return path.is_file() and path.suffix.lower() in SHAPE_SUFFIXES and not path.name.startswith(".")  # fmt: skip


class _Found:
    """The inputs found so far, in order, each resolved file or built-in name once."""

    def __init__(self, exclude: Sequence[str | os.PathLike[str]]) -> None:
        self.excluded = [Path(e).resolve() for e in exclude]
        self.items: list[ShapeInput] = []
        self._seen: set[str] = set()

    def is_excluded(self, p: Path) -> bool:
        r = p.resolve()
        return any(r == e or e in r.parents for e in self.excluded)

    def _add(self, item: ShapeInput, ident: str) -> None:
        if ident not in self._seen:
            self._seen.add(ident)
            self.items.append(item)

    def add_file(self, p: Path) -> None:
        self._add(_file_input(p), str(p.resolve()))

    def add_builtin(self, name: str) -> None:
        self._add(_builtin_input(name), f"builtin:{name}")

    def add_dir(self, d: Path) -> int:
        """The directory's shape files (sorted, not recursive); how many there are."""
        files = sorted(p for p in d.iterdir() if _is_shape_file(p) and not self.is_excluded(p))
        for p in files:
            self.add_file(p)
        return len(files)

    def add_glob(self, pattern: str) -> int:
        """The glob's matches, directories as by :meth:`add_dir`; how many files."""
        found = 0
        for match in sorted(glob.glob(pattern, recursive=True)):
            m = Path(match)
            if self.is_excluded(m):
                continue
            if m.is_dir():
                found += self.add_dir(m)
            elif _is_shape_file(m):
                self.add_file(m)
                found += 1
        return found


def _add_input(found: _Found, text: str, builtin_names: Any) -> None:
    """One INPUT argument: a file, a directory, a built-in name or a glob, in that order."""
    path = Path(text)
    if path.is_file():
        found.add_file(path)
    elif path.is_dir():
        if found.is_excluded(path):
            raise InputError(f"{text}: is the results directory, not an input")
        if found.add_dir(path) == 0:
            raise InputError(
                f"{text}: no shape files in this directory (suffixes {', '.join(SHAPE_SUFFIXES)})"
            )
    elif text in builtin_names:
        found.add_builtin(text)
    elif _GLOB_CHARS & set(text):
        if not found.add_glob(text):
            raise InputError(f"no shape files match {text!r}")
    else:
        raise InputError(
            f"{text!r}: no such file or directory, built-in shape or glob "
            "(see `dualgrasp shapes` for the built-in names)"
        )


def discover_inputs(
    inputs: Sequence[str | os.PathLike[str]],
    *,
    exclude: Sequence[str | os.PathLike[str]] = (),
) -> list[ShapeInput]:
    """Shape files, directories, globs and built-in names to a list of inputs.

    Parameters
    ----------
    inputs : sequence of str or path
        Each one is, in this order of precedence: an existing file (taken whatever its
        suffix: a file the loaders do not know becomes an error record); an existing
        directory (its files with a suffix in :data:`SHAPE_SUFFIXES`, not recursive,
        hidden files skipped); a built-in shape name; a glob (``*``, ``?``, ``[...]``, and
        ``**`` across directories), whose matches are taken like files and directories
        (matched files need a shape suffix).
    exclude : sequence of path
        Directories whose files are never taken (the audit's own results directory).

    Returns
    -------
    list of ShapeInput
        In the order given, each directory's and glob's files sorted, duplicates (the same
        resolved file, the same built-in name) dropped.

    Raises
    ------
    InputError
        An input that is none of these, or a glob or directory with no shape files.

    Examples
    --------
    >>> [s.spec for s in discover_inputs(["square", "disk", "square"])]
    ['square', 'disk']
    >>> discover_inputs(["no/such/*.json"])
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: no shape files match 'no/such/*.json'
    """
    from dualgrasp.geometry.shapes import BUILTIN_DESCRIPTIONS

    found = _Found(exclude)
    for raw in inputs:
        _add_input(found, os.fspath(raw), BUILTIN_DESCRIPTIONS)
    if not found.items:
        raise InputError("no inputs to audit")
    return found.items


# --------------------------------------------------------------------------------------
# Loading a file
# --------------------------------------------------------------------------------------


class FileChangedError(Exception):
    """The file's bytes are not those the task was keyed with (a new run retries it)."""


def _replace_text(obj: Any, old: str, new: str) -> Any:
    """``obj`` with ``old`` replaced by ``new`` in every string (temporary paths)."""
    if isinstance(obj, str):
        return obj.replace(old, new)
    if isinstance(obj, dict):
        return {k: _replace_text(v, old, new) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_replace_text(v, old, new) for v in obj]
    return obj


def load_input_file(inp: Mapping[str, Any], data: bytes | None = None) -> Any:
    """Load a shape file through a private copy of the bytes that were hashed.

    The copy keeps the file's base name (CSV shapes are named after it); the copy's path is
    replaced by the original's in every message and in the shape's source.

    Parameters
    ----------
    inp : mapping
        :meth:`ShapeInput.to_dict` of a file.
    data : bytes, optional
        The file's bytes (sent with the task); else they are read from ``inp["spec"]``.

    Raises
    ------
    InputError
        The file cannot be read.
    DualGraspError
        The loaders refuse the file (the message names the original path).
    FileChangedError
        The bytes do not have the hash the task was keyed with.
    """
    from dualgrasp.io.files import load_shape

    path = Path(inp["spec"])
    if data is None:
        try:
            data = path.read_bytes()
        except OSError as exc:
            raise InputError(f"{path}: cannot read file: {exc.strerror or exc}") from None
    if hashlib.sha256(data).hexdigest() != inp["sha256"]:
        raise FileChangedError(f"{path}: the file changed during the audit")
    with tempfile.TemporaryDirectory(prefix="dualgrasp-audit-") as tmp:
        copy = Path(tmp) / inp["name"]
        copy.write_bytes(data)
        try:
            shape = load_shape(copy)
        except DualGraspError as exc:
            raise type(exc)(_replace_text(str(exc), str(copy), str(path))) from None
        source = _replace_text(dict(shape.source), str(copy), str(path))
        notes = tuple(_replace_text(list(shape.notes), str(copy), str(path)))
    return dataclasses.replace(shape, source=source, notes=notes)
