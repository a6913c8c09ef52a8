"""External force-closure methods: adapters, loading by name, and safe per-pair calling.

Any callable can join a cross-check. A **verdict** method answers per pair::

    f(p1, n1, p2, n2, mu) -> bool        # True: force closure

with ``p1, n1, p2, n2`` the two contacts' positions and unit normals as arrays of shape (2,)
(or (3,) with z = 0 for 3-D code) and ``mu`` the friction coefficient; or it takes arrays of
shape (M, 2) / (M, 3) and returns M answers (vectorised). A **metric** method returns a
float (a quality measure such as an ε), read as force closure when it is > 0. ``None`` or
NaN means "undecided".

:class:`MethodAdapter` declares the conventions of the user's code (inward or outward
normals, 2-D or 3-D contacts, the friction argument as μ, radians or degrees, verdict or
metric, vectorised or not) and calls it safely: an exception raised on one pair is caught,
counted (with the first traceback kept) and leaves that pair undecided; the audit always
completes.

Methods are named three ways:

- in Python, pass the callable (or a :class:`MethodAdapter`) to
  ``dualgrasp.crosscheck(..., methods={"mine": fn})``;
- on the command line, ``--method [NAME=]module:attr[,option...]`` or
  ``--method path/to/file.py:attr[,option...]`` (see :func:`load_method`);
- a package publishes adapters in the entry-point group ``dualgrasp.methods``::

      [project.entry-points."dualgrasp.methods"]
      mine = "mypkg.grasp:force_closure"

  and ``--method mine`` loads it. An entry point may name a :class:`MethodAdapter` (which
  carries its conventions) or a plain callable.

Examples
--------
>>> import numpy as np
>>> def squeeze(p1, n1, p2, n2, mu):
...     d = p2 - p1
...     ok1 = abs(d[0] * n1[1] - d[1] * n1[0]) < mu * (d @ n1)
...     ok2 = abs(d[0] * n2[1] - d[1] * n2[0]) < mu * -(d @ n2)
...     return bool(ok1 and ok2)
>>> out = MethodAdapter(squeeze).evaluate([[0, 0], [0, 0]], [[1, 0], [1, 0]],
...                                       [[2, 0], [2, 0]], [[-1, 0], [1, 0]], 0.5)
>>> out.verdict.tolist(), out.calls, out.errors
([1, 0], 'per-pair', 0)
>>> load_method("mine=math:hypot,metric").name, load_method("math:hypot").kind
('mine', 'verdict')
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.metadata
import importlib.util
import logging
import math
import os
import re
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import KW_ONLY, dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.errors import InputError
from dualgrasp.methods.base import EvalContext, Method, MethodVerdicts

__all__ = [
    "ENTRY_POINT_GROUP",
    "NORMALS",
    "KINDS",
    "FRICTION",
    "OPTIONS",
    "MethodAdapter",
    "MethodOutput",
    "ExternalMethod",
    "as_adapter",
    "load_method",
    "available_entry_points",
]

log = logging.getLogger(__name__)

#: The entry-point group through which packages publish methods.
ENTRY_POINT_GROUP = "dualgrasp.methods"
#: Normal conventions: the project's inward normals, or outward ones (negated before the call).
NORMALS: tuple[str, ...] = ("inward", "outward")
#: ``verdict``: the method answers yes/no; ``metric``: a quality value, yes when > 0.
KINDS: tuple[str, ...] = ("verdict", "metric")
#: What the fifth argument is: μ = tan θ, the half-angle θ in radians, or in degrees.
FRICTION: tuple[str, ...] = ("mu", "rad", "deg")
#: Options of a ``--method`` specification and the adapter field each one sets.
OPTIONS: dict[str, tuple[str, Any]] = {
    "inward": ("normals", "inward"),
    "outward": ("normals", "outward"),
    "2d": ("dims", 2),
    "3d": ("dims", 3),
    "verdict": ("kind", "verdict"),
    "metric": ("kind", "metric"),
    "vectorized": ("vectorized", True),
    "vectorised": ("vectorized", True),
    "per-pair": ("vectorized", False),
    "mu": ("friction", "mu"),
    "rad": ("friction", "rad"),
    "deg": ("friction", "deg"),
}

#: Pairs compared between a vectorised call and per-pair calls when ``vectorized=None``.
_SPOT_CHECKS = 5
#: Pairs tried per pair after an automatic vectorised call raised, to choose the call style.
_STYLE_TRIALS = 8
#: Progress is reported every this many per-pair calls.
_PROGRESS_EVERY = 2000

_NAME = re.compile(r"^[A-Za-z_][\w.\-]*$")

FloatArray = NDArray[np.float64]


class _BadResult(TypeError):
    """The user's function returned something that is not an answer."""


