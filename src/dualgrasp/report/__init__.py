"""Reports: HTML, Markdown and JSON with figures, written atomically.

:func:`write_report` takes computed :class:`~dualgrasp.compare.analysis.Analysis` objects (see
:func:`dualgrasp.compare.analysis.analyse`) and writes ``DIR/index.html`` (figures are files under
``DIR/figures``, so it opens from disk with no network), ``DIR/report.md`` and
``DIR/summary.json`` (every number shown in the report). Nothing is computed here but
drawing.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from dualgrasp.compare.analysis import Analysis
from dualgrasp.report.writer import atomic_directory, write_documents

__all__ = ["write_report", "atomic_directory"]

log = logging.getLogger(__name__)


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-")[:40] or "shape"


def write_report(
    analyses: Sequence[Analysis],
    out_dir: str | Path,
    *,
    paper: dict[str, Any] | None = None,
    paper_shape: str | None = None,
    residual_note: str | None = None,
    on_figure: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Draw every figure and write the report directory atomically; return the summary.

    Parameters
    ----------
    analyses : sequence of Analysis
    out_dir : path
        The report directory; an existing one is replaced only once the new one is whole.
    paper, paper_shape, residual_note
        The paper's published values for the shape named ``paper_shape``, shown beside ours.
    on_figure : callable(name), optional
        Called after each figure is written (for progress).
    """
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "dualgrasp"  # reproducible SVG ids
    from dualgrasp.report import document, figures

    with atomic_directory(out_dir) as tmp:
        fig_dir = tmp / "figures"
        all_figs: dict[str, dict[str, Any]] = {}
        for k, a in enumerate(analyses):
            prefix = f"{k:02d}-{_slug(a.shape.name)}"
            figs: dict[str, Any] = {
                "workspace": {},
                "dual_space": {},
                "feasibility": {},
                "metrics": {},
                "audited": {},
            }

            def put(fig: Any, stem: str) -> dict[str, str]:
                files = figures.save(fig, fig_dir, stem)
                if on_figure is not None:
                    on_figure(stem)
                return files

            use_paper = paper if a.shape.name == paper_shape else None
            figs["gsi_curves"] = put(figures.gsi_curves(a, use_paper), f"{prefix}-gsi-curves")
            figs["sections"] = put(figures.sections(a), f"{prefix}-sections")
            for res in a.angles:
                key = str(float(res.half_angle_deg))
                tag = f"{prefix}-{res.half_angle_deg:g}deg"
                figs["workspace"][key] = put(figures.workspace(a, res), f"{tag}-workspace")
                figs["dual_space"][key] = put(figures.dual_space(a, res), f"{tag}-dual-space")
                figs["feasibility"][key] = put(figures.feasibility(a, res), f"{tag}-feasibility")
                figs["metrics"][key] = put(figures.metrics_scatter(a, res), f"{tag}-gsi-vs-metrics")
                for m, name in enumerate(res.check.external):
                    stem = f"{tag}-audit-{m:02d}-{_slug(name)}"
                    figs["audited"].setdefault(key, {})[name] = put(
                        figures.audited_method(a, res, name), stem
                    )
            all_figs[str(k)] = figs
        summary = document.summarise(
            list(analyses),
            all_figs,
            paper=paper,
            paper_shape=paper_shape,
            residual_note=residual_note,
        )
        write_documents(tmp, summary, document.to_markdown(summary), document.to_html(summary))
    log.info("report written to %s", out_dir)
    return summary
