"""Nothing from an input file is echoed; no texture is decoded (issue 32, items 3 and 4).

Item 3: an error about an input file names the file, the place and the problem, and never
quotes the file: the file may be a link to a secret, and the message reaches the terminal
and audit records. The families below are generated over every input kind the CLI reads
(planar shape files .json .csv .svg .png .npy, grasp files for ``check --grasps`` in JSON,
JSON Lines and CSV, jaw grasp files for ``mesh check --grasp-file``, mesh files for ``mesh
info``), each malformed with a secret where a parser would quote it (the first line, a bad
number cell, an unknown key, a bad vertex line, a tag, an id, a header), plus a link named
like each kind of file pointing at a secret text file. Each run asserts exit 2, one line on
stderr, and that no 8-character piece of the secret appears on stdout or stderr. Where a
message may show a value through :func:`dualgrasp.errors.token` (an unknown ``kind``, a
grasp's name), the secret appears at most as that token's 15 characters and ``…``.

Item 4: loading a mesh never opens a material or texture file and never decodes an image:
a fake ``gs`` on PATH (Pillow's EPS decoder runs Ghostscript) must never run for an OBJ
whose .mtl names an EPS texture, a PLY whose header names one, or a GLB with an embedded EPS
image.
"""

from __future__ import annotations

import io
import json
import os
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from hostile import run_hostile

from dualgrasp.errors import InputError, json_problem, token

#: The secret every hostile file carries; a message may show none of its 8-character pieces.
SECRET = "SECRET-7f3a9c-TOKEN"
PIECES = [SECRET[i : i + 8] for i in range(len(SECRET) - 7)]
SVG_NS = 'xmlns="http://www.w3.org/2000/svg"'
#: A valid tetrahedron (OBJ), the base of the broken meshes.
TET = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
TET_FACES = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
PLY_HEAD = ["ply", "format ascii 1.0", "element vertex 4", "property float x", "property float y",
            "property float z", "element face 4", "property list uchar int vertex_indices",
            "end_header"]  # fmt: skip
TRI = [[0, 0], [1, 0], [0, 1]]
BOW_TIE = "0,0 10,10 10,0 0,10"
NPY_TAIL = "'fortran_order': False, 'shape': (2, 2), "
G2 = {"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]]}
ONE_CONTACT = {"points": [[0, 0]], "normals": [[1, 0]]}
JAW = {"point": [0, 0, 0], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]}


def leaked(text: str) -> list[str]:
    """The pieces of the secret found in ``text`` (empty: nothing disclosed)."""
    return [p for p in PIECES if p in text]


def leaked_beyond_token(text: str) -> bool:
    """True when ``text`` shows more of the secret than a token's (15 characters and "…")."""
    shown = text.replace(token(SECRET), "")
    return bool(leaked(shown))


# --------------------------------------------------------------------------------------
# The families: (file name, content, command) for each input kind
# --------------------------------------------------------------------------------------


def _chunk(kind: bytes, data: bytes) -> bytes:
    """One PNG chunk: length, type, data and CRC."""
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def _png(*chunks: bytes) -> bytes:
    """A 2 x 2 grey PNG's signature and header, then ``chunks``."""
    ihdr = _chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 8, 0, 0, 0, 0))
    return b"\x89PNG\r\n\x1a\n" + ihdr + b"".join(chunks)


def _npy(header: str) -> bytes:
    """A .npy file of version 1.0 with the header text ``header`` (padded to 64 bytes)."""
    text = header.encode("latin1")
    text += b" " * (-(len(text) + 11) % 64) + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(text)) + text


