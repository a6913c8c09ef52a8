"""Closed-form force-closure oracles for two contacts, no solver (docs/method.md#fact-1, #oracles).

Two contacts with friction are in force closure exactly when the line of the pair lies strictly
inside both friction cones with the right orientation (Nguyen 1988): the only internal forces
are ``F1 = -F2 = α d`` with ``d = (p2 - p1)/|p2 - p1|``, ``α > 0`` squeezing and ``α < 0``
spreading. Everything below follows from the two angles ``a_i = angle(d, n_i)``, computed with
``arctan2(|d × n|, d · n)``, which is accurate near 0 and π (``arccos`` of a dot is not) and
does not need ``d`` normalised.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._jit import kernel, nan_max, nan_min
from .._moved import moved
from ..config import MODES, VERDICT_GUARD
from ..errors import InputError
from ..geometry.contacts import columns as contact_columns
from .common import (
    CLOSURE,
    NO_CLOSURE,
    UNDECIDED,
    as_center,
    as_pairs,
    as_rho,
    check_mode,
    check_theta,
    coincident,
    require_rho,
    to_plain,
)
from .grasp import edge_wrenches, grasp_matrix

__all__ = [
    "ClosedFormResult",
    "Margins",
    "closed_form",
    "contact_columns",
    "epsilon_metric",
    "mode_epsilon",
    "mode_margins",
    "nguyen_margins",
    "program_optimum",
    "chord_angles",
    "sign_blind_margin",
]

logger = logging.getLogger(__name__)

#: The cross-checker's fused verdict paths, moved to :mod:`dualgrasp.closure.fused` (which
#: builds on this module's one-pair kernels, so this one cannot import it eagerly).
__getattr__ = moved(__name__, dict.fromkeys(("MarginScratch", "verdict_margins", "closure_verdicts", "closes_xy"), "dualgrasp.closure.fused"))  # fmt: skip


FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Margins:
    """Angular margins in radians, one per pair (docs/method.md#fact-1, #oracles).

    Attributes
    ----------
    squeeze, spread : ndarray (M,)
        ``θ - max(angle(d, n1), angle(-d, n2))`` and ``θ - max(angle(-d, n1), angle(d, n2))``;
        positive means force closure in that orientation.
    dual : ndarray (M,)
        The sign-blind margin ``θ - max(arccos|d·n1|, arccos|d·n2|)`` of the dual test
        (docs/method.md#fact-1): positive when the pair's line lies inside both double cones.
    degenerate : ndarray of bool (M,)
        θ = 0 or coincident contacts; the margins of coincident pairs are NaN.
    """

    squeeze: FloatArray
    spread: FloatArray
    dual: FloatArray
    degenerate: NDArray[np.bool_]

    def mode_margin(self, mode: str = "any") -> FloatArray:
        """Margin of the orientation(s) allowed by ``mode`` (``any``: the better of the two)."""
        mode = check_mode(mode)
        if mode == "squeeze":
            return self.squeeze
        if mode == "spread":
            return self.spread
        out = np.empty(len(self.squeeze))
        _mode_kernel(self.squeeze, self.spread, MODES.index(mode), out)
        return out

    def to_dict(self) -> dict[str, Any]:
        """Plain Python lists; NaN (coincident pairs) becomes None."""
        return {f.name: to_plain(getattr(self, f.name)) for f in fields(self)}


def chord_angles(
    p1: FloatArray, n1: FloatArray, p2: FloatArray, n2: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """a1 = angle(d, n1), a2 = angle(d, n2) in [0, π], without normalising d."""
    m = p1.shape[0]
    dx = p2[:, 0] - p1[:, 0]
    dy = p2[:, 1] - p1[:, 1]
    a1, a2 = np.empty(m), np.empty(m)
    _chord_angles_into(dx, dy, n1[:, 0], n1[:, 1], n2[:, 0], n2[:, 1], a1, a2, np.empty(m), np.empty(m))  # fmt: skip
    return a1, a2


def _chord_angles_into(dx: FloatArray, dy: FloatArray, n1x: FloatArray, n1y: FloatArray, n2x: FloatArray, n2y: FloatArray, a1: FloatArray, a2: FloatArray, t: FloatArray, u: FloatArray) -> None:  # fmt: skip
    # The one implementation of the chord angles (docs/method.md#oracles):
    # a_k = arctan2(|d x n_k|, d . n_k), written into a1, a2 with scratch t, u. The arctan2 is
    # numpy's (SIMD code whose last bit differs from libm's): the kernel does the rest.
    _chord_terms_kernel(dx, dy, n1x, n1y, n2x, n2y, a1, t, a2, u)
    np.arctan2(a1, t, out=a1)
    np.arctan2(a2, u, out=a2)


@kernel
def _chord_terms_kernel(dx, dy, n1x, n1y, n2x, n2y, c1, d1, c2, d2):
    for k in range(len(dx)):
        c1[k], d1[k] = _chord_terms1(dx[k], dy[k], n1x[k], n1y[k])
        c2[k], d2[k] = _chord_terms1(dx[k], dy[k], n2x[k], n2y[k])


@kernel
def _chord_terms1(dx, dy, nx, ny):
    # The arguments of a = arctan2(|d x n|, d . n).
    return abs(dx * ny - dy * nx), dx * nx + dy * ny


@kernel
def _margins_kernel(th, a1, a2, squeeze, spread, dual):
    # The two-sided Nguyen margins and the sign-blind margin of every pair.
    for k in range(len(a1)):
        squeeze[k], spread[k], dual[k] = _margins1(th, a1[k], a2[k])


@kernel
def _margins1(th, a1, a2):
    # The one implementation of the two-sided Nguyen margins and the sign-blind margin
    # (docs/method.md#fact-1, #oracles). angle(-d, n) = pi - angle(d, n): exact to ~4e-16 rad,
    # saves two arctan2 per pair.
    b1, b2 = math.pi - a1, math.pi - a2
    squeeze = th - nan_max(a1, b2)  # docs/method.md#oracles, squeeze
    spread = th - nan_max(b1, a2)  # docs/method.md#oracles, spread
    # docs/method.md#fact-1: min(angle(d, n), angle(-d, n)) = arccos|d.n| is the angle
    # between the line of the pair and the normal line; the line is in both double cones
    # when both are < theta.
    dual = th - nan_max(nan_min(a1, b1), nan_min(a2, b2))
    return squeeze, spread, dual


def mode_margins(theta: ArrayLike, a1: ArrayLike, a2: ArrayLike, mode: str = "any") -> FloatArray:
    """Nguyen's margin in a mode from the chord angles ``a_i = angle(d, n_i)``, in 2-D or 3-D.

    The one formula (`_margins1`, docs/method.md#oracles) and the one mode rule (`_mode1`) on
    angles computed by the caller: :func:`nguyen_margins` computes them in the plane,
    :func:`dualgrasp.grasps.closed_form.line_margin` in 3-D. ``theta`` a half-angle or one per
    pair (radians).

    Examples
    --------
    >>> mode_margins(0.3, [0.1], [np.pi - 0.2], "squeeze").round(12).tolist()
    [0.1]
    """
    mode = check_mode(mode)
    a1, a2 = np.asarray(a1, dtype=float), np.asarray(a2, dtype=float)
    th = np.broadcast_to(np.asarray(theta, dtype=float), a1.shape).reshape(-1)
    out = np.empty(a1.size)
    _mode_margins_kernel(th, a1.reshape(-1), a2.reshape(-1), MODES.index(mode), out)
    return out.reshape(a1.shape)


@kernel
def _mode_margins_kernel(th, a1, a2, mode, out):
    for k in range(len(out)):
        squeeze, spread, _ = _margins1(th[k], a1[k], a2[k])
        out[k] = _mode1(squeeze, spread, mode)


@kernel
def _mode_kernel(squeeze, spread, mode, out):
    for k in range(len(out)):
        out[k] = _mode1(squeeze[k], spread[k], mode)


@kernel
def _mode1(squeeze, spread, mode):
    # The one mode rule (docs/method.md#oracles): the margin of the orientation the mode
    # allows, the better of the two for "any". mode: its index in MODES ("any", "squeeze",
    # "spread").
    return squeeze if mode == 1 else (spread if mode == 2 else nan_max(squeeze, spread))


@kernel
def _verdict1(margin, degenerate):
    # The one verdict rule of the closed form (docs/method.md#oracles): 1 where the margin
    # is > 0, 0 where not (NaN included), -1 on degenerate pairs. `_sign1` finds the same
    # sign without the margin where the pair's dots and crosses decide it.
    return UNDECIDED if degenerate else (CLOSURE if margin > 0.0 else NO_CLOSURE)


@kernel
def _inside1(q, c, cos_t, sin_t):
    # Whether angle(d, n) < theta, from q = d . n and c = |d x n| (docs/method.md#fc-dots-crosses):
    # q sin(theta) - c cos(theta) = |d||n| sin(theta - angle), so its sign answers. 1 yes,
    # -1 no, 0 within VERDICT_GUARD (|q| + c) of a tie, where the arctan2 of the margin
    # could round either way.
    g = q * sin_t - c * cos_t
    band = VERDICT_GUARD * (abs(q) + c)
    return 1 if g > band else (-1 if g < -band else 0)


@kernel
def _sign1(dx, dy, n1x, n1y, n2x, n2y, cos_t, sin_t, mode):
    # The sign of `_mode1`'s margin (1 closes, -1 not) from two dots and two crosses, or 0
    # where only the margin can tell. Squeezing needs angle(d, n1) and angle(-d, n2) below
    # theta, spreading angle(-d, n1) and angle(d, n2) (three-valued and / or).
    c1, q1 = _chord_terms1(dx, dy, n1x, n1y)
    c2, q2 = _chord_terms1(dx, dy, n2x, n2y)
    squeeze = _and3(_inside1(q1, c1, cos_t, sin_t), _inside1(-q2, c2, cos_t, sin_t))
    spread = _and3(_inside1(-q1, c1, cos_t, sin_t), _inside1(q2, c2, cos_t, sin_t))
    if mode == 1:
        return squeeze
    if mode == 2:
        return spread
    return 1 if (squeeze > 0 or spread > 0) else (-1 if (squeeze < 0 and spread < 0) else 0)


@kernel
def _and3(a, b):
    return -1 if (a < 0 or b < 0) else (1 if (a > 0 and b > 0) else 0)


def sign_blind_margin(
    p1: ArrayLike, n1: ArrayLike, p2: ArrayLike, n2: ArrayLike, theta: float
) -> FloatArray:
    """The sign-blind margin of the dual test's Fact 1 (docs/method.md#fact-1), radians.

    ``theta - max(angle(line p1p2, normal line 1), angle(line p1p2, normal line 2))``:
    positive when the line of the pair lies strictly inside both double cones. The dual
    verdicts must equal its sign; it is NaN for coincident contacts (no line).

    Examples
    --------
    >>> sign_blind_margin([[0, 0]], [[1, 0]], [[2, 0]], [[-1, 0]], 0.3).round(12).tolist()
    [0.3]
    >>> sign_blind_margin([[0, 0]], [[1, 0]], [[0, 2]], [[1, 0]], 0.3).round(6).tolist()
    [-1.270796]
    """
    p1a, n1a, p2a, n2a = as_pairs(p1, n1, p2, n2)
    th = check_theta(theta)
    a1, a2 = chord_angles(p1a, n1a, p2a, n2a)
    m = len(a1)
    out = np.empty(m)
    _margins_kernel(th, a1, a2, np.empty(m), np.empty(m), out)
    co = coincident(p1a, p2a, None)
    if co.any():
        out[co] = np.nan
    return out


def nguyen_margins(
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    theta: float,
    rho: ArrayLike | None = None,
) -> Margins:
    """Two-sided Nguyen margins (squeeze, spread) and the dual test's margin (docs/method.md#fact-1, #oracles).

    Parameters
    ----------
    p1, n1, p2, n2 : array_like (M, 2)
        Contact positions and inward unit normals.
    theta : float
        Friction half-angle in radians (μ = tan θ).
    rho : array_like, optional
        Length scale, only used to judge coincident contacts (see `coincident`).

    Returns
    -------
    Margins

    Examples
    --------
    Fingers squeezing a unit square across opposite sides, θ = 0.3: the squeeze margin is θ,
    spreading would need the fingers to pull (margin θ - π):

    >>> m = nguyen_margins([[0, 0.5]], [[1, 0]], [[1, 0.5]], [[-1, 0]], 0.3)
    >>> np.round([m.squeeze[0], m.spread[0], m.dual[0]], 6).tolist()
    [0.3, -2.841593, 0.3]

    Two fingers in a notch pushing apart, and an empty input:

    >>> m = nguyen_margins([[0, 0]], [[-1, 0]], [[1, 0]], [[1, 0]], 0.3)
    >>> m.mode_margin("any").round(6).tolist(), m.mode_margin("squeeze").round(6).tolist()
    ([0.3], [-2.841593])
    >>> nguyen_margins(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)),
    ...                np.zeros((0, 2)), 0.3).squeeze.shape
    (0,)
    """
    p1a, n1a, p2a, n2a = as_pairs(p1, n1, p2, n2)
    th = check_theta(theta)
    r = None if rho is None else as_rho(rho, p1a.shape[0])
    a1, a2 = chord_angles(p1a, n1a, p2a, n2a)
    m = len(a1)
    squeeze, spread, dual = np.empty(m), np.empty(m), np.empty(m)
    _margins_kernel(th, a1, a2, squeeze, spread, dual)
    co = coincident(p1a, p2a, r)
    if co.any():
        squeeze[co] = np.nan
        spread[co] = np.nan
        dual[co] = np.nan
    degenerate = co if th > 0.0 else np.ones_like(co)
    return Margins(squeeze=squeeze, spread=spread, dual=dual, degenerate=degenerate)


def _socp_t(margin: FloatArray, theta: float) -> FloatArray:
    # The pair SOCP's optimum at a margin m > 0 (docs/method.md#oracles): ||f||_2 = sqrt(2) |alpha|,
    # so t* = sin m / (sqrt(2) cos theta); written once for closed_form's t_star and
    # program_optimum, which the campaign holds to the solved programs.
    return np.sin(margin) / (np.sqrt(2.0) * np.cos(theta))


def program_optimum(
    kind: str,
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    theta: float,
    *,
    mode: str = "any",
) -> FloatArray:
    """Closed-form optimum t* of the per-pair programs of `dualgrasp.closure.programs`.

    With ``b_i`` the angles of the internal force of the better allowed orientation to the
    normals and ``m`` its margin (only one orientation can have m > 0 since θ < π/2):

    - ``"socp"``: ``t* = max(0, sin m / (√2 cos θ))`` (docs/method.md#oracles); ||f||_2 = √2 |α|.
    - ``"lp"``: ``t* = max(0, sin m / (cos θ · max_i max(|cos b_i|, sin b_i)))``: each
      half-plane is ``μ f_n - |f_t| = |α| sin(θ - b_i)/cos θ`` and ||f||_inf bounds |α|.
    - ``"edge_lp"``: ``t* = max(0, sin m / (2 sin θ (cos b1 + cos b2)))``: the edge weights of
      a unit force at angle β from n are ``sin(θ ± β)/sin 2θ`` and they sum to
      ``cos β / cos θ``; t* is the least weight over the sum of weights.

    NaN for degenerate pairs. Used by the tests and the benchmark to check the solvers.

    Examples
    --------
    >>> args = ([[0, 0.5]], [[1, 0]], [[1, 0.5]], [[-1, 0]], np.pi / 6)
    >>> program_optimum("socp", *args).round(6).tolist(), round(float(np.tan(np.pi / 6)) / 2**0.5, 6)
    ([0.408248], 0.408248)
    >>> program_optimum("edge_lp", *args).round(6).tolist()
    [0.25]
    """
    if kind not in ("socp", "lp", "edge_lp"):
        raise InputError(f"kind must be one of 'socp', 'lp', 'edge_lp'; got {kind!r}")
    mode = check_mode(mode)
    p1a, n1a, p2a, n2a = as_pairs(p1, n1, p2, n2)
    th = check_theta(theta)
    a1, a2 = chord_angles(p1a, n1a, p2a, n2a)
    # The margins are the one Nguyen test's (`_margins1`, through `_margins_kernel`), the
    # angles b_i beside them those it takes the max of.
    squeeze, spread, _ = np.empty(len(a1)), np.empty(len(a1)), np.empty(len(a1))
    _margins_kernel(th, a1, a2, squeeze, spread, _)
    orientations = []
    if mode in ("any", "squeeze"):
        orientations.append((a1, np.pi - a2, squeeze))
    if mode in ("any", "spread"):
        orientations.append((np.pi - a1, a2, spread))
    best = np.full(p1a.shape[0], 0.0)
    for b1, b2, m in orientations:
        with np.errstate(divide="ignore", invalid="ignore"):
            if kind == "socp":
                t = _socp_t(m, th)
            elif kind == "lp":
                scale = np.maximum(
                    np.maximum(np.abs(np.cos(b1)), np.sin(b1)),
                    np.maximum(np.abs(np.cos(b2)), np.sin(b2)),
                )
                t = np.sin(m) / (np.cos(th) * scale)
            else:  # edge_lp
                t = np.sin(m) / (2.0 * np.sin(th) * (np.cos(b1) + np.cos(b2)))
        best = np.maximum(best, np.where(m > 0, t, 0.0))
    deg = coincident(p1a, p2a) if th > 0 else np.ones(p1a.shape[0], dtype=bool)
    best[deg] = np.nan
    return best


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ],
        axis=1,
    )


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def epsilon_metric(
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    theta: float,
    center: ArrayLike,
    rho: ArrayLike,
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Ferrari–Canny ε (L1) of two contacts and a degenerate flag (docs/method.md#oracles).

    ε is the distance from the origin to the nearest face of the tetrahedron of the four unit
    cone-edge wrenches, ``min over faces |det[a, b, c]| / ||(b - a) × (c - a)||``, and 0 when
    the origin is not strictly inside. The origin is inside exactly when the signed cofactors
    ``c_j = (-1)^j det(W without column j)`` (the null vector of W) all have one sign; the face
    opposite vertex j has ``|det| = |c_j|``, so both steps share the four determinants.

    Returns
    -------
    epsilon : ndarray (M,)
        0 for pairs that are not force closure, NaN for degenerate pairs.
    degenerate : ndarray of bool (M,)

    Examples
    --------
    Antipodal pair on a square of half-width 1 about its centroid, θ = 45°, ρ = 1: the edge
    wrenches are alternate corners of a cube, a regular tetrahedron of inradius 1/√6:

    >>> eps, deg = epsilon_metric([[-1, 0]], [[1, 0]], [[1, 0]], [[-1, 0]], np.pi / 4, [0, 0], 1.0)
    >>> round(float(eps[0]), 6), round(1 / 6**0.5, 6), deg.tolist()
    (0.408248, 0.408248, [False])
    """
    p1a, n1a, p2a, n2a = as_pairs(p1, n1, p2, n2)
    th = check_theta(theta)
    m = p1a.shape[0]
    c = as_center(center, m)
    r = as_rho(rho, m)
    co = coincident(p1a, p2a, r)
    require_rho(r, co)
    deg = co if th > 0 else np.ones(m, dtype=bool)
    W = edge_wrenches(grasp_matrix(p1a, n1a, p2a, n2a, c, r), th)
    w = [W[:, :, j] for j in range(4)]
    faces = [(1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)]
    cof = np.empty((m, 4))
    area = np.empty((m, 4))
    for j, (i0, i1, i2) in enumerate(faces):
        a, b, cc = w[i0], w[i1], w[i2]
        cof[:, j] = (-1.0) ** j * _dot(a, _cross(b, cc))  # det[a, b, c]
        n = _cross(b - a, cc - a)
        area[:, j] = np.sqrt(_dot(n, n))
    inside = (cof > 0).all(axis=1) | (cof < 0).all(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        eps = np.min(np.abs(cof) / area, axis=1)
    eps = np.where(inside & ~deg, eps, 0.0)
    eps[deg] = np.nan
    return eps, deg


@dataclass(frozen=True)
class ClosedFormResult:
    """Closed-form verdicts for M pairs (docs/method.md#oracles).

    Attributes
    ----------
    squeeze_margin, spread_margin, dual_margin : ndarray (M,)
        Angular margins in radians (see `Margins`).
    margin : ndarray (M,)
        The margin for ``mode`` (``any``: the larger of squeeze and spread).
    t_star : ndarray (M,)
        SOCP optimum ``max(0, sin(margin) / (√2 cos θ))``.
    epsilon : ndarray (M,)
        Ferrari–Canny ε (L1), 0 when not force closure.
    verdict : ndarray of int8 (M,)
        1 force closure (margin > 0), 0 not, -1 undecided (degenerate).
    degenerate : ndarray of bool (M,)
    mode : str
    theta : float
    """

    squeeze_margin: FloatArray
    spread_margin: FloatArray
    dual_margin: FloatArray
    margin: FloatArray
    t_star: FloatArray
    epsilon: FloatArray
    verdict: NDArray[np.int8]
    degenerate: NDArray[np.bool_]
    mode: str
    theta: float

    def to_dict(self) -> dict[str, Any]:
        """Plain Python floats, ints and lists for JSON; NaN (degenerate) becomes None."""
        return {f.name: to_plain(getattr(self, f.name)) for f in fields(self)}


def closed_form(
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    theta: float,
    center: ArrayLike,
    rho: ArrayLike,
    *,
    mode: str = "any",
    epsilon: bool = True,
) -> ClosedFormResult:
    """All closed-form oracles at once: margins, verdict, SOCP optimum t* and ε (docs/method.md#oracles).

    Parameters
    ----------
    p1, n1, p2, n2 : array_like (M, 2)
        Contact positions and inward unit normals.
    theta : float
        Friction half-angle in radians.
    center : array_like (2,) or (M, 2)
        Torque reference (area centroid, or pair midpoints from `pair_frames`).
    rho : float or array_like (M,)
        Torque length scale.
    mode : {"any", "squeeze", "spread"}
    epsilon : bool
        Compute the Ferrari-Canny epsilon (about 10 times the cost of everything else);
        NaN when False.

    Examples
    --------
    >>> r = closed_form([[0, 0]], [[-1, 0]], [[1, 0]], [[1, 0]], 0.3, [0.5, 0], 0.5)
    >>> r.verdict.tolist(), closed_form([[0, 0]], [[-1, 0]], [[1, 0]], [[1, 0]], 0.3,
    ...                                 [0.5, 0], 0.5, mode="squeeze").verdict.tolist()
    ([1], [0])
    >>> closed_form([[0, 0]], [[1, 0]], [[0, 0]], [[-1, 0]], 0.3, [0, 0], 0.0).verdict.tolist()
    [-1]
    """
    mode = check_mode(mode)
    p1a, n1a, p2a, n2a = as_pairs(p1, n1, p2, n2)
    th = check_theta(theta)
    r = as_rho(rho, p1a.shape[0])
    mg = nguyen_margins(p1a, n1a, p2a, n2a, th, r)
    margin = mg.mode_margin(mode)
    with np.errstate(invalid="ignore"):
        t_star = np.maximum(0.0, _socp_t(margin, th))
    verdict = np.empty(len(margin), dtype=np.int8)
    _verdict_kernel(margin, mg.degenerate, verdict)
    t_star[mg.degenerate] = np.nan
    if epsilon:
        eps, _ = epsilon_metric(p1a, n1a, p2a, n2a, th, center, r)
        eps = mode_epsilon(eps, verdict, mode)
    else:
        eps = np.full(len(margin), np.nan)
    return ClosedFormResult(
        squeeze_margin=mg.squeeze,
        spread_margin=mg.spread,
        dual_margin=mg.dual,
        margin=margin,
        t_star=t_star,
        epsilon=eps,
        verdict=verdict,
        degenerate=mg.degenerate,
        mode=mode,
        theta=th,
    )


def mode_epsilon(eps: FloatArray, verdict: NDArray[np.int8], mode: str) -> FloatArray:
    """ε of `epsilon_metric` in a mode: 0 where the mode forbids the one orientation that closes.

    ε measures the wrench hull, blind to the orientation (docs/method.md#oracles).
    """
    return eps if mode == "any" else np.where(verdict == NO_CLOSURE, 0.0, eps)


@kernel
def _verdict_kernel(margin, degenerate, out):
    for k in range(len(out)):
        out[k] = _verdict1(margin[k], degenerate[k])
