"""Parallel-jaw grasps on meshes: the hand-derived answers of verification/mesh.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

trimesh = pytest.importorskip("trimesh")

from dualgrasp.mesh import section, walk  # noqa: E402
from dualgrasp.mesh.analysis import decide, grasp_geometry  # noqa: E402
from dualgrasp.mesh.causes import MESH_CAUSES  # noqa: E402
from dualgrasp.mesh.jaw import JawGrasps, jaw_contacts  # noqa: E402
from dualgrasp.mesh.load import from_trimesh, load_mesh  # noqa: E402
from dualgrasp.mesh.sampling import antipodal_grasps  # noqa: E402


def deg(mu: float) -> float:
    return math.degrees(math.atan(mu))


def causes(d) -> list:
    return [MESH_CAUSES[c] if c >= 0 else None for c in d.cause]


PLANAR = ("dual", "closed_form_2d")


def three_d(d) -> list[str]:
    return [k for k in d.verdicts if k.endswith("_3d") and k != "hard_3d"]


def test_the_3d_oracles_come_from_the_grasps_package():
    d = decide(grasp_geometry(load_mesh("box"), JawGrasps.build([0, 0, 0], [1, 0, 0], [0, 0, 1])), 10.0)  # fmt: skip
    assert {"socp_3d", "lp_3d", "closed_form_3d"} <= set(d.verdicts)
    assert d.summary()["oracles_3d"] == "dualgrasp.grasps"


@pytest.mark.parametrize("mu", [0.01, 0.3, 0.8, 2.0])
def test_box_face_centre_grasp_closes_for_any_mu_with_soft_fingers(mu):
    box = load_mesh("box")
    geom = grasp_geometry(box, JawGrasps.build([0, 0, 0], [1, 0, 0], [0, 0, 1]))
    c = geom.contacts
    assert c.p1.tolist() == [[-1.0, 0.0, 0.0]] and c.n1.tolist() == [[1.0, 0.0, 0.0]]
    assert c.p2.tolist() == [[1.0, 0.0, 0.0]] and c.n2.tolist() == [[-1.0, 0.0, 0.0]]
    assert geom.sections[0].shape.perimeter == pytest.approx(6.0)
    d = decide(geom, deg(mu))
    for name in (*PLANAR, *three_d(d)):
        assert d.verdicts[name].tolist() == [1], name
    assert d.verdicts["hard_3d"].tolist() == [0]
    assert d.margin3d[0] == pytest.approx(math.atan(mu))
    assert causes(d) == [None]


def test_box_face_centre_grasp_is_not_closure_without_friction():
    geom = grasp_geometry(load_mesh("box"), JawGrasps.build([0, 0, 0], [1, 0, 0], [0, 0, 1]))
    d = decide(geom, 0.0)
    assert d.verdicts["socp_3d"].tolist() == [0] and d.verdicts["hard_3d"].tolist() == [0]
    # The planar pair methods call theta = 0 degenerate (undecided), as on planar pairs.
    assert d.verdicts["closed_form_2d"].tolist() == [-1] and d.verdicts["dual"].tolist() == [-1]
    assert causes(d) == [None]


@pytest.mark.parametrize(("mu", "closes"), [(0.3, 0), (0.8, 1)])
def test_box_grasp_tilted_in_plane_by_20_degrees_closes_iff_theta_exceeds_20(mu, closes):
    a = math.radians(20.0)
    g = JawGrasps.build([0, 0, 0], [math.cos(a), math.sin(a), 0], [0, 0, 1])
    geom = grasp_geometry(load_mesh("box"), g)
    assert geom.contacts.p2[0, 1] == pytest.approx(math.tan(a))
    d = decide(geom, deg(mu))
    for name in (*PLANAR, "socp_3d", "closed_form_3d"):
        assert d.verdicts[name].tolist() == [closes], name
    assert d.margin3d[0] == pytest.approx(math.atan(mu) - a)


def test_box_grasp_tilted_out_of_plane_slice_says_yes_3d_says_no():
    a = math.radians(15.0)
    g = JawGrasps.build([0, 0, 0], [math.cos(a), 0, math.sin(a)], [-math.sin(a), 0, math.cos(a)])
    geom = grasp_geometry(load_mesh("box"), g)
    sec = geom.sections[0]
    # The section's normals at the contacts lie exactly along the closing axis (e1).
    np.testing.assert_allclose(sec.n1, [1.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(sec.n2, [-1.0, 0.0], atol=1e-9)
    d = decide(geom, deg(0.2))
    assert d.verdicts["dual"].tolist() == [1] and d.verdicts["closed_form_2d"].tolist() == [1]
    assert d.verdicts["socp_3d"].tolist() == [0] and d.verdicts["lp_3d"].tolist() == [0]
    assert d.planar_margin[0] == pytest.approx(math.atan(0.2))
    assert d.margin3d[0] == pytest.approx(math.atan(0.2) - a)
    assert causes(d) == ["out-of-plane"]
    both = decide(geom, deg(0.3))  # theta 16.7 > 15 deg: both say yes
    assert both.verdicts["socp_3d"].tolist() == [1] and causes(both) == [None]


@pytest.mark.parametrize("mu", [0.05, 0.3, 0.8])
def test_cylinder_grasps_across_mid_face_and_along_the_axis_close(mu):
    a = math.pi / 128
    g = JawGrasps.build([[0, 0, 0], [0, 0, 0]], [[math.cos(a), math.sin(a), 0], [0, 0, 1]], [[0, 0, 1], [1, 0, 0]])  # fmt: skip
    geom = grasp_geometry(load_mesh("cylinder"), g)
    np.testing.assert_allclose(geom.contacts.p1[1], [0, 0, -1], atol=1e-12)
    assert geom.sections[1].shape.perimeter == pytest.approx(6.0)
    d = decide(geom, deg(mu))
    for name in (*PLANAR, "socp_3d", "closed_form_3d"):
        assert d.verdicts[name].tolist() == [1, 1], name
    np.testing.assert_allclose(d.margin3d, math.atan(mu), atol=1e-9)


def _face_normal_bound(tm) -> float:
    # verification/mesh.md case 6: the largest angle between a face normal and a vertex of it.
    v = tm.vertices[tm.faces]
    v = v / np.linalg.norm(v, axis=2, keepdims=True)
    cos = np.einsum("fvi,fi->fv", v, tm.face_normals)
    return float(np.arccos(np.clip(cos.min(), -1, 1)))


@pytest.mark.parametrize("mu", [0.3, 0.8])
def test_sphere_every_antipodal_grasp_through_the_centre_closes(mu):
    sphere = load_mesh("sphere")
    bound = _face_normal_bound(sphere.mesh)
    assert bound < math.atan(mu)
    rng = np.random.default_rng(7)
    a = rng.normal(size=(200, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    z = np.cross(a, rng.normal(size=(200, 3)))
    g = JawGrasps.build(np.zeros((200, 3)), a, z)
    geom = grasp_geometry(sphere, g)
    assert geom.usable.all()
    d = decide(geom, deg(mu))
    for name in (*PLANAR, "socp_3d"):
        assert (d.verdicts[name] == 1).all(), name
    assert (d.margin3d >= math.atan(mu) - 2 * bound - 1e-12).all()
    assert (d.cause < 0).all()


def test_sphere_faceting_bound_is_tight_enough_to_matter():
    # Below the bound some centre grasps must fail: the bound is not vacuous.
    sphere = load_mesh("sphere")
    bound = _face_normal_bound(sphere.mesh)
    rng = np.random.default_rng(3)
    a = rng.normal(size=(300, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    g = JawGrasps.build(np.zeros((300, 3)), a, np.cross(a, rng.normal(size=(300, 3))))
    d = decide(grasp_geometry(sphere, g), math.degrees(0.25 * bound))
    assert (d.verdicts["socp_3d"] == 0).any()


def _two_lobes():
    parts = [
        trimesh.creation.box(bounds=[[-2, -0.5, -0.5], [-1, 0.5, 0.5]]),
        trimesh.creation.box(bounds=[[1, -0.5, -0.5], [2, 0.5, 0.5]]),
        trimesh.creation.box(bounds=[[-2, -0.5, 0.4], [2, 0.5, 0.8]]),
    ]
    return from_trimesh(trimesh.util.concatenate(parts), name="two-lobes")


def test_contacts_on_different_components_of_the_section_are_cause_section():
    geom = grasp_geometry(_two_lobes(), JawGrasps.build([0, 0, 0], [1, 0, 0], [0, 0, 1]))
    assert geom.sections[0].reason == "different components"
    d = decide(geom, deg(0.3))
    assert d.verdicts["socp_3d"].tolist() == [1] and d.verdicts["dual"].tolist() == [0]
    assert causes(d) == ["section"]


def test_overlapping_bodies_are_sectioned_as_their_union():
    # The same lobes, grasped through the bridge (z = 0.6): one contour, the union's outline.
    geom = grasp_geometry(_two_lobes(), JawGrasps.build([0, 0, 0.6], [1, 0, 0], [0, 1, 0]))
    sec = geom.sections[0]
    assert sec.usable
    # The union of the plane y = 0 with the three boxes: the outline of an "n" shape,
    # 4 x 1.3 outer box minus the 2 x 0.9 notch between the lobes: perimeter 2 (4 + 1.3) + 2 * 0.9.
    assert sec.shape.perimeter == pytest.approx(2 * (4 + 1.3) + 2 * 0.9)


def test_jaws_that_miss_the_mesh_are_not_counted():
    g = JawGrasps.build([[0, 0, 5], [0, 0, 0]], [[1, 0, 0], [1, 0, 0]], [[0, 0, 1], [0, 0, 1]])
    d = decide(grasp_geometry(load_mesh("box"), g), 20.0)
    assert d.hit.tolist() == [False, True]
    assert d.summary()["grasps"] == 1 and d.summary()["missed"] == 1
    assert d.verdicts["socp_3d"].tolist() == [-1, 1]


def test_antipodal_sampler_draws_axes_inside_the_cone_at_the_first_contact():
    box = load_mesh("box")
    cone = math.radians(20.0)
    g = antipodal_grasps(box, 100, cone=cone, seed=4)
    c = jaw_contacts(box, g)
    # On a convex object the jaw-1 contact is the sampled surface point: the axis is within
    # the sampling cone of its inward normal.
    ang = np.arccos(np.clip(np.einsum("ij,ij->i", g.axis, c.n1), -1, 1))
    assert (ang <= cone + 1e-9).all() and ang.max() > 0.5 * cone
    again = antipodal_grasps(box, 100, cone=cone, seed=4)
    np.testing.assert_array_equal(g.axis, again.axis)


def test_vertex_normals_on_the_sphere_are_closer_to_radial_than_face_normals():
    sphere = load_mesh("sphere")
    rng = np.random.default_rng(1)
    a = rng.normal(size=(100, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    g = JawGrasps.build(np.zeros((100, 3)), a, np.cross(a, rng.normal(size=(100, 3))))
    dev = {}
    for mode in ("face", "vertex"):
        c = jaw_contacts(sphere, g, normals=mode)
        dev[mode] = np.arccos(np.clip(np.einsum("ij,ij->i", c.n1, a), -1, 1)).mean()
    assert dev["vertex"] < 0.5 * dev["face"]


@pytest.mark.acceptance  # the release tier: .ci/run within 15 minutes
def test_real_objects_have_no_unexplained_disagreement():
    """Acceptance at a reduced size (README: 100 objects): 10 of pybullet's random objects."""
    pytest.importorskip("pybullet_data")
    from dualgrasp.mesh.objects import resolve_set
    from dualgrasp.mesh.sampling import mixed_grasps

    seen = set()
    for path in resolve_set("pybullet:random_urdfs", limit=10):
        mesh = load_mesh(path)
        geom = grasp_geometry(mesh, mixed_grasps(mesh, 200, cone=math.atan(0.8), seed=0))
        for mu in (0.3, 0.8):
            d = decide(geom, deg(mu))
            assert d.summary()["unexplained"] == 0, (path, mu)
            seen |= {k for k, v in d.summary()["causes"].items() if v}
    assert {"out-of-plane", "section"} <= seen


