"""``dualgrasp verify``: the verification campaign (cases, random shapes, fault injection)."""

from __future__ import annotations

import argparse
import math
from typing import Any

from dualgrasp.cli._common import add_exit_zero_option, emit_json, findings_status


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"seed must be an integer >= 0, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"seed must be an integer >= 0, got {text!r}")
    return value


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"budget must be a positive number of seconds, got {text!r}")  # fmt: skip
    return value


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "verify",
        help="the verification campaign: cases, random shapes, fault injection",
        description="Check every verification case's expected values, cross-check random "
        "shapes (convex and star-shaped polygons, ellipses, superellipses, splines, combs; "
        "half-angles 0.5 to 80 degrees; modes any/squeeze/spread; every pair through the dual "
        "tests and the closed form, sampled subsets through Clarabel directly and through "
        "cvxpy), and run the fault catalogue: each deliberate bug must be flagged. Exit "
        "status 0 when there are 0 unexplained disagreements, every expected value holds and "
        "every fault is caught; 1 otherwise.",
    )  # fmt: skip
    p.add_argument("--quick", action="store_true", help="the quick campaign (~6e6 pairs with the cases and the oracles, about 2 minutes on 2 cores)")  # fmt: skip
    p.add_argument("--seed", type=_seed, default=0, metavar="N", help="seed of the random shapes (default 0)")  # fmt: skip
    p.add_argument(
        "--budget-s", type=_seconds, metavar="S",
        help="start no more random-shape units once S seconds have passed (cases and faults always run)",
    )  # fmt: skip
    p.add_argument("--cases", metavar="DIR", help="the cases directory (default: the cases installed with the package)")  # fmt: skip
    p.add_argument("--no-faults", action="store_true", help="skip the fault catalogue")
    p.add_argument(
        "--fault", action="append", metavar="NAME",
        help="run only this fault (repeatable; see `dualgrasp verify --list-faults`)",
    )  # fmt: skip
    p.add_argument("--list-faults", action="store_true", help="list the fault catalogue and exit")
    p.add_argument("--runs", action="store_true", help="include every cross-check run in the JSON")
    p.add_argument("--progress", action="store_true", help="draw the progress bar even when stderr is not a terminal")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print JSON")
    add_exit_zero_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.verify import faults as catalogue

    if args.list_faults:
        rows: list[dict[str, Any]] = [dict(f.to_dict(), must_catch=True) for f in catalogue.FAULTS]
        rows += [dict(f.to_dict(), must_catch=False) for f in catalogue.EQUIVALENT]
        if args.json:
            emit_json({"faults": rows})
        else:
            for r in rows:
                kind = "fault" if r["must_catch"] else "equivalent (not a bug)"
                print(f"{r['name']}  [{kind}]  {', '.join(r['targets'])}\n    {r['description']}")
        return 0

    from dualgrasp.cli._progress import ProgressBars
    from dualgrasp.verify.campaign import iter_failures, run_campaign

    if args.fault:
        for name in args.fault:
            catalogue.get(name)  # InputError on an unknown name
    with ProgressBars(force=args.progress, min_total=1) as bars:
        result = run_campaign(
            quick=args.quick, seed=args.seed, budget_s=args.budget_s,
            cases_directory=args.cases, faults=not args.no_faults,
            fault_names=args.fault, progress=bars,
        )  # fmt: skip
    if args.json:
        doc = result.to_dict(runs=args.runs)
        doc["flagged_runs"] = [r.to_dict() for r in result.runs if r.unexplained]
        doc["problems"] = list(iter_failures(result))
        emit_json(doc)
    else:
        print_summary(result)
    problems = [] if result.ok else [f"{len(list(iter_failures(result))):,} checks failed"]
    return findings_status("verify", problems, args.exit_zero)


def _n(x: int) -> str:
    return f"{x:,}"


def print_summary(result: Any) -> None:
    """The terminal report of a campaign."""
    kind = "quick" if result.quick else "full"
    print(f"dualgrasp verify ({kind}, seed {result.seed}): {_n(result.pairs)} pairs checked in {result.seconds:.1f} s")  # fmt: skip
    _print_checks(result)
    budget = f" (budget of {result.budget_s:g} s reached)" if result.budget_hit else ""
    print(f"  random shapes and family members: {result.units_run} of {result.units_planned} units{budget}")  # fmt: skip
    print("  pairs per method: " + ", ".join(f"{m} {_n(v)}" for m, v in result.methods.items()))
    causes = {k: v for k, v in result.causes.items() if v and k != "unexplained"}
    print("  disagreements by cause: " + (", ".join(f"{k} {_n(v)}" for k, v in causes.items()) or "none"))  # fmt: skip
    print(f"  unexplained: {_n(result.unexplained)}")
    if result.faults:
        _print_faults(result)
    if result.equivalent:
        eq = ", ".join(f"{f.name} {'FLAGGED' if f.caught else 'not flagged'}" for f in result.equivalent)  # fmt: skip
        print(f"  equivalent mutants (no bug, must not be flagged): {eq}")
    _print_problems(result)
    print("  OK" if result.ok else "  FAILED")


def _print_checks(result: Any) -> None:
    sources: dict[str, int] = {}
    for c in result.cases:
        sources[c["source"]] = sources.get(c["source"], 0) + 1
    checks = result.checks
    print(
        f"  cases: {len(result.cases)} ("
        + ", ".join(f"{k} {v}" for k, v in sources.items())
        + f"); checks: {len(checks)}, failed {len(result.failed_checks)}, skipped {len(result.skipped_checks)}"
    )
    for reason in sorted({c.detail for c in result.skipped_checks}):
        print(f"    skipped: {reason}")


def _print_faults(result: Any) -> None:
    ctl = result.control
    note = "the unfaulted probe flags nothing" if ctl is not None and not ctl.flagged else "the unfaulted probe FLAGS: " + ", ".join(ctl.groups() if ctl else [])  # fmt: skip
    print(f"  faults caught: {result.faults_caught} of {len(result.faults)} (control: {note})")
    width = max(len(f.name) for f in result.faults)
    for f in result.faults:
        by = list(f.caught_by)
        shown = ", ".join(by[:3]) + (f" (+{len(by) - 3} more)" if len(by) > 3 else "")
        state = f"caught by {shown}" if f.caught else "NOT CAUGHT"
        print(f"    {f.name:<{width}}  {state}")


def _print_problems(result: Any) -> None:
    from dualgrasp.verify.campaign import iter_failures

    problems = list(iter_failures(result))
    for line in problems[:20]:
        print(f"  PROBLEM: {line}")
    if len(problems) > 20:
        print(f"  ... and {len(problems) - 20} more problems")
