"""Shapes from segmentation masks: the outer contour of one object, at sub-pixel precision.

A mask is a 2-D image of one object: a PNG (read with Pillow, as PNG only) or a NumPy
``.npy`` array, boolean, integer or floating point. The content must match the extension
(a GIF, TIFF, JPEG or PostScript file named ``.png`` is refused, and no other decoder is
tried, so no external program ever runs), and the size is read from the header and capped
(config ``MAX_MASK_PIXELS``) before anything is decoded. :func:`load_mask` (or :func:`mask_to_shape` for an
array in memory) finds the outline with scikit-image:

1. **inside** = pixels whose value is above ``threshold`` (default: half the largest value;
   for a boolean mask, True);
2. **components**: the inside pixels are split into 8-connected components, ordered by
   size; the largest is used (with a notice when there are others) or the one chosen by
   ``component`` (0 = largest, 1 = the next, ...);
3. **contour**: :func:`skimage.measure.find_contours` at the level ``threshold``, which
   interpolates between pixel centres (sub-pixel precision for grey-level masks); the image
   is padded with its lowest value first, so an object touching the border still closes
   (along the image's edge). The outer contour is kept; holes are ignored with a notice;
4. **simplification**: Douglas-Peucker (:func:`skimage.measure.approximate_polygon`) to
   ``tolerance``, reported in ``Shape.source`` and the notes. The default is 1 pixel for a
   two-valued mask, whose edge is only known to half a pixel either way (a smaller
   tolerance keeps the marching-squares staircase, which makes a disk's perimeter about 2.5%
   too long at 0.5 px and 5.5% with no simplification), and half a pixel for a grey-level
   mask (anti-aliased or a probability map), whose contour is sub-pixel;
5. **kind** (``outline``): the polygon, or a smooth closed spline
   (:func:`dualgrasp.geometry.shapes.spline`) through the polygon's vertices (each moved to the
   mean of the 7 contour points around it, which removes the staircase's outward bias),
   with more contour points added as knots until it is within the tolerance (and at least
   half a pixel) of the contour. ``"auto"`` (the default) takes the spline when no vertex of the polygon turns
   by :data:`SMOOTH_TURN_DEG` or more: on a smooth object the polygon's flat edges would
   put every normal off by up to half an edge's turn (5.6 degrees on a disk of radius
   100 px at 1 px), which the GSI and the dual test feel; an object with corners stays a
   polygon, whose straight edges a spline would bend;
6. **frame**: ``x`` to the right and ``y`` up (image rows grow downward), in length units of
   ``pixel_size`` per pixel, with the origin at the image's bottom-left corner: the pixel of
   row ``i`` and column ``j`` covers ``[j, j + 1] x [H - 1 - i, H - i]`` pixels.

Colour images are converted to grey levels; an image with a non-constant alpha channel
(a cut-out with a transparent background) uses its alpha channel as the mask. Each
conversion is noted.

Examples
--------
>>> import numpy as np
>>> m = np.zeros((6, 8), dtype=bool)
>>> m[1:4, 2:7] = True  # rows 1-3, columns 2-6: a 5 x 3 pixel block
>>> s = mask_to_shape(m, pixel_size=0.5, tolerance=0.05)
>>> s.vertices.tolist()  # on the pixel edges, corners cut by half a pixel
[[3.25, 1.0], [3.5, 1.25], [3.5, 2.25], [3.25, 2.5], [1.25, 2.5], [1.0, 2.25], [1.0, 1.25], [1.25, 1.0]]
>>> s.area, s.source["tolerance_px"], s.source["components"]
(3.625, 0.1, 1)
>>> s.notes[0]
'outer contour at level 0.5 simplified (Douglas-Peucker) to tolerance 0.05 (0.1 px, given): 16 -> 8 vertices'
>>> mask_to_shape(np.zeros((4, 4)))
Traceback (most recent call last):
...
dualgrasp.errors.ShapeError: mask: empty mask: no pixel is above the threshold (all values are 0)
"""

from __future__ import annotations

