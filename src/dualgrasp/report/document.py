"""The report's numbers (``summary.json``) and their two renderings (Markdown and HTML).

Every number the report shows is taken from the summary dict, already rounded to the
precision shown (:func:`num`), so report.md, index.html and summary.json agree exactly.
Names and text that come from input files are escaped in both renderings
(:mod:`dualgrasp._escape`).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

from dualgrasp.compare.classify import CAUSE_TEXT as _CAUSE_TEXT
from dualgrasp.report.contract import (
    FINDINGS_TITLES,
    Block,
    Cell,
    Run,
    Section,
    contract_problems,
    document,
    findings_section,
    how_to_read_section,
    html_page,
    numeric_columns,
    render_html,
    render_html_blocks,
    render_markdown,
)
from dualgrasp.report.summary import METHOD_TEXT, glossary, num, summarise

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
    # every pair with a cause: a disagreement, or a pair some method leaves undecided (all
    # five undecided on a degenerate pair is no disagreement, and is counted here too)
    differ = sum(v for v in chk["causes"].values())
    runs: list[Run] = [f"The methods differ on, or leave undecided, {_fmt(differ)} pairs" if differ else "The methods differ on 0 pairs"]  # fmt: skip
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


def to_markdown(summary: dict[str, Any], sections: Sequence[Section] | None = None) -> str:
    """report.md: the same content as index.html, with PNG figures."""
    return render_markdown(_blocks(summary, sections))


def to_html(summary: dict[str, Any], sections: Sequence[Section] | None = None) -> str:
    """index.html: self-contained but for the figure files under ``figures/``."""
    return html_page("dualgrasp report", render_html_blocks(_blocks(summary, sections)))
