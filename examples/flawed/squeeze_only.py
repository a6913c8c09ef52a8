"""A vectorised two-finger test that only knows squeezing grasps (flawed).

Fingers pushing towards each other along the line of the pair, each force strictly inside its
friction cone. Fingers pushing *apart* (a spread grasp, e.g. inside a notch) are force closure
too, and this test misses them.
"""

import numpy as np


def force_closure(p1, n1, p2, n2, mu):
    """Arrays of shape (M, 2) in, M bools out."""
    p1, n1, p2, n2 = (np.asarray(a, dtype=float) for a in (p1, n1, p2, n2))
    d = p2 - p1

    def inside(n, f):
        # f strictly inside the cone about n: |f x n| < mu (f . n)
        return np.abs(f[:, 0] * n[:, 1] - f[:, 1] * n[:, 0]) < mu * np.sum(f * n, axis=1)

    return inside(n1, d) & inside(n2, -d)  # the bug: no "or the other way round"
