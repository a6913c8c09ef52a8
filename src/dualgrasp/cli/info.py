"""``dualgrasp info SHAPE``: a shape's measures, corners and where it came from."""

from __future__ import annotations

import argparse

from dualgrasp.cli._common import add_shape_options, emit_json, shape_from_args


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "info", help="perimeter, area, centroid, corners and convexity of a shape (or a mesh's facts)",
        description="Describe a shape: perimeter, area, centroid, corners (arc lengths CCW "
        "from s = 0), convexity, and what loading it changed (e.g. clockwise input reversed).",
    )  # fmt: skip
    add_shape_options(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from dualgrasp.config import MESH_SUFFIXES

    if Path(str(args.shape)).suffix.lower() in MESH_SUFFIXES:  # a mesh: its own description
        from dualgrasp.cli.mesh import run_info

        args.mesh = args.shape
        return run_info(args)
    shape = shape_from_args(args)
    info = shape.info()
    if args.json:
        emit_json(info)
        return 0
    cs = info["corners"]
    corners = ", ".join(f"{c:.4f}" for c in cs[:12]) or "none (smooth)"
    if len(cs) > 12:
        corners += f", ... ({len(cs)} in all; --json lists them)"
    cx, cy = info["centroid"]
    lines = [
        f"name       {info['name']}",
        f"kind       {info['kind']}"
        + (f" ({info['vertex_count']} vertices)" if "vertex_count" in info else ""),
        f"perimeter  {info['perimeter']:.6g}",
        f"area       {info['area']:.6g}",
        f"centroid   ({cx:.6g}, {cy:.6g})",
        f"corners    {corners}",
        f"convex     {'yes' if info['convex'] else 'no'}",
        f"reoriented {'yes (the input was clockwise and was reversed)' if info['reoriented'] else 'no'}",
    ]
    src = info.get("source") or {}
    if src:
        lines.append("source     " + ", ".join(f"{k}={v}" for k, v in src.items()))
    lines += [f"note       {n}" for n in info["notes"]]
    print("\n".join(lines))
    return 0
