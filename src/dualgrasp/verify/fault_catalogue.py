"""The fault catalogue's entries: deliberate bugs in the library, as edits of its source.

Each :class:`Fault` is a small, realistic bug in the paper's construction (or in the GSI, the
pair enumeration every method shares, the programs, the closed form, the geometry, the
n-contact oracles, the mesh pipeline, the robustness estimators), written as edits of the
package's source. :mod:`dualgrasp.verify.faults` applies them to a copy of the package and
runs code under them; this module only holds them. An edit names a file of the package, a
snippet that must occur in it exactly once, and its replacement.

Some textbook faults cannot change any verdict, because the dual construction is symmetric
under them; those are kept apart in :data:`EQUIVALENT` (an *equivalent mutant* is not a bug,
and a checker that flagged one would be raising a false alarm). ``verification/README.md``
explains each design.

Examples
--------
>>> get("line-to-point-sign").targets
['dualgrasp/dual/steps.py']
>>> [f.name for f in FAULTS][:3]
['line-to-point-sign', 'swapped-cone-edges', 'translation-direction']
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dualgrasp.errors import InputError

__all__ = ["Edit", "Fault", "FAULTS", "EQUIVALENT", "fault_names", "get"]


@dataclass(frozen=True)
class Edit:
    """One edit of a source file: ``old`` (found exactly once in ``path``) becomes ``new``.

    Attributes
    ----------
    path : str
        The file, relative to the package (``"dual/construction.py"``).
    old, new : str
    """

    path: str
    old: str
    new: str


@dataclass(frozen=True)
class Fault:
    """One deliberate bug.

    Attributes
    ----------
    name : str
        Short identifier (``dualgrasp verify`` output, ``--fault`` names).
    description : str
        The bug as it would read in a code review.
    edits : tuple of Edit
        The bug, as edits of the package's source (:func:`mutated` applies them).
    why_visible : str
        What the bug changes, so a checker can see it (or, for :data:`EQUIVALENT`, why it
        changes nothing).
    """

    name: str
    description: str
    edits: tuple[Edit, ...]
    why_visible: str = ""

    @property
    def targets(self) -> list[str]:
        """The files the fault edits (``dualgrasp/<path>``), each once."""
        return sorted({f"dualgrasp/{e.path}" for e in self.edits})

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description."""
        return {
            "name": self.name,
            "description": self.description,
            "targets": self.targets,
            "why_visible": self.why_visible,
        }


_D = "dual/construction.py"
_DS = "dual/steps.py"  # placement, the front and the dual map, shared by both dual tests
_DP = "dual/projective.py"
_CF = "closure/closed_form.py"
_CV = "closure/fused.py"  # the cross-checker's fused paths over _CF's one-pair kernels

# The dual faults are edits of the one implementation of each dual test's steps: `_front1`,
# `_translate_placed` and `_back1` of the literal test (with the cone's constants from
# `_cone`), `_projective1` of the projective one, and the one-pair kernels they share with
# the paper's step functions. The cross-checker runs them through `dual_verdicts_at` and
# `dual_projective_verdicts_at`; `dual_test` and `dual_projective` (plots, JSON, the CLI)
# run the same code and show the same fault.
_BACK_EDGES = "    return math.tan(theta), math.cos(theta), math.sin(theta)\n"
_PROJECTIVE_EDGES = "y_r, math.cos(theta), math.sin(theta), rtol, status, verdict)"


def _edges_at(expr: str) -> tuple[Edit, ...]:
    """The cone edges of both dual tests built at half-angle ``expr`` instead of theta."""
    return (
        Edit(
            _D,
            _BACK_EDGES,
            f"    return math.tan(theta), math.cos({expr}), math.sin({expr})\n",
        ),  # fmt: skip
        Edit(
            _DP,
            _PROJECTIVE_EDGES,
            f"y_r, math.cos({expr}), math.sin({expr}), rtol, status, verdict)",
        ),  # fmt: skip
    )


