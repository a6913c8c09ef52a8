"""The report's numbers (``summary.json``) and their two renderings (Markdown and HTML).

Every number the report shows is taken from the summary dict, already rounded to the
precision shown (:func:`num`), so report.md, index.html and summary.json agree exactly.
Names and text that come from input files are escaped in both renderings.
"""

from __future__ import annotations

import html
import json
import math
import re
from typing import Any

from dualgrasp import __version__
from dualgrasp.analysis import Analysis, AngleResult
from dualgrasp.crosscheck import CAUSES

__all__ = ["num", "summarise", "to_markdown", "to_html", "CAUSE_TEXT", "METHOD_TEXT"]

#: Plain-language explanations of each cause (SPEC.md section 7).
CAUSE_TEXT: dict[str, str] = {
    "boundary": (
        "The pair sits on the edge of force closure: its angular margin is within the "
        "boundary band, where the optimum of the programs is exactly zero and solvers "
        "return tiny values of either sign. No method can decide such pairs reproducibly, "
        "so they are reported but not counted against any method."
    ),
    "orientation": (
        "The dual-space test works with lines, and a line does not say which way a finger "
        "pushes. On a non-convex shape it accepts mixed pairs (one finger would have to "
        "pull) and cannot tell squeezing from spreading; under the squeeze mode it also "
        "accepts spread grasps. The force-closure programs, which see the forces, say no. "
        "This is a finding about the method, not a bug."
    ),
    "origin": (
        "The paper's construction maps a cone to a segment only when no line of the cone "
        "passes through the origin. When translating the object along y cannot achieve "
        "that (a point on the y-axis whose cone contains the vertical), the literal dual "
        "test cannot place the pair and gives no verdict."
    ),
    "corner": (
        "A contact lies exactly on a corner of the contour, where the normal, and so the "
        "friction cone, is undefined."
    ),
    "degenerate": (
        "The grasp matrix has rank below three: the contacts coincide, or the contact is "
        "frictionless (half-angle zero), and two frictionless fingers can never hold a "
        "planar object in force closure. No verdict is given."
    ),
    "inconclusive": (
        "A solver did not report Solved (for example it hit its iteration limit or met a "
        "numerical problem). Only Solved counts as a verdict, so the pair stays open."
    ),
    "unexplained": (
        "None of the known causes applies: one of the methods is wrong on this pair. This "
        "count must be zero; any such pair is a bug to report."
    ),
}

METHOD_TEXT: dict[str, str] = {
    "dual": "the paper's dual-space test, literal (placement, translation, Fact 1)",
    "dual_projective": "the same test in homogeneous coordinates, without translation",
    "closed_form": "two-sided Nguyen test (squeeze and spread), closed form",
    "lp": "LP force-closure margin, Clarabel directly",
    "socp": "SOCP force-closure margin, Clarabel directly",
    "edge_lp": "edge-wrench LP with rank test, Clarabel directly",
    "lp_cvxpy": "LP force-closure margin, through cvxpy",
    "socp_cvxpy": "SOCP force-closure margin, through cvxpy",
    "edge_lp_cvxpy": "edge-wrench LP, through cvxpy",
}


def num(x: Any, digits: int = 6) -> Any:
    """Round a number to ``digits`` significant digits (ints and None pass through).

    Examples
    --------
    >>> num(0.13537612345), num(19.32991569), num(3), num(float("nan"))
    (0.135376, 19.3299, 3, None)
    """
    if x is None or isinstance(x, bool):
        return x
    if isinstance(x, int):
        return x
    x = float(x)
    if not math.isfinite(x):
        return None
    if x == 0.0:
        return 0.0
    return float(f"{x:.{digits}g}")


def _sections(pairs: Any) -> list[list[Any]]:
    return [[num(a), num(b)] for a, b in pairs]


