"""`solve_pairs`: the LP / SOCP / edge-LP force-closure oracles on arrays of pairs (docs/method.md#oracles).

Validates the pairs once, sets degenerate pairs aside (UNDECIDED, never sent to a solver),
builds the programs from their one definition (`programs.build_program`) and hands them to a
solver path. The verdict rule lives here, once, for both paths: only a Solved status gives a
yes/no, and yes means ``t > tau``.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..config import (
    EDGE_LP_HALF_ANGLES,
    MAX_SOLVER_WORKERS,
    PAIR_SOLVER_BATCH,
    TAU,
    default_workers,
)
from ..errors import InputError
from .backends import BACKENDS, get_backend
from .common import (
    CLOSURE,
    NO_CLOSURE,
    UNDECIDED,
    as_center,
    as_pairs,
    as_rho,
    check_mode,
    check_theta,
    coincident,
    is_degenerate,
    require_rho,
    to_plain,
)
from .programs import (
    DEGENERATE,
    KINDS,
    NOT_SOLVED,
    SOLVED,
    STATUS_NAMES,
    build_program,
    decision_threshold,
    edge_lp_decides,
)

__all__ = ["BACKENDS", "TAU", "ProgramResult", "solve_pairs", "verdicts"]

logger = logging.getLogger(__name__)


# TAU, the decision threshold on the optimum t, is defined (and its value argued) in config.


def verdicts(
    t: NDArray[np.float64], status: NDArray[np.int8], tau: float = TAU
) -> NDArray[np.int8]:
    """The one verdict rule: Solved and t > tau -> 1, Solved otherwise -> 0, else -1.

    Examples
    --------
    >>> verdicts(np.array([0.1, 1e-12, 0.1]), np.array([0, 0, 1], dtype=np.int8)).tolist()
    [1, 0, -1]
    """
    v = np.where(t > tau, CLOSURE, NO_CLOSURE).astype(np.int8)
    v[status != SOLVED] = UNDECIDED
    return v


@dataclass(frozen=True)
class ProgramResult:
    """Results of one force-closure program over M pairs.

    Attributes
    ----------
    t : ndarray (M,)
        Optimal t per pair; NaN for degenerate pairs and wherever the status is not Solved.
    verdict : ndarray of int8 (M,)
        1 force closure, 0 not, -1 undecided (degenerate or status other than Solved).
    status : ndarray of int8 (M,)
        Codes into `STATUS_NAMES` (``"Solved"``, ``"MaxIterations"``, ``"Degenerate"``...).
    degenerate : ndarray of bool (M,)
        θ = 0 or coincident contacts (rank G < 3).
    seconds : float
        Wall time of building and solving the programs.
    kind, mode, backend : str
    tau : float
        The threshold the verdicts used (`decision_threshold`: tau, or the edge LP's at θ).
    """

    t: NDArray[np.float64]
    verdict: NDArray[np.int8]
    status: NDArray[np.int8]
    degenerate: NDArray[np.bool_]
    seconds: float
    kind: str
    mode: str
    backend: str
    tau: float

    @property
    def status_names(self) -> list[str]:
        """The status of each pair by name."""
        return [STATUS_NAMES[c] for c in self.status]

    def to_dict(self) -> dict[str, Any]:
        """Plain Python values for JSON; statuses by name, NaN as None."""
        out = {f.name: to_plain(getattr(self, f.name)) for f in fields(self)}
        out["status"] = self.status_names
        return out


def solve_pairs(
    kind: str,
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    theta: float,
    center: ArrayLike,
    rho: ArrayLike,
    *,
    mode: str = "any",
    backend: str = "direct",
    settings: Mapping[str, Any] | None = None,
    batch_size: int = PAIR_SOLVER_BATCH,
    max_iter: int | None = None,
    tau: float = TAU,
    strategy: str = "batched",
    workers: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> ProgramResult:
    """Decide force closure of M contact pairs with a conic program (docs/method.md#oracles).

    Parameters
    ----------
    kind : {"socp", "lp", "edge_lp"}
        The program; see `dualgrasp.closure.programs`.
    p1, n1, p2, n2 : array_like (M, 2)
        Contact positions and inward unit normals.
    theta : float
        Friction half-angle in radians (μ = tan θ).
    center : array_like (2,) or (M, 2)
        Torque reference: the shape's area centroid, or `pair_frames` for bare contacts.
    rho : float or array_like (M,)
        Torque length scale.
    mode : {"any", "squeeze", "spread"}
    backend : {"direct", "cvxpy"}
        Clarabel called directly (batched, fast) or through a parametrised cvxpy model.
    settings : mapping, optional
        Clarabel settings overrides, e.g. ``{"tol_gap_abs": 1e-10}``; both backends.
    batch_size : int
        Pairs per block-diagonal solve (direct) and per progress call.
    max_iter : int, optional
        Clarabel's iteration limit (``max_iter=1`` forces inconclusive statuses).
    tau : float
        Decision threshold on t, default `TAU`.
    strategy : {"batched", "per_pair"}
        Direct backend only: block-diagonal batches (default, fastest measured) or one
        reused single-pair solver.
    workers : int, optional
        Direct backend threads (default: available CPUs, at most 4).
    progress : callable, optional
        Called with the number of pairs done so far (degenerate pairs count as done first).

    Returns
    -------
    ProgramResult

    Examples
    --------
    The antipodal squeeze across a unit square, θ = 30°: t* = tan θ / √2; a notch pair
    pushing apart is closure in mode any but not squeeze; coincident contacts are undecided:

    >>> r = solve_pairs("socp", [[0, 0.5]], [[1, 0]], [[1, 0.5]], [[-1, 0]], np.pi / 6,
    ...                 [0.5, 0.5], 0.5)
    >>> round(float(r.t[0]), 6), r.verdict.tolist(), r.status_names
    (0.408248, [1], ['Solved'])
    >>> notch = ([[0, 0]], [[-1, 0]], [[1, 0]], [[1, 0]], np.pi / 6, [0.5, 0], 0.5)
    >>> solve_pairs("lp", *notch).verdict.tolist(), solve_pairs("lp", *notch,
    ...                                                        mode="squeeze").verdict.tolist()
    ([1], [0])
    >>> r = solve_pairs("edge_lp", [[1, 1]], [[1, 0]], [[1, 1]], [[-1, 0]], 0.3, [1, 1], 0.0)
    >>> r.verdict.tolist(), r.degenerate.tolist(), r.status_names
    ([-1], [True], ['Degenerate'])
    """
    if kind not in KINDS:  # checked before any work, though build_program checks too
        raise InputError(f"kind must be one of 'socp', 'lp', 'edge_lp'; got {kind!r}")
    solver = get_backend(backend)
    mode = check_mode(mode)
    p1a, n1a, p2a, n2a = as_pairs(p1, n1, p2, n2)
    th = check_theta(theta)
    num = p1a.shape[0]
    c = as_center(center, num)
    r = as_rho(rho, num)
    if not np.isfinite(tau):
        raise InputError(f"tau must be finite, got {tau!r}")
    if int(batch_size) < 1:
        raise InputError(f"batch_size must be >= 1, got {batch_size}")
    start = time.perf_counter()
    degenerate = is_degenerate(p1a, p2a, th, r)
    require_rho(r, coincident(p1a, p2a, r))
    t = np.full(num, np.nan)
    status = np.full(num, DEGENERATE, dtype=np.int8)
    ok = np.flatnonzero(~degenerate)
    n_deg = num - ok.size
    if n_deg:
        logger.info("%d of %d pairs are degenerate (θ = 0 or coincident contacts)", n_deg, num)
    if progress is not None and n_deg:
        progress(n_deg)
    if kind == "edge_lp" and ok.size and not edge_lp_decides(th):
        # outside the half-angles where its verdicts were measured right: asked nothing
        logger.info("edge_lp is not run at %.6g degrees (it decides %s to %s)", np.degrees(th), *EDGE_LP_HALF_ANGLES)  # fmt: skip
        status[ok] = NOT_SOLVED
        ok = ok[:0]
    if ok.size:
        prog = build_program(kind, p1a[ok], n1a[ok], p2a[ok], n2a[ok], th, c[ok], r[ok], mode=mode)
        step = None if progress is None else (lambda done: progress(n_deg + done))
        t_ok, st_ok = solver.solve(
            prog,
            # the program's own defaults (e.g. no iterative refinement for an LP), under the caller's
            settings={**prog.solver_settings, **(settings or {})},
            max_iter=max_iter,
            batch_size=int(batch_size),
            strategy=strategy,
            workers=default_workers(MAX_SOLVER_WORKERS) if workers is None else int(workers),
            progress=step,
        )
        # a non-Solved iterate looks like an answer and is not one: keep only the status
        t[ok] = np.where(st_ok == SOLVED, t_ok, np.nan)
        status[ok] = st_ok
    threshold = decision_threshold(kind, th, tau)
    verdict = verdicts(t, status, threshold)
    seconds = time.perf_counter() - start
    undecided = int(np.count_nonzero(status[ok] != SOLVED)) if ok.size else 0
    if undecided:
        logger.info("%s/%s: %d of %d pairs inconclusive", backend, kind, undecided, ok.size)
    return ProgramResult(
        t=t,
        verdict=verdict,
        status=status,
        degenerate=degenerate,
        seconds=seconds,
        kind=kind,
        mode=mode,
        backend=backend,
        tau=threshold,
    )
