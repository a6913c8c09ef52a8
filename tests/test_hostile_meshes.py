"""Hostile suite, meshes, workers and terminals (issue 27, Deliver 1, 3, 4 and 5).

Families, each generated over the formats or commands it concerns and run through the
harness (:func:`hostile.run_hostile`: a memory limit, a timeout, a snapshot of the folder):

- mesh size: a mesh that declares more faces or vertices than the caps, in every format
  (binary and ASCII STL, OFF, PLY, OBJ, GLB), is refused in one line before trimesh builds
  anything; a mesh just under the caps loads within the harness's bounds;
- degenerate meshes (needles, slivers, zero volume) end in one line, with NumPy warnings
  as errors (no RuntimeWarning of trimesh's reaches the user);
- ``--workers`` far beyond the machine is capped, said so, and the run finishes;
- names holding terminal escapes (ANSI, OSC title, BEL) or a lone surrogate reach no
  terminal raw, and every output they go into (JSON, HTML, Markdown, SVG) stays valid;
- the internal errors found this week (``compare --seed -1``, ``dual`` on one point).
"""

from __future__ import annotations

import json
import struct
import xml.dom.minidom
from pathlib import Path

import numpy as np
import pytest
from hostile import run_hostile

trimesh = pytest.importorskip("trimesh")

from dualgrasp.config import MESH_MAX_FACES, MESH_MAX_VERTICES  # noqa: E402

STRICT = {"PYTHONWARNINGS": "error::RuntimeWarning"}
#: Bytes that must never reach a terminal raw (ESC, BEL, CSI as a C1 control).
RAW = ("\x1b", "\x07", "\x9b")


# ---- mesh size: declared counts over the caps, every format --------------------------


def _binary_stl(path: Path, faces: int) -> None:
    """A binary STL whose header and length say ``faces`` triangles (zeros: never parsed)."""
    with open(path, "wb") as fh:
        fh.write(b"\0" * 80 + struct.pack("<I", faces))
        fh.truncate(84 + 50 * faces)


def _ascii_stl(path: Path, faces: int) -> None:
    facet = b"facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"  # fmt: skip
    path.write_bytes(b"solid x\n" + facet * faces + b"endsolid x\n")


def _off(path: Path, vertices: int, faces: int) -> None:
    path.write_text(f"OFF\n{vertices} {faces} 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")


def _ply(path: Path, vertices: int, faces: int) -> None:
    path.write_text(
        f"ply\nformat ascii 1.0\nelement vertex {vertices}\nproperty float x\nproperty float y\n"
        f"property float z\nelement face {faces}\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"
    )


def _obj(path: Path, vertices: int, faces: int) -> None:
    path.write_bytes(b"v 0 0 0\n" * vertices + b"f 1 2 3\n" * faces)


def _glb(path: Path, vertices: int, faces: int) -> None:
    doc = {
        "asset": {"version": "2.0"},
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [{"count": vertices, "componentType": 5126, "type": "VEC3"},
                      {"count": 3 * faces, "componentType": 5125, "type": "SCALAR"}],
    }  # fmt: skip
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


OVER = {
    "binary stl faces": ("stl", lambda p: _binary_stl(p, MESH_MAX_FACES + 1), "faces"),
    "ascii stl faces": ("stl", lambda p: _ascii_stl(p, MESH_MAX_FACES + 1), "faces"),
    "off faces": ("off", lambda p: _off(p, 3, MESH_MAX_FACES + 1), "faces"),
    "off vertices": ("off", lambda p: _off(p, MESH_MAX_VERTICES + 1, 1), "vertices"),
    "ply faces": ("ply", lambda p: _ply(p, 3, MESH_MAX_FACES + 1), "faces"),
    "ply vertices": ("ply", lambda p: _ply(p, MESH_MAX_VERTICES + 1, 1), "vertices"),
    "obj faces": ("obj", lambda p: _obj(p, 3, MESH_MAX_FACES + 1), "faces"),
    "obj vertices": ("obj", lambda p: _obj(p, MESH_MAX_VERTICES + 1, 1), "vertices"),
    "glb faces": ("glb", lambda p: _glb(p, 3, MESH_MAX_FACES + 1), "faces"),
    "glb vertices": ("glb", lambda p: _glb(p, MESH_MAX_VERTICES + 1, 1), "vertices"),
}
_QUICK_OVER = {"binary stl faces", "ply vertices", "obj faces", "glb faces"}


