"""Reports: files, numbers that match summary.json, escaping, atomic writing, the demo,
and the page as a browser shows it."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from dualgrasp.compare.analysis import analyse
from dualgrasp.dual import paper
from dualgrasp.report import write_report


@pytest.fixture(scope="module")
def paper_report(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("rep") / "paper"
    a = analyse("paper-quadrangle", [30.0, 60.0], samples=300)
    write_report(
        [a], out, paper=paper.PAPER, paper_shape=paper.SHAPE_NAME, residual_note=paper.RESIDUAL_NOTE
    )
    return out


def test_report_files_and_figures(paper_report):
    for name in ("index.html", "report.md", "summary.json"):
        assert (paper_report / name).is_file()
    figs = sorted(p.name for p in (paper_report / "figures").iterdir())
    stems = {f.rsplit(".", 1)[0] for f in figs}
    assert all(f"{s}.svg" in figs and f"{s}.png" in figs for s in stems)
    for kind in ("workspace", "dual-space", "feasibility", "gsi-vs-metrics"):
        assert any(kind in s and "30deg" in s for s in stems), kind
        assert any(kind in s and "60deg" in s for s in stems), kind
    assert any("gsi-curves" in s for s in stems) and any("sections" in s for s in stems)
    # No temporary directory is left beside the report.
    assert [p.name for p in paper_report.parent.iterdir()] == ["paper"]


def test_summary_holds_the_paper_reproduction(paper_report):
    s = json.loads((paper_report / "summary.json").read_text())["shapes"][0]
    a30, a60 = s["angles"]
    assert a30["optimal"]["s"] == pytest.approx(7.62, abs=0.01)
    assert a30["optimal"]["gsi"] == pytest.approx(0.1354, abs=5e-4)
    assert a60["optimal"]["gsi"] == pytest.approx(0.3765, abs=5e-4)
    assert a60["paper"]["gsi"] == 0.3808 and a30["paper"]["ogp"] == 7.62
    assert len(a60["graspable_sections"]) == 3
    assert a30["check"]["unexplained"] == 0 and a60["check"]["unexplained"] == 0
    assert a30["check"]["pairs"] == 300 * 299


def _numbers(obj, acc):
    if isinstance(obj, bool):
        return acc
    if isinstance(obj, int | float):
        acc.add(float(obj))
    elif isinstance(obj, dict):
        for v in obj.values():
            _numbers(v, acc)
    elif isinstance(obj, list):
        for v in obj:
            _numbers(v, acc)
    return acc


def test_every_number_in_report_md_is_in_summary_json(paper_report):
    md = (paper_report / "report.md").read_text()
    summary = json.loads((paper_report / "summary.json").read_text())
    known = _numbers(summary, set())
    # Figure file names are links, not numbers shown.
    text = re.sub(r"\]\(figures/[^)]*\)", "]", md)
    found = [float(x) for x in re.findall(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]
    assert found, "the report shows numbers"
    missing = sorted({x for x in found if x not in known})
    assert not missing, f"numbers in report.md not in summary.json: {missing[:10]}"


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs = []

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v:
                self.refs.append(v)


def test_no_broken_link_or_image(paper_report):
    parser = _Links()
    parser.feed((paper_report / "index.html").read_text())
    assert len(parser.refs) >= 10
    for ref in parser.refs:
        assert not ref.startswith(("http:", "https:", "//")), ref  # opens with no network
        assert (paper_report / ref).is_file(), ref
    md = (paper_report / "report.md").read_text()
    for ref in re.findall(r"\]\((figures/[^)]+)\)", md):
        assert (paper_report / ref).is_file(), ref


EVIL = "<script>alert(1)</script>"


@pytest.fixture(scope="module")
def evil_report(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("evil")
    shape_file = d / "evil.json"
    shape_file.write_text(
        json.dumps(
            {
                "name": EVIL,
                "kind": "polygon",
                "vertices": [[0, 0], [3, 0], [3, 2], [0, 2]],
                "start": 1.0,
            }
        )
    )
    out = d / "report"
    a = analyse(shape_file, [30.0], samples=40, methods=["dual", "closed_form"])
    write_report([a], out)
    return out


def test_names_from_input_files_are_escaped(evil_report):
    page = (evil_report / "index.html").read_text()
    assert EVIL not in page
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in page
    md = (evil_report / "report.md").read_text()
    assert EVIL not in md


def test_interrupted_run_leaves_no_half_report(tmp_path, monkeypatch):
    from dualgrasp.report import figures

    a = analyse("square", [30.0], samples=20, methods=["dual", "closed_form"])
    out = tmp_path / "rep"
    write_report([a], out)
    before = sorted(p.relative_to(out).as_posix() for p in out.rglob("*"))

    def boom(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "metrics_scatter", boom)
    with pytest.raises(KeyboardInterrupt):
        write_report([a], out)
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*")) == before
    assert [p.name for p in tmp_path.iterdir()] == ["rep"]
    with pytest.raises(KeyboardInterrupt):
        write_report([a], tmp_path / "new")
    assert not (tmp_path / "new").exists()


def test_report_cli_and_errors(cli, tmp_path):
    out = tmp_path / "r"
    r = cli(
        "report",
        "L-shape",
        "comb",
        "--angle",
        "45",
        "--samples",
        "40",
        "--methods",
        "dual,closed_form,lp",
        "--out",
        out,
        "--quiet",
    )
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert [x["name"] for x in s["shapes"]] == ["L-shape", "comb"]
    assert "orientation" in s["causes_present"]
    assert "orientation" in (out / "index.html").read_text()
    bad = cli("report", "nosuch", "--angle", "30", "--out", tmp_path / "x")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()
    no_angle = cli("report", "square", "--out", tmp_path / "y")
    assert no_angle.returncode == 2


def test_demo_runs_with_no_arguments_and_prints_the_paper_beside_ours(cli, tmp_path):
    r = cli(cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "reports" / "paper" / "index.html").is_file()
    out = r.stdout
    assert "0.3808" in out and "0.3765" in out and "7.62" in out and "-1.1%" in out


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


CHROME_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--allow-file-access-from-files", "--virtual-time-budget=15000",
]  # fmt: skip


@pytest.mark.skipif(
    _chromium() is None, reason="no headless Chromium on this machine (Debian package chromium)"
)
def test_page_in_headless_chromium(paper_report, evil_report, tmp_path):
    browser = _chromium()
    page = (paper_report / "index.html").resolve().as_uri()
    profile = tmp_path / "profile"
    dom = subprocess.run(
        [browser, *CHROME_FLAGS, f"--user-data-dir={profile}", "--dump-dom", page],
        capture_output=True, text=True, timeout=120,
    ).stdout  # fmt: skip
    total = re.search(r'data-images-total="(\d+)"', dom)
    loaded = re.search(r'data-images-loaded="(\d+)"', dom)
    assert total and loaded, "the page's load check did not run"
    assert int(total.group(1)) >= 10
    assert loaded.group(1) == total.group(1), "an image did not load"
    assert 'class="summary"' in dom and "0.3808" in dom
    shot = Path(__file__).resolve().parents[1] / "reports" / "screenshots"
    shot.mkdir(parents=True, exist_ok=True)
    subprocess.run(
        [browser, *CHROME_FLAGS, f"--user-data-dir={profile}", f"--screenshot={shot / 'paper-report.png'}", "--window-size=1280,2400", page],
        capture_output=True, timeout=120,
    )  # fmt: skip
    assert (shot / "paper-report.png").stat().st_size > 10_000
    # The hostile name is shown as text, and no script of its own ran.
    evil_dom = subprocess.run(
        [browser, *CHROME_FLAGS, f"--user-data-dir={profile}", "--dump-dom", (evil_report / "index.html").resolve().as_uri()],
        capture_output=True, text=True, timeout=120,
    ).stdout  # fmt: skip
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in evil_dom


def test_report_has_a_section_per_audited_method(tmp_path):
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    try:
        from examples.flawed import sign_blind
    finally:
        sys.path.pop(0)
    a = analyse(
        "comb",
        [30.0],
        samples=40,
        methods={"sb": sign_blind.force_closure, "closed_form": None, "dual": None},
    )
    out = tmp_path / "audit"
    summary = write_report([a], out)
    au = summary["shapes"][0]["angles"][0]["audited"]["sb"]
    assert au["pattern"] == "sign-blind" and au["explained"] == 1.0
    page = (out / "index.html").read_text()
    assert 'Audited method: <span class="method-name">sb</span>' in page
    assert any("audit" in p.name for p in (out / "figures").iterdir())
    md = (out / "report.md").read_text()
    assert "#### Audited method: sb" in md and "Diagnosis: **sign-blind**" in md


def test_report_from_audit_results(cli, tmp_path):
    results = tmp_path / "results"
    r = cli(
        "audit",
        "square",
        "comb",
        "--angle",
        "30",
        "--samples",
        "30",
        "--methods",
        "dual,closed_form",
        "--out",
        results,
        "--workers",
        "1",
    )
    assert r.returncode == 0, r.stderr
    out = tmp_path / "audit-report"
    r2 = cli("report", "--from", results, "--out", out)
    assert r2.returncode == 0, r2.stderr
    s = json.loads((out / "summary.json").read_text())
    text = json.dumps(s)
    assert "comb" in text and "square" in text
    assert (out / "index.html").is_file() and (out / "report.md").is_file()
    both = cli("report", "square", "--from", results, "--out", tmp_path / "z")
    assert both.returncode == 2
