"""Work bounds (issue 27): time bounds where the size bounds do not imply them.

Each bound is a count taken before the work it bounds (``config``: MAX_CROSSING_PAIRS,
MAX_JSON_VALUES, MAX_CSV_LINES, MAX_CONTACT_PAIRS, MAX_MASK_CONTOUR_CELLS). Its exact edge
(at the count accepted, one over refused) is tested in-process over generated families, with
the cap set to the family's own count; the CLI's promise (just under the real cap accepted
inside the harness's memory and time limits, just over refused in one line with exit 2) runs
in a subprocess on one case of each family here, the product of families under ``-m slow``.
The rewritten steps (the compiled self-intersection sweep, the Douglas-Peucker loop, the
choice of the outer contour) are checked against the computations they replace.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from hostile import run_hostile

from dualgrasp import config
from dualgrasp.errors import InputError, ShapeError
from dualgrasp.geometry import shapes
from dualgrasp.geometry.segments import segments_intersect
from dualgrasp.io import files, mask

#: Numpy's warnings are errors in every subprocess run here: none may reach the user.
STRICT = {"PYTHONWARNINGS": "error::RuntimeWarning"}
#: Hang guard of an accepted run just under a real cap (each takes a few seconds alone;
#: generous, for a loaded machine: the bound is the harness's, not a wall-clock assertion).
ACCEPTED_TIMEOUT = 240.0
slow = pytest.mark.slow


# --------------------------------------------------------------------------------------
# Families
# --------------------------------------------------------------------------------------


def zigzag(n: int, width: float = 1000.0) -> np.ndarray:
    """A thin zigzag band of ``n`` vertices: every edge spans the whole width along x."""
    k = n // 2
    i = np.arange(k)
    p = np.stack([np.where(i % 2 == 1, width, 0.0), i.astype(float)], -1)
    return np.vstack([p, (p + [0.5, 0.0])[::-1]])


def comb(n: int, length: float = 1000.0) -> np.ndarray:
    """A comb of about ``n`` vertices with teeth along x, all side by side along x."""
    v = [(0.0, 0.0)]
    for t in range((n - 2) // 4):
        y = 2.0 * t
        v += [(length, y), (length, y + 1), (1.0, y + 1), (1.0, y + 2)]
    v[-1] = (0.0, v[-1][1])
    return np.array(v)


def spiral(n: int, width: float = 0.4) -> np.ndarray:
    """A square spiral band of ``n`` vertices: long edges side by side along x and y alike."""
    k = n // 2
    dirs = np.array([[1, 0], [0, 1], [-1, 0], [0, -1]], float)
    lengths = (np.arange(k - 1) // 2 + 1).astype(float)
    c = np.vstack([[0.0, 0.0], np.cumsum(dirs[np.arange(k - 1) % 4] * lengths[:, None], axis=0)])
    t = np.diff(c, axis=0)
    t /= np.linalg.norm(t, axis=1)[:, None]
    left = np.stack([-t[:, 1], t[:, 0]], -1)
    miter = np.vstack([left[:1], left]) + np.vstack([left, left[-1:]])
    return np.vstack([c + 0.5 * width * miter, (c - 0.5 * width * miter)[::-1]])


def rotated(v: np.ndarray, deg: float) -> np.ndarray:
    c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
    return v @ np.array([[c, s], [-s, c]])


POLYGONS = {"zigzag": zigzag, "comb": comb, "spiral": spiral}


def edge_pairs(v: np.ndarray) -> int:
    """The count the check is bounded by: the fewer of its two sweeps' pairs."""
    return min(shapes.crossing_pairs(v))


def at_the_cap(make, cap: int, lo: int = 8, hi: int = 200_000) -> int:
    """The largest ``n`` whose polygon ``make(n)`` sweeps at most ``cap`` pairs."""
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if edge_pairs(make(mid)) <= cap else (lo, mid)
    return lo


