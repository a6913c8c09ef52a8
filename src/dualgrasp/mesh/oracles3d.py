"""3-D force closure of the two jaw contacts: the oracles of :mod:`dualgrasp.grasps`.

The jaw contacts are two contacts in 3-D. With soft contacts (torsion ``|m| <= gamma f_n``)
they are in force closure exactly when the contact line lies strictly inside both friction
cones, squeezing (docs/method.md#fact-1, the two-contact closed form in 3-D); with hard
contacts never (the grasp matrix has rank 5: no moment about the contact line). The exact
SOCP, the pyramid LP and the closed form come from :mod:`dualgrasp.grasps` (part of every
install); this module only arranges the two contacts into its batch.

Examples
--------
>>> import numpy as np
>>> p1, n1 = np.array([[-1.0, 0, 0]]), np.array([[1.0, 0, 0]])
>>> p2, n2 = np.array([[1.0, 0, 0]]), np.array([[-1.0, 0, 0]])
>>> soft_margin(p1, n1, p2, n2, 0.3).round(12).tolist()
[0.3]
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import MESH_ORACLES
from dualgrasp.grasps.closed_form import angle, line_margin, unit_chords

__all__ = ["soft_margin", "angle3", "Oracle3D", "run_oracles"]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]


#: Angle between rows of u and v in [0, pi]: :func:`dualgrasp.grasps.closed_form.angle`.
angle3 = angle


def soft_margin(p1: Array, n1: Array, p2: Array, n2: Array, theta: float) -> Array:
    """Squeeze margin ``theta - max(angle(d, n1), angle(-d, n2))``, radians, d = p2 - p1.

    Positive: two soft contacts are in force closure (docs/method.md#fact-1; in 3-D the
    line of the pair must lie strictly inside both Coulomb cones, the torsion then resists the
    moment about it). The n-contact closed form's margin
    (:func:`dualgrasp.grasps.closed_form.line_margin`) in the squeeze mode; the same formula
    on the plane's 2-D vectors is the planar Nguyen test.
    """
    return line_margin(unit_chords(p1, p2), n1, n2, theta, "squeeze")


@dataclass(frozen=True, eq=False)
class Oracle3D:
    """One 3-D oracle's answers over M grasps: verdict int8 (1, 0, -1) and its value.

    ``cone`` and ``uses_solver`` are the oracle's declarations (the analysis reads its causes
    from them, never from a name).
    """

    name: str
    contact: str
    verdict: NDArray[np.int8]
    value: Array
    solved: NDArray[np.bool_]
    cone: str = "exact"
    uses_solver: bool = False


def run_oracles(p1: Array, n1: Array, p2: Array, n2: Array, theta: float) -> list[Oracle3D]:
    """Every available 3-D soft-contact oracle on the M contact pairs (see the module docs).

    Through :mod:`dualgrasp.grasps`: one batch of M two-contact soft grasps at
    ``mu = tan(theta)`` (its default rho and gamma), each oracle of
    :data:`~dualgrasp.config.MESH_ORACLES` from its registry. ``verdict`` is -1 where the
    oracle has no verdict (the closed form off its domain, a solver failure).
    """
    from dualgrasp.grasps.base import GraspContext
    from dualgrasp.grasps.model import GraspBatch
    from dualgrasp.methods.registry import get_grasp_method

    batch = GraspBatch.from_lists(
        list(np.stack([p1, p2], axis=1)), list(np.stack([n1, n2], axis=1)), mu=math.tan(theta),
        contact="soft", source="dualgrasp.mesh jaw contacts",
    )  # fmt: skip
    ctx = GraspContext(batch)
    out = []
    for name in MESH_ORACLES:
        method = get_grasp_method(name)
        r = method.evaluate(ctx)
        v = np.where(r.applies, r.verdict, -1).astype(np.int8)
        solved = (
            ~(r.applies & (r.verdict < 0)) if method.uses_solver else np.ones(len(v), dtype=bool)
        )
        out.append(Oracle3D(name, "soft", v, np.asarray(r.value, dtype=float), solved, method.cone, method.uses_solver))  # fmt: skip
    return out
