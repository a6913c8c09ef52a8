"""``dualgrasp dual SHAPE --angle DEG --base S --other S``: the dual test for one pair."""

from __future__ import annotations

import argparse
import math

from dualgrasp.cli._common import (
    add_angle_options,
    add_base_height_option,
    add_shape_options,
    angles_from,
    emit_json,
    finite_float,
    shape_from_args,
)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "dual", help="the paper's dual-space test for one pair of contacts",
        description="Place the base point R at (0, y_R) with its normal along +x, map both "
        "friction cones to dual segments (translating the object if a cone contains the "
        "origin) and test whether the segments intersect (Fact 1). Arc lengths are from "
        "the shape's s = 0.",
    )  # fmt: skip
    add_shape_options(p)
    add_angle_options(p, multiple=False)
    p.add_argument(
        "--base",
        type=finite_float,
        required=True,
        metavar="S",
        help="arc length of the base point R",
    )
    p.add_argument(
        "--other",
        type=finite_float,
        required=True,
        metavar="S",
        help="arc length of the homologous point P",
    )
    add_base_height_option(p)
    p.add_argument(
        "--strict",
        action="store_true",
        help="keep the paper's translation direction only (pairs it cannot place stay unresolved)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from dualgrasp import closure
    from dualgrasp.config import check_base_height
    from dualgrasp.dual import construction as dual
    from dualgrasp.geometry import contacts

    check_base_height(args.base_height)
    shape = shape_from_args(args)
    deg = angles_from(args)
    theta = math.radians(deg)
    c = contacts.at(shape, [args.base, args.other])
    i, j = np.array([0]), np.array([1])
    p1, n1, p2, n2 = c.gather(i, j)
    kw = {"corner_base": c.corner[i], "corner_other": c.corner[j]}
    lit = dual.dual_test(p1, n1, p2, n2, theta, args.base_height, strict=args.strict, **kw)
    proj = dual.dual_projective(p1, n1, p2, n2, theta, args.base_height, **kw)
    P, nP = dual.place(p1, n1, p2, n2, args.base_height)
    out = {
        "shape": shape.name,
        "half_angle_deg": deg,
        "mu": math.tan(theta),
        "base_height": args.base_height,
        "base": _contact(args.base, c, 0, [0.0, args.base_height], [1.0, 0.0]),
        "other": _contact(args.other, c, 1, P[0].tolist(), nP[0].tolist()),
        **lit.pair(0),
        "projective": {
            k: v for k, v in proj.pair(0).items() if k in ("intersect", "status", "point")
        },
        "sign_blind_margin_rad": float(closure.sign_blind_margin(p1, n1, p2, n2, theta)[0]),
    }
    if args.json:
        emit_json(out)
        return 0
    _print_text(out)
    return 0


def _contact(s: float, c, k: int, placed_p, placed_n) -> dict:
    return {
        "s": float(c.s[k]),
        "point": c.p[k].tolist(),
        "normal": c.n[k].tolist(),
        "corner": bool(c.corner[k]),
        "placed_point": placed_p,
        "placed_normal": placed_n,
    }


def _fmt_pt(p) -> str:
    return "at infinity" if p is None else f"({p[0]:.6g}, {p[1]:.6g})"


def _print_text(o: dict) -> None:
    verdict = {
        True: "intersect: graspable (Fact 1)",
        False: "do not intersect: not graspable",
        None: f"undecided ({o['status']})",
    }[o["intersect"]]
    b, h = o["base"], o["other"]
    print(
        f"{o['shape']}: half-angle {o['half_angle_deg']:g} deg (mu = {o['mu']:.4g}), y_R = {o['base_height']:g}"
    )
    print(
        f"  R  s = {b['s']:.6g}  at {_fmt_pt(b['point'])}  normal {_fmt_pt(b['normal'])}"
        + ("  [corner]" if b["corner"] else "")
    )
    print(
        f"  P  s = {h['s']:.6g}  at {_fmt_pt(h['point'])}  normal {_fmt_pt(h['normal'])}"
        + ("  [corner]" if h["corner"] else "")
    )
    print(f"  placed P {_fmt_pt(h['placed_point'])}, normal {_fmt_pt(h['placed_normal'])}")
    t = o["translation"]
    if t is not None and t != 0.0:
        note = (
            " (the paper's direction had none: moved the other way)"
            if o["paper_rule_insufficient"]
            else ""
        )
        print(f"  translation along y: {t:.6g}{note}")
    print(f"  R' = {_fmt_pt(o['base_segment'][0])} -- {_fmt_pt(o['base_segment'][1])}")
    print(f"  P' = {_fmt_pt(o['other_segment'][0])} -- {_fmt_pt(o['other_segment'][1])}")
    print(f"  segments {verdict}" + (f" at {_fmt_pt(o['point'])}" if o["intersect"] else ""))
    m = o["sign_blind_margin_rad"]
    if o["status"] == "degenerate" and o["half_angle_deg"] > 0 and math.isfinite(m):
        # a chord the closed form resolves, coincident at y_R's scale (docs/method.md#coincident-contacts)
        print(f"  (the contacts are within 1e-9 of y_R = {o['base_height']:g} of each other: coincident in the placed frame; a smaller --base-height resolves them)")  # fmt: skip
    pv = o["projective"]["intersect"]
    # the margin is the angle between the chord and the normals: no chord, no margin
    margin = f"{m:.6g} rad" if math.isfinite(m) else "undefined (the contacts are one point: no chord between them)"  # fmt: skip
    print(
        f"  projective variant: {'intersect' if pv else 'undecided' if pv is None else 'no intersection'}; sign-blind margin {margin}"
    )
