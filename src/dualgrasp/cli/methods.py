"""``dualgrasp methods``: list the registered methods and what each decides."""

from __future__ import annotations

import argparse

from dualgrasp.cli._common import emit_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "methods",
        help="list the built-in methods (what each decides, its cost tier, its backend)",
        description="List the built-in methods of both registries: the pair methods "
        "(`check SHAPE --methods`) and the n-contact grasp methods (`check --grasps FILE --methods`).",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.grasps.registry import GRASP_METHODS
    from dualgrasp.methods import BUILTIN

    rows = [m.info() for m in BUILTIN]
    grasp_rows = [m.info() for m in GRASP_METHODS]
    if args.json:
        emit_json({"methods": rows, "grasp_methods": grasp_rows})
        return 0
    width = max(len(r["name"]) for r in rows + grasp_rows)
    print("pair methods (check SHAPE / --contacts; two planar fingers):")
    for r in rows:
        star = "*" if r["default"] else " "
        print(f"{r['name']:<{width}} {star} {r['decides']:<13} {r['tier']:<7} {r['description']}")
    print("n-contact grasp methods (check --grasps FILE; 2-D and 3-D, docs/method.md#n-contact):")
    for r in grasp_rows:
        star = "*" if r["default"] else " "
        print(
            f"{r['name']:<{width}} {star} {r['tier']:<7} {r['cone']:<13} {r['backend'] or '-':<7} {r['decides']}"
        )
    print("(* run when --methods is not given)")
    return 0
