"""``dualgrasp check --grasps FILE``: the n-contact oracles on every grasp of a file.

`dualgrasp.cli.check` registers the options of this module (`add_options`) and hands over
to `run` when ``--grasps`` is given; the JSON layout is the pair check's (``methods``,
``causes``, ``unexplained``, ``results`` per grasp).
"""

from __future__ import annotations

import argparse
import math

from dualgrasp.cli._common import int_in, number_in
from dualgrasp.config import (
    GRASP_BAND,
    GRASP_CONTACTS,
    GRASP_MAX_MU,
    GRASP_MAX_PYRAMID_EDGES,
    GRASP_PROBES,
    MAX_COORDINATE,
    MIN_MU_RTOL,
)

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
#: --probes: how many random probe grasps an audited n-contact method answers
probe_count = int_in(1, 100_000, "probe grasps")
#: The relative bracket of --min-mu's bisection (dualgrasp.grasps.min_mu)
min_mu_rtol = number_in(1e-15, 1.0, open_hi=True)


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
    g.add_argument(
        "--min-mu", action="store_true",
        help="also the minimal friction coefficient mu* of every grasp (exact cones, the "
        "contact model of --contact/--gamma; closed form or a certified bisection on the "
        "SOCP; docs/method.md#min-mu). Without --angle/--mu only mu* is computed (the file's "
        "mu is not used: mu* does not depend on it)",
    )  # fmt: skip
    g.add_argument(
        "--checkout", action="append", metavar="KIND=PATH",
        help="audit a graspnetAPI or Dex-Net checkout's test as it is (repeatable): KIND is "
        "graspnet or dexnet (its two-contact force_closure), graspnet-qp or dexnet-qp (its "
        "grasp_quality with force_closure_qp), graspnet-fc or dexnet-fc (ferrari_canny_L1, a "
        "metric); the QP and the metric need cvxopt",
    )  # fmt: skip
    g.add_argument("--probes", type=probe_count, metavar="N", help=f"random probe grasps the audited methods also answer (default {GRASP_PROBES}; --no-probes for none)")  # fmt: skip
    g.add_argument("--soft-fingers", type=int, choices=(0, 1), default=None, help="the checkout QP's soft_fingers (default: 1 for soft contacts, else 0)")  # fmt: skip
    g.add_argument("--approach", choices=("none", "jaw"), default="none", help="the checkout's contacts: no approach direction (default), or jaws closing along the contact line (its slip check)")  # fmt: skip
    g.add_argument(
        "--min-mu-rtol", type=min_mu_rtol, metavar="R",
        help=f"relative width of mu*'s bracket where the bisection stops (default {MIN_MU_RTOL:g})",
    )  # fmt: skip


def run(args: argparse.Namespace) -> int:
    from dualgrasp.cli._common import angles_from, emit_json, findings_status
    from dualgrasp.compare.grasps import crosscheck_grasps
    from dualgrasp.errors import InputError

    if args.shape is not None or getattr(args, "contacts", None) is not None:
        raise InputError("give one of SHAPE, --contacts FILE.csv or --grasps FILE")
    methods = getattr(args, "methods", None)
    if methods is not None and not [m for m in str(methods).split(",") if m.strip()]:
        raise InputError("--methods names no method (give a comma-separated list; see `dualgrasp methods`)")  # fmt: skip
    angles = angles_from(args)
    want_mu = bool(getattr(args, "min_mu", False))
    if getattr(args, "min_mu_rtol", None) is not None and not want_mu:
        raise InputError("--min-mu-rtol needs --min-mu")
    if want_mu and angles is None:
        return _run_min_mu_only(args)
    if angles is None:
        raise InputError(
            "one of the arguments --angle --mu is required (or --min-mu alone: mu* only)"
        )
    for deg in [angles] if isinstance(angles, int | float) else list(angles or ()):
        # past GRASP_MAX_MU the cone is numerically a half-space: say so in the user's terms
        if math.tan(math.radians(deg)) > GRASP_MAX_MU:
            raise InputError(f"half-angle {deg!r} deg gives mu = {math.tan(math.radians(deg)):.3g}, above {GRASP_MAX_MU:g} (at most {math.degrees(math.atan(GRASP_MAX_MU)):.10f} deg)")  # fmt: skip
    options = {"max_iter": args.max_iter} if getattr(args, "max_iter", None) else None
    from dualgrasp.diagnosis.gate import Allow

    allow = Allow.parse(getattr(args, "allow", None))  # a misspelt pattern: before any work
    cc = crosscheck_grasps(
        args.grasps, angles_from(args), contact=args.contact, cone=args.cone,
        methods=getattr(args, "methods", None), backend=getattr(args, "solver", "direct"),
        gamma=args.gamma, linf=args.linf, solver_options=options,
        external=_externals(args),
        probes=0 if getattr(args, "no_probes", False) else (args.probes if args.probes is not None else GRASP_PROBES),
        allow=allow, mu_from=getattr(args, "mu_from", None), lenient=getattr(args, "lenient", False),
        # not given (None, cli._common.add_band_option): the grasps' own band
        band=GRASP_BAND if getattr(args, "band", None) is None else args.band,
    )  # fmt: skip
    mm = _min_mu(args, cc.batch) if want_mu else None
    if args.json:
        doc = cc.to_dict(per_grasp=True, limit=args.limit)
        if mm is not None:
            doc["min_mu"] = mm.settings()
            for row in doc["results"] + doc["disagreements"]:
                row["min_mu"] = mm.result(int(row["index"]))
        emit_json(doc)
    else:
        _print_summary(cc, args.limit or 10, args.limit or 20)
        if mm is not None:
            _print_min_mu(mm, cc.batch, args.limit or 10)
    return findings_status("check", cc.problems(), getattr(args, "exit_zero", False))


