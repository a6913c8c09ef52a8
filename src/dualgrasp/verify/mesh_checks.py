"""The mesh pipeline against geometry computed here by hand (docs/method.md#verify-meshes).

Three objects: the built-in box (2 x 1 x 0.6, faces at x = ±1, y = ±0.5, z = ±0.3), the
built-in icosphere, and a non-convex L-shaped prism made here (the L of
:data:`L_POLYGON` extruded over z in [0, 1]). On seeded grasps of each:

- **ray casting**: each jaw's contact is the first hit of its ray found by brute force over
  every triangle (Moller-Trumbore, written here), and its normal is the hit triangle's own
  (the cross product of its edges), pointing into the body (``n1 . axis > 0``);
- **sections**: the box cut by each grasp's closing plane is a convex polygon whose
  perimeter is that of the 2-D convex hull of the plane's crossings of the twelve edges;
  the L prism cut at mid-height is the L itself; on both, the contact normals in the plane
  are the hit faces' normals projected into it;
- **analyses**: the planar verdicts (``dual``, ``closed_form_2d``) are the squeeze test on
  those in-plane normals (the chord is the closing axis), the 3-D soft oracles
  (``socp_3d``, ``lp_3d``) the independent LP of :mod:`dualgrasp.verify.grasp_checks` on
  the two 3-D contacts, and the hard-contact column is 0 wherever the jaws touch.

Grasps within ``EDGE_TOL`` of a mesh edge or a polygon corner (the normal there is a
choice) and verdicts within ``TIE_RAD`` of their cone's edge are left out.

Examples
--------
>>> hit, t = first_hit(np.eye(3), np.array([[0, 1, 2]]), np.array([[0.2, 0.2, -1.0]]), np.array([[0, 0, 1.0]]))
>>> hit.tolist(), t.round(6).tolist()
([0], [1.6])
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import DEFAULT_BAND, VERIFY_MESH_EDGE_TOL
from dualgrasp.errors import DualGraspError
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.mesh.analysis import decide, grasp_geometry
from dualgrasp.mesh.causes import MESH_CAUSES
from dualgrasp.mesh.jaw import JawGrasps, jaw_contacts
from dualgrasp.mesh.load import MeshObject, from_trimesh, load_mesh

from .grasp_checks import independent_verdicts, independent_wrenches
from .tally import check_refusal

__all__ = ["L_POLYGON", "l_prism", "prism", "first_hit", "check_mesh_pipeline"]

Array = NDArray[np.float64]

#: The L of the non-convex prism (counter-clockwise).
L_POLYGON = np.array([[0, 0], [2, 0], [2, 0.8], [0.8, 0.8], [0.8, 2], [0, 2]], dtype=float)
#: Hits closer than this to a triangle's edge (barycentric) or a corner are left out (config).
EDGE_TOL = VERIFY_MESH_EDGE_TOL
#: Verdicts within the band of their cone's edge (radians) are left out: the pipeline's
#: own boundary cause takes them.
TIE_RAD = DEFAULT_BAND
GROUP = "mesh-geometry"
#: The analyses' verdict columns the checks compare: planar (against the hand squeeze test)
#: and 3-D (against the independent LP).
PLANAR_COLUMNS = ("dual", "closed_form_2d")
SOLID_COLUMNS = ("socp_3d", "lp_3d", "closed_form_3d")
BOX_HALF = np.array([1.0, 0.5, 0.3])


def prism(polygon: Array, name: str) -> MeshObject:
    """The prism of height 1 over ``polygon`` (counter-clockwise, star-shaped about its first
    vertex), triangulated here: a fan from that vertex on both caps, two triangles per side."""
    import trimesh

    k = len(polygon)
    V = np.vstack([np.column_stack([polygon, np.zeros(k)]), np.column_stack([polygon, np.ones(k)])])  # fmt: skip
    faces = [[0, i + 1, i] for i in range(1, k - 1)] + [[k, k + i, k + i + 1] for i in range(1, k - 1)]  # fmt: skip
    for i in range(k):
        j = (i + 1) % k
        faces += [[i, j, k + j], [i, k + j, k + i]]
    return from_trimesh(trimesh.Trimesh(V, np.array(faces), process=False), name=name)


def l_prism() -> MeshObject:
    """The L prism (height 1) as a dualgrasp mesh (:func:`prism` of :data:`L_POLYGON`)."""
    return prism(L_POLYGON, "l-prism")


def first_hit(V: Array, F: NDArray[np.intp], origins: Array, dirs: Array) -> tuple[NDArray[np.intp], Array]:  # fmt: skip
    """Brute-force first hit (face, distance) of each ray over every triangle; -1 / inf on a
    miss, and -2 where the first hit is within EDGE_TOL of a triangle's edge."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    e1, e2 = b - a, c - a
    face = np.full(len(origins), -1, dtype=np.intp)
    dist = np.full(len(origins), np.inf)
    for r, (o, d) in enumerate(zip(origins, dirs, strict=True)):
        h = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, h)
        ok = np.abs(det) > 1e-14
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        s = o - a
        u = inv * np.einsum("ij,ij->i", s, h)
        q = np.cross(s, e1)
        v = inv * (q @ d)
        t = inv * np.einsum("ij,ij->i", e2, q)
        inside = ok & (u >= -EDGE_TOL) & (v >= -EDGE_TOL) & (u + v <= 1 + EDGE_TOL) & (t > 0)
        if not inside.any():
            continue
        k = int(np.argmin(np.where(inside, t, np.inf)))
        near_edge = min(u[k], v[k], 1 - u[k] - v[k]) < EDGE_TOL
        face[r], dist[r] = (-2 if near_edge else k), t[k]
    return face, dist


