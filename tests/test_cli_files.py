"""SVG and mask files through the command line: `info` reports them, bad files exit 2."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

SVG_NS = 'xmlns="http://www.w3.org/2000/svg"'


def svg(tmp_path: Path, name: str, body: str, root: str = "") -> Path:
    path = tmp_path / name
    path.write_text(f"<svg {SVG_NS} {root}>{body}</svg>", encoding="utf-8")
    return path


def disk_png(path: Path, radius: float = 100, size: int = 240) -> Path:
    rows, cols = np.mgrid[0:size, 0:size]
    inside = (rows - (size / 2 - 0.2)) ** 2 + (cols - (size / 2 - 0.7)) ** 2 <= radius**2
    Image.fromarray(inside.astype(np.uint8) * 255).save(path)
    return path


def assert_one_line_error(result, *fragments: str) -> None:
    assert result.returncode == 2, (result.stdout, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    assert lines[0].startswith("dualgrasp info: error: ")
    for fragment in fragments:
        assert fragment in lines[0], lines[0]
    assert result.stdout == ""


def test_info_reports_an_svg_source_tolerance_and_vertex_count(cli, tmp_path):
    f = svg(
        tmp_path, "parts.svg",
        '<rect id="plate" width="4" height="2" transform="translate(10,5) rotate(30)"/>'
        '<circle id="knob" cx="30" cy="30" r="3"/>',
        'width="60mm" height="40mm" viewBox="0 0 60 40"',
    )  # fmt: skip
    r = cli("info", f, "--svg-id", "knob", "--json")
    assert r.returncode == 0, r.stderr
    info = r.json()
    src = info["source"]
    assert src["type"] == "svg" and src["id"] == "knob" and src["unit"] == "mm"
    assert src["path"] == str(f) and src["tolerance"] == pytest.approx(1e-4 * 6 * math.sqrt(2))
    assert info["vertex_count"] == len(info["vertices"]) > 100
    assert info["perimeter"] == pytest.approx(6 * math.pi, rel=0.005)
    assert info["area"] == pytest.approx(9 * math.pi, rel=0.005)
    text = cli("info", f, "--tolerance", "0.01")
    assert text.returncode == 0, text.stderr
    assert (
        "source     type=svg" in text.stdout and "id=plate" not in text.stdout
    )  # the knob is larger
    assert "tolerance=0.01" in text.stdout
    assert "polygon (" in text.stdout  # the vertex count


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_info_reports_a_mask_source(cli, tmp_path):
    f = disk_png(tmp_path / "disk.png")
    r = cli("info", f, "--pixel-size", "0.01", "--json")
    assert r.returncode == 0, r.stderr
    info = r.json()
    src = info["source"]
    assert src["type"] == "mask" and src["path"] == str(f)
    assert src["pixel_size"] == 0.01 and src["threshold"] == 127.5 and src["component"] == 0
    assert src["tolerance"] == pytest.approx(0.01) and src["vertex_count"] >= 16
    assert info["perimeter"] == pytest.approx(2 * math.pi, rel=0.01)
    assert info["area"] == pytest.approx(math.pi, rel=0.01)
    assert any("Douglas-Peucker" in n for n in info["notes"])
    text = cli("info", f, "--pixel-size", "0.01", "--tolerance", "0.02", "--threshold", "100")
    assert text.returncode == 0, text.stderr
    assert "type=mask" in text.stdout and "tolerance=0.02" in text.stdout
    assert "threshold=100.0" in text.stdout


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_npy_components_through_the_cli(cli, tmp_path):
    m = np.zeros((60, 60))
    m[5:35, 5:35] = 1.0
    m[45:55, 40:55] = 1.0
    f = tmp_path / "two.npy"
    np.save(f, m)
    big = cli("info", f, "--json")
    assert big.returncode == 0 and big.json()["source"]["components"] == 2
    assert "WARNING" in big.stderr and "2 components" in big.stderr
    small = cli("info", f, "--component", "1", "--json")
    assert small.returncode == 0 and small.stderr == ""
    assert small.json()["area"] == pytest.approx(150, rel=0.1)  # 1 px cuts the corners
    bad = cli("info", f, "--component", "2")
    assert_one_line_error(bad, "two.npy: component 2 is out of range")


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_other_commands_take_the_files(cli, tmp_path):
    f = disk_png(tmp_path / "disk.png")
    r = cli("gsi", f, "--pixel-size", "0.01", "--angle", "30", "--json")
    assert r.returncode == 0, r.stderr
    assert str(tmp_path) not in r.stderr
    rect = svg(tmp_path, "rect.svg", '<rect width="4" height="2"/>')
    d = cli("dual", rect, "--angle", "20", "--base", "1.0", "--other", "7.0", "--json")
    assert d.returncode == 0, d.stderr


@pytest.mark.parametrize(
    ("name", "content", "fragments"),
    [
        ("text.png", b"this is text, not an image\n", ("text.png: not a PNG image",)),
        ("broken.svg", b"<svg><rect></svg>", ("broken.svg: malformed XML: mismatched tag",)),
        ("html.svg", b"<html/>", ("not an SVG drawing",)),
        (
            "open.svg",
            f'<svg {SVG_NS}><path d="M 0 0 L 4 0 L 4 4"/></svg>'.encode(),
            ("open.svg: no closed path",),
        ),
        (
            "bow.svg",
            f'<svg {SVG_NS}><path d="M 0 0 L 4 4 L 4 0 L 0 5 Z"/></svg>'.encode(),
            ("bow.svg: the outline", "self-intersection"),
        ),
        (
            "xxe.svg",
            b'<!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
            b'<svg xmlns="http://www.w3.org/2000/svg"><text>&x;</text></svg>',
            ("xxe.svg: refused: the document declares the entity 'x'",),
        ),
        ("x.npy", b"not numpy", ("x.npy: not a NumPy .npy array",)),
    ],
)
def test_bad_files_exit_2_with_one_line(cli, tmp_path, name, content, fragments):
    f = tmp_path / name
    f.write_bytes(content)
    assert_one_line_error(cli("info", f), *fragments)


def test_empty_and_full_masks_exit_2(cli, tmp_path):
    empty = tmp_path / "empty.png"
    Image.fromarray(np.zeros((30, 30), dtype=np.uint8)).save(empty)
    assert_one_line_error(cli("info", empty), "empty.png: empty mask")
    full = tmp_path / "full.png"
    Image.fromarray(np.full((30, 30), 255, dtype=np.uint8)).save(full)
    assert_one_line_error(cli("info", full), "full.png: full mask")
    disk = disk_png(tmp_path / "disk.png", radius=10, size=30)
    assert_one_line_error(cli("info", disk, "--threshold", "255"), "empty mask")


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (("--pixel-size", "0"), "pixel size must be a finite number > 0"),
        (("--pixel-size", "-2"), "pixel size must be a finite number > 0"),
        (("--tolerance", "-1"), "tolerance must be a finite number >= 0"),
        (("--component", "-1"), "component must be an integer >= 0"),
    ],
)
def test_nonsensical_mask_options_exit_2(cli, tmp_path, args, fragment):
    f = disk_png(tmp_path / "disk.png", radius=10, size=30)
    assert_one_line_error(cli("info", f, *args), "disk.png: " + fragment)


def test_nonsensical_svg_options_exit_2(cli, tmp_path):
    f = svg(tmp_path, "r.svg", '<rect id="a" width="4" height="2"/>')
    assert_one_line_error(
        cli("info", f, "--tolerance", "0"), "tolerance must be a finite number > 0"
    )
    assert_one_line_error(cli("info", f, "--svg-id", "b"), "no element with id 'b'")
    ok = cli("info", f, "--pixel-size", "3", "--threshold", "1")  # mask options: ignored
    assert ok.returncode == 0, ok.stderr
