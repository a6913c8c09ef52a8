"""MkDocs hook: pages whose content is generated at build time, so it cannot go stale.

A page asks for generated content with a comment on a line of its own:

- ``<!-- generated: cli -->``: the command-line reference, read from the argparse parser
  the program itself builds (``dualgrasp.cli.build_parser``): every command and
  sub-command, its usage line, description and every option with its default.
- ``<!-- generated: bench PATH -->``: the tables of a ``dualgrasp bench --json`` run,
  read from PATH (relative to the repository's root). A missing file fails the build.
- ``<!-- generated: faults -->``: the fault catalogue of ``dualgrasp verify``
  (``dualgrasp.verify.faults``), with its count.
"""

from __future__ import annotations

import argparse
import json
import logging
import re
from pathlib import Path
from typing import Any

log = logging.getLogger("mkdocs.hooks.generated")

ROOT = Path(__file__).resolve().parents[2]
_MARK = re.compile(r"^<!-- generated: (?P<what>\w+)(?: (?P<arg>\S+))? -->$", re.MULTILINE)


def on_page_markdown(markdown: str, page, config, files) -> str:  # noqa: ANN001 - mkdocs API
    def one(m: re.Match[str]) -> str:
        what, arg = m.group("what"), m.group("arg")
        if what == "cli":
            return cli_reference()
        if what == "bench":
            return bench_tables(ROOT / arg)
        if what == "faults":
            return fault_table()
        log.warning("%s: unknown generated content %r", page.file.src_uri, what)
        return m.group(0)

    return _MARK.sub(one, markdown)


# ---- the command line ----------------------------------------------------------------------