def test_vertex_normals_are_used_by_both_the_slice_and_3d():
    # With interpolated vertex normals the slice takes the same normals projected into the
    # plane: on the sphere, every centre grasp has planar margin >= 3-D margin and no
    # unexplained disagreement.
    from dualgrasp.mesh.sampling import mixed_grasps

    sphere = load_mesh("sphere")
    geom = grasp_geometry(sphere, mixed_grasps(sphere, 60, cone=0.6, seed=2), normals="vertex")
    np.testing.assert_allclose(geom.m1[geom.usable], geom.proj1[geom.usable])
    d = decide(geom, deg(0.3))
    ok = geom.usable
    assert (d.planar_margin[ok] >= d.margin3d[ok] - 1e-12).all()
    assert d.summary()["unexplained"] == 0


# ---- the traced sections (issue 31) ------------------------------------------------------
def _region(loops):
    import shapely
    from shapely.geometry import Polygon

    parts = [p for p in (Polygon(lp).buffer(0) for lp in loops if len(lp) >= 4) if not p.is_empty]
    return shapely.unary_union(parts) if parts else Polygon()


def _random_planes(mesh, count, seed):
    rng = np.random.default_rng(seed)
    lo, hi = mesh.mesh.bounds
    pts = rng.uniform(lo, hi, (count, 3))
    z = rng.normal(size=(count, 3))
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    a = np.cross(z, rng.normal(size=(count, 3)))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    return [(p, section.plane_frame(ak, zk)) for p, ak, zk in zip(pts, a, z, strict=True)]


