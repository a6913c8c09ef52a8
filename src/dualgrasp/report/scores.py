"""The research comparison report of a score audit: a benchmark's friction-list scores of
jaw grasps on an object set against the exact scores, with the slip behind each difference.

From the records of :mod:`dualgrasp.mesh.scores` and, per scorer, the designed probes
(:func:`dualgrasp.diagnosis.scores.audit_probes`): per scorer, the share of grasps whose score
differs (95% Wilson interval), by slip and by list steps; how far the list rounds mu* up
(quantised, not a slip); the unexplained grasps with their data. Figures: the share by slip
per scorer, the steps, the distribution of mu* against the list. The pages keep the contract
of every report (findings first, how to read, captions, glossary, provenance) and are written
atomically.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.diagnosis.describe import WHAT
from dualgrasp.diagnosis.patterns import SCORE_PATTERNS
from dualgrasp.diagnosis.scores import ScoreAudit, score_steps, wilson_interval
from dualgrasp.report import document as doc
from dualgrasp.report.figures import save
from dualgrasp.report.mesh import audited_objects
from dualgrasp.report.provenance import input_record, provenance, results_definition
from dualgrasp.report.writer import atomic_directory, rounded, write_documents

__all__ = ["score_set_summary", "write_score_report", "SCORE_CAPTIONS"]

#: Colours of the slips in the figures (tab10 order, unexplained black).
_COLOURS = dict(zip([p for p in SCORE_PATTERNS if p != "unexplained"], ["#1f77b4", "#d62728", "#ff7f0e", "#9467bd", "#bcbd22", "#e377c2", "#8c564b", "#17becf", "#7f7f7f", "#2ca02c", "#aec7e8", "#ffbb78"], strict=False))  # fmt: skip
_COLOURS["unexplained"] = "#000000"

SCORE_CAPTIONS = {
    "share": "Share of the sampled grasps whose benchmark score differs from the exact score, per scorer, stacked by the slip that explains the difference (a grasp with two slips counts in both). The whiskers are the 95% Wilson interval of the total share.",  # fmt: skip
    "steps": "Differing grasps by list steps: the scorer's score minus the exact one, in entries of the friction list (-1, no score, one step above the largest entry). Negative: the scorer rates the grasp better than exact force closure does.",  # fmt: skip
    "mu": "The exact minimal friction coefficient mu* of every sampled grasp (closed form or certified bisection), with the list's entries as vertical lines: an exact score is the first entry to the right of mu*, so the gap to it is the list's resolution (quantised), not a slip.",  # fmt: skip
}

_READING = [
    "A grasp's benchmark score follows GraspNet-1Billion's rule: its closure test is tried at each friction coefficient of the list from the first (largest) on; the score is the entry before the first 'no', -1 (no score) when the first says no. Lower is better.",  # fmt: skip
    "The exact score is the same rule applied to exact force closure under the stated contact model (soft fingers, exact cones): the smallest entry above mu*, the grasp's minimal friction coefficient.",  # fmt: skip
    "Where the two differ, the slip is the wrong question whose exact answer reproduces the scorer's score: the two-contact line test (antipodal-only), with |n . d| (sign-blind), with the cone's edge inside (closed-cone), pyramids, another torsion limit... (Glossary). Only the model's slips (the combination that reproduces most differences) count as explained.",  # fmt: skip
    "Probes are designed grasps (contacts exactly on a cone's edge, spread, mixed): they show the slips the sampled grasps almost never meet, and are counted apart.",  # fmt: skip
]

#: A difference no reference reproduces (not a pattern: none is named).
_UNEXPLAINED = "no known slip reproduces the score: a bug to report, or a slip not in the catalogue"  # fmt: skip


def _slip_text(p: str) -> str:
    return _UNEXPLAINED if p == "unexplained" else WHAT.get(p, p)


def score_set_summary(records: Sequence[Mapping[str, Any]], probes: Mapping[str, ScoreAudit], friction: Sequence[float]) -> dict[str, Any]:  # fmt: skip
    """Totals per scorer over the records, with the probes' counts beside them."""
    good = [r for r in records if r.get("status") == "ok"]
    errors = [{"object": r["object"], "error": r.get("error", "")} for r in records if r.get("status") != "ok"]  # fmt: skip
    F = np.asarray(friction, dtype=float)
    mu = np.array([np.nan if x is None else x for r in good for x in r["mu_star"]], dtype=float)
    scorers: dict[str, Any] = {}
    names = list(dict.fromkeys(s for r in good for s in r["scorers"]))
    for name in names:
        score = np.array([np.nan if x is None else x for r in good for x in r["scorers"][name]["score"]], dtype=float)  # fmt: skip
        exact = np.array([np.nan if x is None else x for r in good for x in r["scorers"][name]["exact"]], dtype=float)  # fmt: skip
        causes = [tuple(c) for r in good for c in r["scorers"][name]["causes"]]
        where = [(r["object_key"], g) for r in good for g in range(r["grasps"])]
        compared = np.isfinite(score) & np.isfinite(exact)
        differ = compared & (score != exact)
        n, d = int(compared.sum()), int(differ.sum())
        per: dict[str, int] = {}
        for c in causes:
            for s in c:
                per[s] = per.get(s, 0) + 1
        per = {p: per[p] for p in SCORE_PATTERNS if p in per}
        steps = score_steps(score[differ], exact[differ], list(friction))
        vals, counts = np.unique(steps, return_counts=True)
        unexplained = [
            {"object": where[g][0], "grasp": where[g][1], "score": float(score[g]), "exact": float(exact[g]),
             "mu_star": float(mu[g]), **_contact_data(good, where[g])}
            for g in np.flatnonzero([c == ("unexplained",) for c in causes]).tolist()
        ]  # fmt: skip
        pa = probes.get(name)
        params: dict[str, str] = {}
        for r in good:
            params.update(r["scorers"][name].get("parameters", {}))
        scorers[name] = {
            "source": next((r["scorers"][name]["source"] for r in good), ""),
            "grasps": int(score.size), "compared": n, "differ": d,
            "differ_share": d / n if n else None, "differ_ci95": wilson_interval(d, n),
            "patterns": per, "pattern_share": {p: k / n for p, k in per.items()} if n else {},
            "pattern_ci95": {p: wilson_interval(k, n) for p, k in per.items()},
            "parameters": params,
            "steps": {str(int(v)): int(c) for v, c in zip(vals, counts, strict=True)},
            "unexplained": unexplained,
            "errors": int(sum(r["scorers"][name].get("errors", 0) for r in good)),
            "probes": None if pa is None else {**pa.summary()["probes"], "finding": pa.finding().to_dict()},  # fmt: skip
        }  # fmt: skip
    finite = np.isfinite(mu)
    ex = np.array([np.nan if x is None else x for r in good for x in (r["scorers"][names[0]]["exact"] if names else [])], dtype=float)  # fmt: skip
    scored = np.isfinite(ex) & (ex > 0) & finite
    gap = ex[scored] - mu[scored]
    return {
        "objects": len({r["object_key"] for r in good}), "errors": errors,
        "sampled": int(sum(r.get("sampled", 0) for r in good)),
        "grasps": int(sum(r["grasps"] for r in good)),
        "friction": [float(x) for x in F],
        "mu_star": {
            "finite": int(finite.sum()), "infinite": int(np.isinf(mu).sum()),
            "median": float(np.median(mu[finite])) if finite.any() else None,
            "below_list": int((mu[finite] < F.min()).sum()), "above_list": int((mu[finite] >= F.max()).sum()),  # fmt: skip
        },
        "quantised": {
            "scored": int(scored.sum()),
            "median_gap": float(np.median(gap)) if gap.size else None,
            "max_gap": float(gap.max()) if gap.size else None,
        },
        "scorers": scorers,
    }  # fmt: skip


