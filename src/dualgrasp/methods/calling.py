"""Calling a user's force-closure function safely over M pairs.

:class:`Run` asks one :class:`~dualgrasp.methods.external.MethodAdapter` about M pairs in
the style the adapter declares: one vectorised call, one call per pair, or (``vectorized =
None``) the arrays first, checked against a few per-pair calls, with a fallback to per-pair
calls. A vectorised call that raises is retried on halves, down to single pairs, so the good
pairs still get answers. Every exception, and every answer that is not an answer
(:func:`one_answer`, :func:`many_answers`), is counted on its pair, which stays undecided; the
first traceback is kept, starting in the user's code. Nothing here raises because of the
user's code.

Examples
--------
>>> import numpy as np
>>> one_answer(True, "verdict"), one_answer(None, "verdict"), one_answer(0.25, "metric")
((1, 1.0), (-1, nan), (1, 0.25))
>>> v, x = many_answers(np.array([0.0, 1.0, np.nan]), 3, "verdict")
>>> v.tolist(), x.tolist()
([0, 1, -1], [0.0, 1.0, nan])
>>> one_answer("yes", "verdict")
Traceback (most recent call last):
...
dualgrasp.methods.calling._BadResult: returned 'yes', not a bool (or None)
"""

from __future__ import annotations

import logging
import math
import traceback
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.errors import USER_CODE_ERRORS, InputError

if TYPE_CHECKING:
    from dualgrasp.methods.external import MethodAdapter

__all__ = ["Run", "prepare_arrays", "one_answer", "many_answers", "one_line"]

# The messages are those of external methods: the logger keeps the name users filter on.
log = logging.getLogger("dualgrasp.methods.external")

#: Pairs compared between a vectorised call and per-pair calls when ``vectorized=None``.
_SPOT_CHECKS = 5
#: Pairs tried per pair after an automatic vectorised call raised, to choose the call style.
_STYLE_TRIALS = 8
#: Progress is reported every this many per-pair calls.
_PROGRESS_EVERY = 2000

FloatArray = NDArray[np.float64]


class _BadResult(TypeError):
    """The user's function returned something that is not an answer.

    (Its name is part of the ``first_error`` line a diagnosis reports: keep it.)
    """


