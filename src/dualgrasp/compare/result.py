"""The result of a cross-check: every method's verdicts on every pair, and their causes.

:class:`CrossCheck` keeps per pair only verdicts, statuses and the classifier's cause (a byte
each); the margins are :class:`PairColumn` s that compute again from the pairs when read, bit
for bit the same. :func:`dualgrasp.compare.crosscheck.crosscheck` makes it.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.lib.mixins import NDArrayOperatorsMixin
from numpy.typing import NDArray

from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSES
from dualgrasp.config import (
    DEFAULT_SLICE,
)
from dualgrasp.errors import InputError
from dualgrasp.geometry.pairs import PairBatch
from dualgrasp.methods.base import MethodVerdicts
from dualgrasp.methods.registry import (
    REGISTRY,
)

__all__ = ["CrossCheck", "PairColumn", "pair_index"]

log = logging.getLogger("dualgrasp.compare.crosscheck")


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
        >>> from dualgrasp.compare.crosscheck import crosscheck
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
