"""The paper's dual-space test (sections 2-3), vectorised over contact pairs.

The literal construction is a chain of small named steps, each testable alone:

1. :func:`place` puts the base point R at ``(0, y_R)`` with its inner normal along +x
   (section 3.3, steps 1-2);
2. :func:`solve_translation` moves the object along y when a homologous cone contains a
   line through the origin (section 3.3, step 3; docs/method.md section 2);
3. :func:`cone_segment` maps a friction cone (a set of lines) to its dual segment
   (section 2.1, eqs. (1)-(2));
4. :func:`segments_intersect` decides Fact 1 with orientation predicates.

:func:`dual_test` runs the chain; :func:`dual_projective` is the same test in homogeneous
coordinates, which needs no translation. Both return a :class:`DualResult`.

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

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import DEFAULT_BASE_HEIGHT, check_theta
from dualgrasp.errors import InputError
from dualgrasp.geometry.pairs import coincident
from dualgrasp.geometry.segments import RTOL, segments_intersect

__all__ = [
    "PairStatus",
    "DualResult",
    "place",
    "cone_edges",
    "line_to_point",
    "cone_segment",
    "origin_in_cone",
    "solve_translation",
    "segments_intersect",
    "dual_test",
    "dual_projective",
    "DEFAULT_BASE_HEIGHT",
]

Array = NDArray[np.float64]

# DEFAULT_BASE_HEIGHT (config) is the paper's y_R (b0 = 0.2 in Fig. 5(b)).
#: A homologous cone is translated when a line through the origin is within this angle
#: (radians) of it, so no edge line's image is near infinity.
ORIGIN_TRIGGER = 1e-3
#: Angular clearance the translation aims for beyond the cone's edge (radians).
ORIGIN_TARGET = 0.05


class PairStatus(enum.IntEnum):
    """Why a pair's dual verdict can or cannot be trusted."""

    OK = 0
    ORIGIN_UNRESOLVED = 1  #: the origin constraint could not be resolved by translation
    CORNER = 2  #: a contact sits on a corner: its normal is undefined
    DEGENERATE = 3  #: theta = 0 or coincident contacts: the segments degenerate

    @property
    def label(self) -> str:
        """The name used in JSON and reports."""
        return {0: "ok", 1: "origin unresolved", 2: "corner", 3: "degenerate"}[int(self)]


STATUS_LABELS = tuple(PairStatus(k).label for k in range(4))


@dataclass(frozen=True, eq=False)
class DualResult:
    """Per-pair outcome of a dual-space test, arrays over M pairs.

    Attributes
    ----------
    verdict : bool (M,)
        Fact 1: the segments intersect (touching counts). Meaningful where status is OK.
    status : int8 (M,)
        :class:`PairStatus` codes.
    point : (M, 2)
        The intersection point in the dual plane (the image of line RP), NaN where the
        segments do not meet or the point is at infinity.
    translation : (M,)
        The y-translation t applied to the object (0 for the projective variant).
    b0 : (M,)
        ``1 / (y_R + t)``: the b-coordinate of R' after translation.
    base_segment, other_segment : (M, 2, 2)
        End points ``[[a, b], [a, b]]`` of R' and P' (images of the edge lines rotated by
        -theta and +theta from the normal). NaN for the projective variant's ends at
        infinity.
    paper_rule_insufficient : bool (M,)
        The paper's translation direction had no admissible t; the other one was used.
    method : str
        ``"dual"`` or ``"dual_projective"``.
    """

    verdict: NDArray[np.bool_]
    status: NDArray[np.int8]
    point: Array
    translation: Array
    b0: Array
    base_segment: Array
    other_segment: Array
    paper_rule_insufficient: NDArray[np.bool_]
    method: str = "dual"

    def __len__(self) -> int:
        return len(self.verdict)

    @property
    def decided(self) -> NDArray[np.bool_]:
        """Pairs whose verdict stands (status OK)."""
        return self.status == PairStatus.OK

    def status_counts(self) -> dict[str, int]:
        """Number of pairs per status label."""
        counts = np.bincount(self.status.astype(np.intp), minlength=len(STATUS_LABELS))
        return {label: int(c) for label, c in zip(STATUS_LABELS, counts, strict=True)}

    def pair(self, k: int) -> dict[str, Any]:
        """One pair as a JSON-ready dict (the ``dualgrasp dual`` output)."""

        def pt(v: Array) -> list[float] | None:
            return None if not np.all(np.isfinite(v)) else [float(x) for x in v]

        return {
            "method": self.method,
            "intersect": bool(self.verdict[k]) if self.status[k] == PairStatus.OK else None,
            "status": PairStatus(int(self.status[k])).label,
            "point": pt(self.point[k]),
            "translation": float(self.translation[k]),
            "b0": float(self.b0[k]),
            "base_segment": [pt(self.base_segment[k, 0]), pt(self.base_segment[k, 1])],
            "other_segment": [pt(self.other_segment[k, 0]), pt(self.other_segment[k, 1])],
            "paper_rule_insufficient": bool(self.paper_rule_insufficient[k]),
        }