def prepare_arrays(
    p1: ArrayLike, n1: ArrayLike, p2: ArrayLike, n2: ArrayLike, adapter: MethodAdapter
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The pairs (inward normals, (M, 2)) in the adapter's conventions, as fresh copies."""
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


def one_answer(result: Any, kind: str) -> tuple[int, float]:
    """(verdict, value) of one answer; raises _BadResult for anything else."""
    if result is None:
        return -1, math.nan
    if isinstance(result, bool | np.bool_):
        v = int(bool(result))
        return v, float(v)
    try:
        a = np.asarray(result)
    except USER_CODE_ERRORS as exc:  # any odd object is a bad answer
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
    return _number(result, float(x), kind)


def _number(result: Any, x: float, kind: str) -> tuple[int, float]:
    """(verdict, value) of one numeric answer ``x`` (``result`` as returned)."""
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


def _as_answer_array(result: Any, m: int) -> NDArray[Any]:
    """A vectorised answer as an array of shape (m,); raises _BadResult on a bad shape."""
    try:
        a = np.asarray(result)
    except USER_CODE_ERRORS as exc:
        raise _BadResult(f"returned {type(result).__name__}, not an array of {m} answers") from exc  # fmt: skip
    if a.ndim == 0 and m == 1:
        a = a.reshape(1)
    if a.ndim == 2 and a.shape == (m, 1):
        a = a[:, 0]
    if a.shape != (m,):
        raise _BadResult(f"returned shape {a.shape} for {m} pairs, expected ({m},)")
    return a


def many_answers(result: Any, m: int, kind: str) -> tuple[NDArray[np.int8], FloatArray]:
    """(verdict, value) arrays of a vectorised answer; raises _BadResult on a bad shape."""
    a = _as_answer_array(result, m)
    if a.dtype == object:
        pairs = [one_answer(x, kind) for x in a.tolist()]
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


def one_line(exc: BaseException | None) -> str:
    """An exception as one line: its type and message."""
    if exc is None:
        return "?"
    return " ".join(f"{type(exc).__name__}: {exc}".split())


class Run:
    """Calls one adapter over M pairs, collecting answers and errors.

    ``args`` are the pairs already in the adapter's conventions (:func:`prepare_arrays`),
    ``arg`` the fifth argument. After :meth:`execute`, ``verdict`` (1, 0, -1 undecided),
    ``value``, ``raised`` and ``calls`` (the call style used) hold the answers, and
    :meth:`finish` gives the first error.
    """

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
        self._block_error: BaseException | None = None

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
                vs, xs = many_answers(r, 1, self.adapter.kind)
                v, x = int(vs[0]), float(xs[0])
            else:
                v, x = one_answer(r, self.adapter.kind)
        except USER_CODE_ERRORS as exc:  # the user's code may raise anything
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
            v, x = many_answers(r, len(idx), self.adapter.kind)
        except USER_CODE_ERRORS as exc:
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
                r = self.adapter.fn(a[0], a[1], a[2], a[3], self.arg)
                v, x = one_answer(r, self.adapter.kind)
            except USER_CODE_ERRORS:  # a vectorised function may refuse vectors
                continue
            if v != self.verdict[k]:
                return False
            if self.adapter.kind == "metric" and not (
                (math.isnan(x) and math.isnan(self.value[k]))
                or math.isclose(x, self.value[k], rel_tol=1e-9, abs_tol=1e-12)
            ):
                return False
        return True

    # -- the strategy ----------------------------------------------------------------
    def execute(self) -> None:
        """Ask about every pair in the declared call style (or choose one)."""
        if self.m == 0:
            self.calls = "vectorized" if self.adapter.vectorized else "per-pair"
            return
        if self.adapter.vectorized is False:
            self.calls = "per-pair"
            self._per_pair(rows=False)
            return
        self._block_error = None
        ok = self._call_block(np.arange(self.m))
        if self.adapter.vectorized is True:
            self._after_vectorized(ok)
        elif ok:
            self._after_automatic()
        else:
            self._after_refused()

    def _after_vectorized(self, ok: bool) -> None:
        """``vectorized=True``: done, or retry a failing call in smaller batches."""
        if ok:
            self.calls = "vectorized"
            return
        log.info(
            "method %s: the vectorised call raised (%s); retrying in smaller batches",
            self.adapter.name,
            one_line(self._block_error),
        )
        self.calls = "vectorized, then per-pair"
        self.done[:] = False
        self._bisect(np.arange(self.m))

    def _after_automatic(self) -> None:
        """``vectorized=None``, the arrays answered: keep them if per-pair calls agree."""
        if self._spot_check_agrees():
            self.calls = "vectorized"
            return
        log.info("method %s: vectorised answers differ from per-pair ones; calling per pair", self.adapter.name)  # fmt: skip
        self.done[:] = False
        self.calls = "per-pair"
        self._per_pair(rows=False)

    def _after_refused(self) -> None:
        """``vectorized=None``, the arrays were refused: per-pair vectors, unless those are
        refused too while one-row arrays work (a vectorised function that raises on some
        pairs)."""
        self.done[:] = False
        m = self.m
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
            self._bisect(np.arange(m))
            return
        # Nothing works: report the per-pair failures.
        self.first, self.raised = saved[0], saved[1]
        self.done[trials] = True
        self.verdict[trials] = -1
        self.calls = "per-pair"
        self._per_pair(rows=False)

    def finish(self) -> tuple[int | None, str | None, str | None]:
        """Report the end to ``progress``; (pair, one line, traceback) of the first error,
        all None when no pair raised."""
        if self.progress is not None:
            self.progress(self.adapter.name or "method", self.m, self.m)
        k, line, text = self.first if self.first is not None else (None, None, None)
        errors = int(self.raised.sum())
        if not errors:
            return None, None, None
        log.debug(
            "method %s raised on %d of %d pairs (first, pair %s: %s)",
            self.adapter.name,
            errors,
            self.m,
            k,
            line,
        )
        return k, line, text
