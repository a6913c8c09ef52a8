"""Shapes from SVG drawings: the outer closed path, flattened to a tolerance.

:func:`load_svg` reads an SVG file with `svgelements <https://pypi.org/project/svgelements/>`_
(``reify=True``, so every ``transform`` and the ``viewBox`` are applied), takes the closed
subpath enclosing the largest area over all ``path``, ``rect``, ``circle``, ``ellipse``,
``polygon`` and ``polyline`` elements (or only those under the element named by ``svg_id``),
flattens its curves so that no point of the polygon is farther than ``tolerance`` from the
drawn curve, and returns a validated polygon (:func:`dualgrasp.geometry.shapes.polygon`).

Conventions
-----------
- **Units.** Lengths are in the unit of the root ``width`` when it is an absolute unit
  (``mm``, ``cm``, ``in``, ``pt``, ``pc``), else in px (CSS pixels, 96 per inch: the user
  units of a drawing without a ``viewBox`` scaling). ``unit=`` asks for another one.
- **y points up.** SVG's y axis points down; the result is mirrored so y points up, about
  the page's bottom edge when the page height is known (``height`` or ``viewBox``: the
  page's bottom-left corner becomes the origin) and about the x axis otherwise.
- **Tolerance.** By default ``1e-4`` of the diagonal of the chosen outline's bounding box,
  reported in ``Shape.source["tolerance"]`` and in a note. Arcs and Bezier curves are cut
  into pieces whose chord error is bounded by the tolerance (second-derivative bound).
- **Safety.** The file is checked with the standard library's expat parser before
  svgelements sees it: any ``<!ENTITY>`` declaration is refused (external entities could
  read local files, nested ones expand without bound), and external DTDs are never loaded.
  svgelements resolves ``<use>`` only inside the document and loads no images, so reading
  a drawing opens no other file and fetches nothing.
- **Bounds.** The same expat pass counts what parsing would build, expanding ``<use>`` by
  counting, never copying: past config's ``MAX_SVG_ELEMENTS`` elements, ``MAX_SVG_USE_DEPTH``
  levels of references, ``MAX_SVG_SEGMENTS`` path segments, a reference cycle or
  :data:`MAX_NESTING` levels of elements, the file is refused before svgelements sees it.
  The outline's vertices (straight segments and flattened curves) are capped by
  :data:`MAX_VERTICES`. Files are read only if regular, up to :data:`MAX_FILE_BYTES`.

Errors are :class:`~dualgrasp.errors.InputError` (unreadable file, malformed XML, refused
entity, not an SVG, bad option) or :class:`~dualgrasp.errors.ShapeError` (no closed path, a
self-intersecting outline); each message starts with the file name.

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> _ = (d / "r.svg").write_text(
...     '<svg xmlns="http://www.w3.org/2000/svg" width="40mm" height="20mm" viewBox="0 0 40 20">'
...     '<rect id="plate" x="1" y="1" width="4" height="2"/></svg>')
>>> s = load_svg(d / "r.svg")
>>> s.name, round(s.perimeter, 9), round(s.area, 9), s.source["unit"]
('plate', 12.0, 8.0, 'mm')
>>> s.vertices.round(9).tolist()  # y up: the rect's top edge y = 1 is now at 20 - 1 = 19
[[1.0, 19.0], [1.0, 17.0], [5.0, 17.0], [5.0, 19.0]]
>>> _ = (d / "open.svg").write_text(
...     '<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L 1 0 L 1 1"/></svg>')
>>> load_svg(d / "open.svg")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
dualgrasp.errors.ShapeError: .../open.svg: no closed path (found 1 open path: ...)
"""

from __future__ import annotations

import io
import logging
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from xml.parsers import expat

import numpy as np
from numpy.typing import NDArray

from dualgrasp import config
from dualgrasp.config import SVG_RELATIVE_TOLERANCE as DEFAULT_RELATIVE_TOLERANCE
from dualgrasp.errors import InputError, ShapeError, token
from dualgrasp.geometry import shapes
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import SHAPE_LOADERS, read_input_bytes

__all__ = ["load_svg", "check_svg_xml", "DEFAULT_RELATIVE_TOLERANCE", "UNITS", "MAX_VERTICES"]

log = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: Output units accepted by ``unit=`` (and recognised on the root ``width``).
UNITS = ("px", "mm", "cm", "in", "pt", "pc")
#: Refuse outlines of more vertices than this, straight segments and flattened curves
#: together (config.MAX_VERTICES: a tolerance far too small, or a huge path).
MAX_VERTICES = config.MAX_VERTICES
#: Refuse files larger than this many bytes (config.MAX_FILE_BYTES).
MAX_FILE_BYTES = config.MAX_FILE_BYTES
#: Elements nested deeper than this are refused before parsing (config.MAX_SVG_NESTING).
MAX_NESTING = config.MAX_SVG_NESTING
#: Numbers in path data or point lists (2 per vertex of a straight path).
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
#: A character of path data (``d``) or of a point list that, once its numbers are blanked
#: out, is neither a path command nor a separator (whitespace, comma).
_PATH_BAD = re.compile(r"[^\s,MmZzLlHhVvCcSsQqTtAa]")
_POINTS_BAD = re.compile(r"[^\s,]")
#: Path segments counted for a basic shape element (a rect, circle or ellipse: 4 arcs or lines).
_BASIC_SEGMENTS = 4

_MASK_OPTIONS = frozenset({"threshold", "pixel_size", "component"})
_TAGS = {
    "Path": "path",
    "Rect": "rect",
    "Circle": "circle",
    "Ellipse": "ellipse",
    "Polygon": "polygon",
    "Polyline": "polyline",
    "SimpleLine": "line",
}


def check_svg_xml(data: bytes, name: str = "<svg>") -> dict[str, str]:
    """Check that ``data`` is well-formed XML with an ``<svg>`` root and no entity declarations.

    This runs before any SVG parsing, with the standard library's expat parser, which
    performs no I/O: external DTDs are not loaded (parameter-entity parsing is off) and any
    ``<!ENTITY ...>`` declaration, internal or external, is refused.

    Parameters
    ----------
    data : bytes
        The file's content.
    name : str
        Used in error messages (the file name).

    Returns
    -------
    dict
        The root element's attributes.

    Raises
    ------
    InputError
        Malformed XML, an entity declaration, or a root element other than ``svg``.

    Examples
    --------
    >>> check_svg_xml(b'<svg xmlns="http://www.w3.org/2000/svg" width="3mm"/>')["width"]
    '3mm'
    >>> check_svg_xml(b'<!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]><svg>&x;</svg>', "a.svg")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: a.svg: refused: the document declares the entity 'x' (entity declarations can read local files or expand without bound; remove the DOCTYPE's internal subset)
    >>> check_svg_xml(b"<svg><rect></svg>", "b.svg")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: b.svg: malformed XML: mismatched tag: line 1, column 13
    """
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    root: list[tuple[str, dict[str, str]]] = []

    # Names from the document (an entity, a tag, an id) are shown only as tokens: the file
    # may be a link to a secret, and the message reaches the terminal and audit records.
    def refuse(entity: str) -> None:
        raise InputError(
            f"{name}: refused: the document declares the entity '{token(entity)}' (entity "
            "declarations can read local files or expand without bound; remove the "
            "DOCTYPE's internal subset)"
        )

    def on_entity(entity: str, *_: Any) -> None:
        refuse(entity)

    def on_external_ref(
        context: str, base: str | None, system_id: str | None, public_id: str | None
    ) -> int:
        raise InputError(f"{name}: refused: reference to the external entity '{token(system_id)}'")  # fmt: skip

    scan = _Prescan(name)

    def on_start(tag: str, attrs: dict[str, str]) -> None:
        if not root:
            root.append((tag, attrs))
        scan.start(tag, attrs)

    parser.EntityDeclHandler = on_entity
    parser.UnparsedEntityDeclHandler = on_entity
    parser.ExternalEntityRefHandler = on_external_ref
    parser.StartElementHandler = on_start
    parser.EndElementHandler = scan.end
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:  # expat's fixed phrase for the code, and the place
        where = f"line {exc.lineno}, column {exc.offset}"
        raise InputError(f"{name}: malformed XML: {expat.ErrorString(exc.code)}: {where}") from None  # fmt: skip
    scan.check_budget()
    if not root:  # pragma: no cover - expat reports "no element found" first
        raise InputError(f"{name}: malformed XML: no element")
    tag, attrs = root[0]
    if tag.rsplit(":", 1)[-1] != "svg":
        raise InputError(f"{name}: not an SVG drawing (the root element is <{token(tag)}>, not <svg>)")  # fmt: skip
    if "viewBox" in attrs:
        box = _NUMBER.findall(attrs["viewBox"])
        if len(box) != 4 or _POINTS_BAD.search(_NUMBER.sub(" ", attrs["viewBox"])) or not (float(box[2]) > 0 and float(box[3]) > 0):  # fmt: skip
            # SVG 1.1, 7.7: a negative width or height is an error, zero disables rendering
            raise InputError(f"{name}: the root's viewBox {token(attrs['viewBox'])!r} is not four numbers with a positive width and height (min-x min-y width height)")  # fmt: skip
    return attrs


