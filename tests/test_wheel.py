"""The wheel works on its own: built from this checkout, installed into a fresh venv, run
from a directory outside the repository (slow tier: about 10 s on two cores).

The venv is made with ``--system-site-packages`` so numpy, cvxpy, clarabel, dask... come
from the environment running the tests and nothing is downloaded. That also makes the
editable install of dualgrasp (if any) visible in the venv, so the wheel is installed with
``--force-reinstall`` and every check first proves that the venv's own copy is the one
imported.

The wheel is built from a copy of the checkout's build inputs (pyproject.toml, README.md,
src/) in a temporary directory: an in-tree setuptools build would leave build/ and an
egg-info in the checkout, and a stale build/lib there could slip deleted modules into the
wheel.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import sysconfig
import tomllib
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[1]
BIN = "Scripts" if os.name == "nt" else "bin"


def _run(cmd: list[str], cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DUALGRASP_CASES")}
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def _build_requirements_missing() -> str | None:
    """Why ``pip wheel --no-build-isolation`` cannot build here, or None."""
    if not (REPO / "pyproject.toml").is_file():
        return f"not a source checkout: {REPO / 'pyproject.toml'} not found"
    if importlib.util.find_spec("setuptools") is None:
        return "setuptools is not installed (pip install 'setuptools>=68' wheel)"
    import setuptools

    major_minor = tuple(int(x) for x in setuptools.__version__.split(".")[:2])
    if major_minor < (70, 1) and importlib.util.find_spec("wheel") is None:
        # setuptools < 70.1 builds wheels through the `wheel` package (.ci/run installs it).
        return f"setuptools {setuptools.__version__} without the wheel package (pip install wheel)"
    return None


@pytest.fixture(scope="module")
def venv(tmp_path_factory) -> dict[str, Path]:
    """A wheel of this checkout installed into a fresh venv: its python and its site-packages."""
    reason = _build_requirements_missing()
    if reason:
        pytest.skip(reason)
    root = tmp_path_factory.mktemp("wheel")
    dist, env_dir, outside, source = root / "dist", root / "venv", root / "elsewhere", root / "source"  # fmt: skip
    outside.mkdir()
    source.mkdir()
    for name in ("pyproject.toml", "README.md", "setup.py", "setup.cfg", "MANIFEST.in", "LICENSE"):
        if (REPO / name).is_file():
            shutil.copy2(REPO / name, source / name)
    shutil.copytree(REPO / "src", source / "src", ignore=shutil.ignore_patterns("*.egg-info", "__pycache__", "*.pyc"))  # fmt: skip
    built = _run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(dist),
            str(source),
        ],  # fmt: skip
        cwd=outside,
    )
    assert built.returncode == 0, built.stdout[-2000:] + built.stderr[-2000:]
    (wheel,) = dist.glob("dualgrasp-*.whl")
    made = _run([sys.executable, "-m", "venv", "--system-site-packages", str(env_dir)], cwd=outside)
    assert made.returncode == 0, made.stderr[-2000:]
    python = env_dir / BIN / ("python.exe" if os.name == "nt" else "python")
    inst = _run(
        [
            str(python),
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--force-reinstall",
            "--no-index",
            str(wheel),
        ],  # fmt: skip
        cwd=outside,
    )
    assert inst.returncode == 0, inst.stdout[-2000:] + inst.stderr[-2000:]
    site = _run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd=outside)  # fmt: skip
    assert site.returncode == 0, site.stderr
    return {
        "python": python,
        "scripts": env_dir / BIN,
        "site": Path(site.stdout.strip()).resolve(),
        "root": env_dir.resolve(),
        "cwd": outside,
        "wheel": wheel,
    }


def test_the_wheel_is_built_from_this_checkout_and_carries_the_cases(venv):
    import zipfile

    names = zipfile.ZipFile(venv["wheel"]).namelist()
    assert "dualgrasp/__init__.py" in names and "dualgrasp/py.typed" in names
    assert any(n.startswith("dualgrasp/verify/cases/") and n.endswith(".json") for n in names)
    assert not any(n.startswith("tests/") for n in names)


def test_the_venv_imports_its_own_copy_not_the_checkout(venv):
    r = _run([str(venv["python"]), "-c", "import dualgrasp; print(dualgrasp.__file__)"], cwd=venv["cwd"])  # fmt: skip
    assert r.returncode == 0, r.stderr
    where = Path(r.stdout.strip()).resolve()
    assert where.is_relative_to(venv["site"]), (where, venv["site"])
    assert not where.is_relative_to(REPO)
    base = Path(sysconfig.get_paths()["purelib"]).resolve()
    assert venv["site"].is_relative_to(venv["root"]) and venv["site"] != base


def test_version_and_verify_help_from_outside_the_repository(venv):
    python, cwd = str(venv["python"]), venv["cwd"]
    r = _run([python, "-m", "dualgrasp", "--version"], cwd=cwd)
    assert r.returncode == 0, r.stderr
    version = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["version"]
    assert r.stdout.split() == ["dualgrasp", version], r.stdout
    r = _run([python, "-m", "dualgrasp", "verify", "--help"], cwd=cwd)
    assert r.returncode == 0, r.stderr
    assert "usage: dualgrasp verify" in r.stdout and "--quick" in r.stdout


def test_the_console_script_checks_a_square(venv):
    script = venv["scripts"] / ("dualgrasp.exe" if os.name == "nt" else "dualgrasp")
    assert script.exists(), f"the wheel installed no console script at {script}"
    r = _run(
        [
            str(script),
            "check",
            "square",
            "--angle",
            "30",
            "--samples",
            "20",
            "--methods",
            "dual,closed_form",
            "--json",
        ],  # fmt: skip
        cwd=venv["cwd"],
    )
    assert r.returncode == 0, r.stderr[-2000:]
    doc = json.loads(r.stdout)
    assert doc["pairs"] == 380  # 20 x 19 ordered pairs
    assert doc["unexplained"] == 0
    assert doc["samples"] == 20 and doc["half_angle_deg"] == 30


def test_the_cases_resolve_inside_the_venv(venv):
    code = (
        "import json; from dualgrasp.verify import campaign as c; d = c.cases_dir(); "
        "print(json.dumps({'dir': str(d), 'files': sorted(p.name for p in d.glob('*.json')), "
        "'cases': len(c.load_cases())}))"
    )
    r = _run([str(venv["python"]), "-c", code], cwd=venv["cwd"])
    assert r.returncode == 0, r.stderr[-2000:]
    doc = json.loads(r.stdout)
    where = Path(doc["dir"]).resolve()
    assert where.is_relative_to(venv["site"]) and where.name == "cases", where
    shipped = sorted(p.name for p in (REPO / "src" / "dualgrasp" / "verify" / "cases").glob("*.json"))  # fmt: skip
    assert doc["files"] == shipped and len(shipped) > 0
    assert doc["cases"] > 0
