"""The steps both dual-space tests share (sections 2-3 of the paper), vectorised over pairs.

- Step 1, placement: :func:`place` puts the base point R at ``(0, y_R)`` with its inner
  normal along +x (section 3.3, steps 1-2);
- the origin constraint: :func:`origin_in_cone` (section 3.3, step 3; the translation that
  resolves it is :func:`dualgrasp.dual.construction.solve_translation`);
- Step 3, the dual map: :func:`line_to_point`, :func:`cone_edges` and :func:`cone_segment`
  map a friction cone to its dual segment (section 2.1, eqs. (1)-(2));
- the front of both tests per pair, ``_front1``: placement, the pair's status
  (:class:`PairStatus`) and the origin test, on contacts checked by the one input policy
  (:mod:`dualgrasp.geometry.checks`);
- the result type :class:`DualResult` and the per-thread scratch :class:`DualScratch`.

The literal test (the translation, then Fact 1) is :mod:`dualgrasp.dual.construction`, the
projective one :mod:`dualgrasp.dual.projective`; both run these one-pair kernels.

Examples
--------
>>> P, nP = place([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]])
>>> P.tolist(), nP.tolist()
([[2.0, 5.0]], [[-1.0, 0.0]])
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel
from dualgrasp.config import (
    COINCIDENT_RTOL,
    DEFAULT_BASE_HEIGHT,
    check_band,
    check_base_height,
    check_theta,
)
from dualgrasp.config import DUAL_ORIGIN_TRIGGER as ORIGIN_TRIGGER
from dualgrasp.geometry.checks import finite, unit_normals
from dualgrasp.geometry.pairs import coincident1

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
    without them); :class:`dualgrasp.closure.fused.MarginScratch` is the closed form's.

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
    # A NaN angle is refused, never read as an answer (a NaN theta had put every cone at
    # the origin "in"). Rows are not checked: a corner's row may hold NaN (its normal is
    # undefined), as in the dual tests, and gets False.
    theta, margin = check_theta(theta), check_band(margin, "margin")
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


def _trigger(theta: float) -> float:
    """The margin (radians) of :data:`ORIGIN_TRIGGER`, capped by the admissible arc's width."""
    return min(ORIGIN_TRIGGER, (math.pi - 2.0 * theta) / 8.0)


# --------------------------------------------------------------------------------------
# Checks, statuses and the origin test, per pair: the front both dual tests share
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
    # The guide's bound on y_R (docs/guide/safety.md), the same check as the CLI's: past it
    # every pair of contacts is coincident at y_R and the answer would be a silent degenerate.
    return check_theta(theta), check_base_height(base_height)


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