def mask_family(kind: str, side: int, image: int | None = None, seed: int = 0) -> np.ndarray:
    """A two-valued image of ``image`` pixels a side with a ``kind`` patch of ``side`` in it."""
    image = image or side + 4
    rng = np.random.default_rng(seed)
    if kind == "noise":
        p = rng.random((side, side)) < 0.5
    elif kind == "checkerboard":
        p = (np.add.outer(np.arange(side), np.arange(side)) % 2).astype(bool)
    elif kind == "stripes":  # one-pixel stripes joined along the bottom: one component
        p = np.zeros((side, side), dtype=bool)
        p[:, ::2] = True
        p[-1, :] = True
    elif kind == "loose stripes":  # not joined: the largest component is one stripe
        p = np.zeros((side, side), dtype=bool)
        p[:, ::2] = True
    else:  # pragma: no cover - a test's typo
        raise ValueError(kind)
    m = np.zeros((image, image), dtype=bool)
    r0 = (image - side) // 2
    m[r0 : r0 + side, r0 : r0 + side] = p
    return m


MASKS = ["noise", "checkerboard", "stripes"]


def outline_cells(m: np.ndarray) -> int:
    """The cells the loader counts: the largest 8-connected component's, padded by one."""
    from skimage import measure

    labels, count = measure.label(m, connectivity=2, return_num=True)
    largest = int(np.argmax(np.bincount(labels.ravel())[1:])) + 1
    return mask.contour_cells(np.pad((labels == largest).astype(float), 1), 0.5)


def mask_at_the_cap(kind: str, cap: int) -> int:
    """The largest patch side of ``kind`` whose outline crosses at most ``cap`` cells."""
    lo, hi = 4, 4096
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if outline_cells(mask_family(kind, mid)) <= cap else (lo, mid)
    return lo


def png(path: Path, m: np.ndarray) -> Path:
    from PIL import Image

    Image.fromarray(m).save(path)
    return path


def pairs_rows(n: int, seed: int = 0) -> list[str]:
    """``n`` contact pairs on the unit circle (inward normals), one CSV row each."""
    t = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, (n, 2))
    c, s = np.cos(t), np.sin(t)
    a = np.stack([c[:, 0], s[:, 0], -c[:, 0], -s[:, 0], c[:, 1], s[:, 1], -c[:, 1], -s[:, 1]], -1)
    return [",".join(f"{x:.6f}" for x in row) for row in a]


PAIRS_HEADER = "x1,y1,nx1,ny1,x2,y2,nx2,ny2"


def polygon_json(path: Path, v: np.ndarray) -> Path:
    path.write_text(json.dumps({"kind": "polygon", "vertices": np.asarray(v).tolist()}))
    return path


def refused(args: list, watch: Path, *fragments: str) -> None:
    """The CLI refuses in one line, exit 2, inside the harness's memory and time limits."""
    r = run_hostile([str(a) for a in args], watch=watch, env=STRICT)
    r.assert_refused(*fragments)
    assert "Warning" not in r.stderr, r.stderr


def accepted(args: list, watch: Path) -> str:
    """The CLI succeeds inside the harness's memory limit and the hang guard: its stdout."""
    r = run_hostile([str(a) for a in args], watch=watch, env=STRICT, timeout=ACCEPTED_TIMEOUT)
    assert not r.timed_out, "the run was not bounded: it hit the harness's time limit"
    assert r.returncode == 0, r.stderr[-2000:]
    assert "Traceback" not in r.stderr and "Warning" not in r.stderr, r.stderr[-2000:]
    assert not r.changed, r.changed
    return r.stdout


