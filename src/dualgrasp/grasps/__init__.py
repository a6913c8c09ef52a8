"""Grasps with any number of contacts, in 2-D and 3-D, with exact and linearised cones.

The stable API (docs/method.md#n-contact):

- :class:`GraspBatch` (``GraspBatch.from_lists(points, normals, mu, contact=..., gamma=...,
  rho=...)``) and :func:`read_grasps` (JSON, JSON Lines, long CSV);
- the oracles (:data:`GRASP_METHODS`, :class:`GraspMethod` -> :class:`GraspVerdicts`) and
  their causes (:data:`GRASP_CAUSES`, :func:`classify_grasps`);
- :func:`min_mu` (-> :class:`MinMu`): the exact minimal friction coefficient mu* of every
  grasp, closed form or a certified bisection on the SOCP (docs/method.md#min-mu).

The layers above hold what runs these: the one registry (:mod:`dualgrasp.methods.registry`:
``get_grasp_method``, ``GRASP_REGISTRY``), the cross-checker (:mod:`dualgrasp.compare.grasps`:
``crosscheck_grasps``, ``evaluate_grasps``; also ``dualgrasp.crosscheck_grasps``) and the
diagnosis of users' functions (:mod:`dualgrasp.diagnosis.grasps`). Their names are still
importable from here, with a DeprecationWarning (they go in 0.3).

Examples
--------
>>> from dualgrasp.grasps import GraspBatch
>>> from dualgrasp.compare.grasps import crosscheck_grasps
>>> cube = GraspBatch.from_lists([[[-1, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.5)
>>> crosscheck_grasps(cube, contact="soft").method_counts()["socp"]["closure"]
1
"""

from __future__ import annotations

from dualgrasp._moved import moved

from .base import GraspContext, GraspMethod, GraspVerdicts
from .classify import GRASP_CAUSES, classify_grasps
from .io import read_grasps
from .min_mu import MinMu, min_mu
from .model import RHO_RULE, GraspBatch
from .oracles import GRASP_METHODS

__all__ = [
    "GraspBatch",
    "RHO_RULE",
    "read_grasps",
    "GraspMethod",
    "GraspVerdicts",
    "GraspContext",
    "GRASP_METHODS",
    "GRASP_CAUSES",
    "classify_grasps",
    "MinMu",
    "min_mu",
]

#: Names of version 0.1 that moved to the layers above (name -> its module now).
_MOVED = {
    "GraspCrossCheck": "dualgrasp.compare.grasps",
    "crosscheck_grasps": "dualgrasp.compare.grasps",
    "evaluate_grasps": "dualgrasp.compare.grasps",
    "GRASP_REGISTRY": "dualgrasp.methods.registry",
    "get_grasp_method": "dualgrasp.methods.registry",
    "grasp_method_names": "dualgrasp.methods.registry",
}


__getattr__ = moved(__name__, _MOVED)
