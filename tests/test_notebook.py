"""The example notebook runs (nbclient), and results show in Jupyter as a short repr and a
summary table with the main figure inline."""

from __future__ import annotations

from pathlib import Path

import pytest

NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "notebook.ipynb"


def test_reprs_are_short_and_html_has_table_and_figure():
    from dualgrasp.compare.crosscheck import crosscheck
    from dualgrasp.dual.gsi import gsi_curve, gsi_map
    from dualgrasp.io.files import load_shape

    quad = load_shape("paper-quadrangle")
    cc = crosscheck("L-shape", 45.0, samples=30, methods=["dual", "closed_form"])
    results = [gsi_curve(quad, 60.0), gsi_map(quad, 30.0, samples=30), cc]
    for r in results:
        text = repr(r)
        assert len(text) < 200 and "\n" not in text and "array(" not in text, text
        html = r._repr_html_()
        assert "<table" in html and html.count('src="data:image/png;base64,') == 1
    # The numbers shown are the result's (the paper's 60-degree OGP, the pairs checked).
    assert "OGP s = 6.54 from R" in repr(results[0])
    assert "pairs=870" in repr(cc) and "870" in cc._repr_html_()


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_example_notebook_runs():
    nbformat = pytest.importorskip("nbformat", reason="the notebook test needs the test extra")
    nbclient = pytest.importorskip("nbclient", reason="the notebook test needs the test extra")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(NOTEBOOK.parent)}}).execute()  # fmt: skip
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    html = [o["data"]["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    assert len(html) == 4 and all("data:image/png;base64," in h for h in html)
    text = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "GsiCurve('paper-quadrangle', 30 deg" in text and "pattern='sign-blind'" in text
