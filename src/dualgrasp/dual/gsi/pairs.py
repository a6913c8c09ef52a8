"""The GSI of contact pairs: the half-angle, the standardisation (Proposition 1) and eqs. (5)-(7).

Part of :mod:`dualgrasp.dual.gsi` (its docstring gives the pipeline).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp import closure
from dualgrasp.config import (
    DEFAULT_BASE_HEIGHT,
    check_base_height,
    check_half_angle_deg,
    check_theta,
)
from dualgrasp.config import GSI_ANGLE_TOL as ANGLE_TOL
from dualgrasp.dual import construction as dual
from dualgrasp.dual import steps
from dualgrasp.errors import InputError
from dualgrasp.friction import Friction
from dualgrasp.geometry import pairs

log = logging.getLogger("dualgrasp.dual.gsi")

Array = NDArray[np.float64]


# --------------------------------------------------------------------------------------
# Angles
# --------------------------------------------------------------------------------------


def half_angle_from(half_angle_deg: float | None = None, mu: float | None = None) -> float:
    """The cone half-angle in degrees from ``half_angle_deg`` or ``mu`` (exactly one).

    Examples
    --------
    >>> half_angle_from(30.0), round(half_angle_from(mu=1.0), 12)
    (30.0, 45.0)
    >>> half_angle_from(95.0)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: cone half-angle must be in [0, 90) degrees, got 95.0
    """
    if (half_angle_deg is None) == (mu is None):
        raise InputError("give exactly one of the cone half-angle (degrees) and mu")
    if mu is not None:
        return Friction.from_mu(mu).deg
    return check_half_angle_deg(half_angle_deg, "cone half-angle")


def _check_base_height(base_height: ArrayLike) -> Array:
    y = np.asarray(base_height, dtype=float)
    if not np.all(np.isfinite(y)) or np.any(y == 0.0):
        raise InputError(f"base height y_R must be a non-zero finite number, got {base_height!r}")
    if y.size:  # config's bounds (1 / y_R must not overflow or underflow): the extremes suffice
        check_base_height(float(np.min(np.abs(y))))
        check_base_height(float(np.max(np.abs(y))))
    return y


# --------------------------------------------------------------------------------------
# Proposition 1: standardisation
# --------------------------------------------------------------------------------------


def standard_u(b0: ArrayLike, phi: ArrayLike) -> Array:
    """Where the line through R at angle ``phi`` to R's normal meets ``b = b0``.

    Proposition 1 (docs/method.md#gsi): ``u = -b0 tan(phi)``. Its direction
    ``(cos phi, sin phi)`` gives the normal ``m = (-sin phi, cos phi)``, and with
    ``R = (0, 1/b0)`` the image ``m / (m . R)`` is ``(-b0 tan phi, b0)``.

    Examples
    --------
    >>> float(standard_u(0.2, 0.0)), round(float(standard_u(0.2, np.pi / 4)), 12)
    (0.0, -0.2)
    """
    return -np.asarray(b0, dtype=float) * np.tan(phi) + 0.0  # Proposition 1: u = -b0 tan(phi)


@dataclass(frozen=True, eq=False)
class Standardised:
    """Pairs in the standardised picture: everything on the line ``b = b0`` (arrays (M,)).

    Attributes
    ----------
    b0 : ndarray
        ``1 / y_R``, the b of R' and of its extension.
    psi : ndarray
        Angle of P's normal line to R's normal line, in (-pi/2, pi/2].
    phi_rp : ndarray
        Angle of the line RP to R's normal line, in (-pi/2, pi/2].
    alpha, delta : ndarray
        Ends of the standardised segment: the images of P's edge lines at ``psi - theta``
        and ``psi + theta`` (``u = -b0 tan(psi -/+ theta)``).
    p : ndarray
        The image of line RP, ``-b0 tan(phi_rp)``: where R' and P' meet if they do.
    wraps : bool ndarray
        ``|psi| + theta >= pi/2``: the standardised segment runs through infinity (it is
        the complement of [alpha, delta] on the line, not the interval).
    """

    b0: Array
    psi: Array
    phi_rp: Array
    alpha: Array
    delta: Array
    p: Array
    wraps: NDArray[np.bool_]


def standardise(
    p_base: ArrayLike,
    n_base: ArrayLike,
    p_other: ArrayLike,
    n_other: ArrayLike,
    theta: float,
    base_height: ArrayLike = DEFAULT_BASE_HEIGHT,
) -> Standardised:
    """Proposition 1 in closed form: P's cone moved parallel to itself through R.

    Parameters
    ----------
    p_base, n_base, p_other, n_other : array_like (M, 2)
        Positions and inward unit normals of the base point R and the homologous point P.
    theta : float
        Cone half-angle, radians.
    base_height : float or array_like (M,)
        y_R (the paper's 5). Every length below scales with ``b0 = 1 / y_R``.

    Examples
    --------
    >>> st = standardise([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(45))
    >>> st.alpha.round(12).tolist(), st.delta.round(12).tolist(), st.p.tolist()
    ([0.2], [-0.2], [0.0])
    """
    theta = check_theta(theta)
    y_r = _check_base_height(base_height)
    P, nP = dual.place(p_base, n_base, p_other, n_other, 0.0)
    b0 = np.broadcast_to(1.0 / y_r, P.shape[:-1])
    # In the placed frame R is at the origin here (y_R is only the scale b0), R's normal +x.
    psi = steps._line_angle(nP)
    phi_rp = steps._line_angle(P)
    with np.errstate(over="ignore", invalid="ignore"):
        alpha = standard_u(b0, psi - theta)
        delta = standard_u(b0, psi + theta)
        p = standard_u(b0, phi_rp)
    wraps = np.abs(psi) + theta >= math.pi / 2
    return Standardised(b0 + 0.0, psi, phi_rp, alpha, delta, p, wraps)


@dataclass(frozen=True, eq=False)
class TracedStandardisation:
    """Proposition 1 as Fig. 5(b) draws it (arrays over M pairs).

    Attributes
    ----------
    translation : (M,)
        The y-translation of the object (:func:`dual.solve_translation`), NaN if none.
    b0 : (M,)
        ``1 / (y_R + t)``: the b of R' after translation.
    segment_a, segment_p, segment_b : (M, 2, 2)
        Dual segments A', P', B' of the cones at A, P, B (A, B on P's tangent line, same
        normal), ends ordered as in :func:`dual.cone_segment` (edge at -theta, +theta).
    alpha, delta : (M,)
        Where the trace lines through corresponding ends of A' and B' (which pass through
        P''s end and through the dual origin) cross the extension of R'.
    """

    translation: Array
    b0: Array
    segment_a: Array
    segment_p: Array
    segment_b: Array
    alpha: Array
    delta: Array


def standardise_traced(
    p_base: ArrayLike,
    n_base: ArrayLike,
    p_other: ArrayLike,
    n_other: ArrayLike,
    theta: float,
    base_height: float = DEFAULT_BASE_HEIGHT,
    *,
    strict: bool = False,
) -> TracedStandardisation:
    """Proposition 1 the paper's way: trace lines through A', P', B' crossed with b = b0.

    The object is placed and translated as in :func:`dual.dual_test`; the segments come
    from :func:`dual.cone_segment`. This is the check of :func:`standardise`, not the
    fast path: in the frame with ``y_R + t`` they agree (to rounding, away from wrapping).

    Examples
    --------
    >>> tr = standardise_traced([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]],
    ...                         np.radians(45))
    >>> tr.alpha.round(12).tolist(), tr.delta.round(12).tolist()
    ([0.2], [-0.2])
    """
    theta = check_theta(theta)
    base_height = float(_check_base_height(base_height))
    P, nP = dual.place(p_base, n_base, p_other, n_other, base_height)
    P, nP = P.reshape(-1, 2), nP.reshape(-1, 2)
    t, unresolved, _ = dual.solve_translation(P, nP, theta, base_height, strict=strict)
    t = np.where(unresolved, np.nan, t)
    Q = P + np.stack([np.zeros_like(t), t], -1)
    b0 = 1.0 / (base_height + t)
    tangent = np.stack([-nP[:, 1], nP[:, 0]], -1)
    # A and B must keep their edge lines off the origin like P's: an edge line moved by h
    # along the tangent shifts its distance from the origin by at most h.
    e_minus, e_plus = dual.cone_edges(nP, theta)

    def dist(e: Array) -> Array:  # distance of the line through Q along unit e from 0
        return np.abs(e[:, 0] * Q[:, 1] - e[:, 1] * Q[:, 0])

    clear = np.minimum(dist(e_minus), dist(e_plus))
    h = 0.5 * clear
    A, B = Q - h[:, None] * tangent, Q + h[:, None] * tangent
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        seg_a = dual.cone_segment(A, nP, theta)
        seg_p = dual.cone_segment(Q, nP, theta)
        seg_b = dual.cone_segment(B, nP, theta)
        ends = []
        for k in (0, 1):
            X, Y = seg_a[:, k], seg_b[:, k]
            lam = (b0 - X[:, 1]) / (Y[:, 1] - X[:, 1])
            ends.append(X[:, 0] + lam * (Y[:, 0] - X[:, 0]))
    return TracedStandardisation(t, b0, seg_a, seg_p, seg_b, ends[0], ends[1])


# --------------------------------------------------------------------------------------
# Proposition 2: the GSI, eqs. (5)-(7)
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GsiPairs:
    """The GSI of M pairs and the lengths of eqs. (5)-(7) (arrays (M,)).

    Attributes
    ----------
    gsi : ndarray
        Eq. (5); 0 where not graspable, where wrapped, and for theta = 0. In [0, tan theta].
    graspable : bool ndarray
        Fact 1: R' and P' intersect (touching counts), the verdict of :func:`dual.dual_test`.
        False for coincident contacts (no line RP).
    wrapped : bool ndarray
        Graspable with the standardised segment through infinity: "graspable, GSI
        degenerate" (never "ungraspable").
    margin : ndarray
        Angular margin of Fact 1 (radians, :func:`closure.sign_blind_margin`).
    L0, L1, L2, Lp1, Lp2 : ndarray
        Eqs. (6)-(7) in units of the dual plane at ``b0`` (L2 is inf where wrapped).
    standardised : Standardised
    """

    gsi: Array
    graspable: NDArray[np.bool_]
    wrapped: NDArray[np.bool_]
    margin: Array
    L0: Array
    L1: Array
    L2: Array
    Lp1: Array
    Lp2: Array
    standardised: Standardised

    def __len__(self) -> int:
        return len(self.gsi)

    def to_dict(self) -> dict[str, Any]:
        """Plain lists for JSON (inf lengths stay inf; emit_json writes null)."""
        keys = ("gsi", "graspable", "wrapped", "margin", "L0", "L1", "L2", "Lp1", "Lp2")
        return {k: np.asarray(getattr(self, k)).tolist() for k in keys}


def gsi_pairs(
    p_base: ArrayLike,
    n_base: ArrayLike,
    p_other: ArrayLike,
    n_other: ArrayLike,
    theta: float,
    base_height: ArrayLike = DEFAULT_BASE_HEIGHT,
) -> GsiPairs:
    """The GSI of each pair (R = base, P = other), eqs. (5)-(7), vectorised.

    Parameters
    ----------
    p_base, n_base, p_other, n_other : array_like (M, 2)
        Positions and inward unit normals (broadcast against each other).
    theta : float
        Cone half-angle, radians, in [0, pi/2).
    base_height : float or array_like
        y_R; the GSI does not depend on it (every length scales with b0).

    Returns
    -------
    GsiPairs

    Notes
    -----
    Like Fact 1, the GSI is sign-blind (docs/method.md#fact-1): on a non-convex shape it also
    scores pairs where one finger would have to pull, and spreading pairs in a notch.

    Examples
    --------
    The edge case B of Fig. 2 (touching: graspable, GSI 0), and a wrapped pair (theta = 45,
    P's normal line at 60 degrees to R's, line RP at 30: graspable, GSI degenerate):

    >>> th = np.radians(20)
    >>> b = gsi_pairs([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0 + 2 * np.tan(th)]], [[-1.0, 0.0]], th)
    >>> bool(b.graspable[0]), abs(float(b.gsi[0])) < 1e-12
    (True, True)
    >>> w, P = np.radians(60.0), [[2.0, 2.0 * np.tan(np.radians(30.0))]]
    >>> r = gsi_pairs([[0.0, 0.0]], [[1.0, 0.0]], P, [[-np.cos(w), -np.sin(w)]], np.radians(45))
    >>> bool(r.graspable[0]), bool(r.wrapped[0]), float(r.gsi[0])
    (True, True, 0.0)
    """
    theta = check_theta(theta)
    pb, nb = np.asarray(p_base, float), np.asarray(n_base, float)
    po, no = np.asarray(p_other, float), np.asarray(n_other, float)
    shape = np.broadcast_shapes(pb.shape, nb.shape, po.shape, no.shape)
    # Read-only views (np.broadcast_arrays' would warn when a kernel reads their flags).
    pb, nb, po, no = (np.broadcast_to(v, shape) for v in (pb, nb, po, no))
    st = standardise(pb, nb, po, no, theta, base_height)
    # Fact 1 by the predicate the literal and projective dual tests equal (docs/method.md#fact-1):
    # the intersection of R' and P' is the image (p, b0) of line RP, which lies in R's cone
    # iff p is on R' and in P's cone iff p is on the standardised P'.
    margin = closure.sign_blind_margin(pb, nb, po, no, theta)
    coincident = pairs.coincident(pb.reshape(-1, 2), po.reshape(-1, 2)).reshape(pb.shape[:-1])
    graspable = (margin >= -ANGLE_TOL) & ~coincident
    wrapped = graspable & st.wraps

    b0 = np.abs(st.b0)
    tan_t = math.tan(theta)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        L1 = 2.0 * b0 * tan_t  # eq. (6): L1 = 2 b0 tan(theta), the length of R'
        lo1, hi1 = -0.5 * L1, 0.5 * L1  # R' is symmetric about the b-axis (section 3.2)
        # The sign of b0 (y_R < 0) mirrors the line; lengths are taken in |b0| units.
        sgn = np.sign(st.b0)
        u_a, u_d, p = sgn * st.alpha, sgn * st.delta, sgn * st.p
        lo2, hi2 = np.minimum(u_a, u_d), np.maximum(u_a, u_d)
        # eq. (6): L2 = b0 |tan(psi + theta) - tan(psi - theta)|, the standardised P'
        L2 = np.where(st.wraps, np.inf, hi2 - lo2)
        L0 = np.maximum(0.0, np.minimum(hi1, hi2) - np.maximum(lo1, lo2))  # eq. (6): overlap
        Lp1 = np.minimum(p - lo1, hi1 - p)  # eq. (6): p to the nearer end of L1
        Lp2 = np.minimum(p - lo2, hi2 - p)  # eq. (7): Lp2, or L2 - Lp2 when Lp2 > L2 / 2
        # eq. (5): GSI = (L0 / (2 b0)) (Lp1 / (L1 / 2)) (Lp2 / (L2 / 2))
        gsi = (L0 / (2.0 * b0)) * (Lp1 / (0.5 * L1)) * (Lp2 / (0.5 * L2))
    # Rounding can put a touching p a hair outside; theta = 0 makes every length 0.
    scored = graspable & ~st.wraps & (theta > 0.0)
    gsi = np.where(scored, np.clip(np.nan_to_num(gsi, nan=0.0), 0.0, tan_t), 0.0)
    return GsiPairs(
        gsi=gsi,
        graspable=graspable,
        wrapped=wrapped,
        margin=margin,
        L0=L0,
        L1=np.broadcast_to(L1, gsi.shape) + 0.0,
        L2=L2,
        Lp1=Lp1,
        Lp2=Lp2,
        standardised=st,
    )
