"""The report of an audit: ``index.html``, ``report.md`` and ``summary.json`` from RESULTS.

:func:`write_audit_report` reads the task records of a results directory (the tasks listed
in ``index.json`` when the audit finished, else every record found), computes nothing but
totals, and writes the report directory atomically: it is built under a temporary name
beside ``out_dir`` and renamed into place, so a reader sees the old report or the new one.
Every name that comes from an input file (shape names, paths, error messages) is escaped in
the HTML and in the Markdown (:mod:`dualgrasp.report.escape`).

Examples
--------
>>> import tempfile, pathlib
>>> from dualgrasp.audit.run import ResultsStore, make_tasks, discover_inputs, run_task
>>> root = pathlib.Path(tempfile.mkdtemp())
>>> store = ResultsStore(root / "results")
>>> for t in make_tasks(discover_inputs(["square"]), [30.0], samples=12, methods="dual,closed_form"):
...     store.write(run_task(t.to_dict()))
>>> s = write_audit_report(root / "results", root / "report")
>>> s["totals"]["tasks"], sorted(p.name for p in (root / "report").iterdir())
(1, ['index.html', 'report.md', 'summary.json'])
"""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any

from dualgrasp import __version__
from dualgrasp.audit.run import ResultsStore, summarise_records
from dualgrasp.errors import InputError
from dualgrasp.report.escape import html_escape as _h
from dualgrasp.report.escape import md_escape as _md
from dualgrasp.report.writer import atomic_directory, write_documents

__all__ = ["write_audit_report", "audit_summary", "to_markdown", "to_html"]

log = logging.getLogger(__name__)


def _read_records(store: ResultsStore) -> tuple[list[dict[str, Any]], dict[str, Any] | None, int]:  # fmt: skip
    """The records of the audit (those ``index.json`` lists, else all found), sorted by input
    and angle; the index; how many listed records are missing."""
    if not store.root.is_dir():
        raise InputError(f"{store.root}: no such results directory")
    index = store.load_index()
    if index is not None:
        keys = [row["key"] for row in index.get("tasks", [])]
        records = list(store.records(keys))
        missing = len(keys) - len(records)
    else:
        records = list(store.records())
        missing = 0
    if not records:
        raise InputError(f"{store.root}: no audit records here (run `dualgrasp audit ... --out {store.root}`)")  # fmt: skip
    records.sort(key=lambda r: (r["input"]["spec"], float(r["params"]["half_angle_deg"])))
    return records, index, missing


def _method_totals(records: list[dict[str, Any]]) -> dict[str, dict[str, int]]:
    """Verdicts per method, summed over the records."""
    methods: dict[str, dict[str, int]] = {}
    for r in records:
        for m, counts in ((r.get("crosscheck") or {}).get("methods") or {}).items():
            acc = methods.setdefault(m, {"closure": 0, "no_closure": 0, "inconclusive": 0})
            for k, v in counts.items():
                acc[k] = acc.get(k, 0) + int(v)
    return methods


def _task_row(r: dict[str, Any]) -> dict[str, Any]:
    """One row of the tasks table."""
    cc = r.get("crosscheck") or {}
    shape = r.get("shape") or {}
    return {
        "input": r["input"]["spec"],
        "shape": shape.get("name"),
        "convex": shape.get("convex"),
        "half_angle_deg": float(r["params"]["half_angle_deg"]),
        "status": r["status"],
        "pairs": cc.get("pairs"),
        "causes": {k: v for k, v in (cc.get("causes") or {}).items() if v},
        "unexplained": cc.get("unexplained"),
        "error": None if r["status"] == "ok" else f"{r['error']['type']}: {r['error']['message']}",
        "seconds": round(float((r.get("timing") or {}).get("total_s") or 0.0), 3),
        "key": r["key"],
    }


