"""SVG drawings: the outer closed path, transforms, units, y up, flattening, safety."""

from __future__ import annotations

import contextlib
import math
import re
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from dualgrasp.errors import InputError, ShapeError
from dualgrasp.io import files as dio
from dualgrasp.io.svg import check_svg_xml, load_svg

SVG_NS = 'xmlns="http://www.w3.org/2000/svg"'


def write_svg(tmp_path: Path, body: str, root: str = "", name: str = "drawing.svg") -> Path:
    path = tmp_path / name
    path.write_text(f"<svg {SVG_NS} {root}>{body}</svg>", encoding="utf-8")
    return path


def rel(a: float, b: float) -> float:
    return abs(a / b - 1.0)


# ---- the acceptance cases ------------------------------------------------------------


def test_rectangle_with_transform_keeps_perimeter_and_area(tmp_path):
    f = write_svg(
        tmp_path,
        '<rect id="plate" width="4" height="2" transform="translate(10,5) rotate(30)"/>',
    )
    s = load_svg(f)
    assert s.kind == "polygon" and len(s.vertices) == 4
    assert rel(s.perimeter, 12.0) < 0.005 and rel(s.area, 8.0) < 0.005
    assert s.perimeter == pytest.approx(12.0, rel=1e-12)
    assert s.area == pytest.approx(8.0, rel=1e-12)
    # The transform is applied: the corner (0, 0) goes to (10, 5), mirrored to (10, -5)
    # (no page height: y -> -y), and the long side runs at -30 degrees once y points up.
    v = s.vertices
    assert np.any(np.all(np.isclose(v, [10.0, -5.0]), axis=1))
    edges = np.roll(v, -1, axis=0) - v
    long = edges[np.argmax(np.hypot(*edges.T))]
    angle = math.degrees(math.atan2(long[1], long[0])) % 180.0
    assert angle == pytest.approx(150.0)  # the line at -30 degrees
    assert s.source["type"] == "svg" and s.source["id"] == "plate"
    assert s.source["element"] == "rect"
    assert s.name == "plate"


def test_circle_of_radius_3_within_half_a_percent(tmp_path):
    f = write_svg(tmp_path, '<circle id="c" cx="20" cy="20" r="3"/>', 'viewBox="0 0 40 40"')
    s = load_svg(f)
    assert rel(s.perimeter, 6 * math.pi) < 0.005
    assert rel(s.area, 9 * math.pi) < 0.005
    # Every vertex is on the circle (chords inside it) and the default tolerance is
    # reported: 1e-4 of the bounding-box diagonal 6 sqrt(2).
    tol = s.source["tolerance"]
    assert tol == pytest.approx(1e-4 * 6 * math.sqrt(2))
    v = s.vertices
    r = np.hypot(v[:, 0] - 20, v[:, 1] - 20)
    assert np.allclose(r, 3.0, rtol=0, atol=1e-9)
    mid = 0.5 * (v + np.roll(v, -1, axis=0))
    sagitta = 3.0 - np.hypot(mid[:, 0] - 20, mid[:, 1] - 20)
    assert np.max(sagitta) <= tol and np.max(sagitta) > 0.5 * tol
    assert any("flattened to tolerance" in n for n in s.notes)


def test_given_tolerance_bounds_the_chord_error(tmp_path):
    f = write_svg(tmp_path, '<circle r="3"/>')
    coarse, fine = load_svg(f, tolerance=0.05), load_svg(f, tolerance=0.0005)
    assert coarse.source["tolerance"] == 0.05
    assert len(coarse.vertices) < len(fine.vertices)
    for s in (coarse, fine):
        v = s.vertices
        mid = 0.5 * (v + np.roll(v, -1, axis=0))
        assert np.max(3.0 - np.hypot(*mid.T)) <= s.source["tolerance"]
    # Chords with sagitta h lose about (4/3) h / r of a disk's area.
    assert 0 < 1 - fine.area / (9 * math.pi) <= (4 / 3) * 0.0005 / 3