def _cone_shift(shift: str) -> tuple[Edit, ...]:
    """The closed form's half-angle off by ``shift``: in `nguyen_margins`, in the margins of
    `verdict_margins` and in the sign test of `closure_verdicts` (the cross-checker's verdicts)."""
    return (
        Edit(
            _CF,
            "    _margins_kernel(th, a1, a2, squeeze, spread, dual)\n",
            f"    _margins_kernel(th + {shift}, a1, a2, squeeze, spread, dual)\n",
        ),  # fmt: skip
        Edit(
            _CV,
            "c1, c2, float(theta), r, MODES.index(mode)",
            f"c1, c2, float(theta) + {shift}, r, MODES.index(mode)",
        ),  # fmt: skip
        Edit(
            _CV,
            "i, j, math.cos(theta), math.sin(theta), r, code",
            f"i, j, math.cos(theta + {shift}), math.sin(theta + {shift}), r, code",
        ),  # fmt: skip
    )


_WRAPPED_NAIVE = """    wrapped = graspable & st.wraps
"""
_WRAPPED_NAIVE_FAULT = """    # FAULT: the standardised segment taken as the plain interval [alpha, delta] even when
    # |psi| + theta >= 90 degrees (it then runs through infinity and is the complement).
    with np.errstate(invalid="ignore"):
        sg_ = np.sign(st.b0)
        lo_ = np.minimum(sg_ * st.alpha, sg_ * st.delta)
        hi_ = np.maximum(sg_ * st.alpha, sg_ * st.delta)
        p_ = sg_ * st.p
        inside_ = (np.abs(p_) <= np.abs(st.b0) * math.tan(theta)) & (p_ >= lo_) & (p_ <= hi_)
    graspable = np.where(st.wraps, inside_, graspable)
    wrapped = np.zeros_like(graspable)
"""

# Both places the pairs' indices are read: the cross-checker's `dual_verdicts_at` and the
# `_front_at` of `dual_test`.
_PAIR_SHIFT = """    m = len(i)
    scratch = scratch or DualScratch(m)
"""
_PAIR_SHIFT_FAULT = """    m = len(i)
    if m > 1:  # FAULT: pair k placed with pair k - 1's homologous point
        j = np.roll(j, 1)
    scratch = scratch or DualScratch(m)
"""
_PAIR_SHIFT_DETAIL = """    m = len(i)
    P, nP, status, need = (scratch or DualScratch(m)).front(m)
"""
_PAIR_SHIFT_DETAIL_FAULT = """    m = len(i)
    if m > 1:  # FAULT: pair k placed with pair k - 1's homologous point
        j = np.roll(j, 1)
    P, nP, status, need = (scratch or DualScratch(m)).front(m)
"""

_LP_PULL = """        t[ok] = np.where(st_ok == SOLVED, t_ok, np.nan)
        status[ok] = st_ok
"""
_LP_PULL_FAULT = """        t[ok] = np.where(st_ok == SOLVED, t_ok, np.nan)
        status[ok] = st_ok
        if kind == "lp":  # FAULT: contact 2's f_n >= 0 dropped: its cone is a double cone
            flip = build_program(kind, p1a[ok], n1a[ok], p2a[ok], -n2a[ok], th, c[ok], r[ok], mode=mode)
            t_f, st_f = solver.solve(flip, settings={**flip.solver_settings, **(settings or {})}, max_iter=max_iter, batch_size=int(batch_size), strategy=strategy, workers=1, progress=None)
            t[ok] = np.fmax(t[ok], np.where(st_f == SOLVED, t_f, np.nan))
            status[ok] = np.where(st_f == SOLVED, SOLVED, status[ok])
"""

