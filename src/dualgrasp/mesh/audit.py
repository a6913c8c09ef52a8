"""The audit of an object set: one Dask task per object and friction angle, resumable.

Each task loads its mesh, samples its grasps (the same grasps at every angle: the seed
depends on the object only), analyses them and returns one record, which the audit writes
atomically to the one record store of resumable commands (:mod:`dualgrasp._store`):
``RESULTS/tasks/<key>.json``, checksummed, keyed by the mesh file's digest and every
parameter, with ``RESULTS/index.json`` listing the audit's tasks and its spec. A trusted
record on disk is a task done: a re-run skips it, so an interrupted audit resumes where it
stopped; a damaged one (edited, truncated, swapped, not a regular file) is named in a
warning and redone, and refused by ``mesh report --from``, as is a record the index lists
as written and that is gone. A task that fails (a broken mesh) writes its one-line error as
its record. The run holds the store's lock (on the directory): a second audit on the same
RESULTS is refused.

This module drives Dask itself (``dask.delayed`` on the threads, processes or a
distributed scheduler) rather than ``dualgrasp.audit``: its records are per object and
angle, not per planar shape.

Examples
--------
>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp()) / "res"
>>> spec = AuditSpec(objects=("box",), half_angles=(16.7,), grasps=10, seed=0)
>>> run_audit(spec, out, scheduler="sync").done
1
>>> load_records(out)[0]["summary"]["unexplained"]
0
"""

from __future__ import annotations

import hashlib
import logging
import math
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, TypeGuard

from dualgrasp import __version__
from dualgrasp._cluster import open_client
from dualgrasp._files import file_digest
from dualgrasp._store import RecordSchema, RecordStore
from dualgrasp.config import (
    MESH_GRASPS,
    MESH_MAX_RECORD_BYTES,
    MESH_SAMPLING_MU,
    MESH_SEED,
    cap_workers,
)
from dualgrasp.errors import DualGraspError, InputError

__all__ = ["AuditSpec", "AuditRun", "SCHEMA", "Task", "run_audit", "run_task", "run_tasks", "load_records", "task_name", "results_store", "object_identity", "object_seed", "object_key"]  # fmt: skip

RECORD_FORMAT = "dualgrasp-mesh-record/1"
INDEX_FORMAT = "dualgrasp-mesh-index/1"

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class AuditSpec:
    """What to audit: mesh paths or built-in names, half-angles (deg), grasps per object."""

    objects: tuple[str, ...]
    half_angles: tuple[float, ...]
    grasps: int = MESH_GRASPS
    seed: int = MESH_SEED
    normals: str = "face"


@dataclass(frozen=True)
class AuditRun:
    """Tasks in the spec, done (now or before), skipped as done before, failed."""

    tasks: int
    done: int
    skipped: int
    failed: int
    seconds: float


def object_key(obj: str) -> str:
    p = Path(obj)
    return "-".join(p.parts[-2:]).replace(" ", "_") if p.suffix else obj


def task_name(obj: str, deg: float) -> str:
    """A readable name of one task (object and angle), for messages and the index."""
    return f"{object_key(obj)}--{deg:.4f}"


def object_seed(obj: str, seed: int) -> int:
    # The same grasps at every angle, different ones per object, from the user's seed.
    h = hashlib.sha256(f"{object_key(obj)}:{seed}".encode()).digest()
    return int.from_bytes(h[:4], "little")


def _is_num(x: Any) -> TypeGuard[float]:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _is_count(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool) and x >= 0


def _counts(d: Any) -> bool:
    return isinstance(d, dict) and all(isinstance(k, str) and _is_count(v) for k, v in d.items())


