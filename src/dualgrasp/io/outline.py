"""A mask's contour made a shape's outline: Douglas-Peucker simplification (a compiled
kernel), the smooth spline fitted through it, and the signed area (:mod:`dualgrasp.io.mask`'s
steps 4 and 5)."""

from __future__ import annotations

import logging
import math

import numpy as np
from numpy.typing import NDArray

from dualgrasp._jit import kernel
from dualgrasp.errors import InputError, ShapeError
from dualgrasp.geometry import shapes
from dualgrasp.geometry.shapes import Shape

log = logging.getLogger("dualgrasp.io.mask")

Array = NDArray[np.float64]

__all__ = ["approximate_polygon"]

#: Halvings of the tolerance tried when the simplified contour is not a simple polygon.
_RETRIES = 4
#: Rounds of knot insertion when fitting the spline.
_SPLINE_ROUNDS = 30
#: Samples per span of the spline when measuring its distance to the contour.
_SPAN_SAMPLES = 16


def _douglas_peucker(
    raw: Array, tol: float, label: str, name: str
) -> tuple[NDArray[np.intp], float, Shape]:
    """Indices into ``raw`` of its Douglas-Peucker vertices, the tolerance used, the polygon.

    The tolerance is halved (down to 0: every point) while the result is not a simple
    polygon, which Douglas-Peucker can produce where the contour has a narrow neck.
    """
    shapes.check_magnitude(raw, f"{label}: the outline")  # its own message, not "not simple"
    closed = np.vstack([raw, raw[:1]])
    index = {tuple(p): k for k, p in enumerate(raw)}
    tries = [tol * 0.5**k for k in range(_RETRIES + 1)] + [0.0] if tol > 0 else [0.0]
    last: ShapeError | None = None
    for t in tries:
        pts = approximate_polygon(closed, t)[:-1] if t > 0 else raw
        idx = np.array(sorted(index[tuple(p)] for p in pts), dtype=np.intp)
        try:
            return idx, t, shapes.polygon(raw[idx], name=name)
        except ShapeError as exc:
            last = exc
        except InputError as exc:  # a work bound of the polygon's checks: no retry
            raise InputError(f"{label}: the outline ({len(idx):,} vertices): {exc}") from None
    raise ShapeError(f"{label}: the outline is not a simple polygon: {last}")


def approximate_polygon(coords: Array, tolerance: float) -> Array:
    """:func:`skimage.measure.approximate_polygon` (Douglas-Peucker), the same points.

    skimage's loop makes a dozen numpy temporaries per split, each as long as the part of the
    chain split: a comb's collinear teeth tops, split one by one, took 11 s at 2,000 teeth. The
    split points are chosen here by the same formulas, the trigonometry in numpy as there
    and each point's distance, ``+ - * abs sqrt min`` in the same order, in a compiled loop
    (:func:`_farthest`, IEEE arithmetic without fusion: the same bits).

    Examples
    --------
    >>> approximate_polygon(np.array([[0.0, 0.0], [1.0, 0.1], [2.0, 0.0], [2.0, 2.0]]), 0.5).tolist()
    [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]]
    """
    if tolerance <= 0:
        return coords
    n = coords.shape[0]
    chain = np.zeros(n, dtype=bool)
    chain[0] = chain[-1] = True
    rows, cols = np.ascontiguousarray(coords[:, 0]), np.ascontiguousarray(coords[:, 1])
    stack = [(0, n - 1)]
    while stack:
        start, end = stack.pop()
        r0, c0 = coords[start, :]
        r1, c1 = coords[end, :]
        dr, dc = r1 - r0, c1 - c0
        angle = -np.arctan2(dr, dc)  # numpy's (its last bit may differ from libm's)
        cos, sin = np.cos(angle), np.sin(angle)
        dist = c0 * sin + r0 * cos
        k = _farthest(rows, cols, start, end, r0, c0, r1, c1, dr, dc, cos, sin, dist, float(tolerance))  # fmt: skip
        if k >= 0:
            stack.append((k, end))
            stack.append((start, k))
            chain[k] = True
    return coords[chain, :]


