"""Masks: the outer contour of one object, components, holes, thresholds, frame, errors."""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from dualgrasp.closure.closed_form import sign_blind_margin
from dualgrasp.dual import construction as dual
from dualgrasp.errors import InputError, ShapeError
from dualgrasp.io import files as dio
from dualgrasp.io.mask import load_mask, mask_to_shape, read_mask

RADIUS_PX = 100
PIXEL = 0.01


def disk_mask(radius: float = RADIUS_PX, size: int = 240, centre=(119.8, 119.3)) -> np.ndarray:
    """A binary disk: pixels whose centre is within ``radius`` of ``centre`` (row, col)."""
    rows, cols = np.mgrid[0:size, 0:size]
    return (rows - centre[0]) ** 2 + (cols - centre[1]) ** 2 <= radius**2


def antialiased_disk(radius: float, size: int, centre, supersample: int = 8) -> np.ndarray:
    """Grey levels in [0, 1]: the fraction of each pixel covered by the disk."""
    k = supersample
    rows, cols = np.mgrid[0 : size * k, 0 : size * k]
    r, c = (rows + 0.5) / k - 0.5, (cols + 0.5) / k - 0.5
    inside = (r - centre[0]) ** 2 + (c - centre[1]) ** 2 <= radius**2
    return inside.reshape(size, k, size, k).mean(axis=(1, 3))


def save_png(path: Path, array: np.ndarray, mode: str | None = None) -> Path:
    Image.fromarray(array, mode=mode).save(path) if mode else Image.fromarray(array).save(path)
    return path


