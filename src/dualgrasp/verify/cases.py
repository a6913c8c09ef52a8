"""Verification cases as data: loading them and checking their expected values.

A case (``src/dualgrasp/verify/cases/*.json``, or the directory ``$DUALGRASP_CASES`` names)
is a shape, angles and a mode with expected values, each with its source (the paper's
table, the worked numbers of docs/method.md, cases worked by hand in
``verification/README.md``, closed-form families, an independent implementation's
reference values). :func:`run_case` checks the sections of its ``expected`` block:
``crosscheck`` (all-pairs counts and causes), ``pairs`` (explicit pairs: verdicts,
margins, causes, dual points, GSI), ``segments`` (dual segments of single cones), ``gsi``
(GSI curves: OGP, sections, jumps), ``gsi_values`` (GSI at given distances) and ``table``
(an independent implementation's margins).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.dual import construction as dual
from dualgrasp.errors import DualGraspError, InputError
from dualgrasp.geometry import contacts
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import ContactPairs, load_shape, parse_json, shape_from_dict
from dualgrasp.methods.registry import get_method, methods_where
from dualgrasp.verify.tally import Check, _Tally

__all__ = [
    "Case",
    "FAST_METHODS",
    "SOLVER_METHODS",
    "CVXPY_METHODS",
    "CASES_ENV",
    "cases_dir",
    "load_cases",
    "run_case",
]

Array = NDArray[np.float64]

#: The methods every pair goes through (millions of pairs per second).
FAST_METHODS: tuple[str, ...] = tuple(m.name for m in methods_where(tier="fast"))
#: The methods of the sampled subsets solved by Clarabel directly.
SOLVER_METHODS: tuple[str, ...] = FAST_METHODS + tuple(
    m.name for m in methods_where(tier="solver", default=True)
)
#: The methods of the small samples solved through cvxpy.
CVXPY_METHODS: tuple[str, ...] = FAST_METHODS + tuple(
    m.name for m in methods_where(tier="cvxpy") if get_method(m.family).default
)
#: Environment variable naming the cases directory (else ``src/dualgrasp/verify/cases``).
CASES_ENV = "DUALGRASP_CASES"


def _gsi_module() -> tuple[Any, str]:
    """``dualgrasp.dual.gsi`` if it can be imported, else (None, why)."""
    try:
        from dualgrasp.dual import gsi
    except ImportError as exc:  # being written by another engineer, or broken
        return None, f"dualgrasp.dual.gsi is not available ({exc})"
    if not hasattr(gsi, "gsi_curve") or not hasattr(gsi, "gsi_pairs"):
        return None, "dualgrasp.dual.gsi has no gsi_curve/gsi_pairs"
    return gsi, ""


# ======================================================================================
# ======================================================================================


@dataclass(frozen=True)
class Case:
    """A verification case read from ``src/dualgrasp/verify/cases``.

    Attributes
    ----------
    name : str
    source : dict
        ``{"kind": "paper" | "spec" | "hand" | "family" | "reference", "ref": ...}``.
    shape : str or dict
        A built-in name or an inline JSON shape (``io.shape_from_dict``).
    angles : tuple of float
        Half-angles in degrees of the case's cross-checks.
    mode : str
    expected : dict
        ``crosscheck``, ``gsi``, ``pairs``, ``segments`` sections (see README).
    file : str
    """

    name: str
    source: dict[str, Any]
    shape: Any
    angles: tuple[float, ...]
    mode: str
    expected: dict[str, Any]
    file: str = ""
    description: str = ""

    def load_shape(self) -> Shape | None:
        """The case's shape (None for cases of explicit contact pairs only)."""
        if self.shape is None:
            return None
        if isinstance(self.shape, str):
            return load_shape(self.shape)
        if isinstance(self.shape, dict):
            return shape_from_dict(self.shape, source={"type": "case", "case": self.name})
        raise InputError(f"case {self.name}: shape must be a built-in name or a JSON shape")

    def to_dict(self) -> dict[str, Any]:
        """The case as its JSON file holds it."""
        return {
            "name": self.name,
            "description": self.description,
            "source": dict(self.source),
            "shape": self.shape,
            "angles": list(self.angles),
            "mode": self.mode,
            "expected": self.expected,
        }


