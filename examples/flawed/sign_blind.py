"""A two-finger test that checks the line between the fingers, not the forces (flawed).

The line through the two contacts must lie inside both friction cones, seen as double cones
of lines: ``|d . n| > cos(theta) |d|``. Squeezing or spreading fingers along that line are in
force closure, but so would be a pair where one finger has to *pull*: on a non-convex shape
this test accepts such "mixed" pairs.
"""

import math


def force_closure(p1, n1, p2, n2, mu):
    """True if the line p1-p2 lies strictly inside both friction (double) cones."""
    dx, dy = p2[0] - p1[0], p2[1] - p1[1]
    ok = True
    for n in (n1, n2):
        along = dx * n[0] + dy * n[1]
        across = dx * n[1] - dy * n[0]
        ok = ok and abs(across) < mu * abs(along)  # the bug: abs() forgets the direction
    return ok and math.hypot(dx, dy) > 0