def _angle_summary(
    analysis: Analysis, res: AngleResult, paper: dict[str, Any] | None
) -> dict[str, Any]:
    curve, check = res.curve, res.check
    out: dict[str, Any] = {
        "half_angle_deg": num(res.half_angle_deg),
        "mu": num(math.tan(math.radians(res.half_angle_deg))),
        "optimal": {"s": num(curve.optimal_s), "gsi": num(curve.optimal_gsi)},
        "graspable_sections": _sections(curve.graspable_sections),
        "degenerate_sections": curve.degenerate_sections(),
        "gsi_sections": _sections(curve.gsi_sections),
        "discontinuities": [
            {"s": num(d.s), "before": num(d.before), "after": num(d.after)}
            for d in curve.discontinuities
        ],
        "check": {
            "pairs": check.pairs,
            "mode": check.mode,
            "band_rad": num(check.band),
            "methods": check.method_counts(),
            "causes": check.causes(),
            "unexplained": check.unexplained,
            "disagreement_table": check.disagreement_table(),
            "paper_rule_insufficient": check.paper_rule_insufficient,
            "seconds": {k: num(v, 3) for k, v in check.seconds().items()},
        },
        "correlations": {
            "pairs": res.correlations["pairs"],
            "epsilon": num(res.correlations["epsilon"], 4),
            "margin": num(res.correlations["margin"], 4),
        },
        "curve": {
            "s": [num(x, 8) for x in curve.s.tolist()],
            "gsi": [num(x, 8) for x in curve.gsi.tolist()],
        },
        "audited": {name: _audit_summary(check, name) for name in check.external},
    }
    if paper is not None:
        ref = paper["angles"].get(float(res.half_angle_deg))
        if ref is not None:
            ours_gsi = out["optimal"]["gsi"]
            out["paper"] = {
                "ogp": ref["ogp"],
                "gsi": ref["gsi"],
                "sections": ref["sections"],
                "jumps": ref["jumps"],
                "gsi_relative_difference": num((ours_gsi - ref["gsi"]) / ref["gsi"], 3)
                if ours_gsi
                else None,
            }
    return out


def _audit_summary(check: Any, name: str) -> dict[str, Any]:
    d = check.diagnosis[name]
    counts = check.methods[name].counts()
    return {
        "pattern": d.pattern,
        "variant": d.variant,
        "explained": num(d.explained, 4),
        "coverage": num(d.coverage, 4),
        "disagreements": d.disagreements,
        "extra": d.extra,
        "missing": d.missing,
        "errors": d.errors,
        "first_error": d.first_error,
        "verdicts": counts,
        "description": d.describe(examples=3),
        "examples": [
            {
                k: (num(v) if isinstance(v, float) else v)
                for k, v in e.items()
                if k in ("source", "i", "j", "s1", "s2", "margin_rad", "explained")
            }
            for e in d.examples[:6]
        ],
    }