def test_cubic_bezier_is_flattened_within_tolerance(tmp_path):
    p0, p1, p2, p3 = map(np.array, ([0.0, 0.0], [1.0, 3.0], [3.0, 3.0], [4.0, 0.0]))
    f = write_svg(tmp_path, '<path d="M 0 0 C 1 3 3 3 4 0 Z"/>')
    tol = 1e-3
    s = load_svg(f, tolerance=tol)
    t = np.linspace(0.0, 1.0, 20001)[:, None]
    curve = (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t**2 * p2 + t**3 * p3
    curve[:, 1] *= -1.0  # y up, mirrored about the x axis (no page height)
    # Distance from each curve point to the polygon's edges stays within the tolerance.
    v = s.vertices
    a, b = v, np.roll(v, -1, axis=0)
    ab = b - a
    u = np.clip(np.einsum("kij,ij->ki", curve[:, None, :] - a, ab) / np.sum(ab * ab, 1), 0, 1)
    d = np.min(np.linalg.norm(curve[:, None, :] - (a + u[..., None] * ab), axis=2), axis=1)
    assert np.max(d) <= tol
    # Area of the region closed by the chord, from the dense sampling (Green's theorem).
    x, y = curve.T
    exact = 0.5 * abs(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    assert exact == pytest.approx(6.3, rel=1e-6)  # the integral of y dx is 6.3 exactly
    assert s.area == pytest.approx(exact, rel=1e-3)


def test_y_is_flipped_to_point_up(tmp_path):
    # A right triangle whose right angle is at the top-left on screen: (0, 0) is above
    # (0, 2) because SVG's y points down. With y up, the vertex from (0, 2) is lowest.
    body = '<polygon points="0,0 4,0 0,2"/>'
    s = load_svg(write_svg(tmp_path, body, 'width="10" height="10"'))
    v = s.vertices.tolist()
    assert sorted(map(tuple, v)) == [(0.0, 8.0), (0.0, 10.0), (4.0, 10.0)]
    assert s.source["page_height"] == 10.0
    # Screen-clockwise-looking order becomes clockwise with y up, and is reversed to CCW.
    assert s.reoriented
    assert s.area > 0
    # Without a page height the mirror is about the x axis.
    s2 = load_svg(write_svg(tmp_path, body, name="nopage.svg"))
    assert sorted(map(tuple, s2.vertices.tolist())) == [(0.0, -2.0), (0.0, 0.0), (4.0, 0.0)]
    assert s2.source["page_height"] is None


def test_y_flip_keeps_the_handedness_of_an_asymmetric_shape(tmp_path):
    # An L drawn with its foot to the right at the *bottom* of the screen keeps its foot at
    # the bottom once y points up (a mirror, not a rotation).
    body = '<path d="M 0 0 L 1 0 L 1 2 L 3 2 L 3 3 L 0 3 Z"/>'
    s = load_svg(write_svg(tmp_path, body, 'viewBox="0 0 3 3"'))
    v = s.vertices
    foot = v[v[:, 0] > 1.5]  # the vertices of the foot (x = 3)
    assert np.allclose(np.sort(foot[:, 1]), [0.0, 1.0])  # at the bottom with y up
    c = s.centroid
    assert c[0] < 1.5 and c[1] < 1.5  # the mass is at the lower left


def test_units_of_the_document_are_honoured(tmp_path):
    # A 40 mm x 20 mm page with a 20 x 10 viewBox: one user unit is 2 mm.
    f = write_svg(
        tmp_path, '<rect x="1" y="1" width="4" height="2"/>',
        'width="40mm" height="20mm" viewBox="0 0 20 10"',
    )  # fmt: skip
    s = load_svg(f)
    assert s.source["unit"] == "mm"
    assert s.perimeter == pytest.approx(24.0, rel=1e-9)
    assert s.area == pytest.approx(32.0, rel=1e-9)
    assert s.source["page_height"] == pytest.approx(20.0)
    assert np.allclose(s.vertices.min(axis=0), [2.0, 20.0 - 6.0])
    # Another output unit on request: 8 mm = 0.8 cm.
    assert load_svg(f, unit="cm").perimeter == pytest.approx(2.4, rel=1e-6)
    # Inches without a viewBox: user units are CSS pixels, 96 per inch.
    g = write_svg(tmp_path, '<rect width="96" height="48"/>', 'width="2in" height="1in"', "in.svg")
    s_in = load_svg(g)
    assert s_in.source["unit"] == "in"
    assert s_in.area == pytest.approx(0.5, rel=1e-6)
    # A length with its own unit inside a px document.
    h = write_svg(tmp_path, '<rect width="1in" height="1in"/>', name="px.svg")
    assert load_svg(h).source["unit"] == "px"
    assert load_svg(h).perimeter == pytest.approx(4 * 96.0, rel=1e-6)


def test_group_transforms_and_use_are_applied(tmp_path):
    body = (
        '<defs><rect id="r" width="4" height="2"/></defs>'
        '<g transform="scale(2)"><use href="#r" id="u" x="1"/></g>'
    )
    s = load_svg(write_svg(tmp_path, body))
    assert s.area == pytest.approx(32.0) and s.perimeter == pytest.approx(24.0)
    assert s.vertices[:, 0].min() == pytest.approx(2.0)


# ---- choosing the path ---------------------------------------------------------------


def test_the_largest_closed_path_is_chosen_and_others_are_noted(tmp_path):
    body = (
        '<rect id="small" width="1" height="1"/>'
        '<circle id="big" cx="10" cy="10" r="5"/>'
        '<path id="open" d="M 0 0 L 100 0 L 100 100"/>'  # open: ignored, however large
        '<path id="donut" d="M 30 0 h 4 v 4 h -4 Z M 31 1 h 2 v 2 h -2 Z"/>'
    )
    f = write_svg(tmp_path, body)
    s = load_svg(f)
    assert s.source["id"] == "big"
    assert any("3 other closed paths ignored" in n for n in s.notes)
    assert load_svg(f, svg_id="small").area == pytest.approx(1.0)
    # An element with a hole: its largest subpath (the outer square).
    assert load_svg(f, svg_id="donut").area == pytest.approx(16.0)
    with pytest.raises(ShapeError, match="no closed path in element 'open'"):
        load_svg(f, svg_id="open")
    with pytest.raises(InputError, match=r"no element with id 'nope' \(ids in the drawing: big, donut, open, small\)"):  # fmt: skip
        load_svg(f, svg_id="nope")


def test_svg_id_of_a_group_takes_its_largest_path(tmp_path):
    body = (
        '<circle r="50"/>'
        '<g id="part" transform="translate(100,0)"><rect width="2" height="2"/>'
        '<rect width="3" height="1" y="5"/></g>'
    )
    s = load_svg(write_svg(tmp_path, body), svg_id="part")
    assert s.area == pytest.approx(4.0)
    assert s.name == "part"


def test_a_path_whose_ends_meet_counts_as_closed(tmp_path):
    s = load_svg(write_svg(tmp_path, '<path d="M 0 0 L 2 0 L 2 2 L 0 0"/>'))
    assert s.area == pytest.approx(2.0) and len(s.vertices) == 3


# ---- errors ---------------------------------------------------------------------------


def test_only_open_paths_is_no_closed_path(tmp_path):
    f = write_svg(tmp_path, '<path d="M 0 0 L 1 0 L 1 1"/><polyline points="0,0 3,0 3,3"/>')
    with pytest.raises(ShapeError, match=r"drawing\.svg: no closed path \(found 2 open paths"):
        load_svg(f)
    empty = write_svg(tmp_path, "<text>hello</text>", name="empty.svg")
    with pytest.raises(ShapeError, match="no closed path"):
        load_svg(empty)


def test_self_intersecting_path_is_a_shape_error(tmp_path):
    f = write_svg(tmp_path, '<path id="bow" d="M 0 0 L 4 4 L 4 0 L 0 5 Z"/>')
    with pytest.raises(ShapeError, match=r"drawing\.svg: the outline \(#bow\) is not a simple polygon: self-intersection"):  # fmt: skip
        load_svg(f)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("<svg><rect></svg>", "malformed XML: mismatched tag"),
        ("", "malformed XML: no element found"),
        ("\x89PNG not xml", "malformed XML"),
        ("<html><body/></html>", r"not an SVG drawing \(the root element is <html>"),
        (f'<svg {SVG_NS}><path d="M 0 0 L 1e999 0 L 1 1 Z"/></svg>', "non-finite coordinates"),
        (f"<svg {SVG_NS}><text>&nbsp;</text></svg>", "malformed XML: undefined entity"),
    ],
)
def test_bad_files_are_input_errors_naming_the_file(tmp_path, content, message):
    f = tmp_path / "bad.svg"
    f.write_text(content, encoding="utf-8")
    with pytest.raises(InputError, match=f"bad\\.svg: {message}"):
        load_svg(f)


