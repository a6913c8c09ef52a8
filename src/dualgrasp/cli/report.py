"""``dualgrasp report SHAPE ... --angle DEG ... --out DIR``: an HTML/Markdown/JSON report."""

from __future__ import annotations

import argparse
import sys

from dualgrasp.cli._common import (
    METHODS_HELP,
    MODES,
    SOLVER_CHOICES,
    add_angle_options,
    add_force_option,
    add_shape_options,
    add_timings_option,
    angles_from,
    finite_float,
    positive_int,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report", help="write an HTML/Markdown/JSON report with figures",
        description="Analyse each shape at each angle (GSI curves from the base point, "
        "the cross-check of all ordered pairs of N sampled contacts, the GSI against the "
        "classical measures) and write DIR/index.html, DIR/report.md, DIR/summary.json and "
        "the figures (SVG and PNG) under DIR/figures. The directory is written atomically; "
        "an existing DIR is replaced only if it is empty or a previous report (--force for "
        "any other), and never if it is the working or home directory, a mount point or "
        "holds an input; that it can be written is checked before the analysis. "
        "With --from RESULTS, report on the records of a `dualgrasp audit` instead.",
    )  # fmt: skip
    add_shape_options(p, nargs="*")
    add_angle_options(p, multiple=True, required=False)
    p.add_argument(
        "--from",
        dest="from_results",
        metavar="RESULTS",
        help="report on an audit's results directory instead of shapes",
    )
    p.add_argument(
        "--samples",
        type=positive_int,
        default=300,
        metavar="N",
        help="contacts sampled for the cross-check (default 300)",
    )
    p.add_argument(
        "--base",
        type=finite_float,
        default=None,
        metavar="S",
        help="arc length of the base point R (default s = 0, or the middle of the first edge if that is a corner)",
    )
    p.add_argument(
        "--mode",
        choices=MODES,
        default="any",
        help="finger orientations allowed (default any)",
    )
    p.add_argument(
        "--methods",
        metavar="LIST",
        help=METHODS_HELP,
    )
    p.add_argument(
        "--method", dest="external", action="append", metavar="SPEC",
        help="audit an external method, as for `dualgrasp check --method` (repeatable); "
        "the report gets a section per audited method",
    )  # fmt: skip
    p.add_argument(
        "--solver",
        choices=SOLVER_CHOICES,
        default="direct",
        help="Clarabel path for the programs (default direct)",
    )
    p.add_argument(
        "--out", required=True, metavar="DIR",
        help="the report directory (replaced atomically; only an empty one or a previous report)",
    )  # fmt: skip
    add_force_option(p)
    add_timings_option(p)
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp._files import check_output_dir
    from dualgrasp.errors import InputError

    if args.from_results and args.shape:
        raise InputError("give either shapes or --from RESULTS, not both")
    inputs = [args.from_results] if args.from_results else list(args.shape or [])
    # every rule of --out, and a write probe, before any analysis (dualgrasp._files)
    out = check_output_dir(args.out, kind="report", inputs=inputs, force=args.force)

    if args.from_results:
        try:
            from dualgrasp.report.audit import write_audit_report
        except ModuleNotFoundError as exc:  # pragma: no cover - depends on the audit module
            raise InputError(f"audit reports are not available: {exc}") from None
        write_audit_report(args.from_results, out, force=args.force, timings=args.timings)
        if not args.quiet:
            print(f"audit report written to {args.out}/index.html")
        return 0
    if not args.shape:
        raise InputError("give at least one SHAPE (or --from RESULTS)")
    angles = angles_from(args)
    if not angles:
        raise InputError("give at least one --angle DEG (or --mu MU)")
    from dualgrasp.cli._progress import ProgressBars
    from dualgrasp.cli.check import methods_argument
    from dualgrasp.compare.analysis import analyse
    from dualgrasp.dual.paper import PAPER, RESIDUAL_NOTE, SHAPE_NAME
    from dualgrasp.geometry.contacts import check_sample_count
    from dualgrasp.report import write_report

    check_sample_count(args.samples)  # before anything is printed or computed
    methods = methods_argument(args.methods, args.external)
    shapes = [shape_from_name(args, spec) for spec in args.shape]
    analyses = []
    with ProgressBars() as bars:
        for shape in shapes:
            if not args.quiet:
                print(f"analysing {shape.name} ...", file=sys.stderr)
            analyses.append(
                analyse(
                    shape,
                    angles,
                    samples=args.samples,
                    base=args.base,
                    mode=args.mode,
                    methods=methods,
                    solver=args.solver,
                    progress=bars,
                )  # fmt: skip
            )
    summary = write_report(
        analyses, out, paper=PAPER, paper_shape=SHAPE_NAME, residual_note=RESIDUAL_NOTE,
        force=args.force, timings=args.timings, methods=args.external or (),
    )  # fmt: skip
    if not args.quiet:
        print(
            f"report written to {args.out}/index.html ({len(shapes)} shapes, {len(angles)} angles, unexplained {summary['unexplained']})"
        )
    return 0


def shape_from_name(args: argparse.Namespace, spec: str):
    from dualgrasp.cli._common import shape_from_args

    return shape_from_args(args, spec)
