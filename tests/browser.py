"""Headless Chromium for the report tests (Debian package ``chromium``; tests skip without it)."""

from __future__ import annotations

import shutil

#: Flags of every headless run: no network, no profile state, file access for figures.
CHROME_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--allow-file-access-from-files", "--virtual-time-budget=15000",
]  # fmt: skip


def chromium() -> str | None:
    """The path of a headless-capable Chromium, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None
