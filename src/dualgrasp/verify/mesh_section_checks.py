"""Closing-plane sections beyond one convex loop, against geometry by hand (docs/method.md#verify-meshes).

*Several bodies.* Two legs and a slab laid across them (:data:`BOXES`), one mesh of three
overlapping closed bodies, the case the union of a plane's loops is for. By hand, a plane
cuts each box in a convex polygon (the convex hull of its crossings of the box's twelve
edges); the legs never meet, so the section's components follow from which legs the slab's
polygon overlaps, and a component's area is the sum of its boxes' areas less the areas of the
overlaps with the slab (the overlaps of convex polygons, clipped here: no shapely, which the
pipeline uses). On seeded antipodal grasps:

- a section is usable exactly when both contacts lie on one component by hand, and
  ``different components`` otherwise;
- a usable section's area is its component's by hand (to 1e-9 relative);
- no two consecutive vertices of a usable section are closer than the pipeline's own
  tolerance on the contour (its cleaning, ``MESH_ON_CONTOUR_RTOL``, names the contract);
- every plane frame is orthonormal to 1e-14 and right-handed, with the grasp's axis and
  plane normal as its first and last rows, also for plane normals tilted from the axis's
  perpendicular by just under ``MESH_PERP_TOL``.

Grasps whose plane passes within 1e-9 of a box's vertex, or whose overlaps are within
1e-9 of empty, are left out (the hand rule has a tie there).

*A loop that crosses itself.* The prism over the bow tie (0, 0), (4, 0), (0, 2), (2, 2),
whose sides cross at (4/3, 4/3): the walk traces one loop there, which is no simple polygon,
so the walk must not certify it, and a grasp across the large lobe has that lobe, the
triangle of area 8/3, for its section; nor may it certify any of 12 random self-crossing
quadrilaterals' prisms.

*The walk's certificate.* Contacts within 1e-10 of the box's size from a corner of the
section are corners (``GraspGeometry.corner``) and not certified; sections of the box and
the sphere away from corners are one plain loop each, and the walk certifies at least 95% of
them (a certificate that refuses what it should take costs no answer, only the fast path).
*The loops' order.* A plane's loops come from the file (trimesh's tracing, or the walk's,
follows the faces' order), and GEOS's outline of loops that touch at a point depends on the
order it is given them; so the union is taken of each loop counter-clockwise from its least
vertex, the loops in order of those, and its outline must be the same array, bit for bit,
whatever each loop's first vertex, direction and place in the list: three unit squares
pinched at two corners (ties in both coordinates) and, on 50 seeded shufflings, their union
(three parts, area 3 by hand).

Examples
--------
>>> sq = np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]])
>>> round(_area(_clip(sq, sq + 1)), 12)
1.0
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import MESH_CERT_GAP_RTOL, MESH_ON_CONTOUR_RTOL, VERIFY_MESH_SECTION_TIE
from dualgrasp.mesh.analysis import grasp_geometry
from dualgrasp.mesh.jaw import JawGrasps
from dualgrasp.mesh.load import MeshObject, from_trimesh, load_mesh
from dualgrasp.mesh.sampling import antipodal_grasps
from dualgrasp.mesh.section import _outer_contours, plane_frame
from dualgrasp.mesh.walk import _plain_loop, edge_topology, section_loops

from .mesh_checks import prism

__all__ = ["BOWTIE", "BOXES", "PINCHED", "bowtie_prism", "check_mesh_sections", "union_mesh"]

Array = NDArray[np.float64]
GROUP = "mesh-geometry"
#: (lower corner, upper corner) of the legs and of the slab across them.
BOXES: tuple[tuple[tuple[float, float, float], tuple[float, float, float]], ...] = (
    ((-2.0, -0.5, -0.5), (-1.0, 0.5, 0.5)),
    ((1.0, -0.5, -0.5), (2.0, 0.5, 0.5)),
    ((-2.0, -0.5, 0.4), (2.0, 0.5, 0.8)),
)
_SLAB = 2
_TIE = VERIFY_MESH_SECTION_TIE
#: The bow tie (its sides 1-2 and 3-0 cross at (4/3, 4/3)): lobes of area 8/3 and 2/3.
BOWTIE = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 2.0], [2.0, 2.0]])


def union_mesh() -> MeshObject:
    """The three boxes as one mesh (three closed bodies, overlapping)."""
    import trimesh

    parts = [trimesh.creation.box(bounds=[lo, hi]) for lo, hi in BOXES]
    return from_trimesh(trimesh.util.concatenate(parts), name="legs-and-slab")


def bowtie_prism(quad: Array = BOWTIE) -> MeshObject:
    """The prism of height 1 over a quadrilateral whose sides 1-2 and 3-0 cross (default
    :data:`BOWTIE`): :func:`dualgrasp.verify.mesh_checks.prism`, closed and self-crossing."""
    return prism(quad, "bowtie-prism")


def _area(poly: Array) -> float:
    if len(poly) < 3:
        return 0.0
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def _ccw(poly: Array) -> Array:
    x, y = poly[:, 0], poly[:, 1]
    return poly if float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) >= 0 else poly[::-1]  # fmt: skip


def _clip(subject: Array, clipper: Array) -> Array:
    """The overlap of two convex polygons (Sutherland-Hodgman)."""
    out = _ccw(subject)
    c = _ccw(clipper)
    for a, b in zip(c, np.roll(c, -1, axis=0), strict=True):
        if len(out) == 0:
            break
        e = b - a
        side = e[0] * (out[:, 1] - a[1]) - e[1] * (out[:, 0] - a[0])  # >= 0: inside
        nxt = []
        for i in range(len(out)):
            p, q, sp, sq = out[i], out[(i + 1) % len(out)], side[i], side[(i + 1) % len(out)]
            if sp >= 0:
                nxt.append(p)
            if (sp >= 0) != (sq >= 0):
                nxt.append(p + sp / (sp - sq) * (q - p))
        out = np.array(nxt).reshape(-1, 2)
    return out


def _box_section(lo: Array, hi: Array, origin: Array, frame: Array) -> tuple[Array, float]:
    """The box's section by the plane (in the frame's coordinates) and the nearest distance
    of a box vertex to the plane."""
    from scipy.spatial import ConvexHull

    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])  # fmt: skip
    h = (corners - origin) @ frame[2]
    pts = []
    for i in range(8):
        for j in range(i + 1, 8):
            if np.count_nonzero(corners[i] != corners[j]) == 1 and h[i] * h[j] < 0:
                pts.append(corners[i] + h[i] / (h[i] - h[j]) * (corners[j] - corners[i]))
    near = float(np.min(np.abs(h)))
    if len(pts) < 3:
        return np.zeros((0, 2)), near
    xy = (np.array(pts) - origin) @ frame[:2].T
    return xy[ConvexHull(xy).vertices], near


def _on(poly: Array, q: Array, tol: float) -> bool:
    """q within tol of the convex polygon (inside or on its boundary)."""
    if len(poly) < 3:
        return False
    c = _ccw(poly)
    e = np.roll(c, -1, axis=0) - c
    side = (e[:, 0] * (q[1] - c[:, 1]) - e[:, 1] * (q[0] - c[:, 0])) / np.hypot(e[:, 0], e[:, 1])
    return bool(np.all(side >= -tol))


def _hand(origin: Array, frame: Array, q: list[Array], tol: float) -> tuple[bool, float] | None:
    """(contacts on one component, that component's area) by hand; None at a tie."""
    polys, near = [], []
    for lo, hi in BOXES:
        p, d = _box_section(np.array(lo), np.array(hi), origin, frame)
        polys.append(p)
        near.append(d)
    if min(near) < _TIE:
        return None
    overlap = [_area(_clip(polys[leg], polys[_SLAB])) if len(polys[leg]) and len(polys[_SLAB]) else 0.0 for leg in (0, 1)]  # fmt: skip
    if any(0.0 < a < _TIE for a in overlap):
        return None
    joined = [a > 0 for a in overlap]

    def component(box: int) -> frozenset[int]:
        if box == _SLAB:
            return frozenset([_SLAB] + [leg for leg in (0, 1) if joined[leg]])
        return component(_SLAB) if joined[box] else frozenset([box])

    homes = []
    for qj in q:
        where = [b for b in range(3) if _on(polys[b], qj, tol)]
        if not where:
            return None
        homes.append(component(where[0]))
    if homes[0] != homes[1]:
        return False, 0.0
    comp = homes[0]
    area = sum(_area(polys[b]) for b in comp) - sum(overlap[leg] for leg in (0, 1) if leg in comp and _SLAB in comp)  # fmt: skip
    return True, area


def _frames(tally: Any, rng: np.random.Generator) -> None:
    count = 200
    axis = rng.normal(size=(count, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    z = np.cross(axis, rng.normal(size=(count, 3)))
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    # tilt half of them towards the axis by a cosine of 0.9e-6 (inside MESH_PERP_TOL = 1e-6)
    tilt = np.where(np.arange(count) % 2 == 0, 0.9e-6, 0.0)
    z = z + tilt[:, None] * axis
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    g = JawGrasps.build(np.zeros((count, 3)), axis, z)
    F = plane_frame(g.axis, g.plane_normal)
    gram = np.einsum("mij,mkj->mik", F[:, :2], F[:, :2])
    err = float(np.abs(gram - np.eye(2)).max())
    handed = float(np.abs(np.cross(F[:, 2], F[:, 0]) - F[:, 1]).max())
    rows = float(max(np.abs(F[:, 0] - g.axis).max(), np.abs(F[:, 2] - g.plane_normal).max()))
    tally.check("mesh:frames", GROUP, err <= 1e-14 and rows == 0.0 and handed <= 1e-6, f"in-plane rows orthonormal to {err:.2g}, e2 = z x e1 to {handed:.2g}, rows 1 and 3 off the grasp's by {rows:.2g}")  # fmt: skip


def _bowtie(tally: Any) -> None:
    mesh = bowtie_prism()
    # across the large lobe (the triangle (0, 0), (4, 0), (4/3, 4/3)) at y = 0.3 and 0.6
    g = JawGrasps.build([[2.0, 0.3, 0.5], [2.0, 0.6, 0.5]], [[1.0, 0, 0], [1.0, 0, 0]], [[0, 0, 1.0], [0, 0, -1.0]])  # fmt: skip
    try:
        geom = grasp_geometry(mesh, g)
        secs = [geom.sections[k] for k in range(len(g))]
    except Exception as exc:  # a crash is what this check is for
        tally.check("mesh:self-crossing-loop", GROUP, False, f"{type(exc).__name__}: {exc}")
        return
    areas = [None if s is None or s.shape is None else s.shape.area for s in secs]
    ok = not geom.certified.any() and all(a is not None and abs(a - 8 / 3) <= 1e-9 for a in areas)
    tally.check("mesh:self-crossing-loop", GROUP, ok, f"certified {geom.certified.tolist()} (never), sections' areas {areas} (8/3 by hand)")  # fmt: skip


def _crossing(a: Array, b: Array, c: Array, d: Array) -> bool:
    def side(p: Array, q: Array, r: Array) -> float:
        return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    return side(a, b, c) * side(a, b, d) < 0 and side(c, d, a) * side(c, d, b) < 0


def _random_bowties(tally: Any, rng: np.random.Generator, count: int = 12) -> None:
    """Random self-crossing quadrilaterals (sides 1-2 and 3-0 cross, both lobes at least a
    fiftieth of the extent squared): the walk certifies none of their sections."""
    certified, tried, made = 0, 0, 0
    while made < count and tried < 50 * count:
        tried += 1
        q = rng.uniform(-1.0, 1.0, (4, 2)) * rng.uniform(0.5, 20.0) + rng.uniform(-5, 5, 2)
        ext = float(np.ptp(q, axis=0).max())
        if not _crossing(q[1], q[2], q[3], q[0]):
            continue
        # the crossing point and the two lobes (q0, q1, X) and (q2, q3, X)
        d1, d2 = q[2] - q[1], q[0] - q[3]
        t = ((q[3][0] - q[1][0]) * d2[1] - (q[3][1] - q[1][1]) * d2[0]) / (
            d1[0] * d2[1] - d1[1] * d2[0]
        )
        x = q[1] + t * d1
        lobes = [_area(np.array([q[0], q[1], x])), _area(np.array([q[2], q[3], x]))]
        # both lobes of some size, and of different sizes: equal lobes would make a body of
        # zero signed volume, which loading refuses
        if min(lobes) < 0.02 * ext * ext or abs(lobes[0] - lobes[1]) < 0.02 * ext * ext:
            continue
        made += 1
        big = 0 if lobes[0] >= lobes[1] else 1
        tri = np.array([q[0], q[1], x]) if big == 0 else np.array([q[2], q[3], x])
        centre = tri.mean(axis=0)
        axis = (tri[1] - tri[0]) / np.linalg.norm(tri[1] - tri[0])
        g = JawGrasps.build([[centre[0], centre[1], 0.5]], [[axis[0], axis[1], 0.0]], [[0.0, 0.0, 1.0]])  # fmt: skip
        geom = grasp_geometry(bowtie_prism(q), g)
        certified += int(geom.certified[0])
    ok = made == count and certified == 0
    tally.check("mesh:self-crossing-random", GROUP, ok, f"{made} random self-crossing prisms, {certified} sections certified (none may be)")  # fmt: skip


def _corners_and_coverage(tally: Any, rng: np.random.Generator) -> None:
    box = load_mesh("box")  # faces at x = +-1, y = +-0.5, z = +-0.3
    eps = 1e-10 * box.scale
    P, A, Z = [], [], []
    for s1 in (-1.0, 1.0):
        for s2 in (-1.0, 1.0):
            P += [[s2 * 0.3, s1 * (0.5 - eps), 0.0], [s2 * 0.3, s1 * (0.5 - eps), 0.0], [s2 * 0.3, 0.0, s1 * (0.3 - eps)], [0.1, s2 * 0.2, s1 * (0.3 - eps)]]  # fmt: skip
            A += [[1.0, 0, 0], [-1.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0]]
            Z += [[0, 0, 1.0], [0, 0, -1.0], [0, 1.0, 0], [1.0, 0, 0]]
    geom = grasp_geometry(box, JawGrasps.build(P, A, Z))
    ok = bool(geom.contacts.hit.all() and geom.corner.all() and not geom.certified.any())
    tally.check("mesh:section-corners", GROUP, ok, f"{len(P)} grasps {eps:.1g} from a corner of the box's section: hit {int(geom.contacts.hit.sum())}, corners {int(geom.corner.sum())}, certified {int(geom.certified.sum())} (none)")  # fmt: skip
    for name in ("box", "sphere"):
        mesh = load_mesh(name)
        g = antipodal_grasps(mesh, 100, cone=0.5, seed=int(rng.integers(2**31)))
        geom = grasp_geometry(mesh, g)
        clear = geom.contacts.hit & ~geom.corner
        share = float(geom.certified[clear].mean()) if clear.any() else 0.0
        tally.check(f"mesh:certified-coverage:{name}", GROUP, share >= 0.95, f"the walk certified {share:.0%} of {int(clear.sum())} sections clear of corners (at least 95%)")  # fmt: skip


def _plain_loops(tally: Any, rng: np.random.Generator, count: int = 200) -> None:
    """The walk's plain-loop test (`_plain_loop`, the certificate's core) on loops given in
    the plane's coordinates, as the walk hands them over: ``count`` random self-crossing
    quadrilaterals (sides 1-2 and 3-0 cross, by :func:`_crossing`), each side cut into 1
    to 4 segments, anywhere within 50 of the origin and 0.5 to 20 across, are never plain;
    ``count`` random star-shaped polygons (5 to 12 vertices at angles at least 0.2 rad
    and at most pi - 0.2 apart, radii 0.5 to 1 of the size) are, with the shoelace area.
    Translating a loop must not change the answer, which the prisms' grasps (loops near
    the origin) cannot show."""
    crossed = made = 0
    while made < count:
        q = rng.uniform(-1.0, 1.0, (4, 2)) * rng.uniform(0.5, 20.0) + rng.uniform(-50, 50, 2)
        if not _crossing(q[1], q[2], q[3], q[0]):
            continue
        made += 1
        cuts = rng.integers(1, 5, 4)
        xy = np.vstack([q[i] + np.outer(np.arange(cuts[i]) / cuts[i], q[(i + 1) % 4] - q[i]) for i in range(4)])  # fmt: skip
        ext = float(np.ptp(xy, axis=0).max())
        crossed += bool(np.isfinite(_plain_loop(xy, len(xy), 1e-9 * ext, 10**6)))
    wrong_area = plain = 0
    for _ in range(count):
        k = int(rng.integers(5, 13))
        while True:
            a = np.sort(rng.uniform(0.0, 2 * np.pi, k))
            gaps = np.diff(np.append(a, a[0] + 2 * np.pi))
            # every gap under pi - 0.2 too: a gap past pi leaves the centre outside, and the
            # closing edge can cross the others (seed 3 drew one: 5 vertices in 1.2 rad)
            if gaps.min() >= 0.2 and gaps.max() <= np.pi - 0.2:
                break
        size = rng.uniform(0.5, 20.0)
        xy = (size * rng.uniform(0.5, 1.0, k))[:, None] * np.column_stack([np.cos(a), np.sin(a)]) + rng.uniform(-50, 50, 2)  # fmt: skip
        got = _plain_loop(xy, k, 1e-9 * size, 10**6)
        plain += bool(np.isfinite(got))
        want = _area(xy)
        wrong_area += not abs(got - want) <= 1e-9 * abs(want)
    ok = crossed == 0 and plain == count and wrong_area == 0
    tally.check("mesh:plain-loop", GROUP, ok, f"{count} self-crossing loops, {crossed} taken for plain (none may be); {plain} of {count} star-shaped loops plain, {wrong_area} areas off the shoelace")  # fmt: skip


def _certificate(tally: Any) -> None:
    """The walk's certificate against its definition (docs/method.md#meshes), on prisms whose
    section at z = 0.5 is a square of side 4 changed in one place, cut by one grasp along x
    at y = 0.5 (clear of every segment's end):

    - the square: certified;
    - a step shorter than the contact tolerance (``MESH_ON_CONTOUR_RTOL`` times the size)
      in its right side: not certified; a step of 6 tolerances: certified (the prism's side
      of that step is two triangles, so the section has two segments of half its length);
    - a spike on its top side whose tip turns back within a sine of 1e-6 (width 1e-7, sine
      about 2.5e-8): not certified; a spike of width 1e-4 (sine about 2.5e-5): certified;
    - grasps through two vertices of a diamond's and a hexagon's section: never certified;
      3 tolerances off a diamond's vertices, at sizes 1 and 1/16: certified (the end test
      is in lengths, not in the segment's parameter).
    """
    g = JawGrasps.build([[2.0, 0.5, 0.5]], [[1.0, 0, 0]], [[0, 0, 1.0]])
    tol = MESH_ON_CONTOUR_RTOL * prism(np.array([(2.0, 0), (4, 0), (4, 4), (0, 4), (0, 0)]), "square").scale  # fmt: skip

    def step(d: float) -> list[tuple[float, float]]:
        return [(2, 0), (4, 0), (4, 2), (4, 2 + d), (4, 4), (0, 4), (0, 0)]

    def spike(w: float) -> list[tuple[float, float]]:
        return [(2, 0), (4, 0), (4, 4), (2 + w / 2, 4), (2, 6), (2 - w / 2, 4), (0, 4), (0, 0)]

    cases = (("square", [(2, 0), (4, 0), (4, 4), (0, 4), (0, 0)], True), ("step-0.5tol", step(0.5 * tol), False), ("step-6tol", step(6 * tol), True), ("spike-1e-7", spike(1e-7), False), ("spike-1e-4", spike(1e-4), True))  # fmt: skip
    got: list[tuple[str, bool | str, bool]] = []
    for name, poly, want in cases:
        try:
            geom = grasp_geometry(prism(np.array(poly, float), name), g)
            got.append((name, bool(geom.certified[0]), want))
        except Exception as exc:  # a crash is what this check is for
            got.append((name, f"{type(exc).__name__}: {exc}", want))
    # Grasps through two vertices of the section (a diamond's, a hexagon's), along +x and
    # -x with both plane normals, so each contact is at the start of its segment in some and
    # at the end in others: a contact at a segment's end is never certified (the edge, and
    # so the normal, is in doubt there).
    four = JawGrasps.build([[2.0, 2.0, 0.5]] * 4, [[1.0, 0, 0], [-1.0, 0, 0]] * 2, [[0, 0, 1.0]] * 2 + [[0, 0, -1.0]] * 2)  # fmt: skip
    for name, poly in (("diamond", [(2, 0), (4, 2), (2, 4), (0, 2)]), ("diamond, other start", [(0, 2), (2, 0), (4, 2), (2, 4)]), ("hexagon", [(1, 0), (3, 0), (4, 2), (3, 4), (1, 4), (0, 2)])):  # fmt: skip
        geom = grasp_geometry(prism(np.array(poly, float), name), four)
        got.append((f"{name} at its vertices", bool(geom.certified.any()), False))
        # the sections refused there name their contact as every message does: 1 or 2
        for sec in (geom.sections[k] for k in range(4)):
            if sec is not None and "contact" in sec.detail and not re.match(r"contact [12]\b", sec.detail):  # fmt: skip
                got.append(
                    (
                        f"{name}: {sec.reason}",
                        f"names {sec.detail.split(':')[0]!r} (contact 1 or 2)",
                        True,
                    )
                )
    # The end test in units of the tolerance, whatever the segment's length: the diamond and
    # the diamond scaled by 1/16 (sides 2.8 and 0.18), grasped through its left and right
    # vertices and 3 tolerances above them (the contacts 3 tolerances along the edge from
    # the vertex, one end or the other): never certified at the vertices, certified off them
    for k in (1.0, 1.0 / 16.0):
        small = prism(np.array([(2, 0), (4, 2), (2, 4), (0, 2)], float) * k, f"diamond x {k:g}")
        tol_k = MESH_ON_CONTOUR_RTOL * small.scale
        for off, want in ((0.0, False), (3.0, True)):
            y = 2.0 * k + off * tol_k
            jaw = JawGrasps.build([[2.0 * k, y, 0.5]] * 4, [[1.0, 0, 0], [-1.0, 0, 0]] * 2, [[0, 0, 1.0]] * 2 + [[0, 0, -1.0]] * 2)  # fmt: skip
            cert = grasp_geometry(small, jaw).certified
            got.append((f"diamond x {k:g}, {off:g} tolerances from its vertices", bool(cert.all()) if want else bool(cert.any()), want))  # fmt: skip
    wrong = [x for x in got if x[1] != x[2]]
    tally.check("mesh:certificate-definition", GROUP, not wrong, ", ".join(f"{n} {'certified' if c is True else c if c is not False else 'not certified'}" for n, c, _ in got) + ("" if not wrong else f"; expected the opposite for {', '.join(w[0] for w in wrong)}"))  # fmt: skip


#: Three unit squares, the second and third touching the first at its corners (1, 1), (1, 0).
PINCHED = tuple(
    np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]) + shift
    for shift in ((0.0, 0.0), (1.0, 1.0), (1.0, -1.0))
)


def _loop_order(tally: Any, rng: np.random.Generator, shuffles: int = 50) -> None:
    def closed(v: Array) -> Array:
        return np.vstack([v, v[:1]])

    ref = _outer_contours([closed(v) for v in PINCHED]) or []
    area = sum(abs(_area(np.asarray(r[:-1]))) for r in ref)
    moved = 0
    for _ in range(shuffles):
        loops = []
        for v in PINCHED:
            v = np.roll(v, -int(rng.integers(len(v))), axis=0)
            loops.append(closed(v[::-1] if rng.random() < 0.5 else v))
        out = _outer_contours([loops[i] for i in rng.permutation(len(loops))]) or []
        moved += len(out) != len(ref) or not all(
            np.array_equal(a, b) for a, b in zip(out, ref, strict=False)
        )
    ok = len(ref) == 3 and abs(area - 3.0) <= 1e-12 and moved == 0
    tally.check("mesh:section-loop-order", GROUP, ok, f"{len(ref)} parts of area {area:.12g} (3 and 3 by hand); {moved} of {shuffles} shufflings of the loops' starts, directions and order changed the outline (none may)")  # fmt: skip


def _pinched_loops(tally: Any) -> None:
    """Segments that are not neighbours keep ``MESH_CERT_GAP_RTOL`` (1e-9) of the section's
    size apart (docs/method.md#meshes), measured between the segments, not only from one's
    ends: a notch whose tip comes within half that gap of the *interior* of the opposite
    edge (the pentagon (0, 0), (4, 0), (4, 2), (2, g), (0, 2)), as given and mirrored, each
    of its five starts, is never plain; at three gaps it is, with the shoelace area. Which
    segment the walk's sweep reads first depends on the start, so only all ten together
    meet the tip from both sides."""
    got: dict[float, list[bool]] = {}
    for f in (0.5, 3.0):
        g = f * MESH_CERT_GAP_RTOL * 4.0
        for mirror in (False, True):
            for rot in range(5):
                P = np.array([(0, 0), (4, 0), (4, 2), (2, g), (0, 2)], float)
                if mirror:
                    P = P[::-1] * [-1.0, 1.0]  # mirrored, still counter-clockwise
                P = np.ascontiguousarray(np.roll(P, rot, axis=0))
                a = _plain_loop(P, len(P), 1e-9 * 4.0, 10**6)
                got.setdefault(f, []).append(bool(np.isfinite(a)) and abs(a - _area(P)) <= 1e-12 * abs(_area(P)))  # fmt: skip
    ok = not any(got[0.5]) and all(got[3.0])
    tally.check("mesh:plain-loop-pinch", GROUP, ok, f"a notch's tip half a gap from the opposite edge's interior, 10 starts and mirrors: {sum(got[0.5])} taken for plain (none may be); three gaps away: {sum(got[3.0])} of 10 plain with the shoelace area")  # fmt: skip


def _walk_face_order(tally: Any, planes: int = 40) -> None:
    """The walk's sections do not depend on where each face's vertex list starts: a box, a
    12-sided cylinder and an icosphere, each also with every face's vertices rotated by one
    and by two places (the same surface, the same orientation), cut by planes exactly
    through a vertex (half of them through a second one too), where a vertex's side of the
    plane is a tie. The walk reads a vertex's side from the vertex, so the three give the
    same loops as polygons (or all three leave the plane to trimesh, None). Its own
    generator (seed 11), so that the campaign's stream stays as it was."""
    import trimesh  # the mesh extra, as in prism()

    rng = np.random.default_rng(11)

    def shape_of(loops: list[Array] | None) -> Any:
        if loops is None:
            return None
        return sorted((round(abs(_area(lp[:-1])), 9), len(lp) - 1, tuple(round(float(x), 9) for x in lp[:-1].min(axis=0))) for lp in loops)  # fmt: skip

    differ = traced = total = 0
    first = ""
    for name, tm in (("box", trimesh.creation.box()), ("cylinder", trimesh.creation.cylinder(1.0, 2.0, sections=12)), ("icosphere", trimesh.creation.icosphere(subdivisions=1))):  # fmt: skip
        V, F = np.asarray(tm.vertices), np.asarray(tm.faces)
        topos = [edge_topology(from_trimesh(trimesh.Trimesh(V, np.roll(F, r, axis=1), process=False), name=name)) for r in range(3)]  # fmt: skip
        for k in range(planes):
            v = V[rng.integers(len(V))]
            nrm = np.cross(V[rng.integers(len(V))] - v, rng.normal(size=3)) if k % 2 else rng.normal(size=3)  # fmt: skip
            if np.linalg.norm(nrm) < 1e-9:
                continue
            nrm = nrm / np.linalg.norm(nrm)
            axis = np.cross(nrm, [1.0, 0.0, 0.0] if abs(nrm[0]) < 0.9 else [0.0, 1.0, 0.0])
            frame = plane_frame(axis / np.linalg.norm(axis), nrm)
            got = [shape_of(section_loops(t, v, frame)) if t is not None else "no topology" for t in topos]  # fmt: skip
            total += 1
            traced += got[0] is not None
            if got[1] != got[0] or got[2] != got[0]:
                differ += 1
                first = first or f"{name}, plane {k}: {got}"
    tally.check("mesh:walk-face-order", GROUP, differ == 0 and traced > 0, f"{total} planes through a vertex of a box, a cylinder and an icosphere, faces as given and rotated by 1 and 2: {traced} traced, {differ} differing" + (f"; first {first}" if first else ""))  # fmt: skip


def check_mesh_sections(tally: Any, rng: np.random.Generator, *, count: int = 60) -> None:
    """Every check of the module docs on ``count`` antipodal grasps of :func:`union_mesh`."""
    _frames(tally, rng)
    _bowtie(tally)
    _random_bowties(tally, rng)
    _plain_loops(tally, rng)
    _walk_face_order(tally)
    _pinched_loops(tally)
    _corners_and_coverage(tally, rng)
    _certificate(tally)
    mesh = union_mesh()
    a = antipodal_grasps(mesh, count, cone=0.5, seed=int(rng.integers(2**31)))
    # and two designed, so that both kinds occur whatever the seed: along x through both
    # legs below the slab, in the plane z = 0.1 (two legs apart: different components) and
    # in the plane y = 0.1 (the slab joins them: one component)
    g = JawGrasps.build(
        np.vstack([a.point, [[0.0, 0.0, 0.1], [0.0, 0.1, 0.0]]]),
        np.vstack([a.axis, [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]]),
        np.vstack([a.plane_normal, [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]]]),
    )  # fmt: skip
    geom = grasp_geometry(mesh, g)
    tol = MESH_ON_CONTOUR_RTOL * mesh.scale
    c = geom.contacts
    wrong_use, wrong_area, close, compared, split = [], [], [], 0, 0
    for k in np.flatnonzero(c.hit):
        sec = geom.sections[int(k)]
        if sec is None:  # the jaws touch: never, but the type allows it
            continue
        frame, origin = plane_frame(g.axis[k], g.plane_normal[k]), g.point[k]
        q = [(frame @ (p - origin))[:2] for p in (c.p1[k], c.p2[k])]
        hand = _hand(origin, frame, q, 10 * tol)
        if hand is None:
            continue
        compared += 1
        one, area = hand
        split += not one
        if sec.usable != one or (not one and sec.reason != "different components"):
            wrong_use.append(f"grasp {k}: {sec.reason or 'usable'}, by hand {'one component' if one else 'two'}")  # fmt: skip
            continue
        if one and sec.shape is not None:
            if abs(sec.shape.area - area) > 1e-9 * max(area, 1.0):
                wrong_area.append(f"grasp {k}: area {sec.shape.area:.12g}, by hand {area:.12g}")
            v = np.asarray(sec.shape.vertices, dtype=float)
            step = np.hypot(*(np.roll(v, -1, axis=0) - v).T)
            if step.min() <= tol:
                close.append(f"grasp {k}: two vertices {step.min():.3g} apart")
    ok = compared >= len(g) // 2 and split > 0 and compared > split
    tally.check("mesh:union-coverage", GROUP, ok, f"{compared} of {len(g)} grasps compared ({split} across two components)")  # fmt: skip
    tally.check("mesh:union-components", GROUP, not wrong_use, "; ".join(wrong_use[:3]) or f"{compared} sections as the boxes say")  # fmt: skip
    tally.check("mesh:union-area", GROUP, not wrong_area, "; ".join(wrong_area[:3]) or "every usable section's area is its boxes'")  # fmt: skip
    tally.check("mesh:union-vertices", GROUP, not close, "; ".join(close[:3]) or "no two consecutive vertices within the contour tolerance")  # fmt: skip
    _loop_order(tally, rng)  # last: the draws above stay those of earlier runs
