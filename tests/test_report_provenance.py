"""Reports say what was analysed: stop 47's report audit (provenance and re-analysis)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

trimesh = pytest.importorskip("trimesh")


def _set(root: Path) -> Path:
    d = root / "set"
    d.mkdir()
    trimesh.creation.icosphere(subdivisions=2, radius=1.0).export(d / "ball.stl")
    trimesh.creation.box(extents=[1, 2, 3]).export(d / "brick.stl")
    return d


def test_a_set_report_finds_the_audited_meshes_from_any_directory_and_trusts_no_changed_one(cli, tmp_path):  # fmt: skip
    _set(tmp_path)
    r = cli("mesh", "audit", "set", "--angle", "20", "--grasps", "8", "--scheduler", "sync", "--out", "res", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    # from another directory: the records' relative 'set/ball.stl' is found where it was read
    r = cli("mesh", "report", "--from", tmp_path / "res", "--out", "rep1", cwd=elsewhere)
    assert r.returncode == 0, r.stderr
    assert "not re-analysed" not in (elsewhere / "rep1" / "index.html").read_text()
    recorded = {}
    for f in (tmp_path / "res" / "tasks").glob("*.json"):
        rec = json.loads(f.read_text())
        recorded[rec["object"]] = rec["input"]["sha256"]
    # the ball replaced by a box: not re-analysed as if it were the audited sphere
    trimesh.creation.box(extents=[1, 2, 3]).export(tmp_path / "set" / "ball.stl")
    r = cli("mesh", "report", "--from", "res", "--out", "rep2", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    html = (tmp_path / "rep2" / "index.html").read_text()
    assert "ball.stl changed since the audit" in html
    inputs = json.loads((tmp_path / "rep2" / "summary.json").read_text())["provenance"]["inputs"]
    digests = {i["name"]: i["sha256"] for i in inputs if i["kind"] == "mesh file"}
    assert digests == recorded  # the digests of what the audit analysed, not of the files now


def test_a_json_shape_file_is_a_json_file_in_the_provenance(tmp_path):
    from dualgrasp.io.files import load_shape
    from dualgrasp.report.provenance import shape_input

    f = tmp_path / "tri.json"
    f.write_text('{"vertices": [[0, 0], [1, 0], [0, 1]]}')
    assert shape_input(load_shape(f))["kind"] == "json file"
