"""Hostile inputs (issue 14, bounds and numbers): every input has a cost bound, checked first.

Each family is generated, not listed: nested ``<use>`` at depths 1..8 and several fan-outs,
path segment counts around the cap, images around the pixel cap, each wrong format under each
extension, each kind of non-regular file, JSON depth around the limit, each numeric field at
its overflow and underflow edges, each command's ``--samples`` at its edge. Fine-grained edges
(just under accepted, just over refused) run in-process, with the cap lowered where the real
one would make the accepted case slow; the CLI's promise (one line on stderr, exit 2, inside
the memory and time limit of :mod:`hostile`, nothing outside ``--out`` changed) runs in a
subprocess on the cases of the issue and one of each family.
"""

from __future__ import annotations

import io
import json
import os
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from hostile import run_hostile

from dualgrasp import config
from dualgrasp.dual import gsi
from dualgrasp.errors import InputError, ShapeError
from dualgrasp.geometry import contacts, shapes
from dualgrasp.io import files, mask, svg

SVG_NS = 'xmlns="http://www.w3.org/2000/svg"'
#: Numpy's warnings are errors in every subprocess run here: none may reach the user.
STRICT = {"PYTHONWARNINGS": "error::RuntimeWarning"}


def refused(tmp_path: Path, *args: object, fragments: tuple[str, ...] = ()):
    """Run the CLI on hostile input; assert the one-line refusal, exit 2, bounded, nothing changed.

    Bounded means within :mod:`hostile`'s memory limit and its hang guard (a timeout far
    above any refusal): no wall-clock budget is asserted here, the machines are shared (the
    time a refusal takes is the bench's to measure, issue 27).
    """
    r = run_hostile([str(a) for a in args], watch=tmp_path, env=STRICT)
    r.assert_refused(*fragments)
    assert "Warning" not in r.stderr, r.stderr
    return r


# --------------------------------------------------------------------------------------
# SVG: <use> expansion, nesting, segments
# --------------------------------------------------------------------------------------


def nested_use(depth: int, fan: int) -> str:
    """A square under ``depth`` levels of groups, each holding ``fan`` uses of the level below."""
    defs = ['<rect id="r0" width="1" height="1"/>']
    for k in range(1, depth + 1):
        uses = "".join(f'<use href="#r{k - 1}" x="{2 * i}"/>' for i in range(fan))
        defs.append(f'<g id="r{k}">{uses}</g>')
    return f'<svg {SVG_NS}><defs>{"".join(defs)}</defs><use href="#r{depth}"/></svg>'


def expanded_elements(depth: int, fan: int) -> int:
    """Elements after expansion, in closed form: E0 = 1, Ek = 1 + fan (1 + E(k-1))."""
    e = [1]
    for _ in range(depth):
        e.append(1 + fan * (1 + e[-1]))
    defs = 1 + sum(e)  # <defs> holds every level once, unexpanded
    return 1 + defs + (1 + e[depth])  # <svg>, <defs>, the top <use> and its copy


@pytest.mark.parametrize("depth", range(1, 9))
@pytest.mark.parametrize("fan", [1, 3, 10])
def test_use_expansion_is_counted_and_capped_at_its_edge(depth, fan, monkeypatch):
    data = nested_use(depth, fan).encode()
    n = expanded_elements(depth, fan)
    monkeypatch.setattr(config, "MAX_SVG_SEGMENTS", 10**12)  # this test is about elements
    monkeypatch.setattr(config, "MAX_SVG_ELEMENTS", n)  # exactly at the cap: accepted
    svg.check_svg_xml(data, "u.svg")
    monkeypatch.setattr(config, "MAX_SVG_ELEMENTS", n - 1)  # one over: refused, with the count
    with pytest.raises(
        InputError, match=rf"u.svg: refused: .* at least {n:,} elements \(the cap is {n - 1:,}\)"
    ):
        svg.check_svg_xml(data, "u.svg")


@pytest.mark.parametrize("levels", [1, 4, config.MAX_SVG_USE_DEPTH, config.MAX_SVG_USE_DEPTH + 1])
def test_use_depth_cap(levels):
    # nested_use(d) chains d groups' uses under the top <use>: d + 1 levels of references.
    data = nested_use(levels - 1, 1).encode()
    if levels <= config.MAX_SVG_USE_DEPTH:
        svg.check_svg_xml(data, "d.svg")
    else:
        with pytest.raises(
            InputError, match=f"<use> references nested at least {levels} deep \\(the cap is 16\\)"
        ):
            svg.check_svg_xml(data, "d.svg")


@pytest.mark.parametrize(
    "body",
    [
        '<g id="a"><rect width="1" height="1"/><use href="#a"/></g>',  # a group using itself
        '<use id="a" href="#b"/><use id="b" href="#a"/>',  # two uses of each other
        '<g id="a"><g><use href="#a"/></g></g>',  # through a child
    ],
)
def test_use_cycles_refused(body):
    with pytest.raises(InputError, match="a <use> reference cycle"):
        svg.check_svg_xml(f"<svg {SVG_NS}>{body}</svg>".encode(), "c.svg")


@pytest.mark.parametrize("levels", [svg.MAX_NESTING - 1, svg.MAX_NESTING + 1])
def test_element_nesting_cap(levels):
    data = f"<svg {SVG_NS}>{'<g>' * (levels - 1)}{'</g>' * (levels - 1)}</svg>".encode()
    if levels <= svg.MAX_NESTING:
        svg.check_svg_xml(data, "n.svg")
    else:
        with pytest.raises(InputError, match=f"nested more than {svg.MAX_NESTING} deep"):
            svg.check_svg_xml(data, "n.svg")


def polyline_path(n: int) -> str:
    """A closed path of ``n`` straight segments (a staircase-free convex polygon)."""
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    xy = np.stack([50 + 40 * np.cos(t), 50 + 40 * np.sin(t)], -1)
    return "M " + " ".join(f"{x:.6f} {y:.6f}" for x, y in xy) + " Z"