class _Prescan:
    """What parsing the drawing would build, counted on expat's events before svgelements runs.

    Each element is a node: its own path segments (coordinate pairs of ``d`` or ``points``),
    its children, and for ``<use>`` the element it copies. :meth:`check_budget` expands the
    references by counting (never copying), so a file whose ``<use>`` chains multiply to 10^7
    elements is refused in milliseconds, with the numbers.
    """

    def __init__(self, name: str) -> None:
        self.name = name
        self.segments: list[int] = []
        self.children: list[list[int]] = []
        self.href: list[str | None] = []
        self.ids: dict[str, int] = {}
        self.stack: list[int] = []

    def start(self, tag: str, attrs: dict[str, str]) -> None:
        k = len(self.segments)
        local = tag.rsplit(":", 1)[-1]
        if local in _DATA:
            _check_data(self.name, local, attrs, k)
        self.segments.append(_segment_estimate(local, attrs))
        self.children.append([])
        ref = next((v for a, v in attrs.items() if a == "href" or a.endswith(":href")), None)
        self.href.append(ref[1:] if local == "use" and ref and ref.startswith("#") else None)
        if "id" in attrs:
            self.ids.setdefault(attrs["id"], k)
        if self.stack:
            self.children[self.stack[-1]].append(k)
        self.stack.append(k)
        if len(self.stack) > MAX_NESTING:
            raise InputError(f"{self.name}: refused: elements nested more than {MAX_NESTING} deep")

    def end(self, tag: str) -> None:
        self.stack.pop()

    def check_budget(self) -> None:
        """Refuse when the expanded drawing passes config's element, depth or segment caps."""
        if not self.segments:
            return
        n = len(self.segments)
        elements = [0] * n
        segments = [0] * n
        depth = [0] * n
        state = [0] * n  # 0 unvisited, 1 on the path (a cycle if met again), 2 done
        todo = [(0, False)]
        while todo:  # post-order over children and use targets, without recursion
            k, expanded = todo.pop()
            if expanded:
                target = self._target(k)
                below = self.children[k] + ([target] if target is not None else [])
                elements[k] = 1 + sum(elements[c] for c in below)
                segments[k] = self.segments[k] + sum(segments[c] for c in below)
                depth[k] = max([depth[c] for c in self.children[k]] + [0])
                if target is not None:
                    depth[k] = max(depth[k], 1 + depth[target])
                state[k] = 2
                self._check(elements[k], segments[k], depth[k])
                continue
            if state[k] == 2:
                continue
            state[k] = 1
            todo.append((k, True))
            target = self._target(k)
            for c in self.children[k] + ([target] if target is not None else []):
                if state[c] == 1:
                    raise InputError(
                        f"{self.name}: refused: a <use> reference cycle (through "
                        f"#{token(self.href[k] or self.href[c])}) would expand without end"
                    )
                if state[c] == 0:
                    todo.append((c, False))

    def _target(self, k: int) -> int | None:
        ref = self.href[k]
        return self.ids.get(ref) if ref is not None else None

    def _check(self, elements: int, segments: int, depth: int) -> None:
        if depth > config.MAX_SVG_USE_DEPTH:
            raise InputError(
                f"{self.name}: refused: <use> references nested at least {depth} deep (the cap is "
                f"{config.MAX_SVG_USE_DEPTH})"
            )
        if elements > config.MAX_SVG_ELEMENTS:
            raise InputError(
                f"{self.name}: refused: expanding its <use> references would make at least "
                f"{elements:,} elements (the cap is {config.MAX_SVG_ELEMENTS:,})"
            )
        if segments > config.MAX_SVG_SEGMENTS:
            raise InputError(
                f"{self.name}: refused: the drawing has at least {segments:,} path segments "
                f"after <use> expansion (the cap is {config.MAX_SVG_SEGMENTS:,})"
            )


