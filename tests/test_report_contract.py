"""One contract for every report (issue 30): paper, audit, compare, mesh object, mesh set.

Each report's index.html and report.md are checked by the same rules, statically (no
browser needed) and, where Chromium is installed, on the page as the browser renders it:
the findings come first, then how to read them; every figure and table has a caption; every
axis of every figure is labelled (checked on the matplotlib Figures as they are saved); a
glossary defines every method and cause named on the page; the provenance names the version,
the command, every input with its SHA-256 digest, the package versions, and the date when
one is asked for (SOURCE_DATE_EPOCH here); numbers in tables are right-aligned. The last
tests feed the checks broken pages to show that each can fail.
"""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
import sys
from contextlib import contextmanager
from html.parser import HTMLParser
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from browser import CHROME_FLAGS, chromium

from dualgrasp.compare.classify import CAUSES
from dualgrasp.methods.registry import REGISTRY

KINDS = ("paper", "audit", "compare", "mesh-object", "mesh-set")
FINDINGS = ("Verdicts of the audited methods", "Key findings")
HOW = "How to read this report"
EPOCH, EPOCH_DATE = "86400", "1970-01-02T00:00:00Z"
HEX64 = re.compile(r"\b[0-9a-f]{64}\b")
PLAIN_NUMBER = re.compile(r"^-?(\d[\d,]*(\.\d+)?|\.\d+)(e[-+]?\d+)?%?$")


# ---- the axes of every figure, checked on the Figure objects as they are saved --------------


def axes_problems(fig) -> list[str]:
    """Every visible axis with ticks must be labelled (a colour bar: its one axis)."""
    out = []
    for ax in fig.axes:
        if not ax.axison or not ax.get_visible():
            continue
        title = ax.get_title() or "untitled axes"
        if getattr(ax, "_colorbar", None) is not None:
            if not (ax.get_xlabel().strip() or ax.get_ylabel().strip()):
                out.append(f"{title}: colour bar without a label")
            continue
        for n in ("x", "y", "z") if hasattr(ax, "get_zlabel") else ("x", "y"):
            ticks = getattr(ax, f"get_{n}ticks")()
            if len(ticks) and not getattr(ax, f"get_{n}label")().strip():
                out.append(f"{title}: no {n} label")
    return out


def axis_labels(fig) -> list[str]:
    labels = []
    for ax in fig.axes:
        labels += [ax.get_xlabel(), ax.get_ylabel()] + ([ax.get_zlabel()] if hasattr(ax, "get_zlabel") else [])  # fmt: skip
    return [x for x in labels if x]


@contextmanager
def watched_figures(problems: list[str], labels: list[str]):
    """Check every Figure any report saves (files or inline PNGs all go through savefig)."""
    from matplotlib.figure import Figure

    original = Figure.savefig

    def savefig(self, *args, **kwargs):
        problems.extend(axes_problems(self))
        labels.extend(axis_labels(self))
        return original(self, *args, **kwargs)

    Figure.savefig = savefig
    try:
        yield
    finally:
        Figure.savefig = original


# ---- the reports, from small inputs ----------------------------------------------------


def _paper(out: Path, tmp: Path) -> None:
    from dualgrasp.compare.analysis import analyse
    from dualgrasp.dual import paper
    from dualgrasp.report import write_report

    a = analyse("paper-quadrangle", [30.0], samples=40)
    write_report([a], out, paper=paper.PAPER, paper_shape=paper.SHAPE_NAME, residual_note=paper.RESIDUAL_NOTE)  # fmt: skip


def _audit(out: Path, tmp: Path) -> None:
    from dualgrasp.audit.run import ResultsStore, discover_inputs, make_tasks, run_task
    from dualgrasp.report.audit import write_audit_report

    store = ResultsStore(tmp / "results")
    store.create()
    for t in make_tasks(discover_inputs(["square", "L-shape"]), [30.0, 60.0], samples=20, methods="dual,closed_form"):  # fmt: skip
        store.write(run_task(t.to_dict()))
    write_audit_report(store.root, out)