def _unit(v: Array) -> Array:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _grasps(obj: str, mesh: MeshObject, rng: np.random.Generator, count: int) -> JawGrasps:
    if obj == "l-prism":  # in the mid-height plane: the section is the L itself
        pts = np.column_stack([rng.uniform(0.05, 1.95, (count, 2)), np.full(count, 0.5)])
        phi = rng.uniform(0, 2 * math.pi, count)
        axis = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(count)])
        z = np.tile([0.0, 0.0, 1.0], (count, 1)) * rng.choice([-1.0, 1.0], (count, 1))
        return JawGrasps.build(pts, axis, z)
    half = BOX_HALF if obj == "box" else np.full(3, 0.6)
    pts = rng.uniform(-0.8, 0.8, (count, 3)) * half
    axis = _unit(rng.normal(size=(count, 3)))
    if obj == "box":  # near the x axis, so that many close
        axis = _unit(axis * [0.3, 0.3, 0.3] + [1.0, 0.0, 0.0])
    z = _unit(np.cross(axis, rng.normal(size=(count, 3))))
    return JawGrasps.build(pts, axis, z)


def _rays(tally: Any, obj: str, mesh: MeshObject, g: JawGrasps, geom: Any) -> NDArray[np.bool_]:
    """Contacts and normals against brute force; returns the grasps clear of mesh edges."""
    tm = mesh.mesh
    V, F = np.asarray(tm.vertices, float), np.asarray(tm.faces)
    reach = 10.0 * float(np.ptp(V, axis=0).max()) + 10.0
    c = geom.contacts
    clear = np.ones(len(g), dtype=bool)
    worst_p, worst_n, wrong_side, missed = 0.0, 0.0, 0, 0
    for jaw, sign in ((1, 1.0), (2, -1.0)):
        origins = g.point - sign * reach * g.axis
        face, dist = first_hit(V, F, origins, sign * g.axis)
        clear &= face != -2
        hit = face >= 0
        missed += int(np.count_nonzero((face != -2) & (hit != c.hit)))
        use = hit & c.hit & clear
        p_hand = origins + np.where(np.isfinite(dist), dist, 0.0)[:, None] * sign * g.axis
        p = c.p1 if jaw == 1 else c.p2
        n = c.n1 if jaw == 1 else c.n2
        tri = V[F[np.where(face >= 0, face, 0)]]
        n_hand = _unit(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]))
        if use.any():
            worst_p = max(worst_p, float(np.abs(p[use] - p_hand[use]).max()))
            # The pipeline's inward normal is the hit triangle's, up to sign: the sign must
            # point into the body, along the jaw's travel.
            worst_n = max(worst_n, float((1.0 - np.abs(np.einsum("ij,ij->i", n[use], n_hand[use]))).max()))  # fmt: skip
            wrong_side += int(np.count_nonzero(sign * np.einsum("ij,ij->i", n[use], g.axis[use]) <= 0))  # fmt: skip
    scale = float(np.ptp(V, axis=0).max())
    # The contacts belong to the axis line, not to where on it the grasp's point sits: the
    # same lines through points moved far along them (outside the mesh) touch the same.
    far = JawGrasps(g.point + (5.0 * scale) * g.axis * np.where(np.arange(len(g)) % 2, 1.0, -1.0)[:, None], g.axis, g.plane_normal)  # fmt: skip
    moved = jaw_contacts(mesh, far)
    same = bool(np.array_equal(moved.hit, c.hit)) and bool(np.allclose(moved.p1[c.hit], c.p1[c.hit], atol=1e-9 * scale)) and bool(np.allclose(moved.p2[c.hit], c.p2[c.hit], atol=1e-9 * scale))  # fmt: skip
    tally.check(f"mesh:rays-along-the-line:{obj}", GROUP, same, "the grasps' points moved 5 sizes along their axes: the same contacts" if same else "the contacts moved with the grasps' points")  # fmt: skip
    tally.check(f"mesh:rays:{obj}", GROUP, worst_p <= 1e-9 * scale and missed == 0, f"{int(clear.sum())} grasps clear of edges; largest contact error {worst_p:.2g}; {missed} hits or misses differ")  # fmt: skip
    tally.check(f"mesh:normals:{obj}", GROUP, worst_n <= 1e-12 and wrong_side == 0, f"largest 1 - |cos| to the hit triangle's normal {worst_n:.2g}; {wrong_side} normals not into the body")  # fmt: skip
    return clear & c.hit


