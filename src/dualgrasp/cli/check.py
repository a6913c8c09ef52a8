"""``dualgrasp check``: every method on every pair, and why they disagree."""

from __future__ import annotations

import argparse
import contextlib
import sys

from dualgrasp.cli import check_grasps
from dualgrasp.cli._common import (
    METHODS_HELP,
    MODES,
    SOLVER_CHOICES,
    add_allow_option,
    add_angle_options,
    add_band_option,
    add_base_height_option,
    add_exit_zero_option,
    add_shape_options,
    angles_from,
    emit_json,
    findings_status,
    positive_int,
    shape_from_args,
)


# Long on purpose: one add_argument per option, in --help order.
def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check", help="cross-check the dual test against closed-form, LP and SOCP force closure",
        description="Run the dual-space test (literal and projective), the closed-form "
        "two-sided Nguyen test and the LP/SOCP force-closure programs (Clarabel) on every "
        "ordered pair of N sampled contacts, or on the pairs of a contact file, and give "
        "every disagreement one cause: boundary, orientation, origin, corner, degenerate, "
        "inconclusive or unexplained. With --method, audit your own force-closure code: "
        "it runs on the same pairs and on probe pairs, and its disagreements with the "
        "closed-form reference are diagnosed (sign-blind, squeeze-only, closed-cone, "
        "tolerance, inverted-normals, degrees-radians, missing-atan, mu-not-squared, "
        "half-angle-as-full, or unexplained). Exit status 1 when the built-in methods "
        "disagree without a cause, or an audited method disagrees with the reference at "
        "all (a finding; --allow PATTERN accepts a named one).",
    )  # fmt: skip
    add_shape_options(p, nargs="?")
    p.add_argument(
        "--contacts",
        metavar="FILE.csv",
        help="check the pairs of this file (header x1,y1,nx1,ny1,x2,y2,nx2,ny2) instead of a shape",
    )
    add_angle_options(p, multiple=False, required=False)  # required unless --grasps --min-mu (run)
    p.add_argument(
        "--samples",
        type=positive_int,
        default=200,
        metavar="N",
        help="contacts sampled on the shape (default 200: 39,800 pairs)",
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
        "--method",
        dest="external",
        action="append",
        metavar="SPEC",
        help="audit an external method (repeatable): [NAME=]module:attr[,options], "
        "[NAME=]path/to/file.py:attr[,options], or NAME of an entry point in the group "
        "dualgrasp.methods.external. The callable takes (p1, n1, p2, n2, mu) per pair, or arrays. "
        "Options: outward (normals point out), 3d (z = 0 contacts), metric (a float, force "
        "closure when > 0), vectorized / per-pair, rad / deg (the fifth argument is the "
        "half-angle instead of mu)",
    )
    p.add_argument(
        "--no-probes",
        action="store_true",
        help="do not run external methods on the synthetic probe pairs",
    )
    p.add_argument(
        "--solver",
        choices=SOLVER_CHOICES,
        default="direct",
        help="Clarabel directly, through cvxpy, or both (default direct)",
    )
    add_base_height_option(p)
    add_band_option(p, grasps=True)
    p.add_argument(
        "--max-iter",
        type=positive_int,
        metavar="K",
        help="Clarabel iteration limit (pairs that hit it are inconclusive)",
    )
    p.add_argument(
        "--per-pair",
        action="store_true",
        help="include every pair's verdicts in the JSON (`results`)",
    )
    p.add_argument("--limit", type=positive_int, metavar="K", help="list at most K disagreements")
    p.add_argument(
        "--progress",
        action="store_true",
        help="draw progress bars even when stderr is not a terminal",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    add_allow_option(p)
    add_exit_zero_option(p)
    check_grasps.add_options(p)  # --grasps FILE and its options (n-contact oracles)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if getattr(args, "grasps", None) is not None:
        return check_grasps.run(args)  # n-contact grasps: their own module
    from dualgrasp.cli._progress import ProgressBars
    from dualgrasp.compare.crosscheck import crosscheck
    from dualgrasp.config import DEFAULT_BAND, check_base_height, check_spacing
    from dualgrasp.errors import InputError
    from dualgrasp.io.files import read_contact_pairs

    if getattr(args, "min_mu", False) or getattr(args, "min_mu_rtol", None) is not None:
        raise InputError("--min-mu needs --grasps FILE (mu* of n-contact grasps)")
    given = [flag for attr, flag, default in check_grasps.GRASPS_ONLY if getattr(args, attr, default) != default]  # fmt: skip
    if given:
        raise InputError(f"{', '.join(given)} {'needs' if len(given) == 1 else 'need'} --grasps FILE (options of the n-contact check)")  # fmt: skip
    if angles_from(args) is None:
        raise InputError("one of the arguments --angle --mu is required")
    if (args.shape is None) == (args.contacts is None):
        raise InputError("give either SHAPE or --contacts FILE.csv (one of them)")
    if args.contacts is None and args.samples < 2:
        raise InputError(f"--samples must be at least 2 (a pair of contacts), got {args.samples}")
    check_base_height(args.base_height)
    if args.contacts:
        target = read_contact_pairs(args.contacts)
    else:
        target = shape = shape_from_args(args)
        if args.contacts is None:  # contacts the dual construction can tell apart at this y_R
            check_spacing(shape.perimeter, args.samples, args.base_height)
    from dualgrasp.diagnosis.gate import Allow

    allow = Allow.parse(args.allow)  # a misspelt pattern is refused before any work
    options = {"max_iter": args.max_iter} if args.max_iter else None
    methods = methods_argument(args.methods, args.external)
    # Audited code may print: keep stdout for the report (and the JSON parseable).
    quiet = contextlib.redirect_stdout(sys.stderr) if args.external else contextlib.nullcontext()
    with ProgressBars(force=args.progress) as bars, quiet:
        cc = crosscheck(
            target, angles_from(args), samples=args.samples, mode=args.mode, methods=methods,
            backend=args.solver, base_height=args.base_height, band=DEFAULT_BAND if args.band is None else args.band,
            solver_options=options, progress=bars, probes=not args.no_probes,
            epsilon=bool(args.json and (args.per_pair or args.contacts is not None)), allow=allow,
        )  # fmt: skip
    if args.json:
        emit_json(cc.to_dict(per_pair=args.per_pair or args.contacts is not None, limit=args.limit))
    else:
        print_summary(cc, limit=args.limit or 10, failures=args.limit or FAILURES_SHOWN)
    return findings_status("check", cc.problems(), args.exit_zero)


def methods_argument(methods: str | None, external: list[str] | None):
    """The ``methods`` of :func:`crosscheck` from ``--methods LIST`` and ``--method SPEC``s."""
    if not external:
        return methods
    from dualgrasp.errors import InputError
    from dualgrasp.methods.external import load_method

    out: dict = {}
    for name in (methods or "").split(","):
        if name.strip():
            out[name.strip()] = None
    adapters = [load_method(spec) for spec in external]
    names = [a.name for a in adapters]
    for k, (spec, adapter) in enumerate(zip(external, adapters, strict=True)):
        if names.count(adapter.name) > 1 and "=" not in spec.split(":")[0]:
            # Same attribute name from two modules: qualify it with the module's name.
            adapters[k] = adapter.with_options(name=_qualified(adapter))
    for adapter in adapters:
        if adapter.name in out:
            raise InputError(f"two methods are named {adapter.name!r}; use NAME=module:attr")
        out[adapter.name] = adapter
    return out


def _qualified(adapter) -> str:
    """``module.attr`` from an adapter's source ``pkg.module:attr`` or ``dir/module.py:attr``."""
    import re

    source = adapter.source or adapter.name
    where, _, attr = source.rpartition(":")
    module = re.split(r"[./\\]", where.removesuffix(".py"))[-1] if where else ""
    name = f"{module}.{attr}" if module else attr
    return re.sub(r"[^\w.\-]", "_", name)


def print_summary(cc, limit: int = 10, failures: int | None = None) -> None:
    """The terminal report of a cross-check: the audited methods' verdicts first."""
    print(f"{cc.shape}: half-angle {cc.half_angle_deg:g} deg, mode {cc.mode}, {cc.pairs:,} pairs")
    print_findings(cc.findings())
    external = set(getattr(cc, "external", ()))
    _print_methods(cc, external)
    _print_causes(cc, external)
    _print_disagreements(cc, limit)
    _print_diagnosis(cc)
    _print_failures(cc, FAILURES_SHOWN if failures is None else failures)


#: Failing pairs (grasps) listed per audited method in the text output (all: --json).
FAILURES_SHOWN = 20


def print_findings(findings: list) -> None:
    """One headline per audited method, with three example pairs (grasps) under a finding."""
    if not findings:
        return
    print("  audited methods (verdict first; against the reference oracle):")
    for f in findings:
        for line in f.lines() if f.verdict in ("finding", "allowed") else [f.headline()]:
            print(f"    {line}")


def _print_failures(cc, limit: int) -> None:
    """Each audited method's failing pairs, worst first (all of them are in the JSON)."""
    for name, d in getattr(cc, "diagnosis", {}).items():
        rows = d.failures
        if not rows:
            continue
        print(f"  failures of {name} (worst {min(limit, len(rows)):,} of {len(rows):,}; all under diagnosis.{name}.failures in --json):")  # fmt: skip
        for r in rows[:limit]:
            print(f"    {_failure_line(r)}")


def _failure_line(r: dict) -> str:
    says = "yes" if r["method"] else "no"
    truth = "force closure" if r["reference"] else "not force closure"
    if r["source"] == "probe":
        where = f"probe {r['pair']} ({r['label']})"
    elif r.get("s1") is not None and r["s1"] == r["s1"]:  # not NaN: a sampled shape
        where = f"pair ({r.get('i')}, {r.get('j')}) at s = ({r['s1']:.4g}, {r['s2']:.4g})"
    else:
        where = f"pair {r['pair']} of the list"
    mark = "" if r["explained"] else "  (not explained by the pattern)"
    return f"{where}: method {says}, {truth}; margin {r['margin_rad']:.3g} rad{mark}"


def _print_methods(cc, external: set) -> None:
    """The table of each method's verdict counts and seconds; audited methods marked."""
    counts = cc.method_counts()
    secs = cc.seconds()
    width = max(len(n) for n in counts)
    print(
        f"  {'method':<{width}}  {'closure':>9} {'no closure':>10} {'undecided':>9}  {'seconds':>8}"
    )
    for name, c in counts.items():
        mark = "  (audited)" if name in external else ""
        print(
            f"  {name:<{width}}  {c['closure']:>9,} {c['no_closure']:>10,} {c['undecided']:>9,}  {secs[name]:>8.3f}{mark}"
        )


def _print_causes(cc, external: set) -> None:
    """Pairs where the methods differ, by cause; the paper's rule; the unexplained count."""
    causes = {k: v for k, v in cc.causes().items() if v}
    flagged = sum(causes.values())
    if not flagged:
        print(f"  all {'built-in ' if external else ''}methods agree on every pair")
    else:
        print(
            f"  {flagged:,} pairs where the methods differ: "
            + ", ".join(f"{k} {v:,}" for k, v in causes.items())
        )
    if cc.paper_rule_insufficient:
        print(
            f"  the paper's translation direction had no admissible t for {cc.paper_rule_insufficient:,} pairs (moved the other way)"
        )
    print(f"  unexplained: {cc.unexplained}" + (" (built-in methods)" if external else ""))


def _print_disagreements(cc, limit: int) -> None:
    """At most ``limit`` disagreements, the unexplained ones first (if any)."""
    unexplained = [d for d in cc.disagreements() if d["cause"] == "unexplained"]
    shown = unexplained[:limit] or cc.disagreements(limit)
    for d in shown[:limit]:
        print(_disagreement_line(d))


def _disagreement_line(d: dict) -> str:
    v = " ".join(f"{k}={'-' if x is None else 'Y' if x else 'n'}" for k, x in d["verdicts"].items())
    s = "" if d["s1"] is None else f" s = ({d['s1']:.4f}, {d['s2']:.4f})"
    # No margin for coincident contacts (no line between them: the pair is degenerate).
    m = d.get("margin_rad")
    margin = "no margin (coincident contacts)" if m is None else f"margin {m:.3g} rad"
    return f"    pair ({d['i']}, {d['j']}){s}: {d['cause']}; {v}; {margin}"


def _print_diagnosis(cc) -> None:
    """Each audited method's diagnosis against the closed-form reference, in words."""
    diagnosis = getattr(cc, "diagnosis", {})
    if diagnosis:
        print("  diagnosis of the audited methods, against the closed-form reference (sampled and probe pairs):")  # fmt: skip
        for d in diagnosis.values():
            for line in d.describe():  # its examples are under its headline, above
                print(f"    {line}")
