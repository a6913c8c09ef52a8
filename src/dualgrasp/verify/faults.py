"""The fault catalogue: deliberate bugs in the library, applied as edits of its source.

A cross-checker is worth what it catches. Each :class:`Fault` here is a small, realistic
bug in the paper's construction (or in the GSI, the pair enumeration every method shares,
the programs, the closed form, the geometry), written as edits of the package's source: a
copy of the package is made with the edits applied (:func:`mutated`), and the code under
test runs in a fresh interpreter that imports the copy (:func:`run_python`). So a fault
reaches the code users run, the fused kernels included (interpreted or compiled from the
edited source, which give the same values: tests/test_jit.py), and nothing in the library
looks out for it. No file of the installed package is ever edited. The verification
campaign (:mod:`dualgrasp.verify.campaign`) runs its probe under each fault and must flag
every one.

An edit names a file of the package, a snippet that must occur in it exactly once, and
its replacement: when the source moves on and a snippet no longer matches, the fault fails
loudly (:class:`FaultError`) instead of silently testing nothing.

Some textbook faults cannot change any verdict, because the dual construction is symmetric
under them; those are kept apart in :data:`EQUIVALENT` (an *equivalent mutant* is not a bug,
and a checker that flagged one would be raising a false alarm). ``verification/README.md``
explains each design.

Examples
--------
>>> f = get("line-to-point-sign")
>>> f.targets
['dualgrasp/dual/steps.py']
>>> with mutated(f) as root:
...     edited = (root / "dualgrasp" / "dual" / "steps.py").read_text()
>>> "return -mx * inv + 0.0, -my * inv + 0.0" in edited
True
>>> [f.name for f in FAULTS][:3]
['line-to-point-sign', 'swapped-cone-edges', 'translation-direction']
"""

from __future__ import annotations

import contextlib
import functools
import logging
import os
import shutil
import subprocess
import sys
import tempfile
import threading
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dualgrasp._jit import package_imports, source_digest
from dualgrasp.errors import DualGraspError, InputError

__all__ = [
    "Edit",
    "Fault",
    "FaultError",
    "FAULTS",
    "EQUIVALENT",
    "fault_names",
    "get",
    "mutated",
    "run_python",
    "compile_kernels",
    "stale_files",
]

log = logging.getLogger(__name__)

#: The exit status of a child of :func:`run_python` that imported another package than the copy.
_NOT_THE_COPY = 97
#: The package's own directory: the copy of :func:`mutated` is made from it.
PACKAGE_DIR = Path(__file__).resolve().parents[1]


class FaultError(DualGraspError):
    """A fault's edit no longer matches the package's source (the catalogue needs updating)."""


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