def _md(text: str) -> str:
    """Help text as Markdown table-cell text: pipes escaped, no line breaks."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _option(action: argparse.Action, formatter: argparse.HelpFormatter) -> tuple[str, str]:
    if action.option_strings:
        flags = ", ".join(action.option_strings)
        if action.nargs != 0:
            flags += " " + formatter._format_args(action, action.dest.upper())  # noqa: SLF001
    else:
        flags = formatter._format_args(action, action.dest)  # noqa: SLF001 - positional
    helptext = formatter._expand_help(action) if action.help else ""  # noqa: SLF001
    if (
        action.default not in (None, False, argparse.SUPPRESS, [], "")
        and action.option_strings
        and "%(default)" not in (action.help or "")
        and "default" not in helptext
    ):
        helptext += f" (default: `{action.default}`)"
    return flags, helptext


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:  # noqa: SLF001 - argparse keeps sub-parsers here
        if isinstance(action, argparse._SubParsersAction):  # noqa: SLF001
            return dict(action.choices)
    return {}


def _helps(parser: argparse.ArgumentParser) -> dict[str, str]:
    for action in parser._actions:  # noqa: SLF001
        if isinstance(action, argparse._SubParsersAction):  # noqa: SLF001
            return {a.dest: a.help or "" for a in action._choices_actions}  # noqa: SLF001
    return {}


def _command(name: str, parser: argparse.ArgumentParser, summary: str, level: int) -> list[str]:
    formatter = parser._get_formatter()  # noqa: SLF001
    usage = formatter._format_usage(parser.usage, parser._actions, parser._mutually_exclusive_groups, "")  # noqa: SLF001
    anchor = "cli-" + name.replace(" ", "-")
    out = [f"{'#' * level} `{name}` {{#{anchor}}}", ""]
    if summary:
        out += [_md(summary[0].upper() + summary[1:]) + ".", ""]
    out += ["```text", usage.strip(), "```", ""]
    if parser.description and parser.description != summary:
        out += [_md(parser.description), ""]
    for group in parser._action_groups:  # noqa: SLF001
        rows = [
            _option(a, formatter)
            for a in group._group_actions  # noqa: SLF001
            if not isinstance(a, (argparse._HelpAction, argparse._SubParsersAction))  # noqa: SLF001
            and a.help is not argparse.SUPPRESS
        ]
        if not rows:
            continue
        title = group.title or "options"
        out += [f"*{_md(title)}*", "", "| argument | meaning |", "|---|---|"]
        out += [f"| `{_md(flags)}` | {_md(text)} |" for flags, text in rows]
        out.append("")
    helps = _helps(parser)
    for sub, subparser in _subparsers(parser).items():
        out += _command(f"{name} {sub}", subparser, helps.get(sub, ""), level + 1)
    return out


def cli_reference() -> str:
    """The command-line reference as Markdown, from ``dualgrasp.cli.build_parser()``."""
    from dualgrasp.cli import build_parser

    parser = build_parser()
    helps = _helps(parser)
    lines = [
        "Generated from the program's own argument parser (`dualgrasp.cli.build_parser`) when",
        "this site was built; `dualgrasp COMMAND --help` prints the same.",
        "",
        "| command | what it does |",
        "|---|---|",
    ]
    subs = _subparsers(parser)
    lines += [f"| [`{n}`](#cli-{n}) | {_md(helps.get(n, ''))} |" for n in subs]
    lines.append("")
    top = parser._get_formatter()  # noqa: SLF001
    rows = [
        _option(a, top)
        for a in parser._actions  # noqa: SLF001
        if a.option_strings and not isinstance(a, argparse._HelpAction)  # noqa: SLF001
    ]
    lines += ["Options before the command:", "", "| argument | meaning |", "|---|---|"]
    lines += [f"| `{_md(f)}` | {_md(t)} |" for f, t in rows]
    lines.append("")
    for n, p in subs.items():
        lines += _command(f"dualgrasp {n}".removeprefix("dualgrasp "), p, helps.get(n, ""), 2)
    return "\n".join(lines)


# ---- the bench -----------------------------------------------------------------------------


def _n(x: Any, digits: int = 0) -> str:
    if x is None:
        return ""
    if isinstance(x, (int, float)):
        return f"{x:,.{digits}f}"
    return str(x)


def bench_tables(path: Path) -> str:
    """Tables of one ``dualgrasp bench --json`` file: machine, pairs/s, ratios, goals."""
    rel = path.relative_to(ROOT).as_posix()
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        log.warning("bench results %s cannot be read: %s", rel, exc)
        return ""
    m = d.get("machine", {})
    pps, extra, ratios = d.get("pairs_per_s", {}), d.get("extra_pairs_per_s", {}), d.get("ratios", {})
    out = [
        f"Read from `{rel}` (written by `dualgrasp bench --json`) when this site was built.",
        "",
        "| machine | |",
        "|---|---|",
    ]
    for key in ("cpu", "cores", "affinity_cores", "load_average_1min", "platform", "python",
                "numpy", "scipy", "clarabel", "distributed"):  # fmt: skip
        if key in m:
            out.append(f"| {key.replace('_', ' ')} | {_md(m[key])} |")
    out += [f"| whole run | {_n(d.get('seconds'), 1)} s |", ""]
    rows = [
        ("plain numpy baseline (`benchmarks/baseline.py`)", pps.get("baseline"), extra.get("baseline_random"), None),
        ("`closed_form`", pps.get("closed_form"), extra.get("closed_form_random"), "closed_form"),
        ("`dual` (literal)", pps.get("dual"), extra.get("dual_random"), "dual"),
        ("`dual_projective`", extra.get("dual_projective"), extra.get("dual_projective_random"), "dual_projective"),
        ("GSI map (`gsi.gsi_map`)", extra.get("gsi_map"), None, "gsi_map"),
        ("closed form with the Ferrari-Canny epsilon", extra.get("closed_form_with_epsilon"), None, None),
    ]  # fmt: skip
    out += [
        "| path | all pairs, pairs/s | random pairs, pairs/s | ratio to the baseline (all / random) |",
        "|---|---:|---:|---:|",
    ]
    for label, a, r, key in rows:
        ratio = ""
        if key:
            ra, rr = ratios.get(f"{key}/baseline"), ratios.get(f"{key}/baseline@random")
            ratio = " / ".join(_n(x, 2) for x in (ra, rr) if x is not None)
        out.append(f"| {label} | {_n(a)} | {_n(r)} | {ratio} |")
    out += ["", "| solver path | pairs/s |", "|---|---:|"]
    for key in ("lp", "socp", "lp_cvxpy", "socp_cvxpy"):
        if key in pps:
            out.append(f"| `{key}` | {_n(pps[key])} |")
    out.append("")
    if ratios:
        out += ["| ratio | value |", "|---|---:|"]
        out += [f"| `{_md(k)}` | {_n(v, 2)} |" for k, v in ratios.items()]
        out.append("")
    mem = d.get("memory_bytes_per_pair", {})
    if mem:
        out += ["| methods a cross-check keeps | bytes a pair |", "|---|---:|"]
        out += [f"| `{_md(k)}` | {_n(v, 1)} |" for k, v in mem.items()]
        out.append("")
    if d.get("audit_shapes_per_s"):
        out += ["| Dask workers | audit shapes/s |", "|---:|---:|"]
        out += [f"| {k} | {_n(v, 1)} |" for k, v in d["audit_shapes_per_s"].items()]
        out.append("")
    grasps = (d.get("grasps") or {}).get("rows") or []
    if grasps:
        out += ["| n-contact oracle | d | n | contact | grasps/s |", "|---|---:|---:|---|---:|"]
        out += [
            f"| `{r.get('method')}` | {r.get('dim')} | {r.get('n')} | {r.get('contact')} | {_n(r.get('grasps_per_s'))} |"
            for r in grasps
        ]  # fmt: skip
        out.append("")
    meshes = d.get("meshes") or {}
    if meshes.get("grasps_per_second"):
        out += ["| mesh grasps (objects: " + _md(", ".join(meshes.get("objects", []))) + ") | grasps/s |",
                "|---|---:|"]  # fmt: skip
        out += [f"| {_md(k.replace('_', ' '))} | {_n(v)} |" for k, v in meshes["grasps_per_second"].items()]
        out.append("")
    goals = d.get("goals") or {}
    if goals:
        out += ["| goal | required | measured | met |", "|---|---:|---:|---|"]
        for k, g in goals.items():
            if isinstance(g, dict):
                digits = 2 if abs(g.get("goal") or 0) < 100 else 0
                sign = "<=" if g.get("at_most") else ">="
                out.append(
                    f"| `{_md(k)}` | {sign} {_n(g.get('goal'), digits)} | {_n(g.get('measured'), digits)} | "
                    f"{'yes' if g.get('met') else '**no**'} |"
                )
        out.append("")
    return "\n".join(out)


# ---- the fault catalogue -------------------------------------------------------------------


def fault_table() -> str:
    """The faults ``dualgrasp verify`` injects, and the equivalent mutants it must not flag."""
    from dualgrasp.verify import faults

    out = [
        f"The catalogue holds **{len(faults.FAULTS)} faults** and "
        f"{len(faults.EQUIVALENT)} equivalent mutants (read from `dualgrasp.verify.faults` "
        "when this site was built; `dualgrasp verify --list-faults` prints the same).",
        "",
        "| fault | the bug |",
        "|---|---|",
    ]
    out += [f"| `{f.name}` | {_md(f.description)} |" for f in faults.FAULTS]
    out += ["", "| equivalent mutant (must not be flagged) | why it changes nothing |", "|---|---|"]
    out += [f"| `{f.name}` | {_md(f.why_visible or f.description)} |" for f in faults.EQUIVALENT]
    out.append("")
    return "\n".join(out)
