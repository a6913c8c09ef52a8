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
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.lib.mixins import NDArrayOperatorsMixin
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp._slices import run_sliced, spans
from dualgrasp.closure.backends import check_solver_options
from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSES, classify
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
    check_half_angle_deg,
    check_mode,
    check_positive_int,
    default_workers,
    format_bytes,
)
from dualgrasp.errors import InputError
from dualgrasp.geometry.pairs import PairBatch
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import ContactPairs, load_shape
from dualgrasp.methods.base import EvalContext, Method, MethodVerdicts, PairFacts, ProgressFn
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


def pair_index(batch: PairBatch, k: NDArray[np.intp]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Contact indices ``(i, j)`` of the batch's pairs number ``k`` (any order, any subset).

    Through :meth:`PairBatch.indices` (one definition of the pair order), by windows of
    ``DEFAULT_SLICE`` pairs that hold some of ``k``: the memory is bounded by ``len(k)``.

    Examples
    --------
    >>> b = PairBatch.from_target("square", 4)
    >>> [x.tolist() for x in pair_index(b, np.array([0, 5, 11]))]
    [[0, 1, 3], [1, 3, 2]]
    """
    k = np.asarray(k, dtype=np.intp)
    if batch.n_samples is None:
        assert batch.i_explicit is not None and batch.j_explicit is not None
        return batch.i_explicit[k], batch.j_explicit[k]
    i, j = np.empty(len(k), dtype=np.intp), np.empty(len(k), dtype=np.intp)
    if not len(k):
        return i, j
    lo, hi = int(k.min()), int(k.max()) + 1
    if hi - lo <= max(4 * len(k), DEFAULT_SLICE):
        ii, jj = batch.indices(lo, hi)
        return ii[k - lo], jj[k - lo]
    w = DEFAULT_SLICE
    window = k // w
    for x in np.unique(window).tolist():
        sel = np.flatnonzero(window == x)
        ii, jj = batch.indices(x * w, min((x + 1) * w, batch.count))
        i[sel], j[sel] = ii[k[sel] - x * w], jj[k[sel] - x * w]
    return i, j


class PairColumn(NDArrayOperatorsMixin):
    """A per-pair column of a cross-check computed on demand from its pairs, not stored.

    The contact indices ``i``, ``j`` and arc lengths ``s1``, ``s2`` of a cross-check are
    functions of the pair number, so holding them would cost 32 bytes a pair for nothing
    (issue 19: an all-pairs check of N = 9000 contacts has 8.1e7 pairs). Indexing computes
    only the entries asked for (``cc.i[k]``, ``cc.s1[idx]``, ``cc.j[mask]``); numpy
    functions and arithmetic see the whole column (``np.asarray(cc.i)``, ``cc.s1 + 1``).

    Examples
    --------
    >>> col = PairColumn(5, lambda k: 10 * k, np.intp)
    >>> int(col[3]), col[[0, 4]].tolist(), len(col), (col + 1).tolist(), int(col.max())
    (30, [0, 40], 5, [1, 11, 21, 31, 41], 40)
    """

    __slots__ = ("_count", "_fn", "dtype")

    def __init__(self, count: int, fn: Any, dtype: Any) -> None:
        self._count = int(count)
        self._fn = fn
        self.dtype = np.dtype(dtype)

    def __len__(self) -> int:
        return self._count

    @property
    def shape(self) -> tuple[int]:
        """``(M,)``."""
        return (self._count,)

    @property
    def ndim(self) -> int:
        """1."""
        return 1

    @property
    def size(self) -> int:
        """M."""
        return self._count

    def _index(self, key: Any) -> NDArray[np.intp]:
        if isinstance(key, slice):
            return np.arange(*key.indices(self._count), dtype=np.intp)
        a = np.asarray(key)
        if a.dtype == np.bool_:
            if a.shape != (self._count,):
                raise IndexError(f"boolean index of shape {a.shape} for a column of {self._count}")  # fmt: skip
            return np.flatnonzero(a)
        a = a.astype(np.intp, copy=False)
        a = np.where(a < 0, a + self._count, a)
        if a.size and (a.min() < 0 or a.max() >= self._count):
            raise IndexError(f"index out of range for a column of {self._count} pairs")
        return a

    def __getitem__(self, key: Any) -> Any:
        if isinstance(key, int | np.integer):
            return self._fn(self._index(np.array([key])))[0]
        return self._fn(self._index(key))

    def __array__(self, dtype: Any = None, copy: Any = None) -> NDArray[Any]:
        out = np.asarray(self._fn(np.arange(self._count, dtype=np.intp)))
        return out if dtype is None else out.astype(dtype)

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        if not all(isinstance(x, PairColumn | np.ndarray | np.generic | int | float | bool | list | tuple) for x in inputs):  # fmt: skip
            return NotImplemented  # e.g. pytest.approx: it compares with the whole column
        args = [np.asarray(x) if isinstance(x, PairColumn) else x for x in inputs]
        return getattr(ufunc, method)(*args, **kwargs)

    def __iter__(self) -> Any:
        return iter(np.asarray(self))

    def tolist(self) -> list[Any]:
        """The whole column as a list."""
        return np.asarray(self).tolist()

    def __getattr__(self, name: str) -> Any:
        # Any other array attribute or method (.min(), .copy(), .astype(), ...) is the whole
        # column's.
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(np.asarray(self), name)

    def __repr__(self) -> str:
        return f"PairColumn({self._count} pairs, {self.dtype})"


@dataclass(frozen=True)
class _BatchColumn:
    """``i``, ``j``, ``s1`` or ``s2`` of pairs ``k`` of a batch (picklable, unlike a lambda)."""

    batch: PairBatch
    which: str

    def __call__(self, k: NDArray[np.intp]) -> NDArray[Any]:
        ij = pair_index(self.batch, k)[0 if self.which in ("i", "s1") else 1]
        return ij if self.which in ("i", "j") else self.batch.contacts.s[ij]


def _columns(batch: PairBatch) -> dict[str, PairColumn]:
    """``i``, ``j``, ``s1``, ``s2`` of the batch's pairs, computed on demand."""
    m = batch.count
    return {
        name: PairColumn(m, _BatchColumn(batch, name), np.intp if name in ("i", "j") else np.float64)
        for name in ("i", "j", "s1", "s2")
    }  # fmt: skip


@dataclass(frozen=True, eq=False)
class CrossCheck:
    """Verdicts of every method on every pair, compared.

    Attributes
    ----------
    shape : str
        Shape name (or the contact file name).
    half_angle_deg : float
    mode : str
        ``any``, ``squeeze`` or ``spread``.
    band : float
        Boundary band half-width (radians).
    i, j : int (M,), a `PairColumn`
        Contact indices of each pair (base, homologous), computed on demand.
    s1, s2 : float (M,), a `PairColumn`
        Arc lengths of the two contacts (NaN for explicit contact lists), computed on demand.
    margin_rad : float (M,), a `PairColumn`
        Closed-form force-closure angular margin for ``mode`` (Nguyen, two-sided), computed
        on demand (bit for bit the values the verdicts were made from).
    dual_margin_rad : float (M,), a `PairColumn`
        Angular margin of the sign-blind line test (the dual test's closed form), likewise.
    epsilon : float (M,)
        Ferrari-Canny epsilon (L1) of the pair; a read-only NaN constant when not computed.
    methods : dict of str to MethodVerdicts
    cause : int8 (M,)
        Index into :data:`CAUSES`, -1 where all methods agree.
    corner : bool (M,)
        A contact of the pair sits on a corner.
    paper_rule_insufficient : int
        Pairs for which the paper's translation direction had no admissible t.
    external : tuple of str
        Names of the external methods among ``methods`` (not used by the causes).
    diagnosis : dict of str to Diagnosis
        One :class:`dualgrasp.diagnosis.diagnose.Diagnosis` per external method.
    allow : Allow or None
        Patterns the user accepts in the external methods
        (:class:`dualgrasp.diagnosis.gate.Allow`; see :meth:`findings`).
    """

    shape: str
    half_angle_deg: float
    mode: str
    band: float
    i: Any
    j: Any
    s1: Any
    s2: Any
    margin_rad: Any
    dual_margin_rad: Any
    epsilon: NDArray[np.float64]
    methods: dict[str, MethodVerdicts]
    cause: NDArray[np.int8]
    corner: NDArray[np.bool_]
    paper_rule_insufficient: int = 0
    samples: int | None = None
    source: dict[str, Any] = field(default_factory=dict)
    external: tuple[str, ...] = ()
    diagnosis: dict[str, Any] = field(default_factory=dict)
    batch: PairBatch | None = field(default=None, repr=False)
    allow: Any = None

    def __repr__(self) -> str:
        return (
            f"CrossCheck({self.shape!r}, {self.half_angle_deg:g} deg, mode={self.mode!r}, "
            f"pairs={self.pairs}, methods={list(self.methods)}, unexplained={self.unexplained})"
        )

    def _repr_html_(self) -> str:
        """Jupyter: a summary table and the reference map (:mod:`dualgrasp.notebook`)."""
        from dualgrasp.notebook import crosscheck_html

        return crosscheck_html(self)

    # ---- summaries -------------------------------------------------------------------
    @property
    def pairs(self) -> int:
        """Number of pairs checked."""
        return int(len(self.cause))

    @property
    def unexplained(self) -> int:
        """Pairs whose disagreement no known cause explains (must be 0)."""
        return int(np.count_nonzero(self.cause == CAUSES.index("unexplained")))

    @property
    def flagged(self) -> NDArray[np.bool_]:
        """Pairs on which the methods do not all agree."""
        return self.cause >= 0

    def cause_names(self) -> list[str | None]:
        """Per pair: the cause name, None where all agree."""
        return [None if c < 0 else CAUSES[c] for c in self.cause.tolist()]

    def reference_method(self) -> str:
        """The reference oracle of the difference maps: ``closed_form`` when it ran, else the
        first built-in force-closure method, else the first method."""
        if "closed_form" in self.methods:
            return "closed_form"
        for name in self.methods:
            m = REGISTRY.get(name)
            if m is not None and m.decides == "force_closure" and name not in self.external:
                return name
        return next(iter(self.methods))

    def causes(self) -> dict[str, int]:
        """Number of pairs per cause (every cause listed, zeros included)."""
        c = np.bincount(self.cause[self.cause >= 0].astype(np.intp), minlength=len(CAUSES))
        return {name: int(n) for name, n in zip(CAUSES, c, strict=True)}

    def method_counts(self) -> dict[str, dict[str, int]]:
        """Per method: ``closure``, ``no_closure``, ``undecided`` counts (and ``inconclusive``,
        the deprecated name of ``undecided``)."""
        return {name: mv.counts() for name, mv in self.methods.items()}

    def agreement(self) -> dict[str, dict[str, float]]:
        """Share of pairs on which two methods give the same verdict (undecided included)."""
        names = list(self.methods)
        out: dict[str, dict[str, float]] = {}
        for a in names:
            out[a] = {}
            for b in names:
                va, vb = self.methods[a].verdict, self.methods[b].verdict
                out[a][b] = float(np.mean(va == vb)) if len(va) else 1.0
        return out

    def disagreement_table(self) -> dict[str, dict[str, int]]:
        """For each pair of methods ``"a|b"``: the pairs where they differ, by cause."""
        names = list(self.methods)
        table: dict[str, dict[str, int]] = {}
        for x, a in enumerate(names):
            for b in names[x + 1 :]:
                differ = self.methods[a].verdict != self.methods[b].verdict
                c = self.cause[differ]
                counts = np.bincount(c[c >= 0].astype(np.intp), minlength=len(CAUSES))
                table[f"{a}|{b}"] = {
                    "pairs": int(np.count_nonzero(differ)),
                    **{name: int(n) for name, n in zip(CAUSES, counts, strict=True) if n},
                }
        return table

    def nbytes(self) -> int:
        """Bytes of the per-pair arrays this cross-check holds, each buffer counted once
        (a method's value shared with the margins, or a broadcast constant, costs nothing).

        Examples
        --------
        >>> cc = crosscheck("square", 30.0, samples=40, methods="dual,closed_form", epsilon=False)
        >>> cc.nbytes() / cc.pairs <= 16
        True
        """
        buffers: dict[int, int] = {}

        def add(a: Any) -> None:
            if isinstance(a, np.ndarray):
                while isinstance(a.base, np.ndarray):
                    a = a.base
                buffers[id(a)] = a.nbytes

        for name in ("i", "j", "s1", "s2", "margin_rad", "dual_margin_rad", "epsilon", "cause", "corner"):  # fmt: skip
            add(getattr(self, name))
        for mv in self.methods.values():
            for a in (mv.verdict, mv.value, mv.status_code, mv.origin_unresolved):
                add(a)
        return sum(buffers.values())

    def seconds(self) -> dict[str, float]:
        """Wall seconds per method."""
        return {name: mv.seconds for name, mv in self.methods.items()}

    def findings(self) -> list[Any]:
        """The verdict on each external method (:class:`dualgrasp.diagnosis.gate.Finding`:
        correct, or a finding with its pattern), judged with ``allow``."""
        from dualgrasp.diagnosis.gate import judge

        return judge([d.finding() for d in self.diagnosis.values()], self.allow)

    def problems(self) -> list[str]:
        """What a CI job must not pass (the rule of :mod:`dualgrasp.diagnosis.gate`):
        unexplained disagreements among the built-in methods, and external methods with a
        finding that is not allowed, or that raised (empty when the run is clean)."""
        from dualgrasp.diagnosis.gate import problems

        out = [f"{self.unexplained:,} unexplained disagreements"] if self.unexplained else []
        return out + problems(self.findings())

    # ---- per pair ----------------------------------------------------------------------
    def _verdicts_of(self, k: int) -> dict[str, bool | None]:
        out: dict[str, bool | None] = {}
        for name, mv in self.methods.items():
            v = int(mv.verdict[k])
            out[name] = None if v < 0 else bool(v)
        return out

    def _pair(self, k: int, ij: tuple[Any, Any, Any, Any] | None = None) -> dict[str, Any]:
        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        cause = int(self.cause[k])
        i, j, s1, s2 = (self.i, self.j, self.s1, self.s2) if ij is None else ij
        return {
            "pair": int(k),
            "i": int(i[k]),
            "j": int(j[k]),
            "s1": num(s1[k]),
            "s2": num(s2[k]),
            "verdicts": self._verdicts_of(k),
            "margin_rad": num(self.margin_rad[k]),
            "dual_margin_rad": num(self.dual_margin_rad[k]),
            "cause": None if cause < 0 else CAUSES[cause],
        }

    def disagreements(self, limit: int | None = None) -> list[dict[str, Any]]:
        """Every pair on which the methods differ, with its verdicts, margin and cause."""
        idx = np.flatnonzero(self.cause >= 0)
        if limit is not None:
            idx = idx[:limit]
        return [self._pair(int(k)) for k in idx]

    def results(self) -> list[dict[str, Any]]:
        """One object per pair: each method's verdict (also as top-level keys), margins, cause."""
        out = []
        ij = (np.asarray(self.i), np.asarray(self.j), np.asarray(self.s1), np.asarray(self.s2))  # once  # fmt: skip
        for k in range(self.pairs):
            d = self._pair(k, ij)
            d.update(d["verdicts"])
            d["epsilon"] = float(self.epsilon[k]) if math.isfinite(self.epsilon[k]) else None
            out.append(d)
        return out

    def plot(self, method: str | None = None, ax: Any = None, *, perimeter: float | None = None) -> Any:  # fmt: skip
        """Draw one method's verdicts over the pairs, disagreements marked by cause.

        For a sampled shape the (s1, s2) map of force closure (base s across, other s up;
        ``perimeter`` sets the extent, default the largest s); for contact lists, the
        verdict of each pair. Returns the matplotlib Axes.

        Parameters
        ----------
        method : str, optional
            A method name (default: the first).
        ax : matplotlib Axes, optional
        """
        from matplotlib.colors import ListedColormap

        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots()
        names = list(self.methods)
        method = names[0] if method is None else method
        if method not in self.methods:
            raise InputError(f"no method {method!r} in this cross-check (have: {', '.join(names)})")
        v = self.methods[method].verdict
        cmap = ListedColormap(["#fde0dd", "#f7f7f7", "#238b45"])  # undecided, no, closure
        causes = np.array(self.cause_names(), dtype=object)
        ref = self.methods[names[0]].verdict
        x: NDArray[Any]  # arc lengths (float) on a sampled grid, pair numbers (int) otherwise
        if self.samples is not None:
            n = self.samples
            grid = np.zeros((n, n), dtype=np.int8)
            grid[np.asarray(self.i), np.asarray(self.j)] = v  # contacts sampled in increasing s
            np.fill_diagonal(grid, 0)
            x, y = np.asarray(self.s1), np.asarray(self.s2)
            top = float(np.nanmax(y)) if perimeter is None else float(perimeter)
            ax.imshow(grid.T + 1, origin="lower", extent=(0, top, 0, top), cmap=cmap, vmin=0, vmax=2, interpolation="nearest")  # fmt: skip
            ax.set_xlabel("s1 (base) [length units]", fontsize=8)
            ax.set_ylabel("s2 (other) [length units]", fontsize=8)
        else:
            x = np.arange(self.pairs)
            y = v.astype(float)
            ax.scatter(
                x, y, c=v + 1, cmap=cmap, vmin=0, vmax=2, s=6, edgecolors="0.6", linewidths=0.3
            )
            ax.set_yticks([-1, 0, 1], ["undecided", "no", "closure"])
            ax.set_xlabel("pair")
        for cause in CAUSES:
            k = (causes == cause) & ((v != ref) if method != names[0] else True)
            if np.any(k):
                ax.plot(x[k], y[k], "s", ms=1.6, mew=0, color=CAUSE_COLOURS[cause], alpha=0.9, rasterized=True)  # fmt: skip
        ax.set_title(method, fontsize=9)
        ax.tick_params(labelsize=7)
        return ax

    def to_frame(self) -> Any:
        """The per-pair results as a pandas DataFrame (needs the ``pandas`` extra)."""
        try:
            import pandas as pd
        except ImportError:
            raise InputError("to_frame needs pandas: pip install 'dualgrasp[pandas]'") from None
        cols: dict[str, Any] = {
            "i": np.asarray(self.i), "j": np.asarray(self.j),
            "s1": np.asarray(self.s1), "s2": np.asarray(self.s2),
            "margin_rad": self.margin_rad, "dual_margin_rad": self.dual_margin_rad,
            "epsilon": self.epsilon,
            "cause": pd.Categorical(self.cause_names(), categories=list(CAUSES)),
        }  # fmt: skip
        for name, mv in self.methods.items():
            cols[name] = pd.array(np.where(mv.verdict < 0, None, mv.verdict == 1), dtype="boolean")
        return pd.DataFrame(cols)

    def to_dict(self, *, per_pair: bool = False, limit: int | None = None) -> dict[str, Any]:
        """The JSON document of ``dualgrasp check``."""
        d: dict[str, Any] = {
            "shape": self.shape,
            "half_angle_deg": float(self.half_angle_deg),
            "mu": math.tan(math.radians(self.half_angle_deg)),
            "mode": self.mode,
            "band_rad": self.band,
            "samples": self.samples,
            "pairs": self.pairs,
            "methods": self.method_counts(),
            "status": {name: mv.status_counts() for name, mv in self.methods.items()},
            "agreement": self.agreement(),
            "disagreement_table": self.disagreement_table(),
            "causes": self.causes(),
            "unexplained": self.unexplained,
            "boundary_pairs": int(np.count_nonzero(np.abs(self.margin_rad) < self.band)),
            "paper_rule_insufficient": int(self.paper_rule_insufficient),
            "disagreements": self.disagreements(limit),
            "seconds": self.seconds(),
            "source": dict(self.source),
            "external_methods": list(self.external),
            "diagnosis": {name: d.to_dict() for name, d in self.diagnosis.items()},
            "findings": [f.to_dict() for f in self.findings()],
            "allow": self.allow.to_list() if self.allow else [],
        }
        if per_pair:
            d["results"] = self.results()
        return d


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
    from dualgrasp.methods.external import MethodAdapter, as_adapter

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
        from dualgrasp.closure.fused import MarginScratch

        scratch = getattr(self._local, "scratch", None)
        if scratch is None or scratch.size < m:
            scratch = self._local.scratch = MarginScratch(m)
        return scratch

    def _into(self, i: Any, j: Any, rho: Any, margin: Any, dual: Any) -> NDArray[np.int8]:
        from dualgrasp.closure.fused import verdict_margins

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
    from dualgrasp.closure.closed_form import contact_columns, epsilon_metric, mode_epsilon
    from dualgrasp.closure.fused import closure_verdicts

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


def _causes(runs: list[tuple[Method, MethodVerdicts]], facts: PairFacts, band: float, chunk: int) -> NDArray[np.int8]:  # fmt: skip
    """The classifier over every pair, in slices (its stacked verdicts stay small); the
    margins of each slice are computed again in float64 (:class:`_Margins`)."""
    cause = np.empty(len(facts.verdict), dtype=np.int8)
    src: _Margins = facts.margin_source

    def work(a: int, b: int) -> None:
        margin, dual_margin = src.range(a, b)
        cause[a:b] = classify(
            [(method, _slice(mv, a, b)) for method, mv in runs], margin,
            dual_margin, facts.degenerate[a:b], facts.corner[a:b], band,
        )  # fmt: skip

    run_sliced(work, len(cause), max(chunk, 1 << 17), 1)
    return cause


def _external(adapter: Any, ctx: EvalContext, deg: float, band: float, probes: bool) -> tuple[MethodVerdicts, Any]:  # fmt: skip
    """An external method's verdicts and its diagnosis against the closed-form reference."""
    from dualgrasp.diagnosis.diagnose import diagnose
    from dualgrasp.methods.external import ExternalMethod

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
    half_angle_deg: float,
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
    half_angle_deg : float
        Friction-cone half-angle in degrees, in [0, 90).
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
    from dualgrasp.diagnosis.gate import Allow

    deg = check_half_angle_deg(half_angle_deg)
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
    theta = math.radians(deg)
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
    cause = _causes(runs, facts, band, chunk)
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
