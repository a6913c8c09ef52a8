"""``dualgrasp audit``: cross-check many shapes at several angles on Dask, resumably."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from dualgrasp.cli._common import (
    METHODS_HELP,
    MODES,
    add_angle_options,
    add_band_option,
    add_base_height_option,
    add_exit_zero_option,
    angles_from,
    emit_json,
    findings_status,
    positive_int,
    scheduler_address,
    workers_from,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "audit", help="cross-check many shapes at several angles (Dask), resumable",
        description="Run the cross-check (see `dualgrasp check`) on every shape at every "
        "angle: one task per (shape, angle) on Dask, a LocalCluster by default. Each task's "
        "record is written to RESULTS/tasks/<key>.json as it completes, atomically, so an "
        "audit that is stopped loses nothing finished and, run again, does only what is "
        "missing. RESULTS/index.json lists the audit's tasks at the end. Each record carries "
        "a checksum and is checked when read: a damaged one is named and redone. RESULTS "
        "must be new, empty or an audit's results; one audit at a time writes there (a "
        "lock). Ctrl-C stops it (exit 130), SIGTERM too (exit 143).",
    )  # fmt: skip
    p.add_argument(
        "inputs", metavar="INPUT", nargs="+",
        help="shape files, directories of shape files (.json .csv .svg .png .npy), globs "
        "(quote them; ** spans directories) or built-in shape names",
    )  # fmt: skip
    add_angle_options(p, multiple=True)
    p.add_argument(
        "--samples", type=positive_int, default=200, metavar="N",
        help="contacts sampled on each shape (default 200: 39,800 pairs)",
    )  # fmt: skip
    p.add_argument("--out", required=True, metavar="RESULTS", help="results directory")
    p.add_argument(
        "--scheduler", type=scheduler_address, metavar="ADDRESS",
        help="a running Dask scheduler (tcp://host:8786); default: start a LocalCluster",
    )  # fmt: skip
    p.add_argument(
        "--workers", type=positive_int, metavar="K",
        help="LocalCluster worker processes (default: one per CPU)",
    )  # fmt: skip
    p.add_argument(
        "--mode", choices=MODES, default="any",
        help="finger orientations allowed (default any)",
    )  # fmt: skip
    p.add_argument(
        "--methods", metavar="LIST",
        help=METHODS_HELP,
    )  # fmt: skip
    add_band_option(p)
    add_base_height_option(p)
    p.add_argument(
        "--limit", type=int, default=20, metavar="K",
        help="disagreements kept per record (default 20)",
    )  # fmt: skip
    p.add_argument(
        "--progress", action="store_true",
        help="draw the progress bar even when stderr is not a terminal",
    )  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the audit's result as JSON")
    add_exit_zero_option(p)
    p.set_defaults(run=run)


class _TaskBar:
    """A tqdm bar of tasks on stderr (when it is a terminal, or forced)."""

    def __init__(self, force: bool) -> None:
        self.enabled = force or sys.stderr.isatty()
        self.bar: Any = None

    def __call__(self, task: str, done: int, total: int) -> None:
        if not self.enabled:
            return
        if self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(
                total=total, initial=done, desc=task, unit="task", file=sys.stderr,
                dynamic_ncols=True, leave=True,
            )  # fmt: skip
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def quiet_dask(verbose: int) -> None:
    """Dask logs every worker start and stop at INFO: keep that for ``-vv``."""
    import logging

    try:
        import distributed  # noqa: F401 - its import sets its loggers' levels: set ours after
    except ImportError:  # pragma: no cover - a dependency
        return
    if verbose < 2:
        for name in ("distributed", "dask"):
            logging.getLogger(name).setLevel(logging.WARNING if verbose else logging.ERROR)


def run(args: argparse.Namespace) -> int:
    from dualgrasp._files import check_output_dir
    from dualgrasp.audit.run import run_audit

    # RESULTS: new, empty or an audit's; writable, with room; before anything runs. SIGTERM
    # and Ctrl-C unwind as KeyboardInterrupt (dualgrasp.cli.main), closing the cluster.
    check_output_dir(args.out, kind="audit", inputs=args.inputs)
    workers = workers_from(args, "audit")
    quiet_dask(args.verbose)
    bar = _TaskBar(args.progress)
    try:
        result = run_audit(
            args.inputs, angles_from(args), args.out, samples=args.samples, mode=args.mode,
            methods=args.methods, band=args.band, base_height=args.base_height,
            limit=args.limit, scheduler=args.scheduler, workers=workers, progress=bar,
        )  # fmt: skip
    finally:
        bar.close()
    if args.json:
        emit_json(result.to_dict())
    else:
        print_summary(result)
    s = result.summary
    problems = [f"{s['unexplained']:,} unexplained disagreements"] if s["unexplained"] else []
    if s["errors"]:
        problems.append(f"{s['errors']:,} tasks with an error")
    if not result.complete:
        # unfinished work is never "reported only": rerun the command to finish it
        findings_status("audit", [*problems, f"{len(result.failed)} tasks did not finish"])
        return 1
    return findings_status("audit", problems, args.exit_zero)


def print_summary(result: Any, slowest: int = 5) -> None:
    """The terminal table of an audit."""
    s = result.summary
    angles = ", ".join(f"{a:g}" for a in s["angles"])
    print(
        f"audit {result.out}: {s['shapes']} shapes x angles {angles} deg = {result.tasks} tasks "
        f"({result.ran} run now, {result.skipped} recorded before) in {result.seconds:.1f} s"
    )
    rows = _summary_rows(s)
    width = max(len(r[0]) for r in rows)
    for label, value in rows:
        print(f"  {label:<{width}}  {value:>12}")
    if s["slowest"]:
        print("  slowest shapes (task seconds):")
        for e in s["slowest"][:slowest]:
            print(f"    {e['seconds']:8.2f} s  {e['tasks']} tasks  {e['input']}")
    _print_unfinished(s["error_list"], result.failed)


def _summary_rows(s: dict[str, Any]) -> list[tuple[str, str]]:
    """(label, value) rows of the table: counts, flagged pairs by cause, unexplained."""
    causes = {k: v for k, v in s["causes"].items() if v}
    rows = [
        ("shapes", f"{s['shapes']:,}"),
        ("tasks ok", f"{s['ok']:,}"),
        ("tasks with an error", f"{s['errors']:,}"),
        ("pairs checked", f"{s['pairs']:,}"),
        ("pairs flagged", f"{sum(causes.values()):,}"),
    ]
    rows += [(f"  {k}", f"{v:,}") for k, v in causes.items()]
    rows.append(("unexplained", f"{s['unexplained']:,}"))
    return rows


def _print_unfinished(error_list: list[dict[str, Any]], failed: list[dict[str, Any]]) -> None:
    """The first 10 tasks with an error and the first 10 that did not finish."""
    for e in error_list[:10]:
        print(f"  error: {e['input']} at {e['half_angle_deg']:g} deg: {e['type']}: {e['message']}")
    if len(error_list) > 10:
        print(f"  ... and {len(error_list) - 10} more errors (see the records)")
    for f in failed[:10]:
        print(f"  not done: {f['input']} at {f['half_angle_deg']:g} deg: {f['error']}")
    if failed:
        print(f"  {len(failed)} tasks did not finish; run the same command again to do them")
