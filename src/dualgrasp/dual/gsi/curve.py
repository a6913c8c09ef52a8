"""GSI curves: a fixed base point R followed around the contour, its sections, jumps and the OGP.

Part of :mod:`dualgrasp.dual.gsi` (its docstring gives the pipeline).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import (
    DEFAULT_BASE_HEIGHT,
    GSI_BISECTIONS,
    GSI_CURVE_SAMPLES,
    GSI_OPTIMUM_CANDIDATES,
    GSI_ZOOM_PIECES,
    GSI_ZOOM_POINTS,
    check_work,
)
from dualgrasp.config import GSI_CORNER_SIDE as CORNER_SIDE
from dualgrasp.config import GSI_JUMP_TOL as JUMP_TOL
from dualgrasp.config import GSI_SNAP as SNAP
from dualgrasp.config import GSI_ZOOM_XATOL as ZOOM_XATOL
from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts
from dualgrasp.geometry.shapes import Shape

from .pairs import GsiPairs, _check_base_height, gsi_pairs, half_angle_from

log = logging.getLogger("dualgrasp.dual.gsi")

Array = NDArray[np.float64]

#: Samples of a curve by default (:data:`dualgrasp.config.GSI_CURVE_SAMPLES`).
DEFAULT_CURVE_SAMPLES = GSI_CURVE_SAMPLES
#: Bytes per sample of a GSI curve, measured peak (~470 B: the samples' contacts and the
#: ~40 temporaries of gsi_pairs), with a margin: bounds ``samples`` before allocating.
CURVE_BYTES_PER_SAMPLE = 600.0
#: Points per round of the optimum's bracket search (:func:`_zoom_maximum`;
#: :data:`dualgrasp.config.GSI_ZOOM_POINTS`).
ZOOM_POINTS = GSI_ZOOM_POINTS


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
    for _ in range(GSI_BISECTIONS):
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
    k = np.maximum(np.searchsorted(corners, x), 1)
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
    cand = cand[np.argsort(-g[cand])][:GSI_OPTIMUM_CANDIDATES]
    brackets: list[tuple[float, float]] = []
    for k in cand:
        a_piece, b_piece = pieces[piece[k]]
        lo = s[k - 1] if k > 0 and same_prev[k] else a_piece + edge
        hi = s[k + 1] if k + 1 < len(s) and same_next[k] else b_piece - edge
        brackets.append((max(lo, a_piece + edge), min(hi, b_piece - edge)))
        # The pieces between the neighbouring samples that are not the sample's own: on a
        # fine polygon the maximum may lie on an edge no sample falls on (a 1000-gon at 200
        # samples gave 0.343 for the antipodal edge's 0.364). The best of them by their
        # middles, each searched on its own (the search assumes one smooth piece).
        lo_k, hi_k = (s[k - 1] if k > 0 else 0.0), (s[k + 1] if k + 1 < len(s) else perimeter)
        first, last = np.searchsorted(pieces[:, 1], [lo_k, hi_k], side="left")
        others = np.setdiff1d(np.arange(first, min(last, len(pieces) - 1) + 1), [piece[k]])
        if others.size:
            a, b = np.maximum(pieces[others, 0], lo_k) + edge, np.minimum(pieces[others, 1], hi_k) - edge  # fmt: skip
            keep = b > a
            a, b = a[keep], b[keep]
            if a.size > GSI_ZOOM_PIECES:
                top = np.argsort(-evaluate(0.5 * (a + b)).gsi, kind="stable")[:GSI_ZOOM_PIECES]
                a, b = a[top], b[top]
            brackets += list(zip(a.tolist(), b.tolist(), strict=True))
    for lo, hi in brackets:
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