class _BigInputs:
    """The issue's large inputs, each written on first use (by the tests an xdist worker
    runs), in a directory of its own (the harness hashes the directory it watches)."""

    def __init__(self, root: Path) -> None:
        self.root, self.made = root, {}

    def __getitem__(self, key: str) -> Path:
        if key not in self.made:
            d = self.root / key.replace(" ", "-")
            d.mkdir()
            self.made[key] = self._write(key, d)
        return self.made[key]

    @staticmethod
    def _write(key: str, d: Path) -> Path:
        if key == "json":  # 60 MB of [x,y] pairs, 10^7 vertices: the issue's file
            f = d / "v10m.json"
            f.write_text('{"kind":"polygon","vertices":[' + ",".join(["[1,2]"] * 10**7) + "]}")
        elif key == "csv":
            f = d / "v6m.csv"
            f.write_text("0.12,0.34\n" * 6_000_000)
        elif key == "pairs":  # the issue's 3 x 10^6 pairs (51 MB)
            f = d / "pairs3m.csv"
            f.write_text(PAIRS_HEADER + "\n" + "0,0,1,0,2,1,-1,0\n" * 3_000_000)
        elif key == "zigzag":
            f = polygon_json(d / "zigzag200k.json", zigzag(config.MAX_VERTICES))
        else:  # a mask of the pixel cap
            f = png(d / f"{key.replace(' ', '-')}4096.png", mask_family(key, 4096, image=4096))
        return f


@pytest.fixture(scope="module")
def big(tmp_path_factory) -> _BigInputs:
    return _BigInputs(tmp_path_factory.mktemp("big"))


# --------------------------------------------------------------------------------------
# Polygons: the self-intersection sweep (MAX_CROSSING_PAIRS)
# --------------------------------------------------------------------------------------


def exhaustive_crossing(v: np.ndarray) -> str | None:
    """What the batched sweep this check replaced reported: every pair of non-adjacent edges
    whose x extents overlap, tested with the one predicate; the first crossing in the order of
    the x-sweep (edges sorted by their left end, stably). The polygon is the one
    :func:`shapes.polygon` checks: a closing vertex equal to the first is dropped first."""
    if len(v) >= 2 and np.array_equal(v[0], v[-1]):
        v = v[:-1]
    m = len(v)
    a, b = v, np.roll(v, -1, axis=0)
    i, j = np.triu_indices(m, 1)
    keep = (j > i + 1) & ~((i == 0) & (j == m - 1))
    i, j = i[keep], j[keep]
    xlo, xhi = np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0])
    near = np.maximum(xlo[i], xlo[j]) <= np.minimum(xhi[i], xhi[j])
    i, j = i[near], j[near]
    hit, _ = segments_intersect(a[i], b[i], a[j], b[j], with_point=False)
    if not np.any(hit):
        return None
    rank = np.empty(m, dtype=np.intp)
    rank[np.argsort(xlo, kind="stable")] = np.arange(m)
    i, j = i[hit], j[hit]
    p, q = np.minimum(rank[i], rank[j]), np.maximum(rank[i], rank[j])
    k = np.lexsort((q, p))[0]
    i, j = int(i[k]), int(j[k])
    return (
        f"self-intersection: edge {i} ({a[i].tolist()} -> {b[i].tolist()}) "
        f"crosses edge {j} ({a[j].tolist()} -> {b[j].tolist()})"
    )


