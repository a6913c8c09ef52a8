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
bit for bit the same. :func:`dual_projective` and
:func:`dual_projective_verdicts` are the same test in homogeneous coordinates, which needs
no translation, on one kernel ``_projective1``.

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

from dualgrasp._jit import kernel, nan_min
from dualgrasp.config import COINCIDENT_RTOL, DEFAULT_BASE_HEIGHT, check_theta
from dualgrasp.config import DUAL_ORIGIN_TARGET as ORIGIN_TARGET
from dualgrasp.config import DUAL_ORIGIN_TRIGGER as ORIGIN_TRIGGER
from dualgrasp.errors import InputError
from dualgrasp.geometry.checks import finite, unit_normals
from dualgrasp.geometry.pairs import coincident1
from dualgrasp.geometry.segments import RTOL, intersect1, segments_intersect

__all__ = [
    "PairStatus",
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
]

Array = NDArray[np.float64]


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

    def coded(self) -> tuple[NDArray[np.int8], NDArray[np.int8], NDArray[np.bool_]]:
        """``(verdict, status, paper_rule_insufficient)`` as :func:`dual_verdicts` returns them:
        the verdict int8, 1 or 0, and -1 where the status is not OK."""
        verdict = np.where(self.decided, self.verdict, -1).astype(np.int8)
        return verdict, self.status, self.paper_rule_insufficient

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
    cols = [np.asarray(v, float) for v in (p_base, n_base, p_other, n_other)]
    shape = np.broadcast_shapes(*(v.shape for v in cols))
    pb, nb, po, no = (np.broadcast_to(v, shape).reshape(-1, 2, order="F") for v in cols)
    # Column-major: each coordinate is one contiguous run, so every later step reads and
    # writes whole columns at memory speed (a C-order (M, 2) column is strided).
    P, nP = _columns(shape), _columns(shape)
    Pf, nPf = P.reshape(-1, 2, order="F"), nP.reshape(-1, 2, order="F")
    _place_kernel(
        pb[:, 0], pb[:, 1], nb[:, 0], nb[:, 1], po[:, 0], po[:, 1], no[:, 0], no[:, 1],
        float(base_height), Pf[:, 0], Pf[:, 1], nPf[:, 0], nPf[:, 1],
    )  # fmt: skip
    return P, nP


def _columns(shape: tuple[int, ...]) -> Array:
    """An empty array of ``shape`` (..., 2) whose two coordinates are contiguous runs.

    The kernels see every array flattened in this (Fortran) order: ``reshape(-1, 2,
    order="F")`` of it is a view, and of the inputs gives the pairs in the same order.
    """
    return np.empty(shape, order="F")


class DualScratch:
    """Preallocated arrays of the fused dual tests, for slices of up to ``size`` pairs.

    One per thread: the cross-checker's slices reuse them, so the hot loop writes no fresh
    memory. A fresh temporary of a slice's size costs a page fault per 4 kB on first touch,
    about as much as the kernels' work on it (the literal test ran about 1.4 times faster
    without them); :class:`dualgrasp.closure.closed_form.MarginScratch` is the closed form's.

    Examples
    --------
    >>> s = DualScratch(8)
    >>> P, nP, status, need = s.front(3)
    >>> P.shape, P[:, 0].flags.c_contiguous, status.dtype.name
    ((3, 2), True, 'int8')
    """

    def __init__(self, size: int) -> None:
        self.size = int(size)
        self._f = np.empty((4, self.size))  # P (x, y), nP (x, y)
        self._b = np.empty((2, self.size), dtype=bool)  # need, insufficient
        self._s = np.empty((2, self.size), dtype=np.int8)  # status, verdict

    def _fit(self, m: int) -> None:
        if m > self.size:
            self.__init__(m)  # type: ignore[misc]

    def front(self, m: int) -> tuple[Array, Array, NDArray[np.int8], NDArray[np.bool_]]:
        """P, nP ((m, 2), each coordinate a contiguous run, as `_columns`), status, need."""
        self._fit(m)
        return self._f[0:2, :m].T, self._f[2:4, :m].T, self._s[0, :m], self._b[0, :m]

    def verdicts(self, m: int) -> tuple[NDArray[np.int8], NDArray[np.int8], NDArray[np.bool_]]:
        """verdict, status, insufficient: what :func:`dual_verdicts_at` returns."""
        self._fit(m)
        return self._s[1, :m], self._s[0, :m], self._b[1, :m]


