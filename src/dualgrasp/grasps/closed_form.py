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
from numpy.typing import ArrayLike, NDArray

from dualgrasp import closure
from dualgrasp.closure.closed_form import mode_margins
from dualgrasp.config import GRASP_COPLANAR_RTOL

from .matrix import effective_models
from .model import GraspBatch

__all__ = [
    "CLOSED_FORM_STATUS",
    "COPLANAR_RTOL",
    "angle",
    "closed_form_verdicts",
    "coplanar",
    "line_margin",
    "unit_chords",
]

#: Statuses: decided by the planar test, by rank (never), by the soft line test, or no verdict.
CLOSED_FORM_STATUS: tuple[str, ...] = ("planar", "rank", "soft_line", "not_applicable")
#: The coplanarity tolerance of the soft line test (config.GRASP_COPLANAR_RTOL).
COPLANAR_RTOL = GRASP_COPLANAR_RTOL


def angle(u: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Angle between the rows of u and v (3-D), ``arctan2(|u x v|, u . v)``: accurate near 0
    and pi, unlike ``arccos`` of a dot.

    Examples
    --------
    >>> angle(np.array([[1.0, 0, 0]]), np.array([[0.0, 2, 0]])).round(12).tolist()
    [1.570796326795]
    """
    return np.arctan2(np.linalg.norm(np.cross(u, v), axis=-1), (u * v).sum(axis=-1))


def unit_chords(p1: NDArray[np.float64], p2: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(p2 - p1) / |p2 - p1|``, row by row."""
    d = p2 - p1
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return d


def line_margin(
    d: NDArray[np.float64], n1: NDArray[np.float64], n2: NDArray[np.float64],
    theta: ArrayLike, mode: str = "any",
) -> NDArray[np.float64]:  # fmt: skip
    """Nguyen's margin of two 3-D contacts whose unit chord is d, in a mode (docs/method.md#fact-1).

    ``theta - max(angle(d, n1), angle(-d, n2))`` squeezing, the reverse spreading: the planar
    formula (:func:`dualgrasp.closure.closed_form.mode_margins`) on the 3-D angles. Positive:
    the line of the pair lies strictly inside both cones with that orientation.

    Examples
    --------
    >>> d, n = np.array([[1.0, 0, 0]]), np.array([[1.0, 0, 0]])
    >>> line_margin(d, n, -n, 0.3, "squeeze").round(12).tolist()
    [0.3]
    """
    return mode_margins(theta, angle(d, n1), angle(d, n2), mode)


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
    d = unit_chords(p1[r], p2[r])
    margin = line_margin(d, n1[r], n2[r], theta)
    decided = (margin > 0) | coplanar(d, n1[r], n2[r])
    verdict[rest[decided]] = (margin[decided] > 0).astype(np.int8)
    value[rest[decided]] = margin[decided]
    code[rest[decided]] = 2
    applies[rest[~decided]] = False
    return verdict, value, code, applies
