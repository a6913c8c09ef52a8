"""The whole package type-checks cleanly under mypy with the project's configuration."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PYPROJECT = REPO / "pyproject.toml"

#: Every module of the library (its core, the command line, the reports, the benchmark,
#: the verification campaign, the testing helpers) must stay free of mypy errors.
PACKAGE = "src/dualgrasp"


@pytest.mark.slow  # 32 s on a clean clone (no mypy cache): out of the 5-minute tier
def test_package_has_no_mypy_errors(request: pytest.FixtureRequest) -> None:
    try:
        from mypy import api
    except ImportError:
        pytest.skip("mypy is not installed (pip install -e '.[test]' to get it)")
    path = REPO / PACKAGE
    if not path.is_dir() or not PYPROJECT.is_file():
        missing = [str(p) for p in (path, PYPROJECT) if not p.exists()]
        pytest.skip(f"not run from a source checkout (missing: {missing})")
    # A persistent cache under .pytest_cache keeps reruns fast; mypy's cache is incremental.
    plugin_cache = getattr(request.config, "cache", None)  # absent under -p no:cacheprovider
    cache = plugin_cache.mkdir("mypy") if plugin_cache is not None else None
    args = ["--config-file", str(PYPROJECT), "--no-error-summary", "--hide-error-context"]
    if cache is not None:
        args += ["--cache-dir", str(cache)]
    stdout, stderr, status = api.run([*args, str(path)])
    errors = [line for line in stdout.splitlines() if ": error:" in line]
    assert status == 0 and not errors, (
        f"mypy exit status {status}, {len(errors)} error(s):\n{stdout}{stderr}"
    )