def summarise(
    analyses: list[Analysis],
    figures: dict[str, dict[str, Any]],
    *,
    paper: dict[str, Any] | None = None,
    paper_shape: str | None = None,
    residual_note: str | None = None,
) -> dict[str, Any]:
    """The summary dict: every number the report shows, rounded as shown.

    Parameters
    ----------
    analyses : list of Analysis
    figures : dict
        Per shape index (as str): the figure files, ``{"workspace": {angle: {"svg", "png"}}, ...}``.
    paper, paper_shape, residual_note
        The paper's published values, the name of the shape they belong to, and the note
        on the residual, shown beside ours for that shape.
    """
    shapes = []
    for k, a in enumerate(analyses):
        use_paper = paper if (paper is not None and a.shape.name == paper_shape) else None
        info = a.shape.info()
        entry: dict[str, Any] = {
            "name": a.shape.name,
            "kind": a.shape.kind,
            "perimeter": num(a.shape.perimeter),
            "area": num(a.shape.area),
            "convex": a.shape.convex,
            "corners": [num(c) for c in info["corners"]],
            "source": info["source"],
            "notes": info["notes"],
            "base": {
                "s": num(a.base),
                "point": [num(x) for x in a.angles[0].curve.base_point],
                "normal": [num(x) for x in a.angles[0].curve.base_normal],
            },
            "samples": a.samples,
            "mode": a.mode,
            "base_height": num(a.base_height),
            "angles": [_angle_summary(a, r, use_paper) for r in a.angles],
            "figures": figures.get(str(k), {}),
        }
        if use_paper is not None:
            entry["paper"] = {"perimeter": use_paper["perimeter"], "note": residual_note}
        shapes.append(entry)
    causes_present = sorted(
        {c for s in shapes for ang in s["angles"] for c, v in ang["check"]["causes"].items() if v},
        key=CAUSES.index,
    )
    return {
        "generator": f"dualgrasp {__version__}",
        "shapes": shapes,
        "causes_present": causes_present,
        "cause_text": {c: CAUSE_TEXT[c] for c in causes_present},
        "unexplained": sum(ang["check"]["unexplained"] for s in shapes for ang in s["angles"]),
    }


# --------------------------------------------------------------------------------------
# Rendering
# --------------------------------------------------------------------------------------

_MD_SPECIAL = re.compile(r"([\\`*_{}\[\]()#+!|<>~])")


def md_escape(text: Any) -> str:
    """Escape Markdown (and raw HTML) in text from input files.

    Examples
    --------
    >>> md_escape("<script>alert(1)</script>")
    '\\\\<script\\\\>alert\\\\(1\\\\)\\\\</script\\\\>'
    """
    return _MD_SPECIAL.sub(r"\\\1", str(text))


