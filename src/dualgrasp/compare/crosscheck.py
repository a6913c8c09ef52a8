"""The cross-checker: every method's verdict per pair, and a cause for every disagreement.

For a sampled shape (all ordered pairs of N contacts) or an explicit list of contact
pairs, :func:`crosscheck` runs the dual-space test (literal and projective), the closed-form
two-sided Nguyen test, and the LP / SOCP force-closure programs (Clarabel directly and/or
through cvxpy), then compares them. Each pair on which the methods do not all give the same
yes/no answer gets exactly one cause (docs/method.md#causes):

``corner``
    a contact sits on a corner, where the normal is undefined;
``degenerate``
    rank G < 3: theta = 0 (frictionless) or coincident contacts;
``boundary``
    the pair is within ``band`` radians of the force-closure boundary (or, where the dual
    methods disagree among themselves or with a force-closure method for no other reason,
    of the dual test's own boundary): no method decides it reproducibly;
``inconclusive``
    a solver did not report Solved;
``origin``
    the literal dual construction could not place the pair (origin constraint);
``orientation``
    the dual test's sign-blindness: the pair's line lies inside both double cones, but no
    finger orientation allowed by the mode is force closure (mixed pairs on non-convex
    shapes, or spread pairs under ``squeeze``). The dual methods say yes, every
    force-closure method says no;
``unexplained``
    anything else: a bug in one of the methods. It must be zero.

External methods (any callable, see :mod:`dualgrasp.methods.external`) join with
``methods={"mine": fn}``: they are run on the same pairs and appear in :attr:`CrossCheck.methods`
under their own names, but take no part in the causes above (``unexplained`` concerns the
built-in methods only); each gets a :class:`dualgrasp.diagnosis.diagnose.Diagnosis` instead, in
:attr:`CrossCheck.diagnosis`.

The data flows one way: this module calls the methods and never the other way round.

Examples
--------
>>> cc = crosscheck("square", 30.0, samples=40, methods=["dual", "closed_form"])
>>> cc.pairs, cc.unexplained
(1560, 0)
>>> cc.method_counts()["dual"]["closure"] == cc.method_counts()["closed_form"]["closure"]
True
"""

from __future__ import annotations

import logging
import math
import threading
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp._slices import run_sliced, spans
from dualgrasp.closure.backends import check_solver_options
from dualgrasp.closure.closed_form import contact_columns, epsilon_metric, mode_epsilon
from dualgrasp.closure.fused import MarginScratch, closure_verdicts, verdict_margins
from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSES, classify
from dualgrasp.compare.result import CrossCheck, PairColumn, _columns, pair_index
from dualgrasp.config import (
    DEFAULT_BAND,
    DEFAULT_BASE_HEIGHT,
    DEFAULT_SAMPLES,
    DEFAULT_SLICE,
    MAX_PAIRS,
    PAIR_BYTES_BASE,
    PAIR_BYTES_EPSILON,
    PAIR_BYTES_FAST,
    PAIR_BYTES_SOLVER,
    check_band,
    check_mode,
    check_positive_int,
    default_workers,
    format_bytes,
)
from dualgrasp.diagnosis.diagnose import diagnose
from dualgrasp.diagnosis.gate import Allow
from dualgrasp.errors import InputError
from dualgrasp.friction import Friction
from dualgrasp.geometry.pairs import PairBatch, coincident
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import ContactPairs, load_shape
from dualgrasp.methods.base import EvalContext, Method, MethodVerdicts, PairFacts, ProgressFn
from dualgrasp.methods.external import ExternalMethod, MethodAdapter, as_adapter
from dualgrasp.methods.registry import (
    REGISTRY,
    default_method_names,
    get_method,
    method_names,
    methods_where,
    resolve,
)

__all__ = [
    "CAUSES",
    "CAUSE_COLOURS",
    "METHODS",
    "DEFAULT_METHODS",
    "SIGN_BLIND",
    "DEFAULT_BAND",
    "MethodVerdicts",
    "CrossCheck",
    "crosscheck",
    "resolve_methods",
    "split_methods",
]

