"""Compiled loop kernels: the one place numba's settings live.

A hot formula is written once, as a plain loop over pairs in a function decorated with
:func:`kernel`; the public, vectorised function beside it (``segments_intersect``,
``line_to_point``, ...) checks and broadcasts its arguments and calls the kernel.

A kernel runs in one of two ways, with the same source and the same values bit for bit:

- **interpreted**, as the plain Python function, while the arrays it has been given in this
  process hold at most :data:`dualgrasp.config.KERNEL_INTERPRET_WORK` elements in all: a small
  job (one shape, a few hundred pairs) then never imports numba (about 0.4 s and 100 MB) nor
  reads compiled code back from disk (about 0.1 s a kernel), let alone compiles it (seconds on
  the first run after an install);
- **compiled** by numba from the first call past that budget on (or read back from its
  on-disk cache), for the rest of the process.

A call with no array among its arguments (a scalar helper, called from an interpreted
kernel: a compiled one has its helpers inlined) is always interpreted, and an interpreted
kernel calls every kernel it calls interpreted, even one compiled already: compiled code
returns Python floats, on which ``1.0 / 0.0`` raises instead of giving inf.
``DUALGRASP_JIT=always`` compiles on the first call (the behaviour before the budget);
``NUMBA_DISABLE_JIT=1``, numba's own switch, interprets every call (a debugger, coverage).
The tests replay every kernel call of a corpus of jobs both ways and compare the outputs
bit for bit (tests/test_jit.py).

The settings, and why:

- ``nopython`` and ``nogil``: a kernel holds no Python object and releases the GIL, so the
  cross-checker's slices run on every core at once (:mod:`dualgrasp._slices`).
- ``error_model="numpy"``: ``x / 0`` gives inf or NaN, as numpy does, instead of raising
  ``ZeroDivisionError``.
- no ``fastmath``: every operation is IEEE arithmetic in the order written, with no
  reassociation and no fused multiply-add, so a kernel's values are those of the numpy
  expressions it replaced, bit for bit. Only ``+ - * /``, comparisons, ``abs``, ``min``,
  ``max``, ``np.sqrt``, ``np.hypot`` and libm's trigonometry (``math.atan2``, ``math.atan``,
  ``math.tan``: CPython's ``math`` calls libm too) go into kernels. numpy's own ``tan``,
  ``arctan`` and ``arctan2`` are libm's on CPUs without AVX-512 and SIMD code that differs in
  the last bit on CPUs with it: where values must stay those of a numpy expression (the
  closed form's chord angles), those functions stay in numpy. ``np.hypot``, not ``math.hypot``: numba and numpy both call libm's
  ``hypot``, while CPython's ``math.hypot`` has its own algorithm (it differs from libm's in
  the last bit on about 1 pair in 400), so only ``np.hypot`` gives the same value
  interpreted and compiled; ``np.sqrt``, not ``math.sqrt``, for the same reason as
  ``error_model``: on numpy scalars, ``x / 0`` and ``sqrt(-1)`` give inf and NaN instead of
  raising, as compiled code does.
- ``cache=True``: compiled code is kept on disk, so only the first process after an install
  compiles (a few seconds). numba checks only the calling function's own file before it
  reuses a compiled kernel, while a kernel inlines the kernels it calls from other modules
  and freezes the module constants it reads (many of them ``config``'s); so the cache lives
  in a directory named after a digest of every source file that defines a kernel and of
  every file of the package those import (:func:`source_digest`, :func:`cache_dir`), and an
  edit to any of them compiles everything afresh.

Set ``NUMBA_DISABLE_JIT=1`` to run the kernels as plain Python (a debugger, coverage).

Examples
--------
>>> import numpy as np
>>> @kernel
... def _twice(x, out):
...     for k in range(len(x)):
...         out[k] = 2.0 * x[k]
>>> out = np.empty(3)
>>> _twice(np.arange(3.0), out)
>>> out.tolist()
[0.0, 2.0, 4.0]
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
import tempfile
import threading
import types
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.config import KERNEL_INTERPRET_WORK

__all__ = [
    "kernel",
    "OPTIONS",
    "cache_dir",
    "source_digest",
    "package_imports",
    "nan_max",
    "nan_min",
]

#: numba options of every kernel (see the module's docstring).
OPTIONS: dict[str, Any] = {
    "nopython": True,
    "nogil": True,
    "cache": True,
    "error_model": "numpy",
    "fastmath": False,
}

# Two slices' threads must not compile the same kernel at once; re-entrant, since compiling a
# kernel compiles the kernels it calls.
_LOCK = threading.RLock()


class _Kernel:
    """A function compiled by numba on its first call (see :func:`kernel`)."""

    def __init__(self, fn: Callable[..., Any], options: dict[str, Any]) -> None:
        functools.update_wrapper(self, fn)
        self.py_func = fn
        self._options = options
        self._compiled: Callable[..., Any] | None = None
        # Elements of the arrays interpreted so far (see the module's docstring). Threads may
        # race on it: a call more or fewer interpreted changes no value.
        self._interpreted = 0

    def compiled(self) -> Callable[..., Any]:
        """The numba dispatcher (compiling on first use)."""
        if self._compiled is None:
            with _LOCK:
                if self._compiled is None:
                    import numba  # lazy: about 0.4 s, paid only by commands that compute
                    from numba.core import config

                    where = cache_dir()
                    # A function without a source file (a notebook's, a doctest's) has no
                    # place for a cache: compiled afresh in each process.
                    on_disk = os.path.isfile(self.py_func.__code__.co_filename)
                    options = dict(self._options, cache=self._options["cache"] and on_disk and where is not None)  # fmt: skip
                    saved = config.CACHE_DIR
                    try:  # numba picks the cache's place when the dispatcher is made
                        config.CACHE_DIR = where or saved
                        self._compiled = numba.jit(**options)(self._linked(compiled=True))
                    finally:
                        config.CACHE_DIR = saved
        return self._compiled

    def _linked(self, compiled: bool) -> Callable[..., Any]:
        # The function with the kernels it calls bound to their compiled forms (numba can
        # call a dispatcher, not this wrapper) or, interpreted, to their plain Python forms
        # (bound likewise): a kernel run as Python never calls compiled code, whose floats
        # are Python's (1.0 / 0.0 raises) where an interpreted kernel's are numpy's. The
        # module's own names are left alone.
        fn = self.py_func
        names = {n: v for n, v in fn.__globals__.items() if n in fn.__code__.co_names}
        kernels = {n: v for n, v in names.items() if isinstance(v, _Kernel) and v is not self}
        if not kernels:
            return fn
        callees = {n: (v.compiled() if compiled else v._linked(compiled=False)) for n, v in kernels.items()}  # fmt: skip
        linked = types.FunctionType(fn.__code__, {**fn.__globals__, **callees}, fn.__name__, fn.__defaults__, fn.__closure__)  # fmt: skip
        linked.__qualname__, linked.__module__ = fn.__qualname__, fn.__module__
        return linked

    def __call__(self, *args: Any) -> Any:
        work = [a.size for a in args if isinstance(a, np.ndarray)]
        if not work:
            # A scalar helper called from an interpreted kernel (a compiled one has it inlined).
            return self.py_func(*args)
        compiled = self._compiled
        if compiled is not None:
            return compiled(*args)
        if self._interprets(sum(work)):
            # error_model="numpy" (x / 0 is inf or NaN, silently), as compiled.
            with np.errstate(all="ignore"):
                return self._linked(compiled=False)(*args)
        return self.compiled()(*args)

    def _interprets(self, work: int) -> bool:
        """Whether a call on arrays of ``work`` elements runs as plain Python: the budget of
        the module's docstring, and its two switches."""
        if os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0"):
            return True
        if os.environ.get("DUALGRASP_JIT") == "always":
            return False
        total = self._interpreted + work
        if total > KERNEL_INTERPRET_WORK:
            return False
        self._interpreted = total
        return True

    def __repr__(self) -> str:
        return f"<kernel {self.py_func.__module__}.{self.py_func.__qualname__}>"