@pytest.mark.parametrize("cap", [50, 200])
def test_segment_cap_before_parsing_at_its_edge(cap, monkeypatch, tmp_path):
    monkeypatch.setattr(config, "MAX_SVG_SEGMENTS", cap)
    ok = tmp_path / "ok.svg"
    ok.write_text(f'<svg {SVG_NS}><path d="{polyline_path(cap)}"/></svg>')
    assert len(svg.load_svg(ok).vertices) == cap
    over = tmp_path / "over.svg"
    over.write_text(f'<svg {SVG_NS}><path d="{polyline_path(cap + 1)}"/></svg>')
    with pytest.raises(
        InputError, match=f"at least {cap + 1:,} path segments .*the cap is {cap:,}"
    ):
        svg.load_svg(over)
    # <use> multiplies segments too: two copies of the accepted path pass the cap.
    twice = tmp_path / "twice.svg"
    twice.write_text(
        f'<svg {SVG_NS}><defs><path id="p" d="{polyline_path(cap // 2 + 1)}"/></defs>'
        '<use href="#p"/></svg>'
    )
    with pytest.raises(InputError, match="path segments after <use> expansion"):
        svg.load_svg(twice)


@pytest.mark.parametrize("cap", [60, 150])
def test_straight_segments_count_against_the_vertex_cap(cap, monkeypatch, tmp_path):
    # The exact cap of the outline (after parsing), straight edges counted like curve pieces.
    monkeypatch.setattr(svg, "MAX_VERTICES", cap)
    ok = tmp_path / "ok.svg"
    ok.write_text(f'<svg {SVG_NS}><path d="{polyline_path(cap)}"/></svg>')
    assert len(svg.load_svg(ok).vertices) == cap
    over = tmp_path / "over.svg"
    over.write_text(f'<svg {SVG_NS}><path d="{polyline_path(cap + 1)}"/></svg>')
    with pytest.raises(InputError, match=f"more than {cap:,} vertices"):
        svg.load_svg(over)


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_cli_svg_bombs_refused_fast(tmp_path):
    """The issue's instances, at the real caps: 10^7 rectangles from 2 KB; 2,000,000 segments."""
    bomb = tmp_path / "bomb.svg"
    bomb.write_text(nested_use(7, 10))
    assert bomb.stat().st_size < 3000
    refused(tmp_path, "info", bomb, fragments=("bomb.svg: refused", "elements", "cap is 100,000"))
    deep = tmp_path / "deep.svg"
    deep.write_text(nested_use(20, 1))
    refused(tmp_path, "info", deep, fragments=("nested at least 17 deep",))
    n = 2_000_000
    k = np.arange(n)
    pts = np.stack([k % 1000, k // 1000], -1).astype(np.int64)
    big = tmp_path / "segments.svg"
    big.write_text(f'<svg {SVG_NS}><path d="M ' + " ".join(map(str, pts.ravel())) + ' Z"/></svg>')
    refused(tmp_path, "info", big, fragments=("2,000,000 path segments", "cap is 200,000"))


# --------------------------------------------------------------------------------------
# Masks: pixels before decoding, content and extension together
# --------------------------------------------------------------------------------------


def png_bytes(array: np.ndarray, fmt: str = "PNG", mode: str | None = None) -> bytes:
    from PIL import Image

    img = Image.fromarray(array)
    if mode:
        img = img.convert(mode)
    buf = io.BytesIO()
    img.save(buf, format=fmt)
    return buf.getvalue()


def disk(h: int, w: int) -> np.ndarray:
    yy, xx = np.mgrid[:h, :w]
    return (((yy - h / 2) ** 2 + (xx - w / 2) ** 2) < (min(h, w) / 3) ** 2).astype(np.uint8) * 255


@pytest.mark.parametrize("side", [32, 64])
@pytest.mark.parametrize("suffix", [".png", ".npy"])
def test_pixel_cap_at_its_edge(side, suffix, monkeypatch, tmp_path):
    monkeypatch.setattr(config, "MAX_MASK_PIXELS", side * side)
    for w, ok in ((side, True), (side + 1, False)):
        f = tmp_path / f"m{w}{suffix}"
        if suffix == ".png":
            f.write_bytes(png_bytes(disk(side, w)))
        else:
            np.save(f, disk(side, w) > 0)
        if ok:
            assert mask.load_mask(f).area > 0
        else:
            with pytest.raises(
                InputError,
                match=rf"{w} x {side} = {w * side:,} pixels, more than the {side * side:,}",
            ):
                mask.load_mask(f)


def test_pixel_cap_reads_only_the_header(tmp_path):
    # A header announcing a huge image followed by nothing: refused for its size, not as
    # damaged, so the size was checked before any decoding.
    full = png_bytes(np.zeros((5000, 5000), dtype=np.uint8), mode="1")
    f = tmp_path / "header.png"
    f.write_bytes(full[:200])
    with pytest.raises(InputError, match="image too large: 5000 x 5000"):
        mask.read_mask(f)
    npy = tmp_path / "header.npy"
    npy.write_bytes(_npy_header((100000, 100000)))  # 10^10 booleans announced, none present
    with pytest.raises(InputError, match="image too large: 100000 x 100000"):
        mask.read_mask(npy)


def _npy_header(shape: tuple[int, int]) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": "|b1", "fortran_order": False, "shape": shape}
    )
    return buf.getvalue()  # the magic string and the header


def wrong_formats() -> dict[str, bytes]:
    """One file of each format a mask could be mistaken for (content, not name)."""
    a = disk(16, 16)
    out = {fmt: png_bytes(a, fmt) for fmt in ("GIF", "TIFF", "JPEG", "BMP")}
    out["PostScript"] = b"%!PS-Adobe-3.0 EPSF-3.0\n%%BoundingBox: 0 0 10 10\nshowpage\n"
    out["PDF"] = b"%PDF-1.4\n%%EOF\n"
    npy = io.BytesIO()
    np.save(npy, a)
    out["npy"] = npy.getvalue()
    out["PNG"] = png_bytes(a)
    return out


@pytest.mark.parametrize("suffix", [".png", ".npy"])
@pytest.mark.parametrize("found", ["GIF", "TIFF", "JPEG", "BMP", "PostScript", "PDF", "npy", "PNG"])
def test_each_wrong_format_under_each_extension(found, suffix, tmp_path):
    f = tmp_path / f"x{suffix}"
    f.write_bytes(wrong_formats()[found])
    if (found, suffix) in (("PNG", ".png"), ("npy", ".npy")):
        assert mask.load_mask(f).area > 0
        return
    want = "NumPy .npy array" if suffix == ".npy" else "PNG image"
    with pytest.raises(
        InputError, match=f"x\\{suffix}: a {found} file, but its name says a {want}"
    ):
        mask.read_mask(f)


def test_cli_postscript_named_png_never_runs_ghostscript(tmp_path):
    # A `gs` early on PATH that leaves a mark if anything runs it.
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    mark = tmp_path / "gs-ran"
    gs = bin_dir / "gs"
    gs.write_text(f"#!/bin/sh\ntouch {mark}\n")
    gs.chmod(0o755)
    f = tmp_path / "x.png"
    f.write_bytes(wrong_formats()["PostScript"])
    env = {**STRICT, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}"}
    r = run_hostile(["info", f], watch=tmp_path, env=env)
    r.assert_refused("x.png: a PostScript file, but its name says a PNG image")
    assert not mark.exists()


def test_cli_big_bilevel_png_refused_before_decoding(tmp_path):
    # The 12000 x 12000 bilevel PNG (87 KB) took 5.3 GB: now refused from its header.
    f = tmp_path / "big.png"
    f.write_bytes(png_bytes(np.zeros((12000, 12000), dtype=np.uint8), mode="1"))
    assert f.stat().st_size < 200_000
    refused(tmp_path, "info", f, fragments=("12000 x 12000 = 144,000,000 pixels", "16,777,216"))
    for fmt in ("TIFF",):  # (every format under every extension: in-process above)
        g = tmp_path / f"{fmt}.png"
        g.write_bytes(wrong_formats()[fmt])
        refused(tmp_path, "info", g, fragments=(f"a {fmt} file, but its name says a PNG image",))


# --------------------------------------------------------------------------------------
# Files: regular only, size cap; JSON depth; JSON booleans
# --------------------------------------------------------------------------------------


def non_regular(tmp_path: Path, kind: str, name: str) -> Path:
    p = tmp_path / name
    if kind == "link to /dev/zero":
        p.symlink_to("/dev/zero")
    elif kind == "fifo":
        os.mkfifo(p)
    elif kind == "directory":
        p.mkdir()
    elif kind == "link to a directory":
        (tmp_path / "d").mkdir(exist_ok=True)
        p.symlink_to(tmp_path / "d")
    return p


KINDS = ["link to /dev/zero", "fifo", "directory", "link to a directory"]
SUFFIXES = [".json", ".csv", ".svg", ".png", ".npy"]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("suffix", SUFFIXES)
def test_non_regular_files_refused(kind, suffix, tmp_path):
    p = non_regular(tmp_path, kind, f"x{suffix}")
    with pytest.raises(InputError, match="not a regular file|is a directory"):
        files.load_shape(p)


@pytest.mark.parametrize("kind", ["link to /dev/zero", "fifo"])
def test_cli_non_regular_files_refused_in_one_line(kind, tmp_path):
    shape = non_regular(tmp_path, kind, "x.json")
    refused(tmp_path, "info", shape, fragments=("x.json: not a regular file",))
    pairs = non_regular(tmp_path, kind, "p.csv")
    refused(
        tmp_path,
        "check",
        "--contacts",
        pairs,
        "--angle",
        "30",
        fragments=("p.csv: not a regular file",),
    )


def test_file_size_cap_at_its_edge(tmp_path):
    f = tmp_path / "s.json"
    text = json.dumps({"kind": "ellipse", "a": 2, "b": 1})
    f.write_text(text)
    assert files.read_input_bytes(f, max_bytes=len(text)) == text.encode()
    with pytest.raises(
        InputError,
        match=f"file too large \\({len(text):,} bytes; the limit is {len(text) - 1:,}\\)",
    ):
        files.read_input_bytes(f, max_bytes=len(text) - 1)


@pytest.mark.parametrize(
    "depth",
    [
        1,
        3,
        config.MAX_JSON_DEPTH - 1,
        config.MAX_JSON_DEPTH,
        config.MAX_JSON_DEPTH + 1,
        1000,
        100_000,
    ],
)
def test_json_depth_at_its_edge(depth):
    text = "[" * depth + "]" * depth
    assert files.json_depth(text) == depth
    if depth <= config.MAX_JSON_DEPTH:
        assert files.parse_json(text, "d.json") is not None
    else:
        with pytest.raises(InputError, match="d.json: JSON nested too deeply"):
            files.parse_json(text, "d.json")


def test_json_depth_skips_strings():
    assert files.json_depth('{"name": "[[[{{{", "v": [[0, 1]]}') == 3
    assert files.json_depth(r'["a\"[[", [1]]') == 2


def test_cli_json_nested_100000_deep(tmp_path):
    f = tmp_path / "deep.json"
    f.write_text("[" * 100_000 + "]" * 100_000)
    refused(tmp_path, "info", f, fragments=("deep.json: JSON nested too deeply",))


POLY = {"kind": "polygon", "vertices": [[0, 0], [2, 0], [2, 1], [0, 1]]}
FIELDS = {
    ("polygon", "vertices"): lambda v: {**POLY, "vertices": [[0, 0], [v, 0], [2, 1], [0, 1]]},
    ("polygon", "start"): lambda v: {**POLY, "start": v},
    ("ellipse", "a"): lambda v: {"kind": "ellipse", "a": v, "b": 1},
    ("ellipse", "b"): lambda v: {"kind": "ellipse", "a": 1, "b": v},
    ("ellipse", "center"): lambda v: {"kind": "ellipse", "a": 1, "b": 1, "center": [v, 0]},
    ("ellipse", "rotation_deg"): lambda v: {"kind": "ellipse", "a": 2, "b": 1, "rotation_deg": v},
    ("superellipse", "n"): lambda v: {"kind": "superellipse", "a": 2, "b": 1, "n": v},
    ("spline", "points"): lambda v: {
        "kind": "spline",
        "points": [[2, 0], [0, v], [-2, 0], [0, -1]],
    },
}


@pytest.mark.parametrize("field", list(FIELDS), ids=lambda f: ".".join(f))
@pytest.mark.parametrize("value", [True, False])
def test_json_booleans_are_not_numbers(field, value):
    data = FIELDS[field](value)
    with pytest.raises(ShapeError, match=f'"{field[1]}" holds {str(value).lower()}, not a number'):
        files.shape_from_dict(data)


@pytest.mark.parametrize("field", list(FIELDS), ids=lambda f: ".".join(f))
@pytest.mark.parametrize("value", ["2", "1e3", "x"])
def test_json_strings_are_not_numbers(field, value):
    # "2" is a string in JSON: refused like any string (float() would read it), quoting nothing
    data = FIELDS[field](value)
    with pytest.raises(
        ShapeError, match=f'"{field[1]}" holds a JSON string where a number belongs$'
    ):
        files.shape_from_dict(data)


# --------------------------------------------------------------------------------------
# Numbers: overflow and underflow edges of every numeric field
# --------------------------------------------------------------------------------------

BIG, SMALL = config.MAX_COORDINATE, config.MIN_EXTENT


def square(side: float, at: float = 0.0) -> dict:
    return {
        "kind": "polygon",
        "vertices": [[at, at], [at + side, at], [at + side, at + side], [at, at + side]],
    }


EDGES = [
    # (label, accepted JSON, refused JSON, fragment of the refusal)
    ("coordinate", square(BIG, -BIG / 2), square(2.01 * BIG, -1.005 * BIG), "beyond 1e+50"),
    ("coordinate near 1e308", square(1.0), square(1e308, 0.0), "beyond 1e+50"),
    ("extent", square(SMALL), square(0.99 * SMALL), "below 1e-06"),
    ("extent far from origin", square(1.0, 1e5), square(1.0, 1.01e6), "from the origin"),
    (
        "ellipse a",
        {"kind": "ellipse", "a": SMALL, "b": SMALL},
        {"kind": "ellipse", "a": 0.99 * SMALL, "b": SMALL},
        "a = 9.9e-07 is outside",
    ),
    (
        "ellipse b",
        {"kind": "ellipse", "a": BIG, "b": BIG},
        {"kind": "ellipse", "a": BIG, "b": 1.01 * BIG},
        "b = 1.01e+50 is outside",
    ),
    (
        "ellipse 1e-300/1e300",
        {"kind": "ellipse", "a": 1.0, "b": 1.0},
        {"kind": "ellipse", "a": 1e-300, "b": 1e300},
        "a = 1e-300 is outside",
    ),
    (
        "axis ratio",
        {"kind": "ellipse", "a": 1000.0, "b": 1.0},
        {"kind": "ellipse", "a": 1001.0, "b": 1.0},
        "differ by more than a factor 1000",
    ),
    (
        "superellipse ratio",
        {"kind": "superellipse", "a": 1.0, "b": 1000.0, "n": 4},
        {"kind": "superellipse", "a": 1.0, "b": 1001.0, "n": 4},
        "differ by more than",
    ),
    (
        "superellipse n",
        {"kind": "superellipse", "a": 1e3, "b": 1.0, "n": 100},
        {"kind": "superellipse", "a": 2, "b": 1, "n": 100.5},
        "n = 100.5 is above 100",
    ),
    (
        "superellipse tiny",
        {"kind": "superellipse", "a": SMALL, "b": SMALL, "n": 100},
        {"kind": "superellipse", "a": 1e-300, "b": 1, "n": 100},
        "a = 1e-300 is outside",
    ),
    (
        "centre",
        {"kind": "ellipse", "a": 1, "b": 1, "center": [1e6, 0]},
        {"kind": "ellipse", "a": 1, "b": 1, "center": [1.01e6, 0]},
        "from the origin",
    ),
    (
        "spline",
        {"kind": "spline", "points": [[BIG, 0], [0, BIG], [-BIG, 0], [0, -BIG]]},
        {"kind": "spline", "points": [[1e308, 0], [0, 1], [-1, 0], [0, -1]]},
        "beyond 1e+50",
    ),
]


@pytest.mark.parametrize("label, ok, bad, fragment", EDGES, ids=[e[0] for e in EDGES])
def test_numeric_edges_in_process(label, ok, bad, fragment):
    # The accepted edge computes without overflow or invalid values (gradual underflow to 0
    # is exact enough and numpy never warns about it).
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        s = files.shape_from_dict(ok)
        assert np.isfinite(s.perimeter) and np.isfinite(s.area) and s.area > 0
    with pytest.raises(ShapeError, match=fragment.replace("+", r"\+").replace("(", r"\(")):
        files.shape_from_dict(bad)


@pytest.mark.parametrize(
    "label, ok, bad, fragment",
    [e for e in EDGES if e[0] in ("coordinate", "superellipse n")],
    ids=lambda x: x if isinstance(x, str) else "",
)
def test_cli_numeric_edges_no_warning_ever(label, ok, bad, fragment, tmp_path):
    """The accepted edge runs every command with numpy warnings as errors; the refused one is one line."""
    good = tmp_path / "ok.json"
    good.write_text(json.dumps(ok))
    for args in (  # (info's perimeter, area and centroid: in-process above)
        ["gsi", "--angle", "30", "--samples", "60"],
        ["dual", "--angle", "30", "--base", "0.1", "--other", "0.3"],
    ):
        r = run_hostile([args[0], good, *args[1:]], watch=tmp_path, env=STRICT)
        assert r.returncode == 0 and r.stderr == "", (args, r.stderr)
    badf = tmp_path / "bad.json"
    badf.write_text(json.dumps(bad))
    refused(tmp_path, "info", badf, fragments=(fragment,))


@pytest.mark.parametrize(
    "height, ok",
    [
        (1e-100, True),
        (9.9e-101, False),
        (1e100, True),
        (1.01e100, False),
        (-1e100, True),
        (1e-320, False),
    ],
)
def test_base_height_edges(height, ok, tmp_path):
    sq = shapes.builtin("square")
    if ok:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            c = gsi.gsi_curve(sq, 30.0, samples=50, base_height=height)
        assert c.optimal_gsi == pytest.approx(np.tan(np.radians(30.0)), rel=1e-9)
    else:
        with pytest.raises(InputError, match=r"within \[1e-100, 1e\+100\]"):
            gsi.gsi_curve(sq, 30.0, samples=50, base_height=height)


@pytest.mark.parametrize(
    "command", [["dual", "--base", "1", "--other", "5"], ["check", "--samples", "5"]]
)  # (gsi reads the same config.check_base_height: in-process above)
def test_cli_base_height_underflow_refused(command, tmp_path):
    refused(
        tmp_path,
        command[0],
        "square",
        *command[1:],
        "--angle",
        "30",
        "--base-height",
        "1e-320",
        fragments=("base height y_R",),
    )


# --------------------------------------------------------------------------------------
# --samples and vertex counts against the memory they imply
# --------------------------------------------------------------------------------------


def test_curve_samples_edge():
    most = int(config.MAX_WORK_BYTES // gsi.CURVE_BYTES_PER_SAMPLE)
    gsi.check_curve_samples(most)
    with pytest.raises(
        InputError,
        match=f"--samples {most + 1}: a GSI curve .* of memory \\(cap 512 MB: at most {most} samples\\)",
    ):
        gsi.check_curve_samples(most + 1)


def test_map_samples_edge():
    n = gsi.MAP_MAX_SAMPLES
    assert 9 * n * n <= config.MAX_WORK_BYTES < 9 * (n + 1) ** 2
    gsi.check_map_samples(n)
    with pytest.raises(
        InputError, match=f"--samples {n + 1}: an all-pairs map .* at most {n} samples"
    ):
        gsi.check_map_samples(n + 1)


@pytest.mark.parametrize("n", [0, 1])
def test_fewer_than_two_contacts_refused(n):
    with pytest.raises(InputError, match="at least 2|positive integer"):
        contacts.sample(shapes.builtin("square"), n)


def test_contact_samples_edge():
    most = int(config.MAX_WORK_BYTES // contacts.CONTACT_BYTES)
    with pytest.raises(
        InputError, match=f"sampling {most + 1} contacts would need .* at most {most} contacts"
    ):
        contacts.sample(shapes.builtin("square"), most + 1)
    assert len(contacts.sample(shapes.builtin("square"), 1000)) == 1000


def test_vertex_cap_edge(monkeypatch):
    monkeypatch.setattr(shapes, "MAX_VERTICES", 100)
    t = np.linspace(0, 2 * np.pi, 101, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t)], -1)
    assert len(shapes.polygon(ring[:100]).vertices) == 100
    with pytest.raises(ShapeError, match="101 vertices, more than the 100"):
        shapes.polygon(ring)


def test_many_corners_stay_linear_in_memory():
    # gsi on a polygon took ~50 KB per vertex (a samples x corners matrix): now the nearest
    # corner is a binary search. 20,000 corners x 2,000 samples would be 320 MB as a matrix.
    # A regular 20,000-gon: from the middle of an edge, the middle of the opposite edge is
    # straight across (parallel edges, the line along both normals): GSI tan(theta).
    t = np.linspace(0, 2 * np.pi, 20_000, endpoint=False)
    poly = shapes.polygon(np.stack([10 * np.cos(t), 10 * np.sin(t)], -1))
    s = np.linspace(-1, poly.perimeter + 1, 3001)
    d = np.abs(
        np.mod(s, poly.perimeter)[:, None] - poly.corners[None, :2000]
    )  # a slice: the reference
    near = poly.corner_distance(s)
    assert np.all(near <= np.min(np.minimum(d, poly.perimeter - d), axis=1) + 1e-12)
    c = gsi.gsi_curve(poly, 30.0, samples=40_000)  # 2 per edge: every edge is refined
    assert c.optimal_gsi == pytest.approx(np.tan(np.radians(30.0)), rel=1e-9)
    assert c.optimal_s == pytest.approx(poly.perimeter / 2, rel=1e-9)


@pytest.mark.parametrize(
    "args, fragments",
    [
        (
            ["gsi", "square", "--angle", "30", "--samples", "1000000000"],
            ("--samples 1000000000", "GB of memory", "cap 512 MB"),
        ),
        (
            ["gsi", "square", "--angle", "30", "--all-pairs", "--samples", "100000"],
            ("an all-pairs map", "83.82 GB", "at most 7723"),
        ),
        (["gsi", "square", "--angle", "30", "--samples", "2"], ("at least 3",)),
        (["check", "square", "--angle", "30", "--samples", "1"], ("--samples must be at least 2",)),
        (["check", "square", "--angle", "30", "--samples", "1000000000"], ("1000000000",)),
    ],
    ids=["gsi-curve", "gsi-all-pairs", "gsi-2", "check-1", "check-1e9"],
)
def test_cli_samples_edges(args, fragments, tmp_path):
    refused(tmp_path, *args, fragments=fragments)


@pytest.mark.parametrize(
    "samples, fragment",
    [("1000000000", "sampling 1000000000 contacts would need about 372.5 GB"), ("1", "at least 2")],
)
def test_cli_report_samples_refused_before_allocating(samples, fragment, tmp_path):
    out = tmp_path / "out"
    r = run_hostile(
        ["report", "square", "--angle", "30", "--samples", samples, "--out", out],
        watch=tmp_path,
        allowed=[out],
        env=STRICT,
    )
    # The refusal comes from sampling, before any pair is allocated. (report prints an
    # "analysing ..." progress line before it: the report command's, not this bound's.)
    assert r.returncode == 2 and not r.timed_out and "Traceback" not in r.stderr, r.stderr
    assert fragment in r.stderr_lines[-1]
    assert not out.exists() and not r.changed


# --------------------------------------------------------------------------------------
# Corners: the wrap-around of s = perimeter, OGPs at corners, coincident contacts
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("k", [3, 4, 7, 64, 720])
def test_corner_at_the_start_never_sorts_last(k):
    # A start stored a rounding below the perimeter (as SVG circles flatten) is s = 0.
    t = np.linspace(0, 2 * np.pi, k, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t)], -1) * 3.0
    per = shapes.polygon(ring).perimeter
    for start in (per - 3e-14, per * (1 - 1e-13), 0.0):
        shape = shapes.polygon(ring, start=start)
        assert shape.corners[0] == 0.0 and np.all(shape.corners < per * (1 - 1e-12))
        base = gsi.default_base(shape)
        assert not shape.is_corner(base)
        assert base == pytest.approx(0.5 * shape.corners[1], rel=1e-9)