def _compare(out: Path, tmp: Path) -> None:
    from dualgrasp.cli import main

    shape = tmp / "tri.json"  # a file input: its digest must be the file's
    shape.write_text(json.dumps({"name": "tri", "vertices": [[0, 0], [3, 0], [1, 2]]}))
    assert main(["compare", str(shape), "disk", "--angle", "30", "--samples", "12", "--draws", "16", "--out", str(out)]) == 0  # fmt: skip


def _box_file(tmp: Path) -> Path:
    import trimesh

    path = tmp / "box.obj"
    trimesh.creation.box(extents=(2.0, 1.0, 0.6)).export(path)
    return path


def _mesh_object(out: Path, tmp: Path) -> None:
    from dualgrasp.cli import main

    box = _box_file(tmp)
    assert main(["mesh", "report", str(box), "--mu", "0.5", "--grasps", "12", "--out", str(out)]) == 0  # fmt: skip


def _mesh_set(out: Path, tmp: Path) -> None:
    from dualgrasp.cli import main
    from dualgrasp.mesh.audit import AuditSpec, run_audit

    box = _box_file(tmp)
    results = tmp / "results"
    run_audit(AuditSpec(objects=(str(box), "cylinder"), half_angles=(26.5651,), grasps=10, seed=0), results, scheduler="sync")  # fmt: skip
    assert main(["mesh", "report", "--from", str(results), "--out", str(out)]) == 0


BUILD = {"paper": _paper, "audit": _audit, "compare": _compare, "mesh-object": _mesh_object, "mesh-set": _mesh_set}  # fmt: skip


@pytest.fixture(scope="module", params=KINDS)
def report(request, tmp_path_factory):
    """(kind, directory, axis problems, axis labels) of one report, written with a date
    asked for (SOURCE_DATE_EPOCH)."""
    kind = request.param
    if kind.startswith("mesh"):
        pytest.importorskip("trimesh")
    tmp = tmp_path_factory.mktemp(kind)
    out = tmp / "report"
    problems: list[str] = []
    labels: list[str] = []
    mp = pytest.MonkeyPatch()
    mp.setenv("SOURCE_DATE_EPOCH", EPOCH)
    try:
        with watched_figures(problems, labels):
            BUILD[kind](out, tmp)
    finally:
        mp.undo()
    return kind, out, problems, labels


# ---- the static checks -----------------------------------------------------------------


def _known_names() -> set[str]:
    from dualgrasp.mesh.causes import MESH_CAUSES

    names = set(REGISTRY) | set(CAUSES) | set(MESH_CAUSES)
    names |= {"closed_form_2d", "socp_3d", "lp_3d", "closed_form_3d", "hard_3d"}
    return names


