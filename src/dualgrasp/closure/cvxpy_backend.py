"""The cvxpy path: the programs of `programs.py`, modelled once with parameters, solved by Clarabel.

The model is read off the same `PairProgram` the direct path solves: a ``cp.Parameter`` A of
one pair's shape, ``s = b - A x`` and one constraint per cone. It is DPP (parameters enter
only as ``A @ x``), so cvxpy compiles it once and every later pair only refills A.
cvxpy is imported lazily: it is slow to import and only this path needs it.
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import SolverError
from .clarabel_backend import settings_overrides
from .programs import NOT_SOLVED, PairProgram, status_code

__all__ = ["CVXPY_STATUS", "ParametrisedProgram", "solve_program"]

logger = logging.getLogger(__name__)

#: cvxpy's statuses for Clarabel, back to our names. cvxpy folds MaxIterations and MaxTime
#: into "user_limit", and NumericalError, InsufficientProgress and Unsolved into
#: "solver_error", so those keep its coarser names.
CVXPY_STATUS = {
    "optimal": "Solved",
    "optimal_inaccurate": "AlmostSolved",
    "infeasible": "PrimalInfeasible",
    "infeasible_inaccurate": "AlmostPrimalInfeasible",
    "unbounded": "DualInfeasible",
    "unbounded_inaccurate": "AlmostDualInfeasible",
    "user_limit": "UserLimit",
    "solver_error": "SolverError",
}


class ParametrisedProgram:
    """One pair's program as a DPP cvxpy problem; `solve` refills the parameter per pair.

    Examples
    --------
    >>> from dualgrasp.closure.programs import build_program
    >>> prog = build_program("lp", np.array([[0.0, 0.5]]), np.array([[1.0, 0.0]]),
    ...                      np.array([[1.0, 0.5]]), np.array([[-1.0, 0.0]]), np.pi / 6,
    ...                      np.array([0.5, 0.5]), np.array([0.5]))
    >>> model = ParametrisedProgram(prog)
    >>> model.problem.is_dpp()
    True
    >>> t, code = model.solve(prog.A[0])
    >>> round(t, 6), code
    (0.57735, 0)
    """

    def __init__(self, prog: PairProgram, options: Mapping[str, Any] | None = None) -> None:
        import cvxpy as cp

        self._cp = cp
        m, n = prog.shape
        self.A = cp.Parameter((m, n), name="A")
        self.x = cp.Variable(n, name="x")
        s = prog.b - self.A @ self.x  # Clarabel form A x + s = b
        constraints = []
        row = 0
        for cone, dim in prog.cones:
            part = s[row : row + dim]
            if cone == "zero":
                constraints.append(part == 0)
            elif cone == "nonneg":
                constraints.append(part >= 0)
            else:
                constraints.append(cp.SOC(part[0], part[1:]))
            row += dim
        self.problem = cp.Problem(cp.Minimize(prog.q @ self.x), constraints)
        if not self.problem.is_dpp():
            raise SolverError("the cvxpy model of the closure program is not DPP")
        self.t_index = prog.t_index
        self.options = dict(options or {})

    def solve(self, A: NDArray[np.float64]) -> tuple[float, int]:
        """Solve for one pair's A; returns (t, status code)."""
        cp = self._cp
        self.A.value = A
        try:
            with warnings.catch_warnings():
                # cvxpy warns on every inexact status; ours is kept per pair and logged.
                warnings.filterwarnings("ignore", message="Solution may be inaccurate")
                self.problem.solve(solver=cp.CLARABEL, enforce_dpp=True, **self.options)
        except cp.error.SolverError as exc:
            logger.debug("cvxpy/Clarabel failed on a pair: %s", exc)
            return float("nan"), status_code("SolverError")
        code = status_code(CVXPY_STATUS.get(str(self.problem.status), "SolverError"))
        x = self.x.value
        t = float(x[self.t_index]) if x is not None else float("nan")
        return t, code


def solve_program(
    prog: PairProgram,
    *,
    settings: Mapping[str, Any] | None = None,
    max_iter: int | None = None,
    batch_size: int = 100,
    progress: Callable[[int], None] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
    """Solve every pair's program through cvxpy with Clarabel, one pair at a time.

    The Clarabel settings are those of the direct path (`settings_overrides`), so both paths
    solve the same problem with the same tolerances. Returns ``(t, status codes)``.
    """
    num = prog.num_pairs
    t = np.full(num, np.nan)
    status = np.full(num, NOT_SOLVED, dtype=np.int8)
    if num == 0:
        return t, status
    model = ParametrisedProgram(prog, settings_overrides(settings, max_iter))
    for j in range(num):
        t[j], status[j] = model.solve(prog.A[j])
        if progress is not None and ((j + 1) % batch_size == 0 or j + 1 == num):
            progress(j + 1)
    return t, status
