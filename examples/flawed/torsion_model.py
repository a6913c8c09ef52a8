"""Soft-finger force closure with the torsion limit of Dex-Net's grasp matrix (flawed as a model).

Exact friction cones (a second-order cone program, cvxpy), but each contact's torsional
moment is bounded by ``pi r^2 mu f_n`` with r = 0.2: the limit grows with mu, where the
stated contact model bounds it by a fixed ``gamma f_n``. ``dualgrasp score --grasps FILE
--method examples.flawed.torsion_model:force_closure --finger-radius 0.2`` names it
``torsion-model`` (r = 0.2; on a 10 cm grasp, where Dex-Net's r = 0.005 would be nearly no
torsion at all). Points (n, 3), inward unit normals (n, 3), mu.
"""

import math

import cvxpy as cp
import numpy as np

RADIUS = 0.2


def _frame(n):
    helper = np.array([0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def force_closure(points, normals, mu):
    """True when some internal force is strictly inside every cone (margin t > 1e-7)."""
    P = np.asarray(points, dtype=float)
    N = np.asarray(normals, dtype=float)
    if P.shape[1] != 3:
        return None
    c = P.mean(axis=0)
    rho = float(np.max(np.linalg.norm(P - c, axis=1)))
    torsion = math.pi * RADIUS**2 * mu  # the model in question
    cols, fn, ft, tq = [], [], [], []
    k = 0
    for p, n in zip(P, N, strict=True):
        t1, t2 = _frame(n)
        r = (p - c) / rho
        for v, kind in ((n, "n"), (t1, "t"), (t2, "t")):
            cols.append(np.concatenate([v, np.cross(r, v)]))
            (fn if kind == "n" else ft).append(k)
            k += 1
        cols.append(np.concatenate([np.zeros(3), n / rho]))
        tq.append(k)
        k += 1
    G = np.array(cols).T
    f = cp.Variable(k)
    t = cp.Variable()
    cons = [G @ f == 0, cp.sum(f[fn]) == 1]
    for i, j in enumerate(fn):
        cons.append(cp.norm(f[ft[2 * i : 2 * i + 2]]) <= mu * f[j] - t)
        cons.append(cp.abs(f[tq[i]]) <= torsion * f[j] - t)
    prob = cp.Problem(cp.Maximize(t), cons)
    prob.solve(solver=cp.CLARABEL)
    if prob.status not in ("optimal", "optimal_inaccurate") or t.value is None:
        return False if prob.status == "infeasible" else None
    return bool(t.value > 1e-7)