@dataclass(frozen=True)
class MethodAdapter:
    """A user's force-closure function and the conventions it follows.

    Parameters
    ----------
    fn : callable
        ``fn(p1, n1, p2, n2, mu)``; per pair (arrays of shape (dims,)) or vectorised over
        arrays of shape (M, dims). Returns a bool (``kind="verdict"``) or a float
        (``kind="metric"``: force closure when > 0); None or NaN: undecided.
    name : str, optional
        Name in reports; default the function's name.
    normals : {"inward", "outward"}
        The normals ``fn`` expects. dualgrasp's normals point into the shape; outward ones
        are negated before the call.
    dims : {2, 3}
        2-D contacts, or 3-D ones with z = 0 (positions and normals padded).
    vectorized : bool or None
        True: ``fn`` takes (M, dims) arrays and returns M answers; False: one pair per
        call; None (default): try the arrays, check a few pairs against per-pair calls,
        and fall back to per-pair calls if the arrays are refused or answered differently.
    kind : {"verdict", "metric"}
    friction : {"mu", "rad", "deg"}
        The fifth argument: μ (default), or the cone half-angle θ = atan μ in radians or
        degrees.
    source : str, optional
        Where the method came from (an import path, an entry point), for reports.

    Examples
    --------
    >>> a = MethodAdapter(lambda p1, n1, p2, n2, mu: True, name="yes", normals="outward")
    >>> a.name, a.normals, a.vectorized
    ('yes', 'outward', None)
    >>> MethodAdapter(len, dims=4)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: method len: dims must be 2 or 3, got 4
    """

    fn: Callable[..., Any]
    _: KW_ONLY
    name: str | None = None
    normals: str = "inward"
    dims: int = 2
    vectorized: bool | None = None
    kind: str = "verdict"
    friction: str = "mu"
    source: str | None = None

    def __post_init__(self) -> None:
        if not callable(self.fn):
            raise InputError(f"method {self.name or self.fn!r}: {self.fn!r} is not callable")
        if self.name is None:
            object.__setattr__(self, "name", _default_name(self.fn))
        label = self.name
        if not isinstance(self.name, str) or not _NAME.match(self.name):
            raise InputError(
                f"method name {self.name!r} must start with a letter or _ and contain only "
                "letters, digits, '_', '.', '-'"
            )
        if self.normals not in NORMALS:
            raise InputError(
                f"method {label}: normals must be 'inward' or 'outward', got {self.normals!r}"
            )
        if self.dims not in (2, 3) or isinstance(self.dims, bool):
            raise InputError(f"method {label}: dims must be 2 or 3, got {self.dims!r}")
        if self.vectorized not in (None, True, False):
            raise InputError(
                f"method {label}: vectorized must be True, False or None, got {self.vectorized!r}"
            )
        if self.kind not in KINDS:
            raise InputError(
                f"method {label}: kind must be 'verdict' or 'metric', got {self.kind!r}"
            )
        if self.friction not in FRICTION:
            raise InputError(
                f"method {label}: friction must be 'mu', 'rad' or 'deg', got {self.friction!r}"
            )

    def with_options(self, **changes: Any) -> MethodAdapter:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def conventions(self) -> dict[str, Any]:
        """The declared conventions, for reports."""
        return {
            "normals": self.normals,
            "dims": self.dims,
            "kind": self.kind,
            "friction": self.friction,
            "vectorized": self.vectorized,
            "source": self.source,
        }

    def friction_argument(self, mu: float) -> float:
        """The fifth argument for friction coefficient ``mu``, in the declared unit.

        Examples
        --------
        >>> round(MethodAdapter(print, friction="deg").friction_argument(1.0), 9)
        45.0
        """
        if self.friction == "mu":
            return float(mu)
        theta = math.atan(float(mu))
        return math.degrees(theta) if self.friction == "deg" else theta

    def evaluate(
        self,
        p1: ArrayLike,
        n1: ArrayLike,
        p2: ArrayLike,
        n2: ArrayLike,
        mu: float,
        *,
        progress: Callable[[str, int, int], None] | None = None,
    ) -> MethodOutput:
        """Ask the method about M pairs (positions and **inward** unit normals, (M, 2)).

        Never raises because of the user's code: exceptions and answers that are not a
        bool (or a float for a metric) are counted per pair, those pairs are undecided.

        Parameters
        ----------
        p1, n1, p2, n2 : array_like (M, 2)
            Inward normals, as everywhere in dualgrasp; converted to the declared convention.
        mu : float
            Friction coefficient μ = tan θ (converted when ``friction`` is rad/deg).
        progress : callable(name, done, total), optional
            Called during per-pair calls.

        Returns
        -------
        MethodOutput
        """
        args = _prepare_arrays(p1, n1, p2, n2, self)
        m = args[0].shape[0]
        arg = self.friction_argument(mu)
        run = _Run(self, args, arg, m, progress)
        t0 = time.perf_counter()
        run.execute()
        seconds = time.perf_counter() - t0
        return run.output(seconds)