def cases_dir(directory: str | os.PathLike[str] | None = None) -> Path:
    """Where the cases are: ``directory``, ``$DUALGRASP_CASES``, or the package's own
    ``dualgrasp/verify/cases`` (installed with the package, so a wheel carries them).

    Raises
    ------
    InputError
        When the directory given (or named by the environment variable) does not exist.
    """
    if directory is not None:
        c = Path(directory)
    elif os.environ.get(CASES_ENV):
        c = Path(os.environ[CASES_ENV])
    else:
        c = Path(__file__).resolve().parent / "cases"
    if not c.is_dir():
        raise InputError(f"verification cases not found (looked in {c}); pass --cases DIR")
    return c


def _case_from(data: Any, file: str) -> Case:
    if not isinstance(data, dict):
        raise InputError(f"{file}: a case must be a JSON object")
    for key in ("name", "source", "shape", "expected"):
        if key not in data:
            raise InputError(f"{file}: case {data.get('name', '?')!r} has no {key!r}")
    source = data["source"]
    if isinstance(source, str):
        source = {"kind": "other", "ref": source}
    angles = data.get("angles", [])
    if not isinstance(angles, list) or not all(isinstance(a, int | float) for a in angles):
        raise InputError(f"{file}: case {data['name']!r}: angles must be a list of numbers")
    return Case(
        name=str(data["name"]),
        source=dict(source),
        shape=data["shape"],
        angles=tuple(float(a) for a in angles),
        mode=str(data.get("mode", "any")),
        expected=dict(data["expected"]),
        file=file,
        description=str(data.get("description", "")),
    )


def load_cases(directory: str | os.PathLike[str] | None = None) -> list[Case]:
    """Every case of the cases directory (a file holds one case or a list of them).

    Examples
    --------
    >>> cases = load_cases()
    >>> {c.source["kind"] for c in cases} >= {"paper", "spec", "hand", "family"}
    True
    """
    d = cases_dir(directory)
    out: list[Case] = []
    for path in sorted(d.glob("*.json")):
        try:
            text = path.read_text(encoding="utf-8-sig")  # a BOM from an editor is fine
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"{path}: cannot read the case file: {exc}") from None
        data = parse_json(text, str(path), needs="a case file needs 8")
        items = data if isinstance(data, list) else [data]
        out.extend(_case_from(item, path.name) for item in items)
    names = [c.name for c in out]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise InputError(f"duplicate case names: {', '.join(sorted(dup))}")
    return out


def _key(angle: float) -> str:
    return f"{float(angle):g}"


def _close(x: Any, y: Any, tol: float) -> bool:
    try:
        return bool(abs(float(x) - float(y)) <= tol)
    except (TypeError, ValueError):
        return False


def _sections_close(got: Sequence[Sequence[float]], want: Sequence[Sequence[float]], tol: float) -> bool:  # fmt: skip
    return len(got) == len(want) and all(
        _close(a, c, tol) and _close(b, d, tol) for (a, b), (c, d) in zip(got, want, strict=True)
    )


def _fmt_sections(secs: Sequence[Sequence[float]]) -> str:
    return "[" + ", ".join(f"[{a:.6g}, {b:.6g}]" for a, b in secs) + "]"


@dataclass(frozen=True)
class _CaseRun:
    """What every section runner of one case needs: the case, its shape (None for a case
    of explicit contact pairs only), where the checks go and how the case is run."""

    case: Case
    shape: Shape | None
    tally: _Tally
    group: str
    solvers: bool = True
    counted: bool = True
    light: bool = False

    def check(self, name: str, passed: bool | None, detail: str = "") -> Check:
        """A check of this case (in its group ``expected:<case>``)."""
        return self.tally.check(name, self.group, passed, detail)

    def methods(self, spec: Mapping[str, Any], default: Sequence[str]) -> list[str]:
        """The methods a section lists (``default`` if none), the fast ones only without
        solvers (all the fast methods if it lists none of them)."""
        methods = list(spec.get("methods", default))
        if not self.solvers:
            methods = [m for m in methods if m in FAST_METHODS] or list(FAST_METHODS)
        return methods

    def add_run(self, cc: Any, name: str, *, shape: Shape | None = None) -> None:
        """A cross-check run of this case, added to the tally."""
        self.tally.add_run(cc, name=name, family=f"case:{self.case.name}", counted=self.counted, shape=shape)  # fmt: skip


