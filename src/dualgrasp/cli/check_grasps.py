"""``dualgrasp check --grasps FILE``: the n-contact oracles on every grasp of a file.

`dualgrasp.cli.check` registers the options of this module (`add_options`) and hands over
to `run` when ``--grasps`` is given; the JSON layout is the pair check's (``methods``,
``causes``, ``unexplained``, ``results`` per grasp).
"""

from __future__ import annotations

import argparse
import math

from dualgrasp.cli._common import number_in
from dualgrasp.config import GRASP_CONTACTS, GRASP_MAX_MU, GRASP_MAX_PYRAMID_EDGES, MAX_COORDINATE

#: ``--mu-from`` choices (dualgrasp.grasps.io.MU_FROM; kept here so --help imports no numpy).
MU_FROM = ("file", "angle")

__all__ = ["add_options", "run"]


def cone_spec(text: str) -> str:
    """``all``, ``exact`` or ``pyramid:K`` with 3 <= K <= GRASP_MAX_PYRAMID_EDGES (checked here,
    before any file is read: a pyramid's cost is that of K times the contacts)."""
    text = text.strip()
    if text in ("all", "exact"):
        return text
    head, _, k = text.partition(":")
    if head == "pyramid" and k.isascii() and k.isdigit() and 3 <= int(k) <= GRASP_MAX_PYRAMID_EDGES:
        return f"pyramid:{int(k)}"
    raise argparse.ArgumentTypeError(
        f"expected exact or pyramid:K with K an integer in [3, {GRASP_MAX_PYRAMID_EDGES}], got {text!r}"
    )


#: Soft contacts' torsional coefficient: a finite length >= 0
gamma_value = number_in(0.0, MAX_COORDINATE)


def add_options(p: argparse.ArgumentParser) -> None:
    """``--grasps``, ``--contact``, ``--cone``, ``--gamma``, ``--linf``, ``--mu-from``,
    ``--lenient``."""
    g = p.add_argument_group("n-contact grasps (--grasps; docs/method.md#n-contact)")
    g.add_argument(
        "--grasps", metavar="FILE",
        help="check the grasps of this file (.json: objects with points and normals; .jsonl; "
        ".csv: grasp,x,y[,z],nx,ny[,nz]) with the n-contact oracles instead of a shape",
    )  # fmt: skip
    g.add_argument("--contact", choices=GRASP_CONTACTS, help="contact model (default: the file's, else hard)")  # fmt: skip
    g.add_argument(
        "--cone", default="all", type=cone_spec, metavar="exact|pyramid:K",
        help="exact: only exact-cone oracles; pyramid:K: every oracle with K-edge pyramids "
        "(default: every oracle, K = 8)",
    )  # fmt: skip
    g.add_argument("--gamma", type=gamma_value, metavar="G", help="soft contacts' torsional coefficient (a length; default 0.1 rho)")  # fmt: skip
    g.add_argument("--linf", action="store_true", help="also the L-infinity epsilon (n <= 4)")
    g.add_argument(
        "--mu-from", choices=MU_FROM, metavar="file|angle",
        help="when the file gives mu for some grasps and --angle/--mu is given too: file (a "
        "grasp's own mu wins, --angle for the rest) or angle (--angle for every grasp); "
        "without it that is an error",
    )  # fmt: skip
    g.add_argument(
        "--lenient", action="store_true",
        help="unknown keys or columns in the grasp file are a note, not an error",
    )  # fmt: skip