def _field_problem(record: dict[str, Any]) -> str | None:
    """The first field the set report and ``mesh audit`` read that has not its type."""
    if not isinstance(record.get("object"), str) or not isinstance(record.get("object_key"), str):
        return "object is not an object's name"
    deg = record.get("half_angle_deg")
    if not (_is_num(deg) and 0.0 <= deg < 90.0):
        return "half_angle_deg is not an angle in [0, 90)"
    if record.get("status") == "error":
        return None if isinstance(record.get("error"), str) else "error is not a message"
    if record.get("status") != "ok":
        return "status is neither ok nor error"
    s = record.get("summary")
    if not isinstance(s, dict) or not all(_is_count(s.get(k)) for k in ("grasps", "disagreements", "unexplained")):  # fmt: skip
        return "summary is not counts"
    if not _is_num(s.get("mu")) or not _counts(s.get("causes")) or not _counts(s.get("closure")):
        return "summary.mu, causes or closure has the wrong type"
    n = len(record.get("cause") or [])
    verdicts = record.get("verdicts")
    if not isinstance(verdicts, dict) or "dual" not in verdicts or not ({"socp_3d", "closed_form_3d"} & set(verdicts)):  # fmt: skip
        return "verdicts are not the methods' verdicts"
    lists = [record.get("cause"), *verdicts.values()]
    if not all(isinstance(v, list) and len(v) == n and all(isinstance(x, int) and not isinstance(x, bool) for x in v) for v in lists):  # fmt: skip
        return "verdicts or causes are not one integer per grasp"
    grasps = record.get("grasps")
    if not isinstance(grasps, list) or len(grasps) != n or not all(isinstance(g, dict) and all(isinstance(g.get(k), list) and len(g[k]) == 3 and all(_is_num(x) for x in g[k]) for k in ("point", "axis", "plane_normal")) for g in grasps):  # fmt: skip
        return "grasps are not jaw grasps"
    if record.get("normals") not in ("face", "vertex"):
        return "normals is neither face nor vertex"
    return None


#: The mesh audit's records and manifest in the one record store (:mod:`dualgrasp._store`).
SCHEMA = RecordSchema(kind="mesh-audit", record_format=RECORD_FORMAT, index_format=INDEX_FORMAT, fields=_field_problem, noun="mesh audit", max_bytes=MESH_MAX_RECORD_BYTES)  # fmt: skip


def results_store(out: str | Path) -> RecordStore:
    """The record store of a mesh audit's results directory."""
    return RecordStore(out, SCHEMA)


def object_identity(obj: str) -> dict[str, str]:
    """What a task's key hashes for its object: a file by its content, a built-in by name."""
    from .load import BUILTIN_MESHES

    if obj in BUILTIN_MESHES:
        return {"spec": obj, "kind": "builtin", "name": obj, "sha256": ""}
    try:
        digest = file_digest(obj) if Path(obj).is_file() else ""
    except OSError:
        digest = ""  # the task records the error
    return {"spec": obj, "kind": "file", "name": object_key(obj), "sha256": digest}


def _params(spec: AuditSpec, deg: float) -> dict[str, Any]:
    return {
        "half_angle_deg": deg,
        "grasps": spec.grasps,
        "seed": spec.seed,
        "normals": spec.normals,
    }