#: The elements whose geometry is a list of numbers: the attribute and what may join them.
_DATA = {"path": ("d", _PATH_BAD), "polygon": ("points", _POINTS_BAD), "polyline": ("points", _POINTS_BAD)}  # fmt: skip


def _check_data(name: str, local: str, attrs: dict[str, str], k: int) -> None:
    """Refuse path data or a point list holding what is neither a number nor a command.

    A renderer draws such a path up to the first bad token and drops the rest, silently
    (``L NaN 1`` ends it there); a shape cut short that way is no shape the file meant.
    """
    key, bad = _DATA[local]
    text = attrs.get(key, "")
    if bad.search(_NUMBER.sub(" ", text)) is None:  # the common case, at C speed
        return
    hit = bad.search(_NUMBER.sub(lambda m: " " * len(m.group()), text))  # positions kept
    assert hit is not None  # the same characters are left, in their places
    i = j = hit.start()
    while i > 0 and not (text[i - 1].isspace() or text[i - 1] == ","):
        i -= 1
    while j < len(text) and not (text[j].isspace() or text[j] == ","):
        j += 1
    label = f"<{local} id='{token(attrs['id'])}'>" if "id" in attrs else f"<{local}> (element {k + 1})"  # fmt: skip
    what = "neither a number nor a path command" if local == "path" else "not a number"
    raise InputError(f"{name}: the {key!r} of {label} holds {token(text[i:j])!r} at character {hit.start() + 1}, which is {what}")  # fmt: skip


def _segment_estimate(local: str, attrs: dict[str, str]) -> int:
    """Path segments an element draws: coordinate pairs of ``d``/``points``, 4 for a basic shape."""
    if local == "path":
        return _NUMBER.subn("", attrs.get("d", ""))[1] // 2
    if local in ("polygon", "polyline"):
        return _NUMBER.subn("", attrs.get("points", ""))[1] // 2
    if local in ("rect", "circle", "ellipse", "line"):
        return _BASIC_SEGMENTS
    return 0


def load_svg(
    path: str | Path,
    *,
    svg_id: str | None = None,
    tolerance: float | None = None,
    unit: str | None = None,
    **options: Any,
) -> Shape:
    """The outer closed path of an SVG file as a polygon (see the module docstring).

    Parameters
    ----------
    path : str or Path
        The ``.svg`` file.
    svg_id : str, optional
        The ``id`` of the element to use: a shape element, or a group (``g``, ``use``,
        ``svg``) whose largest closed subpath is taken. Default: the whole drawing.
    tolerance : float, optional
        Largest distance between the polygon and the drawn curves, in the output unit.
        Default: ``DEFAULT_RELATIVE_TOLERANCE`` times the outline's bounding-box diagonal.
    unit : str, optional
        Output unit, one of :data:`UNITS`. Default: the unit of the root ``width`` if
        absolute, else ``px``.
    **options
        Options of other formats (``threshold``, ``pixel_size``, ``component``) are ignored.

    Returns
    -------
    Shape
        A polygon, with ``source = {"type": "svg", "path", "id", "element", "unit",
        "tolerance", "page_height"}`` and notes on what was flattened or ignored.

    Raises
    ------
    InputError
        Unreadable or malformed file, refused entity, unknown id, bad option value.
    ShapeError
        No closed path, or an outline that is not a simple polygon (self-intersection).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "c.svg"
    >>> _ = f.write_text('<svg xmlns="http://www.w3.org/2000/svg"><circle r="3"/></svg>')
    >>> s = load_svg(f, tolerance=1e-3)
    >>> abs(s.area / (9 * 3.141592653589793) - 1) < 1e-3, s.source["tolerance"]
    (True, 0.001)
    """
    unknown = set(options) - _MASK_OPTIONS
    if unknown:
        raise TypeError(
            f"load_svg() got unexpected keyword arguments: {', '.join(sorted(unknown))}"
        )
    path = Path(path)
    name = str(path)
    tolerance = _checked_options(name, svg_id, tolerance, unit)
    data = _read_bytes(path)
    root_attrs = check_svg_xml(data, name)
    se, svg = _parse_svg(data, name)
    page = _page(svg, se, root_attrs, unit)

    elements = _candidate_elements(svg, se, svg_id, name)
    subpaths, open_count = _closed_subpaths(elements, se)
    if not subpaths:
        raise _no_closed_path(name, svg_id, open_count)
    element, segments, diag_px = _largest_subpath(subpaths, se, name)
    default_tol = tolerance is None
    if tolerance is None:
        tol_px = DEFAULT_RELATIVE_TOLERANCE * diag_px
    else:
        tol_px = tolerance * page.px_per_unit
    if not tol_px > 0:  # a zero-size outline: any tolerance works; polygon() refuses it
        tol_px = 1.0
    pts_px, curved = _flatten(segments, se, tol_px, name)

    pts = pts_px / page.px_per_unit
    pts[:, 1] = (page.height - pts[:, 1]) if page.height is not None else -pts[:, 1]
    pts = _drop_repeats(pts) + 0.0  # + 0.0: no -0.0 in messages and output
    tol_out = tol_px / page.px_per_unit

    element_id = getattr(element, "id", None)
    tag = _tag(element)
    notes = _notes(name, page.unit, tol_out if curved else None, default_tol, len(subpaths) - 1)
    if open_count:
        log.info("%s: %d open paths ignored", name, open_count)
    shapes.check_magnitude(pts, f"{name}: the outline")  # overflow bounds, own message
    source: dict[str, Any] = {
        "type": "svg",
        "path": name,
        "id": element_id,
        "element": tag,
        "unit": page.unit,
        "tolerance": tol_out,
        "page_height": page.height,
    }
    try:
        return shapes.polygon(
            pts,
            name=token(svg_id or element_id or path.stem, None),
            source=source,
            notes=tuple(notes),
        )
    except ShapeError as exc:
        raise ShapeError(f"{name}: the outline ({_label(element)}) is not a simple polygon: {exc}") from None  # fmt: skip
    except InputError as exc:  # a work bound of the polygon's checks (config)
        raise InputError(f"{name}: the outline ({_label(element)}): {exc}") from None


