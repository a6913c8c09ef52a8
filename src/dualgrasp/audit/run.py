"""Audits of many shapes: one cross-check per (shape, angle), on Dask, resumable.

An audit takes shape files, directories of shape files, globs and built-in shape names,
and runs the cross-checker (:mod:`dualgrasp.crosscheck`) on every shape at every friction
angle. The pieces, each usable alone and each importable from here:

:func:`discover_inputs` (:mod:`dualgrasp.audit.inputs`)
    INPUT arguments to a sorted, de-duplicated list of :class:`ShapeInput` (files keep their
    content hash, which names their tasks).
:func:`make_tasks` (:mod:`dualgrasp.audit.tasks`)
    One task per (shape, angle), keyed by :func:`task_key`: a hash of the shape file's name
    and content, the angle, samples, mode, methods and every other parameter that changes
    the result, so the same task always has the same key.
:func:`run_task` (:mod:`dualgrasp.audit.tasks`)
    The worker function (module level, so Dask workers import it, as
    ``dualgrasp.audit.run.run_task``): load the shape, run :func:`crosscheck_summary`,
    return the task's record (a plain dict). A shape that fails to load becomes a record
    with an ``error``.
:func:`crosscheck_summary` (:mod:`dualgrasp.audit.tasks`)
    The task's :func:`~dualgrasp.compare.crosscheck.crosscheck` (which works through the pairs in
    slices of bounded memory) as :meth:`CrossCheck.to_dict`, disagreements capped.
:class:`ResultsStore` (:mod:`dualgrasp.audit.store`)
    One JSON file per task under ``RESULTS/tasks/<key>.json``, each written atomically
    (temporary file, fsync, ``os.replace``) as its task completes, plus ``RESULTS/index.json``
    (the manifest) written atomically at the end.
:func:`run_audit` (here)
    Skips every task whose record exists and is trusted (its checksum, key and fields
    check: :func:`~dualgrasp.audit.store.record_problem`; a damaged one is named in a
    warning and redone), submits the others to Dask (``client.submit`` + ``as_completed``,
    a bounded number in flight) and writes each record as it arrives, holding
    ``RESULTS/.lock`` throughout (a second audit on the same RESULTS is refused). A killed
    audit loses nothing finished; run again, it does only what is missing.

Records are deterministic: whatever the scheduler, the same task gives the same record,
except under the key ``timing`` (wall times and the worker's name).

Examples
--------
>>> rec = run_task(make_tasks(discover_inputs(["square"]), [30.0], samples=20,
...                           methods="dual,closed_form")[0].to_dict())
>>> rec["status"], rec["crosscheck"]["pairs"], rec["crosscheck"]["unexplained"]
('ok', 380, 0)
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from dualgrasp._cluster import check_scheduler, open_client, silence_dask
from dualgrasp._plain import plain as _plain
from dualgrasp.audit.inputs import SHAPE_SUFFIXES, ShapeInput, discover_inputs
from dualgrasp.audit.store import (
    INDEX_FORMAT,
    ResultsStore,
    index_document,
    summarise_records,
    utc_now,
)
from dualgrasp.audit.tasks import (
    DEFAULT_LIMIT,
    RECORD_FORMAT,
    AuditTask,
    crosscheck_summary,
    make_tasks,
    run_task,
    task_key,
)
from dualgrasp.config import DEFAULT_BASE_HEIGHT

__all__ = [
    "check_scheduler",
    "RECORD_FORMAT",
    "INDEX_FORMAT",
    "SHAPE_SUFFIXES",
    "DEFAULT_LIMIT",
    "ShapeInput",
    "AuditTask",
    "AuditResult",
    "ResultsStore",
    "discover_inputs",
    "make_tasks",
    "task_key",
    "run_task",
    "crosscheck_summary",
    "summarise_records",
    "run_audit",
    "open_client",
]

log = logging.getLogger(__name__)

ProgressFn = Callable[[str, int, int], None]


@dataclass(frozen=True)
class AuditResult:
    """What one run of :func:`run_audit` did.

    Attributes
    ----------
    out : str
        The results directory.
    tasks : int
        Tasks of this audit (inputs x angles, duplicates dropped).
    skipped : int
        Tasks whose record was already there and kept.
    ran : int
        Tasks run and recorded by this run.
    failed : list of dict
        Tasks that did not come back (a worker died, the cluster went away): no record was
        written, a new run does them.
    summary : dict
        :func:`summarise_records` over this audit's records.
    seconds : float
        Wall time of the run.
    scheduler : str
        Address of the Dask scheduler used ("" when nothing had to run).
    """

    out: str
    tasks: int
    skipped: int
    ran: int
    failed: list[dict[str, Any]] = field(default_factory=list)
    summary: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    scheduler: str = ""

    @property
    def complete(self) -> bool:
        """Every task of the audit has a record."""
        return not self.failed

    def to_dict(self) -> dict[str, Any]:
        """Plain values for JSON."""
        return {**asdict(self), "complete": self.complete}


# --------------------------------------------------------------------------------------
# Running an audit
# --------------------------------------------------------------------------------------


@dataclass
class _Run:
    """How the tasks still to do are run (the options of :func:`run_audit` for Dask)."""

    client: Any = None
    scheduler: str | None = None
    workers: int | None = None
    chunk: int | None = None
    solver_threads: int = 1
    max_in_flight: int | None = None
    progress: ProgressFn | None = None


def run_audit(
    inputs: Sequence[str | os.PathLike[str]],
    angles: Iterable[float],
    out: str | os.PathLike[str],
    *,
    samples: int = 200,
    mode: str = "any",
    methods: Sequence[str] | str | None = None,
    solver: str = "direct",
    band: float | None = None,
    base_height: float = DEFAULT_BASE_HEIGHT,
    limit: int = DEFAULT_LIMIT,
    client: Any = None,
    scheduler: str | None = None,
    workers: int | None = None,
    chunk: int | None = None,
    solver_threads: int = 1,
    max_in_flight: int | None = None,
    progress: ProgressFn | None = None,
) -> AuditResult:
    """Audit every input at every angle; resume what an earlier run left.

    Parameters
    ----------
    inputs : sequence of str or path
        Shape files, directories, globs, built-in names (:func:`discover_inputs`).
    angles : iterable of float
        Cone half-angles in degrees.
    out : path
        The results directory (:class:`ResultsStore`).
    samples, mode, methods, solver, band, base_height, limit
        The cross-check of each task (:func:`make_tasks`).
    client : dask.distributed.Client, optional
        Use this client (it is not closed).
    scheduler : str, optional
        Else connect to this scheduler address; else start a ``LocalCluster`` of
        ``workers`` processes (:func:`open_client`). Nothing is started when every task
        already has its record.
    chunk, solver_threads
        Passed to :func:`run_task`.
    max_in_flight : int, optional
        Tasks submitted at once (default 4 per worker thread, at least 8): bounds the memory
        of the shapes' bytes in flight.
    progress : callable(task, done, total), optional
        Called as ``("audit", done, total)`` after each record, counting kept records.

    Returns
    -------
    AuditResult
    """
    t_start = time.perf_counter()
    started = utc_now()
    store = ResultsStore(out)
    found = discover_inputs(inputs, exclude=[store.root])
    tasks = make_tasks(
        found, angles, samples=samples, mode=mode, methods=methods, solver=solver, band=band,
        base_height=base_height, limit=limit,
    )  # fmt: skip
    close = None
    if client is None and scheduler and _work_left(store, tasks):
        # connected before anything is written: an unreachable scheduler leaves no results
        # directory (or index) behind
        client, close = open_client(scheduler, workers)
    try:
        return _audit(store, tasks, started, t_start, _Run(client, scheduler, workers, chunk, solver_threads, max_in_flight, progress))  # fmt: skip
    finally:
        if close is not None:
            close()


def _work_left(store: ResultsStore, tasks: Sequence[AuditTask]) -> bool:
    """Whether some task has no finished record (read only: nothing is created)."""
    if not store.root.is_dir():
        return bool(tasks)
    for t in tasks:
        rec, _problem = store.check(t.key)
        if rec is None or not store.is_done(rec):
            return True
    return False


def _audit(store: ResultsStore, tasks: Sequence[AuditTask], started: str, t_start: float, run: _Run) -> AuditResult:  # fmt: skip
    """The audit of :func:`run_audit` once its inputs are found and its client is open."""
    progress = run.progress
    store.create()
    with store.lock():  # one audit at a time on a RESULTS
        records, todo = _open_store(store, tasks)
        skipped, total = len(records), len(tasks)
        # the manifest of what this run expects, before it runs: a report on an unfinished
        # audit knows which records are still to come, and which were written and are gone
        store.write_index(index_document(tasks, store, records, started, finished=False))
        if progress is not None:
            progress("audit", skipped, total)
        log.info("%d tasks: %d recorded already, %d to run", total, skipped, len(todo))
        failed, address = _run_todo(run, todo, store, records, total) if todo else ([], "")
        store.write_index(index_document(tasks, store, records, started))
    return AuditResult(
        out=str(store.root),
        tasks=total,
        skipped=skipped,
        ran=len(records) - skipped,
        failed=failed,
        summary=summarise_records([records[t.key] for t in tasks if t.key in records]),
        seconds=time.perf_counter() - t_start,
        scheduler=address,
    )


def _open_store(store: ResultsStore, tasks: Sequence[AuditTask]) -> tuple[dict[str, dict[str, Any]], list[AuditTask]]:  # fmt: skip
    """Clear a killed run's leftovers (the lock is held: every temporary file is one); the
    records to keep and the tasks to do (a damaged record is named and redone)."""
    stale = store.remove_stale_temporaries(older_than_s=0.0)
    if stale:
        log.info("removed %d temporary files left by an earlier run", stale)
    records: dict[str, dict[str, Any]] = {}
    todo: list[AuditTask] = []
    for t in tasks:
        rec, problem = store.check(t.key)
        if rec is not None and store.is_done(rec):
            records[t.key] = rec
        else:
            if problem:
                log.warning("%s: damaged record (%s); redoing it", store.path(t.key), problem)
            todo.append(t)
    return records, todo


def _run_todo(run: _Run, todo: Sequence[AuditTask], store: ResultsStore, records: dict[str, dict[str, Any]], total: int) -> tuple[list[dict[str, Any]], str]:  # fmt: skip
    """Run ``todo`` on the given client or one opened here (and closed); the tasks that
    failed and the scheduler's address."""
    client, close = run.client, None
    if client is None:
        client, close = open_client(run.scheduler, run.workers)
    try:
        address = str(getattr(client.scheduler, "address", "") or "")
        return _submit_all(client, todo, store, records, total, run), address
    except BaseException:
        silence_dask()  # stopping early: one line from the command line, no worker logs
        raise
    finally:
        if close is not None:
            close()


