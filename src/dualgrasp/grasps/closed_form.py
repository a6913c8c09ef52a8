"""Closed forms of two-contact grasps (docs/method.md#n-contact-oracles).

- **Two planar contacts** (hard): the pair code's two-sided Nguyen test,
  `dualgrasp.closure.closed_form`, with the grasp's centroid and rho; its value is the
  angular margin (rad). Two frictionless planar contacts: never (rank G <= 2 < 3).
- **Two hard or frictionless contacts in 3-D**: never force closure; G has rank <= 5 < 6
  (the object turns freely about the line through the contacts).
- **Two soft contacts in 3-D**: *closure* when the contact line lies strictly inside both
  cones (Nguyen's condition; margin ``theta - max(angle(d, n1), angle(-d, n2))`` or the
  spread twin). The converse holds only when the line and both normals are coplanar: in
  general, tilting the squeeze force out of the line and balancing its moment by the two
  torsions moves it *into* both cones (section 13.4 derives it; the SOCP and the hull
  confirm it on a constructed grasp), so outside the line test a non-coplanar grasp is
  ``not_applicable`` here, not "no".

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[0, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.3)
>>> closed_form_verdicts(b)[0].tolist(), closed_form_verdicts(b.with_contact("soft"))[0].tolist()
([0], [1])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from dualgrasp import closure
from dualgrasp.config import GRASP_COPLANAR_RTOL

from .matrix import effective_models
from .model import GraspBatch

__all__ = ["CLOSED_FORM_STATUS", "COPLANAR_RTOL", "closed_form_verdicts", "coplanar"]

#: Statuses: decided by the planar test, by rank (never), by the soft line test, or no verdict.
CLOSED_FORM_STATUS: tuple[str, ...] = ("planar", "rank", "soft_line", "not_applicable")
#: The coplanarity tolerance of the soft line test (config.GRASP_COPLANAR_RTOL).
COPLANAR_RTOL = GRASP_COPLANAR_RTOL


def _angle(u: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angle between unit vectors, accurate near 0 and pi."""
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), (u * v).sum(axis=-1))


def coplanar(
    d: NDArray[np.float64], n1: NDArray[np.float64], n2: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """Two 3-D contacts whose unit line ``d`` and normals are coplanar (``|det[d, n1, n2]| <
    COPLANAR_RTOL``): where the soft line test is exact, both ways (docs/method.md#n-contact-oracles)."""
    return np.abs(np.einsum("ij,ij->i", d, np.cross(n1, n2))) < COPLANAR_RTOL


def closed_form_verdicts(batch: GraspBatch) -> tuple[NDArray[np.int8], NDArray[np.float64], NDArray[np.int16], NDArray[np.bool_]]:  # fmt: skip
    """Verdicts, values (margins in rad, NaN where none), statuses and the applies mask."""
    num = batch.count
    verdict = np.full(num, -1, dtype=np.int8)
    value = np.full(num, np.nan)
    code = np.full(num, 3, dtype=np.int16)
    applies = batch.sizes == 2
    models = effective_models(batch)
    two = np.flatnonzero(applies)
    if two.size == 0:
        return verdict, value, code, applies
    P, N = batch.stacked(two)
    p1, p2, n1, n2 = P[:, 0], P[:, 1], N[:, 0], N[:, 1]
    rank = models[two] == "frictionless"
    if batch.dim == 3:
        rank |= models[two] == "hard"
    verdict[two[rank]] = 0
    code[two[rank]] = 1
    rest = two[~rank]
    if rest.size == 0:
        return verdict, value, code, applies
    r = ~rank
    theta = np.arctan(batch.mu[rest])
    if batch.dim == 2:
        for th in np.unique(theta):  # the pair closed form takes one theta per call
            sel = theta == th
            g = rest[sel]
            cf = closure.closed_form(p1[r][sel], n1[r][sel], p2[r][sel], n2[r][sel], float(th), batch.center[g], batch.rho[g], epsilon=False)  # fmt: skip
            verdict[g], value[g], code[g] = cf.verdict, cf.margin, 0
        return verdict, value, code, applies
    d = p2[r] - p1[r]
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    a1, a2 = _angle(d, n1[r]), _angle(d, n2[r])
    squeeze = theta - np.maximum(a1, np.pi - a2)  # d inside cone 1, -d inside cone 2
    spread = theta - np.maximum(np.pi - a1, a2)
    margin = np.maximum(squeeze, spread)
    decided = (margin > 0) | coplanar(d, n1[r], n2[r])
    verdict[rest[decided]] = (margin[decided] > 0).astype(np.int8)
    value[rest[decided]] = margin[decided]
    code[rest[decided]] = 2
    applies[rest[~decided]] = False
    return verdict, value, code, applies