@pytest.mark.parametrize("name", ["box", "cylinder", "sphere", "l-prism", "torus", "two-lobes"])
def test_traced_loops_bound_the_region_trimesh_sections_bound(name):
    # An independent section: trimesh's, of each body alone (the whole mesh's would join
    # bodies whose crossing points coincide), the loops' union compared as regions.
    from dualgrasp.verify.mesh_checks import l_prism

    mesh = {"l-prism": l_prism, "torus": lambda: from_trimesh(trimesh.creation.torus(1.0, 0.35), name="torus"), "two-lobes": _two_lobes}.get(name, lambda: load_mesh(name))()  # fmt: skip
    bodies = [from_trimesh(b, name="body") for b in mesh.mesh.split(only_watertight=False)]
    topo = walk.edge_topology(mesh)
    assert topo is not None
    counts = []
    for origin, frame in _random_planes(mesh, 60, seed=5):
        traced = walk.section_loops(topo, origin, frame)
        assert traced is not None  # random planes miss every vertex
        ref = [lp for b in bodies for lp in section._trimesh_loops(b, origin, frame)]
        # trimesh merges crossing points within its own 1e-8; the section's clean-up merges
        # within 1e-6 of the size: after it, the loops have the same vertices.
        tol = 1e-6 * mesh.scale
        assert sorted(len(section._clean(lp, tol)) for lp in traced) == sorted(len(section._clean(lp, tol)) for lp in ref)  # fmt: skip
        # The region, up to the area trimesh's merging moves (1e-8 at a vertex, along an edge).
        gap = _region(traced).symmetric_difference(_region(ref)).area
        assert gap <= 1e-9 * mesh.scale**2
        counts.append(len(traced))
    assert max(counts) >= (2 if name in ("torus", "two-lobes") else 1)
    far = mesh.mesh.bounds[1] + mesh.scale
    assert walk.section_loops(topo, far, section.plane_frame(np.array([1.0, 0, 0]), np.array([0, 0, 1.0]))) == []  # fmt: skip