# --------------------------------------------------------------------------------------
# The submission loop
# --------------------------------------------------------------------------------------


def _with_content(task: AuditTask) -> dict[str, Any]:
    d = task.to_dict()
    if task.input.kind == "file" and not task.input.read_error:
        try:
            d["content"] = Path(task.input.spec).read_bytes()
        except OSError:
            pass  # the worker reports the error
    return d


def _in_flight_limit(client: Any) -> int:
    """4 tasks per worker thread of the cluster, at least 8."""
    try:
        threads = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())  # fmt: skip
    except Exception:
        threads = 1
    return max(8, 4 * max(threads, 1))


class _Submitter:
    """Submits the tasks one by one and remembers which future is which task."""

    def __init__(self, client: Any, todo: Sequence[AuditTask], run: _Run) -> None:
        self.client, self.run = client, run
        self.pending: Iterator[AuditTask] = iter(todo)
        self.by_future: dict[Any, AuditTask] = {}

    def submit_next(self) -> Any:
        """Submit the next task; its future, or None when every task is submitted."""
        t = next(self.pending, None)
        if t is None:
            return None
        fut = self.client.submit(
            run_task, _with_content(t), chunk=self.run.chunk, solver_threads=self.run.solver_threads,
            key=f"dualgrasp-audit-{t.key}", pure=False, retries=1,
        )  # fmt: skip
        self.by_future[fut] = t
        return fut

    def first(self, n: int) -> list[Any]:
        """Submit up to ``n`` tasks."""
        return [f for f in (self.submit_next() for _ in range(n)) if f is not None]