def random_polygons(count: int, seed: int) -> list[np.ndarray]:
    """Polygons that cross, touch or nearly touch themselves, stretched along x or y (so that
    either sweep is the one chosen)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        n = int(rng.integers(4, 40))
        kind = k % 4
        if kind == 0:  # random points: most cross
            v = rng.random((n, 2))
        elif kind == 1:  # grid points: touching vertices, collinear overlaps
            v = rng.integers(0, 4, (n, 2)).astype(float)
        elif kind == 2:  # star-shaped, one vertex a rounding away from another
            t = np.sort(rng.uniform(0, 2 * np.pi, n))
            v = np.stack([np.cos(t), np.sin(t)], -1) * rng.uniform(0.5, 1.0, (n, 1))
            v[0] = v[n // 2] + rng.normal(0.0, 1e-12, 2)
        else:  # collinear runs along a tilted line, offsets at the tolerance
            t = rng.integers(0, 5, n).astype(float)
            off = rng.integers(0, 2, n) * rng.choice([0.0, 1e-12, 3e-12, 1e-11], n)
            v = np.stack([t + 0.6 * off, 0.5 * t - 0.8 * off + rng.integers(0, 2, n)], -1) * 7.3
        out.append(v * [[1.0, 1.0], [100.0, 1.0], [1.0, 100.0]][k % 3])
    return out


def polygon_problem(v: np.ndarray) -> str | None:
    try:
        shapes.polygon(v)
    except ShapeError as exc:
        return str(exc)
    return None


@pytest.mark.parametrize("seed, count", [(0, 400), pytest.param(1, 3000, marks=slow), pytest.param(2, 3000, marks=slow)])  # fmt: skip
def test_the_sweep_reports_the_crossing_the_exhaustive_sweep_reports(seed, count):
    modes = set()
    compared = 0
    for v in random_polygons(count, seed):
        got = polygon_problem(v)
        if got is not None and not got.startswith("self-intersection: edge"):
            continue  # refused by a check before the sweep (the same code as before)
        x_pairs, y_pairs = shapes.crossing_pairs(v)
        modes.add("x" if x_pairs <= y_pairs else "y")
        assert got == exhaustive_crossing(v), v.tolist()
        compared += 1
    assert modes == {"x", "y"} and compared > count // 3


@pytest.mark.parametrize("family", list(POLYGONS))
@pytest.mark.parametrize("deg", [0, 45, pytest.param(90, marks=slow), pytest.param(30, marks=slow)])
@pytest.mark.parametrize("n", [600, pytest.param(3000, marks=slow)])
def test_crossing_pairs_edge(family, deg, n, monkeypatch):
    v = rotated(POLYGONS[family](n), deg)
    count = edge_pairs(v)
    monkeypatch.setattr(shapes, "MAX_CROSSING_PAIRS", count)  # at the cap: accepted
    assert shapes.polygon(v).area > 0
    monkeypatch.setattr(shapes, "MAX_CROSSING_PAIRS", count - 1)
    with pytest.raises(InputError, match=rf"would test {count:,} pairs .* more than the {count - 1:,}") as e:  # fmt: skip
        shapes.polygon(v)
    assert not isinstance(e.value, ShapeError)  # a work bound, not a property of the shape


def test_zigzags_and_combs_along_an_axis_stay_near_linear():
    # 200,000 vertices: 2 x 10^10 pairs side by side along x, 5 x 10^5 along y (the sweep
    # takes that axis: the count is linear, and so is the work).
    for make in (zigzag, comb):
        x_pairs, y_pairs = shapes.crossing_pairs(make(config.MAX_VERTICES))
        assert x_pairs > 10**10 and y_pairs < 3 * config.MAX_VERTICES
        assert shapes.crossing_pairs(rotated(make(config.MAX_VERTICES), 90))[0] < 3 * config.MAX_VERTICES  # fmt: skip


def test_the_bound_names_the_file_in_each_format(monkeypatch, tmp_path):
    monkeypatch.setattr(shapes, "MAX_CROSSING_PAIRS", 10)
    v = spiral(40)
    j = polygon_json(tmp_path / "s.json", v)
    c = tmp_path / "s.csv"
    c.write_text("".join(f"{x},{y}\n" for x, y in v.tolist()))
    s = tmp_path / "s.svg"
    d = "M " + " L ".join(f"{x} {y}" for x, y in v.tolist()) + " Z"
    s.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>')
    for f in (j, c, s):
        with pytest.raises(InputError, match=rf"^{re.escape(str(f))}: .*more than the 10 it may test"):  # fmt: skip
            files.load_shape(f)


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_cli_zigzag_of_the_vertex_cap_within_limits(big):
    # The issue's instance: info and gsi on a 200,000-vertex zigzag ran past 120 s.
    out = accepted(["info", big["zigzag"]], big["zigzag"].parent)
    assert f"({config.MAX_VERTICES} vertices)" in out and "convex     no" in out


@pytest.mark.acceptance  # the release tier
@pytest.mark.parametrize("family", ["zigzag", "comb"])
def test_cli_gsi_on_a_comb_or_zigzag_of_the_vertex_cap(family, tmp_path):
    f = polygon_json(tmp_path / f"{family}.json", POLYGONS[family](config.MAX_VERTICES))
    out = json.loads(accepted(["gsi", f, "--angle", "30", "--json"], tmp_path))
    assert out["curves"][0]["half_angle_deg"] == 30.0


@pytest.mark.parametrize(
    "family, deg",
    [("spiral", 0), pytest.param("zigzag", 45, marks=slow), pytest.param("comb", 45, marks=slow)],
)
def test_cli_crossing_pairs_at_the_real_cap(family, deg, tmp_path):
    """Just under the cap accepted (the worst: a 45-degree zigzag, every pair reaching the
    predicate), just over refused before any pair is tested."""
    cap = config.MAX_CROSSING_PAIRS

    def make(n: int) -> np.ndarray:
        return rotated(POLYGONS[family](n), deg)

    n = at_the_cap(make, cap)
    over = next(k for k in range(n + 1, n + 8) if edge_pairs(make(k)) > cap)
    f = polygon_json(tmp_path / "over.json", make(over))
    refused(["info", f], tmp_path, f"would test {edge_pairs(make(over)):,} pairs", f"more than the {cap:,}")  # fmt: skip
    f.unlink()
    accepted(["info", polygon_json(tmp_path / "under.json", make(n))], tmp_path)


# --------------------------------------------------------------------------------------
# JSON values, CSV lines: counted before any number is converted
# --------------------------------------------------------------------------------------


def count_values(data) -> int:
    """The values of a decoded JSON document, walked."""
    stack, n = [data], 0
    while stack:
        v = stack.pop()
        n += 1
        if isinstance(v, list):
            stack.extend(v)
        elif isinstance(v, dict):
            stack.extend(v.values())
    return n


def json_texts(n: int) -> dict[str, str]:
    """A polygon of ``n`` vertices written in several ways."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    v = np.round(np.stack([np.cos(t), np.sin(t)], -1) * 100, 6).tolist()
    doc = {"name": "ring", "kind": "polygon", "vertices": v}
    return {
        "compact": json.dumps(doc, separators=(",", ":")),
        "indented": json.dumps(doc, indent=2),
        "metadata": json.dumps(
            {**doc, "start": 0.5, "source": {"tool": "x", "ids": list(range(50))}}
        ),  # fmt: skip
    }


