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

from dualgrasp.methods.base import Method, MethodVerdicts

__all__ = ["CAUSES", "CAUSE_COLOURS", "CAUSE_TEXT", "classify"]

#: Causes, in the order they are tried: the first that applies is the pair's cause.
CAUSES: tuple[str, ...] = (
    "corner",
    "degenerate",
    "boundary",
    "inconclusive",
    "origin",
    "orientation",
    "unexplained",
)
#: What each cause means, in plain words (docs/method.md#causes): the one definition the
#: reports' glossary, the notebook views and the docs read.
CAUSE_TEXT: dict[str, str] = {
    "corner": (
        "A contact lies exactly on a corner of the contour, where the normal, and so the "
        "friction cone, is undefined."
    ),
    "degenerate": (
        "The grasp matrix has rank below three: the contacts coincide, or the contact is "
        "frictionless (half-angle zero), and two frictionless fingers can never hold a "
        "planar object in force closure. No verdict is given."
    ),
    "boundary": (
        "The pair sits on the edge of force closure: its angular margin is within the "
        "boundary band, where the optimum of the programs is exactly zero and solvers "
        "return tiny values of either sign. No method can decide such pairs reproducibly, "
        "so they are reported but not counted against any method."
    ),
    "inconclusive": (
        "A solver did not report Solved (for example it hit its iteration limit or met a "
        "numerical problem). Only Solved counts as a verdict, so the pair stays open."
    ),
    "origin": (
        "The paper's construction maps a cone to a segment only when no line of the cone "
        "passes through the origin. When translating the object along y cannot achieve "
        "that (a point on the y-axis whose cone contains the vertical), the literal dual "
        "test cannot place the pair and gives no verdict."
    ),
    "orientation": (
        "The dual-space test works with lines, and a line does not say which way a finger "
        "pushes. On a non-convex shape it accepts mixed pairs (one finger would have to "
        "pull) and cannot tell squeezing from spreading; under the squeeze mode it also "
        "accepts spread grasps. The force-closure programs, which see the forces, say no. "
        "This is a finding about the method, not a bug."
    ),
    "unexplained": (
        "None of the known causes applies: one of the methods is wrong on this pair. This "
        "count must be zero; any such pair is a bug to report."
    ),
}
#: How reports and plots colour each cause.
CAUSE_COLOURS = {
    "corner": "#8c564b",
    "degenerate": "#7f7f7f",
    "boundary": "#1f77b4",
    "inconclusive": "#9467bd",
    "origin": "#ff7f0e",
    "orientation": "#d62728",
    "unexplained": "#000000",
}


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