def test_cli_svg_circle_default_base_not_on_a_corner(tmp_path):
    f = tmp_path / "circle.svg"
    f.write_text(f'<svg {SVG_NS} width="100" height="100"><circle cx="50" cy="50" r="30"/></svg>')
    r = run_hostile(["gsi", f, "--angle", "30", "--json"], watch=tmp_path, env=STRICT)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    out = json.loads(r.stdout)
    # The antipode of R on a circle: GSI tan(30 deg), half the perimeter away.
    assert out["curves"][0]["optimal"]["gsi"] == pytest.approx(np.tan(np.radians(30)), rel=1e-3)
    assert out["curves"][0]["optimal"]["s"] == pytest.approx(out["perimeter"] / 2, rel=1e-3)


@pytest.mark.parametrize("deg", [10.0, 30.0, 60.0])
def test_ogp_at_a_corner_is_reported_as_a_limit(deg):
    # L-shape from the middle of its bottom edge (1, 0): the point straight across is the
    # corner (1, 2) at distance 1 + 1 + 1 + 1 = 4; the GSI tan(theta) is approached there.
    c = gsi.gsi_curve(shapes.builtin("L-shape"), deg)
    assert c.optimal_corner == 4.0
    assert c.optimal["limit_at_corner"] == 4.0
    assert c.optimal_gsi == pytest.approx(np.tan(np.radians(deg)), rel=1e-6)
    assert 0 < c.optimal_s - 4.0 <= gsi.SNAP * c.perimeter  # approached from the edge after it
    smooth = gsi.gsi_curve(shapes.builtin("disk"), deg)
    assert smooth.optimal_corner is None