@kernel
def _farthest(rows, cols, start, end, r0, c0, r1, c1, dr, dc, cos, sin, dist, tol):
    """The first point strictly between ``start`` and ``end`` farthest from the chord, -1 when
    none is farther than ``tol``: the distance to the chord's line where the point projects
    inside it, to the nearer end otherwise (skimage's formulas, in its order)."""
    best, far = -1, -1.0
    for k in range(start + 1, end):
        dr0, dc0 = rows[k] - r0, cols[k] - c0
        dr1, dc1 = rows[k] - r1, cols[k] - c1
        if dr0 * dr + dc0 * dc > 0 and -dr1 * dr - dc1 * dc > 0:
            d = abs(rows[k] * cos + cols[k] * sin - dist)
        else:
            d = min(np.sqrt(dc0 * dc0 + dr0 * dr0), np.sqrt(dc1 * dc1 + dr1 * dr1))
        if d > far:
            best, far = k, d
    return best if far > tol else -1


def _largest_turn_deg(v: Array) -> float:
    """The largest turning angle (degrees) at the vertices of a closed polygon."""
    e = np.roll(v, -1, axis=0) - v
    e_in = np.roll(e, 1, axis=0)
    cross = e_in[:, 0] * e[:, 1] - e_in[:, 1] * e[:, 0]
    return float(np.degrees(np.max(np.abs(np.arctan2(cross, np.sum(e_in * e, axis=1))))))


def _fitted_spline(
    raw: Array, smooth: Array, idx: NDArray[np.intp], tol: float, name: str
) -> tuple[Shape | None, NDArray[np.intp]]:
    """A closed spline through ``smooth[idx]``, refined until within ``tol`` of ``raw``.

    The spline is the one :func:`dualgrasp.geometry.shapes.spline` builds (periodic cubic, chord-
    length parameter). Each contour point is compared with its span of the spline (between
    the knots before and after it, sampled densely); in every span where a point is
    farther than ``tol`` the worst point becomes a knot.
    Returns ``(None, idx)`` when no fit is found or the spline is not simple.
    """
    from scipy.interpolate import CubicSpline

    m = len(raw)
    for _ in range(_SPLINE_ROUNDS):
        if len(idx) < 4 or len(idx) > max(4, m // 2):
            return None, idx
        pts = np.vstack([smooth[idx], smooth[idx[:1]]])
        chord = np.hypot(*np.diff(pts, axis=0).T)
        knots = np.concatenate([[0.0], np.cumsum(chord)])
        knots *= 2.0 * math.pi / knots[-1]
        curve = CubicSpline(knots, pts, bc_type="periodic", axis=0)
        ends = np.append(idx, m)
        span = np.searchsorted(ends, np.arange(m), side="right") - 1
        # Distance of each contour point to its span of the curve, sampled densely.
        steps = np.linspace(0.0, 1.0, _SPAN_SAMPLES + 1)
        dense = curve(knots[:-1, None] + np.diff(knots)[:, None] * steps)  # (spans, q+1, 2)
        a, b = dense[span, :-1], dense[span, 1:]
        ab, ap = b - a, raw[:, None, :] - a
        u = np.clip(np.sum(ap * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-300), 0.0, 1.0)
        dev = np.min(np.linalg.norm(ap - u[..., None] * ab, axis=-1), axis=1)
        bad = np.flatnonzero(np.maximum.reduceat(dev, idx) > tol)  # idx[0] is 0
        if not bad.size:
            try:
                return shapes.spline(smooth[idx], name=name), idx
            except ShapeError:
                return None, idx
        worst = [ends[j] + int(np.argmax(dev[ends[j] : ends[j + 1]])) for j in bad]
        idx = np.union1d(idx, worst)
    return None, idx


def _shoelace(v: Array) -> float:
    x, y = (v - v[0]).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