class Page(HTMLParser):
    """What the contract reads from a page."""

    def __init__(self):
        super().__init__()
        self.blocks: list[tuple[str, str]] = []  # (tag, text) of the body's top-level blocks
        self.figures: list[dict] = []
        self.tables: list[dict] = []
        self.marked: set[str] = set()  # names the page marks as a method or cause
        self.defined: set[str] = set()  # glossary entries (dt ids)
        self.unmarked_cell_text: list[str] = []
        self.provenance: dict[str, str] = {}
        self.style = ""
        self._stack: list[str] = []
        self._block: list | None = None
        self._mark: list | None = None
        self._in_glossary = 0
        self._cell: dict | None = None
        self._prov: list | None = None
        self._in_prov = False
        self._caption: list | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        cls = a.get("class") or ""
        if (
            tag in ("h1", "h2", "h3", "h4", "p", "ul", "table", "figure", "dl")
            and self._block is None
        ):
            self._block = [tag, "", len(self._stack)]
        if tag == "figure":
            self.figures.append({"caption": None})
        elif tag == "figcaption":
            self._caption = ["figure", ""]
        elif tag == "table":
            self.tables.append({"caption": None, "head": [], "rows": []})
        elif tag == "caption":
            self._caption = ["table", ""]
        elif tag == "tr" and self.tables:
            self.tables[-1]["rows"].append([])
        elif tag in ("td", "th") and self.tables:
            self._cell = {"tag": tag, "right": "n" in cls.split(), "text": "", "unmarked": ""}
        if tag == "dl" and cls.startswith("glossary"):
            self._in_glossary += 1
        if tag == "dl" and cls == "provenance":
            self._in_prov = True
        if tag == "dt":
            if a.get("id", "").startswith(("method-", "cause-")):
                self.defined.add(a["id"])
            if self._in_prov:
                self._prov = ["", ""]
        if cls in ("method-name", "cause-name") and not self._in_glossary:
            # the entry it names: its link's target (a name from an input may need escaping)
            self._mark = [
                "method-" if cls == "method-name" else "cause-",
                "",
                a.get("href", "")[1:],
            ]
        self._stack.append(tag)

    def handle_endtag(self, tag):
        while self._stack and self._stack[-1] != tag:
            self._stack.pop()
        if self._stack:
            self._stack.pop()
        if self._block is not None and tag == self._block[0] and len(self._stack) == self._block[2]:
            self.blocks.append((self._block[0], " ".join(self._block[1].split())))
            self._block = None
        if tag in ("figcaption", "caption") and self._caption is not None:
            target = self.figures if self._caption[0] == "figure" else self.tables
            target[-1]["caption"] = " ".join(self._caption[1].split())
            self._caption = None
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1]["rows"][-1].append(self._cell)
            if tag == "td":
                self.unmarked_cell_text.append(self._cell["unmarked"])
            self._cell = None
        if tag in ("a", "span") and self._mark is not None:
            self.marked.add(self._mark[2] or self._mark[0] + self._mark[1])
            self._mark = None
        if tag == "dl":
            if self._in_glossary:
                self._in_glossary -= 1
            self._in_prov = False
        if tag == "dd" and self._prov is not None:
            self.provenance[self._prov[0].strip()] = self._prov[1].strip()
            self._prov = None
        if tag == "dt" and self._prov is not None:
            self._prov.append("")

    def handle_data(self, data):
        if self._stack and self._stack[-1] == "style":
            self.style += data
        if self._block is not None:
            self._block[1] += data
        if self._caption is not None:
            self._caption[1] += data
        if self._cell is not None:
            self._cell["text"] += data
            if self._mark is None:
                self._cell["unmarked"] += data
        if self._mark is not None:
            self._mark[1] += data
        if self._prov is not None:
            self._prov[1 if "dd" in self._stack else 0] += data


def _anchor(text: str) -> str:
    """The id the page gives a name (any character but a letter, digit, - or _ as _hex)."""
    return "".join(ch if ch.isalnum() or ch in "-_" else f"_{ord(ch):x}" for ch in text)


def _number_columns(rows: list[list[str]]) -> list[int]:
    """Columns whose every cell is a plain number (or a dash) and at least one a number."""
    width = max((len(r) for r in rows), default=0)
    cols = []
    for c in range(width):
        cells = [r[c].strip() for r in rows if c < len(r)]
        if any(PLAIN_NUMBER.match(x) for x in cells) and all(PLAIN_NUMBER.match(x) or x == "-" for x in cells):  # fmt: skip
            cols.append(c)
    return cols


