"""``dualgrasp methods``: every oracle of the one registry, with what it can decide."""

from __future__ import annotations

import argparse
from typing import Any

from dualgrasp.cli._common import emit_json


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "methods",
        help="list every oracle: what it decides, for which grasps, its tier and backend",
        description="List every oracle of the one registry: the pair methods (`check SHAPE "
        "--methods`), the n-contact oracles (`check --grasps FILE --methods`), the columns of "
        "a mesh analysis each one gives, and the methods published through the "
        "`dualgrasp.methods` entry points.",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def _entry_points() -> list[dict[str, Any]]:
    # Listed without loading: importing a plug-in runs its code, which listing must not do.
    import importlib.metadata
    import importlib.util

    from dualgrasp.methods.loading import ENTRY_POINT_GROUP

    out = []
    for ep in sorted(
        importlib.metadata.entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name
    ):
        module = ep.value.split(":", 1)[0].strip()
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):
            found = False
        out.append({"name": ep.name, "target": ep.value, "installed": found})
    return out


def _rows() -> list[dict[str, Any]]:
    from dualgrasp.mesh.analysis import MESH_COLUMNS
    from dualgrasp.methods.registry import ORACLES

    return [{**o.oracle_info(), "mesh": MESH_COLUMNS.get(o.key)} for o in ORACLES]


def _contacts(c: dict[str, Any]) -> str:
    lo, hi = c["min"], c["max"]
    return f"{lo}+" if hi is None else (str(lo) if lo == hi else f"{lo}-{hi}")


def run(args: argparse.Namespace) -> int:
    from dualgrasp.methods.registry import BUILTIN, GRASP_METHODS

    rows = _rows()
    entry_points = _entry_points()
    if args.json:
        emit_json({
            "oracles": rows,
            "entry_points": entry_points,
            # The two lists of version 0.1, kept for scripts that read them.
            "methods": [m.info() for m in BUILTIN],
            "grasp_methods": [m.info() for m in GRASP_METHODS],
        })  # fmt: skip
        return 0
    table = [
        (
            r["input"], r["name"] + (" *" if r["default"] else ""), r["family"], r["backend"] or "-",
            r["tier"], ",".join(r["decides"]), ",".join(map(str, r["dims"])),
            _contacts(r["contacts"]), ",".join(r["contact_models"]), ",".join(r["cones"]),
            ",".join(r["modes"]), r["mesh"] or "-", "yes" if r["installed"] else "no",
        )
        for r in rows
    ]  # fmt: skip
    head = ("input", "name", "family", "backend", "tier", "decides", "dims", "contacts",
            "contact models", "cones", "modes", "mesh column", "installed")  # fmt: skip
    widths = [max(len(x) for x in col) for col in zip(head, *table, strict=True)]
    for line in (head, *table):
        print("  ".join(x.ljust(w) for x, w in zip(line, widths, strict=True)).rstrip())
    print("(* run when --methods is not given; pairs: check SHAPE / --contacts, two planar "
          "fingers; grasps: check --grasps FILE, 2-D and 3-D, docs/method.md#n-contact)")  # fmt: skip
    for r in rows:
        print(f"{r['input']}:{r['name']}: {r['description']}")
    if entry_points:
        print("entry points (dualgrasp.methods; check --method NAME):")
        for e in entry_points:
            print(
                f"  {e['name']} = {e['target']}{'' if e['installed'] else '  (module not found)'}"
            )
    return 0
