"""The fault catalogue: deliberate bugs in the dual-space method, injected in-process.

A cross-checker is worth what it catches. Each :class:`Fault` here is a small, realistic
bug in the paper's construction (or in the GSI, or in the pair enumeration every method
shares), applied by replacing module attributes of :mod:`dualgrasp.dual.construction` (or
:mod:`dualgrasp.dual.gsi`, :mod:`dualgrasp.geometry.contacts`) inside :func:`inject`, a context manager
that always restores the originals. No file is ever edited. The verification campaign
(:mod:`dualgrasp.verify.campaign`) runs its probe with each fault and must flag every one.

Some textbook faults cannot change any verdict, because the dual construction is symmetric
under them; those are kept apart in :data:`EQUIVALENT` (an *equivalent mutant* is not a bug,
and a checker that flagged one would be raising a false alarm). ``verification/README.md``
explains each design.

Examples
--------
>>> import numpy as np
>>> from dualgrasp.dual import construction as dual
>>> real = dual.line_to_point
>>> with inject("line-to-point-sign"):
...     dual.line_to_point([0.0, 1.0], [1.0, 0.0]).tolist()
[-0.0, -1.0]
>>> dual.line_to_point is real
True
>>> [f.name for f in FAULTS][:3]
['line-to-point-sign', 'swapped-cone-edges', 'translation-direction']
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import logging
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from dualgrasp.config import TAU
from dualgrasp.errors import InputError

__all__ = ["Fault", "FAULTS", "EQUIVALENT", "fault_names", "get", "inject"]

log = logging.getLogger(__name__)

#: A patch maker: given the original attribute, return its faulty replacement.
Patch = Callable[[Any], Any]


@dataclass(frozen=True)
class Fault:
    """One deliberate bug.

    Attributes
    ----------
    name : str
        Short identifier (``dualgrasp verify`` output, ``--fault`` names).
    description : str
        The bug as it would read in a code review.
    patches : tuple of (module, attribute, patch maker)
        What :func:`inject` replaces; each maker receives the original attribute.
    why_visible : str
        What the bug changes, so a checker can see it (or, for :data:`EQUIVALENT`, why it
        changes nothing).
    """

    name: str
    description: str
    patches: tuple[tuple[str, str, Patch], ...]
    why_visible: str = ""

    @property
    def targets(self) -> list[str]:
        """``module.attribute`` names the fault replaces."""
        return [f"{m}.{a}" for m, a, _ in self.patches]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        return {
            "name": self.name,
            "description": self.description,
            "targets": self.targets,
            "why_visible": self.why_visible,
        }


# --------------------------------------------------------------------------------------
# The faulty replacements. Each receives the original function and returns the bug.
# --------------------------------------------------------------------------------------


def _line_to_point_sign(orig: Callable[..., Any]) -> Callable[..., Any]:
    def line_to_point(X: Any, e: Any) -> Any:
        # FAULT: the line written as a x + b y + 1 = 0 (the other textbook convention) in
        # the P' code, while R' is still built for a x + b y = 1: image -m / (m . X).
        return -orig(X, e)

    return line_to_point


def _swapped_cone_edges(orig: Callable[..., Any]) -> Callable[..., Any]:
    def segments_intersect(a1: Any, a2: Any, b1: Any, b2: Any, rtol: float = 1e-12, **kw: Any) -> Any:  # fmt: skip
        # FAULT: the (segment, end) axes of the stacked end array transposed, so R's +theta
        # edge image is swapped with P's -theta edge image: [R'-, P'-] is tested against
        # [R'+, P'+] instead of R' against P'.
        return orig(a1, b1, a2, b2, rtol, **kw)

    return segments_intersect


def _translation_direction(orig: Callable[..., Any]) -> Callable[..., Any]:
    def solve_translation(P: Any, nP: Any, theta: float, base_height: float = 5.0, *, strict: bool = False) -> Any:  # fmt: skip
        t, unresolved, insufficient = orig(P, nP, theta, base_height, strict=strict)
        # FAULT: the object is moved the opposite way (Q = P - (0, t)), by the distance the
        # right direction needs: the cone may still hold a line through the origin.
        return -t, unresolved, insufficient

    return solve_translation


def _degrees_as_radians(orig: Callable[..., Any]) -> Callable[..., Any]:
    def cone_edges(n: Any, theta: float) -> Any:
        # FAULT: the half-angle in degrees (the public API's unit) is used as radians when
        # the edge directions are built: 30 (degrees) rotates the normal by 30 rad.
        return orig(n, math.degrees(theta))

    return cone_edges


def _half_angle_as_full(orig: Callable[..., Any]) -> Callable[..., Any]:
    def cone_edges(n: Any, theta: float) -> Any:
        # FAULT: theta read as the cone's full opening angle: edges at +-theta/2.
        return orig(n, 0.5 * theta)

    return cone_edges


def _wrapped_naive(orig: Callable[..., Any]) -> Callable[..., Any]:
    import dataclasses

    def gsi_pairs(*args: Any, **kwargs: Any) -> Any:
        r = orig(*args, **kwargs)
        st = r.standardised
        # FAULT: the standardised segment taken as the plain interval [alpha, delta] even
        # when |psi| + theta >= 90 degrees (it then runs through infinity and is the
        # complement of that interval): graspability read off the interval.
        sgn = np.sign(st.b0)
        b0 = np.abs(st.b0)
        tan_t = _tan_from_lengths(r.L1, b0)
        with np.errstate(invalid="ignore"):
            lo2 = np.minimum(sgn * st.alpha, sgn * st.delta)
            hi2 = np.maximum(sgn * st.alpha, sgn * st.delta)
            p = sgn * st.p
            inside = (np.abs(p) <= b0 * tan_t) & (p >= lo2) & (p <= hi2)
        graspable = np.where(st.wraps, inside, r.graspable)
        return dataclasses.replace(r, graspable=graspable, wrapped=np.zeros_like(r.wrapped))

    return gsi_pairs


def _tan_from_lengths(L1: Any, b0: Any) -> Any:
    """tan(theta) from L1 = 2 b0 tan(theta) (gsi_pairs' result does not carry theta)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.asarray(L1) / (2.0 * np.asarray(b0))


def _pair_index_off_by_one(orig: Callable[..., Any]) -> Callable[..., Any]:
    def place(p_base: Any, n_base: Any, p_other: Any, n_other: Any, base_height: float = 5.0) -> Any:  # fmt: skip
        po, no = np.asarray(p_other, float), np.asarray(n_other, float)
        if po.ndim >= 2 and len(po) > 1:
            # FAULT: pair k's base point placed with the homologous point of pair k - 1
            # (an index shifted by one, as in p_other[k - 1]).
            po, no = np.roll(po, 1, axis=0), np.roll(no, 1, axis=0)
        return orig(p_base, n_base, po, no, base_height)

    return place


def _pair_enumeration_off_by_one(orig: Callable[..., Any]) -> Callable[..., Any]:
    from dualgrasp.geometry import contacts

    def all_pairs(n: int, start: int = 0, stop: int | None = None) -> Any:
        total = contacts.pair_count(n)
        stop = total if stop is None else min(stop, total)
        k = np.arange(start, stop, dtype=np.intp)
        i, r = np.divmod(k, max(n - 1, 1))
        # FAULT: "skip the diagonal" with > instead of >=: pairs (i, i) appear and the
        # pairs (i, n - 1) for i < n - 1 are never enumerated.
        j = r + (r > i)
        return i, j

    return all_pairs


def _cone_edges_relabelled(orig: Callable[..., Any]) -> Callable[..., Any]:
    def cone_edges(n: Any, theta: float) -> Any:
        e_minus, e_plus = orig(n, theta)
        # Not a bug: both edges of every cone swapped. A segment is the set between its
        # ends, and the projective test's product of determinants is symmetric.
        return e_plus, e_minus

    return cone_edges


def _line_normal_negated(orig: Callable[..., Any]) -> Callable[..., Any]:
    def line_to_point(X: Any, e: Any) -> Any:
        X, e = np.asarray(X, float), np.asarray(e, float)
        # Not a bug: the line's normal taken as rot(-90) e instead of rot(+90) e; the
        # image m / (m . X) does not depend on the sign of m.
        m = np.stack([e[..., 1], -e[..., 0]], -1)
        with np.errstate(divide="ignore", invalid="ignore"):
            return m / np.sum(m * X, axis=-1, keepdims=True) + 0.0

    return line_to_point


def _lp_finger_may_pull(orig: Callable[..., Any]) -> Callable[..., Any]:
    def solve_pairs(kind: str, p1: Any, n1: Any, p2: Any, n2: Any, *args: Any, **kw: Any) -> Any:
        r = orig(kind, p1, n1, p2, n2, *args, **kw)
        if kind != "lp":
            return r
        # contact 2's unilateral constraint dropped: its cone becomes a double cone
        flipped = orig(kind, p1, n1, p2, -np.asarray(n2, float), *args, **kw)
        verdict = np.maximum(r.verdict, flipped.verdict)
        return dataclasses.replace(r, verdict=verdict, t=np.fmax(r.t, flipped.t))

    return solve_pairs


def _cone_widened(delta: float) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    def make(orig: Callable[..., Any]) -> Callable[..., Any]:
        def edge_wrenches(G: Any, theta: float) -> Any:
            return orig(G, theta + delta)

        return edge_wrenches

    return make


def _mode_fingers_swapped(orig: Callable[..., Any]) -> Callable[..., Any]:
    def _mode_sign(mode: str) -> float:
        return -orig(mode)

    return _mode_sign


def _cone_shift(shift: float) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    def make(orig: Callable[..., Any]) -> Callable[..., Any]:
        def nguyen_margins(p1: Any, n1: Any, p2: Any, n2: Any, theta: float, *a: Any, **kw: Any) -> Any:  # fmt: skip
            return orig(p1, n1, p2, n2, theta + shift, *a, **kw)

        return nguyen_margins

    return make


def _status_ignored(orig: Callable[..., Any]) -> Callable[..., Any]:
    def verdicts(t: Any, status: Any, tau: float = TAU) -> Any:
        return np.where(np.asarray(t) > tau, 1, 0).astype(np.int8)  # every status as Solved

    return verdicts


def _ellipse_speed_swapped(orig: type) -> type:
    class _EllipseCurve(orig):  # type: ignore[misc, valid-type]
        def speed(self, t: Any) -> Any:
            return np.hypot(self.a * np.cos(t), self.b * np.sin(t))

    return _EllipseCurve


_D = "dualgrasp.dual.construction"

#: The faults every campaign must catch, in the order they are reported.
FAULTS: tuple[Fault, ...] = (
    Fault(
        "line-to-point-sign",
        "flipped sign in the line-to-point map: P' mapped with a x + b y + 1 = 0 while R' "
        "is built for a x + b y = 1 (image -m / (m . X))",
        ((_D, "line_to_point", _line_to_point_sign),),
        "P' is reflected through the dual origin while R' is not: most verdicts of the "
        "literal test change (the projective test does not use the map for its verdict).",
    ),
    Fault(
        "swapped-cone-edges",
        "swapped cone edges: R's +theta edge image exchanged with P's -theta edge image "
        "(the segment and end axes of the end array transposed)",
        ((_D, "segments_intersect", _swapped_cone_edges),),
        "Swapping the two edges of one cone changes no segment (see EQUIVALENT); swapping "
        "an edge between the cones tests [R'-, P'-] against [R'+, P'+].",
    ),
    Fault(
        "translation-direction",
        "wrong translation direction: the object moved by -t instead of t",
        ((_D, "solve_translation", _translation_direction),),
        "Any admissible t gives the right verdict (Fact 1 is invariant), so only a t that "
        "leaves a line of the cone through the origin is a real bug: P' then runs through "
        "infinity and its finite segment is the wrong one.",
    ),
    Fault(
        "degrees-as-radians",
        "degrees taken as radians: the cone's edge directions built from the half-angle "
        "in degrees read as radians",
        ((_D, "cone_edges", _degrees_as_radians),),
        "The cones become arbitrary (30 degrees gives edges 30 rad from the normal).",
    ),
    Fault(
        "half-angle-as-full",
        "cone half-angle used as the full angle: edges at +-theta/2",
        ((_D, "cone_edges", _half_angle_as_full),),
        "Cones half as wide: pairs with margin in (0, theta/2) are missed.",
    ),
    Fault(
        "wrapped-segment-naive",
        "naive handling of the wrapped standardised segment: with |psi| + theta >= 90 "
        "degrees the segment [alpha, delta] is treated as a plain interval",
        (("dualgrasp.dual.gsi", "gsi_pairs", _wrapped_naive),),
        "Wrapped pairs are reported ungraspable instead of 'graspable, GSI degenerate': "
        "the paper's outer sections at 60 degrees vanish.",
    ),
    Fault(
        "pair-index-off-by-one",
        "off-by-one in pair indexing: the dual test places pair k's base point with pair "
        "k - 1's homologous point",
        ((_D, "place", _pair_index_off_by_one),),
        "Verdicts shift by one pair: wrong wherever neighbouring pairs differ.",
    ),
    Fault(
        "pair-enumeration-off-by-one",
        "off-by-one in the pair enumeration every method shares (contacts.all_pairs: "
        "'r > i' for 'r >= i')",
        (("dualgrasp.geometry.contacts", "all_pairs", _pair_enumeration_off_by_one),),
        "Every method sees the same wrong pairs, so cross-checking cannot see it "
        "(diagonal pairs are 'degenerate'); the hand-counted numbers of force-closure "
        "pairs can.",
    ),
    Fault(
        "lp-finger-may-pull",
        "the LP drops contact 2's unilateral constraint (f_n >= 0): that finger may pull",
        (("dualgrasp.closure.solve", "solve_pairs", _lp_finger_may_pull),),
        "The LP accepts mixed pairs the other force-closure oracles refuse while the dual "
        "test (sign-blind) accepts them too: a disagreement among force-closure methods, "
        "which no sign-blindness may explain.",
    ),
    Fault(
        "edge-lp-cone-widened",
        "the edge-wrench LP builds its cone edges at theta + 0.07 rad (4 degrees too wide)",
        (("dualgrasp.closure.programs", "edge_wrenches", _cone_widened(0.07)),),
        "The edge LP calls pairs up to 0.07 rad outside the cone force closure: only a "
        "campaign that runs the edge LP sees it (the boundary ladder does).",
    ),
    Fault(
        "epsilon-cone-widened",
        "the epsilon metric builds its cone-edge wrenches at theta + 0.07 rad",
        (("dualgrasp.closure.closed_form", "edge_wrenches", _cone_widened(0.07)),),
        "Every epsilon changes (and pairs just outside the cone get one): no verdict "
        "moves, so only an independent epsilon (qhull over the edge wrenches) sees it.",
    ),
    Fault(
        "mode-fingers-swapped",
        "the programs' mode constraint with the fingers swapped (squeeze tested as spread)",
        (("dualgrasp.closure.programs", "_mode_sign", _mode_fingers_swapped),),
        "Under squeeze the programs accept spread grasps and refuse squeeze ones (and the "
        "reverse): mode any is untouched, so only squeeze / spread runs see it.",
    ),
    Fault(
        "cone-shift-1e-6",
        "the closed form's cone half-angle off by 1e-6 rad (theta + 1e-6)",
        (("dualgrasp.closure.closed_form", "nguyen_margins", _cone_shift(1e-6)),),
        "Only pairs within 1e-6 rad of a cone edge change: the default band (1e-7) must not "
        "hide them. A band widened to 1e-5 would, and this fault would go uncaught.",
    ),
    Fault(
        "cone-shift-1e-5",
        "the closed form's cone half-angle off by 1e-5 rad (theta + 1e-5)",
        (("dualgrasp.closure.closed_form", "nguyen_margins", _cone_shift(1e-5)),),
        "As cone-shift-1e-6, ten times larger: visible only on pairs within 1e-5 rad of an edge.",
    ),
    Fault(
        "status-ignored",
        "the programs' verdict rule ignores the solver status (AlmostSolved, MaxIterations "
        "read as Solved)",
        (("dualgrasp.closure.solve", "verdicts", _status_ignored),),
        "A stopped solver's pair gets a verdict (no) instead of undecided: only a campaign "
        "that stops solvers (iteration limits, tolerances they cannot meet) sees it.",
    ),
    Fault(
        "ellipse-speed-swapped",
        "the ellipse's speed |r'(t)| as hypot(a cos t, b sin t) instead of hypot(a sin t, b cos t)",
        (("dualgrasp.geometry.shapes", "_EllipseCurve", _ellipse_speed_swapped),),
        "The perimeter is unchanged (the two speeds are a quarter period apart) but the "
        "arc-length parametrisation is wrong: every method reads the same wrong points, "
        "so only independent geometry sees it.",
    ),
)

#: Mutations that cannot change any verdict (equivalent mutants): the campaign runs them
#: too and expects no check to fire, showing that a caught fault is the fault's doing.
EQUIVALENT: tuple[Fault, ...] = (
    Fault(
        "cone-edges-relabelled",
        "both edges of every cone swapped (e-, e+) -> (e+, e-)",
        ((_D, "cone_edges", _cone_edges_relabelled),),
        "A segment is the set between its ends; the projective test's product "
        "det[l, v, X] det[u, l, X] is symmetric in u, v.",
    ),
    Fault(
        "line-normal-negated",
        "the line's normal taken as rot(-90) e instead of rot(+90) e in the line-to-point map",
        ((_D, "line_to_point", _line_normal_negated),),
        "m / (m . X) is invariant under m -> -m: the image of a line does not depend on "
        "which of its two normals is used.",
    ),
)


def fault_names(*, equivalent: bool = False) -> list[str]:
    """Names of the catalogue's faults (and of the equivalent mutants, if asked)."""
    names = [f.name for f in FAULTS]
    if equivalent:
        names += [f.name for f in EQUIVALENT]
    return names


def get(name: str) -> Fault:
    """The fault (or equivalent mutant) called ``name``.

    Examples
    --------
    >>> get("half-angle-as-full").targets
    ['dualgrasp.dual.construction.cone_edges']
    >>> get("no-such-fault")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: unknown fault 'no-such-fault' (known: line-to-point-sign, swapped-cone-edges, translation-direction, degrees-as-radians, half-angle-as-full, wrapped-segment-naive, pair-index-off-by-one, pair-enumeration-off-by-one, lp-finger-may-pull, edge-lp-cone-widened, epsilon-cone-widened, mode-fingers-swapped, cone-shift-1e-6, cone-shift-1e-5, status-ignored, ellipse-speed-swapped, cone-edges-relabelled, line-normal-negated)
    """
    for f in FAULTS + EQUIVALENT:
        if f.name == name:
            return f
    known = ", ".join(fault_names(equivalent=True))
    raise InputError(f"unknown fault {name!r} (known: {known})")


@contextlib.contextmanager
def inject(fault: Fault | str) -> Iterator[Fault]:
    """Apply a fault for the duration of a ``with`` block; the originals always come back.

    The replacements are module attributes, so every caller that looks the function up
    through its module (``dual.cone_edges(...)``, as the library does) gets the faulty one.

    Parameters
    ----------
    fault : Fault or str
        A fault of :data:`FAULTS` or :data:`EQUIVALENT`, or its name.

    Examples
    --------
    >>> from dualgrasp.dual import construction as dual
    >>> real = dual.cone_edges
    >>> try:
    ...     with inject("half-angle-as-full"):
    ...         faulty = dual.cone_edges is not real
    ...         raise RuntimeError("a check crashed")
    ... except RuntimeError:
    ...     pass
    >>> faulty, dual.cone_edges is real
    (True, True)
    """
    f = get(fault) if isinstance(fault, str) else fault
    saved: list[tuple[Any, str, Any]] = []
    try:
        for module_name, attr, make in f.patches:
            module = importlib.import_module(module_name)
            original = getattr(module, attr)
            saved.append((module, attr, original))
            setattr(module, attr, make(original))
        log.debug("fault %s injected into %s", f.name, ", ".join(f.targets))
        yield f
    finally:
        for module, attr, original in reversed(saved):
            setattr(module, attr, original)
        log.debug("fault %s removed", f.name)
