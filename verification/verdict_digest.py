"""A digest of every method's verdicts on every cross-check of the verification campaign.

    python verification/verdict_digest.py --out verification/verdict-digest-before.json
    python verification/verdict_digest.py --compare verification/verdict-digest-before.json

Runs the quick campaign (the cases, the oracles and the bulk of random shapes and family
members; the fault catalogue is left out, it injects bugs on purpose) and records, for every
cross-check the campaign adds to its tally, the sha256 of each method's verdict array (int8,
one per pair) and of its status names per pair. Two digests equal run for run prove that a
change of the hot paths left every verdict of the campaign identical, bit for bit.

The cross-checks are captured by wrapping ``_Tally.add_run`` in this process only: the
library is not changed.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.verify import campaign, tally


def _digest(a: Any) -> str:
    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()


def collect(*, quick: bool = True, seed: int = 0) -> dict[str, Any]:
    """Run the campaign; return ``{"runs": [{name, pairs, methods: {m: {verdict, status}}}]}``."""
    runs: list[dict[str, Any]] = []
    original = tally._Tally.add_run

    def add_run(self: Any, cc: Any, **kw: Any) -> Any:
        methods = {}
        for name, mv in cc.methods.items():
            labels = np.asarray(mv.status, dtype=object)[np.asarray(mv.status_code, dtype=np.intp)]
            methods[name] = {
                "verdict": _digest(np.asarray(mv.verdict, dtype=np.int8)),
                "status": hashlib.sha256("\n".join(map(str, labels)).encode()).hexdigest(),
                "closure": int(np.count_nonzero(np.asarray(mv.verdict) == 1)),
            }
        runs.append({"name": kw.get("name"), "pairs": int(cc.pairs), "methods": methods,
                     "cause": _digest(np.asarray(cc.cause, dtype=np.int8))})  # fmt: skip
        return original(self, cc, **kw)

    t0 = time.perf_counter()
    tally._Tally.add_run = add_run  # type: ignore[method-assign]
    try:
        result = campaign.run_campaign(quick=quick, seed=seed, faults=False)
    finally:
        tally._Tally.add_run = original  # type: ignore[method-assign]
    return {
        "quick": quick,
        "seed": seed,
        "runs": runs,
        "pairs": int(sum(r["pairs"] for r in runs)),
        "unexplained": int(result.unexplained),
        "seconds": round(time.perf_counter() - t0, 1),
    }


def compare(before: dict[str, Any], after: dict[str, Any]) -> list[str]:
    """Every difference between two digests (empty when every verdict is identical)."""
    out = []
    if len(before["runs"]) != len(after["runs"]):
        out.append(f"{len(before['runs'])} runs before, {len(after['runs'])} after")
    for k, (a, b) in enumerate(zip(before["runs"], after["runs"], strict=False)):
        if a["name"] != b["name"] or a["pairs"] != b["pairs"]:
            out.append(f"run {k}: {a['name']} ({a['pairs']}) vs {b['name']} ({b['pairs']})")
            continue
        for m in sorted(set(a["methods"]) | set(b["methods"])):
            x, y = a["methods"].get(m), b["methods"].get(m)
            for key in ("verdict", "status"):
                if x is None or y is None or x[key] != y[key]:
                    out.append(f"{a['name']}: {m} {key} differs")
        if a["cause"] != b["cause"]:
            out.append(f"{a['name']}: causes differ")
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--full", action="store_true", help="the full campaign (default: quick)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, help="write the digest here")
    p.add_argument("--compare", type=Path, help="compare with this earlier digest")
    args = p.parse_args(argv)
    doc = collect(quick=not args.full, seed=args.seed)
    if args.out is not None:
        args.out.write_text(json.dumps(doc, indent=1) + "\n")
    n_methods = sum(len(r["methods"]) for r in doc["runs"])
    print(f"{len(doc['runs'])} cross-checks, {doc['pairs']:,} pairs, {n_methods} method runs, "
          f"{doc['unexplained']} unexplained, {doc['seconds']} s")  # fmt: skip
    if args.compare is not None:
        diffs = compare(json.loads(args.compare.read_text()), doc)
        for line in diffs:
            print("DIFF", line)
        print("verdicts identical on every pair" if not diffs else f"{len(diffs)} differences")
        return 1 if diffs else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
