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

This module keeps the adapter, its output and :class:`ExternalMethod`; the safe calling is
in :mod:`dualgrasp.methods.calling`, the loading by name in :mod:`dualgrasp.methods.loading`
(:func:`load_method`, :func:`as_adapter`, :func:`available_entry_points` and the constants are
importable from here too).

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
import math
import re
import time
from collections.abc import Callable
from dataclasses import KW_ONLY, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import Verdict
from dualgrasp.errors import InputError
from dualgrasp.methods.base import EvalContext, Method, MethodVerdicts
from dualgrasp.methods.calling import Run, prepare_arrays
from dualgrasp.methods.loading import (
    ENTRY_POINT_GROUP,
    OPTIONS,
    as_adapter,
    available_entry_points,
    load_method,
)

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

#: Normal conventions: the project's inward normals, or outward ones (negated before the call).
NORMALS: tuple[str, ...] = ("inward", "outward")
#: ``verdict``: the method answers yes/no; ``metric``: a quality value, yes when > 0.
KINDS: tuple[str, ...] = ("verdict", "metric")
#: What the fifth argument is: μ = tan θ, the half-angle θ in radians, or in degrees.
FRICTION: tuple[str, ...] = ("mu", "rad", "deg")

_NAME = re.compile(r"^[A-Za-z_][\w.\-]*$")

FloatArray = NDArray[np.float64]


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
        args = prepare_arrays(p1, n1, p2, n2, self)
        m = args[0].shape[0]
        arg = self.friction_argument(mu)
        run = Run(self, args, arg, m, progress)
        t0 = time.perf_counter()
        run.execute()
        seconds = time.perf_counter() - t0
        first_pair, first_error, first_traceback = run.finish()
        return MethodOutput(
            name=self.name or "method",
            kind=self.kind,
            verdict=run.verdict,
            value=run.value,
            raised=run.raised,
            errors=int(run.raised.sum()),
            first_error=first_error,
            first_error_pair=first_pair,
            first_traceback=first_traceback,
            calls=run.calls,
            seconds=seconds,
        )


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


def _default_name(fn: Any) -> str:
    name = getattr(fn, "__name__", None) or type(fn).__name__
    name = re.sub(r"[^\w.\-]", "_", str(name))
    return name if _NAME.match(name) else f"m_{name}"


class ExternalMethod(Method):
    """A user's function (through its :class:`MethodAdapter`) under the method interface.

    Its verdicts take no part in the cross-checker's causes (``builtin`` is False); they get
    a diagnosis instead (:mod:`dualgrasp.diagnosis`).
    """

    tier = "external"
    modes = ("any",)  # a user's function decides one question; the mode is not passed to it
    status_labels = ("ok", "raised", "undecided", "corner", "degenerate")
    neutral_statuses = {"ok": "ok", "raised": "failed", "undecided": "undecided", "corner": "ill_posed", "degenerate": "ill_posed"}  # fmt: skip
    builtin = False

    def __init__(self, adapter: MethodAdapter) -> None:
        self.adapter = adapter
        self.name = str(adapter.name)
        self.family = self.name
        self.description = f"external method {adapter.name} ({adapter.source or 'Python'})"

    def evaluate(self, ctx: EvalContext) -> MethodVerdicts:
        # Users' methods are plain Python, so their pairs are few enough to hold at once.
        corner, degenerate = ctx.facts.corner, ctx.facts.degenerate
        p1, n1, p2, n2 = ctx.batch.arrays(0, ctx.batch.count)
        out = self.adapter.evaluate(p1, n1, p2, n2, math.tan(ctx.theta), progress=ctx.progress)
        # Like every method, no verdict where the normal or the grasp is undefined: the
        # user's answer there is kept in `output` (its diagnosis reads it), not in `verdict`.
        verdict = out.verdict.copy()
        verdict[corner | degenerate] = Verdict.UNDECIDED
        code = np.where(out.raised, 1, np.where(out.verdict < 0, 2, 0))
        code = np.where(degenerate, 4, code)
        code = np.where(corner, 3, code).astype(np.int16)
        return MethodVerdicts(
            self.name, verdict, out.value, self.status_labels, code, out.seconds, output=out
        )