def _fmt(x: Any) -> str:
    """A summary number as shown: exactly its JSON text (None shows as a dash)."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    return json.dumps(x)


def _sections_text(secs: list[list[Any]]) -> str:
    return ", ".join(f"[{_fmt(a)}, {_fmt(b)}]" for a, b in secs) or "none"


def _rows_overview(s: dict[str, Any]) -> list[list[str]]:
    rows = []
    for ang in s["angles"]:
        chk = ang["check"]
        causes = ", ".join(f"{c} {_fmt(v)}" for c, v in chk["causes"].items() if v) or "none"
        row = [
            _fmt(ang["half_angle_deg"]),
            _fmt(ang["optimal"]["s"]),
            _fmt(ang["optimal"]["gsi"]),
        ]
        if "paper" in ang:
            row += [
                _fmt(ang["paper"]["ogp"]),
                _fmt(ang["paper"]["gsi"]),
                _fmt(ang["paper"]["gsi_relative_difference"]),
            ]
        row += [
            _sections_text(ang["graspable_sections"]),
            _fmt(chk["pairs"]),
            causes,
            _fmt(chk["unexplained"]),
        ]
        rows.append(row)
    return rows


def _overview_header(s: dict[str, Any]) -> list[str]:
    head = ["half-angle [deg]", "OGP s", "OGP GSI"]
    if any("paper" in a for a in s["angles"]):
        head += ["paper OGP s", "paper GSI", "GSI relative difference"]
    return head + ["graspable sections", "pairs checked", "disagreements by cause", "unexplained"]


def _methods_rows(ang: dict[str, Any]) -> list[list[str]]:
    chk = ang["check"]
    return [
        [
            name,
            _fmt(c["closure"]),
            _fmt(c["no_closure"]),
            _fmt(c["inconclusive"]),
            _fmt(chk["seconds"][name]),
        ]
        for name, c in chk["methods"].items()
    ]


def _table_rows(ang: dict[str, Any]) -> list[list[str]]:
    rows = []
    for pair, counts in ang["check"]["disagreement_table"].items():
        if not counts["pairs"]:
            continue
        a, b = pair.split("|")
        detail = ", ".join(f"{k} {_fmt(v)}" for k, v in counts.items() if k != "pairs")
        rows.append([a, b, _fmt(counts["pairs"]), detail])
    return rows


def _md_table(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def to_markdown(summary: dict[str, Any]) -> str:
    """report.md: the same content as index.html, with PNG figures."""
    out = ["# dualgrasp report", "", "Generated by dualgrasp (the version is in summary.json).", ""]
    for s in summary["shapes"]:
        name = md_escape(s["name"])
        out += [f"## Shape: {name}", ""]
        out.append(
            f"Kind {md_escape(s['kind'])}, perimeter {_fmt(s['perimeter'])}, area {_fmt(s['area'])}, "
            f"{'convex' if s['convex'] else 'non-convex'}; base point R at s = {_fmt(s['base']['s'])}; "
            f"N = {_fmt(s['samples'])} sampled contacts; mode {md_escape(s['mode'])}."
        )
        for note in s["notes"]:
            out.append(f"Note: {md_escape(note)}")
        if "paper" in s and s["paper"].get("note"):
            out += [
                "",
                f"Paper: perimeter {_fmt(s['paper']['perimeter'])}. {md_escape(s['paper']['note'])}",
            ]
        out += ["", "### Summary", "", _md_table(_overview_header(s), _rows_overview(s)), ""]
        figs = s["figures"]
        if "gsi_curves" in figs:
            out += [f"![GSI curves of {name}](figures/{figs['gsi_curves']['png']})", ""]
        if "sections" in figs:
            out += [f"![Graspable sections of {name}](figures/{figs['sections']['png']})", ""]
        for ang in s["angles"]:
            deg = _fmt(ang["half_angle_deg"])
            key = str(ang["half_angle_deg"])
            out += [f"### Half-angle {deg} degrees", ""]
            out.append(
                f"OGP at s = {_fmt(ang['optimal']['s'])} with GSI {_fmt(ang['optimal']['gsi'])}; graspable "
                f"sections {_sections_text(ang['graspable_sections'])}; GSI > 0 on "
                f"{_sections_text(ang['gsi_sections'])}."
            )
            if ang["discontinuities"]:
                jumps = "; ".join(
                    f"at {_fmt(d['s'])} from {_fmt(d['before'])} to {_fmt(d['after'])}"
                    for d in ang["discontinuities"]
                )
                out.append(f"The GSI jumps {jumps}.")
            corr = ang["correlations"]
            out.append(
                f"Spearman rank correlation of the GSI over {_fmt(corr['pairs'])} force-closure pairs: "
                f"with epsilon {_fmt(corr['epsilon'])}, with the angular margin {_fmt(corr['margin'])}."
            )
            if ang["check"]["paper_rule_insufficient"]:
                out.append(
                    f"The paper's translation direction had no admissible translation for "
                    f"{_fmt(ang['check']['paper_rule_insufficient'])} pairs; they were moved the other way."
                )
            out += [
                "",
                _md_table(
                    ["method", "closure", "no closure", "undecided", "seconds"], _methods_rows(ang)
                ),
                "",
            ]
            rows = _table_rows(ang)
            if rows:
                out += [
                    "Disagreements per pair of methods and cause:",
                    "",
                    _md_table(["method", "other method", "pairs", "causes"], rows),
                    "",
                ]
            else:
                out += ["All methods agree on every pair.", ""]
            for fig_key, title in (
                ("workspace", "Work space"),
                ("dual_space", "Dual space"),
                ("feasibility", "Feasibility regions"),
                ("metrics", "GSI against the classical measures"),
            ):
                f = figs.get(fig_key, {}).get(key)
                if f:
                    out += [f"![{title}](figures/{f['png']})", ""]
            for name, au in ang["audited"].items():
                out += [f"#### Audited method: {md_escape(name)}", ""]
                out.append(
                    f"Diagnosis: {md_escape(au['pattern'] or 'none (no disagreement)')}; it explains "
                    f"{_fmt(au['explained'])} of {_fmt(au['disagreements'])} disagreements "
                    f"({_fmt(au['extra'])} accepted wrongly, {_fmt(au['missing'])} missed); raised on "
                    f"{_fmt(au['errors'])} pairs."
                )
                f = figs.get("audited", {}).get(key, {}).get(name)
                if f:
                    out += ["", f"![Audited method {md_escape(name)}](figures/{f['png']})"]
                out.append("")
    if summary["causes_present"]:
        out += ["## Why the methods disagree", ""]
        for c in summary["causes_present"]:
            out += [f"**{c}**: {summary['cause_text'][c]}", ""]
    out += [f"Unexplained disagreements in this report: {_fmt(summary['unexplained'])}.", ""]
    return "\n".join(out)


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
table{border-collapse:collapse;margin:0.6em 0 1.2em}th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:right}
th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}img{max-width:100%;height:auto;border:1px solid #eee;margin:0.4em 0}
.note{color:#555;font-size:0.92em}.bad{color:#b00;font-weight:bold}code{background:#f5f5f5;padding:0 0.2em}
"""

