"""The report contract: one document model and one renderer for every report type.

A report is a list of blocks (headings, paragraphs, tables, figures, lists, glossaries) made
by its sections from a summary dict. :func:`document` assembles them and refuses a report
that breaks the contract (:func:`contract_problems`: findings first, then how to read it,
every table and figure captioned, a glossary, the provenance); :func:`render_markdown` and
:func:`render_html` render the same blocks, escaping every piece of text
(:mod:`dualgrasp._escape`). The paper, audit, comparison and mesh reports all go through here.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from typing import Any

from dualgrasp._escape import html_escape as _h
from dualgrasp._escape import md_escape

__all__ = [
    "Run",
    "Cell",
    "Block",
    "Section",
    "FINDINGS_TITLES",
    "HOW_TO_READ_TITLE",
    "CONTRACT_READING",
    "document",
    "contract_problems",
    "findings_section",
    "how_to_read_section",
    "numeric_columns",
    "render_markdown",
    "render_html_blocks",
    "html_page",
    "render_html",
]

# A run is plain text or (style, text): style "strong", "shape-name", "method-name" (a
# method's name: the glossary defines it) or "cause-name" (likewise). A cell of a table is
# a str or a list of runs. Renderers escape every piece of text.
Run = str | tuple[str, str]
Cell = str | list[Run]
Block = tuple[Any, ...]
#: A section of the document: the summary in, its blocks out. A block is
#: ("h", level, runs) | ("p", runs, cls) | ("table", head, rows, cls, caption) |
#: ("fig", files, alt, caption) | ("ul", items, html_only) | ("dl", entries, cls) where an
#: entry is (anchor, term runs, definition runs).
Section = Callable[[dict[str, Any]], list[Block]]


#: Headings of the findings sections; the contract puts them first (the audited methods'
#: verdicts, when there are any, then the key findings), before "How to read".
FINDINGS_TITLES = ("Verdicts of the audited methods", "Key findings")
HOW_TO_READ_TITLE = "How to read this report"


def document(title: str, summary: dict[str, Any], sections: Sequence[Section]) -> list[Block]:
    """A report's blocks: the title, then each section's, checked against the contract.

    Raises
    ------
    ValueError
        The blocks break the contract (:func:`contract_problems`): a report is not written
        without its findings first, captions or glossary.

    Examples
    --------
    >>> from dualgrasp.report.document import glossary_section, provenance_section
    >>> s = {"glossary": {"methods": {}, "causes": {}}, "provenance": {}}
    >>> secs = (lambda s: findings_section([["all agree"]]), lambda s: how_to_read_section([]),
    ...         glossary_section, provenance_section)
    >>> [b[2] for b in document("t", s, secs) if b[0] == "h" and b[1] == 2]
    [['Key findings'], ['How to read this report'], ['Glossary'], ['Provenance']]
    """
    out: list[Block] = [("h", 1, [title])]
    for section in sections:
        out += section(summary)
    problems = contract_problems(out)
    if problems:
        raise ValueError("the report breaks its contract: " + "; ".join(problems))
    return out


def _text(runs: Cell) -> str:
    if isinstance(runs, str):
        return runs
    return "".join(r if isinstance(r, str) else r[1] for r in runs)


def contract_problems(blocks: Sequence[Block]) -> list[str]:
    """What a report's blocks lack of the contract every report keeps (empty: none).

    The findings first (the first section after the title), then how to read them; a
    caption on every figure and table; a glossary and the provenance.

    Examples
    --------
    >>> contract_problems([("h", 1, ["t"]), ("table", ["a"], [["1"]], "", "")])
    ['the first section is not the findings', 'a table has no caption', 'no How to read this report section', 'no Glossary section', 'no Provenance section']
    """
    out: list[str] = []
    h2 = [_text(b[2]) for b in blocks if b[0] == "h" and b[1] == 2]
    first = next((k for k, b in enumerate(blocks) if b[0] != "h" or b[1] != 1), None)
    if first is None or blocks[first][0] != "h" or _text(blocks[first][2]) not in FINDINGS_TITLES:
        out.append("the first section is not the findings")
    lead = 0
    while lead < len(h2) and h2[lead] in FINDINGS_TITLES:
        lead += 1
    for b in blocks:
        if b[0] == "fig" and not str(b[3]).strip():
            out.append(f"the figure {b[2]!r} has no caption")
        if b[0] == "table" and not str(b[4]).strip():
            out.append("a table has no caption")
    if HOW_TO_READ_TITLE not in h2:
        out.append(f"no {HOW_TO_READ_TITLE} section")
    elif lead and h2.index(HOW_TO_READ_TITLE) != lead:
        out.append(f"{HOW_TO_READ_TITLE} does not follow the findings")
    for title in ("Glossary", "Provenance"):
        if title not in h2:
            out.append(f"no {title} section")
    return out


def findings_section(*groups: Any, after: Sequence[Block] = ()) -> list[Block]:
    """The contract's first section: "Key findings", in sentences with their numbers.

    Each group is a list of items (one sentence, as runs, each) or ``(label, items)`` (a
    label paragraph before its list, e.g. the shape); ``after`` follows (a verdict, a
    warning).

    Examples
    --------
    >>> findings_section([["3 of 4 agree."]], (["square:"], [["all agree."]]))[1:]
    [('ul', [['3 of 4 agree.']], False), ('p', ['square:'], ''), ('ul', [['all agree.']], False)]
    """
    out: list[Block] = [("h", 2, ["Key findings"])]
    for g in groups:
        if isinstance(g, tuple):
            out.append(("p", list(g[0]), ""))
            g = g[1]
        out.append(("ul", [list(x) for x in g], False))
    return out + list(after)


#: What every report's "How to read" says of the parts every report has (the contract's).
CONTRACT_READING = (
    "Every figure has a caption under it saying what it shows and how to read it, and its "
    "axes say what they measure and in which unit; every table has a caption saying what "
    "its columns are, with numbers right-aligned.",
    "The glossary at the end defines every method and cause named on the page (in "
    "index.html each name links to its entry).",
    "The provenance at the end says how the report was made: the dualgrasp version, the "
    "command, every input with its SHA-256 digest, the versions of the packages that decide "
    "the numbers and figures, and the date (not recorded in a report meant to be "
    "reproducible byte for byte, unless SOURCE_DATE_EPOCH is set).",
)


def how_to_read_section(items: Sequence[str]) -> list[Block]:
    """The contract's second section: the report's own reading notes, then the contract's
    (:data:`CONTRACT_READING`)."""
    return [("h", 2, [HOW_TO_READ_TITLE]), ("ul", [[t] for t in (*items, *CONTRACT_READING)], False)]  # fmt: skip


# A number as a table shows it: 1,234 / -0.5 / 1e-07 / 12.5% / 0.42 [0.3, 0.5] / 3 (1.2%);
# its column is right-aligned (a dash or n/a is a missing number).
_NUMBER = r"[-+\u2212]?(?:\d[\d,]*(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?%?"
_NUMERIC = re.compile(rf"^{_NUMBER}(?: \[{_NUMBER}, {_NUMBER}\]| \({_NUMBER}\))?$")
_MISSING = {"-", "n/a", ""}


def numeric_columns(rows: Sequence[Sequence[Cell]]) -> list[bool]:
    """Which columns hold numbers only (right-aligned in HTML and Markdown).

    Examples
    --------
    >>> numeric_columns([["square", "1,024", "0.5 [0.4, 0.6]", "n/a"], ["disk", "7", "-", "n/a"]])
    [False, True, True, False]
    """
    width = max((len(r) for r in rows), default=0)
    out = []
    for c in range(width):
        cells = [_text(r[c]).strip() for r in rows if c < len(r)]
        out.append(any(x not in _MISSING for x in cells) and all(x in _MISSING or _NUMERIC.match(x) for x in cells))  # fmt: skip
    return out


def _md_runs(runs: Cell) -> str:
    if isinstance(runs, str):
        return md_escape(runs)
    parts = []
    for r in runs:
        if isinstance(r, str):
            parts.append(md_escape(r))
        elif r[0] == "strong":
            parts.append(f"**{md_escape(r[1])}**")
        else:
            parts.append(md_escape(r[1]))
    return "".join(parts)


def render_markdown(blocks: Sequence[Block]) -> str:
    """report.md from a report's blocks (figures as their PNG files)."""
    lines: list[str] = []
    for block in blocks:
        kind = block[0]
        if kind == "h":
            lines += ["#" * block[1] + " " + _md_runs(block[2]), ""]
        elif kind == "p":
            lines += [_md_runs(block[1]), ""]
        elif kind == "table":
            head, rows = block[1], block[2]
            right = numeric_columns(rows)
            lines.append("| " + " | ".join(md_escape(x) for x in head) + " |")
            lines.append("|" + "".join("---:|" if r else "---|" for r in right + [False] * (len(head) - len(right))))  # fmt: skip
            lines += ["| " + " | ".join(_md_runs(x) for x in r) + " |" for r in rows]
            lines += ["", f"*{md_escape(block[4])}*", ""]
        elif kind == "fig":
            files = block[1]
            if "png" in files:
                lines += [f"![{md_escape(block[2])}](figures/{files['png']})", ""]
            else:  # drawn inline in index.html only (a self-contained page)
                lines += [f"Figure (in index.html): {md_escape(block[2])}.", ""]
            lines += [f"*{md_escape(block[3])}*", ""]
        elif kind == "ul" and not block[2]:
            lines += [f"- {_md_runs(x)}" for x in block[1]] + [""]
        elif kind == "dl":
            lines += [f"- **{_md_runs(term)}**: {_md_runs(text)}" for _, term, text in block[1]] + [""]  # fmt: skip
    return "\n".join(lines)


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
table{border-collapse:collapse;margin:0.6em 0 1.2em;max-width:100%}th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:left;overflow-wrap:anywhere}
th.n,td.n{text-align:right;white-space:nowrap}
caption{caption-side:bottom;text-align:left;font-size:0.88em;color:#555;padding-top:0.3em}
th{background:#f3f3f3}img{max-width:100%;height:auto;border:1px solid #eee;margin:0.4em 0}
figure{margin:1em 0}figcaption{font-size:0.9em;color:#444;max-width:60em}
dl.glossary-methods dt,dl.glossary-causes dt,dl.provenance dt{font-weight:bold;margin-top:0.4em}dd{margin-left:1.5em;overflow-wrap:anywhere}
.method-name,.cause-name{font-family:ui-monospace,monospace;font-size:0.95em}
.note{color:#555;font-size:0.92em}.bad{color:#b00;font-weight:bold}code{background:#f5f5f5;padding:0 0.2em;overflow-wrap:anywhere}
"""

# Lets a test (or a reader's console) see that every figure loaded, how wide the page is,
# and that every number in a table is right-aligned as the browser draws it.
_LOAD_CHECK = """
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var k = 0; k < imgs.length; k++) { if (imgs[k].complete && imgs[k].naturalWidth > 0) ok++; }
  document.body.setAttribute('data-images-total', String(imgs.length));
  document.body.setAttribute('data-images-loaded', String(ok));
  // The widest element and the farthest right edge, in CSS pixels (fits a 1280 px window?).
  var all = document.body.getElementsByTagName('*'), wide = 0, right = 0;
  for (var k = 0; k < all.length; k++) {
    var r = all[k].getBoundingClientRect();
    wide = Math.max(wide, r.width); right = Math.max(right, r.right);
  }
  document.body.setAttribute('data-widest', String(Math.ceil(wide)));
  document.body.setAttribute('data-right', String(Math.ceil(Math.max(right, document.documentElement.scrollWidth))));
  var num = @NUMERIC@, cells = document.getElementsByTagName('td'), n = 0, bad = 0;
  for (var k = 0; k < cells.length; k++) {
    if (!num.test(cells[k].textContent.trim())) continue;
    n++; if (window.getComputedStyle(cells[k]).textAlign !== 'right') bad++;
  }
  document.body.setAttribute('data-numeric-cells', String(n));
  document.body.setAttribute('data-misaligned', String(bad));
});
""".replace("@NUMERIC@", f"/{_NUMERIC.pattern}/")  # the same pattern as the renderer's


def _html_runs(runs: Cell) -> str:
    if isinstance(runs, str):
        return _h(runs)
    parts = []
    for r in runs:
        if isinstance(r, str):
            parts.append(_h(r))
        elif r[0] == "strong":
            parts.append(f"<strong>{_h(r[1])}</strong>")
        elif r[0] in ("method-name", "cause-name"):
            anchor = ("method-" if r[0] == "method-name" else "cause-") + r[1]
            parts.append(f'<a class="{r[0]}" href="#{_h(_anchor(anchor))}">{_h(r[1])}</a>')
        else:
            parts.append(f'<span class="{_h(r[0])}">{_h(r[1])}</span>')
    return "".join(parts)


def _anchor(text: str) -> str:
    """An id from any text (names come from input files)."""
    return "".join(ch if ch.isalnum() or ch in "-_" else f"_{ord(ch):x}" for ch in text)


def render_html_blocks(blocks: Sequence[Block]) -> list[str]:
    """The HTML of a list of blocks (every report's page goes through here)."""
    parts = []
    for block in blocks:
        kind = block[0]
        if kind == "h":
            parts.append(f"<h{block[1]}>{_html_runs(block[2])}</h{block[1]}>")
        elif kind == "p":
            cls = f' class="{_h(block[2])}"' if block[2] else ""
            parts.append(f"<p{cls}>{_html_runs(block[1])}</p>")
        elif kind == "table":
            col_cls = [' class="n"' if right else "" for right in numeric_columns(block[2])]
            col_cls += [""] * max(0, len(block[1]) - len(col_cls), max((len(r) for r in block[2]), default=0) - len(col_cls))  # fmt: skip
            th = "".join(f"<th{col_cls[c]}>{_h(x)}</th>" for c, x in enumerate(block[1]))
            body = "".join(
                "<tr>" + "".join(f"<td{col_cls[c]}>{_html_runs(x)}</td>" for c, x in enumerate(r)) + "</tr>" for r in block[2]
            )  # fmt: skip
            cap = f"<caption>{_h(block[4])}</caption>" if block[4] else ""
            parts.append(f'<table class="{_h(block[3])}">{cap}<thead><tr>{th}</tr></thead><tbody>{body}</tbody></table>')  # fmt: skip
        elif kind == "fig":
            files, alt = block[1], block[2]
            src = files["uri"] if "uri" in files else f"figures/{files['svg']}"
            parts.append(f'<figure><img src="{_h(src)}" alt="{_h(alt)}" loading="eager"><figcaption>{_h(block[3])}</figcaption></figure>')  # fmt: skip
        elif kind == "ul":
            parts.append("<ul>" + "".join(f"<li>{_html_runs(x)}</li>" for x in block[1]) + "</ul>")
        elif kind == "dl":
            items = "".join(
                f'<dt id="{_h(_anchor(anchor))}">{_html_runs(term)}</dt><dd>{_html_runs(text)}</dd>'
                for anchor, term, text in block[1]
            )
            parts.append(f'<dl class="{_h(block[2])}">{items}</dl>')
    return parts


def html_page(title: str, body: list[str]) -> str:
    """A whole page around rendered blocks (the style and the image load check)."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_h(title)}</title>",
        f"<style>{_CSS}</style>",
        f'<script type="text/javascript">{_LOAD_CHECK}</script>',
        "</head><body>",
        *body,
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def render_html(blocks: Sequence[Block]) -> str:
    """index.html from a report's blocks (its title is the first heading's text)."""
    title = next((_text(b[2]) for b in blocks if b[0] == "h"), "dualgrasp report")
    return html_page(title, render_html_blocks(blocks))
