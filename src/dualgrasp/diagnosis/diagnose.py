"""Name the bug behind a force-closure method's disagreements, and audit a quality metric.

A method's verdicts are compared with the reference, the closed-form two-sided Nguyen test
in the check's mode (docs/method.md#oracles), on the sampled pairs and on the shape-independent probes of
:mod:`dualgrasp.diagnosis.probes` (at the probes' own μ). Each known bug pattern predicts the verdicts
a method with that bug gives:

``sign-blind``
    the sign-blind line test (the pair's line inside both double cones, docs/method.md#fact-1): its
    extra verdicts are exactly the mixed pairs, where one finger would have to pull;
``squeeze-only``
    the squeeze test alone: its missing verdicts are exactly the spread grasps;
``closed-cone``
    force closure with the cone boundary included: it accepts pairs exactly on a cone edge
    (rounding decides which exact-edge pairs a closed test accepts, so any number of them
    suffices);
``tolerance``
    it accepts near misses: every extra verdict lies a small distance outside, in radians of
    angular margin or in units of the signed ε (the distance of the origin to the nearest face
    plane of the edge-wrench tetrahedron, negative outside), whichever separates accepted from
    rejected misses better; the tolerance is reported as the deepest accepted miss and the
    shallowest deeper rejected one;
``inverted-normals``
    the reference (or the squeeze test) with one or both normals negated: code written for
    outward normals given inward ones;
``degrees-radians``
    the reference with the cone half-angle converted wrongly: θ·π/180, θ·180/π capped at
    90°, or θ·180/π;
``two-sided``
    (modes ``squeeze`` and ``spread`` only) the test of both orientations: a correct
    two-sided test audited in a one-sided mode;
``missing-atan``, ``mu-not-squared``, ``half-angle-as-full``
    the reference at a flawed cone (:mod:`dualgrasp.diagnosis.friction`): μ used as the
    half-angle (θ' = μ), the quadratic cone with μ not squared (θ' = atan √μ), atan μ as
    the full opening angle (θ' = atan(μ)/2).

For a prediction ``P`` and the method's verdicts ``V`` on the pairs both decide (sampled pairs
within ``band`` of the reference's boundary, degenerate and corner pairs are left out; a
prediction may leave a pair open where its own margin is within the band):
``explained`` is the share of the method's disagreements with the reference where ``V = P``,
``coverage`` the share of the pattern's own predicted disagreements the method really has (so
that a pattern is not chosen on a coincidence; required >= 0.9, except for ``closed-cone``).
The pattern with the best fit is named when it (or it with up to two more, listed under
``also``) explains at least 99% of the disagreements, and fits in *shape*: in every group of
pairs (the sampled pairs, the probes at each μ) the named patterns explain the
disagreements and have those they predict, and a tolerance widens the cone alike at every
μ (:mod:`dualgrasp.diagnosis.patterns`). Otherwise the diagnosis is ``unexplained``, with
the closest pattern and why it is not named under ``closest``, and every pattern's fit as
evidence. A method without disagreements gets ``pattern = None`` (and still its counts and
errors). :meth:`Diagnosis.finding` is its verdict for the gate
(:mod:`dualgrasp.diagnosis.gate`).

Scalar metrics (``kind="metric"``, verdict: value > 0) are also compared with the closed-form
ε (Ferrari-Canny, L1) **in the pair frame**: about the pair's midpoint with ρ half the pair
distance (:func:`dualgrasp.closure.pair_frames`), the only frame a function of two contacts
can use: relative error percentiles on force-closure pairs, and the positive values on pairs
that are not force closure.

This module keeps :class:`Diagnosis` and :func:`diagnose`, which runs the steps in order; the
steps live beside it: the per-pair angles and margins in :mod:`dualgrasp.diagnosis.geometry`,
the patterns' predictions and the choice of one in :mod:`dualgrasp.diagnosis.patterns`, the
counts, examples and ε audit in :mod:`dualgrasp.diagnosis.evidence`, the words in
:mod:`dualgrasp.diagnosis.describe`.

Examples
--------
>>> import numpy as np
>>> from dualgrasp.geometry import contacts, shapes
>>> def squeeze_only(p1, n1, p2, n2, mu):  # a common two-finger test
...     d = p2 - p1
...     return bool(abs(d[0] * n1[1] - d[1] * n1[0]) < mu * (d @ n1)
...                 and abs(d[0] * n2[1] - d[1] * n2[0]) < -mu * (d @ n2))
>>> c = contacts.sample(shapes.builtin("comb"), 40)
>>> i, j = contacts.all_pairs(40)
>>> d = diagnose(squeeze_only, *c.gather(i, j), 30.0)
>>> d.pattern, d.explained, d.errors
('squeeze-only', 1.0, 0)
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp import closure
from dualgrasp._plain import plain as _plain
from dualgrasp.closure.common import check_mode
from dualgrasp.config import DEFAULT_BAND
from dualgrasp.diagnosis.describe import describe as _describe
from dualgrasp.diagnosis.describe import example_words as _example_words
from dualgrasp.diagnosis.describe import pct
from dualgrasp.diagnosis.evidence import (
    Answers,
    ExampleInputs,
    epsilon_audit,
    example_pairs,
    failure_rows,
    source_counts,
)
from dualgrasp.diagnosis.gate import EXAMPLES, Finding
from dualgrasp.diagnosis.geometry import PairAngles, pair_angles, signed_epsilon
from dualgrasp.diagnosis.patterns import (
    COVERAGE_MIN,
    EXPLAIN_MIN,
    PATTERNS,
    TOLERANCE_MAX,
    choose,
    compare,
    fits,
    groups_of,
    scored_candidates,
)
from dualgrasp.diagnosis.probes import ProbeSet, probe_pairs
from dualgrasp.errors import InputError
from dualgrasp.methods.external import MethodAdapter, MethodOutput, as_adapter

__all__ = [
    "PATTERNS",
    "EXPLAIN_MIN",
    "COVERAGE_MIN",
    "TOLERANCE_MAX",
    "Diagnosis",
    "diagnose",
    "signed_epsilon",
]

log = logging.getLogger(__name__)

FloatArray = NDArray[np.float64]
Contacts = tuple[FloatArray, FloatArray, FloatArray, FloatArray]


# --------------------------------------------------------------------------------------
# The result
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Diagnosis:
    """What is wrong with one method, with the evidence.

    Attributes
    ----------
    method, kind : str
    pattern : str or None
        One of :data:`PATTERNS`; None when the method never disagrees with the reference.
    variant : str or None
        Which form of the pattern (``inverted-normals``, ``degrees-radians``, and the unit of
        a ``tolerance``).
    explained : float or None
        Share of the method's disagreements the pattern explains (None: no disagreements).
    explained_total : float or None
        With the patterns under ``also``.
    coverage : float or None
        Share of the pattern's predicted disagreements the method has.
    also : tuple of dict
        Further patterns explaining the rest (``pattern``, ``variant``, ``explained``).
    disagreements, extra, missing : int
        Over samples and probes; ``extra``: the method says yes, the reference no.
    samples, probes : dict
        The same counts per source, plus pairs compared, boundary and undecided pairs; for
        the probes, per family.
    errors : int
        Pairs on which the method raised (or answered with something that is not an answer).
    first_error, first_traceback : str or None
    tolerance : dict or None
        For ``tolerance``: ``unit``, ``value`` (deepest accepted miss), ``upper``
        (shallowest deeper rejected miss), ``deepest_rad``.
    epsilon : dict or None
        The ε audit of a metric.
    fits : dict
        Every pattern's best ``explained``, ``coverage``, ``fit``, ``predicted``.
    examples : tuple of dict
        Disagreeing pairs: source (``sample`` or ``probe``), indices, s1, s2, contacts,
        verdicts, margins, and whether the pattern explains it.
    adapter : dict
        The adapter's conventions, how it was called and its seconds.
    closest : dict or None
        When the pattern is ``unexplained``: the closest pattern (``pattern``, ``variant``,
        ``explained``, ``coverage``, ``predicted``) and ``why`` it is not named.
    failures : tuple of dict
        Every disagreement, worst first (those the pattern does not explain, then by the
        reference's margin, deepest first): source, pair, i, j, s1, s2, mu, the method's and
        the reference's verdicts, margin, and for probes family and label.
    """

    method: str
    kind: str
    mode: str
    half_angle_deg: float
    pattern: str | None
    variant: str | None
    explained: float | None
    explained_total: float | None
    coverage: float | None
    also: tuple[dict[str, Any], ...]
    disagreements: int
    extra: int
    missing: int
    samples: dict[str, Any]
    probes: dict[str, Any]
    errors: int
    first_error: str | None
    first_error_pair: int | None
    first_traceback: str | None
    tolerance: dict[str, Any] | None
    epsilon: dict[str, Any] | None
    fits: dict[str, dict[str, Any]]
    examples: tuple[dict[str, Any], ...]
    adapter: dict[str, Any] = field(default_factory=dict)
    closest: dict[str, Any] | None = None
    failures: tuple[dict[str, Any], ...] = ()

    def __repr__(self) -> str:
        from dualgrasp.notebook import diagnosis_repr

        return diagnosis_repr(self)

    def _repr_html_(self) -> str:
        """Jupyter: a summary table, the diagnosis in words and its examples drawn."""
        from dualgrasp.notebook import diagnosis_html

        return diagnosis_html(self)

    @property
    def summary(self) -> str:
        """The diagnosis in one sentence."""
        return self.describe()[0]

    def describe(self, examples: int = 0) -> list[str]:
        """The diagnosis in plain words, one line per finding (and up to ``examples`` pairs)."""
        lines = _describe(self)
        for e in self.examples[:examples]:
            lines.append("  e.g. " + _example_words(e))
        return lines

    def to_dict(self) -> dict[str, Any]:
        """Plain values for JSON (the ``diagnosis`` entry of ``dualgrasp check --json``)."""
        return _plain(
            {
                "method": self.method,
                "kind": self.kind,
                "pattern": self.pattern,
                "variant": self.variant,
                "explained": self.explained,
                "explained_total": self.explained_total,
                "coverage": self.coverage,
                "also": list(self.also),
                "summary": self.summary,
                "disagreements": self.disagreements,
                "extra": self.extra,
                "missing": self.missing,
                "samples": self.samples,
                "probes": self.probes,
                "errors": self.errors,
                "first_error": self.first_error,
                "first_error_pair": self.first_error_pair,
                "first_traceback": self.first_traceback,
                "tolerance": self.tolerance,
                "epsilon": self.epsilon,
                "fits": self.fits,
                "examples": list(self.examples),
                "adapter": self.adapter,
                "closest": self.closest,
                "failures": list(self.failures),
                "finding": self.finding().to_dict(),
            }
        )

    def finding(self) -> Finding:
        """The verdict on this method for the gate (:mod:`dualgrasp.diagnosis.gate`): correct,
        or a finding with its pattern, parameter, share explained and three example pairs.

        Examples
        --------
        >>> from dualgrasp.geometry import contacts, shapes
        >>> c = contacts.sample(shapes.builtin("square"), 12)
        >>> i, j = contacts.all_pairs(12)
        >>> def line_test(p1, n1, p2, n2, mu):  # the pair's line in both double cones
        ...     d = p2 - p1
        ...     return all(abs(d[0] * n[1] - d[1] * n[0]) < mu * abs(d @ n) for n in (n1, n2))
        >>> f = diagnose(line_test, *c.gather(i, j), 30.0).finding()
        >>> f.verdict, f.pattern, f.fails
        ('finding', 'sign-blind', True)
        """
        s, p = self.samples, self.probes
        return Finding(
            method=self.method,
            source="pairs",
            pattern=self.pattern,
            parameter=_parameter(self),
            explained=self.explained_total if self.pattern != "unexplained" else self.explained,
            also=tuple(a["pattern"] for a in self.also),
            disagreements=self.disagreements,
            compared=int(s.get("compared", 0)) + int(p.get("compared", 0)),
            errors=int(s.get("errors", 0)),
            closest=_closest_words(self.closest),
            examples=tuple(_example_words(e) for e in self.examples[:EXAMPLES]),
        )

    def plot_examples(self, shape: Any = None, ax: Any = None, *, normal_length: float | None = None) -> Any:  # fmt: skip
        """Draw the sampled example pairs in the work space; returns the matplotlib Axes.

        Each pair is a segment between its contacts with the inward normals as arrows: red
        where the method accepts a pair that is not force closure, blue where it misses one.
        Probe pairs are not on the shape and are not drawn.

        Parameters
        ----------
        shape : Shape, str or None
            The shape (or a built-in name / file) whose outline is drawn.
        ax : matplotlib Axes, optional
        normal_length : float, optional
            Arrow length (default 6% of the drawing's size).
        """
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(5, 5))
        points = []
        if shape is not None:
            outline = _outline(shape)
            ax.plot(outline[:, 0], outline[:, 1], color="0.3", lw=1.2)
            points.append(outline)
        shown = [e for e in self.examples if e["source"] == "sample"]
        for e in shown:
            points.append(np.array([e["p1"], e["p2"]]))
        span = np.ptp(np.vstack(points), axis=0).max() if points else 1.0
        length = normal_length if normal_length is not None else 0.06 * (span or 1.0)
        labelled: set[str] = set()
        for e in shown:
            _draw_example(ax, e, length, labelled)
        if not shown:
            ax.text(0.5, 0.5, "no sampled example\n(disagreements only on probes)" if self.disagreements else "no disagreements",
                    transform=ax.transAxes, ha="center", va="center", color="0.4")  # fmt: skip
        ax.set_aspect("equal")
        ax.set_title(self._plot_title())
        if labelled:
            ax.legend(loc="best", fontsize="small")
        return ax

    def _plot_title(self) -> str:
        title = self.method + ": " + (self.pattern or "no disagreements")
        if self.explained is not None and self.pattern:
            title += f" ({100 * self.explained:.0f}% explained)"
        return title


def _parameter(d: Diagnosis) -> str | None:
    """The named pattern's parameter or form, in a few words."""
    if d.pattern == "tolerance" and d.tolerance:
        t = d.tolerance
        return f"{t['value']:.3g} {'rad' if t['unit'] == 'rad' else 'in signed epsilon'}"
    return d.variant if d.pattern not in (None, "unexplained") else None


def _closest_words(c: dict[str, Any] | None) -> str | None:
    """The hint of an ``unexplained`` diagnosis in words."""
    if not c:
        return None
    name = c["pattern"] + (f" ({c['variant']})" if c.get("variant") else "")
    why = f", but {c['why']}" if c.get("why") else ""
    return f"{name} explains {pct(c['explained'])} of them{why}"


def _outline(shape: Any) -> FloatArray:
    """The closed outline of a shape (or a built-in name / file), as points."""
    from dualgrasp.io.files import load_shape

    sh = load_shape(shape) if not hasattr(shape, "perimeter") else shape
    verts = sh.vertices
    if verts is not None:
        return np.vstack([verts, verts[:1]])
    return sh.point(np.linspace(0.0, sh.perimeter, 400))


_COLORS = {"extra": "tab:red", "missing": "tab:blue"}
_LABELS = {"extra": "accepted, not force closure", "missing": "missed force closure"}


def _draw_example(ax: Any, e: dict[str, Any], length: float, labelled: set[str]) -> None:
    """One example pair: the segment between its contacts and its normals as arrows."""
    p = np.array([e["p1"], e["p2"]])
    n = np.array([e["n1"], e["n2"]])
    c = _COLORS[e["kind"]]
    label = None
    if e["kind"] not in labelled:
        labelled.add(e["kind"])
        label = _LABELS[e["kind"]]
    ax.plot(p[:, 0], p[:, 1], color=c, lw=1.0, alpha=0.8, label=label)
    ax.quiver(p[:, 0], p[:, 1], n[:, 0] * length, n[:, 1] * length, color=c,
              angles="xy", scale_units="xy", scale=1.0, width=0.004)  # fmt: skip


# --------------------------------------------------------------------------------------
# Diagnosing
# --------------------------------------------------------------------------------------


def _run_probes(adapter: MethodAdapter, probes: ProbeSet) -> MethodOutput:
    """The method on every probe, called once per friction coefficient."""
    m = len(probes)
    verdict = np.full(m, -1, dtype=np.int8)
    value = np.full(m, np.nan)
    raised = np.zeros(m, dtype=bool)
    first: tuple[int, str, str] | None = None
    seconds = 0.0
    calls = []
    for mu in np.unique(probes.mu):
        idx = np.flatnonzero(probes.mu == mu)
        out = adapter.evaluate(probes.p1[idx], probes.n1[idx], probes.p2[idx], probes.n2[idx], float(mu))  # fmt: skip
        verdict[idx], value[idx], raised[idx] = out.verdict, out.value, out.raised
        seconds += out.seconds
        calls.append(out.calls)
        if first is None and out.errors:
            k = int(idx[out.first_error_pair])
            first = (k, out.first_error or "", out.first_traceback or "")
    return MethodOutput(
        name=adapter.name or "method",
        kind=adapter.kind,
        verdict=verdict,
        value=value,
        raised=raised,
        errors=int(raised.sum()),
        first_error=None if first is None else first[1],
        first_error_pair=None if first is None else first[0],
        first_traceback=None if first is None else first[2],
        calls=calls[0] if len(set(calls)) == 1 else ", ".join(calls),
        seconds=seconds,
    )


def diagnose(
    method: MethodAdapter | Callable[..., Any] | str,
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    half_angle_deg: float,
    *,
    mode: str = "any",
    band: float = DEFAULT_BAND,
    output: MethodOutput | None = None,
    probes: bool = True,
    exclude: ArrayLike | None = None,
    i: ArrayLike | None = None,
    j: ArrayLike | None = None,
    s1: ArrayLike | None = None,
    s2: ArrayLike | None = None,
    max_examples: int = 8,
) -> Diagnosis:
    """Diagnose a method's disagreements with the closed-form reference.

    Parameters
    ----------
    method : MethodAdapter, callable or str
        The method (a callable is wrapped with the default conventions; a string is an
        import path or entry-point name, see :func:`dualgrasp.methods.external.load_method`).
    p1, n1, p2, n2 : array_like (M, 2)
        The sampled pairs: positions and **inward** unit normals.
    half_angle_deg : float
        Cone half-angle of the check (μ = tan θ is passed to the method).
    mode : {"any", "squeeze", "spread"}
        Orientations the reference allows.
    band : float
        Sampled pairs within this many radians of the reference's boundary are not compared.
    output : MethodOutput, optional
        The method's answers on these pairs if already computed (by the cross-checker).
    probes : bool
        Also ask the method about the probe battery (:func:`dualgrasp.diagnosis.probes.probe_pairs`).
    exclude : bool array (M,), optional
        Pairs not to compare (contacts on corners).
    i, j, s1, s2 : array_like (M,), optional
        Contact indices and arc lengths, shown in the examples.
    max_examples : int

    Returns
    -------
    Diagnosis
    """
    adapter = method if isinstance(method, MethodAdapter) else as_adapter(method)
    mode = check_mode(mode)
    deg = _half_angle(half_angle_deg)
    theta = math.radians(deg)
    contacts: Contacts = closure.common.as_pairs(p1, n1, p2, n2)
    output = _sample_output(adapter, contacts, theta, output)
    excl = None if exclude is None else np.asarray(exclude, dtype=bool)
    answers = _answers(adapter, contacts, theta, output, band=band, probes=probes, exclude=excl)
    labels = {"i": i, "j": j, "s1": s1, "s2": s2}
    diag = _diagnosis(adapter, mode, deg, answers, labels, max_examples)
    if diag.errors:
        log.warning(
            "method %s raised on %d of %d pairs and probes (first: %s); those are undecided",
            diag.method, diag.errors, len(answers.verdict), diag.first_error,
        )  # fmt: skip
    log.info("%s: %s", diag.method, diag.summary)
    return diag


def _half_angle(half_angle_deg: float) -> float:
    deg = float(half_angle_deg)
    if not (math.isfinite(deg) and 0.0 <= deg < 90.0):
        raise InputError(f"half-angle must be in [0, 90) degrees, got {half_angle_deg!r}")
    return deg


def _sample_output(
    adapter: MethodAdapter, contacts: Contacts, theta: float, output: MethodOutput | None
) -> MethodOutput:
    """The method's answers on the sampled pairs: ``output`` checked, or asked for."""
    m = contacts[0].shape[0]
    if output is None:
        return adapter.evaluate(*contacts, math.tan(theta))
    if len(output) != m:
        raise InputError(f"output has {len(output)} answers for {m} pairs")
    return output


def _answers(
    adapter: MethodAdapter,
    contacts: Contacts,
    theta: float,
    output: MethodOutput,
    *,
    band: float,
    probes: bool,
    exclude: NDArray[np.bool_] | None,
) -> Answers:
    """The sampled pairs' answers and angles, then (if ``probes``) the probes', by μ."""
    parts = [pair_angles(*contacts, theta, width=band, probe=False, exclude=exclude)]
    verdicts, values = [output.verdict], [output.value]
    pr, pout, order = None, None, np.zeros(0, dtype=np.intp)
    if probes:
        pr = probe_pairs()
        pout = _run_probes(adapter, pr)
        for mu in np.unique(pr.mu):
            idx = np.flatnonzero(pr.mu == mu)
            pick = (pr.p1[idx], pr.n1[idx], pr.p2[idx], pr.n2[idx])
            parts.append(pair_angles(*pick, math.atan(float(mu)), width=0.0, probe=True))
        order = np.concatenate([np.flatnonzero(pr.mu == mu) for mu in np.unique(pr.mu)])
        verdicts.append(pout.verdict[order])
        values.append(pout.value[order])
    verdict = np.concatenate(verdicts).astype(np.int8)
    g = PairAngles.concat(parts)
    return Answers(g, verdict, np.concatenate(values), output, contacts, pr, pout, order)


def _diagnosis(
    adapter: MethodAdapter,
    mode: str,
    deg: float,
    answers: Answers,
    labels: dict[str, Any],
    max_examples: int,
) -> Diagnosis:
    """Fit the patterns to the answers and gather the evidence."""
    g = answers.pairs
    cmp = compare(g, answers.verdict, mode)
    groups = groups_of(g)
    cands = scored_candidates(g, mode, cmp, adapter.kind, groups)
    choice = choose(cands, cmp, groups)
    explained_by = choice.explained_by(cmp.dis)
    inputs = ExampleInputs(answers, cmp, explained_by, labels, max_examples, choice.prefer_unexplained)  # fmt: skip
    counts = source_counts(answers, cmp)
    errors, first_error, first_pair, first_tb = _first_error(answers)
    return Diagnosis(
        method=adapter.name or "method",
        kind=adapter.kind,
        mode=mode,
        half_angle_deg=deg,
        pattern=choice.pattern,
        variant=choice.variant,
        explained=choice.explained,
        explained_total=choice.total,
        coverage=choice.coverage,
        also=tuple(choice.also),
        disagreements=choice.disagreements,
        extra=int((cmp.dis & (cmp.verdict == 1)).sum()),
        missing=int((cmp.dis & (cmp.verdict == 0)).sum()),
        samples=counts["sample"],
        probes=counts["probe"] if answers.probes is not None else {"pairs": 0},
        errors=errors,
        first_error=first_error,
        first_error_pair=first_pair,
        first_traceback=first_tb,
        tolerance=choice.tolerance,
        epsilon=epsilon_audit(answers, cmp) if adapter.kind == "metric" else None,
        fits=fits(cands),
        examples=tuple(example_pairs(inputs)),
        adapter=_adapter_info(adapter, answers),
        closest=choice.hint,
        failures=tuple(failure_rows(inputs)),
    )


def _first_error(answers: Answers) -> tuple[int, str | None, int | None, str | None]:
    """(errors, first error, its pair, its traceback) over the sampled pairs and probes;
    a probe's error is named as such, its pair is then None."""
    output, pout = answers.output, answers.probe_output
    errors = output.errors + (pout.errors if pout is not None else 0)
    first_error, first_pair, first_tb = output.first_error, output.first_error_pair, output.first_traceback  # fmt: skip
    if first_error is None and pout is not None and pout.errors:
        first_error = f"{pout.first_error} (on probe {pout.first_error_pair})"
        first_pair, first_tb = None, pout.first_traceback
    return errors, first_error, first_pair, first_tb


def _adapter_info(adapter: MethodAdapter, answers: Answers) -> dict[str, Any]:
    """The adapter's conventions, how it was called, and the seconds it took."""
    pout = answers.probe_output
    info = dict(adapter.conventions())
    info["calls"] = answers.output.calls
    info["seconds"] = float(answers.output.seconds + (pout.seconds if pout is not None else 0.0))
    return info
