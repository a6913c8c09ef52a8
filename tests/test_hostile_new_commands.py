"""Hostile inputs to the newer commands (issue 14's promises): ``check --grasps``, ``mesh ...``,
``compare``, ``methods``.

Every family is generated: each way a grasp file can be wrong under each of its formats, each
numeric field at its overflow edge, each bound just past its cap (and the cap itself where
that is cheap), each way a mesh file can be broken under each suffix, each option out of
range. In-process runs (``dualgrasp.cli.main`` with capsys, NumPy warnings as errors) assert
the one-line message and exit 2; a few subprocess runs through :mod:`hostile` assert the
process-level promises (memory and time limit, nothing outside ``--out`` changed).
"""

from __future__ import annotations

import json
import struct
import sys
import warnings
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from hostile import run_hostile

from dualgrasp import config
from dualgrasp.cli import main

G2 = {"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]]}
G3 = {"points": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "normals": [[1, 0, 0], [-1, 0, 0], [0, -1, 0]]}
STRICT = {"PYTHONWARNINGS": "error::RuntimeWarning"}


def snapshot(root: Path) -> dict[str, bytes | None]:
    return {str(p): (p.read_bytes() if p.is_file() and not p.is_symlink() else None) for p in root.rglob("*")}  # fmt: skip


def refused(capsys, root: Path, args: list[str], *fragments: str) -> str:
    """Run in process: exit 2, exactly one line on stderr naming ``fragments``, no warning,
    nothing under ``root`` changed."""
    before = snapshot(root)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            rc = main([str(a) for a in args])
        except SystemExit as exc:  # argparse
            rc = exc.code
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2, (rc, err)
    assert len(lines) == 1 and "Traceback" not in err, err
    assert "internal error" not in err and "Warning" not in err, err
    for frag in fragments:
        assert frag.lower() in err.lower(), (frag, err)
    assert snapshot(root) == before, "files changed"
    return lines[0]


def write(tmp_path: Path, name: str, data: str | bytes) -> Path:
    p = tmp_path / name
    p.write_bytes(data.encode() if isinstance(data, str) else data)
    return p


# --------------------------------------------------------------------------------------
# check --grasps: grasp files
# --------------------------------------------------------------------------------------


def _csv(rows: list[list[object]], header: str = "grasp,x,y,nx,ny") -> str:
    return header + "\n" + "".join(",".join(map(str, r)) + "\n" for r in rows)


def _bad_objects() -> dict[str, tuple[object, str]]:
    """Grasp objects wrong in one field each (written as .json and as .jsonl)."""
    out: dict[str, tuple[object, str]] = {
        "one contact": ({"points": [[0, 0]], "normals": [[1, 0]]}, "at least 2"),
        "no contacts": ({"points": [], "normals": []}, "grasp 0"),
        "mixed rows": ({"points": [[0, 0], [1, 0, 0]], "normals": [[1, 0], [-1, 0, 0]]}, "mixed"),
        "4-D": ({"points": [[0] * 4, [1] * 4], "normals": [[1] * 4, [-1] * 4]}, "[x, y]"),
        "ragged normals": ({"points": [[0, 0], [1, 0]], "normals": [[1, 0]]}, "normals"),
        "zero normal": ({"points": [[0, 0], [1, 0]], "normals": [[0, 0], [-1, 0]]}, "zero normal"),
        "coincident": ({"points": [[0, 0], [0, 0]], "normals": [[1, 0], [-1, 0]]}, "rho"),
        "points not a list": ({"points": "abc", "normals": [[1, 0]]}, "points"),
        "missing normals": ({"points": [[0, 0], [1, 0]]}, "normals"),
        "name an object": ({**G2, "name": {"a": 1}}, "name"),
        "name a boolean": ({**G2, "name": True}, "name"),
        "not an object": ([1, 2], "expected an object"),
    }
    for value, frag in ((1e51, "exceeds"), (-1e308, "exceeds"), (True, "number"), ("1", "number"), (None, "number")):  # fmt: skip
        out[f"coordinate {value!r}"] = ({"points": [[0, 0], [value, 0]], "normals": [[1, 0], [-1, 0]]}, frag)  # fmt: skip
    for value, frag in ((-1, "mu"), (1e13, "mu"), (True, "mu"), ("0.5", "mu"), ([0.5], "mu")):
        out[f"mu {value!r}"] = ({**G2, "mu": value}, frag)
    for value, frag in ((0, "rho"), (-1, "rho"), (1e-300, "rho"), (1e300, "rho"), (False, "rho")):
        out[f"rho {value!r}"] = ({**G2, "rho": value}, frag)
    return out


BAD_OBJECTS = _bad_objects()


@pytest.mark.parametrize("suffix", [".json", ".jsonl"])
@pytest.mark.parametrize("case", sorted(BAD_OBJECTS))
def test_bad_grasp_objects_are_one_line(capsys, tmp_path, case, suffix):
    obj, frag = BAD_OBJECTS[case]
    text = json.dumps([obj]) if suffix == ".json" else json.dumps(obj) + "\n"
    f = write(tmp_path, "g" + suffix, text)
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], str(f), frag)


