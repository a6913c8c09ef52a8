"""The evidence a diagnosis carries: counts per source, example pairs, and the ε audit.

Every function here reads the method's :class:`Answers` (its verdicts beside the pairs'
:class:`~dualgrasp.diagnosis.geometry.PairAngles`, sampled pairs first, then the probes) and
their :class:`~dualgrasp.diagnosis.patterns.Comparison` with the reference.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.diagnosis.geometry import PairAngles
from dualgrasp.diagnosis.patterns import Comparison
from dualgrasp.diagnosis.probes import FAMILIES, ProbeSet
from dualgrasp.methods.external import MethodOutput

__all__ = ["Answers", "ExampleInputs", "source_counts", "example_pairs", "failure_rows", "epsilon_audit"]  # fmt: skip

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class Answers:
    """A method's answers on the M sampled pairs, then on the probes (grouped by μ).

    Attributes
    ----------
    pairs : PairAngles
        One row per answer: the M sampled pairs, then the probes in the order ``order``.
    verdict : int8 (M + P,)
    value : float (M + P,)
    output : MethodOutput
        The method's output on the sampled pairs.
    contacts : tuple of float (M, 2)
        The sampled pairs: p1, n1, p2, n2 (inward normals).
    probes : ProbeSet or None
    probe_output : MethodOutput or None
        The method's output on the probes, in the probe set's order.
    order : intp (P,)
        Row ``M + k`` is probe number ``order[k]``.
    """

    pairs: PairAngles
    verdict: NDArray[np.int8]
    value: FloatArray
    output: MethodOutput
    contacts: tuple[FloatArray, FloatArray, FloatArray, FloatArray]
    probes: ProbeSet | None = None
    probe_output: MethodOutput | None = None
    order: NDArray[np.intp] = field(default_factory=lambda: np.zeros(0, dtype=np.intp))

    @property
    def m(self) -> int:
        """The number of sampled pairs."""
        return len(self.output)

    @property
    def index(self) -> NDArray[np.intp]:
        """Each row's index in its own source (sample pair or probe number)."""
        return np.concatenate([np.arange(self.m), self.order]).astype(np.intp)


def source_counts(a: Answers, cmp: Comparison) -> dict[str, dict[str, Any]]:
    """Pairs, comparisons, disagreements and undecided pairs per source (``sample`` and
    ``probe``), with the boundary, excluded and error counts, and the probes per family."""
    g, dis, verdict = a.pairs, cmp.dis, cmp.verdict
    counts: dict[str, dict[str, Any]] = {}
    for name, sel in (("sample", ~g.probe), ("probe", g.probe)):
        d = dis & sel
        counts[name] = {
            "pairs": int(sel.sum()),
            "compared": int((cmp.use & sel).sum()),
            "disagreements": int(d.sum()),
            "extra": int((d & (verdict == 1)).sum()),
            "missing": int((d & (verdict == 0)).sum()),
            "undecided": int((sel & g.valid & (verdict < 0)).sum()),
        }
    counts["sample"]["boundary"] = int(cmp.boundary.sum())
    counts["sample"]["excluded"] = int((~g.valid & ~g.probe).sum())
    counts["sample"]["errors"] = a.output.errors
    if a.probes is not None and a.probe_output is not None:
        fam = np.array(a.probes.family, dtype=object)[a.order]
        counts["probe"]["errors"] = a.probe_output.errors
        counts["probe"]["by_family"] = {
            f: {
                "pairs": int((fam == f).sum()),
                "disagreements": int((dis[g.probe] & (fam == f)).sum()),
            }
            for f in FAMILIES
        }
    return counts


@dataclass(frozen=True, eq=False)
class ExampleInputs:
    """What :func:`example_pairs` picks from and shows.

    Attributes
    ----------
    answers : Answers
    cmp : Comparison
    explained_by : bool (M + P,)
        Disagreements the named pattern explains.
    labels : dict
        ``i``, ``j``, ``s1``, ``s2`` of the sampled pairs (each an array (M,) or None),
        shown in the examples in this order.
    max_examples : int
    prefer_unexplained : bool
        Pick the disagreements the pattern does not explain first (else spread evenly).
    """

    answers: Answers
    cmp: Comparison
    explained_by: BoolArray
    labels: dict[str, Any]
    max_examples: int
    prefer_unexplained: bool


def _pick(inp: ExampleInputs, sel: BoolArray, k: int) -> list[int]:
    idx = np.flatnonzero(sel)
    if inp.prefer_unexplained:
        explained = inp.explained_by[idx]
        idx = np.concatenate([idx[~explained], idx[explained]])
        return idx[:k].tolist()
    if len(idx) <= k:
        return idx.tolist()
    return idx[np.linspace(0, len(idx) - 1, k).round().astype(int)].tolist()


def _where(inp: ExampleInputs, k: int, labels: dict[str, Any]) -> dict[str, Any]:
    """Row ``k``'s source, index, labels and contacts."""
    a = inp.answers
    e: dict[str, Any] = {}
    if k < a.m:
        e["source"] = "sample"
        e["pair"] = k
        for name, arr in labels.items():
            if arr is not None:
                e[name] = arr[k].item()
        P1, N1, P2, N2 = a.contacts
        e.update(p1=P1[k].tolist(), n1=N1[k].tolist(), p2=P2[k].tolist(), n2=N2[k].tolist())
        e["mu"] = float(np.tan(a.pairs.theta[k]))
    else:
        q = int(a.order[k - a.m])
        e["source"] = "probe"
        assert a.probes is not None
        e.update(a.probes.row(q))
        e["pair"] = q
    return e


