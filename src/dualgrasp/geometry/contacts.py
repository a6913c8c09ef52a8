"""Contacts on a shape and the pairs of contacts every method is asked about.

A :class:`Contacts` holds N contacts as arrays (arc length ``s``, position ``p``, inward
unit normal ``n``, and a ``corner`` flag). Pairs are index arrays ``(i, j)`` into them:
contact ``i`` is the base point R and contact ``j`` the homologous point P.

Examples
--------
>>> from dualgrasp.geometry.shapes import builtin
>>> c = sample(builtin("square"), 8)
>>> c.s.tolist()
[0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5]
>>> i, j = all_pairs(3)
>>> list(zip(i.tolist(), j.tolist()))
[(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel
from dualgrasp.config import CONTACT_BYTES, CORNER_CLEARANCE, MAX_COORDINATE, check_work
from dualgrasp.errors import ContactError, InputError
from dualgrasp.geometry.checks import finite, normalised
from dualgrasp.geometry.shapes import Shape

__all__ = [
    "ContactPairs",
    "Contacts",
    "check_sample_count",
    "sample",
    "at",
    "from_pairs",
    "all_pairs",
    "pair_count",
    "columns",
]


# CORNER_CLEARANCE (config): samples closer than it (times the perimeter) to a corner are
# moved that far off; 100 times the tolerance of Shape.is_corner, so a moved sample is clearly off.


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
            a = finite(label, np.asarray(value, dtype=float).reshape(-1, 2), row="pair")
            if label in ("p1", "p2"):
                big = np.max(np.abs(a), axis=1) > MAX_COORDINATE
                if np.any(big):  # config.MAX_COORDINATE: squared distances must not overflow
                    raise ContactError(
                        f"pair {int(np.argmax(big))}: {label} has a coordinate beyond "
                        f"{MAX_COORDINATE:g} in magnitude (rescale: another unit)"
                    )
            else:  # a normal's direction only (geometry.checks, the one input policy)
                a = normalised(label, a, row="pair")[0]
            arrays.append(a)
        if len({len(a) for a in arrays}) != 1:
            raise ContactError("p1, n1, p2, n2 must have the same number of rows")
        p1a, n1a, p2a, n2a = arrays
        return cls(p1a, n1a, p2a, n2a, source=source)


@dataclass(frozen=True, eq=False)
class Contacts:
    """N contacts: arc lengths (NaN for contacts not on a shape), positions, normals.

    Attributes
    ----------
    s : ndarray (N,)
    p : ndarray (N, 2)
    n : ndarray (N, 2)
        Inward unit normals.
    corner : ndarray of bool (N,)
        True where the contact sits on a corner (its normal is undefined there; the value
        stored is the normal of the edge leaving the corner).
    """

    s: NDArray[np.float64]
    p: NDArray[np.float64]
    n: NDArray[np.float64]
    corner: NDArray[np.bool_]

    def __len__(self) -> int:
        return len(self.s)

    def gather(
        self, i: NDArray[np.intp], j: NDArray[np.intp]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Per-pair arrays ``p1, n1, p2, n2`` for pairs ``(i, j)``."""
        # np.take along axis 0 gives the same rows as p[i], about 10 times faster for the
        # (N, 2) tables here (fancy row indexing takes numpy's general path)
        take = np.take
        return take(self.p, i, axis=0), take(self.n, i, axis=0), take(self.p, j, axis=0), take(self.n, j, axis=0)  # fmt: skip

    def columns(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:  # fmt: skip
        """:func:`columns` of these contacts' positions and normals."""
        return columns(self.p, self.n)


def columns(p: NDArray[np.float64], n: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:  # fmt: skip
    """``(x, y, nx, ny)``: N contacts' positions and normals as contiguous (N,) columns, for
    the kernels that read pairs ``(i, j)`` where they lie (``np.take`` would copy a strided
    source whole on every call, so the columns are made contiguous once).

    Examples
    --------
    >>> [v.tolist() for v in columns(np.array([[0.0, 1], [2, 3]]), np.array([[1.0, 0], [0, 1]]))]
    [[0.0, 2.0], [1.0, 3.0], [1.0, 0.0], [0.0, 1.0]]
    """
    x, y, u, v = (np.ascontiguousarray(a[:, q], dtype=float) for a in (p, n) for q in (0, 1))
    return x, y, u, v


def check_sample_count(n: Any) -> int:
    """Refuse a number of contacts that is not an integer >= 2 or whose memory passes the cap.

    Called by :func:`sample`, and by commands before they print or compute anything.

    Examples
    --------
    >>> check_sample_count(200)
    200
    >>> check_sample_count(1)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: --samples must be at least 2 (a pair of contacts), got 1
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise InputError(f"number of samples must be a positive integer, got {n!r}")
    if n < 2:  # every use of sampled contacts is about pairs of them
        raise InputError(f"--samples must be at least 2 (a pair of contacts), got {n}")
    check_work(int(n), CONTACT_BYTES, f"sampling {int(n)} contacts", unit="contacts")
    return int(n)


def sample(shape: Shape, n: int, *, offset: float = 0.5, origin: float = 0.0) -> Contacts:
    """``n`` contacts evenly spaced by arc length, never on a corner.

    Contact ``k`` sits at ``origin + (k + offset) * perimeter / n``; one that would land
    within ``1e-7 * perimeter`` of a corner is moved that far off it (CCW).

    Parameters
    ----------
    shape : Shape
    n : int
        Number of contacts (>= 2: every use is about pairs of them).
    offset : float
        Fraction of a step of the first sample after ``origin`` (0.5: midway).
    origin : float
        Arc length from which sampling starts.

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> c = sample(builtin("square"), 4, offset=0.0)  # would land on the corners
    >>> bool(c.corner.any()), c.s[0] > 0
    (False, np.True_)
    """
    check_sample_count(n)
    per = shape.perimeter
    s = origin + (np.arange(n) + offset) * per / n
    s = np.mod(s, per)
    if shape.corners.size:
        # The nearest corner by binary search (linear memory: a samples x corners matrix
        # took 16 GB for 10^5 corners).
        clearance = CORNER_CLEARANCE * per
        c = shape.nearest_corner(s)
        d = np.mod(s - c + per / 2, per) - per / 2
        near = np.abs(d) < clearance
        s = np.where(near, np.mod(c + clearance, per), s)
    p, normal, _ = shape.evaluate(s)
    return Contacts(s, p, normal, np.zeros(n, dtype=bool))


def at(shape: Shape, s: ArrayLike) -> Contacts:
    """Contacts at given arc lengths; those on a corner are flagged ``corner``.

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> at(builtin("square"), [0.0, 1.0]).corner.tolist()
    [True, False]
    """
    u: NDArray[np.float64] = np.atleast_1d(np.asarray(s, dtype=float))
    if not np.all(np.isfinite(u)):
        raise InputError("arc length must be a finite number")
    u = np.mod(u, shape.perimeter)
    p, normal, _ = shape.evaluate(u)
    return Contacts(u, p, normal, shape.is_corner(u))


def from_pairs(pairs: ContactPairs) -> tuple[Contacts, NDArray[np.intp], NDArray[np.intp]]:
    """Contacts and pair indices for an explicit pair list: pair k is ``(2k, 2k + 1)``.

    Examples
    --------
    >>> cp = ContactPairs.from_arrays([[0, 0]], [[1, 0]], [[2, 0]], [[-1, 0]])
    >>> c, i, j = from_pairs(cp)
    >>> c.p.tolist(), i.tolist(), j.tolist()
    ([[0.0, 0.0], [2.0, 0.0]], [0], [1])
    """
    m = len(pairs)
    p = np.empty((2 * m, 2))
    n = np.empty((2 * m, 2))
    p[0::2], p[1::2] = pairs.p1, pairs.p2
    n[0::2], n[1::2] = pairs.n1, pairs.n2
    c = Contacts(np.full(2 * m, np.nan), p, n, np.zeros(2 * m, dtype=bool))
    idx = np.arange(m, dtype=np.intp)
    return c, 2 * idx, 2 * idx + 1


def pair_count(n: int) -> int:
    """Number of ordered pairs of ``n`` distinct contacts: ``n (n - 1)``."""
    return n * (n - 1)


def all_pairs(
    n: int, start: int = 0, stop: int | None = None
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Ordered pairs ``(i, j)``, ``i != j``, of ``n`` contacts, row-major in ``i``.

    ``start`` and ``stop`` select a slice of the ``n (n - 1)`` pairs, so callers can work
    through them in chunks of bounded memory.

    Examples
    --------
    >>> i, j = all_pairs(4, 2, 5)
    >>> i.tolist(), j.tolist()
    ([0, 1, 1], [3, 0, 2])
    """
    total = pair_count(n)
    stop = total if stop is None else min(stop, total)
    m = max(stop - start, 0)
    i, j = np.empty(m, dtype=np.intp), np.empty(m, dtype=np.intp)
    _pairs_kernel(max(n - 1, 1), start, i, j)
    return i, j


@kernel
def _pairs_kernel(row, start, i, j):
    # Pair k is (k // row, r + (r >= i)) with r = k % row (the diagonal skipped); counted
    # up from start's quotient and remainder instead of one division per pair.
    a, r = start // row, start % row
    for k in range(len(i)):
        i[k] = a
        j[k] = r + (r >= a)
        r += 1
        if r == row:
            a, r = a + 1, 0