def kernel(fn: Callable[..., Any] | None = None, *, inline: bool = False) -> Any:
    """Mark ``fn`` (a loop over arrays, no Python objects) as a compiled kernel.

    A kernel may call another (a scalar helper, say): the callee is compiled first and
    bound in the caller's compiled code, where LLVM inlines it if it is small enough.

    Parameters
    ----------
    fn : callable
        The loop, written in the subset of Python numba compiles.
    inline : bool
        Have numba compile the kernel into the code of each kernel that calls it
        (``inline="always"``) instead of leaving LLVM to decide: for a one-pair step too
        large for LLVM's inliner that a hot loop calls once per pair (``@kernel(inline=True)``).

    Returns
    -------
    callable
        Calls ``fn``, interpreted or compiled (see the module's docstring); ``.py_func`` is
        the plain function.
    """
    options = {**OPTIONS, "inline": "always"} if inline else OPTIONS
    if fn is None:
        return lambda f: _Kernel(f, options)
    return _Kernel(fn, options)


@functools.lru_cache(maxsize=1)
def cache_dir() -> str | None:
    """The directory of the compiled kernels, or None when no place can be written.

    ``kernels-<digest>`` where the digest covers every source file of the package that
    defines a kernel; under ``$NUMBA_CACHE_DIR`` when it is set, else the package's own
    ``__pycache__``, else ``$XDG_CACHE_HOME/dualgrasp`` (``~/.cache/dualgrasp``).

    Examples
    --------
    >>> d = cache_dir()
    >>> d is None or "kernels-" in d
    True
    """
    package = Path(__file__).resolve().parent
    name = f"kernels-{source_digest(package)}"
    user = os.environ.get("NUMBA_CACHE_DIR")
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    places = [Path(user)] if user else [package / "__pycache__", Path(xdg) / "dualgrasp"]
    for base in places:
        target = base / name
        try:
            target.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryFile(dir=target):
                pass
        except OSError:
            continue
        return str(target)
    return None


