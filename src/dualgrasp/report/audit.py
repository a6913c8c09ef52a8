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
(1, ['.dualgrasp-output', 'index.html', 'report.md', 'summary.json'])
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
        # every record the manifest lists, verified; one it lists as written and that is
        # gone is an error, never a smaller total
        records, unfinished = store.expected(index)
        missing = len(unfinished)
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
    from dualgrasp.report.provenance import provenance

    rows = [_task_row(r) for r in records]
    by_key = {r["key"]: r for r in records}
    worst = []
    from dualgrasp.report.audit_figures import worst_tasks

    for t in worst_tasks({"tasks": rows}):
        rec = by_key[t["key"]]
        worst.append({
            "key": t["key"], "input": t["input"], "shape": t["shape"],
            "half_angle_deg": t["half_angle_deg"], "perimeter": rec["shape"]["perimeter"],
            "differ": sum(t["causes"].values()), "unexplained": t["unexplained"],
            "disagreements": [
                {"s1": d.get("s1"), "s2": d.get("s2"), "cause": d.get("cause")}
                for d in (rec["crosscheck"] or {}).get("disagreements", [])
            ],
        })  # fmt: skip
    names = list(params.get("methods") or [])
    return {
        "title": "dualgrasp audit",
        "version": __version__,
        "provenance": provenance(
            backend=params.get("solver", "direct"), band=params.get("band"),
            samples=params.get("samples"), mode=params.get("mode"),
            extra={"results": str(store.root), "finished": index.get("finished") if index else None},
        ),
        "glossary": _glossary(names),
        "worst": worst,
        "timings": {
            "unit": "s",
            "tasks": [{"input": t["input"], "half_angle_deg": t["half_angle_deg"], "seconds": t["seconds"]} for t in rows],
            "slowest": totals.get("slowest", []),
        },
        "results": str(store.root),
        "finished": index.get("finished") if index else None,
        "complete": index is not None and missing == 0,
        "params": params,
        "totals": {k: v for k, v in totals.items() if k != "error_list"},
        "methods": _method_totals(records),
        "errors": totals["error_list"],
        "tasks": rows,
    }


def _glossary(names: list[str]) -> dict[str, Any]:
    from dualgrasp.report.document import glossary

    return glossary(names, set())


def _causes_text(causes: dict[str, int]) -> str:
    return ", ".join(f"{k} {v:,}" for k, v in causes.items()) or "none"


#: What each audit figure shows and how to read it.
AUDIT_CAPTIONS: dict[str, str] = {
    "agreement": (
        "Where the methods disagree. One row per shape, one column per half-angle; the colour "
        "is the share of the task's pairs on which the methods do not all agree (white: "
        "full agreement), the number is how many pairs, and a red note counts unexplained "
        "ones (which must be 0)."
    ),
    "causes": (
        "Why they disagree: the disagreeing pairs of all shapes, by cause (defined in the "
        "glossary), one bar per half-angle. Boundary, corner and degenerate pairs are no "
        "method's fault; orientation is the dual test's blindness to which way a finger "
        "pushes; unexplained must be absent."
    ),
    "worst": (
        "The worst tasks (most unexplained, then most disagreeing pairs): each recorded "
        "disagreeing pair is a square at (s1, s2), the two contacts' arc lengths from the "
        "shape's s = 0, coloured by cause. A task records its first disagreements only (the "
        "audit's limit), so read these as where the disagreements lie, not how many."
    ),
}


def _how_to_read() -> list[str]:
    return [
        "Every input shape was checked at every half-angle: a task. In each task every method "
        "decided every ordered pair of N contacts sampled along the contour.",
        "Where the methods differ, a pair gets one cause; the glossary at the end defines "
        "each method and cause. Unexplained disagreements must be 0.",
        "The figures come first, each with a caption; then the totals, the verdicts by "
        "method and one row per task. Wall times are in the Timings section only.",
    ]


def _findings(summary: dict[str, Any]) -> list[str]:
    t = summary["totals"]
    differ = sum(t["causes"].values())
    out = [
        f"{t['tasks']:,} tasks ({t['ok']:,} ok, {t['errors']:,} with an error) checked "
        f"{t['pairs']:,} pairs of {t['shapes']:,} shapes; the methods differ on {differ:,} of "
        f"them, and {t['unexplained']:,} disagreements are unexplained.",
    ]
    worst = summary.get("worst") or []
    if worst:
        w = worst[0]
        out.append(f"The most disagreeing task is {w['input']} at {w['half_angle_deg']:g} degrees: "
                   f"{w['differ']:,} pairs ({w['unexplained']:,} unexplained).")  # fmt: skip
    return out


def _provenance_lines(summary: dict[str, Any]) -> list[tuple[str, str]]:
    from dualgrasp.report.document import provenance_entries

    return [(str(term[0]), str(text[0])) for _, term, text in provenance_entries(summary.get("provenance") or {})]  # fmt: skip