@dataclass(frozen=True, eq=False)
class MethodOutput:
    """One external method's answers over M pairs.

    Attributes
    ----------
    name, kind : str
    verdict : int8 (M,)
        1 force closure, 0 not, -1 undecided (None/NaN returned, or the call raised).
    value : float (M,)
        The metric's value (kind ``metric``), or the verdict as 1.0 / 0.0 (NaN undecided).
    raised : bool (M,)
        Pairs on which the call raised or returned something that is not an answer.
    errors : int
        ``raised.sum()``.
    first_error : str or None
        One line: the exception type and message of the first failing pair.
    first_error_pair : int or None
        Index of that pair.
    first_traceback : str or None
        Its traceback, starting in the user's code.
    calls : str
        How the method was called: ``vectorized``, ``per-pair``, or ``vectorized, then
        per-pair`` when a vectorised call raised and the pairs were retried in smaller
        batches down to single pairs.
    seconds : float
    """

    name: str
    kind: str
    verdict: NDArray[np.int8]
    value: FloatArray
    raised: NDArray[np.bool_]
    errors: int
    first_error: str | None
    first_error_pair: int | None
    first_traceback: str | None
    calls: str
    seconds: float

    def __len__(self) -> int:
        return len(self.verdict)

    def to_dict(self) -> dict[str, Any]:
        """Counts and the first error (no per-pair arrays)."""
        v = self.verdict
        return {
            "name": self.name,
            "kind": self.kind,
            "pairs": len(v),
            "closure": int(np.count_nonzero(v == 1)),
            "no_closure": int(np.count_nonzero(v == 0)),
            "undecided": int(np.count_nonzero(v < 0)),
            "errors": self.errors,
            "first_error": self.first_error,
            "first_error_pair": self.first_error_pair,
            "first_traceback": self.first_traceback,
            "calls": self.calls,
            "seconds": float(self.seconds),
        }


# --------------------------------------------------------------------------------------
# Calling
# --------------------------------------------------------------------------------------


def _default_name(fn: Any) -> str:
    name = getattr(fn, "__name__", None) or type(fn).__name__
    name = re.sub(r"[^\w.\-]", "_", str(name))
    return name if _NAME.match(name) else f"m_{name}"


