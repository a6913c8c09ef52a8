"""Throughput of the mesh pipeline: grasps sampled and analysed per second on one core.

One process, one thread of Python (numpy and Clarabel may use their own threads; the
figure is per process). Each stage is timed separately over the same grasps: sampling
(antipodal + uniform), contacts and sections, and the three analyses (planar, 3-D soft
oracles, hard) at each angle. For ``dualgrasp bench`` (its owner adds the call) and for
users: ``python -c "from dualgrasp.mesh.bench import mesh_throughput; print(mesh_throughput())"``.

Examples
--------
>>> r = mesh_throughput(("box",), grasps=10, half_angles=(20.0,))
>>> sorted(r) == ['angles', 'grasps', 'grasps_per_second', 'objects', 'ray_backend', 'seconds']
True
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

from dualgrasp.config import MESH_SAMPLING_MU

__all__ = ["mesh_throughput"]


def mesh_throughput(
    objects: Sequence[str] = ("box", "cylinder", "sphere"),
    *,
    grasps: int = 200,
    half_angles: Sequence[float] = (16.6992, 38.6598),
    seed: int = 0,
) -> dict[str, Any]:
    """Seconds per stage and grasps per second (sampled and analysed, all three analyses).

    Returns
    -------
    dict
        ``seconds`` per stage (``load``, ``sample``, ``geometry``, ``decide``, ``total``),
        ``grasps`` (grasps x angles analysed), ``grasps_per_second`` (``end_to_end``: grasps
        sampled, sectioned and decided at every angle per second; ``decide``: per angle).
    """
    from .analysis import decide, grasp_geometry
    from .jaw import ray_backend
    from .load import load_mesh
    from .sampling import mixed_grasps

    t = dict.fromkeys(("load", "sample", "geometry", "decide"), 0.0)
    n = 0
    backend = ""
    for obj in objects:
        s = time.perf_counter()
        mesh = load_mesh(obj)
        backend = ray_backend(mesh)
        t["load"] += time.perf_counter() - s
        s = time.perf_counter()
        g = mixed_grasps(mesh, grasps, cone=math.atan(MESH_SAMPLING_MU), seed=seed)
        t["sample"] += time.perf_counter() - s
        s = time.perf_counter()
        geom = grasp_geometry(mesh, g)
        t["geometry"] += time.perf_counter() - s
        s = time.perf_counter()
        for deg in half_angles:
            decide(geom, deg)
        t["decide"] += time.perf_counter() - s
        n += len(g)
    work = t["sample"] + t["geometry"] + t["decide"]
    t["total"] = work + t["load"]
    return {
        "objects": list(objects),
        "grasps": n,
        "angles": list(half_angles),
        "ray_backend": backend,
        "seconds": {k: round(v, 4) for k, v in t.items()},
        "grasps_per_second": {
            "end_to_end": n / work if work else math.inf,
            "sample": n / t["sample"] if t["sample"] else math.inf,
            "geometry": n / t["geometry"] if t["geometry"] else math.inf,
            "decide_per_angle": n * len(half_angles) / t["decide"] if t["decide"] else math.inf,
        },
    }