def _externals(args: argparse.Namespace) -> list | None:
    """``--method`` specs and ``--checkout`` tests, loaded (a bad checkout: one line, first)."""
    from dualgrasp.methods.checkouts import checkout_scorer

    out: list = list(getattr(args, "external", None) or [])
    specs = getattr(args, "checkout", None) or []
    soft = args.soft_fingers
    if specs and soft is None:  # the grasps' contact model: --contact, else the file's
        contact = args.contact
        if contact is None:
            from dualgrasp.grasps.io import read_grasps

            contact = read_grasps(args.grasps, mu=1.0, mu_from="file", lenient=getattr(args, "lenient", False)).contact  # fmt: skip
        soft = int(contact == "soft")
    for spec in specs:
        out.append(checkout_scorer(spec, soft_fingers=int(soft or 0), approach=args.approach))
    return out or None


def _min_mu(args: argparse.Namespace, batch):
    """mu* of every grasp of ``batch`` (its contact model and gamma), the CLI's solver options."""
    from dualgrasp.grasps.min_mu import min_mu

    options = {"max_iter": args.max_iter} if getattr(args, "max_iter", None) else None
    backend = "cvxpy" if getattr(args, "solver", "direct") == "cvxpy" else "direct"
    rtol = args.min_mu_rtol if getattr(args, "min_mu_rtol", None) is not None else MIN_MU_RTOL
    return min_mu(batch, rtol=rtol, backend=backend, solver_options=options)


#: Options of the n-contact check only, with their defaults: refused without --grasps (given
#: to a pair check they were silently ignored, and a user could believe a checkout audited).
GRASPS_ONLY: tuple[tuple[str, str, object], ...] = (
    ("contact", "--contact", None), ("cone", "--cone", "all"), ("gamma", "--gamma", None),
    ("linf", "--linf", False), ("mu_from", "--mu-from", None), ("lenient", "--lenient", False),
    ("checkout", "--checkout", None), ("soft_fingers", "--soft-fingers", None),
    ("approach", "--approach", "none"),
)  # fmt: skip


#: Options that only serve the check at a friction: refused by --min-mu without --angle/--mu.
_NEED_FRICTION = (
    ("mu_from", "--mu-from"), ("external", "--method"), ("checkout", "--checkout"), ("probes", "--probes"), ("methods", "--methods"),
    ("linf", "--linf"), ("allow", "--allow"),
)  # fmt: skip


