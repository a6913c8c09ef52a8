"""Mesh files, grasp files, the `dualgrasp mesh` commands, the set audit and the reports."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

trimesh = pytest.importorskip("trimesh")

from dualgrasp.cli import main  # noqa: E402
from dualgrasp.errors import InputError  # noqa: E402
from dualgrasp.mesh.audit import AuditSpec, load_records, run_audit  # noqa: E402
from dualgrasp.mesh.grasp_file import read_jaw_grasps  # noqa: E402
from dualgrasp.mesh.load import load_mesh  # noqa: E402


@pytest.mark.parametrize("suffix", [".obj", ".stl", ".ply", ".off", ".glb"])
def test_every_mesh_format_reads_back_the_same_box(tmp_path, suffix):
    f = tmp_path / f"b{suffix}"
    trimesh.creation.box(extents=(2, 1, 0.6)).export(f)
    m = load_mesh(f)
    assert m.watertight and m.volume == pytest.approx(1.2) and m.degenerate_faces == 0
    np.testing.assert_allclose(m.mesh.bounds, [[-1, -0.5, -0.3], [1, 0.5, 0.3]], rtol=1e-6)


def test_open_mesh_is_said_plainly(tmp_path):
    box = trimesh.creation.box(extents=(2, 1, 0.6))
    box.update_faces(np.arange(len(box.faces)) != 0)
    f = tmp_path / "open.stl"
    box.export(f)
    m = load_mesh(f)
    assert not m.watertight
    assert any("not watertight" in n for n in m.notes)
    assert m.volume == pytest.approx(1.2)  # the convex hull's


def test_degenerate_faces_are_dropped_and_counted(tmp_path):
    f = tmp_path / "d.obj"
    box = trimesh.creation.box(extents=(2, 1, 0.6))
    v = np.vstack([box.vertices, [[5, 5, 5]]])
    faces = np.vstack([box.faces, [[8, 8, 0]]])  # a zero-area face
    f.write_text("".join(f"v {a} {b} {c}\n" for a, b, c in v) + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces))  # fmt: skip
    m = trimesh.Trimesh(v, faces, process=False)
    from dualgrasp.mesh.load import from_trimesh

    mo = from_trimesh(m, name="d")
    assert mo.degenerate_faces == 1 and mo.watertight and mo.volume == pytest.approx(1.2)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "empty file"),
        (b"this is not a mesh\n", "no faces"),
        (
            b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n",
            "zero volume",
        ),  # fmt: skip
    ],
)
def test_broken_files_are_one_line_errors(tmp_path, content, message, capsys):
    f = tmp_path / "bad.stl"
    f.write_bytes(content)
    with pytest.raises(InputError, match=message):
        load_mesh(f)
    assert main(["mesh", "info", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_refused_paths(tmp_path, monkeypatch):
    with pytest.raises(InputError, match="is a directory"):
        load_mesh(tmp_path)
    (tmp_path / "x.txt").write_text("v 0 0 0\n")
    with pytest.raises(InputError, match="unknown mesh file type"):
        load_mesh(tmp_path / "x.txt")
    f = tmp_path / "b.obj"
    trimesh.creation.box().export(f)
    monkeypatch.setattr("dualgrasp.mesh.load.MESH_MAX_BYTES", 10)
    with pytest.raises(InputError, match="file too large"):
        load_mesh(f)


def test_grasp_file_round_trip_and_errors(tmp_path):
    f = tmp_path / "g.json"
    f.write_text(json.dumps([{"point": [0, 0, 0], "axis": [0, 3, 0], "plane_normal": [0, 0, 2]}]))
    g = read_jaw_grasps(f)
    assert g.axis.tolist() == [[0, 1, 0]] and g.plane_normal.tolist() == [[0, 0, 1]]
    f.write_text(json.dumps({"name": "n", "grasps": [{"id": 7, "point": [0, 0, 0], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]}]}))  # fmt: skip
    assert read_jaw_grasps(f).axis.tolist() == [[1, 0, 0]]  # notes are carried, not refused
    bad = [
        (
            {"grasps": [{"point": [0, 0, 0], "axis": [1, 0, 0], "plane_normal": [1, 1, 0]}]},
            "not perpendicular",
        ),  # fmt: skip
        (
            {"grasps": [{"point": [0, 0, 0], "axis": [0, 0, 0], "plane_normal": [0, 0, 1]}]},
            "zero vector",
        ),  # fmt: skip
        (
            {"grasps": [{"point": [0, 0], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]}]},
            "list of 3 numbers",
        ),  # fmt: skip
        ({"grasps": [{"axis": [1, 0, 0], "plane_normal": [0, 0, 1]}]}, "missing 'point'"),
        ({"grasps": []}, "non-empty list"),
        (
            {
                "grasps": [
                    {
                        "point": [0, 0, 0],
                        "axis": [1, 0, 0],
                        "plane_normal": [0, 0, 1],
                        "width": 0.08,
                    }
                ]
            },
            'grasp 0: unknown key "width" \\(known: point, axis, plane_normal, name',
        ),  # fmt: skip
        ({"grasp": [], "name": "x"}, 'unknown key "grasp" \\(known: grasps, name'),
    ]
    for data, msg in bad:
        f.write_text(json.dumps(data))
        with pytest.raises(InputError, match=msg):
            read_jaw_grasps(f)
    f.write_text("{")
    with pytest.raises(InputError, match="malformed JSON"):
        read_jaw_grasps(f)


def test_check_command_with_a_grasp_file(tmp_path, capsys):
    f = tmp_path / "g.json"
    a = math.radians(15.0)
    f.write_text(json.dumps({"grasps": [
        {"point": [0, 0, 0], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]},
        {"point": [0, 0, 0], "axis": [math.cos(a), 0, math.sin(a)], "plane_normal": [-math.sin(a), 0, math.cos(a)]},
    ]}))  # fmt: skip
    assert main(["mesh", "check", "box", "--mu", "0.2", "--grasp-file", str(f), "--json", "--per-grasp"]) == 0  # fmt: skip
    out = json.loads(capsys.readouterr().out)
    ang = out["angles"][0]
    assert ang["causes"]["out-of-plane"] == 1 and ang["unexplained"] == 0
    assert ang["planar_vs_3d"]["out-of-plane"] == 1 and sum(ang["planar_vs_3d"].values()) == 1
    assert [g["cause"] for g in ang["per_grasp"]] == [None, "out-of-plane"]
    assert [g["verdicts"]["socp_3d"] for g in ang["per_grasp"]] == [1, 0]


def test_a_grasp_file_whose_grasps_all_miss_the_mesh(tmp_path, capsys):
    # Found by a hostile-input audit: no grasp hitting the mesh left the 3-D columns out and
    # the summary raised KeyError ('internal error'). Every column is there, undecided.
    f = tmp_path / "g.json"
    f.write_text(json.dumps({"grasps": [{"point": [10, 10, 10], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]}]}))  # fmt: skip
    assert main(["mesh", "check", "box", "--angle", "20", "--grasp-file", str(f), "--json", "--per-grasp"]) == 0  # fmt: skip
    ang = json.loads(capsys.readouterr().out)["angles"][0]
    assert ang["grasps"] == 0 and ang["missed"] == 1 and ang["unexplained"] == 0
    assert set(ang["closure"]) == {"dual", "closed_form_2d", "socp_3d", "lp_3d", "closed_form_3d", "hard_3d"}  # fmt: skip
    assert set(ang["per_grasp"][0]["verdicts"].values()) == {-1} and ang["per_grasp"][0]["cause"] is None  # fmt: skip
    assert main(["mesh", "check", "box", "--angle", "20", "--grasp-file", str(f)]) == 0
    assert "1 grasps, 1 missing the mesh" in capsys.readouterr().out


def test_sample_then_check_is_reproducible(tmp_path, capsys):
    f = tmp_path / "g.json"
    assert (
        main(["mesh", "sample", "cylinder", "--grasps", "12", "--seed", "3", "--out", str(f)]) == 0
    )
    first = f.read_text()
    assert (
        main(["mesh", "sample", "cylinder", "--grasps", "12", "--seed", "3", "--out", str(f)]) == 2
    )  # exists
    assert main(["mesh", "sample", "cylinder", "--grasps", "12", "--seed", "3", "--out", str(f), "--force"]) == 0  # fmt: skip
    assert f.read_text() == first and len(json.loads(first)["grasps"]) == 12


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_audit_resumes_and_report_from_results(tmp_path):
    out = tmp_path / "res"
    spec = AuditSpec(objects=("box", "cylinder"), half_angles=(16.6992, 38.6598), grasps=16, seed=0)
    r1 = run_audit(spec, out, scheduler="sync")
    assert (r1.tasks, r1.done, r1.skipped, r1.failed) == (4, 4, 0, 0)
    (row,) = [t for t in json.loads((out / "index.json").read_text())["tasks"] if t["input"] == "cylinder--38.6598"]  # fmt: skip
    (out / "tasks" / f"{row['key']}.json").unlink()
    with pytest.raises(InputError, match="missing, though the mesh audit's manifest lists it"):
        load_records(out)  # a record the audit wrote and that is gone is named
    r2 = run_audit(spec, out, scheduler="sync")
    assert (r2.skipped, r2.done) == (3, 4)
    recs = load_records(out)
    assert len(recs) == 4 and all(r["summary"]["unexplained"] == 0 for r in recs)
    # The same grasps at both angles of an object.
    assert recs[0]["grasps"] == recs[1]["grasps"]
    other = AuditSpec(objects=("box",), half_angles=(10.0,), grasps=16, seed=0)
    with pytest.raises(InputError, match="another mesh audit"):
        run_audit(other, out, scheduler="sync")
    rep = tmp_path / "rep"
    assert main(["mesh", "report", "--from", str(out), "--out", str(rep)]) == 0
    summary = json.loads((rep / "summary.json").read_text())
    assert summary["objects"] == 2 and [a["grasps"] for a in summary["angles"]] == [32, 32]
    assert (rep / "figures" / "causes-by-angle.png").stat().st_size > 1000
    assert (rep / "figures" / "box-mesh-view.png").exists() and (rep / "index.html").exists()


def test_object_report_from_the_command_line(tmp_path):
    rep = tmp_path / "box-report"
    assert main(["mesh", "report", "box", "--mu", "0.3", "--mu", "0.8", "--grasps", "20", "--out", str(rep)]) == 0  # fmt: skip
    s = json.loads((rep / "summary.json").read_text())
    assert [round(a["mu"], 6) for a in s["angles"]] == [0.3, 0.8]
    assert "rank 5" in s["hard_3d"]
    md = (rep / "report.md").read_text()
    assert "figures/mesh-view.png" in md and "figures/section-dual.png" in md


def test_audit_command_on_a_directory_with_a_broken_file(tmp_path):
    d = tmp_path / "set"
    d.mkdir()
    trimesh.creation.box().export(d / "a.stl")
    (d / "b.obj").write_text("nonsense\n")
    out = tmp_path / "res"
    p = subprocess.run(
        [sys.executable, "-m", "dualgrasp", "mesh", "audit", str(d), "--mu", "0.5", "--grasps", "8", "--scheduler", "sync", "--out", str(out)],  # fmt: skip
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert p.returncode == 1, p.stderr
    assert "1 tasks failed" in p.stderr
    recs = load_records(out)
    assert sorted("error" in r for r in recs) == [False, True]


def test_a_mesh_works_as_a_shape_argument_where_that_makes_sense(tmp_path, capsys):
    """`info MESH` describes the mesh (a unit cube: volume 1, area 6); the planar commands
    refuse it in one line that says where a mesh goes."""
    path = tmp_path / "cube.stl"
    trimesh.creation.box().export(path)
    assert main(["info", str(path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["watertight"] and info["volume"] == pytest.approx(1.0) and info["area"] == pytest.approx(6.0)  # fmt: skip
    for command in (["gsi", str(path), "--angle", "30"], ["check", str(path), "--angle", "30"]):
        assert main(command) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "3-D mesh" in err[0] and "dualgrasp mesh" in err[0]


def test_an_objects_angles_share_its_grasps_and_sections_and_give_the_same_records():
    # The audit runs an object's half-angles in one job with one memo: the grasps and the
    # sections are made once, and each record is the one a task of its own would write.
    from dualgrasp.mesh.audit import run_task

    memo: dict = {}
    first = run_task("cylinder", 16.7, 40, 0, "face", memo=memo)
    made = memo["geometry"][1][2]
    second = run_task("cylinder", 38.7, 40, 0, "face", memo=memo)
    assert memo["geometry"][1][2] is made  # not made again
    alone = run_task("cylinder", 38.7, 40, 0, "face")
    for r in (first, second, alone):
        r.pop("seconds")
    assert second == alone and first["status"] == "ok" and first["verdicts"] != second["verdicts"]
