"""``dualgrasp demo`` (also plain ``dualgrasp``): reproduce the paper's section 5."""

from __future__ import annotations

import argparse
import sys

from dualgrasp.cli._common import add_force_option, add_timings_option, emit_json, positive_int


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demo", help="reproduce the paper (paper-quadrangle at 30 and 60 degrees) with a report",
        description="Reproduce the paper's simulation (section 5, Fig. 8): the GSI curves of "
        "the reconstructed quadrangle at half-angles 30 and 60 degrees, cross-checked on all "
        "pairs; writes a report (default reports/paper/) and prints our numbers beside the "
        "paper's.",
    )  # fmt: skip
    p.add_argument(
        "--out",
        default="reports/paper",
        metavar="DIR",
        help="report directory (default reports/paper; replaced only if empty or a previous report)",
    )
    add_force_option(p)
    p.add_argument(
        "--samples",
        type=positive_int,
        default=300,
        metavar="N",
        help="contacts for the cross-check (default 300)",
    )
    add_timings_option(p)
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import time

    from dualgrasp._files import check_output_dir
    from dualgrasp.cli._progress import ProgressBars
    from dualgrasp.compare.analysis import analyse
    from dualgrasp.dual.paper import PAPER, RESIDUAL_NOTE, SHAPE_NAME
    from dualgrasp.report import write_report
    from dualgrasp.report.document import DEFAULT_SECTIONS, shapes_section
    from dualgrasp.robustness.demo import quadrangle_robustness, robustness_section

    out = check_output_dir(args.out, kind="report", force=args.force)  # before the work
    t0 = time.perf_counter()
    angles = sorted(PAPER["angles"])
    if not args.json:
        print(
            f"dualgrasp demo: the paper's {SHAPE_NAME} at {', '.join(f'{a:g}' for a in angles)} degrees, N = {args.samples} ...",
            file=sys.stderr,
        )
    with ProgressBars() as bars:
        analysis = analyse(SHAPE_NAME, angles, samples=args.samples, progress=bars)
    # The committed reports/paper/ is what this writes on a clean checkout, byte for byte:
    # no date (unless SOURCE_DATE_EPOCH is set), no timings unless asked, and the command
    # recorded without --out (where the report goes does not change what it says).
    # the robustness section (regions, robust probabilities) follows the shape's results
    k = DEFAULT_SECTIONS.index(shapes_section) + 1
    sections = (*DEFAULT_SECTIONS[:k], robustness_section, *DEFAULT_SECTIONS[k:])
    summary = write_report(
        [analysis], out, paper=PAPER, paper_shape=SHAPE_NAME, residual_note=RESIDUAL_NOTE,
        command=f"dualgrasp demo --samples {args.samples}" + (" --timings" if args.timings else ""),
        reproducible=True, timings=args.timings,
        extra={"robustness": quadrangle_robustness(angles)}, sections=sections, force=args.force,
    )  # fmt: skip
    seconds = time.perf_counter() - t0
    shape = summary["shapes"][0]
    if args.json:
        emit_json({"report": f"{args.out}/index.html", "seconds": seconds, "shape": shape["name"], "perimeter": shape["perimeter"], "paper_perimeter": PAPER["perimeter"], "angles": [
            {k: a[k] for k in ("half_angle_deg", "optimal", "graspable_sections", "discontinuities", "paper")} | {"unexplained": a["check"]["unexplained"], "pairs": a["check"]["pairs"]}
            for a in shape["angles"]
        ]})  # fmt: skip
        return 0
    print(table(shape))
    print(f"\nReport: {args.out}/index.html (also report.md, summary.json), {seconds:.1f} s.")
    print(RESIDUAL_NOTE)
    return 0


def table(shape: dict) -> str:
    """The terminal table: our numbers beside the paper's."""
    from dualgrasp.dual.paper import PAPER

    lines = [
        f"{shape['name']}: perimeter {shape['perimeter']} (paper {PAPER['perimeter']})",
        "",
        f"{'half-angle':>10}  {'OGP ours':>9} {'paper':>6}  {'GSI ours':>9} {'paper':>7} {'diff':>7}  {'sections':>8} {'paper':>5}  jumps ours / paper",
    ]
    for a in shape["angles"]:
        p = a.get("paper", {})
        diff = p.get("gsi_relative_difference")
        jumps = ", ".join(f"{d['s']:.2f}" for d in a["discontinuities"]) or "none"
        pj = ", ".join(f"{x:.2f}" for x in p.get("jumps", [])) or "none"
        lines.append(
            f"{a['half_angle_deg']:>9g}\N{DEGREE SIGN}  {a['optimal']['s']:>9.3f} {p.get('ogp', float('nan')):>6.2f}  "
            f"{a['optimal']['gsi']:>9.4f} {p.get('gsi', float('nan')):>7.4f} {'' if diff is None else f'{100 * diff:+.1f}%':>7}  "
            f"{len(a['graspable_sections']):>8d} {p.get('sections', 0):>5d}  {jumps} / {pj}"
        )
    lines.append("")
    for a in shape["angles"]:
        c = a["check"]
        causes = ", ".join(f"{k} {v}" for k, v in c["causes"].items() if v) or "none"
        lines.append(
            f"cross-check at {a['half_angle_deg']:g}\N{DEGREE SIGN}: {c['pairs']:,} pairs, methods differ on: {causes}; unexplained {c['unexplained']}"
        )
    return "\n".join(lines)