def test_cli_ogp_limit_named(tmp_path):
    r = run_hostile(["gsi", "L-shape", "--angle", "30"], watch=tmp_path, env=STRICT)
    assert r.returncode == 0, r.stderr
    assert "approached at the corner s = 4.0000" in r.stdout


def test_cli_coincident_contacts_text_output(tmp_path):
    f = tmp_path / "pairs.csv"
    f.write_text("x1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,0,1,0,0,0,-1,0\n0,0,1,0,2,0,-1,0\n")
    r = run_hostile(["check", "--contacts", f, "--angle", "30"], watch=tmp_path, env=STRICT)
    assert r.returncode == 0 and "Traceback" not in r.stderr, r.stderr
    assert "pair (0, 1): degenerate" in r.stdout and "no margin (coincident contacts)" in r.stdout


# --------------------------------------------------------------------------------------
# Scales of the other inputs: contact files, pixel sizes, SVG units, CSV length
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("value, ok", [(BIG, True), (1.01 * BIG, False), (1e308, False)])
@pytest.mark.parametrize("column", ["x1", "y2"])
def test_contact_coordinates_edge(value, ok, column, tmp_path):
    row = {
        "x1": 0.0,
        "y1": 0.0,
        "nx1": 1.0,
        "ny1": 0.0,
        "x2": 2.0,
        "y2": 0.0,
        "nx2": -1.0,
        "ny2": 0.0,
    }
    row[column] = value
    f = tmp_path / "p.csv"
    f.write_text(",".join(row) + "\n" + ",".join(repr(v) for v in row.values()) + "\n")
    if ok:
        assert len(files.read_contact_pairs(f)) == 1
    else:
        label = "p1" if column.endswith("1") else "p2"
        with pytest.raises(InputError, match=f"pair 0: {label} has a coordinate beyond 1e\\+50"):
            files.read_contact_pairs(f)


