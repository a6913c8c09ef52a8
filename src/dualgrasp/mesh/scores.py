"""The score audit of an object set: a benchmark's friction-list scores of Dex-Net-style jaw
grasps against the exact scores, one Dask task per object, resumable.

Each task loads its mesh, samples antipodal jaw grasps (Dex-Net's sampler,
`dualgrasp.mesh.sampling.antipodal_grasps`, cone atan(``sampling_mu``); the seed depends on
the object only), casts the jaws (`dualgrasp.mesh.jaw.jaw_contacts`), makes the two contacts
of every grasp that hit a :class:`~dualgrasp.grasps.model.GraspBatch` of soft contacts, finds
mu* once (`dualgrasp.grasps.min_mu`) and scores the grasps with every scorer of the spec
(`dualgrasp.diagnosis.scores.audit_scores`, the probes left to the set report: they do not
depend on the object). The record holds the contacts, mu* and, per scorer, both scores and
the slips of each difference; the store and the Dask driver are the mesh audit's
(:func:`dualgrasp.mesh.audit.run_tasks`).

A scorer is ``graspnet=PATH`` or ``dexnet=PATH`` (a checkout, `dualgrasp.methods.checkouts`)
or ``method=SPEC`` (``module:function``); it is loaded in each task, so that the spec, not a
function object, crosses to the workers.

Examples
--------
>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp()) / "res"
>>> spec = ScoreSpec(objects=("box",), scorers=("method=examples.flawed.antipodal:line_test",), grasps=8)
>>> run_scores(spec, out, scheduler="sync").done
1
>>> r = load_score_records(out)[0]
>>> r["status"], r["grasps"], sorted(r["scorers"])
('ok', 8, ['method=examples.flawed.antipodal:line_test'])
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp import __version__
from dualgrasp._store import RecordSchema, RecordStore
from dualgrasp.config import (
    DEXNET_FINGER_RADIUS,
    GRASPNET_FRICTION,
    MESH_GRASPS,
    MESH_SAMPLING_MU,
    MESH_SCORE_RECORD_BYTES,
    MESH_SEED,
)
from dualgrasp.diagnosis.scores import audit_scores
from dualgrasp.errors import DualGraspError, InputError
from dualgrasp.grasps.min_mu import min_mu
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.methods.checkouts import checkout_scorer
from dualgrasp.methods.grasp_external import GraspFunction, load_grasp_function

from .audit import AuditRun, Task, object_identity, object_key, object_seed, run_tasks

__all__ = ["ScoreSpec", "SCORE_SCHEMA", "load_scorer", "run_score_task", "run_scores", "load_score_records", "score_store"]  # fmt: skip

logger = logging.getLogger(__name__)

RECORD_FORMAT = "dualgrasp-mesh-scores-record/1"
INDEX_FORMAT = "dualgrasp-mesh-scores-index/1"


@dataclass(frozen=True)
class ScoreSpec:
    """What to score: objects, scorers (``kind=target``), the list, grasps per object."""

    objects: tuple[str, ...]
    scorers: tuple[str, ...]
    friction: tuple[float, ...] = GRASPNET_FRICTION
    grasps: int = MESH_GRASPS
    seed: int = MESH_SEED
    normals: str = "face"
    sampling_mu: float = MESH_SAMPLING_MU
    finger_radius: float = DEXNET_FINGER_RADIUS
    soft_fingers: int = 1


def load_scorer(spec: str, *, soft_fingers: int = 1) -> GraspFunction:
    """``method=SPEC`` (the user's function) or a checkout's ``KIND=PATH``
    (`dualgrasp.methods.checkouts.checkout_scorer`; jaws approach along the contact line).

    Examples
    --------
    >>> load_scorer("method=examples.flawed.antipodal:line_test").name
    'line_test'
    """
    kind, _, target = spec.partition("=")
    if kind == "method" and target:
        return load_grasp_function(target)
    return checkout_scorer(spec, soft_fingers=soft_fingers, approach="jaw")


def _field_problem(record: dict[str, Any]) -> str | None:
    """The first field the set report reads that has not its type."""
    if not isinstance(record.get("object"), str) or not isinstance(record.get("object_key"), str):
        return "object is not an object's name"
    if record.get("status") == "error":
        return None if isinstance(record.get("error"), str) else "error is not a message"
    if record.get("status") != "ok":
        return "status is neither ok nor error"
    n = record.get("grasps")
    if not (isinstance(n, int) and not isinstance(n, bool) and n >= 0):
        return "grasps is not a count"
    for key in ("points", "normals", "mu_star", "lower", "upper"):
        if not isinstance(record.get(key), list) or len(record[key]) != n:
            return f"{key} is not one entry per grasp"
    scorers = record.get("scorers")
    if not isinstance(scorers, dict):
        return "scorers is not a mapping"
    for s in scorers.values():
        if not isinstance(s, dict) or not all(isinstance(s.get(k), list) and len(s[k]) == n for k in ("score", "exact", "causes")):  # fmt: skip
            return "a scorer's scores are not one per grasp"
    return None


#: The score audit's records and manifest in the one record store (:mod:`dualgrasp._store`).
SCORE_SCHEMA = RecordSchema(kind="mesh-scores", record_format=RECORD_FORMAT, index_format=INDEX_FORMAT, fields=_field_problem, noun="mesh score audit", max_bytes=MESH_SCORE_RECORD_BYTES)  # fmt: skip


def score_store(out: str | Path) -> RecordStore:
    return RecordStore(out, SCORE_SCHEMA)


def _spec_dict(spec: ScoreSpec) -> dict[str, Any]:
    d = asdict(spec)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in d.items()}


def _params(spec: ScoreSpec) -> dict[str, Any]:
    d = _spec_dict(spec)
    d.pop("objects")
    return d


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def run_score_task(obj: str, spec: ScoreSpec, identity: dict[str, str] | None = None) -> dict[str, Any]:  # fmt: skip
    """Score one object's grasps with every scorer; the record (never raises for a bad mesh)."""
    # trimesh (the [mesh] extra) only when a task runs
    from .jaw import jaw_contacts
    from .load import load_mesh
    from .sampling import antipodal_grasps

    start = time.perf_counter()
    ident = identity or object_identity(obj)
    record: dict[str, Any] = SCORE_SCHEMA.new_record(ident, _params(spec), __version__)
    record.update(object=obj, object_key=object_key(obj))
    try:
        scorers = {s: load_scorer(s, soft_fingers=spec.soft_fingers) for s in spec.scorers}
        mesh = load_mesh(obj)
        if ident["kind"] == "file" and object_identity(obj)["sha256"] != ident["sha256"]:
            raise InputError(f"{obj}: the file changed while the audit ran; run the audit again")
        jaws = antipodal_grasps(mesh, spec.grasps, cone=math.atan(spec.sampling_mu), seed=object_seed(obj, spec.seed))  # fmt: skip
        c = jaw_contacts(mesh, jaws, normals=spec.normals)
        # a grasp is two distinct contacts (a thin wall can give one point twice)
        width = np.linalg.norm(c.p2 - c.p1, axis=1)
        keep = np.flatnonzero(c.hit & (width > 1e-9 * mesh.scale))
        P = np.stack([c.p1[keep], c.p2[keep]], axis=1)
        N = np.stack([c.n1[keep], c.n2[keep]], axis=1)
        names = [f"{object_key(obj)}:{g}" for g in keep.tolist()]
        batch = GraspBatch.from_lists(list(P), list(N), mu=1.0, contact="soft", names=names)
        mm = min_mu(batch)
        out: dict[str, Any] = {}
        for name, fn in scorers.items():
            a = audit_scores(fn, batch, friction=spec.friction, finger_radius=spec.finger_radius, probes=False, min_mu_result=mm)  # fmt: skip
            out[name] = {
                "source": a.source, "errors": a.errors,
                "score": [_num(x) for x in a.user.tolist()],
                "exact": [_num(x) for x in a.exact.tolist()],
                "causes": [list(x) for x in a.causes],
                "parameters": a.parameters,
            }  # fmt: skip
    except DualGraspError as exc:
        record.update(status="error", error=" ".join(str(exc).split()))
        return record
    except Exception as exc:  # a bug on one object must not lose the others' results
        logger.exception("%s", obj)
        record.update(status="error", error=f"internal error: {type(exc).__name__}")
        return record
    record.update(
        status="ok", mesh=mesh.info(), sampled=len(jaws), grasps=batch.count,
        index=keep.tolist(), points=P.tolist(), normals=N.tolist(),
        gamma=batch.gamma.tolist(),
        mu_star=[_num(x) for x in mm.mu_star.tolist()],
        lower=[_num(x) for x in mm.lower.tolist()],
        upper=[_num(x) for x in mm.upper.tolist()],
        min_mu_status=[mm.status(g) for g in range(mm.count)],
        scorers=out, seconds=time.perf_counter() - start,
    )  # fmt: skip
    return record


def run_scores(spec: ScoreSpec, out: str | Path, *, scheduler: str = "processes", workers: int | None = None) -> AuditRun:  # fmt: skip
    """Score every object without a trusted record (one task per object; resumable).

    Raises
    ------
    InputError
        A scorer cannot be loaded (checked here, before any task), ``out`` holds another
        run's results, or another run is writing to it.
    """
    for s in spec.scorers:
        load_scorer(s, soft_fingers=spec.soft_fingers)  # a bad path or spec: one line, first
    tasks = []
    for obj in spec.objects:
        ident = object_identity(obj)
        key = SCORE_SCHEMA.key_of(ident, _params(spec), __version__)
        tasks.append(Task(key, {"input": object_key(obj), "object": obj}, run_score_task, (obj, spec, ident)))  # fmt: skip
    return run_tasks(score_store(out), _spec_dict(spec), _params(spec), tasks, scheduler=scheduler, workers=workers)  # fmt: skip


def load_score_records(out: str | Path) -> list[dict[str, Any]]:
    """Every record of a score audit's results, verified, sorted by object.

    Raises
    ------
    InputError
        ``out`` is not a score audit's results, or a record it lists is damaged or gone.
    """
    store = score_store(out)
    store.require()
    index = store.load_index()
    if index is None:
        raise InputError(f"{out}: not a mesh score audit results directory (no index.json)")
    recs, unfinished = store.expected(index)
    if unfinished:
        logger.warning("%s: %d objects have no record yet (the run did not finish); run it again to do them", out, len(unfinished))  # fmt: skip
    return sorted(recs, key=lambda r: r["object_key"])