import dataclasses
import logging
import math
import numbers
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp import config
from dualgrasp.config import MASK_SMOOTH_TURN_DEG as SMOOTH_TURN_DEG
from dualgrasp.config import MASK_TOLERANCE_PX_BINARY as DEFAULT_TOLERANCE_PX_BINARY
from dualgrasp.config import MASK_TOLERANCE_PX_GREY as DEFAULT_TOLERANCE_PX_GREY
from dualgrasp.errors import InputError, ShapeError, token
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import SHAPE_LOADERS
from dualgrasp.io.mask_files import read_mask
from dualgrasp.io.outline import (
    _douglas_peucker,
    _fitted_spline,
    _largest_turn_deg,
    _shoelace,
    approximate_polygon,
)

__all__ = [
    "load_mask",
    "read_mask",
    "mask_to_shape",
    "DEFAULT_TOLERANCE_PX_BINARY",
    "DEFAULT_TOLERANCE_PX_GREY",
    "SMOOTH_TURN_DEG",
    "OUTLINES",
    "approximate_polygon",
    "contour_cells",
]

log = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: Accepted values of ``outline``.
OUTLINES = ("auto", "polygon", "spline")
#: Spline knots sit at the mean of the contour points this many either side.
_KNOT_WINDOW = 3

_SVG_OPTIONS = frozenset({"svg_id"})


def load_mask(
    path: str | Path,
    *,
    threshold: float | None = None,
    pixel_size: float | None = None,
    tolerance: float | None = None,
    component: int | None = None,
    outline: str = "auto",
    **options: Any,
) -> Shape:
    """The outer contour of the object in a mask file (``.png`` or ``.npy``).

    Parameters
    ----------
    path : str or Path
        A PNG image or a NumPy ``.npy`` 2-D array (content and extension must agree).
    threshold : float, optional
        Pixel value above which a pixel is inside (default: half the largest value; for a
        boolean mask, True).
    pixel_size : float, optional
        Side of a pixel in length units (default 1: lengths in pixels).
    tolerance : float, optional
        Douglas-Peucker tolerance in length units (default: 1 pixel for a two-valued mask,
        half a pixel otherwise); 0 keeps every contour point.
    component : int, optional
        Which connected component: 0 is the largest (the default), 1 the next, ...
    outline : {"auto", "polygon", "spline"}
        The kind of shape: the Douglas-Peucker polygon, or a smooth closed spline through
        contour points (refined until within the tolerance of the contour, and at least
        half a pixel). ``"auto"`` (the default) makes the spline when no polygon vertex
        turns by :data:`SMOOTH_TURN_DEG` or more (a smooth object such as a disk, whose
        normals the polygon's flat edges would get wrong by half an edge's turn), and the
        polygon otherwise (an object with corners).
    **options
        Options of other formats (``svg_id``) are ignored.

    Returns
    -------
    Shape
        A polygon, with ``source = {"type": "mask", "path", "size", "threshold",
        "pixel_size", "tolerance", "tolerance_px", "component", "components", "holes"}``.

    Raises
    ------
    InputError
        Not an image or array, an unreadable file, a bad option value, a component out
        of range.
    ShapeError
        An empty mask (nothing above the threshold) or a full one (nothing below it).

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "block.npy"
    >>> m = np.zeros((5, 5)); m[1:4, 1:4] = 1.0  # 3 x 3 pixels of side 2: area 36
    >>> np.save(f, m)
    >>> s = load_mask(f, pixel_size=2.0, tolerance=0.1)
    >>> s.source["type"], s.source["size"], s.area  # the contour cuts the corners
    ('mask', [5, 5], 34.0)
    """
    unknown = set(options) - _SVG_OPTIONS
    if unknown:
        raise TypeError(
            f"load_mask() got unexpected keyword arguments: {', '.join(sorted(unknown))}"
        )
    path = Path(path)
    image, notes = read_mask(path)
    return mask_to_shape(
        image,
        threshold=threshold,
        pixel_size=pixel_size,
        tolerance=tolerance,
        component=component,
        outline=outline,
        name=token(path.stem, None),
        label=str(path),
        source={"path": str(path)},
        notes=tuple(notes),
    )


