"""The foundation commands, run as a user runs them: shapes, info, dual, and bad input."""

from __future__ import annotations

import json

import pytest


def test_shapes_lists_the_builtins(cli):
    r = cli("shapes", "--json")
    assert r.returncode == 0
    names = [s["name"] for s in r.json()["shapes"]]
    for required in (
        "paper-quadrangle",
        "square",
        "rectangle",
        "ellipse",
        "L-shape",
        "star",
        "comb",
    ):
        assert required in names


def test_info_json_keys_and_values(cli):
    r = cli("info", "paper-quadrangle", "--json")
    assert r.returncode == 0, r.stderr
    d = r.json()
    for key in ("name", "perimeter", "area", "centroid", "corners", "convex", "reoriented"):
        assert key in d
    assert d["perimeter"] == pytest.approx(19.330, abs=5e-4)
    assert d["corners"] == pytest.approx([1.683, 6.000, 11.350, 17.459], abs=5e-4)
    assert d["convex"] is True and d["reoriented"] is False


def test_info_says_clockwise_input_was_reoriented(cli, tmp_path):
    p = tmp_path / "cw.json"
    p.write_text(
        json.dumps({"name": "cw", "kind": "polygon", "vertices": [[0, 0], [0, 1], [1, 1], [1, 0]]})
    )
    r = cli("info", p, "--json")
    assert r.returncode == 0 and r.json()["reoriented"] is True
    text = cli("info", p)
    assert "reoriented yes" in text.stdout and "clockwise" in text.stdout


def test_dual_json_for_fig2_c(cli, tmp_path):
    # Fig. 2 as a rectangle: R = (0, 5) on the left side, C = (2, 5) straight across.
    p = tmp_path / "fig2.json"
    p.write_text(
        json.dumps(
            {
                "name": "fig2",
                "kind": "polygon",
                "vertices": [[0, 10], [0, 0], [2, 0], [2, 10]],
                "start": 5.0,
            }
        )
    )
    r = cli("dual", p, "--angle", "20", "--base", "0", "--other", "12", "--json")
    assert r.returncode == 0, r.stderr
    d = r.json()
    for key in ("base_segment", "other_segment", "translation", "intersect", "point"):
        assert key in d
    assert d["intersect"] is True
    assert d["point"] == pytest.approx([0.0, 0.2], abs=1e-12)
    flat = [x for end in d["base_segment"] for x in end]
    assert flat == pytest.approx([0.2 * 0.36397023, 0.2, -0.2 * 0.36397023, 0.2], abs=1e-8)
    assert d["translation"] == 0.0
    # Same with --mu tan(20 deg) and another base height: the verdict does not change.
    r2 = cli(
        "dual",
        p,
        "--mu",
        "0.36397023426620234",
        "--base",
        "0",
        "--other",
        "12",
        "--base-height",
        "1",
        "--json",
    )
    assert r2.json()["intersect"] is True and r2.json()["base_segment"][0][1] == pytest.approx(1.0)


def test_dual_text_output(cli):
    r = cli("dual", "paper-quadrangle", "--angle", "30", "--base", "0", "--other", "7.62")
    assert r.returncode == 0
    assert "intersect: graspable" in r.stdout


@pytest.mark.parametrize(
    "args",
    [
        ["info", "no-such-shape"],
        ["info", "{dir}"],
        ["info", "{bad_json}"],
        ["info", "{self_x}"],
        ["info", "{two_pts}"],
        ["info", "{dup}"],
        ["info", "{flat}"],
        ["info", "{nan}"],
        ["info", "{kind}"],
        ["dual", "square", "--angle", "90", "--base", "0", "--other", "4"],
        ["dual", "square", "--angle", "-1", "--base", "0", "--other", "4"],
        ["dual", "square", "--angle", "thirty", "--base", "0", "--other", "4"],
        ["dual", "square", "--angle", "nan", "--base", "0", "--other", "4"],
        ["dual", "square", "--mu", "-0.5", "--base", "0", "--other", "4"],
        ["dual", "square", "--angle", "30", "--base", "inf", "--other", "4"],
        ["dual", "square", "--angle", "30", "--base", "0", "--other", "nan"],
        ["dual", "square", "--angle", "30", "--base", "0", "--other", "4", "--base-height", "0"],
        ["dual", "square", "--angle", "30", "--mu", "1", "--base", "0", "--other", "4"],
        ["dual", "square", "--base", "0", "--other", "4"],
        ["nonsense-command"],
    ],
)
def test_every_bad_input_gives_status_2_and_one_line(cli, tmp_path, args):
    files = {
        "dir": tmp_path,
        "bad_json": ("bad.json", "{not json"),
        "self_x": ("x.json", '{"kind": "polygon", "vertices": [[0,0],[2,2],[2,0],[0,2]]}'),
        "two_pts": ("t.json", '{"kind": "polygon", "vertices": [[0,0],[1,0],[0,0]]}'),
        "dup": ("d.csv", "0,0\n1,0\n1,0\n0,1\n"),
        "flat": ("f.csv", "0,0\n1,1\n2,2\n"),
        "nan": ("n.csv", "0,0\n1,nan\n0,1\n"),
        "kind": ("k.json", '{"kind": "torus"}'),
    }
    resolved = []
    for a in args:
        if a.startswith("{"):
            item = files[a[1:-1]]
            if isinstance(item, tuple):
                path = tmp_path / item[0]
                path.write_text(item[1])
                a = str(path)
            else:
                a = str(item)
        resolved.append(a)
    r = cli(*resolved)
    assert r.returncode == 2, (args, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "Traceback" not in r.stderr and "error" in lines[0]
    assert r.stdout == ""
