"""The n-contact oracles against code written apart from them (docs/method.md#verify-grasps).

Nothing here reads :mod:`dualgrasp.grasps`' wrenches, frames, cones or programs. The
independent oracle builds each grasp's primitive wrenches from their definition (a unit force
``f`` at ``p`` has the wrench ``(f, p x f)``; a soft contact adds the torsion ``m n`` with
``|m| <= gamma f_n``), taken about the origin and unscaled, since force closure is
invariant under the invertible change of reference point and torque unit the package makes.
The grasp is force closure iff its primitive wrenches positively span the wrench space:
rank ``D`` and some ``lambda > 0`` with ``W lambda = 0``. That is decided by an LP
solved with HiGHS (scipy.optimize.linprog), not Clarabel: ``s* = max s`` subject to
``W lambda = 0``, ``sum lambda = 1`` and ``lambda_i >= s``. Closure iff ``s* > 0``; a
grasp within ``TIE`` of 0, or whose rank is within a decade of the rank tolerance, is a
tie and left out.

What is checked, on seeded random grasps in 2-D and 3-D with 2 to 4 contacts, under hard,
soft and frictionless contacts:

- ``lp``, ``lp_circumscribed`` and ``hull`` against the independent LP on the same
  k-pyramids (the pyramid's phase is the documented tangent frame, written again here);
- ``socp`` (and ``closed_form`` for two contacts) against a bracket of the exact cone: an
  inscribed 64-pyramid that closes proves closure, a circumscribed one that does not proves
  the contrary; each bracket is rotated by a random phase (the exact cone has none);
- the hull's epsilon against qhull's facets of the independent wrenches (same centre and
  torque scale as the batch: the only quantity here that depends on them);
- invariants: a translation and a reordering of the contacts change no verdict; a rotation
  changes none of the exact cones' (the pyramids turn with their frames, so not theirs);
  scaling the grasp (its rho and gamma with it) changes none; closure at mu stays closure at
  1.3 mu; the pyramids nest (inscribed yes => exact yes => circumscribed yes: the sign rule
  of the ``linearisation`` cause);
- the hand-derived cases of :mod:`dualgrasp.grasps.cases`, every oracle on each.

Examples
--------
>>> W = independent_wrenches(np.array([[0.0, 0.5], [1.0, 0.5]]), np.array([[1.0, 0], [-1, 0]]), 0.5, "hard")
>>> W.shape, positive_span(W) > 0
((3, 4), True)
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.compare.grasps import evaluate_grasps
from dualgrasp.config import (
    GRASP_PYRAMID_EDGES,
    GRASP_RANK_RTOL,
    GRASP_SOFT_GAMMA_REL,
    MAX_COORDINATE,
    VERIFY_BRACKET_EDGES,
    VERIFY_SPAN_TIE,
    VERIFY_T_TIE,
)
from dualgrasp.errors import DualGraspError, InputError
from dualgrasp.grasps.cases import grasp_cases
from dualgrasp.grasps.cones import parse_cone, primitive_wrenches
from dualgrasp.grasps.hull import hull_verdicts
from dualgrasp.grasps.matrix import effective_models
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.grasps.programs import build_grasp_program
from dualgrasp.grasps.solve import PROGRAM_STATUS, program_verdicts
from dualgrasp.verify.tally import check_refusal

__all__ = [
    "independent_wrenches",
    "positive_span",
    "independent_verdict",
    "independent_verdicts",
    "positive_spans",
    "random_batch",
    "check_grasp_oracles",
]

Array = NDArray[np.float64]

#: The checker's thresholds (config): |s*| of a tie, the bracket's edges, t* of a tie.
TIE, BRACKET_EDGES, T_TIE = VERIFY_SPAN_TIE, VERIFY_BRACKET_EDGES, VERIFY_T_TIE
GROUP = "grasps-independent"
INVARIANTS = "grasps-invariants"


def _frame(n: Array) -> tuple[Array, Array]:
    """t1, t2 of a unit 3-D normal: t1 = (e x n) / |e x n| with e the coordinate axis least
    aligned with n, t2 = n x t1 (docs/method.md#n-contact, the pyramid's frame)."""
    e = np.zeros(3)
    e[int(np.argmin(np.abs(n)))] = 1.0
    t1 = np.cross(e, n)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def _forces(n: Array, mu: float, k: int, kind: str, phase: float) -> Array:
    """Unit forces along a contact's cone edges (rows); 2-D: the cone's own two edges."""
    if mu == 0.0:
        return n[None, :]
    if n.size == 2:
        t = np.array([-n[1], n[0]])
        e = np.stack([n + mu * t, n - mu * t])
    else:
        a = mu if kind == "inscribed" else mu / math.cos(math.pi / k)
        t1, t2 = _frame(n)
        phi = phase + 2.0 * math.pi * np.arange(k) / k
        e = n[None, :] + a * (np.cos(phi)[:, None] * t1 + np.sin(phi)[:, None] * t2)
    return e / np.linalg.norm(e, axis=1, keepdims=True)


def independent_wrenches(
    points: Array, normals: Array, mu: float, model: str, *, gamma: float = 0.0,
    k: int = GRASP_PYRAMID_EDGES, kind: str = "inscribed", phase: float = 0.0,
    center: Array | None = None, rho: float = 1.0,
) -> Array:  # fmt: skip
    """The primitive wrenches (D, w) of one grasp, columns ``(f, (p - c) x f / rho)``.

    ``model`` is ``"hard"``, ``"soft"`` (each edge twice, with the torsion
    ``±(gamma / rho) (n . f) n``) or ``"frictionless"`` (the normals only).
    """
    P, N = np.asarray(points, float), np.asarray(normals, float)
    c = np.zeros(P.shape[1]) if center is None else np.asarray(center, float)
    cols = []
    for p, n in zip(P, N, strict=True):
        arm = (p - c) / rho
        F = _forces(n, 0.0 if model == "frictionless" else mu, k, kind, phase)  # (e, d)
        if P.shape[1] == 2:
            cols.append(np.column_stack([F, arm[0] * F[:, 1] - arm[1] * F[:, 0]]))
            continue
        w = np.hstack([F, np.cross(arm, F)])
        if model == "soft":
            twist = np.concatenate([np.zeros(3), n])[None, :] * ((gamma / rho) * (F @ n))[:, None]
            w = np.vstack([w + twist, w - twist])
        cols.append(w)
    return np.vstack(cols).T


def _span_lp(Ws: Sequence[Array]) -> tuple[Any, NDArray[np.intp]]:
    """The LP of the module docs for every W of ``Ws``, one block each, solved by HiGHS.

    In the variables (t, s) with lambda = s 1 + t, t >= 0: D + 1 equality rows and bounds in
    place of w inequality rows, which HiGHS solves about ten times faster. The blocks share
    no variable, so the optimum of the sum of the s_k is each block's own optimum: one HiGHS
    call for a check's grasps (scipy's setup dominates a small LP).
    """
    from scipy.optimize import linprog
    from scipy.sparse import block_diag

    blocks = []
    for W in Ws:
        D, w = W.shape
        A = np.empty((D + 1, w + 1))
        A[:D, :w], A[:D, w], A[D, :w], A[D, w] = W, W.sum(axis=1), 1.0, w
        blocks.append(A)
    A_eq = block_diag(blocks, format="csc")
    b_eq = np.concatenate([np.r_[np.zeros(W.shape[0]), 1.0] for W in Ws])
    last = np.cumsum([W.shape[1] + 1 for W in Ws]) - 1  # the column of each block's s
    c = np.zeros(A_eq.shape[1])
    c[last] = -1.0  # maximise the s
    bounds = np.zeros((A_eq.shape[1], 2))
    bounds[:, 1] = np.inf
    bounds[last, 0] = -np.inf  # the s are free
    res = linprog(c, A_eq=A_eq, b_eq=b_eq, bounds=bounds, method="highs", options={"presolve": False})  # fmt: skip
    return res, last


def positive_span(W: Array) -> float:
    """s* of the LP of the module docs (HiGHS): > 0 iff some lambda > 0 has W lambda = 0.

    -inf when no lambda with sum 1 balances (the program is infeasible).
    """
    res, last = _span_lp([W])
    if res.status == 2:
        return -math.inf
    if res.status != 0:
        return math.nan
    return float(res.x[last[0]])


def _rank_verdict(W: Array) -> int | None:
    """0 where W cannot span (fewer columns than rows, or rank < D), -1 a rank near the
    tolerance, None where the LP decides."""
    D, w = W.shape
    if w < D:
        return 0
    s = np.linalg.svd(W, compute_uv=False)
    rel = s[-1] / s[0] if s[0] > 0 else 0.0
    if 0.1 * GRASP_RANK_RTOL < rel < 10.0 * GRASP_RANK_RTOL:
        return -1
    if rel <= 0.1 * GRASP_RANK_RTOL:
        return 0  # rank W < D: some wrench is resisted by no contact force
    return None


def _star_verdict(star: float) -> int:
    if math.isnan(star) or abs(star) <= TIE:
        return -1
    return int(star > 0)


def independent_verdict(W: Array) -> int:
    """1 closure, 0 not, -1 a tie (rank or s* too close to call)."""
    by_rank = _rank_verdict(W)
    return by_rank if by_rank is not None else _star_verdict(positive_span(W))


def positive_spans(Ws: Sequence[Array]) -> Array:
    """s* of every W of ``Ws`` (:func:`positive_span`), the LPs solved as one (:func:`_span_lp`).

    When the whole LP is not solved (a block with no balancing lambda makes it infeasible),
    each block is solved alone.
    """
    if len(Ws) <= 1:
        return np.array([positive_span(W) for W in Ws])
    res, last = _span_lp(Ws)
    if res.status != 0:
        return np.array([positive_span(W) for W in Ws])
    return np.asarray(res.x[last], dtype=float)


def independent_verdicts(Ws: Sequence[Array]) -> NDArray[np.int8]:
    """:func:`independent_verdict` of every W, the LPs solved together (:func:`positive_spans`)."""
    out = np.empty(len(Ws), dtype=np.int8)
    lp = []
    for g, W in enumerate(Ws):
        by_rank = _rank_verdict(W)
        if by_rank is None:
            lp.append(g)
        else:
            out[g] = by_rank
    for g, star in zip(lp, positive_spans([Ws[g] for g in lp]), strict=True):
        out[g] = _star_verdict(float(star))
    return out


def random_batch(rng: np.random.Generator, count: int, dim: int, n: int, contact: str) -> GraspBatch:  # fmt: skip
    """``count`` grasps of ``n`` contacts: points on the unit sphere (circle) about a random
    centre, normals the inward radius turned by Gaussian noise (less for two contacts, so
    that some close), mu in [0.1, 1.2]."""
    c0 = rng.uniform(-2, 2, dim)
    P = rng.normal(size=(count, n, dim))
    P /= np.linalg.norm(P, axis=2, keepdims=True)
    N = -P + rng.normal(0.0, 0.2 if n == 2 else 0.45, P.shape)
    N /= np.linalg.norm(N, axis=2, keepdims=True)
    mu = rng.uniform(0.1, 1.2, count)
    gamma = rng.uniform(0.02, 0.3, count) if contact == "soft" else None
    return GraspBatch.from_lists(list(P + c0), list(N), mu=mu, contact=contact, gamma=gamma)


def _wrenches_of(batch: GraspBatch, g: int, **kw: Any) -> Array:
    P, N = batch.grasp(g)
    model = batch.contact if batch.mu[g] > 0 else "frictionless"
    return independent_wrenches(P, N, float(batch.mu[g]), model, gamma=float(batch.gamma[g]), **kw)


def _compare(tally: Any, label: str, got: NDArray[Any], want: NDArray[Any], group: str = GROUP) -> None:  # fmt: skip
    """One check: every decided grasp's verdict equals the independent one."""
    use = (want >= 0) & (got >= 0)
    bad = np.flatnonzero(use & (got != want))
    undecided = int(((want >= 0) & (got < 0)).sum())
    detail = f"{int(use.sum())} grasps compared ({int((want[use] == 1).sum())} closure), {undecided} undecided by the oracle"  # fmt: skip
    if bad.size:
        detail += f"; {bad.size} differ, first grasps {bad[:5].tolist()} (oracle {got[bad[:5]].tolist()}, independent {want[bad[:5]].tolist()})"  # fmt: skip
    # Nothing to compare (every grasp a tie, or the oracle applies to none): skipped, said.
    tally.check(label, group, (bad.size == 0) if use.any() else None, detail)


def _independent(batch: GraspBatch, rng: np.random.Generator) -> dict[str, NDArray[np.int8]]:
    """The independent verdicts of every grasp: pyramid ones and the exact-cone bracket."""
    g_all = range(batch.count)
    circumscribed = [_wrenches_of(batch, g, kind="circumscribed") for g in g_all]
    out = {
        "inscribed": independent_verdicts([_wrenches_of(batch, g) for g in g_all]),
        "circumscribed": independent_verdicts(circumscribed),
        "exact": np.full(batch.count, -1, np.int8),
    }
    pyramid_only = batch.dim == 2 or batch.contact == "frictionless"
    bracket = [g for g in g_all if not (pyramid_only or batch.mu[g] == 0)]
    plain = np.setdiff1d(np.arange(batch.count), bracket)
    out["exact"][plain] = out["inscribed"][plain]
    phase = {g: float(rng.uniform(0, 2 * math.pi)) for g in bracket}
    lo = independent_verdicts([_wrenches_of(batch, g, k=BRACKET_EDGES, phase=phase[g]) for g in bracket])  # fmt: skip
    hi = independent_verdicts([_wrenches_of(batch, g, k=BRACKET_EDGES, kind="circumscribed", phase=phase[g]) for g in bracket])  # fmt: skip
    for g, a, b in zip(bracket, lo, hi, strict=True):
        out["exact"][g] = 1 if a == 1 else (0 if b == 0 else -1)
    return out


_ORACLES = ("socp", "lp", "lp_circumscribed", "hull", "closed_form")
_CONE = {"socp": "exact", "lp": "inscribed", "lp_circumscribed": "circumscribed", "hull": "inscribed", "closed_form": "exact"}  # fmt: skip


def _hull_epsilon(tally: Any, batch: GraspBatch, hull: Any, label: str) -> None:
    """The hull's epsilon L1 against qhull's facets of the independent wrenches."""
    from scipy.spatial import ConvexHull, QhullError

    worst, compared = 0.0, 0
    for g in np.flatnonzero(hull.verdict == 1)[:40]:
        W = _wrenches_of(batch, int(g), center=batch.center[g], rho=float(batch.rho[g]))
        try:
            eq = ConvexHull(W.T).equations
        except QhullError:
            continue
        eps = float(np.min(-eq[:, -1] / np.linalg.norm(eq[:, :-1], axis=1)))
        diff = abs(eps - float(hull.extra["epsilon_l1"][g]))
        worst = max(worst, diff if math.isfinite(diff) else math.inf)  # a NaN epsilon fails
        compared += 1
    # The epsilon of a grasp not in force closure is 0 by definition; undecided has none.
    eps_l1 = np.asarray(hull.extra["epsilon_l1"], dtype=float)
    no, undecided = hull.verdict == 0, hull.verdict == -1
    zero = bool(np.all(eps_l1[no] == 0.0)) and bool(np.all(np.isnan(eps_l1[undecided])))
    tally.check(label, GROUP, (worst <= 1e-9 and zero) if compared else None, f"{compared} closure grasps, largest |epsilon - qhull's| {worst:.2g}; epsilon 0 on each of {int(no.sum())} grasps the hull says no to: {bool(np.all(eps_l1[no] == 0.0))}; none on {int(undecided.sum())} undecided: {bool(np.all(np.isnan(eps_l1[undecided])))}")  # fmt: skip


def _hull_linf(tally: Any, batch: GraspBatch, label: str, *, limit: int = 12) -> None:
    """The hull's epsilon L-infinity against qhull's facets of the Minkowski sum, built here
    by brute force: every choice of one point per contact from {0} and its independent
    primitive wrenches (docs/method.md#n-contact-oracles)."""
    import itertools

    from scipy.spatial import ConvexHull, QhullError

    v, _, _, eps_inf = hull_verdicts(batch, linf=True)
    worst, compared = 0.0, 0
    for g in np.flatnonzero(v == 1)[:limit]:
        W = _wrenches_of(batch, int(g), center=batch.center[g], rho=float(batch.rho[g]))
        n = int(batch.sizes[g])
        e = W.shape[1] // n
        sets = [np.vstack([np.zeros(W.shape[0]), W[:, i * e : (i + 1) * e].T]) for i in range(n)]
        pts = np.array([np.sum(choice, axis=0) for choice in itertools.product(*sets)])
        try:
            eq = ConvexHull(pts).equations
        except QhullError:
            continue
        eps = float(np.min(-eq[:, -1] / np.linalg.norm(eq[:, :-1], axis=1)))
        diff = abs(eps - float(eps_inf[g]))
        worst = max(worst, diff if math.isfinite(diff) else math.inf)
        compared += 1
    tally.check(label, GROUP, (worst <= 1e-9) if compared else None, f"{compared} closure grasps, largest |epsilon L-inf - qhull's of the Minkowski sum| {worst:.2g}")  # fmt: skip


def _primitives(tally: Any, batch: GraspBatch, label: str, *, limit: int = 10) -> None:
    """The package's primitive wrenches (both pyramids) are the independent ones, as sets."""
    models = effective_models(batch)
    worst, compared = 0.0, 0
    for kind in ("inscribed", "circumscribed"):
        for g in range(min(limit, batch.count)):
            idx = np.array([g])
            A = primitive_wrenches(batch, idx, str(models[g]), GRASP_PYRAMID_EDGES, kind)[0]  # (w, D)  # fmt: skip
            theirs = _wrenches_of(batch, g, center=batch.center[g], rho=float(batch.rho[g]), kind=kind)  # (D, w)  # fmt: skip
            if A.shape != theirs.T.shape:
                worst = math.inf
                continue
            # every independent column has a package row at distance ~0, and conversely
            d = np.linalg.norm(A[:, None, :] - theirs.T[None, :, :], axis=2)
            worst = max(worst, float(d.min(axis=0).max()), float(d.min(axis=1).max()))
            compared += 1
    tally.check(label, GROUP, worst <= 1e-12 if compared else None, f"{compared} grasps x pyramids, largest distance to the independent wrenches {worst:.2g}")  # fmt: skip


def _rigid(batch: GraspBatch, rng: np.random.Generator, *, rotate: bool, scale: float = 1.0, permute: bool = False) -> GraspBatch:  # fmt: skip
    d = batch.dim
    Q = np.linalg.qr(rng.normal(size=(d, d)))[0] if rotate else np.eye(d)
    if np.linalg.det(Q) < 0:
        Q[:, 0] = -Q[:, 0]
    shift = rng.uniform(-3, 3, d)
    pts, nrm = [], []
    for g in range(batch.count):
        P, N = batch.grasp(g)
        order = rng.permutation(len(P)) if permute else np.arange(len(P))
        pts.append(scale * (P[order] @ Q.T) + shift)
        nrm.append(N[order] @ Q.T)
    gamma = batch.gamma * scale if batch.contact == "soft" else None
    return GraspBatch.from_lists(pts, nrm, mu=batch.mu, contact=batch.contact, gamma=gamma)


def _invariants(tally: Any, batch: GraspBatch, base: dict[str, Any], tag: str, rng: np.random.Generator) -> None:  # fmt: skip
    names: list[str] = [m for m in ("socp", "lp") if m in base]
    firm = np.abs(base["socp"].value) > T_TIE  # the exact cone's verdict is not a near tie
    firm_lp = np.abs(base["lp"].value) > T_TIE
    keep = {"socp": firm, "lp": firm_lp}

    def same(label: str, other: dict[str, Any], which: list[str]) -> None:
        for m in which:
            a, b = base[m].verdict, other[m].verdict
            use = keep[m] & (a >= 0) & (b >= 0)
            bad = np.flatnonzero(use & (a != b))
            tally.check(f"{label}:{m}:{tag}", INVARIANTS, bad.size == 0, f"{int(use.sum())} grasps; {bad.size} changed {bad[:5].tolist()}")  # fmt: skip

    # The hull once (qhull is the slowest oracle here): under a translation and reordering.
    moved = evaluate_grasps(_rigid(batch, rng, rotate=False, permute=True), names + ["hull"])
    keep["hull"] = firm_lp
    same("grasps:translation-and-order", moved, names + ["hull"])
    exact_only: list[str] = ["socp"] if batch.contact != "frictionless" else names
    turned = evaluate_grasps(_rigid(batch, rng, rotate=True), names)
    same("grasps:rotation", turned, exact_only if batch.dim == 3 else names)
    # the closed form too where it applies (its torques are scaled by rho, which scales
    # with the grasp): its verdict away from its own ties
    cf = [m for m in ("closed_form",) if m in base and bool(base[m].applies.any())]
    for m in cf:
        keep[m] = base[m].applies & (np.abs(np.nan_to_num(base[m].value, nan=0.0)) > 1e-9)
    scaled = evaluate_grasps(_rigid(batch, rng, rotate=False, scale=3.7), names + cf)
    same("grasps:scale", scaled, names + cf)
    for m in cf:  # and its margin, in units of rho, is the same number
        use = keep[m] & scaled[m].applies
        gap = float(np.max(np.abs(scaled[m].value[use] - base[m].value[use]), initial=0.0))
        tally.check(f"grasps:scale:{m}-margin:{tag}", INVARIANTS, gap <= 1e-9, f"{int(use.sum())} grasps scaled by 3.7: margins differ by at most {gap:.1e}")  # fmt: skip
    if batch.contact != "frictionless":
        more = evaluate_grasps(batch.with_mu(batch.mu * 1.3), names)
        for m in names:
            lost = np.flatnonzero(keep[m] & (base[m].verdict == 1) & (more[m].verdict == 0))
            tally.check(f"grasps:mu-monotone:{m}:{tag}", INVARIANTS, lost.size == 0, f"{lost.size} grasps closed at mu and not at 1.3 mu {lost[:5].tolist()}")  # fmt: skip
    if "lp_circumscribed" in base:
        lp, ex, circ = base["lp"].verdict, base["socp"].verdict, base["lp_circumscribed"].verdict
        broken = np.flatnonzero(((lp == 1) & (ex == 0) & firm) | ((ex == 1) & (circ == 0) & firm))
        tally.check(f"grasps:pyramid-nesting:{tag}", INVARIANTS, broken.size == 0, f"inscribed <= exact <= circumscribed broken on {broken.size} grasps {broken[:5].tolist()}")  # fmt: skip


def _hand_cases(tally: Any) -> None:
    for case in grasp_cases():
        got = evaluate_grasps(case.batch, list(_ORACLES), k=case.k)
        for name, mv in got.items():
            if not mv.applies[0]:
                continue
            want = int(case.expected[_CONE[name]])
            tally.check(f"grasps:case:{case.name}:{name}", "grasps-cases", int(mv.verdict[0]) == want, f"{name} says {int(mv.verdict[0])}, by hand {want} ({case.why})")  # fmt: skip


_P2, _N2 = [[[0.0, 0], [1.0, 0]]], [[[1.0, 0], [-1.0, 0]]]
_P3, _N3 = [[[0.0, 0, 0], [1.0, 0, 0]]], [[[1.0, 0, 0], [-1.0, 0, 0]]]


def _grasp(P: Any = _P2, N: Any = _N2, mu: Any = 0.5, **kw: Any) -> GraspBatch:
    return GraspBatch.from_lists(P, N, mu=mu, **kw)


def _refusals() -> tuple[tuple[str, Any, str], ...]:
    """(name, call, words): each bad grasp input and what its refusal must say (README,
    "Input bounds": the bound is named; the numbers as the guide states them)."""
    tiny = 0.1 / MAX_COORDINATE
    a = _grasp()
    return (
        (
            "coincident contacts",
            lambda: _grasp([[[0.0, 0, 0], [tiny, 0, 0]]], _N3),
            "span less than 1e-50",
        ),  # fmt: skip
        ("a NaN normal", lambda: _grasp(N=[[[1.0, 0], [np.nan, 0]]]), "grasp 0"),
        ("a NaN point", lambda: _grasp(P=[[[0.0, 0], [np.inf, 0]]]), "non-finite"),
        ("a zero normal", lambda: _grasp(N=[[[1.0, 0], [0.0, 0]]]), "zero normal"),
        ("one contact", lambda: _grasp([[[0.0, 0]]], [[[1.0, 0]]]), "at least 2"),
        ("mu past the bound", lambda: _grasp(mu=2e12), "[0, 1e+12]"),
        ("a negative mu", lambda: _grasp(mu=-0.1), "mu must be"),
        ("mu of words", lambda: _grasp(mu="high"), "mu must be a number"),
        ("rho 0", lambda: _grasp(rho=[0.0]), "rho = 0 given; it must be a positive length"),
        ("rho -1", lambda: _grasp(rho=[-1.0]), "rho = -1 given; it must be a positive length"),
        ("rho past 1e50", lambda: _grasp(rho=[1e51]), "within [1e-50, 1e+50]"),
        ("a coordinate past 1e50", lambda: _grasp(P=[[[0.0, 0], [2e50, 0]]]), "exceeds 1e+50"),
        (
            "points of 4 numbers",
            lambda: _grasp(P=[[[0.0, 0, 0, 0], [1.0, 0, 0, 0]]]),
            "[x, y] or [x, y, z]",
        ),  # fmt: skip
        # three points in the plane, so the count of points is not the dimension
        (
            "fewer normals than points",
            lambda: _grasp(P=[[[0.0, 0], [1.0, 0], [0.0, 1.0]]]),
            "grasp 0: 2 normals for 3 points",
        ),  # fmt: skip
        ("mixed dimensions", lambda: _grasp(_P2 + _P3, _N2 + _N3), "mixed dimensions"),
        (
            "points and normals of different counts",
            lambda: _grasp(_P2 + _P2, _N2),
            "2 grasps of points but 1",
        ),  # fmt: skip
        ("no grasps", lambda: _grasp([], []), "no grasps given"),
        (
            "an unknown contact model",
            lambda: _grasp(contact="sticky"),
            "contact model must be one of",
        ),  # fmt: skip
        ("soft contacts in the plane", lambda: _grasp(contact="soft"), "soft contacts need 3-D"),
        (
            "a negative gamma",
            lambda: _grasp(_P3, _N3, contact="soft", gamma=[-1.0]),
            "gamma (torsional friction) must be within [0, 1e+50]",
        ),  # fmt: skip
        ("joined across dimensions", lambda: a.joined(_grasp(_P3, _N3)), "cannot join 3-D"),
        ("joined with the same names", lambda: a.joined(_grasp()), "appear in both batches"),
        (
            "gamma past 1e50",
            lambda: _grasp(_P3, _N3, contact="soft", gamma=[2e50]),
            "gamma (torsional friction) must be within [0, 1e+50]",
        ),  # fmt: skip
        ("a pyramid of 2 edges", lambda: parse_cone("pyramid:2"), "K >= 3"),
        ("an unknown cone", lambda: parse_cone("round"), "'exact' or 'pyramid:K'"),
        (
            "a negative gamma through with_contact",
            lambda: _grasp(_P3, _N3).with_contact("soft", [-1.0]),
            "gamma (torsional friction) must be within [0, 1e+50]",
        ),  # fmt: skip
    )


def _accepted() -> tuple[tuple[str, Any], ...]:
    """(name, call): grasp inputs just inside their bounds, which must be accepted."""
    return (
        ("gamma 0", lambda: _grasp(_P3, _N3, contact="soft", gamma=[0.0])),
        ("gamma 0.5", lambda: _grasp(_P3, _N3, contact="soft", gamma=[0.5])),
        ("gamma 1e50", lambda: _grasp(_P3, _N3, contact="soft", gamma=[1e50])),
        ("gamma by default", lambda: _grasp(_P3, _N3, contact="soft")),
        ("gamma 0.5 through with_contact", lambda: _grasp(_P3, _N3).with_contact("soft", [0.5])),
        ("gamma by default through with_contact", lambda: _grasp(_P3, _N3).with_contact("soft")),
        ("mu 0", lambda: _grasp(mu=0.0)),
        ("mu 1e12", lambda: _grasp(mu=1e12)),
        ("rho 1e50", lambda: _grasp(rho=[1e50])),
        ("a coordinate at 1e50", lambda: _grasp(P=[[[0.0, 0], [1e50, 0]]])),
    )


def _cones_read(tally: Any) -> None:
    """The cone options as the guide spells them."""
    got = [parse_cone(t) for t in ("exact", " exact ", "pyramid:8", "pyramid:3")]
    want = [("exact", None), ("exact", None), ("pyramid", 8), ("pyramid", 3)]
    tally.check("grasps:cone-options", "grasps-cases", got == want, f"{got}, want {want}")


def _refused(tally: Any) -> None:
    """Bad grasps are refused with a message naming the grasp and the bound it broke."""
    for name, call, words in _refusals():
        check_refusal(tally, f"grasps:refused:{name}", "grasps-cases", call, DualGraspError, (words,))  # fmt: skip
    for name, call in _accepted():
        check_refusal(tally, f"grasps:accepted:{name}", "grasps-cases", call, None)


def _stopped_programs(tally: Any) -> None:
    """Programs stopped short (iteration limits, tolerances no solver meets) decide
    nothing: every status but Solved and PrimalInfeasible is undecided (-1) on every
    n-contact program, and a program of no grasps has no rows of grasps."""
    rng = np.random.default_rng(7)
    batch = random_batch(rng, 12, 3, 3, "hard")
    tight = {"tol_gap_abs": 1e-30, "tol_gap_rel": 1e-30, "tol_feas": 1e-30, "tol_ktratio": 1e-30, "max_iter": 40}  # fmt: skip
    for kind in ("socp", "lp"):
        for opts in ({"max_iter": 1}, {"max_iter": 3}, {"settings": tight}):
            v, t, code = program_verdicts(kind, batch, solver_options=opts)
            names = {PROGRAM_STATUS[c] for c in code}
            off = ~np.isin(code, (PROGRAM_STATUS.index("Solved"), PROGRAM_STATUS.index("PrimalInfeasible")))  # fmt: skip
            ok = bool(np.all(v[off] == -1))
            tally.check(f"grasps:stopped:{kind}:{'max_iter=' + str(opts['max_iter']) if 'max_iter' in opts else 'tight'}", "grasps-cases", ok and bool(off.any()), f"statuses {sorted(names)}: {int(off.sum())} neither Solved nor PrimalInfeasible, " + ("every one undecided" if ok else "some given a verdict"))  # fmt: skip
    empty = np.zeros(0, dtype=np.intp)
    shapes_ = []
    for kind in ("socp", "lp"):
        for b in (batch, random_batch(rng, 2, 2, 2, "hard")):
            prog = build_grasp_program(kind, b, empty, "hard")
            shapes_.append((kind, b.dim, prog.A.shape, prog.q.shape))
    ok = all(a[0] == 0 and a[2] == q[0] for _, _, a, q in shapes_)
    tally.check("grasps:program-of-no-grasps", "grasps-cases", ok, f"programs of no grasps: A {[s[2] for s in shapes_]}, columns {[s[3][0] for s in shapes_]}")  # fmt: skip


def _program_rows(tally: Any) -> None:
    """The rows of eq. 13.3 counted by hand, as docs/method.md#n-contact states them: D + 1
    equalities (G f = 0 and the normal forces' sum), then per contact one row for a
    frictionless finger (f_n >= t), two for a soft finger's torsion, and its friction cone
    (K facet rows of eq. 13.5 for the LP, one second-order cone of size d for the SOCP);
    K = 8 in 3-D (k = 8) and 2 in the plane. Extra rows left empty would not change a
    verdict, only the program every user reads through ``build_grasp_program``."""
    rng = np.random.default_rng(13)
    wrong, seen = [], 0
    for d, D, K in ((2, 3, 2), (3, 6, 8)):
        for n in (3, 4):
            b = random_batch(rng, 2, d, n, "hard")
            idx = np.arange(2, dtype=np.intp)
            for model in ("frictionless", "hard", "soft") if d == 3 else ("frictionless", "hard"):
                for kind in ("lp", "socp"):
                    c = {"frictionless": 1, "hard": d, "soft": d + 1}[model]
                    nn = n * (model == "frictionless") + 2 * n * (model == "soft") + n * K * (model != "frictionless" and kind == "lp")  # fmt: skip
                    want = [("zero", D + 1)] + ([("nonneg", nn)] if nn else []) + [("soc", d)] * (n * (model != "frictionless" and kind == "socp"))  # fmt: skip
                    prog = build_grasp_program(kind, b, idx, model)
                    rows = sum(size for _, size in want)
                    seen += 1
                    shape = (2, rows, n * c + 1)
                    if [tuple(x) for x in prog.cones] != want or prog.A.shape != shape:
                        wrong.append(f"d {d}, n {n}, {model} {kind}: cones {list(prog.cones)}, A {prog.A.shape}; by hand {want}, {shape}")  # fmt: skip
    tally.check("grasps:program-rows", "grasps-cases", not wrong, f"{seen} programs (d 2 and 3, n 3 and 4, every model and kind): rows and cones as eq. 13.3 counts them" + (f"; {len(wrong)} off, first {wrong[0]}" if wrong else ""))  # fmt: skip


def _tilted_coplanar(tally: Any, count: int = 200) -> None:
    """Three hard contacts in one plane with normals tilted out of it by alpha (up to 1.3
    theta, either way): the closed form's sectors of half-angle beta, cos theta = cos alpha
    cos beta (eq. 13.7), against the independent oracle's exact-cone bracket, grasp by
    grasp, where both decide. Random planar grasps have alpha = 0 (beta = theta), where
    eq. 13.7 cannot show a wrong beta. Its own generator (seed 13): the campaign's stream,
    and so the random batches the other checks draw, stay as they were."""
    rng = np.random.default_rng(13)
    mu = 0.6
    theta = math.atan(mu)
    P, N = [], []
    for _ in range(count):
        tri = np.column_stack([rng.uniform(-1, 1, (3, 2)), np.zeros(3)])
        aim = tri.mean(axis=0) + np.append(rng.uniform(-0.2, 0.2, 2), 0.0)
        inward = aim - tri
        inward /= np.linalg.norm(inward, axis=1, keepdims=True)
        alpha = rng.uniform(0.0, 1.3 * theta, 3) * rng.choice([-1.0, 1.0], 3)
        N.append(np.cos(alpha)[:, None] * inward + np.sin(alpha)[:, None] * np.array([0.0, 0.0, 1.0]))  # fmt: skip
        P.append(tri)
    batch = _grasp(P, N, mu=mu)
    cf = evaluate_grasps(batch, ["closed_form"])["closed_form"]
    want = _independent(batch, rng)["exact"]
    both = cf.applies & (cf.verdict >= 0) & (want >= 0)
    off = np.flatnonzero(both & (cf.verdict != want))
    tally.check("grasps:tilted-coplanar", "grasps-independent", int(both.sum()) >= count // 2 and off.size == 0 and 0 < int(want[both].sum()) < int(both.sum()), f"{count} coplanar hard grasps, normals tilted up to 1.3 theta out of the plane: {int(both.sum())} decided by both, {int(want[both].sum())} closed" + (f"; {off.size} differ, first grasp {off[0]} (closed form {cf.verdict[off[0]]}, independent {want[off[0]]})" if off.size else ", the same verdicts"))  # fmt: skip


def _defaults_and_options(tally: Any) -> None:
    """What a user gets without saying: a soft contact's gamma is GRASP_SOFT_GAMMA_REL
    (0.1, pinned to docs/method.md's table by interface:documented-values) of the grasp's
    torque scale rho when the input gives none, whether rho is its own default or given;
    and the n-contact programs take every solver option of the pair programs but ``tau``
    (no threshold: eq. 13.3's rule reads t* itself), each with the same verdicts, and
    refuse ``tau`` naming it."""
    P = [[[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0]]]
    N = [[[1.0, 0, 0], [-1.0, 0, 0], [0, -1.0, 0]]]
    told = []
    for rho in (None, 2.5):
        b = GraspBatch.from_lists(P, N, mu=0.5, contact="soft", rho=None if rho is None else [rho])
        told.append(abs(float(b.gamma[0]) - GRASP_SOFT_GAMMA_REL * float(b.rho[0])) <= 1e-15 * float(b.rho[0]))  # fmt: skip
    tally.check("grasps:default-gamma", "grasps-cases", all(told), f"gamma left out, rho its default and 2.5: gamma is 0.1 rho: {told}")  # fmt: skip
    batch = random_batch(np.random.default_rng(3), 6, 3, 3, "hard")
    base = program_verdicts("socp", batch)[0]
    said: list[object] = []
    for opts in ({"workers": 1}, {"batch_size": 2}, {"strategy": "per_pair"}, {"max_iter": 200}, {"settings": {"tol_gap_abs": 1e-9}}):  # fmt: skip
        try:
            said.append(
                bool((program_verdicts("socp", batch, solver_options=opts)[0] == base).all())
            )
        except DualGraspError as exc:
            said.append(f"{next(iter(opts))}: {exc}")
    tally.check("grasps:solver-options", "grasps-cases", said == [True] * 5, f"workers, batch_size, strategy, max_iter, settings, each with the same verdicts: {said}")  # fmt: skip
    check_refusal(tally, "grasps:solver-options:tau", "grasps-cases", lambda: program_verdicts("socp", batch, solver_options={"tau": 1e-9}), InputError, ("unknown solver option 'tau'",))  # fmt: skip


def _collinear_only(tally: Any) -> None:
    """A batch whose 3-contact 3-D grasps all have their contacts on one line (rank G = 5:
    no force resists a torque about the line, so no closure, by hand and by the
    independent rank test): every oracle that applies says 0, without failing on a group
    left with no full-rank grasp."""
    P = [[[0.0, 0, 0], [1.0, 0, 0], [2.5, 0, 0]], [[0.0, 1, 1], [0.0, 2, 2], [0.0, 4, 4]]]
    N = [[[1.0, 0, 0], [0.0, 1, 0], [-1.0, 0, 0]], [[0.0, 1, -1], [1.0, 0, 0], [0.0, -1, 0]]]
    batch = _grasp(P, N)
    try:
        got = evaluate_grasps(batch, list(_ORACLES))
    except Exception as exc:  # a crash is what this check is for
        tally.check("grasps:collinear-only", "grasps-cases", False, f"{type(exc).__name__}: {exc}")
        return
    said = {name: mv.verdict.tolist() for name, mv in got.items() if mv.applies.all()}
    want = independent_verdicts([_wrenches_of(batch, g) for g in range(2)]).tolist()
    ok = want == [0, 0] and "closed_form" in said and all(v == [0, 0] for v in said.values())
    tally.check("grasps:collinear-only", "grasps-cases", ok, f"two grasps of 3 collinear contacts: {said} (by hand and the rank test {want}: no closure)")  # fmt: skip


#: Planar grasps of 2 and 3 contacts (points, normals), facing each other.
_TWO_AND_THREE = (
    [[[0.0, 0], [1.0, 0]], [[0.0, 0], [1.0, 0], [0.5, 1.0]]],
    [[[1.0, 0], [-1.0, 0]], [[1.0, 0], [-1.0, 0], [0.0, -1.0]]],
)


def _too_few_wrenches(tally: Any) -> None:
    """Frictionless planar grasps of 2 and 3 contacts have 2 and 3 wrenches, fewer than the
    D + 1 = 4 that can positively span the plane's wrench space: never closure, by hand.
    The hull says so (a "no", not qhull's error on too few points), as the programs do."""
    got = evaluate_grasps(_grasp(*_TWO_AND_THREE, contact="frictionless"), ["hull", "socp", "lp"])  # fmt: skip
    said = {name: mv.verdict.tolist() for name, mv in got.items()}
    tally.check("grasps:too-few-wrenches", "grasps-cases", all(v == [0, 0] for v in said.values()), f"frictionless grasps of 2 and 3 contacts in the plane: {said} (by hand [0, 0])")  # fmt: skip


def _seconds(tally: Any) -> None:
    """What each oracle reports of its own time lies within the wall time of the call."""
    start = time.perf_counter()
    runs = evaluate_grasps(_grasp(*_TWO_AND_THREE), list(_ORACLES))
    wall = time.perf_counter() - start
    secs = {name: mv.seconds for name, mv in runs.items()}
    tally.check("grasps:seconds", "grasps-cases", all(0.0 <= t <= wall for t in secs.values()), f"seconds {', '.join(f'{k} {v:.2g}' for k, v in secs.items())}; the call took {wall:.2g}")  # fmt: skip


def check_grasp_oracles(tally: Any, rng: np.random.Generator, *, count: int = 40) -> None:
    """Every check of the module docs, on ``count`` random grasps per (d, n, contact)."""
    _hand_cases(tally)
    _refused(tally)
    _stopped_programs(tally)
    _collinear_only(tally)
    _program_rows(tally)
    _defaults_and_options(tally)
    _tilted_coplanar(tally)
    _too_few_wrenches(tally)
    _seconds(tally)
    _cones_read(tally)
    layouts = [(2, 2, "hard"), (2, 3, "hard"), (2, 4, "hard"), (2, 4, "frictionless"), (3, 2, "soft"), (3, 3, "hard"), (3, 3, "soft"), (3, 4, "hard")]  # fmt: skip
    for dim, n, contact in layouts:
        batch = random_batch(rng, count, dim, n, contact)
        tag = f"d{dim}-n{n}-{contact}"
        names = list(_ORACLES)  # the closed form says where it applies (n = 2, and the span cases)
        got = evaluate_grasps(batch, names)
        want = _independent(batch, rng)
        for name in names:
            mv = got[name]
            if not mv.applies.any():  # a closed form of other layouts: nothing to hold it to
                continue
            v = np.where(mv.applies, mv.verdict, -1).astype(np.int8)
            _compare(tally, f"grasps:{name}:{tag}", v, want[_CONE[name]])
        _hull_epsilon(tally, batch, got["hull"], f"grasps:hull-epsilon:{tag}")
        _primitives(tally, batch, f"grasps:primitive-wrenches:{tag}")
        if dim == 2:  # (e + 1)^n points: cheap in the plane
            _hull_linf(tally, batch, f"grasps:hull-epsilon-linf:{tag}")
        _invariants(tally, batch, got, tag, rng)