@pytest.mark.parametrize("scale", [1e-300, 1e-150, 1.0, 1e150, 1e307])
def test_contact_normals_of_any_finite_size_are_directions(scale):
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        cp = files.ContactPairs.from_arrays(
            [[0, 0]], [[3 * scale, 4 * scale]], [[2, 0]], [[-scale, 0]]
        )
    assert cp.n1.tolist() == [[0.6, 0.8]] and cp.n2.tolist() == [[-1.0, 0.0]]


@pytest.mark.parametrize(
    "pixel_size, ok",
    [
        (SMALL / 20, True),
        (0.99 * SMALL / 20, False),
        (BIG / 22.0001, True),
        (1.0001 * BIG / 22, False),
    ],
)
def test_pixel_size_edges(pixel_size, ok):
    # The 20-pixel image (22 padded) in length units must lie in [MIN_EXTENT, MAX_COORDINATE].
    m = np.zeros((20, 20), dtype=bool)
    m[2:18, 2:18] = True
    if not ok:
        with pytest.raises(
            InputError,
            match=r"pixel size \S+ makes the 20-pixel image .* outside \[1e-06, 1e\+50\]",
        ):
            mask.mask_to_shape(m, pixel_size=pixel_size)
    elif pixel_size < 1.0:
        # The image passes; its 16-pixel object (8e-7 across) is then refused by the shape's
        # own bound, with that bound's message.
        with pytest.raises(ShapeError, match="8e-07 across, below 1e-06"):
            mask.mask_to_shape(m, pixel_size=pixel_size)
    else:
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            s = mask.mask_to_shape(m, pixel_size=pixel_size)
        assert s.area / pixel_size**2 == pytest.approx(mask.mask_to_shape(m).area, rel=1e-9)


