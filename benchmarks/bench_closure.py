"""Throughput of the force-closure oracles: closed forms, direct Clarabel, cvxpy + Clarabel.

Not a test. Run from the repository root:

    python benchmarks/bench_closure.py                 # table
    python benchmarks/bench_closure.py --json          # one JSON object on stdout
    python benchmarks/bench_closure.py --pairs 50000 --cvxpy-pairs 1000

Pairs are random with normals scattered about the pair line (about half force closure), so
the solvers see a realistic mix. Every solver run is checked against the closed-form optimum
so that a fast wrong path cannot pass unnoticed.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

import numpy as np

from dualgrasp.closure import closed_form, nguyen_margins, program_optimum, solve_pairs


def random_pairs(seed: int, m: int):
    rng = np.random.default_rng(seed)
    p1 = rng.uniform(-1, 1, (m, 2))
    p2 = rng.uniform(-1, 1, (m, 2))
    d = p2 - p1
    phi = np.arctan2(d[:, 1], d[:, 0])

    def unit(a):
        return np.stack([np.cos(a), np.sin(a)], axis=1)

    n1 = unit(phi + rng.normal(0, 0.6, m))
    n2 = unit(phi + np.pi + rng.normal(0, 0.6, m))
    flip = rng.random(m) < 0.3
    n1[flip] *= -1
    n2[flip] *= -1
    return p1, n1, p2, n2


def best_of(repeats: int, fn):
    best = float("inf")
    out = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=20_000, help="pairs for the direct solver runs")
    ap.add_argument("--cvxpy-pairs", type=int, default=500, help="pairs for the cvxpy runs")
    ap.add_argument(
        "--closed-form-pairs", type=int, default=2_000_000, help="pairs for the closed forms"
    )
    ap.add_argument("--theta-deg", type=float, default=28.0)
    ap.add_argument("--workers", type=int, default=None, help="direct-path threads")
    ap.add_argument("--repeats", type=int, default=3, help="best of N for the closed forms")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)

    theta = np.deg2rad(args.theta_deg)
    center, rho = np.array([0.2, -0.1]), 1.6
    rate: dict[str, float] = {}
    check: dict[str, float] = {}

    cf = random_pairs(0, args.closed_form_pairs)
    nguyen_margins(*[a[:1000] for a in cf], theta)  # warm up
    sec, _ = best_of(args.repeats, lambda: nguyen_margins(*cf, theta))
    rate["closed_form_margins"] = args.closed_form_pairs / sec
    small = [a[: args.closed_form_pairs // 4] for a in cf]
    sec, _ = best_of(args.repeats, lambda: closed_form(*small, theta, center, rho))
    rate["closed_form_full"] = len(small[0]) / sec

    def run(kind: str, backend: str, m: int, seed: int, **kw) -> float:
        pairs = random_pairs(seed, m)
        t0 = time.perf_counter()
        r = solve_pairs(kind, *pairs, theta, center, rho, backend=backend, **kw)
        sec = time.perf_counter() - t0
        ref = program_optimum(kind, *pairs, theta)
        ok = r.status == 0
        check[f"{backend}_{kind}" + "".join(f"_{k}{v}" for k, v in kw.items())] = float(
            np.max(np.abs(r.t[ok] - ref[ok])) if ok.any() else np.nan
        )
        return m / sec

    solve_pairs("lp", *random_pairs(9, 200), theta, center, rho)  # warm up imports
    for kind in ("lp", "socp", "edge_lp"):
        rate[f"direct_{kind}"] = run(kind, "direct", args.pairs, 1, workers=args.workers)
        rate[f"direct_{kind}_1thread"] = run(kind, "direct", args.pairs, 1, workers=1)
        rate[f"direct_{kind}_per_pair"] = run(
            kind, "direct", max(args.pairs // 4, 1), 1, strategy="per_pair", workers=1
        )
    for kind in ("lp", "socp"):
        run(kind, "cvxpy", 20, 8)  # compile cost is not throughput
        rate[f"cvxpy_{kind}"] = run(kind, "cvxpy", args.cvxpy_pairs, 2)
    ratio = {
        f"direct_{k}/cvxpy_{k}": rate[f"direct_{k}"] / rate[f"cvxpy_{k}"] for k in ("lp", "socp")
    }
    ratio.update(
        {
            f"direct_{k}_1thread/cvxpy_{k}": rate[f"direct_{k}_1thread"] / rate[f"cvxpy_{k}"]
            for k in ("lp", "socp")
        }
    )
    result = {
        "pairs_per_second": rate,
        "ratios": ratio,
        "max_abs_error_vs_closed_form": check,
        "config": {
            "pairs": args.pairs,
            "cvxpy_pairs": args.cvxpy_pairs,
            "closed_form_pairs": args.closed_form_pairs,
            "theta_deg": args.theta_deg,
            "workers": args.workers,
            "cpus": os.cpu_count(),
            "python": platform.python_version(),
            "numpy": np.__version__,
        },
    }
    if args.json:
        json.dump(result, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    print(f"{'path':32s} {'pairs/s':>14s}")
    for name, value in rate.items():
        print(f"{name:32s} {value:14,.0f}")
    print()
    for name, value in ratio.items():
        print(f"{name:32s} {value:14.1f}x")
    print()
    for name, value in check.items():
        print(f"max |t - t*| {name:32s} {value:.1e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