def mask_to_shape(
    mask: ArrayLike,
    *,
    threshold: float | None = None,
    pixel_size: float | None = None,
    tolerance: float | None = None,
    component: int | None = None,
    outline: str = "auto",
    name: str = "mask",
    label: str = "mask",
    source: dict[str, Any] | None = None,
    notes: tuple[str, ...] = (),
) -> Shape:
    """The outer contour of one object of a 2-D mask array (see the module docstring).

    Parameters
    ----------
    mask : array_like, shape (H, W)
        Boolean, integer or floating-point values (``(H, W, 1)`` is accepted too).
    threshold, pixel_size, tolerance, component, outline
        As for :func:`load_mask`.
    name : str
        The shape's name.
    label : str
        Names the mask in error messages (the file name for :func:`load_mask`).
    source : dict, optional
        Merged into the shape's ``source`` (e.g. the file's path).
    notes : tuple of str
        Notes to keep (e.g. on how the file was read).

    Examples
    --------
    Two objects: the larger by default, the other by ``component=1``; a hole is ignored.

    >>> import numpy as np
    >>> m = np.zeros((12, 12), dtype=np.uint8)
    >>> m[1:8, 1:8] = 255; m[3:5, 3:5] = 0   # a 7 x 7 block with a 2 x 2 hole
    >>> m[9:11, 9:11] = 255                  # a 2 x 2 block
    >>> big = mask_to_shape(m, tolerance=0.1)
    >>> big.source["components"], big.source["holes"], big.source["outline"]
    (2, 1, 'polygon')
    >>> [n for n in big.notes if "hole" in n]
    ['1 hole ignored: only the outer contour is kept']
    >>> small = mask_to_shape(m, component=1, tolerance=0.1)
    >>> round(small.area, 3), small.notes[-1]
    (3.5, 'component 1 of 2 (4 pixels) was used')
    >>> mask_to_shape(m, component=2)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: mask: component 2 is out of range: the mask has 2 components (0 = largest, ..., 1)
    """
    image = _image_values(mask, label)
    values = image.astype(np.float64)
    lo, hi = float(values.min()), float(values.max())
    thr = _threshold(threshold, image.dtype == bool, hi, label)
    ps = _pixel_size(pixel_size, label)
    _check_scale(ps, image.shape, label)
    k = _component(component, label)
    given_tol = None if tolerance is None else _tolerance(tolerance, label)
    if outline not in OUTLINES:
        raise InputError(f"{label}: outline must be one of {', '.join(OUTLINES)}, got {outline!r}")

    inside = _inside(values, lo, hi, thr, threshold, label)
    comp = _component_contour(values, inside, lo, thr, k, label)
    simple = _simplified(comp.outer, values, lo, hi, given_tol, ps, label, name)
    shape, shape_kind, outline_notes = _outline_shape(simple, ps, outline, name)
    n_vertices = len(shape.params["vertices" if shape_kind == "polygon" else "points"])
    out_notes = [
        *notes,
        _simplification_note(simple, thr, ps),
        *outline_notes,
        *_other_notes(simple, comp, ps, k, component, label),
    ]
    src: dict[str, Any] = {
        "type": "mask",
        **(source or {}),
        "size": [int(values.shape[1]), int(values.shape[0])],
        "threshold": thr,
        "pixel_size": ps,
        "tolerance": simple.used_px * ps,
        "tolerance_px": simple.used_px,
        "component": k,
        "components": int(comp.count),
        "holes": int(comp.holes),
        "outline": shape_kind,
        "vertex_count": int(n_vertices),
    }
    return dataclasses.replace(shape, source=src, notes=tuple(out_notes))


@dataclasses.dataclass(frozen=True)
class _Component:
    """The chosen connected component and its outer contour (steps 2 and 3)."""

    count: int  # components in the mask
    pixels: int  # pixels of the chosen one
    holes: int  # inner contours, ignored
    outer: Array  # the outer contour, closed, (row, col) in the image


@dataclasses.dataclass(frozen=True)
class _Simplified:
    """The contour in the output frame and its Douglas-Peucker polygon (step 4)."""

    raw: Array  # the contour, (x, y) with y up, CCW, in length units
    vertices: NDArray[np.intp]  # indices into ``raw`` of the polygon's vertices
    polygon: Shape
    tol_px: float  # the tolerance asked for (given or default), pixels
    used_px: float  # the tolerance used (reduced when the polygon crossed itself), pixels
    why: str  # where ``tol_px`` comes from