@kernel
def _place_kernel(pbx, pby, c, s, pox, poy, nox, noy, y_r, px, py, nx, ny):
    for k in range(len(px)):
        px[k], py[k], nx[k], ny[k] = _place1(pbx[k], pby[k], c[k], s[k], pox[k], poy[k], nox[k], noy[k], y_r)  # fmt: skip


@kernel
def _place1(pbx, pby, c, s, pox, poy, nox, noy, y_r):
    # n_base = (c, s) = (cos, sin) of its angle. Rotation by -angle(n_base):
    # (x, y) -> (c x + s y, -s x + c y); then R to (0, y_R). + 0.0 turns -0.0 into 0.0.
    dx, dy = pox - pbx, poy - pby
    return (c * dx + s * dy) + 0.0, ((c * dy - s * dx) + y_r) + 0.0, (c * nox + s * noy) + 0.0, (c * noy - s * nox) + 0.0  # fmt: skip


# --------------------------------------------------------------------------------------
# Step 3: the dual map (section 2.1, eqs. (1)-(2))
# --------------------------------------------------------------------------------------


def cone_edges(n: ArrayLike, theta: float) -> tuple[Array, Array]:
    """Directions of a cone's edge lines: the normal rotated by -theta and +theta."""
    n = np.asarray(n, float)
    e_minus, e_plus = np.empty(n.shape, order="F"), np.empty(n.shape, order="F")
    nf = n.reshape(-1, 2, order="F")
    em, ep = e_minus.reshape(-1, 2, order="F"), e_plus.reshape(-1, 2, order="F")
    _edges_kernel(nf[:, 0], nf[:, 1], math.cos(theta), math.sin(theta), em[:, 0], em[:, 1], ep[:, 0], ep[:, 1])  # fmt: skip
    return e_minus, e_plus


@kernel
def _edges_kernel(nx, ny, c, s, mx, my, px, py):
    for k in range(len(nx)):
        mx[k], my[k], px[k], py[k] = _edges1(nx[k], ny[k], c, s)


@kernel
def _edges1(nx, ny, c, s):
    # c n -/+ s t with t = rot90(n) = (-n_y, n_x): the -theta edge, then the +theta edge.
    cx, cy, sx, sy = c * nx, c * ny, s * nx, s * ny
    return cx + sy, cy - sx, cx - sy, cy + sx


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
    shape = np.broadcast_shapes(X.shape, e.shape)
    Xf, ef = (np.broadcast_to(v, shape).reshape(-1, 2, order="F") for v in (X, e))
    out = _columns(shape)
    of = out.reshape(-1, 2, order="F")
    _image_kernel(Xf[:, 0], Xf[:, 1], ef[:, 0], ef[:, 1], of[:, 0], of[:, 1])
    return out


@kernel
def _image_kernel(x, y, ex, ey, a, b):
    for k in range(len(x)):
        a[k], b[k] = _image1(x[k], y[k], ex[k], ey[k])


@kernel
def _image1(x, y, ex, ey):
    mx, my = -ey, ex  # m = rot90(e), the line's normal
    inv = 1.0 / (mx * x + my * y)  # eq. (2): (a, b) = m / (m . X); inf at the origin
    return mx * inv + 0.0, my * inv + 0.0  # -0.0 to 0.0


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
# Step 2: the origin constraint and the translation (section 3.3, step 3; docs/method.md#dual-map)
# --------------------------------------------------------------------------------------


