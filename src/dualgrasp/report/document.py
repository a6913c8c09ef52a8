"""The report's numbers (``summary.json``) and their two renderings (Markdown and HTML).

Every number the report shows is taken from the summary dict, already rounded to the
precision shown (:func:`num`), so report.md, index.html and summary.json agree exactly.
Names and text that come from input files are escaped in both renderings
(:mod:`dualgrasp.report.escape`).
"""

from __future__ import annotations

import json
import math
from typing import Any

from dualgrasp import __version__
from dualgrasp.compare.analysis import Analysis, AngleResult
from dualgrasp.compare.crosscheck import CAUSES
from dualgrasp.methods.registry import BUILTIN
from dualgrasp.report.escape import html_escape as _h
from dualgrasp.report.escape import md_escape

__all__ = ["num", "summarise", "to_markdown", "to_html", "CAUSE_TEXT", "METHOD_TEXT"]

#: Plain-language explanations of each cause (docs/method.md section 7).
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

#: One line per built-in method: the registry's descriptions.
METHOD_TEXT: dict[str, str] = {m.name: m.description for m in BUILTIN}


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


# --------------------------------------------------------------------------------------
# The document as blocks, rendered twice
# --------------------------------------------------------------------------------------
# A block is ("h", level, runs) | ("p", runs, cls) | ("table", head, rows, cls) |
# ("fig", files, alt) | ("ul", items, html_only). A run is plain text or (style, text) with
# style "strong", "shape-name" or "method-name". Renderers escape every piece of text.

Run = str | tuple[str, str]


def _blocks(summary: dict[str, Any]) -> list[tuple[Any, ...]]:
    out: list[tuple[Any, ...]] = [
        ("h", 1, ["dualgrasp report"]),
        ("p", ["Generated by dualgrasp (the version is in summary.json)."], "note"),
    ]
    for s in summary["shapes"]:
        out.append(("h", 2, ["Shape: ", ("shape-name", s["name"])]))
        out.append((
            "p",
            [
                f"Kind {s['kind']}, perimeter {_fmt(s['perimeter'])}, area {_fmt(s['area'])}, "
                f"{'convex' if s['convex'] else 'non-convex'}; base point R at s = "
                f"{_fmt(s['base']['s'])}; N = {_fmt(s['samples'])} sampled contacts; mode {s['mode']}."
            ],
            "",
        ))  # fmt: skip
        out += [("p", [f"Note: {note}"], "note") for note in s["notes"]]
        if "paper" in s and s["paper"].get("note"):
            text = f"Paper: perimeter {_fmt(s['paper']['perimeter'])}. {s['paper']['note']}"
            out.append(("p", [text], "note"))
        out.append(("h", 3, ["Summary"]))
        out.append(("table", _overview_header(s), _rows_overview(s), "summary"))
        figs = s["figures"]
        if "gsi_curves" in figs:
            out.append(("fig", figs["gsi_curves"], f"GSI curves of {s['name']}"))
        if "sections" in figs:
            out.append(("fig", figs["sections"], f"Graspable sections of {s['name']}"))
        for ang in s["angles"]:
            out += _angle_blocks(ang, figs)
    if summary["causes_present"]:
        out.append(("h", 2, ["Why the methods disagree"]))
        for c in summary["causes_present"]:
            out.append(("p", [("strong", c), f": {summary['cause_text'][c]}"], ""))
    out.append(("p", [f"Unexplained disagreements in this report: {_fmt(summary['unexplained'])}."], ""))  # fmt: skip
    return out