def html_problems(html: str, summary: dict) -> list[str]:
    """Everything index.html lacks of the contract (empty: it keeps it)."""
    page = Page()
    page.feed(html)
    out: list[str] = []
    # the findings first, then how to read them
    blocks = [b for b in page.blocks if b[0] != "h1"]
    if not blocks or blocks[0][0] != "h2" or blocks[0][1] not in FINDINGS:
        out.append(f"the first section is not the findings: {blocks[:1]}")
    h2 = [text for tag, text in page.blocks if tag == "h2"]
    lead = 0
    while lead < len(h2) and h2[lead] in FINDINGS:
        lead += 1
    if lead == len(h2) or h2[lead] != HOW:
        out.append(f"'{HOW}' does not follow the findings: {h2[: lead + 1]}")
    for title in ("Glossary", "Provenance"):
        if title not in h2:
            out.append(f"no {title} section")
    # captions
    if any(not f["caption"] or len(f["caption"].split()) < 12 for f in page.figures):
        out.append("a figure without a caption (or one that says too little)")
    if any(not t["caption"] or len(t["caption"].split()) < 8 for t in page.tables):
        out.append("a table without a caption")
    # the glossary defines every name on the page
    if not page.marked <= page.defined:
        out.append(f"named but not in the glossary: {sorted(page.marked - page.defined)}")
    known = _known_names()
    loose = {
        w for text in page.unmarked_cell_text for w in re.findall(r"[A-Za-z0-9_\-]+", text)
    } & known
    if loose:
        out.append(f"method or cause names in tables not linked to the glossary: {sorted(loose)}")
    methods = set((summary.get("glossary") or {}).get("methods") or {})
    if not {_anchor(f"method-{m}") for m in methods} <= page.defined:
        out.append("a method of the report is not in its glossary")
    # the provenance
    prov = page.provenance
    for key in ("date", "command", "inputs", "versions"):
        if key not in prov:
            out.append(f"provenance without {key}")
    recorded = (summary.get("provenance") or {}).get("inputs") or []
    if not recorded:
        out.append("summary.json records no inputs")
    for inp in recorded:
        if not HEX64.fullmatch(inp.get("sha256", "")) or f"sha256 {inp['sha256']}" not in prov.get(
            "inputs", ""
        ):
            out.append(f"input {inp.get('name')} without its SHA-256 on the page")
    for pkg in ("dualgrasp", "numpy", "matplotlib"):
        if not re.search(rf"\b{pkg} \d", prov.get("versions", "")):
            out.append(f"no version of {pkg}")
    # numbers right-aligned
    if not re.search(r"td\.n\s*\{[^}]*text-align:\s*right", page.style) and not re.search(r"th\.n,\s*td\.n\s*\{[^}]*text-align:\s*right", page.style):  # fmt: skip
        out.append("no right-aligned number style")
    for t in page.tables:
        body = [r for r in t["rows"] if r and all(c["tag"] == "td" for c in r)]
        for c in _number_columns([[x["text"] for x in r] for r in body]):
            if not all(r[c]["right"] for r in body if c < len(r)):
                out.append(f"a number column of the table '{(t['caption'] or '')[:30]}' is not right-aligned")  # fmt: skip
                break
    return out


def markdown_problems(md: str) -> list[str]:
    """Everything report.md lacks of the contract."""
    out = []
    lines = md.splitlines()
    h2 = [x[3:] for x in lines if x.startswith("## ")]
    first = next((x for x in lines if x.strip() and not x.startswith("# ")), "")
    if not first.startswith("## ") or first[3:] not in FINDINGS:
        out.append("report.md does not start with the findings")
    lead = 0
    while lead < len(h2) and h2[lead] in FINDINGS:
        lead += 1
    if lead == len(h2) or h2[lead] != HOW:
        out.append("report.md: how to read does not follow the findings")
    for title in ("Glossary", "Provenance"):
        if title not in h2:
            out.append(f"report.md: no {title}")
    k = 0
    while k < len(lines):
        if lines[k].startswith("![") or lines[k].startswith("Figure (in index.html)"):
            nxt = next((x for x in lines[k + 1 :] if x.strip()), "")
            if not (nxt.startswith("*") and nxt.endswith("*")):
                out.append(f"report.md: a figure without a caption: {lines[k][:40]}")
        if lines[k].startswith("|") and k + 1 < len(lines) and re.fullmatch(r"\|(-+:?\|)+", lines[k + 1]):  # fmt: skip
            delims = lines[k + 1].strip("|").split("|")
            rows, j = [], k + 2
            while j < len(lines) and lines[j].startswith("|"):
                rows.append([c.strip() for c in lines[j].strip().strip("|").split(" | ")])
                j += 1
            for c in _number_columns(rows):
                if c < len(delims) and not delims[c].endswith(":"):
                    out.append(f"report.md: number column {c} of a table is not right-aligned")
            nxt = next((x for x in lines[j:] if x.strip()), "")
            if not (nxt.startswith("*") and nxt.endswith("*")):
                out.append("report.md: a table without a caption")
            k = j
            continue
        k += 1
    return out