def _wrap_half(x: Array) -> Array:
    """Wrap line angles to (-pi/2, pi/2]."""
    x = np.asarray(x, float)
    out = np.empty(x.shape)
    _wrap_kernel(x.reshape(-1), out.reshape(-1))
    return out


@kernel
def _wrap_kernel(x, out):
    for k in range(len(x)):
        out[k] = _wrap1(x[k])


@kernel
def _wrap1(x):
    # A line angle, wrapped to (-pi/2, pi/2].
    return x - math.pi * np.ceil((x - 0.5 * math.pi) / math.pi)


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
    shape = np.broadcast_shapes(Q.shape, n.shape)
    Qf, nf = (np.broadcast_to(v, shape).reshape(-1, 2, order="F") for v in (Q, n))
    out = np.empty(shape[:-1], dtype=bool, order="F")
    _in_cone_kernel(Qf[:, 0], Qf[:, 1], nf[:, 0], nf[:, 1], _cos2(theta + margin), out.reshape(-1, order="F"))  # fmt: skip
    return out


def _cos2(angle: float) -> float:
    c = math.cos(min(angle, math.pi / 2))
    return c * c


@kernel
def _in_cone_kernel(qx, qy, nx, ny, cc, out):
    for k in range(len(qx)):
        out[k] = _in_cone1(qx[k], qy[k], nx[k], ny[k], cc)


@kernel
def _in_cone1(qx, qy, nx, ny, cc):
    # |angle(OQ, normal line)| <= theta + margin  <=>  (Q . n)^2 >= cos^2(theta + margin) |Q|^2
    qn = qx * nx + qy * ny
    qq = qx * qx + qy * qy
    return (qn * qn >= cc * qq) or qq == 0.0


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


def _trigger(theta: float) -> float:
    """The margin (radians) of :data:`ORIGIN_TRIGGER`, capped by the admissible arc's width."""
    return min(ORIGIN_TRIGGER, (math.pi - 2.0 * theta) / 8.0)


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
# The whole test, per pair: checks and statuses, then steps 3 and 4 (section 3.2, Fact 1)
# --------------------------------------------------------------------------------------


def _corner_flags(corner1: Any, corner2: Any, m: int) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:  # fmt: skip
    """Both contacts' corner flags as (m,) views (all False where None)."""
    c1, c2 = (np.broadcast_to(np.asarray(False if c is None else c, dtype=bool), (m,)) for c in (corner1, corner2))  # fmt: skip
    return c1, c2


_OK, _ORIGIN, _CORNER, _DEGENERATE = (int(PairStatus[n]) for n in ("OK", "ORIGIN_UNRESOLVED", "CORNER", "DEGENERATE"))  # fmt: skip


@kernel
def _status1(corner1, corner2, all_degenerate, coincident_):
    # A corner first (its normal is undefined), then theta = 0 or coincident contacts.
    if corner1 or corner2:
        return _CORNER
    return _DEGENERATE if (all_degenerate or coincident_) else _OK


def _checked(theta: float, base_height: float) -> tuple[float, float]:
    theta = check_theta(theta)
    base_height = float(base_height)
    if not math.isfinite(base_height) or base_height == 0.0:
        raise InputError(f"base height y_R must be a non-zero finite number, got {base_height!r}")
    return theta, base_height


def _front(
    p_base: ArrayLike, n_base: ArrayLike, p_other: ArrayLike, n_other: ArrayLike,
    theta: float, base_height: float, corner_base: Any, corner_other: Any,
) -> tuple[float, float, Array, Array, NDArray[np.int8], NDArray[np.bool_]]:  # fmt: skip
    """Checked inputs, then `_front_at` on the pairs laid out as contacts: base contact k at
    row k, other contact at row M + k."""
    theta, y_r = _checked(theta, base_height)
    contacts, corner, i, j = _as_contacts(p_base, n_base, p_other, n_other, corner_base, corner_other)  # fmt: skip
    return theta, y_r, *_front_at(contacts, corner, i, j, theta, y_r)


