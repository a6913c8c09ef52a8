"""One shape at several friction angles: the GSI curve, the cross-check, and how they relate.

This is the computing step the report draws from (the report itself never computes):
for each angle, the GSI curve of a base point (:mod:`dualgrasp.dual.gsi`), the cross-check of
all ordered pairs of N sampled contacts (:mod:`dualgrasp.crosscheck`), the GSI of those
same pairs, and Spearman rank correlations of the GSI with the classical measures
(the Ferrari-Canny epsilon and the angular margin) over the force-closure pairs.

Examples
--------
>>> a = analyse("paper-quadrangle", [30.0], samples=40, methods=["dual", "closed_form"])
>>> r = a.angles[0]
>>> round(r.curve.optimal_s, 2), r.check.pairs
(7.62, 1560)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.compare.crosscheck import CrossCheck, ProgressFn, crosscheck
from dualgrasp.dual import construction as dual
from dualgrasp.dual import gsi
from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import load_shape

__all__ = ["AngleResult", "Analysis", "analyse", "findings", "rank_correlations"]


@dataclass(frozen=True, eq=False)
class AngleResult:
    """Everything computed at one friction angle.

    Attributes
    ----------
    half_angle_deg : float
    curve : GsiCurve
        The GSI along the contour from the base point.
    check : CrossCheck
        Every method on every ordered pair of the sampled contacts.
    pair_gsi : ndarray (M,)
        The GSI of the cross-check's pairs (base = contact ``i``, other = contact ``j``).
    pair_wrapped : bool ndarray (M,)
        Graspable with the GSI degenerate (standardised segment through infinity).
    pair_graspable : bool ndarray (M,)
        Graspable by Fact 1 (the segments of the dual test meet).
    correlations : dict
        Spearman rank correlations of the GSI with epsilon and with the angular margin,
        over the force-closure pairs (see :func:`rank_correlations`).
    """

    half_angle_deg: float
    curve: gsi.GsiCurve
    check: CrossCheck
    pair_gsi: NDArray[np.float64]
    pair_wrapped: NDArray[np.bool_]
    correlations: dict[str, Any]
    pair_graspable: NDArray[np.bool_] | None = None


@dataclass(frozen=True, eq=False)
class Analysis:
    """A shape analysed at several angles (see :func:`analyse`).

    ``solver`` is the backend the conic programs ran on (``direct``, ``cvxpy`` or ``both``),
    recorded for the report's provenance.
    """

    shape: Shape
    base: float
    samples: int
    mode: str
    base_height: float
    contacts: contacts.Contacts
    angles: tuple[AngleResult, ...]
    solver: str = "direct"


def rank_correlations(pair_gsi: NDArray[np.float64], check: CrossCheck) -> dict[str, Any]:
    """Spearman rank correlation of the GSI with epsilon and with the angular margin.

    Taken over the pairs that are force closure by the closed form (elsewhere every
    measure is 0 or negative and the ties say nothing about ranking).

    Returns
    -------
    dict
        ``{"pairs": K, "epsilon": rho or None, "margin": rho or None}``.
    """
    from scipy.stats import spearmanr

    closure = check.margin_rad > 0
    k = int(np.count_nonzero(closure))
    out: dict[str, Any] = {"pairs": k, "epsilon": None, "margin": None}
    if k < 3:
        return out
    g = pair_gsi[closure]
    for key, values in (("epsilon", check.epsilon[closure]), ("margin", check.margin_rad[closure])):
        if np.ptp(g) > 0 and np.ptp(values) > 0:
            rho = spearmanr(g, values).statistic
            out[key] = float(rho) if math.isfinite(rho) else None
    return out


def findings(result: AngleResult) -> dict[str, int]:
    """The counts the report states in words, at one angle, over the cross-check's pairs.

    Force closure is the closed form's (margin > 0, docs/method.md#oracles); graspable is
    Fact 1 (section 2); the GSI is eq. (5).

    Returns
    -------
    dict
        ``pairs``; ``force_closure``; ``graspable``; ``gsi_positive``;
        ``gsi_positive_not_closure`` (GSI > 0 but not force closure: the GSI is sign-blind);
        ``graspable_gsi_zero`` (graspable, GSI 0 because the standardised segment is
        degenerate); ``paper_rule_insufficient`` (pairs the paper's translation rule could
        not place, moved the other way).

    Examples
    --------
    >>> a = analyse("L-shape", [45.0], samples=30, methods=["dual", "closed_form"])
    >>> f = findings(a.angles[0])
    >>> f["pairs"], f["gsi_positive_not_closure"] > 0
    (870, True)
    """
    closure = result.check.margin_rad > 0
    positive = result.pair_gsi > 0
    graspable = result.pair_graspable if result.pair_graspable is not None else positive
    return {
        "pairs": int(result.check.pairs),
        "force_closure": int(np.count_nonzero(closure)),
        "graspable": int(np.count_nonzero(graspable)),
        "gsi_positive": int(np.count_nonzero(positive)),
        "gsi_positive_not_closure": int(np.count_nonzero(positive & ~closure)),
        "graspable_gsi_zero": int(np.count_nonzero(result.pair_wrapped)),
        "paper_rule_insufficient": int(result.check.paper_rule_insufficient),
    }


def analyse(
    target: Shape | str | Path,
    angles: Sequence[float],
    *,
    samples: int = 300,
    base: float | None = None,
    mode: str = "any",
    methods: Sequence[Any] | str | Mapping[str, Any] | None = None,
    solver: str = "direct",
    base_height: float = dual.DEFAULT_BASE_HEIGHT,
    curve_samples: int = gsi.DEFAULT_CURVE_SAMPLES,
    progress: ProgressFn | None = None,
) -> Analysis:
    """Analyse one shape at each angle: GSI curve, cross-check, GSI of every pair.

    Parameters
    ----------
    target : Shape, str or Path
        A shape, a built-in name or a shape file.
    angles : sequence of float
        Cone half-angles in degrees.
    samples : int
        Contacts sampled for the cross-check (all ordered pairs are checked).
    base : float, optional
        Arc length of the base point R of the GSI curves (default
        :func:`dualgrasp.dual.gsi.default_base`).
    mode, methods, solver, base_height
        As for :func:`dualgrasp.compare.crosscheck.crosscheck`.
    curve_samples : int
        Samples of each GSI curve.
    progress : callable(task, done, total), optional

    Returns
    -------
    Analysis
    """
    shape = load_shape(target)
    if not angles:
        raise InputError("give at least one angle")
    c = contacts.sample(shape, samples)
    results = []
    for deg in angles:
        curve = gsi.gsi_curve(
            shape, float(deg), base=base, samples=curve_samples, base_height=base_height
        )
        check = crosscheck(
            shape, float(deg), samples=samples, mode=mode, methods=methods, backend=solver,
            base_height=base_height, progress=progress,
        )  # fmt: skip
        p1, n1, p2, n2 = c.gather(check.i, check.j)
        scored = gsi.gsi_pairs(p1, n1, p2, n2, math.radians(float(deg)), base_height)
        results.append(
            AngleResult(
                half_angle_deg=float(deg),
                curve=curve,
                check=check,
                pair_gsi=scored.gsi,
                pair_wrapped=scored.wrapped,
                correlations=rank_correlations(scored.gsi, check),
                pair_graspable=scored.graspable,
            )
        )
    return Analysis(
        shape=shape,
        base=float(results[0].curve.base),
        samples=int(samples),
        mode=mode,
        base_height=float(base_height),
        contacts=c,
        angles=tuple(results),
        solver=solver,
    )
