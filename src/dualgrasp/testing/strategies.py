"""Hypothesis strategies for shapes, friction angles and contact pairs.

Every shape strategy yields a valid :class:`~dualgrasp.geometry.shapes.Shape` (simple, CCW), built
with the library's own constructors and randomly rotated, scaled and moved, so a property
test exercises the placement and translation steps of the dual construction too. The
shapes are the families of the verification campaign: the strategies draw the parameters
with hypothesis (from the ranges of :mod:`dualgrasp.geometry.families`) and build them with
the same builders as :func:`dualgrasp.geometry.families.random_shape`.

Examples
--------
>>> from hypothesis import given, settings
>>> from dualgrasp.testing import assert_methods_agree
>>> @settings(max_examples=5, deadline=None, derandomize=True)
... @given(shape=convex_polygons(), angle=half_angles(5, 75))
... def test_convex(shape, angle):
...     assert_methods_agree(shape, angle, samples=20, methods="dual,dual_projective,closed_form")
>>> test_convex()
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, TypedDict

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from dualgrasp.errors import ShapeError
from dualgrasp.geometry import families as fam
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import ContactPairs

__all__ = [
    "convex_polygons",
    "star_polygons",
    "regular_polygons",
    "ellipses",
    "superellipses",
    "splines",
    "combs",
    "grasp_shapes",
    "half_angles",
    "contact_pairs",
    "KINDS",
]


class _Finite(TypedDict):
    """The keywords of ``st.floats`` that keep NaN and infinities out."""

    allow_nan: bool
    allow_infinity: bool


_finite: _Finite = {"allow_nan": False, "allow_infinity": False}


def _floats(bounds: tuple[float, float]) -> st.SearchStrategy[float]:
    return st.floats(bounds[0], bounds[1], **_finite)


@st.composite
def _placement(draw: Any, scale: tuple[float, float] = fam.SIZE) -> fam.Placement:
    """A rotation (radians), a size (largest extent) and an offset."""
    angle = draw(st.floats(0.0, 2.0 * math.pi, **_finite))
    size = draw(_floats(scale))
    off = np.array([draw(_floats((-fam.OFFSET, fam.OFFSET))), draw(_floats((-fam.OFFSET, fam.OFFSET)))])  # fmt: skip
    return fam.Placement(angle, size, off)


@st.composite
def _angles_around(draw: Any, k: int, min_gap: float) -> np.ndarray:
    """k increasing angles around the circle, consecutive ones at least min_gap apart."""
    w = np.array([draw(st.floats(1.0, 3.0, **_finite)) for _ in range(k)])
    start = draw(st.floats(0.0, 2.0 * math.pi, **_finite))
    return fam.gapped_angles(w, start, min_gap, normalise=True)


def _radii(draw: Any, k: int, kind: str) -> np.ndarray:
    return np.array([draw(_floats(fam.RADII[kind])) for _ in range(k)])


@st.composite
def convex_polygons(draw: Any, min_vertices: int = fam.VERTICES["convex"][0], max_vertices: int = fam.VERTICES["convex"][1]) -> Shape:  # fmt: skip
    """Convex polygons: vertices on an ellipse (aspect 0.3 to 1), consecutive vertices at
    least 0.12 rad apart, randomly rotated, scaled (0.5 to 8 across) and moved.

    Examples
    --------
    >>> convex_polygons().example().convex  # doctest: +SKIP
    True
    """
    k = draw(st.integers(min_vertices, max_vertices))
    t = draw(_angles_around(k, fam.MIN_GAP["convex"]))
    aspect = draw(_floats(fam.ASPECT))
    return fam.convex_polygon(t, aspect, draw(_placement()))


@st.composite
def star_polygons(draw: Any, min_vertices: int = fam.VERTICES["star"][0], max_vertices: int = fam.VERTICES["star"][1]) -> Shape:  # fmt: skip
    """Star-shaped polygons (simple, usually non-convex): radii 0.3 to 1 at increasing angles."""
    k = draw(st.integers(min_vertices, max_vertices))
    t = draw(_angles_around(k, fam.MIN_GAP["star"]))
    r = _radii(draw, k, "star")
    return fam.star_polygon(t, r, draw(_placement()))


@st.composite
def regular_polygons(draw: Any, min_sides: int = fam.REGULAR_SIDES[0], max_sides: int = fam.REGULAR_SIDES[1]) -> Shape:  # fmt: skip
    """Regular polygons (circumradius 0.5 to 5), randomly rotated and moved."""
    n = draw(st.integers(min_sides, max_sides))
    return fam.regular_polygon_placed(n, draw(_placement()))


@st.composite
def ellipses(draw: Any) -> Shape:
    """Ellipses: semi-axis a from 0.5 to 6, b from 0.2 a to a, any rotation and centre."""
    a = draw(_floats(fam.SEMI_AXIS))
    ratio = draw(_floats(fam.AXIS_RATIO))
    rot, _, off = draw(_placement())
    return fam.ellipse(a, ratio, off, math.degrees(rot))


@st.composite
def superellipses(draw: Any, max_exponent: float = fam.EXPONENT[1]) -> Shape:
    """Superellipses ``|x/a|^n + |y/b|^n = 1`` with n from 2 to ``max_exponent``."""
    a = draw(_floats(fam.SEMI_AXIS))
    ratio = draw(_floats(fam.AXIS_RATIO))
    n = draw(_floats((fam.EXPONENT[0], max_exponent)))
    rot, _, off = draw(_placement())
    return fam.superellipse(a, ratio, n, off, math.degrees(rot))


@st.composite
def splines(draw: Any, min_points: int = fam.VERTICES["spline"][0], max_points: int = fam.VERTICES["spline"][1]) -> Shape:  # fmt: skip
    """Closed periodic splines through star-shaped points (radii 0.55 to 1); drawings
    whose spline would cross itself are rejected."""
    k = draw(st.integers(min_points, max_points))
    t = draw(_angles_around(k, fam.MIN_GAP["spline"]))
    r = _radii(draw, k, "spline")
    placement = draw(_placement())
    try:
        return fam.spline_shape(t, r, placement)
    except ShapeError:
        assume(False)
        raise  # pragma: no cover - assume() raises


@st.composite
def combs(draw: Any, max_teeth: int = fam.TEETH[1]) -> Shape:
    """Combs: 2 to ``max_teeth`` teeth on a base, with notches between them (non-convex,
    with 'spread' and mixed pairs)."""
    teeth = draw(st.integers(fam.TEETH[0], max_teeth))
    w, g, h, depth = (draw(_floats(fam.COMB[k])) for k in ("width", "gap", "height", "depth"))
    return fam.comb(teeth, w, g, h, depth, draw(_placement()))


#: The shape strategies by name (``grasp_shapes(kinds=...)``).
KINDS: dict[str, Any] = {
    "convex": convex_polygons,
    "star": star_polygons,
    "regular": regular_polygons,
    "ellipse": ellipses,
    "superellipse": superellipses,
    "spline": splines,
    "comb": combs,
}


def grasp_shapes(kinds: Sequence[str] | None = None) -> st.SearchStrategy[Shape]:
    """Any of the shape strategies (default: all of :data:`KINDS`).

    Examples
    --------
    >>> grasp_shapes(["convex", "ellipse"])  # doctest: +ELLIPSIS
    one_of(...)
    """
    names = list(KINDS) if kinds is None else list(kinds)
    unknown = [k for k in names if k not in KINDS]
    if unknown:
        raise ValueError(f"unknown shape kind {unknown[0]!r} (known: {', '.join(KINDS)})")
    return st.one_of(*(KINDS[k]() for k in names))


def half_angles(min_deg: float = 0.5, max_deg: float = 80.0) -> st.SearchStrategy[float]:
    """Friction-cone half-angles in degrees (mu from tan(min_deg) to tan(max_deg))."""
    if not (0.0 <= min_deg <= max_deg < 90.0):
        raise ValueError(f"need 0 <= min_deg <= max_deg < 90, got {min_deg}, {max_deg}")
    return st.floats(min_deg, max_deg, **_finite)


@st.composite
def _unit_vectors(draw: Any) -> np.ndarray:
    a = draw(st.floats(0.0, 2.0 * math.pi, **_finite))
    return np.array([math.cos(a), math.sin(a)])


@st.composite
def contact_pairs(
    draw: Any,
    shape: Shape | st.SearchStrategy[Shape] | None = None,
    *,
    min_size: int = 1,
    max_size: int = 50,
    coordinate: float = 10.0,
) -> ContactPairs:
    """Contact pairs: on a shape (arc lengths drawn, contacts kept off corners) when one is
    given (a Shape or a strategy of shapes), else free points in ``[-coordinate,
    coordinate]^2`` with random inward unit normals.

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> s = contact_pairs(builtin("L-shape"), max_size=5)
    >>> type(s).__name__
    'LazyStrategy'
    """
    m = draw(st.integers(min_size, max_size))
    if shape is None:
        coord = st.floats(-coordinate, coordinate, **_finite)
        rows = []
        for _ in range(m):
            p1 = np.array([draw(coord), draw(coord)])
            p2 = np.array([draw(coord), draw(coord)])
            assume(float(np.hypot(*(p2 - p1))) > 1e-6 * coordinate)
            rows.append((p1, draw(_unit_vectors()), p2, draw(_unit_vectors())))
        p1, n1, p2, n2 = (np.array(c) for c in zip(*rows, strict=True))
        return ContactPairs.from_arrays(p1, n1, p2, n2, source="hypothesis")
    if isinstance(shape, st.SearchStrategy):
        shape = draw(shape)
    per = shape.perimeter
    s = np.array([draw(st.floats(0.0, per, exclude_max=True, **_finite)) for _ in range(2 * m)])
    # Hypothesis favours the ends of a range (s = 0 is a corner of most shapes), so draws
    # that land on a corner, or on the other contact, are moved off rather than rejected
    # (rejecting them tripped its filter health check).
    clear = 1e-6 * per
    if shape.corners.size:
        off = np.mod(s[:, None] - shape.corners[None, :] + per / 2, per) - per / 2
        near = np.abs(off) <= clear
        k = np.argmax(near, axis=1)
        moved = np.mod(shape.corners[k] + 2 * clear, per)
        s = np.where(near.any(axis=1), moved, s)
    same = np.abs(np.mod(s[0::2] - s[1::2] + per / 2, per) - per / 2) <= clear
    s[1::2] = np.where(same, np.mod(s[1::2] + 3 * clear, per), s[1::2])
    if shape.corners.size:  # a safety net: a moved contact is far from every corner
        d = np.abs(np.mod(s[:, None] - shape.corners[None, :] + per / 2, per) - per / 2)
        assume(bool(np.all(d > clear)))
    gap = np.abs(np.mod(s[0::2] - s[1::2] + per / 2, per) - per / 2)
    assume(bool(np.all(gap > clear)))
    p, n, _ = shape.evaluate(s)
    return ContactPairs.from_arrays(p[0::2], n[0::2], p[1::2], n[1::2], source=shape.name)
