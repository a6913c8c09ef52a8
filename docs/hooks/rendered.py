"""MkDocs hook: maths rendered with KaTeX at build time, Sphinx roles rendered as code.

The site must read correctly offline and without JavaScript, so nothing is left for the
browser to typeset:

- **Maths.** ``pymdownx.arithmatex`` (generic mode) wraps every ``$...$`` and ``$$...$$``
  of a page (and of the docstrings mkdocstrings renders) in ``<span class="arithmatex">``
  or ``<div class="arithmatex">`` holding ``\\(...\\)`` or ``\\[...\\]``. This hook hands each
  one to KaTeX (the vendored ``docs/assets/katex/katex.min.js``, run in an embedded V8 by
  ``mini-racer``, the ``docs`` extra) and puts KaTeX's HTML and MathML in its place; the
  page only needs ``docs/assets/katex/katex.min.css`` and its fonts (vendored beside it, see
  ``docs/assets/katex/PROVENANCE.md``). A formula KaTeX cannot parse fails the build.
- **Roles.** The numpy-style docstrings use Sphinx roles (``:func:`name```, ``:class:`~a.B```,
  ...), which Markdown renders as ``:func:<code>name</code>``. Each becomes a code span; a
  dotted ``dualgrasp.`` name becomes an optional cross-reference (a link where the API
  reference documents the object, a plain code span where it does not).
- **The check.** :func:`raw_markup` lists what is still raw in a built page (TeX delimiters
  outside KaTeX's output, roles). The hook runs it on every page and logs a warning for
  each hit, so ``mkdocs build --strict`` fails; ``tests/test_docs.py`` runs the same
  function on the built site and on synthetic pages.
"""

from __future__ import annotations

import html
import logging
import re
from pathlib import Path

log = logging.getLogger("mkdocs.hooks.rendered")

KATEX_JS = Path(__file__).resolve().parents[1] / "assets" / "katex" / "katex.min.js"

#: The roles the docstrings use (Sphinx's Python domain), with or without the ``py:`` prefix.
ROLES = ("func", "class", "mod", "meth", "attr", "data", "exc", "obj", "const", "ref", "term")
_ROLE_NAMES = "|".join(ROLES)

_MATH = re.compile(
    r'<(?P<tag>span|div) class="arithmatex">(?P<body>.*?)</(?P=tag)>', re.DOTALL
)
# A role as Markdown leaves it: the backticks became <code>.
_ROLE_HTML = re.compile(rf":(?:py:)?(?:{_ROLE_NAMES}):<code>(?P<target>[^<]*)</code>")


# ---- maths ---------------------------------------------------------------------------------


class _Katex:
    """KaTeX in an embedded V8, opened for one page and closed after it.

    mini-racer's context keeps a non-daemon thread: a context left open makes the Python
    process hang at exit, so every context is closed in a ``finally``.
    """

    def __enter__(self) -> _Katex:
        from py_mini_racer import MiniRacer

        self._ctx = MiniRacer()
        try:
            self._ctx.eval(KATEX_JS.read_text(encoding="utf-8"))
        except BaseException:
            self._ctx.close()
            raise
        return self

    def render(self, tex: str, display: bool) -> str:
        return str(
            self._ctx.call(
                "katex.renderToString",
                tex,
                {"displayMode": display, "throwOnError": True, "output": "htmlAndMathml"},
            )
        )

    def __exit__(self, *exc: object) -> None:
        self._ctx.close()


def _strip_delimiters(body: str) -> tuple[str, bool]:
    text = html.unescape(body).strip()
    for left, right, display in (("\\[", "\\]", True), ("\\(", "\\)", False), ("$$", "$$", True)):
        if text.startswith(left) and text.endswith(right) and len(text) >= len(left) + len(right):
            return text[len(left) : len(text) - len(right)], display
    return text, False