def run_task(obj: str, deg: float, grasps: int, seed: int, normals: str, identity: dict[str, str] | None = None, *, memo: dict[str, Any] | None = None) -> dict[str, Any]:  # fmt: skip
    """Analyse one object at one half-angle; the record (never raises for a bad mesh).

    ``identity`` is the object's as the audit computed it (:func:`object_identity`); a mesh file
    whose content changed since is an error record, not a record under the old key. ``memo``
    (a dict the caller keeps across the object's half-angles) holds the object's grasps and
    geometry, which do not depend on the friction, so they are made once.
    """
    from .analysis import decide, grasp_geometry
    from .load import load_mesh
    from .sampling import mixed_grasps

    start = time.perf_counter()
    ident = identity or object_identity(obj)
    record: dict[str, Any] = SCHEMA.new_record(ident, {"half_angle_deg": deg, "grasps": grasps, "seed": seed, "normals": normals}, __version__)  # fmt: skip
    record.update(object=obj, object_key=object_key(obj), half_angle_deg=deg, normals=normals)
    if ident["kind"] == "file":  # where a report finds it again, from any directory
        record["object_path"] = str(Path(obj).resolve())
    try:
        made = (memo or {}).get("geometry")
        if made is not None and made[0] == (obj, grasps, seed, normals, ident["sha256"]):
            mesh, g, geom = made[1]
        else:
            mesh = load_mesh(obj)
            if ident["kind"] == "file" and object_identity(obj)["sha256"] != ident["sha256"]:
                raise InputError(f"{obj}: the file changed while the audit ran; run the audit again")  # fmt: skip
            # Antipodal axes drawn in the widest cone audited (MESH_SAMPLING_MU) so one grasp
            # set serves every angle.
            g = mixed_grasps(mesh, grasps, cone=math.atan(MESH_SAMPLING_MU), seed=object_seed(obj, seed))  # fmt: skip
            geom = grasp_geometry(mesh, g, normals=normals)
            if memo is not None:
                memo["geometry"] = ((obj, grasps, seed, normals, ident["sha256"]), (mesh, g, geom))
        r = decide(geom, deg)
    except DualGraspError as exc:
        record.update(status="error", error=" ".join(str(exc).split()))
        return record
    except Exception as exc:  # a bug on one object must not lose the others' results
        logger.exception("%s at %s deg", obj, deg)
        record.update(status="error", error=f"internal error: {type(exc).__name__}")
        return record
    record.update(
        status="ok",
        mesh=mesh.info(),
        summary=r.summary(),
        section_reasons=dict(Counter(r for r in geom.section_reasons() if r is not None)),
        grasps=g.to_dict()["grasps"],
        verdicts={k: v.tolist() for k, v in r.verdicts.items()},
        cause=r.cause.tolist(),
        gsi=[None if not math.isfinite(x) else x for x in r.gsi.tolist()],
        margin3d=[None if not math.isfinite(x) else x for x in r.margin3d.tolist()],
        seconds=time.perf_counter() - start,
    )
    return record


def _write(store: RecordStore, tasks: list[Task]) -> bool:
    """Run tasks of one job in order and write each record as it is made. Tasks of one
    ``shared`` group get one ``memo`` dict, the work they have in common (an object's
    grasps and sections, made once for all its friction values)."""
    memo: dict[str, Any] = {}
    ok = True
    for t in tasks:
        rec = t.run(*t.args, memo=memo) if t.shared is not None else t.run(*t.args)
        store.write(rec)
        ok &= rec["status"] == "ok"
    return ok


def _spec_dict(spec: AuditSpec) -> dict[str, Any]:
    want = asdict(spec)
    want["objects"], want["half_angles"] = list(spec.objects), list(spec.half_angles)
    return want


@dataclass(frozen=True)
class Task:
    """One task of a resumable object-set run: its record key, its entry in the index, and
    the module-level function and arguments that make its record (picklable for Dask)."""

    key: str
    entry: dict[str, Any]
    run: Callable[..., dict[str, Any]]
    args: tuple[Any, ...]
    #: Tasks with the same ``shared`` run in one job, their ``run`` called with one
    #: ``memo=`` dict for what they have in common (None: a job of its own, no memo).
    shared: str | None = None


def run_tasks(store: RecordStore, spec: dict[str, Any], params: dict[str, Any], tasks: Sequence[Task], *, scheduler: str = "processes", workers: int | None = None) -> AuditRun:  # fmt: skip
    """Run every task without a trusted record in ``store``, on Dask, and keep the index.

    The one driver of the object-set runs (the mesh audit, the mesh score audit): the store's
    lock, a spec that must match the directory's, damaged records redone, the index written
    before and after.
    """
    close = None
    client: Any = None
    if scheduler not in _LOCAL_SCHEDULERS and any(store.check(t.key)[0] is None for t in tasks):
        # connected before anything is written: an unreachable scheduler leaves no results
        # directory (or index) behind
        client, close = open_client(scheduler)
    try:
        return _run_tasks(store, spec, params, tasks, scheduler, workers, client)
    finally:
        if close is not None:
            close()


#: The schedulers of dask itself (any other is a distributed scheduler's address).
_LOCAL_SCHEDULERS = ("processes", "threads", "sync")


