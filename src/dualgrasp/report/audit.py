"""The report of an audit: ``index.html``, ``report.md`` and ``summary.json`` from RESULTS.

:func:`write_audit_report` reads the task records of a results directory (the tasks listed
in ``index.json`` when the audit finished, else every record found), computes nothing but
totals, and writes the report directory atomically: it is built under a temporary name
beside ``out_dir`` and renamed into place, so a reader sees the old report or the new one.
Every name that comes from an input file (shape names, paths, error messages) is escaped in
the HTML and in the Markdown (:mod:`dualgrasp._escape`).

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
(1, ['.dualgrasp-output', 'figures', 'index.html', 'report.md', 'summary.json'])
"""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Any

from dualgrasp import __version__
from dualgrasp.audit.run import ResultsStore, summarise_records
from dualgrasp.errors import InputError
from dualgrasp.report import audit_figures as af
from dualgrasp.report import document as doc
from dualgrasp.report.audit_figures import worst_tasks
from dualgrasp.report.document import glossary, render_html, render_markdown
from dualgrasp.report.provenance import input_record, provenance, results_definition
from dualgrasp.report.writer import atomic_directory, rounded, write_documents

__all__ = ["write_audit_report", "audit_summary", "to_markdown", "to_html"]

log = logging.getLogger(__name__)


def _read_records(store: ResultsStore) -> tuple[list[dict[str, Any]], dict[str, Any] | None, int]:  # fmt: skip
    """The records of the audit (those ``index.json`` lists, else all found), sorted by input
    and angle; the index; how many listed records are missing."""
    store.require()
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


def _inputs(store: ResultsStore, records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The report's inputs: the results directory (the digest of the records it was made
    from) and every audited input with the digest the audit recorded for it."""

    out = [
        input_record(str(store.root), kind="audit results", definition=results_definition(records))
    ]
    seen: set[tuple[str, str]] = set()
    for r in records:
        inp = r["input"]
        if (inp["spec"], inp["sha256"]) not in seen:
            seen.add((inp["spec"], inp["sha256"]))
            kind = "built-in shape" if inp.get("kind") == "builtin" else f"{inp.get('kind', 'file')} (as audited)"  # fmt: skip
            out.append(input_record(inp["spec"], kind=kind, sha256=inp["sha256"] or None, definition=inp))  # fmt: skip
    return out


def audit_summary(
    results_dir: str | os.PathLike[str], *, command: str | None = None, reproducible: bool = True,
    timings: bool = False,
) -> dict[str, Any]:  # fmt: skip
    """Every number the audit report shows, from the records of ``results_dir``.

    ``command`` and ``reproducible`` are recorded in the provenance
    (:func:`dualgrasp.report.provenance.provenance`). ``timings`` keeps the tasks' wall
    seconds and when the audit finished (which differ from run to run of the same audit);
    without it two identical audits give the same report, byte for byte.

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

    rows = [_task_row(r) for r in records]
    by_key = {r["key"]: r for r in records}
    worst = []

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
            backend=params.get("solver", "direct"),
            band=params.get("band"),
            samples=params.get("samples"),
            mode=params.get("mode"),
            extra={
                "results": str(store.root),
                "finished": index.get("finished") if index and timings else None,
            },
            inputs=_inputs(store, records),
            command=command,
            reproducible=reproducible,
        ),
        "glossary": _glossary(names),
        "worst": worst,
        "timings": None
        if not timings
        else {
            "unit": "s",
            "tasks": [
                {
                    "input": t["input"],
                    "half_angle_deg": t["half_angle_deg"],
                    "seconds": t["seconds"],
                }
                for t in rows
            ],
            "slowest": totals.get("slowest", []),
        },
        "results": str(store.root),
        "finished": index.get("finished") if index and timings else None,
        "complete": index is not None and missing == 0,
        "params": params,
        "totals": {k: v for k, v in totals.items() if k != "error_list"},
        "methods": _method_totals(records),
        "errors": totals["error_list"],
        "tasks": rows,
    }


def _glossary(names: list[str]) -> dict[str, Any]:

    return glossary(names, set())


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
        "Where the methods differ, a pair gets one cause. Unexplained disagreements must be 0.",
        "Arc lengths s1, s2 are measured along the contour from the shape's own s = 0, in its "
        "length units; half-angles are in degrees.",
        "The figures come first; then the totals, the verdicts by method and one row per "
        "task. Wall times are in the Timings section only.",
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


