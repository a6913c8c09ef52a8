"""Reading shapes and contact lists from files, with validation.

Every problem becomes a :class:`~dualgrasp.errors.ShapeError` or
:class:`~dualgrasp.errors.InputError` whose message names the file, the place (line and
column, key) and the problem, and quotes none of the file's content (at most a short token,
:func:`dualgrasp.errors.token`): the file may be a link to a secret.

Formats
-------
- JSON shape: ``{"name": ..., "kind": "polygon", "vertices": [[x, y], ...], "start": s0}``,
  or ``"kind": "ellipse"`` (``a``, ``b``, optional ``center``, ``rotation_deg``),
  ``"superellipse"`` (``a``, ``b``, ``n``, ...), ``"spline"`` (``points``).
- CSV shape: one ``x,y`` vertex per line (an optional ``x,y`` header, ``#`` comments and
  blank lines are allowed).
- CSV contact pairs: header ``x1,y1,nx1,ny1,x2,y2,nx2,ny2`` (other columns are ignored),
  one pair per row, inward normals (normalised on reading; a zero normal is an error).

Examples
--------
>>> from dualgrasp.io.files import shape_from_dict
>>> s = shape_from_dict({"name": "tri", "kind": "polygon", "vertices": [[0, 0], [1, 0], [0, 1]]})
>>> s.name, round(s.area, 3)
('tri', 0.5)
>>> shape_from_dict({"kind": "blob"})
Traceback (most recent call last):
...
dualgrasp.errors.ShapeError: unknown kind 'blob' (expected one of: polygon, ellipse, superellipse, spline)
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import stat
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.config import (
    MAX_CONTACT_PAIRS,
    MAX_CSV_LINES,
    MAX_FILE_BYTES,
    MAX_JSON_DEPTH,
    MAX_JSON_VALUES,
    MAX_VERTICES,
)
from dualgrasp.errors import ContactError, InputError, ShapeError, json_problem, token
from dualgrasp.geometry import shapes
from dualgrasp.geometry.contacts import (
    ContactPairs,  # the pairs type lives with the contacts (re-exported)
)
from dualgrasp.geometry.shapes import Shape

__all__ = [
    "load_shape",
    "shape_from_dict",
    "read_shape_json",
    "read_shape_csv",
    "read_contact_pairs",
    "read_input_bytes",
    "check_json_values",
    "json_values",
    "line_count",
    "ContactPairs",
    "SHAPE_KEYS",
    "SHAPE_LOADERS",
    "KINDS",
]

KINDS = ("polygon", "ellipse", "superellipse", "spline")
#: The keys a shape object of each kind may hold: its parameters, then those of every kind
#: (``source`` and ``description``: free-form provenance, carried by files and never read).
SHAPE_KEYS: dict[str, tuple[str, ...]] = {
    "polygon": ("vertices",),
    "ellipse": ("a", "b", "center", "rotation_deg"),
    "superellipse": ("a", "b", "n", "center", "rotation_deg"),
    "spline": ("points",),
}
_COMMON_KEYS = ("kind", "name", "start", "source", "description")

#: File suffix -> loader ``f(path, **options) -> Shape``. Other modules (SVG, masks) add
#: their formats here, so every command that takes SHAPE accepts them.
SHAPE_LOADERS: dict[str, Callable[..., Shape]] = {}


def load_shape(spec: str | Path | Shape, **options: Any) -> Shape:
    """A shape from a built-in name, a file path, or a Shape (returned as is).

    Parameters
    ----------
    spec : str, Path or Shape
        A built-in name (see :func:`dualgrasp.geometry.shapes.builtin_names`) or the path of a
        ``.json`` or ``.csv`` file (or any format registered in :data:`SHAPE_LOADERS`).
    **options
        Passed to format-specific loaders (for example the SVG or mask options).

    Raises
    ------
    ShapeError, InputError
        Unknown name, missing or unreadable file, or an invalid shape.

    Examples
    --------
    >>> load_shape("square").perimeter
    8.0
    >>> load_shape("no-such-shape")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: no built-in shape or file named 'no-such-shape' (built-in shapes: paper-quadrangle, square, rectangle, triangle, hexagon, ellipse, disk, superellipse, blob, L-shape, star, comb)
    """
    if isinstance(spec, Shape):
        return spec
    text = str(spec)
    if text in shapes.BUILTIN_DESCRIPTIONS:
        return shapes.builtin(text)
    path = Path(text)
    if not path.exists():
        known = ", ".join(shapes.builtin_names())
        raise InputError(f"no built-in shape or file named {text!r} (built-in shapes: {known})")
    if path.is_dir():
        raise InputError(f"{text}: is a directory, not a shape file")
    suffix = path.suffix.lower()
    _register_optional_loaders()
    if suffix == ".json":
        return read_shape_json(path)
    if suffix in (".csv", ".txt"):
        return read_shape_csv(path)
    if suffix in SHAPE_LOADERS:
        return SHAPE_LOADERS[suffix](path, **options)
    formats = ", ".join(sorted({".json", ".csv", *SHAPE_LOADERS}))
    from dualgrasp.config import MESH_SUFFIXES

    if suffix in MESH_SUFFIXES:  # a 3-D object, not a planar outline: say where it goes
        raise InputError(
            f"{text}: a 3-D mesh, not a planar shape; `dualgrasp info` describes it, and "
            "`dualgrasp mesh sample|check|report` analyse its grasps (the paper's test runs "
            "in each grasp's closing plane)"
        )
    raise InputError(f"{text}: unknown shape file type {suffix or '(none)'!r} (known: {formats})")


def _register_optional_loaders() -> None:
    # Loaders for other formats live in their own modules and register themselves on
    # import; importing lazily keeps the common paths light.
    for module in ("dualgrasp.io.svg", "dualgrasp.io.mask"):
        try:
            __import__(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise


_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def read_input_bytes(
    path: str | Path, max_bytes: int = MAX_FILE_BYTES, what: str = "shape file"
) -> bytes:
    """The bytes of an input file: a regular file of at most ``max_bytes`` bytes.

    The file is opened without blocking (a named pipe with no writer does not hang) and
    checked on the open descriptor, so a link to ``/dev/zero``, a FIFO, a directory or a
    device is refused in one line, and no more than ``max_bytes + 1`` bytes are ever read.

    Raises
    ------
    InputError
        Missing, unreadable, not a regular file, or larger than ``max_bytes``.

    Examples
    --------
    >>> read_input_bytes("/dev/zero")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: /dev/zero: not a regular file (a character device); give a shape file
    """
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except IsADirectoryError:
        raise InputError(f"{path}: not a regular file (a directory); give a {what}") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read file: {exc.strerror or exc}") from None
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):  # a directory opens read-only on Linux, but fdopen refuses it
        os.close(fd)
        kind = next((label for test, label in _KINDS if test(mode)), "not a file")
        raise InputError(f"{path}: not a regular file ({kind}); give a {what}")
    with os.fdopen(fd, "rb") as fh:
        size = os.fstat(fh.fileno()).st_size
        if size > max_bytes:
            raise InputError(f"{path}: file too large ({size:,} bytes; the limit is {max_bytes:,})")
        try:
            data = fh.read(max_bytes + 1)  # the file may grow between fstat and read
        except OSError as exc:
            raise InputError(f"{path}: cannot read file: {exc.strerror or exc}") from None
    if len(data) > max_bytes:
        raise InputError(f"{path}: file too large (more than {max_bytes:,} bytes)")
    return data


def _read_text(path: Path, what: str = "shape file") -> str:
    data = read_input_bytes(path, what=what)
    try:
        # utf-8-sig: spreadsheets often write a byte-order mark before the header.
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{path}: malformed file: not UTF-8 text") from None


def read_shape_json(path: str | Path) -> Shape:
    """Read a shape from a JSON file (see the module docstring for the format).

    The values are counted before the text is decoded (:func:`check_json_values`): decoding
    builds a Python object for each, and the vertex cap can only be checked after that.
    """
    path = Path(path)
    text = _read_text(path)
    check_json_values(text, str(path))
    data = parse_json(text, str(path), error=ShapeError)
    try:
        return shape_from_dict(data, source={"type": "file", "format": "json", "path": str(path)})
    except ShapeError as exc:
        raise ShapeError(f"{path}: {exc}") from None
    except InputError as exc:  # a work bound of the shape's checks: the file named too
        raise InputError(f"{path}: {exc}") from None


def json_values(text: str) -> int:
    """The values of JSON ``text`` (numbers, strings, arrays, objects), bounded without
    decoding it: its commas and opening brackets, plus one. Exact when no array or object is
    empty and no string holds a comma or a bracket (a shape's strings are names); strings are
    not skipped: that took seconds on a file of millions of them.

    Examples
    --------
    >>> json_values('{"vertices": [[0, 0], [1, 0], [0, 1]], "name": "a"}')
    12
    """
    return text.count(",") + text.count("[") + text.count("{") + 1


def check_json_values(text: str, name: str, max_values: int | None = None) -> None:
    """Refuse a JSON shape of more than ``max_values`` values (default: config's
    ``MAX_JSON_VALUES``) before it is decoded.

    Examples
    --------
    >>> check_json_values("[" + "[0, 0], " * 400_000 + "[0, 0]]", "big.json")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: big.json: the JSON holds about 1,200,004 values (3 per vertex: about 400,001 vertices), more than the 800,000 a shape file may hold (MAX_JSON_VALUES; a shape has at most 200,000 vertices): simplify the outline
    """
    max_values = MAX_JSON_VALUES if max_values is None else max_values
    count = json_values(text)
    if count > max_values:
        raise InputError(
            f"{name}: the JSON holds about {count:,} values (3 per vertex: about "
            f"{count // 3:,} vertices), more than the {max_values:,} a shape file may hold "
            f"(MAX_JSON_VALUES; a shape has at most {MAX_VERTICES:,} vertices): simplify the "
            "outline"
        )


def _reject_constant(name: str) -> float:
    raise ValueError(f"non-finite number {name} in the file")


def json_depth(text: str) -> int:
    """The deepest nesting of ``[`` and ``{`` in JSON ``text`` (brackets inside strings skipped).

    Linear in the text, vectorised and recursion-free, so it runs before the (recursive)
    decoder.

    Examples
    --------
    >>> json_depth('{"a": [[1, 2], "[[["]}')
    3
    """
    bare = _JSON_STRING.sub("", text).encode("utf-8", "replace")
    b = np.frombuffer(bare, dtype=np.uint8)
    # The brackets only, then +1 / -1 each: 8 bytes a bracket, not 24 a byte of the file.
    opens = np.isin(b, _OPENERS)
    brackets = opens[opens | np.isin(b, _CLOSERS)]
    step = np.where(brackets, 1, -1)
    return int(np.max(np.cumsum(step), initial=0))


# The strings' language, with the loop unrolled: the same matches as '"(?:[^"\\]|\\.)*"',
# 30 times faster on long strings (a 60 MB one took 27 s).
_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')
_OPENERS = np.frombuffer(b"[{", dtype=np.uint8)
_CLOSERS = np.frombuffer(b"]}", dtype=np.uint8)


def parse_json(text: str, name: str, max_depth: int = MAX_JSON_DEPTH, *, needs: str = "a shape needs 3", error: type[InputError] = InputError) -> Any:  # fmt: skip
    """Decode one JSON document of a user's file: the one decoder of every JSON input.

    Each of these is one InputError that names the file (``name``; empty for none) and the
    problem: nesting deeper than ``max_depth`` (the decoder recurses per level; ``needs``
    says how deep the format goes), malformed JSON (with its line and column), ``NaN`` or
    ``Infinity``, an integer too long to convert, and an object that repeats a key (JSON
    leaves open which value counts; Python's decoder keeps the last one silently). The
    last three are problems of the document's content, raised as ``error`` (a subclass of
    InputError: a shape file's are ShapeError).

    Examples
    --------
    >>> parse_json("[" * 100 + "]" * 100, "deep.json")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: deep.json: JSON nested too deeply (more than 64 levels; a shape needs 3)
    >>> parse_json('{"a": 2, "b": 1, "a": 3}', "twice.json")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: twice.json: malformed JSON: the key "a" appears twice in one object (JSON leaves open which value counts)
    """
    where = f"{name}: " if name else ""
    # A cheap upper bound first: the decoder recurses per level (RecursionError past ~1000).
    if text.count("[") + text.count("{") > max_depth and json_depth(text) > max_depth:
        raise InputError(f"{where}JSON nested too deeply (more than {max_depth} levels; {needs})")
    try:
        return json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_unique_keys)
    except json.JSONDecodeError as exc:  # its str() is ours to write: exc.doc is the file
        raise InputError(f"{where}malformed JSON at {json_problem(exc)}") from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise InputError(f"{where}JSON nested too deeply") from None
    except _RepeatedKey as exc:
        raise error(f"{where}malformed JSON: {exc}") from None
    except ValueError as exc:  # _reject_constant's message, or the integer-digits limit
        problem = str(exc) if "non-finite" in str(exc) else "a number too long to read"
        raise error(f"{where}{problem}") from None


class _RepeatedKey(ValueError):
    pass


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) != len(pairs):  # the rare case: find the first key seen twice
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen:
                raise _RepeatedKey(f'the key "{token(key)}" appears twice in one object (JSON leaves open which value counts)')  # fmt: skip
            seen.add(key)
    return out


def _reject_non_numbers(value: Any, where: str) -> None:
    """Raise ShapeError if a JSON boolean or string stands where a number belongs (Python's
    bool is an int, and float() reads "2"): a number in quotes is a string in JSON, refused
    as grasp and mesh files refuse it, naming the key and quoting nothing."""
    stack = [value]
    while stack:
        v = stack.pop()
        if isinstance(v, bool):
            raise ShapeError(f"malformed shape: {where} holds {str(v).lower()}, not a number")
        if isinstance(v, str):
            raise ShapeError(f"malformed shape: {where} holds a JSON string where a number belongs")  # fmt: skip
        if isinstance(v, list):
            stack.extend(v)


def shape_from_dict(data: Any, *, source: dict[str, Any] | None = None) -> Shape:
    """Build a shape from a parsed JSON object.

    Examples
    --------
    >>> shape_from_dict({"kind": "ellipse", "a": 2, "b": 1}).kind
    'ellipse'
    """
    if not isinstance(data, dict):
        raise ShapeError("malformed shape: the top level must be a JSON object")
    kind = data.get("kind", "polygon" if "vertices" in data else None)
    if kind is None:
        raise ShapeError('malformed shape: missing "kind"')
    if not isinstance(kind, str) or kind not in KINDS:  # a token of the value, no more
        shown = f"'{token(kind)}'" if isinstance(kind, str) else f"(a JSON {_json_type(kind)})"
        raise ShapeError(f"unknown kind {shown} (expected one of: {', '.join(KINDS)})")
    known = SHAPE_KEYS[kind] + _COMMON_KEYS
    unknown = [k for k in data if k not in known]
    if unknown:  # a misspelt parameter would otherwise be a default, silently
        shown = ", ".join(f'"{token(k)}"' for k in unknown[:5]) + (f" and {len(unknown) - 5} more" if len(unknown) > 5 else "")  # fmt: skip
        raise ShapeError(f"malformed {kind}: unknown key{'s' if len(unknown) > 1 else ''} {shown} (known: {', '.join(known)})")  # fmt: skip
    name = data.get("name", kind)
    if not isinstance(name, str):
        raise ShapeError('malformed shape: "name" must be a string')
    # shown in terminals, reports and figures: control characters, lone surrogates and
    # bidirectional overrides escaped once, here (issue 27), so no output meets them raw
    name = token(name, None)
    start = data.get("start", 0.0)
    for key in ("vertices", "points", "a", "b", "n", "center", "rotation_deg", "start"):
        # a string for a whole list gets the list's message, below
        if key in data and not (key in ("vertices", "points", "center") and isinstance(data[key], str)):  # fmt: skip
            _reject_non_numbers(data[key], f'"{key}"')
    _check_scalars(data, kind)
    common: dict[str, Any] = {"name": name, "start": start, "source": source}
    try:
        if kind == "polygon":
            return shapes.polygon(_required(data, "vertices"), **common)
        if kind == "spline":
            return shapes.spline(_required(data, "points"), **common)
        extra = {k: data[k] for k in ("center", "rotation_deg") if k in data}
        if kind == "ellipse":
            return shapes.ellipse(_required(data, "a"), _required(data, "b"), **extra, **common)
        return shapes.superellipse(
            _required(data, "a"), _required(data, "b"), data.get("n", 4.0), **extra, **common
        )
    except TypeError as exc:  # a parameter of the wrong JSON type
        raise ShapeError(f"malformed {kind}: {exc}") from None


def _check_scalars(data: dict[str, Any], kind: str) -> None:
    """Raise ShapeError naming the key (not the value) when a scalar parameter is no number.

    The constructors in :mod:`dualgrasp.geometry.shapes` quote a refused value; a value from a
    file is refused here first, by its JSON type (strings, numeric ones included, are refused
    before, by :func:`_reject_non_numbers`).
    """
    for key in ("a", "b", "n", "rotation_deg", "start"):
        value = data.get(key, 0.0)
        try:
            float(value)
        except (TypeError, ValueError):
            raise ShapeError(
                f'malformed {kind}: "{key}" must be a number, not a JSON {_json_type(value)}'
            ) from None
        except OverflowError:  # a JSON integer of hundreds of digits
            raise ShapeError(f'malformed {kind}: "{key}" is too large a number') from None


def _json_type(value: Any) -> str:
    """The JSON name of a decoded value's type (a message names it instead of quoting it)."""
    names = {bool: "boolean", int: "number", float: "number", str: "string", list: "array", dict: "object"}  # fmt: skip
    return "null" if value is None else names.get(type(value), type(value).__name__)


def _required(data: dict[str, Any], key: str) -> Any:
    if key not in data:
        raise ShapeError(f'malformed {data.get("kind", "shape")}: missing "{key}"')
    return data[key]


def read_shape_csv(path: str | Path) -> Shape:
    """Read polygon vertices from a CSV file, one ``x,y`` per line."""
    path = Path(path)
    text = _read_text(path)
    lines = line_count(text)
    if lines > MAX_CSV_LINES:  # before splitting: a Python string per line
        raise InputError(
            f"{path}: {lines:,} lines, more than the {MAX_CSV_LINES:,} a CSV shape may have "
            f"(MAX_CSV_LINES; comment and blank lines count too, and a shape has at most "
            f"{MAX_VERTICES:,} vertices): simplify the outline"
        )
    rows: list[tuple[float, float]] = []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split(",")]
        if not rows and [c.lower() for c in cells] == ["x", "y"]:
            continue
        # the place and the problem, never the line itself (the file may be a link to a secret)
        if len(cells) != 2:
            raise InputError(
                f"{path}: malformed CSV at line {lineno}: expected 2 numbers x,y, found "
                f"{len(cells)} cell{'s' if len(cells) != 1 else ''}"
            )
        xy = []
        for column, cell in enumerate(cells, start=1):
            try:
                xy.append(float(cell))
            except ValueError:
                raise InputError(
                    f"{path}: malformed CSV at line {lineno}, column {column}: not a number"
                ) from None
            if not math.isfinite(xy[-1]):
                raise ShapeError(f"{path}: non-finite number at line {lineno}, column {column}")
        rows.append((xy[0], xy[1]))
        if len(rows) > MAX_VERTICES:  # stop reading: the polygon would be refused anyway
            raise ShapeError(
                f"{path}: more than the {MAX_VERTICES:,} vertices a shape may have "
                "(simplify the outline)"
            )
    if not rows:
        raise InputError(f"{path}: malformed CSV: no vertices")
    try:
        return shapes.polygon(
            rows,
            name=token(path.stem, None),
            source={"type": "file", "format": "csv", "path": str(path)},
        )
    except ShapeError as exc:
        raise ShapeError(f"{path}: {exc}") from None
    except InputError as exc:  # a work bound of the polygon's checks: the file named too
        raise InputError(f"{path}: {exc}") from None


#: What :meth:`str.splitlines` splits at, besides ``\r\n`` (one break, counted twice below).
_LINE_BREAKS = ("\n", "\r", "\v", "\f", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029")


def line_count(text: str) -> int:
    r"""``len(text.splitlines())``, counted from the line breaks without making the lines.

    Examples
    --------
    >>> text = "x,y\r\n0,0\n\n1,0\r0,1\u2028# end"
    >>> line_count(text) == len(text.splitlines()) == 6
    True
    """
    breaks = sum(text.count(c) for c in _LINE_BREAKS) - text.count("\r\n")
    return breaks + (1 if text and not text.endswith(_LINE_BREAKS) else 0)


_PAIR_COLUMNS = ("x1", "y1", "nx1", "ny1", "x2", "y2", "nx2", "ny2")


def read_contact_pairs(path: str | Path) -> ContactPairs:
    """Read contact pairs from a CSV file with the header ``x1,y1,nx1,ny1,x2,y2,nx2,ny2``.

    Raises
    ------
    InputError, ContactError
        Missing file or columns, a non-number, a non-finite number or a zero normal; the
        message names the line.
    """
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such contact file")
    text = _read_text(path, "contact file")
    lines = line_count(text)
    if lines > MAX_CONTACT_PAIRS + 1:  # before splitting: a list of 8 floats a row is ~300 B
        raise InputError(
            f"{path}: {lines:,} lines, up to {lines - 1:,} contact pairs, more than the "
            f"{MAX_CONTACT_PAIRS:,} a contact file may hold (MAX_CONTACT_PAIRS; every line "
            "after the header counts, comment and blank lines too): split the file"
        )
    numbered = [
        (k, ln) for k, ln in enumerate(text.splitlines(), start=1)
        if ln.strip() and not ln.lstrip().startswith("#")
    ]  # fmt: skip
    if not numbered:
        raise InputError(f"{path}: malformed contact CSV: empty file")
    cols = _pair_columns(path, *numbered[0])
    width = len(_csv_cells(path, *numbered[0]))
    values = [_pair_row(path, lineno, line, cols, width) for lineno, line in numbered[1:]]
    if not values:
        raise InputError(f"{path}: malformed contact CSV: no pairs")
    a = np.array(values)
    return ContactPairs.from_arrays(a[:, 0:2], a[:, 2:4], a[:, 4:6], a[:, 6:8], source=str(path))


def _csv_cells(path: Path, lineno: int, line: str) -> list[str]:
    """The cells of one CSV line; the csv module's refusal (a field over its size limit) as
    one InputError (its text is a fixed phrase: no content)."""
    try:
        return next(csv.reader([line]), [])
    except csv.Error as exc:
        raise InputError(f"{path}: malformed contact CSV at line {lineno}: {token(str(exc), 48)}") from None  # fmt: skip


def _pair_columns(path: Path, lineno: int, header_line: str) -> list[int]:
    """The column of each of ``_PAIR_COLUMNS`` in the header line."""
    header = [h.strip() for h in _csv_cells(path, lineno, header_line)]
    missing = [c for c in _PAIR_COLUMNS if c not in header]
    if missing:
        raise InputError(
            f"{path}: malformed contact CSV: header must contain {','.join(_PAIR_COLUMNS)} "
            f"(missing {','.join(missing)})"
        )
    return [header.index(c) for c in _PAIR_COLUMNS]


def _pair_row(path: Path, lineno: int, line: str, cols: list[int], width: int) -> list[float]:
    """The 8 numbers of one pair's line, checked: no more cells than the header names (a
    number there would be dropped unseen; empty trailing cells are a spreadsheet's), finite,
    and no zero normal."""
    row = _csv_cells(path, lineno, line)
    if len(row) > width and any(c.strip() for c in row[width:]):
        raise InputError(
            f"{path}: malformed contact CSV at line {lineno}: {len(row)} cells, the header names {width}"
        )
    try:
        vals = [float(row[c]) for c in cols]
    except (ValueError, IndexError):
        raise InputError(
            f"{path}: malformed contact CSV at line {lineno}: expected 8 numbers"
        ) from None
    if not all(math.isfinite(v) for v in vals):
        raise ContactError(f"{path}: non-finite number at line {lineno}")
    if (vals[2] == 0 and vals[3] == 0) or (vals[6] == 0 and vals[7] == 0):
        raise ContactError(f"{path}: zero normal at line {lineno}")
    return vals
