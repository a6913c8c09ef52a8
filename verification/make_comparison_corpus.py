"""Write the SVG and mask shapes of the comparison corpus (issue 18) into a directory.

    python verification/make_comparison_corpus.py OUT_DIR

Deterministic (seed 0): 12 SVG drawings (rectangles, ellipses, rounded rectangles and
polygons as <path>) and 12 masks (.npy arrays: disks, ellipses, blobs and L-shapes at
different pixel sizes). The comparison command of README.md ("Is the GSI a stability
index?") reads them with the built-in shapes and the random families.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np


def _svg(body: str, w: float = 100, h: float = 100) -> str:
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" '
            f'viewBox="0 0 {w} {h}">{body}</svg>\n')  # fmt: skip


def main(out: Path) -> None:
    rng = np.random.default_rng(0)
    out.mkdir(parents=True, exist_ok=True)
    for k in range(3):
        w, h = rng.uniform(20, 80, 2)
        (out / f"svg-rect-{k}.svg").write_text(_svg(f'<rect x="10" y="10" width="{w:.3f}" height="{h:.3f}"/>'))  # fmt: skip
        rx, ry = rng.uniform(10, 40, 2)
        (out / f"svg-ellipse-{k}.svg").write_text(_svg(f'<ellipse cx="50" cy="50" rx="{rx:.3f}" ry="{ry:.3f}"/>'))  # fmt: skip
        r = rng.uniform(3, 10)
        (out / f"svg-rounded-{k}.svg").write_text(
            _svg(f'<rect x="10" y="10" width="{w:.3f}" height="{h:.3f}" rx="{r:.3f}"/>'))  # fmt: skip
        m = int(rng.integers(5, 9))
        ang = np.sort(rng.uniform(0, 2 * math.pi, m))
        rad = rng.uniform(20, 40, m)
        pts = " L ".join(f"{50 + r_ * math.cos(a):.3f} {50 + r_ * math.sin(a):.3f}" for a, r_ in zip(ang, rad, strict=True))  # fmt: skip
        (out / f"svg-path-{k}.svg").write_text(_svg(f'<path d="M {pts} Z"/>'))
    yy, xx = np.mgrid[0:160, 0:160].astype(float)
    for k in range(3):
        r = rng.uniform(30, 70)
        np.save(out / f"mask-disk-{k}.npy", (xx - 80) ** 2 + (yy - 80) ** 2 < r * r)
        a, b = rng.uniform(25, 70, 2)
        t = rng.uniform(0, math.pi)
        u = (xx - 80) * math.cos(t) + (yy - 80) * math.sin(t)
        v = -(xx - 80) * math.sin(t) + (yy - 80) * math.cos(t)
        np.save(out / f"mask-ellipse-{k}.npy", (u / a) ** 2 + (v / b) ** 2 < 1)
        ph = rng.uniform(0, 2 * math.pi, 3)
        ang = np.arctan2(yy - 80, xx - 80)
        rr = 50 + 10 * np.sin(3 * ang + ph[0]) + 6 * np.cos(2 * ang + ph[1])
        np.save(out / f"mask-blob-{k}.npy", np.hypot(xx - 80, yy - 80) < rr)
        m = np.zeros((160, 160), bool)
        s = int(rng.integers(30, 60))
        m[20:140, 20 : 20 + s] = True
        m[140 - s : 140, 20:140] = True
        np.save(out / f"mask-L-{k}.npy", m)


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "comparison-corpus"))
