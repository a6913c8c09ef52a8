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
        "through cvxpy, their ratios, audit shapes/s with 1 and 2 Dask workers, grasps/s of "
        "every n-contact oracle (n = 2, 3, 4, 2-D and 3-D, direct vs cvxpy) and mesh grasps "
        "sampled and analysed per second; print them with the machine (cores, CPU, load) and "
        "the goals they are held to.",
    )  # fmt: skip
    p.add_argument("--quick", action="store_true", help="small sizes, one repeat (seconds, for tests)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--skip", default="", metavar="SECTIONS",
        help="comma-separated sections not to run: audit, grasps, meshes, startup (default: run all)",
    )  # fmt: skip
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.bench import SECTIONS, run_bench
    from dualgrasp.cli.audit import quiet_dask
    from dualgrasp.errors import InputError

    skip = tuple(name.strip() for name in args.skip.split(",") if name.strip())
    for name in skip:  # checked before anything runs
        if name not in SECTIONS:
            raise InputError(f"--skip: unknown section {name!r} (choose from {', '.join(SECTIONS)})")  # fmt: skip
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
        result = run_bench(quick=args.quick, progress=progress, skip=skip)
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
    print("ratios (throughput; <path>/baseline: to the plain numpy margin on the same pairs, one arccos a pair; @random: random pairs; /baseline_arctan2: to the earlier baseline, two arctan2 a pair):")  # fmt: skip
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
    if r.audit_shapes_per_s:  # not when skipped
        print(f"audit shapes/s ({c['audit_shapes']} shapes, N = {c['audit_samples']}, {c['audit_methods']}):")  # fmt: skip
    for workers, value in r.audit_shapes_per_s.items():
        print(f"  {workers} worker{'s' if workers != '1' else ''}{'':<13} {value:>14.2f}   (cluster start {r.cluster_start_s[workers]:.1f} s, not counted)")  # fmt: skip
    _print_sections(r)
    if r.skipped:
        print(f"skipped: {', '.join(r.skipped)}")
    print(f"total {r.seconds:.1f} s")


def _print_sections(r: Any) -> None:
    """The grasps (n-contact oracles) and meshes sections, when they ran."""
    if r.grasps:
        g = r.grasps
        print(f"n-contact grasps/s ({g['config']['count']:,} grasps per oracle, {g['config']['slow_count']:,} for cvxpy and qhull, hard contacts):")  # fmt: skip
        for row in g["rows"]:
            print(
                f"  {row['method']:<22} d={row['dim']} n={row['n']} {row['grasps_per_s']:>12,.0f}"
            )
        for q in g["ratios"]:
            print(f"  {q['family'] + '/' + q['family'] + '_cvxpy':<22} d={q['dim']} n={q['n']} {q['ratio']:>12.1f}  (direct / cvxpy)")  # fmt: skip
        for key, goal in r.goals.items():
            if key.startswith("grasps_"):
                print(f"  goal {key[7:]:<30} {goal['measured']:>12,.1f}  (>= {goal['goal']:,.0f}: {'met' if goal['met'] else 'NOT met'})")  # fmt: skip
    if r.startup:
        st, goals = r.startup, r.goals

        def goal(key: str, unit: str) -> str:
            g = goals.get(f"startup_{key}")
            return "" if g is None else f" (<= {g['goal']:g} {unit}: {'met' if g['met'] else 'NOT met'})"  # fmt: skip

        print(f"start-up (whole process, best of {st['repeats']}; cold: an empty kernel cache, as after an install):")  # fmt: skip
        rows = (("interpreter", "python -c pass", ""), ("help", "dualgrasp " + st["commands"]["help"], goal("help_s", "s")), ("gsi_warm", "dualgrasp " + st["commands"]["gsi"], goal("gsi_warm_s", "s")), ("gsi_cold", "  the same, cold", goal("gsi_cold_s", "s")))  # fmt: skip
        for key, label, note in rows:
            print(
                f"  {label:<42} {st['seconds'][key]:>6.2f} s{note}  {st['peak_mb'][key]:>5.0f} MB"
            )
        print(f"  peak memory of gsi{'':<24} {goals['startup_gsi_peak_mb']['measured']:>6.0f} MB{goal('gsi_peak_mb', 'MB')}")  # fmt: skip
    if r.meshes:
        m = r.meshes
        gps = m["grasps_per_second"]
        print(f"mesh grasps/s ({m['grasps']} grasps on {', '.join(m['objects'])}, {len(m['angles'])} angles, rays: {m['ray_backend']}):")  # fmt: skip
        print(f"  end to end (sample, sections, 3 analyses at every angle) {gps['end_to_end']:>10,.0f}")  # fmt: skip
        print(f"  decide, per angle {gps['decide_per_angle']:>10,.0f}   geometry {gps['geometry']:>10,.0f}   sample {gps['sample']:>10,.0f}")  # fmt: skip
        for key, label in (("end_to_end", "end to end"), ("analysis_over_plain", "analysis / plain slice pipeline")):  # fmt: skip
            g = r.goals.get(f"mesh_{key}")
            if g is not None:
                print(f"  goal, {label}: {g['measured']:,.1f} against >= {g['goal']:,.0f}: {'met' if g['met'] else 'NOT met'}")  # fmt: skip
        a = m["plain_agreement"]
        print(f"  plain slice pipeline {gps['plain']:>10,.0f} grasps/s; its verdicts equal the planar closed form's on {a['same']:,} of {a['compared']:,}")  # fmt: skip