def _prepare_arrays(
    p1: ArrayLike, n1: ArrayLike, p2: ArrayLike, n2: ArrayLike, adapter: MethodAdapter
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    out = []
    m = None
    for label, value in (("p1", p1), ("n1", n1), ("p2", p2), ("n2", n2)):
        a = np.asarray(value, dtype=np.float64)
        if a.shape == (2,):
            a = a[None, :]
        if a.ndim != 2 or a.shape[1] != 2:
            raise InputError(f"{label} must have shape (M, 2), got {a.shape}")
        if m is None:
            m = a.shape[0]
        elif a.shape[0] != m:
            raise InputError(f"{label} has {a.shape[0]} rows, expected {m}")
        out.append(a)
    if adapter.normals == "outward":
        out[1], out[3] = -out[1], -out[3]
    if adapter.dims == 3:
        out = [np.concatenate([a, np.zeros((a.shape[0], 1))], axis=1) for a in out]
    # Contiguous copies: the user's code may modify its arguments in place.
    return tuple(np.ascontiguousarray(a) for a in out)  # type: ignore[return-value]


def _one(result: Any, kind: str) -> tuple[int, float]:
    """(verdict, value) of one answer; raises _BadResult for anything else."""
    if result is None:
        return -1, math.nan
    if isinstance(result, bool | np.bool_):
        v = int(bool(result))
        return v, float(v)
    try:
        a = np.asarray(result)
    except Exception as exc:  # noqa: BLE001 - any odd object is a bad answer
        raise _BadResult(f"returned {result!r}, not a {_expected(kind)}") from exc
    if a.size != 1:
        raise _BadResult(f"returned an array of shape {a.shape} for one pair, not a {_expected(kind)}")  # fmt: skip
    x = a.reshape(()).item()
    if x is None:
        return -1, math.nan
    if isinstance(x, bool):
        return int(x), float(x)
    if not isinstance(x, int | float) or isinstance(x, complex):
        raise _BadResult(f"returned {result!r}, not a {_expected(kind)}")
    x = float(x)
    if math.isnan(x):
        return -1, math.nan
    if kind == "metric":
        return int(x > 0.0), x
    if x in (0.0, 1.0):
        return int(x), x
    raise _BadResult(
        f"returned {result!r}; a verdict method returns a bool (declare kind='metric', "
        "or ',metric' on the command line, for a quality value)"
    )


def _expected(kind: str) -> str:
    return "bool (or None)" if kind == "verdict" else "float (or None)"


def _many(result: Any, m: int, kind: str) -> tuple[NDArray[np.int8], FloatArray]:
    """(verdict, value) arrays of a vectorised answer; raises _BadResult on a bad shape."""
    try:
        a = np.asarray(result)
    except Exception as exc:  # noqa: BLE001
        raise _BadResult(f"returned {type(result).__name__}, not an array of {m} answers") from exc  # fmt: skip
    if a.ndim == 0 and m == 1:
        a = a.reshape(1)
    if a.ndim == 2 and a.shape == (m, 1):
        a = a[:, 0]
    if a.shape != (m,):
        raise _BadResult(f"returned shape {a.shape} for {m} pairs, expected ({m},)")
    if a.dtype == object:
        pairs = [_one(x, kind) for x in a.tolist()]
        verdict = np.array([p[0] for p in pairs], dtype=np.int8)
        value = np.array([p[1] for p in pairs], dtype=np.float64)
        return verdict, value
    if a.dtype == bool:
        verdict = a.astype(np.int8)
        return verdict, verdict.astype(np.float64)
    if a.dtype.kind not in "iuf":
        raise _BadResult(f"returned dtype {a.dtype}, expected bool or float answers")
    x = a.astype(np.float64)
    nan = np.isnan(x)
    if kind == "metric":
        verdict = np.where(nan, -1, x > 0.0).astype(np.int8)
        return verdict, x
    bad = ~nan & (x != 0.0) & (x != 1.0)
    if bad.any():
        raise _BadResult(
            f"returned {x[bad][0]!r} for a pair; a verdict method returns bools (declare "
            "kind='metric', or ',metric' on the command line, for a quality value)"
        )
    verdict = np.where(nan, -1, x).astype(np.int8)
    return verdict, np.where(nan, np.nan, x)


class _Run:
    """Calls one adapter over M pairs, collecting answers and errors."""

    def __init__(
        self,
        adapter: MethodAdapter,
        args: tuple[FloatArray, ...],
        arg: float,
        m: int,
        progress: Callable[[str, int, int], None] | None,
    ) -> None:
        self.adapter = adapter
        self.args = args
        self.arg = arg
        self.m = m
        self.progress = progress
        self.verdict = np.full(m, -1, dtype=np.int8)
        self.value = np.full(m, np.nan)
        self.raised = np.zeros(m, dtype=bool)
        self.done = np.zeros(m, dtype=bool)
        self.first: tuple[int, str, str] | None = None
        self.calls = "per-pair"
        self._count = 0

    # -- bookkeeping -----------------------------------------------------------------
    def _fail(self, k: int, exc: BaseException) -> None:
        self.raised[k] = True
        self.done[k] = True
        self.verdict[k] = -1
        self.value[k] = np.nan
        if self.first is None:
            tb = exc.__traceback__
            # Start the traceback in the user's code, not in this module's call.
            if tb is not None and tb.tb_next is not None and tb.tb_frame.f_globals.get("__name__") == __name__:  # fmt: skip
                tb = tb.tb_next
            text = "".join(traceback.format_exception(type(exc), exc, tb))
            line = f"{type(exc).__name__}: {exc}".strip()
            self.first = (k, line, text)

    def _tick(self) -> None:
        self._count += 1
        if self.progress is not None and self._count % _PROGRESS_EVERY == 0:
            self.progress(self.adapter.name or "method", int(self.done.sum()), self.m)

    # -- call styles -----------------------------------------------------------------
    def _call_pair(self, k: int, rows: bool) -> None:
        """One pair: vectors of shape (dims,) or (rows) arrays of shape (1, dims)."""
        if rows:
            a = [x[k : k + 1] for x in self.args]
        else:
            a = [x[k].copy() for x in self.args]
        try:
            r = self.adapter.fn(a[0], a[1], a[2], a[3], self.arg)
            if rows:
                v, x = _many(r, 1, self.adapter.kind)
                v, x = int(v[0]), float(x[0])
            else:
                v, x = _one(r, self.adapter.kind)
        except Exception as exc:  # noqa: BLE001 - the user's code may raise anything
            self._fail(k, exc)
        else:
            self.verdict[k] = v
            self.value[k] = x
            self.raised[k] = False
            self.done[k] = True
        self._tick()

    def _call_block(self, idx: NDArray[np.intp]) -> bool:
        """All pairs ``idx`` in one vectorised call; False if it raised."""
        a = [x[idx] for x in self.args]
        try:
            r = self.adapter.fn(a[0], a[1], a[2], a[3], self.arg)
            v, x = _many(r, len(idx), self.adapter.kind)
        except Exception as exc:  # noqa: BLE001
            self._block_error = exc
            return False
        self.verdict[idx] = v
        self.value[idx] = x
        self.done[idx] = True
        return True

    def _bisect(self, idx: NDArray[np.intp]) -> None:
        """Vectorised calls on halves, down to single pairs, so good pairs get answers."""
        stack = [idx]
        while stack:
            block = stack.pop()
            if len(block) == 0:
                continue
            if len(block) == 1:
                self._call_pair(int(block[0]), rows=True)
                continue
            if not self._call_block(block):
                half = len(block) // 2
                stack.append(block[half:])
                stack.append(block[:half])
            elif self.progress is not None:
                self.progress(self.adapter.name or "method", int(self.done.sum()), self.m)

    def _per_pair(self, rows: bool) -> None:
        for k in np.flatnonzero(~self.done).tolist():
            self._call_pair(k, rows)

    def _spot_check_agrees(self) -> bool:
        """Do per-pair calls agree with the vectorised answers on a few pairs?"""
        picks = np.unique(np.linspace(0, self.m - 1, min(_SPOT_CHECKS, self.m)).astype(np.intp))
        for k in picks.tolist():
            a = [x[k].copy() for x in self.args]
            try:
                v, x = _one(self.adapter.fn(a[0], a[1], a[2], a[3], self.arg), self.adapter.kind)
            except Exception:  # noqa: BLE001 - a vectorised function may refuse vectors
                continue
            if v != self.verdict[k]:
                return False
            if self.adapter.kind == "metric" and not (
                (math.isnan(x) and math.isnan(self.value[k]))
                or math.isclose(x, self.value[k], rel_tol=1e-9, abs_tol=1e-12)
            ):
                return False
        return True

    def execute(self) -> None:
        m = self.m
        if m == 0:
            self.calls = "vectorized" if self.adapter.vectorized else "per-pair"
            return
        everything = np.arange(m)
        mode = self.adapter.vectorized
        if mode is False:
            self.calls = "per-pair"
            self._per_pair(rows=False)
            return
        self._block_error: BaseException | None = None
        ok = self._call_block(everything)
        if mode is True:
            if ok:
                self.calls = "vectorized"
                return
            log.info(
                "method %s: the vectorised call raised (%s); retrying in smaller batches",
                self.adapter.name,
                _one_line(self._block_error),
            )
            self.calls = "vectorized, then per-pair"
            self.done[:] = False
            self._bisect(everything)
            return
        # vectorized=None: decide from the answers.
        if ok:
            if self._spot_check_agrees():
                self.calls = "vectorized"
                return
            log.info("method %s: vectorised answers differ from per-pair ones; calling per pair", self.adapter.name)  # fmt: skip
            self.done[:] = False
            self.calls = "per-pair"
            self._per_pair(rows=False)
            return
        # The arrays were refused: per-pair vectors, unless those are refused too while
        # one-row arrays work (a vectorised function that raises on some pairs).
        self.done[:] = False
        trials = np.unique(np.linspace(0, m - 1, min(_STYLE_TRIALS, m)).astype(np.intp))
        for k in trials.tolist():
            self._call_pair(k, rows=False)
        if not self.raised[trials].all():
            self.calls = "per-pair"
            self._per_pair(rows=False)
            return
        saved = (self.first, self.raised.copy())
        self.done[trials] = False
        self.first = None
        for k in trials.tolist():
            self._call_pair(k, rows=True)
        if not self.raised[trials].all():
            self.calls = "vectorized, then per-pair"
            self.done[trials] = False
            self.first = None
            self.raised[:] = False
            self._bisect(everything)
            return
        # Nothing works: report the per-pair failures.
        self.first, self.raised = saved[0], saved[1]
        self.done[trials] = True
        self.verdict[trials] = -1
        self.calls = "per-pair"
        self._per_pair(rows=False)

    def output(self, seconds: float) -> MethodOutput:
        if self.progress is not None:
            self.progress(self.adapter.name or "method", self.m, self.m)
        k, line, text = self.first if self.first is not None else (None, None, None)
        errors = int(self.raised.sum())
        if errors:
            log.debug(
                "method %s raised on %d of %d pairs (first, pair %s: %s)",
                self.adapter.name,
                errors,
                self.m,
                k,
                line,
            )
        return MethodOutput(
            name=self.adapter.name or "method",
            kind=self.adapter.kind,
            verdict=self.verdict,
            value=self.value,
            raised=self.raised,
            errors=errors,
            first_error=line if errors else None,
            first_error_pair=k if errors else None,
            first_traceback=text if errors else None,
            calls=self.calls,
            seconds=seconds,
        )


def _one_line(exc: BaseException | None) -> str:
    if exc is None:
        return "?"
    return " ".join(f"{type(exc).__name__}: {exc}".split())


# --------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------


def available_entry_points() -> list[str]:
    """Names published in the ``dualgrasp.methods`` entry-point group, sorted."""
    return sorted({ep.name for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)})


