"""Name the bug behind a force-closure method's disagreements, and audit a quality metric.

A method's verdicts are compared with the reference, the closed-form two-sided Nguyen test
in the check's mode (docs/method.md section 6), on the sampled pairs and on the shape-independent probes of
:mod:`dualgrasp.diagnosis.probes` (at the probes' own μ). Each known bug pattern predicts the verdicts
a method with that bug gives:

``sign-blind``
    the sign-blind line test (the pair's line inside both double cones, docs/method.md section 3): its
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
    two-sided test audited in a one-sided mode.

For a prediction ``P`` and the method's verdicts ``V`` on the pairs both decide (sampled pairs
within ``band`` of the reference's boundary, degenerate and corner pairs are left out; a
prediction may leave a pair open where its own margin is within the band):
``explained`` is the share of the method's disagreements with the reference where ``V = P``,
``coverage`` the share of the pattern's own predicted disagreements the method really has (so
that a pattern is not chosen on a coincidence; required >= 0.9, except for ``closed-cone``).
The pattern with the best fit is named when it (or it with up to two more, listed under
``also``) explains at least 99% of the disagreements; otherwise the diagnosis is
``unexplained``, with every pattern's fit as evidence. A method without disagreements gets
``pattern = None`` (and still its counts and errors).

Scalar metrics (``kind="metric"``, verdict: value > 0) are also compared with the closed-form
ε (Ferrari-Canny, L1) **in the pair frame**: about the pair's midpoint with ρ half the pair
distance (:func:`dualgrasp.closure.pair_frames`), the only frame a function of two contacts
can use: relative error percentiles on force-closure pairs, and the positive values on pairs
that are not force closure.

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
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp import closure
from dualgrasp._plain import plain as _plain
from dualgrasp.closure.common import check_mode
from dualgrasp.config import DEFAULT_BAND
from dualgrasp.diagnosis.probes import FAMILIES, ProbeSet, probe_pairs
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

#: Pattern names, in the order of preference when two predict the same verdicts.
PATTERNS: tuple[str, ...] = (
    "closed-cone",
    "tolerance",
    "sign-blind",
    "squeeze-only",
    "two-sided",
    "inverted-normals",
    "degrees-radians",
    "unexplained",
)
#: Share of the disagreements the named pattern(s) must explain.
EXPLAIN_MIN = 0.99
#: Share of a pattern's own predicted disagreements the method must have.
COVERAGE_MIN: dict[str, float] = {"closed-cone": 0.0}
_COVERAGE_DEFAULT = 0.9
#: Largest tolerance still called "small", per unit.
TOLERANCE_MAX: dict[str, float] = {"rad": 0.05, "epsilon": 0.05}
#: Probe margins closer to 0 than this are the exact zeros they were built to be.
_SNAP = 1e-12

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


# --------------------------------------------------------------------------------------
# Geometry of the pairs
# --------------------------------------------------------------------------------------


def signed_epsilon(
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    theta: float,
    center: ArrayLike | None = None,
    rho: ArrayLike | None = None,
) -> FloatArray:
    """Signed Ferrari-Canny ε: distance of the origin to the nearest face plane of the
    edge-wrench tetrahedron, positive inside (where it equals ε), negative outside.

    Outside, its magnitude is the largest violation of a face plane, which is what a "within
    tol of containing the origin" test compares with its tolerance. The frame defaults to the
    pair frame (:func:`dualgrasp.closure.pair_frames`). NaN for degenerate pairs.

    Examples
    --------
    An antipodal pair at θ = 45° (ε = 1/√6), and a pair whose chord is 26.6° off the normals
    at θ = 22.5°:

    >>> s = signed_epsilon([[-1, 0]], [[1, 0]], [[1, 0]], [[-1, 0]], np.pi / 4)
    >>> round(float(s[0]), 6), round(1 / 6**0.5, 6)
    (0.408248, 0.408248)
    >>> bool(signed_epsilon([[0, 0]], [[1, 0]], [[2, 1]], [[-1, 0]], np.pi / 8)[0] < 0)
    True
    """
    p1a, n1a, p2a, n2a = closure.common.as_pairs(p1, n1, p2, n2)
    if center is None or rho is None:
        center, rho = closure.pair_frames(p1a, p2a)
    W = closure.edge_wrenches(closure.grasp_matrix(p1a, n1a, p2a, n2a, center, rho), theta)
    m = p1a.shape[0]
    out = np.full(m, np.inf)
    bad = np.zeros(m, dtype=bool)
    faces = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        for j, (a, b, c) in enumerate(faces):
            A, B, C, V = W[:, :, a], W[:, :, b], W[:, :, c], W[:, :, j]
            nrm = np.cross(B - A, C - A)
            length = np.sqrt(np.einsum("ij,ij->i", nrm, nrm))
            side = np.einsum("ij,ij->i", nrm, V - A)
            origin = -np.einsum("ij,ij->i", nrm, A)
            bad |= (length == 0) | (side == 0)
            out = np.minimum(out, np.sign(side) * origin / length)
    out[bad | ~np.isfinite(out)] = np.nan
    if theta == 0.0:
        out[:] = np.nan
    return out


def _angles(p1: FloatArray, n1: FloatArray, p2: FloatArray, n2: FloatArray):
    """angle(d, n1), angle(d, n2) in [0, π] (as in dualgrasp.closure.closed_form)."""
    dx = p2[:, 0] - p1[:, 0]
    dy = p2[:, 1] - p1[:, 1]
    a1 = np.arctan2(np.abs(dx * n1[:, 1] - dy * n1[:, 0]), dx * n1[:, 0] + dy * n1[:, 1])
    a2 = np.arctan2(np.abs(dx * n2[:, 1] - dy * n2[:, 0]), dx * n2[:, 0] + dy * n2[:, 1])
    return a1, a2


@dataclass
class _Pairs:
    """Everything the patterns need, per pair, for samples followed by probes."""

    theta: FloatArray
    a1: FloatArray
    a2: FloatArray
    squeeze: FloatArray
    spread: FloatArray
    dual: FloatArray
    seps: FloatArray
    eps: FloatArray
    width: FloatArray  # where a prediction's margin is this close to 0 it is left open
    probe: BoolArray
    valid: BoolArray  # not degenerate, not excluded

    @staticmethod
    def concat(parts: Sequence[_Pairs]) -> _Pairs:
        return _Pairs(
            *(np.concatenate([getattr(p, f) for p in parts]) for f in _Pairs.__dataclass_fields__)
        )


def _geometry(
    p1: FloatArray,
    n1: FloatArray,
    p2: FloatArray,
    n2: FloatArray,
    theta: float,
    *,
    width: float,
    probe: bool,
    exclude: BoolArray | None = None,
) -> _Pairs:
    m = p1.shape[0]
    mg = closure.nguyen_margins(p1, n1, p2, n2, theta)
    a1, a2 = _angles(p1, n1, p2, n2)
    center, rho = closure.pair_frames(p1, p2)
    seps = signed_epsilon(p1, n1, p2, n2, theta, center, rho)
    with np.errstate(invalid="ignore"):
        eps, _ = closure.epsilon_metric(p1, n1, p2, n2, theta, center, rho)
    sq, sp, du = mg.squeeze.copy(), mg.spread.copy(), mg.dual.copy()
    if probe:
        for arr in (sq, sp, du, seps):
            arr[np.abs(arr) < _SNAP] = 0.0
    valid = ~mg.degenerate
    if exclude is not None:
        valid &= ~exclude
    return _Pairs(
        theta=np.full(m, float(theta)),
        a1=a1,
        a2=a2,
        squeeze=sq,
        spread=sp,
        dual=du,
        seps=seps,
        eps=eps,
        width=np.full(m, float(width)),
        probe=np.full(m, probe),
        valid=valid,
    )


def _combine(mode: str, squeeze: FloatArray, spread: FloatArray) -> FloatArray:
    if mode == "squeeze":
        return squeeze
    if mode == "spread":
        return spread
    return np.maximum(squeeze, spread)


def _decide(margin: FloatArray, width: FloatArray, *, closed: bool = False) -> NDArray[np.int8]:
    """1 where margin > 0 (>= 0 if closed), 0 below, -1 (open) within width or NaN."""
    with np.errstate(invalid="ignore"):
        p = (margin >= 0) if closed else (margin > 0)
        out = p.astype(np.int8)
        out[~np.isfinite(margin) | (np.abs(margin) < width)] = -1
    return out


# --------------------------------------------------------------------------------------
# Patterns
# --------------------------------------------------------------------------------------


@dataclass
class _Candidate:
    pattern: str
    variant: str | None
    prediction: NDArray[np.int8]
    extra: dict[str, Any] | None = None
    explained: float = 0.0
    coverage: float | None = None
    fit: float = 0.0
    predicted: int = 0
    ok: BoolArray | None = None

    def key(self) -> tuple[float, float, float, int]:
        return (
            self.explained,
            -1.0 if self.coverage is None else self.coverage,
            self.fit,
            -PATTERNS.index(self.pattern),
        )

    def eligible(self) -> bool:
        need = COVERAGE_MIN.get(self.pattern, _COVERAGE_DEFAULT)
        return self.coverage is not None and self.predicted > 0 and self.coverage >= need


def _fixed_candidates(g: _Pairs, mode: str) -> list[_Candidate]:
    th, a1, a2, w = g.theta, g.a1, g.a2, g.width
    b1, b2 = np.pi - a1, np.pi - a2
    ref_margin = _combine(mode, g.squeeze, g.spread)
    out = [
        _Candidate("sign-blind", None, _decide(g.dual, w)),
        _Candidate("squeeze-only", None, _decide(g.squeeze, w)),
        _Candidate("closed-cone", None, _decide(ref_margin, w, closed=True)),
    ]
    if mode != "any":
        out.append(_Candidate("two-sided", None, _decide(np.maximum(g.squeeze, g.spread), w)))
    # Negated normals: angle(d, -n) = π - angle(d, n).
    first_sq, first_sp = th - np.maximum(b1, b2), th - np.maximum(a1, a2)
    inverted = (
        ("both normals", _combine(mode, g.spread, g.squeeze)),
        ("both normals, squeeze test (a spread-only test)", g.spread),
        ("normal of contact 1", _combine(mode, first_sq, first_sp)),
        ("normal of contact 2", _combine(mode, first_sp, first_sq)),
        ("normal of contact 1, squeeze test", first_sq),
        ("normal of contact 2, squeeze test", first_sp),
    )
    for variant, margin in inverted:
        out.append(_Candidate("inverted-normals", variant, _decide(margin, w)))
    for variant, new in (
        ("theta*pi/180", th * (np.pi / 180.0)),
        ("theta*180/pi capped at 90 deg", np.minimum(th * (180.0 / np.pi), np.pi / 2)),
        ("theta*180/pi", th * (180.0 / np.pi)),
    ):
        margin = _combine(mode, g.squeeze - th + new, g.spread - th + new)
        out.append(_Candidate("degrees-radians", variant, _decide(margin, w)))
    # Keep one candidate per distinct prediction (the first, in order of preference).
    seen: list[NDArray[np.int8]] = []
    unique = []
    for c in sorted(out, key=lambda c: PATTERNS.index(c.pattern)):
        if any(np.array_equal(c.prediction, s) for s in seen):
            continue
        seen.append(c.prediction)
        unique.append(c)
    return unique


def _depths(g: _Pairs, mode: str, ref: NDArray[np.int8]) -> dict[str, FloatArray]:
    rad = -_combine(mode, g.squeeze, g.spread)
    eps = -g.seps.copy()
    if mode != "any":
        # The hull contains the origin, but the mode forbids the orientation: not a near miss.
        with np.errstate(invalid="ignore"):
            eps[(ref == 0) & (g.seps > 0)] = np.inf
    return {"rad": rad, "epsilon": eps}


def _tolerance_candidates(
    g: _Pairs, mode: str, ref: NDArray[np.int8], verdict: NDArray[np.int8], use: BoolArray
) -> list[_Candidate]:
    out = []
    extra = use & (verdict == 1) & (ref == 0)
    for unit, depth in _depths(g, mode, ref).items():
        with np.errstate(invalid="ignore"):
            near = extra & np.isfinite(depth) & (depth > 0) & (depth <= TOLERANCE_MAX[unit])
        if not near.any():
            continue
        tau = float(depth[near].max())
        with np.errstate(invalid="ignore"):
            deeper = use & (ref == 0) & (verdict == 0) & (depth > tau)
            upper = float(depth[deeper].min()) if deeper.any() else None
            pred = ref.copy()
            miss = ref == 0
            pred[miss & (depth > 0) & (depth <= tau)] = 1
            pred[miss & (depth == 0)] = -1
            pred[miss & ~np.isfinite(depth)] = 0
            rad_depth = -_combine(mode, g.squeeze, g.spread)
        info = {
            "unit": unit,
            "value": tau,
            "upper": upper,
            "accepted_misses": int(near.sum()),
            "deepest_rad": float(np.nanmax(rad_depth[near])),
        }
        out.append(_Candidate("tolerance", unit, pred.astype(np.int8), info))
    return out


def _score(c: _Candidate, verdict: NDArray[np.int8], ref: NDArray[np.int8], use: BoolArray) -> None:
    p = c.prediction
    ok = (p == -1) | (p == verdict)
    dis = use & (verdict != ref)
    nd = int(dis.sum())
    c.explained = float((dis & ok).sum() / nd) if nd else 1.0
    pred = use & (p >= 0) & (p != ref)
    c.predicted = int(pred.sum())
    c.coverage = float((pred & (verdict == p)).sum() / c.predicted) if c.predicted else None
    nu = int(use.sum())
    c.fit = float((use & ok).sum() / nu) if nu else 1.0
    c.ok = ok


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
            }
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
            from dualgrasp.io.files import load_shape

            sh = load_shape(shape) if not hasattr(shape, "perimeter") else shape
            verts = sh.vertices
            if verts is not None:
                outline = np.vstack([verts, verts[:1]])
            else:
                outline = sh.point(np.linspace(0.0, sh.perimeter, 400))
            ax.plot(outline[:, 0], outline[:, 1], color="0.3", lw=1.2)
            points.append(outline)
        shown = [e for e in self.examples if e["source"] == "sample"]
        for e in shown:
            points.append(np.array([e["p1"], e["p2"]]))
        span = np.ptp(np.vstack(points), axis=0).max() if points else 1.0
        length = normal_length if normal_length is not None else 0.06 * (span or 1.0)
        colors = {"extra": "tab:red", "missing": "tab:blue"}
        labelled = set()
        for e in shown:
            p = np.array([e["p1"], e["p2"]])
            n = np.array([e["n1"], e["n2"]])
            c = colors[e["kind"]]
            label = None
            if e["kind"] not in labelled:
                labelled.add(e["kind"])
                label = {"extra": "accepted, not force closure", "missing": "missed force closure"}[e["kind"]]  # fmt: skip
            ax.plot(p[:, 0], p[:, 1], color=c, lw=1.0, alpha=0.8, label=label)
            ax.quiver(p[:, 0], p[:, 1], n[:, 0] * length, n[:, 1] * length, color=c,
                      angles="xy", scale_units="xy", scale=1.0, width=0.004)  # fmt: skip
        if not shown:
            ax.text(0.5, 0.5, "no sampled example\n(disagreements only on probes)" if self.disagreements else "no disagreements",
                    transform=ax.transAxes, ha="center", va="center", color="0.4")  # fmt: skip
        ax.set_aspect("equal")
        title = self.method + ": " + (self.pattern or "no disagreements")
        if self.explained is not None and self.pattern:
            title += f" ({100 * self.explained:.0f}% explained)"
        ax.set_title(title)
        if labelled:
            ax.legend(loc="best", fontsize="small")
        return ax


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
    deg = float(half_angle_deg)
    if not (math.isfinite(deg) and 0.0 <= deg < 90.0):
        raise InputError(f"half-angle must be in [0, 90) degrees, got {half_angle_deg!r}")
    theta = math.radians(deg)
    P1, N1, P2, N2 = closure.common.as_pairs(p1, n1, p2, n2)
    m = P1.shape[0]
    if output is None:
        output = adapter.evaluate(P1, N1, P2, N2, math.tan(theta))
    elif len(output) != m:
        raise InputError(f"output has {len(output)} answers for {m} pairs")
    excl = None if exclude is None else np.asarray(exclude, dtype=bool)
    parts = [_geometry(P1, N1, P2, N2, theta, width=band, probe=False, exclude=excl)]
    verdicts = [output.verdict]
    values = [output.value]
    pr = probe_pairs() if probes else None
    pout = None
    if pr is not None:
        pout = _run_probes(adapter, pr)
        for mu in np.unique(pr.mu):
            idx = np.flatnonzero(pr.mu == mu)
            th_mu = math.atan(float(mu))
            pick = (pr.p1[idx], pr.n1[idx], pr.p2[idx], pr.n2[idx])
            parts.append(_geometry(*pick, th_mu, width=0.0, probe=True))
        order = np.concatenate([np.flatnonzero(pr.mu == mu) for mu in np.unique(pr.mu)])
        verdicts.append(pout.verdict[order])
        values.append(pout.value[order])
    else:
        order = np.zeros(0, dtype=np.intp)
    g = _Pairs.concat(parts)
    verdict = np.concatenate(verdicts).astype(np.int8)
    value = np.concatenate(values)
    ref_margin = _combine(mode, g.squeeze, g.spread)
    ref = _decide(ref_margin, g.width)
    with np.errstate(invalid="ignore"):
        boundary = g.valid & ~g.probe & (np.abs(ref_margin) < g.width)
    use = g.valid & (ref >= 0) & (verdict >= 0)
    dis = use & (verdict != ref)

    tol = _tolerance_candidates(g, mode, ref, verdict, use)
    # Equal fits in both units (max() keeps the first): a metric's tolerance in its own unit.
    preferred = "epsilon" if adapter.kind == "metric" else "rad"
    tol.sort(key=lambda c: c.variant != preferred)
    cands = _fixed_candidates(g, mode) + tol
    for c in cands:
        _score(c, verdict, ref, use)
    estimates = {c.variant: {"value": c.extra["value"], "upper": c.extra["upper"], "explained": c.explained, "coverage": c.coverage} for c in tol if c.extra}  # fmt: skip
    for c in tol:
        if c.extra is not None:
            c.extra["estimates"] = estimates
    chosen, also, total = _choose(cands, dis)
    nd = int(dis.sum())
    if nd == 0:
        pattern = None
    elif chosen is None:
        pattern = "unexplained"
    else:
        pattern = chosen.pattern
    explained_by = np.zeros_like(dis)
    if chosen is not None and nd:
        explained_by = dis & chosen.ok
    fits = _fits(cands)

    src = {"sample": ~g.probe, "probe": g.probe}
    counts = {}
    for name, sel in src.items():
        d = dis & sel
        counts[name] = {
            "pairs": int(sel.sum()),
            "compared": int((use & sel).sum()),
            "disagreements": int(d.sum()),
            "extra": int((d & (verdict == 1)).sum()),
            "missing": int((d & (verdict == 0)).sum()),
            "undecided": int((sel & g.valid & (verdict < 0)).sum()),
        }
    counts["sample"]["boundary"] = int(boundary.sum())
    counts["sample"]["excluded"] = int((~g.valid & ~g.probe).sum())
    counts["sample"]["errors"] = output.errors
    if pr is not None and pout is not None:
        fam = np.array(pr.family, dtype=object)[order]
        counts["probe"]["errors"] = pout.errors
        counts["probe"]["by_family"] = {
            f: {
                "pairs": int((fam == f).sum()),
                "disagreements": int((dis[g.probe] & (fam == f)).sum()),
            }
            for f in FAMILIES
        }
    examples = _examples(
        g, dis, explained_by, verdict, value, ref, ref_margin, output, pr, order, m,
        i, j, s1, s2, P1, N1, P2, N2, max_examples, prefer_unexplained=pattern == "unexplained" or (chosen is not None and chosen.explained < 1.0),
    )  # fmt: skip
    index = np.concatenate([np.arange(m), order]).astype(np.intp)
    eps_audit = (
        _epsilon_audit(g, verdict, value, ref, use, ref_margin, index)
        if adapter.kind == "metric"
        else None
    )
    errors = output.errors + (pout.errors if pout is not None else 0)
    first_error, first_pair, first_tb = output.first_error, output.first_error_pair, output.first_traceback  # fmt: skip
    if first_error is None and pout is not None and pout.errors:
        first_error = f"{pout.first_error} (on probe {pout.first_error_pair})"
        first_pair, first_tb = None, pout.first_traceback
    info = dict(adapter.conventions())
    info["calls"] = output.calls
    info["seconds"] = float(output.seconds + (pout.seconds if pout is not None else 0.0))
    named_tolerance = chosen is not None and chosen.pattern == "tolerance" and nd
    tolerance = chosen.extra if named_tolerance and chosen is not None else None
    diag = Diagnosis(
        method=adapter.name or "method",
        kind=adapter.kind,
        mode=mode,
        half_angle_deg=deg,
        pattern=pattern,
        variant=None if chosen is None or not nd else chosen.variant,
        explained=None if not nd else (chosen.explained if chosen is not None else total),
        explained_total=None if not nd else total,
        coverage=None if not nd or chosen is None else chosen.coverage,
        also=tuple(also),
        disagreements=nd,
        extra=int((dis & (verdict == 1)).sum()),
        missing=int((dis & (verdict == 0)).sum()),
        samples=counts["sample"],
        probes=counts["probe"] if pr is not None else {"pairs": 0},
        errors=errors,
        first_error=first_error,
        first_error_pair=first_pair,
        first_traceback=first_tb,
        tolerance=tolerance,
        epsilon=eps_audit,
        fits=fits,
        examples=tuple(examples),
        adapter=info,
    )
    if errors:
        log.warning(
            "method %s raised on %d of %d pairs and probes (first: %s); those are undecided",
            diag.method, errors, m + len(order), first_error,
        )  # fmt: skip
    log.info("%s: %s", diag.method, diag.summary)
    return diag


def _choose(
    cands: list[_Candidate], dis: BoolArray
) -> tuple[_Candidate | None, list[dict[str, Any]], float | None]:
    nd = int(dis.sum())
    if nd == 0:
        return None, [], None
    eligible = [c for c in cands if c.eligible() and c.ok is not None and (dis & c.ok).any()]
    if not eligible:
        return None, [], 0.0
    primary = max(eligible, key=_Candidate.key)
    covered = dis & primary.ok
    also: list[dict[str, Any]] = []
    for _ in range(2):
        if covered.sum() >= nd:
            break
        rest = dis & ~covered
        gain = [(int((rest & c.ok).sum()), c) for c in eligible if c is not primary]
        gain = [(n, c) for n, c in gain if n > 0 and all(a["pattern"] != c.pattern for a in also)]
        if not gain:
            break
        n, c = max(gain, key=lambda t: (t[0], t[1].key()))
        also.append({"pattern": c.pattern, "variant": c.variant, "explained": n / nd})
        covered |= dis & c.ok
    total = float(covered.sum() / nd)
    if total < EXPLAIN_MIN or primary.explained < 0.5:
        return None, [], total
    return primary, also, total


def _fits(cands: list[_Candidate]) -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {}
    for c in sorted(cands, key=_Candidate.key, reverse=True):
        if c.pattern in out:
            continue
        out[c.pattern] = {
            "variant": c.variant,
            "explained": c.explained,
            "coverage": c.coverage,
            "fit": c.fit,
            "predicted": c.predicted,
        }
    return {p: out[p] for p in PATTERNS if p in out}


def _examples(
    g: _Pairs, dis: BoolArray, explained_by: BoolArray, verdict: NDArray[np.int8],
    value: FloatArray, ref: NDArray[np.int8], ref_margin: FloatArray, output: MethodOutput,
    pr: ProbeSet | None, order: NDArray[np.intp], m: int,
    i: Any, j: Any, s1: Any, s2: Any,
    P1: FloatArray, N1: FloatArray, P2: FloatArray, N2: FloatArray,
    max_examples: int, *, prefer_unexplained: bool,
) -> list[dict[str, Any]]:  # fmt: skip
    def pick(sel: BoolArray, k: int) -> list[int]:
        idx = np.flatnonzero(sel)
        if prefer_unexplained:
            idx = np.concatenate([idx[~explained_by[idx]], idx[explained_by[idx]]])
            return idx[:k].tolist()
        if len(idx) <= k:
            return idx.tolist()
        return idx[np.linspace(0, len(idx) - 1, k).round().astype(int)].tolist()

    n_sample = int((dis & ~g.probe).sum())
    n_probe = int((dis & g.probe).sum())
    k_probe = min(n_probe, max(2, max_examples - n_sample)) if n_probe else 0
    k_sample = min(n_sample, max_examples - k_probe)
    chosen = pick(dis & ~g.probe, k_sample) + pick(dis & g.probe, k_probe)
    arr = {name: (None if a is None else np.asarray(a)) for name, a in (("i", i), ("j", j), ("s1", s1), ("s2", s2))}  # fmt: skip
    out = []
    for k in chosen:
        e: dict[str, Any] = {}
        if k < m:
            e["source"] = "sample"
            e["pair"] = k
            for name, a in arr.items():
                if a is not None:
                    e[name] = a[k].item()
            e.update(p1=P1[k].tolist(), n1=N1[k].tolist(), p2=P2[k].tolist(), n2=N2[k].tolist())
        else:
            q = int(order[k - m])
            e["source"] = "probe"
            assert pr is not None
            row = pr.row(q)
            e.update(row)
            e["pair"] = q
        if k < m:
            e["mu"] = float(np.tan(g.theta[k]))
        e["kind"] = "extra" if verdict[k] == 1 else "missing"
        e["method"] = bool(verdict[k] == 1)
        e["reference"] = bool(ref[k] == 1)
        if output.kind == "metric":
            e["value"] = float(value[k])
        e["margin_rad"] = float(ref_margin[k])
        e["squeeze_margin_rad"] = float(g.squeeze[k])
        e["spread_margin_rad"] = float(g.spread[k])
        e["dual_margin_rad"] = float(g.dual[k])
        e["signed_epsilon"] = float(g.seps[k])
        e["explained"] = bool(explained_by[k])
        out.append(e)
    return out


def _epsilon_audit(
    g: _Pairs, verdict: NDArray[np.int8], value: FloatArray, ref: NDArray[np.int8],
    use: BoolArray, margin: FloatArray, index: NDArray[np.intp],
) -> dict[str, Any]:  # fmt: skip
    """``index``: each pair's index in its own source (sample pair or probe number)."""
    eps_ref = np.where(ref == 1, g.eps, 0.0)
    out: dict[str, Any] = {"frame": "pair midpoint, rho = half the pair distance"}
    for name, sel in (("samples", ~g.probe), ("probes", g.probe)):
        closing = use & sel & (ref == 1) & np.isfinite(value) & (eps_ref > 0)
        rel = (value[closing] - eps_ref[closing]) / eps_ref[closing]
        absrel = np.abs(rel)
        pos = use & sel & (ref == 0) & np.isfinite(value) & (value > 0)
        entry: dict[str, Any] = {
            "closure_pairs": int(closing.sum()),
            "nonpositive_on_closure": int((use & sel & (ref == 1) & (value <= 0)).sum()),
            "positive_on_non_closure": int(pos.sum()),
            "max_positive_on_non_closure": float(value[pos].max()) if pos.any() else None,
        }
        if closing.any():
            q = np.percentile(absrel, [50, 90, 99])
            entry["relative_error"] = {
                "median": float(np.median(rel)),
                "abs_p50": float(q[0]),
                "abs_p90": float(q[1]),
                "abs_p99": float(q[2]),
                "abs_max": float(absrel.max()),
            }
        else:
            entry["relative_error"] = None
        if pos.any():
            # The deepest misses first: those are the ones a tolerance lets through.
            k = np.flatnonzero(pos)
            k = k[np.argsort(g.seps[k], kind="stable")][:5]
            entry["positive_examples"] = [
                {"pair": int(index[x]), "value": float(value[x]), "signed_epsilon": float(g.seps[x]),
                 "margin_rad": float(margin[x])}
                for x in k
            ]  # fmt: skip
        out[name] = entry
    return out