@dataclass(frozen=True)
class _Page:
    """The output unit and the page's height in it (None: mirror about the x axis)."""

    unit: str
    px_per_unit: float
    height: float | None


def _checked_options(name: str, svg_id: Any, tolerance: Any, unit: str | None) -> float | None:
    """Check ``svg_id`` and ``unit``; the tolerance as a float (None: the default)."""
    if svg_id is not None and (not isinstance(svg_id, str) or not svg_id):
        raise InputError(f"{name}: svg_id must be a non-empty string, got {token(svg_id)}")
    if tolerance is not None:
        tolerance = _positive_tolerance(name, tolerance)
    if unit is not None and unit not in UNITS:
        raise InputError(f"{name}: unknown unit {unit!r} (expected one of: {', '.join(UNITS)})")
    return tolerance


def _parse_svg(data: bytes, name: str) -> tuple[Any, Any]:
    """The svgelements module and the parsed drawing (``reify=True``)."""
    try:
        import svgelements as se
    except ModuleNotFoundError:  # pragma: no cover - a declared dependency
        raise InputError(
            f"{name}: reading SVG files needs svgelements (pip install svgelements)"
        ) from None

    try:
        svg = se.SVG.parse(io.BytesIO(data), reify=True)
    except Exception as exc:  # svgelements raises many kinds of exception on bad input
        # the type, not the text: svgelements' messages quote the attribute it choked on
        raise InputError(
            f"{name}: cannot parse the SVG drawing (svgelements raised {type(exc).__name__})"
        ) from None
    return se, svg


def _page(svg: Any, se: Any, root_attrs: dict[str, str], unit: str | None) -> _Page:
    out_unit = unit or _document_unit(root_attrs)
    px_per_unit = float(se.Length(f"1{out_unit}").value(ppi=se.DEFAULT_PPI))
    page_known = "viewBox" in root_attrs or not _is_percent_or_missing(root_attrs.get("height"))
    page_height = float(svg.height) / px_per_unit if page_known and svg.height else None
    return _Page(out_unit, px_per_unit, page_height)


def _no_closed_path(name: str, svg_id: str | None, open_count: int) -> ShapeError:
    where = f" in element {svg_id!r}" if svg_id else ""
    if open_count:
        s = "s" if open_count > 1 else ""
        return ShapeError(
            f"{name}: no closed path{where} (found {open_count} open path{s}: close "
            "it with Z, or make it end where it starts)"
        )
    return ShapeError(f"{name}: no closed path{where} (no path, rect, circle, ellipse or polygon)")