def render_maths(page_html: str, where: str = "page") -> str:
    """Every arithmatex element of ``page_html`` replaced by KaTeX's rendering."""
    if 'class="arithmatex"' not in page_html:
        return page_html
    errors: list[str] = []
    with _Katex() as katex:

        def one(m: re.Match[str]) -> str:
            tex, display = _strip_delimiters(m.group("body"))
            display = display or m.group("tag") == "div"
            try:
                return katex.render(tex, display)
            except Exception as exc:  # KaTeX's ParseError, through V8
                errors.append(f"{where}: KaTeX cannot render {tex[:80]!r}: {str(exc)[:200]}")
                return m.group(0)

        out = _MATH.sub(one, page_html)
    for e in errors:
        log.warning(e)
    return out


# ---- roles ---------------------------------------------------------------------------------


def render_roles(page_html: str) -> str:
    """``:func:<code>x</code>``-style roles as code spans (dotted dualgrasp names as links)."""

    def one(m: re.Match[str]) -> str:
        target = html.unescape(m.group("target")).strip()
        short = target.startswith("~")
        target = target.lstrip("~").rstrip("()")
        if target.startswith("."):
            target = target.lstrip(".")
        title = target.rsplit(".", 1)[-1] if short else target
        code = f"<code>{html.escape(title)}</code>"
        if target.startswith("dualgrasp.") and re.fullmatch(r"[\w.]+", target):
            # mkdocs-autorefs: a link when the identifier is documented, else the code span
            return f'<autoref identifier="{target}" optional>{code}</autoref>'
        return code

    return _ROLE_HTML.sub(one, page_html)


# ---- the check -----------------------------------------------------------------------------

_KATEX_BLOCK = re.compile(
    r'<span class="katex(?:-display)?">.*?</annotation></semantics></math></span>', re.DOTALL
)
_CODE = re.compile(r"<(pre|code)\b[^>]*>.*?</\1>", re.DOTALL)
_TAG = re.compile(r"<[^>]+>")
_RAW = (
    ("raw TeX \\[", re.compile(r"\\\[")),
    ("raw TeX \\(", re.compile(r"\\\(")),
    ("raw TeX $$", re.compile(r"\$\$")),
    ("unrendered maths", re.compile(r'class="arithmatex"')),
    # a role before a code span, a backtick, or a bare name (a heading's text in the TOC)
    ("raw role", re.compile(rf":(?:py:)?(?:{_ROLE_NAMES}):(?=`|<code>|&lt;code&gt;|~|[A-Za-z_])")),
)


def raw_markup(page_html: str) -> list[str]:
    """What a built page still shows raw: TeX delimiters outside KaTeX's output, an
    arithmatex element KaTeX did not replace, a Sphinx role. Code blocks and code spans are
    not read (a ``$$`` in a shell example is code, not maths); KaTeX's own TeX annotation is
    not read either. Returns one line per hit, with a little context."""
    text = _KATEX_BLOCK.sub(" ", page_html)
    hits: list[str] = []
    for name, pattern in _RAW[3:]:  # these two are read on the markup itself
        for m in pattern.finditer(text):
            hits.append(f"{name}: ...{text[max(0, m.start() - 40) : m.end() + 40]}...")
    prose = _TAG.sub(" ", _CODE.sub(" ", text))
    prose = html.unescape(prose)
    for name, pattern in _RAW[:3]:
        for m in pattern.finditer(prose):
            hits.append(f"{name}: ...{prose[max(0, m.start() - 40) : m.end() + 40]}...")
    return hits


# ---- mkdocs events -------------------------------------------------------------------------


def on_page_content(html_text: str, page, config, files) -> str:  # noqa: ANN001 - mkdocs API
    return render_maths(render_roles(html_text), where=page.file.src_uri)


def on_post_page(output: str, page, config) -> str:  # noqa: ANN001 - mkdocs API
    for hit in raw_markup(output):
        log.warning("%s: %s", page.file.src_uri, hit)
    return output
