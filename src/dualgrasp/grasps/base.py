"""The interface of the n-contact oracles, in the spirit of `dualgrasp.methods.base`.

A :class:`GraspMethod` declares what it decides (``cone``: the exact cone, an inscribed or a
circumscribed pyramid), its family, backend and tier, and evaluates a
:class:`~dualgrasp.grasps.model.GraspBatch` into :class:`GraspVerdicts`. The cross-checker
and the classifier read only these declarations, never a method's name.

Examples
--------
>>> from dualgrasp.grasps.registry import get_grasp_method
>>> m = get_grasp_method("lp_circumscribed")
>>> m.cone, m.family, m.backend, m.tier
('circumscribed', 'lp', 'direct', 'solver')
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import GRASP_PYRAMID_EDGES

from .model import GraspBatch

__all__ = ["CONES", "GraspContext", "GraspMethod", "GraspVerdicts"]

#: What a method's verdict is about: the exact cones, or k-pyramids inside / around them.
CONES: tuple[str, ...] = ("exact", "inscribed", "circumscribed")


@dataclass(frozen=True, eq=False)
class GraspVerdicts:
    """One method's answers over the B grasps.

    Attributes
    ----------
    name : str
    verdict : int8 (B,)
        1 force closure, 0 not, -1 undecided (solver or qhull failure, or not applicable).
    value : float (B,)
        The method's signed measure, 0 on the boundary: t* of the programs, the hull's signed
        facet distance (the epsilon L1 when positive), the closed form's margin in rad.
    applies : bool (B,)
        False where the method has no verdict by design (a closed form for n > 2); those
        grasps do not count as its disagreements.
    status : tuple of str
    status_code : int16 (B,)
    seconds : float
    extra : dict of str to ndarray
        Per-grasp by-products (the hull's ``epsilon_linf``...).
    """

    name: str
    verdict: NDArray[np.int8]
    value: NDArray[np.float64]
    applies: NDArray[np.bool_]
    status: tuple[str, ...]
    status_code: NDArray[np.int16]
    seconds: float
    extra: dict[str, NDArray[np.float64]] = field(default_factory=dict)

    def counts(self) -> dict[str, int]:
        """``closure``, ``no_closure``, ``undecided`` (applicable grasps) and ``not_applicable``."""
        v, a = self.verdict, self.applies
        return {
            "closure": int(np.count_nonzero(a & (v == 1))),
            "no_closure": int(np.count_nonzero(a & (v == 0))),
            "undecided": int(np.count_nonzero(a & (v == -1))),
            "not_applicable": int(np.count_nonzero(~a)),
        }

    def status_counts(self) -> dict[str, int]:
        c = np.bincount(self.status_code.astype(np.intp), minlength=len(self.status))
        return {name: int(n) for name, n in zip(self.status, c, strict=True) if n}


@dataclass(frozen=True, eq=False)
class GraspContext:
    """What a method needs besides itself.

    Attributes
    ----------
    batch : GraspBatch
    k : int
        Edges of the pyramids (3-D; the plane's cones are exact).
    solver_options : mapping
        ``max_iter``, ``settings`` (Clarabel), ``batch_size``.
    linf : bool
        The hull also computes the L-infinity epsilon (n <= GRASP_LINF_MAX_CONTACTS).
    """

    batch: GraspBatch
    k: int = GRASP_PYRAMID_EDGES
    solver_options: Mapping[str, Any] = field(default_factory=dict)
    linf: bool = False


class GraspMethod(abc.ABC):
    """An n-contact force-closure oracle. Subclasses set the attributes and `evaluate`.

    Attributes
    ----------
    name : str
        Registry key, JSON key, ``--methods`` word.
    family : str
        Methods of one family decide the same program by different means (``socp`` on
        ``direct`` and ``cvxpy``).
    backend : str or None
    tier : {"fast", "solver", "cvxpy"}
    cone : {"exact", "inscribed", "circumscribed"}
    decides : str
        One line: what its verdict means.
    default : bool
        Run when the user names no method.
    uses_solver : bool
        Its undecided grasps are solver statuses (cause ``inconclusive``).
    """

    name: str = ""
    family: str = ""
    backend: str | None = None
    tier: str = "fast"
    cone: str = "exact"
    decides: str = ""
    default: bool = False
    uses_solver: bool = False

    @abc.abstractmethod
    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        """Decide every grasp of ``ctx.batch``."""

    def info(self) -> dict[str, Any]:
        return {
            "name": self.name, "family": self.family or self.name, "backend": self.backend,
            "tier": self.tier, "cone": self.cone, "decides": self.decides, "default": self.default,
        }  # fmt: skip

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} ({self.cone}, {self.tier})>"


def empty_verdicts(name: str, count: int, status: tuple[str, ...]) -> dict[str, Any]:
    """Arrays for a method's verdicts, filled with 'undecided' and status 0."""
    return {
        "name": name,
        "verdict": np.full(count, -1, dtype=np.int8),
        "value": np.full(count, np.nan),
        "applies": np.ones(count, dtype=bool),
        "status": status,
        "status_code": np.zeros(count, dtype=np.int16),
    }