def _inside(
    values: Array, lo: float, hi: float, thr: float, threshold: float | None, label: str
) -> NDArray[np.bool_]:
    """The pixels above ``thr``; an empty or a full mask is a ShapeError."""
    inside = values > thr
    if not inside.any():
        span = f"all values are {hi:g}" if lo == hi else f"values from {lo:g} to {hi:g}"
        which = "the threshold" if threshold is None else f"the threshold {thr:g}"
        raise ShapeError(f"{label}: empty mask: no pixel is above {which} ({span})")
    if inside.all():
        raise ShapeError(
            f"{label}: full mask: every pixel is above the threshold {thr:g}, so the object "
            "fills the image and has no outline in it"
        )
    return inside


def _component_contour(
    values: Array, inside: NDArray[np.bool_], lo: float, thr: float, k: int, label: str
) -> _Component:
    """Component ``k`` (0 = largest) of the inside pixels, and its outer contour."""
    from skimage import measure

    labels, count = measure.label(inside, connectivity=2, return_num=True)
    sizes = np.bincount(labels.ravel(), minlength=count + 1)[1:]
    order = np.argsort(-sizes, kind="stable")
    if k >= count:
        s = "s" if count > 1 else ""
        raise InputError(
            f"{label}: component {k} is out of range: the mask has {count} component{s} "
            f"(0 = largest, ..., {count - 1})"
        )
    chosen = int(order[k]) + 1
    pixels = int(sizes[order[k]])

    # Other components drop to the background level; the pixels around the chosen one keep
    # their values, so its contour is interpolated as in the original image.
    work = np.where(inside & (labels != chosen), lo, values)
    padded = np.pad(work, 1, mode="constant", constant_values=lo)
    # Tracing costs per cell the contours cross, and grows faster than linearly in them (a
    # Python join of segments, then an area per contour): counted first (config bound).
    cells = contour_cells(padded, thr)
    if cells > config.MAX_MASK_CONTOUR_CELLS:
        raise InputError(
            f"{label}: the outline of component {k} ({pixels:,} pixels, its holes included) "
            f"crosses {cells:,} cells of 2 x 2 pixels, more than the "
            f"{config.MAX_MASK_CONTOUR_CELLS:,} a mask's outline may cross "
            "(MAX_MASK_CONTOUR_CELLS: noise or a fine texture, as a checkerboard's, has an edge "
            "at every pixel); smooth, threshold or crop the mask"
        )
    contours = [c for c in measure.find_contours(padded, thr, fully_connected="high") if len(c) > 3]
    if not contours:  # pragma: no cover - a component above a lower pad always has a contour
        raise ShapeError(f"{label}: no contour found at the threshold {thr:g}")
    outer = contours[_largest(contours)] - 1.0  # undo the padding: (row, col) in the image
    return _Component(count=count, pixels=pixels, holes=len(contours) - 1, outer=outer)


def _largest(contours: list[Array]) -> int:
    """The index of the contour of largest area, ``argmax(abs(_shoelace(c)) for c in contours)``.

    One numpy call per contour took seconds on a mask of 10^5 holes: the areas of all are
    summed at once (sequentially, not pairwise as ``np.sum``), and only those that may be the
    largest, given both sums' rounding bound, are summed again by :func:`_shoelace`, so the
    index is the one the per-contour sums give, the first of equal areas included.
    """
    if len(contours) == 1:
        return 0
    lengths = np.array([len(c) for c in contours])
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]])
    pts = np.concatenate(contours)
    d = pts - np.repeat(pts[starts], lengths, axis=0)  # about each contour's first point
    nxt = np.arange(len(pts)) + 1
    nxt[starts + lengths - 1] = starts  # the point after a contour's last is its first
    terms = d[:, 0] * d[nxt, 1] - d[nxt, 0] * d[:, 1]
    approx = 0.5 * np.abs(np.add.reduceat(terms, starts))
    # Either sum is within (n u) sum |terms| of the exact sum of the terms (u = 2^-53): a
    # contour whose approximate area is below another's by more than twice that is smaller.
    slack = lengths * 2.0**-50 * np.add.reduceat(np.abs(terms), starts)
    maybe = np.flatnonzero(approx + slack >= np.max(approx - slack))
    exact = [abs(_shoelace(contours[k])) for k in maybe]
    return int(maybe[int(np.argmax(exact))])