def test_two_cubes_side_by_side_are_one_rectangle_in_section():
    # Unit cubes sharing the face x = 1, cut at z = 0.5: the outline of the union is the
    # 2 x 1 rectangle (perimeter 6) and the grasp across it is usable. trimesh's section of
    # the whole mesh merges the crossing points the cubes share and loses the contour.
    cubes = trimesh.util.concatenate([trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]]), trimesh.creation.box(bounds=[[1, 0, 0], [2, 1, 1]])])  # fmt: skip
    mesh = from_trimesh(cubes, name="cubes")
    geom = grasp_geometry(mesh, JawGrasps.build([1.0, 0.5, 0.5], [1, 0, 0], [0, 0, 1]))
    sec = geom.sections[0]
    assert sec.usable and sec.shape.perimeter == pytest.approx(6.0, abs=1e-12)
    assert sec.p1.tolist() == [-1.0, 0.0] and sec.n1.tolist() == [1.0, 0.0]


def test_open_meshes_and_planes_through_a_vertex_are_left_to_trimesh():
    box = load_mesh("box")
    open_box = box.mesh.copy()
    open_box.update_faces(np.arange(1, len(open_box.faces)))
    assert walk.edge_topology(from_trimesh(open_box, name="open")) is None
    topo = walk.edge_topology(box)
    corner = box.mesh.vertices[0]
    assert walk.section_loops(topo, corner, section.plane_frame(np.array([1.0, 0, 0]), np.array([0, 0, 1.0]))) is None  # fmt: skip
    # The same plane a hair off the vertex is traced: one loop, the box's 2 x 1 rectangle.
    loops = walk.section_loops(topo, corner + [0, 0, 1e-9], section.plane_frame(np.array([1.0, 0, 0]), np.array([0, 0, 1.0])))  # fmt: skip
    assert len(loops) == 1 and _region(loops).area == pytest.approx(2.0)


