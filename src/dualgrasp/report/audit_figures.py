"""The audit report's figures, drawn from its summary and records (matplotlib, no pyplot).

Three questions, one figure each: where do the methods disagree (share of pairs by shape and
angle), why (pairs by cause, per angle), and what the worst disagreements look like (the
recorded disagreeing pairs of the worst tasks over (s1, s2), coloured by cause). Each
function returns a :class:`matplotlib.figure.Figure`; :func:`inline_png` turns one into a
``data:`` URI so the audit report stays one self-contained page.

matplotlib is imported inside the functions: importing :mod:`dualgrasp.report.audit` must stay
light (the audit workers import it).
"""

from __future__ import annotations

from typing import Any

from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSES
from dualgrasp.notebook import inline_png  # the one PNG encoder (re-exported)

__all__ = ["agreement_by_shape", "causes_by_angle", "worst_maps", "inline_png", "worst_tasks"]

#: Rows drawn in the agreement figure at most (the worst first beyond that many shapes).
MAX_SHAPE_ROWS = 40


def _figure(width: float, height: float) -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height))


def _ok_tasks(summary: dict[str, Any]) -> list[dict[str, Any]]:
    return [t for t in summary["tasks"] if t["status"] == "ok" and t["pairs"]]


def _differ(t: dict[str, Any]) -> int:
    return int(sum(t["causes"].values()))


def agreement_by_shape(summary: dict[str, Any]) -> Any:
    """Share of pairs on which the methods differ, per shape (rows) and angle (columns)."""
    tasks = _ok_tasks(summary)
    angles = sorted({t["half_angle_deg"] for t in tasks})
    by_shape: dict[str, dict[float, dict[str, Any]]] = {}
    for t in tasks:
        by_shape.setdefault(t["input"], {})[t["half_angle_deg"]] = t
    worst = sorted(by_shape, key=lambda s: -max(_differ(t) / t["pairs"] for t in by_shape[s].values()))  # fmt: skip
    shapes = sorted(worst[:MAX_SHAPE_ROWS])
    import numpy as np

    share = np.full((max(len(shapes), 1), max(len(angles), 1)), np.nan)
    for r, s in enumerate(shapes):
        for c, a in enumerate(angles):
            cell = by_shape[s].get(a)
            if cell is not None:
                share[r, c] = _differ(cell) / cell["pairs"]
    fig = _figure(2.6 + 1.1 * max(len(angles), 1), 1.4 + 0.28 * max(len(shapes), 1))
    ax = fig.subplots()
    top = max(0.05, float(np.nanmax(share)) if np.isfinite(share).any() else 0.05)
    im = ax.imshow(share, aspect="auto", cmap="Reds", vmin=0, vmax=top)
    for r, s in enumerate(shapes):
        for c, a in enumerate(angles):
            task = by_shape[s].get(a)
            if task is None:
                continue
            text = f"{_differ(task)}" + (
                f"\n{task['unexplained']} unexpl." if task["unexplained"] else ""
            )
            dark = share[r, c] > 0.6 * top  # white text on the darkest cells
            ax.text(c, r, text, ha="center", va="center", fontsize=6.5,
                    color="#b00000" if task["unexplained"] else ("white" if dark else "0.15"))  # fmt: skip
    ax.set_xticks(range(len(angles)), [f"{a:g}\N{DEGREE SIGN}" for a in angles], fontsize=8)
    ax.set_yticks(range(len(shapes)), [s if len(s) <= 32 else "..." + s[-29:] for s in shapes], fontsize=7)  # fmt: skip
    ax.set_xlabel("half-angle [deg]")
    ax.set_ylabel("input shape")
    cb = fig.colorbar(im, ax=ax, fraction=0.08, pad=0.03)
    cb.set_label("share of pairs on which the methods differ", fontsize=7)
    cb.ax.tick_params(labelsize=7)
    more = f" (the {len(shapes)} worst of {len(by_shape)})" if len(by_shape) > len(shapes) else ""
    ax.set_title(f"Where the methods disagree, by shape and angle{more}", fontsize=9)
    return fig


