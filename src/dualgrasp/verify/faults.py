"""Deliberate bugs in the library, applied as edits of its source (the catalogue's entries
are in :mod:`dualgrasp.verify.fault_catalogue`; this module applies them and runs code
under them).

A cross-checker is worth what it catches. Each :class:`Fault` here is a small, realistic
bug in the paper's construction (or in the GSI, the pair enumeration every method shares,
the programs, the closed form, the geometry), written as edits of the package's source: a
copy of the package is made with the edits applied (:func:`mutated`), and the code under
test runs in a fresh interpreter that imports the copy (:func:`run_python`). So a fault
reaches the code users run, the fused kernels included (interpreted or compiled from the
edited source, which give the same values: tests/test_jit.py), and nothing in the library
looks out for it. No file of the installed package is ever edited. The verification
campaign (:mod:`dualgrasp.verify.campaign`) runs its probe under each fault and must flag
every one.

An edit names a file of the package, a snippet that must occur in it exactly once, and
its replacement: when the source moves on and a snippet no longer matches, the fault fails
loudly (:class:`FaultError`) instead of silently testing nothing.

Examples
--------
>>> f = get("line-to-point-sign")
>>> f.targets
['dualgrasp/dual/steps.py']
>>> with mutated(f) as root:
...     edited = (root / "dualgrasp" / "dual" / "steps.py").read_text()
>>> "return -mx * inv + 0.0, -my * inv + 0.0" in edited
True
>>> [f.name for f in FAULTS][:3]
['line-to-point-sign', 'swapped-cone-edges', 'translation-direction']
"""

from __future__ import annotations

import contextlib
import functools
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import threading
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path

from dualgrasp._jit import package_imports, source_digest
from dualgrasp.errors import DualGraspError

from .fault_catalogue import EQUIVALENT, FAULTS, Edit, Fault, fault_names, get

__all__ = [
    "Edit",
    "Fault",
    "FaultError",
    "FAULTS",
    "EQUIVALENT",
    "fault_names",
    "get",
    "mutated",
    "run_python",
    "compile_kernels",
    "stale_files",
]

log = logging.getLogger(__name__)

#: The exit status of a child of :func:`run_python` that imported another package than the copy.
_NOT_THE_COPY = 97
#: The package's own directory: the copy of :func:`mutated` is made from it.
PACKAGE_DIR = Path(__file__).resolve().parents[1]


class FaultError(DualGraspError):
    """A fault's edit no longer matches the package's source (the catalogue needs updating)."""