def shape_files() -> dict[str, bytes]:
    """Planar shape files, each malformed where a parser would quote the secret."""
    s = SECRET
    text_chunk = _chunk(b"tEXt", b"Comment\0" + s.encode())
    cut_data = _chunk(b"IDAT", zlib.compress(b"\0" * 6)[:4])  # a truncated zlib stream
    return {
        "first-line.csv": f"{s}\n0,0\n1,0\n0,1\n".encode(),
        "bad-cell.csv": f"x,y\n0,0\n1,{s}\n0,1\n".encode(),
        "three-cells.csv": f"0,0\n1,0,{s}\n0,1\n".encode(),
        "nan-cell.csv": f"0,0\n1,nan\n0,1\n# {s}\n".encode(),
        "not-json.json": f"{s}\n".encode(),
        "bad-json.json": f'{{"kind": "polygon", "vertices": [[0, 0], [1, 0], {s}]}}'.encode(),
        "unknown-key.json": json.dumps({"kind": "ellipse", s: 1, "b": 1}).encode(),
        "string-number.json": json.dumps({"kind": "ellipse", "a": s, "b": 1}).encode(),
        "string-start.json": json.dumps({"vertices": TRI, "start": [s]}).encode(),
        "string-vertex.json": json.dumps({"vertices": [[s, 0], [1, 0], [0, 1]]}).encode(),
        "not-xml.svg": f"{s}\n".encode(),
        "root-tag.svg": f"<{s}/>".encode(),
        "entity.svg": f'<!DOCTYPE svg [<!ENTITY {s} "x">]><svg {SVG_NS}/>'.encode(),
        "external.svg": f'<!DOCTYPE svg [<!ENTITY x SYSTEM "{s}">]><svg>&x;</svg>'.encode(),
        "bad-path.svg": f'<svg {SVG_NS}><path id="p" d="M 0 0 L {s} Z"/></svg>'.encode(),
        "cycle.svg": f'<svg {SVG_NS}><g id="{s}"><use href="#{s}"/></g></svg>'.encode(),
        "bow-tie.svg": f'<svg {SVG_NS}><polygon id="{s}" points="{BOW_TIE}"/></svg>'.encode(),
        "text.png": f"{s}\n".encode(),
        "chunk.png": _png(_chunk(b"SE-7", s.encode())),  # Pillow quotes a bad chunk's name
        "damaged.png": _png(text_chunk, cut_data, _chunk(b"IEND", b"")),  # load() fails
        "text.npy": f"{s}\n".encode(),
        "header.npy": _npy(f"{{'descr': '{s}', {NPY_TAIL}}}"),
        "fields.npy": _npy(f"{{'descr': [('{s}', '<f8')], {NPY_TAIL}}}"),
    }


def grasp_files() -> dict[str, bytes]:
    """Grasp files for ``check --grasps``, JSON, JSON Lines and CSV."""
    s = SECRET
    csv_head = "grasp,x,y,nx,ny\n"
    return {
        "first-line.json": f"{s}\n".encode(),
        "unknown-key.json": json.dumps([{**G2, s: 1}, ONE_CONTACT]).encode(),
        "string-coordinate.json": json.dumps([{**G2, "points": [[0, 0], [s, 0]]}]).encode(),
        "string-mu.json": json.dumps([{**G2, "mu": s}]).encode(),
        "object-name.json": json.dumps([{**G2, "name": {s: 1}}]).encode(),
        "contact.json": json.dumps({"contact": s, "grasps": [G2]}).encode(),
        "bad-line.jsonl": (json.dumps(G2) + f"\n{s}\n").encode(),
        "first-line.csv": f"{s}\n0,0,0,1,0\n".encode(),
        "bad-cell.csv": f"{csv_head}a,0,0,1,0\na,1,{s},-1,0\n".encode(),
        "bad-mu.csv": f"grasp,x,y,nx,ny,mu\na,0,0,1,0,{s}\na,1,0,-1,0,\n".encode(),
    }


def named_grasp_files() -> dict[str, bytes]:
    """Grasp files whose refused grasp is named by the secret (shown as a token at most)."""
    s = SECRET
    head = "grasp,x,y,nx,ny\n"
    return {
        "name-one-contact.json": json.dumps([{**ONE_CONTACT, "name": s}]).encode(),
        "name-twice.json": json.dumps([{**G2, "name": s}, {**G2, "name": s}]).encode(),
        "name-zero-normal.json": json.dumps(
            [{**G2, "name": s, "normals": [[0, 0], [-1, 0]]}]
        ).encode(),
        "name-not-consecutive.csv": f"{head}{s},0,0,1,0\nb,0,0,1,0\n{s},1,0,-1,0\n".encode(),
        "name-two-mu.csv": f"{head[:-1]},mu\n{s},0,0,1,0,0.2\n{s},1,0,-1,0,0.3\n".encode(),
    }


