"""Everything that knows about Clarabel: settings, status mapping, direct batched solves.

Reads a `PairProgram` (the one definition, `programs.py`) and solves it with
``clarabel.DefaultSolver`` without cvxpy, in one of two ways:

- ``"batched"``: ``batch_size`` pairs at once as one block-diagonal problem (independent
  blocks). The solver built for the first batch of a size is kept and its matrix values
  replaced (``solver.update(A=...)``) for the next batches of that size: the pattern is the
  same, so Clarabel skips re-allocation and the symbolic factorisation.
- ``"per_pair"``: one single-pair solver, updated and re-solved per pair.

A batch whose status is not Solved is re-solved pair by pair with fresh solvers, so that one
hard block gives that pair, not its 99 neighbours, an inconclusive status.
"""

from __future__ import annotations

import logging
import queue
import threading
from collections.abc import Callable, Iterator, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import clarabel
import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ..config import PAIR_SOLVER_BATCH, SOLVER_LANES
from ..errors import InputError, SolverError
from .programs import NOT_SOLVED, SOLVED, PairProgram, status_code

__all__ = [
    "BASE_SETTINGS",
    "STRATEGIES",
    "clarabel_status_code",
    "make_settings",
    "settings_overrides",
    "solve_program",
]

logger = logging.getLogger(__name__)

STRATEGIES = ("batched", "per_pair")


def clarabel_status_code(status: Any) -> int:
    """Code in `STATUS_NAMES` of a ``clarabel.SolverStatus`` (the one Clarabel mapping).

    Examples
    --------
    >>> from dualgrasp.closure.programs import STATUS_NAMES
    >>> STATUS_NAMES[clarabel_status_code(clarabel.SolverStatus.AlmostSolved)]
    'AlmostSolved'
    """
    # str(SolverStatus.X) is "X" and STATUS_NAMES starts with Clarabel's names verbatim.
    return status_code(str(status))


#: Where our settings differ from Clarabel's defaults, all needed to update a solver's data in
#: place (Clarabel refuses updates otherwise) and harmless here: presolve off (the programs
#: have no infinite bounds to remove), structural zeros kept (a zero in one pair is a value
#: in the next), chordal decomposition off (no PSD cones). Tolerances stay Clarabel's 1e-8.
BASE_SETTINGS: dict[str, Any] = {
    "verbose": False,
    "presolve_enable": False,
    "input_sparse_dropzeros": False,
    "chordal_decomposition_enable": False,
}


def settings_overrides(
    settings: Mapping[str, Any] | None = None, max_iter: int | None = None
) -> dict[str, Any]:
    """`BASE_SETTINGS` updated by the caller's ``settings`` and ``max_iter``, checked.

    Both solver paths use this dict: the direct path sets it on ``clarabel.DefaultSettings``,
    the cvxpy path passes it as solver options.

    Examples
    --------
    >>> settings_overrides({"tol_gap_abs": 1e-10}, max_iter=5)["max_iter"]
    5
    >>> settings_overrides({"no_such_setting": 1})
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: unknown Clarabel setting 'no_such_setting'
    """
    out = dict(BASE_SETTINGS)
    known = clarabel.DefaultSettings()
    for key, value in (settings or {}).items():
        if key.startswith("_") or not hasattr(known, key):
            raise InputError(f"unknown Clarabel setting {key!r}")
        out[key] = value
    if max_iter is not None:
        if int(max_iter) < 1:
            raise InputError(f"max_iter must be >= 1, got {max_iter}")
        out["max_iter"] = int(max_iter)
    return out


def make_settings(
    settings: Mapping[str, Any] | None = None, max_iter: int | None = None
) -> clarabel.DefaultSettings:
    """``clarabel.DefaultSettings`` with `settings_overrides` applied.

    Examples
    --------
    >>> make_settings(max_iter=1).max_iter, make_settings().presolve_enable
    (1, False)
    """
    s = clarabel.DefaultSettings()
    for key, value in settings_overrides(settings, max_iter).items():
        try:
            setattr(s, key, value)
        except (TypeError, ValueError) as exc:
            raise InputError(f"bad value {value!r} for Clarabel setting {key!r}") from exc
    return s