def _contact_data(good: Sequence[Mapping[str, Any]], where: tuple[str, int]) -> dict[str, Any]:
    r = next(r for r in good if r["object_key"] == where[0])
    return {"points": r["points"][where[1]], "normals": r["normals"][where[1]]}


def _figure_share(summary: dict[str, Any]) -> Any:
    from matplotlib.figure import Figure

    names = list(summary["scorers"])
    fig = Figure(figsize=(6.5, 3.8))
    ax = fig.subplots()
    x = np.arange(len(names))
    bottom = np.zeros(len(names))
    for p in SCORE_PATTERNS:
        h = np.array([100.0 * summary["scorers"][n]["pattern_share"].get(p, 0.0) for n in names])
        if np.any(h > 0):
            ax.bar(x, h, bottom=bottom, color=_COLOURS[p], label=p, width=0.55)
            bottom += h
    for i, n in enumerate(names):
        s = summary["scorers"][n]
        if s["differ_ci95"]:
            lo, hi = (100.0 * v for v in s["differ_ci95"])
            mid = 100.0 * s["differ_share"]
            ax.errorbar([i], [mid], yerr=[[mid - lo], [hi - mid]], color="black", capsize=4, lw=1)
    ax.set_xticks(x, [_short(n) for n in names], fontsize=8)
    ax.set_ylabel("grasps whose score differs [%]", fontsize=8)
    ax.set_title(f"benchmark score vs exact score, {summary['objects']} objects, {summary['grasps']:,} grasps", fontsize=9)  # fmt: skip
    if bottom.any():
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def _figure_steps(summary: dict[str, Any]) -> Any:
    from matplotlib.figure import Figure

    names = list(summary["scorers"])
    fig = Figure(figsize=(6.5, 3.4))
    ax = fig.subplots()
    L = len(summary["friction"])
    ks = np.arange(-L, L + 1)
    width = 0.8 / max(1, len(names))
    for i, n in enumerate(names):
        st = summary["scorers"][n]["steps"]
        ax.bar(ks + (i - (len(names) - 1) / 2) * width, [st.get(str(k), 0) for k in ks], width=width, label=_short(n))  # fmt: skip
    ax.set_xticks(ks)
    ax.set_xlabel("score minus exact score [list steps]", fontsize=8)
    ax.set_ylabel("differing grasps", fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def _figure_mu(records: Sequence[Mapping[str, Any]], summary: dict[str, Any]) -> Any:
    from matplotlib.figure import Figure

    mu = np.array([x for r in records if r.get("status") == "ok" for x in r["mu_star"] if x is not None], dtype=float)  # fmt: skip
    fig = Figure(figsize=(6.5, 3.2))
    ax = fig.subplots()
    hi = max(summary["friction"]) * 1.5
    shown = mu[np.isfinite(mu) & (mu <= hi)]
    ax.hist(shown, bins=60, range=(0.0, hi), color="#7f7f7f")
    for m in summary["friction"]:
        ax.axvline(m, color="#d62728", lw=0.8)
    ax.set_xlabel(f"mu* (exact; {int(np.sum(mu > hi)):,} grasps above {hi:g} or never closed not shown)", fontsize=8)  # fmt: skip
    ax.set_ylabel("grasps", fontsize=8)
    fig.tight_layout()
    return fig


def _short(name: str) -> str:
    kind, _, target = name.partition("=")
    return (
        f"{kind}: {Path(target).name}"
        if kind in ("graspnet", "dexnet")
        else target.rsplit(":", 1)[-1]
    )


def _pct(s: dict[str, Any], key: str = "differ_share") -> str:
    return "-" if s[key] is None else f"{100 * s[key]:.2f}%"


def _ci(ci: list[float] | None) -> str:
    return "-" if ci is None else f"{100 * ci[0]:.2f}-{100 * ci[1]:.2f}%"


def _findings(summary: dict[str, Any]) -> list[list[Any]]:
    out: list[list[Any]] = []
    for name, s in summary["scorers"].items():
        slips = ", ".join(f"{p} {k:,} ({_ci(s['pattern_ci95'][p])})" for p, k in s["patterns"].items()) or "none"  # fmt: skip
        out.append([("method-name", name), f": the score differs from the exact score on {s['differ']:,} of {s['compared']:,} grasps ({_pct(s)}, 95% CI {_ci(s['differ_ci95'])}); by slip: {slips}; unexplained {len(s['unexplained'])}."])  # fmt: skip
        if s["probes"] is not None:
            f = s["probes"]["finding"]
            out.append([("method-name", name), f" on the designed probes: {f['headline']}."])
    q = summary["quantised"]
    if q["scored"]:
        out.append([f"Quantised (not a slip): the exact scores of {q['scored']:,} grasps lie above their mu* by a median {q['median_gap']:.3g} and at most {q['max_gap']:.3g}, the list's resolution."])  # fmt: skip
    out.append(
        [f"{summary['objects']} objects scored; {len(summary['errors'])} could not be read."]
    )
    return out


def _rows(summary: dict[str, Any]) -> tuple[list[str], list[list[Any]]]:
    slips = [p for p in SCORE_PATTERNS if any(p in s["patterns"] for s in summary["scorers"].values()) or p == "unexplained"]  # fmt: skip
    head = ["scorer", "grasps compared", "scores differ", "95% CI", *slips]
    rows = [
        [[("method-name", n)], f"{s['compared']:,}", f"{s['differ']:,} ({_pct(s)})", _ci(s["differ_ci95"]),
         *[f"{s['patterns'].get(p, 0):,}" for p in slips]]
        for n, s in summary["scorers"].items()
    ]  # fmt: skip
    return head, rows


def write_score_report(
    out: str | Path, records: Sequence[Mapping[str, Any]], probes: Mapping[str, ScoreAudit], *,
    friction: Sequence[float], force: bool = False, results: str | None = None,
    command: str | None = None, reproducible: bool = True, settings: Mapping[str, Any] | None = None,
) -> dict[str, Any]:  # fmt: skip
    """The report directory (summary.json, report.md, index.html, figures/) of a score audit."""
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "dualgrasp"  # reproducible SVG ids, as every report

    summary = score_set_summary(records, probes, friction)
    methods = {
        n: {
            "kind": "audited scorer",
            "description": f"{s['source'] or n}: its two-contact closure test scored by the friction-list rule",
        }  # fmt: skip
        for n, s in summary["scorers"].items()
    }
    methods["exact"] = {"kind": "reference", "description": "exact force closure of two soft contacts (exact friction cones, torsion |m| <= gamma f_n, gamma = 0.1 rho): the smallest list entry above mu* (closed form or certified bisection on the SOCP)"}  # fmt: skip
    used = [p for p in SCORE_PATTERNS if any(p in s["patterns"] for s in summary["scorers"].values()) or any(s["probes"] and p in s["probes"]["patterns"] for s in summary["scorers"].values())]  # fmt: skip
    summary["glossary"] = {"methods": methods, "causes": {p: {"text": _slip_text(p) + ".", "colour": _COLOURS[p]} for p in used}}  # fmt: skip
    inputs = [input_record(results or "records", kind="mesh score audit results", definition=results_definition(records)), *audited_objects(records)]  # fmt: skip
    summary["provenance"] = provenance(command=command, reproducible=reproducible, inputs=inputs, packages=("trimesh",), extra=dict(settings or {}))  # fmt: skip
    with atomic_directory(out, force=force) as tmp:
        tmp = Path(tmp)
        share = save(_figure_share(summary), tmp / "figures", "score-differences")
        steps = save(_figure_steps(summary), tmp / "figures", "score-steps")
        mus = save(_figure_mu(records, summary), tmp / "figures", "mu-star")
        head, rows = _rows(summary)
        blocks: list[Any] = [
            ("h", 2, ["Scores against exact force closure"]),
            (
                "p",
                [
                    f"{summary['objects']} objects, {summary['sampled']:,} antipodal jaw grasps sampled, {summary['grasps']:,} with two contacts; friction list {', '.join(f'{x:g}' for x in summary['friction'])}."
                ],
                "",
            ),  # fmt: skip
            (
                "table",
                head,
                rows,
                "set",
                "One row per scorer over every object: grasps whose two scores are both determined, those whose score differs (count, share and its 95% Wilson interval), and those by slip (a grasp with two slips counts in both; unexplained must be 0).",
            ),  # fmt: skip
            (
                "fig",
                share,
                "share of grasps whose score differs, by slip, per scorer",
                SCORE_CAPTIONS["share"],
            ),  # fmt: skip
            ("fig", steps, "differing grasps by list steps", SCORE_CAPTIONS["steps"]),
            ("fig", mus, "distribution of mu* with the list entries", SCORE_CAPTIONS["mu"]),
        ]
        for name, s in summary["scorers"].items():
            for u in s["unexplained"][:20]:
                blocks.append(("p", [("method-name", name), f": unexplained: {u['object']} grasp {u['grasp']}: score {u['score']:g}, exact {u['exact']:g}, mu* {u['mu_star']:.6g}, points {u['points']}, normals {u['normals']}"], "bad"))  # fmt: skip
        for e in summary["errors"]:
            blocks.append(("p", [f"not read: {e['object']}: {e['error']}"], "bad"))
        sections = (
            lambda s: doc.findings_section(_findings(summary)),
            lambda s: doc.how_to_read_section(_READING),
            lambda s: blocks,
            doc.make_glossary_section(
                "Scorers and reference",
                "Slips",
                "A differing grasp gets the smallest set of the model's slips that reproduces its score.",
            ),  # fmt: skip
            doc.provenance_section,
        )
        page = doc.document("dualgrasp score audit: benchmark scores vs exact force closure", summary, sections)  # fmt: skip
        write_documents(tmp, summary, doc.render_markdown(page), doc.render_html(page))
    return rounded(summary)