def _run_tasks(store: RecordStore, spec: dict[str, Any], params: dict[str, Any], tasks: Sequence[Task], scheduler: str, workers: int | None, client: Any) -> AuditRun:  # fmt: skip
    """:func:`run_tasks` once its client, if any, is open."""
    import dask

    store.create()
    start = time.perf_counter()
    noun = store.schema.noun
    with store.lock():
        try:
            have = store.load_index()
        except InputError as exc:
            logger.warning("%s; it is rewritten", exc)
            have = None
        if have is not None and have.get("spec") != spec:
            raise InputError(f"{store.root}: holds the results of another {noun} (its spec differs); use another --out")  # fmt: skip
        store.remove_stale_temporaries(older_than_s=0.0)
        status: dict[str, str | None] = {}
        todo = []
        for t in tasks:
            rec, problem = store.check(t.key)
            if rec is not None:
                status[t.key] = rec["status"]
                continue
            if problem:
                logger.warning("%s: damaged record (%s); redoing it", store.path(t.key), problem)
            todo.append(t)
        skipped = len(tasks) - len(todo)

        def index(finished: bool) -> dict[str, Any]:
            return {
                "format": store.schema.index_format, "version": __version__, "spec": spec,
                "params": params, "finished": finished,
                "tasks": [{"key": t.key, **t.entry, "status": status.get(t.key)} for t in tasks],
            }  # fmt: skip

        store.write_index(index(finished=False))
        groups: dict[str, list[Task]] = {}
        for t in todo:
            groups.setdefault(t.key if t.shared is None else t.shared, []).append(t)
        jobs = [dask.delayed(_write)(store, group) for group in groups.values()]
        if jobs:
            if client is None:
                n = None if workers is None else cap_workers(workers)
                dask.compute(*jobs, scheduler=scheduler, num_workers=n)
            else:
                dask.compute(*jobs, scheduler=client.get)
        failed = 0
        for t in tasks:
            rec, _problem = store.check(t.key)
            status[t.key] = None if rec is None else rec["status"]
            failed += rec is None or rec["status"] != "ok"
        store.write_index(index(finished=True))
    return AuditRun(len(tasks), len(tasks), skipped, failed, time.perf_counter() - start)


def run_audit(spec: AuditSpec, out: str | Path, *, scheduler: str = "processes", workers: int | None = None) -> AuditRun:  # fmt: skip
    """Run every task without a trusted record (see the module docs).

    Parameters
    ----------
    spec : AuditSpec
    out : path
        The results directory (``tasks/`` and ``index.json``); an existing one must be a
        mesh audit's results of the same spec.
    scheduler : {"processes", "threads", "sync"} or a distributed scheduler address
    workers : int, optional

    Raises
    ------
    InputError
        ``out`` is not a mesh audit's results directory, holds another spec's, or another
        mesh audit is writing to it.
    """
    tasks = []
    for obj in spec.objects:
        ident = object_identity(obj)
        for deg in spec.half_angles:
            key = SCHEMA.key_of(ident, _params(spec, deg), __version__)
            entry = {"input": task_name(obj, deg), "object": obj, "half_angle_deg": deg}
            tasks.append(Task(key, entry, run_task, (obj, deg, spec.grasps, spec.seed, spec.normals, ident), shared=obj))  # fmt: skip
    params = {"grasps": spec.grasps, "seed": spec.seed, "normals": spec.normals}
    return run_tasks(results_store(out), _spec_dict(spec), params, tasks, scheduler=scheduler, workers=workers)  # fmt: skip


def load_records(out: str | Path) -> list[dict[str, Any]]:
    """Every record of a mesh audit's results, verified, sorted by object then angle.

    Raises
    ------
    InputError
        ``out`` is not a mesh audit's results; its manifest, or a record it lists, is
        damaged; or a record it lists as written is gone (each named).
    """
    store = results_store(out)
    store.require()
    index = store.load_index()
    if index is None:
        raise InputError(f"{out}: not a mesh audit results directory (no index.json)")
    recs, unfinished = store.expected(index)
    if unfinished:
        logger.warning("%s: %d tasks have no record yet (the audit did not finish); run it again to do them", out, len(unfinished))  # fmt: skip
    return sorted(recs, key=lambda r: (r["object_key"], r["half_angle_deg"]))
