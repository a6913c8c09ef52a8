"""The random shape families: one implementation for the campaign and the hypothesis strategies.

A family member is built from its parameters by a *builder* (:func:`convex_polygon`,
:func:`star_polygon`, :func:`spline_shape`, :func:`comb`, :func:`ellipse`,
:func:`superellipse`, :func:`regular_polygon_placed`), then placed (:func:`place`: rotated,
scaled to a size, moved). Two *samplers* draw the parameters from the ranges defined here:

- :func:`random_shape` draws them from a numpy Generator (the verification campaign:
  deterministic for a seed, and the draws are in the campaign's historical order, so a seed
  gives the same shapes as it always did);
- :mod:`dualgrasp.testing.strategies` draws them with hypothesis (shrinkable examples).

The samplers differ only in how they spread the draws over a range (the campaign draws the
vertex gaps from a Dirichlet distribution and sizes log-uniformly; the strategies draw
weights and sizes uniformly, which shrink well); the ranges and the geometry are shared.

The members of the closed-form families (rectangles, disks, regular polygons: counted by
the hand formulas of :mod:`dualgrasp.verify.closed_forms`) are drawn here too
(:func:`random_family_member`).

Examples
--------
>>> s = convex_polygon(gapped_angles([0.25, 0.25, 0.5], 0.0, 0.12), 0.5, Placement(0.0, 2.0, np.zeros(2)))
>>> s.kind, s.convex, len(s.params["vertices"])
('polygon', True, 3)
>>> random_shape(np.random.default_rng(0), "ellipse").kind
'ellipse'
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.errors import InputError, ShapeError
from dualgrasp.geometry import shapes
from dualgrasp.geometry.shapes import Shape

__all__ = [
    "FAMILIES",
    "CLOSED_FORM_FAMILIES",
    "Placement",
    "place",
    "gapped_angles",
    "convex_polygon",
    "star_polygon",
    "spline_shape",
    "comb",
    "ellipse",
    "superellipse",
    "regular_polygon",
    "regular_polygon_placed",
    "random_shape",
    "random_family_member",
]

Array = NDArray[np.float64]


def regular_polygon(n: int, circumradius: float = 2.0, *, name: str | None = None) -> Shape:
    """The regular n-gon of :func:`dualgrasp.geometry.shapes.builtin`'s kind, with ``s = 0`` at the
    midpoint of its first side (vertices at angles 2 pi k / n).

    Examples
    --------
    >>> h = regular_polygon(6)
    >>> h.point(0.0).round(6).tolist(), h.normal(0.0).round(6).tolist()
    ([1.5, 0.866025], [-0.866025, -0.5])
    """
    v = [
        (circumradius * math.cos(2 * math.pi * k / n), circumradius * math.sin(2 * math.pi * k / n))
        for k in range(n)
    ]
    side = 2.0 * circumradius * math.sin(math.pi / n)
    return shapes.polygon(v, name=name or f"regular-{n}", start=side / 2.0)


#: The random shape families of the campaign (:func:`random_shape`).
FAMILIES: tuple[str, ...] = ("convex", "star", "ellipse", "superellipse", "spline", "comb")
#: The closed-form families (:func:`random_family_member`), checked against hand formulas.
CLOSED_FORM_FAMILIES: tuple[str, ...] = ("rectangle", "disk", "regular")

# The parameter ranges both samplers draw from (integer ranges inclusive).
#: Vertices (convex, star) or spline points.
VERTICES: dict[str, tuple[int, int]] = {"convex": (3, 12), "star": (5, 16), "spline": (4, 9)}
#: Smallest angle (radians) between consecutive vertices around the centre.
MIN_GAP: dict[str, float] = {"convex": 0.12, "star": 0.08, "spline": 0.3}
#: Radii of the star-shaped vertices (the largest is about 1 before placement).
RADII: dict[str, tuple[float, float]] = {"star": (0.3, 1.0), "spline": (0.55, 1.0)}
#: Aspect of the ellipse a convex polygon's vertices lie on.
ASPECT = (0.3, 1.0)
#: Largest extent of a placed polygon or spline.
SIZE = (0.5, 8.0)
#: Offsets (and centres) are within this distance of the origin along each axis.
OFFSET = 8.0
#: Semi-axis a of ellipses and superellipses, and the ratio b / a.
SEMI_AXIS = (0.5, 6.0)
AXIS_RATIO = (0.2, 1.0)
#: Superellipse exponent n.
EXPONENT = (2.0, 10.0)
#: Combs: teeth, tooth width, gap between teeth, tooth height, base depth.
TEETH = (2, 5)
COMB: dict[str, tuple[float, float]] = {
    "width": (0.3, 1.5),
    "gap": (0.2, 1.5),
    "height": (0.2, 2.0),
    "depth": (0.3, 3.0),
}
#: Sides of the strategies' regular polygons.
REGULAR_SIDES = (3, 12)


# ======================================================================================
# The builders: a family member from its parameters
# ======================================================================================


class Placement(NamedTuple):
    """A rigid motion and a size: rotation (radians), largest extent, offset."""

    angle: float
    size: float
    offset: Array


def place(v: ArrayLike, placement: Placement | tuple[float, float, Array]) -> Array:
    """Vertices ``v`` rotated by ``angle``, scaled so their largest extent is ``size``,
    and moved by ``offset``."""
    a, size, off = placement
    v = np.asarray(v, dtype=float)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    span = float(np.max(np.ptp(v, axis=0)))
    return (v @ rot.T) * (size / span) + off


def gapped_angles(weights: ArrayLike, start: float, min_gap: float, *, normalise: bool = False) -> Array:  # fmt: skip
    """``k`` increasing angles around the circle from ``start``, consecutive ones
    ``min_gap + (2 pi - k min_gap) * w[i]`` apart: ``weights`` are the shares of the free
    angle, summing to 1 (or divided by their sum with ``normalise``)."""
    w = np.asarray(weights, dtype=float)
    free = 2.0 * math.pi - len(w) * min_gap
    gaps = min_gap + (free * w / w.sum() if normalise else free * w)
    return start + np.concatenate([[0.0], np.cumsum(gaps)[:-1]])


def _polar(angles: Array, radii: Any) -> Array:
    return np.stack([radii * np.cos(angles), radii * np.sin(angles)], -1)


def convex_polygon(angles: Array, aspect: float, placement: Placement, name: str = "convex") -> Shape:  # fmt: skip
    """The polygon of the points at ``angles`` on an ellipse of aspect ``aspect``, placed."""
    v = np.stack([np.cos(angles), aspect * np.sin(angles)], -1)
    return shapes.polygon(place(v, placement), name=name)


def star_polygon(angles: Array, radii: Array, placement: Placement, name: str = "star") -> Shape:
    """The star-shaped polygon of the points ``radii`` from the centre at ``angles``, placed."""
    return shapes.polygon(place(_polar(angles, radii), placement), name=name)


def spline_shape(angles: Array, radii: Array, placement: Placement, name: str = "spline") -> Shape:  # fmt: skip
    """The closed periodic spline through star-shaped points, placed.

    Raises
    ------
    ShapeError
        When the spline crosses itself (the samplers draw again, or reject the example).
    """
    return shapes.spline(place(_polar(angles, radii), placement), name=name)


def comb(teeth: int, width: float, gap: float, height: float, depth: float, placement: Placement, name: str = "comb") -> Shape:  # fmt: skip
    """A comb (:func:`dualgrasp.geometry.shapes.comb_vertices`), placed."""
    v = shapes.comb_vertices(teeth, width, gap, height, depth)
    return shapes.polygon(place(np.array(v), placement), name=name)


def ellipse(a: float, ratio: float, center: Array, rotation_deg: float, name: str = "ellipse") -> Shape:  # fmt: skip
    """The ellipse of semi-axes ``a`` and ``ratio * a``."""
    return shapes.ellipse(a, a * ratio, center=center, rotation_deg=rotation_deg, name=name)


def superellipse(a: float, ratio: float, n: float, center: Array, rotation_deg: float, name: str = "superellipse") -> Shape:  # fmt: skip
    """The superellipse ``|x/a|^n + |y/b|^n = 1`` with ``b = ratio * a``."""
    b = a * ratio
    return shapes.superellipse(a, b, n, center=center, rotation_deg=rotation_deg, name=name)


def regular_polygon_placed(n: int, placement: Placement, name: str | None = None) -> Shape:
    """The regular n-gon (vertices at angles 2 pi k / n), placed."""
    t = 2.0 * math.pi * np.arange(n) / n
    v = np.stack([np.cos(t), np.sin(t)], -1)
    return shapes.polygon(place(v, placement), name=name or f"regular-{n}")


# ======================================================================================
# The numpy sampler (the campaign): the draws in the campaign's historical order
# ======================================================================================


def _log_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


def _count(rng: np.random.Generator, bounds: tuple[int, int]) -> int:
    return int(rng.integers(bounds[0], bounds[1] + 1))


def _random_placement(rng: np.random.Generator) -> Placement:
    """Random rotation, size (0.5 to 8 across, log-uniform) and offset (within 8)."""
    angle = rng.uniform(0.0, 2.0 * math.pi)
    size = _log_uniform(rng, *SIZE)
    return Placement(angle, size, rng.uniform(-OFFSET, OFFSET, 2))


def _random_angles(rng: np.random.Generator, k: int, min_gap: float) -> Array:
    fractions = rng.dirichlet(np.full(k, 2.0))
    return gapped_angles(fractions, rng.uniform(0.0, 2.0 * math.pi), min_gap)


def _random_convex(rng: np.random.Generator, label: str) -> Shape:
    t = _random_angles(rng, _count(rng, VERTICES["convex"]), MIN_GAP["convex"])
    aspect = rng.uniform(*ASPECT)
    return convex_polygon(t, aspect, _random_placement(rng), name=label)


def _random_star(rng: np.random.Generator, label: str) -> Shape:
    k = _count(rng, VERTICES["star"])
    t = _random_angles(rng, k, MIN_GAP["star"])
    r = rng.uniform(*RADII["star"], k)
    return star_polygon(t, r, _random_placement(rng), name=label)


def _random_ellipse(rng: np.random.Generator, label: str, *, super_: bool = False) -> Shape:
    a = _log_uniform(rng, *SEMI_AXIS)
    ratio = rng.uniform(*AXIS_RATIO)
    center = rng.uniform(-OFFSET, OFFSET, 2)
    rot = rng.uniform(0.0, 360.0)
    if not super_:
        return ellipse(a, ratio, center, rot, name=label)
    n = rng.uniform(*EXPONENT)
    return superellipse(a, ratio, n, center, rot, name=label)


def _random_superellipse(rng: np.random.Generator, label: str) -> Shape:
    return _random_ellipse(rng, label, super_=True)


def _random_spline(rng: np.random.Generator, label: str) -> Shape:
    for _ in range(50):
        k = _count(rng, VERTICES["spline"])
        t = _random_angles(rng, k, MIN_GAP["spline"])
        r = rng.uniform(*RADII["spline"], k)
        try:
            return spline_shape(t, r, _random_placement(rng), name=label)
        except ShapeError:
            continue
    return shapes.builtin("blob")


def _random_comb(rng: np.random.Generator, label: str) -> Shape:
    teeth = _count(rng, TEETH)
    w, g = rng.uniform(*COMB["width"]), rng.uniform(*COMB["gap"])
    h, depth = rng.uniform(*COMB["height"]), rng.uniform(*COMB["depth"])
    return comb(teeth, w, g, h, depth, _random_placement(rng), name=label)


_SAMPLERS: dict[str, Callable[[np.random.Generator, str], Shape]] = {
    "convex": _random_convex,
    "star": _random_star,
    "ellipse": _random_ellipse,
    "superellipse": _random_superellipse,
    "spline": _random_spline,
    "comb": _random_comb,
}


def random_shape(rng: np.random.Generator, family: str, name: str | None = None) -> Shape:
    """A random shape of a family (deterministic for a given generator state).

    Families: ``convex`` (3 to 12 vertices on an ellipse), ``star`` (star-shaped, 5 to 16
    vertices, radii 0.3 to 1), ``ellipse``, ``superellipse`` (n from 2 to 10), ``spline``
    (through 4 to 9 star-shaped points), ``comb`` (2 to 5 teeth); each randomly rotated,
    scaled (0.5 to 8 across) and moved (within 8 of the origin).

    Examples
    --------
    >>> s = random_shape(np.random.default_rng(0), "comb")
    >>> s.kind, s.convex
    ('polygon', False)
    """
    sampler = _SAMPLERS.get(family)
    if sampler is None:
        raise InputError(f"unknown random shape family {family!r} (known: {', '.join(FAMILIES)})")
    return sampler(rng, name or family)


def random_family_member(rng: np.random.Generator, kind: str, name: str) -> tuple[Shape, dict[str, Any]]:  # fmt: skip
    """A random member of a closed-form family and the parameters its hand formulas take.

    ``rectangle`` (sides 0.5 to 8, ``{"width", "height"}``), ``disk`` (radius 0.3 to 6,
    ``{"radius"}``), each rotated and moved; ``regular`` (3 to 12 sides, circumradius 0.5
    to 5, ``{"n", "circumradius"}``, as :func:`dualgrasp.verify.closed_forms.regular_polygon`
    places it, ``s = 0`` at the midpoint of its first side). A rotation and an offset are
    drawn for every kind (the regular polygon does not use them), so the draws that follow
    do not depend on the kind.
    """
    a = rng.uniform(0.0, 360.0)
    off = rng.uniform(-8.0, 8.0, 2)
    if kind == "rectangle":
        W, H = (math.exp(x) for x in rng.uniform(math.log(0.5), math.log(8.0), 2))
        c, s_ = math.cos(math.radians(a)), math.sin(math.radians(a))
        corners = np.array([(-W / 2, -H / 2), (W / 2, -H / 2), (W / 2, H / 2), (-W / 2, H / 2)])
        v = corners @ np.array([[c, s_], [-s_, c]]) + off
        return shapes.polygon(v, name=name), {"width": W, "height": H}
    if kind == "disk":
        rho = _log_uniform(rng, 0.3, 6.0)
        return shapes.ellipse(rho, rho, center=off, rotation_deg=a, name=name), {"radius": rho}
    if kind == "regular":
        n = int(rng.integers(3, 13))
        r = _log_uniform(rng, 0.5, 5.0)
        return regular_polygon(n, r, name=name), {"n": n, "circumradius": r}
    raise InputError(f"unknown closed-form family {kind!r} (known: {', '.join(CLOSED_FORM_FAMILIES)})")  # fmt: skip


def _random_angle(rng: np.random.Generator) -> float:
    """Half-angles from tiny (0.5 degrees) to large (80): half log-uniform, half uniform."""
    if rng.random() < 0.5:
        return round(math.exp(rng.uniform(math.log(0.5), math.log(80.0))), 4)
    return round(rng.uniform(5.0, 80.0), 4)
