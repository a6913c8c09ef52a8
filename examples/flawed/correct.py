"""A correct two-finger force-closure test (Nguyen): both orientations, open cones.

Two frictional contacts are in force closure exactly when the internal force along the line
of the pair can push (squeeze or spread) strictly inside both friction cones.

``grasp_force_closure(points, normals, mu)`` is a correct n-contact test in the plane: in 2-D
a friction cone is exactly its two edges, so the grasp is in force closure exactly when the
edge wrenches positively span the wrench space (an LP). In 3-D it has no exact cone and
answers None (undecided).
"""

import numpy as np


def _inside(n, f, mu):
    along = f[0] * n[0] + f[1] * n[1]
    across = f[0] * n[1] - f[1] * n[0]
    return abs(across) < mu * along


def force_closure(p1, n1, p2, n2, mu):
    """True if the pair is in force closure (inward normals, friction coefficient mu)."""
    d = np.asarray(p2, dtype=float) - np.asarray(p1, dtype=float)
    if not np.any(d):
        return False
    return bool(
        (_inside(n1, d, mu) and _inside(n2, -d, mu)) or (_inside(n1, -d, mu) and _inside(n2, d, mu))
    )


def grasp_force_closure(points, normals, mu):
    """n contacts in 2-D: the edge wrenches positively span (None in 3-D)."""
    from examples.flawed.pyramid_k import positively_spans, primitive_wrenches

    points, normals = np.asarray(points, dtype=float), np.asarray(normals, dtype=float)
    if points.shape[1] != 2:
        return None
    return positively_spans(primitive_wrenches(points, normals, mu))
