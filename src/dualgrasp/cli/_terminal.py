"""What reaches the terminal: text from inputs (shape, grasp and mesh names, file names) is
printed with its control characters escaped, so a name cannot clear the screen, set the
window title, move the cursor or hide what follows.

Every command's standard output goes through :class:`SafeStream` (installed by
:func:`dualgrasp.cli.main` for the run) and every log line through :class:`SafeFormatter`.
A character that is not printable (C0 and C1 controls such as ``ESC`` and ``CSI``, a lone
surrogate, a bidirectional override) is written as a JSON escape, ``\\u001b``: readable on a
terminal, and still valid inside a JSON string, so ``--json`` output stays JSON. Newlines and
tabs pass.

Examples
--------
>>> safe_text("box\\x1b[2J\\n")
'box\\\\u001b[2J\\n'
>>> safe_text("a\\ud800b")
'a\\\\ud800b'
"""

from __future__ import annotations

import io
import logging
from typing import Any

__all__ = ["safe_text", "SafeStream", "SafeFormatter"]

_PASS = frozenset("\n\t")


def _escape(ch: str) -> str:
    code = ord(ch)
    if code <= 0xFFFF:
        return f"\\u{code:04x}"
    code -= 0x10000  # a JSON escape of a character beyond the BMP is its surrogate pair
    return f"\\u{0xD800 + (code >> 10):04x}\\u{0xDC00 + (code & 0x3FF):04x}"


def safe_text(text: str) -> str:
    """``text`` with every non-printable character but newline and tab escaped (``\\uXXXX``)."""
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() or ch in _PASS else _escape(ch) for ch in text)


class SafeStream(io.TextIOBase):
    """A text stream that writes :func:`safe_text` of what it is given to ``raw``."""

    def __init__(self, raw: Any) -> None:
        self._raw = raw

    def write(self, text: str) -> int:  # io API
        self._raw.write(safe_text(text))
        return len(text)

    def flush(self) -> None:  # io API
        self._raw.flush()

    def isatty(self) -> bool:  # io API
        try:
            return bool(getattr(self._raw, "isatty", lambda: False)())
        except ValueError:  # the stream under it was closed (a test's capture, at exit)
            return False

    @property
    def closed(self) -> bool:  # io API
        # Whoever kept a reference to this wrapper (colorama keeps sys.stdout at import)
        # sees the state of the stream under it.
        return bool(getattr(self._raw, "closed", False))

    def fileno(self) -> int:  # io API
        return int(self._raw.fileno())

    @property
    def encoding(self) -> str:  # type: ignore[override]  # io API
        return str(getattr(self._raw, "encoding", "utf-8"))

    def writable(self) -> bool:  # io API
        return True


class SafeFormatter(logging.Formatter):
    """A log formatter whose lines are :func:`safe_text` (a logged name escapes nothing)."""

    def format(self, record: logging.LogRecord) -> str:  # logging API
        return safe_text(super().format(record))
