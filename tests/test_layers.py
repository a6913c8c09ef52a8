"""The layers of ARCHITECTURE.md hold: `lint-imports` (import-linter) keeps the contract in
pyproject.toml, and breaks it on an upward import (checked on a copy of the package)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import dualgrasp

ROOT = Path(__file__).resolve().parents[1]
pytest.importorskip("importlinter")


def lint(cwd: Path, extra_path: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    if extra_path is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(extra_path), env.get("PYTHONPATH", "")])
    code = "import sys; from importlinter.cli import lint_imports_command; sys.exit(lint_imports_command())"
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)  # fmt: skip


def test_the_package_imports_only_downward():
    r = lint(ROOT)
    assert r.returncode == 0, r.stdout[-3000:]
    assert "Contracts: 1 kept, 0 broken." in r.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    # geometry reaching up into the cross-checker: the kind of import the layers forbid
    shutil.copytree(Path(dualgrasp.__file__).parent, tmp_path / "dualgrasp", ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    shapes = tmp_path / "dualgrasp" / "geometry" / "shapes.py"
    shapes.write_text(
        shapes.read_text()
        + "\n\ndef _up():\n    from dualgrasp.compare import crosscheck  # noqa\n"
    )
    r = lint(tmp_path, tmp_path)
    assert r.returncode == 1, r.stdout[-3000:]
    assert "dualgrasp.geometry is not allowed to import dualgrasp.compare" in r.stdout


@pytest.mark.parametrize(
    "old, new, name",
    [
        ("dualgrasp.verify.grasp_cases", "dualgrasp.grasps.cases", "random_grasps"),
        ("dualgrasp.report.notebook", "dualgrasp.notebook", "curve_html"),
        ("dualgrasp.report.escape", "dualgrasp._escape", "html_escape"),
    ],
)
def test_a_moved_module_keeps_its_old_name_with_a_warning(old, new, name):
    import importlib

    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=f"{old} moved to {new}"):
        module = importlib.import_module(old)
    assert getattr(module, name) is getattr(importlib.import_module(new), name)