@pytest.mark.parametrize("style", ["compact", "indented", "metadata"])
@pytest.mark.parametrize("n", [3, 500, pytest.param(20_000, marks=slow)])
def test_json_values_edge(style, n, monkeypatch, tmp_path):
    text = json_texts(n)[style]
    count = files.json_values(text)
    assert count == count_values(json.loads(text))  # no empty container, no comma in a string
    f = tmp_path / "p.json"
    f.write_text(text)
    monkeypatch.setattr(files, "MAX_JSON_VALUES", count)
    assert len(files.read_shape_json(f).vertices) == n
    monkeypatch.setattr(files, "MAX_JSON_VALUES", count - 1)

    def never(*args):  # pragma: no cover - called only if the bound came after decoding
        raise AssertionError("decoded before the values were counted")

    monkeypatch.setattr(files, "parse_json", never)
    with pytest.raises(InputError, match=rf"p.json: the JSON holds about {count:,} values .* more than the {count - 1:,}"):  # fmt: skip
        files.read_shape_json(f)


def test_json_values_bound_the_values_of_any_document():
    # Empty containers and commas or brackets in strings only raise the count: an upper bound.
    for text in ('{"a": [], "b": {}, "c": "x, [y"}', "[[], [[]], {}]", '"a,b"', "3", "[1, 2]"):
        assert files.json_values(text) >= count_values(json.loads(text)), text


def test_json_depth_linear_in_brackets_only():
    # The depth scan keeps 8 bytes a bracket (it kept 24 a byte of the file), same answers.
    assert files.json_depth('{"a": "[[[", "b": [[[1]], [2]], "c": "\\"]]"}') == 4
    assert files.json_depth("[" * 70 + "]" * 70) == 70 and files.json_depth("{}") == 1
    assert files.json_depth('"[["') == 0


