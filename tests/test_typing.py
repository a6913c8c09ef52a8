"""The core modules type-check cleanly under mypy with the project's configuration."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PYPROJECT = REPO / "pyproject.toml"

#: The core of the library: geometry, the dual test and GSI, the closure programs and
#: the cross-check that compares them. Every one must stay free of mypy errors.
CORE = (
    "src/dualgrasp/geometry",
    "src/dualgrasp/dual",
    "src/dualgrasp/closure",
    "src/dualgrasp/compare/crosscheck.py",
    "src/dualgrasp/compare/classify.py",
    "src/dualgrasp/methods/base.py",
    "src/dualgrasp/methods/registry.py",
    "src/dualgrasp/config.py",
    "src/dualgrasp/_jit.py",
)


def test_core_modules_have_no_mypy_errors(request: pytest.FixtureRequest) -> None:
    try:
        from mypy import api
    except ImportError:
        pytest.skip("mypy is not installed (pip install -e '.[test]' to get it)")
    paths = [REPO / p for p in CORE]
    missing = [str(p) for p in paths if not p.exists()]
    if missing or not PYPROJECT.is_file():
        pytest.skip(f"not run from a source checkout (missing: {missing or [str(PYPROJECT)]})")
    # A persistent cache under .pytest_cache keeps reruns fast; mypy's cache is incremental.
    plugin_cache = getattr(request.config, "cache", None)  # absent under -p no:cacheprovider
    cache = plugin_cache.mkdir("mypy") if plugin_cache is not None else None
    args = ["--config-file", str(PYPROJECT), "--no-error-summary", "--hide-error-context"]
    if cache is not None:
        args += ["--cache-dir", str(cache)]
    stdout, stderr, status = api.run([*args, *map(str, paths)])
    errors = [line for line in stdout.splitlines() if ": error:" in line]
    assert status == 0 and not errors, (
        f"mypy exit status {status}, {len(errors)} error(s):\n{stdout}{stderr}"
    )