def run_case(
    case: Case,
    tally: _Tally | None = None,
    *,
    solvers: bool = True,
    counted: bool = True,
    light: bool = False,
) -> list[Check]:
    """Check one case's expected values; returns its checks (also added to ``tally``).

    Parameters
    ----------
    case : Case
    solvers : bool
        Run the case's cross-checks with the methods it lists (False: the fast methods
        only, as the fault probe does).
    light : bool
        The fault probe's version: each all-pairs cross-check at its first mode and first
        two angles only, every third GSI curve of a list of more than three (every other
        expected value is checked in full).

    Examples
    --------
    >>> case = next(c for c in load_cases() if c.name == "spec-fig2-fig4")
    >>> all(c.passed for c in run_case(case))
    True
    """
    tally = _Tally() if tally is None else tally
    start = len(tally.checks)
    group = f"expected:{case.name}"
    try:
        shape = case.load_shape()
    except DualGraspError as exc:
        tally.check(f"{group}:shape", group, False, f"cannot build the shape: {exc}")
        return tally.checks[start:]
    run = _CaseRun(case, shape, tally, group, solvers=solvers, counted=counted, light=light)
    for key, fn in _SECTIONS:
        if key not in case.expected:
            continue
        try:
            fn(run, case.expected[key])
        except Exception as exc:  # a crash is a failed check, reported
            tally.check(f"{group}:{key}:crash", group, False, f"{type(exc).__name__}: {exc}")
    return tally.checks[start:]


# --------------------------------------------------------------------------------------
# crosscheck: all pairs of the sampled shape, counts and causes per angle and mode
# --------------------------------------------------------------------------------------


def _case_crosscheck(run: _CaseRun, spec: Mapping[str, Any]) -> None:
    from dualgrasp.compare.crosscheck import crosscheck

    if run.shape is None:  # crosscheck would take None for a shape's name (and look for a file)
        raise InputError(f"case {run.case.name}: a crosscheck section needs a shape")
    samples = int(spec.get("samples", 200))
    methods = run.methods(spec, FAST_METHODS)
    modes = list(spec.get("modes", [run.case.mode]))
    angles = list(spec.get("angles", list(run.case.angles)))
    if run.light:
        modes, angles = modes[:1], angles[:2]
    for mode in modes:
        for angle in angles:
            tag = f"{run.group}:crosscheck@{_key(angle)}/{mode}"
            cc = crosscheck(run.shape, angle, samples=samples, mode=mode, methods=methods)
            run.add_run(cc, tag, shape=run.shape)
            k = f"{_key(angle)}/{mode}"
            _check_counts(run, tag, cc, spec.get("counts", {}).get(k))
            _check_causes(run, tag, cc, spec.get("causes", {}).get(k), spec.get("causes_at_least", {}).get(k))  # fmt: skip
            _check_allowed_causes(run, tag, cc, spec.get("allowed_causes"))


def _check_counts(run: _CaseRun, tag: str, cc: Any, counts: Mapping[str, int] | None) -> None:
    """Closure pairs of each method against a hand count."""
    if counts is None:
        return
    got = cc.method_counts()
    for method, want in counts.items():
        if method not in got:
            continue
        have = got[method]["closure"]
        run.check(f"{tag}:{method}_closure", have == want, f"{method}: {have} closure pairs, expected {want} (hand count)")  # fmt: skip