def _largest_subpath(
    subpaths: list[tuple[Any, list[Any], float]], se: Any, name: str
) -> tuple[Any, list[Any], float]:
    """The subpath enclosing the largest area (then the largest box, then the first)."""
    # Rank by the enclosed area of a coarse flattening; the caller flattens the winner finely.
    ranked = []
    for order, (element, segments, diag) in enumerate(subpaths):
        coarse = _flatten(segments, se, 1e-3 * diag if diag > 0 else 1.0, name)[0]
        label = _label(element, "a ")
        if not np.all(np.isfinite(coarse)):
            raise ShapeError(f"{name}: non-finite coordinates in {label}")
        if coarse.size and float(np.max(np.abs(coarse))) > config.MAX_COORDINATE:
            raise ShapeError(
                f"{name}: coordinates of {label} beyond {config.MAX_COORDINATE:g} (px) in "
                "magnitude: lengths and areas would overflow; rescale the drawing"
            )
        area = abs(_shoelace(coarse))
        box = float(np.prod(np.ptp(coarse, axis=0))) if len(coarse) else 0.0
        ranked.append((area, box, -order, element, segments, diag))
    ranked.sort(key=lambda r: r[:3], reverse=True)
    _, _, _, element, segments, diag = ranked[0]
    return element, segments, diag


def _notes(
    name: str, unit: str, tol_out: float | None, default_tol: bool, others: int
) -> list[str]:
    """Notes on the flattening (``tol_out`` None: nothing was curved) and the other paths."""
    notes: list[str] = []
    if tol_out is not None:
        how = (
            f"default: {DEFAULT_RELATIVE_TOLERANCE:g} of the outline's size"
            if default_tol
            else "given"
        )
        notes.append(f"curves flattened to tolerance {tol_out:.6g} {unit} ({how})")
    if others > 0:
        notes.append(
            f"{others} other closed path{'s' if others > 1 else ''} ignored (holes or other "
            "outlines): the one enclosing the largest area was used (choose another with svg_id)"
        )
        log.info("%s: %d other closed paths ignored", name, others)
    return notes


def _positive_tolerance(name: str, value: Any) -> float:
    try:
        tol = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name}: tolerance must be a number, got {value!r}") from None
    if not (math.isfinite(tol) and tol > 0):
        raise InputError(f"{name}: tolerance must be a finite number > 0, got {value!r}")
    return tol


def _read_bytes(path: Path) -> bytes:
    return read_input_bytes(path, MAX_FILE_BYTES)


def _label(element: Any, article: str = "") -> str:
    """An element as a message names it: ``#id`` (a token of the id) or ``<tag>``."""
    element_id = getattr(element, "id", None)
    return f"#{token(element_id)}" if element_id else f"{article}<{_tag(element)}>"


def _tag(element: Any) -> str:
    return _TAGS.get(type(element).__name__, type(element).__name__.lower())


def _is_percent_or_missing(value: str | None) -> bool:
    return value is None or value.strip().endswith("%") or not value.strip()


def _document_unit(attrs: dict[str, str]) -> str:
    width = (attrs.get("width") or "").strip().lower()
    for u in UNITS:
        if width.endswith(u) and u != "px":
            return u
    return "px"


def _candidate_elements(svg: Any, se: Any, svg_id: str | None, name: str) -> list[Any]:
    """Shape elements of the drawing, or of the element named ``svg_id``."""
    everything = list(svg.elements())
    if svg_id is None:
        return [e for e in everything if isinstance(e, se.Shape)]
    chosen = next((e for e in everything if getattr(e, "id", None) == svg_id), None)
    if chosen is None:
        ids = sorted({e.id for e in everything if getattr(e, "id", None)})
        listed = ", ".join(token(i) for i in ids[:12]) + (", ..." if len(ids) > 12 else "")
        raise InputError(
            f"{name}: no element with id {svg_id!r} (ids in the drawing: {listed or 'none'})"
        )
    if isinstance(chosen, se.Shape):
        return [chosen]
    if hasattr(chosen, "select"):
        return [e for e in chosen.select() if isinstance(e, se.Shape)]
    raise InputError(f"{name}: element {svg_id!r} is a {type(chosen).__name__}, not a shape")


