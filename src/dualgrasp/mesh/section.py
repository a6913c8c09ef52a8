"""The closing plane's section of a mesh as a planar dualgrasp shape, with the two contacts.

This is what a slice pipeline runs: cut the mesh by the jaws' closing plane (the walk of
:mod:`dualgrasp.mesh.walk`; trimesh's ``section`` for open meshes and planes through a
vertex), take the closed contour the two contacts lie on, and analyse it as a planar
object. The plane frame is ``e1 = axis``, ``e2 = plane_normal x axis`` with origin at the
grasp point, so the contacts sit on the x-axis of the plane (docs/method.md#meshes).

A section is *unusable* (reason given) when trimesh finds no closed contour, a contact lies
on no contour (``contact off the section``), the contacts lie on different contours
(``different components``), the contour is not a valid simple polygon (``invalid
contour``), or the contour's inward normal at a contact opposes the hit face's (``contour
faces away``: the jaw's ray slipped through a mesh edge past material the section keeps).

Examples
--------
>>> import numpy as np
>>> from dualgrasp.mesh.load import load_mesh
>>> from dualgrasp.mesh.jaw import JawGrasps, jaw_contacts
>>> box = load_mesh("box")
>>> g = JawGrasps.build([[0, 0, 0]], [[1, 0, 0]], [[0, 0, 1]])
>>> sec = closing_section(box, g, jaw_contacts(box, g), 0)
>>> sec.reason, round(sec.shape.perimeter, 9), sec.p1.tolist(), sec.n1.tolist()
(None, 6.0, [-1.0, 0.0], [1.0, 0.0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import MESH_ON_CONTOUR_RTOL
from dualgrasp.errors import ShapeError
from dualgrasp.geometry.shapes import Shape, polygon

from .jaw import JawContacts, JawGrasps
from .load import MeshObject
from .walk import EdgeTopology, edge_topology, section_loops

__all__ = [
    "ClosingSection",
    "closing_section",
    "plane_frame",
    "SECTION_REASONS",
]

Array = NDArray[np.float64]

#: Why a section is unusable, in the order they are tested.
SECTION_REASONS = (
    "no contour",
    "contact off the section",
    "different components",
    "invalid contour",
    "contour faces away",
)


@dataclass(frozen=True, eq=False)
class ClosingSection:
    """One grasp's closing-plane section and its contacts in the plane's frame.

    Attributes
    ----------
    reason : str or None
        None when usable, else one of :data:`SECTION_REASONS` (with detail in ``detail``).
    shape : Shape or None
        The contour both contacts lie on, as a dualgrasp polygon (CCW).
    s1, s2 : float
        Arc lengths of the contacts on ``shape`` (NaN when unusable).
    p1, n1, p2, n2 : ndarray (2,)
        Contact points on the contour and the contour's inward normals there.
    corner1, corner2 : bool
        A contact sits on a corner of the contour (its normal there is undefined).
    loops : list of ndarray
        The outer contours of the section (closed polylines; the union's outlines).
    frame : ndarray (3, 3)
        Rows e1, e2, plane normal; with ``origin`` it maps 3-D to the plane.
    origin : ndarray (3,)
    detail : str
    """

    reason: str | None
    shape: Shape | None
    s1: float
    s2: float
    p1: Array
    n1: Array
    p2: Array
    n2: Array
    corner1: bool
    corner2: bool
    loops: list[Array]
    frame: Array
    origin: Array
    detail: str = ""

    @property
    def usable(self) -> bool:
        return self.reason is None


def plane_frame(axis: Array, plane_normal: Array) -> Array:
    """Rows ``e1 = axis``, ``e2 = plane_normal x axis``, ``plane_normal`` (right-handed);
    of one grasp (``(3,)`` vectors, a ``(3, 3)`` frame) or of many (``(M, 3)``, ``(M, 3, 3)``)."""
    e2 = np.cross(plane_normal, axis)
    return np.stack([axis, e2 / np.linalg.norm(e2, axis=-1, keepdims=True), plane_normal], axis=-2)


def _loops(mesh: MeshObject, origin: Array, frame: Array, topo: EdgeTopology | None) -> tuple[list[Array] | None, bool]:  # fmt: skip
    """The section's outer contours, and whether they are its loops as traced (one loop,
    not passed through shapely: the caller repairs them if they are not a valid polygon)."""
    traced = section_loops(topo, origin, frame) if topo is not None else None
    if traced is not None:
        if len(traced) == 1 and len(traced[0]) >= 4:
            return traced, True
        return _outer_contours([lp for lp in traced if len(lp) >= 4]), False
    return _outer_contours(_trimesh_loops(mesh, origin, frame)), False


def _trimesh_loops(mesh: MeshObject, origin: Array, frame: Array) -> list[Array]:
    """trimesh's section in the plane's coordinates (open or non-manifold meshes, planes
    through a vertex)."""
    sec = mesh.mesh.section(plane_normal=frame[2], plane_origin=origin)
    if sec is None:
        return []
    T = np.eye(4)
    T[:3, :3] = frame
    T[:3, 3] = -frame @ origin
    planar, _ = sec.to_2D(to_2D=T)
    return [np.asarray(d, dtype=float) for d in planar.discrete if len(d) >= 4]


def _outer_contours(loops: list[Array]) -> list[Array] | None:
    """The outer boundaries of the union of the section's closed loops.

    A mesh may be several overlapping bodies (many published object sets are built that
    way): their sections overlap, and the contour a slice pipeline grasps is the outline of
    the union, which shapely computes (the exterior of each union polygon; holes dropped:
    the jaws approach from outside).
    """
    import shapely
    from shapely.errors import GEOSException

    # Each loop counter-clockwise from its least vertex, the loops in order of those: GEOS's
    # outline of a union whose parts touch at a point (a pinch, kept as a hole or as a
    # notch) depends on the order it is given, which is then the geometry's, not the file's.
    loops = sorted((_canonical(lp) for lp in loops), key=lambda lp: tuple(lp[0]))
    if not loops:
        return []
    # One call each for every loop (GEOS's rings, polygons and zero buffers, as one by one).
    idx = np.repeat(np.arange(len(loops)), [len(lp) for lp in loops])
    try:
        polys = shapely.buffer(shapely.polygons(shapely.linearrings(np.concatenate(loops), indices=idx)), 0)  # fmt: skip
    except GEOSException:  # a loop GEOS cannot make a ring of: no valid contour
        return None
    polys = list(polys[~shapely.is_empty(polys)])
    if not polys:
        return []
    try:
        union = shapely.unary_union(polys)
    except GEOSException:
        # Nearly coincident edges of overlapping bodies can defeat GEOS's noding; snapping
        # to a grid far below the mesh's rounding (1e-9 of the section's size) resolves it.
        size = max(float(np.ptp(np.vstack(loops), axis=0).max()), 1e-300)
        try:
            union = shapely.unary_union([shapely.set_precision(p, 1e-9 * size) for p in polys])
        except GEOSException:
            return None
    parts = getattr(union, "geoms", [union])
    return [
        np.asarray(p.exterior.coords, dtype=float) for p in parts if not p.is_empty and p.area > 0
    ]


def _canonical(loop: Array) -> Array:
    """A closed loop, counter-clockwise, starting at its lexicographically least vertex."""
    v = loop[:-1] if len(loop) > 1 and np.array_equal(loop[0], loop[-1]) else loop
    x, y = v[:, 0], v[:, 1]
    if x[:-1] @ y[1:] - x[1:] @ y[:-1] + x[-1] * y[0] - x[0] * y[-1] < 0:
        v = v[::-1]
    k = int(np.lexsort((v[:, 1], v[:, 0]))[0])
    return np.concatenate([v[k:], v[: k + 1]])


def _segment_projections(q: Array, a: Array, b: Array) -> tuple[Array, Array]:
    """Distances from q to the segments a[i] b[i], and the parameters of the nearest points."""
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", q - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * ab - q, axis=1), t


def _distance_to_loop(q: Array, loop: Array) -> tuple[float, int, float]:
    """Distance from q to a closed polyline, the nearest segment and its parameter."""
    d, t = _segment_projections(q, loop[:-1], loop[1:])
    k = int(np.argmin(d))
    return float(d[k]), k, float(t[k])


def _distance_to_loops(q: Array, loops: list[Array]) -> Array:
    """Distance from q to each closed polyline, all in one pass."""
    d, _ = _segment_projections(q, np.concatenate([lp[:-1] for lp in loops]), np.concatenate([lp[1:] for lp in loops]))  # fmt: skip
    return np.minimum.reduceat(d, np.cumsum([0] + [len(lp) - 1 for lp in loops[:-1]]))


def _clean(loop: Array, tol: float) -> Array:
    # Drop the closing vertex and vertices within tol of their predecessor (trimesh joins
    # segment ends that round differently).
    v = loop[:-1] if np.allclose(loop[0], loop[-1]) else loop
    step = np.hypot(*np.diff(v, axis=0).T)
    if not np.all(step > tol * (1.0 + 1e-9)):
        # Some vertex is within tol of the one before it (or nearly): the greedy pass. With
        # every step clearly longer it keeps every vertex, so it is skipped.
        keep = [0]
        for i in range(1, len(v)):
            if np.linalg.norm(v[i] - v[keep[-1]]) > tol:
                keep.append(i)
        v = v[keep]
    if len(v) > 1 and np.linalg.norm(v[-1] - v[0]) <= tol:
        v = v[:-1]
    # Drop the tips of zero-width spikes (edges doubling back), which the union of nearly
    # coincident surfaces leaves: the same predicate geometry.shapes refuses them by.
    scale2 = float(np.max(np.ptp(v, axis=0))) ** 2 if len(v) else 0.0
    while len(v) > 3:
        e_in = v - np.roll(v, 1, axis=0)
        e_out = np.roll(v, -1, axis=0) - v
        cross = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
        dot = np.einsum("ij,ij->i", e_in, e_out)
        back = (np.abs(cross) <= 1e-12 * scale2) & (dot < 0)
        if not back.any():
            break
        v = v[~back]
    return v


def _arc_length(shape: Shape, q: Array) -> float:
    v = shape.vertices
    assert v is not None
    loop = np.vstack([v, v[:1]])
    _, k, t = _distance_to_loop(q, loop)
    lengths = np.linalg.norm(np.diff(loop, axis=0), axis=1)
    raw = float(np.sum(lengths[:k]) + t * lengths[k])
    return float(np.mod(raw - shape.start, shape.perimeter))


def _unusable(reason: str, detail: str, loops: list[Array], frame: Array, origin: Array) -> ClosingSection:  # fmt: skip
    nan2 = np.full(2, np.nan)
    return ClosingSection(reason, None, np.nan, np.nan, nan2, nan2, nan2, nan2, False, False, loops, frame, origin, detail)  # fmt: skip


def closing_section(mesh: MeshObject, grasps: JawGrasps, contacts: JawContacts, k: int, *, topology: EdgeTopology | None = None) -> ClosingSection:  # fmt: skip
    """The closing-plane section of grasp ``k`` (see the module docs).

    ``topology`` is the mesh's :func:`edge_topology`, computed here when not given (pass it
    when sectioning many grasps of one mesh).
    """
    frame = plane_frame(grasps.axis[k], grasps.plane_normal[k])
    origin = grasps.point[k]
    loops, traced = _loops(mesh, origin, frame, edge_topology(mesh) if topology is None else topology)  # fmt: skip
    sec = _section_on(mesh, contacts, k, loops, frame, origin)
    if traced and not sec.usable:
        # A loop as traced that is no valid contour gets shapely's repair, as every section
        # of several loops does: the answer is then the one the union gives.
        sec = _section_on(mesh, contacts, k, _outer_contours(loops or []), frame, origin)
    return sec


def _section_on(mesh: MeshObject, contacts: JawContacts, k: int, loops: list[Array] | None, frame: Array, origin: Array) -> ClosingSection:  # fmt: skip
    """Grasp ``k``'s section, given its outer contours."""
    if loops is None:
        return _unusable("invalid contour", "GEOS could not form the union of the section's contours", [], frame, origin)  # fmt: skip
    if not loops:
        return _unusable("no contour", "the plane's section has no closed contour", loops, frame, origin)  # fmt: skip
    tol = MESH_ON_CONTOUR_RTOL * mesh.scale
    q = [(frame @ (p - origin))[:2] for p in (contacts.p1[k], contacts.p2[k])]
    which = []
    for j, qj in enumerate(q):
        dists = _distance_to_loops(qj, loops)
        i = int(np.argmin(dists))
        if dists[i] > tol:
            return _unusable("contact off the section", f"contact {j + 1} is {dists[i]:.3g} from every contour", loops, frame, origin)  # fmt: skip
        which.append(i)
    if which[0] != which[1]:
        return _unusable("different components", f"contours {which[0]} and {which[1]}", loops, frame, origin)  # fmt: skip
    try:
        shape = polygon(_clean(loops[which[0]], tol), name=f"{mesh.name} section")
    except ShapeError as exc:
        return _unusable("invalid contour", str(exc), loops, frame, origin)
    s = [_arc_length(shape, qj) for qj in q]
    pts, nrm, _ = shape.evaluate(np.array(s))
    # The contour's inward normal must face the same way as the hit face's (projected): a
    # contour whose material lies on the jaw's side of the contact is not the surface the
    # jaw touched (the ray slipped through a mesh edge into a sliver the section keeps).
    for j, n3 in enumerate((contacts.n1[k], contacts.n2[k])):
        if float(nrm[j] @ (frame @ n3)[:2]) <= 0.0:
            return _unusable("contour faces away", f"contact {j + 1}: the contour's normal opposes the hit face's", loops, frame, origin)  # fmt: skip
    corner = shape.is_corner(np.array(s), tol)
    return ClosingSection(
        None, shape, s[0], s[1], pts[0], nrm[0], pts[1], nrm[1], bool(corner[0]), bool(corner[1]),
        loops, frame, origin,
    )  # fmt: skip