LINE_TEXTS = {
    "lf": "x,y\n0,0\n1,0\n0,1\n",
    "crlf, no last break": "x,y\r\n0,0\r\n1,0\r\n0,1",
    "cr": "0,0\r1,0\r0,1\r",
    "comments and blanks": "# ring\n\nx,y\n0,0\n  \n1,0\n# more\n0,1\n\n",
    "mixed breaks": "0,0\n1,0\r\n\r0,1\x0c# x\x1c\x1d\x1e\x85\u2028\u2029\v",
}


@pytest.mark.parametrize("label", list(LINE_TEXTS))
def test_line_count_is_splitlines(label):
    text = LINE_TEXTS[label]
    assert files.line_count(text) == len(text.splitlines())


def test_line_count_is_splitlines_on_random_texts():
    rng = np.random.default_rng(0)
    alphabet = list("ab,#\n\r\n\r ") + ["\v", "\f", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029", "\r\n"]  # fmt: skip
    for _ in range(3000):
        text = "".join(rng.choice(alphabet, int(rng.integers(0, 30))))
        assert files.line_count(text) == len(text.splitlines()), repr(text)


@pytest.mark.parametrize("label", ["lf", "crlf, no last break", "cr", "comments and blanks"])
def test_csv_lines_edge(label, monkeypatch, tmp_path):
    text = LINE_TEXTS[label]
    f = tmp_path / "ring.csv"
    f.write_bytes(text.encode())
    lines = len(text.splitlines())
    monkeypatch.setattr(files, "MAX_CSV_LINES", lines)
    assert len(files.read_shape_csv(f).vertices) == 3
    monkeypatch.setattr(files, "MAX_CSV_LINES", lines - 1)
    with pytest.raises(InputError, match=rf"ring.csv: {lines:,} lines, more than the {lines - 1:,} a CSV shape may have"):  # fmt: skip
        files.read_shape_csv(f)


def test_cli_the_issues_json_and_csv_refused_before_decoding(big):
    refused(["info", big["json"]], big["json"].parent, "about 30,000,003 values", "more than the 800,000", "MAX_JSON_VALUES")  # fmt: skip
    refused(["info", big["csv"]], big["csv"].parent, "6,000,000 lines", "more than the 400,000", "MAX_CSV_LINES")  # fmt: skip


@pytest.mark.parametrize("fmt", ["json", pytest.param("csv", marks=slow)])
def test_cli_just_under_the_json_and_csv_bounds(fmt, tmp_path):
    """Just under: the file is read, then refused by the vertex cap (its own bound), bounded."""
    if fmt == "json":  # the most vertices a JSON under MAX_JSON_VALUES can hold
        n = (config.MAX_JSON_VALUES - 3) // 3 - 1
        text = '{"vertices":[' + ",".join(f"[{k},{k % 7}]" for k in range(n)) + "]}"
        assert files.json_values(text) <= config.MAX_JSON_VALUES
    else:  # every line a vertex
        n = config.MAX_CSV_LINES
        text = "".join(f"{k},{k % 7}\n" for k in range(n))
    f = tmp_path / f"under.{fmt}"
    f.write_text(text)
    r = run_hostile(["info", f], watch=tmp_path, env=STRICT, timeout=ACCEPTED_TIMEOUT)
    r.assert_refused(f"more than the {config.MAX_VERTICES:,}")


# --------------------------------------------------------------------------------------
# Contact pairs (MAX_CONTACT_PAIRS)
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("layout", ["lf", "crlf", "comments"])
@pytest.mark.parametrize("k", [1, 40])
def test_contact_pairs_edge(layout, k, monkeypatch, tmp_path):
    rows = pairs_rows(k)
    if layout == "comments":  # a comment and a blank line count as lines too
        rows = ["# measured", *rows[:-1], "", rows[-1]]
    text = ("\r\n" if layout == "crlf" else "\n").join([PAIRS_HEADER, *rows]) + "\n"
    f = tmp_path / "p.csv"
    f.write_bytes(text.encode())
    lines = len(text.splitlines())
    monkeypatch.setattr(files, "MAX_CONTACT_PAIRS", lines - 1)
    assert len(files.read_contact_pairs(f)) == k
    monkeypatch.setattr(files, "MAX_CONTACT_PAIRS", lines - 2)
    with pytest.raises(InputError, match=rf"p.csv: {lines:,} lines, up to {lines - 1:,} contact pairs, more than the {lines - 2:,}"):  # fmt: skip
        files.read_contact_pairs(f)


def test_cli_the_issues_pairs_file_refused_before_converting(big):
    refused(
        ["check", "--contacts", big["pairs"], "--angle", "30"], big["pairs"].parent,
        "up to 3,000,000 contact pairs", "more than the 20,000", "MAX_CONTACT_PAIRS",
    )  # fmt: skip


@slow
def test_cli_contact_pairs_at_the_real_cap(tmp_path):
    cap = config.MAX_CONTACT_PAIRS
    rows = pairs_rows(cap + 1)
    over = tmp_path / "over.csv"
    over.write_text("\n".join([PAIRS_HEADER, *rows]) + "\n")
    refused(["check", "--contacts", over, "--angle", "30"], tmp_path, f"up to {cap + 1:,} contact pairs")  # fmt: skip
    over.unlink()
    under = tmp_path / "under.csv"
    under.write_text("\n".join([PAIRS_HEADER, *rows[:cap]]) + "\n")
    out = accepted(["check", "--contacts", under, "--angle", "30"], tmp_path)
    assert f"{cap:,} pairs" in out


# --------------------------------------------------------------------------------------
# Masks: the cells an outline crosses (MAX_MASK_CONTOUR_CELLS)
# --------------------------------------------------------------------------------------


def test_contour_cells_counts_the_cells_marching_squares_crosses():
    from skimage import measure

    rng = np.random.default_rng(0)
    for _ in range(200):
        h, w = rng.integers(2, 30, 2)
        v = rng.random((h, w)) * rng.choice([1.0, 255.0])
        level = float(rng.uniform(v.min(), v.max()))
        above = v > level
        quads = above[:-1, :-1].astype(int) + above[:-1, 1:] + above[1:, :-1] + above[1:, 1:]
        cells = mask.contour_cells(v, level)
        assert cells == int(np.count_nonzero((quads > 0) & (quads < 4)))
        # each crossed cell gives a segment, or two (a saddle): the tracing's work is bounded
        points = sum(len(c) for c in measure.find_contours(v, level))
        assert points <= 4 * cells + 2


def contour_families() -> list[list[np.ndarray]]:
    """The contour lists of masks of each family (ties and near-ties of areas included)."""
    from skimage import measure

    out = []
    for kind in (*MASKS, "loose stripes"):
        for side in (6, 17, 40):
            m = mask_family(kind, side, image=side + 6, seed=side)
            cs = measure.find_contours(np.pad(m.astype(float), 1), 0.5, fully_connected="high")
            out.append([c for c in cs if len(c) > 3])
    square = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], float)
    out.append([square + k for k in range(5)])  # equal areas: the first
    out.append([square, square * (1 + 1e-15), square * 2.0, square * 2.0 * (1 - 1e-16)])
    return out


