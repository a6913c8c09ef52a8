"""The verification campaign: cases as data, random shapes, and fault injection.

A cross-checker is only worth what it catches. :func:`run_campaign` measures that:

1. **cases** (``src/dualgrasp/verify/cases/*.json``): shapes, angles and modes with expected values,
   each with its source (the paper's table, the worked numbers of docs/method.md, cases worked by hand
   in ``verification/README.md``, closed-form families, an independent implementation's
   reference values). Expected values are checked against the library;
2. **random shapes**: convex and star-shaped polygons, ellipses, superellipses, splines and
   combs, half-angles from 0.5 to 80 degrees, modes ``any``/``squeeze``/``spread``; every
   pair through the dual tests and the closed form, a sampled subset (the nearest to the
   force-closure boundary and random ones) through the Clarabel programs, a small sample
   through cvxpy; and random members of the closed-form families, counted by hand formulas;
3. **faults** (:mod:`dualgrasp.verify.faults`): the probe (every case and a few random shapes) is
   run with each fault injected; each must be flagged by unexplained disagreements or by
   failed expected values, and the unfaulted probe (the *control*) must flag nothing.

The hand formulas of the closed-form families are here too (:func:`rectangle_counts`,
:func:`disk_counts`, :func:`regular_polygon_sections`, :func:`rectangle_sections`,
:func:`disk_sections`, :func:`disk_gsi`, :func:`rectangle_gsi`,
:func:`ellipse_symmetric_margin`); ``verification/README.md`` derives them.

Examples
--------
>>> rectangle_counts(2.0, 2.0, 8, 30.0)  # two samples per side of a square of side 2
{'closure': 16, 'dual': 16, 'ambiguous': 0}
>>> disk_counts(12, 30.0)["closure"]
36
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.dual import construction as dual
from dualgrasp.errors import DualGraspError, InputError, ShapeError
from dualgrasp.geometry import contacts, shapes
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import ContactPairs, load_shape, shape_from_dict
from dualgrasp.methods.registry import get_method, methods_where
from dualgrasp.verify import faults as fault_catalogue

__all__ = [
    "Case",
    "Check",
    "RunSummary",
    "FaultOutcome",
    "ProbeOutcome",
    "CampaignResult",
    "Unit",
    "FAST_METHODS",
    "SOLVER_METHODS",
    "CVXPY_METHODS",
    "cases_dir",
    "load_cases",
    "run_case",
    "random_shape",
    "plan_units",
    "run_campaign",
    "rectangle_counts",
    "disk_counts",
    "rectangle_sections",
    "regular_polygon_sections",
    "regular_polygon",
    "disk_sections",
    "disk_gsi",
    "rectangle_gsi",
    "ellipse_symmetric_margin",
    "ellipse_point",
    "shape_to_dict",
    "iter_failures",
]

log = logging.getLogger(__name__)

Array = NDArray[np.float64]
ProgressFn = Callable[[str, int, int], None]

#: The methods every pair goes through (millions of pairs per second).
FAST_METHODS: tuple[str, ...] = tuple(m.name for m in methods_where(tier="fast"))
#: The methods of the sampled subsets solved by Clarabel directly.
SOLVER_METHODS: tuple[str, ...] = FAST_METHODS + tuple(
    m.name for m in methods_where(tier="solver", default=True)
)
#: The methods of the small samples solved through cvxpy.
CVXPY_METHODS: tuple[str, ...] = FAST_METHODS + tuple(
    m.name for m in methods_where(tier="cvxpy") if get_method(m.family).default
)
#: Environment variable naming the cases directory (else ``src/dualgrasp/verify/cases``).
CASES_ENV = "DUALGRASP_CASES"
#: Disagreement examples kept per run with unexplained pairs (the reproducer).
EXAMPLES = 5


# ======================================================================================
# Closed-form families: the hand formulas (derived in verification/README.md)
# ======================================================================================


def _samples_s(perimeter: float, n: int) -> Array:
    """Arc lengths of :func:`dualgrasp.geometry.contacts.sample` (offset 0.5), recomputed here."""
    return (np.arange(n) + 0.5) * perimeter / n


def rectangle_counts(
    width: float, height: float, samples: int, half_angle_deg: float, *, mode: str = "any"
) -> dict[str, int]:
    """Ordered force-closure pairs among ``samples`` contacts of a W x H rectangle, by hand.

    Contacts are evenly spaced by arc length from the corner ``(-W/2, -H/2)`` (as
    :func:`dualgrasp.geometry.contacts.sample` places them, offset half a step, and moved 1e-7 of
    the perimeter past a corner they would land on). With T = tan(theta)
    and the strict inequalities of force closure (README, "rectangles"):

    - two contacts on one side: never;
    - opposite sides: ``|x1 - x2| < H T`` (bottom/top), ``|y1 - y2| < W T`` (left/right);
    - adjacent sides, at distances u, v from their common corner: ``u < v T`` and
      ``v < u T`` (only possible when theta > 45 degrees).

    A rectangle is convex, so only squeezing closes: ``spread`` counts 0 closure pairs
    while the sign-blind dual test still accepts them all.

    Returns
    -------
    dict
        ``closure`` (force closure in ``mode``), ``dual`` (Fact 1) and ``ambiguous`` (pairs
        within 1e-9 of an inequality's boundary: the count is not robust when non-zero).

    Examples
    --------
    >>> rectangle_counts(4.0, 2.0, 12, 20.0), rectangle_counts(4.0, 2.0, 12, 20.0, mode="spread")["closure"]
    ({'closure': 16, 'dual': 16, 'ambiguous': 0}, 0)
    """
    W, H = float(width), float(height)
    T = math.tan(math.radians(half_angle_deg))
    per = 2.0 * (W + H)
    s = _samples_s(per, samples)
    lengths = np.array([W, H, W, H])
    starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    # contacts.sample moves a sample within 1e-7 P of a corner that far past it (CCW).
    clearance = contacts.CORNER_CLEARANCE * per
    d = np.mod(s[:, None] - starts[None, :] + per / 2, per) - per / 2
    k = np.argmin(np.abs(d), axis=1)
    near = np.abs(d[np.arange(len(s)), k]) < clearance
    s = np.where(near, np.mod(starts[k] + clearance, per), s)
    side = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, 3)
    u = s - starts[side]  # distance from the side's first corner (CCW)
    # Coordinates: bottom left to right, right bottom to top, top right to left, left down.
    x = np.select([side == 0, side == 1, side == 2], [-W / 2 + u, W / 2 + 0 * u, W / 2 - u], -W / 2)
    y = np.select([side == 0, side == 1, side == 2], [-H / 2 + 0 * u, -H / 2 + u, H / 2], H / 2 - u)
    a, b = np.meshgrid(np.arange(samples), np.arange(samples), indexing="ij")
    off = a != b
    sa, sb = side[a], side[b]
    slack = np.full(a.shape, -np.inf)  # > 0: force closure; the smallest margin of the rules
    opposite = (sa - sb) % 4 == 2
    horiz = opposite & (sa % 2 == 0)
    vert = opposite & (sa % 2 == 1)
    slack = np.where(horiz, H * T - np.abs(x[a] - x[b]), slack)
    slack = np.where(vert, W * T - np.abs(y[a] - y[b]), slack)
    # Adjacent: b on the side after a's (their corner is the end of a's side), or before.
    nxt = (sb - sa) % 4 == 1
    prv = (sa - sb) % 4 == 1
    ua = np.where(nxt, lengths[sa] - u[a], u[a])
    ub = np.where(nxt, u[b], lengths[sb] - u[b])
    adj = nxt | prv
    adj_slack = np.minimum(ub * T - ua, ua * T - ub)
    slack = np.where(adj, adj_slack, slack)
    scale = max(W, H) * max(1.0, T)
    ambiguous = int(np.count_nonzero(off & (np.abs(slack) <= 1e-9 * scale)))
    closing = int(np.count_nonzero(off & (slack > 0)))
    closure = 0 if mode == "spread" else closing
    return {"closure": closure, "dual": closing, "ambiguous": ambiguous}


def disk_counts(samples: int, half_angle_deg: float, *, mode: str = "any") -> dict[str, int]:
    """Ordered force-closure pairs among ``samples`` evenly spaced contacts of a disk.

    The chord between contacts ``m`` steps apart (central angle ``g = 2 pi min(m, N - m) / N``)
    makes the angle ``(pi - g) / 2`` with both normals, so the pair closes iff
    ``(pi - g) / 2 < theta``. Every contact has the same partners: ``N`` times the count of
    offsets m in 1..N-1 that close. ``ambiguous`` counts offsets within 1e-12 rad of equality.

    Examples
    --------
    >>> disk_counts(200, 30.0)  # offsets 67..133 close: 200 * 67
    {'closure': 13400, 'dual': 13400, 'ambiguous': 0}
    """
    n = int(samples)
    theta = math.radians(half_angle_deg)
    m = np.arange(1, n)
    g = 2.0 * math.pi * np.minimum(m, n - m) / n
    slack = theta - (math.pi - g) / 2.0
    closing = n * int(np.count_nonzero(slack > 0))
    ambiguous = n * int(np.count_nonzero(np.abs(slack) <= 1e-12))
    return {"closure": 0 if mode == "spread" else closing, "dual": closing, "ambiguous": ambiguous}


def _merge(intervals: list[tuple[float, float, bool]], tol: float) -> list[tuple[float, float, bool]]:  # fmt: skip
    """Join intervals that touch (within tol); the flag is ANDed (degenerate only if all are)."""
    out: list[tuple[float, float, bool]] = []
    for a, b, flag in sorted(intervals):
        if out and a <= out[-1][1] + tol:
            pa, pb, pf = out[-1]
            out[-1] = (pa, max(pb, b), pf and flag)
        else:
            out.append((a, b, flag))
    return out


def _ray_sections(
    sides: Sequence[tuple[Array, Array, float]], theta: float, perimeter: float
) -> tuple[list[tuple[float, float]], list[bool]]:
    """Graspable sections seen from R = (0, 0) with inner normal +y (README, "sections").

    ``sides``: (start vertex, end vertex, CCW distance of the start from R) of every side
    but R's own, in CCW order, all in the upper half-plane. The ray from R at angle w to +x
    (w in [0, pi]) is inside R's double cone iff ``|w - pi/2| < theta``, and inside the
    double cone of side k (inner normal at angle ``nu_k``) iff the line angle between w and
    nu_k is < theta; the ray meets side k for w between the angles of its ends.
    """
    pieces: list[tuple[float, float, bool]] = []
    for v0, v1, s0 in sides:
        e = v1 - v0
        length = float(np.hypot(*e))
        e = e / length
        nu = np.array([-e[1], e[0]])  # inner normal of a CCW side
        nu_ang = math.atan2(nu[1], nu[0])
        w0, w1 = math.atan2(v0[1], v0[0]), math.atan2(v1[1], v1[0])
        w0, w1 = (0.0 if abs(w0) < 1e-15 else w0), (math.pi if w1 < -1e-15 else w1)
        # Line angle between the normals, for the wrapped (GSI degenerate) flag.
        psi = abs(nu_ang % math.pi - math.pi / 2)
        wraps = psi + theta >= math.pi / 2
        lo_r, hi_r = math.pi / 2 - theta, math.pi / 2 + theta
        for k in range(-3, 4):
            c = nu_ang + k * math.pi
            lo, hi = max(lo_r, c - theta, w0), min(hi_r, c + theta, w1)
            if hi <= lo:
                continue

            def dist(w: float, v0: Array = v0, e: Array = e, nu: Array = nu, s0: float = s0) -> float:  # fmt: skip
                u = np.array([math.cos(w), math.sin(w)])
                t = float(v0 @ nu) / float(u @ nu)
                return s0 + float((t * u - v0) @ e)

            pieces.append((dist(lo), dist(hi), wraps))
    merged = [m for m in _merge(pieces, 1e-9 * perimeter) if m[1] - m[0] > 1e-9 * perimeter]
    # (a ray exactly along a cone edge through a vertex touches at one point: no section)
    return [(a, b) for a, b, _ in merged], [f for _, _, f in merged]


def regular_polygon(n: int, circumradius: float = 2.0, *, name: str | None = None) -> Shape:
    """The regular n-gon of :func:`dualgrasp.geometry.shapes.builtin`'s kind, with ``s = 0`` at the
    midpoint of its first side (vertices at angles 2 pi k / n).

    Examples
    --------
    >>> h = regular_polygon(6)
    >>> h.point(0.0).round(6).tolist(), h.normal(0.0).round(6).tolist()
    ([1.5, 0.866025], [-0.866025, -0.5])
    """
    v = [
        (circumradius * math.cos(2 * math.pi * k / n), circumradius * math.sin(2 * math.pi * k / n))
        for k in range(n)
    ]
    side = 2.0 * circumradius * math.sin(math.pi / n)
    return shapes.polygon(v, name=name or f"regular-{n}", start=side / 2.0)


def regular_polygon_sections(
    n: int, circumradius: float, half_angle_deg: float
) -> dict[str, list[Any]]:
    """Graspable sections of a regular n-gon from R at the midpoint of a side (by hand).

    In R's frame (R at the origin, its side along +x, interior above) the side length is
    ``L = 2 r sin(pi/n)``, side j (j = 1..n-1) runs from ``V_j`` in direction ``2 pi j/n``
    and its inner normal is at ``pi/2 + 2 pi j/n``. A ray from R at angle w is graspable on
    side j iff ``|w - pi/2| < theta`` and ``w`` is within theta of ``pi/2 + 2 pi j/n``
    modulo pi; side j is GSI-degenerate (wrapped) iff ``|c_j| + theta >= pi/2`` with
    ``c_j = 2 pi j/n`` wrapped to (-pi/2, pi/2]. Distances CCW from R: side j starts at
    ``L/2 + (j - 1) L``.

    Returns
    -------
    dict
        ``graspable_sections`` [[start, end], ...] and ``degenerate_sections`` [bool, ...].

    Examples
    --------
    >>> r = regular_polygon_sections(4, 2**0.5, 30.0)  # the square of side 2
    >>> [[round(a, 6), round(b, 6)] for a, b in r["graspable_sections"]], r["degenerate_sections"]
    ([[3.0, 5.0]], [False])
    """
    theta = math.radians(half_angle_deg)
    L = 2.0 * circumradius * math.sin(math.pi / n)
    verts = [np.array([L / 2.0, 0.0])]
    for k in range(1, n):
        verts.append(verts[-1] + L * np.array([math.cos(2 * math.pi * k / n), math.sin(2 * math.pi * k / n)]))  # fmt: skip
    verts.append(np.array([-L / 2.0, 0.0]))
    sides = [(verts[j - 1], verts[j], L / 2.0 + (j - 1) * L) for j in range(1, n)]
    sections, degenerate = _ray_sections(sides, theta, n * L)
    return {"graspable_sections": [[a, b] for a, b in sections], "degenerate_sections": degenerate}


def rectangle_sections(width: float, height: float, half_angle_deg: float) -> dict[str, list[Any]]:
    """Graspable sections of a W x H rectangle from R at the midpoint of a side of length H.

    R's side is the left one; CCW from R: H/2 down to the corner, the bottom (W), the right
    side (H, its midpoint at ``H/2 + W + H/2``), the top (W), back up. The opposite side is
    graspable for ``|y| < W tan(theta)`` (GSI ``(T - |y|/W)^2 / T``, :func:`rectangle_gsi`);
    bottom and top only for theta > 45 degrees, at ``cot(theta) < x' < tan(theta)`` (x' the
    distance from R's side, times H/2), and they are GSI-degenerate (normals at 90 degrees).

    Examples
    --------
    >>> r = rectangle_sections(4.0, 2.0, 60.0)
    >>> [[round(a, 4), round(b, 4)] for a, b in r["graspable_sections"]], r["degenerate_sections"]
    ([[1.5774, 2.7321], [5.0, 7.0], [9.2679, 10.4226]], [True, False, True])
    """
    W, H = float(width), float(height)
    theta = math.radians(half_angle_deg)
    # R's frame: R = (0, 0), its side along +x (CCW), the interior above (y in [0, W]).
    v = [np.array(p) for p in [(H / 2, 0.0), (H / 2, W), (-H / 2, W), (-H / 2, 0.0)]]
    sides = [(v[0], v[1], H / 2), (v[1], v[2], H / 2 + W), (v[2], v[3], H / 2 + W + H)]
    sections, degenerate = _ray_sections(sides, theta, 2 * (W + H))
    return {"graspable_sections": [[a, b] for a, b in sections], "degenerate_sections": degenerate}


def rectangle_gsi(width: float, half_angle_deg: float, offset: Any) -> Array:
    """GSI of R (a side's midpoint) with the point ``offset`` along the parallel side W away.

    ``psi = 0``, so the standardised P' equals R' and ``p = -b0 y / W``: eq. (5) gives
    ``(T - |y|/W)^2 / T`` for ``|y| < W T`` (T = tan theta), 0 beyond.

    Examples
    --------
    >>> rectangle_gsi(2.0, 20.0, [0.0, 0.5]).round(4).tolist()
    [0.364, 0.0357]
    """
    T = math.tan(math.radians(half_angle_deg))
    y = np.abs(np.asarray(offset, dtype=float))
    return np.where(y < width * T, (T - y / width) ** 2 / T, 0.0)


def disk_sections(radius: float, half_angle_deg: float) -> dict[str, list[Any]]:
    """Graspable and GSI > 0 sections of a disk from any contact (distances CCW from R).

    A partner at central angle g from R has chord angle ``|pi - g| / 2`` to both normals
    and normal lines ``|pi - g|`` apart: graspable iff ``|pi - g| < 2 theta``, wrapped iff
    ``|pi - g| + theta >= pi/2``.

    Examples
    --------
    >>> disk_sections(1.0, 45.0)["gsi_sections"][0] == [3 * math.pi / 4, 5 * math.pi / 4]
    True
    """
    theta = math.radians(half_angle_deg)
    h = min(2.0 * theta, math.pi)
    g = min(2.0 * theta, math.pi / 2 - theta)
    return {
        "graspable_sections": [[radius * (math.pi - h), radius * (math.pi + h)]],
        "degenerate_sections": [g <= 0.0],
        "gsi_sections": [[radius * (math.pi - g), radius * (math.pi + g)]] if g > 0 else [],
    }


def disk_gsi(half_angle_deg: float, central_angle: Any) -> Array:
    """GSI of two contacts of a disk at central angle g (eq. (5) worked out by hand).

    With x = |pi - g| (the angle between the normal lines; the line RP is at x/2 to both)
    and T = tan(theta), in units of b0: ``L0 = T + tan(theta - x)``,
    ``Lp1 = T - tan(x/2)``, ``L2 = tan(x + theta) + tan(theta - x)``,
    ``Lp2 = min(tan(x + theta) - tan(x/2), tan(theta - x) + tan(x/2))`` and
    ``GSI = (L0/2) (Lp1/T) (Lp2/(L2/2))``; 0 when ``x >= 2 theta`` (not graspable) or
    ``x + theta >= pi/2`` (wrapped).

    Examples
    --------
    >>> disk_gsi(30.0, [math.pi, 0.8 * math.pi]).round(6).tolist()
    [0.57735, 0.0212]
    """
    theta = math.radians(half_angle_deg)
    T = math.tan(theta)
    x = np.abs(math.pi - np.asarray(central_angle, dtype=float))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        L0 = T + np.tan(theta - x)
        Lp1 = T - np.tan(x / 2)
        L2 = np.tan(x + theta) + np.tan(theta - x)
        Lp2 = np.minimum(np.tan(x + theta) - np.tan(x / 2), np.tan(theta - x) + np.tan(x / 2))
        g = (L0 / 2) * (Lp1 / T) * (Lp2 / (L2 / 2))
    ok = (x < 2 * theta) & (x + theta < math.pi / 2) & (theta > 0)
    return np.where(ok, g, 0.0)


def ellipse_symmetric_margin(a: float, b: float, t: Any, half_angle_deg: float, axis: str) -> Array:
    """Force-closure margin (radians) of the pair of ellipse points mirrored about an axis.

    Points ``(a cos t, +-b sin t)`` (mirrored about the x-axis: vertical chord) have inner
    normals at ``atan((b/a) |cot t|)`` to the chord; points ``(+-a cos t, b sin t)``
    (mirrored about the y-axis: horizontal chord) at ``atan((a/b) |tan t|)``. The margin is
    theta minus that angle.

    Examples
    --------
    >>> float(ellipse_symmetric_margin(3.0, 2.0, math.pi / 2, 20.0, "x").round(12)) == round(math.radians(20), 12)
    True
    """
    theta = math.radians(half_angle_deg)
    t = np.asarray(t, dtype=float)
    with np.errstate(divide="ignore"):
        if axis == "x":
            ang = np.arctan((b / a) * np.abs(np.cos(t) / np.sin(t)))
        elif axis == "y":
            ang = np.arctan((a / b) * np.abs(np.tan(t)))
        else:
            raise InputError(f"axis must be 'x' or 'y', got {axis!r}")
    return theta - ang


def ellipse_point(a: float, b: float, t: Any) -> tuple[Array, Array]:
    """Point ``(a cos t, b sin t)`` and inner unit normal of an axis-aligned ellipse."""
    t = np.asarray(t, dtype=float)
    p = np.stack([a * np.cos(t), b * np.sin(t)], -1)
    n = -np.stack([np.cos(t) / a, np.sin(t) / b], -1)
    return p, n / np.linalg.norm(n, axis=-1, keepdims=True)


# ======================================================================================
# Results
# ======================================================================================


@dataclass(frozen=True)
class Check:
    """One expected value (or invariant) checked.

    Attributes
    ----------
    name : str
        ``<group>:<what>``, e.g. ``expected:paper-section5:gsi@60:optimal_gsi``.
    group : str
        What a fault report names: ``expected:<case>``, ``family:<kind>``,
        ``gsi-vs-closed-form``, ``crash``.
    passed : bool or None
        None: skipped (``detail`` says why).
    detail : str
    """

    name: str
    group: str
    passed: bool | None
    detail: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "name": self.name,
            "group": self.group,
            "passed": self.passed,
            "detail": self.detail,
        }


@dataclass(frozen=True)
class RunSummary:
    """One cross-check run (all pairs of a sampled shape, or an explicit pair list)."""

    name: str
    shape: str
    family: str
    half_angle_deg: float
    mode: str
    pairs: int
    methods: tuple[str, ...]
    causes: dict[str, int]
    unexplained: int
    seconds: float
    counted: bool = True
    examples: tuple[dict[str, Any], ...] = ()
    reproducer: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (only the causes that occur)."""
        d: dict[str, Any] = {
            "name": self.name,
            "shape": self.shape,
            "family": self.family,
            "half_angle_deg": self.half_angle_deg,
            "mode": self.mode,
            "pairs": self.pairs,
            "methods": list(self.methods),
            "causes": {k: v for k, v in self.causes.items() if v},
            "unexplained": self.unexplained,
            "seconds": round(self.seconds, 4),
        }
        if self.examples:
            d["examples"] = list(self.examples)
        if self.reproducer is not None:
            d["reproducer"] = self.reproducer
        return d


@dataclass(frozen=True)
class ProbeOutcome:
    """The probe (every case, a few random shapes, fast methods) run once."""

    pairs: int
    unexplained: int
    failed: tuple[Check, ...]
    crosscheck_runs_flagged: int
    seconds: float

    @property
    def flagged(self) -> bool:
        """Something fired: unexplained pairs or a failed check."""
        return self.unexplained > 0 or bool(self.failed)

    def groups(self) -> list[str]:
        """The checks that fired, by group (``crosscheck`` for unexplained disagreements)."""
        out = ["crosscheck"] if self.unexplained else []
        for c in self.failed:
            if c.group not in out:
                out.append(c.group)
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "pairs": self.pairs,
            "unexplained": self.unexplained,
            "failed_checks": len(self.failed),
            "fired": self.groups(),
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class FaultOutcome:
    """What the probe saw with one fault injected."""

    name: str
    description: str
    caught: bool
    caught_by: tuple[str, ...]
    unexplained: int
    failed_checks: int
    seconds: float
    first_failures: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """``{name, caught, caught_by, ...}`` as in ``dualgrasp verify --json``."""
        return {
            "name": self.name,
            "caught": self.caught,
            "caught_by": list(self.caught_by),
            "description": self.description,
            "unexplained": self.unexplained,
            "failed_checks": self.failed_checks,
            "first_failures": list(self.first_failures),
            "seconds": round(self.seconds, 3),
        }


@dataclass(frozen=True)
class CampaignResult:
    """The whole campaign.

    Attributes
    ----------
    pairs : int
        Distinct pairs cross-checked (sampled subsets re-checked by the solvers are not
        counted again; see ``pair_checks``).
    pair_checks : int
        Pairs summed over every cross-check run.
    methods : dict
        Pairs each method saw.
    causes : dict
        Disagreements per cause, summed over every run.
    unexplained : int
    checks : tuple of Check
        Every expected value and invariant checked (unfaulted).
    faults, equivalent : tuple of FaultOutcome
        The catalogue (each must be caught) and the equivalent mutants (none may be).
    control : ProbeOutcome
        The unfaulted probe: it must flag nothing, so each catch is the fault's doing.
    runs : tuple of RunSummary
    """

    seed: int
    quick: bool
    budget_s: float | None
    budget_hit: bool
    units_planned: int
    units_run: int
    pairs: int
    pair_checks: int
    methods: dict[str, int]
    causes: dict[str, int]
    unexplained: int
    checks: tuple[Check, ...]
    faults: tuple[FaultOutcome, ...]
    equivalent: tuple[FaultOutcome, ...]
    control: ProbeOutcome | None
    runs: tuple[RunSummary, ...]
    cases: tuple[dict[str, Any], ...]
    gsi_available: bool
    seconds: float
    phase_seconds: dict[str, float] = field(default_factory=dict)

    @property
    def failed_checks(self) -> list[Check]:
        """Expected values that did not hold."""
        return [c for c in self.checks if c.passed is False]

    @property
    def skipped_checks(self) -> list[Check]:
        """Checks that could not run (with the reason)."""
        return [c for c in self.checks if c.passed is None]

    @property
    def faults_caught(self) -> int:
        """Faults of the catalogue that were flagged."""
        return sum(f.caught for f in self.faults)

    @property
    def ok(self) -> bool:
        """0 unexplained, every expected value holds, every fault caught, no false alarm."""
        control_ok = self.control is None or not self.control.flagged
        return (
            self.unexplained == 0
            and not self.failed_checks
            and all(f.caught for f in self.faults)
            and not any(f.caught for f in self.equivalent)
            and control_ok
        )

    def to_dict(self, *, runs: bool = True) -> dict[str, Any]:
        """The JSON document of ``dualgrasp verify --json``."""
        d: dict[str, Any] = {
            "ok": self.ok,
            "seed": self.seed,
            "quick": self.quick,
            "budget_s": self.budget_s,
            "budget_hit": self.budget_hit,
            "units": {"planned": self.units_planned, "run": self.units_run},
            "pairs": self.pairs,
            "pair_checks": self.pair_checks,
            "methods": dict(self.methods),
            "causes": dict(self.causes),
            "unexplained": self.unexplained,
            "checks": {
                "total": len(self.checks),
                "passed": sum(c.passed is True for c in self.checks),
                "failed": len(self.failed_checks),
                "skipped": len(self.skipped_checks),
                "failures": [c.to_dict() for c in self.failed_checks],
                "skipped_reasons": sorted({c.detail for c in self.skipped_checks}),
            },
            "faults": [f.to_dict() for f in self.faults],
            "faults_caught": self.faults_caught,
            "equivalent_faults": [f.to_dict() for f in self.equivalent],
            "control": None if self.control is None else self.control.to_dict(),
            "cases": list(self.cases),
            "gsi_available": self.gsi_available,
            "seconds": round(self.seconds, 3),
            "phase_seconds": {k: round(v, 3) for k, v in self.phase_seconds.items()},
        }
        if runs:
            d["runs"] = [r.to_dict() for r in self.runs]
        return d


# ======================================================================================
# The tally: what every run and check adds up to
# ======================================================================================


class _Tally:
    def __init__(self) -> None:
        self.pairs = 0
        self.pair_checks = 0
        self.methods: dict[str, int] = {}
        self.causes: dict[str, int] = {}
        self.runs: list[RunSummary] = []
        self.checks: list[Check] = []

    @property
    def unexplained(self) -> int:
        return sum(r.unexplained for r in self.runs)

    def add_run(self, cc: Any, *, name: str, family: str, counted: bool = True, shape: Shape | None = None) -> RunSummary:  # fmt: skip
        causes = cc.causes()
        examples: tuple[dict[str, Any], ...] = ()
        reproducer = None
        if cc.unexplained:
            examples = _unexplained_examples(cc)
            if shape is not None:
                reproducer = {
                    "shape": shape_to_dict(shape),
                    "half_angle_deg": cc.half_angle_deg,
                    "mode": cc.mode,
                    "samples": cc.samples,
                }
        r = RunSummary(
            name=name,
            shape=cc.shape,
            family=family,
            half_angle_deg=float(cc.half_angle_deg),
            mode=cc.mode,
            pairs=cc.pairs,
            methods=tuple(cc.methods),
            causes=causes,
            unexplained=cc.unexplained,
            seconds=float(sum(cc.seconds().values())),
            counted=counted,
            examples=examples,
            reproducer=reproducer,
        )
        self.runs.append(r)
        if counted:
            self.pairs += cc.pairs
        self.pair_checks += cc.pairs
        for m in cc.methods:
            self.methods[m] = self.methods.get(m, 0) + cc.pairs
        for k, v in causes.items():
            self.causes[k] = self.causes.get(k, 0) + v
        if cc.unexplained:
            log.debug("%s: %d unexplained disagreements", name, cc.unexplained)
        return r

    def check(self, name: str, group: str, passed: bool | None, detail: str = "") -> Check:
        c = Check(name, group, None if passed is None else bool(passed), detail)
        self.checks.append(c)
        if c.passed is False:
            log.debug("check failed: %s (%s)", name, detail)
        return c


def _unexplained_examples(cc: Any, limit: int = EXAMPLES) -> tuple[dict[str, Any], ...]:
    """The first unexplained pairs: indices, arc lengths, every method's verdict, margins."""
    from dualgrasp.compare.crosscheck import CAUSES

    def num(x: float) -> float | None:
        return float(x) if math.isfinite(x) else None

    out = []
    for k in np.flatnonzero(cc.cause == CAUSES.index("unexplained"))[:limit].tolist():
        out.append({
            "pair": k,
            "i": int(cc.i[k]),
            "j": int(cc.j[k]),
            "s1": num(cc.s1[k]),
            "s2": num(cc.s2[k]),
            "verdicts": {m: int(mv.verdict[k]) for m, mv in cc.methods.items()},
            "margin_rad": num(cc.margin_rad[k]),
            "dual_margin_rad": num(cc.dual_margin_rad[k]),
        })  # fmt: skip
    return tuple(out)


def shape_to_dict(shape: Shape) -> dict[str, Any]:
    """A JSON shape (``io.shape_from_dict`` reads it back) for reproducers and cases."""
    d: dict[str, Any] = {"name": shape.name, "kind": shape.kind}
    d.update(shape.params)
    d["start"] = float(shape.start)
    return d


def _gsi_module() -> tuple[Any, str]:
    """``dualgrasp.dual.gsi`` if it can be imported, else (None, why)."""
    try:
        from dualgrasp.dual import gsi
    except ImportError as exc:  # being written by another engineer, or broken
        return None, f"dualgrasp.dual.gsi is not available ({exc})"
    if not hasattr(gsi, "gsi_curve") or not hasattr(gsi, "gsi_pairs"):
        return None, "dualgrasp.dual.gsi has no gsi_curve/gsi_pairs"
    return gsi, ""


# ======================================================================================
# Cases as data
# ======================================================================================


@dataclass(frozen=True)
class Case:
    """A verification case read from ``src/dualgrasp/verify/cases``.

    Attributes
    ----------
    name : str
    source : dict
        ``{"kind": "paper" | "spec" | "hand" | "family" | "reference", "ref": ...}``.
    shape : str or dict
        A built-in name or an inline JSON shape (``io.shape_from_dict``).
    angles : tuple of float
        Half-angles in degrees of the case's cross-checks.
    mode : str
    expected : dict
        ``crosscheck``, ``gsi``, ``pairs``, ``segments`` sections (see README).
    file : str
    """

    name: str
    source: dict[str, Any]
    shape: Any
    angles: tuple[float, ...]
    mode: str
    expected: dict[str, Any]
    file: str = ""
    description: str = ""

    def load_shape(self) -> Shape | None:
        """The case's shape (None for cases of explicit contact pairs only)."""
        if self.shape is None:
            return None
        if isinstance(self.shape, str):
            return load_shape(self.shape)
        if isinstance(self.shape, dict):
            return shape_from_dict(self.shape, source={"type": "case", "case": self.name})
        raise InputError(f"case {self.name}: shape must be a built-in name or a JSON shape")

    def to_dict(self) -> dict[str, Any]:
        """The case as its JSON file holds it."""
        return {
            "name": self.name,
            "description": self.description,
            "source": dict(self.source),
            "shape": self.shape,
            "angles": list(self.angles),
            "mode": self.mode,
            "expected": self.expected,
        }


def cases_dir(directory: str | os.PathLike[str] | None = None) -> Path:
    """Where the cases are: ``directory``, ``$DUALGRASP_CASES``, or the package's own
    ``dualgrasp/verify/cases`` (installed with the package, so a wheel carries them).

    Raises
    ------
    InputError
        When the directory given (or named by the environment variable) does not exist.
    """
    if directory is not None:
        c = Path(directory)
    elif os.environ.get(CASES_ENV):
        c = Path(os.environ[CASES_ENV])
    else:
        c = Path(__file__).resolve().parent / "cases"
    if not c.is_dir():
        raise InputError(f"verification cases not found (looked in {c}); pass --cases DIR")
    return c


def _case_from(data: Any, file: str) -> Case:
    if not isinstance(data, dict):
        raise InputError(f"{file}: a case must be a JSON object")
    for key in ("name", "source", "shape", "expected"):
        if key not in data:
            raise InputError(f"{file}: case {data.get('name', '?')!r} has no {key!r}")
    source = data["source"]
    if isinstance(source, str):
        source = {"kind": "other", "ref": source}
    angles = data.get("angles", [])
    if not isinstance(angles, list) or not all(isinstance(a, int | float) for a in angles):
        raise InputError(f"{file}: case {data['name']!r}: angles must be a list of numbers")
    return Case(
        name=str(data["name"]),
        source=dict(source),
        shape=data["shape"],
        angles=tuple(float(a) for a in angles),
        mode=str(data.get("mode", "any")),
        expected=dict(data["expected"]),
        file=file,
        description=str(data.get("description", "")),
    )


def load_cases(directory: str | os.PathLike[str] | None = None) -> list[Case]:
    """Every case of the cases directory (a file holds one case or a list of them).

    Examples
    --------
    >>> cases = load_cases()
    >>> {c.source["kind"] for c in cases} >= {"paper", "spec", "hand", "family"}
    True
    """
    d = cases_dir(directory)
    out: list[Case] = []
    for path in sorted(d.glob("*.json")):
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as exc:
            raise InputError(f"{path}: cannot read the case file: {exc}") from None
        items = data if isinstance(data, list) else [data]
        out.extend(_case_from(item, path.name) for item in items)
    names = [c.name for c in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise InputError(f"duplicate case names: {', '.join(sorted(dup))}")
    return out


def _key(angle: float) -> str:
    return f"{float(angle):g}"


def _close(x: Any, y: Any, tol: float) -> bool:
    try:
        return bool(abs(float(x) - float(y)) <= tol)
    except (TypeError, ValueError):
        return False


def _sections_close(got: Sequence[Sequence[float]], want: Sequence[Sequence[float]], tol: float) -> bool:  # fmt: skip
    return len(got) == len(want) and all(
        _close(a, c, tol) and _close(b, d, tol) for (a, b), (c, d) in zip(got, want, strict=True)
    )


def _fmt_sections(secs: Sequence[Sequence[float]]) -> str:
    return "[" + ", ".join(f"[{a:.6g}, {b:.6g}]" for a, b in secs) + "]"


def run_case(
    case: Case,
    tally: _Tally | None = None,
    *,
    solvers: bool = True,
    counted: bool = True,
    light: bool = False,
) -> list[Check]:
    """Check one case's expected values; returns its checks (also added to ``tally``).

    Parameters
    ----------
    case : Case
    solvers : bool
        Run the case's cross-checks with the methods it lists (False: the fast methods
        only, as the fault probe does).
    light : bool
        The fault probe's version: each all-pairs cross-check at its first mode and first
        two angles only (every other expected value is checked in full).

    Examples
    --------
    >>> case = next(c for c in load_cases() if c.name == "spec-fig2-fig4")
    >>> all(c.passed for c in run_case(case))
    True
    """
    tally = _Tally() if tally is None else tally
    start = len(tally.checks)
    group = f"expected:{case.name}"
    try:
        shape = case.load_shape()
    except DualGraspError as exc:
        tally.check(f"{group}:shape", group, False, f"cannot build the shape: {exc}")
        return tally.checks[start:]
    ex = case.expected
    sections = (
        ("crosscheck", _case_crosscheck),
        ("pairs", _case_pairs),
        ("segments", _case_segments),
        ("gsi", _case_gsi),
        ("gsi_values", _case_gsi_values),
        ("table", _case_table),
    )
    for key, fn in sections:
        if key not in ex:
            continue
        try:
            if key == "crosscheck":
                _case_crosscheck(case, shape, ex[key], tally, group, solvers=solvers, counted=counted, light=light)  # fmt: skip
            else:
                fn(case, shape, ex[key], tally, group, solvers=solvers, counted=counted)
        except Exception as exc:  # noqa: BLE001 - a crash is a failed check, reported
            tally.check(f"{group}:{key}:crash", group, False, f"{type(exc).__name__}: {exc}")
    return tally.checks[start:]


def _case_crosscheck(case: Case, shape: Shape, spec: Mapping[str, Any], tally: _Tally, group: str, *, solvers: bool, counted: bool, light: bool = False) -> None:  # fmt: skip
    from dualgrasp.compare.crosscheck import crosscheck

    samples = int(spec.get("samples", 200))
    methods = list(spec.get("methods", FAST_METHODS))
    if not solvers:
        methods = [m for m in methods if m in FAST_METHODS] or list(FAST_METHODS)
    modes = list(spec.get("modes", [case.mode]))
    angles = list(spec.get("angles", list(case.angles)))
    if light:
        modes, angles = modes[:1], angles[:2]
    for mode in modes:
        for angle in angles:
            tag = f"{group}:crosscheck@{_key(angle)}/{mode}"
            cc = crosscheck(shape, angle, samples=samples, mode=mode, methods=methods)
            tally.add_run(cc, name=tag, family=f"case:{case.name}", counted=counted, shape=shape)
            k = f"{_key(angle)}/{mode}"
            counts = spec.get("counts", {}).get(k)
            if counts is not None:
                got = cc.method_counts()
                for method, want in counts.items():
                    if method not in got:
                        continue
                    have = got[method]["closure"]
                    tally.check(
                        f"{tag}:{method}_closure", group, have == want,
                        f"{method}: {have} closure pairs, expected {want} (hand count)",
                    )  # fmt: skip
            causes = spec.get("causes", {}).get(k)
            if causes is not None:
                got_c = cc.causes()
                for cause, want in causes.items():
                    tally.check(
                        f"{tag}:cause_{cause}", group, got_c.get(cause, 0) == want,
                        f"{cause}: {got_c.get(cause, 0)} pairs, expected {want}",
                    )  # fmt: skip
            at_least = spec.get("causes_at_least", {}).get(k)
            if at_least is not None:
                got_c = cc.causes()
                for cause, want in at_least.items():
                    tally.check(
                        f"{tag}:cause_{cause}_min", group, got_c.get(cause, 0) >= want,
                        f"{cause}: {got_c.get(cause, 0)} pairs, expected at least {want}",
                    )  # fmt: skip
            allowed = spec.get("allowed_causes")
            if allowed is not None:
                extra = {c: n for c, n in cc.causes().items() if n and c not in allowed}
                tally.check(
                    f"{tag}:allowed_causes", group, not extra,
                    f"causes outside {allowed}: {extra}" if extra else f"only {allowed}",
                )  # fmt: skip


def _pair_arrays(shape: Shape, pairs: Sequence[Mapping[str, Any]]) -> tuple[Array, Array, Array, Array]:  # fmt: skip
    p1, n1, p2, n2 = [], [], [], []
    for p in pairs:
        if "s1" in p:
            if shape is None:
                raise InputError(f"pair {p.get('name', '?')}: arc lengths need a shape")
            c = contacts.at(shape, [p["s1"], p["s2"]])
            if bool(c.corner.any()):
                raise InputError(f"pair {p.get('name', '?')}: a contact sits on a corner")
            a, na, b, nb = c.p[0], c.n[0], c.p[1], c.n[1]
        else:
            a, na, b, nb = (np.asarray(p[k], dtype=float) for k in ("p1", "n1", "p2", "n2"))
        p1.append(a)
        n1.append(na / np.hypot(*na))
        p2.append(b)
        n2.append(nb / np.hypot(*nb))
    return np.array(p1), np.array(n1), np.array(p2), np.array(n2)


def _case_pairs(case: Case, shape: Shape, spec: Mapping[str, Any], tally: _Tally, group: str, *, solvers: bool, counted: bool) -> None:  # fmt: skip
    """Explicit pairs: verdicts of each method, margins, causes, dual points, GSI."""
    from dualgrasp.compare.crosscheck import crosscheck

    items = list(spec["items"])
    methods = list(spec.get("methods", SOLVER_METHODS))
    if not solvers:
        methods = [m for m in methods if m in FAST_METHODS] or list(FAST_METHODS)
    gsi, why = _gsi_module()
    by_run: dict[tuple[float, str], list[int]] = {}
    for k, item in enumerate(items):
        by_run.setdefault((float(item["angle"]), item.get("mode", case.mode)), []).append(k)
    for (angle, mode), idx in by_run.items():
        sel = [items[k] for k in idx]
        p1, n1, p2, n2 = _pair_arrays(shape, sel)
        cp = ContactPairs.from_arrays(p1, n1, p2, n2, source=case.name)
        cc = crosscheck(cp, angle, mode=mode, methods=methods)
        tag = f"{group}:pairs@{_key(angle)}/{mode}"
        tally.add_run(cc, name=tag, family=f"case:{case.name}", counted=counted)
        theta = math.radians(angle)
        lit = dual.dual_test(p1, n1, p2, n2, theta)
        names = cc.cause_names()
        g = gsi.gsi_pairs(p1, n1, p2, n2, theta) if gsi is not None else None
        for row, item in enumerate(sel):
            label = f"{tag}:{item.get('name', row)}"
            want = item.get("expect", {})
            for method, v in want.get("verdicts", {}).items():
                if method not in cc.methods:
                    continue
                have = int(cc.methods[method].verdict[row])
                ok = have == (-1 if v is None else int(bool(v)))
                tally.check(
                    f"{label}:{method}", group, ok, f"{method} verdict {have}, expected {v}"
                )
            if "closure" in want:
                v = want["closure"]
                have = int(cc.methods["closed_form"].verdict[row])
                tally.check(f"{label}:closure", group, have == int(bool(v)), f"closed form {have}, expected {v}")  # fmt: skip
            if "dual" in want:
                have_d = bool(lit.verdict[row]) and int(lit.status[row]) == 0
                tally.check(f"{label}:dual", group, have_d == bool(want["dual"]), f"dual {have_d}, expected {want['dual']}")  # fmt: skip
            if "margin_deg" in want:
                m = math.degrees(float(cc.margin_rad[row]))
                tol = float(want.get("tol_deg", 1e-6))
                tally.check(f"{label}:margin", group, _close(m, want["margin_deg"], tol), f"margin {m:.9g} deg, expected {want['margin_deg']}")  # fmt: skip
            if "margin_rad" in want:
                m = float(cc.margin_rad[row])
                tol = float(want.get("tol_rad", 1e-9))
                tally.check(f"{label}:margin", group, _close(m, want["margin_rad"], tol), f"margin {m:.12g} rad, expected {want['margin_rad']}")  # fmt: skip
            if "dual_margin_deg" in want:
                m = math.degrees(float(cc.dual_margin_rad[row]))
                tol = float(want.get("tol_deg", 1e-6))
                tally.check(f"{label}:dual_margin", group, _close(m, want["dual_margin_deg"], tol), f"dual margin {m:.9g} deg, expected {want['dual_margin_deg']}")  # fmt: skip
            if "cause" in want:
                tally.check(f"{label}:cause", group, names[row] == want["cause"], f"cause {names[row]}, expected {want['cause']}")  # fmt: skip
            if "dual_point" in want:
                pt = lit.point[row]
                tol = float(want.get("tol", 1e-9))
                ok = all(_close(a, b, tol) for a, b in zip(pt, want["dual_point"], strict=True))
                tally.check(f"{label}:dual_point", group, ok, f"dual point {pt.tolist()}, expected {want['dual_point']}")  # fmt: skip
            if "dual_point_at_end" in want:
                # The intersection point is an end of R' (B and D of Fig. 2 touch its ends).
                pt, ends = lit.point[row], lit.base_segment[row]
                d = float(np.min(np.hypot(*(ends - pt).T)))
                ok = (d <= 1e-9) == bool(want["dual_point_at_end"])
                tally.check(f"{label}:dual_point_at_end", group, ok, f"distance to R''s nearer end {d:.3g}")  # fmt: skip
            if "gsi" in want:
                if g is None:
                    tally.check(f"{label}:gsi", group, None, f"skipped: {why}")
                else:
                    tol = float(want.get("tol_gsi", 1e-9))
                    have_g = float(g.gsi[row])
                    tally.check(f"{label}:gsi", group, _close(have_g, want["gsi"], tol), f"GSI {have_g:.9g}, expected {want['gsi']}")  # fmt: skip
            if "wrapped" in want and g is not None:
                tally.check(f"{label}:wrapped", group, bool(g.wrapped[row]) == bool(want["wrapped"]), f"wrapped {bool(g.wrapped[row])}, expected {want['wrapped']}")  # fmt: skip
            if "graspable" in want and g is not None:
                tally.check(f"{label}:graspable", group, bool(g.graspable[row]) == bool(want["graspable"]), f"GSI graspable {bool(g.graspable[row])}, expected {want['graspable']}")  # fmt: skip


def _case_segments(case: Case, shape: Shape, spec: Sequence[Mapping[str, Any]], tally: _Tally, group: str, *, solvers: bool, counted: bool) -> None:  # fmt: skip
    """Dual segments of single cones (Fig. 4): ends compared as a set."""
    for k, item in enumerate(spec):
        label = f"{group}:segment:{item.get('name', k)}"
        seg = dual.cone_segment([item["X"]], [item["n"]], math.radians(item["angle"]))[0]
        want = np.asarray(item["ends"], dtype=float)
        tol = float(item.get("tol", 1e-4))
        direct = np.max(np.abs(seg - want))
        swapped = np.max(np.abs(seg[::-1] - want))
        ok = min(direct, swapped) <= tol
        tally.check(label, group, ok, f"ends {seg.round(6).tolist()}, expected {want.tolist()}")
        if "ratio" in item:  # h = a / b of the ends, unchanged by translation (Fig. 4)
            with np.errstate(divide="ignore", invalid="ignore"):
                h = np.sort(np.abs(seg[:, 0] / seg[:, 1]))
            ok = bool(np.all(np.abs(h - item["ratio"]) <= tol))
            tally.check(f"{label}:ratio", group, ok, f"|a/b| = {h.round(6).tolist()}, expected {item['ratio']}")  # fmt: skip


def _case_gsi(case: Case, shape: Shape, spec: Sequence[Mapping[str, Any]], tally: _Tally, group: str, *, solvers: bool, counted: bool) -> None:  # fmt: skip
    """GSI curves from a base point: OGP, sections, degenerate sections, jumps."""
    gsi, why = _gsi_module()
    for item in spec:
        angle = float(item["angle"])
        label = f"{group}:gsi@{_key(angle)}"
        if gsi is None:
            tally.check(label, group, None, f"skipped: {why}")
            continue
        tol = float(item.get("tol", 1e-6))
        c = gsi.gsi_curve(shape, angle, base=float(item.get("base", 0.0)), samples=int(item.get("samples", 2000)))  # fmt: skip
        want = item["expect"]
        if "optimal_s" in want:
            tally.check(f"{label}:optimal_s", group, _close(c.optimal_s, want["optimal_s"], float(item.get("tol_s", tol))), f"OGP at {c.optimal_s:.6g}, expected {want['optimal_s']}")  # fmt: skip
        if "optimal_gsi" in want:
            tally.check(f"{label}:optimal_gsi", group, _close(c.optimal_gsi, want["optimal_gsi"], float(item.get("tol_gsi", tol))), f"OGP GSI {c.optimal_gsi:.6g}, expected {want['optimal_gsi']}" + (f" (paper: {item['paper']['optimal_gsi']})" if "paper" in item else ""))  # fmt: skip
        for key in ("graspable_sections", "gsi_sections"):
            if key in want:
                got = [list(x) for x in getattr(c, key)]
                tally.check(f"{label}:{key}", group, _sections_close(got, want[key], tol), f"{_fmt_sections(got)}, expected {_fmt_sections(want[key])}")  # fmt: skip
        if "degenerate_sections" in want:
            got_d = c.degenerate_sections()
            tally.check(f"{label}:degenerate_sections", group, got_d == list(want["degenerate_sections"]), f"{got_d}, expected {want['degenerate_sections']}")  # fmt: skip
        if "discontinuities" in want:
            got_j = [d.to_dict() for d in c.discontinuities]
            w = want["discontinuities"]
            tj = float(item.get("tol_jump", item.get("tol_gsi", tol)))
            ok = len(got_j) == len(w) and all(
                _close(a["s"], b["s"], tol) and _close(a["before"], b["before"], tj) and _close(a["after"], b["after"], tj)
                for a, b in zip(got_j, w, strict=True)
            )  # fmt: skip
            tally.check(f"{label}:discontinuities", group, ok, f"{[(round(d['s'], 4), round(d['before'], 4), round(d['after'], 4)) for d in got_j]}, expected {[(d['s'], d['before'], d['after']) for d in w]}")  # fmt: skip
        if "perimeter" in want:
            tally.check(f"{label}:perimeter", group, _close(c.perimeter, want["perimeter"], float(item.get("tol_s", tol))), f"perimeter {c.perimeter:.6g}")  # fmt: skip
        if "corners" in want:
            got_c = c.corners.tolist()
            ok = len(got_c) == len(want["corners"]) and all(_close(a, b, float(item.get("tol_s", tol))) for a, b in zip(got_c, want["corners"], strict=True))  # fmt: skip
            tally.check(f"{label}:corners", group, ok, f"corners {[round(x, 4) for x in got_c]}")


def _case_gsi_values(case: Case, shape: Shape, spec: Sequence[Mapping[str, Any]], tally: _Tally, group: str, *, solvers: bool, counted: bool) -> None:  # fmt: skip
    """GSI, graspable and wrapped at given CCW distances from a base point."""
    gsi, why = _gsi_module()
    for item in spec:
        angle = float(item["angle"])
        label = f"{group}:gsi_values@{_key(angle)}"
        if gsi is None:
            tally.check(label, group, None, f"skipped: {why}")
            continue
        base = float(item.get("base", 0.0))
        s = np.asarray(item["s"], dtype=float)
        keep = np.ones(len(s), dtype=bool)
        if shape.corners.size and "corner_clearance" in item:
            # Reference points within a sampling step of a corner are compared off it.
            rel = np.mod(shape.corners - base, shape.perimeter)
            keep = np.min(np.abs(s[:, None] - rel[None, :]), axis=1) > float(item["corner_clearance"])  # fmt: skip
        pb, nb, _ = shape.evaluate(np.full(len(s), base))
        po, no, _ = shape.evaluate(base + s)
        r = gsi.gsi_pairs(pb, nb, po, no, math.radians(angle))
        tol = float(item.get("tol", 1e-6))
        if "gsi" in item:
            err = np.abs(r.gsi - np.asarray(item["gsi"]))[keep]
            worst = float(err.max()) if err.size else 0.0
            tally.check(f"{label}:gsi", group, worst <= tol, f"{int(keep.sum())} points, largest GSI difference {worst:.3g} (tol {tol:g})")  # fmt: skip
        for key in ("graspable", "wrapped"):
            if key in item:
                bad = (np.asarray(getattr(r, key)) != np.asarray(item[key], dtype=bool))[keep]
                tally.check(f"{label}:{key}", group, not bad.any(), f"{int(bad.sum())} of {int(keep.sum())} points differ")  # fmt: skip


def _case_table(case: Case, shape: Shape | None, spec: Mapping[str, Any], tally: _Tally, group: str, *, solvers: bool, counted: bool) -> None:  # fmt: skip
    """A table of contact pairs with margins (an independent implementation's values):
    columns ``x1 y1 nx1 ny1 x2 y2 nx2 ny2 half_angle_deg squeeze_margin_rad
    spread_margin_rad dual_margin_rad``; every mode's margin and verdicts compared."""
    from dualgrasp.compare.crosscheck import crosscheck

    cols = list(spec["columns"])
    rows = np.asarray(spec["rows"], dtype=float)
    col = {c: rows[:, k] for k, c in enumerate(cols)}
    tol = float(spec.get("tol_rad", 1e-9))
    methods = list(spec.get("methods", SOLVER_METHODS))
    if not solvers:
        methods = [m for m in methods if m in FAST_METHODS] or list(FAST_METHODS)
    for angle in np.unique(col["half_angle_deg"]):
        sel = col["half_angle_deg"] == angle
        p1 = np.stack([col["x1"][sel], col["y1"][sel]], 1)
        n1 = np.stack([col["nx1"][sel], col["ny1"][sel]], 1)
        p2 = np.stack([col["x2"][sel], col["y2"][sel]], 1)
        n2 = np.stack([col["nx2"][sel], col["ny2"][sel]], 1)
        cp = ContactPairs.from_arrays(p1, n1, p2, n2, source=case.name)
        sq, sp, du = (col[f"{k}_margin_rad"][sel] for k in ("squeeze", "spread", "dual"))
        for mode in spec.get("modes", ["any", "squeeze", "spread"]):
            want = {"any": np.maximum(sq, sp), "squeeze": sq, "spread": sp}[mode]
            tag = f"{group}:table@{_key(angle)}/{mode}"
            cc = crosscheck(cp, float(angle), mode=mode, methods=methods)
            tally.add_run(cc, name=tag, family=f"case:{case.name}", counted=counted)
            err = float(np.max(np.abs(cc.margin_rad - want)))
            tally.check(f"{tag}:margin", group, err <= tol, f"{int(sel.sum())} pairs, largest margin difference {err:.3g} rad")  # fmt: skip
            derr = float(np.max(np.abs(cc.dual_margin_rad - du)))
            tally.check(f"{tag}:dual_margin", group, derr <= tol, f"largest dual margin difference {derr:.3g} rad")  # fmt: skip
            clear = np.abs(want) > cc.band
            for method, mv in cc.methods.items():
                ref = (du if get_method(method).sign_blind else want) > 0
                bad = int(np.count_nonzero(clear & (np.abs(du) > cc.band) & ((mv.verdict == 1) != ref)))  # fmt: skip
                tally.check(f"{tag}:{method}", group, bad == 0, f"{method}: {bad} verdicts differ from the table's margins")  # fmt: skip


# ======================================================================================
# Random shapes
# ======================================================================================

FAMILIES: tuple[str, ...] = ("convex", "star", "ellipse", "superellipse", "spline", "comb")


def _gapped_angles(rng: np.random.Generator, k: int, min_gap: float) -> Array:
    gaps = min_gap + (2.0 * math.pi - k * min_gap) * rng.dirichlet(np.full(k, 2.0))
    return rng.uniform(0.0, 2.0 * math.pi) + np.concatenate([[0.0], np.cumsum(gaps)[:-1]])


def _place(v: Array, rng: np.random.Generator) -> Array:
    """Random rotation, scale (0.5 to 8 across) and offset (within 8 of the origin)."""
    a = rng.uniform(0.0, 2.0 * math.pi)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    span = float(np.max(np.ptp(v, axis=0)))
    scale = math.exp(rng.uniform(math.log(0.5), math.log(8.0))) / span
    return (v @ rot.T) * scale + rng.uniform(-8.0, 8.0, 2)


def random_shape(rng: np.random.Generator, family: str, name: str | None = None) -> Shape:
    """A random shape of a family (deterministic for a given generator state).

    Families: ``convex`` (3 to 12 vertices on an ellipse), ``star`` (star-shaped, 5 to 16
    vertices, radii 0.3 to 1), ``ellipse``, ``superellipse`` (n from 2 to 10), ``spline``
    (through 4 to 9 star-shaped points), ``comb`` (2 to 5 teeth); each randomly rotated,
    scaled (0.5 to 8 across) and moved (within 8 of the origin).

    Examples
    --------
    >>> s = random_shape(np.random.default_rng(0), "comb")
    >>> s.kind, s.convex
    ('polygon', False)
    """
    label = name or family
    if family == "convex":
        k = int(rng.integers(3, 13))
        t = _gapped_angles(rng, k, 0.12)
        aspect = rng.uniform(0.3, 1.0)
        v = np.stack([np.cos(t), aspect * np.sin(t)], -1)
        return shapes.polygon(_place(v, rng), name=label)
    if family == "star":
        k = int(rng.integers(5, 17))
        t = _gapped_angles(rng, k, 0.08)
        r = rng.uniform(0.3, 1.0, k)
        v = np.stack([r * np.cos(t), r * np.sin(t)], -1)
        return shapes.polygon(_place(v, rng), name=label)
    if family in ("ellipse", "superellipse"):
        a = math.exp(rng.uniform(math.log(0.5), math.log(6.0)))
        b = a * rng.uniform(0.2, 1.0)
        center = rng.uniform(-8.0, 8.0, 2)
        rot = rng.uniform(0.0, 360.0)
        if family == "ellipse":
            return shapes.ellipse(a, b, center=center, rotation_deg=rot, name=label)
        n = rng.uniform(2.0, 10.0)
        return shapes.superellipse(a, b, n, center=center, rotation_deg=rot, name=label)
    if family == "spline":
        for _ in range(50):
            k = int(rng.integers(4, 10))
            t = _gapped_angles(rng, k, 0.3)
            r = rng.uniform(0.55, 1.0, k)
            v = _place(np.stack([r * np.cos(t), r * np.sin(t)], -1), rng)
            try:
                return shapes.spline(v, name=label)
            except ShapeError:
                continue
        return shapes.builtin("blob")
    if family == "comb":
        teeth = int(rng.integers(2, 6))
        w, g = rng.uniform(0.3, 1.5), rng.uniform(0.2, 1.5)
        h, depth = rng.uniform(0.2, 2.0), rng.uniform(0.3, 3.0)
        v = shapes.comb_vertices(teeth, w, g, h, depth)
        return shapes.polygon(_place(np.array(v), rng), name=label)
    raise InputError(f"unknown random shape family {family!r} (known: {', '.join(FAMILIES)})")


def _random_angle(rng: np.random.Generator) -> float:
    """Half-angles from tiny (0.5 degrees) to large (80): half log-uniform, half uniform."""
    if rng.random() < 0.5:
        return round(math.exp(rng.uniform(math.log(0.5), math.log(80.0))), 4)
    return round(rng.uniform(5.0, 80.0), 4)


@dataclass(frozen=True, eq=False)
class Unit:
    """One step of the bulk campaign.

    ``kind`` is ``"shape"`` (every pair of a random shape through the fast methods, a
    subset through the solvers) or ``"family"`` (a random member of a closed-form family,
    checked against its hand formula).
    """

    name: str
    kind: str
    family: str
    shape: Shape
    half_angle_deg: float
    mode: str
    samples: int
    solver_pairs: int = 0
    cvxpy_pairs: int = 0
    gsi_pairs: int = 0
    params: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, with the shape as a JSON shape (a reproducer)."""
        return {
            "name": self.name,
            "kind": self.kind,
            "family": self.family,
            "shape": shape_to_dict(self.shape),
            "half_angle_deg": self.half_angle_deg,
            "mode": self.mode,
            "samples": self.samples,
            "solver_pairs": self.solver_pairs,
            "cvxpy_pairs": self.cvxpy_pairs,
            "gsi_pairs": self.gsi_pairs,
            "params": dict(self.params),
        }

    @property
    def weight(self) -> int:
        """Work estimate in pairs (for the progress bar)."""
        return self.samples * (self.samples - 1) + 20 * self.solver_pairs + 500 * self.cvxpy_pairs


def plan_units(seed: int, *, quick: bool, probe: bool = False) -> list[Unit]:
    """The deterministic list of bulk units for a seed (or the fault probe's few units).

    Quick: 22 random shapes of 190 to 320 contacts and 10 family members (about 2.2e6
    pairs); full: 150 random shapes of 300 to 650 contacts and 60 family members (about
    5.2e7 pairs). The probe: 6 random shapes of 120 contacts, no solvers.

    Examples
    --------
    >>> [u.name for u in plan_units(0, quick=True)][:2]
    ['u000-convex', 'u001-star']
    >>> [u.name for u in plan_units(0, quick=True)] == [u.name for u in plan_units(0, quick=True)]
    True
    """
    rng = np.random.default_rng([seed, 1 if probe else 0, 1 if quick else 0])
    units: list[Unit] = []
    if probe:
        fixed = [("convex", 35.0, "any"), ("star", 60.0, "squeeze"), ("ellipse", 10.0, "any"),
                 ("comb", 45.0, "any"), ("superellipse", 80.0, "any"), ("spline", 2.0, "spread")]  # fmt: skip
        for k, (fam, ang, mode) in enumerate(fixed):
            shape = random_shape(rng, fam, f"probe{k}-{fam}")
            units.append(Unit(f"probe{k}-{fam}", "shape", fam, shape, ang, mode, 120, gsi_pairs=4000))  # fmt: skip
        return units
    n_shapes, n_family = (22, 10) if quick else (150, 60)
    lo, hi = (190, 320) if quick else (300, 650)
    solver_pairs, cvxpy_every, cvxpy_pairs = (2000, 6, 12) if quick else (6000, 5, 30)
    for k in range(n_shapes):
        fam = FAMILIES[k % len(FAMILIES)]
        name = f"u{k:03d}-{fam}"
        shape = random_shape(rng, fam, name)
        if k == 0:
            angle = 0.5  # the extremes always run
        elif k == 1:
            angle = 80.0
        else:
            angle = _random_angle(rng)
        mode = str(rng.choice(["any", "any", "any", "squeeze", "squeeze", "spread"]))
        samples = int(rng.integers(lo, hi + 1))
        cv = cvxpy_pairs if k % cvxpy_every == 0 else 0
        units.append(Unit(name, "shape", fam, shape, angle, mode, samples, solver_pairs, cv, 20000))  # fmt: skip
    for k in range(n_family):
        kind = ("rectangle", "disk", "regular")[k % 3]
        name = f"f{k:03d}-{kind}"
        angle = _random_angle(rng)
        mode = str(rng.choice(["any", "squeeze", "spread"]))
        a = rng.uniform(0.0, 360.0)
        off = rng.uniform(-8.0, 8.0, 2)
        if kind == "rectangle":
            W, H = (math.exp(x) for x in rng.uniform(math.log(0.5), math.log(8.0), 2))
            c, s_ = math.cos(math.radians(a)), math.sin(math.radians(a))
            corners = np.array([(-W / 2, -H / 2), (W / 2, -H / 2), (W / 2, H / 2), (-W / 2, H / 2)])  # fmt: skip
            v = corners @ np.array([[c, s_], [-s_, c]]) + off
            shape = shapes.polygon(v, name=name)
            params = {"width": W, "height": H}
        elif kind == "disk":
            rho = math.exp(rng.uniform(math.log(0.3), math.log(6.0)))
            shape = shapes.ellipse(rho, rho, center=off, rotation_deg=a, name=name)
            params = {"radius": rho}
        else:
            n = int(rng.integers(3, 13))
            r = math.exp(rng.uniform(math.log(0.5), math.log(5.0)))
            shape = regular_polygon(n, r, name=name)
            params = {"n": n, "circumradius": r}
        samples = int(rng.integers(lo, hi + 1))
        units.append(Unit(name, "family", kind, shape, angle, mode, samples, params=params))
    return units


# ======================================================================================
# Running units
# ======================================================================================


def _subset(cc: Any, k: int, rng: np.random.Generator) -> NDArray[np.intp]:
    """Pairs for the solvers: half the nearest to the force-closure boundary (outside the
    band), half at random."""
    m = cc.pairs
    if k >= m:
        return np.arange(m)
    with np.errstate(invalid="ignore"):
        dist = np.abs(cc.margin_rad)
    dist = np.where(np.isfinite(dist) & (dist >= cc.band), dist, np.inf)
    near = np.argsort(dist, kind="stable")[: k // 2]
    rest = np.setdiff1d(np.arange(m), near)
    far = rng.choice(rest, size=k - len(near), replace=False)
    return np.sort(np.concatenate([near, far]))


def _gsi_consistency(unit_name: str, p1: Array, n1: Array, p2: Array, n2: Array, theta: float, dual_margin: Array, band: float, tally: _Tally) -> None:  # fmt: skip
    """The GSI against the closed form (docs/method.md section 4): graspable iff the sign-blind
    margin is positive, GSI in [0, tan theta], GSI > 0 only for graspable unwrapped pairs
    and > 0 strictly inside, wrapped iff graspable with ``arccos|n1 . n2| + theta >= 90``."""
    group = "gsi-vs-closed-form"
    gsi, why = _gsi_module()
    if gsi is None:
        tally.check(f"{group}:{unit_name}", group, None, f"skipped: {why}")
        return
    r = gsi.gsi_pairs(p1, n1, p2, n2, theta)
    tan_t = math.tan(theta)
    with np.errstate(invalid="ignore"):
        clear = np.abs(dual_margin) >= max(band, 1e-9)
        grasp_ref = dual_margin > 0
        psi = np.arccos(np.clip(np.abs(np.sum(n1 * n2, axis=1)), 0.0, 1.0))
        wrap_ref = psi + theta >= math.pi / 2
        wrap_clear = np.abs(psi + theta - math.pi / 2) > 1e-9
    bad_grasp = clear & (r.graspable != grasp_ref)
    bad_range = ~((r.gsi >= 0.0) & (r.gsi <= tan_t * (1 + 1e-12) + 1e-15))
    bad_pos = (r.gsi > 0) & ~(r.graspable & ~r.wrapped)
    inside = (dual_margin > 1e-6) & wrap_clear & ~wrap_ref & (theta > 0)
    bad_inside = inside & ~(r.gsi > 0)
    bad_wrap = clear & wrap_clear & (r.wrapped != (grasp_ref & wrap_ref))
    problems = {
        "graspable != closed-form margin > 0": int(bad_grasp.sum()),
        "GSI outside [0, tan theta]": int(bad_range.sum()),
        "GSI > 0 where not graspable or wrapped": int(bad_pos.sum()),
        "GSI = 0 strictly inside": int(bad_inside.sum()),
        "wrapped flag wrong": int(bad_wrap.sum()),
    }
    bad = {k: v for k, v in problems.items() if v}
    tally.check(
        f"{group}:{unit_name}", group, not bad,
        f"{len(p1)} pairs: " + (", ".join(f"{k}: {v}" for k, v in bad.items()) or "consistent"),
    )  # fmt: skip


def _run_shape_unit(unit: Unit, tally: _Tally, *, solvers: bool, counted: bool, seed: int) -> None:  # fmt: skip
    from dualgrasp.compare.crosscheck import crosscheck

    rng = np.random.default_rng([seed, _stable(unit.name)])  # hash() is salted per process
    cc = crosscheck(unit.shape, unit.half_angle_deg, samples=unit.samples, mode=unit.mode, methods=FAST_METHODS)  # fmt: skip
    tally.add_run(cc, name=unit.name, family=unit.family, counted=counted, shape=unit.shape)
    c = contacts.sample(unit.shape, unit.samples)
    theta = math.radians(unit.half_angle_deg)
    if unit.gsi_pairs:
        k = min(unit.gsi_pairs, cc.pairs)
        idx = np.sort(rng.choice(cc.pairs, size=k, replace=False))
        p1, n1, p2, n2 = c.gather(cc.i[idx], cc.j[idx])
        _gsi_consistency(unit.name, p1, n1, p2, n2, theta, cc.dual_margin_rad[idx], cc.band, tally)
    if not solvers:
        return
    for k, methods, label in ((unit.solver_pairs, SOLVER_METHODS, "solvers"), (unit.cvxpy_pairs, CVXPY_METHODS, "cvxpy")):  # fmt: skip
        if not k:
            continue
        idx = _subset(cc, k, rng)
        p1, n1, p2, n2 = c.gather(cc.i[idx], cc.j[idx])
        cp = ContactPairs.from_arrays(p1, n1, p2, n2, source=f"{unit.name}/{label}")
        sub = crosscheck(cp, unit.half_angle_deg, mode=unit.mode, methods=methods)
        tally.add_run(sub, name=f"{unit.name}/{label}", family=unit.family, counted=False)


def _stable(text: str) -> int:
    import zlib

    return zlib.crc32(text.encode("utf-8"))


def _run_family_unit(unit: Unit, tally: _Tally, *, counted: bool) -> None:
    """A random family member: every pair's verdicts against the hand count, and (when
    the GSI is available) the sections from a base point against the hand sections."""
    from dualgrasp.compare.crosscheck import crosscheck

    group = f"family:{unit.family}"
    cc = crosscheck(unit.shape, unit.half_angle_deg, samples=unit.samples, mode=unit.mode, methods=FAST_METHODS)  # fmt: skip
    tally.add_run(cc, name=unit.name, family=unit.family, counted=counted, shape=unit.shape)
    p = unit.params
    if unit.family == "rectangle":
        want = rectangle_counts(p["width"], p["height"], unit.samples, unit.half_angle_deg, mode=unit.mode)  # fmt: skip
    elif unit.family == "disk":
        want = disk_counts(unit.samples, unit.half_angle_deg, mode=unit.mode)
    else:
        want = None
    got = cc.method_counts()
    if want is not None:
        if want["ambiguous"]:
            tally.check(f"{group}:{unit.name}:counts", group, None, "skipped: pairs on the boundary of the hand formula")  # fmt: skip
        else:
            have = {m: got[m]["closure"] for m in got}
            ok = have["closed_form"] == want["closure"] and have["dual"] == want["dual"] and have["dual_projective"] == want["dual"]  # fmt: skip
            tally.check(f"{group}:{unit.name}:counts", group, ok, f"closure pairs {have}, hand count {want}")  # fmt: skip
    gsi, why = _gsi_module()
    if gsi is None:
        tally.check(f"{group}:{unit.name}:sections", group, None, f"skipped: {why}")
        return
    if unit.family == "disk":
        hand = disk_sections(p["radius"], unit.half_angle_deg)
        base = 0.0
    elif unit.family == "rectangle":
        # R at the midpoint of the last side (length H) of the rectangle: s = perimeter - H/2.
        hand = rectangle_sections(p["width"], p["height"], unit.half_angle_deg)
        base = unit.shape.perimeter - p["height"] / 2.0
    else:
        hand = regular_polygon_sections(p["n"], p["circumradius"], unit.half_angle_deg)
        base = 0.0
    # gsi_curve samples the contour and refines transitions between samples, so a section or
    # a gap narrower than a step can hide (its documented limit): sample finely enough to
    # see the narrowest feature of the hand answer.
    per = unit.shape.perimeter
    need = _samples_to_resolve(hand["graspable_sections"], per)
    if need is None:
        tally.check(f"{group}:{unit.name}:sections", group, None, "skipped: a section or gap narrower than 1e-5 of the perimeter")  # fmt: skip
        return
    curve = gsi.gsi_curve(unit.shape, unit.half_angle_deg, base=base, samples=need)
    got_s = [list(x) for x in curve.graspable_sections]
    tol = 1e-7 * unit.shape.perimeter
    ok = _sections_close(got_s, hand["graspable_sections"], tol) and curve.degenerate_sections() == hand["degenerate_sections"]  # fmt: skip
    tally.check(
        f"{group}:{unit.name}:sections", group, ok,
        f"{_fmt_sections(got_s)} {curve.degenerate_sections()}, hand {_fmt_sections(hand['graspable_sections'])} {hand['degenerate_sections']}",
    )  # fmt: skip


def _samples_to_resolve(sections: Sequence[Sequence[float]], perimeter: float) -> int | None:
    """Samples of a GSI curve that put 4 in the narrowest section or gap (at least 1000);
    None when that would take more than 400,000."""
    edges = [0.0] + [x for a, b in sections for x in (a, b)] + [perimeter]
    widths = [b - a for a, b in zip(edges[:-1], edges[1:], strict=True) if b - a > 0]
    narrow = min(widths) if widths else perimeter
    need = max(1000, math.ceil(4.0 * perimeter / narrow))
    return None if need > 400_000 else int(need)


def _run_unit(unit: Unit, tally: _Tally, *, solvers: bool, counted: bool, seed: int) -> None:
    try:
        if unit.kind == "family":
            _run_family_unit(unit, tally, counted=counted)
        else:
            _run_shape_unit(unit, tally, solvers=solvers, counted=counted, seed=seed)
    except Exception as exc:  # noqa: BLE001 - a crash is a failed check, reported
        tally.check(f"crash:{unit.name}", "crash", False, f"{type(exc).__name__}: {exc}")


# ======================================================================================
# The probe and the faults
# ======================================================================================


def _probe(cases: Sequence[Case], units: Sequence[Unit], seed: int) -> tuple[ProbeOutcome, _Tally]:
    t0 = time.perf_counter()
    tally = _Tally()
    for case in cases:
        run_case(case, tally, solvers=False, light=True)
    for unit in units:
        _run_unit(unit, tally, solvers=False, counted=True, seed=seed)
    outcome = ProbeOutcome(
        pairs=tally.pairs,
        unexplained=tally.unexplained,
        failed=tuple(c for c in tally.checks if c.passed is False),
        crosscheck_runs_flagged=sum(1 for r in tally.runs if r.unexplained),
        seconds=time.perf_counter() - t0,
    )
    return outcome, tally


def _fault_outcome(fault: fault_catalogue.Fault, cases: Sequence[Case], units: Sequence[Unit], seed: int) -> FaultOutcome:  # fmt: skip
    t0 = time.perf_counter()
    try:
        with fault_catalogue.inject(fault):
            probe, _ = _probe(cases, units, seed)
        groups = probe.groups()
        unexplained, failed = probe.unexplained, probe.failed
    except Exception as exc:  # noqa: BLE001 - a crash under a fault is a detection
        groups, unexplained, failed = [f"crash ({type(exc).__name__})"], 0, ()
    return FaultOutcome(
        name=fault.name,
        description=fault.description,
        caught=bool(groups),
        caught_by=tuple(groups),
        unexplained=unexplained,
        failed_checks=len(failed),
        seconds=time.perf_counter() - t0,
        first_failures=tuple(f"{c.name}: {c.detail}" for c in failed[:3]),
    )


# ======================================================================================
# The campaign
# ======================================================================================


def run_campaign(
    *,
    quick: bool = False,
    seed: int = 0,
    budget_s: float | None = None,
    cases: Sequence[Case] | None = None,
    cases_directory: str | os.PathLike[str] | None = None,
    faults: bool = True,
    fault_names: Sequence[str] | None = None,
    progress: ProgressFn | None = None,
) -> CampaignResult:
    """Run every case, the random shapes and the fault catalogue.

    Parameters
    ----------
    quick : bool
        The quick campaign (about 2.2e6 random pairs and 3.9e6 case pairs, about a minute
        on 2 cores) instead of the full one (about 5.2e7 random pairs).
    seed : int
        Seeds the random shapes, angles, modes and subsets: the campaign is deterministic
        for a given seed (unless the budget cuts the bulk short).
    budget_s : float, optional
        Wall-clock bound, counted from the start: once it is spent no further bulk unit
        (random shape, family member) starts. Cases and fault runs always complete.
    cases : list of Case, optional
        Default: :func:`load_cases` from ``cases_directory``.
    faults : bool
        Run the fault catalogue (and the equivalent mutants) on the probe.
    fault_names : list of str, optional
        Only these faults.
    progress : callable(task, done, total), optional
        Called with task ``"verify"`` and work done in pair units; the CLI draws a bar.

    Returns
    -------
    CampaignResult
    """
    t0 = time.perf_counter()
    if budget_s is not None and not (math.isfinite(budget_s) and budget_s > 0):
        raise InputError(f"budget must be a positive number of seconds, got {budget_s!r}")
    case_list = list(load_cases(cases_directory) if cases is None else cases)
    units = plan_units(seed, quick=quick)
    probe_units = plan_units(seed, quick=quick, probe=True)
    selected = list(fault_catalogue.FAULTS)
    equivalent = list(fault_catalogue.EQUIVALENT)
    if fault_names is not None:
        want = set(fault_names)
        for n in want:
            fault_catalogue.get(n)  # raises on an unknown name
        selected = [f for f in selected if f.name in want]
        equivalent = [f for f in equivalent if f.name in want]
    gsi, _ = _gsi_module()

    case_weight = 150_000
    probe_weight = len(case_list) * case_weight // 3 + sum(u.weight for u in probe_units)
    n_fault_runs = (1 + len(selected) + len(equivalent)) if faults else 0
    total = len(case_list) * case_weight + n_fault_runs * probe_weight + sum(u.weight for u in units)  # fmt: skip
    done = 0

    def tick(w: int) -> None:
        nonlocal done
        done += w
        if progress is not None:
            progress("verify", min(done, total), total)

    tally = _Tally()
    case_rows: list[dict[str, Any]] = []
    for case in case_list:
        checks = run_case(case, tally, solvers=True)
        case_rows.append({
            "name": case.name,
            "source": case.source.get("kind"),
            "ref": case.source.get("ref"),
            "checks": len(checks),
            "failed": sum(c.passed is False for c in checks),
            "skipped": sum(c.passed is None for c in checks),
        })  # fmt: skip
        tick(case_weight)
    phases = {"cases": time.perf_counter() - t0}

    control: ProbeOutcome | None = None
    fault_results: list[FaultOutcome] = []
    equivalent_results: list[FaultOutcome] = []
    if faults:
        control, ctally = _probe(case_list, probe_units, seed)
        # The control's random probe shapes are real checks too: count them.
        for r in ctally.runs:
            if r.family.startswith("case:"):
                continue
            tally.runs.append(r)
            tally.pairs += r.pairs
            tally.pair_checks += r.pairs
            for m in r.methods:
                tally.methods[m] = tally.methods.get(m, 0) + r.pairs
            for k, v in r.causes.items():
                tally.causes[k] = tally.causes.get(k, 0) + v
        tally.checks.extend(c for c in ctally.checks if not c.group.startswith("expected:"))
        tick(probe_weight)
        for f in selected:
            fault_results.append(_fault_outcome(f, case_list, probe_units, seed))
            log.info("fault %s: caught=%s by %s", f.name, fault_results[-1].caught, fault_results[-1].caught_by)  # fmt: skip
            tick(probe_weight)
        for f in equivalent:
            equivalent_results.append(_fault_outcome(f, case_list, probe_units, seed))
            tick(probe_weight)

    phases["faults"] = time.perf_counter() - t0 - phases["cases"]
    units_run = 0
    budget_hit = False
    bulk_start = time.perf_counter()
    for unit in units:
        if budget_s is not None and time.perf_counter() - t0 > budget_s:
            budget_hit = True
            log.info("budget of %g s reached after %d of %d units", budget_s, units_run, len(units))  # fmt: skip
            break
        _run_unit(unit, tally, solvers=True, counted=True, seed=seed)
        units_run += 1
        tick(unit.weight)
    phases["random"] = time.perf_counter() - bulk_start
    if tally.unexplained:
        log.warning("%d unexplained disagreements", tally.unexplained)
    if progress is not None:
        progress("verify", total, total)

    return CampaignResult(
        seed=int(seed),
        quick=bool(quick),
        budget_s=budget_s,
        budget_hit=budget_hit,
        units_planned=len(units),
        units_run=units_run,
        pairs=tally.pairs,
        pair_checks=tally.pair_checks,
        methods=dict(sorted(tally.methods.items(), key=lambda kv: -kv[1])),
        causes=dict(tally.causes),
        unexplained=tally.unexplained,
        checks=tuple(tally.checks),
        faults=tuple(fault_results),
        equivalent=tuple(equivalent_results),
        control=control,
        runs=tuple(tally.runs),
        cases=tuple(case_rows),
        gsi_available=gsi is not None,
        seconds=time.perf_counter() - t0,
        phase_seconds=phases,
    )


def iter_failures(result: CampaignResult) -> Iterator[str]:
    """Lines describing everything that is wrong with a campaign (empty when ``ok``)."""
    for r in result.runs:
        if r.unexplained:
            yield f"{r.name}: {r.unexplained} unexplained disagreements ({r.shape}, {r.half_angle_deg:g} deg, {r.mode})"  # fmt: skip
    for c in result.failed_checks:
        yield f"{c.name}: {c.detail}"
    for f in result.faults:
        if not f.caught:
            yield f"fault {f.name} was not caught"
    for f in result.equivalent:
        if f.caught:
            yield f"equivalent mutant {f.name} was flagged by {', '.join(f.caught_by)} (false alarm)"
    if result.control is not None and result.control.flagged:
        yield f"the unfaulted probe flagged: {', '.join(result.control.groups())}"
