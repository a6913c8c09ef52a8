"""Robustness of two-finger grasps: independent contact regions, the probability of staying in
force closure under uncertainty, and the comparison of the GSI with epsilon and the angular
margin (issue 18; docs/method.md#robustness).

Modules (one job each):

- :mod:`~dualgrasp.robustness.kernel`: the force-closure test as dots and crosses (fast);
- :mod:`~dualgrasp.robustness.edges`: the force-closure polygon of two straight edges;
- :mod:`~dualgrasp.robustness.regions`: contact regions, exact on polygons, bounded on maps;
- :mod:`~dualgrasp.robustness.probability`: Monte Carlo and exact robust probabilities;
- :mod:`~dualgrasp.robustness.stats`: Spearman, bootstrap intervals, regret;
- :mod:`~dualgrasp.robustness.comparison`: one task (shape, angle) and the corpus summary;
- :mod:`~dualgrasp.robustness.corpus`: corpus items and running tasks (Dask optional);
- :mod:`~dualgrasp.robustness.demo`: the paper-quadrangle section of the demo.
"""

from __future__ import annotations

from dualgrasp.robustness.kernel import fc_verdict
from dualgrasp.robustness.probability import (
    MuNormal,
    band_probability,
    polygon_probability,
    robust_probability_mc,
)
from dualgrasp.robustness.regions import Regions, map_regions, polygon_regions

__all__ = [
    "fc_verdict",
    "MuNormal",
    "band_probability",
    "polygon_probability",
    "robust_probability_mc",
    "Regions",
    "map_regions",
    "polygon_regions",
]