@pytest.mark.parametrize(
    "side, fragment",
    [(1e300, "beyond 1e+50 (px)"), (1e-9, "the outline: the shape is 1e-09 across")],
)
def test_svg_scale_edges(side, fragment, tmp_path):
    f = tmp_path / "r.svg"
    f.write_text(f'<svg {SVG_NS}><rect width="{side}" height="{side}"/></svg>')
    with pytest.raises(
        ShapeError, match=fragment.replace("+", r"\+").replace("(", r"\(").replace(")", r"\)")
    ):
        svg.load_svg(f)


def test_csv_vertex_cap_stops_reading(monkeypatch, tmp_path):
    monkeypatch.setattr(files, "MAX_VERTICES", 50)
    t = np.linspace(0, 2 * np.pi, 51, endpoint=False)
    f = tmp_path / "ring.csv"
    f.write_text("".join(f"{np.cos(a)},{np.sin(a)}\n" for a in t[:50]))
    assert len(files.read_shape_csv(f).vertices) == 50
    f.write_text("".join(f"{np.cos(a)},{np.sin(a)}\n" for a in t))
    with pytest.raises(ShapeError, match="more than the 50 vertices"):
        files.read_shape_csv(f)


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_cli_file_size_cap_and_big_polygon_within_limits(tmp_path):
    # A (sparse) file one byte over the cap is refused from its size, unread.
    f = tmp_path / "huge.json"
    with open(f, "wb") as fh:
        fh.truncate(config.MAX_FILE_BYTES + 1)
    refused(
        tmp_path, "info", f, fragments=(f"file too large ({config.MAX_FILE_BYTES + 1:,} bytes",)
    )
    # gsi on a polygon of 10^5 vertices took 4.9 GB (a samples x corners matrix, ~50 KB per
    # vertex at 2,000 samples): here 40,000 samples x 20,000 corners would be 6.4 GB per such
    # matrix; it runs inside the harness's 2 GiB of address space. A regular 20,000-gon with 2
    # samples per edge: from the middle of an edge the opposite edge's middle is straight
    # across, GSI tan(theta).
    t = np.linspace(0, 2 * np.pi, 20_000, endpoint=False)
    ring = np.stack([10 * np.cos(t), 10 * np.sin(t)], -1)
    poly = tmp_path / "poly.json"
    poly.write_text(json.dumps({"kind": "polygon", "vertices": ring.tolist()}))
    r = run_hostile(
        ["gsi", poly, "--angle", "30", "--samples", "200000", "--json"], watch=tmp_path, env=STRICT
    )
    assert r.returncode == 0 and r.stderr == "", r.stderr[-2000:]
    out = json.loads(r.stdout)
    best = out["curves"][0]["optimal"]
    assert best["gsi"] == pytest.approx(np.tan(np.radians(30)), rel=1e-9)
    assert best["s"] == pytest.approx(out["perimeter"] / 2, rel=1e-9)