def test_the_outer_contour_is_the_per_contour_argmax():
    for contours in contour_families():
        want = int(np.argmax([abs(mask._shoelace(c)) for c in contours]))
        assert mask._largest(contours) == want


@pytest.mark.parametrize("tolerances, per_mask", [((0.05, 1.0), 2), pytest.param((0.0, 0.05, 0.3, 0.5, 1.0, 2.5), 8, marks=slow)])  # fmt: skip
def test_approximate_polygon_is_skimages_bit_for_bit(tolerances, per_mask):
    from skimage import measure

    for contours in contour_families():
        for c in contours[:per_mask]:
            closed = np.vstack([c, c[:1]])
            for tol in tolerances:
                want = measure.approximate_polygon(closed, tol)
                got = mask.approximate_polygon(closed, tol)
                assert got.shape == want.shape and np.array_equal(got, want)


@pytest.mark.parametrize("kind", [*MASKS, "loose stripes"])
@pytest.mark.parametrize("side", [40, pytest.param(150, marks=slow)])
def test_contour_cells_edge(kind, side, monkeypatch):
    m = mask_family(kind, side)
    monkeypatch.setattr(config, "MAX_MASK_CONTOUR_CELLS", 0)
    with pytest.raises(InputError, match="cells of 2 x 2 pixels") as e:
        mask.mask_to_shape(m)
    cells = int(re.search(r"crosses ([\d,]+) cells", str(e.value)).group(1).replace(",", ""))
    assert cells == outline_cells(m)
    monkeypatch.setattr(config, "MAX_MASK_CONTOUR_CELLS", cells)  # at the cap: traced
    assert mask.mask_to_shape(m).area > 0
    monkeypatch.setattr(config, "MAX_MASK_CONTOUR_CELLS", cells - 1)
    with pytest.raises(InputError, match=rf"mask: the outline of component 0 .* crosses {cells:,} cells .* more than the {cells - 1:,}"):  # fmt: skip
        mask.mask_to_shape(m)


