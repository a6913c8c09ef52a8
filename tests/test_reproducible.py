"""Reports byte-reproducible off the machine that made them (issue 30, Deliver 1).

The last bits of a float depend on the CPU's kernels: OpenBLAS picks its kernels by CPU
(``OPENBLAS_CORETYPE`` forces one), NumPy its SIMD loops (``NPY_DISABLE_CPU_FEATURES``), numba
compiles for the host (``NUMBA_CPU_NAME``). Before this issue, OpenBLAS's Nehalem kernels
changed 15 numbers of the demo's ``summary.json`` and the pair the report picks by robust
probability. The rules that make the bytes independent of those bits are tested by value
here; the slow tier runs the demo under other kernels and compares it with the committed
report.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dualgrasp import config
from dualgrasp.report.figures import canonical_svg
from dualgrasp.report.writer import rounded, write_documents
from dualgrasp.robustness.demo import _bound
from dualgrasp.robustness.stats import best, regret

REPO = Path(__file__).resolve().parents[1]


def test_rounded_keeps_the_stated_digits_and_drops_negative_zero():
    # two CPUs' values of the demo's probabilities (last digits apart) round to one number
    assert rounded(0.5926497340705271) == rounded(0.5926497340705272) == 0.59264973
    assert rounded(0.9999999999999949) == rounded(0.9999999999999948) == 1.0
    assert (
        json.dumps(rounded([-0.0, -1e-300, 3, True, None, "x"]))
        == '[0.0, -1e-300, 3, true, null, "x"]'
    )
    assert rounded({"a": (1.23456789012, 2)}) == {"a": [1.2345679, 2]}
    assert config.REPORT_DIGITS == 8  # the figure data (GSI curves) keep 8 digits


def test_summary_json_is_written_rounded(tmp_path):
    write_documents(tmp_path, {"p": 0.9999999759081324, "z": -0.0}, "# r\n", "<p>r</p>\n")
    assert json.loads((tmp_path / "summary.json").read_text()) == {"p": 0.99999998, "z": 0.0}
    assert "-0" not in (tmp_path / "summary.json").read_text()


def test_error_bounds_round_up_and_have_a_floor():
    # the quadrature's estimates on two CPUs (4.88e-15 and 5.00e-15) are one bound
    assert (
        _bound(4.884981308350689e-15)
        == _bound(4.9960036108132044e-15)
        == config.QUADRATURE_ERROR_FLOOR
    )
    assert _bound(9.912788929478111e-05) == _bound(9.912788929511418e-05) == 1e-4
    assert _bound(1.2e-3) == 1.2e-3 and _bound(1.21e-3) == 1.3e-3  # rounded up: still a bound
    assert _bound(0.0) == config.QUADRATURE_ERROR_FLOOR


def test_the_best_pair_ignores_the_last_bits():
    p = np.array([0.3, 0.9999999759081323, 0.9999999759081324, 0.2])
    assert int(np.argmax(p)) == 2  # argmax follows the last bit
    assert best(p) == 1 and best(p[::-1]) == 1  # the first of the tied pairs, either order
    assert best(np.array([0.5, 0.5 + 1e-6, 0.1])) == 1  # a real difference still decides
    assert best(np.array([np.nan, 2.0, 1.0])) == 1
    assert regret(np.array([1.0, 1.0 + 1e-14, 0.0]), np.array([0.4, 0.9, 1.0])) == pytest.approx(
        0.6
    )


def test_canonical_svg_rounds_coordinates_and_nothing_else():
    text = '<?xml version="1.0"?><svg version="1.1"><path id="m4a1b2c-0" d="M 10.1234567 -0.0000001 L 3.5 -0 L -12.99951 7"/></svg>'
    assert (
        canonical_svg(text)
        == '<?xml version="1.0"?><svg version="1.1"><path id="m4a1b2c-0" d="M 10.123 0 L 3.5 0 L -13 7"/></svg>'
    )
    # two coordinates a few ulps apart are one
    a, b = 123.4567891234, float(np.nextafter(123.4567891234, 200))
    assert canonical_svg(f"M {a!r} 0") == canonical_svg(f"M {b!r} 0")


def test_committed_figures_hold_no_negative_zero_or_long_decimals():
    for svg in sorted((REPO / "reports" / "paper" / "figures").glob("*.svg")):
        text = svg.read_text()
        assert canonical_svg(text) == text, (
            f"{svg.name} is not canonical: regenerate with dualgrasp demo"
        )


#: Other kernels on this machine: OpenBLAS's AVX kernels, NumPy without AVX2/FMA, numba for a
#: generic x86-64. (OpenBLAS's SSE-only Nehalem kernels gave the same bytes on 2026-12-23;
#: dropped from .ci/run's 15 minutes, 40 s.)
KERNELS = {
    "sandybridge-no-avx2-generic-numba": {
        "OPENBLAS_CORETYPE": "Sandybridge",
        "NPY_DISABLE_CPU_FEATURES": "AVX2 FMA3 F16C X86_V3",
        "NUMBA_CPU_NAME": "generic",
    },
}


@pytest.mark.slow
@pytest.mark.parametrize("kernels", sorted(KERNELS))
def test_the_demo_under_other_kernels_is_the_committed_report(kernels, tmp_path):
    """`dualgrasp` with no arguments, in a fresh directory and under other kernels, writes
    reports/paper/ byte for byte as committed, so the quick start leaves `git status` clean on
    any machine (nothing is excluded from the comparison: the demo records no date, no
    timings and no output path; floats are rounded where they are written, issue 30)."""
    env = {**os.environ, **KERNELS[kernels], "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    env.pop("SOURCE_DATE_EPOCH", None)
    r = subprocess.run([sys.executable, "-m", "dualgrasp"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert (
        "0.3808" in r.stdout and "0.3765" in r.stdout and "7.62" in r.stdout and "-1.1%" in r.stdout
    )
    s = json.loads((tmp_path / "reports" / "paper" / "summary.json").read_text())
    assert s["provenance"]["date"] is None and s["timings"] is None
    assert s["provenance"]["command"] == "dualgrasp demo --samples 300"
    names = subprocess.run(
        ["git", "-C", str(REPO), "ls-tree", "-r", "--name-only", "HEAD", "--", "reports/paper"],
        capture_output=True, text=True, check=True,
    ).stdout.split()  # fmt: skip
    assert names, "no committed report"
    differ = [
        n for n in names
        if (tmp_path / n).read_bytes()
        != subprocess.run(["git", "-C", str(REPO), "show", f"HEAD:{n}"], capture_output=True, check=True).stdout
    ]  # fmt: skip
    assert not differ, f"under {kernels} the demo differs from the committed report in {differ}"