def test_contact_spacing_edge_for_the_dual_construction():
    # The spacing perimeter / N must reach 10 x 1e-9 x |y_R|: at the edge accepted, under refused.
    per, y = 4e-6, 5.0
    edge = int(per / (config.MIN_SPACING_TOLERANCES * config.COINCIDENT_RTOL * y))  # 80
    config.check_spacing(per, edge, y)
    with pytest.raises(InputError, match=f"{edge + 1} samples on a perimeter of 4e-06"):
        config.check_spacing(per, edge + 1, y)


def test_cli_check_tiny_spacing_refused(tmp_path):
    f = tmp_path / "small.json"
    f.write_text(json.dumps(square(SMALL)))
    refused(
        tmp_path,
        "check",
        f,
        "--angle",
        "30",
        "--samples",
        "30",
        "--base-height",
        "1e100",
        fragments=("closer than the dual construction resolves",),
    )


@pytest.mark.parametrize("command", [["audit", "square", "--angle", "20", "--samples", "4"], ["compare", "square", "--angle", "20", "--samples", "4", "--draws", "4"]])  # fmt: skip
@pytest.mark.parametrize("address, why", [("bogus", "missing port number"), ("tcp://127.0.0.1:abc", "invalid literal"), ("http://x:1", "unknown address scheme")])  # fmt: skip
def test_a_malformed_scheduler_address_is_one_line_and_writes_nothing(
    tmp_path, command, address, why
):
    # Found by a hostile-input audit: 'internal error: ValueError', with the results
    # directory (marker, lock, index, tasks/) left behind.
    r = run_hostile(
        [*command, "--scheduler", address, "--out", tmp_path / "out"], watch=tmp_path, env=STRICT
    )
    assert r.returncode == 2 and len(r.stderr_lines) == 1, r.stderr
    assert r.stderr_lines[0].startswith(f"dualgrasp {command[0]}: error: argument --scheduler: {address} is not a Dask scheduler address (tcp://HOST:PORT): ")  # fmt: skip
    assert why in r.stderr and not (tmp_path / "out").exists()


def test_audit_findings_on_contact_and_grasp_files_are_refused_in_one_line(tmp_path):
    # Found by a hostile-input audit: a row with more numbers than the header names was read
    # with its extra number dropped; --band -1 passed with --grasps (and --band was not read
    # there at all); a directory as the file said '3: Is a directory'.
    long = tmp_path / "long.csv"
    long.write_text("x1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,-1,0,1,0,1,0,-1,5\n")
    r = run_hostile(["check", "--contacts", long, "--angle", "20"], watch=tmp_path)
    assert r.returncode == 2 and r.stderr_lines == [f"dualgrasp check: error: {long}: malformed contact CSV at line 2: 9 cells, the header names 8"]  # fmt: skip
    trailing = tmp_path / "trailing.csv"  # empty trailing cells are a spreadsheet's: fine
    trailing.write_text("x1,y1,nx1,ny1,x2,y2,nx2,ny2\n0,-1,0,1,0,1,0,-1,,\n")
    assert run_hostile(["check", "--contacts", trailing, "--angle", "20"], watch=tmp_path).returncode == 0  # fmt: skip
    g = tmp_path / "g.csv"
    g.write_text("grasp,x,y,nx,ny\na,0,-1,0,1\na,0,1,0,-1,9\n")
    r = run_hostile(["check", "--grasps", g, "--angle", "20"], watch=tmp_path)
    assert r.returncode == 2 and r.stderr_lines == [f"dualgrasp check: error: {g}: line 3: 6 cells, the header names 5"]  # fmt: skip
    g.write_text("grasp,x,y,nx,ny\na,0,-1,0,1\na,0,1,0,-1\n")
    r = run_hostile(["check", "--grasps", g, "--angle", "20", "--band", "-1"], watch=tmp_path)
    assert r.returncode == 2 and r.stderr_lines == ["dualgrasp check: error: band must be a finite number >= 0, got -1.0"]  # fmt: skip
    (tmp_path / "d.csv").mkdir()
    r = run_hostile(["check", "--contacts", tmp_path / "d.csv", "--angle", "20"], watch=tmp_path)
    assert r.returncode == 2 and r.stderr_lines == [f"dualgrasp check: error: {tmp_path / 'd.csv'}: not a regular file (a directory); give a contact file"]  # fmt: skip


