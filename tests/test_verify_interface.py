"""The campaign's interface checks (refusals against the guide's bounds, built-in shapes as
described, the GSI map's axes) and its multi-body mesh checks: each passes on the package,
its independent pieces give hand values, and each fails on the wrong answer it was written
for (the wrong answer passed in explicitly: nothing in ``src/`` is patched)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dualgrasp.errors import ShapeError
from dualgrasp.verify import interface_checks as ic
from dualgrasp.verify import refusal_probes
from dualgrasp.verify.tally import _Tally


def _failed(t: _Tally) -> list[str]:
    return [f"{c.name}: {c.detail}" for c in t.checks if c.passed is False]


def test_interface_checks_pass_on_the_package():
    t = _Tally()
    ic.check_interface(t)
    assert not _failed(t)
    names = {c.name for c in t.checks}
    # both sides of the work bound, and every built-in shape
    assert "interface:refusal:gsi curve: 894,784 samples" in names
    assert "interface:refusal:gsi curve: 894,785 samples" in names
    assert {f"interface:builtins:{n}" for n in ic.BUILTINS} <= names


def test_a_refusal_of_the_wrong_class_or_words_fails(monkeypatch):
    def wrong_words():
        raise ShapeError("something else")

    def bare():
        raise ValueError("numpy's own")

    probes = (
        ("wrong words", wrong_words, ShapeError, ("the bound",)),
        ("a bare ValueError", bare, ShapeError, ()),
        ("accepted where it should refuse", lambda: None, ShapeError, ()),
        ("refused where it should accept", wrong_words, None, ()),
        ("right", wrong_words, ShapeError, ("something",)),
    )
    monkeypatch.setattr(refusal_probes, "_PROBES", probes)
    t = _Tally()
    ic.check_refusals(t)
    assert [c.passed for c in t.checks] == [False, False, False, False, True]


def test_builtin_table_areas_by_hand():
    # the hexagon of circumradius 2: six equilateral triangles of side 2
    assert ic.BUILTINS["hexagon"][2] == pytest.approx(6 * math.sqrt(3), rel=1e-15)
    # the superellipse |x/2|^4 + |y/1.5|^4 = 1 lies between the ellipse of its axes (pi a b)
    # and their box (4 a b)
    area = ic.BUILTINS["superellipse"][-1]
    assert math.pi * 3.0 < area < 12.0
    assert ic._shoelace(np.array([[0.0, 0], [2, 0], [2, 1], [0, 1]])) == (2.0, 6.0)


def test_a_built_in_shape_moved_off_its_description_fails(monkeypatch):
    table = dict(ic.BUILTINS)
    table["L-shape"] = ("polygon", [(0, 0), (2, 0), (2, 1), (1, 1), (1, 3), (0, 3)], 4.0, 10.0)
    pts = list(table["blob"][1])
    pts[5] = (-1.0, -2.5)  # a point the blob does not pass through
    table["blob"] = ("spline", pts)
    monkeypatch.setattr(ic, "BUILTINS", table)
    t = _Tally()
    ic.check_builtins(t)
    failed = {c.name for c in t.checks if c.passed is False}
    assert failed == {"interface:builtins:L-shape", "interface:builtins:blob"}


def test_cycle_comparison_takes_any_start_and_winding():
    sq = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    assert ic._same_cycle(np.roll(sq, 2, axis=0), sq)
    assert ic._same_cycle(sq[::-1], sq)
    assert not ic._same_cycle(sq[[0, 2, 1, 3]], sq)


trimesh = pytest.importorskip("trimesh")
from dualgrasp.verify import mesh_section_checks as mu  # noqa: E402


def test_convex_clip_and_box_sections_by_hand():
    sq = np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]])
    assert mu._area(mu._clip(sq, sq + 1)) == pytest.approx(1.0)
    assert mu._area(mu._clip(sq, sq + 3)) == 0.0
    # the slab cut by the plane z = 0.6 (frame: x, y, z): the rectangle 4 x 1
    frame = np.eye(3)
    poly, near = mu._box_section(np.array([-2.0, -0.5, 0.4]), np.array([2.0, 0.5, 0.8]), np.array([0, 0, 0.6]), frame)  # fmt: skip
    assert mu._area(poly) == pytest.approx(4.0) and near == pytest.approx(0.2)


def test_hand_components_of_the_legs_and_slab():
    # the plane y = 0 (frame rows x, z, -y... any right-handed frame with normal y)
    frame = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])
    origin = np.zeros(3)
    # contacts on the outer faces of the two legs (x = -2 and x = 2, z = 0): one component
    # through the slab, of area 1 x 1.3 per leg with the slab's 4 x 0.4 less two 1 x 0.1
    one, area = mu._hand(origin, frame, [np.array([-2.0, 0.0]), np.array([2.0, 0.0])], 1e-9)
    assert one and area == pytest.approx(2 * 1.0 + 4 * 0.4 - 2 * 0.1)
    # a plane below the slab (z < 0.4 everywhere: tilt none, origin lower): normal z at -0.2
    flat = np.eye(3)
    one, area = mu._hand(np.array([0, 0, -0.2]), flat, [np.array([-2.0, 0.0]), np.array([2.0, 0.0])], 1e-9)  # fmt: skip
    assert not one


def test_mesh_section_checks_pass_and_compare_both_kinds():
    t = _Tally()
    mu.check_mesh_sections(t, np.random.default_rng(3), count=60)
    assert not _failed(t)
    cov = next(c for c in t.checks if c.name == "mesh:union-coverage")
    assert "across two components" in cov.detail


def test_bowtie_prism_by_hand_and_its_section_is_the_large_lobe():
    mesh = mu.bowtie_prism()
    # the lobes' signed areas, 8/3 and -2/3, over a height of 1
    assert abs(mesh.mesh.volume) == pytest.approx(2.0)
    t = _Tally()
    mu._bowtie(t)
    assert [c.passed for c in t.checks] == [True]


def test_grasp_geometry_says_which_sections_the_walk_certified():
    from dualgrasp.mesh.analysis import grasp_geometry
    from dualgrasp.mesh.jaw import JawGrasps
    from dualgrasp.mesh.load import load_mesh

    box = load_mesh("box")
    eps = 1e-10 * box.scale
    g = JawGrasps.build([[0.0, 0.1, 0.05], [0.3, 0.5 - eps, 0.0]], [[1.0, 0, 0], [1.0, 0, 0]], [[0, 0, 1.0], [0, 0, 1.0]])  # fmt: skip
    geom = grasp_geometry(box, g)
    # through the middle: one plain loop, certified; at a corner of the section: not
    assert geom.certified.tolist() == [True, False] and geom.corner.tolist() == [False, True]


def test_loop_order_check_passes_and_catches_a_start_that_ignores_x(monkeypatch):
    import dualgrasp.mesh.section as section

    t = _Tally()
    mu._loop_order(t, np.random.default_rng(4))
    assert [c.passed for c in t.checks] == [True]
    assert "3 parts of area 3 " in t.checks[0].detail

    def least_y_start(loop):
        # the canonical loop started at its least y only (ties left to the file's order)
        v = loop[:-1]
        if (v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]).sum() < 0:
            v = v[::-1]
        k = int(np.argmin(v[:, 1]))
        return np.concatenate([v[k:], v[: k + 1]])

    monkeypatch.setattr(section, "_canonical", least_y_start)
    t = _Tally()
    mu._loop_order(t, np.random.default_rng(4))
    assert [c.passed for c in t.checks] == [False]
