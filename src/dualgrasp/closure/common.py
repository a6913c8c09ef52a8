"""Shared vocabulary of the closure oracles: verdict values, modes, input checks, degeneracy.

Inputs are validated once here so that every oracle (closed forms, both solver paths) reads
the same arrays and flags the same pairs as degenerate (docs/method.md#oracles to #causes).
"""

from __future__ import annotations

import logging
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._plain import plain
from ..config import COINCIDENT_RTOL, MODES, Verdict, check_mode, check_theta
from ..errors import InputError
from ..geometry.checks import unit_normals
from ..geometry.pairs import as_points, coincident

__all__ = [
    "CLOSURE",
    "COINCIDENT_RTOL",
    "MODES",
    "NO_CLOSURE",
    "UNDECIDED",
    "as_center",
    "as_pairs",
    "as_rho",
    "check_mode",
    "check_theta",
    "coincident",
    "is_degenerate",
    "require_rho",
    "to_plain",
]

logger = logging.getLogger(__name__)

#: Verdict values (int8): force closure, not force closure, undecided (see `Verdict`).
CLOSURE = int(Verdict.CLOSURE)
NO_CLOSURE = int(Verdict.NO_CLOSURE)
UNDECIDED = int(Verdict.UNDECIDED)

FloatArray = NDArray[np.float64]


def to_plain(value: Any) -> Any:
    """Plain Python values for JSON: arrays to lists, numpy scalars to Python ones, and
    NaN/inf to None (JSON has no NaN; NaN here always means "no value", e.g. degenerate).

    Examples
    --------
    >>> to_plain(np.array([1.5, np.nan])), to_plain(np.int8(-1)), to_plain("any")
    ([1.5, None], -1, 'any')
    """
    return plain(value)


def as_pairs(
    p1: ArrayLike, n1: ArrayLike, p2: ArrayLike, n2: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Validate the four (M, 2) pair arrays; a single row of shape (2,) is read as M = 1.

    Raises `ContactError` for non-finite numbers or normals that are not unit vectors, and
    `InputError` for shape mismatches.

    Examples
    --------
    >>> p1, n1, p2, n2 = as_pairs([0, 0], [1, 0], [1, 0], [-1, 0])
    >>> p1.shape
    (1, 2)
    >>> as_pairs([0, 0], [2, 0], [1, 0], [-1, 0])
    Traceback (most recent call last):
    ...
    dualgrasp.errors.ContactError: n1 must be unit vectors (inward normals); row 0 has length 2
    """
    p1a = as_points("p1", p1)
    m = p1a.shape[0]
    n1a = as_points("n1", n1, m)
    p2a = as_points("p2", p2, m)
    n2a = as_points("n2", n2, m)
    unit_normals("n1", n1a)
    unit_normals("n2", n2a)
    return p1a, n1a, p2a, n2a


def as_center(center: ArrayLike, m: int) -> FloatArray:
    """Torque reference broadcast to (M, 2)."""
    try:
        c = np.asarray(center, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError("center must be a numeric array of shape (2,) or (M, 2)") from exc
    if c.shape == (2,):
        c = np.broadcast_to(c, (m, 2))
    elif c.shape != (m, 2):
        raise InputError(f"center must have shape (2,) or ({m}, 2), got {c.shape}")
    if not np.isfinite(c).all():
        raise InputError("center contains a non-finite number")
    return c


def as_rho(rho: ArrayLike, m: int) -> FloatArray:
    """Length scale broadcast to (M,); must be finite and >= 0 (0 only for coincident pairs)."""
    try:
        r = np.asarray(rho, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError("rho must be a number or an array of shape (M,)") from exc
    if r.ndim == 0:
        r = np.broadcast_to(r, (m,))
    elif r.shape != (m,):
        raise InputError(f"rho must be a scalar or have shape ({m},), got {r.shape}")
    if not np.isfinite(r).all() or (m and r.min() < 0.0):
        raise InputError("rho must be finite and non-negative")
    return r


def is_degenerate(
    p1: FloatArray, p2: FloatArray, theta: float, rho: FloatArray | float | None = None
) -> NDArray:
    """Degenerate pairs (docs/method.md#oracles to #causes): θ = 0 or coincident contacts.

    For unit normals rank G = 3 exactly when p1 != p2: the forces with zero net force are
    F1 = -F2 = v, with net torque (p1 - p2) × v / rho, a non-zero functional of v unless
    p1 = p2. Likewise the edge-wrench matrix has rank W = 3 exactly when also θ > 0 (each
    contact's two edges span the plane). So both rank conditions reduce to these two checks;
    `grasp_rank` computes the numerical rank for tests and callers that want it.

    Examples
    --------
    >>> p = np.array([[0.0, 0.0]]); q = np.array([[1.0, 0.0]])
    >>> is_degenerate(p, q, 0.3).tolist(), is_degenerate(p, q, 0.0).tolist()
    ([False], [True])
    """
    deg = coincident(p1, p2, rho)
    if theta == 0.0:
        deg = np.ones_like(deg)
    return deg


def require_rho(rho: FloatArray, degenerate: NDArray) -> None:
    """Raise `InputError` if a pair whose contacts do not coincide has rho <= 0.

    rho = 0 is what `pair_frames` gives coincident contacts, so it is allowed only there.

    Examples
    --------
    >>> require_rho(np.array([0.0, 1.0]), np.array([True, False]))
    >>> require_rho(np.array([0.0]), np.array([False]))
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: rho must be positive for pairs whose contacts do not coincide
    """
    if np.any(~degenerate & (rho <= 0)):
        raise InputError("rho must be positive for pairs whose contacts do not coincide")
