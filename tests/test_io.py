"""Reading shapes and contact pairs from files, and every bad input's message."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dualgrasp.errors import ContactError, InputError, ShapeError
from dualgrasp.io.files import load_shape, read_contact_pairs


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_json_polygon_with_start(tmp_path):
    p = write(tmp_path, "q.json", json.dumps({
        "name": "quad", "kind": "polygon",
        "vertices": [[0, 6.8707], [0, 3.3166], [4.2417, 2.5158], [6.0722, 7.5428]], "start": 1.8707,
    }))  # fmt: skip
    sh = load_shape(p)
    assert sh.name == "quad"
    assert sh.point(0.0) == pytest.approx([0.0, 5.0])
    assert sh.corners == pytest.approx([1.6834, 6.0000, 11.3499, 17.4592], abs=1e-4)


def test_json_smooth_kinds(tmp_path):
    e = load_shape(
        write(tmp_path, "e.json", '{"kind": "ellipse", "a": 2, "b": 1, "center": [1, 1]}')
    )
    assert e.centroid == pytest.approx([1.0, 1.0])
    s = load_shape(write(tmp_path, "s.json", '{"kind": "superellipse", "a": 1, "b": 1, "n": 2}'))
    assert s.perimeter == pytest.approx(2 * np.pi)
    sp = load_shape(
        write(tmp_path, "sp.json", '{"kind": "spline", "points": [[1,0],[0,1],[-1,0],[0,-1]]}')
    )
    assert sp.kind == "spline" and sp.corners.size == 0


def test_csv_polygon_with_header_and_clockwise(tmp_path):
    sh = load_shape(write(tmp_path, "sq.csv", "x,y\n0,0\n0,1\n1,1\n1,0\n"))
    assert sh.reoriented and sh.area == pytest.approx(1.0)
    assert sh.name == "sq"


@pytest.mark.parametrize(
    ("name", "text", "error", "message"),
    [
        (
            "a.json",
            '{"kind": "polygon", "vertices": [[0,0],[1,0]]}',
            ShapeError,
            "at least 3 distinct",
        ),
        (
            "b.json",
            '{"kind": "polygon", "vertices": [[0,0],[1,0],[1,0],[0,1]]}',
            ShapeError,
            "repeated consecutive",
        ),
        (
            "c.json",
            '{"kind": "polygon", "vertices": [[0,0],[2,2],[2,0],[0,2]]}',
            ShapeError,
            "self-intersection",
        ),
        ("d.json", '{"kind": "polygon", "vertices": [[0,0],[1,1],[2,2]]}', ShapeError, "zero area"),
        (
            "e.json",
            '{"kind": "polygon", "vertices": [[0,0],[1,NaN],[0,1]]}',
            ShapeError,
            "non-finite",
        ),
        (
            "e2.json",
            '{"kind": "polygon", "vertices": [[0,0],[1,1e999],[0,1]]}',
            ShapeError,
            "non-finite",
        ),
        (
            "f.json",
            '{"kind": "hexagram", "vertices": [[0,0],[1,0],[0,1]]}',
            ShapeError,
            "unknown kind",
        ),
        (
            "g.json",
            '{"kind": "polygon", "vertices": [[0,0],[1,0],[0,1]',
            InputError,
            "malformed JSON",
        ),
        ("h.json", '{"kind": "polygon"}', ShapeError, 'missing "vertices"'),
        (
            "i.json",
            '{"kind": "polygon", "vertices": "abc"}',
            ShapeError,
            "list of \\[x, y\\] pairs",
        ),
        ("j.json", "[1, 2, 3]", ShapeError, "top level must be a JSON object"),
        ("k.json", '{"kind": "ellipse", "a": -1, "b": 1}', ShapeError, "a must be positive"),
        ("l.csv", "0,0\n1,zero\n0,1\n", InputError, "line 2"),
        ("m.csv", "0,0,1\n1,0\n0,1\n", InputError, "malformed CSV at line 1"),
        ("n.csv", "", InputError, "no vertices"),
        ("o.csv", "0,0\n1,inf\n0,1\n", ShapeError, "non-finite"),
        ("p.xyz", "0,0\n", InputError, "unknown shape file type"),
    ],
)
def test_bad_shape_files(tmp_path, name, text, error, message):
    path = write(tmp_path, name, text)
    with pytest.raises(error, match=message) as info:
        load_shape(path)
    assert str(path) in str(info.value) or name.endswith(".xyz")


def test_missing_file_and_binary_file(tmp_path):
    with pytest.raises(InputError, match="no built-in shape or file"):
        load_shape(tmp_path / "missing.json")
    p = tmp_path / "bin.json"
    p.write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(InputError, match="not UTF-8"):
        load_shape(p)


def test_contact_pairs_are_normalised(tmp_path):
    p = write(tmp_path, "c.csv", "x1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,0,2,0,1,0,-3,0\n")
    cp = read_contact_pairs(p)
    assert cp.n1.tolist() == [[1.0, 0.0]] and cp.n2.tolist() == [[-1.0, 0.0]]


@pytest.mark.parametrize(
    ("text", "error", "message"),
    [
        ("x1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,0,0,0,1,0,-1,0\n", ContactError, "zero normal at line 2"),
        ("x1,y1,nx1,ny1,x2,y2\n0,0,1,0,1,0\n", InputError, "missing nx2,ny2"),
        ("x1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,0,1,0,1,0,-1\n", InputError, "line 2"),
        ("x1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,0,1,0,1,nan,-1,0\n", ContactError, "non-finite"),
        ("x1,y1,nx1,ny1,x2,y2,nx2,ny2\n", InputError, "no pairs"),
    ],
)
def test_bad_contact_files(tmp_path, text, error, message):
    with pytest.raises(error, match=message):
        read_contact_pairs(write(tmp_path, "bad.csv", text))


def test_reference_contact_file_reads(reference_dir):
    cp = read_contact_pairs(reference_dir / "l-shape-pairs.csv")
    assert len(cp) == 600
    assert np.allclose(np.linalg.norm(cp.n1, axis=1), 1.0)


def test_files_with_a_byte_order_mark_read(tmp_path):
    # Spreadsheets write a UTF-8 byte-order mark before the header.
    p = tmp_path / "pairs.csv"
    p.write_bytes(b"\xef\xbb\xbfx1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,0,1,0,1,0,-1,0\n")
    assert len(read_contact_pairs(p)) == 1
    s = tmp_path / "tri.csv"
    s.write_bytes(b"\xef\xbb\xbfx,y\n0,0\n1,0\n0,1\n")
    assert load_shape(s).area == pytest.approx(0.5)
