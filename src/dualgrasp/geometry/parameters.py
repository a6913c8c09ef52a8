"""Checks of the numbers that define a shape: finite, positive, lengths and centres within the
overflow bounds of :mod:`dualgrasp.config`, axes not too unequal (every shape constructor of
:mod:`dualgrasp.geometry.shapes` calls them, so one message names each problem)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import (
    MAX_AXIS_RATIO,
    MAX_COORDINATE,
    MIN_EXTENT,
)
from dualgrasp.config import SHAPE_RESOLVABLE as _RESOLVABLE
from dualgrasp.errors import ShapeError

Array = NDArray[np.float64]


def _finite(name: str, value: Any) -> float:
    if isinstance(value, bool | np.bool_):
        raise ShapeError(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ShapeError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ShapeError(f"{name} must be finite, got {value!r}")
    return x


def _positive(name: str, value: Any) -> float:
    x = _finite(name, value)
    if x <= 0:
        raise ShapeError(f"{name} must be positive, got {value!r}")
    return x


def _length(name: str, value: Any) -> float:
    """A positive length within [MIN_EXTENT, MAX_COORDINATE] (config: overflow bounds)."""
    x = _positive(name, value)
    if not MIN_EXTENT <= x <= MAX_COORDINATE:
        raise ShapeError(
            f"{name} = {x:g} is outside [{MIN_EXTENT:g}, {MAX_COORDINATE:g}]: products of "
            "lengths would overflow, or contacts be coincident at y_R = 5; rescale the shape "
            "(another unit)"
        )
    return x


def _axes(a: Any, b: Any) -> tuple[float, float]:
    """Semi-axes within the length bounds and MAX_AXIS_RATIO of each other."""
    a, b = _length("a", a), _length("b", b)
    if max(a, b) / min(a, b) > MAX_AXIS_RATIO:
        raise ShapeError(
            f"axes a = {a:g} and b = {b:g} differ by more than a factor {MAX_AXIS_RATIO:g}: "
            "the arc-length table cannot resolve so elongated a curve (use a polygon)"
        )
    return a, b


def check_magnitude(v: Array, what: str) -> None:
    """Refuse coordinates whose squares or products would overflow, or a vanishing extent.

    Examples
    --------
    >>> check_magnitude(np.array([[0.0, 0.0], [1e60, 1.0]]), "vertices")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.ShapeError: vertices: vertex 1 ([1e+60, 1.0]) has a coordinate beyond 1e+50 in magnitude: lengths and areas would overflow; rescale the shape (another unit)
    """
    big = float(np.max(np.abs(v))) if v.size else 0.0
    if big > MAX_COORDINATE:
        k = int(np.argmax(np.max(np.abs(v), axis=1)))
        raise ShapeError(
            f"{what}: vertex {k} ({v[k].tolist()}) has a coordinate beyond {MAX_COORDINATE:g} "
            "in magnitude: lengths and areas would overflow; rescale the shape (another unit)"
        )
    extent = float(np.max(np.ptp(v, axis=0))) if len(v) else 0.0
    if 0.0 < extent < MIN_EXTENT:
        raise ShapeError(
            f"{what}: the shape is {extent:g} across, below {MIN_EXTENT:g}: the dual "
            "construction places R at y_R = 5, where such contacts are coincident; rescale "
            "the shape (another unit)"
        )
    if 0.0 < extent < _RESOLVABLE * big:
        raise ShapeError(
            f"{what}: the shape is {extent:g} across but {big:g} from the origin: its points "
            "differ only in their last digits; move the origin near the shape"
        )


def _point2(name: str, value: Any) -> Array:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ShapeError(f"{name} must be a pair of numbers [x, y]") from None
    if arr.shape != (2,):
        raise ShapeError(f"{name} must be a pair of numbers [x, y]")
    if not np.all(np.isfinite(arr)):
        raise ShapeError(f"{name} has a non-finite number")
    return arr


def _centre(value: Any, size: float) -> Array:
    """A centre point within the coordinate bound, not so far that the shape is rounding noise."""
    c = _point2("center", value)
    far = float(np.max(np.abs(c)))
    if far > MAX_COORDINATE:
        raise ShapeError(
            f"center {c.tolist()} is beyond {MAX_COORDINATE:g} in magnitude: coordinates "
            "would overflow; rescale the shape (another unit)"
        )
    if far > size / _RESOLVABLE:
        raise ShapeError(
            f"center {c.tolist()} is more than {1 / _RESOLVABLE:g} times the shape's size "
            f"({size:g}) from the origin: its points would be rounding noise; move the origin"
        )
    return c
