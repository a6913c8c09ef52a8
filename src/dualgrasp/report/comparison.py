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
from dualgrasp.report.escape import html_escape, md_escape
from dualgrasp.report.writer import atomic_directory, write_documents
from dualgrasp.robustness.comparison import MEASURES, TARGETS, TaskResult

__all__ = ["write_comparison_report", "headline", "to_markdown", "to_html"]

log = logging.getLogger(__name__)

_LABEL = {"gsi": "GSI", "epsilon": "epsilon (L1)", "margin": "angular margin",
          "radius": "region radius", "probability": "robust probability", "random": "random choice"}  # fmt: skip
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
        ax.set_xlabel("GSI / tan(theta)", fontsize=8)
        ax.set_ylabel(_LABEL[k] + (" / perimeter" if k == "radius" else ""), fontsize=8)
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
    a1.set_xlabel("s1", fontsize=8)
    a1.set_ylabel("s2", fontsize=8)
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
        ax.set_xlabel("tasks (shape x angle), sorted by regret", fontsize=8)
        ax.set_ylabel(f"regret in {_LABEL[t]}" + (" / perimeter" if t == "radius" else ""), fontsize=8)  # fmt: skip
        ax.set_yscale("symlog", linthresh=1e-3)
        ax.legend(fontsize=7)
        ax.tick_params(labelsize=7)
    fig.suptitle("Regret per task of choosing the grasp by each measure", fontsize=9)
    fig.tight_layout()
    return fig


# ---- documents -------------------------------------------------------------------------


def _blocks(s: dict[str, Any]) -> list[tuple[Any, ...]]:
    st = s["settings"]
    c = s["counts"]
    out: list[tuple[Any, ...]] = [("h1", "Is the GSI a stability index? The comparison")]
    out.append(("p", f"{c['shapes']} shapes x angles {', '.join(f'{a:g}' for a in st['angles'])} "
                     f"degrees = {c['tasks']} tasks, {c['pairs']:,} ordered pairs "
                     f"({c['fc_pairs']:,} force closure), {st['samples']} contacts per shape, "
                     f"mode {st['mode']}. Contact noise sigma = {st['sigma_fraction']:g} x "
                     f"perimeter, {st['draws']} Monte Carlo draws per pair (standard error <= "
                     f"{0.5 / math.sqrt(st['draws']):.3f})"
                     + (f", mu ~ N(tan theta, {st['mu_sd']:g}^2)" if st.get("mu_sd") else "")
                     + f". Run time {s['seconds']:.1f} s."))  # fmt: skip
    out.append(("h2", "Headline"))
    for line in s["headline"]:
        out.append(("p", line))
    out.append(("h2", "Rank correlation with robustness (mean per-task Spearman, 95% bootstrap interval over tasks)"))  # fmt: skip
    rows = [[_LABEL[m], *(_ci(s["correlation"][m][t]) for t in TARGETS)] for m in MEASURES]
    rows += [[f"GSI - {_LABEL[o]}", *(_ci(s["difference"][f"gsi-{o}"][t]) for t in TARGETS)]
             for o in ("epsilon", "margin")]  # fmt: skip
    out.append(("table", ["measure", *(_LABEL[t] for t in TARGETS)], rows))
    out.append(("h2", "Regret of choosing the grasp by each measure (mean over tasks, 95% interval)"))  # fmt: skip
    rows = [[_LABEL[m], *(_ci(s["regret"][m][t], 4) for t in TARGETS)] for m in (*MEASURES, "random")]  # fmt: skip
    out.append(("table", ["chosen by", "region radius / perimeter lost", "robust probability lost"], rows))  # fmt: skip
    out.append(("p", "Regret: the best value of the target on the task minus the target at the "
                     "pair the measure ranks first (every pair, force closure or not, may be "
                     "chosen); random choice is the mean loss."))  # fmt: skip
    out.append(("h2", "Where the GSI and force closure part"))
    out.append(("p", f"{c['gsi_positive_not_fc']:,} pairs have GSI > 0 but are not force closure "
                     f"(the sign-blind dual test); {c['fc_gsi_zero']:,} force-closure pairs have "
                     "GSI 0 (a wrapped, degenerate standardised segment)."))  # fmt: skip
    t = s["timing"]
    out.append(("h2", "Time"))
    out.append(("p", f"Summed over tasks: measures {t['measures']:.2f} s, contact regions of all pairs "
                     f"{t['regions']:.2f} s ({t['regions'] / max(c['tasks'], 1) * 1e3:.1f} ms per task), "
                     f"robust probability {t['probability']:.2f} s."))  # fmt: skip
    out.append(("h2", "Figures"))
    for key, caption in s["figure_captions"].items():
        out.append(("img", s["figures"][key], caption))
    return out