@dataclass(frozen=True)
class _Layout:
    """Block-diagonal structure of ``size`` copies of one pair's program."""

    size: int
    shape: tuple[int, int]
    indices: NDArray[np.int64]
    indptr: NDArray[np.int64]
    b: NDArray[np.float64]
    q: NDArray[np.float64]
    cones: list[Any]
    t_pos: NDArray[np.intp]


def _layout(prog: PairProgram, size: int) -> _Layout:
    """Global rows: all pairs' zero rows, then all non-negative rows, then each pair's SOCs.

    Grouping lets Clarabel see two big cones instead of 2 × size small ones. The local-to-
    global row map is increasing inside a block and blocks own consecutive columns, so pattern
    values taken pair-major in the pattern's CSC order are already in global CSC order: the
    data vector of a batch is ``values.reshape(-1)``, no sort.
    """
    m, n = prog.shape
    nz, nn, socs = prog.cone_sections()
    ns = m - nz - nn
    j = np.arange(size)[:, None]

    def global_row(r: NDArray[np.intp]) -> NDArray[np.intp]:
        return np.where(
            r < nz,
            j * nz + r,
            np.where(
                r < nz + nn,
                size * nz + j * nn + (r - nz),
                size * (nz + nn) + j * ns + (r - nz - nn),
            ),
        )

    rows = global_row(prog.rows[None, :]).reshape(-1)
    counts = np.bincount(prog.cols, minlength=n)
    indptr = np.concatenate([[0], np.cumsum(np.tile(counts, size))]).astype(np.int64)
    b = np.zeros(size * m)
    b[global_row(np.arange(m)[None, :]).reshape(-1)] = np.tile(prog.b, size)
    cones: list[Any] = [clarabel.ZeroConeT(size * nz)]
    if nn:
        cones.append(clarabel.NonnegativeConeT(size * nn))
    cones += [clarabel.SecondOrderConeT(d) for _ in range(size) for d in socs]
    return _Layout(
        size=size,
        shape=(size * m, size * n),
        indices=rows.astype(np.int64),
        indptr=indptr,
        b=b,
        q=np.tile(prog.q, size),
        cones=cones,
        t_pos=(np.arange(size) * n + prog.t_index).astype(np.intp),
    )


def _t_of(sol: Any, pos: NDArray[np.intp]) -> NDArray[np.float64]:
    """t of each block from a Clarabel solution (NaN where it returned no point)."""
    x = np.asarray(sol.x) if sol.x is not None else np.empty(0)
    return x[pos] if x.size else np.full(pos.size, np.nan)


#: One batch's answer: its pair indices, t* and status codes.
_Solved = tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.int8]]


