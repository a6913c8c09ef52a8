"""The closed form's verdicts as the cross-checker computes them: fused, in place, per slice.

:func:`verdict_margins` (margins, sign-blind margins, verdicts and degeneracy of index pairs
into the contacts, one scratch per thread), :func:`closure_verdicts` (the verdicts alone, from
dots and crosses: section 12.1) and :func:`closes_xy` (the same test on coordinates, for the
robustness estimators). They run the one-pair kernels of :mod:`dualgrasp.closure.closed_form`,
so their numbers are that module's, bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._jit import kernel
from ..config import COINCIDENT_RTOL, MODES
from ..geometry.contacts import columns as contact_columns
from ..geometry.pairs import coincident1
from .closed_form import (
    FloatArray,
    _chord_angles_into,
    _chord_terms1,
    _margins1,
    _mode1,
    _sign1,
    _verdict1,
    mode_margins,
)
from .common import check_mode

__all__ = ["MarginScratch", "verdict_margins", "closure_verdicts", "closes_xy", "contact_columns"]


#: Scratch rows of `verdict_margins`.
_SCRATCH_ROWS = 4


class MarginScratch:
    """Preallocated scratch arrays of `verdict_margins`, for slices of up to ``size`` pairs.

    One per thread: the slices reuse them, so the hot loop allocates nothing (fresh
    temporaries of a slice's size cost page faults, which serialise the threads).

    Examples
    --------
    >>> MarginScratch(8).rows(3)[0].shape
    (3,)
    """

    def __init__(self, size: int) -> None:
        self.size = int(size)
        self._buf = np.empty((_SCRATCH_ROWS, self.size))

    def rows(self, m: int) -> list[FloatArray]:
        """The scratch rows cut to ``m`` pairs."""
        if m > self.size:
            self.__init__(m)  # type: ignore[misc]
        return [row[:m] for row in self._buf]


def verdict_margins(
    columns: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    i: NDArray[np.intp],
    j: NDArray[np.intp],
    theta: float,
    rho: FloatArray | float,
    *,
    mode: str,
    margin: FloatArray,
    dual: FloatArray,
    verdict: NDArray[np.int8],
    degenerate: NDArray[np.bool_],
    scratch: MarginScratch,
) -> None:
    """The closed form's verdicts and margins of pairs ``(i, j)`` of checked contacts, in place.

    The hot path of the cross-checker: the same formulas as `nguyen_margins` and
    `closed_form` (bit for bit: the same operations in the same order), fused with the gather
    of the contacts and written into the caller's arrays through preallocated scratch, and
    without t* (which the cross-checker does not keep). The contacts ``p``, ``n`` (N, 2) must be
    validated already (finite, unit normals: `as_pairs` on the N contacts, not the M pairs).

    Parameters
    ----------
    columns : tuple of 4 ndarray (N,)
        `contact_columns` of the contact positions and inward unit normals.
    i, j : int array (M,)
        The pairs' contacts.
    theta : float
        Checked half-angle, radians.
    rho : float or ndarray (M,)
        Length scale (judges coincident contacts, see `coincident`).
    mode : str
        Checked mode.
    margin, dual, verdict, degenerate : ndarray (M,)
        Outputs: the margin in the mode, the sign-blind margin, the verdict, the degenerate flag.
    scratch : MarginScratch

    Examples
    --------
    >>> p = np.array([[0.0, 0.5], [1.0, 0.5]]); n = np.array([[1.0, 0.0], [-1.0, 0.0]])
    >>> out = np.empty(2), np.empty(2), np.empty(2, np.int8), np.empty(2, bool)
    >>> verdict_margins(contact_columns(p, n), np.array([0, 1]), np.array([1, 0]), 0.3, 1.0, mode="any",
    ...                 margin=out[0], dual=out[1], verdict=out[2], degenerate=out[3],
    ...                 scratch=MarginScratch(2))
    >>> out[0].round(6).tolist(), out[2].tolist()
    ([0.3, 0.3], [1, 1])
    """
    m = len(i)
    c1, d1, c2, d2 = scratch.rows(m)
    px, py, nx, ny = columns
    _gather_terms_kernel(px, py, nx, ny, i, j, c1, d1, c2, d2)
    np.arctan2(c1, d1, out=c1)  # the chord angles a1, a2, as in `_chord_angles_into`
    np.arctan2(c2, d2, out=c2)
    r = np.broadcast_to(np.asarray(rho, float), (m,))
    _verdicts_kernel(px, py, i, j, c1, c2, float(theta), r, MODES.index(mode), theta == 0.0, COINCIDENT_RTOL, margin, dual, verdict, degenerate)  # fmt: skip


@kernel
def _gather_terms_kernel(px, py, nx, ny, i, j, c1, d1, c2, d2):
    # The contacts of pair k gathered, d = p2 - p1, and the chord angles' arguments.
    for k in range(len(i)):
        a, b = i[k], j[k]
        dx, dy = px[b] - px[a], py[b] - py[a]
        c1[k], d1[k] = _chord_terms1(dx, dy, nx[a], ny[a])
        c2[k], d2[k] = _chord_terms1(dx, dy, nx[b], ny[b])


@kernel
def _verdicts_kernel(px, py, i, j, a1, a2, th, rho, mode, all_degenerate, rtol, margin, dual, verdict, degenerate):  # fmt: skip
    # The margins in the mode, NaN on coincident contacts (`coincident`), and the verdict;
    # degenerate pairs: coincident, or theta = 0.
    for k in range(len(i)):
        squeeze, spread, du = _margins1(th, a1[k], a2[k])
        mg = _mode1(squeeze, spread, mode)
        a, b = i[k], j[k]
        deg = coincident1(px[a], py[a], px[b], py[b], rho[k], True, rtol)
        if deg:
            mg = du = math.nan
        deg = deg or all_degenerate
        margin[k], dual[k], degenerate[k] = mg, du, deg
        verdict[k] = _verdict1(mg, deg)


#: `_sign_verdicts_kernel`'s mark of a pair whose sign only the margin can tell.
_BY_MARGIN = 2


def closure_verdicts(
    columns: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    i: NDArray[np.intp],
    j: NDArray[np.intp],
    theta: float,
    rho: FloatArray | float,
    *,
    mode: str,
    verdict: NDArray[np.int8],
    degenerate: NDArray[np.bool_],
) -> int:
    """The closed form's verdicts of pairs ``(i, j)`` of checked contacts, in place, without margins.

    The cross-checker's hot path. The verdicts are those of :func:`verdict_margins` (the sign
    of the margin in the mode, `_verdict1`), found from two dots and two crosses per pair
    (docs/method.md#fc-dots-crosses) instead of two ``arctan2``; the pairs within
    :data:`~dualgrasp.config.VERDICT_GUARD` of a tie, where the margin's rounding decides,
    get their margin computed (by :func:`verdict_margins`). Arguments as :func:`verdict_margins`.

    Returns
    -------
    int
        How many pairs the margin decided (near a tie).

    Examples
    --------
    >>> p = np.array([[0.0, 0.5], [1.0, 0.5]]); n = np.array([[1.0, 0.0], [-1.0, 0.0]])
    >>> v, d = np.empty(2, np.int8), np.empty(2, bool)
    >>> closure_verdicts(contact_columns(p, n), np.array([0, 1]), np.array([1, 0]), 0.3, 1.0,
    ...                  mode="squeeze", verdict=v, degenerate=d)
    0
    >>> v.tolist(), d.tolist()
    ([1, 1], [False, False])
    """
    px, py, nx, ny = columns
    m = len(i)
    r = np.broadcast_to(np.asarray(rho, float), (m,))
    code = MODES.index(mode)
    near = _sign_verdicts_kernel(px, py, nx, ny, i, j, math.cos(theta), math.sin(theta), r, code, theta == 0.0, COINCIDENT_RTOL, verdict, degenerate)  # fmt: skip
    if near:
        k = np.flatnonzero(verdict == _BY_MARGIN)
        out = np.empty(len(k)), np.empty(len(k)), np.empty(len(k), np.int8), np.empty(len(k), bool)
        verdict_margins(columns, i[k], j[k], theta, r[k], mode=mode, margin=out[0], dual=out[1], verdict=out[2], degenerate=out[3], scratch=MarginScratch(len(k)))  # fmt: skip
        verdict[k] = out[2]
    return int(near)


@kernel
def _sign_verdicts_kernel(px, py, nx, ny, i, j, cos_t, sin_t, rho, mode, all_degenerate, rtol, verdict, degenerate):  # fmt: skip
    # `_verdicts_kernel`'s degenerate flags and verdicts, the sign from `_sign1`; pairs it
    # cannot call are marked _BY_MARGIN and counted.
    near = 0
    for k in range(len(i)):
        a, b = i[k], j[k]
        deg = coincident1(px[a], py[a], px[b], py[b], rho[k], True, rtol) or all_degenerate
        degenerate[k] = deg
        if deg:
            verdict[k] = -1
            continue
        sign = _sign1(px[b] - px[a], py[b] - py[a], nx[a], ny[a], nx[b], ny[b], cos_t, sin_t, mode)
        verdict[k] = 1 if sign > 0 else (0 if sign < 0 else _BY_MARGIN)
        near += sign == 0
    return near


def closes_xy(
    x1: FloatArray, y1: FloatArray, a1: FloatArray, b1: FloatArray,
    x2: FloatArray, y2: FloatArray, a2: FloatArray, b2: FloatArray,
    theta: ArrayLike, mode: str = "any",
) -> NDArray[np.bool_]:  # fmt: skip
    """Whether each pair is in force closure: the sign of its margin in the mode, any shape.

    Positions (x, y) and inward normals (a, b) of both contacts as broadcastable arrays
    (the normals need not be unit: the test is homogeneous in each), ``theta`` a half-angle
    or an array of them. The same answer as ``mode_margin(mode) > 0`` of
    :func:`nguyen_margins` on every pair (coincident contacts: False), found as
    :func:`closure_verdicts` finds it: from the dots and crosses, and from the margin only
    near a tie. The robustness estimators' inner loop.

    Examples
    --------
    >>> z = np.zeros(2)
    >>> closes_xy(z, z, np.ones(2), z, np.ones(2), np.array([0.1, 0.9]), -np.ones(2), z, 0.3).tolist()
    [True, False]
    """
    mode = check_mode(mode)
    th = np.asarray(theta, dtype=float)
    arrays = np.broadcast_arrays(x1, y1, a1, b1, x2, y2, a2, b2, th)
    shape = arrays[0].shape
    x1, y1, a1, b1, x2, y2, a2, b2, th = (np.ascontiguousarray(v, dtype=float).reshape(-1) for v in arrays)  # fmt: skip
    sign = np.empty(len(x1), dtype=np.int8)
    code = MODES.index(mode)
    near = _sign_xy_kernel(x1, y1, a1, b1, x2, y2, a2, b2, np.cos(th), np.sin(th), code, sign)
    if near:
        k = np.flatnonzero(sign == 0)
        dx, dy = x2[k] - x1[k], y2[k] - y1[k]
        ang1, ang2 = np.empty(len(k)), np.empty(len(k))
        _chord_angles_into(dx, dy, a1[k], b1[k], a2[k], b2[k], ang1, ang2, np.empty(len(k)), np.empty(len(k)))  # fmt: skip
        sign[k] = np.where(mode_margins(th[k], ang1, ang2, mode) > 0.0, 1, -1)
    return (sign > 0).reshape(shape)


@kernel
def _sign_xy_kernel(x1, y1, a1, b1, x2, y2, a2, b2, cos_t, sin_t, mode, sign):
    near = 0
    for k in range(len(sign)):
        sign[k] = _sign1(x2[k] - x1[k], y2[k] - y1[k], a1[k], b1[k], a2[k], b2[k], cos_t[k], sin_t[k], mode)  # fmt: skip
        near += sign[k] == 0
    return near
