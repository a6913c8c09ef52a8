"""The boundary ladder: pairs built at designed angular margins from a cone's edge.

Random shapes almost never put a pair within 1e-6 rad of a cone edge. The ladder does:
margins from 2e-7 to 3e-2 rad, inside (+) and outside (-), in squeeze, spread and mixed
orientations, at half-angles from 1 to 85 degrees. Every oracle (the edge LP included,
cvxpy on a subset) decides them in every mode; outside the band each verdict must be the
designed one, so a cone shifted by 1e-6 rad, or a band widened past it, fails here.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp.closure.programs import SOLVED
from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.config import DEFAULT_BAND, MODES
from dualgrasp.io.files import ContactPairs
from dualgrasp.methods.registry import get_method, methods_where

__all__ = ["ladder_pairs", "expected_verdicts", "boundary_ladder", "rotated"]

Array = NDArray[np.float64]

LADDER_DEPTHS = (2e-7, 5e-7, 2e-6, 2e-5, 1e-3, 3e-2)
LADDER_ANGLES_DEG = (1.0, 5.0, 15.0, 30.0, 38.0, 45.0, 52.0, 60.0, 75.0, 85.0)
ORIENTATIONS = ("squeeze", "spread", "mixed")


def rotated(v: Array, a: Array) -> Array:
    """Each row of ``v`` turned by its angle in ``a`` (radians)."""
    c, s = np.cos(a), np.sin(a)
    return np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]], axis=1)


def ladder_pairs(half_angle_deg: float, rng: np.random.Generator, copies: int = 2) -> dict[str, Any]:  # fmt: skip
    """Contact pairs whose force-closure and line margins are known by construction.

    The chord is u (a random direction), contact 1 at p, contact 2 at p + L u. Contact 1's
    normal is theta - m from its axis (+u for squeeze and mixed, -u for spread) and contact
    2's a random fraction of that from its own axis (-u for squeeze, +u for spread and mixed),
    so the designed margin is exactly m: force closure in the pair's own orientation iff
    m > 0, never for mixed pairs (one finger pulls), and the line test iff m > 0.

    Returns a dict of arrays ``p1, n1, p2, n2`` (M, 2), ``margin`` (M,) and ``orientation``.
    """
    theta = math.radians(half_angle_deg)
    margins = [s * d for d in LADDER_DEPTHS for s in (1.0, -1.0) if d < theta]
    rows = []
    for name in ORIENTATIONS:
        for margin in margins:
            angle = theta - margin
            if not (0.0 <= angle < math.radians(89.0)):
                continue
            rows += [(name, margin, angle)] * copies
    k = len(rows)
    orient = np.array([r[0] for r in rows])
    m = np.array([r[1] for r in rows])
    a1 = np.array([r[2] for r in rows])
    phi = rng.uniform(0, 2 * np.pi, k)
    u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    length = rng.uniform(0.5, 3.0, k)
    p1 = rng.uniform(-2, 2, (k, 2))
    p2 = p1 + length[:, None] * u
    sign1 = rng.choice([-1.0, 1.0], k)
    sign2 = rng.choice([-1.0, 1.0], k)
    a2 = rng.uniform(0.0, 1.0, k) * a1
    axis1 = np.where((orient == "spread")[:, None], -u, u)
    axis2 = np.where((orient == "squeeze")[:, None], -u, u)
    n1 = rotated(axis1, sign1 * a1)
    n2 = rotated(axis2, sign2 * a2)
    return {"p1": p1, "n1": n1, "p2": p2, "n2": n2, "margin": m, "orientation": orient}


def expected_verdicts(orientation: NDArray[Any], margin: Array, mode: str) -> tuple[Array, Array]:
    """Force closure in ``mode`` and the line test, by construction (int8 1/0)."""
    inside = margin > 0
    if mode == "any":
        fc = inside & (orientation != "mixed")
    else:
        fc = inside & (orientation == mode)
    return fc.astype(np.int8), inside.astype(np.int8)


#: Half-angles of the ladder per level (cvxpy runs at the first of each).
LEVEL_ANGLES: dict[str, tuple[float, ...]] = {
    "probe": (38.0, 5.0, 75.0),
    "quick": (38.0, 1.0, 15.0, 45.0, 60.0, 85.0),
    "full": (38.0, *[a for a in LADDER_ANGLES_DEG if a != 38.0]),
}


def boundary_ladder(tally: Any, rng: np.random.Generator, *, quick: bool = True, band: float = DEFAULT_BAND, level: str | None = None) -> None:  # fmt: skip
    """Every oracle on the ladder, in every mode: designed verdicts outside the band."""

    direct = [m.name for m in methods_where(tier="fast") + methods_where(tier="solver")]
    cvxpy = [m.name for m in methods_where(tier="cvxpy")]
    level = level or ("quick" if quick else "full")
    step = 7 if quick else 3  # cvxpy decides every step-th ladder pair (it is slow)
    wrong_depths: set[float] = set()  # designed |margin| of pairs some oracle got wrong
    for k, deg in enumerate(LEVEL_ANGLES[level]):
        lad = ladder_pairs(deg, rng)
        cp = ContactPairs.from_arrays(lad["p1"], lad["n1"], lad["p2"], lad["n2"], source=f"ladder-{deg:g}")  # fmt: skip
        runs = [(direct, "direct", slice(None))]
        if k == 0 or level == "full":
            runs.append((cvxpy, "cvxpy", slice(None, None, step)))
        for mode in MODES:
            for methods, tag, sel in runs:
                wrong_depths |= _ladder_run(tally, lad, cp, deg, mode, methods, tag, sel, band)
    # The band must be no wider than it needs to be: every oracle decides every ladder pair
    # at every designed depth from some d* up; a band wider than d* would hide real
    # disagreements there (a cone shifted by less than the band goes unseen).
    correct_from = min((d for d in LADDER_DEPTHS if all(w < d for w in wrong_depths)), default=math.inf)  # fmt: skip
    tally.check(
        "ladder:band-tight", "boundary-ladder", DEFAULT_BAND < correct_from,
        f"every oracle right at every designed depth >= {correct_from:g} rad; the default band is {DEFAULT_BAND:g}",
    )  # fmt: skip


def _ladder_run(tally: Any, lad: dict[str, Any], cp: Any, deg: float, mode: str, methods: list[str], tag: str, sel: slice, band: float) -> set[float]:  # fmt: skip
    """One cross-check of (a slice of) the ladder: its checks, and the designed depths of
    the pairs some method got wrong (band or not)."""

    fc, line = expected_verdicts(lad["orientation"], lad["margin"], mode)
    margin, orientation = lad["margin"][sel], lad["orientation"][sel]
    clear = np.abs(margin) > band
    sub = _every(cp, sel.step) if sel.step else cp
    cc = crosscheck(sub, deg, mode=mode, methods=methods, band=band, probes=False, epsilon=False)  # fmt: skip
    name = f"ladder:{deg:g}deg:{mode}:{tag}"
    tally.add_run(cc, name=name, family="boundary-ladder")
    wrong_depths: set[float] = set()
    for method, mv in cc.methods.items():
        m = get_method(method)
        if m.uses_solver:
            _check_optimum(tally, f"{name}:{method}", m.family, sub, deg, mode, mv)
        # A solver that stops short says "undecided" (the cause `inconclusive`): honest, not
        # wrong; only a decided verdict can be wrong, and stopping must stay rare.
        undecided = mv.verdict < 0
        wrong = ~undecided & (mv.verdict != (line if m.sign_blind else fc)[sel])
        wrong_depths.update(np.round(np.abs(margin[wrong]), 12).tolist())
        bad = np.flatnonzero(clear & wrong)
        first = f" (first: margin {margin[bad[0]]:.1e} rad, {orientation[bad[0]]})" if bad.size else ""  # fmt: skip
        few = int(np.count_nonzero(undecided & clear)) <= max(1, clear.sum() // 20)
        tally.check(
            f"{name}:{method}", "boundary-ladder", bad.size == 0 and few,
            f"{bad.size} of {int(clear.sum())} pairs outside the band differ from the designed "
            f"verdict{first}; {int(np.count_nonzero(undecided & clear))} undecided",
        )  # fmt: skip
    return wrong_depths


def _check_optimum(tally: Any, name: str, kind: str, cp: Any, deg: float, mode: str, mv: Any) -> None:  # fmt: skip
    """A program's optimum t against its closed form (``closure.program_optimum``)."""

    want = closure.program_optimum(kind, cp.p1, cp.n1, cp.p2, cp.n2, math.radians(deg), mode=mode)
    solved = mv.status_code == SOLVED
    err = float(np.max(np.abs(mv.value[solved] - want[solved]))) if solved.any() else math.inf
    tally.check(f"{name}:optimum", "boundary-ladder", err < 1e-6, f"{int(solved.sum())} Solved pairs, largest |t - closed-form t*| {err:.1e}")  # fmt: skip


def _every(cp: Any, step: int) -> Any:
    return ContactPairs.from_arrays(cp.p1[::step], cp.n1[::step], cp.p2[::step], cp.n2[::step], source=cp.source)  # fmt: skip