BAD_DOCUMENTS = {
    "empty.json": ("", "malformed JSON"),
    "empty.jsonl": ("", "no grasps"),
    "blank.csv": ("\n\n", "empty CSV"),
    "only-header.csv": ("grasp,x,y,nx,ny\n", "no grasps"),
    "wrong-columns.csv": ("a,b,c\n1,2,3\n", "header"),
    "no-nz.csv": ("grasp,x,y,z,nx,ny\n0,0,0,0,1,0\n", "nz"),
    "short-row.csv": (_csv([[0, 0, 0]]), "line 2"),
    "text-number.csv": (_csv([[0, "abc", 0, 1, 0], [0, 1, 0, -1, 0]]), "line 2"),
    "nan.csv": (_csv([[0, "nan", 0, 1, 0], [0, 1, 0, -1, 0]]), "finite"),
    "inf.csv": (_csv([[0, "inf", 0, 1, 0], [0, 1, 0, -1, 0]]), "finite"),
    "huge.csv": (_csv([[0, "1e308", 0, 1, 0], [0, 1, 0, -1, 0]]), "exceeds"),
    "mu-nan.csv": (
        _csv([[0, 0, 0, 1, 0, "nan"], [0, 1, 0, -1, 0, ""]], "grasp,x,y,nx,ny,mu"),
        "mu",
    ),
    "mu-two.csv": (
        _csv([[0, 0, 0, 1, 0, 0.2], [0, 1, 0, -1, 0, 0.3]], "grasp,x,y,nx,ny,mu"),
        "two values",
    ),  # fmt: skip
    "not-contiguous.csv": (
        _csv([["a", 0, 0, 1, 0], ["b", 0, 0, 1, 0], ["a", 1, 0, -1, 0], ["b", 1, 0, -1, 0]]),
        "not consecutive",
    ),  # fmt: skip
    "duplicate-names.json": (json.dumps([{**G2, "name": "a"}, {**G2, "name": "a"}]), "both named"),
    "mixed-grasps.json": (json.dumps([G2, G3]), "mixed dimensions"),
    "deep.json": ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
    "deep-just-over.json": (
        "[" * (config.MAX_JSON_DEPTH + 1) + "]" * (config.MAX_JSON_DEPTH + 1),
        "nested too deeply",
    ),  # fmt: skip
    "nan-literal.json": ('[{"points": [[0, 0], [NaN, 0]], "normals": [[1, 0], [-1, 0]]}]', "NaN"),
    "1e999.json": (
        '[{"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]], "rho": 1e999}]',
        "finite",
    ),  # fmt: skip
    "scalar.json": ("3", "expected a list"),
    "grasps-not-list.json": ('{"grasps": 3}', "expected a list"),
    "contact-number.json": (json.dumps({"contact": 7, "grasps": [G2]}), "contact"),
    "soft-2d.json": (json.dumps({"contact": "soft", "grasps": [G2]}), "3-D"),
    "bad-line.jsonl": (json.dumps(G2) + "\n[[[[\n", "line 2"),
    "not-utf8.json": (b"\xff\xfe\x00[]", "UTF-8"),
    "no-suffix": (json.dumps([G2]), "unknown grasp file type"),
    "grasps.txt": (json.dumps([G2]), "unknown grasp file type"),
}