def _box_perimeter(point: Array, z: Array) -> float:
    """Perimeter of the box's section by the plane through ``point`` with normal ``z``."""
    from scipy.spatial import ConvexHull

    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * BOX_HALF  # fmt: skip
    pts = []
    for i in range(8):
        for j in range(i + 1, 8):
            if np.count_nonzero(corners[i] != corners[j]) != 1:
                continue  # not an edge
            da, db = (corners[i] - point) @ z, (corners[j] - point) @ z
            if da * db < 0:
                pts.append(corners[i] + da / (da - db) * (corners[j] - corners[i]))
    t1 = _unit(np.cross(z, [1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.cross(z, [0.0, 1.0, 0.0]))
    t2 = np.cross(z, t1)
    xy = np.array([[p @ t1, p @ t2] for p in pts])
    return float(ConvexHull(xy).area)  # a 2-D hull's "area" is its perimeter


def _l_perimeter() -> float:
    return float(np.linalg.norm(np.diff(np.vstack([L_POLYGON, L_POLYGON[:1]]), axis=0), axis=1).sum())  # fmt: skip


def _sections(tally: Any, obj: str, g: JawGrasps, geom: Any, use: NDArray[np.bool_]) -> tuple[Array, Array]:  # fmt: skip
    """Perimeters and in-plane contact normals by hand; returns the hand normals (M, 2) x 2."""
    c = geom.contacts
    frames = np.stack([g.axis, _unit(np.cross(g.plane_normal, g.axis)), g.plane_normal], axis=1)
    m_hand = [np.full((len(g), 2), np.nan), np.full((len(g), 2), np.nan)]
    for j, n in enumerate((c.n1, c.n2)):
        v = np.einsum("mij,mj->mi", frames[:, :2, :], np.where(use[:, None], n, 0.0))
        with np.errstate(invalid="ignore", divide="ignore"):
            m_hand[j] = v / np.linalg.norm(v, axis=1, keepdims=True)
    # The contacts lie on the axis through the grasp point, the plane's x-axis: in the
    # plane they are ((p - c) . a, 0).
    ok = use & geom.usable
    worst_q = 0.0
    for q, p in ((geom.q1, c.p1), (geom.q2, c.p2)):
        hand = np.stack([np.einsum("ij,ij->i", p - g.point, g.axis), np.zeros(len(g))], axis=1)
        if ok.any():
            worst_q = max(worst_q, float(np.abs(q[ok] - hand[ok]).max()))
    tally.check(f"mesh:section-contacts:{obj}", GROUP, bool(ok.any()) and worst_q <= 1e-9 * geom.mesh.scale, f"{int(ok.sum())} usable sections; largest distance of a planar contact from ((p - c) . a, 0): {worst_q:.2g}")  # fmt: skip
    if obj == "sphere":
        return m_hand[0], m_hand[1]
    worst_len, worst_n, unusable = 0.0, 0.0, 0
    for k in np.flatnonzero(use):
        sec = geom.sections[k]
        if sec is None or not sec.usable:
            unusable += 1
            continue
        want = _l_perimeter() if obj == "l-prism" else _box_perimeter(g.point[k], g.plane_normal[k])
        worst_len = max(worst_len, abs(sec.shape.perimeter - want) / want)
        if not (sec.corner1 or sec.corner2):
            worst_n = max(worst_n, float(np.abs(geom.m1[k] - m_hand[0][k]).max()), float(np.abs(geom.m2[k] - m_hand[1][k]).max()))  # fmt: skip
    tally.check(f"mesh:sections:{obj}", GROUP, worst_len <= 1e-9 and unusable == 0, f"{int(use.sum())} sections; largest relative perimeter error {worst_len:.2g}; {unusable} unusable")  # fmt: skip
    tally.check(f"mesh:section-normals:{obj}", GROUP, worst_n <= 1e-9, f"largest in-plane normal error {worst_n:.2g}")  # fmt: skip
    return m_hand[0], m_hand[1]


def _angle(u: Array, v: Array) -> Array:
    return np.arccos(np.clip(np.einsum("ij,ij->i", u, v), -1.0, 1.0))


def _analyses(tally: Any, obj: str, mesh: MeshObject, geom: Any, use: NDArray[np.bool_], m1: Array, m2: Array, deg: float) -> dict[str, int]:  # fmt: skip
    """The checks of one object at one angle; returns the grasps compared per column.

    A column with no grasp to compare here (a small sample, or the 3-D closed form deciding
    none) is skipped, said; :func:`check_mesh_pipeline` requires each column compared
    somewhere.
    """
    compared: dict[str, int] = {}
    th = math.radians(deg)
    c = geom.contacts
    r = decide(geom, deg)
    x = np.tile([1.0, 0.0], (len(geom), 1))
    planar_ok = use & geom.usable & ~geom.corner
    with np.errstate(invalid="ignore"):
        a1, a2 = _angle(x, m1), _angle(-x, m2)
    firm = planar_ok & (np.abs(a1 - th) > TIE_RAD) & (np.abs(a2 - th) > TIE_RAD)
    want = ((a1 < th) & (a2 < th)).astype(np.int8)
    for name in PLANAR_COLUMNS:
        bad = np.flatnonzero(firm & (r.verdicts[name] != want))
        compared[name] = int(firm.sum())
        tally.check(f"mesh:{name}:{obj}@{deg:g}", "mesh-analyses", (bad.size == 0) if firm.any() else None, f"{int(firm.sum())} grasps ({int(want[firm].sum())} closure); {bad.size} differ {bad[:5].tolist()}")  # fmt: skip
    # 3-D: two soft contacts, the batch the pipeline builds (its rho and gamma are inputs).
    idx = np.flatnonzero(use)
    if idx.size == 0:
        return compared
    P = np.stack([c.p1[idx], c.p2[idx]], axis=1)
    N = np.stack([c.n1[idx], c.n2[idx]], axis=1)
    mu = math.tan(th)
    batch = GraspBatch.from_lists(list(P), list(N), mu=mu, contact="soft")
    exact = np.full(len(geom), -1, np.int8)
    pyramid = np.full(len(geom), -1, np.int8)
    rows = range(len(idx))
    gam = [float(batch.gamma[row]) for row in rows]
    lo = independent_verdicts([independent_wrenches(P[r], N[r], mu, "soft", gamma=gam[r], k=64, phase=0.3) for r in rows])  # fmt: skip
    hi = independent_verdicts([independent_wrenches(P[r], N[r], mu, "soft", gamma=gam[r], k=64, kind="circumscribed", phase=0.3) for r in rows])  # fmt: skip
    exact[idx] = np.where(lo == 1, 1, np.where(hi == 0, 0, -1))
    pyramid[idx] = independent_verdicts([independent_wrenches(P[r], N[r], mu, "soft", gamma=gam[r]) for r in rows])  # fmt: skip
    for name, want3 in zip(SOLID_COLUMNS, (exact, pyramid, exact), strict=True):
        got = r.verdicts.get(name)
        if got is None:
            continue
        both = (want3 >= 0) & (got >= 0)
        bad = np.flatnonzero(both & (got != want3))
        compared[name] = int(both.sum())
        tally.check(f"mesh:{name}:{obj}@{deg:g}", "mesh-analyses", (bad.size == 0) if both.any() else None, f"{int(both.sum())} grasps ({int((want3[both] == 1).sum())} closure); {bad.size} differ {bad[:5].tolist()}")  # fmt: skip
    # The cause of each disagreement, by the rule order of the mesh causes, from the hand
    # verdicts: the slice yes and 3-D no is out-of-plane; 3-D yes where the slice says no
    # (the line outside a cone) is torsion; the exact cone yes and the pyramid no is
    # linearisation; agreement has no cause.
    axis = geom.grasps.axis
    with np.errstate(invalid="ignore"):
        line = np.maximum(_angle(axis, c.n1), _angle(-axis, c.n2)) - th  # the 3-D line's margin
    sure = firm & (exact >= 0) & (pyramid >= 0) & (np.abs(line) > TIE_RAD)
    expect = {(1, 1, 1): -1, (0, 0, 0): -1, (1, 0, 0): MESH_CAUSES.index("out-of-plane"),
              (1, 1, 0): MESH_CAUSES.index("linearisation"), (0, 1, 1): MESH_CAUSES.index("torsion"),
              (0, 1, 0): MESH_CAUSES.index("torsion")}  # fmt: skip
    wrong, seen = [], set()
    for k in np.flatnonzero(sure):
        key = (int(want[k]), int(exact[k]), int(pyramid[k]))
        if key in expect:
            seen.add(key)
            if int(r.cause[k]) != expect[key]:
                wrong.append(int(k))
    tally.check(f"mesh:causes:{obj}@{deg:g}", "mesh-analyses", not wrong and bool(seen), f"{int(sure.sum())} grasps, verdict patterns {sorted(seen)}; {len(wrong)} with another cause {wrong[:5]}")  # fmt: skip
    odd = sorted({int(x) for v in r.verdicts.values() for x in np.unique(v)} - {-1, 0, 1})
    tally.check(f"mesh:verdict-values:{obj}@{deg:g}", "mesh-analyses", not odd, f"verdicts outside -1, 0, 1: {odd}")  # fmt: skip
    hard = r.verdicts["hard_3d"]
    tally.check(f"mesh:hard_3d:{obj}@{deg:g}", "mesh-analyses", bool(np.all(hard[c.hit] == 0)), "two hard contacts: never force closure (rank 5)")  # fmt: skip
    return compared


def _all_miss(tally: Any, mesh: MeshObject, rng: np.random.Generator) -> None:
    """Grasps whose axis lines all pass beside the box: no contact, every verdict -1, no cause."""
    k = 4
    pts = np.column_stack([rng.uniform(-1, 1, k), np.full(k, 3.0), rng.uniform(-1, 1, k)])
    axis = np.tile([1.0, 0.0, 0.0], (k, 1))
    g = JawGrasps.build(pts, axis, np.tile([0.0, 0.0, 1.0], (k, 1)))
    try:
        r = decide(grasp_geometry(mesh, g), 20.0)
    except Exception as exc:  # a crash is what this check is for
        tally.check("mesh:all-grasps-miss", GROUP, False, f"{type(exc).__name__}: {exc}")
        return
    ok = not r.hit.any() and all(bool(np.all(v == -1)) for v in r.verdicts.values()) and bool(np.all(r.cause == -1))  # fmt: skip
    tally.check("mesh:all-grasps-miss", GROUP, ok, f"{k} grasps beside the box: hit {int(r.hit.sum())}, verdicts {sorted({int(x) for v in r.verdicts.values() for x in v})}")  # fmt: skip
    # Beside and through, in both normal modes: a miss is NaN rows and face -1 (the
    # JawContacts contract), a hit finite points with unit normals on its faces.
    mixed = JawGrasps.build(np.vstack([pts[:2], [[0.1, 0.2, 0.0], [-0.3, 0.1, 0.2]]]), np.tile([1.0, 0.0, 0.0], (4, 1)), np.tile([0.0, 0.0, 1.0], (4, 1)))  # fmt: skip
    for mode in ("face", "vertex"):
        jc = jaw_contacts(mesh, mixed, normals=mode)
        rows = (jc.p1, jc.n1, jc.p2, jc.n2)
        miss = ~jc.hit
        nan = all(bool(np.isnan(a[miss]).all()) for a in rows) and bool(np.all(jc.face1[miss] == -1) and np.all(jc.face2[miss] == -1))  # fmt: skip
        unit = all(bool(np.allclose(np.linalg.norm(a[jc.hit], axis=1), 1.0)) for a in (jc.n1, jc.n2)) and bool(np.isfinite(jc.p1[jc.hit]).all())  # fmt: skip
        tally.check(f"mesh:miss-rows:{mode}", GROUP, jc.hit.tolist() == [False, False, True, True] and nan and unit, f"hit {jc.hit.tolist()} (by construction [False, False, True, True]); misses NaN with face -1: {nan}; hits unit normals: {unit}")  # fmt: skip


def _jaw_inputs(tally: Any, mesh: MeshObject) -> None:
    """One grasp given as three vectors is the grasp of three (1, 3) rows; bad grasps are
    refused with a message naming the problem (docs/guide/safety.md)."""
    rows = JawGrasps.build([[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]])
    try:
        one = JawGrasps.build([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    except DualGraspError as exc:
        tally.check("mesh:inputs:one-grasp-as-vectors", GROUP, False, f"refused: {exc}")
        one = rows
    else:
        same = all(np.array_equal(getattr(one, f), getattr(rows, f)) for f in ("point", "axis", "plane_normal"))  # fmt: skip
        tally.check("mesh:inputs:one-grasp-as-vectors", GROUP, same and len(one) == 1, f"{len(one)} grasp(s), the same rows: {same}")  # fmt: skip
    tilt = 2e-6  # past MESH_PERP_TOL = 1e-6
    bad = (
        (
            "a NaN point",
            lambda: JawGrasps.build([np.nan, 0, 0], [1.0, 0, 0], [0, 0, 1.0]),
            "finite 3-D points",
        ),  # fmt: skip
        (
            "an axis of two numbers",
            lambda: JawGrasps.build([0.0, 0, 0], [1.0, 0], [0, 0, 1.0]),
            "3-D vectors",
        ),  # fmt: skip
        (
            "a zero axis",
            lambda: JawGrasps.build([0.0, 0, 0], [0.0, 0, 0], [0, 0, 1.0]),
            "zero vector",
        ),  # fmt: skip
        (
            "an infinite plane normal",
            lambda: JawGrasps.build([0.0, 0, 0], [1.0, 0, 0], [0, 0, np.inf]),
            "non-finite",
        ),  # fmt: skip
        (
            "a plane normal off the perpendicular",
            lambda: JawGrasps.build([0.0, 0, 0], [1.0, 0, 0], [tilt, 0, 1.0]),
            "not perpendicular",
        ),  # fmt: skip
        (
            "arrays of different lengths",
            lambda: JawGrasps.build([[0.0, 0, 0]] * 2, [1.0, 0, 0], [0, 0, 1.0]),
            "differ in length",
        ),  # fmt: skip
        (
            "an unknown normal mode",
            lambda: jaw_contacts(mesh, one, normals="smooth"),
            "normals must be one of",
        ),  # fmt: skip
    )
    for name, call, words in bad:
        check_refusal(tally, f"mesh:inputs:{name}", GROUP, call, DualGraspError, (words,))


def check_mesh_pipeline(tally: Any, rng: np.random.Generator, *, count: int = 30, angles: tuple[float, ...] = (12.0, 35.0)) -> None:  # fmt: skip
    """Every check of the module docs on ``count`` grasps of each object."""
    _jaw_inputs(tally, load_mesh("box"))
    _all_miss(tally, load_mesh("box"), rng)
    compared: dict[str, int] = {}
    for obj in ("box", "sphere", "l-prism"):
        mesh = l_prism() if obj == "l-prism" else load_mesh(obj)
        g = _grasps(obj, mesh, rng, count)
        geom = grasp_geometry(mesh, g)
        use = _rays(tally, obj, mesh, g, geom)
        m1, m2 = _sections(tally, obj, g, geom, use)
        for deg in angles:
            for name, k in _analyses(tally, obj, mesh, geom, use, m1, m2, deg).items():
                compared[name] = compared.get(name, 0) + k
    # Each column compared on some grasp: an oracle that decides nothing is not let through.
    none = [name for name in PLANAR_COLUMNS + SOLID_COLUMNS if compared.get(name, 0) == 0]
    tally.check("mesh:analyses-coverage", "mesh-analyses", not none, f"grasps compared per column {compared}; none compared: {none}")  # fmt: skip