def _check_causes(run: _CaseRun, tag: str, cc: Any, exact: Mapping[str, int] | None, at_least: Mapping[str, int] | None) -> None:  # fmt: skip
    """Pairs per cause: exactly, and at least."""
    got = cc.causes()
    for cause, want in (exact or {}).items():
        have = got.get(cause, 0)
        run.check(f"{tag}:cause_{cause}", have == want, f"{cause}: {have} pairs, expected {want}")
    for cause, want in (at_least or {}).items():
        have = got.get(cause, 0)
        run.check(f"{tag}:cause_{cause}_min", have >= want, f"{cause}: {have} pairs, expected at least {want}")  # fmt: skip


def _check_allowed_causes(run: _CaseRun, tag: str, cc: Any, allowed: Sequence[str] | None) -> None:  # fmt: skip
    if allowed is None:
        return
    extra = {c: n for c, n in cc.causes().items() if n and c not in allowed}
    run.check(f"{tag}:allowed_causes", not extra, f"causes outside {allowed}: {extra}" if extra else f"only {allowed}")  # fmt: skip


# --------------------------------------------------------------------------------------
# pairs: explicit contact pairs, every expectation of each pair
# --------------------------------------------------------------------------------------


def _pair_arrays(shape: Shape | None, pairs: Sequence[Mapping[str, Any]]) -> tuple[Array, Array, Array, Array]:  # fmt: skip
    p1, n1, p2, n2 = [], [], [], []
    for p in pairs:
        if "s1" in p:
            if shape is None:
                raise InputError(f"pair {p.get('name', '?')}: arc lengths need a shape")
            c = contacts.at(shape, [p["s1"], p["s2"]])
            if bool(c.corner.any()):
                raise InputError(f"pair {p.get('name', '?')}: a contact sits on a corner")
            a, na, b, nb = c.p[0], c.n[0], c.p[1], c.n[1]
        else:
            a, na, b, nb = (np.asarray(p[k], dtype=float) for k in ("p1", "n1", "p2", "n2"))
        p1.append(a)
        n1.append(na / np.hypot(*na))
        p2.append(b)
        n2.append(nb / np.hypot(*nb))
    return np.array(p1), np.array(n1), np.array(p2), np.array(n2)


@dataclass(frozen=True)
class _PairsRun:
    """The pairs of one angle and mode, through every method: the cross-check, the
    literal dual test, the cause names and the GSI (None when it is not available)."""

    tag: str
    cc: Any
    lit: Any
    names: list[str | None]
    gsi: Any
    why: str


def _case_pairs(run: _CaseRun, spec: Mapping[str, Any]) -> None:
    """Explicit pairs: verdicts of each method, margins, causes, dual points, GSI."""
    items = list(spec["items"])
    methods = run.methods(spec, SOLVER_METHODS)
    gsi, why = _gsi_module()
    by_run: dict[tuple[float, str], list[int]] = {}
    for k, item in enumerate(items):
        by_run.setdefault((float(item["angle"]), item.get("mode", run.case.mode)), []).append(k)
    for (angle, mode), idx in by_run.items():
        sel = [items[k] for k in idx]
        pr = _run_pairs(run, sel, angle, mode, methods, gsi, why)
        for row, item in enumerate(sel):
            label = f"{pr.tag}:{item.get('name', row)}"
            want = item.get("expect", {})
            _check_pair_verdicts(run, pr, row, label, want)
            _check_pair_margins(run, pr, row, label, want)
            _check_pair_dual(run, pr, row, label, want)
            _check_pair_gsi(run, pr, row, label, want)


def _run_pairs(run: _CaseRun, sel: Sequence[Mapping[str, Any]], angle: float, mode: str, methods: Sequence[str], gsi: Any, why: str) -> _PairsRun:  # fmt: skip
    from dualgrasp.compare.crosscheck import crosscheck

    p1, n1, p2, n2 = _pair_arrays(run.shape, sel)
    cp = ContactPairs.from_arrays(p1, n1, p2, n2, source=run.case.name)
    cc = crosscheck(cp, angle, mode=mode, methods=list(methods))
    tag = f"{run.group}:pairs@{_key(angle)}/{mode}"
    run.add_run(cc, tag)
    theta = math.radians(angle)
    lit = dual.dual_test(p1, n1, p2, n2, theta)
    g = gsi.gsi_pairs(p1, n1, p2, n2, theta) if gsi is not None else None
    return _PairsRun(tag, cc, lit, cc.cause_names(), g, why)