@pytest.mark.parametrize("name", sorted(BAD_DOCUMENTS))
def test_bad_grasp_documents_are_one_line(capsys, tmp_path, name):
    data, frag = BAD_DOCUMENTS[name]
    f = write(tmp_path, name, data)
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], frag)


def test_grasp_file_not_a_regular_file(capsys, tmp_path):
    (tmp_path / "zero.json").symlink_to("/dev/zero")
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", tmp_path / "zero.json"], "not a regular file")  # fmt: skip
    (tmp_path / "dir.json").mkdir()
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", tmp_path / "dir.json"], "directory")  # fmt: skip
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", tmp_path / "missing.json"], "missing.json")  # fmt: skip


def test_grasp_counts_are_bounded_at_their_caps(capsys, tmp_path, monkeypatch):
    """Per grasp, in all (JSON and CSV rows), and in bytes: one past the cap is refused, the
    cap itself is accepted (with the caps lowered so that the accepted runs are quick)."""
    import dualgrasp.grasps.io as gio
    from dualgrasp.grasps.io import read_grasps

    def ring(n):
        return {"points": [[float(k), float(k * k)] for k in range(n)], "normals": [[1.0, 0.0]] * n}

    n_max = config.GRASP_MAX_GRASP_CONTACTS
    f = write(tmp_path, "n.json", json.dumps([ring(n_max + 1)]))
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], f"at most {n_max}")
    assert read_grasps(write(tmp_path, "ok.json", json.dumps([ring(n_max)])), mu=0.3).sizes.tolist() == [n_max]  # fmt: skip
    rows = [[0, float(k), 0.0, 1, 0] for k in range(n_max + 1)]
    f = write(tmp_path, "n.csv", _csv(rows))
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], "more than")
    monkeypatch.setattr(gio, "GRASP_MAX_CONTACTS", 10)
    assert read_grasps(write(tmp_path, "five.json", json.dumps([G2] * 0 + [{**G2, "name": k} for k in range(5)])), mu=0.3).count == 5  # fmt: skip
    f = write(tmp_path, "six.json", json.dumps([{**G2, "name": k} for k in range(6)]))
    refused(
        capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], "12 contacts", "at most 10"
    )
    f = write(
        tmp_path, "six.csv", _csv([[k // 2, k % 2, 0, 1 - 2 * (k % 2), 0] for k in range(11)])
    )
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], "11 contact rows")
    monkeypatch.setattr(gio, "GRASP_MAX_FILE_BYTES", 100)
    f = write(tmp_path, "big.json", " " * 101)
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], "too large")


@pytest.mark.parametrize("grasps, frag", [(1_000_000, "too large"), (150_000, "contact rows")])
def test_many_grasps_refused_quickly(tmp_path, grasps, frag):
    """10^6 two-contact grasps (30 MB: refused by the file size) and 1.5 x 10^5 (5 MB:
    refused by the row count), each in a bounded process, before any grasp is built."""
    rows = "".join(f"{g},0,0,1,0\n{g},1,0,-1,0\n" for g in range(grasps))
    f = write(tmp_path, "many.csv", "grasp,x,y,nx,ny\n" + rows)
    r = run_hostile(
        ["check", "--grasps", f, "--angle", "30"], watch=tmp_path, env=STRICT, timeout=30
    )
    r.assert_refused(frag)


@pytest.mark.parametrize("cone", ["pyramid:0", "pyramid:2", "pyramid:-1", "pyramid:1e9", "pyramid:abc", "pyramid:", "pyramid:1000000000", f"pyramid:{config.GRASP_MAX_PYRAMID_EDGES + 1}", "bogus", "pyramid:\u0663"])  # fmt: skip
def test_cone_option_refused(capsys, tmp_path, cone):
    f = write(tmp_path, "g.json", json.dumps([G3]))
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f, "--cone", cone], "--cone")