def to_markdown(summary: dict[str, Any]) -> str:
    """The report as Markdown (every input-derived name escaped; figures: index.html)."""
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
        "## Key findings",
        "",
        *[f"- {_md(x)}" for x in _findings(summary)],
        "",
        "## How to read this report",
        "",
        *[f"- {x}" for x in _how_to_read()],
        "",
        "The figures (agreement by shape and angle, causes, the worst tasks' maps) are in index.html.",
        "",
        "## Totals",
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
    out += ["## Tasks", "", "| input | shape | angle | pairs | causes | unexplained |", "|---|---|---:|---:|---|---:|"]  # fmt: skip
    for r in summary["tasks"]:
        if r["status"] == "ok":
            out.append(
                f"| {_md(r['input'])} | {_md(r['shape'])} | {r['half_angle_deg']:g} | {r['pairs']:,} | "
                f"{_md(_causes_text(r['causes']))} | {r['unexplained']:,} |"
            )
        else:
            out.append(f"| {_md(r['input'])} | error | {r['half_angle_deg']:g} | | {_md(r['error'])} | |")  # fmt: skip
    out.append("")
    if summary["errors"]:
        out += ["## Errors", ""]
        for e in summary["errors"]:
            out.append(f"- {_md(e['input'])} at {e['half_angle_deg']:g} degrees: {_md(e['type'])}: {_md(e['message'])}")  # fmt: skip
        out.append("")
    g = summary["glossary"]
    out += ["## Glossary", ""]
    out += [f"- **{_md(m)}**: {_md(v['description'])}" for m, v in g["methods"].items()]
    out += [f"- **{_md(c)}**: {_md(v['text'])}" for c, v in g["causes"].items()] + [""]
    out += ["## Provenance", ""] + [f"- **{_md(k)}**: {_md(v)}" for k, v in _provenance_lines(summary)] + [""]  # fmt: skip
    out += ["## Timings", ""]
    for e in summary["timings"]["slowest"]:
        out.append(f"- {_md(e['input'])}: {e['seconds']:.2f} s over {e['tasks']} tasks")
    out += [f"- {_md(r['input'])} at {r['half_angle_deg']:g} degrees: {r['seconds']:.2f} s" for r in summary["timings"]["tasks"]]  # fmt: skip
    out.append("")
    return "\n".join(out)


_CSS = (
    "body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1150px;padding:0 1em;line-height:1.4}"
    "table{border-collapse:collapse;max-width:100%}td,th{border:1px solid #ccc;padding:.2em .5em;overflow-wrap:anywhere}"
    "td.n{text-align:right}.bad{color:#a00;font-weight:bold}code{overflow-wrap:anywhere}"
    "img{max-width:100%;height:auto}figure{margin:1em 0}figcaption{font-size:.9em;color:#444;max-width:60em}"
    "caption{caption-side:bottom;text-align:left;font-size:.88em;color:#555}"
    ".method-name,.cause-name{font-family:ui-monospace,monospace}dt{font-weight:bold;margin-top:.4em}"
)


def _figure_html(uri: str, alt: str, caption: str) -> str:
    return f'<figure><img src="{uri}" alt="{_h(alt)}"><figcaption>{_h(caption)}</figcaption></figure>'


def _figures_html(summary: dict[str, Any]) -> list[str]:
    from dualgrasp.report import audit_figures as af

    p = ["<h2>Figures</h2>"]
    if not any(t["status"] == "ok" and t["pairs"] for t in summary["tasks"]):
        return p + ["<p>No task finished: nothing to draw.</p>"]
    p.append(_figure_html(af.inline_png(af.agreement_by_shape(summary)), "agreement by shape and angle", AUDIT_CAPTIONS["agreement"]))  # fmt: skip
    p.append(_figure_html(af.inline_png(af.causes_by_angle(summary)), "disagreements by cause", AUDIT_CAPTIONS["causes"]))  # fmt: skip
    worst = af.worst_maps(summary)
    if worst is not None:
        p.append(_figure_html(af.inline_png(worst), "difference maps of the worst tasks", AUDIT_CAPTIONS["worst"]))  # fmt: skip
    return p


def _causes_html(causes: dict[str, int]) -> str:
    parts = [f'<a class="cause-name" href="#cause-{_h(k)}">{_h(k)}</a> {v:,}' for k, v in causes.items()]
    return ", ".join(parts) or "none"


