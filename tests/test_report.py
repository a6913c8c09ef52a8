"""Reports: files, numbers that match summary.json, escaping, atomic writing, the demo,
and the page as a browser shows it."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from browser import CHROME_FLAGS, chromium

from dualgrasp.compare.analysis import analyse
from dualgrasp.dual import paper
from dualgrasp.report import write_report


@pytest.fixture(scope="module")
def paper_report(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("rep") / "paper"
    a = analyse("paper-quadrangle", [30.0, 60.0], samples=300)
    write_report(
        [a], out, paper=paper.PAPER, paper_shape=paper.SHAPE_NAME, residual_note=paper.RESIDUAL_NOTE,
        timings=True, reproducible=False,  # both kept here, to test them (the defaults drop them)
    )  # fmt: skip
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


# Prose sections: their digits are words ("eqs. (5)-(7)", versions, the date), not results.
PROSE = ("How to read this report", "Glossary", "Provenance")


def _without_prose(md: str) -> str:
    keep, out = True, []
    for line in md.splitlines():
        if line.startswith("## "):
            keep = line[3:].strip() not in PROSE
        if keep:
            out.append(line)
    return "\n".join(out)


def test_every_number_in_report_md_is_in_summary_json(paper_report):
    md = (paper_report / "report.md").read_text()
    summary = json.loads((paper_report / "summary.json").read_text())
    known = _numbers(summary, set())
    # Figure file names are links, not numbers shown; figure and table captions are prose.
    text = re.sub(r"\]\(figures/[^)]*\)", "]", _without_prose(md))
    text = "\n".join(x for x in text.splitlines() if not x.startswith("*"))
    found = [float(x) for x in re.findall(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?", text)]
    assert found, "the report shows numbers"
    missing = sorted({x for x in found if x not in known})
    assert not missing, f"numbers in report.md not in summary.json: {missing[:10]}"


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs = []

        self.ids = set()

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v:
                self.refs.append(v)
            if k == "id":
                self.ids.add(v)


def test_no_broken_link_or_image(paper_report):
    parser = _Links()
    parser.feed((paper_report / "index.html").read_text())
    assert len(parser.refs) >= 10
    for ref in parser.refs:
        assert not ref.startswith(("http:", "https:", "//")), ref  # opens with no network
        if ref.startswith("#"):  # a name linked to its glossary entry
            assert ref[1:] in parser.ids, ref
        else:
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


@pytest.mark.slow  # kept in the slow tier to hold the default under 5 min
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


@pytest.mark.slow  # kept in the slow tier to hold the default under 5 min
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


# `dualgrasp` with no arguments reproducing the committed report byte for byte (in a fresh
# directory): tests/test_reproducible.py, under other kernels too.


def test_provenance_in_every_report_and_timings_apart(paper_report, monkeypatch):
    s = json.loads((paper_report / "summary.json").read_text())
    p = s["provenance"]
    assert p["versions"]["dualgrasp"] == s["generator"].split()[1]
    assert set(p["versions"]) >= {"numpy", "clarabel"} and p["backend"] == "direct"
    assert p["band_rad"] == 1e-7 and p["samples"] == 300 and re.match(r"\d{4}-\d\d-\d\dT", p["date"])  # fmt: skip
    # Timings: the separate key only (not in the per-angle numbers), and their own section.
    assert set(s["timings"]["shapes"][0]["angles"][0]["methods"]) == set(s["shapes"][0]["angles"][0]["check"]["methods"])  # fmt: skip
    assert "seconds" not in json.dumps(s["shapes"])
    md = (paper_report / "report.md").read_text()
    assert "## Timings" in md and "## Provenance" in md and "## Glossary" in md
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "86400")
    from dualgrasp.report.provenance import report_date

    assert report_date(reproducible=True) == "1970-01-02T00:00:00Z"


def test_key_findings_in_words_with_their_numbers(tmp_path):
    from dualgrasp.compare.analysis import findings

    a = analyse("L-shape", [45.0], samples=40, methods=["dual", "closed_form"])
    f = findings(a.angles[0])
    r = a.angles[0]
    # Independent recount from the per-pair arrays.
    assert f["gsi_positive_not_closure"] == int(
        ((r.pair_gsi > 0) & (r.check.margin_rad <= 0)).sum()
    )
    assert f["gsi_positive_not_closure"] > 0  # the L-shape is non-convex: sign-blind pairs
    write_report([a], tmp_path / "r")
    md = (tmp_path / "r" / "report.md").read_text()
    assert f"{f['gsi_positive_not_closure']} pairs have GSI > 0 but are not force closure" in md.replace("&gt;", ">")  # fmt: skip
    assert (
        f"{f['graspable_gsi_zero']} graspable pairs have GSI 0" in md
        or f["graspable_gsi_zero"] == 0
    )
    assert "translation rule" in md


_chromium = chromium  # tests/browser.py: one definition for both report test files


class _Page(HTMLParser):
    """What the acceptance checks read from a page: figures and their captions, the names
    marked as methods and causes, and the glossary's entries."""

    def __init__(self):
        super().__init__()
        self.figures, self.captions, self.names, self.defined = 0, [], set(), set()
        self._in_caption, self._name, self._in_glossary = False, None, 0
        self._stack = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "figure":
            self.figures += 1
        elif tag == "figcaption":
            self._in_caption = True
            self.captions.append("")
        cls = a.get("class") or ""
        if tag == "dl" and cls.startswith("glossary"):
            self._in_glossary += 1
        if tag == "dt" and a.get("id", "").startswith(("method-", "cause-")):
            self.defined.add(a["id"])
        if cls in ("method-name", "cause-name") and not self._in_glossary:
            self._name = ("method-" if cls == "method-name" else "cause-", "")

    def handle_endtag(self, tag):
        if tag == "figcaption":
            self._in_caption = False
        if tag == "dl" and self._in_glossary:
            self._in_glossary -= 1
        if tag in ("a", "span") and self._name is not None:
            self.names.add(self._name[0] + self._name[1])
            self._name = None

    def handle_data(self, data):
        if self._in_caption:
            self.captions[-1] += data
        if self._name is not None:
            self._name = (self._name[0], self._name[1] + data)


