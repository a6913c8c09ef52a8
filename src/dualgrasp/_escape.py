"""Escaping text from input files (shape names, paths, notes, error messages) for the reports.

One function per format, used by the analysis report (:mod:`dualgrasp.report.document`)
and the audit report (:mod:`dualgrasp.report.audit`).

Examples
--------
>>> html_escape('<a href="x">&</a>')
'&lt;a href=&quot;x&quot;&gt;&amp;&lt;/a&gt;'
>>> print(md_escape("<script>alert(1)</script> | a_b ~c~ #d"))
&lt;script&gt;alert(1)&lt;/script&gt; \\| a\\_b \\~c\\~ \\#d
>>> md_escape("two\\n  lines, one space after: ")
'two lines, one space after: '
"""

from __future__ import annotations

import html
import re
from typing import Any

__all__ = ["html_escape", "md_escape"]

# What could start markup inside a line of Markdown: escapes, code, emphasis, links, table
# cells, strike-through, headings. ``<`` and ``>`` become entities instead.
_MD_SPECIAL = re.compile(r"([\\`*_\[\]|~#])")
_WHITESPACE = re.compile(r"\s+")


def html_escape(text: Any) -> str:
    """``str(text)`` with ``& < > " '`` as HTML entities (safe in text and in attributes)."""
    return html.escape(str(text), quote=True)


def md_escape(text: Any) -> str:
    """``str(text)`` safe inside a line of Markdown (a paragraph, a list item, a table cell).

    Every run of whitespace becomes one space (a newline would end a table row or a list
    item, or start a block), the characters that could start markup are backslash-escaped,
    and ``<`` and ``>`` become ``&lt;`` and ``&gt;``, so no HTML gets through in any
    Markdown dialect. Leading and trailing spaces are kept (runs of text are joined).
    """
    s = _MD_SPECIAL.sub(r"\\\1", _WHITESPACE.sub(" ", str(text)))
    return s.replace("<", "&lt;").replace(">", "&gt;")
