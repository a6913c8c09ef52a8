"""The comparison report (``dualgrasp compare``): is the GSI a predictor of robustness?

:func:`write_comparison_report` draws the figures (GSI against each measure and target,
regions on the shape and on the (s1, s2) map, regret per task) and writes ``summary.json``,
``report.md`` and ``index.html`` through :mod:`dualgrasp.report.writer`, atomically. The
numbers come from :func:`dualgrasp.robustness.comparison.summarise`; nothing is computed
here but drawing and wording (:func:`headline` turns intervals into a sentence).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp._plain import plain
from dualgrasp.config import COMPARE_MIN_TASKS
from dualgrasp.report import document as doc
from dualgrasp.report import figures
from dualgrasp.report.document import (
    findings_section,
    how_to_read_section,
    render_html,
    render_markdown,
)
from dualgrasp.report.provenance import input_record, provenance
from dualgrasp.report.writer import atomic_directory, rounded, write_documents
from dualgrasp.robustness.comparison import MEASURES, TARGETS, TaskResult

__all__ = ["write_comparison_report", "headline", "to_markdown", "to_html"]

log = logging.getLogger(__name__)

_LABEL = {"gsi": "GSI", "epsilon": "epsilon (L1)", "margin": "angular margin",
          "radius": "region radius", "probability": "robust probability", "random": "random choice"}  # fmt: skip
#: What each quantity's axis is measured in (the GSI is over tan(theta): dimensionless).
_UNIT = {"gsi": " (dimensionless)", "epsilon": " (dimensionless, unit force)", "margin": " [rad]",
         "radius": " / perimeter", "probability": " (0 to 1)", "random": ""}  # fmt: skip
_COLOUR = {"gsi": "#d62728", "epsilon": "#1f77b4", "margin": "#2ca02c", "random": "#7f7f7f"}


def _ci(b: dict[str, Any], digits: int = 3) -> str:
    if not b["n"] or b["mean"] is None or not math.isfinite(b["mean"]):
        return "n/a"
    return f"{b['mean']:.{digits}f} [{b['low']:.{digits}f}, {b['high']:.{digits}f}]"


def headline(summary: dict[str, Any]) -> list[str]:
    """One sentence per target: is the GSI a better or worse predictor than epsilon and the
    angular margin (mean per-task Spearman, 95% bootstrap intervals of the paired difference)."""
    out = []
    for t in TARGETS:
        c = summary["correlation"]
        parts = []
        for other in ("epsilon", "margin"):
            d = summary["difference"][f"gsi-{other}"][t]
            if d["n"] == 0:
                verdict = "cannot be compared with"
            elif d["n"] < COMPARE_MIN_TASKS:  # a bootstrap over so few tasks is no evidence
                verdict = f"is not told apart, on {d['n']} task{'s' if d['n'] > 1 else ''} (an interval needs at least {COMPARE_MIN_TASKS}), from"  # fmt: skip
            elif d["low"] > 0:
                verdict = "is a better predictor than"
            elif d["high"] < 0:
                verdict = "is a worse predictor than"
            else:
                verdict = "is not distinguishable from"
            parts.append(f"{verdict} {_LABEL[other]} (difference in Spearman {_ci(d)})")
        out.append(
            f"Of the {_LABEL[t]}, the GSI (mean per-task Spearman {_ci(c['gsi'][t])}; "
            f"epsilon {_ci(c['epsilon'][t])}, margin {_ci(c['margin'][t])}) "
            + " and ".join(parts)
            + "."
        )
    return out


# ---- figures ---------------------------------------------------------------------------


def _scatter(results: Sequence[TaskResult]) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 3.2))
    axes = fig.subplots(1, 4)
    g = np.concatenate([r.gsi[r.fc] / max(math.tan(math.radians(r.half_angle_deg)), 1e-300)
                        for r in results])  # fmt: skip
    cols = {
        "epsilon": np.concatenate([r.epsilon[r.fc] for r in results]),
        "margin": np.concatenate([r.margin[r.fc] for r in results]),
        "radius": np.concatenate([r.radius[r.fc] for r in results]),
        "probability": np.concatenate([r.probability[r.fc] for r in results]),
    }
    rng = np.random.default_rng(0)
    keep = rng.permutation(len(g))[:20000]
    for ax, (k, y) in zip(axes, cols.items(), strict=True):
        ax.plot(g[keep], y[keep], ".", ms=1.5, alpha=0.3, color=_COLOUR.get(k, "#9467bd"),
                rasterized=True)  # fmt: skip
        ax.set_xlabel("GSI / tan(theta) (dimensionless)", fontsize=8)
        ax.set_ylabel(_LABEL[k] + _UNIT[k], fontsize=8)
        ax.tick_params(labelsize=7)
    fig.suptitle("GSI against each measure, force-closure pairs of every task", fontsize=9)
    fig.tight_layout()
    return fig


def _regions(r: TaskResult) -> Any:
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    fig = Figure(figsize=(9, 4.2))
    a0, a1 = fig.subplots(1, 2)
    per = r.perimeter
    o = np.vstack([r.outline, r.outline[:1]])
    a0.plot(o[:, 0], o[:, 1], "k-", lw=0.8)
    a0.set_aspect("equal")
    n = len(r.s)
    step = per / n
    s0 = float(r.s[0]) - 0.5 * step  # cell k is centred on contact k (evenly spaced samples)
    ext = (s0, s0 + per, s0, s0 + per)
    a1.imshow(r.fc_grid.T, origin="lower", extent=ext, cmap="Greys", vmin=0, vmax=2.5,
              interpolation="nearest")  # fmt: skip
    chosen = {}
    for m in ("probability", *MEASURES):
        x = getattr(r, m)
        chosen[m] = int(np.argmax(x))
    for m, k in chosen.items():
        colour = _COLOUR.get(m, "#9467bd")
        s1, s2 = r.s[r.i[k]], r.s[r.j[k]]
        r1, r2 = float(r.r1[k]), float(r.r2[k])
        a1.add_patch(Rectangle((s1 - r1, s2 - r2), 2 * r1, 2 * r2,
                               fill=False, ec=colour, lw=1.2))  # fmt: skip
        a1.plot([s1], [s2], "+", color=colour, ms=7)
        lab = f"best by {_LABEL[m]}: P = {r.probability[k]:.2f}, r = {r.radius[k] * per:.3g}"
        for s, half in ((s1, r1), (s2, r2)):
            ss = np.linspace(s - half, s + half, 30)
            a0.plot(*_arc(r, ss).T, "-", lw=3, color=colour, alpha=0.7, solid_capstyle="butt")
        p = _arc(r, np.array([s1, s2]))
        a0.plot(p[:, 0], p[:, 1], "--", color=colour, lw=0.8, label=lab)
    a0.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.05))
    a0.set_title(f"{r.shape} at {r.half_angle_deg:g} deg: regions on the shape", fontsize=8)
    a1.set_title("force-closure map (dark) and the regions in (s1, s2)", fontsize=8)
    a1.set_xlabel("s1: contact 1, arc length from s = 0 [length units]", fontsize=8)
    a1.set_ylabel("s2: contact 2, arc length from s = 0 [length units]", fontsize=8)
    a0.set_xlabel("x [length units]", fontsize=8)
    a0.set_ylabel("y [length units]", fontsize=8)
    a0.tick_params(labelsize=7)
    a1.tick_params(labelsize=7)
    fig.tight_layout()
    return fig


def _arc(r: TaskResult, s: np.ndarray) -> np.ndarray:
    """Points of the contour at arc lengths ``s`` (linear between the stored outline points,
    which include every corner, so polygons are drawn exactly)."""
    u = np.concatenate([r.outline_s, [r.perimeter]])
    o = np.vstack([r.outline, r.outline[:1]])
    x = np.mod(s, r.perimeter)
    return np.stack([np.interp(x, u, o[:, 0]), np.interp(x, u, o[:, 1])], axis=1)


def _regret(summary: dict[str, Any]) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.4))
    axes = fig.subplots(1, 2)
    rows = summary["per_task"]
    for ax, t in zip(axes, TARGETS, strict=True):
        for m in (*MEASURES, "random"):
            v = np.sort([p["regret"][f"{m}:{t}"] for p in rows])[::-1]
            ax.plot(np.arange(len(v)), v, "-", color=_COLOUR[m], label=_LABEL[m], lw=1.2)
        ax.set_xlabel("task rank (shape x angle), sorted by regret [tasks]", fontsize=8)
        ax.set_ylabel(f"regret in {_LABEL[t]}" + (" / perimeter" if t == "radius" else " (0 to 1)"), fontsize=8)  # fmt: skip
        ax.set_yscale("symlog", linthresh=1e-3)
        ax.legend(fontsize=7)
        ax.tick_params(labelsize=7)
    fig.suptitle("Regret per task of choosing the grasp by each measure", fontsize=9)
    fig.tight_layout()
    return fig


# ---- documents -------------------------------------------------------------------------

#: The glossary of the comparison: its measures, targets and baseline (the names its tables
#: and figures use), and the methods it names.
GLOSSARY: dict[str, dict[str, str]] = {
    "GSI": {
        "kind": "measure",
        "description": "the Grasp Stability Index of the paper (eq. 5): how far the grasp line sits inside both friction cones in the dual plane, from 0 to tan(theta); divided by tan(theta) in the figures to compare angles",
    },  # fmt: skip
    "epsilon (L1)": {
        "kind": "measure",
        "description": "the Ferrari-Canny epsilon with the L1 (sum of contact forces) norm: the radius of the largest wrench ball the grasp resists with unit total force",
    },  # fmt: skip
    "angular margin": {
        "kind": "measure",
        "description": "how far inside both friction cones the grasp line is, in radians (theta minus the larger angle between the line and a contact normal); negative outside",
    },  # fmt: skip
    "region radius": {
        "kind": "robustness target",
        "description": "the half-width r of the largest pair of contact regions (each contact may slide by up to r along the contour) inside which every pair stays force closure, in units of the perimeter; exact on polygons, bounded on a force-closure map for smooth shapes",
    },  # fmt: skip
    "robust probability": {
        "kind": "robustness target",
        "description": "the probability that the pair stays force closure when each contact slides by Gaussian noise of standard deviation sigma x perimeter (Monte Carlo)",
    },  # fmt: skip
    "random choice": {
        "kind": "baseline",
        "description": "a grasp chosen uniformly among the pairs: its regret is the mean loss, what a measure must beat",
    },  # fmt: skip
    "closed_form": {
        "kind": "built-in method",
        "description": "the two-sided Nguyen test (squeeze and spread), closed form: it decides which pairs are force closure",
    },  # fmt: skip
    "dual": {
        "kind": "built-in method",
        "description": "the paper's dual-space test: graspable when the grasp line lies in both friction double cones, blind to which way a finger pushes",
    },  # fmt: skip
}


def _m(name: str) -> tuple[str, str]:
    return ("method-name", name)


def _ci_cells(row: dict[str, Any], digits: int = 3) -> list[Any]:
    return [_ci(row[t], digits) for t in TARGETS]


def _findings(s: dict[str, Any]) -> list[Any]:

    c = s["counts"]
    items = [[line] for line in s["headline"]]
    items.append([f"{c['gsi_positive_not_fc']:,} pairs have GSI > 0 but are not force closure (the sign-blind ", _m("dual"), " test); "
                  f"{c['fc_gsi_zero']:,} force-closure pairs have GSI 0 (a wrapped, degenerate standardised segment)."])  # fmt: skip
    return findings_section(
        items,
        after=[
            (
                "p",
                [
                    f"Headline over {c['tasks']} tasks ({c['shapes']} shapes x angles), {c['pairs']:,} ordered pairs, {c['fc_pairs']:,} of them force closure by ",
                    _m("closed_form"),
                    ".",
                ],
                "",
            )
        ],  # fmt: skip
    )


def _how_to_read(s: dict[str, Any]) -> list[Any]:
    return how_to_read_section([
        "The question: does a measure of a grasp (the GSI, epsilon, the angular margin) rank "
        "the pairs of a shape in the order of their robustness (the region radius, the robust "
        "probability)? A task is one shape at one friction half-angle; every ordered pair of "
        "N sampled contacts is scored.",
        "Correlation: Spearman's rank correlation between a measure and a target over the "
        "task's force-closure pairs (1: the same order), averaged over tasks, with a 95% "
        "bootstrap interval over tasks as mean [low, high]. A difference whose interval "
        "excludes 0 says one measure is the better predictor.",
        "Regret: how much of the target is lost by taking the pair a measure ranks first "
        "instead of the best pair; lower is better.",
        "Arc lengths s1, s2 are measured along the contour from the shape's s = 0, in the "
        "shape's length units; radii are in units of the perimeter; angles in degrees.",
        "The run time is in the Timings section at the end, apart from the numbers.",
    ])  # fmt: skip


def _body(s: dict[str, Any]) -> list[Any]:
    st, c = s["settings"], s["counts"]
    out: list[Any] = [("h", 2, ["Settings"])]
    out.append(("p", [f"{c['shapes']} shapes x angles {', '.join(f'{a:g}' for a in st['angles'])} "
                      f"degrees = {c['tasks']} tasks, {c['pairs']:,} ordered pairs "
                      f"({c['fc_pairs']:,} force closure), {st['samples']} contacts per shape, "
                      f"mode {st['mode']}. Contact noise sigma = {st['sigma_fraction']:g} x "
                      f"perimeter, {st['draws']} Monte Carlo draws per pair (standard error <= "
                      f"{0.5 / math.sqrt(st['draws']):.3f})"
                      + (f", mu ~ N(tan theta, {st['mu_sd']:g}^2)" if st.get("mu_sd") else "") + "."], ""))  # fmt: skip
    out.append(("h", 2, ["Rank correlation with robustness (mean per-task Spearman, 95% bootstrap interval over tasks)"]))  # fmt: skip
    rows = [[[_m(_LABEL[m])], *_ci_cells(s["correlation"][m])] for m in MEASURES]
    rows += [[["GSI - ", _m(_LABEL[o])], *_ci_cells(s["difference"][f"gsi-{o}"])] for o in ("epsilon", "margin")]  # fmt: skip
    out.append(("table", ["measure", *(_LABEL[t] for t in TARGETS)], rows, "correlation",
                "Mean over tasks of the Spearman rank correlation between each measure and each "
                "target over the task's force-closure pairs, with its 95% bootstrap interval "
                "[low, high]; the GSI - rows are the paired differences (above 0: the GSI ranks "
                "better). n/a: no task had enough force-closure pairs."))  # fmt: skip
    out.append(("h", 2, ["Regret of choosing the grasp by each measure (mean over tasks, 95% interval)"]))  # fmt: skip
    rows = [[[_m(_LABEL[m])], *_ci_cells(s["regret"][m], 4)] for m in (*MEASURES, "random")]
    out.append(("table", ["chosen by", "region radius / perimeter lost", "robust probability lost"], rows, "regret",
                "Regret: the best value of the target on the task minus the target at the pair "
                "the measure ranks first (every pair, force closure or not, may be chosen), mean "
                "over tasks [95% interval]; random choice is the mean loss."))  # fmt: skip
    out.append(("h", 2, ["Figures"]))
    for key, caption in s["figure_captions"].items():
        out.append(("fig", s["figures"][key], s.get("figure_alts", {}).get(key, caption), caption))
    return out


def _timings(s: dict[str, Any]) -> list[Any]:
    if "seconds" not in s:  # not asked for (--timings)
        return []
    t, c = s["timing"], s["counts"]
    return [
        ("h", 2, ["Timings"]),
        ("p", [f"Run time {s['seconds']:.1f} s. Summed over tasks: measures {t['measures']:.2f} s, contact regions of all pairs "
               f"{t['regions']:.2f} s ({t['regions'] / max(c['tasks'], 1) * 1e3:.1f} ms per task), "
               f"robust probability {t['probability']:.2f} s; wall seconds on this machine, they vary from run to run."], "note"),
    ]  # fmt: skip


def _blocks(s: dict[str, Any]) -> list[Any]:

    glossary = doc.make_glossary_section("Measures, targets and methods")
    sections = (_findings, _how_to_read, _body, glossary, doc.provenance_section, _timings)
    return doc.document("Is the GSI a stability index? The comparison", s, sections)


def to_markdown(summary: dict[str, Any]) -> str:
    """The report as Markdown."""

    return render_markdown(_blocks(summary))


def to_html(summary: dict[str, Any]) -> str:
    """The report as one HTML page (figures are files under ``figures/``)."""

    return render_html(_blocks(summary))


def _examples(results: Sequence[TaskResult], count: int = 3) -> list[int]:
    """A polygon, a smooth shape and the paper's quadrangle when present (first of each)."""
    picks: list[int] = []
    for want in ("paper-quadrangle", "polygon", "smooth"):
        for k, r in enumerate(results):
            ok = (r.shape == want) if want == "paper-quadrangle" else (
                (r.kind == "polygon") == (want == "polygon"))  # fmt: skip
            if ok and r.fc.any() and k not in picks:
                picks.append(k)
                break
    return picks[:count]


