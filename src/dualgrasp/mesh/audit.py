"""The audit of an object set: one Dask task per object and friction angle, resumable.

Each task loads its mesh, samples its grasps (the same grasps at every angle: the seed
depends on the object only), analyses them and writes one JSON record atomically to
``RESULTS/records/<object>--<deg>.json``. A record on disk is a task done: a re-run skips
it, so an interrupted audit resumes where it stopped. A task that fails (a broken mesh)
writes its one-line error as its record.

This module drives Dask itself (``dask.delayed`` on the threads, processes or a
distributed scheduler) rather than ``dualgrasp.audit``: its records are per object and
angle, not per planar shape.

Examples
--------
>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> spec = AuditSpec(objects=("box",), half_angles=(16.7,), grasps=10, seed=0)
>>> run_audit(spec, out, scheduler="sync").done
1
>>> load_records(out)[0]["summary"]["unexplained"]
0
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import time
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from dualgrasp._files import atomic_write_json
from dualgrasp.config import MESH_GRASPS, MESH_SEED
from dualgrasp.errors import DualGraspError, InputError

__all__ = ["AuditSpec", "AuditRun", "run_audit", "run_task", "load_records", "task_name"]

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


def _key(obj: str) -> str:
    p = Path(obj)
    return "-".join(p.parts[-2:]).replace(" ", "_") if p.suffix else obj


def task_name(obj: str, deg: float) -> str:
    """The record's file name of one task."""
    return f"{_key(obj)}--{deg:.4f}.json"


def _object_seed(obj: str, seed: int) -> int:
    # The same grasps at every angle, different ones per object, from the user's seed.
    h = hashlib.sha256(f"{_key(obj)}:{seed}".encode()).digest()
    return int.from_bytes(h[:4], "little")


def run_task(obj: str, deg: float, grasps: int, seed: int, normals: str) -> dict[str, Any]:
    """Analyse one object at one half-angle; the record (never raises for a bad mesh)."""
    from .analysis import decide, grasp_geometry
    from .load import load_mesh
    from .sampling import mixed_grasps

    start = time.perf_counter()
    record: dict[str, Any] = {"object": obj, "key": _key(obj), "half_angle_deg": deg}
    try:
        mesh = load_mesh(obj)
        # Antipodal axes drawn in the widest cone audited (mu = 0.8 here) so one grasp set
        # serves every angle.
        g = mixed_grasps(mesh, grasps, cone=math.atan(0.8), seed=_object_seed(obj, seed))
        geom = grasp_geometry(mesh, g, normals=normals)
        r = decide(geom, deg)
    except DualGraspError as exc:
        record["error"] = " ".join(str(exc).split())
        return record
    except Exception as exc:  # a bug on one object must not lose the others' results
        logger.exception("%s at %s deg", obj, deg)
        record["error"] = f"internal error: {type(exc).__name__}: {' '.join(str(exc).split())[:300]}"
        return record
    record.update(
        mesh=mesh.info(),
        summary=r.summary(),
        section_reasons=dict(Counter("missed" if s is None else s.reason for s in geom.sections if s is None or not s.usable)),  # fmt: skip
        grasps=g.to_dict()["grasps"],
        verdicts={k: v.tolist() for k, v in r.verdicts.items()},
        cause=r.cause.tolist(),
        gsi=r.gsi.tolist(),
        margin3d=[None if not math.isfinite(x) else x for x in r.margin3d.tolist()],
        seconds=time.perf_counter() - start,
    )
    return record


def _write(out: Path, obj: str, deg: float, grasps: int, seed: int, normals: str) -> bool:
    rec = run_task(obj, deg, grasps, seed, normals)
    atomic_write_json(out / "records" / task_name(obj, deg), rec)
    return "error" not in rec


def run_audit(spec: AuditSpec, out: str | Path, *, scheduler: str = "processes", workers: int | None = None) -> AuditRun:  # fmt: skip
    """Run every task not yet on disk (see the module docs).

    Parameters
    ----------
    spec : AuditSpec
    out : path
        The results directory (``spec.json`` and ``records/``); an existing one must hold
        the same spec.
    scheduler : {"processes", "threads", "sync"} or a distributed scheduler address
    workers : int, optional
    """
    import dask

    out = Path(out)
    (out / "records").mkdir(parents=True, exist_ok=True)
    spec_file = out / "spec.json"
    want = asdict(spec)
    want["objects"], want["half_angles"] = list(spec.objects), list(spec.half_angles)
    if spec_file.exists():
        have = json.loads(spec_file.read_text(encoding="utf-8"))
        if have != want:
            raise InputError(f"{out}: holds the results of another audit (spec.json differs); use another --out")  # fmt: skip
    else:
        atomic_write_json(spec_file, want)
    start = time.perf_counter()
    todo, skipped = [], 0
    for obj in spec.objects:
        for deg in spec.half_angles:
            if (out / "records" / task_name(obj, deg)).exists():
                skipped += 1
            else:
                todo.append((obj, deg))
    tasks = [dask.delayed(_write)(out, o, d, spec.grasps, spec.seed, spec.normals) for o, d in todo]
    ok: tuple[bool, ...] = ()
    if tasks:
        if scheduler in ("processes", "threads", "sync"):
            ok = dask.compute(*tasks, scheduler=scheduler, num_workers=workers)
        else:
            from distributed import Client

            with Client(scheduler) as client:
                ok = dask.compute(*tasks, scheduler=client.get)
    failed = sum(1 for x in ok if not x)
    n = len(spec.objects) * len(spec.half_angles)
    return AuditRun(n, len(todo) + skipped, skipped, failed, time.perf_counter() - start)


def load_records(out: str | Path) -> list[dict[str, Any]]:
    """Every record of a results directory, sorted by object then angle."""
    d = Path(out) / "records"
    if not d.is_dir():
        raise InputError(f"{out}: not a mesh audit results directory (no records/)")
    recs = [json.loads(p.read_text(encoding="utf-8")) for p in sorted(d.glob("*.json"))]
    return sorted(recs, key=lambda r: (r["key"], r["half_angle_deg"]))