def _read(out: Path) -> tuple[str, str, dict]:
    return (out / "index.html").read_text(), (out / "report.md").read_text(), json.loads((out / "summary.json").read_text())  # fmt: skip


# ---- every report keeps the contract -----------------------------------------------------


def test_every_report_keeps_the_contract(report):
    kind, out, axes, labels = report
    html, md, summary = _read(out)
    assert html_problems(html, summary) == []
    assert markdown_problems(md) == []
    assert axes == [], f"{kind}: unlabelled axes {axes}"
    assert labels, f"{kind}: no figure was drawn"
    page = Page()
    page.feed(html)
    assert len(page.figures) >= 1 and len(page.tables) >= 1
    # the date appears because it was asked for (SOURCE_DATE_EPOCH), and only then
    assert summary["provenance"]["date"] == EPOCH_DATE and page.provenance["date"] == EPOCH_DATE
    assert summary["provenance"]["versions"]["dualgrasp"] in page.provenance["versions"]


def test_inputs_are_recorded_with_the_digests_of_their_bytes(report):
    kind, out, _, _ = report
    inputs = _read(out)[2]["provenance"]["inputs"]
    files = [x for x in inputs if Path(x["name"]).is_file()]
    if kind in ("compare", "mesh-object", "mesh-set"):
        assert files, f"{kind}: its file input is not recorded"
    for x in files:
        assert x["sha256"] == hashlib.sha256(Path(x["name"]).read_bytes()).hexdigest()
    if kind in ("paper", "audit"):
        assert {x["name"] for x in inputs} >= ({"paper-quadrangle"} if kind == "paper" else {"square", "L-shape"})  # fmt: skip


def test_section_planes_and_dual_spaces_are_labelled_with_units(report):
    kind, _, _, labels = report
    if kind in ("mesh-object", "mesh-set"):
        assert "x [mesh units]" in labels and "z [mesh units]" in labels
        assert any(x.startswith("u: along the closing axis") and x.endswith("[mesh units]") for x in labels)  # fmt: skip
        assert "a [1 / mesh units]" in labels and "b [1 / mesh units]" in labels
    if kind == "mesh-set":
        assert "friction-cone half-angle [deg]" in labels
    if kind == "compare":
        assert "s1: contact 1, arc length from s = 0 [length units]" in labels
        assert any("[rad]" in x for x in labels)
    if kind == "paper":
        assert "a [1 / length units]" in labels


def test_no_date_unless_asked(tmp_path, monkeypatch):
    """A reproducible report records no date (the paper's demo; a mesh report the same way)."""
    pytest.importorskip("trimesh")
    from dualgrasp.mesh.analysis import decide, grasp_geometry
    from dualgrasp.mesh.load import load_mesh
    from dualgrasp.mesh.sampling import mixed_grasps
    from dualgrasp.report.mesh import write_object_report

    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    mesh = load_mesh("box")
    geom = grasp_geometry(mesh, mixed_grasps(mesh, 6, cone=0.5, seed=0))
    s = write_object_report(tmp_path / "r", geom, [decide(geom, 30.0)], reproducible=True)
    assert s["provenance"]["date"] is None
    page = Page()
    page.feed((tmp_path / "r" / "index.html").read_text())
    assert page.provenance["date"].startswith("not recorded")
    s = write_object_report(tmp_path / "r", geom, [decide(geom, 30.0)], reproducible=False)
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", s["provenance"]["date"])


# ---- each check can fail ------------------------------------------------------------------


@pytest.fixture(scope="module")
def mesh_page(tmp_path_factory):
    pytest.importorskip("trimesh")
    tmp = tmp_path_factory.mktemp("broken")
    _mesh_object(tmp / "report", tmp)
    return _read(tmp / "report")