def write_comparison_report(
    results: Sequence[TaskResult], summary: dict[str, Any], out_dir: str | Path,
    settings: dict[str, Any], seconds: float, *, force: bool = False,
    inputs: Sequence[dict[str, Any]] | None = None, command: str | None = None,
    reproducible: bool = True, timings: bool = False,
) -> dict[str, Any]:  # fmt: skip
    """Draw the figures and write the report directory atomically; return the summary.

    ``timings`` keeps the run's wall seconds (they differ from run to run: without them the
    same corpus gives the same report, byte for byte).

    ``inputs`` are the corpus items with their digests
    (:func:`dualgrasp.report.provenance.input_record`; default: each task's shape, by its
    outline); ``command`` and ``reproducible`` go to the provenance as for every report.
    """
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "dualgrasp"

    s = dict(summary)
    s["settings"] = settings
    if timings:
        s["seconds"] = seconds
    else:  # the wall seconds, in total and per task, are the only numbers that vary
        s.pop("timing", None)
        s["per_task"] = [{k: v for k, v in row.items() if k != "timing"} for row in s.get("per_task", [])]  # fmt: skip
    s["headline"] = headline(summary)
    if inputs is None:
        seen: dict[str, Any] = {}
        for r in results:
            seen.setdefault(r.shape, np.asarray(r.outline, dtype=float).round(12).tolist())
        inputs = [input_record(name, kind="shape (outline)", definition=o) for name, o in seen.items()]  # fmt: skip
    s["provenance"] = provenance(
        command=command, reproducible=reproducible, samples=settings.get("samples"),
        mode=settings.get("mode"), inputs=inputs, packages=("scipy",),
        extra={k: settings[k] for k in ("draws", "sigma_fraction", "map_factor", "mu_sd", "seed", "runner") if k in settings},
    )  # fmt: skip
    s["glossary"] = {"methods": dict(GLOSSARY), "causes": {}}
    with atomic_directory(out_dir, force=force) as tmp:
        fig_dir = tmp / "figures"
        figs: dict[str, Any] = {}
        caps: dict[str, str] = {}
        alts: dict[str, str] = {}
        if any(r.fc.any() for r in results):
            figs["scatter"] = figures.save(_scatter(results), fig_dir, "gsi-vs-measures")
            alts["scatter"] = "GSI against each measure"
            caps["scatter"] = ("Each dot is a force-closure pair of some task: its GSI divided by "
                               "tan(theta) across (0 to 1, comparable between angles) against, "
                               "left to right, epsilon (L1), the angular margin [rad], the region "
                               "radius (over the perimeter) and the robust probability. A measure "
                               "that predicts robustness shows a rising band, not a cloud.")  # fmt: skip
        for k in _examples(results):
            key = f"regions-{k:03d}"
            figs[key] = figures.save(_regions(results[k]), fig_dir, key)
            alts[key] = f"regions of {results[k].shape} at {results[k].half_angle_deg:g} deg"
            caps[key] = (f"{results[k].shape} at {results[k].half_angle_deg:g} deg: the pair each "
                         "measure ranks first (one colour per measure) and its product-area "
                         "region. Left: on the shape (x, y in its length units), the two contact "
                         "arcs and the grasp line. Right: on the (s1, s2) force-closure map "
                         "(dark: force closure; s1, s2 arc lengths from s = 0), the region as a "
                         "rectangle around the pair; the legend gives each pair's robust "
                         "probability P and region radius r.")  # fmt: skip
        figs["regret"] = figures.save(_regret(summary), fig_dir, "regret")
        alts["regret"] = "regret per task"
        caps["regret"] = ("Regret per task of choosing the grasp by each measure, the tasks sorted "
                          "from the largest regret down (one line per measure, grey: random "
                          "choice); left the region radius lost (over the perimeter), right the "
                          "robust probability lost. Lower lines are better choosers; the vertical "
                          "axis is linear below 0.001 and logarithmic above.")  # fmt: skip
        s["figures"] = figs
        s["figure_captions"] = caps
        s["figure_alts"] = alts
        s = plain(s)
        write_documents(tmp, s, to_markdown(s), to_html(s))
    log.info("comparison report written to %s", out_dir)
    return rounded(s)  # as summary.json holds it