def _from_entry_point(name: str) -> tuple[Any, str]:
    eps = [ep for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP) if ep.name == name]
    if not eps:
        known = ", ".join(available_entry_points()) or "none installed"
        raise InputError(
            f"no method {name!r} in entry-point group {ENTRY_POINT_GROUP!r} ({known}); "
            "give an import path module:attr or path/to/file.py:attr"
        )
    if len(eps) > 1:
        log.warning("entry point %s is published %d times; using %s", name, len(eps), eps[0].value)
    ep = eps[0]
    try:
        obj = ep.load()
    except Exception as exc:  # noqa: BLE001 - a broken plug-in must not crash the CLI
        raise InputError(f"entry point {name!r} ({ep.value}) failed to load: {_one_line(exc)}") from exc  # fmt: skip
    return obj, f"entry point {ENTRY_POINT_GROUP}:{name} = {ep.value}"


def _import_module(module: str, spec: str) -> Any:
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        top = module.split(".")[0]
        cwd = os.getcwd()
        if exc.name == top and cwd not in sys.path and "" not in sys.path:
            # Like uvicorn's --app-dir: code next to the user is found too.
            sys.path.append(cwd)
            try:
                return importlib.import_module(module)
            except ModuleNotFoundError:
                pass
        raise InputError(f"method {spec!r}: cannot import module {module!r} ({exc})") from exc
    except Exception as exc:  # noqa: BLE001 - the user's module may fail any way
        raise InputError(f"method {spec!r}: importing {module!r} failed: {_one_line(exc)}") from exc  # fmt: skip