def test_option_values_are_checked_and_mask_options_ignored(tmp_path):
    f = write_svg(tmp_path, '<rect width="4" height="2"/>')
    s = load_svg(f, threshold=0.3, pixel_size=2.0, component=1)  # meant for masks
    assert s.area == pytest.approx(8.0)
    for bad in (0.0, -1.0, math.inf, math.nan, "x"):
        with pytest.raises(InputError, match="tolerance must be"):
            load_svg(f, tolerance=bad)
    with pytest.raises(InputError, match="unknown unit 'furlong'"):
        load_svg(f, unit="furlong")
    with pytest.raises(InputError, match="svg_id must be a non-empty string"):
        load_svg(f, svg_id="")
    with pytest.raises(TypeError, match="colour"):
        load_svg(f, colour="red")
    with pytest.raises(InputError, match="tolerance is too small"):
        load_svg(write_svg(tmp_path, '<circle r="1000"/>', name="c.svg"), tolerance=1e-12)


def test_load_shape_dispatches_svg_files(tmp_path):
    f = write_svg(
        tmp_path, '<rect id="a" width="4" height="2"/><rect id="b" width="1" height="1"/>'
    )
    assert dio.SHAPE_LOADERS[".svg"] is load_svg
    assert dio.load_shape(f).area == pytest.approx(8.0)
    assert dio.load_shape(str(f), svg_id="b").area == pytest.approx(1.0)
    upper = tmp_path / "UPPER.SVG"
    upper.write_bytes(f.read_bytes())
    assert dio.load_shape(upper).area == pytest.approx(8.0)


