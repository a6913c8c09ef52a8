"""The one registry of n-contact oracles: adding one is a class (or a line) here.

Examples
--------
>>> grasp_method_names()
('socp', 'lp', 'lp_circumscribed', 'hull', 'closed_form', 'socp_cvxpy', 'lp_cvxpy')
>>> [m.name for m in grasp_methods_where(cone="inscribed")]
['lp', 'hull', 'lp_cvxpy']
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np

from dualgrasp.errors import InputError

from .base import GraspContext, GraspMethod, GraspVerdicts
from .closed_form import CLOSED_FORM_STATUS, closed_form_verdicts
from .hull import HULL_STATUS, hull_verdicts
from .solve import PROGRAM_STATUS, program_verdicts

__all__ = [
    "GRASP_METHODS",
    "GRASP_REGISTRY",
    "get_grasp_method",
    "grasp_method_names",
    "default_grasp_methods",
    "grasp_methods_where",
    "resolve_grasp_methods",
]


class ProgramOracle(GraspMethod):
    """``socp`` (exact cones) or ``lp`` (k-pyramids) on one solver backend."""

    uses_solver = True

    def __init__(self, kind: str, backend: str, cone: str, *, default: bool = False) -> None:
        suffix = "" if backend == "direct" else f"_{backend}"
        self.name = kind + ("_circumscribed" if cone == "circumscribed" else "") + suffix
        self.family = kind
        self.kind = kind
        self.backend = backend
        self.cone = cone
        self.tier = "solver" if backend == "direct" else "cvxpy"
        self.default = default
        what = "exact Coulomb cones (SOCP)" if kind == "socp" else f"{cone} k-pyramids (LP)"
        self.decides = f"force closure with {what}, Clarabel {'directly' if backend == 'direct' else 'through cvxpy'}"  # fmt: skip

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
    default = True
    decides = (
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
    default = True
    decides = "two contacts: planar Nguyen test; 3-D hard never (rank 5); 3-D soft line test"

    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        start = time.perf_counter()
        v, value, st, applies = closed_form_verdicts(ctx.batch)
        return GraspVerdicts(self.name, v, value, applies, CLOSED_FORM_STATUS, st, time.perf_counter() - start)  # fmt: skip


#: Every n-contact oracle, in report order.
GRASP_METHODS: tuple[GraspMethod, ...] = (
    ProgramOracle("socp", "direct", "exact", default=True),
    ProgramOracle("lp", "direct", "inscribed", default=True),
    ProgramOracle("lp", "direct", "circumscribed", default=True),
    HullOracle(),
    ClosedFormOracle(),
    ProgramOracle("socp", "cvxpy", "exact"),
    ProgramOracle("lp", "cvxpy", "inscribed"),
)

GRASP_REGISTRY: Mapping[str, GraspMethod] = MappingProxyType({m.name: m for m in GRASP_METHODS})
if len(GRASP_REGISTRY) != len(GRASP_METHODS):  # pragma: no cover - caught on import
    raise RuntimeError("two grasp methods share a name")


def get_grasp_method(name: str) -> GraspMethod:
    try:
        return GRASP_REGISTRY[name]
    except (KeyError, TypeError):
        raise InputError(
            f"unknown grasp method {name!r} (known: {', '.join(GRASP_REGISTRY)})"
        ) from None


def grasp_method_names() -> tuple[str, ...]:
    return tuple(GRASP_REGISTRY)


def default_grasp_methods() -> tuple[str, ...]:
    return tuple(m.name for m in GRASP_METHODS if m.default)


def grasp_methods_where(**properties: Any) -> list[GraspMethod]:
    """The oracles whose declared attributes equal ``properties``."""
    return [m for m in GRASP_METHODS if all(getattr(m, k) == v for k, v in properties.items())]


def resolve_grasp_methods(methods: Sequence[str] | str | None, *, solver: str = "direct", cone: str = "all") -> list[str]:  # fmt: skip
    """Names to run: ``methods`` (default: the defaults), the family members of ``solver``
    (direct, cvxpy, both), restricted to the exact cones (``cone="exact"``) or not.

    Examples
    --------
    >>> resolve_grasp_methods(None, solver="both", cone="exact")
    ['socp', 'closed_form', 'socp_cvxpy']
    """
    if methods is None:
        names = list(default_grasp_methods())
    elif isinstance(methods, str):
        names = [m.strip() for m in methods.split(",") if m.strip()]
    else:
        names = [str(m) for m in methods]
    chosen = [get_grasp_method(n) for n in names]
    if solver not in ("direct", "cvxpy", "both"):
        raise InputError(f"solver must be direct, cvxpy or both, got {solver!r}")
    out: list[str] = []
    later: list[str] = []
    for m in chosen:
        twin = [x.name for x in GRASP_METHODS if m.backend == "direct" and x.family == m.family and x.cone == m.cone and x.backend == "cvxpy"]  # fmt: skip
        if solver != "cvxpy" or not twin:
            out.append(m.name)
        if solver != "direct":
            (later if solver == "both" else out).extend(twin)
    out = list(dict.fromkeys(out + later))
    if cone == "exact":
        out = [n for n in out if GRASP_REGISTRY[n].cone == "exact"]
    return out