@pytest.mark.parametrize("case", [c if c in _QUICK_OVER else pytest.param(c, marks=pytest.mark.slow) for c in OVER])  # fmt: skip
def test_a_mesh_over_the_caps_is_refused_before_it_is_built(tmp_path, case):
    suffix, make, what = OVER[case]
    path = tmp_path / f"big.{suffix}"
    make(path)
    r = run_hostile(["mesh", "info", path], watch=tmp_path, env=STRICT, memory=1 << 30, timeout=60)  # fmt: skip
    r.assert_refused(f"more than the {MESH_MAX_FACES if what == 'faces' else MESH_MAX_VERTICES:,}", what)  # fmt: skip


def _grid(n: int) -> trimesh.Trimesh:
    """A height field of n x n vertices: 2 (n - 1)^2 faces."""
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    z = 0.05 * np.sin(6 * x) * np.cos(5 * y)
    v = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    i = np.arange(n * n).reshape(n, n)
    a, b, c, d = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, :-1].ravel(), i[1:, 1:].ravel()
    f = np.concatenate([np.column_stack([a, b, d]), np.column_stack([a, d, c])])
    return trimesh.Trimesh(v, f, process=False)


UNDER_N = int((MESH_MAX_FACES / 2) ** 0.5)  # 2 (n - 1)^2 <= the cap, n^2 <= the vertex cap


@pytest.mark.parametrize("suffix", ["ply", pytest.param("stl", marks=pytest.mark.slow), pytest.param("off", marks=pytest.mark.slow), pytest.param("obj", marks=pytest.mark.slow), pytest.param("glb", marks=pytest.mark.slow)])  # fmt: skip
def test_a_mesh_just_under_the_caps_loads_within_bounds(tmp_path, suffix):
    m = _grid(UNDER_N)
    assert len(m.faces) <= MESH_MAX_FACES and len(m.vertices) <= MESH_MAX_VERTICES
    assert len(m.faces) > 0.99 * MESH_MAX_FACES
    path = tmp_path / f"grid.{suffix}"
    m.export(path)
    r = run_hostile(["mesh", "info", path, "--json"], watch=tmp_path, env=STRICT, timeout=300)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["faces"] == len(m.faces)


# ---- degenerate meshes: one line, no NumPy warning --------------------------------------

DEGENERATE = {
    "flat": (np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float), [[0, 1, 2], [0, 2, 3]]),
    "double-sided": (
        np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float),
        [[0, 1, 2], [0, 2, 3], [0, 2, 1], [0, 3, 2]],
    ),  # fmt: skip
    "needle": (
        np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 1e-300]]),
        [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
    ),  # fmt: skip
    "sliver": (
        np.array([[0, 0, 0], [1, 0, 0], [2, 0, 1e-200], [0.5, 1e-200, 0]]),
        [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
    ),  # fmt: skip
}


@pytest.mark.parametrize("command", ["info", pytest.param("check", marks=pytest.mark.slow)])
@pytest.mark.parametrize("case", list(DEGENERATE))
def test_a_degenerate_mesh_is_one_line_and_no_warning(tmp_path, case, command):
    v, f = DEGENERATE[case]
    path = tmp_path / f"{case}.off"
    trimesh.Trimesh(v, np.array(f), process=False).export(path)
    args = ["mesh", "info", path] if command == "info" else ["mesh", "check", path, "--angle", "20", "--grasps", "4"]  # fmt: skip
    r = run_hostile(args, watch=tmp_path, env=STRICT)
    r.assert_refused("zero volume")
    assert "Warning" not in r.stderr and "internal error" not in r.stderr