def test_a_work_bound_in_the_simplified_outline_is_not_retried(monkeypatch):
    # Douglas-Peucker retries smaller tolerances when its polygon is not simple; a work
    # bound of the polygon's checks ends the load at once, naming the mask.
    calls = []
    real = shapes.polygon

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(shapes, "polygon", counting)  # the module every outline is built by
    monkeypatch.setattr(shapes, "MAX_CROSSING_PAIRS", 0)
    with pytest.raises(InputError, match=r"^mask: the outline \(\d+ vertices\): the self-intersection check"):  # fmt: skip
        mask.mask_to_shape(mask_family("stripes", 30))
    assert len(calls) == 1


@pytest.mark.parametrize("kind", ["noise", pytest.param("checkerboard", marks=slow)])
def test_cli_the_issues_masks_refused_before_tracing(kind, big):
    # (the exact count at the edge: in-process above; 1.4e7 cells for noise, 1.7e7 for this)
    refused(["info", big[kind]], big[kind].parent, "cells of 2 x 2 pixels", "more than the 100,000", "MAX_MASK_CONTOUR_CELLS")  # fmt: skip


@slow
def test_cli_loose_stripes_of_the_pixel_cap_traced(big):
    # 2,048 stripes: the largest (one stripe) is traced, its ~8,000 cells far under the cap.
    r = run_hostile(["info", big["loose stripes"]], watch=big["loose stripes"].parent, env=STRICT, timeout=ACCEPTED_TIMEOUT)  # fmt: skip
    assert r.returncode == 0 and not r.timed_out, r.stderr[-2000:]
    assert "2048 components" in r.stdout + r.stderr and "Traceback" not in r.stderr


@slow
@pytest.mark.parametrize("kind", MASKS)
def test_cli_masks_at_the_real_cap(kind, tmp_path):
    """Just under the cap (in a 4096 x 4096 image, the pixel cap) traced within the harness's
    limits; one patch pixel more refused."""
    cap = config.MAX_MASK_CONTOUR_CELLS
    side = mask_at_the_cap(kind, cap)
    over = png(tmp_path / "over.png", mask_family(kind, side + 1, image=4096))
    refused(["info", over], tmp_path, "more than the 100,000")
    over.unlink()
    accepted(["info", png(tmp_path / "under.png", mask_family(kind, side, image=4096))], tmp_path)


def test_available_cores_off_linux_falls_back_to_the_cpu_count_and_at_least_one(monkeypatch):
    # Without sched_getaffinity (macOS, Windows) the machine's count is taken, and 1 where
    # Python cannot tell it (os.cpu_count() is None): never 0 workers.
    import os

    from dualgrasp import config

    monkeypatch.delattr(os, "sched_getaffinity", raising=False)
    monkeypatch.setattr(os, "cpu_count", lambda: 6)
    assert config.available_cores() == 6
    monkeypatch.setattr(os, "cpu_count", lambda: None)
    assert config.available_cores() == 1
    assert config.cap_workers(4) == 1
