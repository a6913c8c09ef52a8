"""Force closure with mu used as the cone's half-angle: the missing ``atan`` (flawed).

Written the way Dex-Net-style antipodal tests are: the angle between each contact's normal
and the line of the pair must be below the friction cone's half-angle, which is
``atan(mu)``; this code compares it with ``mu`` itself. Its cone is wider by
``mu - atan(mu)``, a widening that grows with mu (0.036 rad at mu = 0.5, 0.21 at mu = 1), so
no single tolerance describes it. Both orientations, strict comparisons.

``force_closure(p1, n1, p2, n2, mu)`` is the two-contact test; ``grasp_force_closure(points,
normals, mu)`` makes the same slip for n contacts (each cone's edges at mu radians from its
normal; audit it with ``check --grasps``). Diagnosed ``missing-atan``.
"""

import math

import numpy as np

from examples.flawed.pyramid_k import positively_spans, primitive_wrenches


def _angle(n, f):
    return math.acos(max(-1.0, min(1.0, float(f[0] * n[0] + f[1] * n[1]))))


def force_closure(p1, n1, p2, n2, mu):
    """True if some finger orientation pushes along the pair's line inside both cones."""
    d = np.asarray(p2, dtype=float) - np.asarray(p1, dtype=float)
    length = math.hypot(d[0], d[1])
    if length == 0.0:
        return False
    u = d / length
    half = mu  # the bug: the cone's half-angle is math.atan(mu)
    squeeze = _angle(n1, u) < half and _angle(n2, -u) < half
    spread = _angle(n1, -u) < half and _angle(n2, u) < half
    return squeeze or spread


def grasp_force_closure(points, normals, mu):
    """n contacts: the wrenches of cones whose edges lie mu radians from the normal."""
    half = mu  # the bug again: math.atan(mu)
    W = primitive_wrenches(np.asarray(points, float), np.asarray(normals, float), math.tan(half), edges=32)  # fmt: skip
    return positively_spans(W)
