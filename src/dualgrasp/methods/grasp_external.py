"""Users' n-contact force-closure code: ``f(points (n, d), normals (n, d), mu) -> bool | float``.

An external grasp method is loaded like a pair method (`dualgrasp.methods.loading.load_method`
and its options: ``metric``, ``vectorized``, ``outward``, ``rad``/``deg``) but called on
grasps: per grasp with (n, d) arrays and a float, or, when declared ``vectorized``, once per
group of grasps with the same n with (M, n, d) arrays and mu of shape (M,). A metric is
force closure when > 0; None, NaN or an exception is undecided for that grasp.

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[0, 0], [1, 0]], [[0, 0], [1, 0], [0, 1]]],
...                           [[[1, 0], [-1, 0]], [[1, 0], [-1, 0], [0, -1]]], mu=0.3)
>>> call_grasp_function(as_grasp_function(lambda p, n, mu: len(p) > 2), b)[0].tolist()
[0, 1]
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.errors import USER_CODE_ERRORS, InputError
from dualgrasp.grasps.base import GraspContext, GraspMethod, GraspVerdicts
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.methods.loading import load_method

__all__ = [
    "GraspFunction",
    "ExternalGraspMethod",
    "as_grasp_function",
    "load_grasp_function",
    "call_grasp_function",
]

log = logging.getLogger("dualgrasp.methods.external")


@dataclass(frozen=True)
class GraspFunction:
    """A user's n-contact function and its conventions (see the module docstring)."""

    fn: Callable[..., Any]
    name: str
    kind: str = "verdict"
    vectorized: bool = False
    normals: str = "inward"
    friction: str = "mu"
    source: str = ""


def as_grasp_function(obj: Any, name: str | None = None) -> GraspFunction:
    """A GraspFunction from a callable, a GraspFunction, or a ``--method`` specification."""
    if isinstance(obj, GraspFunction):
        return obj
    if isinstance(obj, str):
        return load_grasp_function(obj)
    if not callable(obj):
        raise InputError(f"external grasp method {name or obj!r} is not callable")
    return GraspFunction(fn=obj, name=str(name or getattr(obj, "__name__", "external")))


def load_grasp_function(spec: str) -> GraspFunction:
    """From ``[NAME=]module:attr[,options]`` or ``path/file.py:attr[,options]``."""
    a = load_method(spec)
    return GraspFunction(
        fn=a.fn, name=str(a.name), kind=a.kind, vectorized=bool(a.vectorized),
        normals=a.normals, friction=a.friction, source=a.source or spec,
    )  # fmt: skip


def _friction(gf: GraspFunction, mu: NDArray[np.float64]) -> NDArray[np.float64]:
    if gf.friction == "rad":
        return np.arctan(mu)
    if gf.friction == "deg":
        return np.degrees(np.arctan(mu))
    return mu


def _to_verdict(gf: GraspFunction, answer: Any) -> int:
    if answer is None:
        return -1
    try:
        x = float(answer)
    except (TypeError, ValueError):
        return -1
    if math.isnan(x):
        return -1
    return int(x > 0) if gf.kind == "metric" else int(bool(answer))


def call_grasp_function(gf: GraspFunction, batch: GraspBatch) -> tuple[NDArray[np.int8], NDArray[np.float64], int]:  # fmt: skip
    """Verdicts (B,), raw values (B,; NaN unless numeric) and the number of grasps that raised."""
    verdict, value, raised = _call(gf, batch)
    return verdict, value, int(np.count_nonzero(raised))


def _call(gf: GraspFunction, batch: GraspBatch) -> tuple[NDArray[np.int8], NDArray[np.float64], NDArray[np.bool_]]:  # fmt: skip
    verdict = np.full(batch.count, -1, dtype=np.int8)
    value = np.full(batch.count, np.nan)
    raised = np.zeros(batch.count, dtype=bool)
    fr = _friction(gf, batch.mu)
    sign = -1.0 if gf.normals == "outward" else 1.0
    for idx in batch.groups().values():
        P, N = batch.stacked(idx)
        N = sign * N
        if gf.vectorized:
            try:
                out = np.asarray(gf.fn(P, N, fr[idx]), dtype=float).reshape(-1)
                if out.size != idx.size:
                    raise ValueError(f"returned {out.size} answers for {idx.size} grasps")
            except USER_CODE_ERRORS as exc:  # the user's code: any failure is theirs, per group
                log.warning("%s raised on %d grasps: %s", gf.name, idx.size, exc)
                raised[idx] = True
                continue
            value[idx] = out
            verdict[idx] = [_to_verdict(gf, x) for x in out]
            continue
        for j, g in enumerate(idx):
            try:
                ans = gf.fn(P[j], N[j], float(fr[g]))
            except USER_CODE_ERRORS as exc:  # the user's code: undecided for this grasp
                log.debug("%s raised on grasp %d: %s", gf.name, g, exc)
                raised[g] = True
                continue
            verdict[g] = _to_verdict(gf, ans)
            try:
                value[g] = float(ans)
            except (TypeError, ValueError):
                pass
    return verdict, value, raised


class ExternalGraspMethod(GraspMethod):
    """A user's n-contact function under the oracle interface, as a pair function is one.

    Its verdicts take no part in the cross-checker's causes (``builtin`` is False); the
    diagnosis (:mod:`dualgrasp.diagnosis.grasps`) reads them.

    Examples
    --------
    >>> b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[1, 0], [-1, 0]]], mu=0.3)
    >>> m = ExternalGraspMethod(as_grasp_function(lambda p, n, mu: True, "yes"))
    >>> m.evaluate(GraspContext(b)).counts()["closure"], m.neutral("raised")
    (1, 'failed')
    """

    tier = "external"
    builtin = False
    status_labels = ("ok", "raised", "undecided")
    neutral_statuses = {"ok": "ok", "raised": "failed", "undecided": "undecided"}

    def __init__(self, gf: GraspFunction) -> None:
        self.function = gf
        self.name = self.family = gf.name
        self.description = f"external grasp method {gf.name} ({gf.source or 'Python'})"

    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        start = time.perf_counter()
        verdict, value, raised = _call(self.function, ctx.batch)
        code = np.where(raised, 1, np.where(verdict < 0, 2, 0)).astype(np.int16)
        return GraspVerdicts(
            self.name, verdict, value, np.ones(len(verdict), dtype=bool), self.status_labels,
            code, time.perf_counter() - start,
        )  # fmt: skip
