"""Run the verification campaign through the library and write its JSON report.

    python verification/run_campaign.py --quick --out reports/verify-quick.json

A thin wrapper over :func:`dualgrasp.verify.campaign.run_campaign` (``dualgrasp verify`` is the same
from the command line); the exit status is 0 when the campaign is OK.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path

from dualgrasp.verify.campaign import iter_failures, run_campaign


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="the quick campaign")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--budget-s", type=float, default=None)
    p.add_argument("--out", type=Path, default=None, help="write the JSON report here")
    args = p.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    result = run_campaign(quick=args.quick, seed=args.seed, budget_s=args.budget_s)
    doc = result.to_dict(runs=True)
    doc["problems"] = list(iter_failures(result))
    text = json.dumps(doc, indent=1, default=float)
    if args.out is None:
        print(text)
    else:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.out.with_name(args.out.name + ".tmp")
        tmp.write_text(text + "\n")
        tmp.replace(args.out)
        print(f"{result.pairs:,} pairs, {result.unexplained} unexplained, faults caught "
              f"{result.faults_caught}/{len(result.faults)}, {result.seconds:.1f} s -> {args.out}")  # fmt: skip
    return 0 if result.ok else 1


if __name__ == "__main__":
    sys.exit(main())
