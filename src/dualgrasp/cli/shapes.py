"""``dualgrasp shapes``: list the built-in shapes."""

from __future__ import annotations

import argparse
from typing import Any

from dualgrasp.cli._common import emit_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "shapes", help="list the built-in shapes", description="List the built-in shapes."
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from dualgrasp.geometry.shapes import BUILTIN_DESCRIPTIONS, builtin

    rows: list[dict[str, Any]] = []
    for name, text in BUILTIN_DESCRIPTIONS.items():
        s = builtin(name)
        rows.append(
            {
                "name": name,
                "kind": s.kind,
                "convex": s.convex,
                "perimeter": s.perimeter,
                "description": text,
            }
        )
    if args.json:
        emit_json({"shapes": rows})
        return 0
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        flag = "convex" if r["convex"] else "non-convex"
        print(f"{r['name']:<{width}}  {r['kind']:<12} {flag:<10}  {r['description']}")
    return 0
