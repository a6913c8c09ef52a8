"""The paper-quadrangle demo's robustness section: regions and robust probabilities at the
paper's optimal grasping points (OGPs), against the grasps each other measure would choose.

:func:`quadrangle_robustness` computes it (all exact: the quadrangle is a polygon, so the
regions are the exact centred regions on the contacts' edges and the probabilities the
exact Gaussian integrals over the force-closure polygon, docs/method.md#contact-regions to #robust-probability);
:func:`robustness_section` renders it as a section of the demo's report (the report's
own blocks, so Markdown and HTML come from its one renderer).

Examples
--------
>>> sec = quadrangle_robustness(angles=(30.0,), samples=24)
>>> [g["chosen_by"] for g in sec["angles"][0]["grasps"]]
['paper OGP (base R)', 'GSI', 'epsilon (L1)', 'angular margin', 'region radius', 'robust probability']
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from dualgrasp.closure.closed_form import closed_form
from dualgrasp.config import QUADRATURE_ERROR_FLOOR, ROBUST_SIGMA_FRACTION
from dualgrasp.dual.gsi import gsi_pairs
from dualgrasp.dual.paper import PAPER, SHAPE_NAME
from dualgrasp.geometry import contacts
from dualgrasp.geometry.shapes import builtin
from dualgrasp.robustness.probability import polygon_probability
from dualgrasp.robustness.regions import polygon_regions
from dualgrasp.robustness.stats import best

__all__ = ["quadrangle_robustness", "robustness_section"]


def _grasp(shape: Any, label: str, s1: float, s2: float, th: float, sigma: float) -> dict[str, Any]:  # fmt: skip

    p, n, _ = shape.evaluate(np.array([s1, s2]))
    cf = closed_form(p[:1], n[:1], p[1:], n[1:], th, shape.centroid, shape.radius)
    g = gsi_pairs(p[:1], n[:1], p[1:], n[1:], th).gsi
    reg = polygon_regions(shape, [s1], [s2], th)
    ex = polygon_probability(shape, s1, s2, th, sigma)
    return {
        "chosen_by": label, "s1": float(s1), "s2": float(s2), "gsi": float(g[0]),
        "epsilon": float(cf.epsilon[0]), "margin": float(cf.margin[0]),
        "force_closure": bool(cf.verdict[0] == 1), "radius": float(reg.radius[0]),
        "r1": float(reg.r1[0]), "r2": float(reg.r2[0]), "area": float(reg.area[0]),
        "probability": ex.lower, "probability_upper": ex.upper,
        "quadrature_error": _bound(ex.quadrature_error),
    }  # fmt: skip


def _bound(error: float) -> float:
    """An error bound as the report states it: rounded up to two significant digits, and at
    least ``config.QUADRATURE_ERROR_FLOOR`` (below that the estimate is the quadrature's own
    rounding, which differs between CPUs: 4.88e-15 on one, 5.00e-15 on another)."""
    e = max(float(error), QUADRATURE_ERROR_FLOOR)
    scale = 10.0 ** (math.floor(math.log10(e)) - 1)
    return float(f"{math.ceil(e / scale * (1 - 1e-12)) * scale:.2g}")


def quadrangle_robustness(
    angles: Sequence[float] = (30.0, 60.0),
    *,
    samples: int = 60,
    sigma_fraction: float = ROBUST_SIGMA_FRACTION,
) -> dict[str, Any]:
    """Regions and exact robust probabilities on the paper's quadrangle.

    For each angle: the paper's OGP pair (R at s = 0, P at the printed OGP), and the pair
    among all ordered pairs of ``samples`` contacts that each measure ranks first (GSI,
    epsilon, angular margin, region radius; the robust probability is maximised exactly
    over the same pairs). Every grasp gets its GSI, epsilon, margin, regions and exact
    robust probability (``probability`` <= P <= ``probability_upper``: the upper bound
    adds the chance that a contact slides off its edge).

    Returns
    -------
    dict
        ``{"shape", "sigma", "samples", "angles": [{"half_angle_deg", "grasps": [...]}]}``.
    """

    shape = builtin(SHAPE_NAME)
    sigma = sigma_fraction * shape.perimeter
    c = contacts.sample(shape, samples)
    i, j = contacts.all_pairs(samples, 0, contacts.pair_count(samples))
    p1, n1, p2, n2 = c.gather(i, j)
    out: dict[str, Any] = {"shape": SHAPE_NAME, "sigma": sigma, "samples": samples, "angles": []}
    for deg in angles:
        th = math.radians(deg)
        cf = closed_form(p1, n1, p2, n2, th, shape.centroid, shape.radius)
        fc = cf.verdict == 1
        measures = {
            "GSI": gsi_pairs(p1, n1, p2, n2, th).gsi,
            "epsilon (L1)": np.nan_to_num(cf.epsilon),
            "angular margin": np.nan_to_num(cf.margin, nan=-np.pi),
            "region radius": polygon_regions(shape, c.s[i], c.s[j], th).radius,
        }
        grasps = []
        paper = PAPER["angles"].get(float(deg))
        if paper is not None:
            grasps.append(_grasp(shape, "paper OGP (base R)", 0.0, paper["ogp"], th, sigma))
        for label, x in measures.items():
            k = best(x)
            grasps.append(_grasp(shape, label, c.s[i[k]], c.s[j[k]], th, sigma))
        # the exact robust probability of every force-closure pair (unordered: it is symmetric)
        cand = np.nonzero(fc & (i < j))[0]
        probs = np.array([polygon_probability(shape, c.s[i[k]], c.s[j[k]], th, sigma).lower for k in cand])  # fmt: skip
        k = int(cand[best(probs)]) if len(cand) else 0
        grasps.append(_grasp(shape, "robust probability", c.s[i[k]], c.s[j[k]], th, sigma))
        out["angles"].append({"half_angle_deg": float(deg), "grasps": grasps})
    return out


_COLS = (("chosen_by", "chosen by"), ("s1", "s1"), ("s2", "s2"), ("gsi", "GSI"),
         ("epsilon", "epsilon"), ("margin", "margin (rad)"), ("radius", "region r"),
         ("area", "region area"), ("probability", "P(force closure)"))  # fmt: skip


def _cell(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _intro(sec: dict[str, Any]) -> str:
    return (f"Regions are the exact centred independent contact regions on the contacts' edges; "
            f"P is the exact probability of staying force closure when each contact slides by "
            f"N(0, sigma^2) along the contour, sigma = {sec['sigma']:.4g} (1% of the perimeter), "
            f"among {sec['samples']} sampled contacts.")  # fmt: skip


def robustness_section(summary: dict[str, Any]) -> list[Any]:
    """The demo report's robustness section, from ``summary["robustness"]``.

    A section of :mod:`dualgrasp.report.document` (``summary -> blocks``), so the page,
    report.md and summary.json are rendered by the report's one renderer from one copy of
    the numbers. Absent data gives no section.

    Examples
    --------
    >>> sec = quadrangle_robustness(angles=(30.0,), samples=24)
    >>> blocks = robustness_section({"robustness": sec})
    >>> blocks[0][:2], blocks[2][0], blocks[2][2][0][:3]
    (('h', 2), 'table', ['paper OGP (base R)', '0', '7.62'])
    """
    sec = summary.get("robustness")
    if not sec:
        return []
    out: list[Any] = [
        ("h", 2, ["Robustness at the optimal grasping points"]),
        ("p", [_intro(sec)], None),
    ]
    for a in sec["angles"]:
        rows = [[_cell(g[k]) for k, _ in _COLS] for g in a["grasps"]]
        out.append((
            "table", [h for _, h in _COLS], rows, "robustness",
            f"Half-angle {a['half_angle_deg']:g} degrees: the grasp each measure ranks first "
            "among the sampled pairs, and the paper's OGP pair, with their regions (r: the "
            "symmetric half-width, area: the product-area optimum) and the exact probability "
            "of staying force closure under contact slip. A measure that predicts robustness "
            "picks a grasp whose P is close to the best one's.",
        ))  # fmt: skip
    return out