@pytest.mark.parametrize(
    "option, value",
    [("--gamma", v) for v in ("-1", "nan", "inf", "abc", "1e308")]
    + [("--angle", v) for v in ("90", "-1", "nan", "inf", "abc")]
    + [("--contact", "bogus"), ("--solver", "bogus"), ("--mu", "-1"), ("--mu", "nan")],
)
def test_check_grasps_options_refused(capsys, tmp_path, option, value):
    f = write(tmp_path, "g.json", json.dumps([G3]))
    args = ["check", "--grasps", f, "--contact", "soft", option, value]
    if option not in ("--angle", "--mu"):
        args += ["--angle", "30"]
    refused(capsys, tmp_path, args, option)


def test_check_grasps_degenerate_requests(capsys, tmp_path):
    f = write(tmp_path, "g.json", json.dumps([G3]))
    refused(
        capsys, tmp_path, ["check", "--angle", "30", "--grasps", f, "--methods", ""], "--methods"
    )
    refused(capsys, tmp_path, ["check", "--angle", "89.9999999999999", "--grasps", f], "half-angle", "above 1e+12")  # fmt: skip
    f = write(tmp_path, "s.json", json.dumps([{"points": [[0, 0], [1e-60, 0]], "normals": [[1, 0], [-1, 0]]}]))  # fmt: skip
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f], "span less than")


def test_soft_contacts_in_the_plane_refused(capsys, tmp_path):
    f = write(tmp_path, "g.json", json.dumps([G2]))
    refused(capsys, tmp_path, ["check", "--angle", "30", "--grasps", f, "--contact", "soft"], "3-D")


def test_scaled_normals_are_exact_not_overflowing(capsys, tmp_path):
    """Normals of length 1e200 or 1e-200 are directions: normalised exactly, no warning."""
    from dualgrasp.grasps.io import read_grasps

    for s in (1e200, 1e-200):
        obj = {"points": [[0, 0], [1, 0]], "normals": [[s, 0], [-s, s]]}
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            b = read_grasps(write(tmp_path, "g.json", json.dumps([obj])), mu=0.3)
        assert b.normals[0].tolist() == [1.0, 0.0]
        assert abs(b.normals[1] - [-(0.5**0.5), 0.5**0.5]).max() < 4e-16  # one rounding


# --------------------------------------------------------------------------------------
# mesh
# --------------------------------------------------------------------------------------

TET = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"


def _bad_meshes() -> dict[str, tuple[bytes, str]]:
    garbage = bytes(range(256)) * 8
    out = {f"garbage{s}": (garbage, "") for s in config.MESH_SUFFIXES}
    out.update({
        "empty.obj": (b"", "empty file"),
        "truncated.obj": (b"v 0 0 0\nv 1 0\nf 1 2", "no faces"),
        "no-faces.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"),
        "one-triangle.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "zero volume"),
        "flat.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n", "zero volume"),
        "nan.obj": (TET.replace("v 1 0 0", "v nan 0 0").encode(), "non-finite"),
        "huge.obj": (TET.replace("v 1 0 0", "v 1e308 0 0").encode(), "exceeds"),
        "bad-index.obj": (b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n", "malformed"),
        "declared.off": (b"OFF\n4 10000000 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n", ""),
        "declared.ply": (b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 10000000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n", ""),  # fmt: skip
        "declared.stl": (b"\0" * 80 + struct.pack("<I", 10**7) + b"\0" * 100, ""),
        "no-suffix": (TET.encode(), "unknown mesh file type"),
        "mesh.txt": (TET.encode(), "unknown mesh file type"),
    })  # fmt: skip
    return out


BAD_MESHES = _bad_meshes()


@pytest.mark.parametrize("name", sorted(BAD_MESHES))
def test_broken_meshes_are_one_line(capsys, tmp_path, name):
    data, frag = BAD_MESHES[name]
    f = write(tmp_path, name, data)
    refused(capsys, tmp_path, ["mesh", "info", f], name, frag)


def test_huge_mesh_coordinates_name_the_bound(capsys, tmp_path):
    f = write(tmp_path, "huge.obj", TET.replace("v 1 0 0", "v 1e60 0 0"))
    refused(capsys, tmp_path, ["mesh", "info", f], "exceeds")


