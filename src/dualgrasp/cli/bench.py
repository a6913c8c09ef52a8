"""``dualgrasp bench``: throughput of the hot paths on this machine, in one run."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from dualgrasp.cli._common import emit_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "bench", help="measure pairs/s of every method and audit shapes/s on this machine",
        description="Measure, in one run: pairs/s of the dual test, the closed form and the GSI "
        "map over all pairs and random pairs, each as a ratio to a plain numpy baseline on the "
        "same pairs, the bytes per pair a cross-check keeps, pairs/s of the LP and SOCP programs with Clarabel directly (one thread) and "
        "through cvxpy, their ratios, and audit shapes/s with 1 and 2 Dask workers; print "
        "them with the machine (cores, CPU) and the goals they are held to.",
    )  # fmt: skip
    p.add_argument("--quick", action="store_true", help="small sizes, one repeat (seconds, for tests)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.bench import run_bench
    from dualgrasp.cli.audit import quiet_dask

    quiet_dask(args.verbose)
    bar: Any = None

    def progress(step: str, done: int, total: int) -> None:
        nonlocal bar
        if not sys.stderr.isatty():
            return
        if bar is None:
            from tqdm import tqdm

            bar = tqdm(total=total, unit="step", file=sys.stderr, leave=False)
        bar.set_description(step)
        bar.update(done - bar.n)

    try:
        result = run_bench(quick=args.quick, progress=progress)
    finally:
        if bar is not None:
            bar.close()
    if args.json:
        emit_json(result.to_dict())
        return 0
    print_result(result)
    return 0


def print_result(r: Any) -> None:
    """The terminal table of a benchmark."""
    m = r.machine
    print(
        f"machine: {m['cores']} cores ({m['affinity_cores']} available), {m['cpu']}, load average {m['load_average_1min']} at the start"
    )
    print(f"  Python {m['python']}, numpy {m['numpy']}, clarabel {m['clarabel']}, distributed {m['distributed']}")  # fmt: skip
    c = r.config
    print(
        f"sizes: {c['vector_pairs']:,} pairs (N = {c['vector_samples']}) for the vectorised paths, "
        f"{c['solver_pairs']:,} for the direct solver, {c['cvxpy_pairs']:,} for cvxpy"
        + (" (--quick: figures are rough)" if c["quick"] else "")
    )
    print(f"  {'path':<22} {'pairs/s':>14}  goal")
    goals = r.goals
    rows = list(r.pairs_per_s.items()) + list(r.extra_pairs_per_s.items())
    for name, value in rows:
        g = goals.get(name)
        note = "" if g is None else f"  >= {g['goal']:,.0f}: {'met' if g['met'] else 'NOT met'}"
        extra = "" if name in r.pairs_per_s else " (extra)"
        print(f"  {name + extra:<22} {value:>14,.0f}{note}")
    print("ratios (throughput; <path>/baseline: to the plain numpy margin on the same pairs, @random: random pairs):")  # fmt: skip
    for name, value in r.ratios.items():
        g = goals.get(name)
        note = "" if g is None else f"  >= {g['goal']:g}: {'met' if g['met'] else 'NOT met'}"
        print(f"  {name:<34} {value:>8.2f}{note}")
    for name, value in r.checks.items():
        print(f"  {name:<34} {value:>8,}  (pairs; 0 expected)")
    g = goals.get("bytes_per_pair")
    print("memory a cross-check keeps, bytes per pair:")
    for name, value in r.memory_bytes_per_pair.items():
        note = f"  <= {g['goal']:g}: {'met' if g['met'] else 'NOT met'}" if g and name == "dual,closed_form" else ""  # fmt: skip
        print(f"  {name:<34} {value:>8.1f}{note}")
    print(f"audit shapes/s ({c['audit_shapes']} shapes, N = {c['audit_samples']}, {c['audit_methods']}):")  # fmt: skip
    for workers, value in r.audit_shapes_per_s.items():
        print(f"  {workers} worker{'s' if workers != '1' else ''}{'':<13} {value:>14.2f}   (cluster start {r.cluster_start_s[workers]:.1f} s, not counted)")  # fmt: skip
    print(f"total {r.seconds:.1f} s")
