"""Grasp matrix, cone-edge wrenches and per-pair frames for two-finger grasps (docs/method.md#conventions, #oracles).

Vectorised over M contact pairs: positions ``p1, p2`` and **inward** unit normals ``n1, n2``
of shape (M, 2), a torque reference ``center`` of shape (2,) or (M, 2) and a length scale
``rho`` (scalar or (M,)). The torque of a force ``f`` applied at ``p`` is
``(p - c) × f / rho`` (docs/method.md#oracles), so the torque row is dimensionless like the force rows.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..geometry.pairs import pair_frames  # the torque frame of bare pairs (re-exported)
from .common import as_center, as_pairs, as_rho

__all__ = [
    "edge_wrenches",
    "grasp_matrix",
    "grasp_rank",
    "pair_frames",
    "tangent",
]

FloatArray = NDArray[np.float64]


def tangent(n: ArrayLike) -> FloatArray:
    """The contact tangent t = rot90(n) = (-n_y, n_x) (docs/method.md#conventions).

    Examples
    --------
    >>> tangent(np.array([[1.0, 0.0]]))
    array([[-0.,  1.]])
    """
    n = np.asarray(n, dtype=np.float64)
    return np.stack([-n[..., 1], n[..., 0]], axis=-1)


def grasp_matrix(
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    center: ArrayLike,
    rho: ArrayLike,
) -> FloatArray:
    """Grasp matrices G of shape (M, 3, 4) in the contacts' (n, t) frames (docs/method.md#oracles).

    Columns: contact 1 normal, contact 1 tangent, contact 2 normal, contact 2 tangent; rows:
    force x, force y, torque ``(p - c) × e / rho``. ``rho = 0`` (coincident contacts given
    their pair frame) gives a zero torque row rather than a division by zero.

    Examples
    --------
    >>> G = grasp_matrix([[0, 0]], [[1, 0]], [[2, 0]], [[-1, 0]], [1, 0], 1.0)
    >>> G[0] + 0.0  # + 0.0 turns -0. into 0.
    array([[ 1.,  0., -1.,  0.],
           [ 0.,  1.,  0., -1.],
           [ 0., -1.,  0., -1.]])
    """
    p1a, n1a, p2a, n2a = as_pairs(p1, n1, p2, n2)
    m = p1a.shape[0]
    c = as_center(center, m)
    r = as_rho(rho, m)
    inv_rho = np.divide(1.0, r, out=np.zeros_like(r), where=r > 0)
    G = np.empty((m, 3, 4))
    for k, (p, n) in enumerate(((p1a, n1a), (p2a, n2a))):
        t = tangent(n)
        arm = p - c
        for j, e in enumerate((n, t)):
            col = 2 * k + j
            G[:, 0, col] = e[:, 0]
            G[:, 1, col] = e[:, 1]
            # docs/method.md#oracles: torque (p - c) × f / rho
            G[:, 2, col] = (arm[:, 0] * e[:, 1] - arm[:, 1] * e[:, 0]) * inv_rho
    return G


def edge_wrenches(G: FloatArray, theta: float) -> FloatArray:
    """The four unit cone-edge wrenches W (M, 3, 4) from grasp matrices G (docs/method.md#oracles).

    Column order: contact 1 edge ``n cos θ + t sin θ``, contact 1 edge ``n cos θ - t sin θ``,
    then the same for contact 2.

    Examples
    --------
    >>> G = grasp_matrix([[0, 0]], [[1, 0]], [[2, 0]], [[-1, 0]], [1, 0], 1.0)
    >>> np.round(edge_wrenches(G, np.pi / 4)[0, :2], 4)
    array([[ 0.7071,  0.7071, -0.7071, -0.7071],
           [ 0.7071, -0.7071, -0.7071,  0.7071]])
    """
    c, s = np.cos(theta), np.sin(theta)
    W = np.empty_like(G)
    for k in range(2):
        gn, gt = G[:, :, 2 * k], G[:, :, 2 * k + 1]
        W[:, :, 2 * k] = c * gn + s * gt
        W[:, :, 2 * k + 1] = c * gn - s * gt
    return W


def grasp_rank(G: FloatArray, rtol: float = 1e-9) -> NDArray:
    """Numerical rank of each 3×4 matrix in a stack (M, 3, 4), as int array (M,).

    Singular values below ``rtol`` times the largest count as zero.

    Examples
    --------
    >>> G = grasp_matrix([[0, 0], [1, 1]], [[1, 0], [1, 0]], [[2, 0], [1, 1]], [[-1, 0], [-1, 0]],
    ...                  [1, 0], 1.0)
    >>> grasp_rank(G).tolist()
    [3, 2]
    """
    G = np.asarray(G, dtype=np.float64)
    if G.shape[0] == 0:
        return np.zeros(0, dtype=int)
    sv = np.linalg.svd(G, compute_uv=False)
    return (sv > rtol * sv[:, :1]).sum(axis=1)