def jaw_files() -> dict[str, bytes]:
    """Jaw grasp files for ``mesh check box --grasp-file``."""
    s = SECRET
    return {
        "first-line.json": f"{s}\n".encode(),
        "bad-json.json": f'{{"grasps": [{{"point": [0, 0, {s}]}}]}}'.encode(),
        "unknown-key.json": json.dumps({"grasps": [{**JAW, s: 1, "axis": [1, 0]}]}).encode(),
        "string-vector.json": json.dumps({"grasps": [{**JAW, "point": [s, 0, 0]}]}).encode(),
        "top-key.json": json.dumps({s: [JAW]}).encode(),
    }


def mesh_files() -> dict[str, bytes]:
    """Mesh files for ``mesh info``: a bad vertex or face line, a bad header, under each suffix."""
    s = SECRET
    ply_head = "\n".join(PLY_HEAD) + "\n"
    ply_body = f"0 0 0\n1 {s} 0\n0 1 0\n0 0 1\n{TET_FACES}"
    glb_json = b"glTF\x02\x00\x00\x00" + struct.pack("<III", 40, 20, 0x4E4F534A)
    return {
        "first-line.obj": f"{s}\n".encode(),
        "bad-vertex.obj": TET.replace("v 1 0 0", f"v 1 {s} 0").encode(),
        "bad-face.obj": (TET + f"f 1 2 {s}\n").encode(),
        "first-line.off": f"{s}\n".encode(),
        "bad-vertex.off": f"OFF\n4 4 0\n{ply_body}".encode(),
        "first-line.stl": f"solid {s}\nfacet normal 0 0 1\nouter loop\nvertex 0 0 {s}\n".encode(),
        "first-line.ply": f"{s}\n".encode(),
        "bad-property.ply": ply_head.replace("property float z", f"property {s} z").encode(),
        "bad-vertex.ply": (ply_head + ply_body).encode(),
        "texture.ply": ply_head.replace(
            "end_header", f"comment TextureFile {s}\nend_header"
        ).encode(),
        "extension.glb": _glb_extension(s),
        "json.glb": glb_json + f'{{"{s}": 1}}'.encode(),  # the chunk's length is wrong too
        "buffer-uri.glb": _glb({"buffers": [{"uri": f"{s}.bin", "byteLength": 4}]}),
    }


def _glb_extension(name: str) -> bytes:
    """A GLB whose positions an unknown extension ``name`` was to decode: trimesh *logs* the
    extension's name (a warning on stderr, unless muted) and reads zeros (a flat mesh)."""
    indices = struct.pack("<3I", 0, 1, 2)
    primitive = {"attributes": {"POSITION": 0}, "indices": 1, "extensions": {name: {}}}
    doc = {
        "meshes": [{"primitives": [primitive]}],
        "buffers": [{"byteLength": len(indices)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(indices)}],
        "accessors": [
            {"componentType": 5126, "count": 3, "type": "VEC3"},  # no bufferView: a placeholder
            {"bufferView": 0, "componentType": 5125, "count": 3, "type": "SCALAR"},
        ],
    }
    return _glb(doc, indices)


#: Every kind of file a link may pretend to be, and the command that reads it.
LINK_KINDS = {
    ".json": ["info"],
    ".csv": ["info"],
    ".svg": ["info"],
    ".png": ["info"],
    ".npy": ["info"],
    "grasps.json": ["check", "--angle", "20", "--grasps"],
    "grasps.jsonl": ["check", "--angle", "20", "--grasps"],
    "grasps.csv": ["check", "--angle", "20", "--grasps"],
    "jaw.json": ["mesh", "check", "box", "--angle", "20", "--grasp-file"],
    ".obj": ["mesh", "info"],
    ".off": ["mesh", "info"],
    ".stl": ["mesh", "info"],
    ".ply": ["mesh", "info"],
    ".glb": ["mesh", "info"],
}

#: What a secret file a link points at may look like: a line, key=value pairs, CSV-like.
SECRET_TEXTS = {
    "plain": f"{SECRET}\n",
    "ini": f"[default]\naws_secret_access_key = {SECRET}\nregion = x\n",
    "csv": f"user,{SECRET}\nother,{SECRET}\n",
}


def _glb(doc: dict, binary: bytes = b"") -> bytes:
    """A GLB file: the 12-byte header, a JSON chunk and (when given) a binary chunk."""
    js = json.dumps({"asset": {"version": "2.0"}, **doc}).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js
    if binary:
        binary += b"\0" * (-len(binary) % 4)
        body += struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


# --------------------------------------------------------------------------------------
# Running the CLI: every file of a family in one process per command
# --------------------------------------------------------------------------------------


