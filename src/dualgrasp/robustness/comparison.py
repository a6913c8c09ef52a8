"""The comparison of issue 18: does the GSI rank grasps by robustness? (docs/method.md#comparison)

One *task* is a shape at one friction angle. :func:`evaluate_task` samples ``N`` contacts
(all ``N (N - 1)`` ordered pairs; the GSI is ordered, base = contact 1) and computes for
every pair

- the **measures**: the GSI (eq. (5)), the Ferrari-Canny epsilon (L1) and the angular
  margin (docs/method.md#oracles);
- the **targets**: the symmetric contact-region radius (exact on polygons, certified lower
  bound on the force-closure map of smooth shapes and of polygons with more than
  ``COMPARE_EXACT_MAX_VERTICES`` vertices; section 12.3) and the robust probability
  under contact slides of ``sigma = ROBUST_SIGMA_FRACTION * perimeter`` (Monte Carlo,
  common random numbers; section 12.4).

:func:`summarise` turns many task results into the report's numbers: per-task Spearman
correlations of each measure with each target over the force-closure pairs, averaged with
bootstrap intervals (and the paired differences GSI - epsilon, GSI - margin), the regret
of choosing each task's grasp by each measure, and the counts of pairs with a positive GSI
that are not force closure and of force-closure pairs with GSI 0.

Examples
--------
>>> from dualgrasp.geometry.shapes import builtin
>>> r = evaluate_task(builtin("square"), 30.0, samples=8, draws=16)
>>> r.gsi.shape, int(r.fc.sum()) > 0
((56,), True)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp._plain import field_lists
from dualgrasp.closure.closed_form import closed_form
from dualgrasp.config import (
    COMPARE_EXACT_MAX_VERTICES,
    COMPARE_MAP_FACTOR,
    COMPARE_SAMPLES,
    COMPARE_SEED,
    ROBUST_DRAWS,
    ROBUST_SIGMA_FRACTION,
    check_half_angle_deg,
    check_mode,
)
from dualgrasp.dual.gsi import gsi_pairs
from dualgrasp.geometry import contacts
from dualgrasp.geometry.shapes import Shape
from dualgrasp.robustness.probability import MuNormal, contour, robust_probability_mc
from dualgrasp.robustness.regions import map_regions, polygon_regions
from dualgrasp.robustness.stats import bootstrap_mean, regret, spearman

__all__ = ["MEASURES", "TARGETS", "TaskResult", "evaluate_task", "summarise"]

Array = NDArray[np.float64]

#: The measures compared, and the robustness targets they are compared against.
MEASURES: tuple[str, ...] = ("gsi", "epsilon", "margin")
TARGETS: tuple[str, ...] = ("radius", "probability")


@dataclass(frozen=True, eq=False)
class TaskResult:
    """Every pair of one shape at one angle (arrays (M,)), and how long each step took.

    ``radius`` and ``radius_upper`` are in units of the perimeter (comparable across shapes);
    ``fc_grid`` is the (N, N) force-closure grid of the compared contacts (for the report's
    map figure), ``timing`` seconds per step, ``regions_exact`` True on polygons;
    ``outline`` holds contour points at arc lengths ``outline_s`` (corners included), for
    drawing.
    """

    shape: str
    kind: str
    half_angle_deg: float
    perimeter: float
    s: Array
    i: NDArray[np.intp]
    j: NDArray[np.intp]
    gsi: Array
    epsilon: Array
    margin: Array
    fc: NDArray[np.bool_]
    radius: Array
    radius_upper: Array
    r1: Array
    r2: Array
    probability: Array
    probability_se: Array
    fc_grid: NDArray[np.bool_]
    regions_exact: bool
    resolution: float
    sigma: float
    draws: int
    timing: dict[str, float]
    outline_s: Array
    outline: Array

    def to_dict(self) -> dict[str, Any]:
        """Plain values (lists) for JSON or Dask."""
        return field_lists(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> TaskResult:
        """Inverse of :meth:`to_dict`."""
        kw: dict[str, Any] = {}
        for f in fields(cls):
            v = d[f.name]
            kw[f.name] = np.asarray(v) if isinstance(v, list) else v
        return cls(**kw)


def evaluate_task(
    shape: Shape,
    half_angle_deg: float,
    *,
    samples: int = COMPARE_SAMPLES,
    draws: int = ROBUST_DRAWS,
    sigma_fraction: float = ROBUST_SIGMA_FRACTION,
    map_factor: int = COMPARE_MAP_FACTOR,
    seed: int = COMPARE_SEED,
    mode: str = "any",
    mu_sd: float | None = None,
) -> TaskResult:
    """All measures and targets of every ordered pair of ``samples`` contacts.

    Parameters
    ----------
    shape : Shape
    half_angle_deg : float
    samples : int
        Contacts compared (N (N - 1) ordered pairs).
    draws : int
        Monte Carlo draws per pair for the robust probability.
    sigma_fraction : float
        Contact slide noise as a fraction of the perimeter.
    map_factor : int
        Smooth shapes and polygons of more than ``COMPARE_EXACT_MAX_VERTICES`` vertices:
        the force-closure map has ``map_factor * samples`` grid contacts, the compared
        contacts are every ``map_factor``-th one.
    seed : int
    mode : {"any", "squeeze", "spread"}
    mu_sd : float, optional
        Uncertain friction in the robust probability: ``mu ~ N(tan(theta), mu_sd^2)``.
    """

    deg = check_half_angle_deg(half_angle_deg)
    mode = check_mode(mode)
    th = math.radians(deg)
    per = shape.perimeter
    timing: dict[str, float] = {}
    t0 = time.perf_counter()
    # exact regions on polygons; maps on smooth shapes and on flattened curves (many vertices)
    polygon = (
        shape.kind == "polygon" and len(shape.params["vertices"]) <= COMPARE_EXACT_MAX_VERTICES
    )
    if polygon:
        c = contacts.sample(shape, samples)
    else:
        grid = contacts.sample(shape, samples * map_factor)
        keep = np.arange(samples) * map_factor
        c = contacts.Contacts(grid.s[keep], grid.p[keep], grid.n[keep], grid.corner[keep])
    n = samples
    i, j = contacts.all_pairs(n, 0, contacts.pair_count(n))
    p1, n1, p2, n2 = c.gather(i, j)
    gs = gsi_pairs(p1, n1, p2, n2, th).gsi
    cf = closed_form(p1, n1, p2, n2, th, shape.centroid, shape.radius, mode=mode)
    timing["measures"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    if polygon:
        reg = polygon_regions(shape, c.s[i], c.s[j], th, mode)
        resolution = 0.0
    else:
        mreg = map_regions(shape, th, samples * map_factor, mode)
        reg = mreg.at(i * map_factor, j * map_factor)
        resolution = mreg.regions.resolution
    timing["regions"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    sigma = sigma_fraction * per
    rng = np.random.default_rng([seed, int(round(deg * 1e4))])
    prob, se = robust_probability_mc(
        contour(shape),
        c.s[i],
        c.s[j],
        th,
        sigma,
        draws,
        rng,
        mode=mode,
        common=True,
        mu=None if mu_sd is None else MuNormal(math.tan(th), mu_sd),
    )
    timing["probability"] = time.perf_counter() - t0
    fc = cf.verdict == 1
    grid_fc = np.zeros((n, n), dtype=bool)
    grid_fc[i, j] = fc
    outline_s = np.unique(
        np.concatenate([np.linspace(0.0, per, 400, endpoint=False), shape.corners])
    )
    return TaskResult(
        shape=shape.name, kind=shape.kind, half_angle_deg=deg, perimeter=per, s=c.s, i=i, j=j,
        gsi=gs, epsilon=np.nan_to_num(cf.epsilon), margin=np.nan_to_num(cf.margin, nan=-np.pi),
        fc=fc, radius=np.where(fc, reg.radius, 0.0) / per,
        radius_upper=np.where(fc, reg.radius_upper, 0.0) / per,
        r1=np.where(fc, reg.r1, 0.0), r2=np.where(fc, reg.r2, 0.0), probability=prob,
        probability_se=se, fc_grid=grid_fc, regions_exact=polygon, resolution=resolution,
        sigma=sigma, draws=draws, timing=timing, outline_s=outline_s,
        outline=shape.point(outline_s),
    )  # fmt: skip


def _task_stats(r: TaskResult) -> dict[str, Any]:
    """Per-task correlations and regrets."""
    fc = r.fc
    out: dict[str, Any] = {"rho": {}, "regret": {}}
    targets = {"radius": r.radius, "probability": r.probability}
    for m in MEASURES:
        x = getattr(r, m)
        for t, y in targets.items():
            out["rho"][f"{m}:{t}"] = spearman(x[fc], y[fc])
            out["regret"][f"{m}:{t}"] = regret(x, y) if fc.any() else math.nan
    for t, y in targets.items():
        out["regret"][f"random:{t}"] = float(np.max(y) - np.mean(y)) if fc.any() else math.nan
    out["gsi_positive_not_fc"] = int(np.sum((r.gsi > 0) & ~fc))
    out["fc_gsi_zero"] = int(np.sum(fc & (r.gsi <= 0)))
    out["pairs"] = int(len(fc))
    out["fc_pairs"] = int(fc.sum())
    return out


def summarise(results: list[TaskResult], seed: int = COMPARE_SEED) -> dict[str, Any]:
    """The comparison's numbers over tasks (docs/method.md#comparison).

    Returns a JSON-ready dict: ``correlation[measure][target]`` (mean per-task Spearman with
    a bootstrap interval), ``difference["gsi-epsilon"|"gsi-margin"][target]`` (paired),
    ``regret[measure|random][target]``, ``counts`` and ``per_task`` rows.
    """
    rng = np.random.default_rng(seed)
    per_task = [_task_stats(r) for r in results]
    corr: dict[str, dict[str, Any]] = {}
    diff: dict[str, dict[str, Any]] = {}
    reg: dict[str, dict[str, Any]] = {}
    for m in MEASURES:
        corr[m] = {}
        reg[m] = {}
        for t in TARGETS:
            corr[m][t] = bootstrap_mean([p["rho"][f"{m}:{t}"] for p in per_task], rng)
            reg[m][t] = bootstrap_mean([p["regret"][f"{m}:{t}"] for p in per_task], rng)
    reg["random"] = {
        t: bootstrap_mean([p["regret"][f"random:{t}"] for p in per_task], rng) for t in TARGETS
    }
    for other in ("epsilon", "margin"):
        diff[f"gsi-{other}"] = {}
        for t in TARGETS:
            d = [p["rho"][f"gsi:{t}"] - p["rho"][f"{other}:{t}"] for p in per_task]
            diff[f"gsi-{other}"][t] = bootstrap_mean(d, rng)
    counts = {
        "tasks": len(results),
        "shapes": len({(r.shape, r.perimeter) for r in results}),
        "pairs": int(sum(p["pairs"] for p in per_task)),
        "fc_pairs": int(sum(p["fc_pairs"] for p in per_task)),
        "gsi_positive_not_fc": int(sum(p["gsi_positive_not_fc"] for p in per_task)),
        "fc_gsi_zero": int(sum(p["fc_gsi_zero"] for p in per_task)),
    }
    timing = {
        k: float(sum(r.timing.get(k, 0.0) for r in results))
        for k in ("measures", "regions", "probability")
    }
    rows = [
        {
            "shape": r.shape, "kind": r.kind, "half_angle_deg": r.half_angle_deg,
            "regions_exact": r.regions_exact, "resolution": r.resolution, **p,
            "timing": r.timing,
        }
        for r, p in zip(results, per_task, strict=True)
    ]  # fmt: skip
    return {
        "correlation": corr,
        "difference": diff,
        "regret": reg,
        "counts": counts,
        "timing": timing,
        "per_task": rows,
    }