#: The faults every campaign must catch, in the order they are reported.
FAULTS: tuple[Fault, ...] = (
    Fault(
        "line-to-point-sign",
        "flipped sign in the line-to-point map: P' mapped with a x + b y + 1 = 0 while R' "
        "is built for a x + b y = 1 (image -m / (m . X))",
        (
            Edit(
                _DS,
                "return mx * inv + 0.0, my * inv + 0.0",
                "return -mx * inv + 0.0, -my * inv + 0.0",
            ),
        ),  # fmt: skip
        "P' is reflected through the dual origin while R' is not: most verdicts of the "
        "literal test change (the projective test does not use the map for its verdict).",
    ),
    Fault(
        "swapped-cone-edges",
        "swapped cone edges: R's +theta edge image exchanged with P's -theta edge image "
        "(Fact 1 tested on [R'-, P'-] against [R'+, P'+])",
        (
            Edit(
                _D,
                "hit, qa, qb = intersect1(a, b, -a, b, a1, b1, a2, b2, rtol, with_point)",
                "hit, qa, qb = intersect1(a, b, a1, b1, -a, b, a2, b2, rtol, with_point)",
            ),
        ),  # fmt: skip
        "Swapping the two edges of one cone changes no segment (see EQUIVALENT); swapping "
        "an edge between the cones tests [R'-, P'-] against [R'+, P'+].",
    ),
    Fault(
        "translation-direction",
        "wrong translation direction: the object moved by -t instead of t",
        (
            Edit(
                _D,
                "qy, b, a = _lift1(py, 0.0 if bad else t, y_r, tan_t)",
                "qy, b, a = _lift1(py, 0.0 if bad else -t, y_r, tan_t)",
            ),
        ),  # fmt: skip
        "Any admissible t gives the right verdict (Fact 1 is invariant), so only a t that "
        "leaves a line of the cone through the origin is a real bug: P' then runs through "
        "infinity and its finite segment is the wrong one.",
    ),
    Fault(
        "degrees-as-radians",
        "degrees taken as radians: the cone's edge directions built from the half-angle "
        "in degrees read as radians",
        _edges_at("math.degrees(theta)"),
        "The cones become arbitrary (30 degrees gives edges 30 rad from the normal).",
    ),
    Fault(
        "half-angle-as-full",
        "cone half-angle used as the full angle: edges at +-theta/2",
        _edges_at("0.5 * theta"),
        "Cones half as wide: pairs with margin in (0, theta/2) are missed.",
    ),
    Fault(
        "wrapped-segment-naive",
        "naive handling of the wrapped standardised segment: with |psi| + theta >= 90 "
        "degrees the segment [alpha, delta] is treated as a plain interval",
        (Edit("dual/gsi/pairs.py", _WRAPPED_NAIVE, _WRAPPED_NAIVE_FAULT),),
        "Wrapped pairs are reported ungraspable instead of 'graspable, GSI degenerate': "
        "the paper's outer sections at 60 degrees vanish.",
    ),
    Fault(
        "pair-index-off-by-one",
        "off-by-one in pair indexing: the dual tests place pair k's base point with pair "
        "k - 1's homologous point",
        (
            Edit(_D, _PAIR_SHIFT, _PAIR_SHIFT_FAULT),
            Edit(_DS, _PAIR_SHIFT_DETAIL, _PAIR_SHIFT_DETAIL_FAULT),
        ),  # fmt: skip
        "Verdicts shift by one pair: wrong wherever neighbouring pairs differ.",
    ),
    Fault(
        "pair-enumeration-off-by-one",
        "off-by-one in the pair enumeration every method shares (contacts.all_pairs: "
        "'r > i' for 'r >= i')",
        (Edit("geometry/contacts.py", "j[k] = r + (r >= a)", "j[k] = r + (r > a)"),),
        "Every method sees the same wrong pairs, so cross-checking cannot see it "
        "(diagonal pairs are 'degenerate'); the hand-counted numbers of force-closure "
        "pairs can.",
    ),
    Fault(
        "lp-finger-may-pull",
        "the LP drops contact 2's unilateral constraint (f_n >= 0): that finger may pull",
        (Edit("closure/solve.py", _LP_PULL, _LP_PULL_FAULT),),
        "The LP accepts mixed pairs the other force-closure oracles refuse while the dual "
        "test (sign-blind) accepts them too: a disagreement among force-closure methods, "
        "which no sign-blindness may explain.",
    ),
    Fault(
        "edge-lp-cone-widened",
        "the edge-wrench LP builds its cone edges at theta + 0.07 rad (4 degrees too wide)",
        (
            Edit(
                "closure/programs.py",
                "W = edge_wrenches(G, theta)  # (M, 3, 4)",
                "W = edge_wrenches(G, theta + 0.07)  # (M, 3, 4)",
            ),
        ),  # fmt: skip
        "The edge LP calls pairs up to 0.07 rad outside the cone force closure: only a "
        "campaign that runs the edge LP sees it (the boundary ladder does).",
    ),
    Fault(
        "epsilon-cone-widened",
        "the epsilon metric builds its cone-edge wrenches at theta + 0.07 rad",
        (
            Edit(
                _CF,
                "W = edge_wrenches(grasp_matrix(p1a, n1a, p2a, n2a, c, r), th)",
                "W = edge_wrenches(grasp_matrix(p1a, n1a, p2a, n2a, c, r), th + 0.07)",
            ),
        ),  # fmt: skip
        "Every epsilon changes (and pairs just outside the cone get one): no verdict "
        "moves, so only an independent epsilon (qhull over the edge wrenches) sees it.",
    ),
    Fault(
        "mode-fingers-swapped",
        "the programs' mode constraint with the fingers swapped (squeeze tested as spread)",
        (
            Edit(
                "closure/programs.py",
                'return {"squeeze": 1.0, "spread": -1.0}[mode]',
                'return {"squeeze": -1.0, "spread": 1.0}[mode]',
            ),
        ),  # fmt: skip
        "Under squeeze the programs accept spread grasps and refuse squeeze ones (and the "
        "reverse): mode any is untouched, so only squeeze / spread runs see it.",
    ),
    Fault(
        "cone-shift-1e-6",
        "the closed form's cone half-angle off by 1e-6 rad (theta + 1e-6)",
        _cone_shift("1e-6"),
        "Only pairs within 1e-6 rad of a cone edge change: the default band (1e-7) must not "
        "hide them. A band widened to 1e-5 would, and this fault would go uncaught.",
    ),
    Fault(
        "cone-shift-1e-5",
        "the closed form's cone half-angle off by 1e-5 rad (theta + 1e-5)",
        _cone_shift("1e-5"),
        "As cone-shift-1e-6, ten times larger: visible only on pairs within 1e-5 rad of an edge.",
    ),
    Fault(
        "status-ignored",
        "the programs' verdict rule ignores the solver status (AlmostSolved, MaxIterations "
        "read as Solved)",
        (
            Edit(
                "closure/solve.py",
                "    v[status != SOLVED] = UNDECIDED\n    return v\n",
                "    return v  # FAULT: every status read as Solved\n",
            ),
        ),  # fmt: skip
        "A stopped solver's pair gets a verdict (no) instead of undecided: only a campaign "
        "that stops solvers (iteration limits, tolerances they cannot meet) sees it.",
    ),
    Fault(
        "ellipse-speed-swapped",
        "the ellipse's speed |r'(t)| as hypot(a cos t, b sin t) instead of hypot(a sin t, b cos t)",
        (
            Edit(
                "geometry/curves.py",
                "return np.hypot(self.a * np.sin(t), self.b * np.cos(t))",
                "return np.hypot(self.a * np.cos(t), self.b * np.sin(t))",
            ),
        ),  # fmt: skip
        "The perimeter is unchanged (the two speeds are a quarter period apart) but the "
        "arc-length parametrisation is wrong: every method reads the same wrong points, "
        "so only independent geometry sees it.",
    ),
    # The families beyond the planar pair: n-contact oracles, the mesh pipeline, the
    # robustness estimators and the classifier (docs/method.md#verify-beyond-pairs).
    Fault(
        "socp-cone-mu-squared",
        "the n-contact SOCP's cone written ||f_t|| <= mu^2 f_n instead of mu f_n",
        (
            Edit(
                "grasps/programs.py",
                "            R.put(row, fn, -mu)\n",
                "            R.put(row, fn, -mu * mu)\n",
            ),
        ),  # fmt: skip
        "The exact-cone program decides a narrower cone (mu < 1) or a wider one (mu > 1): "
        "its verdicts leave the bracket of the independent 64-pyramid LPs, and the pyramids "
        "stop nesting around it.",
    ),
    Fault(
        "jaw-normal-outward",
        "jaw 1's contact normal taken as the hit face's outward normal, not negated",
        (
            Edit(
                "mesh/jaw.py",
                "n1 = -_normals_at(tm, f1, p1, normals) + 0.0",
                "n1 = _normals_at(tm, f1, p1, normals) + 0.0",
            ),
        ),  # fmt: skip
        "Every first contact's normal points out of the body: no grasp closes, and the "
        "brute-force ray cast's normals point the other way.",
    ),
    Fault(
        "mc-contacts-slide-together",
        "the robustness Monte Carlo draws one slide for both contacts instead of one each",
        (
            Edit(
                "robustness/probability.py",
                "            u2 = a2[lo:hi, None] + sigma * rng.standard_normal(shp)\n",
                "            u2 = a2[lo:hi, None] + (u1 - a1[lo:hi, None])\n",
            ),
        ),  # fmt: skip
        "Both contacts slide by the same amount: their angular separation on a disk never "
        "changes, and their offset on facing sides moves twice as far; the probability "
        "leaves the hand formula's by many standard errors.",
    ),
    Fault(
        "grasp-linearisation-any-sign",
        "the n-contact classifier calls every consistent-or-not 3-D disagreement linearisation",
        (
            Edit(
                "grasps/classify.py",
                "linear = consistent & (dim == 3)",
                "linear = np.full(num, dim == 3)",
            ),
        ),  # fmt: skip
        "A disagreement of the wrong sign (the inscribed pyramid closing where the exact "
        "cone does not), or between two exact oracles, is hidden as linearisation instead "
        "of unexplained.",
    ),
)

