"""Which checks catch which injected fault: the fault catalogue scored like the mutants.

Runs the quick campaign (about two minutes) and prints two Markdown tables: each fault with the check groups that fired under it, and each
check group with the number of faults it catches alone or with others. A group that catches
no fault must say why it is kept (verification/README.md does).

Usage::

    python verification/fault_scores.py [--seed N]
"""

from __future__ import annotations

import sys
from collections import Counter


def _family(group: str) -> str:
    # one row per kind of check: the expected values of the cases as one family
    return "expected (cases)" if group.startswith("expected:") else group


def tables(doc: dict) -> str:
    faults = doc["faults"]
    rows = ["| fault | caught | caught by (check groups) |", "|---|---|---|"]
    per_group: Counter[str] = Counter()
    alone: Counter[str] = Counter()
    groups_seen: set[str] = set()
    for f in faults:
        fams = sorted({_family(g) for g in f["caught_by"]})
        groups_seen.update(fams)
        per_group.update(fams)
        if len(fams) == 1:
            alone.update(fams)
        rows.append(f"| `{f['name']}` | {'yes' if f['caught'] else '**no**'} | {', '.join(fams) or '-'} |")  # fmt: skip
    for f in doc.get("equivalent_faults", []):
        rows.append(f"| `{f['name']}` (equivalent) | {'**flagged**' if f['caught'] else 'no (as it must)'} | {', '.join(sorted({_family(g) for g in f['caught_by']})) or '-'} |")  # fmt: skip
    all_groups = sorted({_family(g) for g in doc["groups"]} | {"crosscheck"})
    g_rows = ["| check group | faults it catches | of which alone |", "|---|---:|---:|"]
    for g in all_groups:
        g_rows.append(f"| {g} | {per_group.get(g, 0)} | {alone.get(g, 0)} |")
    return "\n".join(rows) + "\n\n" + "\n".join(g_rows) + "\n"


def main(argv: list[str]) -> int:
    from dualgrasp.verify.campaign import run_campaign

    seed = int(argv[argv.index("--seed") + 1]) if "--seed" in argv else 0
    r = run_campaign(quick=True, seed=seed)
    doc = r.to_dict()
    doc["groups"] = sorted({c.group for c in r.checks})
    sys.stdout.write(tables(doc))
    return 0 if r.ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
