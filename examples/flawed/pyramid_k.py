"""n-contact force closure with each friction cone replaced by a 4-sided pyramid.

The usual grasp-planner shortcut, with k = 4 instead of the k = 8 its documentation claims:
the inscribed 4-pyramid loses grasps the exact cone holds. ``dualgrasp check --grasps FILE
--angle 20 --method examples.flawed.pyramid_k:force_closure`` diagnoses ``pyramid-k`` with
k = 4. Contacts: points (n, d), inward unit normals (n, d), friction coefficient mu.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

EDGES = 4  # the bug: the docstring of the planner says 8


def _frame(n):
    # its own tangent frame (not dualgrasp's): helper axis z unless n is nearly along it
    helper = np.array([0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def primitive_wrenches(points, normals, mu, edges=EDGES, torsion=0.0):
    c = points.mean(axis=0)
    rho = np.max(np.linalg.norm(points - c, axis=1))
    out = []
    for p, n in zip(points, normals):
        if len(p) == 2:
            t = np.array([-n[1], n[0]])
            dirs = [n + mu * t, n - mu * t]
            for u in dirs:
                u = u / np.linalg.norm(u)
                r = (p - c) / rho
                out.append([u[0], u[1], r[0] * u[1] - r[1] * u[0]])
            continue
        t1, t2 = _frame(n)
        for j in range(edges):
            a = 2 * np.pi * j / edges
            u = n + mu * (np.cos(a) * t1 + np.sin(a) * t2)
            u = u / np.linalg.norm(u)
            w = np.concatenate([u, np.cross((p - c) / rho, u)])
            if torsion:
                fn = float(u @ n)
                for s in (1.0, -1.0):
                    out.append(w + np.concatenate([np.zeros(3), s * torsion * fn * n]))
            else:
                out.append(w)
    return np.array(out)


def positively_spans(W):
    """Origin strictly inside conv(W): rank D and max t s.t. W^T l = 0, sum l = 1, l >= t > 0."""
    m, D = W.shape
    if m <= D or np.linalg.matrix_rank(W, tol=1e-9) < D:
        return False
    A_eq = np.vstack([np.c_[W.T, np.zeros(D)], np.r_[np.ones(m), 0.0]])
    b_eq = np.r_[np.zeros(D), 1.0]
    A_ub = np.c_[-np.eye(m), np.ones(m)]  # t - l_i <= 0
    res = linprog(
        np.r_[np.zeros(m), -1.0],
        A_ub=A_ub,
        b_ub=np.zeros(m),
        A_eq=A_eq,
        b_eq=b_eq,
        bounds=[(None, None)] * (m + 1),
        method="highs",
    )
    return bool(res.status == 0 and -res.fun > 1e-9)


def force_closure(points, normals, mu):
    return positively_spans(
        primitive_wrenches(np.asarray(points, float), np.asarray(normals, float), mu)
    )
