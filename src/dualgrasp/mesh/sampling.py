"""Seeded samplers of parallel-jaw grasps on a mesh.

- :func:`antipodal_grasps`, Dex-Net style: a surface point ``p`` (area-uniform), an axis
  ``v`` drawn uniformly (by solid angle) inside the friction cone of half-angle ``cone``
  about the inward normal at ``p``, and the opposite hit ``q`` where the line from ``p``
  along ``v`` leaves the body; the grasp is centred at ``(p + q) / 2``. Unlike Dex-Net the
  pair is *not* filtered by force closure afterwards (the analysis decides that; a filter
  would hide the disagreements this package measures).
- :func:`uniform_grasps`: a centre uniform in the bounding box, an axis uniform on the
  sphere; lines that miss the mesh are redrawn.

Both draw the closing plane's normal uniformly among the unit vectors perpendicular to the
axis, and are reproducible from ``seed`` alone.

Examples
--------
>>> from dualgrasp.mesh.load import load_mesh
>>> g = antipodal_grasps(load_mesh("sphere"), 5, cone=0.3, seed=1)
>>> len(g), bool(abs((g.axis * g.plane_normal).sum(1)).max() < 1e-12)
(5, True)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import check_positive_int
from dualgrasp.errors import InputError

from .jaw import JawGrasps, _first_hits, jaw_contacts
from .load import MeshObject

__all__ = ["antipodal_grasps", "uniform_grasps", "mixed_grasps", "perpendicular_unit"]

Array = NDArray[np.float64]

# Redraw rounds of the uniform sampler before it gives up (a mesh the bounding box barely
# overlaps, e.g. a thin ring, needs several).
_MAX_ROUNDS = 50


def perpendicular_unit(axis: Array, rng: np.random.Generator) -> Array:
    """Unit vectors perpendicular to each row of ``axis``, uniform in angle about it."""
    # A fixed helper not parallel to the axis gives a frame (e1, e2) of its normal plane.
    helper = np.where(np.abs(axis[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(axis, e1)
    phi = rng.uniform(0.0, 2.0 * math.pi, len(axis))[:, None]
    return np.cos(phi) * e1 + np.sin(phi) * e2


def _in_cone(normal: Array, cone: float, rng: np.random.Generator) -> Array:
    # Uniform by solid angle: cos(alpha) uniform in [cos(cone), 1].
    m = len(normal)
    cos_a = rng.uniform(math.cos(cone), 1.0, m)[:, None]
    sin_a = np.sqrt(np.maximum(0.0, 1.0 - cos_a**2))
    t = perpendicular_unit(normal, rng)
    v = cos_a * normal + sin_a * t
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def antipodal_grasps(mesh: MeshObject, n: int, *, cone: float, seed: int = 0) -> JawGrasps:
    """``n`` Dex-Net-style antipodal grasps (see the module docs).

    Parameters
    ----------
    mesh : MeshObject
    n : int
        Grasps wanted; surface points whose line never leaves the body (an open mesh) are
        redrawn.
    cone : float
        Half-angle (radians) of the sampling cone about the inward normal, in [0, pi/2).
    seed : int
    """
    import trimesh

    n = check_positive_int(n, "grasps")
    if not (0.0 <= cone < math.pi / 2):
        raise InputError(f"sampling cone half-angle must be in [0, 90) degrees, got {math.degrees(cone)!r}")  # fmt: skip
    rng = np.random.default_rng(seed)
    tm = mesh.mesh
    out: list[tuple[Array, Array]] = []
    have = 0
    for _ in range(_MAX_ROUNDS):
        k = max(8, 2 * (n - have))
        pts, face = trimesh.sample.sample_surface(tm, k, seed=int(rng.integers(2**31)))
        inward = -tm.face_normals[face]
        v = _in_cone(inward, cone, rng)
        # Start a hair inside so the ray does not hit p's own face again.
        start = pts + 1e-7 * mesh.scale * v
        f, q = _first_hits(tm, start, v, skip=1e-6 * mesh.scale)
        ok = f >= 0
        out.append((0.5 * (pts[ok] + q[ok]), v[ok]))
        have += int(ok.sum())
        if have >= n:
            break
    if have == 0:
        raise InputError(f"{mesh.name}: no antipodal grasp found (is the mesh open?)")
    c = np.concatenate([a for a, _ in out])[:n]
    v = np.concatenate([b for _, b in out])[:n]
    return JawGrasps(c, v, perpendicular_unit(v, rng))


def uniform_grasps(mesh: MeshObject, n: int, *, seed: int = 0) -> JawGrasps:
    """``n`` grasps with centres uniform in the bounding box and axes uniform on the sphere,
    each of whose axis line meets the mesh."""
    n = check_positive_int(n, "grasps")
    rng = np.random.default_rng(seed)
    lo, hi = mesh.mesh.bounds
    keep: list[JawGrasps] = []
    have = 0
    for _ in range(_MAX_ROUNDS):
        k = max(8, 2 * (n - have))
        c = rng.uniform(lo, hi, (k, 3))
        a = rng.normal(size=(k, 3))
        a /= np.linalg.norm(a, axis=1, keepdims=True)
        g = JawGrasps(c, a, perpendicular_unit(a, rng))
        ok = jaw_contacts(mesh, g).hit
        keep.append(g.take(np.flatnonzero(ok)))
        have += int(ok.sum())
        if have >= n:
            break
    if have == 0:
        raise InputError(f"{mesh.name}: no axis line met the mesh")
    return JawGrasps(
        np.concatenate([g.point for g in keep])[:n],
        np.concatenate([g.axis for g in keep])[:n],
        np.concatenate([g.plane_normal for g in keep])[:n],
    )


def mixed_grasps(mesh: MeshObject, n: int, *, cone: float, seed: int = 0) -> JawGrasps:
    """Half antipodal (rounded up), half uniform: the audit's default mix."""
    n = check_positive_int(n, "grasps")
    a = antipodal_grasps(mesh, (n + 1) // 2, cone=cone, seed=seed)
    if n // 2 == 0:
        return a
    u = uniform_grasps(mesh, n // 2, seed=seed + 1)
    return JawGrasps(
        np.concatenate([a.point, u.point]),
        np.concatenate([a.axis, u.axis]),
        np.concatenate([a.plane_normal, u.plane_normal]),
    )
