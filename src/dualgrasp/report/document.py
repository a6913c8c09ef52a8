"""The report's numbers (``summary.json``) and their two renderings (Markdown and HTML).

Every number the report shows is taken from the summary dict, already rounded to the
precision shown (:func:`num`), so report.md, index.html and summary.json agree exactly.
Names and text that come from input files are escaped in both renderings
(:mod:`dualgrasp._escape`).
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable, Sequence
from typing import Any

from dualgrasp import __version__
from dualgrasp._escape import html_escape as _h
from dualgrasp._escape import md_escape
from dualgrasp.compare.analysis import Analysis, AngleResult, findings
from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSES
from dualgrasp.compare.classify import CAUSE_TEXT as _CAUSE_TEXT
from dualgrasp.methods.registry import BUILTIN, REGISTRY
from dualgrasp.report.writer import significant

__all__ = [
    "num",
    "summarise",
    "to_markdown",
    "to_html",
    "glossary",
    "Section",
    "DEFAULT_SECTIONS",
    "audited_section",
    "CAUSE_TEXT",
    "METHOD_TEXT",
    "document",
    "contract_problems",
    "findings_section",
    "how_to_read_section",
    "make_glossary_section",
    "glossary_section",
    "provenance_section",
    "numeric_columns",
    "render_markdown",
    "render_html",
    "FINDINGS_TITLES",
]

#: Plain-language explanations of each cause: :data:`dualgrasp.compare.classify.CAUSE_TEXT`
#: (the one source; re-exported here for callers of 0.1).
CAUSE_TEXT: dict[str, str] = dict(_CAUSE_TEXT)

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
    return significant(x, digits) if math.isfinite(x) else None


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
            "reference": check.reference_method(),
        },
        "findings": findings(res),
        "ogp_at_corner": _ogp_at_corner(curve),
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


def _ogp_at_corner(curve: Any) -> bool:
    """The OGP sits on a corner (where the contact normal is undefined): the GSI curve's
    :attr:`~dualgrasp.dual.gsi.GsiCurve.optimal_corner` where it has one."""
    return curve.optimal_corner is not None


def glossary(method_names: list[str], external: set[str]) -> dict[str, Any]:
    """The glossary: every method named (from the registry) and every cause (from
    :data:`dualgrasp.compare.classify.CAUSE_TEXT`), JSON-ready.

    Examples
    --------
    >>> g = glossary(["dual", "mine"], {"mine"})
    >>> g["methods"]["dual"]["decides"], g["methods"]["mine"]["kind"], len(g["causes"])
    ('sign_blind', 'external', 7)
    """
    methods: dict[str, Any] = {}
    for name in method_names:
        m = REGISTRY.get(name)
        if m is None or name in external:
            methods[name] = {
                "kind": "external",
                "decides": "force_closure",
                "tier": "external",
                "backend": None,
                "description": "your own function, audited: its verdicts are compared with the "
                "reference oracle and its disagreements diagnosed, not used for the causes",
            }
        else:
            methods[name] = {
                "kind": "built-in",
                "decides": m.decides,
                "tier": m.tier,
                "backend": m.backend,
                "description": m.description,
            }
    causes = {c: {"text": _CAUSE_TEXT[c], "colour": CAUSE_COLOURS[c]} for c in CAUSES}
    return {"methods": methods, "causes": causes}


def _audit_summary(check: Any, name: str) -> dict[str, Any]:
    d = check.diagnosis[name]
    counts = check.methods[name].counts()
    f = next(x for x in check.findings() if x.method == name)
    return {
        "verdict": f.verdict,
        "fails": f.fails,
        "headline": f.headline(),
        "parameter": f.parameter,
        "also": list(f.also),
        "closest": f.closest,
        "explained_percent": num(100 * f.explained, 4) if f.explained is not None else None,
        "compared": f.compared,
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


#: What the report's first section shows of each audited method (``summary["findings"]``).
_FINDING_KEYS = ("verdict", "fails", "pattern", "parameter", "also", "explained_percent", "disagreements", "compared", "errors", "closest", "headline")  # fmt: skip


def summarise(
    analyses: list[Analysis],
    figures: dict[str, dict[str, Any]],
    *,
    paper: dict[str, Any] | None = None,
    paper_shape: str | None = None,
    residual_note: str | None = None,
    provenance: dict[str, Any] | None = None,
    timings: bool = True,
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
    provenance : dict, optional
        The provenance block (:func:`dualgrasp.report.provenance.provenance`).
    timings : bool
        Record each method's wall time under the separate key ``timings`` (False: None, so
        that the same input writes the same bytes).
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
    names: list[str] = []
    external: set[str] = set()
    for a in analyses:
        for r in a.angles:
            external |= set(r.check.external)
            names += [m for m in r.check.methods if m not in names]
    out: dict[str, Any] = {
        "generator": f"dualgrasp {__version__}",
        "provenance": provenance or {},
        "shapes": shapes,
        "causes_present": causes_present,
        "cause_text": {c: CAUSE_TEXT[c] for c in causes_present},
        "glossary": glossary(names, external),
        "unexplained": sum(ang["check"]["unexplained"] for s in shapes for ang in s["angles"]),
        "timings": _timings(analyses) if timings else None,
    }
    found = [
        {"shape": s["name"], "half_angle_deg": ang["half_angle_deg"], "method": m}
        | {k: au[k] for k in _FINDING_KEYS}
        for s in shapes
        for ang in s["angles"]
        for m, au in ang["audited"].items()
    ]
    if found:  # only a report that audits methods has the key (a plain one stays as it was)
        out["findings"] = found
    return out


def _timings(analyses: list[Analysis]) -> dict[str, Any]:
    """Wall seconds per method, shape and angle: kept apart from the numbers of the report."""
    return {
        "unit": "s",
        "shapes": [
            {
                "name": a.shape.name,
                "angles": [
                    {
                        "half_angle_deg": num(r.half_angle_deg),
                        "methods": {k: num(v, 3) for k, v in r.check.seconds().items()},
                    }
                    for r in a.angles
                ],
            }
            for a in analyses
        ],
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


# A run is plain text or (style, text): style "strong", "shape-name", "method-name" (a
# method's name: the glossary defines it) or "cause-name" (likewise). A cell of a table is
# a str or a list of runs. Renderers escape every piece of text.
Run = str | tuple[str, str]
Cell = str | list[Run]
Block = tuple[Any, ...]
#: A section of the document: the summary in, its blocks out. A block is
#: ("h", level, runs) | ("p", runs, cls) | ("table", head, rows, cls, caption) |
#: ("fig", files, alt, caption) | ("ul", items, html_only) | ("dl", entries, cls) where an
#: entry is (anchor, term runs, definition runs).
Section = Callable[[dict[str, Any]], list[Block]]


def _cause_runs(causes: dict[str, Any]) -> list[Run]:
    out: list[Run] = []
    for c, v in causes.items():
        if v:
            if out:
                out.append(", ")
            out += [("cause-name", c), f" {_fmt(v)}"]
    return out or ["none"]


def _rows_overview(s: dict[str, Any]) -> list[list[Cell]]:
    rows: list[list[Cell]] = []
    for ang in s["angles"]:
        chk = ang["check"]
        row: list[Cell] = [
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
            _cause_runs(chk["causes"]),
            _fmt(chk["unexplained"]),
        ]
        rows.append(row)
    return rows


def _overview_header(s: dict[str, Any]) -> list[str]:
    head = ["half-angle [deg]", "OGP s", "OGP GSI"]
    if any("paper" in a for a in s["angles"]):
        head += ["paper OGP s", "paper GSI", "GSI relative difference"]
    return head + ["graspable sections", "pairs checked", "disagreements by cause", "unexplained"]


def _overview_caption(s: dict[str, Any]) -> str:
    text = (
        "One row per friction half-angle. OGP s: the Optimal Grasp Point, as CCW distance from "
        "R; OGP GSI: its Grasp Stability Index (eq. 5; 0 to tan of the half-angle). "
    )
    if any("paper" in a for a in s["angles"]):
        text += (
            "paper: the values printed in the paper; relative difference (ours - paper) / paper. "
        )
    return text + (
        "Graspable sections: the intervals of the contour (from R) whose points are graspable "
        "with R. Pairs checked: ordered pairs of sampled contacts. Disagreements by cause: "
        "pairs on which the methods differ, each with its one cause (see the glossary). "
        "Unexplained: disagreements no cause explains, which must be 0."
    )


def _methods_rows(ang: dict[str, Any]) -> list[list[Cell]]:
    return [
        [[("method-name", name)], _fmt(c["closure"]), _fmt(c["no_closure"]), _fmt(c["undecided"])]
        for name, c in ang["check"]["methods"].items()
    ]


def _table_rows(ang: dict[str, Any]) -> list[list[Cell]]:
    rows: list[list[Cell]] = []
    for pair, counts in ang["check"]["disagreement_table"].items():
        if not counts["pairs"]:
            continue
        a, b = pair.split("|")
        detail = _cause_runs({k: v for k, v in counts.items() if k != "pairs"})
        rows.append([[("method-name", a)], [("method-name", b)], _fmt(counts["pairs"]), detail])
    return rows


#: What each figure shows and how to read it (the caption under it).
FIGURE_CAPTIONS: dict[str, str] = {
    "gsi_curves": (
        "The Grasp Stability Index of every contour point paired with the base point R, one "
        "curve per friction half-angle, against the CCW distance from R (Fig. 8 of the paper). "
        "Shaded bands are the graspable sections in the curve's colour (paler where the GSI "
        "is degenerate, 0 throughout); dotted vertical lines are the shape's corners; a dot "
        "marks our OGP and a cross the paper's. Read a point's GSI as how far its grasp "
        "line sits inside both friction cones, in the dual plane's units."
    ),
    "sections": (
        "Where along the contour (CCW distance from R) a second finger can go, one row per "
        "half-angle: dark blue bars are graspable sections, light blue ones are graspable but "
        "with a degenerate GSI, orange bars are where the GSI is positive, the black tick is "
        "the OGP, dotted lines are corners."
    ),
    "workspace": (
        "The object as a finger sees it: the outline, a few friction cones (blue), the base "
        "point R (orange, with its cone), the OGP (green square, with its cone) and the "
        "grasp line between them. Coloured chords are example pairs on which the methods "
        "disagree, one colour per cause (o: base contact, square: other contact); when there "
        "is none the legend says so."
    ),
    "dual_space": (
        "The paper's construction. Left: R's cone maps to the segment R' (orange); each "
        "other contact's cone maps to a segment, green where it meets R' (graspable, Fact "
        "1), grey where it misses; dashed segments were translated first. Right: at the OGP, "
        "the standardised segments L1 and L2, their overlap L0 and the distances Lp1, Lp2 "
        "from the image p of the grasp line, which eqs. (5)-(7) combine into the GSI."
    ),
    "feasibility": (
        "Which pairs each method accepts. Both axes are CCW distances from R (the GSI "
        "curves' frame): s1 the base contact, s2 the other; dotted lines are corners. The "
        "first panel is the reference oracle's map (green: force closure). Every other panel "
        "is a difference map against it: grey where both say force closure, white where "
        "both say no, and a mark where they differ, its colour the cause and its shape who "
        "said yes (up triangle: the method yes, the reference no; down triangle: the method "
        "no, the reference yes; cross: one of them undecided). An all-grey-and-white panel "
        "agrees with the reference on every pair."
    ),
    "metrics": (
        "Does the GSI rank grasps like the classical measures? Each dot is a pair: its GSI "
        "across, the Ferrari-Canny epsilon (left) or the angular margin (right) up; blue "
        "dots are force closure, red ones have GSI > 0 without force closure. The title "
        "gives Spearman's rank correlation over the force-closure pairs (1: same order)."
    ),
    "audited": (
        "An audited method. Left: its verdicts against the closed form over (s1, s2), both "
        "CCW from R (green: both force closure, red: it says yes wrongly, blue: it misses "
        "one, purple: it raised). Right: example disagreeing pairs drawn on the shape, with "
        "the diagnosis in the title."
    ),
}


def _fig(files: dict[str, str], kind: str, alt: str) -> Block:
    return ("fig", files, alt, FIGURE_CAPTIONS[kind])


def how_to_read(summary: dict[str, Any]) -> list[Block]:
    """The "how to read this report" section."""
    items = [
        "Arc lengths are CCW distances along the contour from the base point R (the base "
        "contact of the GSI curves), in the shape's length units, in every table and figure; "
        "each shape's header says where R is in the shape's own s.",
        "A pair is (s1, s2): s1 the base contact, s2 the other. Every ordered pair of N "
        "contacts sampled evenly along the contour is checked, N (N - 1) pairs.",
        "Verdicts: force closure (two fingers can resist any disturbance), graspable (the "
        "dual test's yes: the grasp line lies in both friction double cones, whichever way "
        "a finger pushes), undecided (no verdict; the pair's cause says why).",
        "Several independent methods decide every pair. Where they differ, the pair gets "
        "exactly one cause. Unexplained disagreements must be 0: any is a bug.",
        "Timings are kept apart at the very end, so that the rest of the report is "
        "reproducible byte for byte.",
    ]
    return how_to_read_section(items)


def _verdict_runs(name: str, au: dict[str, Any]) -> list[Run]:
    """An audited method's verdict, from the summary's numbers (as every report shows it)."""
    runs: list[Run] = [("method-name", name), ": "]
    v = au["verdict"]
    if v == "correct":
        return runs + [("strong", "correct"), f": agrees with the reference on all {_fmt(au['compared'])} pairs compared."]  # fmt: skip
    if v == "no verdict":
        return runs + [("strong", "no verdict"), ": it decided none of the pairs it was asked about."]  # fmt: skip
    n = _fmt(au["disagreements"])
    if au["pattern"] == "unexplained":
        hint = f" (closest: {au['closest']})" if au.get("closest") else ""
        return runs + [("strong", "unexplained disagreements"), f": {n} with the reference that no known pattern explains{hint}."]  # fmt: skip
    title = au["pattern"] + (f" ({au['parameter']})" if au.get("parameter") else "")
    title += "".join(f", with {a}" for a in au.get("also") or [])
    state = "allowed finding" if v == "allowed" else "finding"
    return runs + [f"{state}: ", ("strong", title), f": explains {_fmt(au['explained_percent'])}% of its {n} disagreements with the reference."]  # fmt: skip


def _finding_runs(s: dict[str, Any], ang: dict[str, Any]) -> list[list[Run]]:
    f, chk = ang["findings"], ang["check"]
    deg = _fmt(ang["half_angle_deg"])
    out: list[list[Run]] = []
    for name, au in ang["audited"].items():  # the audited methods' verdicts first
        out.append([f"At {deg} degrees, audited method ", *_verdict_runs(name, au)])
    o = ang["optimal"]
    if o["s"] is None:
        out.append([f"At {deg} degrees no contour point has GSI > 0 with R."])
    else:
        text = f"At {deg} degrees the OGP is at s = {_fmt(o['s'])} from R with GSI {_fmt(o['gsi'])}"
        if "paper" in ang:
            text += (
                f"; the paper prints {_fmt(ang['paper']['ogp'])} and {_fmt(ang['paper']['gsi'])} "
                f"(relative difference {_fmt(ang['paper']['gsi_relative_difference'])})"
            )
        out.append([text + "."])
    if ang.get("ogp_at_corner"):
        out.append(["The OGP lies on a corner of the shape, where the contact normal (and so "
                    "the friction cone) is undefined: a finger cannot be placed there exactly."])  # fmt: skip
    ref = chk["reference"]
    out.append([
        f"Of {_fmt(f['pairs'])} ordered pairs, {_fmt(f['force_closure'])} are force closure "
        f"(closed form) and {_fmt(f['graspable'])} are graspable (dual test, Fact 1)."
    ])  # fmt: skip
    n = f["gsi_positive_not_closure"]
    out.append([
        (f"{_fmt(n)} pairs have GSI > 0 but are not force closure: the GSI, like the dual "
         "test, cannot tell which way a finger pushes, so it scores grasps one finger would "
         "have to pull.") if n else "Every pair with GSI > 0 is force closure."
    ])  # fmt: skip
    w = f["graspable_gsi_zero"]
    out.append([
        (f"{_fmt(w)} graspable pairs have GSI 0 because their standardised segment is "
         "degenerate (it runs through infinity): the GSI cannot rank them.") if w
        else "No graspable pair has a degenerate GSI."
    ])  # fmt: skip
    r = f["paper_rule_insufficient"]
    out.append([
        (f"The paper's translation rule could not place {_fmt(r)} pairs; they were "
         "translated the other way.") if r
        else "The paper's translation rule placed every pair."
    ])  # fmt: skip
    differ = sum(v for v in chk["causes"].values())
    runs: list[Run] = [f"The methods differ on {_fmt(differ)} pairs"]
    if differ:
        runs += [" (by cause: ", *_cause_runs(chk["causes"]), ")"]
    runs += [f"; {_fmt(chk['unexplained'])} unexplained; reference oracle of the maps: ",
             ("method-name", ref), "."]  # fmt: skip
    out.append(runs)
    return out


def key_findings(summary: dict[str, Any]) -> list[Block]:
    """The key findings, in sentences with their numbers (:func:`findings_section`)."""
    groups = [([("shape-name", s["name"]), ":"], [r for ang in s["angles"] for r in _finding_runs(s, ang)]) for s in summary["shapes"]]  # fmt: skip
    out = findings_section(*groups)
    total = summary["unexplained"]
    out.append(("p", [f"Unexplained disagreements in this report: {_fmt(total)}."], "bad" if total else ""))  # fmt: skip
    failing = [f for f in summary.get("findings", []) if f["fails"]]
    if summary.get("findings"):
        out.append(("p", [f"Audited methods with a finding that fails: {_fmt(len(failing))} of {_fmt(len(summary['findings']))}."], "bad" if failing else ""))  # fmt: skip
    return out


def audited_section(summary: dict[str, Any]) -> list[Block]:
    """The report's first section when it audits methods: each audited method's verdict
    (correct, the named pattern with its parameter and share explained, or unexplained), per
    shape and angle, before anything else."""
    found = summary.get("findings") or []
    if not found:
        return []
    rows: list[list[Cell]] = []
    for f in found:
        rows.append([[("shape-name", f["shape"])], _fmt(f["half_angle_deg"]), _verdict_runs(f["method"], f)])  # fmt: skip
    failing = sum(1 for f in found if f["fails"])
    head = (f"{_fmt(failing)} of {_fmt(len(found))} audited results fail: a finding (the method disagrees "
            "with the reference oracle outside the boundary band) fails a CI gate unless allowed.")  # fmt: skip
    return [
        ("h", 2, ["Verdicts of the audited methods"]),
        ("p", [head], "bad" if failing else ""),
        ("table", ["shape", "half-angle [deg]", "verdict"], rows, "verdicts",
         "One row per audited method, shape and half-angle: its verdict against the closed-form "
         "reference over the sampled pairs and the probe pairs. The pattern's explanation, its "
         "examples and its map are in the shape's section."),
    ]  # fmt: skip


def shapes_section(summary: dict[str, Any]) -> list[Block]:
    """One section per shape: its summary table, GSI figures and one subsection per angle."""
    out: list[Block] = []
    for s in summary["shapes"]:
        out.append(("h", 2, ["Shape: ", ("shape-name", s["name"])]))
        out.append((
            "p",
            [
                f"Kind {s['kind']}, perimeter {_fmt(s['perimeter'])}, area {_fmt(s['area'])}, "
                f"{'convex' if s['convex'] else 'non-convex'}; base point R at s = "
                f"{_fmt(s['base']['s'])} of the shape's own arc length (every s below is "
                f"measured from R); N = {_fmt(s['samples'])} sampled contacts; mode {s['mode']}."
            ],
            "",
        ))  # fmt: skip
        out += [("p", [f"Note: {note}"], "note") for note in s["notes"]]
        if "paper" in s and s["paper"].get("note"):
            text = f"Paper: perimeter {_fmt(s['paper']['perimeter'])}. {s['paper']['note']}"
            out.append(("p", [text], "note"))
        out.append(("h", 3, ["Summary"]))
        out.append(("table", _overview_header(s), _rows_overview(s), "summary", _overview_caption(s)))  # fmt: skip
        figs = s["figures"]
        if "gsi_curves" in figs:
            out.append(_fig(figs["gsi_curves"], "gsi_curves", f"GSI curves of {s['name']}"))
        if "sections" in figs:
            out.append(_fig(figs["sections"], "sections", f"Graspable sections of {s['name']}"))
        for ang in s["angles"]:
            out += _angle_blocks(ang, figs)
    return out


def _angle_blocks(ang: dict[str, Any], figs: dict[str, Any]) -> list[Block]:
    deg = _fmt(ang["half_angle_deg"])
    key = str(ang["half_angle_deg"])
    chk = ang["check"]
    out: list[Block] = [("h", 3, [f"Half-angle {deg} degrees"])]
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
    out += _audited_blocks(ang, figs, deg, key)  # the audited methods' verdicts first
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
    head = ["method", "closure", "no closure", "undecided"]
    out.append(("table", head, _methods_rows(ang), "methods",
                "Verdicts per method over every pair: closure (force closure, or graspable for "
                "the dual methods), no closure, undecided (no verdict). Methods are defined in "
                "the glossary; their timings are in the Timings section."))  # fmt: skip
    rows = _table_rows(ang)
    if rows:
        out.append(("table", ["method", "other method", "pairs", "causes"], rows, "disagreements",
                    "For each two methods that differ somewhere: on how many pairs, and those "
                    "pairs by cause (each pair has one cause, defined in the glossary)."))  # fmt: skip
    else:
        out.append(("p", ["All methods agree on every pair."], ""))
    if chk["unexplained"]:
        out.append(("p", [f"{_fmt(chk['unexplained'])} unexplained disagreements: a bug."], "bad"))
    for fig_key, title in (
        ("workspace", "Work space"),
        ("dual_space", "Dual space"),
        ("feasibility", "Feasibility and difference maps"),
        ("metrics", "GSI against the classical measures"),
    ):
        f = figs.get(fig_key, {}).get(key)
        if f:
            out.append(_fig(f, fig_key, f"{title}, half-angle {deg}"))
    return out


def _audited_blocks(ang: dict[str, Any], figs: dict[str, Any], deg: str, key: str) -> list[Block]:
    """Each audited method at one angle: its verdict, the diagnosis in words, its map."""
    out: list[Block] = []
    for name, au in ang["audited"].items():
        out.append(("h", 4, ["Audited method: ", ("method-name", name)]))
        out.append(("p", _verdict_runs(name, au), "bad" if au["fails"] else ""))
        out.append((
            "p",
            [
                "Diagnosis: ", ("strong", au["pattern"] or "none (no disagreement)"),
                f"; {_fmt(au['disagreements'])} disagreements ({_fmt(au['extra'])} accepted "
                f"wrongly, {_fmt(au['missing'])} missed); raised on {_fmt(au['errors'])} pairs.",
            ],
            "",
        ))  # fmt: skip
        # The diagnosis in words (its numbers are text in summary.json): the page only.
        out.append(("ul", [[x] for x in au["description"]], True))
        f = figs.get("audited", {}).get(key, {}).get(name)
        if f:
            out.append(_fig(f, "audited", f"Audited method {name}, half-angle {deg}"))
    return out


_DECIDES = {
    "sign_blind": "decides graspable: the grasp line lies in both friction double cones "
    "(blind to which way a finger pushes)",
    "force_closure": "decides force closure",
}


def glossary_section(summary: dict[str, Any]) -> list[Block]:
    """The glossary: every method on the page (from the registry) and every cause."""
    return make_glossary_section()(summary)


def make_glossary_section(
    methods_title: str = "Methods",
    causes_title: str = "Causes of a disagreement",
    causes_note: str = "Tried in this order; the first that applies is the pair's cause.",
) -> Section:
    """The contract's glossary section, from ``summary["glossary"]`` (``{"methods": {name:
    {"description", ...}}, "causes": {name: {"text", ...}}}``), under these headings: every
    report defines its methods (or measures) and causes through this one builder.

    Examples
    --------
    >>> sec = make_glossary_section("Measures")
    >>> blocks = sec({"glossary": {"methods": {"gsi": {"kind": "measure", "description": "the index"}}, "causes": {}}})
    >>> blocks[1], blocks[2][1][0]
    (('h', 3, ['Measures']), ('method-gsi', [('method-name', 'gsi')], ['the index. Measure.']))
    """

    def section(summary: dict[str, Any]) -> list[Block]:
        g = summary["glossary"]
        methods = []
        for name, m in g["methods"].items():
            if "decides" in m and "tier" in m:
                where = f"; solver backend {m['backend']}" if m.get("backend") else ""
                text = f"{m['description']}. {m['kind'].capitalize()}, {_DECIDES.get(m['decides'], m['decides'])}; cost tier {m['tier']}{where}."  # fmt: skip
            else:
                kind = str(m.get("kind", "method"))
                text = f"{m['description']}. {kind[:1].upper() + kind[1:]}."
            methods.append((f"method-{name}", [("method-name", name)], [text]))
        causes = [(f"cause-{c}", [("cause-name", c)], [v["text"]]) for c, v in g["causes"].items()]
        out: list[Block] = [("h", 2, ["Glossary"]), ("h", 3, [methods_title]), ("dl", methods, "glossary-methods")]  # fmt: skip
        if causes:
            out += [("h", 3, [causes_title]), ("p", [causes_note], "note"), ("dl", causes, "glossary-causes")]  # fmt: skip
        return out

    return section


def provenance_section(summary: dict[str, Any]) -> list[Block]:
    """How the report was made: date, command, versions, backend, band, samples."""
    return [("h", 2, ["Provenance"]), ("dl", provenance_entries(summary.get("provenance") or {}), "provenance")]  # fmt: skip


def provenance_entries(p: dict[str, Any]) -> list[tuple[str, list[Run], list[Run]]]:
    """The provenance block as (anchor, term, definition) entries."""
    versions = p.get("versions") or {}
    settings = p.get("backend_settings") or {}
    rows: list[tuple[str, str]] = [
        ("date", p.get("date") or "not recorded (a reproducible report: set SOURCE_DATE_EPOCH to record one)"),
        ("command", p.get("command") or "called from Python"),
        ("inputs", "; ".join(f"{x['name']} ({x['kind']}, sha256 {x['sha256']})" for x in p.get("inputs") or []) or "none recorded"),
        ("versions", ", ".join(f"{k} {v}" for k, v in versions.items()) or "-"),
        ("backend", (f"{settings.get('solver', '')} via {p['backend']}" if p.get("backend") else "-")),
        ("solver settings", ", ".join(f"{k}={v}" for k, v in (settings.get("settings") or {}).items()) or "Clarabel defaults"),
        ("boundary band", f"{p['band_rad']} rad" if p.get("band_rad") is not None else "-"),
        ("samples", str(p["samples"]) if p.get("samples") is not None else "-"),
        ("mode", str(p.get("mode") or "-")),
    ]  # fmt: skip
    for k, v in p.items():
        if k not in ("date", "command", "inputs", "versions", "backend", "backend_settings", "band_rad", "samples", "mode"):  # fmt: skip
            rows.append((k.replace("_", " "), _plain_value(v)))
    return [(f"provenance-{k.replace(' ', '-')}", [k], [v]) for k, v in rows]


def _plain_value(v: Any) -> str:
    """A provenance value as text: numbers as in JSON, lists joined, None as a dash."""
    if v is None:
        return "-"
    if isinstance(v, (list, tuple)):
        return ", ".join(_plain_value(x) for x in v) or "-"
    if isinstance(v, dict):
        return ", ".join(f"{k} {_plain_value(x)}" for k, x in v.items()) or "-"
    return str(v)


def timings_section(summary: dict[str, Any]) -> list[Block]:
    """Wall time per method: the one part of a report that differs from run to run."""
    out: list[Block] = [("h", 2, ["Timings"])]
    t = summary.get("timings")
    if not t:
        out.append(("p", ["Not recorded in this report, so that the same input writes the same "
                          "bytes (`dualgrasp demo --timings` records them; `dualgrasp bench` "
                          "measures speed)."], "note"))  # fmt: skip
        return out
    rows: list[list[Cell]] = []
    for s in t["shapes"]:
        for ang in s["angles"]:
            for m, sec in ang["methods"].items():
                rows.append([[("shape-name", s["name"])], _fmt(ang["half_angle_deg"]), [("method-name", m)], _fmt(sec)])  # fmt: skip
    out.append(("table", ["shape", "half-angle [deg]", "method", "seconds"], rows, "timings",
                "Wall seconds of each method over all pairs of one shape and angle, on this "
                "machine; they vary from run to run and are kept apart from the results."))  # fmt: skip
    return out


#: The document, section by section; a report may add its own (``write_report(sections=...)``).
DEFAULT_SECTIONS: tuple[Section, ...] = (
    audited_section,
    key_findings,
    how_to_read,
    shapes_section,
    glossary_section,
    provenance_section,
    timings_section,
)


def _blocks(summary: dict[str, Any], sections: Sequence[Section] | None = None) -> list[Block]:
    return document("dualgrasp report", summary, DEFAULT_SECTIONS if sections is None else sections)


# --------------------------------------------------------------------------------------
# The report contract: one document model and one renderer for every report
# --------------------------------------------------------------------------------------

#: Headings of the findings sections; the contract puts them first (the audited methods'
#: verdicts, when there are any, then the key findings), before "How to read".
FINDINGS_TITLES = ("Verdicts of the audited methods", "Key findings")
HOW_TO_READ_TITLE = "How to read this report"


def document(title: str, summary: dict[str, Any], sections: Sequence[Section]) -> list[Block]:
    """A report's blocks: the title, then each section's, checked against the contract.

    Raises
    ------
    ValueError
        The blocks break the contract (:func:`contract_problems`): a report is not written
        without its findings first, captions or glossary.

    Examples
    --------
    >>> s = {"glossary": {"methods": {}, "causes": {}}, "provenance": {}}
    >>> secs = (lambda s: findings_section([["all agree"]]), lambda s: how_to_read_section([]),
    ...         glossary_section, provenance_section)
    >>> [b[2] for b in document("t", s, secs) if b[0] == "h" and b[1] == 2]
    [['Key findings'], ['How to read this report'], ['Glossary'], ['Provenance']]
    """
    out: list[Block] = [("h", 1, [title])]
    for section in sections:
        out += section(summary)
    problems = contract_problems(out)
    if problems:
        raise ValueError("the report breaks its contract: " + "; ".join(problems))
    return out


def _text(runs: Cell) -> str:
    if isinstance(runs, str):
        return runs
    return "".join(r if isinstance(r, str) else r[1] for r in runs)


def contract_problems(blocks: Sequence[Block]) -> list[str]:
    """What a report's blocks lack of the contract every report keeps (empty: none).

    The findings first (the first section after the title), then how to read them; a
    caption on every figure and table; a glossary and the provenance.

    Examples
    --------
    >>> contract_problems([("h", 1, ["t"]), ("table", ["a"], [["1"]], "", "")])
    ['the first section is not the findings', 'a table has no caption', 'no How to read this report section', 'no Glossary section', 'no Provenance section']
    """
    out: list[str] = []
    h2 = [_text(b[2]) for b in blocks if b[0] == "h" and b[1] == 2]
    first = next((k for k, b in enumerate(blocks) if b[0] != "h" or b[1] != 1), None)
    if first is None or blocks[first][0] != "h" or _text(blocks[first][2]) not in FINDINGS_TITLES:
        out.append("the first section is not the findings")
    lead = 0
    while lead < len(h2) and h2[lead] in FINDINGS_TITLES:
        lead += 1
    for b in blocks:
        if b[0] == "fig" and not str(b[3]).strip():
            out.append(f"the figure {b[2]!r} has no caption")
        if b[0] == "table" and not str(b[4]).strip():
            out.append("a table has no caption")
    if HOW_TO_READ_TITLE not in h2:
        out.append(f"no {HOW_TO_READ_TITLE} section")
    elif lead and h2.index(HOW_TO_READ_TITLE) != lead:
        out.append(f"{HOW_TO_READ_TITLE} does not follow the findings")
    for title in ("Glossary", "Provenance"):
        if title not in h2:
            out.append(f"no {title} section")
    return out


def findings_section(*groups: Any, after: Sequence[Block] = ()) -> list[Block]:
    """The contract's first section: "Key findings", in sentences with their numbers.

    Each group is a list of items (one sentence, as runs, each) or ``(label, items)`` (a
    label paragraph before its list, e.g. the shape); ``after`` follows (a verdict, a
    warning).

    Examples
    --------
    >>> findings_section([["3 of 4 agree."]], (["square:"], [["all agree."]]))[1:]
    [('ul', [['3 of 4 agree.']], False), ('p', ['square:'], ''), ('ul', [['all agree.']], False)]
    """
    out: list[Block] = [("h", 2, ["Key findings"])]
    for g in groups:
        if isinstance(g, tuple):
            out.append(("p", list(g[0]), ""))
            g = g[1]
        out.append(("ul", [list(x) for x in g], False))
    return out + list(after)


#: What every report's "How to read" says of the parts every report has (the contract's).
CONTRACT_READING = (
    "Every figure has a caption under it saying what it shows and how to read it, and its "
    "axes say what they measure and in which unit; every table has a caption saying what "
    "its columns are, with numbers right-aligned.",
    "The glossary at the end defines every method and cause named on the page (in "
    "index.html each name links to its entry).",
    "The provenance at the end says how the report was made: the dualgrasp version, the "
    "command, every input with its SHA-256 digest, the versions of the packages that decide "
    "the numbers and figures, and the date (not recorded in a report meant to be "
    "reproducible byte for byte, unless SOURCE_DATE_EPOCH is set).",
)


def how_to_read_section(items: Sequence[str]) -> list[Block]:
    """The contract's second section: the report's own reading notes, then the contract's
    (:data:`CONTRACT_READING`)."""
    return [("h", 2, [HOW_TO_READ_TITLE]), ("ul", [[t] for t in (*items, *CONTRACT_READING)], False)]  # fmt: skip


# A number as a table shows it: 1,234 / -0.5 / 1e-07 / 12.5% / 0.42 [0.3, 0.5] / 3 (1.2%);
# its column is right-aligned (a dash or n/a is a missing number).
_NUMBER = r"[-+\u2212]?(?:\d[\d,]*(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?%?"
_NUMERIC = re.compile(rf"^{_NUMBER}(?: \[{_NUMBER}, {_NUMBER}\]| \({_NUMBER}\))?$")
_MISSING = {"-", "n/a", ""}


def numeric_columns(rows: Sequence[Sequence[Cell]]) -> list[bool]:
    """Which columns hold numbers only (right-aligned in HTML and Markdown).

    Examples
    --------
    >>> numeric_columns([["square", "1,024", "0.5 [0.4, 0.6]", "n/a"], ["disk", "7", "-", "n/a"]])
    [False, True, True, False]
    """
    width = max((len(r) for r in rows), default=0)
    out = []
    for c in range(width):
        cells = [_text(r[c]).strip() for r in rows if c < len(r)]
        out.append(any(x not in _MISSING for x in cells) and all(x in _MISSING or _NUMERIC.match(x) for x in cells))  # fmt: skip
    return out


def _md_runs(runs: Cell) -> str:
    if isinstance(runs, str):
        return md_escape(runs)
    parts = []
    for r in runs:
        if isinstance(r, str):
            parts.append(md_escape(r))
        elif r[0] == "strong":
            parts.append(f"**{md_escape(r[1])}**")
        else:
            parts.append(md_escape(r[1]))
    return "".join(parts)


def render_markdown(blocks: Sequence[Block]) -> str:
    """report.md from a report's blocks (figures as their PNG files)."""
    lines: list[str] = []
    for block in blocks:
        kind = block[0]
        if kind == "h":
            lines += ["#" * block[1] + " " + _md_runs(block[2]), ""]
        elif kind == "p":
            lines += [_md_runs(block[1]), ""]
        elif kind == "table":
            head, rows = block[1], block[2]
            right = numeric_columns(rows)
            lines.append("| " + " | ".join(md_escape(x) for x in head) + " |")
            lines.append("|" + "".join("---:|" if r else "---|" for r in right + [False] * (len(head) - len(right))))  # fmt: skip
            lines += ["| " + " | ".join(_md_runs(x) for x in r) + " |" for r in rows]
            lines += ["", f"*{md_escape(block[4])}*", ""]
        elif kind == "fig":
            files = block[1]
            if "png" in files:
                lines += [f"![{md_escape(block[2])}](figures/{files['png']})", ""]
            else:  # drawn inline in index.html only (a self-contained page)
                lines += [f"Figure (in index.html): {md_escape(block[2])}.", ""]
            lines += [f"*{md_escape(block[3])}*", ""]
        elif kind == "ul" and not block[2]:
            lines += [f"- {_md_runs(x)}" for x in block[1]] + [""]
        elif kind == "dl":
            lines += [f"- **{_md_runs(term)}**: {_md_runs(text)}" for _, term, text in block[1]] + [""]  # fmt: skip
    return "\n".join(lines)