# --------------------------------------------------------------------------------------
# Plain words
# --------------------------------------------------------------------------------------

_WHAT = {
    "sign-blind": "its extra verdicts are the mixed pairs: the pair's line lies in both "
    "friction cones, but one finger would have to pull. It tests lines, not forces",
    "squeeze-only": "it misses the spread grasps (fingers pushing apart): it only tests squeezing",
    "closed-cone": "it accepts pairs exactly on a friction-cone edge: it tests |f_t| <= mu f_n, "
    "but force closure needs the internal force strictly inside both cones",
    "two-sided": "it accepts both finger orientations, but this check allows only one (mode)",
    "inverted-normals": "its verdicts are those of the test with the normals negated: check "
    "whether it expects outward normals (normals='outward', ',outward' on the command line)",
    "degrees-radians": "its verdicts are the reference's with the cone half-angle converted "
    "between degrees and radians wrongly",
}


def _pct(x: float | None) -> str:
    if x is None:
        return "-"
    return f"{100 * x:.1f}%" if x < 0.9995 or x == 1 else f"{100 * x:.2f}%"


def _example_words(e: dict[str, Any]) -> str:
    says = "yes" if e["method"] else "no"
    truth = "force closure" if e["reference"] else "not force closure"
    if e["source"] == "sample":
        if e.get("s1") is not None and math.isfinite(e["s1"]):
            where = f"pair ({e.get('i', '?')}, {e.get('j', '?')}) at s = ({e['s1']:.4g}, {e['s2']:.4g})"  # fmt: skip
        else:
            where = f"pair {e['pair']} of the list"
    else:
        where = f"probe {e['pair']} ({e['label']})"
    margins = (
        f"squeeze margin {e['squeeze_margin_rad']:.3g} rad, spread {e['spread_margin_rad']:.3g}, "
        f"line {e['dual_margin_rad']:.3g}"
    )
    return f"{where}: method {says}, {truth}; {margins}"


