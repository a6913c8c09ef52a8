"""A vectorised Ferrari-Canny epsilon with a containment tolerance (flawed).

The four cone-edge wrenches of the two contacts span a tetrahedron; epsilon is the distance
from the origin to its nearest face when the origin is inside, 0 otherwise. Torques are taken
about the pair's midpoint and divided by half the pair distance. The bug: the origin counts as
inside when it is within 1e-3 of every face plane, so near misses get a small positive
epsilon although they are not force closure. Declare it a metric: ``,metric``.
"""

import numpy as np

TOL = 1e-3


def epsilon(p1, n1, p2, n2, mu):
    """Arrays of shape (M, 2) in, M floats out."""
    p1, n1, p2, n2 = (np.asarray(a, dtype=float) for a in (p1, n1, p2, n2))
    center = 0.5 * (p1 + p2)
    rho = 0.5 * np.linalg.norm(p2 - p1, axis=1)
    rho = np.where(rho > 0, rho, 1.0)
    c, s = 1.0 / np.sqrt(1.0 + mu * mu), mu / np.sqrt(1.0 + mu * mu)
    wrenches = []
    for p, n in ((p1, n1), (p2, n2)):
        t = np.stack([-n[:, 1], n[:, 0]], axis=1)
        for sign in (1.0, -1.0):
            f = c * n + sign * s * t
            arm = p - center
            torque = (arm[:, 0] * f[:, 1] - arm[:, 1] * f[:, 0]) / rho
            wrenches.append(np.column_stack([f, torque]))
    w = np.stack(wrenches, axis=1)  # (M, 4, 3)
    dist = []
    for j, (a, b, d) in enumerate(((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))):
        A, B, C, V = w[:, a], w[:, b], w[:, d], w[:, j]
        normal = np.cross(B - A, C - A)
        length = np.linalg.norm(normal, axis=1)
        side = np.sign(np.sum(normal * (V - A), axis=1))
        with np.errstate(divide="ignore", invalid="ignore"):
            dist.append(side * -np.sum(normal * A, axis=1) / length)
    dist = np.stack(dist, axis=1)  # signed distances of the origin to the face planes
    inside = np.all(dist > -TOL, axis=1)  # the bug: should be dist > 0
    with np.errstate(invalid="ignore"):
        eps = np.where(inside, np.min(np.abs(dist), axis=1), 0.0)
    return np.nan_to_num(eps, nan=0.0)