def run_cli(args: list[str | os.PathLike[str]], tmp_path: Path):
    """``python -m dualgrasp ARGS`` through the hostile harness (memory and time bounded)."""
    return run_hostile([str(a) for a in args], watch=tmp_path)


def assert_refused_quietly(r, *, token_allowed: bool = False) -> None:
    """Exit 2, one line on stderr, and none of the secret on stdout or stderr.

    ``token_allowed``: the message may show the secret as a token (its first 15 characters
    and "…"), no more.
    """
    assert not r.timed_out
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert r.one_line, r.stderr
    streams = r.stdout + r.stderr
    if token_allowed:
        assert not leaked_beyond_token(streams), streams
    else:
        assert not leaked(streams), streams


def _cases(files: dict[str, bytes], command: list[str]) -> list[tuple[str, bytes, list[str]]]:
    return [(name, data, command) for name, data in sorted(files.items())]


CASES = (
    _cases(shape_files(), ["info"])
    + _cases(grasp_files(), ["check", "--angle", "20", "--grasps"])
    + _cases(jaw_files(), ["mesh", "check", "box", "--angle", "20", "--grasp-file"])
    + _cases(mesh_files(), ["mesh", "info"])
)


def _in_process(name: str, data: bytes, command: list[str], tmp_path: Path, capsys) -> str:
    """Run ``command FILE`` in this process (fast); return stdout + stderr, assert one line."""
    from dualgrasp.cli import main

    f = tmp_path / name
    f.write_bytes(data)
    rc = main([*command, str(f)])
    out = capsys.readouterr()
    lines = [ln for ln in out.err.splitlines() if ln.strip()]
    assert rc == 2, (name, rc, out.err)
    assert len(lines) == 1 and "Traceback" not in out.err, (name, out.err)
    assert "internal error" not in out.err, (name, out.err)
    return out.out + out.err


#: Cases whose message names a thing by its token (a tag, an entity, an element's id, the
#: bad word of a path's data): the secret may show as the token's 15 characters and "…",
#: never more.
TOKEN_SHOWN = {"root-tag.svg", "entity.svg", "cycle.svg", "bow-tie.svg", "contact.json", "bad-path.svg"}  # fmt: skip
#: Cases whose message names an unknown key by its token (issue 26: an unknown key is an
#: error naming it; grasp files first, then shape files and jaw-grasp files, each of which
#: refuses unknown keys since stop 47), beside a file that is otherwise well formed.
KEY_TOKEN_SHOWN = {"unknown-key.json", "top-key.json"}


def token_shown(name: str, command: list[str]) -> bool:
    """True when the case's message may show the secret's token (and no more)."""
    return (
        name in TOKEN_SHOWN
        or (command[0] != "mesh" or "--grasp-file" in command)
        and name in KEY_TOKEN_SHOWN
    )


@pytest.mark.parametrize(("name", "data", "command"), CASES, ids=[f"{c[2][0]}-{c[0]}" for c in CASES])  # fmt: skip
def test_malformed_files_are_refused_without_their_content(name, data, command, tmp_path, capsys):
    streams = _in_process(name, data, command, tmp_path, capsys)
    assert SECRET not in streams, streams
    if token_shown(name, command):
        assert token(SECRET) in streams and not leaked_beyond_token(streams), streams
    else:
        assert not leaked(streams), streams
    assert name in streams  # the message names the file


NAMED = _cases(named_grasp_files(), ["check", "--angle", "20", "--grasps"])


@pytest.mark.parametrize(("name", "data", "command"), NAMED, ids=[c[0] for c in NAMED])
def test_a_grasp_named_by_a_secret_shows_only_its_token(name, data, command, tmp_path, capsys):
    streams = _in_process(name, data, command, tmp_path, capsys)
    assert SECRET not in streams and not leaked_beyond_token(streams), streams


def test_an_unknown_kind_shows_only_its_token(tmp_path, capsys):
    data = json.dumps({"kind": SECRET, "a": 1, "b": 1}).encode()
    streams = _in_process("kind.json", data, ["info"], tmp_path, capsys)
    assert "unknown kind 'SECRET-7f3a9c-T…'" in streams and not leaked_beyond_token(streams)