def test_mesh_paths_that_are_not_files(capsys, tmp_path):
    (tmp_path / "empty").mkdir()
    refused(capsys, tmp_path, ["mesh", "info", tmp_path / "empty"], "directory")
    refused(capsys, tmp_path, ["mesh", "audit", tmp_path / "empty", "--angle", "20", "--out", tmp_path / "r"], "no mesh files")  # fmt: skip
    (tmp_path / "zero.obj").symlink_to("/dev/zero")
    refused(capsys, tmp_path, ["mesh", "info", tmp_path / "zero.obj"], "not a regular file")
    refused(capsys, tmp_path, ["mesh", "check", "box", "--angle", "20", "--grasp-file", tmp_path / "zero.obj"], "not a regular file")  # fmt: skip


P = {"point": [0, 0, 0], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]}
BAD_JAW = {
    "zero axis": ([{**P, "axis": [0, 0, 0]}], "zero"),
    "tiny axis": ([{**P, "axis": [1e-320, 0, 0]}], "zero"),
    "zero plane normal": ([{**P, "plane_normal": [0, 0, 0]}], "zero"),
    "plane normal along the axis": ([{**P, "plane_normal": [1, 0, 0]}], "perpendicular"),
    "oblique plane normal": ([{**P, "plane_normal": [1, 0, 1]}], "perpendicular"),
    "boolean axis": ([{**P, "axis": [True, 0, 0]}], "3 numbers"),
    "string axis": ([{**P, "axis": ["1", 0, 0]}], "3 numbers"),
    "short point": ([{**P, "point": [0, 0]}], "3 numbers"),
    "huge axis": ([{**P, "axis": [1e308, 1e308, 0]}], "magnitude"),
    "huge point": ([{**P, "point": [1e308, 0, 0]}], "magnitude"),
    "missing key": ([{"point": [0, 0, 0], "axis": [1, 0, 0]}], "plane_normal"),
    "empty": ([], "non-empty"),
}


@pytest.mark.parametrize("case", sorted(BAD_JAW))
def test_bad_jaw_grasp_files(capsys, tmp_path, case):
    grasps, frag = BAD_JAW[case]
    f = write(tmp_path, "g.json", json.dumps({"grasps": grasps}))
    refused(capsys, tmp_path, ["mesh", "check", "box", "--angle", "20", "--grasp-file", f], frag)


def test_jaw_grasp_file_count_bounded(capsys, tmp_path, monkeypatch):
    import dualgrasp.mesh.grasp_file as gf

    monkeypatch.setattr(gf, "MESH_MAX_GRASPS", 3)
    assert len(gf.read_jaw_grasps(write(tmp_path, "ok.json", json.dumps([P] * 3)))) == 3
    f = write(tmp_path, "g.json", json.dumps([P] * 4))
    refused(capsys, tmp_path, ["mesh", "check", "box", "--angle", "20", "--grasp-file", f], "4 grasps", "at most 3")  # fmt: skip


def test_jaw_grasp_file_nan_literal(capsys, tmp_path):
    f = write(tmp_path, "g.json", '{"grasps": [{"point": [NaN, 0, 0], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]}]}')  # fmt: skip
    refused(capsys, tmp_path, ["mesh", "check", "box", "--angle", "20", "--grasp-file", f], "non-finite")  # fmt: skip


@pytest.mark.parametrize("sub", ["check", "sample", "report", "audit"])
@pytest.mark.parametrize("option, value", [("--grasps", "0"), ("--grasps", "-1"), ("--grasps", str(config.MESH_MAX_GRASPS + 1)), ("--grasps", "1000000000"), ("--seed", "-1"), ("--seed", "x")])  # fmt: skip
def test_mesh_counts_bounded(capsys, tmp_path, sub, option, value):
    args = ["mesh", sub, "box", "--out", tmp_path / "o", option, value]
    if sub != "sample":
        args += ["--angle", "20"]
    refused(capsys, tmp_path, args, option)


@pytest.mark.parametrize("option, value", [("--mu", "-1"), ("--mu", "nan"), ("--mu", "inf"), ("--mu", "1e308"), ("--angle", "90"), ("--sampling-mu", "-1"), ("--sampling-mu", "nan"), ("--sampling-mu", "1e308")])  # fmt: skip
def test_mesh_friction_out_of_range(capsys, tmp_path, option, value):
    args = ["mesh", "check", "box", "--grasps", "4", option, value]
    if option != "--mu" and option != "--angle":
        args += ["--angle", "20"]
    refused(capsys, tmp_path, args)


