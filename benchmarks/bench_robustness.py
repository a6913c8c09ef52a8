"""Benchmark: the robustness kernel's perturbed pairs per second, Monte Carlo end to end, and
contact regions of all pairs of a shape (issue 18; docs/method.md#robustness).

Prints the rates measured in this one run (best of --repeat) and their ratio to the goal of
1e7 perturbed pairs per second through the closed form.

    python benchmarks/bench_robustness.py
    python benchmarks/bench_robustness.py --pairs 10000000 --samples 200
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from dualgrasp.bench.timing import best_of
from dualgrasp.geometry import contacts
from dualgrasp.geometry.shapes import builtin
from dualgrasp.robustness.kernel import fc_verdict
from dualgrasp.robustness.probability import contour, robust_probability_mc
from dualgrasp.robustness.regions import map_regions, polygon_regions

GOAL = 1e7


def best(fn, repeat: int) -> float:
    """The best wall time of ``repeat`` runs of ``fn``: the bench's own timer."""
    return best_of(repeat, fn)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=10_000_000)
    ap.add_argument("--samples", type=int, default=200, help="contacts for the all-pairs regions")
    ap.add_argument("--angle", type=float, default=30.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    th = math.radians(a.angle)
    rng = np.random.default_rng(0)
    M = a.pairs
    chunk = 1 << 20
    p1, p2 = rng.normal(size=(chunk, 2)), rng.normal(size=(chunk, 2))
    ang = rng.uniform(0, 2 * np.pi, (2, chunk))
    n1 = np.stack([np.cos(ang[0]), np.sin(ang[0])], 1)
    n2 = np.stack([np.cos(ang[1]), np.sin(ang[1])], 1)
    reps = max(1, M // chunk)
    t_kernel = best(lambda: [fc_verdict(p1, n1, p2, n2, th) for _ in range(reps)], a.repeat)
    kernel_rate = reps * chunk / t_kernel
    out: dict[str, object] = {"kernel_pairs_per_s": kernel_rate, "kernel_ratio_to_goal": kernel_rate / GOAL}  # fmt: skip
    for name in ("paper-quadrangle", "ellipse"):
        sh = builtin(name)
        cont = contour(sh)
        c = contacts.sample(sh, 100)
        i, j = np.arange(100), (np.arange(100) + 37) % 100
        draws = max(1, M // 100 // 4)
        sigma = 0.01 * sh.perimeter

        def mc(cont=cont, s1=c.s[i], s2=c.s[j], sigma=sigma, draws=draws):
            return robust_probability_mc(cont, s1, s2, th, sigma, draws, np.random.default_rng(1), common=True)  # fmt: skip

        t = best(mc, a.repeat)
        out[f"mc_end_to_end_pairs_per_s[{name}]"] = 100 * draws / t
        out[f"mc_end_to_end_ratio_to_goal[{name}]"] = 100 * draws / t / GOAL
    n = a.samples
    sh = builtin("paper-quadrangle")
    c = contacts.sample(sh, n)
    i, j = contacts.all_pairs(n, 0, contacts.pair_count(n))
    out[f"regions_exact_all_pairs_s[paper-quadrangle, N={n}, {len(i)} pairs]"] = best(
        lambda: polygon_regions(sh, c.s[i], c.s[j], th), a.repeat)  # fmt: skip
    out[f"regions_map_all_pairs_s[ellipse, N={n}, {n * n} grid pairs]"] = best(
        lambda: map_regions(builtin("ellipse"), th, n), a.repeat)  # fmt: skip
    if a.json:
        print(json.dumps(out, indent=1))
    else:
        for k, v in out.items():
            print(f"{k:70s} {v:.4g}")


if __name__ == "__main__":
    main()
