"""dualgrasp: planar two-finger grasp analysis in the dual space.

The paper's dual-space test and Grasp Stability Index, checked against independent
force-closure programs (closed forms, LP and SOCP solved with Clarabel).

``dualgrasp.crosscheck(target, half_angle_deg, ...)`` runs every method on every pair; pass
``methods={"mine": fn}`` to audit your own force-closure code (:mod:`dualgrasp.methods.external`,
:mod:`dualgrasp.diagnosis.diagnose`).

Note: ``dualgrasp.crosscheck`` is the function; its module is ``sys.modules["dualgrasp.compare.crosscheck"]``
(``from dualgrasp.compare.crosscheck import CAUSES`` works as usual).
"""

from __future__ import annotations

__version__ = "0.1.0"

# The function shadows its submodule's attribute on purpose (the submodule is imported
# first, then the name is rebound). cvxpy and matplotlib stay unimported.
from dualgrasp.compare.crosscheck import crosscheck  # noqa: E402

# n-contact grasps in 2-D and 3-D (a GraspBatch or a grasp file; docs/method.md#robustness).
from dualgrasp.grasps import GraspBatch, crosscheck_grasps, min_mu  # noqa: E402
from dualgrasp.methods.external import MethodAdapter  # noqa: E402

__all__ = [
    "__version__",
    "crosscheck",
    "crosscheck_grasps",
    "GraspBatch",
    "MethodAdapter",
    "min_mu",
]
