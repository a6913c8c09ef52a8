"""The compiled walk across a mesh's faces: plane sections as loops, and the sections that
need no polygon library.

A plane cuts a closed triangle mesh (every edge shared by two faces) along closed loops.
Each crossed face holds one segment of a loop, between the two edges of the face the plane
crosses; the next segment lies in the face across the edge the segment leaves by. Walking
the faces that way from every crossed face not yet seen gives every loop, in the plane's
coordinates, in one pass over the faces (docs/method.md#meshes):

- :func:`section_loops`: the loops of one plane (what trimesh's ``section`` gives, without
  its merging of nearby points, which joins loops of different bodies that touch);
- :func:`certified_sections`: for many grasps at once, the section of each whose plane cuts
  the mesh in one loop that is plainly a valid contour (no step shorter than the contact
  tolerance, no segment within 1e-9 of the size of another, no near reversal, area well
  above zero, the contacts on it away from its vertices), with the planar contacts and the
  contour's inward normals there. Every other grasp (several loops, a doubtful loop, a
  plane through a vertex) is left to :func:`dualgrasp.mesh.section.closing_section`, which
  gives the same answer on the grasps certified here.

Examples
--------
>>> import numpy as np
>>> from dualgrasp.mesh.load import load_mesh
>>> from dualgrasp.mesh.section import plane_frame
>>> box = load_mesh("box")
>>> loops = section_loops(edge_topology(box), np.zeros(3), plane_frame(np.array([1.0, 0, 0]), np.array([0, 0, 1.0])))  # fmt: skip
>>> x, y = loops[0][:-1].T  # the 2 x 1 rectangle, through the 8 side triangles
>>> len(loops), len(x), round(float(0.5 * abs(x @ np.roll(y, -1) - np.roll(x, -1) @ y)), 12)
(1, 8, 2.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from dualgrasp._jit import kernel
from dualgrasp.config import MAX_CROSSING_PAIRS, MESH_ON_CONTOUR_RTOL
from dualgrasp.config import MESH_CERT_AREA_RTOL as _AREA_RTOL
from dualgrasp.config import MESH_CERT_GAP_RTOL as _GAP_RTOL
from dualgrasp.config import MESH_CERT_REVERSAL_SIN as _REVERSAL_SIN
from dualgrasp.config import MESH_CERT_TOL_MARGIN as _TOL_MARGIN

from .jaw import JawContacts, JawGrasps
from .load import MeshObject

__all__ = ["EdgeTopology", "edge_topology", "section_loops", "certified_sections"]

Array = NDArray[np.float64]

#: How the walk of a plane ended: every loop traced, a vertex on the plane (trimesh's rules
#: decide that case), an edge with one face (an open or non-manifold mesh).
_TRACED, _ON_VERTEX, _OPEN = 0, 1, 2


@dataclass(frozen=True, eq=False)
class EdgeTopology:
    """Across which edge each face meets which: ``nbr[f, e]`` is the face on the other side
    of face ``f``'s edge ``e`` (from vertex ``e`` to vertex ``e + 1``), ``nbr_e[f, e]`` that
    edge's index in the neighbour. Only for meshes whose every edge has exactly two faces."""

    vertices: Array
    faces: NDArray[np.intp]
    nbr: NDArray[np.intp]
    nbr_e: NDArray[np.intp]


