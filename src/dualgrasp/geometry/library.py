"""The built-in shapes: their descriptions, their vertices and the constructor each one calls
(:func:`dualgrasp.geometry.shapes.builtin` builds them)."""

from __future__ import annotations

import math
from typing import Any

__all__ = ["BUILTIN_DESCRIPTIONS", "BUILTIN_SPECS", "comb_vertices"]


def _star_vertices(points: int, outer: float, inner: float) -> list[tuple[float, float]]:
    out = []
    for k in range(2 * points):
        r = outer if k % 2 == 0 else inner
        a = math.pi / 2 + k * math.pi / points
        out.append((r * math.cos(a), r * math.sin(a)))
    return out


def comb_vertices(
    teeth: int, tooth: float, gap: float, base: float, depth: float
) -> list[tuple[float, float]]:
    """CCW vertices of a comb: a base strip of height ``base`` with ``teeth`` teeth of width
    ``tooth`` and height ``depth`` above it, ``gap`` apart (the notches between them).

    Examples
    --------
    >>> comb_vertices(2, 1.0, 1.0, 1.0, 2.0)
    [(0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (2.0, 3.0), (2.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)]
    """
    width = teeth * tooth + (teeth - 1) * gap
    v: list[tuple[float, float]] = [(0.0, 0.0), (float(width), 0.0)]
    for i in range(teeth - 1, -1, -1):
        xl = i * (tooth + gap)
        v += [(xl + tooth, base + depth), (float(xl), base + depth)]
        if i > 0:
            v += [(float(xl), base), (xl - gap, base)]
    return v


def _regular(k: int, r: float) -> list[tuple[float, float]]:
    return [
        (r * math.cos(2 * math.pi * i / k), r * math.sin(2 * math.pi * i / k)) for i in range(k)
    ]


BUILTIN_DESCRIPTIONS: dict[str, str] = {
    "paper-quadrangle": "the paper's Fig. 7 object reconstructed (docs/method.md#paper-simulation); s = 0 is R",
    "square": "square of side 2 centred on the origin",
    "rectangle": "4 x 2 rectangle centred on the origin",
    "triangle": "equilateral triangle, circumradius 2",
    "hexagon": "regular hexagon, circumradius 2",
    "ellipse": "ellipse with semi-axes 3 and 2",
    "disk": "circle of radius 1",
    "superellipse": "superellipse |x/2|^4 + |y/1.5|^4 = 1",
    "blob": "closed periodic spline through 7 points (smooth, non-convex)",
    "L-shape": "L-shaped hexagon (0,0) (2,0) (2,1) (1,1) (1,2) (0,2) (non-convex)",
    "star": "five-pointed star, radii 3 and 1.2 (non-convex)",
    "comb": "comb with three teeth and two notches (non-convex)",
}

#: Each built-in shape: the constructor of :mod:`dualgrasp.geometry.shapes` and its arguments.
BUILTIN_SPECS: dict[str, tuple[str, tuple[Any, ...], dict[str, Any]]] = {
    # docs/method.md#paper-simulation: reconstructed from the paper's numbers; R = (0, 5), normal +x.
    "paper-quadrangle": ("polygon", ([(0.0, 6.8707), (0.0, 3.3166), (4.2417, 2.5158), (6.0722, 7.5428)],), {"start": 1.8707}),
    "square": ("polygon", ([(-1, -1), (1, -1), (1, 1), (-1, 1)],), {}),
    "rectangle": ("polygon", ([(-2, -1), (2, -1), (2, 1), (-2, 1)],), {}),
    "triangle": ("polygon", (_regular(3, 2.0),), {}),
    "hexagon": ("polygon", (_regular(6, 2.0),), {}),
    "ellipse": ("ellipse", (3.0, 2.0), {}),
    "disk": ("ellipse", (1.0, 1.0), {}),
    "superellipse": ("superellipse", (2.0, 1.5, 4.0), {}),
    "blob": ("spline", ([(2.0, 0.0), (1.2, 1.3), (0.0, 0.9), (-1.3, 1.6), (-2.0, 0.0), (-1.0, -1.5), (1.0, -1.4)],), {}),
    "L-shape": ("polygon", ([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)],), {}),
    "star": ("polygon", (_star_vertices(5, 3.0, 1.2),), {}),
    "comb": ("polygon", (comb_vertices(3, 1.0, 1.0, 1.0, 2.0),), {}),
}  # fmt: skip
if list(BUILTIN_SPECS) != list(BUILTIN_DESCRIPTIONS):  # pragma: no cover - caught on import
    raise RuntimeError("the built-in shapes' specs and descriptions differ")
