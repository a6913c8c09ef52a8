"""Benchmark: the vectorised dual test over all ordered pairs of N contacts.

Prints wall times measured in this one run (best of --repeat) and pairs/s, for the
literal dual test (``dual_test``, with the points and segments, and the verdicts-only
``dual_verdicts`` the cross-checker runs: the same one-pair kernels), its projective variant, and the sign-blind closed
form as a baseline, all in one call on one thread.

    python benchmarks/bench_dual.py --samples 1000
"""

from __future__ import annotations

import argparse
import json
import math

from dualgrasp import closure
from dualgrasp.bench.timing import best_of
from dualgrasp.dual import construction as dual
from dualgrasp.geometry import contacts, shapes


def best_time(fn, repeat: int) -> float:
    """The best wall time of ``repeat`` runs of ``fn``: the bench's own timer."""
    return best_of(repeat, fn)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", default="paper-quadrangle")
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--angle", type=float, default=30.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    sh = shapes.builtin(a.shape)
    c = contacts.sample(sh, a.samples)
    i, j = contacts.all_pairs(a.samples)
    p1, n1, p2, n2 = c.gather(i, j)
    th = math.radians(a.angle)
    m = len(i)
    dual.dual_verdicts(
        p1[:10], n1[:10], p2[:10], n2[:10], th
    )  # compiles the kernels (or loads them)
    times = {
        "dual": best_time(lambda: dual.dual_test(p1, n1, p2, n2, th), a.repeat),
        "dual_verdicts": best_time(lambda: dual.dual_verdicts(p1, n1, p2, n2, th), a.repeat),
        "dual_projective": best_time(lambda: dual.dual_projective(p1, n1, p2, n2, th), a.repeat),
        "sign_blind_closed_form": best_time(
            lambda: closure.sign_blind_margin(p1, n1, p2, n2, th), a.repeat
        ),
    }
    out = {
        "shape": a.shape,
        "pairs": m,
        "seconds": times,
        "pairs_per_s": {k: m / v for k, v in times.items()},
        "ratios": {"dual/closed_form": times["dual"] / times["sign_blind_closed_form"]},
    }
    if a.json:
        print(json.dumps(out, indent=2))
        return
    print(f"{a.shape}, N = {a.samples} contacts, {m:,} ordered pairs, theta = {a.angle} deg")
    for k, v in times.items():
        print(f"  {k:<24} {v:8.3f} s   {m / v:14,.0f} pairs/s")
    print(f"  dual / closed form time ratio: {out['ratios']['dual/closed_form']:.1f}")


if __name__ == "__main__":
    main()