def source_digest(root: Path) -> str:
    """16 hex digits of SHA-256 over every ``.py`` file under ``root`` (the package's folder)
    that defines a kernel, and over every file of the package such a file imports
    (``from dualgrasp.x import ...``, ``import dualgrasp.x``): the constants a kernel freezes
    come from its module's imports, as ``config``'s tolerances do.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = (Path(d) / "a.py").write_text("from dualgrasp.c import TOL\\n@kernel\\ndef f(x): ...")
    ...     _ = (Path(d) / "c.py").write_text("TOL = 1e-9")
    ...     before = source_digest(Path(d))
    ...     _ = (Path(d) / "b.py").write_text("x = 1")  # no kernel, not imported: no change
    ...     same = source_digest(Path(d)) == before
    ...     _ = (Path(d) / "c.py").write_text("TOL = 1e-6")  # a constant a kernel reads
    ...     changed = source_digest(Path(d)) != before
    ...     _ = (Path(d) / "a.py").write_text("from dualgrasp.c import TOL\\n@kernel\\ndef f(y): ...")
    ...     same, changed, source_digest(Path(d)) != before
    (True, True, True)
    """
    texts = {path.relative_to(root).as_posix(): path.read_bytes() for path in sorted(root.rglob("*.py"))}  # fmt: skip
    kernels = {file for file, text in texts.items() if b"@kernel" in text}
    covered = kernels.union(*package_imports(root, kernels).values())
    digest = hashlib.sha256()
    for file in sorted(covered):
        digest.update(file.encode() + b"\0" + texts[file] + b"\0")
    return digest.hexdigest()[:16]


def package_imports(root: Path, files: Iterable[str] | None = None) -> dict[str, set[str]]:
    """The package's files that each of ``files`` imports (paths relative to ``root``, the
    package's folder; all of its files by default): ``from m import x`` counts m, and m.x
    where that is a module; ``import a.b`` counts a and a.b; relative and function-local
    imports count too. A package's ``__init__`` that an import merely runs on the way binds
    nothing in the importer, so it is not counted.

    The one reading of the package's imports: :func:`source_digest` (what a kernel can
    freeze) and :func:`dualgrasp.verify.faults.stale_files` (what an edit can reach).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     (Path(d) / "g").mkdir()
    ...     for name in ("a.py", "c.py", "g/__init__.py", "g/s.py"):
    ...         _ = (Path(d) / name).write_text("")
    ...     _ = (Path(d) / "a.py").write_text("from dualgrasp.g import s\\nfrom .c import X")
    ...     sorted(package_imports(Path(d), ["a.py"])["a.py"])
    ['c.py', 'g/__init__.py', 'g/s.py']
    """
    known = {p.relative_to(root).as_posix() for p in root.rglob("*.py")}

    def file_of(parts: list[str]) -> str | None:
        for cand in ("/".join(parts) + ".py", "/".join([*parts, "__init__.py"])):
            if cand.lstrip("/") in known:
                return cand.lstrip("/")
        return None

    graph: dict[str, set[str]] = {}
    for file in sorted(known if files is None else files):
        package = file.removesuffix(".py").split("/")[:-1]  # an __init__'s is its own folder
        names: list[list[str]] = []
        for node in ast.walk(ast.parse((root / file).read_bytes())):
            if isinstance(node, ast.Import):  # `import a.b.c` reaches c through a and a.b
                for alias in node.names:
                    parts = alias.name.split(".")
                    names += [parts[:k] for k in range(1, len(parts) + 1)]
            elif isinstance(node, ast.ImportFrom):  # `from m import x`: m, and m.x if a module
                if node.level:
                    base = package[: len(package) - node.level + 1] + (node.module.split(".") if node.module else [])  # fmt: skip
                    base = ["dualgrasp", *base]
                else:
                    base = (node.module or "").split(".")
                names += [base] + [[*base, alias.name] for alias in node.names]
        graph[file] = {dep for parts in names if parts[0] == "dualgrasp" and (dep := file_of(parts[1:])) not in (None, file)}  # fmt: skip
    return graph


@kernel
def nan_max(a, b):
    """``max(a, b)``, NaN if either is NaN, as ``np.maximum`` (a kernel).

    Examples
    --------
    >>> nan_max(1.0, 2.0), nan_max(float("nan"), 2.0), nan_max(1.0, float("nan"))
    (2.0, nan, nan)
    """
    return a if (a >= b or a != a) else b


@kernel
def nan_min(a, b):
    """``min(a, b)``, NaN if either is NaN, as ``np.minimum`` (a kernel).

    Examples
    --------
    >>> nan_min(1.0, 2.0), nan_min(float("nan"), 2.0), nan_min(1.0, float("nan"))
    (1.0, nan, nan)
    """
    return a if (a <= b or a != a) else b
