"""Rank correlations with bootstrap intervals, and the regret of choosing a grasp by a measure.

Both are computed **per shape and angle** (a *task*) and then averaged over tasks, because a
measure is used to rank the grasps of one object; pooling pairs of different objects would
mostly measure how objects differ. Intervals are percentile bootstraps over tasks
(docs/method.md#comparison).

Examples
--------
>>> round(spearman(np.array([1.0, 2, 3, 4, 5]), np.array([10.0, 20, 30, 35, 50])), 12)
1.0
>>> regret(np.array([0.1, 0.9, 0.5]), np.array([0.2, 0.4, 0.8]))
0.4
>>> best(np.array([0.5, 1 - 3e-16, 1.0, 0.7]))  # a tie at 1: the first pair wins
1
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from scipy.stats import rankdata

from dualgrasp.config import BOOTSTRAP_RESAMPLES, CONFIDENCE_LEVEL, TIE_RTOL

__all__ = ["spearman", "best", "regret", "bootstrap_mean"]

Array = NDArray[np.float64]


def spearman(x: Array, y: Array, min_pairs: int = 5) -> float:
    """Spearman's rank correlation (average ranks for ties); NaN with fewer than
    ``min_pairs`` pairs or a constant input."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    if len(x) < min_pairs:
        return math.nan
    rx, ry = rankdata(x), rankdata(y)
    sx, sy = rx.std(), ry.std()
    if sx == 0 or sy == 0:
        return math.nan
    return float(np.mean((rx - rx.mean()) * (ry - ry.mean())) / (sx * sy))


def best(measure: Array, rtol: float = TIE_RTOL) -> int:
    """The index of the pair ``measure`` ranks first: the first of those within ``rtol``
    (relative to the largest magnitude, at least 1) of the maximum, NaN never chosen.

    ``np.argmax`` alone would let the last bits of a value decide between pairs a measure
    cannot tell apart, and those bits differ between CPUs (``config.TIE_RTOL``).
    """
    x = np.asarray(measure, dtype=float)
    top = np.nanmax(x)
    return int(np.argmax(x >= top - rtol * max(1.0, abs(float(top)))))


def regret(measure: Array, target: Array) -> float:
    """``max(target) - target[best(measure)]``: what choosing by ``measure`` loses
    (the first pair wins ties, :func:`best`)."""
    return float(np.max(target) - target[best(measure)])


def bootstrap_mean(
    values: Sequence[float] | Array,
    rng: np.random.Generator,
    resamples: int = BOOTSTRAP_RESAMPLES,
    level: float = CONFIDENCE_LEVEL,
) -> dict[str, float]:
    """Mean of the finite ``values`` and its percentile-bootstrap interval.

    Examples
    --------
    >>> b = bootstrap_mean([1.0, 1.0, 1.0], np.random.default_rng(0))
    >>> b["mean"], b["low"], b["high"], b["n"]
    (1.0, 1.0, 1.0, 3)
    """
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return {"mean": math.nan, "low": math.nan, "high": math.nan, "n": 0}
    idx = rng.integers(0, len(v), size=(resamples, len(v)))
    means = v[idx].mean(axis=1)
    a = (1.0 - level) / 2
    return {
        "mean": float(v.mean()),
        "low": float(np.quantile(means, a)),
        "high": float(np.quantile(means, 1 - a)),
        "n": int(len(v)),
    }
