"""The built-in methods: the paper's dual test (two ways), the closed form, the conic programs.

Each is one class implementing :class:`~dualgrasp.methods.base.Method`; the registry
(:mod:`dualgrasp.methods.registry`) holds one instance of each. The formulas live in the
layers below (:mod:`dualgrasp.dual.construction`, :mod:`dualgrasp.closure`); these classes
only run them over a batch in slices and package the verdicts.
"""

from __future__ import annotations

import threading
import time
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp._slices import run_sliced, spans
from dualgrasp.config import Verdict
from dualgrasp.dual import construction as dual
from dualgrasp.methods.base import SIGN_BLIND, EvalContext, Method, MethodVerdicts
from dualgrasp.oracle import solver_neutral

__all__ = ["DualMethod", "DualProjectiveMethod", "ClosedFormMethod", "ProgramMethod"]

UNDECIDED = int(Verdict.UNDECIDED)


class _VerdictsAt(Protocol):
    """The signature both dual paths' fused verdicts share (``DualMethod.verdicts_fn``)."""

    def __call__(
        self,
        contacts: tuple[dual.Array, dual.Array, dual.Array, dual.Array],
        corner: NDArray[np.bool_],
        i: NDArray[np.intp],
        j: NDArray[np.intp],
        theta: float,
        base_height: float = ...,
        *,
        scratch: dual.DualScratch | None = ...,
    ) -> tuple[NDArray[np.int8], NDArray[np.int8], NDArray[np.bool_]]: ...


class DualMethod(Method):
    """The paper's dual-space test, literally: place, translate, map, intersect (Fact 1)."""

    name = "dual"
    family = "dual"
    decides = SIGN_BLIND
    modes = ("any",)
    tier = "fast"
    status_labels = dual.STATUS_LABELS
    neutral_statuses = {"ok": "ok", "origin unresolved": "undecided", "corner": "ill_posed", "degenerate": "ill_posed"}  # fmt: skip
    description = "the paper's dual-space test, literal (placement, translation, Fact 1)"
    #: The literal construction's statuses feed the classifier's ``origin`` cause.
    literal = True
    #: The fused verdicts of pairs (i, j) of the batch's contacts, read in place
    #: (:func:`dualgrasp.dual.construction.dual_verdicts_at`): verdicts, statuses and flags.
    verdicts_fn: _VerdictsAt = staticmethod(dual.dual_verdicts_at)

    def evaluate(self, ctx: EvalContext) -> MethodVerdicts:
        m = ctx.batch.count
        verdict = np.empty(m, dtype=np.int8)
        status = np.empty(m, dtype=np.uint8)  # PairStatus codes, one byte a pair
        moved = np.zeros(m, dtype=bool)
        c = ctx.batch.contacts
        columns, corner = c.columns(), np.ascontiguousarray(c.corner)
        local = threading.local()  # one scratch per thread of the pool

        def work(a: int, b: int) -> None:
            i, j = ctx.batch.indices(a, b)
            scratch = getattr(local, "scratch", None)
            if scratch is None:
                scratch = local.scratch = dual.DualScratch(min(ctx.chunk, m))
            verdict[a:b], status[a:b], moved[a:b] = self.verdicts_fn(columns, corner, i, j, ctx.theta, ctx.base_height, scratch=scratch)  # fmt: skip

        secs = run_sliced(work, m, ctx.chunk, ctx.workers)
        origin = status == dual.PairStatus.ORIGIN_UNRESOLVED if self.literal else None
        return MethodVerdicts(
            self.name, verdict, ctx.facts.dual_margin, self.status_labels,
            status, secs, origin_unresolved=origin,
            paper_rule_insufficient=int(np.count_nonzero(moved)) if self.literal else 0,
        )  # fmt: skip


