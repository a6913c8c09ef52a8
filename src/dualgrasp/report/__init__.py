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


def _draw_figures(
    analyses: Sequence[Analysis],
    fig_dir: Path,
    paper: dict[str, Any] | None,
    paper_shape: str | None,
    on_figure: Callable[[str], None] | None,
) -> dict[str, dict[str, Any]]:
    """Draw and save every figure of every analysis into ``fig_dir``; their file names by
    analysis (its index), kind and half-angle."""
    from dualgrasp.report import figures

    def put(fig: Any, stem: str) -> dict[str, str]:
        files = figures.save(fig, fig_dir, stem)
        if on_figure is not None:
            on_figure(stem)
        return files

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
    return all_figs


def write_report(
    analyses: Sequence[Analysis],
    out_dir: str | Path,
    *,
    paper: dict[str, Any] | None = None,
    paper_shape: str | None = None,
    residual_note: str | None = None,
    on_figure: Callable[[str], None] | None = None,
    command: str | None = None,
    reproducible: bool = True,
    timings: bool = False,
    sections: Sequence[Any] | None = None,
    extra: dict[str, Any] | None = None,
    force: bool = False,
    methods: Sequence[str] = (),
) -> dict[str, Any]:
    """Draw every figure and write the report directory atomically; return the summary.

    Parameters
    ----------
    analyses : sequence of Analysis
    out_dir : path
        The report directory; an existing one is replaced only once the new one is whole,
        and only if it is empty or exactly a previous report (:func:`dualgrasp._files.replace_problem`).
    paper, paper_shape, residual_note
        The paper's published values for the shape named ``paper_shape``, shown beside ours.
    on_figure : callable(name), optional
        Called after each figure is written (for progress).
    command : str, optional
        The command line recorded in the provenance (default: the running ``dualgrasp``
        command, None when called from Python).
    reproducible : bool
        Record no date (unless ``SOURCE_DATE_EPOCH`` is set), the default: with
        ``timings=False`` (the default too) the same input then writes the same bytes.
    timings : bool
        Record each method's wall time (summary.json's ``timings`` key and the Timings
        section; nowhere else): ``--timings`` of the commands.
    sections : sequence of callables, optional
        The document's sections, each ``summary -> blocks`` (default
        :data:`dualgrasp.report.document.DEFAULT_SECTIONS`; append to it to add one).
    extra : dict, optional
        More top-level keys of ``summary.json`` (a section added through ``sections``
        reads its data from there, so the data and the page cannot disagree).
    force : bool
        Replace ``out_dir`` even if it is not exactly a previous report.
    methods : sequence of str
        The users' methods audited (``--method`` specs), named in the provenance with their
        digests (:func:`dualgrasp.report.provenance.method_inputs`).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from dualgrasp.compare.analysis import analyse
    >>> a = analyse("square", [30.0], samples=12, methods=["dual", "closed_form"])
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "rep"
    >>> s = write_report([a], out, reproducible=True, timings=False)
    >>> s["provenance"]["date"], s["timings"], (out / "index.html").is_file()
    (None, None, True)
    """
    import matplotlib

    matplotlib.rcParams["svg.hashsalt"] = "dualgrasp"  # reproducible SVG ids
    from dualgrasp.report import document
    from dualgrasp.report.provenance import method_inputs, provenance, shape_input

    first = analyses[0] if analyses else None
    prov = provenance(
        command=command,
        reproducible=reproducible,
        backend=first.solver if first is not None else None,
        band=first.angles[0].check.band if first is not None else None,
        samples=first.samples if first is not None else None,
        mode=first.mode if first is not None else None,
        # each shape with its digest, then each user's method audited
        inputs=[*(shape_input(a.shape) for a in analyses), *method_inputs(methods)],
    )

    with atomic_directory(out_dir, force=force) as tmp:
        all_figs = _draw_figures(analyses, tmp / "figures", paper, paper_shape, on_figure)
        summary = document.summarise(
            list(analyses),
            all_figs,
            paper=paper,
            paper_shape=paper_shape,
            residual_note=residual_note,
            provenance=prov,
            timings=timings,
        )
        if extra:
            clash = set(extra) & set(summary)
            if clash:
                raise ValueError(f"extra summary keys clash with the report's: {sorted(clash)}")
            summary.update(extra)
        write_documents(
            tmp,
            summary,
            document.to_markdown(summary, sections),
            document.to_html(summary, sections),
        )
    log.info("report written to %s", out_dir)
    return summary