#: Runs the CLI's ``main`` on each (command, file) of argv's JSON in one process, with the
#: CLI's own logging to stderr, and prints {file: [status, stdout, stderr]} as JSON: every
#: case's stderr at the descriptor, so a log line from a parser (trimesh warns) is caught too.
_RUN_ALL = """
import contextlib, io, json, os, sys, tempfile
from dualgrasp.cli import main
out = {}
for command, path in json.loads(sys.argv[1]):
    with tempfile.TemporaryFile() as err, contextlib.redirect_stdout(io.StringIO()) as text:
        sys.stderr.flush()
        saved = os.dup(2)
        os.dup2(err.fileno(), 2)
        try:
            rc = main([*command, path])
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
        err.seek(0)
        out[path] = [rc, text.getvalue(), err.read().decode("utf-8", "replace")]
print(json.dumps(out))
"""


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_every_case_in_a_cli_process_discloses_nothing(tmp_path):
    # the process-level promise (the CLI's logging set up as it is for users, stderr at the
    # descriptor) for every case of every family, in one process to keep the suite fast
    cases, expected = [], {}
    for name, data, command in CASES + NAMED:
        f = tmp_path / f"{command[0]}-{name}"
        f.write_bytes(data)
        cases.append([command, str(f)])
        expected[str(f)] = token_shown(name, command) or name in named_grasp_files()
    proc = subprocess.run(
        [sys.executable, "-c", _RUN_ALL, json.dumps(cases)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert proc.returncode == 0 and not leaked(proc.stderr), proc.stderr[-2000:]
    results = json.loads(proc.stdout)
    for path, (rc, out, err) in results.items():
        lines = [ln for ln in err.splitlines() if ln.strip()]
        assert rc == 2 and len(lines) == 1 and "internal error" not in err, (path, rc, err)
        shown = leaked_beyond_token(out + err) if expected[path] else leaked(out + err)
        assert not shown, (path, out + err)


def test_the_hostile_harness_sees_nothing_disclosed(tmp_path):
    # two cases through tests/hostile.py (memory and time bounded, nothing else changed)
    for name, files, command in (("bad-cell.csv", grasp_files(), ["check", "--angle", "20", "--grasps"]),
                                 ("bad-vertex.ply", mesh_files(), ["mesh", "info"])):  # fmt: skip
        f = tmp_path / name
        f.write_bytes(files[name])
        assert_refused_quietly(run_cli([*command, f], tmp_path))


@pytest.mark.parametrize("kind", sorted(LINK_KINDS))
def test_a_link_to_a_secret_file_is_not_echoed(kind, tmp_path, capsys):
    # a link named like an input file pointing at a secret text file, in each secret layout
    from dualgrasp.cli import main

    command = LINK_KINDS[kind]
    for label, text in SECRET_TEXTS.items():
        secret = tmp_path / f"secret-{label}.txt"
        secret.write_text(text)
        link = tmp_path / (f"link-{label}{kind}" if kind.startswith(".") else f"{label}-{kind}")
        link.symlink_to(secret)
        rc = main([*command, str(link)])
        out = capsys.readouterr()
        lines = [ln for ln in out.err.splitlines() if ln.strip()]
        assert rc == 2 and len(lines) == 1, (kind, label, rc, out.err)
        assert not leaked(out.out + out.err), (kind, label, out.out + out.err)


def test_a_link_to_a_secret_file_in_a_subprocess(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text(SECRET_TEXTS["csv"])
    (tmp_path / "link.csv").symlink_to(secret)
    assert_refused_quietly(run_cli(["info", tmp_path / "link.csv"], tmp_path))


def test_the_planar_audit_stores_no_secret(tmp_path):
    # a task that fails to load is recorded with its InputError's message: it must hold no
    # more of the file than any other message (the record is kept, and may be shared)
    # two secrets: the audit runs each distinct content once
    for kind, label in ((".json", "ini"), (".csv", "csv")):
        secret = tmp_path / f"secret-{label}.txt"
        secret.write_text(SECRET_TEXTS[label])
        (tmp_path / f"SECRETLINK{kind}").symlink_to(secret)
    out = tmp_path / "RES"
    args = ["audit", tmp_path / "SECRETLINK.json", tmp_path / "SECRETLINK.csv", "--angle", "30",
            "--samples", "8", "--methods", "dual,closed_form", "--workers", "1", "--out", out]  # fmt: skip
    r = run_hostile([str(a) for a in args], watch=None, timeout=120)
    assert not r.timed_out and not leaked(r.stdout + r.stderr), r.stdout + r.stderr
    files = [p for p in out.rglob("*") if p.is_file()]
    assert files, "the audit wrote no record"
    records = []
    for p in files:
        text = p.read_bytes().decode("utf-8", "replace")
        assert not leaked(text), (p, text[:500])
        if p.parent.name == "tasks":
            records.append(json.loads(text))
    # both tasks failed to load and were recorded, with the sanitised message
    messages = sorted(r["error"]["message"] for r in records if r.get("error"))
    assert len(messages) == 2 and all("malformed" in m for m in messages), messages


# --------------------------------------------------------------------------------------
# The helpers, in process
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("polgon", "polgon"),
        ("x" * 16, "x" * 16),
        ("x" * 17, "x" * 15 + "…"),
        (SECRET, "SECRET-7f3a9c-T…"),
        ("a\nb\tc\x1b[2J", "a\\nb\\tc\\x1b[2J"),
        ("\u202egnp.exe", "\\u202egnp.exe"),
        ("\x00" * 10, "\\x00\\x00\\x00…"),  # cut between escapes, never inside one
        (None, "None"),
        ([1, 2], "[1, 2]"),
    ],
)
def test_token_escapes_and_cuts(value, expected):
    t = token(value)
    assert t == expected and len(t) <= 16 and t.isprintable()


def test_token_of_a_huge_value_is_cheap_and_short():
    assert token("y" * 10_000_000) == "y" * 15 + "…"
    assert token("a\x1bb" * 1000, limit=None) == "a\\x1bb" * 1000


def test_every_message_is_one_printable_line():
    # a path typed on the command line with a line break or an escape sequence cannot
    # forge a second line or drive the terminal: DualGraspError escapes its message
    exc = InputError("evil\n\x1b[31mname.json: no such file")
    assert str(exc) == "evil\\n\\x1b[31mname.json: no such file" and str(exc).isprintable()
    assert str(InputError(str(exc))) == str(exc)  # idempotent (a message wrapped again)


def test_json_problem_quotes_nothing():
    doc = '{"a": 1,\n "' + SECRET + '": ]}'
    with pytest.raises(json.JSONDecodeError) as info:
        json.loads(doc)
    text = json_problem(info.value)
    assert text.startswith("line 2, column ") and not leaked(text)


# --------------------------------------------------------------------------------------
# Item 4: textures and materials are never decoded
# --------------------------------------------------------------------------------------

#: A tiny real EPS drawing: Pillow opens it as EPS and, to decode it, runs Ghostscript.
EPS = b"""%!PS-Adobe-3.0 EPSF-3.0
%%BoundingBox: 0 0 2 2
%%EndComments
newpath 0 0 moveto 2 0 lineto 2 2 lineto closepath fill
showpage
%%EOF
"""


def _box() -> tuple[np.ndarray, np.ndarray]:
    """The vertices and faces of a unit cube (12 triangles)."""
    import trimesh

    box = trimesh.creation.box()
    return np.asarray(box.vertices), np.asarray(box.faces)


def textured_obj(folder: Path) -> Path:
    """An OBJ with texture coordinates whose material library names an EPS texture."""
    v, f = _box()
    (folder / "tex.eps").write_bytes(EPS)
    (folder / "box.mtl").write_text("newmtl skin\nKd 1 1 1\nmap_Kd tex.eps\n")
    lines = ["mtllib box.mtl", "usemtl skin"]
    lines += [f"v {x} {y} {z}" for x, y, z in v]
    lines += [f"vt {k % 2} {(k // 2) % 2}" for k in range(len(v))]
    lines += ["f " + " ".join(f"{i + 1}/{i + 1}" for i in t) for t in f]
    path = folder / "box.obj"
    path.write_text("\n".join(lines) + "\n")
    return path


def textured_ply(folder: Path) -> Path:
    """An ASCII PLY with per-face texture coordinates whose header names an EPS texture."""
    v, f = _box()
    (folder / "tex.eps").write_bytes(EPS)
    lines = ["ply", "format ascii 1.0", "comment TextureFile tex.eps", f"element vertex {len(v)}",
             "property float x", "property float y", "property float z", f"element face {len(f)}",
             "property list uchar int vertex_indices", "property list uchar float texcoord",
             "end_header"]  # fmt: skip
    lines += [" ".join(map(str, p)) for p in v]
    lines += ["3 " + " ".join(map(str, t)) + " 6 0 0 1 0 0 1" for t in f]
    path = folder / "box.ply"
    path.write_text("\n".join(lines) + "\n")
    return path


def textured_glb(folder: Path, image: bytes = EPS, mime: str = "image/png") -> Path:
    """A GLB cube whose material's base colour texture is ``image``, embedded in the binary
    chunk (a glTF may claim any MIME type: Pillow goes by the bytes)."""
    v, f = _box()
    pos = v.astype("<f4")
    idx = f.astype("<u4").reshape(-1)
    uv = np.zeros((len(pos), 2), dtype="<f4")
    views, blobs, offset = [], [], 0
    for blob in (pos.tobytes(), idx.tobytes(), uv.tobytes(), image):
        blob += b"\0" * (-len(blob) % 4)
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob)})
        blobs.append(blob)
        offset += len(blob)
    binary = b"".join(blobs)
    doc = {
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "indices": 1, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0}],
        "images": [{"bufferView": 3, "mimeType": mime}],
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": views,
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
             "min": pos.min(0).tolist(), "max": pos.max(0).tolist()},
            {"bufferView": 1, "componentType": 5125, "count": len(idx), "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5126, "count": len(uv), "type": "VEC2"},
        ],
    }  # fmt: skip
    path = folder / "box.glb"
    path.write_bytes(_glb(doc, binary))
    return path


