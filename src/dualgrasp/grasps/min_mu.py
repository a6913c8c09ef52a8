"""The exact minimal friction coefficient mu* of n-contact grasps (docs/method.md#min-mu).

``mu*`` is the smallest friction coefficient at which a grasp is force closure under a
stated contact model (``hard``; ``soft`` with the separate torsion model |m| <= gamma f_n;
``frictionless``, where mu does not enter) and **exact** Coulomb cones:

    mu* = inf { mu >= 0 : the grasp is force closure at mu }.

*Monotone in mu.* For mu > 0 the grasp matrix G does not depend on mu and the cones are
nested, int C(mu1) ⊂ int C(mu2) for mu1 < mu2 (the torsion interval does not move), so a
force strictly inside the cones at mu1 is strictly inside at mu2; a frictionless closure
(mu = 0, f_t = 0, f_n > 0) is strictly inside every cone with mu > 0. The set of mu that
close is therefore empty, all of [0, inf) or the *open* ray (mu*, inf): open because a
force strictly inside at mu is strictly inside at mu - eps. So mu* is **attained** only
when mu* = 0 and the grasp is frictionless force closure; the planar antipodal pair's
tan(a) is an infimum.

*Exact where a closed form exists*: rank G < D (no mu closes it: two hard 3-D contacts
have rank 5), two planar contacts and two soft contacts whose line and normals are coplanar
(the contact line must lie strictly inside both cones: mu* = tan of the larger angle
between the line and an inward normal, squeeze or spread, inf from 90 deg), and
frictionless closure at mu = 0. Elsewhere, *bisection on log mu* with the SOCP of
`dualgrasp.grasps.programs`, batched over every open grasp at each round. A step is a
verdict only when it is certain: t* > band (closure; t* > 0 is closure exactly and the
band, ``MIN_MU_BAND * max(1, mu)``, exceeds the solver's error) or PrimalInfeasible,
rank G < D, t* < -band (no closure). By monotonicity a "no" at ``lower`` and a "yes" at
``upper`` certify ``lower <= mu* < upper``. Steps in the band, and steps whose solver
status is neither Solved nor PrimalInfeasible, are never a verdict: they are kept, the
bracket is narrowed around them from both sides, and a status met is named ("inconclusive"
when the bracket could not then be narrowed to rtol). Each grasp's program is solved alone
(`dualgrasp.config.MIN_MU_SOLVER_BATCH`), so its mu* does not depend on the other grasps.
The final ``upper`` is confirmed by a fresh solver with tolerances 1000 times tighter
(`dualgrasp.config.MIN_MU_SOLVER_SETTINGS`): where it is not, the bracket's top is moved up
to the first mu that is ("solver resolution").

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> c, s = 1 / (1 + 0.3 ** 2) ** 0.5, 0.3 / (1 + 0.3 ** 2) ** 0.5
>>> b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[c, s], [-c, s]]], mu=0.1)
>>> r = min_mu(b)
>>> round(float(r.mu_star[0]), 12), bool(r.attained[0]), r.method(0)
(0.3, False, 'closed form: two planar contacts, line test')
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import (
    MIN_MU_BAND,
    MIN_MU_FLOOR,
    MIN_MU_MAX,
    MIN_MU_MAX_ROUNDS,
    MIN_MU_RTOL,
    MIN_MU_SOLVER_BATCH,
    MIN_MU_SOLVER_SETTINGS,
)
from dualgrasp.errors import InputError

from .closed_form import coplanar
from .matrix import full_rank, grasp_matrix
from .model import GraspBatch
from .solve import PROGRAM_STATUS, program_verdicts

__all__ = ["MIN_MU_METHODS", "MIN_MU_STATUS", "MinMu", "line_test_mu", "line_thresholds", "min_mu"]

FloatArray = NDArray[np.float64]

#: How a grasp's mu* was found (`MinMu.method_code` indexes this).
MIN_MU_METHODS: tuple[str, ...] = (
    "closed form: two planar contacts, line test",
    "closed form: two soft contacts, coplanar line test",
    "closed form: rank G < D",
    "program at mu = 0: frictionless closure",
    "frictionless contacts: program at mu = 0",
    "bisection on the SOCP",
)
_PLANAR, _SOFT_LINE, _RANK, _AT_ZERO, _FRICTIONLESS, _BISECT = range(6)

#: How far a grasp's bracket got (`MinMu.status_code` indexes this).
MIN_MU_STATUS: tuple[str, ...] = (
    "exact",  # a closed form or the program at mu = 0: lower = upper = mu*
    "converged",  # upper - lower <= rtol * upper
    "solver resolution",  # steps with |t*| <= band remain inside the (certified) bracket
    "below floor",  # closure at upper <= floor (1 + rtol), not shown at any mu > 0 below
    "no closure up to the cap",  # mu* = inf as far as mu_max: lower = mu_max, upper = inf
    "inconclusive",  # a solver status neither yes nor no met, the bracket not narrowed to rtol
    "non-monotone",  # a certified no above a certified yes (the solver contradicted itself)
    "max rounds",  # the round limit was reached first
)
_EXACT, _CONVERGED, _RESOLUTION, _BELOW, _CAP, _INCONCLUSIVE, _NONMONO, _MAXROUNDS = range(8)

_SOLVED = PROGRAM_STATUS.index("Solved")
_INFEASIBLE = PROGRAM_STATUS.index("PrimalInfeasible")
_RANKDEF = PROGRAM_STATUS.index("RankDeficient")
_YES, _NO, _INBAND, _UNDECIDED = 1, 0, 2, -1

#: The torsion model stated with every result.
TORSION = {
    "frictionless": "none (frictionless: force along the normal)",
    "hard": "none (hard point contact)",
    "soft": "separate: |m| <= gamma f_n beside the friction cone (gamma per grasp)",
}


@dataclass(frozen=True, eq=False)
class MinMu:
    """mu* of every grasp of a batch, with its certified bracket (see `min_mu`).

    Attributes
    ----------
    mu_star : ndarray (B,)
        The minimal friction coefficient: exact for a closed form; the bracket's midpoint
        for a bisection (the midpoint of the steps without a verdict when some remain
        inside); ``inf`` when no mu closes the grasp (or none up to the cap); NaN when the
        solver stopped before any bracket was found.
    lower, upper : ndarray (B,)
        ``lower <= mu* < upper`` (``<=`` for a closed form, where both equal mu*): the
        program says no closure at ``lower`` (or lower = 0) and closure at ``upper``;
        upper = inf when no closure was found.
    attained : ndarray of bool (B,)
        Force closure at mu* itself: only mu* = 0 with frictionless closure.
    method_code : ndarray of int8 (B,)
        Into `MIN_MU_METHODS`.
    status_code : ndarray of int8 (B,)
        Into `MIN_MU_STATUS`.
    probes : ndarray of intp (B,)
        Programs solved for the grasp.
    solver_status : ndarray of int16 (B,)
        Into `dualgrasp.grasps.solve.PROGRAM_STATUS`: the last status that was neither yes
        nor no (AlmostSolved, MaxIterations...), -1 when none was met.
    contact : str
        The contact model (per grasp the effective one: soft with gamma = 0 is hard).
    torsion : str
    gamma, names
        Per grasp.
    rtol, mu_max, floor, band : float
        The bisection's settings (`dualgrasp.config.MIN_MU_RTOL`, ...).
    rounds : int
        Batched program calls in all.
    seconds : float
    """

    mu_star: FloatArray
    lower: FloatArray
    upper: FloatArray
    attained: NDArray[np.bool_]
    method_code: NDArray[np.int8]
    status_code: NDArray[np.int8]
    probes: NDArray[np.intp]
    solver_status: NDArray[np.int16]
    contact: str
    torsion: str
    gamma: FloatArray
    names: tuple[str, ...]
    rtol: float
    mu_max: float
    floor: float
    band: float
    rounds: int
    seconds: float

    @property
    def count(self) -> int:
        return int(self.mu_star.size)

    def method(self, g: int) -> str:
        return MIN_MU_METHODS[int(self.method_code[g])]

    def status(self, g: int) -> str:
        return MIN_MU_STATUS[int(self.status_code[g])]

    def result(self, g: int) -> dict[str, Any]:
        """Grasp ``g`` as JSON-ready values (inf stays inf: the CLI writes it as null)."""
        out: dict[str, Any] = {
            "mu_star": float(self.mu_star[g]),
            "lower": float(self.lower[g]),
            "upper": float(self.upper[g]),
            "attained": bool(self.attained[g]),
            "method": self.method(g),
            "status": self.status(g),
            "probes": int(self.probes[g]),
        }
        if self.solver_status[g] >= 0:
            out["solver_status"] = PROGRAM_STATUS[int(self.solver_status[g])]
        return out

    def results(self) -> list[dict[str, Any]]:
        return [self.result(g) for g in range(self.count)]

    def counts(self) -> dict[str, dict[str, int]]:
        """Grasps per method and per status (names with a count only)."""
        m = np.bincount(self.method_code.astype(np.intp), minlength=len(MIN_MU_METHODS))
        s = np.bincount(self.status_code.astype(np.intp), minlength=len(MIN_MU_STATUS))
        return {
            "method": {k: int(v) for k, v in zip(MIN_MU_METHODS, m, strict=True) if v},
            "status": {k: int(v) for k, v in zip(MIN_MU_STATUS, s, strict=True) if v},
        }

    def settings(self) -> dict[str, Any]:
        """What every result is relative to (the JSON's top-level ``min_mu``)."""
        return {
            "cone": "exact", "contact": self.contact, "torsion": self.torsion,
            "rtol": self.rtol, "mu_max": self.mu_max, "floor": self.floor,
            "band": f"|t*| <= {self.band:g} max(1, mu)", "rounds": self.rounds,
            "seconds": self.seconds, **self.counts(),
        }  # fmt: skip


def _tan_angle(u: FloatArray, v: FloatArray) -> FloatArray:
    """tan of the angle between unit vectors (inf from 90 deg), without arctan/tan."""
    c = (u * v).sum(axis=-1)
    if u.shape[-1] == 2:
        s = np.abs(u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0])
    else:
        s = np.linalg.norm(np.cross(u, v), axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(c > 0, s / c, np.inf)


def line_thresholds(P: FloatArray, N: FloatArray) -> dict[str, FloatArray]:
    """The friction thresholds of the two-contact line test, (M,) each, from (M, 2, d).

    ``squeeze``: the line from contact 1 towards 2 inside cone 1 and its reverse inside cone
    2 (the larger tan of the two angles, eq. 14.2); ``spread``: both reversed; ``axis``: the
    line's *axis* against each normal's axis, direction ignored (tan of the angle between the
    lines, |n x d| / |n . d|): what a test of ``|n . d|`` (sign-blind) compares with mu.
    inf from 90 deg.

    Examples
    --------
    >>> P = np.array([[[0.0, 0.0], [1.0, 0.0]]])
    >>> N = np.array([[[-1.0, 0.0], [-1.0, 0.0]]])  # both normals along +x: one finger pulls
    >>> {k: float(v[0]) for k, v in line_thresholds(P, N).items()}
    {'squeeze': inf, 'spread': inf, 'axis': 0.0}
    """
    d = P[:, 1] - P[:, 0]
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    n1, n2 = N[:, 0], N[:, 1]
    axis = np.maximum(
        _tan_angle(d, n1 * np.sign((d * n1).sum(axis=1))[:, None]),
        _tan_angle(d, n2 * np.sign((d * n2).sum(axis=1))[:, None]),
    )
    return {
        "squeeze": np.maximum(_tan_angle(d, n1), _tan_angle(-d, n2)),
        "spread": np.maximum(_tan_angle(-d, n1), _tan_angle(d, n2)),
        "axis": axis,
    }


def line_test_mu(P: FloatArray, N: FloatArray) -> FloatArray:
    """mu* of the two-contact line test, (M,) from points and inward normals (M, 2, d).

    Squeeze (the line from contact 1 towards 2 inside cone 1, its reverse inside cone 2)
    or spread (both reversed): mu* = min over the two of the larger tan(angle), inf when an
    angle is >= 90 deg (eq. 14.2; `line_thresholds`).

    Examples
    --------
    >>> P = np.array([[[0.0, 0.0], [1.0, 0.0]]])
    >>> N = np.array([[[1.0, 0.0], [-np.cos(0.2), np.sin(0.2)]]])
    >>> bool(np.isclose(line_test_mu(P, N)[0], np.tan(0.2), rtol=1e-15))
    True
    """
    t = line_thresholds(P, N)
    return np.minimum(t["squeeze"], t["spread"])


def _effective(batch: GraspBatch) -> NDArray[np.str_]:
    """The model of each grasp at every mu > 0 (soft with gamma = 0 is hard)."""
    out = np.full(batch.count, batch.contact, dtype="<U12")
    if batch.contact == "soft":
        out[batch.gamma <= 0] = "hard"
    return out


def _probe(
    batch: GraspBatch, index: NDArray[np.intp], mu: FloatArray, band: float,
    backend: str, solver_options: Mapping[str, Any] | None,
) -> tuple[NDArray[np.int8], NDArray[np.int16]]:  # fmt: skip
    """Certain outcomes (_YES, _NO, _INBAND, _UNDECIDED) of the SOCP of grasps ``index``
    (repeats allowed) at friction ``mu``, and the program statuses."""
    if index.size == 0:
        return np.zeros(0, dtype=np.int8), np.zeros(0, dtype=np.int16)
    sub = batch.subset(index).with_mu(mu)
    opts = {"batch_size": MIN_MU_SOLVER_BATCH, **dict(solver_options or {})}
    _, t, code = program_verdicts("socp", sub, backend=backend, solver_options=opts)
    width = band * np.maximum(1.0, mu)
    out = np.full(index.size, _UNDECIDED, dtype=np.int8)
    solved = code == _SOLVED
    out[solved] = _INBAND
    out[solved & (t > width)] = _YES
    out[(solved & (t < -width)) | (code == _INFEASIBLE) | (code == _RANKDEF)] = _NO
    return out, code


def _check_settings(rtol: float, mu_max: float, floor: float, max_rounds: int) -> None:
    if not (isinstance(rtol, int | float) and 1e-15 <= rtol < 1):
        raise InputError(f"rtol must be a number in [1e-15, 1), got {rtol!r}")
    if not (isinstance(floor, int | float) and isinstance(mu_max, int | float) and 0 < floor < mu_max <= 1e12):  # fmt: skip
        raise InputError(f"need 0 < floor < mu_max <= 1e12, got floor={floor!r}, mu_max={mu_max!r}")
    if not (isinstance(max_rounds, int) and max_rounds >= 1):
        raise InputError(f"max_rounds must be an integer >= 1, got {max_rounds!r}")


@dataclass(eq=False)
class _Search:
    """The working state of one `min_mu` call: every grasp's bracket, how and how far.

    Mutable on purpose (the phases narrow it in turn); `result` freezes it into a `MinMu`.
    """

    batch: GraspBatch
    band: float
    backend: str
    solver_options: Mapping[str, Any] | None
    start: float

    def __post_init__(self) -> None:
        B = self.batch.count
        self.mu_star = np.full(B, np.nan)
        self.lower = np.zeros(B)
        self.upper = np.full(B, np.inf)
        self.attained = np.zeros(B, dtype=bool)
        self.method = np.full(B, _BISECT, dtype=np.int8)
        self.status = np.full(B, _INCONCLUSIVE, dtype=np.int8)
        self.probes = np.zeros(B, dtype=np.intp)
        self.solver_status = np.full(B, -1, dtype=np.int16)
        self.todo = np.ones(B, dtype=bool)
        # the smallest and largest band steps inside (lower, upper)
        self.blo = np.full(B, np.nan)
        self.bhi = np.full(B, np.nan)
        self.rounds = 0

    def decide(self, idx: NDArray[np.intp], value: FloatArray | float, how: int, at_zero: bool = False) -> None:  # fmt: skip
        """Grasps ``idx`` closed: mu* = ``value`` exactly, found by ``how``."""
        self.mu_star[idx] = value
        self.lower[idx] = value
        self.upper[idx] = value
        self.attained[idx] = at_zero
        self.method[idx] = how
        self.status[idx] = _EXACT
        self.todo[idx] = False

    def probe(self, idx: NDArray[np.intp], mu: FloatArray) -> tuple[NDArray[np.int8], NDArray[np.int16]]:  # fmt: skip
        """One round: the SOCP of grasps ``idx`` at ``mu``, batched."""
        self.rounds += 1
        np.add.at(self.probes, idx, 1)
        return _probe(self.batch, idx, mu, self.band, self.backend, self.solver_options)

    def stop_undecided(self, idx: NDArray[np.intp], code: NDArray[np.int16]) -> None:
        self.status[idx] = _INCONCLUSIVE
        self.solver_status[idx] = code
        self.todo[idx] = False

    def result(self, rtol: float, mu_max: float, floor: float) -> MinMu:
        b = self.batch
        return MinMu(
            mu_star=self.mu_star, lower=self.lower, upper=self.upper, attained=self.attained,
            method_code=self.method, status_code=self.status, probes=self.probes,
            solver_status=self.solver_status, contact=b.contact, torsion=TORSION[b.contact],
            gamma=b.gamma.copy(), names=b.names, rtol=float(rtol), mu_max=float(mu_max),
            floor=float(floor), band=self.band, rounds=self.rounds,
            seconds=time.perf_counter() - self.start,
        )  # fmt: skip


def min_mu(
    batch: GraspBatch,
    *,
    contact: str | None = None,
    gamma: ArrayLike | None = None,
    rtol: float = MIN_MU_RTOL,
    mu_max: float = MIN_MU_MAX,
    floor: float = MIN_MU_FLOOR,
    band: float = MIN_MU_BAND,
    max_rounds: int = MIN_MU_MAX_ROUNDS,
    closed_forms: bool = True,
    backend: str = "direct",
    solver_options: Mapping[str, Any] | None = None,
) -> MinMu:
    """The minimal friction coefficient mu* of every grasp, exact cones (module docstring).

    The batch's own mu is ignored.

    Parameters
    ----------
    batch : GraspBatch
    contact : {"frictionless", "hard", "soft"}, optional
        Replaces the batch's model (soft: torsion |m| <= gamma f_n, the separate model).
    gamma : float or array, optional
        Soft contacts' torsional coefficient (a length; default as in `GraspBatch.from_lists`).
    rtol : float
        The bisection stops at ``upper - lower <= rtol * upper`` (`dualgrasp.config.MIN_MU_RTOL`).
    mu_max, floor : float
        The cap (no closure there: mu* = inf) and the smallest mu bisected to.
    band : float
        A step with ``|t*| <= band * max(1, mu)`` is no verdict (`dualgrasp.config.MIN_MU_BAND`).
    max_rounds : int
    closed_forms : bool
        False bisects every grasp that is not rank-deficient (to check the closed forms).
    backend : {"direct", "cvxpy"}
    solver_options : mapping, optional
        As for `dualgrasp.compare.grasps.evaluate_grasps` (``max_iter``, ``settings``...).

    Returns
    -------
    MinMu

    Examples
    --------
    >>> from dualgrasp.grasps.cases import triangle_grasp
    >>> r = min_mu(triangle_grasp(0.1, shift=0.5))
    >>> bool(r.lower[0] <= 0.5 < r.upper[0]), r.method(0), r.status(0)
    (True, 'bisection on the SOCP', 'converged')
    >>> bool((r.upper[0] - r.lower[0]) <= r.rtol * r.upper[0]), r.rtol
    (True, 1e-05)
    """
    start = time.perf_counter()
    _check_settings(rtol, mu_max, floor, max_rounds)
    if not (isinstance(band, int | float) and 0 <= band < 1):
        raise InputError(f"band must be a number in [0, 1), got {band!r}")
    if contact is not None and (contact != batch.contact or gamma is not None):
        batch = batch.with_contact(contact, gamma)
    elif gamma is not None:
        batch = batch.with_contact(batch.contact, gamma)
    s = _Search(batch, float(band), backend, solver_options, start)
    # The phases in the order of the module docstring.
    if batch.contact == "frictionless":
        _frictionless(s)
        return s.result(rtol, mu_max, floor)
    _closed_forms(s, closed_forms)
    _at_zero_and_cap(s, float(mu_max))
    _bisect(s, rtol, floor, max_rounds)
    _confirm(s, rtol, float(mu_max), solver_options)
    est = np.isin(s.status, (_CONVERGED, _RESOLUTION, _BELOW, _MAXROUNDS, _INCONCLUSIVE)) & (s.method == _BISECT) & np.isfinite(s.upper)  # fmt: skip
    s.mu_star[est] = np.where(np.isfinite(s.blo[est]), 0.5 * (s.blo[est] + s.bhi[est]), 0.5 * (s.lower[est] + s.upper[est]))  # fmt: skip
    return s.result(rtol, mu_max, floor)


def _frictionless(s: _Search) -> None:
    """Frictionless contacts: mu does not enter; closure at mu = 0 or never."""
    D, sizes = s.batch.wrench_dim, s.batch.sizes
    s.method[:] = _FRICTIONLESS
    few = np.flatnonzero(sizes <= D)  # D x n with n <= D: no positive basis of R^D
    s.decide(few, np.inf, _FRICTIONLESS)
    rest = np.flatnonzero(s.todo)
    out, code = s.probe(rest, np.zeros(rest.size))
    s.decide(rest[out == _YES], 0.0, _FRICTIONLESS, at_zero=True)
    s.decide(rest[out == _NO], np.inf, _FRICTIONLESS)
    bad = (out == _INBAND) | (out == _UNDECIDED)
    s.stop_undecided(rest[bad], code[bad])


def _closed_forms(s: _Search, closed_forms: bool) -> None:
    """The mu-free rank (G does not depend on mu > 0), then two contacts' line test."""
    batch, sizes = s.batch, s.batch.sizes
    models = _effective(batch)
    for model in ("hard", "soft"):
        for n in np.unique(sizes):
            idx = np.flatnonzero((sizes == n) & (models == model))
            if idx.size:
                ok = full_rank(grasp_matrix(batch, idx, model))
                s.decide(idx[~ok], np.inf, _RANK)
    if not closed_forms:
        return
    two = np.flatnonzero(s.todo & (sizes == 2))
    if two.size:
        P, N = batch.stacked(two)
        line = line_test_mu(P, N)
        if batch.dim == 2:
            s.decide(two, line, _PLANAR)
        else:
            soft = models[two] == "soft"
            d = P[:, 1] - P[:, 0]
            d /= np.linalg.norm(d, axis=1, keepdims=True)
            sel = soft & coplanar(d, N[:, 0], N[:, 1])
            s.decide(two[sel], line[sel], _SOFT_LINE)


def _at_zero_and_cap(s: _Search, mu_max: float) -> None:
    """Frictionless closure at mu = 0 (needs n >= D + 1), then the program at the cap."""
    many = np.flatnonzero(s.todo & (s.batch.sizes > s.batch.wrench_dim))
    if many.size:
        out, _ = s.probe(many, np.zeros(many.size))
        s.decide(many[out == _YES], 0.0, _AT_ZERO, at_zero=True)
        # a "no", band or undecided at 0 leaves lower = 0, which mu* >= 0 makes true anyway
    rest = np.flatnonzero(s.todo)
    if rest.size:
        out, code = s.probe(rest, np.full(rest.size, mu_max))
        s.upper[rest[out == _YES]] = mu_max
        no = rest[(out == _NO) | (out == _INBAND)]
        s.mu_star[no], s.upper[no], s.status[no] = np.inf, np.inf, _CAP
        s.lower[rest[out == _NO]] = mu_max
        s.todo[no] = False
        bad = out == _UNDECIDED
        s.stop_undecided(rest[bad], code[bad])


def _bisect(s: _Search, rtol: float, floor: float, max_rounds: int) -> None:
    """Bisection on log mu, every open grasp in one program per round."""
    lower, upper, blo, bhi, status, todo = s.lower, s.upper, s.blo, s.bhi, s.status, s.todo
    open_ = np.flatnonzero(todo)
    steps = 0
    while open_.size:
        vl = np.maximum(lower[open_], floor)
        has = np.isfinite(blo[open_])
        top = np.where(has, blo[open_], upper[open_])
        # with band steps inside, the two sides share what the band leaves of rtol (at
        # least rtol / 4 each): the bracket is within rtol unless the band is wider than
        # rtol / 2 ("solver resolution")
        up = upper[open_]
        tol = rtol * up
        side = np.where(has, 0.5 * np.maximum(tol - (bhi[open_] - blo[open_]), 0.5 * tol), tol)
        low_open = (top - vl > side) & (top > floor)
        high_open = has & (up - bhi[open_] > side)
        narrow = up - vl <= tol
        done = narrow | (~low_open & ~high_open)
        low_open &= ~done
        high_open &= ~done
        g = open_[done]
        wide = np.where(s.solver_status[g] >= 0, _INCONCLUSIVE, _RESOLUTION)
        status[g] = np.where(narrow[done], np.where(lower[g] < floor, _BELOW, _CONVERGED), wide)
        todo[g] = False
        if steps >= max_rounds:
            status[open_[~done]] = _MAXROUNDS
            todo[open_] = False
            break
        steps += 1
        gi = np.concatenate([open_[low_open], open_[high_open]])
        mi = np.concatenate([np.sqrt(vl[low_open] * top[low_open]),
                             np.sqrt(bhi[open_][high_open] * upper[open_][high_open])])  # fmt: skip
        if gi.size == 0:
            break
        out, code = s.probe(gi, mi)
        # a status that is neither yes nor no is no verdict, like a band step: kept, named,
        # and the bracket narrowed around it
        yes, no, inband = out == _YES, out == _NO, (out == _INBAND) | (out == _UNDECIDED)
        s.solver_status[gi[out == _UNDECIDED]] = code[out == _UNDECIDED]
        np.minimum.at(upper, gi[yes], mi[yes])
        np.maximum.at(lower, gi[no], mi[no])
        np.fmin.at(blo, gi[inband], mi[inband])
        np.fmax.at(bhi, gi[inband], mi[inband])
        touched = np.unique(gi)
        # band steps outside the certified bracket no longer count
        keep_lo = (blo[touched] > lower[touched]) & (blo[touched] < upper[touched])
        keep_hi = (bhi[touched] > lower[touched]) & (bhi[touched] < upper[touched])
        blo[touched] = np.where(keep_lo, blo[touched], np.where(keep_hi, bhi[touched], np.nan))
        bhi[touched] = np.where(keep_hi, bhi[touched], np.where(keep_lo, blo[touched], np.nan))
        contra = touched[lower[touched] >= upper[touched]]
        status[contra] = _NONMONO
        todo[contra] = False
        open_ = np.flatnonzero(todo)


def _confirm(s: _Search, rtol: float, mu_max: float, solver_options: Mapping[str, Any] | None) -> None:  # fmt: skip
    """Each bisected upper confirmed by a fresh solver with tight tolerances.

    (A plateau t*(mu) = 0, a contact at its cone's apex, gave t* = 1.1e-7 with the defaults.)
    """
    upper = s.upper
    tight = {**dict(solver_options or {}), "batch_size": 1, "workers": 1, "settings": dict(MIN_MU_SOLVER_SETTINGS)}  # fmt: skip
    for g in np.flatnonzero((s.method == _BISECT) & np.isfinite(upper) & (upper < mu_max) & (s.status != _NONMONO)):  # fmt: skip
        mu, step = float(upper[g]), 4 * rtol
        while mu <= mu_max:  # upper, then upper (1 + 4 rtol 2^k) up to the cap
            s.probes[g] += 1
            out, code = _probe(s.batch, np.array([g]), np.array([mu]), s.band, s.backend, tight)
            if out[0] == _YES:
                break
            if out[0] == _UNDECIDED:
                s.solver_status[g] = code[0]
            mu = mu_max if mu < mu_max and upper[g] * (1 + step) > mu_max else (upper[g] * (1 + step) if mu < mu_max else 2 * mu_max)  # fmt: skip
            step *= 2
        if mu != upper[g]:
            # the steps from the old upper to mu are no verdict: the bracket widens to them
            s.blo[g] = float(upper[g]) if not np.isfinite(s.blo[g]) else s.blo[g]
            s.bhi[g] = min(mu, mu_max)
            upper[g] = mu if mu <= mu_max else np.inf
            s.status[g] = _RESOLUTION if mu <= mu_max else _CAP
            if mu > mu_max:
                s.mu_star[g] = np.inf
