"""Grasps with any number of contacts, in 2-D and 3-D, with exact and linearised cones.

The stable API (docs/method.md#n-contact):

- :class:`GraspBatch` (``GraspBatch.from_lists(points, normals, mu, contact=..., gamma=...,
  rho=...)``) and :func:`read_grasps` (JSON, JSON Lines, long CSV);
- :func:`evaluate_grasps` (named oracles -> :class:`GraspVerdicts`, no classification) and
  :func:`crosscheck_grasps` (every oracle and a cause per disagreement);
- the oracles' registry: :data:`GRASP_REGISTRY`, :func:`get_grasp_method`;
- :func:`min_mu` (-> :class:`MinMu`): the exact minimal friction coefficient mu* of every
  grasp, closed form or a certified bisection on the SOCP (docs/method.md#min-mu).

Examples
--------
>>> from dualgrasp.grasps import GraspBatch, crosscheck_grasps
>>> cube = GraspBatch.from_lists([[[-1, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.5)
>>> crosscheck_grasps(cube, contact="soft").method_counts()["socp"]["closure"]
1
"""

from __future__ import annotations

from .base import GraspContext, GraspMethod, GraspVerdicts
from .classify import GRASP_CAUSES, classify_grasps
from .crosscheck import GraspCrossCheck, crosscheck_grasps, evaluate_grasps
from .io import read_grasps
from .min_mu import MinMu, min_mu
from .model import RHO_RULE, GraspBatch
from .registry import GRASP_REGISTRY, get_grasp_method, grasp_method_names

__all__ = [
    "GraspBatch",
    "RHO_RULE",
    "read_grasps",
    "GraspMethod",
    "GraspVerdicts",
    "GraspContext",
    "GRASP_REGISTRY",
    "get_grasp_method",
    "grasp_method_names",
    "GRASP_CAUSES",
    "classify_grasps",
    "GraspCrossCheck",
    "crosscheck_grasps",
    "evaluate_grasps",
    "MinMu",
    "min_mu",
]
