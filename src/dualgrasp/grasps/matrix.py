"""Contact frames, wrench bases, the grasp matrix G and its rank (docs/method.md#n-contact).

A unit force u at contact p has the wrench ``(u, (p - c) x u / rho)`` (eq. 13.1), with c the
grasp's centroid and rho its torque scale; in the plane the cross product is the scalar
``(p - c)_x u_y - (p - c)_y u_x``. A soft contact's torsion m about the normal n adds the
wrench ``(0, m n / rho)``; its variable is the scaled moment ``m~ = m / rho`` so that the
column is ``(0, n)`` and every column of G is of order 1 (eq. 13.2).

The contact model of each grasp is *effective*: a grasp with mu = 0 is frictionless whatever
the batch says (its cone is the normal ray), and a soft grasp with gamma = 0 is hard.

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[0, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.5)
>>> G = grasp_matrix(b, np.array([0]), "hard")
>>> G.shape, relative_sigma_min(G).round(12).tolist()
((1, 6, 6), [0.0])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import GRASP_RANK_RTOL

from .model import GraspBatch

__all__ = [
    "COLUMNS",
    "tangent_frames",
    "wrenches",
    "grasp_matrix",
    "relative_sigma_min",
    "full_rank",
    "effective_models",
    "model_groups",
]

FloatArray = NDArray[np.float64]


def columns(model: str, dim: int) -> int:
    """Columns of G per contact: f_n (frictionless); f_n and the d - 1 tangential
    components (hard); and the scaled torsion m~ (soft)."""
    return {"frictionless": 1, "hard": dim, "soft": dim + 1}[model]


COLUMNS = columns


def tangent_frames(normals: FloatArray) -> FloatArray:
    """Tangent bases (..., d - 1, d) of unit normals (..., d), right-handed with n.

    2-D: t = (-n_y, n_x). 3-D: t1 = normalise(a x n) with a the coordinate axis least
    aligned with n (so |a x n| >= sqrt(2/3)), t2 = n x t1. The pyramid edges of
    `dualgrasp.grasps.cones` are laid out in this frame, so the LP and the hull agree.

    Examples
    --------
    >>> (tangent_frames(np.array([[0.0, 0.0, 1.0]])) + 0.0).round(6).tolist()
    [[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]]
    """
    n = np.asarray(normals, dtype=float)
    if n.shape[-1] == 2:
        return np.stack([-n[..., 1], n[..., 0]], axis=-1)[..., None, :]
    axis = np.argmin(np.abs(n), axis=-1)
    a = np.zeros_like(n)
    np.put_along_axis(a, axis[..., None], 1.0, axis=-1)
    t1 = np.cross(a, n)
    t1 /= np.linalg.norm(t1, axis=-1, keepdims=True)
    t2 = np.cross(n, t1)
    return np.stack([t1, t2], axis=-2)


def wrenches(points: FloatArray, forces: FloatArray, center: FloatArray, rho: FloatArray) -> FloatArray:  # fmt: skip
    """Wrenches (M, ..., D) of forces (M, ..., d) at points (M, ..., d) (eq. 13.1).

    ``center`` is (M, d), ``rho`` (M,); the ``...`` axes of points and forces broadcast.
    """
    extra = points.ndim - 2
    c = center.reshape(center.shape[0], *([1] * extra), center.shape[1])
    r = rho.reshape(rho.shape[0], *([1] * (extra + 1)))
    arm = (points - c) / r
    if points.shape[-1] == 2:
        arm, f = np.broadcast_arrays(arm, forces)
        torque = (arm[..., 0] * f[..., 1] - arm[..., 1] * f[..., 0])[..., None]
        return np.concatenate([f, torque], axis=-1)
    arm, f = np.broadcast_arrays(arm, forces)
    return np.concatenate([f, np.cross(arm, f)], axis=-1)


def grasp_matrix(batch: GraspBatch, index: NDArray[np.intp], model: str) -> FloatArray:
    """G (M, D, n * c) of grasps ``index`` (all with n contacts) under ``model`` (eq. 13.2).

    Column order per contact: the normal, then the tangents of `tangent_frames`, then
    (soft) the scaled torsion; contacts in input order.
    """
    P, N = batch.stacked(index)
    M, n, d = P.shape
    center, rho = batch.center[index], batch.rho[index]
    dirs = [N]
    if model != "frictionless":
        T = tangent_frames(N)  # (M, n, d-1, d)
        dirs += [T[:, :, j, :] for j in range(d - 1)]
    cols = [wrenches(P, u, center, rho) for u in dirs]  # each (M, n, D)
    if model == "soft":
        cols.append(np.concatenate([np.zeros_like(N), N], axis=-1))  # (0, n): m~ = m / rho
    G = np.stack(cols, axis=-1)  # (M, n, D, c)
    return G.transpose(0, 2, 1, 3).reshape(M, G.shape[2], n * len(cols))


def relative_sigma_min(G: FloatArray) -> FloatArray:
    """sigma_min / sigma_max of each G (M, D, k); 0 when k < D."""
    if G.shape[0] == 0:
        return np.zeros(0)
    s = np.linalg.svd(G, compute_uv=False)
    if G.shape[2] < G.shape[1]:
        return np.zeros(G.shape[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(s[:, 0] > 0, s[:, -1] / s[:, 0], 0.0)


def full_rank(G: FloatArray) -> NDArray[np.bool_]:
    """rank G = D by SVD: sigma_min > GRASP_RANK_RTOL * sigma_max (config)."""
    return relative_sigma_min(G) > GRASP_RANK_RTOL


def effective_models(batch: GraspBatch) -> NDArray[np.str_]:
    """Per grasp the model its cone really is: mu = 0 is frictionless, soft with gamma = 0 hard."""
    out = np.full(batch.count, batch.contact, dtype="<U12")
    if batch.contact == "soft":
        out[batch.gamma <= 0] = "hard"
    if batch.contact != "frictionless":
        out[batch.mu <= 0] = "frictionless"
    return out


def model_groups(batch: GraspBatch) -> dict[tuple[int, str], NDArray[np.intp]]:
    """(n, effective model) -> grasps: one program structure (and solver) per group."""
    models = effective_models(batch)
    sizes = batch.sizes
    out: dict[tuple[int, str], NDArray[np.intp]] = {}
    for n in np.unique(sizes):
        for model in ("frictionless", "hard", "soft"):
            idx = np.flatnonzero((sizes == n) & (models == model))
            if idx.size:
                out[(int(n), model)] = idx
    return out


def sigma_of_batch(batch: GraspBatch) -> FloatArray:
    """relative_sigma_min of every grasp's G under its effective model."""
    out = np.zeros(batch.count)
    for (_, model), idx in model_groups(batch).items():
        out[idx] = relative_sigma_min(grasp_matrix(batch, idx, model))
    return out