def _collect(fut: Any, t: AuditTask, store: ResultsStore, records: dict[str, dict[str, Any]], failed: list[dict[str, Any]]) -> bool:  # fmt: skip
    """Write the record of a finished future (True), or note the task as failed (False)."""
    try:
        rec = fut.result()
    except Exception as exc:  # the task never came back: no record, the next run redoes it
        log.error("%s at %g deg: task failed: %s: %s", t.input.spec, t.params["half_angle_deg"], type(exc).__name__, exc)  # fmt: skip
        failed.append({"key": t.key, "input": t.input.spec, "half_angle_deg": t.params["half_angle_deg"], "error": f"{type(exc).__name__}: {exc}"})  # fmt: skip
        return False
    store.write(rec)
    records[t.key] = _plain(rec)
    return True


def _submit_all(
    client: Any,
    todo: Sequence[AuditTask],
    store: ResultsStore,
    records: dict[str, dict[str, Any]],
    total: int,
    run: _Run,
) -> list[dict[str, Any]]:
    """Keep a bounded number of tasks in flight, write each record as it arrives."""
    from distributed import as_completed

    limit = _in_flight_limit(client) if run.max_in_flight is None else run.max_in_flight
    submitter = _Submitter(client, todo, run)
    failed: list[dict[str, Any]] = []
    done = len(records)
    ac = as_completed(submitter.first(limit))
    for fut in ac:
        t = submitter.by_future.pop(fut)
        if _collect(fut, t, store, records, failed):
            done += 1
        fut.release()
        nxt = submitter.submit_next()
        if nxt is not None:
            ac.add(nxt)
        if run.progress is not None:
            run.progress("audit", done, total)
    return failed
