"""Synthetic probe pairs: contact pairs with known answers, independent of any shape.

Generic samples on a shape almost never land exactly on a friction-cone edge, and near misses
within 1e-3 rad are rare at a few hundred samples, so boundary behaviour is invisible there.
The diagnosis therefore also asks every audited method about this battery, at the probes' own
friction coefficients (μ = 1, 0.5, 2):

``edge``
    exactly on the cone edge, exact in floating point: integer coordinates, axis-aligned
    normals at the edge contact and chords (1, 1), (2, 1), (1, 2) for μ = 1, 0.5, 2, so
    ``|f_t| = μ f_n`` holds exactly whether the code compares cross and dot products
    (normalised or not), angles (``atan2``, ``acos``) or cosines. Force closure needs the
    internal force strictly inside both cones: the correct answer is "no".
``near-miss`` / ``near-inside``
    one contact ``δ`` outside (inside) its cone, the other straight, δ from 1e-6 to
    10^-1.5 rad (a ladder of 19 steps outside, three inside).
``inside``
    clearly force closure: straight across, or both contacts at θ/2.
``mixed``
    the pair's line lies inside both double cones but one finger would have to pull.
``outside``
    pushing, but one contact between θ and 90° from its normal.
``far-miss``
    one contact ``δ`` outside its cone, δ from 0.04 to 0.4 rad, at every μ: how a
    widening grows with μ (a tolerance widens the cone by the same angle at every μ, a
    missing ``atan`` by μ - atan μ). Each μ has its own depths (scaled by 1, 1.12, 1.26)
    so that no depth is shared across μ, where rounding would decide.

Every family comes in the squeeze and the spread orientation (fingers pushing apart), and is
rotated by multiples of 90° and shifted by integer offsets (both exact).

Examples
--------
>>> pr = probe_pairs()
>>> len(pr), sorted(set(pr.family))
(208, ['edge', 'far-miss', 'inside', 'mixed', 'near-inside', 'near-miss', 'outside'])
>>> k = pr.family.index("edge")
>>> pr.p1[k].tolist(), pr.n1[k].tolist(), pr.p2[k].tolist(), pr.n2[k].tolist(), float(pr.mu[k])
([0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [-1.0, 0.0], 1.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["FAMILIES", "ProbeSet", "probe_pairs"]

#: Probe families, in the order they are built.
FAMILIES: tuple[str, ...] = ("edge", "near-miss", "near-inside", "inside", "mixed", "outside", "far-miss")  # fmt: skip
#: Friction coefficients of the probes (edge probes: chords (1, 1), (2, 1), (1, 2)).
EDGE_CHORDS: dict[float, tuple[int, int]] = {1.0: (1, 1), 0.5: (2, 1), 2.0: (1, 2)}
#: Depths (radians) of the near-miss ladder.
NEAR_MISS_DEPTHS = tuple(float(x) for x in 10.0 ** np.linspace(-6.0, -1.5, 19))
NEAR_INSIDE_DEPTHS = (1e-6, 1e-4, 1e-2)
#: Depths (radians) of the far-miss ladder at mu = 1, and its scale at each mu (appended last,
#: so the probes before it keep their numbers).
FAR_MISS_DEPTHS = (0.04, 0.063, 0.1, 0.16, 0.25, 0.4)
FAR_MISS_SCALE: dict[float, float] = {1.0: 1.0, 0.5: 1.12, 2.0: 1.26}
_OFFSETS = ((0, 0), (3, -2), (-5, 4), (7, 1))

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ProbeSet:
    """M probe pairs with their construction.

    Attributes
    ----------
    p1, n1, p2, n2 : float (M, 2)
        Positions and inward unit normals.
    mu : float (M,)
        The probe's friction coefficient (its cone half-angle is atan μ).
    family : tuple of str
        One of :data:`FAMILIES` per probe.
    orientation : tuple of str
        ``squeeze``, ``spread`` or ``mixed``.
    depth : float (M,)
        The designed angular margin in radians for edge (0), near-miss and far-miss (-δ)
        and near-inside (+δ) probes; NaN for the others.
    label : tuple of str
        A short description per probe.
    """

    p1: FloatArray
    n1: FloatArray
    p2: FloatArray
    n2: FloatArray
    mu: FloatArray
    family: tuple[str, ...]
    orientation: tuple[str, ...]
    depth: FloatArray
    label: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.mu)

    @property
    def theta(self) -> FloatArray:
        """Cone half-angles atan μ (radians)."""
        return np.arctan(self.mu)

    def row(self, k: int) -> dict[str, Any]:
        """Probe ``k`` as plain values."""
        d = float(self.depth[k])
        return {
            "probe": int(k),
            "family": self.family[k],
            "orientation": self.orientation[k],
            "label": self.label[k],
            "mu": float(self.mu[k]),
            "depth_rad": d if math.isfinite(d) else None,
            "p1": self.p1[k].tolist(),
            "n1": self.n1[k].tolist(),
            "p2": self.p2[k].tolist(),
            "n2": self.n2[k].tolist(),
        }

    def counts(self) -> dict[str, int]:
        """Probes per family."""
        return {f: self.family.count(f) for f in FAMILIES}


def _rot(v: FloatArray, a: float) -> FloatArray:
    c, s = math.cos(a), math.sin(a)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _quarter(v: FloatArray, k: int) -> FloatArray:
    """Rotation by k·90°, exact."""
    x, y = float(v[0]), float(v[1])
    for _ in range(k % 4):
        x, y = -y, x
    return np.array([x, y]) + 0.0


class _Builder:
    def __init__(self) -> None:
        self.rows: list[tuple[Any, ...]] = []

    def add(
        self,
        p1: Any,
        n1: Any,
        p2: Any,
        n2: Any,
        mu: float,
        family: str,
        orientation: str,
        depth: float,
        label: str,
        *,
        quarter: int = 0,
        offset: tuple[int, int] = (0, 0),
        swap: bool = False,
    ) -> None:
        vecs = [np.asarray(v, dtype=np.float64) for v in (p1, n1, p2, n2)]
        vecs = [_quarter(v, quarter) for v in vecs]
        off = np.array(offset, dtype=np.float64)
        vecs[0] = vecs[0] + off
        vecs[2] = vecs[2] + off
        if swap:
            vecs = [vecs[2], vecs[3], vecs[0], vecs[1]]
        self.rows.append((*vecs, mu, family, orientation, depth, label))

    def build(self) -> ProbeSet:
        cols = list(zip(*self.rows, strict=True))
        arrays = [np.array(c, dtype=np.float64) for c in cols[:4]]
        for a in arrays:
            a.flags.writeable = False
        mu = np.array(cols[4], dtype=np.float64)
        depth = np.array(cols[7], dtype=np.float64)
        mu.flags.writeable = False
        depth.flags.writeable = False
        p1, n1, p2, n2 = arrays
        return ProbeSet(
            p1=p1,
            n1=n1,
            p2=p2,
            n2=n2,
            mu=mu,
            family=tuple(cols[5]),
            orientation=tuple(cols[6]),
            depth=depth,
            label=tuple(cols[8]),
        )


def _oriented(
    theta_pair: tuple[float, float], orientation: str, length: float = 2.0
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Contacts with angles (a1, a2) to the internal force in the given orientation.

    ``squeeze``: angle(d, n1) = a1 and angle(-d, n2) = a2; ``spread``: angle(-d, n1) = a1
    and angle(d, n2) = a2; ``mixed``: angle(d, n1) = a1, angle(d, n2) = a2 (contact 2 pulls).
    """
    a1, a2 = theta_pair
    d = np.array([math.cos(a1), math.sin(a1)])
    p1 = np.zeros(2)
    p2 = length * d
    if orientation == "squeeze":
        n1 = np.array([1.0, 0.0])
        n2 = _rot(-d, a2)
    elif orientation == "spread":
        n1 = np.array([-1.0, 0.0])
        n2 = _rot(d, a2)
    else:
        n1 = np.array([1.0, 0.0])
        n2 = _rot(d, a2)
    return p1, n1, p2, n2