class DualProjectiveMethod(DualMethod):
    """The same test in homogeneous coordinates: no translation, no origin constraint."""

    name = "dual_projective"
    family = "dual_projective"
    description = "the same test in homogeneous coordinates, without translation"
    literal = False
    verdicts_fn = staticmethod(dual.dual_projective_verdicts_at)


class ClosedFormMethod(Method):
    """The two-sided Nguyen test in closed form (the cross-checker's per-pair facts)."""

    name = "closed_form"
    family = "closed_form"
    tier = "fast"
    status_labels = ("ok", "degenerate", "corner")
    neutral_statuses = {"ok": "ok", "degenerate": "ill_posed", "corner": "ill_posed"}
    description = "two-sided Nguyen test (squeeze and spread), closed form"

    def evaluate(self, ctx: EvalContext) -> MethodVerdicts:
        # The closed forms already ran over every pair for the classifier's margins
        # (PairFacts): their verdict is this method's, so it is not computed twice.
        f = ctx.facts
        verdict = f.verdict
        code = f.degenerate.view(np.uint8).copy()  # ok 0, degenerate 1 (one byte a pair)
        if f.corner.any():  # (sampled contacts never sit on a corner: no copy then)
            verdict = verdict.copy()
            verdict[f.corner] = UNDECIDED
            code[f.corner & ~f.degenerate] = 2  # degenerate first, as the statuses read
        return MethodVerdicts(self.name, verdict, f.margin, self.status_labels, code, f.seconds)


class ProgramMethod(Method):
    """A force-closure conic program (``lp``, ``socp``, ``edge_lp``) on one solver backend."""

    tier = "solver"
    status_labels = tuple(closure.STATUS_NAMES)
    # A pair's program is feasible by construction (1ᵀk <= 1 admits k = 0, t = 0:
    # closure.programs), so any status but Solved, infeasibility too, is a numerical failure.
    neutral_statuses = solver_neutral(status_labels)
    uses_solver = True
    backend: str  # always set by __init__ (Method's may be None)

    def __init__(self, kind: str, backend: str, description: str):
        if kind not in closure.KINDS:
            raise ValueError(f"unknown program {kind!r}")
        self.family = kind
        self.backend = backend
        self.name = kind if backend == "direct" else f"{kind}_{backend}"
        self.tier = "solver" if backend == "direct" else backend
        self.description = description

    def evaluate(self, ctx: EvalContext) -> MethodVerdicts:
        batch, m = ctx.batch, ctx.batch.count
        c = batch.contacts
        verdict = np.empty(m, dtype=np.int8)
        value = np.empty(m)
        status = np.empty(m, dtype=np.int16)
        # The programs are symmetric in the two contacts (swapping them permutes G's columns,
        # and F2 = -F1 keeps the mode constraint), so of all ordered pairs only (i < j) is
        # solved and its answer copied to (j, i).
        symmetric = batch.symmetric
        total = m // 2 if symmetric else m
        done = 0
        t = time.perf_counter()
        for a, b in spans(m, max(ctx.chunk, 1000)):
            i, j = batch.indices(a, b)
            sel = np.flatnonzero(i < j) if symmetric else np.arange(b - a)
            if sel.size == 0:
                continue
            center, rho = batch.frames(a, b, sel)

            def report(k: int, base: int = done) -> None:
                if ctx.progress is not None:
                    ctx.progress(self.name, base + k, total)

            res = closure.solve_pairs(
                self.family, *c.gather(i[sel], j[sel]), ctx.theta, center, rho,
                mode=ctx.mode, backend=self.backend, progress=report, **dict(ctx.solver_options),
            )  # fmt: skip
            k = a + sel
            for tk in [k, batch.mirror(i[sel], j[sel])] if symmetric else [k]:
                verdict[tk] = res.verdict
                value[tk] = res.t
                status[tk] = res.status
            done += sel.size
        secs = time.perf_counter() - t
        verdict[ctx.facts.corner] = UNDECIDED
        return MethodVerdicts(self.name, verdict, value, self.status_labels, status, secs)
