"""A vectorised two-finger test with the cone written as a quadratic, mu not squared (flawed).

``|f_t| < mu f_n`` squared is ``f_t^2 < mu^2 f_n^2``; this code writes ``mu f_n^2``, a
friction cone of half-angle ``atan(sqrt(mu))``: too wide below mu = 1, right at mu = 1 and
too narrow above. Quadratic forms like this come with SOCP and QP grasp code.

``force_closure`` takes (M, 2) arrays and returns M bools; ``grasp_force_closure(points,
normals, mu)`` is the n-contact version (the same cone, exact in 2-D, 32 edges in 3-D).
Diagnosed ``mu-not-squared``.
"""

import math

import numpy as np

from examples.flawed.pyramid_k import positively_spans, primitive_wrenches


def force_closure(p1, n1, p2, n2, mu):
    """Arrays of shape (M, 2) in, M bools out."""
    p1, n1, p2, n2 = (np.asarray(a, dtype=float) for a in (p1, n1, p2, n2))
    d = p2 - p1

    def inside(n, f):
        along = np.sum(f * n, axis=1)
        across = f[:, 0] * n[:, 1] - f[:, 1] * n[:, 0]
        return (along > 0) & (across**2 < mu * along**2)  # the bug: mu**2

    return (inside(n1, d) & inside(n2, -d)) | (inside(n1, -d) & inside(n2, d))


def grasp_force_closure(points, normals, mu):
    """n contacts: cones of friction coefficient sqrt(mu), the quadratic's."""
    W = primitive_wrenches(np.asarray(points, float), np.asarray(normals, float), math.sqrt(mu), edges=32)  # fmt: skip
    return positively_spans(W)