def edge_topology(mesh: MeshObject) -> EdgeTopology | None:
    """The face adjacency the walk follows, or None when an edge does not have exactly two
    faces (an open or non-manifold mesh: its sections are left to trimesh)."""
    F = np.asarray(mesh.mesh.faces, dtype=np.intp)
    V = np.ascontiguousarray(mesh.mesh.vertices, dtype=float)
    a, b = F.reshape(-1), np.roll(F, -1, axis=1).reshape(-1)
    key = np.minimum(a, b).astype(np.int64) * len(V) + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    k = key[order]
    if len(k) % 2 or not (np.all(k[0::2] == k[1::2]) and np.all(k[1:-1:2] != k[2::2])):
        return None
    slot = np.empty(len(k), dtype=np.intp)
    slot[order[0::2]], slot[order[1::2]] = order[1::2], order[0::2]
    return EdgeTopology(V, F, (slot // 3).reshape(F.shape), (slot % 3).reshape(F.shape))


@kernel
def _crossing_xy(V, d, u, w, origin, e1, e2, out, at):
    # The plane meets edge (u, w) at one point, computed from its lower vertex index so
    # that the two faces of the edge agree on it to the bit.
    a, b = min(u, w), max(u, w)
    t = d[a] / (d[a] - d[b])
    for r in range(2):
        axis = e1 if r == 0 else e2
        acc = 0.0
        for j in range(3):
            acc += (V[a, j] + t * (V[b, j] - V[a, j]) - origin[j]) * axis[j]
        out[at, r] = acc


@kernel
def _trace(V, F, nbr, nbr_e, origin, frame, d, seen, xy, seg_face, start):
    # Every loop of the plane: xy[start[i]:start[i+1]] is loop i, seg_face[j] the face of
    # the segment from point j to the next. Returns (loops, points, status); ``seen`` is
    # all False again on return.
    nf, nv = F.shape[0], V.shape[0]
    for v in range(nv):
        d[v] = (V[v, 0] - origin[0]) * frame[2, 0] + (V[v, 1] - origin[1]) * frame[2, 1] + (V[v, 2] - origin[2]) * frame[2, 2]  # fmt: skip
    loops, pts, status = 0, 0, _TRACED
    for f0 in range(nf):
        if status != _TRACED:
            break
        d0, d1, d2 = d[F[f0, 0]], d[F[f0, 1]], d[F[f0, 2]]
        if seen[f0] or min(d0, min(d1, d2)) > 0.0 or max(d0, max(d1, d2)) < 0.0:
            continue
        if d0 == 0.0 or d1 == 0.0 or d2 == 0.0:
            status = _ON_VERTEX
            break
        entry = 0
        for e in range(3):
            if (d[F[f0, e]] < 0.0) != (d[F[f0, (e + 1) % 3]] < 0.0):
                entry = e
                break
        start[loops] = pts
        f = f0
        while True:
            seen[f] = True
            seg_face[pts] = f
            _crossing_xy(V, d, F[f, entry], F[f, (entry + 1) % 3], origin, frame[0], frame[1], xy, pts)  # fmt: skip
            pts += 1
            leave = 0
            for e in range(3):
                if e != entry and (d[F[f, e]] < 0.0) != (d[F[f, (e + 1) % 3]] < 0.0):
                    leave = e
            g = nbr[f, leave]
            if g == f0:
                break
            if g < 0 or seen[g]:
                status = _OPEN
                break
            entry = nbr_e[f, leave]
            f = g
        loops += 1
    start[loops] = pts
    for j in range(pts):
        seen[seg_face[j]] = False
    return loops, pts, status


@kernel
def _loops_kernel(V, F, nbr, nbr_e, origin, frame, xy, start, info):
    nf = F.shape[0]
    d = np.empty(V.shape[0])
    seen = np.zeros(nf, dtype=np.bool_)
    seg_face = np.empty(nf, dtype=np.intp)
    loops, pts, status = _trace(V, F, nbr, nbr_e, origin, frame, d, seen, xy, seg_face, start)
    info[0], info[1] = loops, status


def section_loops(topo: EdgeTopology, origin: Array, frame: Array) -> list[Array] | None:
    """The closed loops in which the plane (``frame[2]`` through ``origin``) cuts the mesh,
    in the plane's coordinates (``frame[0]``, ``frame[1]``), each closed (last point =
    first); None when the plane passes through a vertex or a loop does not close (trimesh's
    section decides then).
    """
    nf = len(topo.faces)
    xy = np.empty((nf, 2))
    start = np.empty(nf + 1, dtype=np.intp)
    info = np.zeros(2, dtype=np.intp)
    _loops_kernel(topo.vertices, topo.faces, topo.nbr, topo.nbr_e, np.ascontiguousarray(origin, dtype=float), np.ascontiguousarray(frame, dtype=float), xy, start, info)  # fmt: skip
    if info[1] != _TRACED:
        return None
    return [np.vstack([xy[start[i] : start[i + 1]], xy[start[i] : start[i] + 1]]) for i in range(info[0])]  # fmt: skip


@kernel
def _gap(ax, ay, bx, by, cx, cy, dx, dy):
    # Distance between segments ab and cd (0 when they cross).
    o1 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    o2 = (bx - ax) * (dy - ay) - (by - ay) * (dx - ax)
    o3 = (dx - cx) * (ay - cy) - (dy - cy) * (ax - cx)
    o4 = (dx - cx) * (by - cy) - (dy - cy) * (bx - cx)
    if ((o1 > 0.0) != (o2 > 0.0)) and ((o3 > 0.0) != (o4 > 0.0)):
        return 0.0
    best = math.inf
    for r in range(4):
        if r == 0:
            px, py, ux, uy, vx, vy = ax, ay, cx, cy, dx, dy
        elif r == 1:
            px, py, ux, uy, vx, vy = bx, by, cx, cy, dx, dy
        elif r == 2:
            px, py, ux, uy, vx, vy = cx, cy, ax, ay, bx, by
        else:
            px, py, ux, uy, vx, vy = dx, dy, ax, ay, bx, by
        ex, ey = vx - ux, vy - uy
        L2 = ex * ex + ey * ey
        t = 0.0 if L2 == 0.0 else max(0.0, min(1.0, ((px - ux) * ex + (py - uy) * ey) / L2))
        best = min(best, np.hypot(ux + t * ex - px, uy + t * ey - py))
    return best


@kernel
def _plain_loop(xy, n, tol, max_pairs):
    # The signed area of the loop xy[:n] if it is plainly a valid contour (see the module
    # docs), else NaN.
    lo_x, hi_x, lo_y, hi_y, big = xy[0, 0], xy[0, 0], xy[0, 1], xy[0, 1], 0.0
    area = 0.0
    for i in range(n):
        x, y = xy[i, 0], xy[i, 1]
        nx, ny = xy[(i + 1) % n, 0], xy[(i + 1) % n, 1]
        lo_x, hi_x, lo_y, hi_y = min(lo_x, x), max(hi_x, x), min(lo_y, y), max(hi_y, y)
        big = max(big, max(abs(x), abs(y)))
        area += x * ny - nx * y
        if np.hypot(nx - x, ny - y) <= tol * (1.0 + _TOL_MARGIN):
            return math.nan
    area *= 0.5
    ext = max(hi_x - lo_x, hi_y - lo_y)
    if not (abs(area) > _AREA_RTOL * ext * ext):
        return math.nan
    for i in range(n):
        px, py = xy[(i - 1) % n, 0], xy[(i - 1) % n, 1]
        x, y = xy[i, 0], xy[i, 1]
        nx, ny = xy[(i + 1) % n, 0], xy[(i + 1) % n, 1]
        ix, iy, ox, oy = x - px, y - py, nx - x, ny - y
        if ix * ox + iy * oy < 0.0 and abs(ix * oy - iy * ox) <= _REVERSAL_SIN * np.hypot(ix, iy) * np.hypot(ox, oy):  # fmt: skip
            return math.nan
    # Segments that are not neighbours keep apart: a sweep along x of their boxes.
    gap = _GAP_RTOL * max(ext, big)
    xmin = np.empty(n)
    for i in range(n):
        xmin[i] = min(xy[i, 0], xy[(i + 1) % n, 0])
    order = np.argsort(xmin)
    pairs = 0
    for p in range(n):
        i = order[p]
        ax, ay, bx, by = xy[i, 0], xy[i, 1], xy[(i + 1) % n, 0], xy[(i + 1) % n, 1]
        for q in range(p + 1, n):
            j = order[q]
            if xmin[j] > max(ax, bx) + gap:
                break
            if j == (i + 1) % n or i == (j + 1) % n:
                continue
            cx, cy, dx, dy = xy[j, 0], xy[j, 1], xy[(j + 1) % n, 0], xy[(j + 1) % n, 1]
            if min(cy, dy) > max(ay, by) + gap or min(ay, by) > max(cy, dy) + gap:
                continue
            pairs += 1
            if pairs > max_pairs or _gap(ax, ay, bx, by, cx, cy, dx, dy) <= gap:
                return math.nan
    return area


@kernel
def _certified_kernel(V, F, nbr, nbr_e, origins, frames, faces, q, n3, tol, max_pairs, ok, pm):
    nf = F.shape[0]
    d = np.empty(V.shape[0])
    seen = np.zeros(nf, dtype=np.bool_)
    xy = np.empty((nf, 2))
    seg_face = np.empty(nf, dtype=np.intp)
    start = np.empty(nf + 1, dtype=np.intp)
    for k in range(origins.shape[0]):
        ok[k] = False
        if faces[k, 0] < 0:
            continue
        loops, n, status = _trace(V, F, nbr, nbr_e, origins[k], frames[k], d, seen, xy, seg_face, start)  # fmt: skip
        if status != _TRACED or loops != 1 or n < 3:
            continue
        area = _plain_loop(xy, n, tol, max_pairs)
        if not (area == area):
            continue
        good = True
        for c in range(2):
            i = -1
            for j in range(n):
                if seg_face[j] == faces[k, c]:
                    i = j
            if i < 0:
                good = False
                break
            # The edge counter-clockwise (the polygon's order), its inward (left) normal.
            a, b = (i, (i + 1) % n) if area > 0.0 else ((i + 1) % n, i)
            ex, ey = xy[b, 0] - xy[a, 0], xy[b, 1] - xy[a, 1]
            L = np.hypot(ex, ey)
            t = ((q[k, c, 0] - xy[a, 0]) * ex + (q[k, c, 1] - xy[a, 1]) * ey) / (L * L)
            t = max(0.0, min(1.0, t))
            px, py = xy[a, 0] + t * ex, xy[a, 1] + t * ey
            mx, my = -ey / L, ex / L
            # Away from both ends (a corner, or the nearest edge in doubt), on the edge,
            # and the contour's normal on the hit face's side.
            far = tol * (1.0 + _TOL_MARGIN)
            if t * L <= far or (1.0 - t) * L <= far or np.hypot(px - q[k, c, 0], py - q[k, c, 1]) > tol * (1.0 - _TOL_MARGIN) or mx * n3[k, c, 0] + my * n3[k, c, 1] <= 0.0:  # fmt: skip
                good = False
                break
            pm[k, c, 0], pm[k, c, 1], pm[k, c, 2], pm[k, c, 3] = px, py, mx, my
        ok[k] = good


def certified_sections(mesh: MeshObject, topo: EdgeTopology, grasps: JawGrasps, contacts: JawContacts, frames: Array) -> tuple[NDArray[np.bool_], Array]:  # fmt: skip
    """The grasps whose section is one plain loop, and their planar contacts and normals.

    Parameters
    ----------
    mesh : MeshObject
    topo : EdgeTopology
    grasps : JawGrasps
    contacts : JawContacts
        Where the jaws touch (grasps they miss are not certified).
    frames : (M, 3, 3)
        The planes' frames (:func:`dualgrasp.mesh.section.plane_frame`), origins at the
        grasp points.

    Returns
    -------
    ok : bool (M,)
        Certified (see the module docs); the others are for ``closing_section``.
    pm : (M, 2, 4)
        For each contact: the point on the contour and the contour's inward unit normal.
    """
    m = len(grasps)
    ok = np.zeros(m, dtype=bool)
    pm = np.full((m, 2, 4), np.nan)
    if m:
        c = contacts
        # The contacts and the hit faces' normals in the plane's coordinates.
        q = np.einsum("mij,mcj->mci", frames[:, :2, :], np.stack([c.p1 - grasps.point, c.p2 - grasps.point], axis=1))  # fmt: skip
        n3 = np.einsum("mij,mcj->mci", frames[:, :2, :], np.stack([c.n1, c.n2], axis=1))
        faces = np.where(c.hit[:, None], np.stack([c.face1, c.face2], axis=1), -1)
        tol = MESH_ON_CONTOUR_RTOL * mesh.scale
        _certified_kernel(topo.vertices, topo.faces, topo.nbr, topo.nbr_e, np.ascontiguousarray(grasps.point, dtype=float), np.ascontiguousarray(frames, dtype=float), np.ascontiguousarray(faces, dtype=np.intp), np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(n3, dtype=float), tol, MAX_CROSSING_PAIRS, ok, pm)  # fmt: skip
    return ok, pm