def _check_pair_verdicts(run: _CaseRun, pr: _PairsRun, row: int, label: str, want: Mapping[str, Any]) -> None:  # fmt: skip
    """Each method's verdict, the closed form's and the literal dual test's."""
    cc = pr.cc
    for method, v in want.get("verdicts", {}).items():
        if method not in cc.methods:
            continue
        have = int(cc.methods[method].verdict[row])
        ok = have == (-1 if v is None else int(bool(v)))
        run.check(f"{label}:{method}", ok, f"{method} verdict {have}, expected {v}")
    if "closure" in want:
        v = want["closure"]
        have = int(cc.methods["closed_form"].verdict[row])
        run.check(f"{label}:closure", have == int(bool(v)), f"closed form {have}, expected {v}")
    if "dual" in want:
        have_d = bool(pr.lit.verdict[row]) and int(pr.lit.status[row]) == 0
        run.check(f"{label}:dual", have_d == bool(want["dual"]), f"dual {have_d}, expected {want['dual']}")  # fmt: skip


def _check_pair_margins(run: _CaseRun, pr: _PairsRun, row: int, label: str, want: Mapping[str, Any]) -> None:  # fmt: skip
    """The force-closure margin (degrees or radians) and the dual margin."""
    cc = pr.cc
    if "margin_deg" in want:
        m = math.degrees(float(cc.margin_rad[row]))
        tol = float(want.get("tol_deg", 1e-6))
        run.check(f"{label}:margin", _close(m, want["margin_deg"], tol), f"margin {m:.9g} deg, expected {want['margin_deg']}")  # fmt: skip
    if "margin_rad" in want:
        m = float(cc.margin_rad[row])
        tol = float(want.get("tol_rad", 1e-9))
        run.check(f"{label}:margin", _close(m, want["margin_rad"], tol), f"margin {m:.12g} rad, expected {want['margin_rad']}")  # fmt: skip
    if "dual_margin_deg" in want:
        m = math.degrees(float(cc.dual_margin_rad[row]))
        tol = float(want.get("tol_deg", 1e-6))
        run.check(f"{label}:dual_margin", _close(m, want["dual_margin_deg"], tol), f"dual margin {m:.9g} deg, expected {want['dual_margin_deg']}")  # fmt: skip


def _check_pair_dual(run: _CaseRun, pr: _PairsRun, row: int, label: str, want: Mapping[str, Any]) -> None:  # fmt: skip
    """The cause of a disagreement and the dual test's intersection point."""
    if "cause" in want:
        run.check(f"{label}:cause", pr.names[row] == want["cause"], f"cause {pr.names[row]}, expected {want['cause']}")  # fmt: skip
    if "dual_point" in want:
        pt = pr.lit.point[row]
        tol = float(want.get("tol", 1e-9))
        ok = all(_close(a, b, tol) for a, b in zip(pt, want["dual_point"], strict=True))
        run.check(f"{label}:dual_point", ok, f"dual point {pt.tolist()}, expected {want['dual_point']}")  # fmt: skip
    if "dual_point_at_end" in want:
        # The intersection point is an end of R' (B and D of Fig. 2 touch its ends).
        pt, ends = pr.lit.point[row], pr.lit.base_segment[row]
        d = float(np.min(np.hypot(*(ends - pt).T)))
        ok = (d <= 1e-9) == bool(want["dual_point_at_end"])
        run.check(f"{label}:dual_point_at_end", ok, f"distance to R''s nearer end {d:.3g}")