def _example(inp: ExampleInputs, k: int, labels: dict[str, Any]) -> dict[str, Any]:
    a, cmp, g = inp.answers, inp.cmp, inp.answers.pairs
    e = _where(inp, k, labels)
    e["kind"] = "extra" if cmp.verdict[k] == 1 else "missing"
    e["method"] = bool(cmp.verdict[k] == 1)
    e["reference"] = bool(cmp.ref[k] == 1)
    if a.output.kind == "metric":
        e["value"] = float(a.value[k])
    e["margin_rad"] = float(cmp.margin[k])
    e["squeeze_margin_rad"] = float(g.squeeze[k])
    e["spread_margin_rad"] = float(g.spread[k])
    e["dual_margin_rad"] = float(g.dual[k])
    e["signed_epsilon"] = float(g.seps[k])
    e["explained"] = bool(inp.explained_by[k])
    return e


def example_pairs(inp: ExampleInputs) -> list[dict[str, Any]]:
    """Up to ``max_examples`` disagreeing pairs (at least two probes when the probes
    disagree), as plain values."""
    probe, dis = inp.answers.pairs.probe, inp.cmp.dis
    n_sample = int((dis & ~probe).sum())
    n_probe = int((dis & probe).sum())
    k_probe = min(n_probe, max(2, inp.max_examples - n_sample)) if n_probe else 0
    k_sample = min(n_sample, inp.max_examples - k_probe)
    chosen = _pick(inp, dis & ~probe, k_sample) + _pick(inp, dis & probe, k_probe)
    labels = {name: (None if a is None else np.asarray(a)) for name, a in inp.labels.items()}
    return [_example(inp, k, labels) for k in chosen]


def failure_rows(inp: ExampleInputs) -> list[dict[str, Any]]:
    """Every disagreement as a short row, worst first: those the named pattern does not
    explain, then by the reference's margin, deepest first (the method is most wrong where
    the answer is least in doubt).

    A row: ``source``, ``pair`` (its index in its source), ``i``, ``j``, ``s1``, ``s2`` (sampled
    pairs, where known), ``mu``, ``method`` and ``reference`` (verdicts), ``margin_rad``,
    ``explained``, and for probes ``family`` and ``label``.
    """
    a, cmp = inp.answers, inp.cmp
    k = np.flatnonzero(cmp.dis)
    if not len(k):
        return []
    margin = np.abs(cmp.margin[k])
    order = np.lexsort((-np.nan_to_num(margin, nan=0.0), inp.explained_by[k]))
    labels = {name: (None if x is None else np.asarray(x)) for name, x in inp.labels.items()}
    index, theta = a.index, a.pairs.theta
    rows = []
    for x in k[order].tolist():
        row: dict[str, Any] = {"source": "sample" if x < a.m else "probe", "pair": int(index[x])}
        if x < a.m:
            for name, arr in labels.items():
                if arr is not None:
                    row[name] = arr[x].item()
        else:
            assert a.probes is not None
            q = int(index[x])
            row["family"], row["label"] = a.probes.family[q], a.probes.label[q]
        row.update(
            mu=float(np.tan(theta[x])), method=bool(cmp.verdict[x] == 1),
            reference=bool(cmp.ref[x] == 1), margin_rad=float(cmp.margin[x]),
            explained=bool(inp.explained_by[x]),
        )  # fmt: skip
        rows.append(row)
    return rows


def _relative_error(rel: FloatArray) -> dict[str, float]:
    absrel = np.abs(rel)
    q = np.percentile(absrel, [50, 90, 99])
    return {
        "median": float(np.median(rel)),
        "abs_p50": float(q[0]),
        "abs_p90": float(q[1]),
        "abs_p99": float(q[2]),
        "abs_max": float(absrel.max()),
    }


def _audit_source(a: Answers, cmp: Comparison, sel: BoolArray) -> dict[str, Any]:
    g, value, ref, use = a.pairs, a.value, cmp.ref, cmp.use
    eps_ref = np.where(ref == 1, g.eps, 0.0)
    closing = use & sel & (ref == 1) & np.isfinite(value) & (eps_ref > 0)
    rel = (value[closing] - eps_ref[closing]) / eps_ref[closing]
    pos = use & sel & (ref == 0) & np.isfinite(value) & (value > 0)
    entry: dict[str, Any] = {
        "closure_pairs": int(closing.sum()),
        "nonpositive_on_closure": int((use & sel & (ref == 1) & (value <= 0)).sum()),
        "positive_on_non_closure": int(pos.sum()),
        "max_positive_on_non_closure": float(value[pos].max()) if pos.any() else None,
    }
    entry["relative_error"] = _relative_error(rel) if closing.any() else None
    if pos.any():
        # The deepest misses first: those are the ones a tolerance lets through.
        index = a.index
        k = np.flatnonzero(pos)
        k = k[np.argsort(g.seps[k], kind="stable")][:5]
        entry["positive_examples"] = [
            {
                "pair": int(index[x]),
                "value": float(value[x]),
                "signed_epsilon": float(g.seps[x]),
                "margin_rad": float(cmp.margin[x]),
            }
            for x in k
        ]
    return entry


def epsilon_audit(a: Answers, cmp: Comparison) -> dict[str, Any]:
    """A metric's values against the closed-form ε (pair frame), on samples and probes."""
    out: dict[str, Any] = {"frame": "pair midpoint, rho = half the pair distance"}
    for name, sel in (("samples", ~a.pairs.probe), ("probes", a.pairs.probe)):
        out[name] = _audit_source(a, cmp, sel)
    return out
