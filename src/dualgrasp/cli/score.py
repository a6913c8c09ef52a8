"""``dualgrasp score``: a benchmark's friction-list scores against the exact scores.

The user's closure test (``--method``, or the two-contact test of a graspnetAPI or Dex-Net
checkout: ``--graspnet PATH``, ``--dexnet PATH``) scores every grasp of a file by the
GraspNet rule over a friction list; mu* (`dualgrasp.grasps.min_mu`) gives the exact score;
every difference is named (`dualgrasp.diagnosis.scores`). Exit 1 when a score differs and
the slip is not allowed (``--allow``), or nothing explains it.
"""

from __future__ import annotations

import argparse

from dualgrasp.cli._common import number_in
from dualgrasp.cli.check_grasps import gamma_value
from dualgrasp.cli.check_grasps import min_mu_rtol as rtol
from dualgrasp.config import (
    DEXNET_FINGER_RADIUS,
    GRASP_CONTACTS,
    GRASPNET_FRICTION,
    MIN_MU_RTOL,
    SCORE_CONTACT,
)

__all__ = ["register", "run"]

finger_radius = number_in(0.0, 1e6, open_lo=True)


def friction_list(text: str) -> tuple[float, ...]:
    """``1.2,1.0,0.8``: comma-separated friction coefficients, finite, > 0 and distinct."""
    try:
        values = tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None  # fmt: skip
    from dualgrasp.diagnosis.scores import check_friction_list
    from dualgrasp.errors import InputError

    try:
        return check_friction_list(values)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "score",
        help="a benchmark's friction-list scores against exact force closure, each difference named",
        description="Score every grasp of a grasp file with a closure test by GraspNet-1Billion's "
        "rule (the friction list tried from the first entry; the score is the entry before the "
        "first 'no', -1 when the first says no) and with exact force closure (mu*, "
        "docs/method.md#min-mu), and name the slip behind each difference (antipodal-only, "
        "sign-blind, closed-cone, pyramid-k, torsion-model, ...; docs/method.md#scores).",
    )
    p.add_argument("--grasps", metavar="FILE", required=True, help="the grasps (.json, .jsonl or .csv, as for `check --grasps`)")  # fmt: skip
    who = p.add_mutually_exclusive_group(required=True)
    who.add_argument(
        "--method", metavar="SPEC",
        help="your closure test: [NAME=]module:function or path/file.py:function, called as "
        "f(points (n, d), normals (n, d), mu) (options as for `check --method`: ,outward ,metric ...)",
    )  # fmt: skip
    who.add_argument("--graspnet", metavar="PATH", help="a graspnetAPI checkout (or its quality.py): its PointGraspMetrics3D.force_closure")  # fmt: skip
    who.add_argument("--dexnet", metavar="PATH", help="a Dex-Net checkout (or its quality.py): its PointGraspMetrics3D.force_closure")  # fmt: skip
    who.add_argument("--graspnet-qp", metavar="PATH", help="a graspnetAPI checkout: its grasp_quality with force_closure_qp (needs cvxopt)")  # fmt: skip
    who.add_argument("--dexnet-qp", metavar="PATH", help="a Dex-Net checkout: its grasp_quality with force_closure_qp (needs cvxopt)")  # fmt: skip
    p.add_argument("--soft-fingers", type=int, choices=(0, 1), default=1, help="the QP's soft_fingers (default 1, as GraspNet's and Dex-Net's configurations)")  # fmt: skip
    p.add_argument(
        "--friction", type=friction_list, default=GRASPNET_FRICTION, metavar="LIST",
        help="the friction list, in the order tried (default GraspNet's: "
        + ",".join(f"{x:g}" for x in GRASPNET_FRICTION) + ")",
    )  # fmt: skip
    p.add_argument("--contact", choices=GRASP_CONTACTS, help="contact model of the exact scores (default: the file's, else soft for 3-D grasps and hard for 2-D)")  # fmt: skip
    p.add_argument("--gamma", type=gamma_value, metavar="G", help="soft contacts' torsional coefficient (a length; default 0.1 rho)")  # fmt: skip
    p.add_argument("--finger-radius", type=finger_radius, default=DEXNET_FINGER_RADIUS, metavar="R", help=f"r of the torsion-model reference, pi r^2 mu (default Dex-Net's {DEXNET_FINGER_RADIUS:g})")  # fmt: skip
    p.add_argument("--min-mu-rtol", type=rtol, default=MIN_MU_RTOL, metavar="R", help=f"relative width of mu*'s bracket (default {MIN_MU_RTOL:g})")  # fmt: skip
    p.add_argument("--allow", action="append", metavar="PATTERN", help="a slip you accept (repeatable): its differences do not fail the run")  # fmt: skip
    p.add_argument("--lenient", action="store_true", help="unknown keys or columns in the grasp file are a note, not an error")  # fmt: skip
    p.add_argument("--limit", type=int, default=None, metavar="K", help="grasps listed (text: 20; JSON: all)")  # fmt: skip
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--exit-zero", action="store_true", help="exit 0 even when scores differ (default: 1 then, so a CI job fails)")  # fmt: skip
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.cli._common import emit_json, findings_status
    from dualgrasp.diagnosis.gate import Allow, judge, problems
    from dualgrasp.diagnosis.scores import audit_scores
    from dualgrasp.errors import InputError
    from dualgrasp.grasps.io import read_grasps
    from dualgrasp.grasps.min_mu import min_mu
    from dualgrasp.mesh.scores import load_scorer
    from dualgrasp.methods.grasp_external import load_grasp_function

    if args.limit is not None and args.limit < 1:
        raise InputError("--limit must be at least 1")
    allow = Allow.parse(args.allow)  # a misspelt pattern: before any work
    if args.method is not None:
        fn = load_grasp_function(args.method)
    else:
        kind, path = next((k, v) for k, v in (("graspnet", args.graspnet), ("dexnet", args.dexnet), ("graspnet-qp", args.graspnet_qp), ("dexnet-qp", args.dexnet_qp)) if v is not None)  # fmt: skip
        fn = load_scorer(f"{kind}={path}", soft_fingers=args.soft_fingers)
    # the scores do not depend on the file's mu: read with a placeholder
    batch = read_grasps(args.grasps, mu=1.0, contact=args.contact, mu_from="file", lenient=args.lenient, default_contact=SCORE_CONTACT)  # fmt: skip
    if args.gamma is not None:
        batch = batch.with_contact(batch.contact, args.gamma)
    mm = min_mu(batch, rtol=args.min_mu_rtol)
    audit = audit_scores(fn, batch, friction=args.friction, finger_radius=args.finger_radius, min_mu_result=mm)  # fmt: skip
    finding = judge([audit.finding()], allow)[0]
    if args.json:
        doc = audit.to_dict(limit=args.limit)
        doc["finding"] = finding.to_dict()
        doc["source"] = getattr(fn, "source", "") or args.method
        doc["grasps_file"] = batch.source
        emit_json(doc)
    else:
        print(f"{batch.source or 'grasps'}: {batch.count:,} {batch.dim}-D grasps, {batch.contact} contacts ({audit.min_mu.torsion})")  # fmt: skip
        print(f"  scored by {fn.source or fn.name}; friction list {', '.join(f'{x:g}' for x in audit.friction)}")  # fmt: skip
        lines = audit.lines(limit=args.limit or 20)
        lines[0] = finding.headline()
        for line in lines:
            print(line)
    return findings_status("score", problems([finding]), args.exit_zero)
