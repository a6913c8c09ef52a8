"""Shared fixtures: where the reference data lives, and a CLI runner."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import settings

# Property tests are reproducible in CI: a fixed seed and no deadline on shared machines.
settings.register_profile("ci", derandomize=True, deadline=None, max_examples=60)
settings.load_profile("ci")

REPO = Path(__file__).resolve().parents[1]
#: Values from an independent implementation, copied into the repository with their
#: provenance (tests/data/README.md): the tests never skip for want of them.
REFERENCE = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def reference_dir() -> Path:
    """The independent implementation's values (tests/data)."""
    assert REFERENCE.is_dir(), f"reference data missing from the repository: {REFERENCE}"
    return REFERENCE


class CliResult:
    def __init__(self, proc: subprocess.CompletedProcess[str]) -> None:
        self.returncode = proc.returncode
        self.stdout = proc.stdout
        self.stderr = proc.stderr

    def json(self):
        return json.loads(self.stdout)


@pytest.fixture
def cli():
    """Run ``python -m dualgrasp ARGS`` in a subprocess, as a user would."""

    def run(*args: str, cwd: Path | None = None, timeout: float = 300) -> CliResult:
        proc = subprocess.run(
            [sys.executable, "-m", "dualgrasp", *map(str, args)],
            capture_output=True, text=True, cwd=cwd, timeout=timeout,
        )  # fmt: skip
        return CliResult(proc)

    return run


#: The files that take longest, longest first (measured with ``--durations=0`` on 2 cores,
#: default and slow tiers together). pytest-xdist's ``--dist loadfile`` hands files to the
#: workers in collection order; a long file handed out last runs alone at the end while the
#: other worker idles (the slow tier's sampled campaign did, 5 of its 11 minutes).
LONGEST_FILES = (
    "test_verify.py",
    "test_write_safety.py",
    "test_audit_dask.py",
    "test_oracles.py",
    "test_report.py",
    "test_reproducible.py",
    "test_typing.py",
    "test_crosscheck.py",
)


def pytest_collection_modifyitems(config, items):
    """Collect the longest files first (the order of tests within a file is kept)."""
    rank = {name: i for i, name in enumerate(LONGEST_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))