def test_the_grasps_band_is_read_from_the_command_line(tmp_path, capsys):
    from dualgrasp.cli import main

    g = tmp_path / "g.json"
    g.write_text(json.dumps({"grasps": [{"name": "sq", "points": [[0, -1], [0, 1]], "normals": [[0, 1], [0, -1]]}]}))  # fmt: skip
    assert main(["check", "--grasps", str(g), "--angle", "20", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["band"] == config.GRASP_BAND
    assert main(["check", "--grasps", str(g), "--angle", "20", "--band", "1e-3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["band"] == 1e-3


@pytest.mark.parametrize("extra, flags", [(["--checkout", "dexnet=/nonexistent"], "--checkout needs"), (["--contact", "soft", "--lenient"], "--contact, --lenient need"), (["--cone", "exact"], "--cone needs"), (["--approach", "jaw"], "--approach needs")])  # fmt: skip
def test_options_of_the_grasp_check_are_refused_on_a_pair_check(tmp_path, extra, flags):
    # Found by a hostile-input audit: without --grasps they were silently ignored (a user
    # could believe a checkout audited).
    r = run_hostile(["check", "square", "--angle", "20", "--samples", "4", *extra], watch=tmp_path)
    assert r.returncode == 2 and r.stderr_lines == [f"dualgrasp check: error: {flags} --grasps FILE (options of the n-contact check)"]  # fmt: skip


@pytest.mark.parametrize("command", [["dual", "square", "--base", "1", "--other", "5"], ["check", "square", "--samples", "4"], ["gsi", "square"]])  # fmt: skip
def test_a_mu_whose_half_angle_rounds_to_ninety_degrees_is_named_as_mu(tmp_path, command):
    # Found by a hostile-input audit: 'dual --mu 1e16' said 'theta ... in radians ... got
    # 1.5707963267948966', never naming --mu.
    r = run_hostile([*command, "--mu", "1e16"], watch=tmp_path)
    assert r.returncode == 2 and r.stderr_lines == [f"dualgrasp {command[0]}: error: argument --mu: mu = 1e+16 is too large: its half-angle atan(mu) rounds to 90 degrees (a cone must be narrower than a half-plane)"]  # fmt: skip


def test_a_negative_gamma_is_refused_under_every_contact_model(tmp_path):
    # Found by a hostile-input audit: on hard contacts a "gamma": -1 was accepted silently
    # (the model does not read it); --gamma -1 on the command line was refused.
    g = tmp_path / "g.json"
    g.write_text('[{"name": "sq", "points": [[0, -1], [0, 1]], "normals": [[0, 1], [0, -1]], "gamma": -1}]')  # fmt: skip
    r = run_hostile(["check", "--grasps", g, "--angle", "20"], watch=tmp_path)
    assert r.returncode == 2 and r.stderr_lines == [f"dualgrasp check: error: {g}: gamma (torsional friction) must be within [0, 1e+50]"]  # fmt: skip


# --------------------------------------------------------------------------------------
# JSON: one decoder for every input (keys given twice, keys a shape does not take)
# --------------------------------------------------------------------------------------


def test_a_key_given_twice_is_refused_in_every_json_input(tmp_path):
    from dualgrasp.grasps.io import read_grasps
    from dualgrasp.mesh.grasp_file import read_jaw_grasps
    from dualgrasp.verify.cases import load_cases

    shape = tmp_path / "s.json"
    shape.write_text('{"kind": "ellipse", "a": 2, "b": 1, "a": 3}')
    refused(tmp_path, "info", shape, fragments=('s.json: malformed JSON: the key "a" appears twice',))  # fmt: skip
    grasp = tmp_path / "g.json"
    grasp.write_text('[{"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]], "normals": [[0, 1], [0, 1]]}]')  # fmt: skip
    with pytest.raises(InputError, match='g.json: malformed JSON: the key "normals" appears twice'):
        read_grasps(grasp, mu=0.5)
    lines = tmp_path / "g.jsonl"
    lines.write_text('{"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]]}\n{"mu": 1, "mu": 2}\n')  # fmt: skip
    with pytest.raises(InputError, match='g.jsonl: line 2: malformed JSON: the key "mu" appears twice'):  # fmt: skip
        read_grasps(lines, mu=0.5)
    jaw = tmp_path / "j.json"
    jaw.write_text('{"grasps": [{"point": [0, 0, 0], "axis": [1, 0, 0], "axis": [0, 1, 0], "plane_normal": [0, 0, 1]}]}')  # fmt: skip
    with pytest.raises(InputError, match='j.json: malformed JSON: the key "axis" appears twice'):
        read_jaw_grasps(jaw)
    cases = tmp_path / "cases"
    cases.mkdir()
    (cases / "c.json").write_text('{"name": "a", "name": "b"}')
    with pytest.raises(InputError, match='c.json: malformed JSON: the key "name" appears twice'):
        load_cases(cases)


def test_a_shape_key_its_kind_does_not_take_is_refused_naming_it(tmp_path):
    f = tmp_path / "e.json"
    f.write_text('{"kind": "ellipse", "a": 2, "b": 1, "centre": [5, 0]}')
    refused(tmp_path, "info", f, fragments=('unknown key "centre"', "known: a, b, center, rotation_deg"))  # fmt: skip
    with pytest.raises(ShapeError, match='unknown keys "n", "points"'):
        files.shape_from_dict({"kind": "ellipse", "a": 2, "b": 1, "n": 4, "points": []})
    with pytest.raises(ShapeError, match='unknown key "n"'):  # n is a superellipse's only
        files.shape_from_dict({"vertices": [[0, 0], [1, 0], [0, 1]], "n": 4})


@pytest.mark.parametrize("name", shapes.builtin_names())
def test_every_shape_reads_back_its_own_description(name):
    s = shapes.builtin(name)
    back = files.shape_from_dict(s.to_dict())
    assert back.kind == s.kind and back.perimeter == s.perimeter and back.area == s.area


def test_messages_name_the_real_cause(tmp_path):
    # stop 46's CLI audit: each said something else than what was wrong
    rho = tmp_path / "rho.json"
    rho.write_text('[{"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]], "rho": -1}]')
    refused(tmp_path, "check", "--grasps", rho, "--mu", "0.5", fragments=("grasp 0: rho = -1 given; it must be a positive length",))  # fmt: skip
    results = tmp_path / "r.json"
    results.write_text("{}")
    refused(tmp_path, "report", "--from", results, "--out", tmp_path / "rep", fragments=("r.json: is a file, not a results directory",))  # fmt: skip
    fifo = tmp_path / "m.py"
    os.mkfifo(fifo)
    refused(tmp_path, "check", "square", "--angle", "20", "--method", f"{fifo}:f", fragments=("not a regular file",))  # fmt: skip


def test_contacts_at_one_point_are_named_as_such_not_as_a_bad_rho():
    from dualgrasp.errors import ContactError
    from dualgrasp.grasps.model import GraspBatch

    with pytest.raises(ContactError, match="grasp 0: rho .* is 0: the contacts coincide"):
        GraspBatch.from_lists([[[1.0, 2.0], [1.0, 2.0]]], [[[1.0, 0.0], [-1.0, 0.0]]], mu=0.5)