def to_markdown(summary: dict[str, Any], sections: Sequence[Section] | None = None) -> str:
    """report.md: the same content as index.html, with PNG figures."""
    return render_markdown(_blocks(summary, sections))


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
table{border-collapse:collapse;margin:0.6em 0 1.2em;max-width:100%}th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:left;overflow-wrap:anywhere}
th.n,td.n{text-align:right;white-space:nowrap}
caption{caption-side:bottom;text-align:left;font-size:0.88em;color:#555;padding-top:0.3em}
th{background:#f3f3f3}img{max-width:100%;height:auto;border:1px solid #eee;margin:0.4em 0}
figure{margin:1em 0}figcaption{font-size:0.9em;color:#444;max-width:60em}
dl.glossary-methods dt,dl.glossary-causes dt,dl.provenance dt{font-weight:bold;margin-top:0.4em}dd{margin-left:1.5em;overflow-wrap:anywhere}
.method-name,.cause-name{font-family:ui-monospace,monospace;font-size:0.95em}
.note{color:#555;font-size:0.92em}.bad{color:#b00;font-weight:bold}code{background:#f5f5f5;padding:0 0.2em;overflow-wrap:anywhere}
"""

# Lets a test (or a reader's console) see that every figure loaded, how wide the page is,
# and that every number in a table is right-aligned as the browser draws it.
_LOAD_CHECK = """
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var k = 0; k < imgs.length; k++) { if (imgs[k].complete && imgs[k].naturalWidth > 0) ok++; }
  document.body.setAttribute('data-images-total', String(imgs.length));
  document.body.setAttribute('data-images-loaded', String(ok));
  // The widest element and the farthest right edge, in CSS pixels (fits a 1280 px window?).
  var all = document.body.getElementsByTagName('*'), wide = 0, right = 0;
  for (var k = 0; k < all.length; k++) {
    var r = all[k].getBoundingClientRect();
    wide = Math.max(wide, r.width); right = Math.max(right, r.right);
  }
  document.body.setAttribute('data-widest', String(Math.ceil(wide)));
  document.body.setAttribute('data-right', String(Math.ceil(Math.max(right, document.documentElement.scrollWidth))));
  var num = @NUMERIC@, cells = document.getElementsByTagName('td'), n = 0, bad = 0;
  for (var k = 0; k < cells.length; k++) {
    if (!num.test(cells[k].textContent.trim())) continue;
    n++; if (window.getComputedStyle(cells[k]).textAlign !== 'right') bad++;
  }
  document.body.setAttribute('data-numeric-cells', String(n));
  document.body.setAttribute('data-misaligned', String(bad));
});
""".replace("@NUMERIC@", f"/{_NUMERIC.pattern}/")  # the same pattern as the renderer's


def _html_runs(runs: Cell) -> str:
    if isinstance(runs, str):
        return _h(runs)
    parts = []
    for r in runs:
        if isinstance(r, str):
            parts.append(_h(r))
        elif r[0] == "strong":
            parts.append(f"<strong>{_h(r[1])}</strong>")
        elif r[0] in ("method-name", "cause-name"):
            anchor = ("method-" if r[0] == "method-name" else "cause-") + r[1]
            parts.append(f'<a class="{r[0]}" href="#{_h(_anchor(anchor))}">{_h(r[1])}</a>')
        else:
            parts.append(f'<span class="{_h(r[0])}">{_h(r[1])}</span>')
    return "".join(parts)


def _anchor(text: str) -> str:
    """An id from any text (names come from input files)."""
    return "".join(ch if ch.isalnum() or ch in "-_" else f"_{ord(ch):x}" for ch in text)


def render_html_blocks(blocks: Sequence[Block]) -> list[str]:
    """The HTML of a list of blocks (every report's page goes through here)."""
    parts = []
    for block in blocks:
        kind = block[0]
        if kind == "h":
            parts.append(f"<h{block[1]}>{_html_runs(block[2])}</h{block[1]}>")
        elif kind == "p":
            cls = f' class="{_h(block[2])}"' if block[2] else ""
            parts.append(f"<p{cls}>{_html_runs(block[1])}</p>")
        elif kind == "table":
            col_cls = [' class="n"' if right else "" for right in numeric_columns(block[2])]
            col_cls += [""] * max(0, len(block[1]) - len(col_cls), max((len(r) for r in block[2]), default=0) - len(col_cls))  # fmt: skip
            th = "".join(f"<th{col_cls[c]}>{_h(x)}</th>" for c, x in enumerate(block[1]))
            body = "".join(
                "<tr>" + "".join(f"<td{col_cls[c]}>{_html_runs(x)}</td>" for c, x in enumerate(r)) + "</tr>" for r in block[2]
            )  # fmt: skip
            cap = f"<caption>{_h(block[4])}</caption>" if block[4] else ""
            parts.append(f'<table class="{_h(block[3])}">{cap}<thead><tr>{th}</tr></thead><tbody>{body}</tbody></table>')  # fmt: skip
        elif kind == "fig":
            files, alt = block[1], block[2]
            src = files["uri"] if "uri" in files else f"figures/{files['svg']}"
            parts.append(f'<figure><img src="{_h(src)}" alt="{_h(alt)}" loading="eager"><figcaption>{_h(block[3])}</figcaption></figure>')  # fmt: skip
        elif kind == "ul":
            parts.append("<ul>" + "".join(f"<li>{_html_runs(x)}</li>" for x in block[1]) + "</ul>")
        elif kind == "dl":
            items = "".join(
                f'<dt id="{_h(_anchor(anchor))}">{_html_runs(term)}</dt><dd>{_html_runs(text)}</dd>'
                for anchor, term, text in block[1]
            )
            parts.append(f'<dl class="{_h(block[2])}">{items}</dl>')
    return parts


def html_page(title: str, body: list[str]) -> str:
    """A whole page around rendered blocks (the style and the image load check)."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_h(title)}</title>",
        f"<style>{_CSS}</style>",
        f'<script type="text/javascript">{_LOAD_CHECK}</script>',
        "</head><body>",
        *body,
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def render_html(blocks: Sequence[Block]) -> str:
    """index.html from a report's blocks (its title is the first heading's text)."""
    title = next((_text(b[2]) for b in blocks if b[0] == "h"), "dualgrasp report")
    return html_page(title, render_html_blocks(blocks))


def to_html(summary: dict[str, Any], sections: Sequence[Section] | None = None) -> str:
    """index.html: self-contained but for the figure files under ``figures/``."""
    return html_page("dualgrasp report", render_html_blocks(_blocks(summary, sections)))
