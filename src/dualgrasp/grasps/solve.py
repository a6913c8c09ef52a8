"""The program oracles (``socp``, ``lp``): build per group, solve on a backend, decide.

Grasps are grouped by (n, effective contact model); each group is one
:class:`~dualgrasp.closure.programs.PairProgram` solved by a backend of
`dualgrasp.closure.backends` (``direct``: one Clarabel solver per batch size, reused with its
data updated in place across the group's grasps; ``cvxpy``: one DPP model per group).

The verdict rule (docs/method.md#n-contact): force closure iff rank G is full (SVD,
``GRASP_RANK_RTOL``), the status is Solved and ``t* > TAU``; PrimalInfeasible (no internal
force with ``sum f_n = 1``) is *no*; any other status is undecided.

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[0, 0.5], [1, 0.5]], [[0, 0.5], [1, 0.5]]],
...                           [[[1, 0], [-1, 0]], [[1, 0], [0, 1]]], mu=0.5)
>>> v, t, st = program_verdicts("socp", b, backend="direct")
>>> v.tolist(), t.round(6).tolist()
([1, 0], [0.25, -1.0])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.closure.backends import SOLVER_OPTIONS, check_solver_options, get_backend
from dualgrasp.closure.programs import STATUS_NAMES, status_code
from dualgrasp.config import (
    GRASP_PYRAMID_EDGES,
    GRASP_SOLVER_BATCH,
    MAX_SOLVER_WORKERS,
    TAU,
    default_workers,
)

from .matrix import full_rank, grasp_matrix, model_groups
from .model import GraspBatch
from .programs import build_grasp_program

__all__ = ["PROGRAM_STATUS", "program_verdicts"]

#: Status names of the program oracles: the solver paths' names, plus rank-deficient grasps.
PROGRAM_STATUS: tuple[str, ...] = STATUS_NAMES + ("RankDeficient",)
_SOLVED = status_code("Solved")
_INFEASIBLE = status_code("PrimalInfeasible")
_RANK = len(STATUS_NAMES)
#: The options of the n-contact programs: the pair programs' but their tau (TAU decides).
GRASP_SOLVER_OPTIONS: tuple[str, ...] = tuple(k for k in SOLVER_OPTIONS if k != "tau")


def program_verdicts(
    kind: str,
    batch: GraspBatch,
    *,
    backend: str = "direct",
    k: int = GRASP_PYRAMID_EDGES,
    pyramid: str = "inscribed",
    solver_options: Mapping[str, Any] | None = None,
    force_only: bool = False,
) -> tuple[NDArray[np.int8], NDArray[np.float64], NDArray[np.int16]]:
    """Verdicts, t* and status codes (into `PROGRAM_STATUS`) of every grasp.

    ``force_only`` balances forces only (the torque-blind reference of the diagnosis).
    """
    check_solver_options(solver_options, [backend], known=GRASP_SOLVER_OPTIONS)
    opts = dict(solver_options or {})
    solver = get_backend(backend)
    verdict = np.full(batch.count, -1, dtype=np.int8)
    value = np.full(batch.count, np.nan)
    code = np.zeros(batch.count, dtype=np.int16)
    for (_, model), idx in model_groups(batch).items():
        prog = build_grasp_program(
            kind, batch, idx, model, k=k, pyramid=pyramid, force_only=force_only
        )
        t, st = solver.solve(
            prog, settings=opts.get("settings"), max_iter=opts.get("max_iter"),
            batch_size=int(opts.get("batch_size", GRASP_SOLVER_BATCH)),
            strategy=str(opts.get("strategy", "batched")),
            workers=int(opts.get("workers", default_workers(MAX_SOLVER_WORKERS))), progress=None,
        )  # fmt: skip
        G = grasp_matrix(batch, idx, model)
        rank_ok = full_rank(G[:, : batch.dim, :] if force_only else G)
        st = st.astype(np.int16)
        v = np.full(idx.size, -1, dtype=np.int8)
        solved = st == _SOLVED
        v[solved] = (t[solved] > TAU).astype(np.int8)
        v[st == _INFEASIBLE] = 0
        v[~rank_ok] = 0  # rank G < D: never force closure, whatever the program says
        st = np.where(rank_ok, st, _RANK).astype(np.int16)
        verdict[idx], value[idx], code[idx] = v, t, st
    return verdict, value, code