@lru_cache(maxsize=1)
def probe_pairs() -> ProbeSet:
    """The probe battery (built once; its arrays are read-only)."""
    b = _Builder()
    _edge_probes(b)
    _near_probes(b)
    _clear_probes(b)
    _far_probes(b)
    return b.build()


def _edge_probes(b: _Builder) -> None:
    """Exactly on the cone edge, exact in floating point."""
    for mu, (a, c) in EDGE_CHORDS.items():
        chord = np.array([a, c], dtype=np.float64)
        unit = chord / math.hypot(a, c)
        for orientation in ("squeeze", "spread"):
            s = 1.0 if orientation == "squeeze" else -1.0
            # Both contacts on the edge: axis-aligned normals, integer chord.
            both = ((0, 0), (s, 0), chord, (-s, 0))
            # Contact 1 on the edge, contact 2 straight (its normal along the chord).
            first = ((0, 0), (s, 0), chord, -s * unit)
            # Contact 2 on the edge, contact 1 straight.
            second = ((0, 0), s * unit, chord, (-s, 0))
            variants = (
                ("both contacts", both, (0, 1, 2, 3)),
                ("contact 1", first, (0, 2)),
                ("contact 2", second, (1, 3)),
            )
            for which, (p1, n1, p2, n2), quarters in variants:
                for q in quarters:
                    b.add(
                        p1, n1, p2, n2, mu, "edge", orientation, 0.0,
                        f"{orientation}, {which} exactly on the cone edge (mu = {mu:g})",
                        quarter=q, offset=_OFFSETS[q], swap=which == "both contacts" and q % 2 == 1,
                    )  # fmt: skip