def _as_contacts(
    p_base: ArrayLike, n_base: ArrayLike, p_other: ArrayLike, n_other: ArrayLike,
    corner_base: Any, corner_other: Any,
) -> tuple[tuple[Array, Array, Array, Array], NDArray[np.bool_], NDArray[np.intp], NDArray[np.intp]]:  # fmt: skip
    """The pairs laid out as contacts, as :func:`dual_verdicts_at` reads them: base contact k
    at row k, other contact at row M + k; checked as every entry point checks contacts
    (:mod:`dualgrasp.geometry.checks`: finite, unit normals)."""
    cols = [np.asarray(v, float) for v in (p_base, n_base, p_other, n_other)]
    shape = np.broadcast_shapes(*(v.shape for v in cols))
    pb, nb, po, no = (np.broadcast_to(v, shape).reshape(-1, 2) for v in cols)
    m = len(pb)
    c1, c2 = _corner_flags(corner_base, corner_other, m)
    # A contact on a corner has no normal (its status is `corner`): only the others' are read.
    finite("p_base", pb)
    finite("p_other", po)
    unit_normals("n_base", nb, where=~c1)
    unit_normals("n_other", no, where=~c2)
    x, y, u, v = (np.concatenate([a[:, q], b[:, q]]) for a, b in ((pb, po), (nb, no)) for q in (0, 1))  # fmt: skip
    k = np.arange(m)
    return (x, y, u, v), np.concatenate([c1, c2]), k, k + m


def _front_at(
    contacts: tuple[Array, Array, Array, Array], corner: NDArray[np.bool_],
    i: NDArray[np.intp], j: NDArray[np.intp], theta: float, y_r: float,
    scratch: DualScratch | None = None,
) -> tuple[Array, Array, NDArray[np.int8], NDArray[np.bool_]]:  # fmt: skip
    """`_front_kernel` on pairs ``(i, j)`` of contacts given as columns ``(x, y, nx, ny)``
    (contiguous) and their corner flags: P, nP (column-major), statuses, origin flags (in
    ``scratch`` when given). The contacts are read where they lie, not gathered into per-pair
    arrays first (a gather cost as much as the kernel)."""
    m = len(i)
    P, nP, status, need = (scratch or DualScratch(m)).front(m)
    x, y, u, v = contacts
    _front_kernel(
        x, y, u, v, corner, i, j, y_r,
        theta == 0.0, _cos2(theta + _trigger(theta)), COINCIDENT_RTOL,
        P[:, 0], P[:, 1], nP[:, 0], nP[:, 1], status, need,
    )  # fmt: skip
    return P, nP, status, need


@kernel(inline=True)
def _front1(cx, cy, cnx, cny, corner, a, b, y_r, all_degenerate, cc, crtol):
    # Step 1 and step 2's test for the pair (base contact a, other b): `place`, the status
    # (a corner, theta = 0, or P at R = (0, y_R): coincident contacts) and `origin_in_cone`
    # with the trigger's margin. Returns P, nP, the status and whether P needs translating.
    x, y, u, v = _place1(cx[a], cy[a], cnx[a], cny[a], cx[b], cy[b], cnx[b], cny[b], y_r)
    st = _status1(corner[a], corner[b], all_degenerate, coincident1(0.0, y_r, x, y, 0.0, False, crtol))  # fmt: skip
    return x, y, u, v, st, _in_cone1(x, y, u, v, cc)


@kernel
def _front_kernel(cx, cy, cnx, cny, corner, i, j, y_r, all_degenerate, cc, crtol, px, py, nx, ny, status, need):  # fmt: skip
    # `dual_test`: `_front1` per pair (base contact i[k], other j[k]), everything kept.
    for k in range(len(px)):
        px[k], py[k], nx[k], ny[k], status[k], need[k] = _front1(cx, cy, cnx, cny, corner, i[k], j[k], y_r, all_degenerate, cc, crtol)  # fmt: skip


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