def audit_summary(results_dir: str | os.PathLike[str]) -> dict[str, Any]:
    """Every number the audit report shows, from the records of ``results_dir``.

    Raises
    ------
    InputError
        ``results_dir`` holds no audit records.
    """
    store = ResultsStore(results_dir)
    records, index, missing = _read_records(store)
    totals = summarise_records(records)
    params = dict(index["params"]) if index else dict(records[0]["params"])
    params.pop("half_angle_deg", None)
    return {
        "title": "dualgrasp audit",
        "version": __version__,
        "results": str(store.root),
        "finished": index.get("finished") if index else None,
        "complete": index is not None and missing == 0,
        "params": params,
        "totals": {k: v for k, v in totals.items() if k != "error_list"},
        "methods": _method_totals(records),
        "errors": totals["error_list"],
        "tasks": [_task_row(r) for r in records],
    }


def _causes_text(causes: dict[str, int]) -> str:
    return ", ".join(f"{k} {v:,}" for k, v in causes.items()) or "none"


def to_markdown(summary: dict[str, Any]) -> str:
    """The report as Markdown (every input-derived name escaped)."""
    t = summary["totals"]
    out = [
        f"# Audit of {t['shapes']} shapes",
        "",
        f"Results: `{summary['results'].replace('`', '')}`; dualgrasp {summary['version']}; "
        + (
            "complete."
            if summary["complete"]
            else "**not complete** (no index, or records missing)."
        ),  # fmt: skip
        "",
        f"- half-angles: {', '.join(f'{a:g}' for a in t['angles'])} degrees",
        f"- samples per shape: {summary['params'].get('samples')}, mode {summary['params'].get('mode')}",
        f"- methods: {', '.join(summary['params'].get('methods', []))}",
        f"- tasks: {t['tasks']:,} ({t['ok']:,} ok, {t['errors']:,} with an error)",
        f"- pairs checked: {t['pairs']:,}",
        f"- pairs where the methods differ, by cause: {_causes_text({k: v for k, v in t['causes'].items() if v})}",  # fmt: skip
        f"- **unexplained: {t['unexplained']:,}**",
        "",
    ]
    if summary["methods"]:
        out += ["## Verdicts by method", "", "| method | closure | no closure | undecided |", "|---|---:|---:|---:|"]  # fmt: skip
        for m, c in summary["methods"].items():
            out.append(f"| {_md(m)} | {c['closure']:,} | {c['no_closure']:,} | {c['inconclusive']:,} |")  # fmt: skip
        out.append("")
    out += ["## Tasks", "", "| input | shape | angle | pairs | causes | unexplained | seconds |", "|---|---|---:|---:|---|---:|---:|"]  # fmt: skip
    for r in summary["tasks"]:
        if r["status"] == "ok":
            out.append(
                f"| {_md(r['input'])} | {_md(r['shape'])} | {r['half_angle_deg']:g} | {r['pairs']:,} | "
                f"{_md(_causes_text(r['causes']))} | {r['unexplained']:,} | {r['seconds']:.2f} |"
            )
        else:
            out.append(f"| {_md(r['input'])} | error | {r['half_angle_deg']:g} | | {_md(r['error'])} | | {r['seconds']:.2f} |")  # fmt: skip
    out.append("")
    if summary["errors"]:
        out += ["## Errors", ""]
        for e in summary["errors"]:
            out.append(f"- {_md(e['input'])} at {e['half_angle_deg']:g} degrees: {_md(e['type'])}: {_md(e['message'])}")  # fmt: skip
        out.append("")
    if t["slowest"]:
        out += ["## Slowest shapes", ""]
        for e in t["slowest"]:
            out.append(f"- {_md(e['input'])}: {e['seconds']:.2f} s over {e['tasks']} tasks")
        out.append("")
    return "\n".join(out)


_CSS = (
    "body{font-family:system-ui,sans-serif;margin:2em;max-width:70em}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.2em .5em}"
    "td.n{text-align:right}.bad{color:#a00;font-weight:bold}"
)


