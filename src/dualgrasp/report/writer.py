"""Writing a report directory atomically: readers see the old report or the new one, never half.

:func:`atomic_directory` is :func:`dualgrasp._files.atomic_directory` (the one implementation
of atomic writing, and of the rules of what an output may replace: only an empty directory
or a previous report, marked by ``.dualgrasp-output``; never the working or home directory,
``/`` or a mount point); :func:`write_documents` writes the three files every report has,
with every float of ``summary.json`` rounded once to ``config.REPORT_DIGITS`` significant
digits (:func:`rounded`), so that the bytes do not depend on the CPU's last bits.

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

import math
from pathlib import Path
from typing import Any

from dualgrasp._files import atomic_directory, json_text
from dualgrasp.config import REPORT_DIGITS

__all__ = ["atomic_directory", "rounded", "significant", "write_documents"]


def significant(x: float, digits: int) -> float:
    """A finite ``x`` rounded to ``digits`` significant digits, ``-0.0`` made ``0.0`` (the one
    rounding of every number a report states: :func:`rounded`, ``document.num``).

    Examples
    --------
    >>> significant(0.13537612345, 6), significant(-0.0, 6)
    (0.135376, 0.0)
    """
    return 0.0 if x == 0.0 else float(f"{x:.{digits}g}")


def rounded(data: Any, digits: int = REPORT_DIGITS) -> Any:
    """``data`` (JSON-ready: dicts, lists, numbers, strings) with every float rounded to
    ``digits`` significant digits and ``-0.0`` made ``0.0``; ints, bools, strings, None and
    non-finite floats pass through (:func:`~dualgrasp._files.json_text` refuses the latter).

    Examples
    --------
    >>> rounded({"p": [0.9999999759081324, -0.0, 4.884981308350689e-15], "n": 3, "ok": True})
    {'p': [0.99999998, 0.0, 4.8849813e-15], 'n': 3, 'ok': True}
    """
    if isinstance(data, bool) or data is None or isinstance(data, int | str):
        return data
    if isinstance(data, float):
        return significant(data, digits) if math.isfinite(data) else data
    if isinstance(data, dict):
        return {k: rounded(v, digits) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [rounded(v, digits) for v in data]
    return data


def write_documents(directory: Path, summary: Any, markdown: str, html: str) -> None:
    """Write ``summary.json`` (:func:`~dualgrasp._files.json_text` of :func:`rounded`),
    ``report.md`` and ``index.html`` into ``directory`` (the temporary one of
    :func:`atomic_directory`)."""
    (directory / "summary.json").write_text(json_text(rounded(summary)), encoding="utf-8")
    (directory / "report.md").write_text(markdown, encoding="utf-8")
    (directory / "index.html").write_text(html, encoding="utf-8")