def run(args: argparse.Namespace) -> int:
    from dualgrasp.cli._common import angles_from, emit_json, findings_status
    from dualgrasp.errors import InputError
    from dualgrasp.grasps.crosscheck import crosscheck_grasps

    if args.shape is not None or getattr(args, "contacts", None) is not None:
        raise InputError("give one of SHAPE, --contacts FILE.csv or --grasps FILE")
    methods = getattr(args, "methods", None)
    if methods is not None and not [m for m in str(methods).split(",") if m.strip()]:
        raise InputError("--methods names no method (give a comma-separated list; see `dualgrasp methods`)")  # fmt: skip
    angles = angles_from(args)
    for deg in [angles] if isinstance(angles, int | float) else list(angles or ()):
        # past GRASP_MAX_MU the cone is numerically a half-space: say so in the user's terms
        if math.tan(math.radians(deg)) > GRASP_MAX_MU:
            raise InputError(f"half-angle {deg!r} deg gives mu = {math.tan(math.radians(deg)):.3g}, above {GRASP_MAX_MU:g} (at most {math.degrees(math.atan(GRASP_MAX_MU)):.10f} deg)")  # fmt: skip
    options = {"max_iter": args.max_iter} if getattr(args, "max_iter", None) else None
    from dualgrasp.diagnosis.gate import Allow

    allow = Allow.parse(getattr(args, "allow", None))  # a misspelt pattern: before any work
    cc = crosscheck_grasps(
        args.grasps, angles_from(args), contact=args.contact, cone=args.cone,
        methods=getattr(args, "methods", None), solver=getattr(args, "solver", "direct"),
        gamma=args.gamma, linf=args.linf, solver_options=options,
        external=getattr(args, "external", None),
        probes=0 if getattr(args, "no_probes", False) else 1500,
        allow=allow, mu_from=getattr(args, "mu_from", None), lenient=getattr(args, "lenient", False),
    )  # fmt: skip
    if args.json:
        emit_json(cc.to_dict(per_grasp=True, limit=args.limit))
    else:
        _print_summary(cc, args.limit or 10, args.limit or 20)
    return findings_status("check", cc.problems(), getattr(args, "exit_zero", False))


def _print_summary(cc, limit: int, failures: int = 20) -> None:
    """The terminal report: the audited methods' verdicts first, then the oracles, then
    every failing grasp (the worst ``failures`` per audited method; all in --json)."""
    from dualgrasp.cli.check import print_findings

    b = cc.batch
    sizes = ", ".join(f"n={n}: {idx.size}" for n, idx in b.groups().items())
    print(f"{b.source or 'grasps'}: {cc.grasps:,} {b.dim}-D grasps ({sizes}), {b.contact} contacts, cone {cc.cone}")  # fmt: skip
    print_findings(cc.findings())
    counts = cc.method_counts()
    width = max(len(n) for n in counts)
    print(f"  {'method':<{width}}  {'closure':>8} {'no closure':>10} {'undecided':>9} {'n/a':>6}  {'seconds':>8}")  # fmt: skip
    for name, c in counts.items():
        print(f"  {name:<{width}}  {c['closure']:>8,} {c['no_closure']:>10,} {c['undecided']:>9,} {c['not_applicable']:>6,}  {cc.methods[name].seconds:>8.3f}")  # fmt: skip
    causes = {k: v for k, v in cc.causes().items() if v}
    if causes:
        print("  grasps where the methods differ: " + ", ".join(f"{k} {v:,}" for k, v in causes.items()))  # fmt: skip
    else:
        print("  all methods agree on every grasp")
    print(f"  unexplained: {cc.unexplained}")
    for d in cc.disagreements(limit):
        v = " ".join(f"{k}={'-' if x is None else 'Y' if x else 'n'}" for k, x in d["verdicts"].items())
        print(f"    grasp {d['grasp']} (n={d['n']}, mu={d['mu']:.3g}): {d['cause']}; {v}")
    for note in list(b.notes)[:limit] + list(cc.notes):
        print(f"  note: {note}")
    for d in cc.diagnosis.values():
        print(f"  audited: {d.describe()}")
    for name, d in cc.diagnosis.items():
        rows = d.failures
        if rows:
            print(f"  failing grasps of {name} (worst {min(failures, len(rows)):,} of {len(rows):,}; all under diagnosis.{name}.failures in --json):")  # fmt: skip
            for r in rows[:failures]:
                print(f"    {_failure_line(r)}")


def _failure_line(r: dict) -> str:
    def yes(v) -> str:
        return "-" if v is None else "yes" if v else "no"

    src = "" if r.get("source") == "grasp" else " (probe)"
    best = f", {r['best_name']} {yes(r['best'])}" if r.get("best_name") else ""
    return f"grasp {r['grasp']}{src} (n={r['n']}, mu={r['mu']:.3g}): method {yes(r['method'])}, exact cones {yes(r['exact'])}{best}"  # fmt: skip
