"""The Grasp Stability Index (section 4: Propositions 1-2, eqs. (5)-(7)) and its curves.

The pipeline, each step testable alone:

1. :func:`standardise` (Proposition 1, closed form): every line of P's friction cone is
   moved parallel to itself through R, so a line at angle phi to R's normal lands on the
   extension of R' (the line ``b = b0``) at ``u = -b0 tan(phi)``;
   :func:`standardise_traced` does the same the way Fig. 5(b) draws it (trace lines through
   the dual images of two points A, B on P's tangent line), as a check of the closed form;
2. :func:`gsi_pairs` scores pairs with eqs. (5)-(7), vectorised; graspability is Fact 1,
   decided by the same predicate as :mod:`dualgrasp.dual.construction` (:func:`closure.sign_blind_margin`,
   which the literal and projective dual tests equal);
3. :func:`gsi_curve` fixes the base point R and follows the contour CCW: sections, jumps at
   corners and the Optimal Grasp Point (OGP) refined on the continuous contour;
4. :func:`gsi_map` scores all ordered pairs of N sampled contacts.

Angles of the pair-level functions are radians (``theta``, as in :mod:`dualgrasp.dual.construction`);
the shape-level functions take the half-angle in degrees (``half_angle_deg``) or ``mu``.

Examples
--------
Fig. 2's C, straight across a parallel side: the GSI is tan(theta).

>>> import numpy as np
>>> r = gsi_pairs([[0.0, 5.0]], [[1.0, 0.0]], [[2.0, 5.0]], [[-1.0, 0.0]], np.radians(20))
>>> round(float(r.gsi[0]), 4), bool(r.graspable[0]), bool(r.wrapped[0])
(0.364, True, False)
>>> from dualgrasp.geometry.shapes import builtin
>>> c = gsi_curve(builtin("paper-quadrangle"), 30.0)
>>> round(c.optimal_s, 2), round(c.optimal_gsi, 4)
(7.62, 0.1354)
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp import closure
from dualgrasp._slices import run_sliced
from dualgrasp.config import (
    DEFAULT_BASE_HEIGHT,
    DEFAULT_SLICE,
    MAX_WORK_BYTES,
    check_base_height,
    check_half_angle_deg,
    check_theta,
    check_work,
    format_bytes,
)
from dualgrasp.config import GSI_ANGLE_TOL as ANGLE_TOL
from dualgrasp.config import GSI_CORNER_SIDE as CORNER_SIDE
from dualgrasp.config import GSI_JUMP_TOL as JUMP_TOL
from dualgrasp.config import GSI_SNAP as SNAP
from dualgrasp.config import GSI_ZOOM_XATOL as ZOOM_XATOL
from dualgrasp.dual import construction as dual
from dualgrasp.dual import steps
from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts, pairs
from dualgrasp.geometry.shapes import Shape

__all__ = [
    "Standardised",
    "TracedStandardisation",
    "GsiPairs",
    "Discontinuity",
    "GsiCurve",
    "GsiMap",
    "standard_u",
    "standardise",
    "standardise_traced",
    "gsi_pairs",
    "gsi_curve",
    "gsi_map",
    "half_angle_from",
    "default_base",
    "check_curve_samples",
    "check_map_samples",
    "DEFAULT_CURVE_SAMPLES",
    "DEFAULT_MAP_SAMPLES",
]

log = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: Samples of a curve by default. The sections and the OGP are refined on the continuous
#: contour, so this only has to resolve features (a section narrower than a step can hide).
DEFAULT_CURVE_SAMPLES = 2000
#: Contacts of an all-pairs map by default (N (N - 1) ordered pairs).
DEFAULT_MAP_SAMPLES = 400
#: Pairs scored at once by :func:`gsi_map` (one slice per thread): bounds the temporaries
#: (~40 arrays of this many float64) whatever N is, and keeps them in cache.
MAP_CHUNK = DEFAULT_SLICE
#: The N x N map (float64 GSI + bool) takes 9 N^2 bytes; N is capped so that it fits in
#: config.MAX_WORK_BYTES (7,723 samples: 512 MB).
MAP_BYTES_PER_PAIR = 9.0
MAP_MAX_SAMPLES = int(math.isqrt(int(MAX_WORK_BYTES / MAP_BYTES_PER_PAIR)))
#: Bytes per sample of a GSI curve, measured peak (~470 B: the samples' contacts and the
#: ~40 temporaries of gsi_pairs), with a margin: bounds ``samples`` before allocating.
CURVE_BYTES_PER_SAMPLE = 600.0
_BISECTIONS = 48  # halvings of a sample step: 2^-48 of it is below the snap tolerance
#: Points per round of the optimum's bracket search (:func:`_zoom_maximum`): the bracket
#: shrinks 8 times a round.
ZOOM_POINTS = 17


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
        mu = float(mu)
        if not (math.isfinite(mu) and mu >= 0.0):
            raise InputError(f"mu must be a finite number >= 0, got {mu!r}")
        return math.degrees(math.atan(mu))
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


# --------------------------------------------------------------------------------------
# One base point: the GSI curve
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Discontinuity:
    """A corner where the GSI jumps: its CCW distance from R and the one-sided values."""

    s: float
    before: float
    after: float

    def to_dict(self) -> dict[str, float]:
        """``{"s", "before", "after"}`` as plain floats."""
        return {"s": float(self.s), "before": float(self.before), "after": float(self.after)}


@dataclass(frozen=True, eq=False)
class GsiCurve:
    """The GSI along the contour from a fixed base point R (distances CCW from R).

    Attributes
    ----------
    shape : str
        The shape's name.
    perimeter : float
    half_angle_deg : float
    base : float
        R's arc length from the shape's ``s = 0``.
    base_point, base_normal : tuple of float
        R and its inward unit normal, in the shape's frame.
    s : ndarray (K,)
        Sampled CCW distances from R, in (0, perimeter).
    gsi : ndarray (K,)
    graspable, wrapped : bool ndarray (K,)
        Fact 1; and "graspable, GSI degenerate" (see :class:`GsiPairs`).
    corners : ndarray
        Corners as CCW distances from R, sorted.
    graspable_sections, gsi_sections : tuple of (start, end)
        Maximal intervals where the contour is graspable, and where GSI > 0; ends refined
        by bisection on the continuous contour (a section end at a corner is the corner).
    discontinuities : tuple of Discontinuity
        Corners where the GSI jumps.
    optimal_s, optimal_gsi : float
        The Optimal Grasp Point (largest GSI, refined by bounded scalar optimisation on
        each smooth piece) and its GSI; NaN and 0 when no point has GSI > 0.
    """

    shape: str
    perimeter: float
    half_angle_deg: float
    base: float
    base_point: tuple[float, float]
    base_normal: tuple[float, float]
    s: Array
    gsi: Array
    graspable: NDArray[np.bool_]
    wrapped: NDArray[np.bool_]
    corners: Array
    graspable_sections: tuple[tuple[float, float], ...]
    gsi_sections: tuple[tuple[float, float], ...]
    discontinuities: tuple[Discontinuity, ...]
    optimal_s: float
    optimal_gsi: float

    def __repr__(self) -> str:
        from dualgrasp.notebook import curve_repr

        return curve_repr(self)

    def _repr_html_(self) -> str:
        """Jupyter: a summary table and the curve (:mod:`dualgrasp.notebook`)."""
        from dualgrasp.notebook import curve_html

        return curve_html(self)

    @property
    def mu(self) -> float:
        """Friction coefficient tan(theta)."""
        return math.tan(math.radians(self.half_angle_deg))

    @property
    def optimal(self) -> dict[str, float | None]:
        """The OGP as ``{"s", "gsi", "limit_at_corner"}`` (s is None when there is none).

        ``limit_at_corner`` is the corner (CCW distance from R) when the largest GSI is the
        one-sided limit at a corner: approached, not attained (the normal is undefined at the
        corner itself); None otherwise.
        """
        s = None if not math.isfinite(self.optimal_s) else float(self.optimal_s)
        return {"s": s, "gsi": float(self.optimal_gsi), "limit_at_corner": self.optimal_corner}

    @property
    def optimal_corner(self) -> float | None:
        """The corner whose one-sided limit the OGP is (``optimal_s`` within
        ``SNAP * perimeter`` of it, where :func:`_refine_optimum` approaches a corner), or None."""
        if not math.isfinite(self.optimal_s) or not len(self.corners):
            return None
        per = self.perimeter
        d = np.abs(np.mod(self.corners - self.optimal_s + per / 2, per) - per / 2)
        k = int(np.argmin(d))
        return float(self.corners[k]) if d[k] <= SNAP * per else None

    def degenerate_sections(self) -> list[bool]:
        """For each graspable section: True when its GSI is 0 throughout (wrapped)."""
        return [
            not any(a < e and s < b for a, b in self.gsi_sections)
            for s, e in self.graspable_sections
        ]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the keys of ``dualgrasp gsi --json`` for one angle."""
        return {
            "half_angle_deg": float(self.half_angle_deg),
            "mu": self.mu,
            "optimal": self.optimal,
            "graspable_sections": [[float(a), float(b)] for a, b in self.graspable_sections],
            "degenerate_sections": self.degenerate_sections(),
            "gsi_sections": [[float(a), float(b)] for a, b in self.gsi_sections],
            "discontinuities": [d.to_dict() for d in self.discontinuities],
            "corners": self.corners.tolist(),
            "curve": {
                "s": self.s.tolist(),
                "gsi": self.gsi.tolist(),
                "graspable": self.graspable.tolist(),
                "wrapped": self.wrapped.tolist(),
            },
        }

    def to_frame(self) -> Any:
        """The sampled curve as a pandas DataFrame (``s``, ``gsi``, ``graspable``, ``wrapped``)."""
        try:
            import pandas as pd
        except ImportError:
            raise InputError("to_frame needs pandas: pip install 'dualgrasp[pandas]'") from None
        return pd.DataFrame(
            {"s": self.s, "gsi": self.gsi, "graspable": self.graspable, "wrapped": self.wrapped}
        )

    def plot(self, ax: Any = None) -> Any:
        """Draw the curve like Fig. 8: GSI against CCW distance; returns the Axes."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots()
        (line,) = ax.plot(self.s, self.gsi, lw=1.2, label=f"θ = {self.half_angle_deg:g}°")
        for (a, b), degenerate in zip(
            self.graspable_sections, self.degenerate_sections(), strict=True
        ):
            ax.axvspan(a, b, color=line.get_color(), alpha=0.06 if degenerate else 0.12, lw=0)
        for c in self.corners:
            ax.axvline(c, color="0.6", lw=0.6, ls=":")
        if math.isfinite(self.optimal_s):
            ax.plot([self.optimal_s], [self.optimal_gsi], "o", color=line.get_color(), ms=4)
            ax.annotate(
                f"OGP {self.optimal_s:.2f}: {self.optimal_gsi:.4f}",
                (self.optimal_s, self.optimal_gsi),
                textcoords="offset points",
                xytext=(4, 4),
                fontsize=8,
            )
        ax.set_xlim(0.0, self.perimeter)
        ax.set_xlabel("CCW distance from the base point")
        ax.set_ylabel("GSI")
        return ax


class _Evaluator:
    """The GSI at CCW distances from a fixed R, on the continuous contour."""

    def __init__(self, shape: Shape, base: float, theta: float, base_height: float) -> None:
        self.shape, self.base, self.theta, self.base_height = shape, base, theta, base_height
        p, n, _ = shape.evaluate(np.array([base]))
        self.p_base, self.n_base = p, n
        self.calls = 0

    def __call__(self, s: ArrayLike) -> GsiPairs:
        self.calls += 1
        p, n, _ = self.shape.evaluate(self.base + np.atleast_1d(np.asarray(s, float)))
        return gsi_pairs(self.p_base, self.n_base, p, n, self.theta, self.base_height)


def _bisect_transitions(
    state: Callable[[Array], NDArray[np.bool_]], lo: Array, hi: Array, left: NDArray[np.bool_]
) -> Array:
    """Boolean bisection, vectorised: where ``state`` changes from ``left`` in [lo, hi]."""
    lo, hi = lo.astype(float).copy(), hi.astype(float).copy()
    for _ in range(_BISECTIONS):
        if lo.size == 0:
            break
        mid = 0.5 * (lo + hi)
        same = state(mid) == left
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    return 0.5 * (lo + hi)


def _sections(
    s: Array,
    flags: NDArray[np.bool_],
    state: Callable[[Array], NDArray[np.bool_]],
    corners: Array,
    perimeter: float,
) -> list[tuple[float, float]]:
    """Maximal runs of ``flags`` with ends refined on the contour (R itself counts False)."""
    edge = CORNER_SIDE * perimeter
    grid = np.concatenate([[edge], s, [perimeter - edge]])
    f = np.concatenate([[False], flags, [False]])
    k = np.flatnonzero(f[1:] != f[:-1])  # a change between grid[k] and grid[k + 1]
    if k.size == 0:
        return []
    ends = _bisect_transitions(state, grid[k], grid[k + 1], f[k])
    if corners.size:
        # The nearest corner by binary search (sorted corners): linear memory, where an
        # ends x corners matrix took ~50 KB per vertex on a polygon of 10^5 vertices.
        c = _nearest(corners, ends)
        ends = np.where(np.abs(ends - c) <= SNAP * perimeter, c, ends)
    return [(float(a), float(b)) for a, b in zip(ends[0::2], ends[1::2], strict=True)]


def _nearest(corners: Array, x: Array) -> Array:
    """The element of the sorted ``corners`` nearest to each ``x`` (no wrap-around)."""
    k = np.clip(np.searchsorted(corners, x), 1, max(corners.size - 1, 1))
    lo, hi = corners[k - 1], corners[np.minimum(k, corners.size - 1)]
    return np.where(np.abs(x - lo) <= np.abs(hi - x), lo, hi)


def _pieces(corners: Array, perimeter: float) -> Array:
    """Smooth pieces (start, end) between corners, covering (0, perimeter)."""
    cuts = np.concatenate([[0.0], corners[(corners > 0) & (corners < perimeter)], [perimeter]])
    return np.stack([cuts[:-1], cuts[1:]], -1)


def _zoom_maximum(evaluate: _Evaluator, lo: float, hi: float, xatol: float) -> float:
    """Where the GSI is largest in [lo, hi], to ``xatol``: a vectorised bracket search.

    Each round evaluates :data:`ZOOM_POINTS` evenly spaced points in one call of the
    vectorised GSI and keeps the two intervals beside the best, shrinking the bracket
    ``(ZOOM_POINTS - 1) / 2`` times, so a maximum that is unique in the bracket (smooth or a
    kink) is kept. 11 calls reach 1e-12 of the perimeter from a sample step, where a scalar
    method (scipy's bounded Brent, used before) took about 40 sequential calls, plus 0.6 s to
    import scipy.optimize on a command that otherwise takes less.
    """
    a, b = lo, hi
    x, j = np.array([0.5 * (lo + hi)]), 0
    while True:
        x = np.linspace(a, b, ZOOM_POINTS)
        v = evaluate(x).gsi
        j = int(np.argmax(v))  # the first of equal values: the same point on every machine
        if b - a <= xatol:
            return float(x[j])
        a, b = float(x[max(j - 1, 0)]), float(x[min(j + 1, ZOOM_POINTS - 1)])


def _refine_optimum(
    evaluate: _Evaluator, s: Array, g: Array, corners: Array, perimeter: float
) -> tuple[float, float]:
    """The OGP: bounded scalar optimisation around the best samples of each smooth piece."""
    if not np.any(g > 0):
        return math.nan, 0.0
    edge = CORNER_SIDE * perimeter
    pieces = _pieces(corners, perimeter)
    piece = np.searchsorted(pieces[:, 1], s, side="left")
    best_s, best_g = float(s[np.argmax(g)]), float(np.max(g))
    # A sample that is not the best may still sit beside the true maximum: keep every local
    # maximum whose value plus the change to its neighbours reaches the best sample.
    gp = np.concatenate([[-np.inf], g, [-np.inf]])
    same_prev = np.concatenate([[False], piece[1:] == piece[:-1]])
    same_next = np.concatenate([piece[1:] == piece[:-1], [False]])
    prev = np.where(same_prev, gp[:-2], -np.inf)
    nxt = np.where(same_next, gp[2:], -np.inf)
    local = (g > 0) & (g >= prev) & (g >= nxt)
    slack = np.maximum(
        np.where(same_prev, np.abs(g - prev), 0), np.where(same_next, np.abs(g - nxt), 0)
    )
    cand = np.flatnonzero(local & (g + slack >= best_g))
    cand = cand[np.argsort(-g[cand])][:8]
    for k in cand:
        a_piece, b_piece = pieces[piece[k]]
        lo = s[k - 1] if k > 0 and same_prev[k] else a_piece + edge
        hi = s[k + 1] if k + 1 < len(s) and same_next[k] else b_piece - edge
        lo, hi = max(lo, a_piece + edge), min(hi, b_piece - edge)
        if not hi > lo:
            continue
        x_best = _zoom_maximum(evaluate, lo, hi, ZOOM_XATOL * perimeter)
        # A supremum at a corner is approached, not reached: check the bracket's ends too.
        xs = np.array([x_best, lo, hi])
        vals = evaluate(xs).gsi
        j = int(np.argmax(vals))
        if vals[j] > best_g:
            best_s, best_g = float(xs[j]), float(vals[j])
    return best_s, best_g


def check_curve_samples(samples: int) -> None:
    """Refuse a curve of ``samples`` points whose arrays would pass config.MAX_WORK_BYTES.

    Examples
    --------
    >>> check_curve_samples(10**9)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: --samples 1000000000: a GSI curve of 1000000000 samples would need about 558.8 GB of memory (cap 512 MB: at most 894784 samples)
    """
    check_work(samples, CURVE_BYTES_PER_SAMPLE, f"a GSI curve of {samples} samples")


def check_map_samples(samples: int) -> None:
    """Refuse an all-pairs map of ``samples`` contacts whose N x N matrix passes the cap.

    Examples
    --------
    >>> check_map_samples(10**5)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: --samples 100000: an all-pairs map of 100000 samples (an N x N matrix) would need about 83.82 GB of memory (cap 512 MB: at most 7723 samples)
    """
    if samples > MAP_MAX_SAMPLES:
        need = MAP_BYTES_PER_PAIR * samples * samples
        raise InputError(
            f"--samples {samples}: an all-pairs map of {samples} samples (an N x N matrix) "
            f"would need about {format_bytes(need)} of memory "
            f"(cap {format_bytes(MAX_WORK_BYTES)}: at most {MAP_MAX_SAMPLES} samples)"
        )


def default_base(shape: Shape) -> float:
    """The base point used when none is given: ``s = 0``, unless that is a corner, then the
    middle of the edge leaving it.

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> default_base(builtin("paper-quadrangle")), default_base(builtin("square"))
    (0.0, 1.0)
    """
    if not bool(shape.is_corner(0.0)):
        return 0.0
    per = shape.perimeter
    ahead = np.sort(np.mod(shape.corners, per))
    nxt = float(ahead[1]) if len(ahead) > 1 else per
    return 0.5 * nxt


# Long on purpose: a sequence (sample, bisect the transitions, sections, jumps, optimum)
# whose steps are each one call; what remains is the assembly of the result.
def gsi_curve(
    shape: Shape,
    half_angle_deg: float | None = None,
    *,
    mu: float | None = None,
    base: float | None = None,
    samples: int = DEFAULT_CURVE_SAMPLES,
    s: ArrayLike | None = None,
    base_height: float = DEFAULT_BASE_HEIGHT,
) -> GsiCurve:
    """The GSI curve of a fixed base point R, with its sections, jumps and OGP.

    Parameters
    ----------
    shape : Shape
    half_angle_deg : float, optional
        Cone half-angle in degrees, in [0, 90); or give ``mu``.
    mu : float, optional
        Friction coefficient (half-angle atan(mu)).
    base : float, optional
        R's arc length from the shape's ``s = 0``. It must not be a corner. Default:
        :func:`default_base` (``s = 0``, or the middle of the first edge when ``s = 0`` is a
        corner).
    samples : int
        Samples evenly spaced by arc length (>= 3), moved off corners. The sections and
        the OGP are refined on the continuous contour, not limited to the samples.
    s : array_like, optional
        Explicit CCW distances from R to sample instead (in (0, perimeter)); a distance on
        a corner takes the value of the edge leaving it.
    base_height : float
        y_R (the GSI does not depend on it).

    Raises
    ------
    InputError
        Bad angle, samples or base height, or a base point on a corner.

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> c = gsi_curve(builtin("paper-quadrangle"), 60.0)
    >>> [[round(a, 3), round(b, 3)] for a, b in c.graspable_sections]
    [[2.793, 4.236], [6.0, 11.35], [14.445, 16.298]]
    >>> [(round(d.s, 2), round(d.before, 3), round(d.after, 3)) for d in c.discontinuities]
    [(6.0, 0.0, 0.372), (11.35, 0.126, 0.0)]
    >>> gsi_curve(builtin("paper-quadrangle"), 30.0, base=1.6834)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: base point s = 1.6834 is on a corner of paper-quadrangle (corner at 1.683): its normal is undefined; choose a point off the corner (e.g. s = 3.842)
    """
    deg = half_angle_from(half_angle_deg, mu)
    theta = math.radians(deg)
    y_r = float(_check_base_height(base_height))
    base = default_base(shape) if base is None else float(base)
    if not math.isfinite(base):
        raise InputError(f"base point arc length must be finite, got {base!r}")
    per = shape.perimeter
    base = float(np.mod(base, per))
    if bool(shape.is_corner(base)):
        off = np.abs(np.mod(shape.corners - base + per / 2, per) - per / 2)
        k = int(np.argmin(off))
        c = float(shape.corners[k])
        # Suggest the middle of the edge leaving the corner: the farthest point from corners.
        nxt = float(shape.corners[(k + 1) % len(shape.corners)])
        mid = float(
            np.mod(c + 0.5 * np.mod(nxt - c, per) if len(shape.corners) > 1 else c + per / 2, per)
        )
        raise InputError(
            f"base point s = {base:g} is on a corner of {shape.name} (corner at {c:.4g}): "
            f"its normal is undefined; choose a point off the corner (e.g. s = {mid:.4g})"
        )
    corners = np.sort(np.mod(shape.corners - base, per))
    if s is None:
        if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or samples < 3:
            raise InputError(f"a GSI curve needs at least 3 samples, got {samples!r}")
        check_curve_samples(int(samples))
        sampled = contacts.sample(shape, int(samples), origin=base)
        s_rel = np.mod(sampled.s - base, per)
        s_rel = np.sort(s_rel)
    else:
        s_rel = np.atleast_1d(np.asarray(s, dtype=float))
        if s_rel.ndim != 1 or s_rel.size == 0 or not np.all(np.isfinite(s_rel)):
            raise InputError("curve distances must be a non-empty list of finite numbers")
        if np.any(s_rel <= 0.0) or np.any(s_rel >= per) or np.any(np.diff(s_rel) <= 0):
            raise InputError(f"curve distances must increase strictly within (0, {per:g})")
    evaluate = _Evaluator(shape, base, theta, y_r)
    r = evaluate(s_rel)

    def grasp_state(x: Array) -> NDArray[np.bool_]:
        return evaluate(x).graspable

    def positive_state(x: Array) -> NDArray[np.bool_]:
        return evaluate(x).gsi > 0.0

    graspable_sections = _sections(s_rel, r.graspable, grasp_state, corners, per)
    gsi_sections = _sections(s_rel, r.gsi > 0.0, positive_state, corners, per)

    jumps: list[Discontinuity] = []
    inner = corners[(corners > 0.0) & (corners < per)]
    if inner.size:
        h = CORNER_SIDE * per
        before = evaluate(inner - h).gsi
        after = evaluate(inner + h).gsi
        for c_s, b, a in zip(inner, before, after, strict=True):
            if abs(a - b) > JUMP_TOL:
                jumps.append(Discontinuity(float(c_s), float(b), float(a)))

    opt_s, opt_g = _refine_optimum(evaluate, s_rel, r.gsi, corners, per)
    log.debug("gsi_curve %s theta=%g: %d evaluations", shape.name, deg, evaluate.calls)
    return GsiCurve(
        shape=shape.name,
        perimeter=per,
        half_angle_deg=deg,
        base=base,
        base_point=(float(evaluate.p_base[0, 0]), float(evaluate.p_base[0, 1])),
        base_normal=(float(evaluate.n_base[0, 0]), float(evaluate.n_base[0, 1])),
        s=s_rel,
        gsi=r.gsi,
        graspable=r.graspable,
        wrapped=r.wrapped,
        corners=corners,
        graspable_sections=tuple(graspable_sections),
        gsi_sections=tuple(gsi_sections),
        discontinuities=tuple(jumps),
        optimal_s=opt_s,
        optimal_gsi=opt_g,
    )


# --------------------------------------------------------------------------------------
# All pairs: the GSI map
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GsiMap:
    """The GSI of every ordered pair of N sampled contacts.

    Attributes
    ----------
    shape : str
    perimeter : float
    half_angle_deg : float
    s : ndarray (N,)
        Arc lengths of the contacts from the shape's ``s = 0``.
    gsi : ndarray (N, N) float64
        ``gsi[i, j]``: R = contact i, P = contact j; 0 on the diagonal.
    graspable : bool ndarray (N, N)
        Fact 1; False on the diagonal.
    best_i, best_j : int
        The globally best pair (-1 when no pair has GSI > 0).
    best_other : ndarray of int (N,)
        For each base point i, the index of its best homologous point (-1 if none).
    best_other_gsi : ndarray (N,)
    """

    shape: str
    perimeter: float
    half_angle_deg: float
    s: Array
    gsi: Array
    graspable: NDArray[np.bool_]
    best_i: int
    best_j: int
    best_other: NDArray[np.intp]
    best_other_gsi: Array

    def __repr__(self) -> str:
        from dualgrasp.notebook import map_repr

        return map_repr(self)

    def _repr_html_(self) -> str:
        """Jupyter: a summary table and the GSI matrix (:mod:`dualgrasp.notebook`)."""
        from dualgrasp.notebook import map_html

        return map_html(self)

    @property
    def best_pair(self) -> dict[str, float | None]:
        """``{"s1", "s2", "gsi"}``: base and homologous arc lengths and their GSI."""
        if self.best_i < 0:
            return {"s1": None, "s2": None, "gsi": 0.0}
        return {
            "s1": float(self.s[self.best_i]),
            "s2": float(self.s[self.best_j]),
            "gsi": float(self.gsi[self.best_i, self.best_j]),
        }

    @property
    def best_other_s(self) -> Array:
        """Arc length of each base point's best homologous point (NaN if none)."""
        return np.where(self.best_other >= 0, self.s[np.maximum(self.best_other, 0)], np.nan)

    def to_dict(self, matrix: bool = False) -> dict[str, Any]:
        """JSON-ready summary; ``matrix=True`` adds the N x N GSI matrix."""
        out: dict[str, Any] = {
            "shape": self.shape,
            "perimeter": float(self.perimeter),
            "half_angle_deg": float(self.half_angle_deg),
            "samples": int(len(self.s)),
            "best_pair": self.best_pair,
            "s": self.s.tolist(),
            "best_other_s": self.best_other_s.tolist(),
            "best_other_gsi": self.best_other_gsi.tolist(),
        }
        if matrix:
            out["gsi"] = self.gsi.tolist()
        return out

    def plot(self, ax: Any = None) -> Any:
        """The GSI matrix as an image (base s across, homologous s up); returns the Axes."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots()
        ext = (0.0, self.perimeter, 0.0, self.perimeter)
        ax.imshow(self.gsi.T, origin="lower", extent=ext, aspect="equal", cmap="viridis")
        if self.best_i >= 0:
            ax.plot([self.s[self.best_i]], [self.s[self.best_j]], "r+", ms=8)
        ax.set_xlabel("base point s")
        ax.set_ylabel("homologous point s")
        return ax


def gsi_map(
    shape: Shape,
    half_angle_deg: float | None = None,
    *,
    mu: float | None = None,
    samples: int = DEFAULT_MAP_SAMPLES,
    base_height: float = DEFAULT_BASE_HEIGHT,
    chunk: int = MAP_CHUNK,
    workers: int | None = None,
) -> GsiMap:
    """The GSI of all ordered pairs of ``samples`` contacts, the best pair and best partners.

    Pairs are scored in slices of ``chunk`` (:func:`contacts.all_pairs`) on ``workers``
    threads (default: up to 2), so the temporaries stay bounded; the result holds the
    N x N float64 matrix (72 MB at N = 3000).

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> m = gsi_map(builtin("square"), 20.0, samples=8)
    >>> {k: round(v, 4) for k, v in m.best_pair.items()}
    {'s1': 0.5, 's2': 5.5, 'gsi': 0.364}
    """
    deg = half_angle_from(half_angle_deg, mu)
    theta = math.radians(deg)
    y_r = float(_check_base_height(base_height))
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"an all-pairs map needs at least 2 samples, got {samples!r}")
    check_map_samples(int(samples))
    if not isinstance(chunk, int | np.integer) or chunk < 1:
        raise InputError(f"chunk must be a positive integer, got {chunk!r}")
    n = int(samples)
    c = contacts.sample(shape, n)
    g = np.zeros((n, n))
    ok = np.zeros((n, n), dtype=bool)

    def work(a: int, b: int) -> None:
        i, j = contacts.all_pairs(n, a, b)
        r = gsi_pairs(*c.gather(i, j), theta, y_r)
        g[i, j] = r.gsi
        ok[i, j] = r.graspable

    run_sliced(work, contacts.pair_count(n), int(chunk), workers)
    flat = int(np.argmax(g))
    bi, bj = divmod(flat, n)
    if g[bi, bj] <= 0.0:
        bi = bj = -1
    best_other = np.argmax(g, axis=1)
    best_gsi = g[np.arange(n), best_other]
    best_other = np.where(best_gsi > 0.0, best_other, -1)
    return GsiMap(
        shape=shape.name,
        perimeter=shape.perimeter,
        half_angle_deg=deg,
        s=c.s,
        gsi=g,
        graspable=ok,
        best_i=bi,
        best_j=bj,
        best_other=best_other,
        best_other_gsi=best_gsi,
    )