def to_html(summary: dict[str, Any]) -> str:
    """The report as one self-contained HTML page, figures inline (every input-derived name
    escaped)."""
    from dualgrasp.report.document import _LOAD_CHECK, glossary_section, render_html_blocks

    t = summary["totals"]
    causes = {k: v for k, v in t["causes"].items() if v}
    unexplained_cls = ' class="bad"' if t["unexplained"] else ""
    methods = summary["params"].get("methods", [])
    p = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_h(summary['title'])}</title><style>{_CSS}</style><script type='text/javascript'>{_LOAD_CHECK}</script></head><body>",
        f"<h1>Audit of {t['shapes']:,} shapes</h1>",
        f"<p>Results <code>{_h(summary['results'])}</code>; dualgrasp {_h(summary['version'])}; "
        + ("complete." if summary["complete"] else "<strong>not complete</strong>.")
        + "</p>",  # fmt: skip
        # The findings first, before how to read them (the same order as every report)
        "<h2>Key findings</h2><ul>" + "".join(f"<li>{_h(x)}</li>" for x in _findings(summary)) + "</ul>",
        "<h2>How to read this report</h2><ul>" + "".join(f"<li>{_h(x)}</li>" for x in _how_to_read()) + "</ul>",
        *_figures_html(summary),
        "<h2>Totals</h2><ul>",
        f"<li>half-angles: {_h(', '.join(f'{a:g}' for a in t['angles']))} degrees</li>",
        f"<li>samples per shape: {_h(summary['params'].get('samples'))}, mode {_h(summary['params'].get('mode'))}</li>",  # fmt: skip
        "<li>methods: " + ", ".join(f'<a class="method-name" href="#method-{_h(m)}">{_h(m)}</a>' for m in methods) + "</li>",  # fmt: skip
        f"<li>tasks: {t['tasks']:,} ({t['ok']:,} ok, {t['errors']:,} with an error)</li>",
        f"<li>pairs checked: {t['pairs']:,}</li>",
        f"<li>pairs where the methods differ, by cause: {_causes_html(causes)}</li>",
        f"<li{unexplained_cls}>unexplained: {t['unexplained']:,}</li>",
        "</ul>",
    ]
    if summary["methods"]:
        p.append("<h2>Verdicts by method</h2><table><caption>Verdicts summed over every task: closure (force closure, or graspable for the dual methods), no closure, undecided.</caption><tr><th>method</th><th>closure</th><th>no closure</th><th>undecided</th></tr>")  # fmt: skip
        for m, c in summary["methods"].items():
            p.append(f'<tr><td><a class="method-name" href="#method-{_h(m)}">{_h(m)}</a></td><td class="n">{c["closure"]:,}</td><td class="n">{c["no_closure"]:,}</td><td class="n">{c["inconclusive"]:,}</td></tr>')  # fmt: skip
        p.append("</table>")
    p.append("<h2>Tasks</h2><table><caption>One row per shape and half-angle: the pairs checked, the disagreeing pairs by cause, and the unexplained ones (must be 0).</caption><tr><th>input</th><th>shape</th><th>angle</th><th>pairs</th><th>causes</th><th>unexplained</th></tr>")  # fmt: skip
    for r in summary["tasks"]:
        if r["status"] == "ok":
            cls = ' class="n bad"' if r["unexplained"] else ' class="n"'
            p.append(
                f'<tr><td>{_h(r["input"])}</td><td>{_h(r["shape"])}</td><td class="n">{r["half_angle_deg"]:g}</td>'
                f'<td class="n">{r["pairs"]:,}</td><td>{_causes_html(r["causes"])}</td>'
                f'<td{cls}>{r["unexplained"]:,}</td></tr>'
            )
        else:
            p.append(
                f'<tr><td>{_h(r["input"])}</td><td class="bad">error</td><td class="n">{r["half_angle_deg"]:g}</td>'
                f'<td></td><td>{_h(r["error"])}</td><td></td></tr>'
            )
    p.append("</table>")
    p += render_html_blocks(glossary_section(summary))
    p.append("<h2>Provenance</h2><dl>" + "".join(f"<dt>{_h(k)}</dt><dd>{_h(v)}</dd>" for k, v in _provenance_lines(summary)) + "</dl>")  # fmt: skip
    p.append("<h2>Timings</h2><p>Wall seconds on this machine; they vary from run to run.</p>")
    tm = summary["timings"]
    if tm["slowest"]:
        p.append("<h3>Slowest shapes</h3><ul>")
        for e in tm["slowest"]:
            p.append(f"<li>{_h(e['input'])}: {e['seconds']:.2f} s over {e['tasks']} tasks</li>")
        p.append("</ul>")
    p.append("<table><caption>Wall seconds per task.</caption><tr><th>input</th><th>angle</th><th>seconds</th></tr>")  # fmt: skip
    for r in tm["tasks"]:
        p.append(f'<tr><td>{_h(r["input"])}</td><td class="n">{r["half_angle_deg"]:g}</td><td class="n">{r["seconds"]:.2f}</td></tr>')  # fmt: skip
    p.append("</table>")
    p.append("</body></html>")
    return "\n".join(p) + "\n"


def write_audit_report(results_dir: str | os.PathLike[str], out_dir: str | os.PathLike[str], *, force: bool = False) -> dict[str, Any]:  # fmt: skip
    """Write ``out_dir/index.html``, ``report.md`` and ``summary.json`` for an audit, atomically.

    Parameters
    ----------
    results_dir : path
        The ``--out`` directory of ``dualgrasp audit``.
    out_dir : path
        The report directory; an existing one is replaced only once the new one is whole.
    force : bool
        Replace ``out_dir`` even if it is not exactly a previous report (``--force``).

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
    with atomic_directory(target, force=force) as tmp:
        write_documents(tmp, summary, to_markdown(summary), to_html(summary))
    log.info("audit report written to %s", target)
    return summary