def to_markdown(summary: dict[str, Any]) -> str:
    """The report as Markdown."""
    lines: list[str] = []
    for b in _blocks(summary):
        if b[0] == "h1":
            lines += [f"# {md_escape(b[1])}", ""]
        elif b[0] == "h2":
            lines += [f"## {md_escape(b[1])}", ""]
        elif b[0] == "p":
            lines += [md_escape(b[1]), ""]
        elif b[0] == "table":
            lines.append("| " + " | ".join(md_escape(h) for h in b[1]) + " |")
            lines.append("|" + " --- |" * len(b[1]))
            lines += ["| " + " | ".join(md_escape(x) for x in row) + " |" for row in b[2]]
            lines.append("")
        elif b[0] == "img":
            lines += [f"![{md_escape(b[2])}](figures/{b[1]['png']})", "", md_escape(b[2]), ""]
    return "\n".join(lines)


def to_html(summary: dict[str, Any]) -> str:
    """The report as one HTML page (figures are files under ``figures/``)."""
    body: list[str] = []
    for b in _blocks(summary):
        if b[0] in ("h1", "h2"):
            body.append(f"<{b[0]}>{html_escape(b[1])}</{b[0]}>")
        elif b[0] == "p":
            body.append(f"<p>{html_escape(b[1])}</p>")
        elif b[0] == "table":
            head = "".join(f"<th>{html_escape(h)}</th>" for h in b[1])
            rows = "".join("<tr>" + "".join(f"<td>{html_escape(x)}</td>" for x in r) + "</tr>" for r in b[2])  # fmt: skip
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif b[0] == "img":
            body.append(f'<figure><img src="figures/{html_escape(b[1]["svg"])}" alt="{html_escape(b[2])}">'
                        f"<figcaption>{html_escape(b[2])}</figcaption></figure>")  # fmt: skip
    style = ("body{font-family:sans-serif;max-width:70em;margin:auto}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:2px 6px}img{max-width:100%}")  # fmt: skip
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>dualgrasp compare</title>"
            f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")  # fmt: skip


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
) -> dict[str, Any]:  # fmt: skip
    """Draw the figures and write the report directory atomically; return the summary."""
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "dualgrasp"
    from dualgrasp.report import figures

    s = dict(summary)
    s["settings"] = settings
    s["seconds"] = seconds
    s["headline"] = headline(summary)
    with atomic_directory(out_dir, force=force) as tmp:
        fig_dir = tmp / "figures"
        figs: dict[str, Any] = {}
        caps: dict[str, str] = {}
        if any(r.fc.any() for r in results):
            figs["scatter"] = figures.save(_scatter(results), fig_dir, "gsi-vs-measures")
            caps["scatter"] = "GSI (over tan theta) against epsilon, the angular margin, the region radius and the robust probability."  # fmt: skip
        for k in _examples(results):
            key = f"regions-{k:03d}"
            figs[key] = figures.save(_regions(results[k]), fig_dir, key)
            caps[key] = (f"{results[k].shape} at {results[k].half_angle_deg:g} deg: the pair each "
                         "measure ranks first and its product-area region, on the shape and on the "
                         "(s1, s2) force-closure map.")  # fmt: skip
        figs["regret"] = figures.save(_regret(summary), fig_dir, "regret")
        caps["regret"] = "Regret per task of choosing the grasp by each measure (sorted)."
        s["figures"] = figs
        s["figure_captions"] = caps
        s = plain(s)
        write_documents(tmp, s, to_markdown(s), to_html(s))
    log.info("comparison report written to %s", out_dir)
    return s