def _import_file(path: str, spec: str) -> Any:
    file = Path(path).expanduser()
    if not file.is_file():
        raise InputError(f"method {spec!r}: no such file {path!r}")
    mod_name = "_dualgrasp_method_" + re.sub(r"\W", "_", str(file.resolve()))
    if mod_name in sys.modules:
        return sys.modules[mod_name]
    loader_spec = importlib.util.spec_from_file_location(mod_name, file)
    if loader_spec is None or loader_spec.loader is None:
        raise InputError(f"method {spec!r}: {path!r} is not a Python file")
    module = importlib.util.module_from_spec(loader_spec)
    sys.modules[mod_name] = module
    try:
        loader_spec.loader.exec_module(module)
    except Exception as exc:  # noqa: BLE001
        del sys.modules[mod_name]
        raise InputError(f"method {spec!r}: running {path!r} failed: {_one_line(exc)}") from exc
    return module


def _resolve_target(target: str, spec: str) -> tuple[Any, str, str, bool]:
    """(object, default name, source, from an entry point) for ``module:attr``,
    ``file.py:attr`` or a bare entry-point name."""
    if ":" not in target:
        obj, source = _from_entry_point(target)
        return obj, target, source, True
    where, attr = target.rsplit(":", 1)
    if not where or not attr:
        raise InputError(f"method {spec!r}: expected module:attr or path/to/file.py:attr")
    if where.endswith(".py") or "/" in where or os.sep in where:
        obj = _import_file(where, spec)
    else:
        obj = _import_module(where, spec)
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise InputError(f"method {spec!r}: {where!r} has no attribute {attr!r}") from None
    return obj, attr.split(".")[-1], target, False