def _png_image() -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.new("RGB", (2, 2), (255, 0, 0)).save(buf, format="PNG")
    return buf.getvalue()


@pytest.fixture
def fake_gs(tmp_path: Path) -> tuple[dict[str, str], Path]:
    """An environment whose PATH starts with a ``gs`` that writes a marker file when run."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    marker = tmp_path / "GHOSTSCRIPT-RAN"
    gs = bin_dir / "gs"
    gs.write_text(f'#!/bin/sh\necho "$@" > "{marker}"\nexit 1\n')
    gs.chmod(0o755)
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"}
    return env, marker


MAKERS = {"obj": textured_obj, "ply": textured_ply, "glb": textured_glb}


@pytest.mark.parametrize("fmt", sorted(MAKERS))
def test_textures_are_never_decoded(fmt, tmp_path, fake_gs):
    env, marker = fake_gs
    folder = tmp_path / "mesh"
    folder.mkdir()
    path = MAKERS[fmt](folder)
    proc = subprocess.run(
        [sys.executable, "-m", "dualgrasp", "mesh", "info", str(path), "--json"],
        capture_output=True, text=True, env=env, timeout=60,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    info = json.loads(proc.stdout)
    assert info["faces"] == 12 and info["watertight"], info
    assert not marker.exists(), f"Ghostscript ran: {marker.read_text()}"
    assert proc.stderr.strip() == "", proc.stderr


def test_no_image_is_opened_while_loading_meshes(tmp_path, fake_gs):
    # PIL.Image itself is imported by trimesh on import; Image.open imports its format
    # plugins (PngImagePlugin, EpsImagePlugin, ...), so none loaded means no image opened
    env, marker = fake_gs
    paths = [textured_obj(tmp_path), textured_ply(tmp_path), textured_glb(tmp_path)]
    glb_png = tmp_path / "png"
    glb_png.mkdir()
    paths.append(textured_glb(glb_png, _png_image()))
    code = (
        "import sys\n"
        "import dualgrasp.mesh.load as L\n"
        f"faces = [len(L.load_mesh(p).mesh.faces) for p in {[str(p) for p in paths]!r}]\n"
        "plugins = [m for m in sys.modules if m.startswith('PIL.') and m.endswith('ImagePlugin')]\n"
        "print(faces, sorted(plugins))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "[12, 12, 12, 12] []", proc.stdout
    assert not marker.exists()


def test_referenced_files_are_never_opened(tmp_path):
    # a glTF buffer named by URI is refused, not read (it could be any file on the disk)
    (tmp_path / "other.bin").write_bytes(b"\0" * 64)
    f = tmp_path / "uri.glb"
    f.write_bytes(_glb({"buffers": [{"uri": "other.bin", "byteLength": 64}]}))
    from dualgrasp.mesh.load import load_mesh

    with pytest.raises(InputError, match="refers to another file"):
        load_mesh(f)