# ---- --workers: capped by the machine, said so, before anything starts ---------------


@pytest.mark.parametrize(
    "args",
    [
        [
            "audit",
            "square",
            "--angle",
            "30",
            "--samples",
            "6",
            "--methods",
            "dual,closed_form",
            "--out",
            "res",
        ],  # fmt: skip
        pytest.param(
            [
                "compare",
                "square",
                "--angle",
                "20",
                "--samples",
                "6",
                "--draws",
                "10",
                "--out",
                "rep",
            ],
            marks=pytest.mark.slow,
        ),  # fmt: skip
        ["mesh", "audit", "set", "--angle", "20", "--grasps", "4", "--out", "mres"],
    ],
    ids=["audit", "compare", "mesh audit"],
)
@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_workers_beyond_the_machine_are_capped_and_said(tmp_path, args):
    (tmp_path / "set").mkdir()
    trimesh.creation.box().export(tmp_path / "set" / "b.stl")
    r = run_hostile([*args, "--workers", "100000000000"], watch=None, cwd=tmp_path, memory=4 << 30, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "note: --workers 100,000,000,000 is more than the" in r.stderr


# ---- names with terminal escapes ----------------------------------------------------

NAMES = {
    "clear screen": "sq\x1b[2J\x1b[H",
    "window title": "sq\x1b]0;owned\x07",
    "C1 CSI": "sq\x9b31m",
    "lone surrogate": "sq\ud800x",
    "bidi override": "sq\u202etxt.exe",
}


def _shape_file(tmp_path: Path, name: str) -> Path:
    p = tmp_path / "s.json"
    p.write_text(json.dumps({"name": name, "kind": "polygon", "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]]}))  # fmt: skip
    return p


def _no_raw(text: str) -> None:
    assert not any(c in text for c in RAW) and "\ud800" not in text and "\u202e" not in text, ascii(text)  # fmt: skip


COMMANDS = {
    "info": ["info", "{shape}"],
    "info-json": ["info", "{shape}", "--json"],
    "gsi": ["gsi", "{shape}", "--angle", "30", "--samples", "20"],
    "check": [
        "check",
        "{shape}",
        "--angle",
        "30",
        "--samples",
        "8",
        "--methods",
        "dual,closed_form",
    ],
    "dual": ["dual", "{shape}", "--angle", "30", "--base", "0.5", "--other", "2.5"],
}


def _name_cases() -> list:
    """Every (name, command); each name against one command (rotating) in the default tier."""
    out = []
    for i, name in enumerate(NAMES):
        for j, cmd in enumerate(COMMANDS):
            quick = j == i % len(COMMANDS)
            out.append(pytest.param(name, COMMANDS[cmd], id=f"{name}-{cmd}", marks=() if quick else pytest.mark.slow))  # fmt: skip
    return out


@pytest.mark.parametrize("name, command", _name_cases())
def test_a_name_with_escapes_reaches_no_terminal_raw(tmp_path, name, command):
    shape = _shape_file(tmp_path, NAMES[name])
    r = run_hostile([a.replace("{shape}", str(shape)) for a in command], watch=tmp_path)
    assert r.returncode == 0 and "internal error" not in r.stderr, r.stderr
    _no_raw(r.stdout)
    _no_raw(r.stderr)
    if "--json" in command:
        assert json.loads(r.stdout)["name"].startswith("sq")


@pytest.mark.parametrize("name", [pytest.param("clear screen", marks=pytest.mark.slow), pytest.param("lone surrogate", marks=pytest.mark.slow), pytest.param("window title", marks=pytest.mark.slow)])  # fmt: skip
def test_a_report_of_a_name_with_escapes_is_valid_everywhere(tmp_path, name):
    shape = _shape_file(tmp_path, NAMES[name])
    out = tmp_path / "rep"
    r = run_hostile(["report", shape, "--angle", "30", "--samples", "8", "--methods", "dual,closed_form", "--out", out], watch=tmp_path, allowed=[out], timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    _no_raw(r.stdout + r.stderr)
    for p in out.rglob("*"):
        if p.suffix in (".html", ".md", ".json", ".svg"):
            text = p.read_text(encoding="utf-8")
            _no_raw(text)
            if p.suffix == ".svg":
                xml.dom.minidom.parseString(text.encode())  # well-formed XML
            if p.suffix == ".json":
                json.loads(text)


def test_a_mesh_file_name_with_escapes_reaches_no_terminal_raw(tmp_path):
    path = tmp_path / "box\x1b[2J.stl"
    trimesh.creation.box().export(path)
    r = run_hostile(["mesh", "info", path], watch=tmp_path)
    assert r.returncode == 0, r.stderr
    _no_raw(r.stdout + r.stderr)


# ---- internal errors found this week ------------------------------------------------------


def test_compare_with_a_negative_seed_is_refused(tmp_path):
    r = run_hostile(["compare", "square", "--angle", "20", "--seed", "-1", "--out", tmp_path / "o"], watch=tmp_path)  # fmt: skip
    r.assert_refused("--seed", ">= 0")


def test_dual_on_one_point_says_why_instead_of_nan(tmp_path):
    r = run_hostile(["dual", "square", "--angle", "30", "--base", "0.5", "--other", "0.5"], watch=tmp_path)  # fmt: skip
    assert r.returncode == 0 and "nan" not in r.stdout.lower(), r.stdout
    assert "the contacts are one point" in r.stdout


@pytest.mark.parametrize("scale", [1e-9, 1e-8, 1e12, 1e20, 1e45])
def test_a_cube_at_any_documented_scale_is_read(tmp_path, capsys, scale):
    # Found by a hostile-input audit: trimesh merges vertices closer than an absolute 1e-8,
    # so a cube 1e-8 across became one point, and one 1e12 across overflowed the rounding:
    # both refused as "zero volume: every vertex is the same point". The bound is 1e50.
    import json

    from dualgrasp.cli import main

    v = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
    faces = [(1, 3, 4), (1, 4, 2), (5, 6, 8), (5, 8, 7), (1, 2, 6), (1, 6, 5), (3, 7, 8), (3, 8, 4), (1, 5, 7), (1, 7, 3), (2, 4, 8), (2, 8, 6)]  # fmt: skip
    f = tmp_path / "cube.obj"
    f.write_text("".join(f"v {x * scale!r} {y * scale!r} {z * scale!r}\n" for x, y, z in v) + "".join(f"f {a} {b} {c}\n" for a, b, c in faces))  # fmt: skip
    assert main(["mesh", "info", str(f), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["vertices"] == 8 and info["faces"] == 12 and info["watertight"]
    assert info["volume"] == pytest.approx(scale**3, rel=1e-12)
    assert main(["mesh", "info", str(f)]) == 0
    assert f"bounds      [{-0.5 * scale:.6g}, " in capsys.readouterr().out


def test_a_byte_order_mark_before_an_obj_and_a_face_past_the_vertices(tmp_path, capsys):
    # Found by a hostile-input audit: both were 'trimesh could not parse it: IndexError'.
    from dualgrasp.cli import main

    v = "".join(f"v {x} {y} {z}\n" for x in (0, 1) for y in (0, 1) for z in (0, 1))
    faces = "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n"  # fmt: skip
    f = tmp_path / "bom.obj"
    f.write_bytes(b"\xef\xbb\xbf" + (v + faces).encode())
    assert main(["mesh", "info", str(f), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["vertices"] == 8
    f.write_text(v + faces + "f 1 2 21\n")
    assert main(["mesh", "info", str(f)]) == 2
    assert capsys.readouterr().err.strip() == f"dualgrasp mesh: error: {f}: malformed mesh file (a face refers to a vertex the file does not have: IndexError)"  # fmt: skip
