"""Independent force-closure oracles for planar two-finger grasps (docs/method.md#oracles).

Three ways to decide whether two frictional contacts hold a shape in force closure, all
vectorised over arrays of M pairs (positions and **inward** unit normals of shape (M, 2),
friction half-angle ``theta`` in radians):

- closed forms, no solver: `nguyen_margins` (two-sided Nguyen test with angular margins and
  the dual test's sign-blind margin), `closed_form` (verdict, SOCP optimum t*, ε) and
  `epsilon_metric` (Ferrari–Canny ε, L1);
- `solve_pairs`: the SOCP, LP and edge-wrench LP of `programs` solved by Clarabel, directly
  (batched, the default) or through cvxpy;
- helpers: `grasp_matrix`, `edge_wrenches`, `grasp_rank`, `pair_frames`.

Verdicts are int8 arrays: `CLOSURE` (1), `NO_CLOSURE` (0), `UNDECIDED` (-1).

Examples
--------
>>> import numpy as np
>>> from dualgrasp.closure import closed_form, pair_frames, solve_pairs
>>> p1, n1, p2, n2 = [[0, 0.5]], [[1, 0]], [[1, 0.5]], [[-1, 0]]
>>> center, rho = pair_frames(p1, p2)
>>> closed_form(p1, n1, p2, n2, np.pi / 6, center, rho).verdict.tolist()
[1]
>>> solve_pairs("lp", p1, n1, p2, n2, np.pi / 6, center, rho).verdict.tolist()
[1]
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .closed_form import (
    ClosedFormResult,
    Margins,
    closed_form,
    epsilon_metric,
    nguyen_margins,
    program_optimum,
    sign_blind_margin,
)
from .common import CLOSURE, MODES, NO_CLOSURE, UNDECIDED, is_degenerate
from .grasp import edge_wrenches, grasp_matrix, grasp_rank, pair_frames, tangent
from .programs import KINDS, STATUS_NAMES, PairProgram, build_program

# The solver paths import clarabel and scipy.sparse (~0.1 s); load them on first use, so the
# closed forms stay cheap to import (``dualgrasp gsi`` and ``dual`` need only those).
_LAZY = {"BACKENDS", "TAU", "ProgramResult", "solve_pairs", "verdicts"}

if TYPE_CHECKING:  # the real types of the lazy names, for type checkers only
    from .solve import BACKENDS, TAU, ProgramResult, solve_pairs, verdicts


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        from . import solve

        return getattr(solve, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "BACKENDS",
    "CLOSURE",
    "KINDS",
    "MODES",
    "NO_CLOSURE",
    "STATUS_NAMES",
    "TAU",
    "UNDECIDED",
    "ClosedFormResult",
    "Margins",
    "PairProgram",
    "ProgramResult",
    "build_program",
    "closed_form",
    "edge_wrenches",
    "epsilon_metric",
    "grasp_matrix",
    "grasp_rank",
    "is_degenerate",
    "nguyen_margins",
    "pair_frames",
    "program_optimum",
    "sign_blind_margin",
    "solve_pairs",
    "tangent",
    "verdicts",
]
