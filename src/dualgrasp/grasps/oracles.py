"""The n-contact oracles: the programs on each backend, qhull, the closed forms.

Each is one class implementing :class:`~dualgrasp.grasps.base.GraspMethod`;
:data:`GRASP_METHODS` holds one instance of each, in report order, and the one registry
(:mod:`dualgrasp.methods.registry`) lists them beside the pair methods.

Examples
--------
>>> [m.name for m in GRASP_METHODS if m.cone == "inscribed"]
['lp', 'hull', 'lp_cvxpy']
"""

from __future__ import annotations

import time

import numpy as np

from dualgrasp.config import GRASP_BAND
from dualgrasp.oracle import solver_neutral

from .base import GraspContext, GraspMethod, GraspVerdicts
from .closed_form import CLOSED_FORM_STATUS, closed_form_verdicts
from .hull import HULL_STATUS, hull_verdicts
from .solve import PROGRAM_STATUS, program_verdicts

__all__ = ["GRASP_METHODS", "ProgramOracle", "HullOracle", "ClosedFormOracle", "TriageOracle"]


class ProgramOracle(GraspMethod):
    """``socp`` (exact cones) or ``lp`` (k-pyramids) on one solver backend."""

    uses_solver = True
    status_labels = PROGRAM_STATUS
    # An n-contact program may be infeasible (no t makes the wrenches balance): that is a
    # "no", as is a rank-deficient grasp matrix (grasps.solve's verdict rule).
    neutral_statuses = solver_neutral(PROGRAM_STATUS, decided=("Solved", "PrimalInfeasible", "RankDeficient"))  # fmt: skip

    def __init__(self, kind: str, backend: str, cone: str) -> None:
        suffix = "" if backend == "direct" else f"_{backend}"
        self.name = kind + ("_circumscribed" if cone == "circumscribed" else "") + suffix
        self.family = kind
        self.kind = kind
        self.backend = backend
        self.cone = cone
        self.tier = "solver" if backend == "direct" else "cvxpy"
        what = "exact Coulomb cones (SOCP)" if kind == "socp" else f"{cone} k-pyramids (LP)"
        self.description = f"force closure with {what}, Clarabel {'directly' if backend == 'direct' else 'through cvxpy'}"  # fmt: skip

    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        start = time.perf_counter()
        pyramid = self.cone if self.cone != "exact" else "inscribed"
        v, t, st = program_verdicts(
            self.kind, ctx.batch, backend=str(self.backend), k=ctx.k, pyramid=pyramid,
            solver_options=ctx.solver_options,
        )  # fmt: skip
        return GraspVerdicts(
            self.name, v, t, np.ones(len(v), dtype=bool), PROGRAM_STATUS, st,
            time.perf_counter() - start,
        )  # fmt: skip


class HullOracle(GraspMethod):
    name = "hull"
    family = "hull"
    cone = "inscribed"
    tier = "fast"
    epsilon = True
    status_labels = HULL_STATUS
    # A flat hull has no interior: the origin cannot be strictly inside, a "no".
    neutral_statuses = {"ok": "ok", "flat": "ok", "qhull_error": "failed"}
    description = (
        "origin strictly inside qhull's hull of the k-pyramids' primitive wrenches (epsilon L1)"
    )

    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        start = time.perf_counter()
        v, value, st, eps_inf = hull_verdicts(ctx.batch, k=ctx.k, linf=ctx.linf)
        extra = {"epsilon_l1": np.where(v == 1, value, np.where(v == 0, 0.0, np.nan))}
        if ctx.linf:
            extra["epsilon_linf"] = eps_inf
        return GraspVerdicts(
            self.name, v, value, np.ones(len(v), dtype=bool), HULL_STATUS, st,
            time.perf_counter() - start, extra,
        )  # fmt: skip


class ClosedFormOracle(GraspMethod):
    name = "closed_form"
    family = "closed_form"
    cone = "exact"
    tier = "fast"
    contacts = (2, 6)
    status_labels = CLOSED_FORM_STATUS
    neutral_statuses = {"planar": "ok", "rank": "ok", "soft_line": "ok", "not_applicable": "not_applicable", "span": "ok"}  # fmt: skip
    description = (
        "two contacts: planar Nguyen test, 3-D hard never (rank 5), 3-D soft line test; "
        "frictionless n <= D never; hard n = 3, 4 in the plane and n = 3 in 3-D: positive "
        "span of the edge wrenches in the contacts' plane"
    )

    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        start = time.perf_counter()
        v, value, st, applies = closed_form_verdicts(ctx.batch)
        return GraspVerdicts(self.name, v, value, applies, CLOSED_FORM_STATUS, st, time.perf_counter() - start)  # fmt: skip


class TriageOracle(GraspMethod):
    """Exact cones at dataset scale: the closed form where it decides clear of the band,
    the SOCP (Clarabel directly) on every other grasp.

    Its verdicts are the exact cones' (the closed forms are exact where they apply,
    docs/method.md#closed-form-span), but a triaged grasp is not solved: it is no
    independent column beside ``closed_form``, and the cross-checker never runs it unless
    named. ``value`` is the closed form's margin (rad) where the status is ``closed_form``,
    t* elsewhere.
    """

    name = "socp_triage"
    family = "triage"
    backend = "direct"
    cone = "exact"
    tier = "solver"
    uses_solver = True
    status_labels = PROGRAM_STATUS + ("closed_form",)
    neutral_statuses = {**ProgramOracle.neutral_statuses, "closed_form": "ok"}
    description = (
        "force closure with exact cones: the closed form where it decides beyond the band, "
        "the SOCP (Clarabel directly) elsewhere; verdicts only, not an independent column"
    )

    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        start = time.perf_counter()
        v, value, st, applies = closed_form_verdicts(ctx.batch)
        with np.errstate(invalid="ignore"):
            # rank verdicts carry no margin (NaN): decided by rank, clear of any band
            clear = applies & (v >= 0) & ~(np.abs(value) < GRASP_BAND)
        code = np.where(clear, len(PROGRAM_STATUS), 0).astype(np.int16)
        verdict = np.where(clear, v, -1).astype(np.int8)
        out = np.where(clear, value, np.nan)
        rest = np.flatnonzero(~clear)
        if rest.size:
            vs, ts, ss = program_verdicts(
                "socp", ctx.batch.subset(rest), backend="direct", solver_options=ctx.solver_options
            )  # fmt: skip
            verdict[rest], out[rest], code[rest] = vs, ts, ss
        return GraspVerdicts(
            self.name, verdict, out, np.ones(len(verdict), dtype=bool), self.status_labels, code,
            time.perf_counter() - start,
        )  # fmt: skip


#: Every n-contact oracle, in report order.
GRASP_METHODS: tuple[GraspMethod, ...] = (
    ProgramOracle("socp", "direct", "exact"),
    ProgramOracle("lp", "direct", "inscribed"),
    ProgramOracle("lp", "direct", "circumscribed"),
    HullOracle(),
    ClosedFormOracle(),
    ProgramOracle("socp", "cvxpy", "exact"),
    ProgramOracle("lp", "cvxpy", "inscribed"),
    TriageOracle(),
)