#: Mutations that cannot change any verdict (equivalent mutants): the campaign runs them
#: too and expects no check to fire, showing that a caught fault is the fault's doing.
EQUIVALENT: tuple[Fault, ...] = (
    Fault(
        "cone-edges-relabelled",
        "both edges of every cone swapped (e-, e+) -> (e+, e-)",
        (
            Edit(
                _DS,
                "    return cx + sy, cy - sx, cx - sy, cy + sx\n",
                "    return cx - sy, cy + sx, cx + sy, cy - sx\n",
            ),
        ),  # fmt: skip
        "A segment is the set between its ends; the projective test's product "
        "det[l, v, X] det[u, l, X] is symmetric in u, v.",
    ),
    Fault(
        "line-normal-negated",
        "the line's normal taken as rot(-90) e instead of rot(+90) e in the line-to-point map",
        (Edit(_DS, "mx, my = -ey, ex  # m = rot90(e)", "mx, my = ey, -ex  # m = rot90(e)"),),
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
    ['dualgrasp/dual/construction.py', 'dualgrasp/dual/projective.py']
    >>> get("no-such-fault")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: unknown fault 'no-such-fault' (known: line-to-point-sign, ...)
    """
    for f in FAULTS + EQUIVALENT:
        if f.name == name:
            return f
    known = ", ".join(fault_names(equivalent=True))
    raise InputError(f"unknown fault {name!r} (known: {known})")
