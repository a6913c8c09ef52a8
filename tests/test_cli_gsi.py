"""``dualgrasp gsi``, run as a user runs it: JSON keys and values, text, imports, bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest


def test_gsi_json_keys_and_paper_values(cli):
    r = cli("gsi", "paper-quadrangle", "--angle", "30", "--angle", "60", "--json")
    assert r.returncode == 0, r.stderr
    d = r.json()
    assert d["shape"] == "paper-quadrangle"
    assert d["perimeter"] == pytest.approx(19.33, abs=5e-4)
    assert d["base"]["s"] == 0.0
    assert d["base"]["point"] == pytest.approx([0.0, 5.0])
    assert d["base"]["normal"] == pytest.approx([1.0, 0.0])
    assert [c["half_angle_deg"] for c in d["curves"]] == [30.0, 60.0]
    for c in d["curves"]:
        for key in ("optimal", "graspable_sections", "gsi_sections", "discontinuities", "curve"):
            assert key in c
        assert set(c["optimal"]) == {"s", "gsi", "limit_at_corner"}
        assert {"s", "gsi"} <= set(c["curve"])
        assert len(c["curve"]["s"]) == len(c["curve"]["gsi"])
    c30, c60 = d["curves"]
    assert c30["optimal"]["s"] == pytest.approx(7.62, abs=0.01)
    assert c30["optimal"]["gsi"] == pytest.approx(0.1354, abs=5e-4)
    assert c30["graspable_sections"] == [pytest.approx([6.03, 9.67], abs=0.02)]
    assert c30["discontinuities"] == []
    assert c60["optimal"]["s"] == pytest.approx(6.54, abs=0.01)
    assert c60["optimal"]["gsi"] == pytest.approx(0.3765, abs=5e-4)
    expect = [[2.79, 4.24], [6.00, 11.35], [14.45, 16.30]]
    assert len(c60["graspable_sections"]) == 3
    for got, want in zip(c60["graspable_sections"], expect, strict=True):
        assert got == pytest.approx(want, abs=0.02)
    assert c60["gsi_sections"] == [pytest.approx([6.00, 11.35], abs=0.02)]
    jumps = [[j["s"], j["before"], j["after"]] for j in c60["discontinuities"]]
    assert jumps[0] == pytest.approx([6.00, 0.0, 0.372], abs=5e-4)
    assert jumps[1] == pytest.approx([11.35, 0.126, 0.0], abs=5e-4)
    assert "best_pair" not in d


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_gsi_all_pairs_adds_the_best_pair(cli):
    r = cli("gsi", "rectangle", "--angle", "20", "--base", "1", "--all-pairs", "--samples", "48", "--json")  # fmt: skip
    assert r.returncode == 0, r.stderr
    d = r.json()
    assert set(d["best_pair"]) >= {"s1", "s2", "gsi"}
    assert d["best_pair"]["gsi"] == pytest.approx(math.tan(math.radians(20)), rel=1e-9)
    assert d["curves"][0]["best_pair"]["gsi"] == d["best_pair"]["gsi"]
    # Several angles: one best pair per angle, in order.
    r = cli("gsi", "rectangle", "--angle", "20", "--angle", "40", "--base", "1", "--all-pairs", "--samples", "24", "--json")  # fmt: skip
    pairs = r.json()["best_pair"]
    assert [p["half_angle_deg"] for p in pairs] == [20.0, 40.0]


def test_gsi_base_and_mu_options(cli):
    r = cli("gsi", "paper-quadrangle", "--mu", "0.5", "--base", "3", "--base-height", "-2", "--json")  # fmt: skip
    assert r.returncode == 0, r.stderr
    d = r.json()
    assert d["base"]["s"] == 3.0
    assert d["curves"][0]["half_angle_deg"] == pytest.approx(math.degrees(math.atan(0.5)))
    from dualgrasp.dual import gsi
    from dualgrasp.geometry import shapes

    c = gsi.gsi_curve(shapes.builtin("paper-quadrangle"), mu=0.5, base=3.0)
    assert d["curves"][0]["optimal"]["gsi"] == pytest.approx(c.optimal_gsi, rel=1e-12)


def test_gsi_text_output(cli):
    r = cli("gsi", "paper-quadrangle", "--angle", "60")
    assert r.returncode == 0, r.stderr
    out = r.stdout
    assert "OGP  s = 6.54" in out and "GSI = 0.3765" in out
    assert out.count("graspable ") == 3 and "GSI degenerate" in out
    assert "GSI jumps at 6.0000: 0.0000 -> 0.3721" in out


def test_gsi_does_not_import_cvxpy_or_matplotlib():
    code = (
        "import sys, io, contextlib\n"
        "from dualgrasp.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['gsi', 'paper-quadrangle', '--angle', '30', '--all-pairs', '--samples', '50'])\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('cvxpy', 'matplotlib', 'clarabel')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().replace("'", '"')) == []


@pytest.mark.parametrize(
    "args",
    [
        ["gsi", "paper-quadrangle", "--angle", "30", "--base", "1.6834"],  # a corner
        ["gsi", "square", "--angle", "30", "--base", "0"],  # s = 0 of the square is a corner
        ["gsi", "paper-quadrangle", "--angle", "90"],
        ["gsi", "paper-quadrangle", "--angle", "30", "--angle", "nan"],
        ["gsi", "paper-quadrangle", "--mu", "-1"],
        ["gsi", "paper-quadrangle"],
        ["gsi", "paper-quadrangle", "--angle", "30", "--samples", "0"],
        ["gsi", "paper-quadrangle", "--angle", "30", "--samples", "2"],
        ["gsi", "paper-quadrangle", "--angle", "30", "--base", "inf"],
        ["gsi", "paper-quadrangle", "--angle", "30", "--base-height", "0"],
        ["gsi", "no-such-shape", "--angle", "30"],
        ["gsi", "paper-quadrangle", "--angle", "30", "--all-pairs", "--samples", "1"],
    ],
)
def test_gsi_bad_input_gives_status_2_and_one_line(cli, args):
    r = cli(*args)
    assert r.returncode == 2, (args, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "Traceback" not in r.stderr and "error" in lines[0]
    assert r.stdout == ""


def test_gsi_corner_message_is_clear(cli):
    r = cli("gsi", "paper-quadrangle", "--angle", "30", "--base", "1.6834")
    assert "corner" in r.stderr and "normal is undefined" in r.stderr


def test_default_base_moves_off_a_corner(cli):
    # The square's s = 0 is a corner; without --base, R is the middle of the first edge,
    # (0, -1), and the opposite side straight across has GSI tan(30 deg) at s = 4 from R.
    r = cli("gsi", "square", "--angle", "30", "--json")
    assert r.returncode == 0, r.stderr
    d = r.json()
    assert d["base"]["s"] == pytest.approx(1.0)
    assert d["base"]["point"] == pytest.approx([0.0, -1.0])
    curve = d["curves"][0]
    assert curve["optimal"]["s"] == pytest.approx(4.0, abs=1e-6)
    assert curve["optimal"]["gsi"] == pytest.approx(0.5773502691896257, abs=1e-9)


def test_the_text_lists_at_most_twenty_jumps(capsys, tmp_path):
    # A 2000-gon has a (tiny) jump at nearly every corner: the text printed them all.
    import numpy as np

    from dualgrasp.cli import main
    from dualgrasp.cli.gsi import JUMPS_SHOWN

    a = 2 * np.pi * np.arange(2000) / 2000
    f = tmp_path / "ngon.csv"
    np.savetxt(f, np.stack([10 * np.cos(a), 10 * np.sin(a)], 1), delimiter=",")
    assert main(["gsi", str(f), "--angle", "20", "--samples", "200"]) == 0
    out = capsys.readouterr().out
    assert out.count("GSI jumps at") == JUMPS_SHOWN == 20 and "smaller jumps at other corners (every one in --json)" in out  # fmt: skip