def _check_pair_gsi(run: _CaseRun, pr: _PairsRun, row: int, label: str, want: Mapping[str, Any]) -> None:  # fmt: skip
    """The GSI of the pair, its wrapped and graspable flags (skipped without the GSI)."""
    g = pr.gsi
    if "gsi" in want:
        if g is None:
            run.check(f"{label}:gsi", None, f"skipped: {pr.why}")
        else:
            tol = float(want.get("tol_gsi", 1e-9))
            have_g = float(g.gsi[row])
            run.check(f"{label}:gsi", _close(have_g, want["gsi"], tol), f"GSI {have_g:.9g}, expected {want['gsi']}")  # fmt: skip
    if g is None:
        return
    if "wrapped" in want:
        run.check(f"{label}:wrapped", bool(g.wrapped[row]) == bool(want["wrapped"]), f"wrapped {bool(g.wrapped[row])}, expected {want['wrapped']}")  # fmt: skip
    if "graspable" in want:
        run.check(f"{label}:graspable", bool(g.graspable[row]) == bool(want["graspable"]), f"GSI graspable {bool(g.graspable[row])}, expected {want['graspable']}")  # fmt: skip


# --------------------------------------------------------------------------------------
# segments, gsi, gsi_values, table
# --------------------------------------------------------------------------------------


def _case_segments(run: _CaseRun, spec: Sequence[Mapping[str, Any]]) -> None:
    """Dual segments of single cones (Fig. 4): ends compared as a set."""
    for k, item in enumerate(spec):
        label = f"{run.group}:segment:{item.get('name', k)}"
        seg = dual.cone_segment([item["X"]], [item["n"]], math.radians(item["angle"]))[0]
        want = np.asarray(item["ends"], dtype=float)
        tol = float(item.get("tol", 1e-4))
        direct = np.max(np.abs(seg - want))
        swapped = np.max(np.abs(seg[::-1] - want))
        ok = min(direct, swapped) <= tol
        run.check(label, ok, f"ends {seg.round(6).tolist()}, expected {want.tolist()}")
        if "ratio" in item:  # h = a / b of the ends, unchanged by translation (Fig. 4)
            with np.errstate(divide="ignore", invalid="ignore"):
                h = np.sort(np.abs(seg[:, 0] / seg[:, 1]))
            ok = bool(np.all(np.abs(h - item["ratio"]) <= tol))
            run.check(f"{label}:ratio", ok, f"|a/b| = {h.round(6).tolist()}, expected {item['ratio']}")  # fmt: skip


def _case_gsi(run: _CaseRun, spec: Sequence[Mapping[str, Any]]) -> None:
    """GSI curves from a base point: OGP, sections, degenerate sections, jumps."""
    gsi, why = _gsi_module()
    # The fault probe checks every third curve of a long list (the families' angle ladders:
    # the lowest, a middle and a wrapped angle stay), every curve of a short one.
    for item in spec[::3] if run.light and len(spec) > 3 else spec:
        angle = float(item["angle"])
        label = f"{run.group}:gsi@{_key(angle)}"
        if gsi is None:
            run.check(label, None, f"skipped: {why}")
            continue
        c = gsi.gsi_curve(run.shape, angle, base=float(item.get("base", 0.0)), samples=int(item.get("samples", 2000)))  # fmt: skip
        _check_curve_optimum(run, label, c, item)
        _check_curve_sections(run, label, c, item)
        _check_curve_jumps(run, label, c, item)
        _check_curve_contour(run, label, c, item)


def _check_curve_optimum(run: _CaseRun, label: str, c: Any, item: Mapping[str, Any]) -> None:
    """The Optimal Grasp Point: where it is and its GSI (beside the paper's, if given)."""
    want, tol = item["expect"], float(item.get("tol", 1e-6))
    if "optimal_s" in want:
        run.check(f"{label}:optimal_s", _close(c.optimal_s, want["optimal_s"], float(item.get("tol_s", tol))), f"OGP at {c.optimal_s:.6g}, expected {want['optimal_s']}")  # fmt: skip
    if "optimal_gsi" in want:
        paper = f" (paper: {item['paper']['optimal_gsi']})" if "paper" in item else ""
        run.check(f"{label}:optimal_gsi", _close(c.optimal_gsi, want["optimal_gsi"], float(item.get("tol_gsi", tol))), f"OGP GSI {c.optimal_gsi:.6g}, expected {want['optimal_gsi']}" + paper)  # fmt: skip


