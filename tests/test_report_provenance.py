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


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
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


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_report_and_compare_are_the_same_bytes_from_another_out_directory_and_zone(cli, tmp_path):  # fmt: skip
    # stop 47's report audit: the timings, the date and the --out path made every run differ
    import filecmp
    import os
    import subprocess
    import sys

    def run(args, cwd, **env):
        r = subprocess.run([sys.executable, "-m", "dualgrasp", *args], cwd=cwd, capture_output=True, text=True, env={**os.environ, **env}, timeout=600)  # fmt: skip
        assert r.returncode == 0, r.stderr

    (tmp_path / "sub").mkdir()
    for cmd in (["report", "paper-quadrangle", "--angle", "30", "--samples", "12", "--quiet"],
                ["compare", "square", "--angle", "30", "--samples", "8", "--draws", "16"]):  # fmt: skip
        run([*cmd, "--out", "one"], tmp_path)
        run([*cmd, "--out", "../two"], tmp_path / "sub", TZ="Asia/Kolkata", LC_ALL="C")
        cmp = filecmp.dircmp(tmp_path / "one", tmp_path / "two")
        assert not cmp.diff_files and not cmp.left_only and not cmp.right_only, cmd
        for sub in cmp.subdirs.values():
            assert not sub.diff_files, (cmd, sub.diff_files)
        md = (tmp_path / "one" / "report.md").read_text()
        assert "--out" not in md and " s over " not in md and "seconds |" not in md
        for d in ("one", "two"):
            subprocess.run(["rm", "-rf", str(tmp_path / d)], check=True)


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_two_runs_of_one_audit_give_one_report(cli, tmp_path):
    for out, tz in (("a1", "UTC"), ("a2", "Asia/Kolkata")):
        import os
        import subprocess
        import sys

        r = subprocess.run([sys.executable, "-m", "dualgrasp", "audit", "square", "--angle", "30", "--samples", "8", "--workers", "1", "--out", out], cwd=tmp_path, capture_output=True, text=True, env={**os.environ, "TZ": tz}, timeout=600)  # fmt: skip
        assert r.returncode == 0, r.stderr
        assert (
            cli("report", "--from", out, "--out", f"r{out}", "--quiet", cwd=tmp_path).returncode
            == 0
        )
    one = json.loads((tmp_path / "ra1" / "summary.json").read_text())
    two = json.loads((tmp_path / "ra2" / "summary.json").read_text())
    assert one["provenance"]["inputs"][0]["sha256"] == two["provenance"]["inputs"][0]["sha256"]
    assert one["timings"] is None and one["finished"] is None
    # the built-in square has one digest in every report: its definition's
    from dualgrasp._files import definition_digest
    from dualgrasp.geometry.shapes import builtin

    square = next(i for i in one["provenance"]["inputs"] if i["name"] == "square")
    assert square["sha256"] == definition_digest(builtin("square").definition())


def test_results_of_another_kind_are_named_as_such_not_as_damaged(cli, tmp_path):
    r = cli("audit", "square", "--angle", "30", "--samples", "8", "--workers", "1", "--out", "a", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    r = cli("mesh", "report", "--from", "a", "--out", "rep", cwd=tmp_path)
    assert (
        r.returncode == 2 and "a: holds an audit's results, not a mesh audit's results" in r.stderr
    )
    assert "damaged" not in r.stderr and not (tmp_path / "rep").exists()


def test_an_out_on_a_virtual_file_system_is_not_called_full(cli, tmp_path):
    import os

    if not os.path.isdir("/proc"):
        pytest.skip("no /proc here")
    r = cli("report", "square", "--angle", "30", "--samples", "8", "--out", "/proc/x", cwd=tmp_path)
    assert (
        r.returncode == 2 and "virtual file system" in r.stderr and "no space left" not in r.stderr
    )


def test_a_report_names_the_method_file_it_audited_with_its_digest(cli, tmp_path):
    from dualgrasp._files import file_digest

    m = tmp_path / "m2d.py"
    m.write_text(
        "import numpy as np\n"
        "def fc(p1, n1, p2, n2, half_angle_deg):\n"
        "    d = (p2 - p1) / np.linalg.norm(p2 - p1, axis=1, keepdims=True)\n"
        "    c = np.cos(np.radians(half_angle_deg))\n"
        "    return ((d * n1).sum(1) > c) & ((-d * n2).sum(1) > c)\n"
    )
    r = cli("report", "L-shape", "--angle", "30", "--samples", "8", "--method", "m2d.py:fc", "--out", "rep", "--quiet", cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0, r.stderr
    inputs = json.loads((tmp_path / "rep" / "summary.json").read_text())["provenance"]["inputs"]
    assert {"name": "m2d.py:fc", "kind": "method file", "sha256": file_digest(m)} in inputs