def _run_min_mu_only(args: argparse.Namespace) -> int:
    """``--min-mu`` without --angle/--mu: mu* of every grasp, no oracle at a friction."""
    from dualgrasp.cli._common import emit_json
    from dualgrasp.errors import InputError
    from dualgrasp.grasps.io import read_grasps
    from dualgrasp.grasps.model import RHO_RULE

    for attr, flag in _NEED_FRICTION:
        if getattr(args, attr, None):
            raise InputError(f"{flag} needs a friction to check at: give --angle or --mu (--min-mu alone computes mu* only)")  # fmt: skip
    if getattr(args, "cone", "all") != "all":
        raise InputError("--cone needs --angle or --mu: mu* (--min-mu) is for the exact cones only")
    # mu* does not depend on the grasps' mu: read them with a placeholder, and say so
    batch = read_grasps(args.grasps, mu=1.0, contact=args.contact, mu_from="file", lenient=getattr(args, "lenient", False))  # fmt: skip
    if args.gamma is not None or (args.contact is not None and args.contact != batch.contact):
        batch = batch.with_contact(args.contact or batch.contact, args.gamma)
    notes = [n for n in batch.notes if "give their own mu" not in n]
    notes.append("mu* does not depend on mu: no friction was given and the file's mu, if any, is not used")  # fmt: skip
    mm = _min_mu(args, batch)
    if args.json:
        results = []
        for g in range(batch.count):
            row = {
                "grasp": batch.names[g], "index": g, "n": int(batch.sizes[g]),
                "rho": float(batch.rho[g]),
                "rho_source": "given" if bool(batch.rho_given[g]) else RHO_RULE,
            }  # fmt: skip
            if batch.contact == "soft":
                row["gamma"] = float(batch.gamma[g])
            row["min_mu"] = mm.result(g)
            results.append(row)
        emit_json({
            "grasps": batch.count, "source": batch.source, "dimension": batch.dim,
            "contact": batch.contact, "cone": "exact",
            "contacts_per_grasp": {str(n): int(idx.size) for n, idx in batch.groups().items()},
            "rho": RHO_RULE + " unless given per grasp", "min_mu": mm.settings(),
            "notes": notes, "results": results,
        })  # fmt: skip
    else:
        sizes = ", ".join(f"n={n}: {idx.size}" for n, idx in batch.groups().items())
        print(f"{batch.source or 'grasps'}: {batch.count:,} {batch.dim}-D grasps ({sizes}), {batch.contact} contacts")  # fmt: skip
        _print_min_mu(mm, batch, args.limit or 10)
        for note in notes[: args.limit or 10]:
            print(f"  note: {note}")
    return 0


def _print_min_mu(mm, batch, limit: int) -> None:
    """mu*'s summary (counts per method and status, the spread) and the first ``limit`` grasps."""
    import numpy as np

    c = mm.counts()
    print(f"  mu* (exact cones; {mm.contact} contacts; torsion: {mm.torsion}): bracket rtol {mm.rtol:g}, cap {mm.mu_max:g}, {mm.rounds} program rounds, {mm.seconds:.2f} s")  # fmt: skip
    print("    by method: " + ", ".join(f"{k} {v:,}" for k, v in c["method"].items()))
    print("    by status: " + ", ".join(f"{k} {v:,}" for k, v in c["status"].items()))
    fin = mm.mu_star[np.isfinite(mm.mu_star)]
    spread = f" (median {np.median(fin):.6g}, max {fin.max():.6g})" if fin.size else ""
    print(f"    finite mu*: {fin.size:,}{spread}; infinite: {int(np.isinf(mm.mu_star).sum()):,}; unknown: {int(np.isnan(mm.mu_star).sum()):,}")  # fmt: skip
    for g in range(min(limit, mm.count)):
        print(f"    grasp {batch.names[g]} (n={int(batch.sizes[g])}): {_mu_line(mm.result(g))}")
    if mm.count > limit:
        print(f"    ... {mm.count - limit:,} more grasps (--limit K, or every grasp under min_mu in --json)")  # fmt: skip


def _mu_line(r: dict) -> str:
    star, lo, hi = r["mu_star"], r["lower"], r["upper"]
    if r["status"] == "exact":
        how = "attained" if r["attained"] else ("infimum, not attained" if math.isfinite(star) else "no mu closes it")  # fmt: skip
        return f"mu* = {star:.10g} ({how}; {r['method']})"
    if math.isinf(star):
        return f"mu* = inf: no closure up to mu = {lo:g} ({r['status']})"
    what = f"mu* = {star:.8g}" if math.isfinite(star) else "mu* unknown"
    extra = f", {r['solver_status']} met" if "solver_status" in r else ""
    return f"{what} in [{lo:.8g}, {hi:.8g}) ({r['method']}, {r['status']}, {r['probes']} programs{extra})"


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
        v = " ".join(
            f"{k}={'-' if x is None else 'Y' if x else 'n'}" for k, x in d["verdicts"].items()
        )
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
