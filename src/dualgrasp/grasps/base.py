"""The n-contact oracles' batch interface: an :class:`~dualgrasp.oracle.Oracle` of grasps.

A :class:`GraspMethod` carries the declarations of every oracle (family, backend, tier,
capabilities, statuses and their neutral reading), its ``cone`` (the exact cone, an inscribed
or a circumscribed pyramid), and evaluates a :class:`~dualgrasp.grasps.model.GraspBatch` into
:class:`GraspVerdicts`. The cross-checker and the classifier read only these declarations,
never a method's name.

Examples
--------
>>> from dualgrasp.methods.registry import get_grasp_method
>>> m = get_grasp_method("lp_circumscribed")
>>> m.cone, m.family, m.backend, m.tier, m.input
('circumscribed', 'lp', 'direct', 'solver', 'grasps')
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import GRASP_PYRAMID_EDGES
from dualgrasp.oracle import CONES, CONTACT_MODELS, Capabilities, Oracle

from .model import GraspBatch

__all__ = ["CONES", "GraspContext", "GraspMethod", "GraspVerdicts"]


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


class GraspMethod(Oracle, abc.ABC):
    """An n-contact force-closure oracle. Subclasses set the attributes and `evaluate`.

    The declarations are those of :class:`~dualgrasp.oracle.Oracle` (``description`` is the
    one line saying what its verdict means); ``cone``, ``dims``, ``contacts`` and
    ``contact_models`` give its :class:`~dualgrasp.oracle.Capabilities`.

    Attributes
    ----------
    cone : {"exact", "inscribed", "circumscribed"}
    dims : tuple of int
    contacts : (int, int or None)
        The contact counts it has a verdict for (others: ``not_applicable``).
    contact_models : tuple of str
    epsilon : bool
        It also measures the Ferrari-Canny epsilon.
    uses_solver : bool
        Its undecided grasps are solver statuses (cause ``inconclusive``).
    """

    input: str = "grasps"
    cone: str = "exact"
    dims: tuple[int, ...] = (2, 3)
    contacts: tuple[int, int | None] = (2, None)
    contact_models: tuple[str, ...] = CONTACT_MODELS
    epsilon: bool = False
    uses_solver: bool = False

    @property
    def capabilities(self) -> Capabilities:
        """Force closure (and epsilon) of grasps within ``dims``, ``contacts``, ``contact_models``."""
        decides = ("force_closure", "epsilon") if self.epsilon else ("force_closure",)
        return Capabilities(
            decides=decides, dims=self.dims, contacts=self.contacts,
            contact_models=self.contact_models, cones=(self.cone,),
        )  # fmt: skip

    @property
    def decides(self) -> str:
        """The one line of ``description`` (the ``decides`` key of version 0.1's JSON)."""
        return self.description

    @abc.abstractmethod
    def evaluate(self, ctx: GraspContext) -> GraspVerdicts:
        """Decide every grasp of ``ctx.batch``."""

    def info(self) -> dict[str, Any]:
        """The declarations of version 0.1's ``grasp_methods`` JSON rows."""
        return {
            "name": self.name, "family": self.family or self.name, "backend": self.backend,
            "tier": self.tier, "cone": self.cone, "decides": self.decides, "default": self.default,
        }  # fmt: skip

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} ({self.cone}, {self.tier})>"