def contour_cells(values: Array, level: float) -> int:
    """Cells of 2 x 2 pixels that a contour of ``values`` at ``level`` crosses (marching
    squares: some corners above the level and some not), in O(pixels) without tracing.

    Examples
    --------
    >>> m = np.zeros((4, 4)); m[1:3, 1:3] = 1.0  # a 2 x 2 block: every cell touches it but one
    >>> contour_cells(m, 0.5)
    8
    """
    above = values > level
    a, b, c, d = above[:-1, :-1], above[:-1, 1:], above[1:, :-1], above[1:, 1:]
    some = a | b | c | d
    some &= ~(a & b & c & d)
    return int(np.count_nonzero(some))


def _simplified(
    outer: Array,
    values: Array,
    lo: float,
    hi: float,
    given_tol: float | None,
    ps: float,
    label: str,
    name: str,
) -> _Simplified:
    """The contour in the output frame, simplified to the given or the default tolerance."""
    binary = bool(np.all((values == lo) | (values == hi)))
    if given_tol is None:
        tol_px = DEFAULT_TOLERANCE_PX_BINARY if binary else DEFAULT_TOLERANCE_PX_GREY
        why = (
            "default for a two-valued mask, whose edge is known to half a pixel"
            if binary
            else "default for a grey-level mask"
        )
    else:
        tol_px = given_tol / ps
        why = "given"

    height = values.shape[0]
    # The raw contour in the output frame (y up, length units), CCW, first point first.
    raw = _to_frame(outer[:-1], height, ps)
    if _shoelace(raw) < 0:
        raw = np.vstack([raw[:1], raw[:0:-1]])
    vertices, used_px, polygon = _douglas_peucker(raw, tol_px * ps, label, name)
    used_px /= ps
    return _Simplified(raw, vertices, polygon, tol_px, used_px, why)


def _outline_shape(
    simple: _Simplified, ps: float, outline: str, name: str
) -> tuple[Shape, str, list[str]]:
    """The shape of ``outline`` (step 5): the shape, its kind and the notes on the choice."""
    raw, vertices, used_px = simple.raw, simple.vertices, simple.used_px
    notes: list[str] = []
    shape_kind, shape = "polygon", None
    turn = _largest_turn_deg(raw[vertices])
    if outline == "spline" or (outline == "auto" and turn < SMOOTH_TURN_DEG):
        # Knots at the contour's local mean: a binary contour's staircase otherwise puts
        # them (Douglas-Peucker picks extreme points) outward, +0.8% area on a disk of
        # radius 100 px, +2.3% at 30 px.
        from scipy.ndimage import uniform_filter1d

        smooth = uniform_filter1d(raw, 2 * _KNOT_WINDOW + 1, axis=0, mode="wrap")
        shape, knots = _fitted_spline(raw, smooth, vertices, max(used_px, 0.5) * ps, name)
        if shape is not None:
            shape_kind = "spline"
            why_kind = (
                "asked for" if outline == "spline"
                else f"auto: no sharp corner, the largest turn is {turn:.0f} < {SMOOTH_TURN_DEG:g} degrees"
            )  # fmt: skip
            notes.append(
                f"the outline is a smooth closed spline through {len(knots)} contour points, "
                f"within {max(used_px, 0.5) * ps:g} of the contour ({why_kind}); "
                "use outline='polygon' for straight edges"
            )
        else:
            notes.append(
                "a smooth spline did not fit the contour within the tolerance: the outline "
                "is the polygon"
            )
    if shape is None:
        shape = simple.polygon
        if outline == "auto":
            notes.append(
                f"the outline is a polygon (auto: a corner turns by {turn:.0f} >= "
                f"{SMOOTH_TURN_DEG:g} degrees); use outline='spline' for a smooth one"
            )
    return shape, shape_kind, notes


def _simplification_note(simple: _Simplified, thr: float, ps: float) -> str:
    return (
        f"outer contour at level {thr:g} simplified (Douglas-Peucker) to tolerance "
        f"{simple.used_px * ps:g} ({simple.used_px:g} px, {simple.why}): "
        f"{len(simple.raw)} -> {len(simple.vertices)} vertices"
    )


