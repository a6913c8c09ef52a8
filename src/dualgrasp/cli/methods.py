"""``dualgrasp methods``: list the registered methods and what each decides."""

from __future__ import annotations

import argparse

from dualgrasp.cli._common import emit_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "methods",
        help="list the built-in methods (what each decides, its cost tier, its backend)",
        description="List the built-in methods of the registry: the names `--methods` takes.",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.methods import BUILTIN

    rows = [m.info() for m in BUILTIN]
    if args.json:
        emit_json({"methods": rows})
        return 0
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        star = "*" if r["default"] else " "
        print(f"{r['name']:<{width}} {star} {r['decides']:<13} {r['tier']:<7} {r['description']}")
    print("(* run when --methods is not given)")
    return 0