def apply(fault: Fault, root: Path, kernels_from: Path | None = None) -> None:
    """Write the package, with ``fault``'s edits, to ``root/dualgrasp``.

    Parameters
    ----------
    fault : Fault
    root : Path
    kernels_from : Path, optional
        A copy made by :func:`compile_kernels`: its compiled kernels are copied in for every
        file that the edits cannot reach (:func:`stale_files`), so the child compiles only the
        kernels the fault may change.

    Raises
    ------
    FaultError
        An edit's snippet is not in its file exactly once.
    """
    target = root / "dualgrasp"
    shutil.copytree(PACKAGE_DIR, target, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    for e in fault.edits:
        path = target / e.path
        text = path.read_text(encoding="utf-8")
        found = text.count(e.old)
        if found != 1:
            raise FaultError(f"fault {fault.name}: its edit of {e.path} matches {found} places in the source, not 1 (update the catalogue)")  # fmt: skip
        path.write_text(text.replace(e.old, e.new), encoding="utf-8")
    if kernels_from is not None:
        _seed_kernels(kernels_from / "dualgrasp", target, stale_files(fault.targets))


#: Held while the import graph is read: CPython 3.11's ``ast.parse`` is not safe in two
#: threads at once ("AST constructor recursion depth mismatch", seen with two fault probes
#: starting together), and the package's source does not change during a run.
_GRAPH_LOCK = threading.Lock()


@functools.lru_cache(maxsize=1)
def _importers() -> dict[str, frozenset[str]]:
    """File -> the package's files that import it directly (the reverse import graph)."""
    importers: dict[str, set[str]] = {}
    for file, imported in package_imports(PACKAGE_DIR).items():
        for dep in imported:
            importers.setdefault(dep, set()).add(file)
    return {k: frozenset(v) for k, v in importers.items()}


def stale_files(paths: Iterable[str]) -> set[str]:
    """The package's files whose compiled kernels may hold code of the files ``paths``.

    numba caches a kernel under its own bytecode and its own file's contents, not those of
    the kernels it calls and inlines, nor of the module constants it froze: a cached kernel
    of an unedited file could still run the code from before an edit. So an edit makes
    stale its own file and every file that imports it, directly or through others (its
    package's ``__init__`` included where a name is imported from it): the closure of the
    package's import graph, function-local imports counted.

    Parameters
    ----------
    paths : iterable of str
        Files of the package as in :attr:`Edit.path` (``"dual/construction.py"``) or as
        :attr:`Fault.targets` (``"dualgrasp/dual/construction.py"``).

    Returns
    -------
    set of str
        Paths relative to the package, as ``paths``' first form.

    Examples
    --------
    >>> stale = stale_files(["closure/closed_form.py"])
    >>> "compare/crosscheck.py" in stale, "geometry/contacts.py" in stale
    (True, False)
    """
    with _GRAPH_LOCK:  # the fault threads call this at once; the graph is parsed once
        importers = _importers()
    stale = {p.removeprefix("dualgrasp/") for p in paths}
    todo = list(stale)
    while todo:
        for file in importers.get(todo.pop(), ()):
            if file not in stale:
                stale.add(file)
                todo.append(file)
    return stale


def _seed_kernels(source: Path, target: Path, stale: set[str]) -> None:
    """numba's cache files of the fresh files (index ``.nbi``, data ``.nbc``, named
    ``<module>.<kernel>-<line>...``), from the copy ``source`` to the copy ``target``.

    Each copy keeps its kernels in ``dualgrasp/__pycache__/kernels-<digest>``
    (:func:`dualgrasp._jit.cache_dir`) and there, as numba lays a cache out, in one folder
    per source folder named after its absolute path: the files move to the folder of the
    same source folder in ``target``. Where numba's layout is not the expected one nothing
    is copied, and the child compiles everything (slower, never wrong).
    """
    try:  # numba's import is slow (only campaigns need it); its locator is not public API
        from numba.core.caching import _CacheLocator
    except ImportError:  # pragma: no cover - another numba: nothing reused, nothing wrong
        log.info("numba's cache locator moved: the faulty copies compile every kernel")
        return

    src = source / "__pycache__" / f"kernels-{source_digest(source)}"
    dst = target / "__pycache__" / f"kernels-{source_digest(target)}"
    for folder in sorted({p.parent.relative_to(source) for p in source.rglob("*.py")}):
        here = src / _CacheLocator.get_suitable_cache_subpath(str(source / folder / "x.py"))
        if not here.is_dir():
            continue
        there = dst / _CacheLocator.get_suitable_cache_subpath(str(target / folder / "x.py"))
        for f in here.iterdir():
            file = (folder / (f.name.split(".", 1)[0] + ".py")).as_posix()
            if f.suffix in (".nbi", ".nbc") and file not in stale:
                there.mkdir(parents=True, exist_ok=True)
                shutil.copy2(f, there / f.name)


@contextlib.contextmanager
def mutated(fault: Fault | str, *, kernels_from: Path | None = None) -> Iterator[Path]:
    """A copy of the package with ``fault`` applied, for a ``with`` block: the directory to
    put first on ``sys.path`` (it holds ``dualgrasp/``); removed afterwards.

    Parameters
    ----------
    fault : Fault or str
        A fault of :data:`FAULTS` or :data:`EQUIVALENT`, or its name.
    kernels_from : Path, optional
        Compiled kernels to reuse where the fault cannot reach them (see :func:`apply`).
    """
    f = get(fault) if isinstance(fault, str) else fault
    with tempfile.TemporaryDirectory(prefix=f"dualgrasp-fault-{f.name}-") as tmp:
        root = Path(tmp)
        apply(f, root, kernels_from)
        log.debug("fault %s applied to a copy in %s", f.name, root)
        yield root


def compile_kernels(root: Path, code: str, *, stdin: str | None = None, env: Mapping[str, str] | None = None, timeout: float = 900.0) -> subprocess.CompletedProcess[str]:  # fmt: skip
    """Copy the package, unedited, to ``root`` and run ``code`` there with its kernels
    compiled: the copy then seeds the faulty copies of :func:`run_python` (``kernels_from``),
    which compile only the kernels their edits may reach.

    Parameters
    ----------
    root : Path
        An empty directory (the caller removes it).
    code : str
        What the faulty copies will run (its kernels are the ones worth compiling once).
    stdin : str, optional
    env : mapping, optional
        Extra environment variables.
    timeout : float
        Seconds.

    Returns
    -------
    subprocess.CompletedProcess
    """
    apply(Fault("unedited", "the package as it is", ()), root)
    return _run_in(root, code, interpreted=False, stdin=stdin, env=env, timeout=timeout)


def run_python(
    fault: Fault | str,
    code: str,
    *,
    interpreted: bool = True,
    stdin: str | None = None,
    env: Mapping[str, str] | None = None,
    timeout: float = 900.0,
    kernels_from: Path | None = None,
) -> subprocess.CompletedProcess[str]:
    """Run ``code`` (``python -c``) in a fresh interpreter that imports the faulty copy.

    Parameters
    ----------
    fault : Fault or str
    code : str
        Python source. It runs after a check that ``dualgrasp`` is imported from the copy (the
        copy is first on the path and the working directory).
    interpreted : bool
        Run every kernel as Python (``NUMBA_DISABLE_JIT=1``): the same source, no compile.
        False compiles the edited kernels afresh (into the copy), as for large probes.
    stdin : str, optional
    env : mapping, optional
        Extra environment variables.
    timeout : float
        Seconds.
    kernels_from : Path, optional
        A copy made by :func:`compile_kernels` (running the same ``code``): its compiled
        kernels are reused wherever the edits cannot reach them (:func:`stale_files`).

    Returns
    -------
    subprocess.CompletedProcess
        Text stdout and stderr, and the exit status.

    Raises
    ------
    FaultError
        The child imported another ``dualgrasp`` than the copy (nothing of ``code`` ran).

    Examples
    --------
    >>> r = run_python("half-angle-as-full", "import dualgrasp, sys; print(dualgrasp.__file__)")
    >>> "dualgrasp-fault-half-angle-as-full" in r.stdout
    True
    """
    f = get(fault) if isinstance(fault, str) else fault
    with mutated(f, kernels_from=kernels_from) as root:
        done = _run_in(root, code, interpreted=interpreted, stdin=stdin, env=env, timeout=timeout)
    if done.returncode == _NOT_THE_COPY:
        raise FaultError(f"fault {f.name}: the child did not import the faulty copy of the package")
    return done


def _run_in(root: Path, code: str, *, interpreted: bool, stdin: str | None, env: Mapping[str, str] | None, timeout: float) -> subprocess.CompletedProcess[str]:  # fmt: skip
    """``code`` in a fresh interpreter that imports the copy in ``root``, its kernels cached
    in the copy's own ``__pycache__`` folders (numba's in-tree cache: no cache outside it is
    read or written)."""
    child = {k: v for k, v in os.environ.items() if k not in ("NUMBA_DISABLE_JIT", "DUALGRASP_JIT", "NUMBA_CACHE_DIR")}  # fmt: skip
    child.update(env or {})
    child["PYTHONPATH"] = os.pathsep.join([str(root), child.get("PYTHONPATH", "")]).rstrip(os.pathsep)  # fmt: skip
    if interpreted:
        child["NUMBA_DISABLE_JIT"] = "1"
    guard = f"import dualgrasp, sys\nif not dualgrasp.__file__.startswith({str(root)!r}):\n    sys.exit({_NOT_THE_COPY})\n"  # fmt: skip
    return subprocess.run(
        [sys.executable, "-c", guard + code], input=stdin, capture_output=True, text=True,
        env=child, cwd=root, timeout=timeout,
    )  # fmt: skip