def _other_notes(
    simple: _Simplified,
    comp: _Component,
    ps: float,
    k: int,
    component: int | None,
    label: str,
) -> list[str]:
    """Notes (and log records) on a reduced tolerance, ignored holes and components."""
    notes: list[str] = []
    if simple.used_px != simple.tol_px:
        notes.append(
            f"tolerance reduced from {simple.tol_px * ps:g} to {simple.used_px * ps:g} to keep "
            "the contour simple (the simplified outline crossed itself)"
        )
    holes, count, pixels = comp.holes, comp.count, comp.pixels
    if holes:
        notes.append(
            f"{holes} hole{'s' if holes > 1 else ''} ignored: only the outer contour is kept"
        )
        log.info("%s: %d holes ignored (only the outer contour is kept)", label, holes)
    if component is not None:
        notes.append(f"component {k} of {count} ({pixels} pixels) was used")
    elif count > 1:
        notes.append(
            f"the mask has {count} components: the largest ({pixels} pixels) was used; "
            "choose another with component K (0 = largest)"
        )
        log.warning(
            "%s: the mask has %d components: the largest (%d pixels) was used", label, count, pixels
        )
    return notes


def _image_values(mask: ArrayLike, label: str) -> NDArray[Any]:
    try:
        image = np.asarray(mask)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{label}: not an array of pixel values ({exc})") from None
    if image.ndim == 3 and image.shape[2] == 1:
        image = image[:, :, 0]
    if image.ndim != 2:
        raise InputError(
            f"{label}: a mask must be a 2-D image of one channel, got an array of shape "
            f"{tuple(image.shape)}"
        )
    if image.size == 0:
        raise InputError(f"{label}: empty image (shape {tuple(image.shape)})")
    if not (image.dtype == bool or np.issubdtype(image.dtype, np.integer)
            or np.issubdtype(image.dtype, np.floating)):  # fmt: skip
        raise InputError(f"{label}: pixel values must be numbers or booleans, got {image.dtype}")
    if np.issubdtype(image.dtype, np.floating) and not np.all(np.isfinite(image)):
        raise InputError(f"{label}: the mask has non-finite values (NaN or infinity)")
    return image


def _threshold(value: Any, is_bool: bool, hi: float, label: str) -> float:
    if value is None:
        return 0.5 if is_bool else 0.5 * hi
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{label}: threshold must be a number, got {value!r}")
    thr = float(value)
    if not math.isfinite(thr):
        raise InputError(f"{label}: threshold must be a finite number, got {value!r}")
    return thr


def _pixel_size(value: Any, label: str) -> float:
    if value is None:
        return 1.0
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{label}: pixel size must be a number, got {value!r}")
    ps = float(value)
    if not (math.isfinite(ps) and ps > 0):
        raise InputError(f"{label}: pixel size must be a finite number > 0, got {value!r}")
    return ps


def _check_scale(ps: float, shape: tuple[int, ...], label: str) -> None:
    """The image in length units within config's coordinate bounds (before any contour)."""
    side = max(shape) + 2  # the padded image
    if ps * side > config.MAX_COORDINATE or ps * max(shape) < config.MIN_EXTENT:
        raise InputError(
            f"{label}: pixel size {ps:g} makes the {max(shape)}-pixel image {ps * max(shape):g} "
            f"across, outside [{config.MIN_EXTENT:g}, {config.MAX_COORDINATE:g}]: lengths would "
            "overflow, or contacts be coincident; choose another unit"
        )


def _tolerance(value: Any, label: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{label}: tolerance must be a number, got {value!r}")
    tol = float(value)
    if not (math.isfinite(tol) and tol >= 0):
        raise InputError(f"{label}: tolerance must be a finite number >= 0, got {value!r}")
    return tol


def _component(value: Any, label: str) -> int:
    if value is None:
        return 0
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InputError(f"{label}: component must be an integer >= 0, got {value!r}")
    if value < 0:
        raise InputError(f"{label}: component must be an integer >= 0 (0 = largest), got {value}")
    return int(value)


def _to_frame(rc: Array, height: int, ps: float) -> Array:
    """(row, col) image coordinates of pixel centres to (x, y) with y up, in length units."""
    x = (rc[:, 1] + 0.5) * ps
    y = (height - rc[:, 0] - 0.5) * ps
    return np.stack([x, y], axis=1) + 0.0


SHAPE_LOADERS[".png"] = load_mask
SHAPE_LOADERS[".npy"] = load_mask