def _check_curve_sections(run: _CaseRun, label: str, c: Any, item: Mapping[str, Any]) -> None:
    """Graspable and GSI > 0 sections, and which sections are degenerate."""
    want, tol = item["expect"], float(item.get("tol", 1e-6))
    for key in ("graspable_sections", "gsi_sections"):
        if key in want:
            got = [list(x) for x in getattr(c, key)]
            run.check(f"{label}:{key}", _sections_close(got, want[key], tol), f"{_fmt_sections(got)}, expected {_fmt_sections(want[key])}")  # fmt: skip
    if "degenerate_sections" in want:
        got_d = c.degenerate_sections()
        run.check(f"{label}:degenerate_sections", got_d == list(want["degenerate_sections"]), f"{got_d}, expected {want['degenerate_sections']}")  # fmt: skip


def _check_curve_jumps(run: _CaseRun, label: str, c: Any, item: Mapping[str, Any]) -> None:
    """The discontinuities of the curve: where, and the GSI before and after."""
    want, tol = item["expect"], float(item.get("tol", 1e-6))
    if "discontinuities" not in want:
        return
    got_j = [d.to_dict() for d in c.discontinuities]
    w = want["discontinuities"]
    tj = float(item.get("tol_jump", item.get("tol_gsi", tol)))
    ok = len(got_j) == len(w) and all(
        _close(a["s"], b["s"], tol) and _close(a["before"], b["before"], tj) and _close(a["after"], b["after"], tj)
        for a, b in zip(got_j, w, strict=True)
    )  # fmt: skip
    run.check(f"{label}:discontinuities", ok, f"{[(round(d['s'], 4), round(d['before'], 4), round(d['after'], 4)) for d in got_j]}, expected {[(d['s'], d['before'], d['after']) for d in w]}")  # fmt: skip


def _check_curve_contour(run: _CaseRun, label: str, c: Any, item: Mapping[str, Any]) -> None:
    """The perimeter and the corners the curve saw."""
    want, tol = item["expect"], float(item.get("tol", 1e-6))
    tol_s = float(item.get("tol_s", tol))
    if "perimeter" in want:
        run.check(f"{label}:perimeter", _close(c.perimeter, want["perimeter"], tol_s), f"perimeter {c.perimeter:.6g}")  # fmt: skip
    if "corners" in want:
        got_c = c.corners.tolist()
        ok = len(got_c) == len(want["corners"]) and all(_close(a, b, tol_s) for a, b in zip(got_c, want["corners"], strict=True))  # fmt: skip
        run.check(f"{label}:corners", ok, f"corners {[round(x, 4) for x in got_c]}")


def _case_gsi_values(run: _CaseRun, spec: Sequence[Mapping[str, Any]]) -> None:
    """GSI, graspable and wrapped at given CCW distances from a base point."""
    gsi, why = _gsi_module()
    shape: Any = run.shape  # None for a case without a shape: its crash check says so
    for item in spec:
        angle = float(item["angle"])
        label = f"{run.group}:gsi_values@{_key(angle)}"
        if gsi is None:
            run.check(label, None, f"skipped: {why}")
            continue
        base = float(item.get("base", 0.0))
        s = np.asarray(item["s"], dtype=float)
        keep = np.ones(len(s), dtype=bool)
        if shape.corners.size and "corner_clearance" in item:
            # Reference points within a sampling step of a corner are compared off it.
            rel = np.mod(shape.corners - base, shape.perimeter)
            keep = np.min(np.abs(s[:, None] - rel[None, :]), axis=1) > float(item["corner_clearance"])  # fmt: skip
        pb, nb, _ = shape.evaluate(np.full(len(s), base))
        po, no, _ = shape.evaluate(base + s)
        r = gsi.gsi_pairs(pb, nb, po, no, math.radians(angle))
        tol = float(item.get("tol", 1e-6))
        if "gsi" in item:
            err = np.abs(r.gsi - np.asarray(item["gsi"]))[keep]
            worst = float(err.max()) if err.size else 0.0
            run.check(f"{label}:gsi", worst <= tol, f"{int(keep.sum())} points, largest GSI difference {worst:.3g} (tol {tol:g})")  # fmt: skip
        for key in ("graspable", "wrapped"):
            if key in item:
                bad = (np.asarray(getattr(r, key)) != np.asarray(item[key], dtype=bool))[keep]
                run.check(f"{label}:{key}", not bad.any(), f"{int(bad.sum())} of {int(keep.sum())} points differ")  # fmt: skip