# --------------------------------------------------------------------------------------
# Step 1: placement (section 3.3, steps 1-2)
# --------------------------------------------------------------------------------------


def place(
    p_base: ArrayLike, n_base: ArrayLike, p_other: ArrayLike, n_other: ArrayLike,
    base_height: float = DEFAULT_BASE_HEIGHT,
) -> tuple[Array, Array]:  # fmt: skip
    """The homologous point and its normal in the paper's frame.

    The rigid motion takes R to ``(0, y_R)`` and R's inner normal to +x.

    Returns
    -------
    P, nP : (M, 2)

    Examples
    --------
    >>> P, nP = place([[1.0, 1.0]], [[0.0, 1.0]], [[1.0, 3.0]], [[0.0, -1.0]], 5.0)
    >>> P.tolist(), nP.tolist()
    ([[2.0, 5.0]], [[-1.0, 0.0]])
    """
    pb, nb = np.asarray(p_base, float), np.asarray(n_base, float)
    po, no = np.asarray(p_other, float), np.asarray(n_other, float)
    c, s = nb[..., 0], nb[..., 1]
    dx, dy = po[..., 0] - pb[..., 0], po[..., 1] - pb[..., 1]
    shape = np.broadcast_shapes(c.shape, dx.shape)
    # Column-major (order "F"): each coordinate is one contiguous run, so every later step
    # reads and writes whole columns at memory speed (a C-order (M, 2) column is strided).
    P = np.empty(shape + (2,), order="F")
    nP = np.empty(np.broadcast_shapes(c.shape, no[..., 0].shape) + (2,), order="F")
    tmp = np.empty(shape)
    # Rotation by -angle(n_base): (x, y) -> (c x + s y, -s x + c y); then R to (0, y_R).
    # Written with out= (no temporaries); the operations and their order are those of
    # ``c * dx + s * dy`` etc., so every value is the same to the last bit.
    x, y = P[..., 0], P[..., 1]
    np.multiply(c, dx, out=x)
    x += np.multiply(s, dy, out=tmp)
    np.multiply(c, dy, out=y)
    y -= np.multiply(s, dx, out=tmp)
    y += base_height
    tmp_n = tmp if nP.shape == P.shape else None
    np.multiply(c, no[..., 0], out=nP[..., 0])
    nP[..., 0] += np.multiply(s, no[..., 1], out=tmp_n)
    np.multiply(c, no[..., 1], out=nP[..., 1])
    nP[..., 1] -= np.multiply(s, no[..., 0], out=tmp_n)
    # + 0.0 turns -0.0 into 0.0 (in place: no copies on the hot path).
    np.add(P, 0.0, out=P)
    np.add(nP, 0.0, out=nP)
    return P, nP


# --------------------------------------------------------------------------------------
# Step 3: the dual map (section 2.1, eqs. (1)-(2))
# --------------------------------------------------------------------------------------


def cone_edges(n: ArrayLike, theta: float) -> tuple[Array, Array]:
    """Directions of a cone's edge lines: the normal rotated by -theta and +theta."""
    n = np.asarray(n, float)
    c, s = math.cos(theta), math.sin(theta)
    # c n -/+ s t with t = rot90(n) = (-n_y, n_x), column by column into column-major
    # arrays (contiguous coordinates). s * (-n_y) is exactly -(s * n_y) and a - (-b) is
    # exactly a + b, so these are the values of the vector expression bit for bit.
    nx, ny = n[..., 0], n[..., 1]
    e_minus, e_plus = np.empty(n.shape, order="F"), np.empty(n.shape, order="F")
    cx, cy, sx, sy = c * nx, c * ny, s * nx, s * ny
    np.add(cx, sy, out=e_minus[..., 0])
    np.subtract(cy, sx, out=e_minus[..., 1])
    np.subtract(cx, sy, out=e_plus[..., 0])
    np.add(cy, sx, out=e_plus[..., 1])
    return e_minus, e_plus


