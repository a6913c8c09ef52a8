"""Throughput of the mesh pipeline: grasps sampled and analysed per second on one core.

One process, one thread of Python (numpy and Clarabel may use their own threads; the
figure is per process). Each stage is timed separately over the same grasps: sampling
(antipodal + uniform), contacts and sections, and the three analyses (planar, 3-D soft
oracles, hard) at each angle. For ``dualgrasp bench`` (its owner adds the call) and for
users: ``python -c "from dualgrasp.mesh.bench import mesh_throughput; print(mesh_throughput())"``.

Examples
--------
>>> r = mesh_throughput(("box",), grasps=10, half_angles=(20.0,))
>>> sorted(r)  # doctest: +NORMALIZE_WHITESPACE
['analysis_over_plain', 'angles', 'grasps', 'grasps_per_second', 'objects',
 'plain_agreement', 'ray_backend', 'seconds']
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import MESH_SAMPLING_MU

__all__ = ["mesh_throughput", "plain_slices"]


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

    t = dict.fromkeys(("load", "sample", "geometry", "decide", "plain"), 0.0)
    n = same = compared = 0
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
        planar = np.array([decide(geom, deg).verdicts["closed_form_2d"] for deg in half_angles])
        t["decide"] += time.perf_counter() - s
        s = time.perf_counter()
        plain = plain_slices(mesh, g, half_angles)
        t["plain"] += time.perf_counter() - s
        both = (plain >= 0) & (planar >= 0)
        same += int((plain == planar)[both].sum())
        compared += int(both.sum())
        n += len(g)
    work = t["sample"] + t["geometry"] + t["decide"]
    analysed = t["geometry"] + t["decide"]
    t["total"] = work + t["load"] + t["plain"]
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
            "plain": n / t["plain"] if t["plain"] else math.inf,
        },
        # The same grasps analysed (contacts, sections, every angle): the package's three
        # analyses against the plain slice pipeline's one.
        "analysis_over_plain": t["plain"] / analysed if analysed else math.inf,
        # The planar closed form's verdicts against the plain pipeline's, where both decide.
        "plain_agreement": {"compared": compared, "same": same},
    }


def plain_slices(mesh: Any, grasps: Any, half_angles: Sequence[float]) -> NDArray[np.int8]:
    """The plainest slice pipeline, the bench's baseline: trimesh's first ray hits for the
    contacts, trimesh's section of the closing plane per grasp, the in-plane normal of the
    section segment nearest each contact (turned to the hit face's side), and the squeeze
    test at each angle. Returns the verdicts (angles, M), 1 closure, 0 not, -1 no section.
    """
    tm = mesh.mesh
    reach = 2.0 * mesh.scale + np.linalg.norm(grasps.point - tm.bounds.mean(axis=0), axis=1)
    ends = []
    for sign in (-1.0, 1.0):
        origins = grasps.point + sign * reach[:, None] * grasps.axis
        loc, ray, tri = tm.ray.intersects_location(origins, -sign * grasps.axis, multiple_hits=False)  # fmt: skip
        p = np.full((len(grasps), 3), np.nan)
        f = np.full(len(grasps), -1)
        p[ray], f[ray] = loc, tri
        ends.append((p, f))
    out = np.full((len(half_angles), len(grasps)), -1, dtype=np.int8)
    for k in range(len(grasps)):
        (p1, f1), (p2, f2) = (ends[0][0][k], ends[0][1][k]), (ends[1][0][k], ends[1][1][k])
        if f1 < 0 or f2 < 0:
            continue
        sec = tm.section(plane_normal=grasps.plane_normal[k], plane_origin=grasps.point[k])
        if sec is None:
            continue
        seg = np.concatenate([np.stack([d[:-1], d[1:]], axis=1) for d in sec.discrete if len(d) > 1])  # fmt: skip
        normals = []
        for p, f in ((p1, f1), (p2, f2)):
            a, b = seg[:, 0], seg[:, 1]
            u = np.clip(np.einsum("ij,ij->i", p - a, b - a) / np.maximum(np.einsum("ij,ij->i", b - a, b - a), 1e-300), 0, 1)  # fmt: skip
            j = int(np.argmin(np.linalg.norm(a + u[:, None] * (b - a) - p, axis=1)))
            nrm = np.cross(grasps.plane_normal[k], b[j] - a[j])
            nrm /= np.linalg.norm(nrm)
            normals.append(nrm if nrm @ tm.face_normals[f] < 0 else -nrm)  # inward
        d = (p2 - p1) / np.linalg.norm(p2 - p1)
        worst = max(math.acos(min(1.0, float(d @ normals[0]))), math.acos(min(1.0, float(-d @ normals[1]))))  # fmt: skip
        for i, deg in enumerate(half_angles):
            out[i, k] = 1 if worst < math.radians(deg) else 0
    return out
