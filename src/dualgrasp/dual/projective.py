"""The projective variant of the dual-space test: Fact 1 in homogeneous coordinates.

The same placement and statuses as the literal test (:mod:`dualgrasp.dual.steps`), then each
cone's dual segment as a segment of the projective line, ends at infinity included, so no
translation is needed (docs/method.md#dual-map, "The projective variant"). One per-pair
kernel, ``_projective1``, for the verdicts (:func:`dual_projective_verdicts`, and
:func:`dual_projective_verdicts_at` as the cross-checker runs it) and for the detail
(:func:`dual_projective`).

Examples
--------
>>> import numpy as np
>>> dual_projective([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(20)).verdict.tolist()
[True]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel
from dualgrasp.config import DEFAULT_BASE_HEIGHT
from dualgrasp.dual.steps import (
    _OK,
    DualResult,
    DualScratch,
    _checked,
    _edges1,
    _front,
    _front_at,
    _image1,
)
from dualgrasp.geometry.segments import RTOL

__all__ = ["dual_projective", "dual_projective_verdicts", "dual_projective_verdicts_at"]

Array = NDArray[np.float64]


# --------------------------------------------------------------------------------------
# The projective variant: Fact 1 in homogeneous coordinates, per pair
# --------------------------------------------------------------------------------------


def _projective(
    P: Array, nP: Array, theta: float, y_r: float, rtol: float, status: NDArray[np.int8],
    verdict: NDArray[np.int8], detail: tuple[Any, ...] = (),
) -> None:  # fmt: skip
    """`_projective_kernel` (verdicts), or `_projective_detail_kernel` when ``detail`` holds
    its further arguments: one call, as `_back`."""
    args = (P[:, 0], P[:, 1], nP[:, 0], nP[:, 1], y_r, math.cos(theta), math.sin(theta), rtol, status, verdict)  # fmt: skip
    if detail:
        _projective_detail_kernel(*args, *detail)
    else:
        _projective_kernel(*args)


# Inlined into both loops: as a call per pair the verdict loop no longer vectorised (2.4
# times slower).
@kernel(inline=True)
def _projective1(px, py, nx, ny, y_r, rmx, rmy, rpx, rpy, c, s, rtol, status):
    # One placed pair, the one implementation of the projective test: the line RP (R~ x P~,
    # R = (0, y_R)) in R's double cone (normal +x, edge directions (rmx, rmy), (rpx, rpy))
    # and in P's. Returns the verdict (1, 0, or -1 where the status is not OK), the
    # geometric hit and the line's homogeneous coordinates.
    l0, l1, l2 = _cross1(0.0, y_r, 1.0, px, py, 1.0)
    hit = _in_double_cone1(l0, l1, l2, 0.0, y_r, rmx, rmy, rpx, rpy, rtol)
    if hit:
        mx, my, ex, ey = _edges1(nx, ny, c, s)
        hit = _in_double_cone1(l0, l1, l2, px, py, mx, my, ex, ey, rtol)
    return (1 if hit else 0) if status == _OK else -1, hit, l0, l1, l2


@kernel
def _projective_kernel(px, py, nx, ny, y_r, c, s, rtol, status, verdict):
    # `dual_projective_verdicts`: `_projective1` per pair, its verdict kept.
    rmx, rmy, rpx, rpy = _edges1(1.0, 0.0, c, s)
    for k in range(len(px)):
        verdict[k] = _projective1(px[k], py[k], nx[k], ny[k], y_r, rmx, rmy, rpx, rpy, c, s, rtol, status[k])[0]  # fmt: skip


@kernel
def _projective_detail_kernel(px, py, nx, ny, y_r, c, s, rtol, status, verdict, hit, qa, qb, ra1, rb1, ra2, rb2, oa1, ob1, oa2, ob2):  # fmt: skip
    # `dual_projective`: `_projective1` per pair, and the segments of `cone_segment`.
    nan = math.nan
    rmx, rmy, rpx, rpy = _edges1(1.0, 0.0, c, s)
    # R' (finite: R's edge lines miss the origin, as y_R != 0 and theta < pi/2).
    a1r, b1r = _image1(0.0, y_r, rmx, rmy)
    a2r, b2r = _image1(0.0, y_r, rpx, rpy)
    for k in range(len(px)):
        v, h, l0, l1, l2 = _projective1(px[k], py[k], nx[k], ny[k], y_r, rmx, rmy, rpx, rpy, c, s, rtol, status[k])  # fmt: skip
        verdict[k], hit[k] = v, h
        # a x + b y = 1  <=>  l0 x + l1 y + l2 = 0 with (a, b) = -(l0, l1) / l2: NaN where
        # the segments do not meet or meet at infinity (line RP through the origin).
        x, y = -l0 / l2, -l1 / l2
        if not (h and math.isfinite(x) and math.isfinite(y)):
            x, y = nan, nan
        qa[k], qb[k] = x, y
        ra1[k], rb1[k], ra2[k], rb2[k] = a1r, b1r, a2r, b2r
        # P': an end at infinity (an edge line through the origin) is NaN, coordinate by
        # coordinate.
        mx, my, ex, ey = _edges1(nx[k], ny[k], c, s)
        a1, b1 = _image1(px[k], py[k], mx, my)
        a2, b2 = _image1(px[k], py[k], ex, ey)
        oa1[k] = a1 if math.isfinite(a1) else nan
        ob1[k] = b1 if math.isfinite(b1) else nan
        oa2[k] = a2 if math.isfinite(a2) else nan
        ob2[k] = b2 if math.isfinite(b2) else nan


@kernel
def _cross1(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@kernel
def _det1(a0, a1, a2, b0, b1, b2, c0, c1, c2):
    d0, d1, d2 = _cross1(b0, b1, b2, c0, c1, c2)
    return a0 * d0 + a1 * d1 + a2 * d2


@kernel
def _norm1(a0, a1, a2):
    return np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)


@kernel
def _in_double_cone1(l0, l1, l2, x, y, emx, emy, epx, epy, rtol):
    # ell = alpha u + beta v with u, v the edge lines (X~ x (e, 0)); inside (either sign) iff
    # alpha beta >= 0, i.e. det[ell, v, X~] det[u, ell, X~] >= 0.
    u0, u1, u2 = -emy, emx, x * emy - y * emx
    v0, v1, v2 = -epy, epx, x * epy - y * epx
    da = _det1(l0, l1, l2, v0, v1, v2, x, y, 1.0)
    db = _det1(u0, u1, u2, l0, l1, l2, x, y, 1.0)
    scale = rtol * _norm1(l0, l1, l2) * _norm1(x, y, 1.0)
    # Touching counts: a determinant within the tolerance is taken as 0.
    if abs(da) <= scale * _norm1(v0, v1, v2):
        da = 0.0
    if abs(db) <= scale * _norm1(u0, u1, u2):
        db = 0.0
    return da * db >= 0.0


def dual_projective(
    p_base: ArrayLike,
    n_base: ArrayLike,
    p_other: ArrayLike,
    n_other: ArrayLike,
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    corner_base: ArrayLike | None = None,
    corner_other: ArrayLike | None = None,
    rtol: float = RTOL,
) -> DualResult:
    """Fact 1 in homogeneous coordinates: no origin constraint, no translation.

    A cone's lines are the positive combinations of its two edge lines (as homogeneous
    3-vectors, up to sign); the segments meet iff the line RP (``R~ x P~``) is such a
    combination for both cones. Segment ends at infinity (edge lines through the origin)
    are reported as NaN. The same per-pair code as :func:`dual_projective_verdicts`.

    Examples
    --------
    >>> r = dual_projective([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(20))
    >>> r.verdict.tolist(), r.point.round(12).tolist()
    ([True], [[0.0, 0.2]])

    P = (2, 0) with its cone's -theta edge along the x-axis, a line through the origin: that
    end of P' is at infinity.

    >>> n = [[math.cos(0.3), math.sin(0.3)]]
    >>> dual_projective([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 0.0]], n, 0.3).other_segment.round(4).tolist()
    [[[nan, nan], [0.5, -0.7308]]]
    """
    theta, y_r, P, nP, status, _ = _front(p_base, n_base, p_other, n_other, theta, base_height, corner_base, corner_other)  # fmt: skip
    m = len(P)
    hit, point = np.empty(m, dtype=bool), np.empty((m, 2))
    base_seg, other_seg = np.empty((m, 2, 2), order="F"), np.empty((m, 2, 2), order="F")
    ends = (base_seg[:, 0, 0], base_seg[:, 0, 1], base_seg[:, 1, 0], base_seg[:, 1, 1], other_seg[:, 0, 0], other_seg[:, 0, 1], other_seg[:, 1, 0], other_seg[:, 1, 1])  # fmt: skip
    verdict = np.empty(m, dtype=np.int8)
    _projective(P, nP, theta, y_r, float(rtol), status, verdict, (hit, point[:, 0], point[:, 1], *ends))  # fmt: skip
    return DualResult(
        verdict=hit,
        status=status,
        point=point,
        translation=np.zeros(m),
        b0=np.full(m, 1.0 / y_r),
        base_segment=base_seg,
        other_segment=other_seg,
        paper_rule_insufficient=np.zeros(m, dtype=bool),
        method="dual_projective",
    )


def dual_projective_verdicts(
    p_base: ArrayLike,
    n_base: ArrayLike,
    p_other: ArrayLike,
    n_other: ArrayLike,
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    corner_base: ArrayLike | None = None,
    corner_other: ArrayLike | None = None,
) -> tuple[NDArray[np.int8], NDArray[np.int8], NDArray[np.bool_]]:
    """:func:`dual_projective`'s verdicts only, as :func:`dual_verdicts` is :func:`dual_test`'s.

    The same pass over the pairs (`_front`, then `_projective1` per pair), keeping only the
    verdicts: the values of :func:`dual_projective`, bit for bit.

    Returns
    -------
    verdict : int8 (M,)
        1 the line RP lies in both double cones, 0 not, -1 where the status is not OK.
    status : int8 (M,)
        :class:`PairStatus` codes.
    insufficient : bool (M,)
        All False (the projective test needs no translation); for the same shape of answer.

    Examples
    --------
    >>> v, status, _ = dual_projective_verdicts([[0.0, 5.0]] * 2, [[1.0, 0.0]] * 2,
    ...     [[2.0, 5.0], [2.0, 6.73]], [[-1.0, 0.0]] * 2, np.radians(20))
    >>> v.tolist(), status.tolist()
    ([1, 0], [0, 0])
    """
    theta, y_r, P, nP, status, _ = _front(p_base, n_base, p_other, n_other, theta, base_height, corner_base, corner_other)  # fmt: skip
    verdict = np.empty(len(P), dtype=np.int8)
    _projective(P, nP, theta, y_r, RTOL, status, verdict)
    return verdict, status, np.zeros(len(P), dtype=bool)


def dual_projective_verdicts_at(
    contacts: tuple[Array, Array, Array, Array],
    corner: NDArray[np.bool_],
    i: NDArray[np.intp],
    j: NDArray[np.intp],
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    scratch: DualScratch | None = None,
) -> tuple[NDArray[np.int8], NDArray[np.int8], NDArray[np.bool_]]:
    """:func:`dual_projective_verdicts` of pairs ``(i, j)`` of N contacts, read in place (as
    :func:`dual_verdicts_at`, the scratch too).

    Examples
    --------
    >>> x, y = np.array([0.0, 2.0, 2.0]), np.array([5.0, 5.0, 6.73])
    >>> nx, ny = np.array([1.0, -1.0, -1.0]), np.zeros(3)
    >>> dual_projective_verdicts_at((x, y, nx, ny), np.zeros(3, bool), np.array([0, 0]),
    ...                             np.array([1, 2]), np.radians(20))[0].tolist()
    [1, 0]
    """
    theta, y_r = _checked(theta, base_height)
    scratch = scratch or DualScratch(len(i))
    P, nP, status, _ = _front_at(contacts, corner, i, j, theta, y_r, scratch)
    verdict, _, insufficient = scratch.verdicts(len(P))  # its status is `_front_at`'s
    _projective(P, nP, theta, y_r, RTOL, status, verdict)
    insufficient.fill(False)
    return verdict, status, insufficient
