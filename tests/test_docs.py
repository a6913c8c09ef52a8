"""The documentation: the gallery's examples run and draw their figures, the site builds
with warnings as errors (`mkdocs build --strict`, README's one command), and no built page
shows raw TeX or a raw Sphinx role (docs/hooks/rendered.py's check, which is itself tested on
synthetic pages here)."""

from __future__ import annotations

import importlib.util
import re
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _hook(name: str):
    """A module of docs/hooks/ (they are MkDocs hooks, not a package)."""
    spec = importlib.util.spec_from_file_location(f"docs_hook_{name}", REPO / "docs" / "hooks" / f"{name}.py")  # fmt: skip
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


rendered = _hook("rendered")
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


# ---- the check on built pages, on pages made to fail it ------------------------------------

RAW_PAGES = {
    "display TeX": '<p>the GSI is</p><div class="arithmatex">\\[ \\frac{L_0}{2 b_0} \\]</div>',
    "inline TeX": '<p>with <span class="arithmatex">\\(\\theta\\)</span> the half-angle</p>',
    "TeX left by a failed extension": "<p>where \\(\\mu = \\tan\\theta\\) holds</p>",
    "dollars": "<p>$$a_1 x + b_1 y = 1$$</p>",
    "a role as Markdown renders it": "<p>see :func:<code>dual_test</code> for the arrays</p>",
    "a role with backticks": "<p>a :class:`~dualgrasp.errors.InputError` is raised</p>",
    "a role in a heading's text": '<a class="md-nav__link">is a :class:DualGraspError; the</a>',
    "a py-prefixed role": "<p>:py:meth:<code>CrossCheck.plot</code></p>",
}


@pytest.mark.parametrize("page", RAW_PAGES.values(), ids=RAW_PAGES.keys())
def test_the_check_fails_on_raw_tex_and_roles(page):
    assert rendered.raw_markup(page), page


def test_the_check_passes_rendered_maths_and_code():
    katex = (
        '<span class="katex"><span class="katex-mathml"><math><semantics><mrow><mi>θ</mi></mrow>'
        '<annotation encoding="application/x-tex">\\(\\theta\\) $$</annotation></semantics></math>'
        '</span><span class="katex-html">θ</span></span>'
    )
    code = (
        "<pre><code>$ dualgrasp check --grasps g.json  # $$ in a shell, \\( in a regex</code></pre>"
    )
    span = "<p>the role syntax <code>x</code> and prose about a function: plain text</p>"
    assert rendered.raw_markup(katex + code + span) == []


def test_the_hook_renders_roles_and_maths():
    html = rendered.render_roles("<p>:func:<code>~dualgrasp.dual.gsi.gsi_curve</code> and :class:<code>Shape</code></p>")  # fmt: skip
    assert ":func:" not in html and ":class:" not in html
    assert '<autoref identifier="dualgrasp.dual.gsi.gsi_curve" optional><code>gsi_curve</code></autoref>' in html  # fmt: skip
    assert "<code>Shape</code>" in html
    pytest.importorskip("py_mini_racer", reason="the maths needs: pip install -e '.[docs]'")
    out = rendered.render_maths('<div class="arithmatex">\\[\\frac{L_0}{2 b_0}\\]</div>')
    assert 'class="katex-display"' in out and "arithmatex" not in out
    assert rendered.raw_markup(out) == []


def test_the_cli_reference_is_every_command():
    from dualgrasp.cli import build_parser

    text = _hook("generated").cli_reference()
    parser = build_parser()
    commands = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction").choices  # fmt: skip
    for name, sub in commands.items():
        assert f"{{#cli-{name}}}" in text
        for action in sub._actions:
            if action.__class__.__name__ == "_HelpAction":
                continue
            for flag in action.option_strings:
                assert f"`{flag}" in text or f", {flag}" in text, (name, flag)


@pytest.mark.slow  # mkdocs --strict, 18 s on a clean clone: out of the 5-minute tier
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
    # Maths rendered by KaTeX at build time (every formula of the method page, the GSI's
    # included), no raw TeX or role on any page, the stylesheet and its fonts in the site.
    method = (site / "method" / "index.html").read_text()
    assert method.count('class="katex"') >= 28 and "arithmatex" not in method
    pages = sorted(site.rglob("*.html"))
    raw = {str(p.relative_to(site)): rendered.raw_markup(p.read_text()) for p in pages}
    assert not {k: v for k, v in raw.items() if v}, {k: v[:3] for k, v in raw.items() if v}
    assert (site / "assets" / "katex" / "katex.min.css").is_file()
    assert len(list((site / "assets" / "katex" / "fonts").glob("*.woff2"))) == 20
    # Generated at build time: the CLI reference and the bench's tables.
    cli = (site / "cli" / "index.html").read_text()
    assert 'id="cli-mesh-audit"' in cli and "--grasps" in cli
    perf = (site / "guide" / "performance" / "index.html").read_text()
    assert "bench-issue25.json" in perf and "pairs/s" in perf and "baseline_arctan2" in perf
    # Every anchor the code cites (docs/method.md#NAME) exists on the method page.
    cited = set()
    for path in [*REPO.glob("src/**/*.py"), *REPO.glob("src/**/*.json"), *REPO.glob("tests/*.py"),
                 *REPO.glob("verification/*.py"), *REPO.glob("verification/*.md"), *REPO.glob("docs/**/*.md")]:  # fmt: skip
        cited |= set(
            re.findall(
                r"method\.md#([a-z0-9-]+)", path.read_text(encoding="utf-8", errors="replace")
            )
        )
    missing = sorted(a for a in cited if f'id="{a}"' not in method)
    assert not missing, missing
