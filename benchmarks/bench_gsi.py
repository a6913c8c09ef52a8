"""Benchmark: a GSI curve at 10^4 samples and a GsiMap over N = 1000 contacts (10^6 pairs).

Prints the wall times measured in this one run (best of --repeat, after one warm-up call
that also pays for importing scipy.optimize).

    python benchmarks/bench_gsi.py
    python benchmarks/bench_gsi.py --curve-samples 10000 --map-samples 1000 --angle 30
"""

from __future__ import annotations

import argparse
import json
import math
import time

from dualgrasp.dual import gsi
from dualgrasp.geometry import shapes


def best_time(fn, repeat: int) -> tuple[float, object]:
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", default="paper-quadrangle")
    ap.add_argument("--angle", type=float, default=30.0)
    ap.add_argument("--curve-samples", type=int, default=10_000)
    ap.add_argument("--map-samples", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    sh = shapes.builtin(a.shape)
    gsi.gsi_curve(sh, a.angle, samples=100)  # warm-up: imports, caches

    t_curve, curve = best_time(
        lambda: gsi.gsi_curve(sh, a.angle, samples=a.curve_samples), a.repeat
    )
    t_map, gmap = best_time(lambda: gsi.gsi_map(sh, a.angle, samples=a.map_samples), a.repeat)
    pairs = a.map_samples * (a.map_samples - 1)
    out = {
        "shape": a.shape,
        "half_angle_deg": a.angle,
        "curve": {"samples": a.curve_samples, "seconds": t_curve, "optimal": curve.optimal},
        "map": {
            "samples": a.map_samples,
            "pairs": pairs,
            "seconds": t_map,
            "pairs_per_s": pairs / t_map,
            "best_pair": gmap.best_pair,
        },
    }
    if a.json:
        print(json.dumps(out, indent=2))
        return
    print(f"{a.shape}, theta = {a.angle:g} deg (best of {a.repeat})")
    print(
        f"  GsiCurve  {a.curve_samples:>9,} samples       {t_curve:7.3f} s   "
        f"OGP s = {curve.optimal_s:.4f}, GSI = {curve.optimal_gsi:.4f}"
    )
    bp = gmap.best_pair
    print(
        f"  GsiMap    {a.map_samples:>9,} contacts      {t_map:7.3f} s   "
        f"{pairs:,} pairs, {pairs / t_map:,.0f} pairs/s; best pair "
        f"s1 = {bp['s1']:.4f}, s2 = {bp['s2']:.4f}, GSI = {bp['gsi']:.4f}"
    )


if __name__ == "__main__":
    main()