def test_mesh_outputs_are_safe(capsys, tmp_path, monkeypatch):
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "keep.txt").write_text("mine")
    monkeypatch.chdir(tmp_path)
    refused(capsys, tmp_path, ["mesh", "report", "box", "--angle", "20", "--grasps", "4", "--out", foreign], "did not write")  # fmt: skip
    refused(capsys, tmp_path, ["mesh", "report", "box", "--angle", "20", "--grasps", "4", "--out", "."], "working directory")  # fmt: skip
    refused(capsys, tmp_path, ["mesh", "sample", "box", "--grasps", "4", "--out", foreign], "is a directory")  # fmt: skip
    refused(
        capsys, tmp_path, ["mesh", "sample", "box", "--grasps", "4", "--out", "."], "is a directory"
    )
    refused(capsys, tmp_path, ["mesh", "sample", "box", "--grasps", "4", "--out", tmp_path / "no" / "g.json"], "does not exist")  # fmt: skip
    refused(
        capsys, tmp_path, ["mesh", "report", "--from", foreign, "--out", tmp_path / "r"], "results"
    )


def test_pybullet_sets_without_pybullet(capsys, tmp_path, monkeypatch):
    import importlib.util

    find = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "pybullet_data" else find(name, *a))  # fmt: skip
    refused(capsys, tmp_path, ["mesh", "audit", "pybullet:random_urdfs", "--angle", "20", "--out", tmp_path / "r"], "pip install 'dualgrasp[objects]'")  # fmt: skip
    refused(capsys, tmp_path, ["mesh", "audit", "pybullet:bogus", "--angle", "20", "--out", tmp_path / "r"], "known sets")  # fmt: skip


def test_mesh_refusals_in_a_bounded_process(tmp_path):
    f = write(tmp_path, "huge.obj", TET.replace("v 1 0 0", "v 1e308 0 0"))
    run_hostile(["mesh", "info", f], watch=tmp_path, env=STRICT).assert_refused("huge.obj")
    out = tmp_path / "o"
    r = run_hostile(["mesh", "audit", "box", "--angle", "20", "--grasps", "10000000000", "--out", out], watch=tmp_path, allowed=[out], env=STRICT, timeout=30)  # fmt: skip
    r.assert_refused("--grasps")
    assert not out.exists()


# --------------------------------------------------------------------------------------
# compare
# --------------------------------------------------------------------------------------

BAD_CORPUS = ["random:abc", "random:0", "random:-1", "random:", "random:bogus:3", "random:3:abc", "random:3:1:2", "random:3:-1", "random:ellipse:0", "random:ellipse:1e9", f"random:{config.COMPARE_MAX_RANDOM + 1}", "random:1000000000", "random:" + "9" * 30]  # fmt: skip


@pytest.mark.parametrize("spec", BAD_CORPUS)
def test_compare_bad_corpus(capsys, tmp_path, spec):
    out = tmp_path / "out"
    refused(capsys, tmp_path, ["compare", spec, "--angle", "20", "--out", out], spec)
    assert not out.exists()


@pytest.mark.parametrize(
    "option, value",
    [("--sigma", v) for v in ("0", "1", "nan", "-0.1", "2", "x")]
    + [("--samples", v) for v in ("0", "1", "-3", "5000", "1000000000")]
    + [("--draws", v) for v in ("0", str(config.COMPARE_MAX_DRAWS + 1), "1000000000000")]
    + [("--map-factor", v) for v in ("0", str(config.COMPARE_MAX_MAP_FACTOR + 1), "1000000000")]
    + [("--mu-sd", v) for v in ("nan", "-1", "1e308")]
    + [("--angle", v) for v in ("90", "nan")],
)
def test_compare_options_refused(capsys, tmp_path, option, value):
    out = tmp_path / "out"
    refused(capsys, tmp_path, ["compare", "square", "--angle", "20", "--out", out, option, value], "samples" if option == "--samples" else option)  # fmt: skip
    assert not out.exists()