class _Worker:
    """Solvers of one thread, kept per batch size so that data can be updated in place."""

    def __init__(self, prog: PairProgram, settings: clarabel.DefaultSettings, reuse: bool):
        self.prog = prog
        self.settings = settings
        self.reuse = reuse
        self.layouts: dict[int, _Layout] = {}
        self.solvers: dict[int, Any] = {}

    def layout(self, size: int) -> _Layout:
        lay = self.layouts.get(size)
        if lay is None:
            lay = self.layouts[size] = _layout(self.prog, size)
        return lay

    def _solve(self, lay: _Layout, data: NDArray[np.float64], reuse: bool) -> Any:
        solver = self.solvers.get(lay.size) if reuse else None
        if solver is None:
            A = sp.csc_matrix((data, lay.indices, lay.indptr), shape=lay.shape)
            P = sp.csc_matrix((lay.shape[1], lay.shape[1]))  # P = 0: LP/SOCP
            try:
                solver = clarabel.DefaultSolver(P, lay.q, A, lay.b, lay.cones, self.settings)
            except Exception as exc:  # malformed data is our bug, not a per-pair status
                raise SolverError(f"Clarabel could not set up the problem: {exc}") from exc
            if reuse and solver.is_data_update_allowed():
                self.solvers[lay.size] = solver
        else:
            try:
                solver.update(A=data)
            except Exception:  # refused update: forget this solver and build a fresh one
                logger.debug("Clarabel refused a data update; rebuilding", exc_info=True)
                del self.solvers[lay.size]
                return self._solve(lay, data, reuse)
        return solver.solve()

    def solve_batch(
        self, index: NDArray[np.intp]
    ) -> tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.int8]]:
        lay = self.layout(index.size)
        sol = self._solve(lay, self.prog.values(index).reshape(-1), self.reuse)
        code = clarabel_status_code(sol.status)
        if index.size == 1:
            return index, _t_of(sol, lay.t_pos), np.full(1, code, dtype=np.int8)
        if code == SOLVED:
            t = _t_of(sol, lay.t_pos)
            again = np.flatnonzero(self._uncertified(t))
            if again.size == 0:
                return index, t, np.full(index.size, code, dtype=np.int8)
            codes = np.full(index.size, code, dtype=np.int8)
            logger.debug("batch of %d: %d blocks not certified by its gap; re-solved without the others", index.size, again.size)  # fmt: skip
            if again.size < index.size:
                # Without the blocks that widened the gap, the rest are a batch of their own
                # (smaller each time: this ends).
                _, t[again], codes[again] = self.solve_batch(index[again])
                return index, t, codes
        else:
            logger.debug(
                "batch of %d pairs ended %s; re-solving its pairs one by one",
                index.size,
                sol.status,
            )
            t = np.empty(index.size)
            codes = np.empty(index.size, dtype=np.int8)
            again = np.arange(index.size)
        single = self.layout(1)
        for k in again:
            # a fresh solver: a hard pair is judged on its own, as if it had come alone
            s1 = self._solve(single, self.prog.values(index[k : k + 1]).reshape(-1), False)
            codes[k] = clarabel_status_code(s1.status)
            t[k] = _t_of(s1, single.t_pos)[0]
        return index, t, codes

    def _uncertified(self, t: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Blocks of a Solved batch whose sign its duality gap does not certify.

        Clarabel stops a batch when the gap of the *sum* of the blocks' objectives is within
        ``tol_gap_abs + tol_gap_rel * |sum|``; a block far from closure can have t* of -4e8
        (two 3-D contacts whose normal forces cancel), and the allowed gap then leaves the
        other blocks' t* wrong by up to 3e-3, still "Solved" (measured: twice the allowed
        gap). A block is re-solved alone when the batch's allowed gap is wider than its own
        would be alone (``tol_gap_abs + tol_gap_rel * max(1, |t|)``) and either its |t| is
        within ten times that gap (its sign is not certified) or the gap is more than ten
        times its own (its value is not): it then gets the t* it would have had alone. On
        batches of comparable blocks (every planar pair, most grasps) nothing is re-solved.
        """
        gap_abs = float(getattr(self.settings, "tol_gap_abs", 1e-8))
        gap_rel = float(getattr(self.settings, "tol_gap_rel", 1e-8))
        allowed = gap_abs + gap_rel * float(np.nansum(np.abs(t)))
        own = gap_abs + gap_rel * np.maximum(1.0, np.abs(t))
        return (
            np.isfinite(t)
            & (allowed > own)
            & ((np.abs(t) <= 10.0 * allowed) | (allowed > 10.0 * own))
        )

    def solve_each(
        self, index: NDArray[np.intp]
    ) -> tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.int8]]:
        lay = self.layout(1)
        vals = self.prog.values(index)
        t = np.empty(index.size)
        codes = np.empty(index.size, dtype=np.int8)
        for k in range(index.size):
            sol = self._solve(lay, vals[k], True)
            codes[k] = clarabel_status_code(sol.status)
            t[k] = _t_of(sol, lay.t_pos)[0]
        return index, t, codes


def solve_program(
    prog: PairProgram,
    *,
    settings: clarabel.DefaultSettings | None = None,
    strategy: str = "batched",
    batch_size: int = PAIR_SOLVER_BATCH,
    workers: int = 1,
    reuse: bool = True,
    progress: Callable[[int], None] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
    """Solve every pair's program directly with Clarabel.

    Parameters
    ----------
    prog : PairProgram
    settings : clarabel.DefaultSettings, optional
        Default `make_settings()`.
    strategy : {"batched", "per_pair"}
    batch_size : int
        Pairs per block-diagonal problem (``"batched"``) or per progress step.
    workers : int
        Threads; Clarabel releases the GIL while it solves, so 2 threads on 2 cores nearly
        double the throughput.
    reuse : bool
        Keep a solver per batch size and update its data (``"batched"`` only).
    progress : callable, optional
        Called with the number of pairs done so far after each batch.

    Returns
    -------
    t : ndarray (M,)
        Optimal t per pair (NaN where the solver gave no point).
    status : ndarray of int8 (M,)
        Codes into `STATUS_NAMES`.

    Examples
    --------
    >>> from dualgrasp.closure.programs import build_program
    >>> prog = build_program("socp", np.array([[0.0, 0.5]]), np.array([[1.0, 0.0]]),
    ...                      np.array([[1.0, 0.5]]), np.array([[-1.0, 0.0]]), np.pi / 6,
    ...                      np.array([0.5, 0.5]), np.array([0.5]))
    >>> t, status = solve_program(prog)
    >>> round(float(t[0]), 6), status.tolist()
    (0.408248, [0])
    """
    if strategy not in STRATEGIES:
        raise InputError(f"strategy must be one of {STRATEGIES}, got {strategy!r}")
    if batch_size < 1:
        raise InputError(f"batch_size must be >= 1, got {batch_size}")
    if workers < 1:
        raise InputError(f"workers must be >= 1, got {workers}")
    settings = settings if settings is not None else make_settings()
    num = prog.num_pairs
    t = np.full(num, np.nan)
    status = np.full(num, NOT_SOLVED, dtype=np.int8)
    if num == 0:
        return t, status
    chunks = [np.arange(s, min(s + batch_size, num)) for s in range(0, num, batch_size)]
    # Batch k goes to lane k mod SOLVER_LANES, and a lane's solver takes its batches in
    # order: what a reused solver solved before changes its last bits, so this keeps every
    # t* independent of the number of threads and of their timing (config.SOLVER_LANES).
    lanes = [chunks[k::SOLVER_LANES] for k in range(min(SOLVER_LANES, len(chunks)))]
    stop = threading.Event()

    def lane(batches: list[NDArray[np.intp]]) -> Iterator[_Solved]:
        worker = _Worker(prog, settings, reuse)
        for index in batches:
            if stop.is_set():
                return
            yield worker.solve_batch(index) if strategy == "batched" else worker.solve_each(index)

    results: Iterator[_Solved]
    pool = None
    if workers == 1 or len(lanes) == 1:
        results = (r for batches in lanes for r in lane(batches))
    else:
        pool = ThreadPoolExecutor(max_workers=min(workers, len(lanes)))
        solved: queue.Queue[_Solved | BaseException] = queue.Queue()

        def run_lane(batches: list[NDArray[np.intp]]) -> None:
            try:
                for r in lane(batches):
                    solved.put(r)
            except BaseException as exc:  # handed to the caller's thread, raised there
                solved.put(exc)

        for batches in lanes:
            pool.submit(run_lane, batches)

        def collected() -> Iterator[_Solved]:
            for _ in range(len(chunks)):
                item = solved.get()
                if isinstance(item, BaseException):
                    raise item
                yield item

        results = collected()
    done = 0
    try:
        for index, t_b, st_b in results:
            t[index] = t_b
            status[index] = st_b
            done += index.size
            if progress is not None:
                progress(done)
    finally:
        stop.set()
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    return t, status