log = logging.getLogger(__name__)

# Deprecated aliases kept for callers of 0.1 (the registry is the source of truth).
#: Every built-in method name (``lp``/``socp``: Clarabel directly; ``*_cvxpy``: via cvxpy).
METHODS: tuple[str, ...] = method_names()
DEFAULT_METHODS: tuple[str, ...] = default_method_names()
#: Methods that test lines, not forces: they cannot see which way a finger pushes.
SIGN_BLIND: frozenset[str] = frozenset(m.name for m in methods_where(decides="sign_blind"))
#: Pairs per slice of the vectorised methods (see :mod:`dualgrasp._slices`).
DEFAULT_CHUNK = DEFAULT_SLICE


# --------------------------------------------------------------------------------------
# Running the methods
# --------------------------------------------------------------------------------------


# --------------------------------------------------------------------------------------
# Choosing the methods
# --------------------------------------------------------------------------------------


def resolve_methods(methods: Sequence[str] | str | None, backend: str = "direct") -> list[str]:
    """The method names to run, from ``--methods`` and the backend choice (``--solver``).

    A method that calls a solver is replaced by its family's member on the chosen backend
    (``--solver cvxpy``: ``lp`` runs as ``lp_cvxpy``); ``--solver both`` runs both, the
    cvxpy members after every direct one.

    Examples
    --------
    >>> resolve_methods(None, "both")
    ['dual', 'dual_projective', 'closed_form', 'lp', 'socp', 'lp_cvxpy', 'socp_cvxpy']
    >>> resolve_methods("dual,lp", "cvxpy")
    ['dual', 'lp_cvxpy']
    """
    return resolve(methods, input="pairs", backend=backend)


def split_methods(
    methods: Sequence[Any] | str | Mapping[str, Any] | None,
) -> tuple[Sequence[str] | str | None, dict[str, Any]]:
    """Built-in method names and external methods (name -> MethodAdapter) of ``methods``.

    A mapping's built-in names select built-ins (value None or True); its other entries
    are external methods (a callable, a :class:`dualgrasp.methods.external.MethodAdapter` or an
    import path). In a list, callables, adapters and ``module:attr`` strings are external.
    When no built-in is named, the default built-ins run.

    Examples
    --------
    >>> split_methods({"mine": abs})[0] is None, list(split_methods({"mine": abs})[1])
    (True, ['mine'])
    >>> split_methods({"closed_form": None, "mine": abs})[0]
    ['closed_form']
    >>> split_methods("dual,lp")
    ('dual,lp', {})
    """
    if methods is None or isinstance(methods, str):
        return methods, {}

    builtins: list[str] = []
    external: dict[str, Any] = {}

    def add(name: str | None, value: Any) -> None:
        adapter = as_adapter(value, name)
        # MethodAdapter.__post_init__ always sets and validates a str name.
        assert adapter.name is not None
        if adapter.name in REGISTRY:
            raise InputError(
                f"method name {adapter.name!r} is a built-in method's; give yours another name"
            )
        if adapter.name in external:
            raise InputError(f"two external methods are named {adapter.name!r}")
        external[adapter.name] = adapter

    if isinstance(methods, Mapping):
        for key, value in methods.items():
            key = str(key)
            if key in REGISTRY and (value is None or value is True or value == key):
                builtins.append(key)
            elif key in REGISTRY and value is False:
                continue
            elif value is None or isinstance(value, bool):
                raise InputError(f"method {key!r}: unknown built-in method (known: {', '.join(REGISTRY)})")  # fmt: skip
            else:
                add(key, value)
    else:
        for item in methods:
            if isinstance(item, str) and ":" not in item:
                builtins.append(item)
            elif isinstance(item, str | MethodAdapter) or callable(item):
                add(None, item)
            else:
                builtins.append(str(item))
    return (builtins or None), external


# --------------------------------------------------------------------------------------
# Running them
# --------------------------------------------------------------------------------------