_LOAD_CHECK = """
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var k = 0; k < imgs.length; k++) { if (imgs[k].complete && imgs[k].naturalWidth > 0) ok++; }
  document.body.setAttribute('data-images-total', String(imgs.length));
  document.body.setAttribute('data-images-loaded', String(ok));
});
"""


def _h(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _html_table(head: list[str], rows: list[list[str]], cls: str = "") -> str:
    th = "".join(f"<th>{_h(x)}</th>" for x in head)
    body = "".join("<tr>" + "".join(f"<td>{_h(x)}</td>" for x in r) + "</tr>" for r in rows)
    return f'<table class="{cls}"><thead><tr>{th}</tr></thead><tbody>{body}</tbody></table>'


def _img(path: str, alt: str) -> str:
    return f'<figure><img src="figures/{_h(path)}" alt="{_h(alt)}" loading="eager"></figure>'


def to_html(summary: dict[str, Any]) -> str:
    """index.html: self-contained but for the figure files under ``figures/``."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        "<title>dualgrasp report</title>",
        f"<style>{_CSS}</style>",
        f"<script>{_LOAD_CHECK}</script>",
        "</head><body>",
        "<h1>dualgrasp report</h1>",
        f'<p class="note">Generated by {_h(summary["generator"])}.</p>',
    ]
    for s in summary["shapes"]:
        parts.append(
            f'<section class="shape"><h2>Shape: <span class="shape-name">{_h(s["name"])}</span></h2>'
        )
        parts.append(
            f"<p>Kind {_h(s['kind'])}, perimeter {_h(_fmt(s['perimeter']))}, area {_h(_fmt(s['area']))}, "
            f"{'convex' if s['convex'] else 'non-convex'}; base point R at s = {_h(_fmt(s['base']['s']))}; "
            f"N = {_h(_fmt(s['samples']))} sampled contacts; mode {_h(s['mode'])}.</p>"
        )
        for note in s["notes"]:
            parts.append(f'<p class="note">Note: {_h(note)}</p>')
        if "paper" in s and s["paper"].get("note"):
            parts.append(
                f'<p class="note">Paper: perimeter {_h(_fmt(s["paper"]["perimeter"]))}. {_h(s["paper"]["note"])}</p>'
            )
        parts.append("<h3>Summary</h3>")
        parts.append(_html_table(_overview_header(s), _rows_overview(s), cls="summary"))
        figs = s["figures"]
        if "gsi_curves" in figs:
            parts.append(_img(figs["gsi_curves"]["svg"], f"GSI curves of {s['name']}"))
        if "sections" in figs:
            parts.append(_img(figs["sections"]["svg"], f"Graspable sections of {s['name']}"))
        for ang in s["angles"]:
            deg = _fmt(ang["half_angle_deg"])
            key = str(ang["half_angle_deg"])
            parts.append(f"<h3>Half-angle {_h(deg)} degrees</h3>")
            parts.append(
                f"<p>OGP at s = {_h(_fmt(ang['optimal']['s']))} with GSI {_h(_fmt(ang['optimal']['gsi']))}; graspable "
                f"sections {_h(_sections_text(ang['graspable_sections']))}; GSI &gt; 0 on {_h(_sections_text(ang['gsi_sections']))}.</p>"
            )
            if ang["discontinuities"]:
                jumps = "; ".join(
                    f"at {_fmt(d['s'])} from {_fmt(d['before'])} to {_fmt(d['after'])}"
                    for d in ang["discontinuities"]
                )
                parts.append(f"<p>The GSI jumps {_h(jumps)}.</p>")
            corr = ang["correlations"]
            parts.append(
                f"<p>Spearman rank correlation of the GSI over {_h(_fmt(corr['pairs']))} force-closure pairs: "
                f"with epsilon {_h(_fmt(corr['epsilon']))}, with the angular margin {_h(_fmt(corr['margin']))}.</p>"
            )
            if ang["check"]["paper_rule_insufficient"]:
                parts.append(
                    f'<p class="note">The paper\'s translation direction had no admissible translation for '
                    f"{_h(_fmt(ang['check']['paper_rule_insufficient']))} pairs; they were moved the other way.</p>"
                )
            parts.append(
                _html_table(
                    ["method", "closure", "no closure", "undecided", "seconds"], _methods_rows(ang)
                )
            )
            rows = _table_rows(ang)
            if rows:
                parts.append("<p>Disagreements per pair of methods and cause:</p>")
                parts.append(
                    _html_table(
                        ["method", "other method", "pairs", "causes"], rows, cls="disagreements"
                    )
                )
            else:
                parts.append("<p>All methods agree on every pair.</p>")
            if ang["check"]["unexplained"]:
                parts.append(
                    f'<p class="bad">{_h(_fmt(ang["check"]["unexplained"]))} unexplained disagreements: a bug.</p>'
                )
            for fig_key, title in (
                ("workspace", "Work space"),
                ("dual_space", "Dual space"),
                ("feasibility", "Feasibility regions"),
                ("metrics", "GSI against the classical measures"),
            ):
                f = figs.get(fig_key, {}).get(key)
                if f:
                    parts.append(_img(f["svg"], f"{title}, half-angle {deg}"))
            for name, au in ang["audited"].items():
                parts.append(
                    f'<h4>Audited method: <span class="method-name">{_h(name)}</span></h4>'
                )
                parts.append(
                    f"<p>Diagnosis: <strong>{_h(au['pattern'] or 'none (no disagreement)')}</strong>; "
                    f"it explains {_h(_fmt(au['explained']))} of {_h(_fmt(au['disagreements']))} "
                    f"disagreements ({_h(_fmt(au['extra']))} accepted wrongly, "
                    f"{_h(_fmt(au['missing']))} missed); raised on {_h(_fmt(au['errors']))} pairs.</p>"
                )
                parts.append(
                    "<ul>" + "".join(f"<li>{_h(line)}</li>" for line in au["description"]) + "</ul>"
                )
                f = figs.get("audited", {}).get(key, {}).get(name)
                if f:
                    parts.append(_img(f["svg"], f"Audited method {name}, half-angle {deg}"))
        parts.append("</section>")
    if summary["causes_present"]:
        parts.append("<h2>Why the methods disagree</h2>")
        for c in summary["causes_present"]:
            parts.append(f"<p><strong>{_h(c)}</strong>: {_h(summary['cause_text'][c])}</p>")
    parts.append(
        f"<p>Unexplained disagreements in this report: {_h(_fmt(summary['unexplained']))}.</p>"
    )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
