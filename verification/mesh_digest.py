"""A digest of the mesh pipeline's answers on a fixed mesh set, to prove a change left them alone.

    python verification/mesh_digest.py --out verification/mesh-digest-before.json
    python verification/mesh_digest.py --compare verification/mesh-digest-before.json

The set: the three built-in meshes, the verify campaign's non-convex L prism and a torus (sections of
two contours), three overlapping boxes (the union's outline) and the first ``--objects`` of
pybullet's procedurally generated objects (unions of overlapping convex blobs; skipped when
``pybullet_data`` is not installed). On each, ``--grasps`` grasps from the audit's sampler
(seed 0) and, for every grasp: whether its section is usable and why not, and at two
friction coefficients (0.3, 0.8) every verdict column and the cause. Each is recorded as the
sha256 of its array, so two digests equal prove the same answers grasp by grasp; the planar
contacts and normals of every tenth grasp are compared to 1e-9 of the mesh's size (the
section's rounding may move them in the last bits, never by more).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np


def _digest(a: Any) -> str:
    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()


def mesh_set(objects: int) -> list[Any]:
    """The meshes of the digest (see the module docs)."""
    import importlib.util

    import trimesh

    from dualgrasp.mesh.load import from_trimesh, load_mesh
    from dualgrasp.verify.mesh_checks import l_prism

    out = [load_mesh(n) for n in ("box", "cylinder", "sphere")]
    out.append(l_prism())
    out.append(from_trimesh(trimesh.creation.torus(1.0, 0.35), name="torus"))
    lobes = trimesh.util.concatenate([
        trimesh.creation.box(bounds=[[-2, -0.5, -0.5], [-1, 0.5, 0.5]]),
        trimesh.creation.box(bounds=[[1, -0.5, -0.5], [2, 0.5, 0.5]]),
        trimesh.creation.box(bounds=[[-2, -0.5, 0.4], [2, 0.5, 0.8]]),
    ])  # fmt: skip
    out.append(from_trimesh(lobes, name="two-lobes"))
    if objects and importlib.util.find_spec("pybullet_data") is not None:
        from dualgrasp.mesh.objects import resolve_set

        out += [load_mesh(p) for p in resolve_set("pybullet:random_urdfs", limit=objects)]
    return out


def collect(objects: int, grasps: int) -> dict[str, Any]:
    from dualgrasp.config import MESH_SAMPLING_MU
    from dualgrasp.mesh.analysis import decide, grasp_geometry
    from dualgrasp.mesh.sampling import mixed_grasps

    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for mesh in mesh_set(objects):
        g = mixed_grasps(mesh, grasps, cone=math.atan(MESH_SAMPLING_MU), seed=0)
        geom = grasp_geometry(mesh, g)
        reasons = "\n".join("missed" if s is None else str(s.reason) for s in geom.sections)
        row: dict[str, Any] = {
            "mesh": mesh.name,
            "grasps": len(g),
            "usable": int(geom.usable.sum()),
            "usable_digest": _digest(geom.usable),
            "corner_digest": _digest(geom.corner),
            "reasons": hashlib.sha256(reasons.encode()).hexdigest(),
            # every 10th grasp's planar contacts and normals (the file stays small)
            "planar": np.nan_to_num(
                np.hstack([geom.q1, geom.m1, geom.q2, geom.m2])[::10], nan=1e300
            ).tolist(),
            "scale": mesh.scale,
            "angles": {},
        }
        for mu in (0.3, 0.8):
            d = decide(geom, math.degrees(math.atan(mu)))
            row["angles"][str(mu)] = {
                "verdicts": {k: _digest(v.astype(np.int8)) for k, v in sorted(d.verdicts.items())},
                "cause": _digest(d.cause.astype(np.int8)),
                "closure": {k: int((v == 1).sum()) for k, v in sorted(d.verdicts.items())},
                "unexplained": d.summary()["unexplained"],
            }
        rows.append(row)
    return {
        "objects": objects,
        "grasps": grasps,
        "meshes": rows,
        "seconds": time.perf_counter() - t0,
    }


def compare(now: dict[str, Any], then: dict[str, Any]) -> list[str]:
    """Every difference that matters (an empty list: the same answers)."""
    diffs: list[str] = []
    before = {r["mesh"]: r for r in then["meshes"]}
    missing = [r["mesh"] for r in now["meshes"] if r["mesh"] not in before]
    if missing or now["grasps"] != then["grasps"]:
        return [f"not in the earlier digest: {', '.join(missing) or 'its grasp count'}"]
    for a in now["meshes"]:  # a run with fewer pybullet objects compares those it has
        b = before[a["mesh"]]
        for key in ("grasps", "usable", "usable_digest", "corner_digest", "reasons", "angles"):
            if a[key] != b[key]:
                diffs.append(f"{a['mesh']}: {key} differs")
        gap = float(np.max(np.abs(np.asarray(a["planar"]) - np.asarray(b["planar"])), initial=0.0))
        if gap > 1e-9 * a["scale"]:
            diffs.append(f"{a['mesh']}: planar contacts or normals moved by {gap:.3g}")
    return diffs


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--objects", type=int, default=20, help="pybullet objects (default 20)")
    p.add_argument("--grasps", type=int, default=200, help="grasps per mesh (default 200)")
    p.add_argument("--out", type=Path)
    p.add_argument("--compare", type=Path)
    a = p.parse_args(argv)
    now = collect(a.objects, a.grasps)
    print(f"{len(now['meshes'])} meshes x {a.grasps} grasps in {now['seconds']:.1f} s")
    if a.out:
        a.out.write_text(json.dumps(now) + "\n")
    if a.compare:
        diffs = compare(now, json.loads(a.compare.read_text()))
        print(
            "\n".join(diffs) if diffs else "identical: every usable flag, reason, verdict and cause"
        )
        return 1 if diffs else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