@pytest.fixture(scope="module")
def disk_png(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("masks") / "disk.png"
    return save_png(path, disk_mask().astype(np.uint8) * 255)


@pytest.fixture(scope="module")
def disk_shape(disk_png):
    return load_mask(disk_png, pixel_size=PIXEL)


# ---- the acceptance case: a disk of radius 100 px at 0.01 per pixel --------------------


def test_disk_mask_perimeter_and_area_within_one_percent(disk_shape):
    s = disk_shape
    assert abs(s.perimeter / (2 * math.pi) - 1) < 0.01
    assert abs(s.area / math.pi - 1) < 0.01
    assert np.allclose(s.centroid, [(119.3 + 0.5) * PIXEL, (240 - 119.8 - 0.5) * PIXEL], atol=2e-3)
    src = s.source
    assert src["type"] == "mask" and src["path"].endswith("disk.png")
    assert src["threshold"] == 127.5 and src["pixel_size"] == PIXEL
    assert src["tolerance"] == pytest.approx(PIXEL) and src["tolerance_px"] == 1.0
    assert src["component"] == 0 and src["components"] == 1 and src["holes"] == 0
    assert src["size"] == [240, 240]
    # A smooth object: a spline through the simplified contour's points.
    assert s.kind == "spline" and src["outline"] == "spline"
    assert src["vertex_count"] == len(s.params["points"])
    assert any("Douglas-Peucker" in n and "1 px" in n for n in s.notes)


def test_the_polygon_outline_is_within_one_percent_too(disk_png):
    s = load_mask(disk_png, pixel_size=PIXEL, outline="polygon")
    assert s.kind == "polygon" and s.source["vertex_count"] == len(s.vertices)
    assert abs(s.perimeter / (2 * math.pi) - 1) < 0.01
    assert abs(s.area / math.pi - 1) < 0.01
    # Every vertex is a contour point: within half a pixel (plus the staircase) of the circle.
    r = np.hypot(*(s.vertices - s.centroid).T)
    assert np.max(np.abs(r - 1.0)) < 0.75 * PIXEL


def _disk_gsi(psi: np.ndarray, theta: float) -> np.ndarray:
    """The closed-form GSI on a disk (docs/method.md#gsi) for P at angle psi = |pi - beta|.

    R's and P's normal lines meet at the centre at the angle psi; the chord RP makes psi/2
    with both. With t = tan(theta), in units of b0: R' = [-t, t], P' standardised =
    [-tan(psi + theta), tan(theta - psi)], p = -tan(psi / 2).
    """
    t = math.tan(theta)
    out = np.zeros_like(psi)
    ok = (psi <= 2 * theta) & (psi + theta < math.pi / 2)
    p = psi[ok]
    L0 = np.tan(theta - p) + t
    Lp1 = t - np.tan(p / 2)
    Lp2 = np.minimum(np.tan(p + theta) - np.tan(p / 2), np.tan(theta - p) + np.tan(p / 2))
    L2 = np.tan(p + theta) + np.tan(theta - p)
    out[ok] = (L0 / 2) * (Lp1 / t) * (Lp2 / (L2 / 2))
    return out


@pytest.mark.parametrize("base_fraction", [0.0, 0.13, 0.37, 0.5, 0.81])
def test_disk_mask_gsi_curve_has_the_closed_form_of_a_disk(disk_shape, base_fraction):
    gsi = pytest.importorskip("dualgrasp.dual.gsi")
    s, half_angle = disk_shape, 30.0
    theta = math.radians(half_angle)
    curve = gsi.gsi_curve(s, half_angle, base=base_fraction * s.perimeter)
    beta = 2 * math.pi * curve.s / s.perimeter  # central angle from R
    expected = _disk_gsi(np.abs(math.pi - beta), theta)
    tan_t = math.tan(theta)
    err = np.abs(curve.gsi - expected)
    # Measured here: max 1.3% to 3.7% of tan(theta), rms 0.3% to 0.6%. (The polygon
    # outline does much worse, its OGP up to 37% low at 20 degrees: its flat edges tilt
    # the normals by up to 5.6 degrees.)
    assert np.max(err) < 0.06 * tan_t
    assert np.sqrt(np.mean(err**2)) < 0.012 * tan_t
    # tan(theta) at the antipode: the OGP (measured: 0.2% to 1.9% low, within 0.2% of the
    # perimeter from the antipode).
    assert curve.optimal_gsi == pytest.approx(tan_t, rel=0.03)
    assert abs(curve.optimal_s / s.perimeter - 0.5) < 0.005
    # Graspable while the chord is within theta of both normals: psi <= 2 theta.
    (lo, hi), *rest = curve.graspable_sections
    assert not rest
    assert lo / s.perimeter == pytest.approx(0.5 - theta / math.pi, abs=0.005)
    assert hi / s.perimeter == pytest.approx(0.5 + theta / math.pi, abs=0.005)


@pytest.mark.parametrize("base_fraction", [0.0, 0.29, 0.62])
def test_disk_mask_antipode_is_graspable_with_margin_theta(disk_shape, base_fraction):
    # The dual test (Fact 1) and the sign-blind margin at the antipode: theta, less the
    # normal error of the outline (measured: 0.16 to 0.41 degrees).
    s, theta = disk_shape, math.radians(20.0)
    base = base_fraction * s.perimeter
    pts, nrm, _ = s.evaluate(np.array([base, base + 0.5 * s.perimeter]))
    res = dual.dual_test(pts[:1], nrm[:1], pts[1:], nrm[1:], theta)
    assert res.verdict.tolist() == [True] and res.decided.tolist() == [True]
    margin = float(sign_blind_margin(pts[:1], nrm[:1], pts[1:], nrm[1:], theta)[0])
    assert margin == pytest.approx(theta, abs=math.radians(1.0))


# ---- contour, frame, thresholds ------------------------------------------------------------


def test_y_points_up_and_the_origin_is_the_bottom_left_corner():
    # A right triangle in the top-left corner of the image: its right angle is at the top
    # left, so with y up its vertices are at high y and its hypotenuse faces down-right.
    m = np.zeros((50, 80), dtype=np.uint8)
    for row in range(40):
        m[row, : 60 - row * 60 // 40] = 1
    s = mask_to_shape(m, pixel_size=2.0)
    assert s.kind == "polygon"
    x, y = s.vertices.T
    assert y.max() == pytest.approx(100.0)  # the top row's top edge: 50 px * 2
    assert x.min() == pytest.approx(0.0)  # the left column's left edge
    assert y.min() == pytest.approx(2 * (50 - 40), abs=2.0)
    c = s.centroid
    assert c[0] == pytest.approx(120 / 3, abs=1.0)  # the centroid of the legs 120 and 80
    assert c[1] == pytest.approx(100 - 80 / 3, abs=1.0)  # at the top


def test_an_object_touching_the_border_is_closed_along_the_image_edge():
    m = np.zeros((30, 40), dtype=bool)
    m[:, :10] = True  # a full-height strip on the left: touches three borders
    s = mask_to_shape(m, tolerance=0.01)
    assert s.kind == "polygon"
    assert np.allclose(s.vertices.min(axis=0), [0.0, 0.0])
    assert s.vertices[:, 1].max() == pytest.approx(30.0)
    assert s.vertices[:, 0].max() == pytest.approx(10.0)  # half-way to the next pixel centre
    assert s.area == pytest.approx(300.0, abs=1.0)


def test_a_rectangle_mask_stays_a_polygon_with_its_corners():
    m = np.zeros((150, 250), dtype=np.uint8)
    m[25:125, 25:225] = 200
    s = mask_to_shape(m)
    assert s.kind == "polygon" and s.convex
    assert len(s.vertices) <= 8  # the four corners, each cut by half a pixel
    assert s.perimeter == pytest.approx(600.0, rel=0.01)
    assert s.area == pytest.approx(20000.0, rel=0.01)
    assert any("the outline is a polygon" in n for n in s.notes)
    assert s.source["threshold"] == 100.0  # half the largest value


def test_grey_level_mask_is_sub_pixel_with_half_a_pixel_tolerance():
    m = antialiased_disk(40.0, 100, (50.3, 49.6))
    s = mask_to_shape(m)
    assert s.source["tolerance_px"] == 0.5
    assert s.area == pytest.approx(math.pi * 40**2, rel=0.005)
    assert s.perimeter == pytest.approx(2 * math.pi * 40, rel=0.005)
    assert np.allclose(s.centroid, [49.6 + 0.5, 100 - 50.3 - 0.5], atol=0.05)


def test_threshold_selects_the_level():
    ramp = np.tile(np.linspace(0.0, 1.0, 11), (5, 1))  # values rise to the right
    low = mask_to_shape(ramp, threshold=0.25, tolerance=0.0)
    high = mask_to_shape(ramp, threshold=0.75, tolerance=0.0)
    assert low.area > high.area
    # The contour is interpolated between pixel centres: x = 0.5 + 10 * level.
    assert low.vertices[:, 0].min() == pytest.approx(0.5 + 2.5)
    assert high.vertices[:, 0].min() == pytest.approx(0.5 + 7.5)
    assert mask_to_shape(ramp > 0.5).source["threshold"] == 0.5  # booleans: True is inside


# ---- holes and components ----------------------------------------------------------------


def test_holes_are_ignored_with_a_notice(caplog):
    ring = disk_mask(30, 80, (40, 40)) & ~disk_mask(12, 80, (40, 40))
    with caplog.at_level(logging.INFO, logger="dualgrasp.io.mask"):
        s = mask_to_shape(ring)
    assert s.source["holes"] == 1
    assert "1 hole ignored: only the outer contour is kept" in s.notes
    assert any("holes ignored" in r.getMessage() for r in caplog.records)
    assert s.area == pytest.approx(math.pi * 30**2, rel=0.02)  # the hole is not cut out


def test_largest_component_by_default_others_by_index(caplog):
    m = np.zeros((100, 100), dtype=np.uint8)
    m[10:50, 10:50] = 255  # 1600 px
    m[60:90, 60:80] = 255  # 600 px
    m[5:8, 80:83] = 255  # 9 px
    with caplog.at_level(logging.WARNING, logger="dualgrasp.io.mask"):
        s0 = mask_to_shape(m)
    assert s0.source["components"] == 3 and s0.source["component"] == 0
    assert s0.area == pytest.approx(1600, rel=0.03)  # 1 px Douglas-Peucker cuts the corners
    assert any("3 components" in n and "largest (1600 pixels)" in n for n in s0.notes)
    assert any("3 components" in r.getMessage() for r in caplog.records)
    s1 = mask_to_shape(m, component=1, tolerance=0.1)
    assert s1.area == pytest.approx(600, rel=0.01)
    assert "component 1 of 3 (600 pixels) was used" in s1.notes
    assert mask_to_shape(m, component=2, tolerance=0.1).area == pytest.approx(8.5, abs=1)
    with pytest.raises(InputError, match=r"component 3 is out of range: the mask has 3 components \(0 = largest, \.\.\., 2\)"):  # fmt: skip
        mask_to_shape(m, component=3)


def test_diagonal_neighbours_belong_to_one_component():
    m = np.zeros((20, 20), dtype=bool)
    m[2:8, 2:8] = True
    m[8:14, 8:14] = True  # touches the first block at one corner only
    s = mask_to_shape(m, tolerance=0.0)
    assert s.source["components"] == 1


# ---- files ----------------------------------------------------------------------------


def test_npy_and_png_files_load_through_load_shape(tmp_path, disk_png):
    arr = disk_mask(40, 100, (50, 50)).astype(np.float32)
    npy = tmp_path / "disk.npy"
    np.save(npy, arr)
    assert dio.SHAPE_LOADERS[".npy"] is load_mask and dio.SHAPE_LOADERS[".png"] is load_mask
    s = dio.load_shape(npy, pixel_size=0.5, svg_id="ignored")
    assert s.source["type"] == "mask" and s.source["pixel_size"] == 0.5
    assert s.area == pytest.approx(math.pi * 20**2, rel=0.02)
    assert dio.load_shape(str(disk_png), threshold=10).source["threshold"] == 10.0
    np.save(tmp_path / "col.npy", arr[:, :, None])  # (H, W, 1) is one channel too
    assert load_mask(tmp_path / "col.npy").area == pytest.approx(s.area / 0.25, rel=1e-9)


def test_png_modes(tmp_path):
    base = np.zeros((60, 60), dtype=np.uint8)
    base[10:50, 15:45] = 255
    grey = load_mask(save_png(tmp_path / "l.png", base))
    area = grey.area
    # 1-bit, 16-bit, colour and a cut-out with a transparent background all read the same.
    assert load_mask(save_png(tmp_path / "b.png", base > 0)).area == pytest.approx(area)
    assert load_mask(save_png(tmp_path / "i16.png", base.astype(np.uint16) * 200)).area == pytest.approx(area)  # fmt: skip
    rgb = np.stack([base, base // 2, base], axis=-1)
    s_rgb = load_mask(save_png(tmp_path / "rgb.png", rgb))
    assert s_rgb.area == pytest.approx(area)
    assert any("converted to grey levels" in n for n in s_rgb.notes)
    rgba = np.zeros((60, 60, 4), dtype=np.uint8)
    rgba[..., :3] = 90  # the same colour everywhere: only alpha tells the object apart
    rgba[..., 3] = base
    s_a = load_mask(save_png(tmp_path / "rgba.png", rgba))
    assert s_a.area == pytest.approx(area)
    assert any("alpha channel was used" in n for n in s_a.notes)
    pal = Image.fromarray(base).convert("P")
    pal.save(tmp_path / "p.png")
    assert load_mask(tmp_path / "p.png").area == pytest.approx(area)


@pytest.mark.parametrize(
    ("array", "message"),
    [
        (np.zeros((10, 10)), r"empty mask: no pixel is above the threshold \(all values are 0\)"),
        (np.ones((10, 10)), "full mask: every pixel is above the threshold 0.5"),
        (np.full((4, 4), np.nan), "non-finite values"),
        (np.zeros((4, 4, 3)), r"2-D image of one channel, got an array of shape \(4, 4, 3\)"),
        (np.zeros((4, 4), dtype=complex), "pixel values must be numbers or booleans"),
        (np.zeros((0, 5)), "empty image"),
    ],
)
def test_bad_arrays(array, message):
    with pytest.raises(InputError, match=message):
        mask_to_shape(array, label="m.npy")


def test_empty_and_full_are_shape_errors():
    m = np.zeros((10, 10))
    m[3:6, 3:6] = 1.0
    with pytest.raises(ShapeError, match=r"m: empty mask: no pixel is above the threshold 2 \(values from 0 to 1\)"):  # fmt: skip
        mask_to_shape(m, threshold=2, label="m")
    with pytest.raises(ShapeError, match="full mask"):
        mask_to_shape(m, threshold=-1, label="m")


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"pixel_size": 0}, "pixel size must be a finite number > 0"),
        ({"pixel_size": -0.1}, "pixel size must be a finite number > 0"),
        ({"pixel_size": math.inf}, "pixel size must be a finite number > 0"),
        ({"tolerance": -1}, "tolerance must be a finite number >= 0"),
        ({"tolerance": math.nan}, "tolerance must be a finite number >= 0"),
        ({"threshold": math.nan}, "threshold must be a finite number"),
        ({"threshold": "half"}, "threshold must be a number"),
        ({"component": -1}, "component must be an integer >= 0"),
        ({"component": 1.5}, "component must be an integer >= 0"),
        ({"component": True}, "component must be an integer >= 0"),
        ({"outline": "bezier"}, "outline must be one of auto, polygon, spline"),
    ],
)
def test_nonsensical_option_values_are_input_errors(options, message):
    m = np.zeros((10, 10))
    m[3:6, 3:6] = 1.0
    with pytest.raises(InputError, match=message):
        mask_to_shape(m, **options)


