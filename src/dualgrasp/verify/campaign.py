"""The verification campaign: cases as data, random shapes, and fault injection.

A cross-checker is only worth what it catches. :func:`run_campaign` measures that:

1. **cases** (``src/dualgrasp/verify/cases/*.json``, :mod:`dualgrasp.verify.cases`): shapes,
   angles and modes with expected values, each with its source (the paper's table, the
   worked numbers of docs/method.md, cases worked by hand in ``verification/README.md``,
   closed-form families, an independent implementation's reference values). Expected values
   are checked against the library;
2. **random shapes** (:mod:`dualgrasp.geometry.families`): convex and star-shaped polygons,
   ellipses, superellipses, splines and combs, half-angles from 0.5 to 80 degrees, modes
   ``any``/``squeeze``/``spread``; every pair through the dual tests and the closed form, a
   sampled subset (the nearest to the force-closure boundary and random ones) through the
   Clarabel programs, a small sample through cvxpy; and random members of the closed-form
   families, counted by the hand formulas of :mod:`dualgrasp.verify.closed_forms`;
3. **faults** (:mod:`dualgrasp.verify.faults`): the probe (every case and a few random shapes) is
   run with each fault injected; each must be flagged by unexplained disagreements or by
   failed expected values, and the unfaulted probe (the *control*) must flag nothing.

The results are the types of :mod:`dualgrasp.verify.tally`. Every public name of those
modules is importable from here too (``dualgrasp.verify.campaign.rectangle_counts``, ...).

Examples
--------
>>> rectangle_counts(2.0, 2.0, 8, 30.0)  # two samples per side of a square of side 2
{'closure': 16, 'dual': 16, 'ambiguous': 0}
>>> disk_counts(12, 30.0)["closure"]
36
"""

from __future__ import annotations

import importlib.util
import json
import logging
import math
import os
import tempfile
import time
import warnings
import zlib
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import default_workers
from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts
from dualgrasp.geometry.families import (
    FAMILIES,
    random_shape,
)
from dualgrasp.geometry.shapes import Shape
from dualgrasp.io.files import ContactPairs
from dualgrasp.verify import (
    classifier_checks,
    grasp_checks,
    interface_checks,
    mesh_checks,
    mesh_section_checks,
    oracles,
    robustness_checks,
)
from dualgrasp.verify import faults as fault_catalogue
from dualgrasp.verify.cases import (
    CASES_ENV,
    CVXPY_METHODS,
    FAST_METHODS,
    SOLVER_METHODS,
    Case,
    _fmt_sections,
    _gsi_module,
    _sections_close,
    cases_dir,
    load_cases,
    run_case,
)
from dualgrasp.verify.closed_forms import (
    disk_counts,
    disk_gsi,
    disk_sections,
    ellipse_point,
    ellipse_symmetric_margin,
    rectangle_counts,
    rectangle_gsi,
    rectangle_sections,
    regular_polygon,
    regular_polygon_sections,
)
from dualgrasp.verify.plan import Unit, plan_units
from dualgrasp.verify.tally import (
    EXAMPLES,
    CampaignResult,
    Check,
    FaultOutcome,
    ProbeOutcome,
    RunSummary,
    _Tally,
)

__all__ = [
    "Case",
    "Check",
    "RunSummary",
    "FaultOutcome",
    "ProbeOutcome",
    "CampaignResult",
    "Unit",
    "FAST_METHODS",
    "SOLVER_METHODS",
    "CVXPY_METHODS",
    "CASES_ENV",
    "EXAMPLES",
    "FAMILIES",
    "cases_dir",
    "load_cases",
    "run_case",
    "random_shape",
    "plan_units",
    "run_campaign",
    "rectangle_counts",
    "disk_counts",
    "rectangle_sections",
    "regular_polygon_sections",
    "regular_polygon",
    "disk_sections",
    "disk_gsi",
    "rectangle_gsi",
    "ellipse_symmetric_margin",
    "ellipse_point",
    "shape_to_dict",
    "iter_failures",
]

log = logging.getLogger(__name__)

Array = NDArray[np.float64]
ProgressFn = Callable[[str, int, int], None]


def shape_to_dict(shape: Shape) -> dict[str, Any]:
    """A JSON shape (``io.shape_from_dict`` reads it back) for reproducers and cases:
    :meth:`dualgrasp.geometry.shapes.Shape.to_dict`."""
    return shape.to_dict()


