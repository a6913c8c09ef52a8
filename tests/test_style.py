"""The code is as ruff wants it: lint clean (an unused ``noqa`` included, RUF100) and formatted
(``ruff format``), on the package and the tests, with the configuration in pyproject.toml."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytest.importorskip("ruff", reason="ruff is not installed (pip install -e '.[test]' to get it)")
if not (ROOT / "pyproject.toml").is_file():  # pragma: no cover - an installed copy of the tests
    pytest.skip("not run from a source checkout", allow_module_level=True)


def ruff(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruff", *args, "src", "tests"], cwd=ROOT, capture_output=True, text=True, timeout=300)  # fmt: skip


def test_ruff_finds_nothing_to_fix():
    r = ruff("check", "--no-cache")
    assert r.returncode == 0, r.stdout[-3000:]


def test_ruff_format_changes_nothing():
    r = ruff("format", "--check", "--no-cache")
    assert r.returncode == 0, r.stdout[-3000:]
