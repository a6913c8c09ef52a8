"""Random 3-D grasps through every n-contact oracle: every disagreement must have a named cause.

    python verification/grasps_random.py --grasps 100000 --contact hard [--methods LIST]

Grasps (n = 2..5, mu uniform in [0.05, 1]) come from
`dualgrasp.grasps.cases.random_grasps`, checked in chunks so memory stays flat; the
script prints the causes, the closure counts and the seconds per method, and exits 1 if any
disagreement is unexplained.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter

from dualgrasp.compare.grasps import crosscheck_grasps
from dualgrasp.grasps.cases import random_grasps


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grasps", type=int, default=100_000)
    p.add_argument("--contact", default="hard", choices=("frictionless", "hard", "soft"))
    p.add_argument("--methods", default=None)
    p.add_argument("--chunk", type=int, default=5000)
    p.add_argument("--seed", type=int, default=2026)
    args = p.parse_args(argv)
    causes: Counter[str] = Counter()
    closure: Counter[str] = Counter()
    seconds: Counter[str] = Counter()
    unexplained_examples = []
    start = time.perf_counter()
    for c, first in enumerate(range(0, args.grasps, args.chunk)):
        count = min(args.chunk, args.grasps - first)
        batch = random_grasps(count, seed=args.seed + c, contact=args.contact)
        cc = crosscheck_grasps(batch, methods=args.methods)
        causes.update(cc.causes())
        for name, counts in cc.method_counts().items():
            closure[name] += counts["closure"]
        for name, mv in cc.methods.items():
            seconds[name] += mv.seconds
        unexplained_examples += [d for d in cc.disagreements() if d["cause"] == "unexplained"][:3]
        print(f"{first + count:,} grasps: {dict(causes)}", file=sys.stderr, flush=True)
    out = {
        "grasps": args.grasps, "contact": args.contact, "causes": dict(causes),
        "closure": dict(closure), "seconds": {k: round(v, 1) for k, v in seconds.items()},
        "wall_seconds": round(time.perf_counter() - start, 1),
        "unexplained_examples": unexplained_examples[:5],
    }  # fmt: skip
    json.dump(out, sys.stdout, indent=2)
    print()
    return 1 if causes["unexplained"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
