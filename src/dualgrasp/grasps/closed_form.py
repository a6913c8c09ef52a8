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
- **Frictionless contacts, n <= D** (D = 3 in the plane, 6 in space): never; the n normals'
  wrenches cannot positively span the D-dimensional wrench space.
- **Hard contacts whose cones are polyhedral in one plane** (docs/method.md#closed-form-span):
  three or four planar contacts, and three contacts in 3-D. Every equilibrium force of three
  non-collinear contacts in 3-D lies in their plane (the moment about the line through two
  of them is the third force's alone), so the grasp is force closure iff each cone meets
  that plane in a sector (``|n_i . nu| < sin theta_i``) and the sectors' edge wrenches
  (``2 n`` planar wrenches) positively span R^3; collinear contacts have rank G = 5. The
  positive span is decided exactly by the supporting-plane test of :func:`span_margin`.

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[0, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.3)
>>> closed_form_verdicts(b)[0].tolist(), closed_form_verdicts(b.with_contact("soft"))[0].tolist()
([0], [1])

Three fingers at 120 degrees on a disk, pointing at its centre (force closure for any mu > 0):

>>> a = np.pi / 2 + 2 * np.pi * np.arange(3) / 3
>>> P = np.stack([np.cos(a), np.sin(a), np.zeros(3)], axis=1)
>>> t = GraspBatch.from_lists([P, P], [-P, -P], mu=[0.2, 0.0])
>>> v, margin, code, applies = closed_form_verdicts(t)
>>> v.tolist(), [CLOSED_FORM_STATUS[c] for c in code]
([1, 0], ['span', 'rank'])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp import closure
from dualgrasp.closure.closed_form import mode_margins
from dualgrasp.config import GRASP_COPLANAR_RTOL, GRASP_SPAN_CHUNK, GRASP_SPAN_PARALLEL

from .matrix import effective_models, full_rank, grasp_matrix
from .model import GraspBatch

__all__ = [
    "CLOSED_FORM_STATUS",
    "COPLANAR_RTOL",
    "angle",
    "closed_form_verdicts",
    "coplanar",
    "line_margin",
    "span_margin",
    "unit_chords",
]

#: Statuses: decided by the planar test, by rank (never), by the soft line test, no verdict,
#: or by the positive span of planar edge wrenches (appended: the codes before it are kept).
CLOSED_FORM_STATUS: tuple[str, ...] = ("planar", "rank", "soft_line", "not_applicable", "span")
_PLANAR, _RANK, _LINE, _NA, _SPAN = range(len(CLOSED_FORM_STATUS))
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


def span_margin(W: NDArray[np.float64]) -> NDArray[np.float64]:
    """Signed margin of ``k`` unit rows positively spanning R^3, for each of M sets (M, k, 3).

    Rows of rank 3 fail to span R^3 positively iff a closed half-space holds them all, and
    then one whose plane contains two independent rows does (an extreme ray of the dual
    cone), so the k (k - 1) / 2 planes through pairs of rows are the only candidates
    (docs/method.md#closed-form-span). ``h`` is the largest, over the candidates and both
    their sides, of the smallest sine of a row's angle to the plane; the margin is
    ``-arcsin(h)``: positive (the rows span) iff no candidate has every row on one side.
    NaN where no two rows are independent.

    Examples
    --------
    >>> E = np.vstack([np.eye(3), -np.eye(3)])[None]
    >>> span_margin(E).round(12).tolist(), span_margin(np.abs(E)).round(12).tolist()
    ([1.570796326795], [-0.0])
    """
    k = W.shape[1]
    a, b = np.triu_indices(k, 1)
    own = np.zeros((a.size, k), dtype=bool)
    own[np.arange(a.size), a] = True
    own[np.arange(a.size), b] = True
    out = np.empty(W.shape[0])
    for lo in range(0, W.shape[0], GRASP_SPAN_CHUNK):
        w = W[lo : lo + GRASP_SPAN_CHUNK]
        C = np.cross(w[:, a], w[:, b])  # (m, pairs, 3): the candidate planes' normals
        norm = np.linalg.norm(C, axis=-1)
        plane = norm > GRASP_SPAN_PARALLEL
        C /= np.where(plane, norm, 1.0)[..., None]
        D = np.einsum("mpi,mki->mpk", C, w)  # sines of each row's angle to each plane
        low = np.where(own, np.inf, D).min(axis=-1)
        high = np.where(own, -np.inf, D).max(axis=-1)
        h = np.where(plane, np.maximum(low, -high), -np.inf).max(axis=-1)
        with np.errstate(invalid="ignore"):
            out[lo : lo + GRASP_SPAN_CHUNK] = np.where(np.isfinite(h), -np.arcsin(np.clip(h, -1.0, 1.0)), np.nan)  # fmt: skip
    return out


def _plane_span(P: NDArray[np.float64], N: NDArray[np.float64], theta: NDArray[np.float64], center: NDArray[np.float64], rho: NDArray[np.float64]) -> NDArray[np.float64]:  # fmt: skip
    """Margins of hard grasps whose equilibrium forces lie in one plane (M, n, d).

    In 3-D (n = 3) the plane of the contacts; each cone meets it in a sector about the
    normal's projection m, of half-angle beta with cos theta = cos alpha cos beta (eq. 13.7; alpha the
    normal's angle to the plane), or not at all (alpha >= theta: margin ``theta - alpha``).
    In the plane the sector is the cone itself. The sectors' edges give 2 n planar wrenches
    ``(u, (q - c) x u / rho)``, whose positive span decides (:func:`span_margin`).
    """
    M, n, d = P.shape
    if d == 3:
        e1 = unit_chords(P[:, 0], P[:, 1])
        nu = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
        nu /= np.linalg.norm(nu, axis=1, keepdims=True)
        e2 = np.cross(nu, e1)
        sin_a = np.minimum(np.abs(np.einsum("mkj,mj->mk", N, nu)), 1.0)
        alpha = np.arcsin(sin_a)
        meets = theta[:, None] - alpha  # > 0: the cone meets the plane in a sector
        m = np.stack([np.einsum("mkj,mj->mk", N, e1), np.einsum("mkj,mj->mk", N, e2)], axis=-1)
        m /= np.linalg.norm(m, axis=-1, keepdims=True)
        cos_a = np.cos(alpha)
        with np.errstate(invalid="ignore", divide="ignore"):
            beta = np.arccos(np.clip(np.cos(theta)[:, None] / cos_a, -1.0, 1.0))
        q = np.stack([np.einsum("mkj,mj->mk", P - center[:, None], e1), np.einsum("mkj,mj->mk", P - center[:, None], e2)], axis=-1)  # fmt: skip
    else:
        meets = np.full((M, n), np.inf)
        m, beta, q = N, np.broadcast_to(theta[:, None], (M, n)), P - center[:, None]
    edges = []
    for sign in (1.0, -1.0):
        c, s_ = np.cos(sign * beta), np.sin(sign * beta)
        edges.append(np.stack([c * m[..., 0] - s_ * m[..., 1], s_ * m[..., 0] + c * m[..., 1]], axis=-1))  # fmt: skip
    U = np.concatenate(edges, axis=1)  # (M, 2n, 2)
    Q = np.concatenate([q, q], axis=1) / rho[:, None, None]
    W = np.concatenate([U, (Q[..., 0] * U[..., 1] - Q[..., 1] * U[..., 0])[..., None]], axis=-1)
    W /= np.linalg.norm(W, axis=-1, keepdims=True)
    margin = span_margin(W)
    worst = meets.min(axis=1)
    return np.where(worst <= 0, worst, np.minimum(worst, margin))


def closed_form_verdicts(batch: GraspBatch) -> tuple[NDArray[np.int8], NDArray[np.float64], NDArray[np.int16], NDArray[np.bool_]]:  # fmt: skip
    """Verdicts, values (margins in rad, NaN where none), statuses and the applies mask."""
    num = batch.count
    verdict = np.full(num, -1, dtype=np.int8)
    value = np.full(num, np.nan)
    code = np.full(num, _NA, dtype=np.int16)
    applies = np.zeros(num, dtype=bool)
    models = effective_models(batch)
    sizes = batch.sizes
    # frictionless, n <= D: the n normals cannot positively span R^D
    never = (models == "frictionless") & (sizes <= batch.wrench_dim) & (sizes > 2)
    verdict[never], code[never], applies[never] = 0, _RANK, True
    for n in (3, 4) if batch.dim == 2 else (3,):
        idx = np.flatnonzero((sizes == n) & (models == "hard"))
        if idx.size:
            _span_group(batch, idx, verdict, value, code, applies)
    two = np.flatnonzero(sizes == 2)
    if two.size:
        _two_contacts(batch, two, models, verdict, value, code, applies)
    return verdict, value, code, applies


def _span_group(batch: GraspBatch, idx: NDArray[np.intp], verdict: NDArray[np.int8], value: NDArray[np.float64], code: NDArray[np.int16], applies: NDArray[np.bool_]) -> None:  # fmt: skip
    """Hard grasps of one size n (3 or 4 in the plane, 3 in space), in place."""
    rank = full_rank(grasp_matrix(batch, idx, "hard"))
    applies[idx] = True
    low = idx[~rank]  # collinear contacts in 3-D (rank G = 5): never
    verdict[low], code[low] = 0, _RANK
    ok = idx[rank]
    if ok.size == 0:
        return
    P, N = batch.stacked(ok)
    margin = _plane_span(P, N, np.arctan(batch.mu[ok]), batch.center[ok], batch.rho[ok])
    decided = np.isfinite(margin)
    verdict[ok[decided]] = (margin[decided] > 0).astype(np.int8)
    value[ok[decided]] = margin[decided]
    code[ok[decided]] = _SPAN
    applies[ok[~decided]] = False


def _two_contacts(batch: GraspBatch, two: NDArray[np.intp], models: NDArray[np.str_], verdict: NDArray[np.int8], value: NDArray[np.float64], code: NDArray[np.int16], applies: NDArray[np.bool_]) -> None:  # fmt: skip
    """The two-contact closed forms of the module docs, in place."""
    applies[two] = True
    P, N = batch.stacked(two)
    p1, p2, n1, n2 = P[:, 0], P[:, 1], N[:, 0], N[:, 1]
    rank = models[two] == "frictionless"
    if batch.dim == 3:
        rank |= models[two] == "hard"
    verdict[two[rank]] = 0
    code[two[rank]] = _RANK
    rest = two[~rank]
    if rest.size == 0:
        return
    r = ~rank
    theta = np.arctan(batch.mu[rest])
    if batch.dim == 2:
        for th in np.unique(theta):  # the pair closed form takes one theta per call
            sel = theta == th
            g = rest[sel]
            cf = closure.closed_form(p1[r][sel], n1[r][sel], p2[r][sel], n2[r][sel], float(th), batch.center[g], batch.rho[g], epsilon=False)  # fmt: skip
            verdict[g], value[g], code[g] = cf.verdict, cf.margin, _PLANAR
        return
    d = unit_chords(p1[r], p2[r])
    margin = line_margin(d, n1[r], n2[r], theta)
    decided = (margin > 0) | coplanar(d, n1[r], n2[r])
    verdict[rest[decided]] = (margin[decided] > 0).astype(np.int8)
    value[rest[decided]] = margin[decided]
    code[rest[decided]] = _LINE
    applies[rest[~decided]] = False
