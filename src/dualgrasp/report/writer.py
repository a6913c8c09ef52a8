"""Writing a report directory atomically: readers see the old report or the new one, never half.

:func:`atomic_directory` is :func:`dualgrasp._files.atomic_directory` (the one implementation
of atomic writing, and of the rules of what an output may replace: only an empty directory
or a previous report, marked by ``.dualgrasp-output``; never the working or home directory,
``/`` or a mount point); :func:`write_documents` writes the three files every report has.

Examples
--------
>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp()) / "rep"
>>> with atomic_directory(out) as tmp:
...     write_documents(tmp, {"n": 1}, "# hi\\n", "<p>hi</p>\\n")
>>> sorted(p.name for p in out.iterdir())
['.dualgrasp-output', 'index.html', 'report.md', 'summary.json']
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from dualgrasp._files import atomic_directory, json_text

__all__ = ["atomic_directory", "write_documents"]


def write_documents(directory: Path, summary: Any, markdown: str, html: str) -> None:
    """Write ``summary.json`` (:func:`~dualgrasp._files.json_text`), ``report.md`` and
    ``index.html`` into ``directory`` (the temporary one of :func:`atomic_directory`)."""
    (directory / "summary.json").write_text(json_text(summary), encoding="utf-8")
    (directory / "report.md").write_text(markdown, encoding="utf-8")
    (directory / "index.html").write_text(html, encoding="utf-8")
