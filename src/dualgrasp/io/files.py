"""Reading shapes and contact lists from files, with validation.

Every problem becomes a :class:`~dualgrasp.errors.ShapeError` or
:class:`~dualgrasp.errors.InputError` whose message names the file and the problem.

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
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.errors import ContactError, InputError, ShapeError
from dualgrasp.geometry import shapes
from dualgrasp.geometry.shapes import Shape

__all__ = [
    "load_shape",
    "shape_from_dict",
    "read_shape_json",
    "read_shape_csv",
    "read_contact_pairs",
    "ContactPairs",
    "SHAPE_LOADERS",
    "KINDS",
]

KINDS = ("polygon", "ellipse", "superellipse", "spline")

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


def _read_text(path: Path) -> str:
    try:
        # utf-8-sig: spreadsheets often write a byte-order mark before the header.
        return path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{path}: malformed file: not UTF-8 text") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read file: {exc.strerror or exc}") from None


def read_shape_json(path: str | Path) -> Shape:
    """Read a shape from a JSON file (see the module docstring for the format)."""
    path = Path(path)
    text = _read_text(path)
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"{path}: malformed JSON at line {exc.lineno} column {exc.colno}: {exc.msg}"
        ) from None
    except ValueError as exc:
        raise ShapeError(f"{path}: {exc}") from None
    try:
        return shape_from_dict(data, source={"type": "file", "format": "json", "path": str(path)})
    except ShapeError as exc:
        raise ShapeError(f"{path}: {exc}") from None


def _reject_constant(name: str) -> float:
    raise ValueError(f"non-finite number {name} in the file")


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
    if not isinstance(kind, str) or kind not in KINDS:
        raise ShapeError(f"unknown kind {kind!r} (expected one of: {', '.join(KINDS)})")
    name = data.get("name", kind)
    if not isinstance(name, str):
        raise ShapeError('malformed shape: "name" must be a string')
    start = data.get("start", 0.0)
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


def _required(data: dict[str, Any], key: str) -> Any:
    if key not in data:
        raise ShapeError(f'malformed {data.get("kind", "shape")}: missing "{key}"')
    return data[key]


def read_shape_csv(path: str | Path) -> Shape:
    """Read polygon vertices from a CSV file, one ``x,y`` per line."""
    path = Path(path)
    text = _read_text(path)
    rows: list[tuple[float, float]] = []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in line.split(",")]
        if not rows and [c.lower() for c in cells] == ["x", "y"]:
            continue
        if len(cells) != 2:
            raise InputError(
                f"{path}: malformed CSV at line {lineno}: expected 'x,y', got {line[:60]!r}"
            )
        try:
            x, y = float(cells[0]), float(cells[1])
        except ValueError:
            raise InputError(
                f"{path}: malformed CSV at line {lineno}: not a number in {line[:60]!r}"
            ) from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ShapeError(f"{path}: non-finite number at line {lineno}: {line[:60]!r}")
        rows.append((x, y))
    if not rows:
        raise InputError(f"{path}: malformed CSV: no vertices")
    try:
        return shapes.polygon(
            rows, name=path.stem, source={"type": "file", "format": "csv", "path": str(path)}
        )
    except ShapeError as exc:
        raise ShapeError(f"{path}: {exc}") from None


class ContactPairs:
    """Explicit contact pairs: positions and inward unit normals, each of shape (M, 2).

    Examples
    --------
    >>> cp = ContactPairs.from_arrays([[0, 0]], [[1, 0]], [[2, 0]], [[-3, 0]])
    >>> cp.n2.tolist(), len(cp)
    ([[-1.0, 0.0]], 1)
    """

    __slots__ = ("p1", "n1", "p2", "n2", "source")

    def __init__(self, p1: np.ndarray, n1: np.ndarray, p2: np.ndarray, n2: np.ndarray, source: str = "") -> None:  # fmt: skip
        self.p1, self.n1, self.p2, self.n2, self.source = p1, n1, p2, n2, source

    def __len__(self) -> int:
        return len(self.p1)

    @classmethod
    def from_arrays(cls, p1: Any, n1: Any, p2: Any, n2: Any, source: str = "") -> ContactPairs:
        """Validate and normalise; raise ContactError on zero or non-finite values."""
        arrays = []
        for label, value in (("p1", p1), ("n1", n1), ("p2", p2), ("n2", n2)):
            a = np.asarray(value, dtype=float).reshape(-1, 2)
            bad = ~np.all(np.isfinite(a), axis=1)
            if np.any(bad):
                raise ContactError(f"pair {int(np.argmax(bad))}: {label} has a non-finite number")
            arrays.append(a)
        if len({len(a) for a in arrays}) != 1:
            raise ContactError("p1, n1, p2, n2 must have the same number of rows")
        for label, k in (("n1", 1), ("n2", 3)):
            norm = np.hypot(arrays[k][:, 0], arrays[k][:, 1])
            zero = norm <= 1e-300
            if np.any(zero):
                raise ContactError(f"pair {int(np.argmax(zero))}: {label} is a zero normal")
            arrays[k] = arrays[k] / norm[:, None]
        return cls(*arrays, source=source)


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
    text = _read_text(path)
    numbered = [
        (k, ln) for k, ln in enumerate(text.splitlines(), start=1)
        if ln.strip() and not ln.lstrip().startswith("#")
    ]  # fmt: skip
    if not numbered:
        raise InputError(f"{path}: malformed contact CSV: empty file")
    cols = _pair_columns(path, numbered[0][1])
    values = [_pair_row(path, lineno, line, cols) for lineno, line in numbered[1:]]
    if not values:
        raise InputError(f"{path}: malformed contact CSV: no pairs")
    a = np.array(values)
    return ContactPairs.from_arrays(a[:, 0:2], a[:, 2:4], a[:, 4:6], a[:, 6:8], source=str(path))


def _pair_columns(path: Path, header_line: str) -> list[int]:
    """The column of each of ``_PAIR_COLUMNS`` in the header line."""
    header = [h.strip() for h in next(csv.reader([header_line]))]
    missing = [c for c in _PAIR_COLUMNS if c not in header]
    if missing:
        raise InputError(
            f"{path}: malformed contact CSV: header must contain {','.join(_PAIR_COLUMNS)} "
            f"(missing {','.join(missing)})"
        )
    return [header.index(c) for c in _PAIR_COLUMNS]


def _pair_row(path: Path, lineno: int, line: str, cols: list[int]) -> list[float]:
    """The 8 numbers of one pair's line, checked: finite, and no zero normal."""
    row = next(csv.reader([line]))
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
