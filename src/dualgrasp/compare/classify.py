"""One cause for every disagreement (docs/method.md#causes), read from method properties.

The rules look at what each method declares (:attr:`Method.decides`,
:attr:`Method.uses_solver`) and at what its verdicts carry (:attr:`MethodVerdicts.origin_unresolved`),
never at a method's name, so a new method takes part in the causes by its declarations.

A disagreement among the force-closure methods themselves is never explained by the dual
methods' sign-blindness: ``orientation`` needs every force-closure method to say no.

Examples
--------
>>> import numpy as np
>>> from dualgrasp.methods import get_method, MethodVerdicts
>>> def mv(name, v):
...     v = np.array(v, dtype=np.int8)
...     return get_method(name), MethodVerdicts(name, v, v * 1.0, ("ok",), v * 0, 0.0)
>>> runs = [mv("dual", [1, 1, 0]), mv("closed_form", [1, 0, 0]), mv("lp", [1, 0, 1])]
>>> fc, line = np.array([0.3, -0.2, -0.2]), np.array([0.3, 0.2, -0.2])
>>> no = np.zeros(3, bool)
>>> [CAUSES[c] if c >= 0 else None for c in classify(runs, fc, line, no, no, 1e-7)]
[None, 'orientation', 'unexplained']
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from dualgrasp.causes import causes_of, colours_of, texts_of
from dualgrasp.methods.base import Method, MethodVerdicts

__all__ = ["CAUSES", "CAUSE_COLOURS", "CAUSE_TEXT", "classify"]

#: Causes, in the order they are tried: the first that applies is the pair's cause; what each
#: means in plain words (docs/method.md#causes) and its colour in plots. All three are read
#: from the one catalogue, :mod:`dualgrasp.causes`.
CAUSES: tuple[str, ...] = causes_of("pairs")
CAUSE_TEXT: dict[str, str] = texts_of("pairs")
CAUSE_COLOURS: dict[str, str] = colours_of("pairs")


def classify(
    runs: Sequence[tuple[Method, MethodVerdicts]],
    margin: NDArray[np.float64],
    dual_margin: NDArray[np.float64],
    degenerate: NDArray[np.bool_],
    corner: NDArray[np.bool_],
    band: float,
) -> NDArray[np.int8]:
    """One cause per pair where the verdicts differ (or some are undecided); -1 elsewhere.

    Parameters
    ----------
    runs : sequence of (Method, MethodVerdicts)
        The built-in methods and their verdicts over the same M pairs (or a slice of them:
        every array of a MethodVerdicts is read as given).
    margin, dual_margin : (M,)
        Closed-form force-closure margin (in the mode) and the sign-blind margin, radians.
    degenerate, corner : bool (M,)
    band : float
        Half-width of the boundary band, radians.

    Returns
    -------
    int8 (M,)
        Index into :data:`CAUSES`, -1 where all methods agree.
    """
    m = len(corner)
    if not runs:
        return np.full(m, -1, dtype=np.int8)
    V = np.stack([mv.verdict for _, mv in runs], axis=1)
    undecided = np.any(V < 0, axis=1)
    differ = np.any(V != V[:, :1], axis=1) | undecided
    blind = np.array([method.sign_blind for method, _ in runs])
    solver = np.array([method.uses_solver for method, _ in runs])

    with np.errstate(invalid="ignore"):
        near_fc = np.abs(margin) < band
        near_dual = np.abs(dual_margin) < band
    # A dual method is part of the disagreement when it differs from some other method.
    dual_involved = np.zeros(m, dtype=bool)
    if blind.any() and (~blind).any():
        dual_involved = np.any(V[:, blind][:, :, None] != V[:, ~blind][:, None, :], axis=(1, 2))
    elif blind.sum() > 1:
        dual_involved = np.any(V[:, blind] != V[:, blind][:, :1], axis=1)

    solver_undecided = np.any(V[:, solver] < 0, axis=1) if solver.any() else np.zeros(m, bool)
    origin = np.zeros(m, dtype=bool)
    for _, mv in runs:
        if mv.origin_unresolved is not None:
            origin |= mv.origin_unresolved

    # Orientation: the sign-blind methods all say yes, every force-closure method says no,
    # the force-closure margin is clear of its boundary and the line is in (or on) both
    # double cones. A line exactly on a cone edge is still a sign-blindness finding when
    # force closure is far away, so the dual margin need only be > -band.
    orientation = np.zeros(m, dtype=bool)
    if blind.any() and (~blind).any():
        with np.errstate(invalid="ignore"):
            orientation = (
                np.all(V[:, blind] == 1, axis=1)
                & np.all(V[:, ~blind] == 0, axis=1)
                & (dual_margin > -band)
                & (margin < -band)
            )

    cause = np.full(m, -1, dtype=np.int8)
    remaining = differ.copy()
    rules = (
        ("corner", corner),
        ("degenerate", degenerate),
        ("boundary", near_fc | (near_dual & dual_involved & ~orientation)),
        ("inconclusive", solver_undecided),
        ("origin", origin),
        ("orientation", orientation),
        ("unexplained", np.ones(m, dtype=bool)),
    )
    for label, rule in rules:
        hit = remaining & rule
        cause[hit] = CAUSES.index(label)
        remaining &= ~hit
    return cause
