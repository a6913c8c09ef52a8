"""A two-finger force-closure test with closed friction cones (flawed).

Both orientations are tested, but the comparison includes the cone's edge: a pair whose
internal force lies exactly on an edge (|f_t| = mu f_n) is accepted, though force closure needs
the force strictly inside both cones.
"""


def _inside(n, f, mu):
    along = f[0] * n[0] + f[1] * n[1]
    across = f[0] * n[1] - f[1] * n[0]
    return abs(across) <= mu * along  # the bug: <= instead of <


def force_closure(p1, n1, p2, n2, mu):
    """True if some finger orientation puts both forces in the (closed) cones."""
    d = (p2[0] - p1[0], p2[1] - p1[1])
    back = (-d[0], -d[1])
    if d == (0.0, 0.0):
        return False
    squeeze = _inside(n1, d, mu) and _inside(n2, back, mu)
    spread = _inside(n1, back, mu) and _inside(n2, d, mu)
    return squeeze or spread