def _case_table(run: _CaseRun, spec: Mapping[str, Any]) -> None:
    """A table of contact pairs with margins (an independent implementation's values):
    columns ``x1 y1 nx1 ny1 x2 y2 nx2 ny2 half_angle_deg squeeze_margin_rad
    spread_margin_rad dual_margin_rad``; every mode's margin and verdicts compared."""
    from dualgrasp.compare.crosscheck import crosscheck

    cols = list(spec["columns"])
    rows = np.asarray(spec["rows"], dtype=float)
    col = {c: rows[:, k] for k, c in enumerate(cols)}
    tol = float(spec.get("tol_rad", 1e-9))
    methods = run.methods(spec, SOLVER_METHODS)
    for angle in np.unique(col["half_angle_deg"]):
        sel = col["half_angle_deg"] == angle
        p1 = np.stack([col["x1"][sel], col["y1"][sel]], 1)
        n1 = np.stack([col["nx1"][sel], col["ny1"][sel]], 1)
        p2 = np.stack([col["x2"][sel], col["y2"][sel]], 1)
        n2 = np.stack([col["nx2"][sel], col["ny2"][sel]], 1)
        cp = ContactPairs.from_arrays(p1, n1, p2, n2, source=run.case.name)
        sq, sp, du = (col[f"{k}_margin_rad"][sel] for k in ("squeeze", "spread", "dual"))
        for mode in spec.get("modes", ["any", "squeeze", "spread"]):
            want = {"any": np.maximum(sq, sp), "squeeze": sq, "spread": sp}[mode]
            tag = f"{run.group}:table@{_key(angle)}/{mode}"
            cc = crosscheck(cp, float(angle), mode=mode, methods=methods)
            run.add_run(cc, tag)
            _check_table_run(run, tag, cc, want, du, int(sel.sum()), tol)


def _check_table_run(run: _CaseRun, tag: str, cc: Any, want: Array, du: Array, pairs: int, tol: float) -> None:  # fmt: skip
    """One mode of a table: the margins, the dual margins, and every method's verdicts
    where the table's margins are clear of the band."""
    err = float(np.max(np.abs(cc.margin_rad - want)))
    run.check(f"{tag}:margin", err <= tol, f"{pairs} pairs, largest margin difference {err:.3g} rad")  # fmt: skip
    derr = float(np.max(np.abs(cc.dual_margin_rad - du)))
    run.check(f"{tag}:dual_margin", derr <= tol, f"largest dual margin difference {derr:.3g} rad")  # fmt: skip
    clear = np.abs(want) > cc.band
    for method, mv in cc.methods.items():
        ref = (du if get_method(method).sign_blind else want) > 0
        bad = int(np.count_nonzero(clear & (np.abs(du) > cc.band) & ((mv.verdict == 1) != ref)))  # fmt: skip
        run.check(f"{tag}:{method}", bad == 0, f"{method}: {bad} verdicts differ from the table's margins")  # fmt: skip


#: The sections of a case's ``expected`` block, in the order they are checked.
_SECTIONS: tuple[tuple[str, Callable[[_CaseRun, Any], None]], ...] = (
    ("crosscheck", _case_crosscheck),
    ("pairs", _case_pairs),
    ("segments", _case_segments),
    ("gsi", _case_gsi),
    ("gsi_values", _case_gsi_values),
    ("table", _case_table),
)