def _once(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


@pytest.mark.parametrize(
    "old, new, problem",
    [
        ("<figcaption>", "<figcaption hidden>x</figcaption><span>", "a figure without a caption"),
        ("<caption>", "<caption></caption><span>", "a table without a caption"),
        ("<h2>How to read this report</h2>", "<h2>Reading</h2>", "does not follow the findings"),
        ("<h2>Key findings</h2>", "<p>intro</p><h2>Key findings</h2>", "the first section is not the findings"),  # fmt: skip
        ('<dt id="method-dual">', "<dt>", "named but not in the glossary"),
        ('<td><a class="method-name" href="#method-dual">dual</a>', "<td>dual", "not linked to the glossary"),  # fmt: skip
        ('<td class="n">', "<td>", "is not right-aligned"),
        ('<dt id="provenance-inputs">inputs</dt>', "<dt>sources</dt>", "provenance without inputs"),
        ("(mesh file, sha256 ", "(mesh file, sha ", "without its SHA-256"),
        ("numpy ", "numpy? ", "no version of numpy"),
    ],
)  # fmt: skip
def test_each_html_check_can_fail(mesh_page, old, new, problem):
    html, _, summary = mesh_page
    assert html_problems(html, summary) == []
    broken = _once(html, old, new)
    assert any(problem in p for p in html_problems(broken, summary)), html_problems(broken, summary)


@pytest.mark.parametrize(
    "old, new, problem",
    [
        ("|---:|", "|---|", "is not right-aligned"),
        ("## Key findings", "## Findings", "does not start with the findings"),
        ("\n\n*The mesh (faces", "\n\nThe mesh (faces", "a figure without a caption"),
        ("\n\n*One row per friction", "\n\nOne row per friction", "a table without a caption"),
        ("## Provenance", "## Made by", "no Provenance"),
    ],
)
def test_each_markdown_check_can_fail(mesh_page, old, new, problem):
    _, md, _ = mesh_page
    assert markdown_problems(md) == []
    assert any(problem in p for p in markdown_problems(_once(md, old, new)))


def test_the_axes_check_can_fail():
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel("s [length units]")
    assert axes_problems(fig) == ["untitled axes: no y label"]
    ax.set_ylabel("GSI (dimensionless)")
    assert axes_problems(fig) == []
    ax.set_yticks([])  # an axis without ticks measures nothing: no label needed
    ax.set_ylabel("")
    assert axes_problems(fig) == []


def test_the_library_refuses_a_report_that_breaks_the_contract():
    from dualgrasp.report import document as doc

    s = {"glossary": {"methods": {}, "causes": {}}, "provenance": {}}
    ok = (lambda s: doc.findings_section([["x"]]), lambda s: doc.how_to_read_section([]), doc.glossary_section, doc.provenance_section)  # fmt: skip
    assert doc.document("t", s, ok)[0] == ("h", 1, ["t"])
    uncaptioned = lambda s: [("fig", {"svg": "a.svg", "png": "a.png"}, "a", "")]  # noqa: E731
    with pytest.raises(ValueError, match="has no caption"):
        doc.document("t", s, (*ok[:2], uncaptioned, *ok[2:]))
    with pytest.raises(ValueError, match="the first section is not the findings"):
        doc.document("t", s, (ok[1], ok[0], *ok[2:]))


# ---- in a browser ----------------------------------------------------------------------------


_chromium = chromium  # tests/browser.py: one definition for both report test files


@pytest.mark.skipif(_chromium() is None, reason="no headless Chromium on this machine (Debian package chromium)")  # fmt: skip
def test_every_report_keeps_the_contract_in_chromium(report, tmp_path):
    kind, out, _, _ = report
    _, _, summary = _read(out)
    dom = subprocess.run(
        [_chromium(), *CHROME_FLAGS, f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1280,2000", "--dump-dom", (out / "index.html").resolve().as_uri()],
        capture_output=True, text=True, timeout=180,
    ).stdout  # fmt: skip
    attrs = dict(re.findall(r'data-([a-z-]+)="(\d+)"', dom))
    assert attrs, f"{kind}: the page's load check did not run"
    assert int(attrs["images-total"]) >= 1 and attrs["images-loaded"] == attrs["images-total"], (
        attrs
    )
    assert int(attrs["widest"]) <= 1280 and int(attrs["right"]) <= 1280, attrs
    # every number in a table drawn right-aligned, as the browser computes its style
    assert int(attrs["numeric-cells"]) > 0 and attrs["misaligned"] == "0", attrs
    assert html_problems(dom, summary) == []