def _near_probes(b: _Builder) -> None:
    """One contact a small depth outside (near-miss) or inside (near-inside) its cone."""
    for mu in (1.0, 0.5):
        theta = math.atan(mu)
        for orientation in ("squeeze", "spread"):
            for sign, family, depths in (
                (-1.0, "near-miss", NEAR_MISS_DEPTHS),
                (1.0, "near-inside", NEAR_INSIDE_DEPTHS),
            ):
                for k, delta in enumerate(depths):
                    angle = theta - sign * delta
                    pair = (angle, 0.0) if k % 2 == 0 else (0.0, angle)
                    where = "inside" if sign > 0 else "outside"
                    b.add(
                        *_oriented(pair, orientation), mu, family, orientation, sign * delta,
                        f"{orientation}, contact {1 + k % 2} {delta:.3g} rad {where} its cone "
                        f"(mu = {mu:g})",
                        quarter=k % 4, offset=_OFFSETS[k % 4],
                    )  # fmt: skip


def _clear_probes(b: _Builder) -> None:
    """Clearly inside, mixed, and clearly outside."""
    for mu in EDGE_CHORDS:
        theta = math.atan(mu)
        for orientation in ("squeeze", "spread"):
            for q, pair, what in ((0, (0.0, 0.0), "straight across"), (1, (theta / 2, theta / 2), "both at half the cone angle")):  # fmt: skip
                b.add(
                    *_oriented(pair, orientation), mu, "inside", orientation, math.nan,
                    f"{orientation}, {what} (mu = {mu:g})", quarter=q, offset=_OFFSETS[q],
                )  # fmt: skip
            out = (theta + math.pi / 2) / 2
            for q, pair in ((2, (out, 0.0)), (3, (0.0, out))):
                b.add(
                    *_oriented(pair, orientation), mu, "outside", orientation, math.nan,
                    f"{orientation}, contact {1 + (q == 3)} {math.degrees(out):.1f} deg from its "
                    f"normal (mu = {mu:g})",
                    quarter=q, offset=_OFFSETS[q],
                )  # fmt: skip
        for q, pair, what in ((0, (0.0, 0.0), "along the line"), (1, (theta / 2, theta / 2), "at half the cone angle")):  # fmt: skip
            for swap in (False, True):
                b.add(
                    *_oriented(pair, "mixed"), mu, "mixed", "mixed", math.nan,
                    f"mixed: line in both double cones {what}, contact {1 + (not swap)} pulls "
                    f"(mu = {mu:g})",
                    quarter=q + 2 * swap, offset=_OFFSETS[q], swap=swap,
                )  # fmt: skip


def _far_probes(b: _Builder) -> None:
    """One contact well outside its cone: where a widening is measured at every μ."""
    for mu, scale in FAR_MISS_SCALE.items():
        theta = math.atan(mu)
        for orientation in ("squeeze", "spread"):
            for k, base in enumerate(FAR_MISS_DEPTHS):
                delta = base * scale
                pair = (theta + delta, 0.0) if k % 2 == 0 else (0.0, theta + delta)
                b.add(
                    *_oriented(pair, orientation), mu, "far-miss", orientation, -delta,
                    f"{orientation}, contact {1 + k % 2} {delta:.3g} rad outside its cone (mu = {mu:g})",
                    quarter=k % 4, offset=_OFFSETS[k % 4],
                )  # fmt: skip