def load_method(spec: str) -> MethodAdapter:
    """A :class:`MethodAdapter` from a command-line specification.

    ``[NAME=]TARGET[,option...]`` where TARGET is ``module:attr`` (attr may be dotted),
    ``path/to/file.py:attr``, or a bare name published in the entry-point group
    ``dualgrasp.methods``. Options: ``outward``/``inward``, ``3d``/``2d``,
    ``metric``/``verdict``, ``vectorized``/``per-pair``, ``mu``/``rad``/``deg``. The target
    may be a callable or a :class:`MethodAdapter`; options override its conventions. If
    ``module`` is not importable, the current directory is searched too.

    Raises
    ------
    InputError
        With a one-line message for a bad specification, a module that cannot be
        imported, a missing attribute, or an object that is not callable.

    Examples
    --------
    >>> a = load_method("hyp=math:hypot,outward,3d,metric")
    >>> a.name, a.normals, a.dims, a.kind, a.source
    ('hyp', 'outward', 3, 'metric', 'math:hypot')
    >>> load_method("math:nothing")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: method 'math:nothing': 'math' has no attribute 'nothing'
    >>> load_method("math:pi")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: method 'math:pi': math:pi is a float, not a callable or a MethodAdapter
    """
    if not isinstance(spec, str) or not spec.strip():
        raise InputError("empty method specification")
    text = spec.strip()
    name: str | None = None
    m = re.match(r"^([A-Za-z_][\w.\-]*)=(.+)$", text)
    if m:
        name, text = m.group(1), m.group(2)
    target, *opts = [t.strip() for t in text.split(",")]
    if not target:
        raise InputError(f"method {spec!r}: no import path or entry-point name")
    changes: dict[str, Any] = {}
    for opt in opts:
        key = opt.lower()
        if key not in OPTIONS:
            raise InputError(
                f"method {spec!r}: unknown option {opt!r} (known: {', '.join(OPTIONS)})"
            )
        field_name, value = OPTIONS[key]
        changes[field_name] = value
    obj, default_name, source, entry_point = _resolve_target(target, spec)
    if name is None and (entry_point or not isinstance(obj, MethodAdapter)):
        # The name the user typed (entry point), or the attribute's; an adapter keeps its own.
        name = default_name
    return _adapter_of(obj, name, source, changes, spec)


