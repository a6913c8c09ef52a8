"""The paper's dual-space test (sections 2-3), vectorised over contact pairs.

The literal construction is a chain of small named steps, each testable alone:

1. :func:`place` puts the base point R at ``(0, y_R)`` with its inner normal along +x
   (section 3.3, steps 1-2);
2. :func:`solve_translation` moves the object along y when a homologous cone contains a
   line through the origin (section 3.3, step 3; docs/method.md#dual-map);
3. :func:`cone_segment` maps a friction cone (a set of lines) to its dual segment
   (section 2.1, eqs. (1)-(2));
4. :func:`segments_intersect` decides Fact 1 with orientation predicates.

Each step is an array wrapper over a one-pair kernel (``_place1``, ``_translate1``,
``_edges1``, ``_image1``, ``intersect1``, ...). The test itself runs three one-pair steps
(``_front1``: placement, statuses and the origin test; ``_translate1``; ``_back1``: steps 3
and 4) and has one implementation: :func:`dual_verdicts` (what the cross-checker runs)
chains them in one loop that keeps only the verdicts, :func:`dual_test` runs them in three
passes that keep every value (points, segments, translation) in a :class:`DualResult`,
bit for bit the same. The steps it shares with the projective variant (placement,
statuses, the origin test, the dual map, the result type) are :mod:`dualgrasp.dual.steps`;
:func:`dual_projective` and :func:`dual_projective_verdicts`, the same test in homogeneous
coordinates, which needs no translation, are :mod:`dualgrasp.dual.projective`. This module
exports both, as it did before they moved.

Angles here are in radians (``theta`` is the cone half-angle, mu = tan(theta)).

Examples
--------
Fig. 2 of the paper: R = (0, 5) with normal +x, the opposite side x = 2 (normal -x),
theta = 20 degrees. C = (2, 5) is graspable, a point 1 above B is not:

>>> import numpy as np
>>> th = np.radians(20.0)
>>> R, nR = np.array([[0.0, 5.0], [0.0, 5.0]]), np.array([[1.0, 0.0], [1.0, 0.0]])
>>> P, nP = np.array([[2.0, 5.0], [2.0, 6.73]]), np.array([[-1.0, 0.0], [-1.0, 0.0]])
>>> dual_test(R, nR, P, nP, th).verdict.tolist()
[True, False]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel, nan_min
from dualgrasp.config import COINCIDENT_RTOL, DEFAULT_BASE_HEIGHT
from dualgrasp.config import DUAL_ORIGIN_TARGET as ORIGIN_TARGET
from dualgrasp.config import DUAL_ORIGIN_TRIGGER as ORIGIN_TRIGGER
from dualgrasp.dual.projective import (
    dual_projective,
    dual_projective_verdicts,
    dual_projective_verdicts_at,
)
from dualgrasp.dual.steps import (
    _OK,
    _ORIGIN,
    STATUS_LABELS,
    DualResult,
    DualScratch,
    PairStatus,
    _as_contacts,
    _checked,
    _cos2,
    _edges1,
    _front,
    _front1,
    _image1,
    _trigger,
    _wrap1,
    cone_edges,
    cone_segment,
    line_to_point,
    origin_in_cone,
    place,
)
from dualgrasp.geometry.segments import RTOL, intersect1, segments_intersect

__all__ = [
    "PairStatus",
    "STATUS_LABELS",
    "DualResult",
    "DualScratch",
    "place",
    "cone_edges",
    "line_to_point",
    "cone_segment",
    "origin_in_cone",
    "solve_translation",
    "segments_intersect",
    "dual_test",
    "dual_verdicts",
    "dual_verdicts_at",
    "dual_projective",
    "dual_projective_verdicts",
    "dual_projective_verdicts_at",
    "DEFAULT_BASE_HEIGHT",
    "ORIGIN_TRIGGER",
    "ORIGIN_TARGET",
]

Array = NDArray[np.float64]


# --------------------------------------------------------------------------------------
# Step 2: the translation (section 3.3, step 3; docs/method.md#dual-map)
# --------------------------------------------------------------------------------------


def solve_translation(
    P: ArrayLike,
    nP: ArrayLike,
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    strict: bool = False,
) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_]]:
    """The y-translation t that frees the homologous cone from the origin.

    With Q = P + (0, t), Q's direction sweeps a half-circle as t runs over the reals,
    so the admissible set ``{t : |Q . n| < cos(theta) |Q|, y_R + t != 0}`` is found in
    closed form through Q's line angle ``alpha`` (``tan(alpha) = (P_y + t) / P_x``). The
    translation goes the paper's way (toward -y when n_y > 0, else toward +y) by the
    smallest |t| that leaves :data:`ORIGIN_TARGET` radians of clearance; when that way has
    no admissible t the other way is taken (unless ``strict``) and the pair is flagged.

    Returns
    -------
    t : (M,)
        0 where no translation is needed; NaN where none is possible.
    unresolved : bool (M,)
        No admissible t (a P on the y-axis whose cone contains the vertical, or, with
        ``strict``, the paper's direction has none).
    insufficient : bool (M,)
        The paper's direction had no admissible t.

    Examples
    --------
    A homologous point whose cone contains the origin, normal pointing up: the paper
    moves the object down.

    >>> t, unresolved, insufficient = solve_translation([[2.0, 1.0]], [[0.8944, 0.4472]], 0.3)
    >>> bool(t[0] < 0), unresolved.tolist(), insufficient.tolist()
    (True, [False], [False])
    """
    P, nP = np.atleast_2d(np.asarray(P, float)), np.atleast_2d(np.asarray(nP, float))
    return _translate(P, nP, origin_in_cone(P, nP, theta, _trigger(theta)), theta, base_height, strict)  # fmt: skip


def _translate(
    P: Array, nP: Array, need: NDArray[np.bool_], theta: float, base_height: float, strict: bool,
) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_]]:  # fmt: skip
    """:func:`solve_translation`'s ``t``, ``unresolved`` and ``insufficient``, given the pairs
    that ``need`` a translation (0 and False at the others): `_translate1` per pair."""
    m = len(P)
    t, unresolved, insufficient = np.empty(m), np.empty(m, dtype=bool), np.empty(m, dtype=bool)
    _translate_kernel(P[:, 0], P[:, 1], nP[:, 0], nP[:, 1], need, *_aims(theta), float(base_height), bool(strict), t, unresolved, insufficient)  # fmt: skip
    return t, unresolved, insufficient


def _aims(theta: float) -> tuple[float, float, float]:
    """theta, the trigger (:func:`_trigger`) and the clearance aimed for beyond the cone's
    edge (:data:`ORIGIN_TARGET`, capped by a quarter of the admissible arc's width)."""
    return float(theta), _trigger(theta), min(ORIGIN_TARGET, (math.pi - 2.0 * theta) / 4.0)


@kernel
def _translate_kernel(px, py, nx, ny, need, theta, trigger, target, y_r, strict, t, unresolved, insufficient):  # fmt: skip
    for k in range(len(px)):
        if need[k]:
            t[k], unresolved[k], insufficient[k] = _translate1(px[k], py[k], nx[k], ny[k], theta, trigger, target, y_r, strict)  # fmt: skip
        else:
            t[k], unresolved[k], insufficient[k] = 0.0, False, False


@kernel(inline=True)
def _translate1(x, y, nx, ny, theta, trigger, target, y_r, strict):
    # docs/method.md#translation-rule, for one placed pair P = (x, y), normal (nx, ny), whose
    # cone holds a line through the origin: the y-translation t, whether none is admissible
    # (unresolved), and whether the paper's way had none (insufficient). Q = P + (0, t) has
    # line angle alpha, tan(alpha) = (y + t) / x; the cone is left at the normal's line angle
    # plus or minus theta, and t aims `target` radians beyond that edge. The angles are
    # libm's (math.atan2, atan, tan), as numpy's are on CPUs without AVX-512.
    half_pi = 0.5 * math.pi
    n = _wrap1(math.atan2(ny, nx))  # the normal's line angle
    if _within(abs(x), 1e-12, x, y, y_r):  # on the y-axis: |P_x| <= 1e-12 max(|P|, |y_R|)
        # Q's direction is vertical for every t: no admissible t if the vertical is in the
        # cone; else Q = P sits at the origin, moved off it the paper's way by y_R / 2.
        if abs(_wrap1(half_pi - n)) <= theta + trigger:
            return math.nan, True, False
        return (0.5 if ny <= 0.0 else -0.5) * abs(y_r), False, False
    a0 = math.atan(y / x)
    d = _wrap1(a0 - n)
    # alpha increases with t when P_x > 0, so "toward +y" is sign = sign(P_x); the paper goes
    # toward -y if the normal points to +y, else +y. The other way only where it has no room.
    up = 1.0 if x > 0.0 else -1.0
    s0 = up if ny <= 0.0 else -up
    t0, room0 = _way1(x, y, a0, d, s0, theta, trigger, target, y_r)
    if room0 and math.isfinite(t0):
        return t0, False, False
    t1, room1 = _way1(x, y, a0, d, -s0, theta, trigger, target, y_r)
    bad = strict or not (room1 and math.isfinite(t1))
    return (math.nan if bad else t1), bad, True


@kernel(inline=True)
def _way1(x, y, a0, d, sg, theta, trigger, target, y_r):
    # One way (sg = +1 toward growing alpha): the t that lands alpha `target` beyond the edge
    # the cone is left by (or half way to the vertical, if nearer), and whether that way has
    # room before t runs to infinity. Where R would reach the origin (y_R + t = 0, which also
    # puts line RP through it) once more from a little further out.
    half_pi = 0.5 * math.pi
    exit_ = a0 + sg * (theta - sg * d)  # the cone's edge is left at nu + sign theta
    room = sg * (sg * half_pi - exit_)
    step = 0.5 * room
    a = exit_ + sg * nan_min(target, step)
    tt = x * math.tan(a) - y  # t = P_x tan(alpha) - P_y
    if _within(abs(y_r + tt), 1e-9, x, y, y_r):
        step = 0.5 * abs(sg * half_pi - a)
        a2 = a + sg * 0.25 * nan_min(target, step)
        tt = x * math.tan(a2) - y
    return tt, room > 2.0 * trigger


@kernel
def _within(v, rel, x, y, y_r):
    # v <= rel * max(|P|, |y_R|), P = (x, y): the cheap bound 2 (|x| + |y| + |y_R|) of the
    # scale first (most pairs are far from the threshold), libm's hypot only near it.
    return v <= rel * (2.0 * (abs(x) + abs(y) + abs(y_r))) and v <= rel * max(np.hypot(x, y), abs(y_r))  # fmt: skip


# --------------------------------------------------------------------------------------
# The whole test, per pair: the front, the translation, then steps 3 and 4 (section 3.2, Fact 1)
# --------------------------------------------------------------------------------------


@kernel
def _verdicts_kernel(cx, cy, cnx, cny, corner, i, j, y_r, all_degenerate, cc, crtol, theta, trigger, target, strict, tan_t, c, s, rtol, status, verdict, insufficient):  # fmt: skip
    # `dual_verdicts`: the whole test per pair, `_front1`, `_translate1` where the cone holds
    # a line through the origin, `_back1`; nothing but the verdict, status and flag is written.
    for k in range(len(i)):
        x, y, u, v, st, need = _front1(cx, cy, cnx, cny, corner, i[k], j[k], y_r, all_degenerate, cc, crtol)  # fmt: skip
        t, bad, moved = 0.0, False, False
        if need:
            t, bad, moved = _translate1(x, y, u, v, theta, trigger, target, y_r, strict)
        r = _back1(x, y, u, v, t, bad, st, y_r, tan_t, c, s, rtol, False)
        status[k], verdict[k], insufficient[k] = r[0], r[1], moved


def _back(
    P: Array, nP: Array, t: Array, unresolved: NDArray[np.bool_], theta: float, y_r: float,
    status: NDArray[np.int8], verdict: NDArray[np.int8], detail: tuple[Any, ...],
) -> None:  # fmt: skip
    """Steps 3 and 4 over the pairs of :func:`dual_test`: `_back_detail_kernel`, ``detail``
    holding its further arguments (the cone's constants from `_cone`, as the verdicts')."""
    _back_detail_kernel(P[:, 0], P[:, 1], nP[:, 0], nP[:, 1], t, unresolved, y_r, *_cone(theta), RTOL, status, verdict, *detail)  # fmt: skip


def _cone(theta: float) -> tuple[float, float, float]:
    """tan(theta) (R''s half-width, eq. (1)) and the cos and sin the cone's edges are built
    from (`_edges1`): one place for both dual tests' steps 3 and 4."""
    return math.tan(theta), math.cos(theta), math.sin(theta)


# Inlined into both loops: too large for LLVM's inliner, and as a call per pair the verdict
# loop was 15-20 % slower than the loop written out before it.
@kernel(inline=True)
def _back1(px, py, nx, ny, t, bad, status, y_r, tan_t, c, s, rtol, with_point):
    # Steps 3 and 4 for one placed pair, P = (px, py) with normal (nx, ny), the one
    # implementation of both dual tests: Q = P + (0, t) (t = 0 where the translation is
    # unresolved, whose verdict is refused), R' and P' by the dual map (eqs. (1)-(2)), Fact 1
    # by `intersect1` (the common point only `with_point`: the verdicts-only loop passes
    # False, so `intersect1` skips that work). A P' with an end at infinity (a line through
    # the origin that the translation did not clear) has no finite segment to meet.
    # Returns the status, the verdict (1, 0, or -1 where the status is not OK), the geometric
    # hit (whatever the status), b0, a = b0 tan(theta) (R' is [(a, b0), (-a, b0)]), P''s
    # ends (a1, b1), (a2, b2), and the common point (NaN unless hit).
    st = _ORIGIN if (bad and status == _OK) else status
    qy, b, a = _lift1(py, 0.0 if bad else t, y_r, tan_t)
    mx, my, ex, ey = _edges1(nx, ny, c, s)
    a1, b1 = _image1(px, qy, mx, my)
    a2, b2 = _image1(px, qy, ex, ey)
    hit, qa, qb = intersect1(a, b, -a, b, a1, b1, a2, b2, rtol, with_point)
    hit = hit and _finite4(a1, b1, a2, b2) and not bad
    if not hit:
        qa, qb = math.nan, math.nan
    verdict = (1 if hit else 0) if st == _OK else -1
    return st, verdict, hit, b, a, a1, b1, a2, b2, qa, qb


@kernel
def _back_detail_kernel(px, py, nx, ny, t, unresolved, y_r, tan_t, c, s, rtol, status, verdict, with_point, hit, qa, qb, tr, b0, ra1, rb1, ra2, rb2, oa1, ob1, oa2, ob2):  # fmt: skip
    # `dual_test`: `_back1` per pair, everything kept (the point only `with_point`). At an
    # unresolved pair the translation and P' are unknown (NaN); b0 is 1 / y_R (t = 0).
    nan = math.nan
    for k in range(len(px)):
        bad = unresolved[k]
        st, v, h, b, a, a1, b1, a2, b2, x, y = _back1(px[k], py[k], nx[k], ny[k], t[k], bad, status[k], y_r, tan_t, c, s, rtol, with_point)  # fmt: skip
        status[k], verdict[k], hit[k] = st, v, h
        if with_point:
            qa[k], qb[k] = x, y
        tr[k] = nan if bad else t[k]
        b0[k] = b
        ra1[k], rb1[k], ra2[k], rb2[k] = a, b, -a, b
        if bad:
            a1, b1, a2, b2 = nan, nan, nan, nan
        oa1[k], ob1[k], oa2[k], ob2[k] = a1, b1, a2, b2


@kernel
def _lift1(py, t, y_r, tan_t):
    # Q = P + (0, t); R' (section 3.2) is horizontal at b0 = 1 / (y_R + t), symmetric about
    # the b-axis: a in [-b0 tan(theta), b0 tan(theta)]. Returns Q_y, b0, b0 tan(theta).
    b = 1.0 / (y_r + t)
    return py + t, b, b * tan_t


@kernel
def _finite4(a1, b1, a2, b2):
    return math.isfinite(a1) and math.isfinite(b1) and math.isfinite(a2) and math.isfinite(b2)


def dual_test(
    p_base: ArrayLike,
    n_base: ArrayLike,
    p_other: ArrayLike,
    n_other: ArrayLike,
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    strict: bool = False,
    corner_base: ArrayLike | None = None,
    corner_other: ArrayLike | None = None,
    detail: bool = True,
) -> DualResult:
    """The paper's literal dual-space test for each pair (R = base, P = other).

    The steps of the module's docstring, fused per pair as :func:`dual_verdicts` runs them
    (the same code): placement and statuses, the translation, then the dual segments and
    Fact 1, keeping what plots, JSON and ``dualgrasp dual`` show.

    Parameters
    ----------
    p_base, n_base, p_other, n_other : array_like (M, 2)
        Positions and inward unit normals of the base and homologous points.
    theta : float
        Friction-cone half-angle in radians, in [0, pi/2).
    base_height : float
        y_R, where R is placed on the y-axis (the paper uses 5). Must not be 0.
    strict : bool
        Keep the paper's translation direction only; pairs it cannot place become
        ``origin unresolved`` instead of being translated the other way.
    corner_base, corner_other : array_like of bool, optional
        Contacts that sit on a corner (status ``corner``).
    detail : bool
        Also find the intersection points; False leaves the ``point`` field all NaN (every
        other field is the same) and skips that work.

    Returns
    -------
    DualResult

    Examples
    --------
    >>> r = dual_test([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(20))
    >>> r.verdict.tolist(), (r.point.round(12) + 0.0).tolist(), r.status.tolist()
    ([True], [[0.0, 0.2]], [0])
    >>> r.base_segment.round(4).tolist(), r.other_segment.round(4).tolist()
    ([[[0.0728, 0.2], [-0.0728, 0.2]]], [[[0.0635, 0.1746], [-0.0852, 0.2341]]])
    """
    theta, y_r, P, nP, status, need = _front(p_base, n_base, p_other, n_other, theta, base_height, corner_base, corner_other)  # fmt: skip
    m = len(P)
    t, unresolved, insufficient = _translate(P, nP, need, theta, y_r, strict)
    hit, translation, b0 = np.empty(m, dtype=bool), np.empty(m), np.empty(m)
    point = np.empty((m, 2)) if detail else np.empty((0, 2))
    # Column-major, as `cone_segment`: each end's coordinates are contiguous runs.
    base_seg, other_seg = np.empty((m, 2, 2), order="F"), np.empty((m, 2, 2), order="F")
    ends = (base_seg[:, 0, 0], base_seg[:, 0, 1], base_seg[:, 1, 0], base_seg[:, 1, 1], other_seg[:, 0, 0], other_seg[:, 0, 1], other_seg[:, 1, 0], other_seg[:, 1, 1])  # fmt: skip
    verdict = np.empty(m, dtype=np.int8)  # scratch: DualResult keeps the hit (coded() codes it)
    _back(P, nP, t, unresolved, theta, y_r, status, verdict, (detail, hit, point[:, 0], point[:, 1], translation, b0, *ends))  # fmt: skip
    return DualResult(
        verdict=hit,
        status=status,
        point=point if detail else np.broadcast_to(np.array(np.nan), (m, 2)),
        translation=translation,
        b0=b0,
        base_segment=base_seg,
        other_segment=other_seg,
        paper_rule_insufficient=insufficient,
        method="dual",
    )


def dual_verdicts(
    p_base: ArrayLike,
    n_base: ArrayLike,
    p_other: ArrayLike,
    n_other: ArrayLike,
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    strict: bool = False,
    corner_base: ArrayLike | None = None,
    corner_other: ArrayLike | None = None,
) -> tuple[NDArray[np.int8], NDArray[np.int8], NDArray[np.bool_]]:
    """:func:`dual_test`'s verdicts only, as the cross-checker needs them.

    The same one-pair steps as :func:`dual_test` (`_front1`: placement, statuses and the
    origin test; `_translate1` where the cone holds a line through the origin; `_back1`,
    the one implementation of steps 3 and 4), in one loop over the pairs that keeps only
    the verdicts and statuses: every value is :func:`dual_test`'s, bit for bit, at less
    cost. This is the path the cross-checker runs; the faults of
    :mod:`dualgrasp.verify.faults` are edits of its source.

    Returns
    -------
    verdict : int8 (M,)
        1 the segments meet, 0 they do not, -1 where the status is not OK.
    status : int8 (M,)
        :class:`PairStatus` codes.
    insufficient : bool (M,)
        The paper's translation direction had no admissible t.

    Examples
    --------
    >>> v, status, insufficient = dual_verdicts([[0.0, 5.0]] * 2, [[1.0, 0.0]] * 2,
    ...     [[2.0, 5.0], [2.0, 6.73]], [[-1.0, 0.0]] * 2, np.radians(20))
    >>> v.tolist(), status.tolist()
    ([1, 0], [0, 0])
    """
    theta, y_r = _checked(theta, base_height)
    contacts, corner, i, j = _as_contacts(p_base, n_base, p_other, n_other, corner_base, corner_other)  # fmt: skip
    return dual_verdicts_at(contacts, corner, i, j, theta, y_r, strict=strict)


def dual_verdicts_at(
    contacts: tuple[Array, Array, Array, Array],
    corner: NDArray[np.bool_],
    i: NDArray[np.intp],
    j: NDArray[np.intp],
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    strict: bool = False,
    scratch: DualScratch | None = None,
) -> tuple[NDArray[np.int8], NDArray[np.int8], NDArray[np.bool_]]:
    """:func:`dual_verdicts` of the pairs ``(i, j)`` of N contacts (R = contact i), read in place.

    The cross-checker's path: the contacts as contiguous columns ``(x, y, nx, ny)`` (N,)
    and their corner flags (N,) bool, the pairs as index arrays; the same kernels and the same
    values as :func:`dual_verdicts` on the gathered pairs, without the gather. With a
    :class:`DualScratch` every array, the three returned included, is the scratch's (valid
    until its next use).

    Examples
    --------
    >>> x, y = np.array([0.0, 2.0, 2.0]), np.array([5.0, 5.0, 6.73])
    >>> nx, ny = np.array([1.0, -1.0, -1.0]), np.zeros(3)
    >>> v, status, _ = dual_verdicts_at((x, y, nx, ny), np.zeros(3, bool), np.array([0, 0]),
    ...                                 np.array([1, 2]), np.radians(20))
    >>> v.tolist(), status.tolist()
    ([1, 0], [0, 0])
    """
    theta, y_r = _checked(theta, base_height)
    m = len(i)
    scratch = scratch or DualScratch(m)
    verdict, status, insufficient = scratch.verdicts(m)
    x, y, u, v = contacts
    _verdicts_kernel(
        x, y, u, v, corner, i, j, y_r, theta == 0.0, _cos2(theta + _trigger(theta)), COINCIDENT_RTOL,
        *_aims(theta), bool(strict), *_cone(theta), RTOL, status, verdict, insufficient,
    )  # fmt: skip
    return verdict, status, insufficient