def apply(fault: Fault, root: Path, kernels_from: Path | None = None) -> None:
    """Write the package, with ``fault``'s edits, to ``root/dualgrasp``.

    Parameters
    ----------
    fault : Fault
    root : Path
    kernels_from : Path, optional
        A copy made by :func:`compile_kernels`: its compiled kernels are copied in for every
        file that the edits cannot reach (:func:`stale_files`), so the child compiles only the
        kernels the fault may change.

    Raises
    ------
    FaultError
        An edit's snippet is not in its file exactly once.
    """
    target = root / "dualgrasp"
    shutil.copytree(PACKAGE_DIR, target, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    for e in fault.edits:
        path = target / e.path
        text = path.read_text(encoding="utf-8")
        found = text.count(e.old)
        if found != 1:
            raise FaultError(f"fault {fault.name}: its edit of {e.path} matches {found} places in the source, not 1 (update the catalogue)")  # fmt: skip
        path.write_text(text.replace(e.old, e.new), encoding="utf-8")
    if kernels_from is not None:
        _seed_kernels(kernels_from / "dualgrasp", target, stale_files(fault.targets))


#: Held while the import graph is read: CPython 3.11's ``ast.parse`` is not safe in two
#: threads at once ("AST constructor recursion depth mismatch", seen with two fault probes
#: starting together), and the package's source does not change during a run.
_GRAPH_LOCK = threading.Lock()


@functools.lru_cache(maxsize=1)
def _importers() -> dict[str, frozenset[str]]:
    """File -> the package's files that import it directly (the reverse import graph)."""
    importers: dict[str, set[str]] = {}
    for file, imported in package_imports(PACKAGE_DIR).items():
        for dep in imported:
            importers.setdefault(dep, set()).add(file)
    return {k: frozenset(v) for k, v in importers.items()}


def stale_files(paths: Iterable[str]) -> set[str]:
    """The package's files whose compiled kernels may hold code of the files ``paths``.

    numba caches a kernel under its own bytecode and its own file's contents, not those of
    the kernels it calls and inlines, nor of the module constants it froze: a cached kernel
    of an unedited file could still run the code from before an edit. So an edit makes
    stale its own file and every file that imports it, directly or through others (its
    package's ``__init__`` included where a name is imported from it): the closure of the
    package's import graph, function-local imports counted.

    Parameters
    ----------
    paths : iterable of str
        Files of the package as in :attr:`Edit.path` (``"dual/construction.py"``) or as
        :attr:`Fault.targets` (``"dualgrasp/dual/construction.py"``).

    Returns
    -------
    set of str
        Paths relative to the package, as ``paths``' first form.

    Examples
    --------
    >>> stale = stale_files(["closure/closed_form.py"])
    >>> "compare/crosscheck.py" in stale, "geometry/contacts.py" in stale
    (True, False)
    """
    with _GRAPH_LOCK:  # the fault threads call this at once; the graph is parsed once
        importers = _importers()
    stale = {p.removeprefix("dualgrasp/") for p in paths}
    todo = list(stale)
    while todo:
        for file in importers.get(todo.pop(), ()):
            if file not in stale:
                stale.add(file)
                todo.append(file)
    return stale


def _seed_kernels(source: Path, target: Path, stale: set[str]) -> None:
    """numba's cache files of the fresh files (index ``.nbi``, data ``.nbc``, named
    ``<module>.<kernel>-<line>...``), from the copy ``source`` to the copy ``target``.

    Each copy keeps its kernels in ``dualgrasp/__pycache__/kernels-<digest>``
    (:func:`dualgrasp._jit.cache_dir`) and there, as numba lays a cache out, in one folder
    per source folder named after its absolute path: the files move to the folder of the
    same source folder in ``target``. Where numba's layout is not the expected one nothing
    is copied, and the child compiles everything (slower, never wrong).
    """
    try:  # numba's import is slow (only campaigns need it); its locator is not public API
        from numba.core.caching import _CacheLocator
    except ImportError:  # pragma: no cover - another numba: nothing reused, nothing wrong
        log.info("numba's cache locator moved: the faulty copies compile every kernel")
        return

    src = source / "__pycache__" / f"kernels-{source_digest(source)}"
    dst = target / "__pycache__" / f"kernels-{source_digest(target)}"
    for folder in sorted({p.parent.relative_to(source) for p in source.rglob("*.py")}):
        here = src / _CacheLocator.get_suitable_cache_subpath(str(source / folder / "x.py"))
        if not here.is_dir():
            continue
        there = dst / _CacheLocator.get_suitable_cache_subpath(str(target / folder / "x.py"))
        for f in here.iterdir():
            file = (folder / (f.name.split(".", 1)[0] + ".py")).as_posix()
            if f.suffix in (".nbi", ".nbc") and file not in stale:
                there.mkdir(parents=True, exist_ok=True)
                shutil.copy2(f, there / f.name)


@contextlib.contextmanager
def mutated(fault: Fault | str, *, kernels_from: Path | None = None) -> Iterator[Path]:
    """A copy of the package with ``fault`` applied, for a ``with`` block: the directory to
    put first on ``sys.path`` (it holds ``dualgrasp/``); removed afterwards.

    Parameters
    ----------
    fault : Fault or str
        A fault of :data:`FAULTS` or :data:`EQUIVALENT`, or its name.
    kernels_from : Path, optional
        Compiled kernels to reuse where the fault cannot reach them (see :func:`apply`).
    """
    f = get(fault) if isinstance(fault, str) else fault
    with tempfile.TemporaryDirectory(prefix=f"dualgrasp-fault-{f.name}-") as tmp:
        root = Path(tmp)
        apply(f, root, kernels_from)
        log.debug("fault %s applied to a copy in %s", f.name, root)
        yield root


def compile_kernels(root: Path, code: str, *, stdin: str | None = None, env: Mapping[str, str] | None = None, timeout: float = 900.0) -> subprocess.CompletedProcess[str]:  # fmt: skip
    """Copy the package, unedited, to ``root`` and run ``code`` there with its kernels
    compiled: the copy then seeds the faulty copies of :func:`run_python` (``kernels_from``),
    which compile only the kernels their edits may reach.

    Parameters
    ----------
    root : Path
        An empty directory (the caller removes it).
    code : str
        What the faulty copies will run (its kernels are the ones worth compiling once).
    stdin : str, optional
    env : mapping, optional
        Extra environment variables.
    timeout : float
        Seconds.

    Returns
    -------
    subprocess.CompletedProcess
    """
    apply(Fault("unedited", "the package as it is", ()), root)
    return _run_in(root, code, interpreted=False, stdin=stdin, env=env, timeout=timeout)


def run_python(
    fault: Fault | str,
    code: str,
    *,
    interpreted: bool = True,
    stdin: str | None = None,
    env: Mapping[str, str] | None = None,
    timeout: float = 900.0,
    kernels_from: Path | None = None,
) -> subprocess.CompletedProcess[str]:
    """Run ``code`` (``python -c``) in a fresh interpreter that imports the faulty copy.

    Parameters
    ----------
    fault : Fault or str
    code : str
        Python source. It runs after a check that ``dualgrasp`` is imported from the copy (the
        copy is first on the path and the working directory).
    interpreted : bool
        Run every kernel as Python (``NUMBA_DISABLE_JIT=1``): the same source, no compile.
        False compiles the edited kernels afresh (into the copy), as for large probes.
    stdin : str, optional
    env : mapping, optional
        Extra environment variables.
    timeout : float
        Seconds.
    kernels_from : Path, optional
        A copy made by :func:`compile_kernels` (running the same ``code``): its compiled
        kernels are reused wherever the edits cannot reach them (:func:`stale_files`).

    Returns
    -------
    subprocess.CompletedProcess
        Text stdout and stderr, and the exit status.

    Raises
    ------
    FaultError
        The child imported another ``dualgrasp`` than the copy (nothing of ``code`` ran).

    Examples
    --------
    >>> r = run_python("half-angle-as-full", "import dualgrasp, sys; print(dualgrasp.__file__)")
    >>> "dualgrasp-fault-half-angle-as-full" in r.stdout
    True
    """
    f = get(fault) if isinstance(fault, str) else fault
    with mutated(f, kernels_from=kernels_from) as root:
        done = _run_in(root, code, interpreted=interpreted, stdin=stdin, env=env, timeout=timeout)
    if done.returncode == _NOT_THE_COPY:
        raise FaultError(f"fault {f.name}: the child did not import the faulty copy of the package")
    return done


def _run_in(root: Path, code: str, *, interpreted: bool, stdin: str | None, env: Mapping[str, str] | None, timeout: float) -> subprocess.CompletedProcess[str]:  # fmt: skip
    """``code`` in a fresh interpreter that imports the copy in ``root``, its kernels cached
    in the copy's own ``__pycache__`` folders (numba's in-tree cache: no cache outside it is
    read or written)."""
    child = {k: v for k, v in os.environ.items() if k not in ("NUMBA_DISABLE_JIT", "DUALGRASP_JIT", "NUMBA_CACHE_DIR")}  # fmt: skip
    child.update(env or {})
    child["PYTHONPATH"] = os.pathsep.join([str(root), child.get("PYTHONPATH", "")]).rstrip(os.pathsep)  # fmt: skip
    if interpreted:
        child["NUMBA_DISABLE_JIT"] = "1"
    guard = f"import dualgrasp, sys\nif not dualgrasp.__file__.startswith({str(root)!r}):\n    sys.exit({_NOT_THE_COPY})\n"  # fmt: skip
    return subprocess.run(
        [sys.executable, "-c", guard + code], input=stdin, capture_output=True, text=True,
        env=child, cwd=root, timeout=timeout,
    )  # fmt: skip