def _describe(d: Diagnosis) -> list[str]:
    s, p = d.samples, d.probes
    where = f"{s.get('disagreements', 0):,} on the sampled pairs, {p.get('disagreements', 0):,} on the probes"  # fmt: skip
    lines = []
    if d.pattern is None and not (s.get("compared", 0) or p.get("compared", 0)):
        lines.append(f"{d.method}: no verdict on any pair, nothing to compare")
    elif d.pattern is None:
        lines.append(
            f"{d.method}: agrees with the reference on all {s.get('compared', 0):,} sampled pairs "
            f"and {p.get('compared', 0):,} probes compared"
        )
    elif d.pattern == "unexplained":
        best = max(d.fits.items(), key=lambda kv: kv[1]["explained"], default=None)
        hint = ""
        if best is not None:
            f = best[1]
            hint = f"; closest: {best[0]}" + (f" ({f['variant']})" if f["variant"] else "")
            hint += f" explains {_pct(f['explained'])} of them"
            if f["coverage"] is not None:
                hint += (
                    f" but predicts {f['predicted']:,} disagreements, of which the method has "
                    f"{_pct(f['coverage'])}"
                )
        lines.append(
            f"{d.method}: {d.disagreements:,} disagreements ({d.extra:,} extra, {d.missing:,} "
            f"missing; {where}) that no known pattern explains{hint}"
        )
    else:
        if d.pattern == "tolerance" and d.tolerance:
            t = d.tolerance
            unit = "rad of angular margin" if t["unit"] == "rad" else "in signed epsilon"
            upper = "" if t.get("upper") is None else f", rejecting from {t['upper']:.3g}"
            what = (
                f"it accepts near misses, pairs up to {t['value']:.3g} {unit} outside force "
                f"closure{upper}: a tolerance of that size (deepest accepted miss "
                f"{t['deepest_rad']:.3g} rad)"
            )
        else:
            what = _WHAT[d.pattern]
            if d.variant:
                what += f" ({d.variant})"
        lines.append(
            f"{d.method}: {d.pattern}: {what}. The pattern explains {_pct(d.explained)} of its "
            f"{d.disagreements:,} disagreements ({where})"
        )
        for a in d.also:
            lines.append(f"  also {a['pattern']}: explains {_pct(a['explained'])} of them")
    if d.errors:
        at = f" on pair {d.first_error_pair}" if d.first_error_pair is not None else ""
        lines.append(f"  raised on {d.errors:,} pairs (first{at}: {d.first_error}); those pairs are undecided")  # fmt: skip
    if d.epsilon:
        e = d.epsilon["samples"]
        rel = e.get("relative_error")
        if rel:
            lines.append(
                f"  epsilon vs closed form (pair frame), {e['closure_pairs']:,} force-closure pairs: "
                f"median |relative error| {rel['abs_p50']:.2g}, 99th percentile {rel['abs_p99']:.2g}"
            )
        pos = e["positive_on_non_closure"] + d.epsilon["probes"]["positive_on_non_closure"]
        if pos:
            mx = max(v for v in (e["max_positive_on_non_closure"], d.epsilon["probes"]["max_positive_on_non_closure"]) if v is not None)  # fmt: skip
            lines.append(f"  positive epsilon on {pos:,} pairs that are not force closure (up to {mx:.3g})")  # fmt: skip
    return lines