def test_unknown_options_are_a_type_error(tmp_path):
    np.save(tmp_path / "m.npy", np.eye(5))
    with pytest.raises(TypeError, match="colour"):
        load_mask(tmp_path / "m.npy", colour="red")


def test_bad_files(tmp_path):
    text = tmp_path / "text.png"
    text.write_text("this is not an image\n", encoding="utf-8")
    with pytest.raises(InputError, match=r"text\.png: not a PNG image"):
        read_mask(text)
    noise = np.random.default_rng(0).integers(0, 255, (64, 64), dtype=np.uint8)
    full = save_png(tmp_path / "full.png", noise)
    truncated = tmp_path / "cut.png"
    truncated.write_bytes(full.read_bytes()[:2000])
    with pytest.raises(InputError, match=r"cut\.png: (damaged image|not an image)"):
        read_mask(truncated)
    not_npy = tmp_path / "x.npy"
    not_npy.write_text("nope", encoding="utf-8")
    with pytest.raises(InputError, match=r"x\.npy: not a NumPy \.npy array"):
        read_mask(not_npy)
    pickled = tmp_path / "obj.npy"
    np.save(pickled, np.array([{"a": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(
        InputError, match=r"obj\.npy: a \.npy mask holds booleans, integers or floats, not object"
    ):
        read_mask(pickled)
    with pytest.raises(InputError, match="missing.png: cannot read file: No such file"):
        read_mask(tmp_path / "missing.png")
