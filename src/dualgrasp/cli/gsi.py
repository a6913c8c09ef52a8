"""``dualgrasp gsi SHAPE --angle DEG [...]``: the GSI curve of a base point, its OGP and sections.

With ``--all-pairs`` it also scores every ordered pair of the sampled contacts and reports
the globally best pair. Imports only numpy and scipy (never cvxpy or matplotlib).
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from dualgrasp.cli._common import (
    add_angle_options,
    add_base_height_option,
    add_shape_options,
    angles_from,
    emit_json,
    finite_float,
    positive_int,
    shape_from_args,
)

#: Jumps the text output lists (the largest first; --json has every one).
JUMPS_SHOWN = 20


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "gsi", help="the Grasp Stability Index along the contour from a base point (Fig. 8)",
        description="Fix the base point R, follow the contour counter-clockwise and report, "
        "for each cone half-angle, the GSI curve (eqs. (5)-(7)), the graspable sections, the "
        "sections with GSI > 0, the corners where the GSI jumps and the Optimal Grasp Point "
        "(refined on the continuous contour). Distances are CCW from R. Graspable pairs whose "
        "standardised segment runs through infinity are 'graspable, GSI degenerate' (GSI 0).",
    )  # fmt: skip
    add_shape_options(p)
    add_angle_options(p, multiple=True)
    p.add_argument(
        "--base",
        type=finite_float,
        default=None,
        metavar="S",
        help="arc length of the base point R from the shape's s = 0 (default 0, or the middle "
        "of the first edge when s = 0 is a corner); not a corner",
    )
    p.add_argument(
        "--samples",
        type=positive_int,
        default=None,
        metavar="N",
        help="samples along the contour (default 2000; with --all-pairs the contacts of the "
        "map, default 400). Sections and the OGP are refined beyond the samples",
    )
    add_base_height_option(p, "; the GSI does not depend on it")
    p.add_argument(
        "--all-pairs",
        action="store_true",
        help="also score all ordered pairs of the sampled contacts and report the best pair",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.config import check_base_height
    from dualgrasp.dual import gsi
    from dualgrasp.errors import InputError

    degrees = angles_from(args)
    curve_samples = args.samples or gsi.DEFAULT_CURVE_SAMPLES
    map_samples = args.samples or gsi.DEFAULT_MAP_SAMPLES
    if curve_samples < 3:
        raise InputError(f"--samples must be at least 3 for a GSI curve, got {curve_samples}")
    # Every bound before any work (reading the shape included): the memory each implies.
    gsi.check_curve_samples(curve_samples)
    if args.all_pairs:
        gsi.check_map_samples(map_samples)
    check_base_height(args.base_height)
    shape = shape_from_args(args)
    curves = [
        gsi.gsi_curve(
            shape, deg, base=args.base, samples=curve_samples, base_height=args.base_height
        )
        for deg in degrees
    ]
    first = curves[0]
    out: dict[str, Any] = {
        "shape": shape.name,
        "perimeter": shape.perimeter,
        "base": {
            "s": first.base,
            "point": list(first.base_point),
            "normal": list(first.base_normal),
        },
        "base_height": args.base_height,
        "samples": curve_samples,
        "curves": [c.to_dict() for c in curves],
    }
    if args.all_pairs:
        maps = [
            gsi.gsi_map(shape, deg, samples=map_samples, base_height=args.base_height)
            for deg in degrees
        ]
        for entry, m in zip(out["curves"], maps, strict=True):
            entry["best_pair"] = m.best_pair
        out["all_pairs_samples"] = map_samples
        # One angle: the best pair at the top level; several: one per angle, in order.
        pairs = [{"half_angle_deg": m.half_angle_deg, **m.best_pair} for m in maps]
        out["best_pair"] = pairs[0] if len(pairs) == 1 else pairs
    if args.json:
        emit_json(out)
        return 0
    _print_text(out)
    return 0


def _fmt(x: Any, spec: str = ".4f") -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def _print_text(o: dict[str, Any]) -> None:
    b = o["base"]
    print(
        f"{o['shape']}: perimeter {o['perimeter']:.4f}; base point R at s = {b['s']:.4g} "
        f"({b['point'][0]:.4g}, {b['point'][1]:.4g}), normal ({b['normal'][0]:.4g}, "
        f"{b['normal'][1]:.4g}); distances CCW from R"
    )
    for c in o["curves"]:
        opt = c["optimal"]
        print()
        print(f"half-angle {c['half_angle_deg']:g} deg (mu = {c['mu']:.4f})")
        if opt["s"] is None:
            print("  OGP: none (no point has GSI > 0)")
        elif opt.get("limit_at_corner") is not None:
            print(
                f"  OGP  s = {opt['s']:.4f}   GSI = {opt['gsi']:.4f}  (a limit: the supremum is "
                f"approached at the corner s = {opt['limit_at_corner']:.4f}, not attained there, "
                "where the normal is undefined)"
            )
        else:
            print(f"  OGP  s = {opt['s']:.4f}   GSI = {opt['gsi']:.4f}")
        if c["graspable_sections"]:
            print(f"  {'section':<22}{'start':>9}{'end':>9}{'length':>9}")
            rows = [("graspable", a, e, d) for (a, e), d in zip(c["graspable_sections"], c["degenerate_sections"], strict=True)]  # fmt: skip
            rows += [("GSI > 0", a, e, False) for a, e in c["gsi_sections"]]
            for name, a, e, degenerate in rows:
                note = "  (GSI degenerate: wrapped)" if degenerate else ""
                print(f"  {name:<22}{a:9.4f}{e:9.4f}{e - a:9.4f}{note}")
        else:
            print("  not graspable anywhere from this base point")
        jumps = c["discontinuities"]
        # the largest first, 20 at most: a fine polygon has a jump (of 1e-7 or so) at
        # every corner, and 42,000 lines of them hid the rest (all of them are in --json)
        shown = sorted(sorted(range(len(jumps)), key=lambda k: -abs(jumps[k]["after"] - jumps[k]["before"]))[:JUMPS_SHOWN])  # fmt: skip
        for d in (jumps[k] for k in shown):  # in their order along the contour
            print(f"  GSI jumps at {d['s']:.4f}: {d['before']:.4f} -> {d['after']:.4f}")
        if len(jumps) > JUMPS_SHOWN:
            print(f"  ... and {len(jumps) - JUMPS_SHOWN:,} smaller jumps at other corners (every one in --json)")  # fmt: skip
        if "best_pair" in c:
            bp = c["best_pair"]
            print(
                f"  best pair over all {o['all_pairs_samples']} contacts: s1 = {_fmt(bp['s1'])}, "
                f"s2 = {_fmt(bp['s2'])} (from the shape's s = 0), GSI = {bp['gsi']:.4f}"
            )
