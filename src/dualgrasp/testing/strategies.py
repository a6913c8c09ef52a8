"""Hypothesis strategies for shapes, friction angles and contact pairs.

Every shape strategy yields a valid :class:`~dualgrasp.geometry.shapes.Shape` (simple, CCW), built
with the library's own constructors and randomly rotated, scaled and moved, so a property
test exercises the placement and translation steps of the dual construction too.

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
from typing import Any

import numpy as np
from hypothesis import assume
from hypothesis import strategies as st

from dualgrasp.errors import ShapeError
from dualgrasp.geometry import shapes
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

_finite = {"allow_nan": False, "allow_infinity": False}


@st.composite
def _placement(draw: Any, scale: tuple[float, float] = (0.5, 8.0)) -> tuple[float, float, np.ndarray]:  # fmt: skip
    """A rotation (radians), a size (largest extent) and an offset."""
    angle = draw(st.floats(0.0, 2.0 * math.pi, **_finite))
    size = draw(st.floats(scale[0], scale[1], **_finite))
    off = np.array([draw(st.floats(-8.0, 8.0, **_finite)), draw(st.floats(-8.0, 8.0, **_finite))])
    return angle, size, off


def _apply(v: np.ndarray, placement: tuple[float, float, np.ndarray]) -> np.ndarray:
    a, size, off = placement
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    span = float(np.max(np.ptp(v, axis=0)))
    return (v @ rot.T) * (size / span) + off


@st.composite
def _angles_around(draw: Any, k: int, min_gap: float) -> np.ndarray:
    """k increasing angles around the circle, consecutive ones at least min_gap apart."""
    w = np.array([draw(st.floats(1.0, 3.0, **_finite)) for _ in range(k)])
    gaps = min_gap + (2.0 * math.pi - k * min_gap) * w / w.sum()
    start = draw(st.floats(0.0, 2.0 * math.pi, **_finite))
    return start + np.concatenate([[0.0], np.cumsum(gaps)[:-1]])


@st.composite
def convex_polygons(draw: Any, min_vertices: int = 3, max_vertices: int = 12) -> Shape:
    """Convex polygons: vertices on an ellipse (aspect 0.3 to 1), consecutive vertices at
    least 0.12 rad apart, randomly rotated, scaled (0.5 to 8 across) and moved.

    Examples
    --------
    >>> convex_polygons().example().convex  # doctest: +SKIP
    True
    """
    k = draw(st.integers(min_vertices, max_vertices))
    t = draw(_angles_around(k, 0.12))
    aspect = draw(st.floats(0.3, 1.0, **_finite))
    v = _apply(np.stack([np.cos(t), aspect * np.sin(t)], -1), draw(_placement()))
    return shapes.polygon(v, name="convex")


@st.composite
def star_polygons(draw: Any, min_vertices: int = 5, max_vertices: int = 16) -> Shape:
    """Star-shaped polygons (simple, usually non-convex): radii 0.3 to 1 at increasing angles."""
    k = draw(st.integers(min_vertices, max_vertices))
    t = draw(_angles_around(k, 0.08))
    r = np.array([draw(st.floats(0.3, 1.0, **_finite)) for _ in range(k)])
    v = _apply(np.stack([r * np.cos(t), r * np.sin(t)], -1), draw(_placement()))
    return shapes.polygon(v, name="star")


@st.composite
def regular_polygons(draw: Any, min_sides: int = 3, max_sides: int = 12) -> Shape:
    """Regular polygons (circumradius 0.5 to 5), randomly rotated and moved."""
    n = draw(st.integers(min_sides, max_sides))
    t = 2.0 * math.pi * np.arange(n) / n
    v = _apply(np.stack([np.cos(t), np.sin(t)], -1), draw(_placement()))
    return shapes.polygon(v, name=f"regular-{n}")


@st.composite
def ellipses(draw: Any) -> Shape:
    """Ellipses: semi-axis a from 0.5 to 6, b from 0.2 a to a, any rotation and centre."""
    a = draw(st.floats(0.5, 6.0, **_finite))
    b = a * draw(st.floats(0.2, 1.0, **_finite))
    rot, _, off = draw(_placement())
    return shapes.ellipse(a, b, center=off, rotation_deg=math.degrees(rot), name="ellipse")


@st.composite
def superellipses(draw: Any, max_exponent: float = 10.0) -> Shape:
    """Superellipses ``|x/a|^n + |y/b|^n = 1`` with n from 2 to ``max_exponent``."""
    a = draw(st.floats(0.5, 6.0, **_finite))
    b = a * draw(st.floats(0.2, 1.0, **_finite))
    n = draw(st.floats(2.0, max_exponent, **_finite))
    rot, _, off = draw(_placement())
    return shapes.superellipse(
        a, b, n, center=off, rotation_deg=math.degrees(rot), name="superellipse"
    )


@st.composite
def splines(draw: Any, min_points: int = 4, max_points: int = 9) -> Shape:
    """Closed periodic splines through star-shaped points (radii 0.55 to 1); drawings
    whose spline would cross itself are rejected."""
    k = draw(st.integers(min_points, max_points))
    t = draw(_angles_around(k, 0.3))
    r = np.array([draw(st.floats(0.55, 1.0, **_finite)) for _ in range(k)])
    v = _apply(np.stack([r * np.cos(t), r * np.sin(t)], -1), draw(_placement()))
    try:
        return shapes.spline(v, name="spline")
    except ShapeError:
        assume(False)
        raise  # pragma: no cover - assume() raises


@st.composite
def combs(draw: Any, max_teeth: int = 5) -> Shape:
    """Combs: 2 to ``max_teeth`` teeth on a base, with notches between them (non-convex,
    with 'spread' and mixed pairs)."""
    teeth = draw(st.integers(2, max_teeth))
    w = draw(st.floats(0.3, 1.5, **_finite))
    g = draw(st.floats(0.2, 1.5, **_finite))
    h = draw(st.floats(0.2, 2.0, **_finite))
    depth = draw(st.floats(0.3, 3.0, **_finite))
    v = shapes.comb_vertices(teeth, w, g, h, depth)
    return shapes.polygon(_apply(np.array(v), draw(_placement())), name="comb")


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
    if shape.corners.size:
        d = np.abs(np.mod(s[:, None] - shape.corners[None, :] + per / 2, per) - per / 2)
        assume(bool(np.all(d > 1e-6 * per)))
    gap = np.abs(np.mod(s[0::2] - s[1::2] + per / 2, per) - per / 2)
    assume(bool(np.all(gap > 1e-6 * per)))
    p, n, _ = shape.evaluate(s)
    return ContactPairs.from_arrays(p[0::2], n[0::2], p[1::2], n[1::2], source=shape.name)