def _angle_blocks(ang: dict[str, Any], figs: dict[str, Any]) -> list[tuple[Any, ...]]:
    deg = _fmt(ang["half_angle_deg"])
    key = str(ang["half_angle_deg"])
    chk = ang["check"]
    out: list[tuple[Any, ...]] = [("h", 3, [f"Half-angle {deg} degrees"])]
    out.append((
        "p",
        [
            f"OGP at s = {_fmt(ang['optimal']['s'])} with GSI {_fmt(ang['optimal']['gsi'])}; "
            f"graspable sections {_sections_text(ang['graspable_sections'])}; GSI > 0 on "
            f"{_sections_text(ang['gsi_sections'])}."
        ],
        "",
    ))  # fmt: skip
    if ang["discontinuities"]:
        jumps = "; ".join(
            f"at {_fmt(d['s'])} from {_fmt(d['before'])} to {_fmt(d['after'])}"
            for d in ang["discontinuities"]
        )
        out.append(("p", [f"The GSI jumps {jumps}."], ""))
    corr = ang["correlations"]
    out.append((
        "p",
        [
            f"Spearman rank correlation of the GSI over {_fmt(corr['pairs'])} force-closure "
            f"pairs: with epsilon {_fmt(corr['epsilon'])}, with the angular margin "
            f"{_fmt(corr['margin'])}."
        ],
        "",
    ))  # fmt: skip
    if chk["paper_rule_insufficient"]:
        out.append((
            "p",
            [
                "The paper's translation direction had no admissible translation for "
                f"{_fmt(chk['paper_rule_insufficient'])} pairs; they were moved the other way."
            ],
            "note",
        ))  # fmt: skip
    head = ["method", "closure", "no closure", "undecided", "seconds"]
    out.append(("table", head, _methods_rows(ang), "methods"))
    rows = _table_rows(ang)
    if rows:
        out.append(("p", ["Disagreements per pair of methods and cause:"], ""))
        out.append(("table", ["method", "other method", "pairs", "causes"], rows, "disagreements"))
    else:
        out.append(("p", ["All methods agree on every pair."], ""))
    if chk["unexplained"]:
        out.append(("p", [f"{_fmt(chk['unexplained'])} unexplained disagreements: a bug."], "bad"))
    for fig_key, title in (
        ("workspace", "Work space"),
        ("dual_space", "Dual space"),
        ("feasibility", "Feasibility regions"),
        ("metrics", "GSI against the classical measures"),
    ):
        f = figs.get(fig_key, {}).get(key)
        if f:
            out.append(("fig", f, f"{title}, half-angle {deg}"))
    for name, au in ang["audited"].items():
        out.append(("h", 4, ["Audited method: ", ("method-name", name)]))
        out.append((
            "p",
            [
                "Diagnosis: ", ("strong", au["pattern"] or "none (no disagreement)"),
                f"; it explains {_fmt(au['explained'])} of {_fmt(au['disagreements'])} "
                f"disagreements ({_fmt(au['extra'])} accepted wrongly, {_fmt(au['missing'])} "
                f"missed); raised on {_fmt(au['errors'])} pairs.",
            ],
            "",
        ))  # fmt: skip
        # The diagnosis in words (its numbers are text in summary.json): the page only.
        out.append(("ul", au["description"], True))
        f = figs.get("audited", {}).get(key, {}).get(name)
        if f:
            out.append(("fig", f, f"Audited method {name}, half-angle {deg}"))
    return out


def _md_runs(runs: list[Run]) -> str:
    parts = []
    for r in runs:
        if isinstance(r, str):
            parts.append(md_escape(r))
        elif r[0] == "strong":
            parts.append(f"**{md_escape(r[1])}**")
        else:
            parts.append(md_escape(r[1]))
    return "".join(parts)


def to_markdown(summary: dict[str, Any]) -> str:
    """report.md: the same content as index.html, with PNG figures."""
    lines: list[str] = []
    for block in _blocks(summary):
        kind = block[0]
        if kind == "h":
            lines += ["#" * block[1] + " " + _md_runs(block[2]), ""]
        elif kind == "p":
            lines += [_md_runs(block[1]), ""]
        elif kind == "table":
            head, rows = block[1], block[2]
            lines.append("| " + " | ".join(md_escape(x) for x in head) + " |")
            lines.append("|" + "---|" * len(head))
            lines += ["| " + " | ".join(md_escape(x) for x in r) + " |" for r in rows]
            lines.append("")
        elif kind == "fig":
            lines += [f"![{md_escape(block[2])}](figures/{block[1]['png']})", ""]
        elif kind == "ul" and not block[2]:
            lines += [f"- {md_escape(x)}" for x in block[1]] + [""]
    return "\n".join(lines)


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
table{border-collapse:collapse;margin:0.6em 0 1.2em}th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:right}
th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}img{max-width:100%;height:auto;border:1px solid #eee;margin:0.4em 0}
.note{color:#555;font-size:0.92em}.bad{color:#b00;font-weight:bold}code{background:#f5f5f5;padding:0 0.2em}
"""

# Lets a test (or a reader's console) see that every figure loaded.
_LOAD_CHECK = """
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var k = 0; k < imgs.length; k++) { if (imgs[k].complete && imgs[k].naturalWidth > 0) ok++; }
  document.body.setAttribute('data-images-total', String(imgs.length));
  document.body.setAttribute('data-images-loaded', String(ok));
});
"""


def _html_runs(runs: list[Run]) -> str:
    parts = []
    for r in runs:
        if isinstance(r, str):
            parts.append(_h(r))
        elif r[0] == "strong":
            parts.append(f"<strong>{_h(r[1])}</strong>")
        else:
            parts.append(f'<span class="{_h(r[0])}">{_h(r[1])}</span>')
    return "".join(parts)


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
    ]
    for block in _blocks(summary):
        kind = block[0]
        if kind == "h":
            parts.append(f"<h{block[1]}>{_html_runs(block[2])}</h{block[1]}>")
        elif kind == "p":
            cls = f' class="{_h(block[2])}"' if block[2] else ""
            parts.append(f"<p{cls}>{_html_runs(block[1])}</p>")
        elif kind == "table":
            th = "".join(f"<th>{_h(x)}</th>" for x in block[1])
            body = "".join(
                "<tr>" + "".join(f"<td>{_h(x)}</td>" for x in r) + "</tr>" for r in block[2]
            )
            parts.append(f'<table class="{_h(block[3])}"><thead><tr>{th}</tr></thead><tbody>{body}</tbody></table>')  # fmt: skip
        elif kind == "fig":
            src, alt = block[1]["svg"], block[2]
            parts.append(f'<figure><img src="figures/{_h(src)}" alt="{_h(alt)}" loading="eager"></figure>')  # fmt: skip
        elif kind == "ul":
            parts.append("<ul>" + "".join(f"<li>{_h(x)}</li>" for x in block[1]) + "</ul>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