def pair_bytes(methods: Sequence[Method], epsilon: bool) -> int:
    """Bytes a cross-check of these methods keeps per pair (see config.PAIR_BYTES_*).

    Examples
    --------
    >>> pair_bytes([get_method("dual"), get_method("closed_form")], epsilon=False)
    9
    """
    per = PAIR_BYTES_BASE + (PAIR_BYTES_EPSILON if epsilon else 0)
    return per + sum(PAIR_BYTES_FAST if m.tier == "fast" else PAIR_BYTES_SOLVER for m in methods)


def _check_size(samples: Any, methods: Sequence[Method] = (), epsilon: bool = True) -> None:
    if isinstance(samples, int | np.integer) and samples * (samples - 1) > MAX_PAIRS:
        pairs = int(samples) * (int(samples) - 1)
        need = pairs * pair_bytes(methods, epsilon)
        raise InputError(
            f"{samples} samples give {pairs:,} ordered pairs, about {format_bytes(need)} of "
            f"per-pair results for these methods (the cap is {MAX_PAIRS:,} pairs); use at most "
            f"{math.isqrt(MAX_PAIRS):,} samples"
        )


class _Margins:
    """The closed-form margins of a batch's pairs, computed on demand, never stored.

    The margins are a pure function of the pair (:func:`~dualgrasp.closure.fused.verdict_margins`,
    the same arithmetic as when the verdicts were made, so bit for bit the same float64
    values); holding them would cost 16 bytes a pair. ``range`` serves the classifier's
    slices, ``at`` the :class:`PairColumn` ``margin_rad`` and ``dual_margin_rad``.
    """

    def __init__(self, batch: PairBatch, columns: Any, theta: float, mode: str, chunk: int) -> None:  # fmt: skip
        self.batch, self.columns, self.theta, self.mode = batch, columns, theta, mode
        self.chunk = max(1, min(int(chunk), batch.count))
        self._local = threading.local()

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        del state["_local"]  # scratch is per thread and per process
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._local = threading.local()

    def _scratch(self, m: int) -> Any:

        scratch = getattr(self._local, "scratch", None)
        if scratch is None or scratch.size < m:
            scratch = self._local.scratch = MarginScratch(m)
        return scratch

    def _into(self, i: Any, j: Any, rho: Any, margin: Any, dual: Any) -> NDArray[np.int8]:

        m = len(i)
        verdict, degenerate = np.empty(m, dtype=np.int8), np.empty(m, dtype=bool)
        verdict_margins(
            self.columns, i, j, self.theta, rho, mode=self.mode, margin=margin, dual=dual,
            verdict=verdict, degenerate=degenerate, scratch=self._scratch(min(m, self.chunk)),
        )  # fmt: skip
        return verdict

    def _rho(self, k: NDArray[np.intp]) -> Any:
        rho = np.asarray(self.batch.rho, dtype=float)
        return float(rho) if rho.ndim == 0 else closure.common.as_rho(rho[k], len(k))

    def at(self, k: NDArray[np.intp]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(margin, dual_margin)`` of the pairs numbered ``k``, float64."""
        k = np.asarray(k, dtype=np.intp)
        margin, dual = np.empty(len(k)), np.empty(len(k))
        for a, b in spans(len(k), self.chunk):
            i, j = pair_index(self.batch, k[a:b])
            self._into(i, j, self._rho(k[a:b]), margin[a:b], dual[a:b])
        return margin, dual

    def range(self, a: int, b: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(margin, dual_margin)`` of pairs ``a:b``, float64 (as `pair_facts` computed them)."""
        margin, dual = np.empty(b - a), np.empty(b - a)
        for x, y in spans(b - a, self.chunk):
            i, j = self.batch.indices(a + x, a + y)
            self._into(i, j, self._rho(np.arange(a + x, a + y)), margin[x:y], dual[x:y])
        return margin, dual


@dataclass(frozen=True)
class _MarginColumn:
    """The force-closure (0) or sign-blind (1) margin of pairs ``k`` (picklable)."""

    source: _Margins
    which: int

    def __call__(self, k: NDArray[np.intp]) -> NDArray[np.float64]:
        return self.source.at(k)[self.which]


def pair_facts(
    batch: PairBatch, theta: float, mode: str, *, chunk: int, workers: int, epsilon: bool
) -> tuple[PairFacts, PairColumn, PairColumn]:
    """The closed forms over every pair (verdict, degeneracy, epsilon, corners), in slices,
    and the pairs' contact indices (as :class:`PairColumn` s, computed on demand).

    The contacts are validated once (N of them, not M pairs) and each slice runs
    :func:`dualgrasp.closure.fused.closure_verdicts` (the margins' signs, without the
    margins where the dots and crosses decide them). What is kept per pair: the verdict and the degenerate flag (one byte each),
    epsilon only when computed, the corner flags only when a contact sits on a corner; the
    margins are :class:`PairColumn` s, computed again when read (bit for bit the same).
    """

    c, m = batch.contacts, batch.count
    columns = contact_columns(*closure.common.as_pairs(c.p, c.n, c.p, c.n)[:2])  # checked once
    theta = closure.common.check_theta(theta)
    mode = check_mode(mode)
    eps_all = np.empty(m) if epsilon else np.broadcast_to(np.float64(np.nan), (m,))
    degenerate = np.empty(m, dtype=bool)
    any_corner = bool(c.corner.any())
    corner = np.empty(m, dtype=bool) if any_corner else np.broadcast_to(np.False_, (m,))
    verdict = np.empty(m, dtype=np.int8)

    def work(a: int, b: int) -> None:
        i, j = batch.indices(a, b)
        center, rho = batch.frames(a, b)
        r = closure.common.as_rho(rho, b - a)
        closure_verdicts(
            columns, i, j, theta, float(rho) if np.ndim(rho) == 0 else r,
            mode=mode, verdict=verdict[a:b], degenerate=degenerate[a:b],
        )  # fmt: skip
        if epsilon:
            p1, n1, p2, n2 = c.gather(i, j)
            eps, _ = epsilon_metric(p1, n1, p2, n2, theta, center, r)
            eps_all[a:b] = mode_epsilon(eps, verdict[a:b], mode)
        if any_corner:
            np.logical_or(c.corner[i], c.corner[j], out=corner[a:b])

    secs = run_sliced(work, m, chunk, workers)
    src = _Margins(batch, columns, theta, mode, chunk)
    margin = PairColumn(m, _MarginColumn(src, 0), np.float64)
    dual_margin = PairColumn(m, _MarginColumn(src, 1), np.float64)
    facts = PairFacts(margin, dual_margin, eps_all, degenerate, corner, verdict, secs, margin_source=src)  # fmt: skip
    cols = _columns(batch)
    return facts, cols["i"], cols["j"]


def _slice(mv: MethodVerdicts, a: int, b: int) -> MethodVerdicts:
    origin = None if mv.origin_unresolved is None else mv.origin_unresolved[a:b]
    return replace(mv, verdict=mv.verdict[a:b], origin_unresolved=origin)


def _degenerate(runs: list[tuple[Method, MethodVerdicts]], facts: PairFacts, batch: PairBatch, base_height: float, a: int, b: int) -> NDArray[np.bool_]:  # fmt: skip
    """Pairs ``a:b`` whose cause may be ``degenerate`` (docs/method.md#coincident-contacts):
    the closed form's test, and the pairs a sign-blind method calls degenerate whose
    contacts are coincident at its own scale, the placed frame's, where y_R is among the
    coordinates (the same rule with ``rho = |y_R|``). A pair a dual test calls degenerate
    whose contacts are apart at that scale too stays unexplained."""
    deg = facts.degenerate[a:b]
    own = np.zeros(b - a, dtype=bool)
    for method, mv in runs:
        if method.sign_blind and "degenerate" in mv.status:
            own |= mv.status_code[a:b] == mv.status.index("degenerate")
    k = np.flatnonzero(own & ~deg)
    if k.size == 0:
        return deg
    i, j = batch.indices(a, b)
    p1, _, p2, _ = batch.contacts.gather(i[k], j[k])
    deg = deg.copy()
    deg[k] = coincident(p1, p2, abs(float(base_height)))
    return deg


def _causes(runs: list[tuple[Method, MethodVerdicts]], facts: PairFacts, band: float, chunk: int, batch: PairBatch, base_height: float) -> NDArray[np.int8]:  # fmt: skip
    """The classifier over every pair, in slices (its stacked verdicts stay small); the
    margins of each slice are computed again in float64 (:class:`_Margins`)."""
    cause = np.empty(len(facts.verdict), dtype=np.int8)
    src: _Margins = facts.margin_source

    def work(a: int, b: int) -> None:
        margin, dual_margin = src.range(a, b)
        cause[a:b] = classify(
            [(method, _slice(mv, a, b)) for method, mv in runs], margin,
            dual_margin, _degenerate(runs, facts, batch, base_height, a, b), facts.corner[a:b], band,
        )  # fmt: skip

    run_sliced(work, len(cause), max(chunk, 1 << 17), 1)
    return cause


def _external(adapter: Any, ctx: EvalContext, deg: float, band: float, probes: bool) -> tuple[MethodVerdicts, Any]:  # fmt: skip
    """An external method's verdicts and its diagnosis against the closed-form reference."""

    mv = ExternalMethod(adapter).evaluate(ctx)
    c = ctx.batch.contacts
    i_all, j_all = pair_index(ctx.batch, np.arange(ctx.batch.count))
    p1, n1, p2, n2 = c.gather(i_all, j_all)
    diagnosis = diagnose(
        adapter, p1, n1, p2, n2, deg, mode=ctx.mode, band=band, output=mv.output,
        probes=probes, exclude=ctx.facts.corner, i=i_all, j=j_all, s1=c.s[i_all], s2=c.s[j_all],
    )  # fmt: skip
    return mv, diagnosis


def crosscheck(
    target: Shape | ContactPairs | str | Path,
    half_angle_deg: float | Friction,
    *,
    samples: int = DEFAULT_SAMPLES,
    mode: str = "any",
    methods: Sequence[Any] | str | Mapping[str, Any] | None = None,
    backend: str = "direct",
    base_height: float = DEFAULT_BASE_HEIGHT,
    band: float = DEFAULT_BAND,
    solver_options: Mapping[str, Any] | None = None,
    progress: ProgressFn | None = None,
    probes: bool = True,
    chunk: int = DEFAULT_CHUNK,
    workers: int | None = None,
    epsilon: bool = True,
    solver: str | None = None,
    allow: Any = None,
) -> CrossCheck:
    """Run the methods on every pair and explain every disagreement.

    The pairs are processed in slices of ``chunk``, so the memory in flight is bounded
    whatever the number of pairs; only each method's verdict and status per pair are kept
    (6 bytes a pair for ``dual,closed_form``, 8 more with epsilon): the indices, arc lengths
    and margins are computed on demand (:class:`PairColumn`).

    Parameters
    ----------
    target : Shape, ContactPairs, str or Path
        A shape (or a built-in name / shape file), sampled at ``samples`` contacts and
        checked on all ordered pairs; or explicit contact pairs.
    half_angle_deg : float or Friction
        Friction-cone half-angle in degrees, in [0, 90), or a
        :class:`~dualgrasp.friction.Friction` (``Friction.from_mu(0.5)``), used as given.
    samples : int
        Contacts sampled on a shape (ignored for contact pairs).
    mode : {"any", "squeeze", "spread"}
    methods : list of str, comma-separated str, or dict, optional
        Built-in method names (see :func:`dualgrasp.methods.method_names`); default: those
        the registry marks default (dual, dual_projective, closed_form, lp, socp).
        External methods join as ``{"mine": fn}`` (a callable, a
        :class:`dualgrasp.methods.external.MethodAdapter` or an import path ``module:attr``); built-in
        names in the dict (value None) select the built-ins, otherwise the defaults run.
    backend : {"direct", "cvxpy", "both"}
        Which path solves the programs: Clarabel directly, through cvxpy, or both (the
        CLI's ``--solver``).
    solver : str, optional
        Deprecated name of ``backend`` (version 0.1).
    base_height : float
        y_R of the dual construction.
    band : float
        Pairs within this many radians of a boundary are ``boundary``.
    solver_options : mapping, optional
        Passed to :func:`dualgrasp.closure.solve_pairs` (``max_iter``, ``settings``, ...).
    progress : callable(method, done, total), optional
        Called as the programs are solved (the CLI draws a bar with it).
    probes : bool
        Also ask external methods about the probe pairs of :mod:`dualgrasp.diagnosis.probes` for
        their diagnosis.
    chunk : int
        Pairs per slice of the vectorised methods.
    workers : int, optional
        Threads for the vectorised methods (default: up to 2, the cores available).
    epsilon : bool
        Also compute each pair's Ferrari-Canny epsilon (:attr:`CrossCheck.epsilon`; NaN
        when False). It costs more than all the other closed forms together.
    allow : str or list of str, optional
        Patterns accepted in the external methods, ``PATTERN`` or ``METHOD=PATTERN``
        (:class:`dualgrasp.diagnosis.gate.Allow`): such a finding passes
        :meth:`CrossCheck.problems`.

    Returns
    -------
    CrossCheck

    Examples
    --------
    >>> def two_sided(p1, n1, p2, n2, mu):
    ...     d = p2 - p1
    ...     def inside(n, f):  # force f along the chord strictly inside the cone at n
    ...         return abs(f[0] * n[1] - f[1] * n[0]) < mu * (f @ n)
    ...     return bool((inside(n1, d) and inside(n2, -d)) or (inside(n1, -d) and inside(n2, d)))
    >>> cc = crosscheck("comb", 30.0, samples=30, methods={"closed_form": None, "mine": two_sided})
    >>> list(cc.methods), cc.diagnosis["mine"].pattern, cc.unexplained
    (['closed_form', 'mine'], None, 0)
    """

    friction = Friction.of(half_angle_deg)  # kept as given: a Friction's own theta
    deg = friction.deg
    mode = check_mode(mode)
    rules = Allow.parse(allow)  # refused before any work
    builtin_spec, external = split_methods(methods)
    if solver is not None:  # the 0.1 name of `backend`
        warnings.warn("crosscheck(solver=...) is deprecated: use backend=...", DeprecationWarning, stacklevel=2)  # fmt: skip
        backend = solver
    chosen: list[Method] = [get_method(n) for n in resolve_methods(builtin_spec, backend)]
    # an unknown option, or one the chosen backends would ignore, is refused before any work
    check_solver_options(solver_options, [str(m.backend) for m in chosen if m.uses_solver])
    band = check_band(band)
    chunk = check_positive_int(chunk, "chunk")
    workers = default_workers() if workers is None else max(1, int(workers))
    theta = friction.theta
    _check_size(samples, chosen, epsilon)
    if not isinstance(target, (Shape, ContactPairs)):
        target = load_shape(target)  # a built-in name or a shape file
    batch = PairBatch.from_target(target, samples)
    facts, _, _ = pair_facts(batch, theta, mode, chunk=chunk, workers=workers, epsilon=epsilon)
    ctx = EvalContext(
        batch, theta, mode, base_height, facts, chunk, workers,
        dict(solver_options or {}), progress,
    )  # fmt: skip

    runs = [(method, method.evaluate(ctx)) for method in chosen]
    results = {method.name: mv for method, mv in runs}
    cause = _causes(runs, facts, band, chunk, batch, base_height)
    diagnoses: dict[str, Any] = {}
    for name, adapter in external.items():
        results[name], diagnoses[name] = _external(adapter, ctx, deg, band, probes)
    return CrossCheck(
        shape=batch.label,
        half_angle_deg=deg,
        mode=mode,
        band=band,
        **_columns(batch),
        margin_rad=facts.margin,
        dual_margin_rad=facts.dual_margin,
        epsilon=facts.epsilon,
        methods=results,
        cause=cause,
        corner=facts.corner,
        paper_rule_insufficient=sum(mv.paper_rule_insufficient for _, mv in runs),
        samples=batch.n_samples,
        source=batch.source,
        external=tuple(external),
        diagnosis=diagnoses,
        batch=batch,
        allow=rules,
    )