def _method_runs(names: list[str]) -> list[Any]:
    runs: list[Any] = []
    for m in names:
        runs += [", " if runs else "", ("method-name", m)]
    return runs or ["-"]


def _cause_runs(causes: dict[str, int]) -> list[Any]:
    runs: list[Any] = []
    for k, v in causes.items():
        runs += [", " if runs else "", ("cause-name", k), f" {v:,}"]
    return runs or ["none"]


def _figure_blocks(summary: dict[str, Any], *, draw: bool, figures: Path | None = None) -> list[tuple[Any, ...]]:  # fmt: skip
    """The figures: written to ``figures`` (SVG and PNG, which index.html and report.md
    both show, as every report's) when given, else drawn inline (``data:`` URIs: one
    self-contained page) when ``draw``, else named with their captions only."""
    out: list[tuple[Any, ...]] = [("h", 2, ["Figures"])]
    if not any(t["status"] == "ok" and t["pairs"] for t in summary["tasks"]):
        return out + [("p", ["No task finished: nothing to draw."], "")]

    def fig(make: Any, alt: str, key: str) -> tuple[Any, ...] | None:
        if not draw:
            return ("fig", {}, alt, AUDIT_CAPTIONS[key])
        f = make(summary)
        if f is None:
            return None
        if figures is None:
            files = {"uri": af.inline_png(f)}
        else:
            from dualgrasp.report.figures import save  # matplotlib: only when drawing

            files = save(f, figures, key)
        return ("fig", files, alt, AUDIT_CAPTIONS[key])

    for make, alt, key in (
        (af.agreement_by_shape, "agreement by shape and angle", "agreement"),
        (af.causes_by_angle, "disagreements by cause", "causes"),
        (af.worst_maps, "difference maps of the worst tasks", "worst"),
    ):
        if key == "worst" and not summary.get("worst"):
            continue
        block = fig(make, alt, key)
        if block is not None:
            out.append(block)
    return out


