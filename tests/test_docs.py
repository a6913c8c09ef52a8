"""The documentation: the gallery's examples run and draw their figures, and the site builds
with warnings as errors (`mkdocs build --strict`, README's one command)."""

from __future__ import annotations

import runpy
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
GALLERY = sorted((REPO / "examples" / "gallery").glob("plot_*.py"))
#: Figures each example draws (every figure type of the reports appears at least once).
FIGURES = {
    "plot_gsi_curves.py": 2,
    "plot_workspace.py": 1,
    "plot_dual_space.py": 1,
    "plot_feasibility.py": 1,
    "plot_metrics.py": 1,
    "plot_audited_method.py": 1,
    "plot_audit_report.py": 3,
}


def test_the_gallery_is_every_example():
    assert sorted(p.name for p in GALLERY) == sorted(FIGURES)


@pytest.mark.parametrize("script", GALLERY, ids=lambda p: p.stem)
def test_gallery_example_runs_and_draws(script):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.close("all")
    try:
        runpy.run_path(str(script), run_name="__main__")
        figs = [plt.figure(n) for n in plt.get_fignums()]
        assert len(figs) == FIGURES[script.name]
        # Each figure has drawn something: axes with content.
        assert all(f.axes and any(ax.has_data() or ax.images for ax in f.axes) for f in figs)
    finally:
        plt.close("all")


def test_docs_build_strict(tmp_path):
    for module in ("mkdocs", "material", "mkdocstrings", "mkdocs_gallery"):
        pytest.importorskip(module, reason="the docs build needs: pip install -e '.[docs]'")
    site = tmp_path / "site"
    r = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=REPO, capture_output=True, text=True, timeout=600,
        env={**__import__("os").environ, "MPLBACKEND": "Agg", "NO_MKDOCS_2_WARNING": "1"},
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    # The method page as it is, the API from the docstrings, the gallery with its figures.
    assert "Grasp Stability Index" in (site / "method" / "index.html").read_text()
    api = (site / "api" / "report" / "index.html").read_text()
    assert "write_report" in api and "reproducible" in api
    images = list((site / "generated" / "gallery" / "images").glob("*.png"))
    assert len(images) >= sum(FIGURES.values())
