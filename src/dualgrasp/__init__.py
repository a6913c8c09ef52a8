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

import importlib
from typing import TYPE_CHECKING, Any

# The public names, each imported on first use (PEP 562), so that `import dualgrasp` (and with
# it every command, `dualgrasp --help` first) loads neither numpy's consumers nor the oracles
# until a name is asked for.
_LAZY: dict[str, str] = {
    "crosscheck": "dualgrasp.compare.crosscheck",
    "crosscheck_grasps": "dualgrasp.compare.grasps",
    "GraspBatch": "dualgrasp.grasps",
    "min_mu": "dualgrasp.grasps",
    "MethodAdapter": "dualgrasp.methods.external",
    "Friction": "dualgrasp.friction",
}

if TYPE_CHECKING:  # for type checkers and IDEs: the same names, imported eagerly
    from dualgrasp.compare.crosscheck import crosscheck
    from dualgrasp.compare.grasps import crosscheck_grasps
    from dualgrasp.friction import Friction
    from dualgrasp.grasps import GraspBatch
    from dualgrasp.grasps.min_mu import min_mu  # via the package, mypy sees the submodule: no-redef
    from dualgrasp.methods.external import MethodAdapter


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module 'dualgrasp' has no attribute {name!r}")
    return getattr(importlib.import_module(_LAZY[name]), name)


def __dir__() -> list[str]:
    return sorted({*__all__, "__version__"})


__all__ = [
    "__version__",
    "crosscheck",
    "crosscheck_grasps",
    "Friction",
    "GraspBatch",
    "MethodAdapter",
    "min_mu",
]
