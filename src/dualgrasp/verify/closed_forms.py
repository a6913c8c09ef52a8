"""Independent closed forms: the hand formulas of the closed-form families.

The verification campaign (:mod:`dualgrasp.verify.campaign`) checks the library against
these: force-closure pair counts of rectangles and disks (:func:`rectangle_counts`,
:func:`disk_counts`), graspable sections from a base point (:func:`regular_polygon_sections`,
:func:`rectangle_sections`, :func:`disk_sections`), GSI values (:func:`disk_gsi`,
:func:`rectangle_gsi`) and the margin of mirrored ellipse points
(:func:`ellipse_symmetric_margin`). ``verification/README.md`` derives them. Nothing here
calls the dual construction, the GSI or the closure programs: each formula is worked out
by hand from the geometry of its family.

Examples
--------
>>> rectangle_counts(2.0, 2.0, 8, 30.0)  # two samples per side of a square of side 2
{'closure': 16, 'dual': 16, 'ambiguous': 0}
>>> disk_counts(12, 30.0)["closure"]
36
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts
from dualgrasp.geometry.families import regular_polygon

__all__ = [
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
]

Array = NDArray[np.float64]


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