def test_a_traced_loop_that_is_no_valid_contour_gets_the_union_s_answer():
    # A grasp through the bridge of the lobes (one plane, three loops) and through one cube
    # (one loop): each section as the per-grasp union of trimesh's body loops would give it.
    for mesh, point, axis, z in ((_two_lobes(), [0, 0, 0.6], [1, 0, 0], [0, 1, 0]), (load_mesh("box"), [0, 0, 0], [1, 0, 0], [0, 0, 1])):  # fmt: skip
        g = JawGrasps.build(point, axis, z)
        c = jaw_contacts(mesh, g)
        sec = section.closing_section(mesh, g, c, 0)
        frame = section.plane_frame(g.axis[0], g.plane_normal[0])
        bodies = [from_trimesh(b, name="body") for b in mesh.mesh.split(only_watertight=False)]
        loops = section._outer_contours([lp for b in bodies for lp in section._trimesh_loops(b, g.point[0], frame)])  # fmt: skip
        ref = section._section_on(mesh, c, 0, loops, frame, g.point[0])
        assert (sec.reason, sec.corner1, sec.corner2) == (ref.reason, ref.corner1, ref.corner2)
        np.testing.assert_allclose(np.r_[sec.p1, sec.n1, sec.p2, sec.n2], np.r_[ref.p1, ref.n1, ref.p2, ref.n2], atol=1e-12)  # fmt: skip


@pytest.mark.parametrize("name", ["box", "sphere"])
def test_antipodal_grasps_are_centred_between_their_two_contacts(name):
    # Centred at (p + q) / 2, q where the line from the sampled point p leaves the body: on
    # a convex mesh the jaws touch at p and q. The ray from just inside p must not count p's
    # own face (trimesh reports it a hair behind the start, Embree at about 0).
    mesh = load_mesh(name)
    g = antipodal_grasps(mesh, 50, cone=0.5, seed=3)
    c = jaw_contacts(mesh, g)
    np.testing.assert_allclose(g.point, 0.5 * (c.p1 + c.p2), atol=1e-9 * mesh.scale)


def _certify(mesh, g):
    c = jaw_contacts(mesh, g)
    frames = section.plane_frame(g.axis, g.plane_normal)
    return c, walk.certified_sections(mesh, walk.edge_topology(mesh), g, c, frames)


