"""Parallel-jaw grasps on a mesh and the contacts where the jaws first touch it.

A jaw grasp is a closing axis (a point ``c`` and a unit direction ``a``) and the unit normal
``z`` of its closing plane (``z . a = 0``; the plane through ``c`` spanned by ``a`` and
``z x a``). Jaw 1 comes from ``-a`` infinity along the axis, jaw 2 from ``+a`` infinity; each
stops at the first surface point the axis line meets from its side (docs/method.md#meshes).
Contacts are found by ray casting (trimesh; its embree backend when installed) and carry
the inward normal of the hit face, or, as an option, the interpolated vertex normal.

Examples
--------
>>> import numpy as np
>>> from dualgrasp.mesh.load import load_mesh
>>> g = JawGrasps.build([[0, 0, 0]], [[1, 0, 0]], [[0, 0, 1]])
>>> c = jaw_contacts(load_mesh("box"), g)
>>> c.p1.tolist(), c.n1.tolist(), c.p2.tolist(), c.n2.tolist()
([[-1.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]], [[-1.0, 0.0, 0.0]])
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import MESH_PERP_TOL
from dualgrasp.errors import InputError

from .load import MeshObject

__all__ = ["JawGrasps", "JawContacts", "jaw_contacts", "NORMAL_MODES", "ray_backend"]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: How a contact's normal is taken: the hit face's, or the vertex normals interpolated
#: barycentrically at the hit point.
NORMAL_MODES = ("face", "vertex")


def _unit_rows(name: str, v: ArrayLike) -> Array:
    a = np.asarray(v, dtype=float)
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != 3:
        raise InputError(f"{name} must be 3-D vectors, shape (M, 3); got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{name} has non-finite numbers")
    n = np.linalg.norm(a, axis=1)
    if np.any(n == 0):
        raise InputError(f"{name} has a zero vector (row {int(np.argmax(n == 0))})")
    return a / n[:, None]


@dataclass(frozen=True, eq=False)
class JawGrasps:
    """M parallel-jaw grasps: ``point`` (M, 3), unit ``axis`` (M, 3), unit ``plane_normal`` (M, 3)."""

    point: Array
    axis: Array
    plane_normal: Array

    def __len__(self) -> int:
        return len(self.point)

    @classmethod
    def build(cls, point: ArrayLike, axis: ArrayLike, plane_normal: ArrayLike) -> JawGrasps:
        """Validated grasps: axes and plane normals normalised and checked perpendicular."""
        p = np.asarray(point, dtype=float)
        p = p[None, :] if p.ndim == 1 else p
        if p.ndim != 2 or p.shape[1] != 3 or not np.all(np.isfinite(p)):
            raise InputError("grasp points must be finite 3-D points, shape (M, 3)")
        a = _unit_rows("axis", axis)
        z = _unit_rows("plane_normal", plane_normal)
        if not (len(p) == len(a) == len(z)):
            raise InputError(f"grasp arrays differ in length: {len(p)}, {len(a)}, {len(z)}")
        dot = np.abs(np.sum(a * z, axis=1))
        if np.any(dot > MESH_PERP_TOL):
            k = int(np.argmax(dot))
            raise InputError(
                f"grasp {k}: the closing-plane normal is not perpendicular to the axis "
                f"(cosine {dot[k]:.3g})"
            )
        return cls(p, a, z)

    def take(self, idx: ArrayLike) -> JawGrasps:
        """The grasps at ``idx``."""
        i = np.asarray(idx)
        return JawGrasps(self.point[i], self.axis[i], self.plane_normal[i])

    def to_dict(self) -> dict[str, Any]:
        """The grasp-file layout (``{"grasps": [{"point", "axis", "plane_normal"}, ...]}``)."""
        return {
            "grasps": [
                {"point": p.tolist(), "axis": a.tolist(), "plane_normal": z.tolist()}
                for p, a, z in zip(self.point, self.axis, self.plane_normal, strict=True)
            ]
        }


@dataclass(frozen=True, eq=False)
class JawContacts:
    """Where the jaws touch, arrays over M grasps (NaN rows where ``hit`` is False).

    Attributes
    ----------
    p1, n1, p2, n2 : (M, 3)
        Contact points and inward unit normals of jaw 1 (from ``-axis``) and jaw 2.
    face1, face2 : int (M,)
        Hit faces (-1 on a miss).
    hit : bool (M,)
        The axis line meets the mesh.
    normals : str
        ``"face"`` or ``"vertex"``.
    """

    p1: Array
    n1: Array
    p2: Array
    n2: Array
    face1: NDArray[np.intp]
    face2: NDArray[np.intp]
    hit: NDArray[np.bool_]
    normals: str = "face"

    def __len__(self) -> int:
        return len(self.hit)


def ray_backend(mesh: MeshObject) -> str:
    """The ray engine trimesh uses for this mesh: ``embree`` or ``triangle`` (rtree)."""
    name = type(mesh.mesh.ray).__module__
    return "embree" if "embree" in name else "triangle"


def _first_hits(tm: Any, origins: Array, dirs: Array, *, skip: float = 0.0) -> tuple[NDArray[np.intp], Array]:  # fmt: skip
    """The nearest hit face and point of each ray farther than ``skip`` along it (-1 / NaN
    on a miss).

    ``skip`` is for rays that start on the surface: Embree's single-precision traversal
    reports the face a ray starts a hair inside of at distance about 0, which trimesh's
    double-precision engine never returns; hits that near are not the far side sought.
    """
    m = len(origins)
    face = np.full(m, -1, dtype=np.intp)
    loc = np.full((m, 3), np.nan)
    if m == 0:
        return face, loc
    tri, ray, pts = tm.ray.intersects_id(origins, dirs, multiple_hits=True, return_locations=True)
    if len(ray) == 0:
        return face, loc
    dist = np.einsum("ij,ij->i", pts - origins[ray], dirs[ray])
    if skip > 0.0:
        far = dist > skip
        tri, ray, pts, dist = tri[far], ray[far], pts[far], dist[far]
    order = np.lexsort((dist, ray))
    ray, tri, pts = ray[order], tri[order], pts[order]
    first = np.ones(len(ray), dtype=bool)
    first[1:] = ray[1:] != ray[:-1]
    face[ray[first]] = tri[first]
    loc[ray[first]] = pts[first]
    return face, loc


def _normals_at(tm: Any, face: NDArray[np.intp], pts: Array, mode: str) -> Array:
    n = np.full((len(face), 3), np.nan)
    ok = face >= 0
    if mode == "face":
        n[ok] = tm.face_normals[face[ok]]
        return n
    import trimesh

    tri = tm.triangles[face[ok]]
    bary = trimesh.triangles.points_to_barycentric(tri, pts[ok])
    vn = tm.vertex_normals[tm.faces[face[ok]]]
    v = np.einsum("ij,ijk->ik", bary, vn)
    n[ok] = v / np.linalg.norm(v, axis=1, keepdims=True)
    return n


def jaw_contacts(mesh: MeshObject, grasps: JawGrasps, *, normals: str = "face") -> JawContacts:
    """Cast the two jaws along each grasp's axis; the first surface hit from each side.

    Parameters
    ----------
    mesh : MeshObject
    grasps : JawGrasps
    normals : {"face", "vertex"}
        The hit face's normal or the interpolated vertex normal.

    Returns
    -------
    JawContacts
        Inward normals: the outward one negated (faces are wound outward on loading).
    """
    if normals not in NORMAL_MODES:
        raise InputError(f"normals must be one of {', '.join(NORMAL_MODES)}; got {normals!r}")
    tm = mesh.mesh
    # Start each jaw outside the bounding sphere of the mesh and the grasp point.
    reach = 2.0 * mesh.scale + np.linalg.norm(grasps.point - tm.bounds.mean(axis=0), axis=1)
    o1 = grasps.point - reach[:, None] * grasps.axis
    o2 = grasps.point + reach[:, None] * grasps.axis
    f1, p1 = _first_hits(tm, o1, grasps.axis)
    f2, p2 = _first_hits(tm, o2, -grasps.axis)
    # "+ 0.0" turns the negated zeros into 0.0 so printed normals read as users expect.
    n1 = -_normals_at(tm, f1, p1, normals) + 0.0
    n2 = -_normals_at(tm, f2, p2, normals) + 0.0
    hit = (f1 >= 0) & (f2 >= 0)
    for arr in (p1, n1, p2, n2):
        arr[~hit] = np.nan
    return JawContacts(p1, n1, p2, n2, np.where(hit, f1, -1), np.where(hit, f2, -1), hit, normals)
