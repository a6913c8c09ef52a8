"""``dualgrasp compare``: is the GSI a predictor of robustness? (issue 18; docs/method.md#robustness)"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from dualgrasp.cli._common import (
    MODES,
    add_angle_options,
    add_force_option,
    add_timings_option,
    angles_from,
    emit_json,
    int_in,
    number_in,
    positive_int,
    scheduler_address,
    workers_from,
)
from dualgrasp.config import (
    COMPARE_MAP_FACTOR,
    COMPARE_MAX_DRAWS,
    COMPARE_MAX_MAP_FACTOR,
    COMPARE_MAX_MU_SD,
    COMPARE_PAIR_BYTES,
    COMPARE_SAMPLES,
    COMPARE_SEED,
    ROBUST_DRAWS,
    ROBUST_SIGMA_FRACTION,
)

#: --sigma, --mu-sd: the option types (the bounds are config's)
_fraction = number_in(0.0, 1.0, open_lo=True, open_hi=True)
_mu_sd = number_in(0.0, COMPARE_MAX_MU_SD)


def _check_size(args: argparse.Namespace) -> None:
    """--samples and --map-factor against the memory their pairs and map cells imply."""
    from dualgrasp.config import MAX_WORK_BYTES, format_bytes
    from dualgrasp.errors import InputError

    n, k = args.samples, args.map_factor
    for count, what in ((n * (n - 1) // 2, f"{n * (n - 1) // 2:,} pairs"), ((n * k) ** 2, f"a force-closure map of {(n * k) ** 2:,} cells")):  # fmt: skip
        need = count * COMPARE_PAIR_BYTES
        if need > MAX_WORK_BYTES:
            raise InputError(
                f"--samples {n} --map-factor {k}: {what} would need about {format_bytes(need)} "
                f"of memory (cap {format_bytes(MAX_WORK_BYTES)})"
            )


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "compare", help="rank correlation and regret of the GSI, epsilon and the margin against robustness",  # fmt: skip
        description="For every shape and angle, score every pair of N sampled contacts by the "
        "GSI, the Ferrari-Canny epsilon (L1) and the angular margin, and compare them with "
        "two robustness targets: the independent contact-region radius (exact on polygons, "
        "bounded on a force-closure map for smooth shapes) and the probability of staying "
        "force closure when each contact slides by Gaussian noise. Writes a report "
        "(index.html, report.md, summary.json, figures/) to --out.",
    )  # fmt: skip
    p.add_argument(
        "corpus", metavar="CORPUS", nargs="+",
        help="shape files, directories, globs, built-in names (as `audit`), or "
        "random:[FAMILY:]COUNT[:SEED] for random shapes of the verification families",
    )  # fmt: skip
    add_angle_options(p, multiple=True)
    p.add_argument(
        "--out", required=True, metavar="DIR",
        help="report directory (a new, empty or previous report's; checked before the work)",
    )  # fmt: skip
    p.add_argument(
        "--samples", type=positive_int, default=COMPARE_SAMPLES, metavar="N",
        help=f"contacts per shape (default {COMPARE_SAMPLES})",
    )  # fmt: skip
    p.add_argument(
        "--draws", type=int_in(1, COMPARE_MAX_DRAWS, "draws"), default=ROBUST_DRAWS, metavar="K",
        help=f"Monte Carlo draws per pair (default {ROBUST_DRAWS})",
    )  # fmt: skip
    p.add_argument(
        "--sigma", type=_fraction, default=ROBUST_SIGMA_FRACTION, metavar="F",
        help=f"contact slide noise as a fraction of the perimeter (default {ROBUST_SIGMA_FRACTION})",
    )  # fmt: skip
    p.add_argument(
        "--map-factor", type=int_in(1, COMPARE_MAX_MAP_FACTOR, "grid points per contact"), default=COMPARE_MAP_FACTOR, metavar="K",
        help=f"smooth shapes: force-closure map grid points per contact (default {COMPARE_MAP_FACTOR})",
    )  # fmt: skip
    p.add_argument(
        "--mu-sd", type=_mu_sd, metavar="SD",
        help="uncertain friction in the robust probability: mu ~ N(tan(angle), SD^2), clipped at 0",
    )  # fmt: skip
    p.add_argument("--mode", choices=MODES, default="any", help="finger orientations allowed")
    p.add_argument(
        "--seed",
        type=int_in(0),
        default=COMPARE_SEED,
        help="seed of the draws and bootstrap (an integer >= 0)",
    )
    p.add_argument(
        "--workers", type=positive_int, metavar="K",
        help="run the tasks on a Dask LocalCluster of K processes (default: in this process)",
    )  # fmt: skip
    p.add_argument("--scheduler", type=scheduler_address, metavar="ADDRESS", help="run the tasks on a running Dask scheduler")  # fmt: skip
    add_timings_option(p)
    p.add_argument("--json", action="store_true", help="print the summary's headline numbers as JSON")  # fmt: skip
    add_force_option(p)
    p.set_defaults(run=run)


def _progress(enabled: bool) -> Any:
    if not enabled:
        return None

    def show(done: int, total: int) -> None:
        print(f"\rcompare: {done}/{total} tasks", end="" if done < total else "\n",
              file=sys.stderr, flush=True)  # fmt: skip

    return show


def run(args: argparse.Namespace) -> int:
    from dualgrasp.report.comparison import write_comparison_report
    from dualgrasp.robustness.comparison import summarise
    from dualgrasp.robustness.corpus import corpus_shapes, run_tasks

    if args.workers or args.scheduler:
        from dualgrasp.cli.audit import quiet_dask

        quiet_dask(args.verbose)
    from dualgrasp._files import check_output_dir

    # every rule of --out and a write probe before the work (minutes on a large corpus)
    inputs = [c for c in args.corpus if not str(c).startswith("random:")]
    _check_size(args)
    out_dir = check_output_dir(args.out, kind="report", inputs=inputs, force=args.force)
    angles = [float(a) for a in angles_from(args)]
    workers = workers_from(args, "compare")
    shapes = corpus_shapes(args.corpus)
    t0 = time.perf_counter()
    results = run_tasks(
        shapes, angles, workers=workers, scheduler=args.scheduler,
        progress=_progress(sys.stderr.isatty()), samples=args.samples, draws=args.draws,
        sigma_fraction=args.sigma, map_factor=args.map_factor, seed=args.seed, mode=args.mode,
        mu_sd=args.mu_sd,
    )  # fmt: skip
    summary = summarise(results, seed=args.seed)
    seconds = time.perf_counter() - t0
    settings = {
        "angles": angles, "samples": args.samples, "draws": args.draws,
        "sigma_fraction": args.sigma, "map_factor": args.map_factor, "mode": args.mode,
        "seed": args.seed, "corpus": list(args.corpus), "mu_sd": args.mu_sd,
        "runner": "dask" if (args.workers or args.scheduler) else "in-process",
    }  # fmt: skip
    from dualgrasp.report.provenance import shape_input

    # every shape of the corpus with its digest (a file's bytes, else its definition)
    inputs = [shape_input(s) for s in shapes]
    out = write_comparison_report(results, summary, out_dir, settings, seconds, force=args.force, inputs=inputs, timings=args.timings)  # fmt: skip
    if args.json:
        emit_json({k: out[k] for k in ("headline", "correlation", "difference", "regret", "counts", "seconds")})  # fmt: skip
    else:
        c = out["counts"]
        print(f"compare {args.out}: {c['shapes']} shapes x {len(angles)} angles = {c['tasks']} tasks, "
              f"{c['pairs']:,} pairs in {seconds:.1f} s")  # fmt: skip
        for line in out["headline"]:
            print("  " + line)
    return 0
