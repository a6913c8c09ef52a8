"""A two-finger test that takes atan(mu) for the cone's full opening angle (flawed).

The friction cone's *half*-angle is ``atan(mu)``; this code halves it again, as code written
for a cone given by its aperture does: its cone is half as wide and it misses every grasp
whose forces lie between ``atan(mu) / 2`` and ``atan(mu)`` from a normal.

``force_closure(p1, n1, p2, n2, mu)`` per pair; ``grasp_force_closure(points, normals, mu)``
for n contacts. Diagnosed ``half-angle-as-full``.
"""

import math

import numpy as np

from examples.flawed.pyramid_k import positively_spans, primitive_wrenches


def force_closure(p1, n1, p2, n2, mu):
    """True if some finger orientation pushes along the pair's line inside both cones."""
    d = np.asarray(p2, dtype=float) - np.asarray(p1, dtype=float)
    length = math.hypot(d[0], d[1])
    if length == 0.0:
        return False
    u = d / length
    c = math.cos(math.atan(mu) / 2)  # the bug: the half-angle is atan(mu), not half of it

    def ok(n, f):
        return f[0] * n[0] + f[1] * n[1] > c

    return (ok(n1, u) and ok(n2, -u)) or (ok(n1, -u) and ok(n2, u))


def grasp_force_closure(points, normals, mu):
    """n contacts: cones of half-angle atan(mu) / 2."""
    W = primitive_wrenches(np.asarray(points, float), np.asarray(normals, float), math.tan(math.atan(mu) / 2), edges=32)  # fmt: skip
    return positively_spans(W)