def test_compare_map_cells_bounded(capsys, tmp_path):
    """The smooth map's (samples x map factor)^2 cells are checked before any work."""
    n = 600  # pairs fit, the map of (600 x 8)^2 = 2.3e7 cells x 64 B does not
    assert n * (n - 1) // 2 * config.COMPARE_PAIR_BYTES <= config.MAX_WORK_BYTES
    refused(capsys, tmp_path, ["compare", "ellipse", "--angle", "20", "--out", tmp_path / "o", "--samples", n, "--map-factor", 8], "cells")  # fmt: skip


def test_compare_bad_out(capsys, tmp_path, monkeypatch):
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "keep.txt").write_text("mine")
    monkeypatch.chdir(tmp_path)
    refused(
        capsys, tmp_path, ["compare", "square", "--angle", "20", "--out", "."], "working directory"
    )
    refused(
        capsys, tmp_path, ["compare", "square", "--angle", "20", "--out", foreign], "did not write"
    )
    f = write(tmp_path, "file", "x")
    refused(capsys, tmp_path, ["compare", "square", "--angle", "20", "--out", f], "not a directory")


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_compare_refusal_in_a_bounded_process(tmp_path):
    out = tmp_path / "o"
    r = run_hostile(["compare", "random:1000000000", "--angle", "20", "--out", out], watch=tmp_path, allowed=[out], env=STRICT, timeout=30)  # fmt: skip
    r.assert_refused("random shapes")
    r = run_hostile(["compare", "square", "--angle", "20", "--draws", "1000000000000", "--out", out], watch=tmp_path, allowed=[out], env=STRICT, timeout=30)  # fmt: skip
    r.assert_refused("--draws")
    assert not out.exists()


# --------------------------------------------------------------------------------------
# methods and bench
# --------------------------------------------------------------------------------------


def test_methods_lists_every_oracle_of_the_one_registry(capsys):
    from dualgrasp.methods import BUILTIN
    from dualgrasp.methods.registry import GRASP_METHODS, ORACLES

    assert main(["methods", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [(r["input"], r["name"]) for r in doc["oracles"]] == [o.key for o in ORACLES]
    by_key = {(r["input"], r["name"]): r for r in doc["oracles"]}
    assert by_key[("grasps", "hull")]["decides"] == ["force_closure", "epsilon"]
    # two contacts, and the span cases and frictionless rank rule up to six (section 13.4.1)
    assert by_key[("grasps", "closed_form")]["contacts"] == {"min": 2, "max": 6}
    assert (
        by_key[("grasps", "socp_triage")]["family"] == "triage"
        and not by_key[("grasps", "socp_triage")]["default"]
    )
    assert (
        by_key[("pairs", "dual")]["mesh"] == "dual"
        and by_key[("grasps", "socp")]["mesh"] == "socp_3d"
    )
    assert by_key[("pairs", "lp")]["statuses"]["PrimalInfeasible"] == "failed"
    assert by_key[("grasps", "lp")]["statuses"]["PrimalInfeasible"] == "ok"
    # version 0.1's two lists are still there
    assert [r["name"] for r in doc["methods"]] == [m.name for m in BUILTIN]
    assert [r["name"] for r in doc["grasp_methods"]] == [m.name for m in GRASP_METHODS]
    assert main(["methods"]) == 0
    text = capsys.readouterr().out
    assert "contact models" in text.splitlines()[0]
    assert all(f"\n{o.input}:{o.name}: " in text for o in ORACLES)


def test_bench_unknown_section(capsys, tmp_path):
    refused(capsys, tmp_path, ["bench", "--skip", "bogus"], "bogus")


def test_methods_lists_entry_points_without_loading_them(capsys, monkeypatch):
    import importlib.metadata as md

    eps = [
        md.EntryPoint("mine", "json:dumps", "dualgrasp.methods"),
        md.EntryPoint("gone", "no_such_module_xyz:fn", "dualgrasp.methods"),
    ]

    def entry_points(group=None):
        return [e for e in eps if group == e.group]

    monkeypatch.setattr(md, "entry_points", entry_points)
    assert main(["methods", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["entry_points"] == [
        {"name": "gone", "target": "no_such_module_xyz:fn", "installed": False},
        {"name": "mine", "target": "json:dumps", "installed": True},
    ]
    assert main(["methods"]) == 0
    text = capsys.readouterr().out
    assert "gone = no_such_module_xyz:fn  (module not found)" in text