def causes_by_angle(summary: dict[str, Any]) -> Any:
    """Disagreeing pairs by cause, one stacked bar per half-angle (all shapes together)."""
    tasks = _ok_tasks(summary)
    angles = sorted({t["half_angle_deg"] for t in tasks})
    fig = _figure(6.4, 1.6 + 0.45 * max(len(angles), 1))
    ax = fig.subplots()
    left = [0.0] * len(angles)
    drawn = False
    for cause in CAUSES:
        counts = [sum(t["causes"].get(cause, 0) for t in tasks if t["half_angle_deg"] == a) for a in angles]  # fmt: skip
        if any(counts):
            ax.barh(range(len(angles)), counts, left=left, color=CAUSE_COLOURS[cause], label=cause, height=0.6)  # fmt: skip
            left = [x + c for x, c in zip(left, counts, strict=True)]
            drawn = True
    ax.set_yticks(range(len(angles)), [f"{a:g}\N{DEGREE SIGN}" for a in angles], fontsize=8)
    ax.set_ylabel("half-angle [deg]")
    ax.set_xlabel("disagreeing pairs, all shapes [pairs]")
    ax.tick_params(labelsize=7)
    if drawn:
        ax.legend(title="cause", fontsize=7, title_fontsize=7, loc="upper center",
                  bbox_to_anchor=(0.5, -0.3 - 0.05 / max(len(angles), 1)), ncol=4, frameon=False)  # fmt: skip
    else:
        ax.text(0.5, 0.5, "no disagreement: every method agrees on every pair",
                transform=ax.transAxes, ha="center", va="center", color="0.4")  # fmt: skip
    ax.set_title("Why the methods disagree: pairs by cause", fontsize=9)
    return fig


def worst_tasks(summary: dict[str, Any], k: int = 3) -> list[dict[str, Any]]:
    """The ``k`` tasks with the most unexplained, then the most disagreeing pairs (any > 0)."""
    tasks = [t for t in _ok_tasks(summary) if _differ(t)]
    return sorted(tasks, key=lambda t: (-t["unexplained"], -_differ(t), t["input"]))[:k]


def worst_maps(summary: dict[str, Any]) -> Any | None:
    """Difference maps of the worst tasks (``summary["worst"]``, from :func:`worst_tasks`):
    their recorded disagreeing pairs over (s1, s2), the shape's own arc length, coloured by
    cause; None when no pair disagrees. A task keeps its first ``limit`` disagreements only,
    so a map shows where they start, not all of them."""
    from matplotlib.lines import Line2D

    worst = summary.get("worst") or []
    if not worst:
        return None
    fig = _figure(3.6 * len(worst), 4.0)
    axes = fig.subplots(1, len(worst), squeeze=False)[0]
    present: set[str] = set()
    for ax, t in zip(axes, worst, strict=True):
        per = float(t["perimeter"])
        kept = t["disagreements"]
        for cause in CAUSES:
            pts = [(d["s1"], d["s2"]) for d in kept if d["cause"] == cause and d["s1"] is not None]
            if pts:
                present.add(cause)
                xs, ys = zip(*pts, strict=True)
                ax.plot(xs, ys, "s", ms=3, ls="none", color=CAUSE_COLOURS[cause])
        ax.plot([0, per], [0, per], color="0.8", lw=0.6)
        ax.set_xlim(0, per)
        ax.set_ylim(0, per)
        ax.set_aspect("equal")
        name = t["shape"] or t["input"]
        ax.set_title(f"{name[:28]}, {t['half_angle_deg']:g}\N{DEGREE SIGN}\n"
                     f"{len(kept)} of {t['differ']} disagreeing pairs recorded", fontsize=8)  # fmt: skip
        ax.set_xlabel("s1: base contact, from the shape's s = 0 [length units]", fontsize=7)
        ax.set_ylabel("s2: other contact [length units]", fontsize=7)
        ax.tick_params(labelsize=7)
    handles = [Line2D([], [], marker="s", ls="none", color=CAUSE_COLOURS[c], label=f"cause: {c}") for c in CAUSES if c in present]  # fmt: skip
    handles.append(Line2D([], [], color="0.8", label="s1 = s2 (no pair)"))
    fig.legend(handles=handles, loc="lower center", ncol=min(5, len(handles)), fontsize=7, frameon=False)  # fmt: skip
    fig.suptitle("The worst tasks: where their disagreeing pairs lie", fontsize=9)
    fig.subplots_adjust(bottom=0.25, wspace=0.35)
    return fig