def _adapter_of(
    obj: Any, name: str | None, source: str | None, changes: dict[str, Any], spec: str
) -> MethodAdapter:
    if isinstance(obj, MethodAdapter):
        updates = dict(changes)
        if name is not None:
            updates["name"] = name
        if obj.source is None and source is not None:
            updates["source"] = source
        return obj.with_options(**updates) if updates else obj
    if not callable(obj):
        raise InputError(
            f"method {spec!r}: {source or spec} is a {type(obj).__name__}, not a callable or a "
            "MethodAdapter"
        )
    return MethodAdapter(obj, name=name, source=source, **changes)


def as_adapter(obj: Any, name: str | None = None) -> MethodAdapter:
    """A :class:`MethodAdapter` from a callable, an adapter, or a specification string.

    Examples
    --------
    >>> as_adapter(abs, "a").name, as_adapter("math:hypot").name
    ('a', 'hypot')
    >>> as_adapter(3)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: method 3: an int is not a callable, a MethodAdapter or an import path
    """
    if isinstance(obj, str):
        adapter = load_method(obj)
        return adapter.with_options(name=name) if name is not None else adapter
    if isinstance(obj, MethodAdapter):
        return obj.with_options(name=name) if name is not None and name != obj.name else obj
    if callable(obj):
        return MethodAdapter(obj, name=name)
    article = "an" if type(obj).__name__[0] in "aeiou" else "a"
    raise InputError(
        f"method {name or obj!r}: {article} {type(obj).__name__} is not a callable, a "
        "MethodAdapter or an import path"
    )


class ExternalMethod(Method):
    """A user's function (through its :class:`MethodAdapter`) under the method interface.

    Its verdicts take no part in the cross-checker's causes (``builtin`` is False); they get
    a diagnosis instead (:mod:`dualgrasp.diagnosis`).
    """

    tier = "external"
    modes = ("any",)  # a user's function decides one question; the mode is not passed to it
    status_labels = ("ok", "raised", "undecided", "corner", "degenerate")
    builtin = False

    def __init__(self, adapter: MethodAdapter) -> None:
        self.adapter = adapter
        self.name = str(adapter.name)
        self.description = f"external method {adapter.name} ({adapter.source or 'Python'})"

    def evaluate(self, ctx: EvalContext) -> MethodVerdicts:
        # Users' methods are plain Python, so their pairs are few enough to hold at once.
        corner, degenerate = ctx.facts.corner, ctx.facts.degenerate
        p1, n1, p2, n2 = ctx.batch.arrays(0, ctx.batch.count)
        out = self.adapter.evaluate(p1, n1, p2, n2, math.tan(ctx.theta), progress=ctx.progress)
        # Like every method, no verdict where the normal or the grasp is undefined: the
        # user's answer there is kept in `output` (its diagnosis reads it), not in `verdict`.
        verdict = out.verdict.copy()
        verdict[corner | degenerate] = -1
        code = np.where(out.raised, 1, np.where(out.verdict < 0, 2, 0))
        code = np.where(degenerate, 4, code)
        code = np.where(corner, 3, code).astype(np.int16)
        return MethodVerdicts(
            self.name, verdict, out.value, self.status_labels, code, out.seconds, output=out
        )