def to_html(summary: dict[str, Any]) -> str:
    """The report as one self-contained HTML page (every input-derived name escaped)."""
    t = summary["totals"]
    causes = {k: v for k, v in t["causes"].items() if v}
    unexplained_cls = ' class="bad"' if t["unexplained"] else ""
    p = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{_h(summary['title'])}</title><style>{_CSS}</style></head><body>",
        f"<h1>Audit of {t['shapes']:,} shapes</h1>",
        f"<p>Results <code>{_h(summary['results'])}</code>; dualgrasp {_h(summary['version'])}; "
        + ("complete." if summary["complete"] else "<strong>not complete</strong>.")
        + "</p>",  # fmt: skip
        "<ul>",
        f"<li>half-angles: {_h(', '.join(f'{a:g}' for a in t['angles']))} degrees</li>",
        f"<li>samples per shape: {_h(summary['params'].get('samples'))}, mode {_h(summary['params'].get('mode'))}</li>",  # fmt: skip
        f"<li>methods: {_h(', '.join(summary['params'].get('methods', [])))}</li>",
        f"<li>tasks: {t['tasks']:,} ({t['ok']:,} ok, {t['errors']:,} with an error)</li>",
        f"<li>pairs checked: {t['pairs']:,}</li>",
        f"<li>pairs where the methods differ, by cause: {_h(_causes_text(causes))}</li>",
        f"<li{unexplained_cls}>unexplained: {t['unexplained']:,}</li>",
        "</ul>",
    ]
    if summary["methods"]:
        p.append("<h2>Verdicts by method</h2><table><tr><th>method</th><th>closure</th><th>no closure</th><th>undecided</th></tr>")  # fmt: skip
        for m, c in summary["methods"].items():
            p.append(f'<tr><td>{_h(m)}</td><td class="n">{c["closure"]:,}</td><td class="n">{c["no_closure"]:,}</td><td class="n">{c["inconclusive"]:,}</td></tr>')  # fmt: skip
        p.append("</table>")
    p.append("<h2>Tasks</h2><table><tr><th>input</th><th>shape</th><th>angle</th><th>pairs</th><th>causes</th><th>unexplained</th><th>seconds</th></tr>")  # fmt: skip
    for r in summary["tasks"]:
        if r["status"] == "ok":
            cls = ' class="n bad"' if r["unexplained"] else ' class="n"'
            p.append(
                f'<tr><td>{_h(r["input"])}</td><td>{_h(r["shape"])}</td><td class="n">{r["half_angle_deg"]:g}</td>'
                f'<td class="n">{r["pairs"]:,}</td><td>{_h(_causes_text(r["causes"]))}</td>'
                f'<td{cls}>{r["unexplained"]:,}</td><td class="n">{r["seconds"]:.2f}</td></tr>'
            )
        else:
            p.append(
                f'<tr><td>{_h(r["input"])}</td><td class="bad">error</td><td class="n">{r["half_angle_deg"]:g}</td>'
                f'<td></td><td>{_h(r["error"])}</td><td></td><td class="n">{r["seconds"]:.2f}</td></tr>'
            )
    p.append("</table>")
    if t["slowest"]:
        p.append("<h2>Slowest shapes</h2><ul>")
        for e in t["slowest"]:
            p.append(f"<li>{_h(e['input'])}: {e['seconds']:.2f} s over {e['tasks']} tasks</li>")
        p.append("</ul>")
    p.append("</body></html>")
    return "\n".join(p) + "\n"


def write_audit_report(results_dir: str | os.PathLike[str], out_dir: str | os.PathLike[str]) -> dict[str, Any]:  # fmt: skip
    """Write ``out_dir/index.html``, ``report.md`` and ``summary.json`` for an audit, atomically.

    Parameters
    ----------
    results_dir : path
        The ``--out`` directory of ``dualgrasp audit``.
    out_dir : path
        The report directory; an existing one is replaced only once the new one is whole.

    Returns
    -------
    dict
        The summary (as written to ``summary.json``).

    Raises
    ------
    InputError
        No records in ``results_dir``, or ``out_dir`` cannot be written.
    """
    summary = audit_summary(results_dir)
    target = Path(out_dir)
    if target.resolve() == Path(results_dir).resolve():
        raise InputError(f"{target}: the report must not replace the results directory")
    with atomic_directory(target) as tmp:
        write_documents(tmp, summary, to_markdown(summary), to_html(summary))
    log.info("audit report written to %s", target)
    return summary