def line_to_point(X: ArrayLike, e: ArrayLike) -> Array:
    """Dual image ``(a, b)`` of the line through X with direction e (``a x + b y = 1``).

    With m = rot90(e) the line's normal, the image is ``m / (m . X)``; a line through the
    origin (m . X = 0) has no image (section 2.2) and gives inf/NaN.

    Examples
    --------
    >>> line_to_point([0.0, 1.0], [1.0, 0.0]).tolist()  # the line y = 1
    [0.0, 1.0]
    """
    X, e = np.asarray(X, float), np.asarray(e, float)
    mx, my = -e[..., 1], e[..., 0]
    shape = np.broadcast_shapes(X.shape, e.shape)
    out = np.empty(shape, order="F")  # contiguous columns
    inv = np.empty(shape[:-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        np.multiply(mx, X[..., 0], out=inv)
        inv += my * X[..., 1]
        np.divide(1.0, inv, out=inv)
        np.multiply(mx, inv, out=out[..., 0])
        np.multiply(my, inv, out=out[..., 1])
    np.add(out, 0.0, out=out)  # -0.0 to 0.0, in place
    return out


def cone_segment(X: ArrayLike, n: ArrayLike, theta: float) -> Array:
    """The dual segment of the friction cone at X with normal n: shape (M, 2, 2).

    Examples
    --------
    Fig. 4: theta = 30 degrees at R = (0, 1) and at R = (0, 5):

    >>> cone_segment([[0.0, 1.0], [0.0, 5.0]], [[1.0, 0.0], [1.0, 0.0]], np.radians(30)).round(4).tolist()
    [[[0.5774, 1.0], [-0.5774, 1.0]], [[0.1155, 0.2], [-0.1155, 0.2]]]
    """
    X, n = np.asarray(X, float), np.asarray(n, float)
    e_minus, e_plus = cone_edges(n, theta)
    # Column-major: out[..., k, :] is an (M, 2) array with contiguous coordinates.
    out = np.empty(np.broadcast_shapes(X.shape, n.shape)[:-1] + (2, 2), order="F")
    out[..., 0, :] = line_to_point(X, e_minus)
    out[..., 1, :] = line_to_point(X, e_plus)
    return out


# --------------------------------------------------------------------------------------
# Step 2: the origin constraint and the translation (section 3.3, step 3; docs/method.md section 2)
# --------------------------------------------------------------------------------------


def _wrap_half(x: Array) -> Array:
    """Wrap line angles to (-pi/2, pi/2]."""
    return x - math.pi * np.ceil((x - math.pi / 2) / math.pi)


def _line_angle(v: Array) -> Array:
    """Angle of the line along v, in (-pi/2, pi/2]."""
    return _wrap_half(np.arctan2(v[..., 1], v[..., 0]))


def origin_in_cone(Q: ArrayLike, n: ArrayLike, theta: float, margin: float = 0.0) -> NDArray[np.bool_]:  # fmt: skip
    """True where a line of the cone at Q (widened by ``margin``) passes through the origin.

    The line OQ is in the cone when its angle to the normal line is at most theta
    (``|Q . n| >= cos(theta) |Q|``). A cone at the origin contains it trivially.

    Examples
    --------
    >>> origin_in_cone([[1.0, 0.0], [0.0, 1.0]], [[1.0, 0.0], [1.0, 0.0]], 0.3).tolist()
    [True, False]
    """
    Q, n = np.asarray(Q, float), np.asarray(n, float)
    qx, qy = Q[..., 0], Q[..., 1]
    qn = qx * n[..., 0] + qy * n[..., 1]
    qq = qx * qx + qy * qy
    # |angle(OQ, normal line)| <= theta + margin  <=>  (Q . n)^2 >= cos^2(theta + margin) |Q|^2
    c = math.cos(min(theta + margin, math.pi / 2))
    return (qn * qn >= (c * c) * qq) | (qq == 0)


# Long on purpose: the admissible set of translations is derived step by step
# (docs/method.md section 9.1); each step needs the previous ones' arrays.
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
    m = len(P)
    gap = math.pi - 2.0 * theta  # width of the admissible arc of line angles
    trigger = min(ORIGIN_TRIGGER, gap / 8.0)
    t = np.zeros(m)
    unresolved = np.zeros(m, dtype=bool)
    insufficient = np.zeros(m, dtype=bool)
    need = origin_in_cone(P, nP, theta, trigger)
    if not np.any(need):
        return t, unresolved, insufficient
    k = np.flatnonzero(need)
    # Column by column (contiguous in `place`'s layout), not P[k]: a fancy index of rows is
    # several times slower.
    Px, Py = np.take(P[:, 0], k), np.take(P[:, 1], k)
    nPk = np.empty((len(k), 2), order="F")
    np.take(nP[:, 0], k, out=nPk[:, 0])
    np.take(nP[:, 1], k, out=nPk[:, 1])
    nu = _line_angle(nPk)
    paper_up = nPk[:, 1] <= 0  # paper: toward -y if the normal points to +y, else +y
    scale = np.maximum(np.hypot(Px, Py), abs(base_height))
    on_axis = np.abs(Px) <= 1e-12 * scale

    tk = np.full(len(k), np.nan)
    bad_k = np.zeros(len(k), dtype=bool)
    ins_k = np.zeros(len(k), dtype=bool)

    # P on the y-axis: Q's direction is vertical whatever t is.
    if np.any(on_axis):
        vertical_in = np.abs(_wrap_half(math.pi / 2 - nu)) <= theta + trigger
        fixable = on_axis & ~vertical_in
        # Q = P sits at the origin: move it off, the paper's way, by half of y_R.
        tk = np.where(fixable, np.where(paper_up, 0.5, -0.5) * abs(base_height), tk)
        bad_k |= on_axis & vertical_in

    off = ~on_axis
    if np.any(off):
        alpha0 = np.arctan(Py / np.where(off, Px, 1.0))
        delta = _wrap_half(alpha0 - nu)
        target = min(ORIGIN_TARGET, gap / 4.0)

        def translation(
            sign: NDArray[np.int64], a0: Array, dl: Array, px: Array, py: Array, sc: Array
        ) -> tuple[Array, NDArray[np.bool_]]:
            # The t that moves Q's line angle the ``sign`` way (+1: alpha increases) out of
            # the cone, each pair its own sign (a factor of +-1 is exact: the values are
            # those of a scalar sign, bit for bit), and whether that way has room.
            # The cone's edge is left at nu + sign theta.
            exit_ = a0 + sign * (theta - sign * dl)
            edge = sign * (math.pi / 2)
            room = sign * (edge - exit_)  # angular room before t runs to infinity
            ok = room > 2.0 * trigger
            a_star = exit_ + sign * np.minimum(target, 0.5 * room)
            with np.errstate(invalid="ignore", over="ignore"):
                tt = px * np.tan(a_star) - py
            # R must not reach the origin (y_R + t != 0): such a t also makes line RP
            # pass through the origin, so move a little further.
            hit_r = np.abs(base_height + tt) <= 1e-9 * sc
            if np.any(hit_r):
                a2 = a_star + sign * 0.25 * np.minimum(
                    target, 0.5 * np.abs(sign * (math.pi / 2) - a_star)
                )
                tt = np.where(hit_r, px * np.tan(a2) - py, tt)
            return tt, ok & np.isfinite(tt)

        # alpha increases with t when P_x > 0, so "toward +y" is sign = sign(P_x).
        up_sign = np.where(Px > 0, 1, -1)
        paper_sign = np.where(paper_up, up_sign, -up_sign)
        t_paper, ok_paper = translation(paper_sign, alpha0, delta, Px, Py, scale)
        # The other way only matters where the paper's has no admissible t.
        r = np.flatnonzero(off & ~ok_paper)
        ok_other = np.zeros(len(k), dtype=bool)
        t_other = np.full(len(k), np.nan)
        if r.size:
            t_other[r], ok_other[r] = translation(-paper_sign[r], alpha0[r], delta[r], Px[r], Py[r], scale[r])  # fmt: skip
        use_other = ~ok_paper & ok_other & (not strict)
        chosen = np.where(ok_paper, t_paper, np.where(use_other, t_other, np.nan))
        tk = np.where(off, chosen, tk)
        ins_k |= off & ~ok_paper
        bad_k |= off & ~ok_paper & (strict | ~ok_other)

    t[k] = np.where(bad_k, np.nan, tk)
    unresolved[k] = bad_k
    insufficient[k] = ins_k
    return t, unresolved, insufficient


# --------------------------------------------------------------------------------------
# Step 4: Fact 1 (section 3.2) as a robust segment-intersection test
# --------------------------------------------------------------------------------------


# --------------------------------------------------------------------------------------
# The whole test
# --------------------------------------------------------------------------------------


def _statuses(
    P: Array, base_height: float, theta: float, corner1: Any, corner2: Any, m: int
) -> NDArray[np.int8]:
    status = np.zeros(m, dtype=np.int8)
    # P = R (coincident contacts): R sits at (0, y_R) in the placed frame.
    R = np.broadcast_to(np.array([0.0, base_height]), P.shape)
    if theta == 0.0:
        status[:] = PairStatus.DEGENERATE
    status[coincident(R, P)] = PairStatus.DEGENERATE
    corner = np.zeros(m, dtype=bool)
    for c in (corner1, corner2):
        if c is not None:
            corner |= np.broadcast_to(np.asarray(c, dtype=bool), (m,))
    status[corner] = PairStatus.CORNER
    return status


def _placed(
    p_base: ArrayLike, n_base: ArrayLike, p_other: ArrayLike, n_other: ArrayLike,
    theta: float, base_height: float, corner_base: Any, corner_other: Any,
) -> tuple[float, float, Array, Array, NDArray[np.int8]]:  # fmt: skip
    """Checked inputs, the pairs in the paper's frame (step 1) and their first statuses."""
    theta = check_theta(theta)
    base_height = float(base_height)
    if not math.isfinite(base_height) or base_height == 0.0:
        raise InputError(f"base height y_R must be a non-zero finite number, got {base_height!r}")
    P, nP = place(p_base, n_base, p_other, n_other, base_height)
    P, nP = P.reshape(-1, 2), nP.reshape(-1, 2)
    status = _statuses(P, base_height, theta, corner_base, corner_other, len(P))
    return theta, base_height, P, nP, status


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
        Also return the intersection points; False gives verdicts and statuses only (the
        ``point`` field is then all NaN), about a third faster.

    Returns
    -------
    DualResult

    Examples
    --------
    >>> r = dual_test([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(20))
    >>> r.verdict.tolist(), (r.point.round(12) + 0.0).tolist(), r.status.tolist()
    ([True], [[0.0, 0.2]], [0])
    """
    theta, base_height, P, nP, status = _placed(
        p_base, n_base, p_other, n_other, theta, base_height, corner_base, corner_other
    )
    m = len(P)

    t, unresolved, insufficient = solve_translation(P, nP, theta, base_height, strict=strict)
    # Most slices have no unresolved pair: then the masked steps below are skipped (their
    # results would equal their inputs).
    any_bad = bool(unresolved.any())
    if any_bad:
        status[(status == PairStatus.OK) & unresolved] = PairStatus.ORIGIN_UNRESOLVED
        tt = np.where(unresolved, 0.0, t)
    else:
        tt = t
    Q = np.empty_like(P, order="K")  # Q = P + (0, t), in the column-major layout of `place`
    Q[:, 0] = P[:, 0]
    np.add(P[:, 1], tt, out=Q[:, 1])
    b0 = np.add(base_height, tt)  # y_R + t
    np.divide(1.0, b0, out=b0)
    tan_t = math.tan(theta)
    # R' (section 3.2): horizontal, symmetric about the b-axis, a in [-b0 tan, b0 tan].
    base_seg = np.empty((m, 2, 2), order="F")  # contiguous coordinates, as `cone_segment`
    np.multiply(b0, tan_t, out=base_seg[:, 0, 0])
    np.negative(base_seg[:, 0, 0], out=base_seg[:, 1, 0])
    base_seg[:, 0, 1] = b0
    base_seg[:, 1, 1] = b0
    other_seg = cone_segment(Q, nP, theta)
    with np.errstate(invalid="ignore"):
        hit, point = segments_intersect(
            base_seg[:, 0], base_seg[:, 1], other_seg[:, 0], other_seg[:, 1], with_point=detail
        )
    # An end at infinity (a line through the origin that the translation did not clear).
    for a in (other_seg[:, 0, 0], other_seg[:, 0, 1], other_seg[:, 1, 0], other_seg[:, 1, 1]):
        hit &= np.isfinite(a)
    bad = unresolved
    if any_bad:
        other_seg[bad] = np.nan
        hit &= ~bad
        tt = np.where(unresolved, np.nan, tt)
        b0 = np.where(unresolved, 1.0 / base_height, b0)
    if point is None:
        point = np.broadcast_to(np.array(np.nan), (m, 2))
    else:
        point[bad | ~hit] = np.nan
    return DualResult(
        verdict=hit,
        status=status,
        point=point,
        translation=tt,
        b0=b0,
        base_segment=base_seg,
        other_segment=other_seg,
        paper_rule_insufficient=insufficient,
        method="dual",
    )


Vec3 = tuple[Array, Array, Array]


def _cross3(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _det3(a: Vec3, b: Vec3, c: Vec3) -> Array:
    bc = _cross3(b, c)
    return a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2]


def _norm3(a: Vec3) -> Array:
    return np.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _lines_through(X: Array, e: Array) -> Vec3:
    """Homogeneous coordinates (l1, l2, l3) of the line through X along e: X~ x (e, 0)."""
    return (-e[..., 1], e[..., 0], X[..., 0] * e[..., 1] - X[..., 1] * e[..., 0])


def _in_double_cone(ell: Vec3, X: Array, n: Array, theta: float, rtol: float) -> NDArray[np.bool_]:  # fmt: skip
    # ell = alpha u + beta v with u, v the edge lines; inside (either sign) iff alpha beta >= 0,
    # i.e. det[ell, v, X~] det[u, ell, X~] >= 0.
    e_minus, e_plus = cone_edges(n, theta)
    u, v = _lines_through(X, e_minus), _lines_through(X, e_plus)
    Xh = (X[..., 0], X[..., 1], np.ones(X.shape[:-1]))
    da, db = _det3(ell, v, Xh), _det3(u, ell, Xh)
    scale = rtol * _norm3(ell) * _norm3(Xh)
    # Touching counts: a determinant within the tolerance is taken as 0.
    da = np.where(np.abs(da) <= scale * _norm3(v), 0.0, da)
    db = np.where(np.abs(db) <= scale * _norm3(u), 0.0, db)
    return da * db >= 0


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
    are reported as NaN.

    Examples
    --------
    >>> r = dual_projective([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(20))
    >>> r.verdict.tolist(), r.point.round(12).tolist()
    ([True], [[0.0, 0.2]])
    """
    theta, base_height, P, nP, status = _placed(
        p_base, n_base, p_other, n_other, theta, base_height, corner_base, corner_other
    )
    m = len(P)
    R = np.broadcast_to(np.array([0.0, base_height]), (m, 2))
    nR = np.broadcast_to(np.array([1.0, 0.0]), (m, 2))
    one = np.ones(m)
    ell = _cross3((R[:, 0], R[:, 1], one), (P[:, 0], P[:, 1], one))  # line RP
    hit = _in_double_cone(ell, R, nR, theta, rtol) & _in_double_cone(ell, P, nP, theta, rtol)
    with np.errstate(divide="ignore", invalid="ignore"):
        # a x + b y = 1  <=>  l1 x + l2 y + l3 = 0 with (a, b) = -(l1, l2) / l3.
        point = np.stack([-ell[0] / ell[2], -ell[1] / ell[2]], -1)
        b0 = np.full(m, 1.0 / base_height)
        base_seg = cone_segment(R, nR, theta)
        other_seg = cone_segment(P, nP, theta)
    point[~hit | ~np.all(np.isfinite(point), axis=1)] = np.nan
    other_seg[~np.isfinite(other_seg)] = np.nan
    return DualResult(
        verdict=hit,
        status=status,
        point=point,
        translation=np.zeros(m),
        b0=b0,
        base_segment=base_seg,
        other_segment=other_seg,
        paper_rule_insufficient=np.zeros(m, dtype=bool),
        method="dual_projective",
    )
