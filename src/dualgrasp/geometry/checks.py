"""The one input policy for contacts: every check of a contact's position and normal.

Contacts arrive from files, shapes, meshes, grasp lists and users' arrays, in 2-D and 3-D;
every entry point passes them through these functions, so a NaN, a zero normal or a normal
of the wrong length gets the same answer and the same message whichever way it came in:

- a non-finite number is refused: :class:`~dualgrasp.errors.ContactError`
  ``"<name>: <row> k has a non-finite number"``;
- a zero normal is refused: ``"<name>: <row> k is a zero normal"``;
- a normal whose length is off 1 by more than :data:`dualgrasp.config.UNIT_NORMAL_TOL` is
  refused where arrays are handed to a computation (the closed form, the programs, the dual
  test: :func:`unit_normals`), and scaled to unit length where contacts are read from a file
  or a list (:func:`normalised`: a direction is what a file means by a normal).

``<row>`` is the unit the caller counts in (``row``, ``pair``, ``contact``). A contact on a
corner has no normal (the dual tests give it the status ``corner``): ``where`` leaves such
rows unchecked.

Examples
--------
>>> finite("n1", [[1.0, 0.0], [float("nan"), 0.0]])
Traceback (most recent call last):
...
dualgrasp.errors.ContactError: n1: row 1 has a non-finite number
>>> n, changed = normalised("n", [[3.0, 4.0], [0.0, 1.0]])
>>> n.tolist(), changed
([[0.6, 0.8], [0.0, 1.0]], True)
>>> unit_normals("n2", [[2.0, 0.0]])
Traceback (most recent call last):
...
dualgrasp.errors.ContactError: n2 must be unit vectors (inward normals); row 0 has length 2
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import UNIT_NORMAL_TOL
from dualgrasp.errors import ContactError

__all__ = ["finite", "unit_normals", "normalised", "normalised_rows"]

FloatArray = NDArray[np.float64]


def _rows(a: FloatArray) -> FloatArray:
    """``a`` as rows of its last axis (a scalar or an empty array as one or no row)."""
    return a.reshape(-1, a.shape[-1]) if a.ndim >= 1 and a.shape[-1] else a.reshape(-1, 1)


def finite(name: str, value: ArrayLike, *, row: str = "row", where: ArrayLike | None = None) -> FloatArray:  # fmt: skip
    """``value`` as a float array; ContactError naming the first row with a NaN or an inf.

    Parameters
    ----------
    name : str
        What the array is, in the message (``"p1"``, ``"grasp 3 normals"``).
    value : array_like (..., d)
        Rows along the last axis.
    row : str
        The unit rows are counted in, in the message.
    where : array_like of bool, optional
        Check only these rows (broadcast to the rows; the others may hold anything).
    """
    a = np.asarray(value, dtype=np.float64)
    bad = ~np.isfinite(_rows(a)).all(axis=1)
    if where is not None:
        bad &= np.broadcast_to(np.asarray(where, dtype=bool).reshape(-1), bad.shape)
    if bad.any():
        raise ContactError(f"{name}: {row} {int(np.argmax(bad))} has a non-finite number")
    return a


def _zero(name: str, n: FloatArray, row: str) -> FloatArray:
    """The rows' largest absolute components; ContactError on a zero row."""
    peak = np.abs(n).max(axis=1) if n.size else np.zeros(len(n))
    if (peak == 0).any():
        raise ContactError(f"{name}: {row} {int(np.argmax(peak == 0))} is a zero normal")
    return peak


def unit_normals(name: str, value: ArrayLike, *, row: str = "row", where: ArrayLike | None = None) -> FloatArray:  # fmt: skip
    """Finite, non-zero normals of unit length to within :data:`~dualgrasp.config.UNIT_NORMAL_TOL`,
    returned as given (not renormalised: a computation's input is used as it is).

    ``where`` (optional, bool rows) checks only those rows, as :func:`finite`.

    Raises
    ------
    ContactError
        A non-finite number, a zero normal, or a length off 1 by more than the tolerance.
    """
    n = finite(name, value, row=row, where=where)
    rows = _rows(n)
    keep = np.ones(len(rows), dtype=bool) if where is None else np.broadcast_to(np.asarray(where, dtype=bool).reshape(-1), (len(rows),))  # fmt: skip
    _zero(name, np.where(keep[:, None], rows, 1.0), row)
    sq = (rows * rows).sum(axis=1)
    # |n|^2 - 1 ~ 2 (|n| - 1): comparing squares avoids a square root per row.
    dev = np.where(keep, np.abs(sq - 1.0), 0.0)
    if dev.size and dev.max() > 2.0 * UNIT_NORMAL_TOL:
        bad = int(np.argmax(dev))
        raise ContactError(f"{name} must be unit vectors (inward normals); {row} {bad} has length {float(np.sqrt(sq[bad])):.6g}")  # fmt: skip
    return n


def normalised(name: str, value: ArrayLike, *, row: str = "row") -> tuple[FloatArray, bool]:
    """Finite, non-zero normals scaled to unit length: ``(normals, changed)``, ``changed``
    when some length was off 1 by more than :data:`~dualgrasp.config.UNIT_NORMAL_TOL`.

    Each row is divided by its largest absolute component first, so a length of 1e200 or
    1e-200 neither overflows nor underflows, and the direction is kept exactly.

    Raises
    ------
    ContactError
        A non-finite number or a zero normal.
    """
    n, changed = normalised_rows(name, value, row=row)
    return n, bool(changed.any())


def normalised_rows(name: str, value: ArrayLike, *, row: str = "row") -> tuple[FloatArray, NDArray[np.bool_]]:  # fmt: skip
    """:func:`normalised`, with ``changed`` for each row (along the last axis)."""
    a = finite(name, value, row=row)
    n = _rows(a)
    peak = _zero(name, n, row)
    n = n / peak[:, None]
    scaled = np.sqrt((n * n).sum(axis=1))
    changed = np.abs(scaled * peak - 1.0) > UNIT_NORMAL_TOL
    return (n / scaled[:, None]).reshape(a.shape), changed.reshape(a.shape[:-1])