def _open_in_chromium(page: Path, profile: Path) -> str:
    return subprocess.run(
        [_chromium(), *CHROME_FLAGS, f"--user-data-dir={profile}", "--window-size=1280,2000", "--dump-dom", page.resolve().as_uri()],
        capture_output=True, text=True, timeout=120,
    ).stdout  # fmt: skip


@pytest.fixture(scope="module")
def audit_report(tmp_path_factory) -> Path:
    from dualgrasp.audit.run import ResultsStore, discover_inputs, make_tasks, run_task
    from dualgrasp.report.audit import write_audit_report

    root = tmp_path_factory.mktemp("audit")
    store = ResultsStore(root / "results")
    store.create()
    for t in make_tasks(discover_inputs(["square", "L-shape", "comb"]), [30.0, 60.0], samples=30, methods="dual,closed_form,lp"):  # fmt: skip
        store.write(run_task(t.to_dict()))
    write_audit_report(store.root, root / "report")
    return root / "report"


def _acceptance(dom: str) -> _Page:
    """Every image loaded, every figure captioned, nothing wider than 1280 px, and every
    method and cause named on the page defined in its glossary."""
    total = re.search(r'data-images-total="(\d+)"', dom)
    loaded = re.search(r'data-images-loaded="(\d+)"', dom)
    assert total and loaded, "the page's load check did not run"
    assert int(total.group(1)) >= 3
    assert loaded.group(1) == total.group(1), "an image did not load"
    widest = int(re.search(r'data-widest="(\d+)"', dom).group(1))
    right = int(re.search(r'data-right="(\d+)"', dom).group(1))
    assert widest <= 1280 and right <= 1280, (widest, right)
    page = _Page()
    page.feed(dom)
    assert page.figures >= 3 and len(page.captions) == page.figures
    assert all(len(c.split()) >= 12 for c in page.captions), "a caption says too little"
    assert page.names, "the page marks no method or cause"
    assert page.names <= page.defined, f"not in the glossary: {sorted(page.names - page.defined)}"
    return page


@pytest.mark.skipif(
    _chromium() is None, reason="no headless Chromium on this machine (Debian package chromium)"
)
@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_page_in_headless_chromium(paper_report, evil_report, audit_report, tmp_path):
    browser = _chromium()
    profile = tmp_path / "profile"
    dom = _open_in_chromium(paper_report / "index.html", profile)
    page = _acceptance(dom)
    assert int(re.search(r'data-images-total="(\d+)"', dom).group(1)) >= 10
    assert 'class="summary"' in dom and "0.3808" in dom
    # The glossary names every method the cross-check ran and every cause.
    summary = json.loads((paper_report / "summary.json").read_text())
    ran = summary["shapes"][0]["angles"][0]["check"]["methods"]
    assert {f"method-{m}" for m in ran} | {f"cause-{c}" for c in summary["glossary"]["causes"]} <= page.defined  # fmt: skip
    audit_page = _acceptance(_open_in_chromium(audit_report / "index.html", profile))
    assert {
        "method-dual",
        "method-closed_form",
        "method-lp",
        "cause-orientation",
    } <= audit_page.names
    shot = Path(__file__).resolve().parents[1] / "reports" / "screenshots"
    shot.mkdir(parents=True, exist_ok=True)
    subprocess.run(
        [browser, *CHROME_FLAGS, f"--user-data-dir={profile}", f"--screenshot={shot / 'paper-report.png'}", "--window-size=1280,2400", (paper_report / "index.html").resolve().as_uri()],
        capture_output=True, timeout=120,
    )  # fmt: skip
    assert (shot / "paper-report.png").stat().st_size > 10_000
    # The hostile name is shown as text, and no script of its own ran.
    evil_dom = _open_in_chromium(evil_report / "index.html", profile)
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in evil_dom


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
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
    assert (
        'Audited method: <a class="method-name" href="#method-sb">sb</a>' in page
        and 'id="method-sb"' in page
    )
    assert any("audit" in p.name for p in (out / "figures").iterdir())
    md = (out / "report.md").read_text()
    assert "#### Audited method: sb" in md and "Diagnosis: **sign-blind**" in md


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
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