# ======================================================================================
# Running units
# ======================================================================================


def _subset(cc: Any, k: int, rng: np.random.Generator) -> NDArray[np.intp]:
    """Pairs for the solvers: half the nearest to the force-closure boundary (outside the
    band), half at random."""
    m = cc.pairs
    if k >= m:
        return np.arange(m)
    with np.errstate(invalid="ignore"):
        dist = np.abs(cc.margin_rad)
    dist = np.where(np.isfinite(dist) & (dist >= cc.band), dist, np.inf)
    near = np.argsort(dist, kind="stable")[: k // 2]
    rest = np.setdiff1d(np.arange(m), near)
    far = rng.choice(rest, size=k - len(near), replace=False)
    return np.sort(np.concatenate([near, far]))


def _gsi_consistency(unit_name: str, p1: Array, n1: Array, p2: Array, n2: Array, theta: float, dual_margin: Array, band: float, tally: _Tally) -> None:  # fmt: skip
    """The GSI against the closed form (docs/method.md#gsi): graspable iff the sign-blind
    margin is positive, GSI in [0, tan theta], GSI > 0 only for graspable unwrapped pairs
    and > 0 strictly inside, wrapped iff graspable with ``arccos|n1 . n2| + theta >= 90``."""
    group = "gsi-vs-closed-form"
    gsi, why = _gsi_module()
    if gsi is None:
        tally.check(f"{group}:{unit_name}", group, None, f"skipped: {why}")
        return
    r = gsi.gsi_pairs(p1, n1, p2, n2, theta)
    tan_t = math.tan(theta)
    with np.errstate(invalid="ignore"):
        clear = np.abs(dual_margin) >= max(band, 1e-9)
        grasp_ref = dual_margin > 0
        psi = np.arccos(np.clip(np.abs(np.sum(n1 * n2, axis=1)), 0.0, 1.0))
        wrap_ref = psi + theta >= math.pi / 2
        wrap_clear = np.abs(psi + theta - math.pi / 2) > 1e-9
    bad_grasp = clear & (r.graspable != grasp_ref)
    bad_range = ~((r.gsi >= 0.0) & (r.gsi <= tan_t * (1 + 1e-12) + 1e-15))
    bad_pos = (r.gsi > 0) & ~(r.graspable & ~r.wrapped)
    inside = (dual_margin > 1e-6) & wrap_clear & ~wrap_ref & (theta > 0)
    bad_inside = inside & ~(r.gsi > 0)
    bad_wrap = clear & wrap_clear & (r.wrapped != (grasp_ref & wrap_ref))
    problems = {
        "graspable != closed-form margin > 0": int(bad_grasp.sum()),
        "GSI outside [0, tan theta]": int(bad_range.sum()),
        "GSI > 0 where not graspable or wrapped": int(bad_pos.sum()),
        "GSI = 0 strictly inside": int(bad_inside.sum()),
        "wrapped flag wrong": int(bad_wrap.sum()),
    }
    bad = {k: v for k, v in problems.items() if v}
    tally.check(
        f"{group}:{unit_name}", group, not bad,
        f"{len(p1)} pairs: " + (", ".join(f"{k}: {v}" for k, v in bad.items()) or "consistent"),
    )  # fmt: skip


def _run_shape_unit(unit: Unit, tally: _Tally, *, solvers: bool, counted: bool, seed: int) -> None:  # fmt: skip
    from dualgrasp.compare.crosscheck import crosscheck

    rng = np.random.default_rng([seed, _stable(unit.name)])  # hash() is salted per process
    cc = crosscheck(unit.shape, unit.half_angle_deg, samples=unit.samples, mode=unit.mode, methods=FAST_METHODS)  # fmt: skip
    tally.add_run(cc, name=unit.name, family=unit.family, counted=counted, shape=unit.shape)
    c = contacts.sample(unit.shape, unit.samples)
    theta = math.radians(unit.half_angle_deg)
    if unit.gsi_pairs:
        k = min(unit.gsi_pairs, cc.pairs)
        idx = np.sort(rng.choice(cc.pairs, size=k, replace=False))
        p1, n1, p2, n2 = c.gather(cc.i[idx], cc.j[idx])
        _gsi_consistency(unit.name, p1, n1, p2, n2, theta, cc.dual_margin_rad[idx], cc.band, tally)
    if not solvers:
        return
    for k, methods, label in ((unit.solver_pairs, SOLVER_METHODS, "solvers"), (unit.cvxpy_pairs, CVXPY_METHODS, "cvxpy")):  # fmt: skip
        if not k:
            continue
        idx = _subset(cc, k, rng)
        p1, n1, p2, n2 = c.gather(cc.i[idx], cc.j[idx])
        cp = ContactPairs.from_arrays(p1, n1, p2, n2, source=f"{unit.name}/{label}")
        sub = crosscheck(cp, unit.half_angle_deg, mode=unit.mode, methods=methods)
        tally.add_run(sub, name=f"{unit.name}/{label}", family=unit.family, counted=False)


def _stable(text: str) -> int:
    return zlib.crc32(text.encode("utf-8"))


def _run_family_unit(unit: Unit, tally: _Tally, *, counted: bool) -> None:
    """A random family member: every pair's verdicts against the hand count, and (when
    the GSI is available) the sections from a base point against the hand sections."""
    from dualgrasp.compare.crosscheck import crosscheck

    cc = crosscheck(unit.shape, unit.half_angle_deg, samples=unit.samples, mode=unit.mode, methods=FAST_METHODS)  # fmt: skip
    tally.add_run(cc, name=unit.name, family=unit.family, counted=counted, shape=unit.shape)
    _check_family_counts(unit, cc, tally)
    _check_family_sections(unit, tally)


def _check_family_counts(unit: Unit, cc: Any, tally: _Tally) -> None:
    """Closure pairs of the closed form and both dual tests against the hand count
    (rectangles and disks; regular polygons have no hand count)."""
    group = f"family:{unit.family}"
    p = unit.params
    if unit.family == "rectangle":
        want = rectangle_counts(p["width"], p["height"], unit.samples, unit.half_angle_deg, mode=unit.mode)  # fmt: skip
    elif unit.family == "disk":
        want = disk_counts(unit.samples, unit.half_angle_deg, mode=unit.mode)
    else:
        return
    if want["ambiguous"]:
        tally.check(f"{group}:{unit.name}:counts", group, None, "skipped: pairs on the boundary of the hand formula")  # fmt: skip
        return
    have = {m: v["closure"] for m, v in cc.method_counts().items()}
    ok = have["closed_form"] == want["closure"] and have["dual"] == want["dual"] and have["dual_projective"] == want["dual"]  # fmt: skip
    tally.check(f"{group}:{unit.name}:counts", group, ok, f"closure pairs {have}, hand count {want}")  # fmt: skip


def _hand_sections(unit: Unit) -> tuple[dict[str, list[Any]], float]:
    """The hand sections of a family member and the base point they are seen from."""
    p = unit.params
    if unit.family == "disk":
        return disk_sections(p["radius"], unit.half_angle_deg), 0.0
    if unit.family == "rectangle":
        # R at the midpoint of the last side (length H) of the rectangle: s = perimeter - H/2.
        hand = rectangle_sections(p["width"], p["height"], unit.half_angle_deg)
        return hand, unit.shape.perimeter - p["height"] / 2.0
    return regular_polygon_sections(p["n"], p["circumradius"], unit.half_angle_deg), 0.0


def _check_family_sections(unit: Unit, tally: _Tally) -> None:
    """The GSI curve's graspable sections (and which are degenerate) against the hand's."""
    group = f"family:{unit.family}"
    gsi, why = _gsi_module()
    if gsi is None:
        tally.check(f"{group}:{unit.name}:sections", group, None, f"skipped: {why}")
        return
    hand, base = _hand_sections(unit)
    # gsi_curve samples the contour and refines transitions between samples, so a section or
    # a gap narrower than a step can hide (its documented limit): sample finely enough to
    # see the narrowest feature of the hand answer.
    per = unit.shape.perimeter
    need = _samples_to_resolve(hand["graspable_sections"], per)
    if need is None:
        tally.check(f"{group}:{unit.name}:sections", group, None, "skipped: a section or gap narrower than 1e-5 of the perimeter")  # fmt: skip
        return
    curve = gsi.gsi_curve(unit.shape, unit.half_angle_deg, base=base, samples=need)
    got_s = [list(x) for x in curve.graspable_sections]
    tol = 1e-7 * unit.shape.perimeter
    ok = _sections_close(got_s, hand["graspable_sections"], tol) and curve.degenerate_sections() == hand["degenerate_sections"]  # fmt: skip
    tally.check(
        f"{group}:{unit.name}:sections", group, ok,
        f"{_fmt_sections(got_s)} {curve.degenerate_sections()}, hand {_fmt_sections(hand['graspable_sections'])} {hand['degenerate_sections']}",
    )  # fmt: skip


def _samples_to_resolve(sections: Sequence[Sequence[float]], perimeter: float) -> int | None:
    """Samples of a GSI curve that put 4 in the narrowest section or gap (at least 1000);
    None when that would take more than 400,000."""
    edges = [0.0] + [x for a, b in sections for x in (a, b)] + [perimeter]
    widths = [b - a for a, b in zip(edges[:-1], edges[1:], strict=True) if b - a > 0]
    narrow = min(widths) if widths else perimeter
    need = max(1000, math.ceil(4.0 * perimeter / narrow))
    return None if need > 400_000 else int(need)


def _run_unit(unit: Unit, tally: _Tally, *, solvers: bool, counted: bool, seed: int) -> None:
    try:
        if unit.kind == "family":
            _run_family_unit(unit, tally, counted=counted)
        else:
            _run_shape_unit(unit, tally, solvers=solvers, counted=counted, seed=seed)
    except Exception as exc:  # a crash is a failed check, reported
        tally.check(f"crash:{unit.name}", "crash", False, f"{type(exc).__name__}: {exc}")


# ======================================================================================
# The probe and the faults
# ======================================================================================


def _probe(cases: Sequence[Case], units: Sequence[Unit], seed: int) -> tuple[ProbeOutcome, _Tally]:
    t0 = time.perf_counter()
    tally = _Tally()
    for case in cases:
        run_case(case, tally, solvers=False, light=True)
    for unit in units:
        _run_unit(unit, tally, solvers=False, counted=True, seed=seed)
    # the boundary, the solvers, epsilon and geometry: what random shapes cannot reach
    oracles.run_all(tally, seed, level="probe")
    run_beyond_pairs(tally, seed, level="probe")
    outcome = ProbeOutcome(
        pairs=tally.pairs,
        unexplained=tally.unexplained,
        failed=tuple(c for c in tally.checks if c.passed is False),
        crosscheck_runs_flagged=sum(1 for r in tally.runs if r.unexplained),
        seconds=time.perf_counter() - t0,
    )
    return outcome, tally


#: The probe in a process of its own, on the faulty copy (:func:`_fault_outcome`): reads its
#: cases, seed and tier on stdin, prints what fired as JSON.
_PROBE_CODE = """
import json, sys
from dualgrasp.verify import campaign
from dualgrasp.verify.cases import _case_from
req = json.load(sys.stdin)
cases = [_case_from(c, c.get("file", "")) for c in req["cases"]]
units = campaign.plan_units(req["seed"], quick=req["quick"], probe=True)
out, _ = campaign._probe(cases, units, req["seed"])
json.dump({"unexplained": out.unexplained,
           "groups": out.groups(),
           "failed": [[c.name, c.detail] for c in out.failed]}, sys.stdout)
"""


def _probe_request(cases: Sequence[Case], seed: int, quick: bool) -> str:
    """:data:`_PROBE_CODE`'s stdin."""
    return json.dumps({"cases": [dict(c.to_dict(), file=c.file) for c in cases], "seed": int(seed), "quick": bool(quick)})  # fmt: skip


def _fault_outcome(fault: fault_catalogue.Fault, cases: Sequence[Case], seed: int, quick: bool, kernels_from: Path | None = None) -> FaultOutcome:  # fmt: skip
    """The probe under ``fault``: its source edits applied to a copy of the package, run in
    a fresh interpreter, the kernels compiled from the edited source (the code users run);
    those the edits cannot reach are taken from ``kernels_from`` when given
    (:func:`dualgrasp.verify.faults.compile_kernels`)."""
    t0 = time.perf_counter()
    done = fault_catalogue.run_python(fault, _PROBE_CODE, interpreted=False, stdin=_probe_request(cases, seed, quick), kernels_from=kernels_from)  # fmt: skip
    try:
        doc = json.loads(done.stdout)
    except ValueError:
        doc = None
    if doc is None:  # the probe crashed under the fault: a detection, named by its error
        last = (done.stderr.strip().splitlines() or ["no output"])[-1]
        error = last.split(":", 1)[0] if ":" in last else last
        groups: list[str] = [f"crash ({error[:60]})"]
        unexplained, failed = 0, []
    else:
        groups, unexplained, failed = doc["groups"], doc["unexplained"], doc["failed"]
    return FaultOutcome(
        name=fault.name,
        description=fault.description,
        caught=bool(groups),
        caught_by=tuple(groups),
        unexplained=unexplained,
        failed_checks=len(failed),
        seconds=time.perf_counter() - t0,
        first_failures=tuple(f"{name}: {detail}" for name, detail in failed[:3]),
    )


def _select_faults(fault_names: Sequence[str] | None) -> tuple[list[fault_catalogue.Fault], list[fault_catalogue.Fault]]:  # fmt: skip
    """The faults of the catalogue and the equivalent mutants to run (all, or those named)."""
    selected = list(fault_catalogue.FAULTS)
    equivalent = list(fault_catalogue.EQUIVALENT)
    if fault_names is not None:
        want = set(fault_names)
        for n in want:
            fault_catalogue.get(n)  # raises on an unknown name
        selected = [f for f in selected if f.name in want]
        equivalent = [f for f in equivalent if f.name in want]
    return selected, equivalent


def run_beyond_pairs(tally: _Tally, seed: int, *, level: str) -> None:
    """The n-contact oracles, the classifiers, the mesh pipeline and the robustness
    estimators against code written apart from them (docs/method.md#verify-beyond-pairs),
    seeded; ``level`` is ``probe`` (the lightest, under every fault), ``quick`` or ``full``.

    No NumPy RuntimeWarning may arise while they run: the package promises that none reaches
    a user (docs/guide/safety.md), and a guard that lets an inf or a NaN through shows there
    first."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        _beyond_pairs(tally, seed, level=level)
    numpy = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    where = sorted({f"{Path(w.filename).name}:{w.lineno} {w.message}" for w in numpy})[:3]
    tally.check("warnings:beyond-pairs", "warnings", not numpy, f"{len(numpy)} RuntimeWarnings" + (f", first: {'; '.join(where)}" if where else ""))  # fmt: skip


def _beyond_pairs(tally: _Tally, seed: int, *, level: str) -> None:
    light = level == "probe"
    grasp_checks.check_grasp_oracles(tally, np.random.default_rng([seed, 0x6A5B]), count={"probe": 10, "quick": 30}.get(level, 120))  # fmt: skip
    classifier_checks.check_classifiers(tally)
    robustness_checks.check_robustness(tally, np.random.default_rng([seed, 0x20B]), draws=8000 if light else 20000, points=100 if light else 300)  # fmt: skip
    if importlib.util.find_spec("trimesh") is None:  # the mesh extra is not installed
        tally.check("mesh:pipeline", "mesh-geometry", None, "skipped: trimesh is not installed (the mesh extra)")  # fmt: skip
    else:
        mesh_checks.check_mesh_pipeline(tally, np.random.default_rng([seed, 0x3E5]), count=10 if light else 30)  # fmt: skip
        mesh_section_checks.check_mesh_sections(tally, np.random.default_rng([seed, 0x3E6]), count=30 if light else 60)  # fmt: skip


# ======================================================================================
# The campaign
# ======================================================================================

#: Progress weight of one case, in pair units (the probe runs a third of each).
_CASE_WEIGHT = 150_000


class _Progress:
    """Work done, in pair units, reported to the progress callback (if any)."""

    def __init__(self, total: int, progress: ProgressFn | None) -> None:
        self.total = total
        self.done = 0
        self.progress = progress

    def tick(self, w: int) -> None:
        self.done += w
        if self.progress is not None:
            self.progress("verify", min(self.done, self.total), self.total)

    def finish(self) -> None:
        if self.progress is not None:
            self.progress("verify", self.total, self.total)


def _run_cases(case_list: Sequence[Case], tally: _Tally, bar: _Progress) -> list[dict[str, Any]]:
    """Every case with the methods it lists; one summary row per case."""
    rows: list[dict[str, Any]] = []
    for case in case_list:
        checks = run_case(case, tally, solvers=True)
        rows.append({
            "name": case.name,
            "source": case.source.get("kind"),
            "ref": case.source.get("ref"),
            "checks": len(checks),
            "failed": sum(c.passed is False for c in checks),
            "skipped": sum(c.passed is None for c in checks),
        })  # fmt: skip
        bar.tick(_CASE_WEIGHT)
    return rows


@dataclass
class _FaultRuns:
    control: ProbeOutcome | None = None
    faults: list[FaultOutcome] = field(default_factory=list)
    equivalent: list[FaultOutcome] = field(default_factory=list)


def _run_faults(case_list: Sequence[Case], probe_units: Sequence[Unit], seed: int, quick: bool, selected: Sequence[fault_catalogue.Fault], equivalent: Sequence[fault_catalogue.Fault], tally: _Tally, bar: _Progress, probe_weight: int) -> _FaultRuns:  # fmt: skip
    """The control probe (its random shapes and invariants counted in ``tally``), then the
    probe under each fault and each equivalent mutant, one process each, on the machine's
    cores.

    The probe's kernels are compiled once, on an unedited copy, while the control runs;
    each faulty copy then compiles only the kernels its edits can reach
    (:func:`dualgrasp.verify.faults.stale_files`): the compile was about half of a probe's
    time.
    """
    from concurrent.futures import ThreadPoolExecutor

    out = _FaultRuns()
    every = list(selected) + list(equivalent)
    with ThreadPoolExecutor(max_workers=default_workers()) as pool, tempfile.TemporaryDirectory(prefix="dualgrasp-kernels-") as tmp:  # fmt: skip
        base: Path | None = Path(tmp)
        seeded = pool.submit(fault_catalogue.compile_kernels, Path(tmp), _PROBE_CODE, stdin=_probe_request(case_list, seed, quick)) if every else None  # fmt: skip
        out.control, ctally = _probe(case_list, probe_units, seed)
        # The control's random probe shapes are real checks too: count them.
        for r in ctally.runs:
            if not r.family.startswith("case:"):
                tally.add_summary(r)
        tally.checks.extend(c for c in ctally.checks if not c.group.startswith("expected:"))
        bar.tick(probe_weight)
        if seeded is not None and seeded.result().returncode != 0:
            log.warning("the unedited copy's probe failed (%s): each fault compiles every kernel", seeded.result().stderr.strip()[-200:])  # fmt: skip
            base = None
        runs = [pool.submit(_fault_outcome, f, case_list, seed, quick, base) for f in every]
        outcomes = []
        for f, run in zip(every, runs, strict=True):
            outcomes.append(run.result())
            log.info("fault %s: caught=%s by %s", f.name, outcomes[-1].caught, outcomes[-1].caught_by)  # fmt: skip
            bar.tick(probe_weight)
    out.faults.extend(outcomes[: len(selected)])
    out.equivalent.extend(outcomes[len(selected) :])
    return out


def _run_bulk(units: Sequence[Unit], tally: _Tally, seed: int, t0: float, budget_s: float | None, bar: _Progress) -> tuple[int, bool]:  # fmt: skip
    """The random shapes and family members until the budget (from ``t0``) is spent:
    (units run, whether the budget cut the bulk short)."""
    units_run = 0
    for unit in units:
        if budget_s is not None and time.perf_counter() - t0 > budget_s:
            log.info("budget of %g s reached after %d of %d units", budget_s, units_run, len(units))  # fmt: skip
            return units_run, True
        _run_unit(unit, tally, solvers=True, counted=True, seed=seed)
        units_run += 1
        bar.tick(unit.weight)
    return units_run, False


def run_campaign(
    *,
    quick: bool = False,
    seed: int = 0,
    budget_s: float | None = None,
    cases: Sequence[Case] | None = None,
    cases_directory: str | os.PathLike[str] | None = None,
    faults: bool = True,
    fault_names: Sequence[str] | None = None,
    progress: ProgressFn | None = None,
) -> CampaignResult:
    """Run every case, the random shapes and the fault catalogue.

    Parameters
    ----------
    quick : bool
        The quick campaign (about 2.2e6 random pairs and 3.9e6 case pairs, about a minute
        on 2 cores) instead of the full one (about 5.2e7 random pairs).
    seed : int
        Seeds the random shapes, angles, modes and subsets: the campaign is deterministic
        for a given seed (unless the budget cuts the bulk short).
    budget_s : float, optional
        Wall-clock bound, counted from the start: once it is spent no further bulk unit
        (random shape, family member) starts. Cases and fault runs always complete.
    cases : list of Case, optional
        Default: :func:`load_cases` from ``cases_directory``.
    faults : bool
        Run the fault catalogue (and the equivalent mutants) on the probe.
    fault_names : list of str, optional
        Only these faults.
    progress : callable(task, done, total), optional
        Called with task ``"verify"`` and work done in pair units; the CLI draws a bar.

    Returns
    -------
    CampaignResult
    """
    t0 = time.perf_counter()
    if budget_s is not None and not (math.isfinite(budget_s) and budget_s > 0):
        raise InputError(f"budget must be a positive number of seconds, got {budget_s!r}")
    case_list = list(load_cases(cases_directory) if cases is None else cases)
    units = plan_units(seed, quick=quick)
    probe_units = plan_units(seed, quick=quick, probe=True)
    selected, equivalent = _select_faults(fault_names)
    gsi, _ = _gsi_module()

    probe_weight = len(case_list) * _CASE_WEIGHT // 3 + sum(u.weight for u in probe_units)
    n_fault_runs = (1 + len(selected) + len(equivalent)) if faults else 0
    total = len(case_list) * _CASE_WEIGHT + n_fault_runs * probe_weight + sum(u.weight for u in units)  # fmt: skip
    bar = _Progress(total, progress)

    tally = _Tally()
    case_rows = _run_cases(case_list, tally, bar)
    oracles.run_all(tally, seed, level="quick" if quick else "full")
    interface_checks.check_interface(tally)
    run_beyond_pairs(tally, seed, level="quick" if quick else "full")
    phases = {"cases": time.perf_counter() - t0}
    fault_runs = _FaultRuns()
    if faults:
        fault_runs = _run_faults(case_list, probe_units, seed, quick, selected, equivalent, tally, bar, probe_weight)  # fmt: skip
    phases["faults"] = time.perf_counter() - t0 - phases["cases"]
    bulk_start = time.perf_counter()
    units_run, budget_hit = _run_bulk(units, tally, seed, t0, budget_s, bar)
    phases["random"] = time.perf_counter() - bulk_start
    if tally.unexplained:
        log.warning("%d unexplained disagreements", tally.unexplained)
    bar.finish()

    return CampaignResult(
        seed=int(seed),
        quick=bool(quick),
        budget_s=budget_s,
        budget_hit=budget_hit,
        units_planned=len(units),
        units_run=units_run,
        pairs=tally.pairs,
        pair_checks=tally.pair_checks,
        methods=dict(sorted(tally.methods.items(), key=lambda kv: -kv[1])),
        causes=dict(tally.causes),
        unexplained=tally.unexplained,
        checks=tuple(tally.checks),
        faults=tuple(fault_runs.faults),
        equivalent=tuple(fault_runs.equivalent),
        control=fault_runs.control,
        runs=tuple(tally.runs),
        cases=tuple(case_rows),
        gsi_available=gsi is not None,
        seconds=time.perf_counter() - t0,
        phase_seconds=phases,
    )


def iter_failures(result: CampaignResult) -> Iterator[str]:
    """Lines describing everything that is wrong with a campaign (empty when ``ok``)."""
    for r in result.runs:
        if r.unexplained:
            yield f"{r.name}: {r.unexplained} unexplained disagreements ({r.shape}, {r.half_angle_deg:g} deg, {r.mode})"  # fmt: skip
    for c in result.failed_checks:
        yield f"{c.name}: {c.detail}"
    for f in result.faults:
        if not f.caught:
            yield f"fault {f.name} was not caught"
    for f in result.equivalent:
        if f.caught:
            yield f"equivalent mutant {f.name} was flagged by {', '.join(f.caught_by)} (false alarm)"
    if result.control is not None and result.control.flagged:
        yield f"the unfaulted probe flagged: {', '.join(result.control.groups())}"