# ---- safety: nothing outside the file is read or fetched -------------------------------

_EVENTS: list[tuple[str, tuple]] = []
_RECORDING: list[bool] = []


def _audit(event: str, args: tuple) -> None:
    if _RECORDING and (event == "open" or event.startswith(("socket.", "urllib."))):
        _EVENTS.append((event, args))


sys.addaudithook(_audit)


@contextlib.contextmanager
def recorded_io() -> Iterator[list[tuple[str, tuple]]]:
    """Record every file open and network call made inside the block (audit hooks)."""
    _EVENTS.clear()
    _RECORDING.append(True)
    try:
        yield _EVENTS
    finally:
        _RECORDING.clear()


def _opened(events: list[tuple[str, tuple]], name: str) -> list:
    return [args for event, args in events if event == "open" and name in str(args[0])]


def test_external_entity_is_refused_and_its_file_never_read(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET", encoding="utf-8")
    f = tmp_path / "xxe.svg"
    f.write_text(
        f'<?xml version="1.0"?>\n<!DOCTYPE svg [<!ENTITY xxe SYSTEM "{secret.as_uri()}">]>\n'
        f'<svg {SVG_NS}><text>&xxe;</text><rect width="4" height="2"/></svg>',
        encoding="utf-8",
    )
    with recorded_io() as events, pytest.raises(InputError) as info:
        load_svg(f)
    assert "xxe.svg: refused: the document declares the entity 'xxe'" in str(info.value)
    assert "TOP-SECRET" not in str(info.value)
    assert _opened(events, "xxe.svg")  # the hook does see file opens
    assert not _opened(events, "secret.txt")
    assert not [e for e, _ in events if e != "open"]


def test_parameter_entities_and_entity_bombs_are_refused(tmp_path):
    secret = tmp_path / "secret.dtd"
    secret.write_text('<!ENTITY leak "x">', encoding="utf-8")
    cases = {
        "param.svg": f'<!DOCTYPE svg [<!ENTITY % ext SYSTEM "{secret.as_uri()}"> %ext;]>',
        "bomb.svg": '<!DOCTYPE svg [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;">]>',
        "unparsed.svg": '<!DOCTYPE svg [<!ENTITY pic SYSTEM "pic.png" NDATA png>]>',
    }
    for name, doctype in cases.items():
        f = tmp_path / name
        f.write_text(f'{doctype}<svg {SVG_NS}><rect width="1" height="1"/></svg>', "utf-8")
        with recorded_io() as events, pytest.raises(InputError, match="refused"):
            load_svg(f)
        assert not _opened(events, "secret.dtd")


def test_external_references_are_not_followed(tmp_path):
    # An external DTD (common in exported drawings), a <use> of another file and an <image>
    # are all left alone: the drawing loads and no other file or host is touched.
    other = tmp_path / "other.svg"
    other.write_text(f'<svg {SVG_NS}><rect id="x" width="100" height="100"/></svg>', "utf-8")
    (tmp_path / "pic.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    f = tmp_path / "refs.svg"
    f.write_text(
        '<?xml version="1.0" standalone="no"?>\n'
        '<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
        '"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">\n'
        f'<svg {SVG_NS} xmlns:xlink="http://www.w3.org/1999/xlink">'
        f'<use xlink:href="{other.as_uri()}#x"/><use href="other.svg#x"/>'
        '<image href="pic.png" width="500" height="500"/>'
        '<rect width="4" height="2"/></svg>',
        encoding="utf-8",
    )
    with recorded_io() as events:
        s = load_svg(f)
    assert s.area == pytest.approx(8.0)
    assert not _opened(events, "other.svg") and not _opened(events, "pic.png")
    assert not [e for e, _ in events if e != "open"]


def test_check_svg_xml_returns_the_root_attributes():
    attrs = check_svg_xml(b'<svg:svg xmlns:svg="http://www.w3.org/2000/svg" height="2cm"/>')
    assert attrs["height"] == "2cm"


@pytest.mark.parametrize(
    ("body", "fragment"),
    [
        (
            '<path d="M 0 0 L NaN 1 L 1 1 Z"/>',
            "the 'd' of <path> (element 2) holds 'NaN' at character 9",
        ),  # fmt: skip
        ('<path id="p" d="M0,0 L1,0 L1,1 Zx"/>', "the 'd' of <path id='p'> holds 'Zx'"),
        ('<polygon points="0,0 1,0 x 1,1"/>', "holds 'x' at character 9, which is not a number"),
        ('<polyline points="0,0 1,0 1,1 inf,0"/>', "holds 'inf'"),
    ],
)
def test_path_data_a_renderer_would_cut_short_is_refused_naming_the_token(tmp_path, body, fragment):
    # a renderer draws up to the first bad token and drops the rest: the outline would be
    # another shape than the file's, so it is refused rather than read short
    f = tmp_path / "bad.svg"
    f.write_text(f'<svg xmlns="http://www.w3.org/2000/svg">{body}</svg>')
    with pytest.raises(InputError, match=re.escape(fragment)):
        load_svg(f)


@pytest.mark.parametrize("box", ["0 0 0 0", "0 0 -5 10", "0 0 10", "0 0 10 10 4", "0 0 ten 10"])
def test_a_root_viewbox_without_a_positive_size_is_refused(tmp_path, box):
    f = tmp_path / "vb.svg"
    f.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{box}"><rect width="2" height="1"/></svg>')  # fmt: skip
    with pytest.raises(InputError, match=re.escape(f"the root's viewBox '{box}' is not four numbers")):  # fmt: skip
        load_svg(f)


def test_compact_path_data_and_a_comma_viewbox_are_read():
    # arc flags without separators, exponents, implicit commands, commas in the viewBox
    svg = check_svg_xml(
        b'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0,0,20,10">'
        b'<path d="M0,0L10,0 10 10z m1 1 l1-1.5e-1 .5.5z"/><path d="M 1 1 a1 1 0 00 1 1"/></svg>'
    )
    assert svg["viewBox"] == "0,0,20,10"