def _closed_subpaths(
    elements: list[Any], se: Any
) -> tuple[list[tuple[Any, list[Any], float]], int]:
    """(element, segments, bounding-box diagonal in px) of each closed subpath; open count."""
    closed: list[tuple[Any, list[Any], float]] = []
    open_count = 0
    for element in elements:
        path = abs(se.Path(element))  # abs(): a copy with the transform applied (reified)
        for sub in path.as_subpaths():
            segs = [s for s in sub if s is not None]
            drawn = [s for s in segs if not isinstance(s, se.Move | se.Close)]
            if not drawn:
                continue
            start = _xy(segs[0].end if isinstance(segs[0], se.Move) else drawn[0].start)
            end = _xy(drawn[-1].end)
            box = se.Path(segs).bbox()
            diag = math.hypot(box[2] - box[0], box[3] - box[1]) if box else 0.0
            ends_meet = math.dist(start, end) <= 1e-9 * max(diag, 1e-300)
            if isinstance(segs[-1], se.Close) or ends_meet:
                closed.append((element, segs, diag))
            else:
                open_count += 1
    return closed, open_count


def _xy(point: Any) -> tuple[float, float]:
    return (float(point.x), float(point.y))


def _pieces(seg: Any, se: Any, tol: float) -> int:
    """Number of equal parameter steps keeping the chord error of ``seg`` below ``tol``.

    Linear interpolation of a curve r(t) over steps of h has error <= h^2 max|r''| / 8.
    """
    if isinstance(seg, se.CubicBezier):
        p = np.array([_xy(seg.start), _xy(seg.control1), _xy(seg.control2), _xy(seg.end)])
        d2 = 6.0 * max(np.hypot(*(p[0] - 2 * p[1] + p[2])), np.hypot(*(p[1] - 2 * p[2] + p[3])))
    elif isinstance(seg, se.QuadraticBezier):
        p = np.array([_xy(seg.start), _xy(seg.control), _xy(seg.end)])
        d2 = 2.0 * float(np.hypot(*(p[0] - 2 * p[1] + p[2])))
    elif isinstance(seg, se.Arc):
        d2 = max(abs(float(seg.rx)), abs(float(seg.ry))) * float(seg.sweep) ** 2
    else:  # pragma: no cover - other curve types are converted by svgelements
        d2 = float(seg.length()) ** 2
    if not math.isfinite(d2):
        return 1
    return max(1, math.ceil(math.sqrt(d2 / (8.0 * tol))))


def _flatten(segments: list[Any], se: Any, tol: float, name: str) -> tuple[Array, bool]:
    """Vertices (px, y down) of a closed subpath, curves cut to ``tol``; and whether any curve."""
    points: list[Array] = []
    curved = False
    total = 0
    for seg in segments:
        if isinstance(seg, se.Close):
            continue
        if isinstance(seg, se.Move | se.Line):
            if seg.end is not None:
                points.append(np.array([_xy(seg.end)]))
                total += 1
                if total > MAX_VERTICES:  # straight segments count against the cap too
                    raise InputError(
                        f"{name}: the outline has more than {MAX_VERTICES:,} vertices "
                        "(straight segments and flattened curves); simplify the drawing"
                    )
            continue
        curved = True
        n = _pieces(seg, se, tol)
        total += n
        if total > MAX_VERTICES:
            raise InputError(
                f"{name}: the tolerance is too small for this drawing (more than "
                f"{MAX_VERTICES} vertices); give a larger tolerance"
            )
        t = np.linspace(0.0, 1.0, n + 1)[1:]
        points.append(np.asarray(seg.npoint(t), dtype=float).reshape(-1, 2))
    if not points:
        return np.empty((0, 2)), curved
    return np.vstack(points), curved


def _drop_repeats(pts: Array) -> Array:
    """Remove consecutive (and closing) vertices closer than 1e-12 of the outline's size."""
    if len(pts) < 2:
        return pts
    scale = float(np.max(np.ptp(pts, axis=0))) if np.all(np.isfinite(pts)) else 0.0
    eps = 1e-12 * scale
    step = np.hypot(*np.diff(pts, axis=0).T)
    out = pts[np.concatenate([[True], step > eps])]
    while len(out) > 1 and np.hypot(*(out[-1] - out[0])) <= eps:
        out = out[:-1]
    return out


def _shoelace(v: Array) -> float:
    if len(v) < 3:
        return 0.0
    x, y = (v - v[0]).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


SHAPE_LOADERS[".svg"] = load_svg
