"""The friction-list score rule, written once (docs/method.md#scores).

A *friction-list score* (GraspNet-1Billion's) tries a grasp's closure test at each friction
coefficient of a list from the largest down and scores the grasp with the last entry that
still closes before the first that does not; -1 when the first fails
(:func:`benchmark_score`). :func:`exact_verdicts` gives exact force closure at each entry
from mu* (closure at mu iff mu > mu*); :mod:`dualgrasp.diagnosis.scores` compares the two.

Examples
--------
>>> benchmark_score(np.array([[1, 1, 0, 0], [0, 0, 0, 0], [1, 1, 1, 1]]), (1.2, 1.0, 0.8, 0.6)).tolist()
[1.0, -1.0, 0.6]
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import GRASP_MAX_MU, SCORE_BOUNDARY_RTOL, SCORE_MAX_ENTRIES
from dualgrasp.errors import InputError
from dualgrasp.grasps.min_mu import MIN_MU_STATUS, MinMu

__all__ = [
    "benchmark_score",
    "check_friction_list",
    "exact_verdicts",
    "on_or_past",
    "score_rank",
    "score_steps",
]

FloatArray = NDArray[np.float64]
Verdicts = NDArray[np.int8]
_NON_MONOTONE = MIN_MU_STATUS.index("non-monotone")


def check_friction_list(friction: ArrayLike) -> tuple[float, ...]:
    """The friction list as floats: finite, > 0, distinct, at least one (any order).

    Examples
    --------
    >>> check_friction_list([1.2, 1.0, 0.8])
    (1.2, 1.0, 0.8)
    >>> check_friction_list([0.4, 0.4])
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: friction list: 0.4 appears twice (the entries must be distinct)
    """
    try:
        values = [float(x) for x in np.atleast_1d(np.asarray(friction, dtype=float))]
    except (TypeError, ValueError):
        raise InputError(f"friction list: expected numbers, got {friction!r}") from None
    if not values:
        raise InputError("friction list: empty (give at least one friction coefficient)")
    if len(values) > SCORE_MAX_ENTRIES:
        raise InputError(f"friction list: {len(values):,} entries; at most {SCORE_MAX_ENTRIES} (each is one call of the test per grasp)")  # fmt: skip
    for x in values:
        if not (math.isfinite(x) and 0 < x <= GRASP_MAX_MU):
            raise InputError(f"friction list: every entry must be a finite number in (0, {GRASP_MAX_MU:g}], got {x!r}")  # fmt: skip
    for x in values:
        if values.count(x) > 1:
            raise InputError(f"friction list: {x!r} appears twice (the entries must be distinct)")  # fmt: skip
    return tuple(values)


def benchmark_score(verdicts: ArrayLike, friction: Sequence[float]) -> FloatArray:
    """The friction-list score of each grasp from its verdicts at each entry (GraspNet's rule).

    Entries are tried in the order given (GraspNet: from the largest down). The score is -1
    when the first entry says no, else the entry before the first "no", else the last entry.
    NaN when an undecided verdict (< 0) comes before the first "no" (the rule cannot go on).

    Parameters
    ----------
    verdicts : array (M, L) of int
        1 closure, 0 none, < 0 undecided, column j at ``friction[j]``.
    friction : sequence of L floats

    Examples
    --------
    >>> benchmark_score([[1, 0, 1], [1, -1, 0], [-1, 0, 0]], (1.0, 0.5, 0.2)).tolist()
    [1.0, nan, nan]
    """
    V = np.asarray(verdicts)
    F = np.asarray(friction, dtype=float)
    if V.ndim != 2 or V.shape[1] != F.size:
        raise InputError(f"verdicts must be (M, {F.size}), got shape {V.shape}")
    no = V == 0
    first_no = np.where(no.any(axis=1), np.argmax(no, axis=1), F.size)
    before = np.arange(F.size)[None, :] < first_no[:, None]
    stuck = ((V < 0) & before).any(axis=1)
    score = np.where(first_no == 0, -1.0, F[np.maximum(first_no - 1, 0)])
    score = np.where(first_no == F.size, F[-1], score)
    return np.where(stuck, np.nan, score)


def score_steps(a: ArrayLike, b: ArrayLike, friction: Sequence[float]) -> NDArray[np.int64]:
    """How many list steps score ``a`` lies above ``b`` (-1, "no score", is one step above
    the largest entry).

    Examples
    --------
    >>> score_steps([0.2, -1.0, 0.6], [0.6, 0.2, 0.6], (1.2, 1.0, 0.8, 0.6, 0.4, 0.2)).tolist()
    [-2, 6, 0]
    """
    return score_rank(np.asarray(a, dtype=float), friction) - score_rank(
        np.asarray(b, dtype=float), friction
    )


def score_rank(s: FloatArray, friction: Sequence[float]) -> NDArray[np.int64]:
    """A score's place in the list from the smallest entry (0) up; -1 one past the largest."""
    F = np.sort(np.asarray(friction, dtype=float))
    return np.where(s < 0, F.size, np.searchsorted(F, s)).astype(np.int64)


def on_or_past(mu: FloatArray, threshold: FloatArray, closed: bool) -> Verdicts:
    """(M, L) verdicts of "mu above the threshold" (closed: or on it, within the rtol)."""
    m = mu[None, :]
    thr = threshold[:, None]
    with np.errstate(invalid="ignore"):
        if closed:
            yes = m >= thr * (1.0 - SCORE_BOUNDARY_RTOL)
        else:
            yes = m > thr * (1.0 + SCORE_BOUNDARY_RTOL)
    return yes.astype(np.int8)


def exact_verdicts(mm: MinMu, friction: Sequence[float] | FloatArray, *, closed: bool = False, truth: FloatArray | None = None) -> Verdicts:  # fmt: skip
    """Exact force closure at each list entry, from mu* and its certified bracket.

    Closure holds at mu iff mu > mu* (docs/method.md#min-mu). A closed form decides every
    entry but one on mu* (within `SCORE_BOUNDARY_RTOL`): rounding decides there, and the
    entry is undecided (-1), as the boundary band leaves a pair undecided; ``closed`` says
    yes there instead (the ``closed-cone`` reference). A bisection decides the entries
    outside its bracket (yes from ``upper``, no up to ``lower``). ``truth`` (NaN where
    unknown) is a designed grasp's mu*, exact by construction: closure iff mu > truth, no
    tolerance.
    """
    F = np.asarray(friction, dtype=float)
    m = F[None, :]
    exact = (mm.lower == mm.upper)[:, None]
    thr = mm.mu_star[:, None]
    with np.errstate(invalid="ignore"):
        if closed:
            form = np.where(m >= thr * (1.0 - SCORE_BOUNDARY_RTOL), 1, 0)
        else:
            form = np.where(m > thr * (1.0 + SCORE_BOUNDARY_RTOL), 1, np.where(m < thr * (1.0 - SCORE_BOUNDARY_RTOL), 0, -1))  # fmt: skip
        bisect = np.where(m >= mm.upper[:, None], 1, np.where(m <= mm.lower[:, None], 0, -1))
    V = np.where(exact, form, bisect).astype(np.int8)
    V[mm.status_code == _NON_MONOTONE] = -1
    V[(~np.isfinite(mm.lower) & ~exact[:, 0]) | np.isnan(mm.mu_star)] = -1
    if truth is not None:
        known = np.isfinite(truth) | np.isposinf(truth)
        designed = (m >= truth[:, None]) if closed else (m > truth[:, None])
        V = np.where(known[:, None], designed.astype(np.int8), V).astype(np.int8)
    V[:, ~np.isfinite(F)] = -1  # an entry where a flawed law has no cone (a reference's)
    return V