@pytest.mark.parametrize("name", ["box", "cylinder", "sphere", "l-prism", "torus"])
def test_certified_sections_are_the_sections_closing_section_makes(name):
    from dualgrasp.mesh.sampling import mixed_grasps
    from dualgrasp.verify.mesh_checks import l_prism

    mesh = {"l-prism": l_prism, "torus": lambda: from_trimesh(trimesh.creation.torus(1.0, 0.35), name="torus")}.get(name, lambda: load_mesh(name))()  # fmt: skip
    g = mixed_grasps(mesh, 150, cone=0.7, seed=11)
    c, (ok, pm) = _certify(mesh, g)
    assert ok.mean() > 0.5  # most sections of these meshes are one plain loop
    for k in np.flatnonzero(ok):
        sec = section.closing_section(mesh, g, c, k)
        assert sec.usable and not sec.corner1 and not sec.corner2
        np.testing.assert_allclose(pm[k].ravel(), np.r_[sec.p1, sec.n1, sec.p2, sec.n2], rtol=0, atol=1e-12 * mesh.scale)  # fmt: skip
    geom = grasp_geometry(mesh, g)
    np.testing.assert_array_equal(geom.q1[ok], pm[ok, 0, :2])
    assert len(geom.sections._made) == int((c.hit & ~ok).sum())  # the others made when read


def test_sections_in_doubt_are_left_to_closing_section():
    # Two loops in the plane (the cubes side by side), a contact on a corner of the box's
    # section, and a plane through a vertex: none certified, each decided one by one.
    cubes = from_trimesh(trimesh.util.concatenate([trimesh.creation.box(bounds=[[0, 0, 0], [1, 1, 1]]), trimesh.creation.box(bounds=[[1, 0, 0], [2, 1, 1]])]), name="cubes")  # fmt: skip
    box = load_mesh("box")
    corner_axis = np.array([2.0, 1.0, 0.0]) / np.sqrt(5.0)
    cases = [
        (cubes, JawGrasps.build([1.0, 0.5, 0.5], [1, 0, 0], [0, 0, 1])),
        (box, JawGrasps.build([0, 0, 0], corner_axis, [0, 0, 1])),
        (box, JawGrasps.build([0, 0, 0.3], [1, 0, 0], [0, 0, 1])),
    ]
    for mesh, g in cases:
        c, (ok, _) = _certify(mesh, g)
        assert not ok[0]
        geom = grasp_geometry(mesh, g)
        sec = section.closing_section(mesh, g, c, 0)
        assert (bool(geom.usable[0]), geom.section_reasons()) == (sec.usable, [sec.reason])
    assert grasp_geometry(*cases[0]).section_reasons() == [None]
    assert grasp_geometry(*cases[1]).section_reasons() == ["contour faces away"]  # a corner hit


def test_a_loop_is_plain_only_with_room_between_its_segments():
    # The "C" (area 16 - 6 = 10) is plain; with its slot closed to 1e-11 the arms touch
    # within the gap, and a loop with a step shorter than the tolerance is in doubt too.
    c_shape = np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4], [0, 4.0]])
    assert walk._plain_loop(c_shape, 8, 1e-6, 10**6) == pytest.approx(10.0)
    slot = c_shape.copy()
    slot[[4, 5], 1] = 1.0 + 1e-11
    assert math.isnan(walk._plain_loop(slot, 8, 1e-6, 10**6))
    assert walk._plain_loop(c_shape, 8, 0.99, 10**6) == pytest.approx(10.0)
    assert math.isnan(walk._plain_loop(c_shape, 8, 1.0, 10**6))  # its shortest step is 1


@pytest.mark.slow  # 6 meshes x 200 grasps, two friction values (about 10 s)
def test_the_mesh_digest_of_the_hand_made_and_built_in_meshes_is_the_recorded_one():
    # verification/mesh_digest.py on its meshes that need no pybullet: every usable flag,
    # reason, verdict and cause as recorded in verification/mesh-digest-after.json.
    import importlib.util
    import json
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "verification"
    spec = importlib.util.spec_from_file_location("mesh_digest", root / "mesh_digest.py")
    digest = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(digest)
    now = digest.collect(objects=0, grasps=200)
    assert [r["mesh"] for r in now["meshes"]] == ["box", "cylinder", "sphere", "l-prism", "torus", "two-lobes"]  # fmt: skip
    assert digest.compare(now, json.loads((root / "mesh-digest-after.json").read_text())) == []