def _blocks(summary: dict[str, Any], *, draw: bool, figures: Path | None = None) -> list[tuple[Any, ...]]:  # fmt: skip
    """The report's blocks, through the contract every report keeps
    (:func:`dualgrasp.report.document.document`)."""

    t = summary["totals"]
    causes = {k: v for k, v in t["causes"].items() if v}
    methods = list(summary["params"].get("methods", []))
    complete = (
        "The audit is complete: every task its index lists has a record."
        if summary["complete"]
        else "The audit is NOT complete: it has no index, or records it lists are missing."
    )

    def findings(s: dict[str, Any]) -> list[Any]:
        items = [[x] for x in _findings(s)] + [[complete]]
        return doc.findings_section(items, after=[("p", [f"Unexplained disagreements in this audit: {t['unexplained']:,}."], "bad" if t["unexplained"] else "")])  # fmt: skip

    def body(s: dict[str, Any]) -> list[Any]:
        out: list[Any] = _figure_blocks(s, draw=draw, figures=figures)
        out += [
            ("h", 2, ["Totals"]),
            ("ul", [
                [f"half-angles: {', '.join(f'{a:g}' for a in t['angles'])} degrees"],
                [f"samples per shape: {s['params'].get('samples')}, mode {s['params'].get('mode')}"],
                ["methods: ", *_method_runs(methods)],
                [f"tasks: {t['tasks']:,} ({t['ok']:,} ok, {t['errors']:,} with an error)"],
                [f"pairs checked: {t['pairs']:,}"],
                ["pairs where the methods differ, by cause: ", *_cause_runs(causes)],
                [("strong", f"unexplained: {t['unexplained']:,}")],
            ], False),
        ]  # fmt: skip
        if s["methods"]:
            rows = [[[("method-name", m)], f"{c['closure']:,}", f"{c['no_closure']:,}", f"{c['inconclusive']:,}"] for m, c in s["methods"].items()]  # fmt: skip
            out += [("h", 2, ["Verdicts by method"]),
                    ("table", ["method", "closure", "no closure", "undecided"], rows, "methods",
                     "Verdicts summed over every task: closure (force closure, or graspable for "
                     "the dual methods), no closure, undecided (no verdict).")]  # fmt: skip
        rows = []
        for r in s["tasks"]:
            if r["status"] == "ok":
                rows.append([r["input"], r["shape"] or "-", f"{r['half_angle_deg']:g}", f"{r['pairs']:,}", _cause_runs(r["causes"]), f"{r['unexplained']:,}"])  # fmt: skip
            else:
                rows.append([r["input"], "error", f"{r['half_angle_deg']:g}", "-", r["error"] or "-", "-"])  # fmt: skip
        out += [("h", 2, ["Tasks"]),
                ("table", ["input", "shape", "half-angle [deg]", "pairs", "causes", "unexplained"], rows, "tasks",
                 "One row per shape and half-angle: the pairs checked, the disagreeing pairs by "
                 "cause, and the unexplained ones (must be 0); a task that failed shows its error.")]  # fmt: skip
        if s["errors"]:
            out += [("h", 2, ["Errors"]), ("ul", [[f"{e['input']} at {e['half_angle_deg']:g} degrees: {e['type']}: {e['message']}"] for e in s["errors"]], False)]  # fmt: skip
        return out

    def timings(s: dict[str, Any]) -> list[Any]:
        tm = s["timings"]
        if tm is None:  # not asked for (--timings)
            return []
        out: list[Any] = [("h", 2, ["Timings"]), ("p", ["Wall seconds on this machine; they vary from run to run."], "note")]  # fmt: skip
        if tm["slowest"]:
            out += [("h", 3, ["Slowest shapes"]), ("ul", [[f"{e['input']}: {e['seconds']:.2f} s over {e['tasks']} tasks"] for e in tm["slowest"]], False)]  # fmt: skip
        rows = [
            [r["input"], f"{r['half_angle_deg']:g}", f"{r['seconds']:.2f}"] for r in tm["tasks"]
        ]
        out.append(("table", ["input", "half-angle [deg]", "seconds"], rows, "timings", "Wall seconds each task took on this machine (the shape's loading, sampling and every method); they vary from run to run."))  # fmt: skip
        return out

    sections = (findings, lambda s: doc.how_to_read_section(_how_to_read()), body,
                doc.glossary_section, doc.provenance_section, timings)  # fmt: skip
    return doc.document(f"Audit of {t['shapes']:,} shapes", summary, sections)


def to_markdown(summary: dict[str, Any]) -> str:
    """The report as Markdown (every input-derived name escaped; figures: index.html)."""

    return render_markdown(_blocks(summary, draw=False))


def to_html(summary: dict[str, Any]) -> str:
    """The report as one self-contained HTML page, figures inline (every input-derived name
    escaped)."""

    return render_html(_blocks(summary, draw=True))


def write_audit_report(
    results_dir: str | os.PathLike[str], out_dir: str | os.PathLike[str], *, force: bool = False,
    command: str | None = None, reproducible: bool = True, timings: bool = False,
) -> dict[str, Any]:  # fmt: skip
    """Write ``out_dir/index.html``, ``report.md`` and ``summary.json`` for an audit, atomically.

    Parameters
    ----------
    results_dir : path
        The ``--out`` directory of ``dualgrasp audit``.
    out_dir : path
        The report directory; an existing one is replaced only once the new one is whole.
    force : bool
        Replace ``out_dir`` even if it is not exactly a previous report (``--force``).
    command, reproducible
        The command line to record, and whether to leave the date out
        (:func:`dualgrasp.report.provenance.provenance`).
    timings : bool
        Keep the tasks' wall seconds (:func:`audit_summary`).

    Returns
    -------
    dict
        The summary (as written to ``summary.json``).

    Raises
    ------
    InputError
        No records in ``results_dir``, or ``out_dir`` cannot be written.
    """
    summary = audit_summary(
        results_dir, command=command, reproducible=reproducible, timings=timings
    )
    target = Path(out_dir)
    if target.resolve() == Path(results_dir).resolve():
        raise InputError(f"{target}: the report must not replace the results directory")
    with atomic_directory(target, force=force) as tmp:
        blocks = _blocks(summary, draw=True, figures=Path(tmp) / "figures")  # drawn once, for both
        write_documents(tmp, summary, render_markdown(blocks), render_html(blocks))
    log.info("audit report written to %s", target)
    return rounded(summary)  # as summary.json holds it
