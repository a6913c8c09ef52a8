"""Two-finger closure tests by the contact line ("antipodality"), as benchmark scorers write them.

Each takes two contacts' points (2, d), **inward** unit normals (2, d) and the friction
coefficient mu, and says whether the line between the contacts lies inside both friction
cones. That is exact for two planar contacts, but not for two soft 3-D fingers, whose
torsion can hold a grasp whose line leaves a cone (docs/method.md, the non-coplanar case):
``dualgrasp score --grasps FILE --method examples.flawed.antipodal:line_test`` names the
difference ``antipodal-only``. The other two add one slip each:

- ``line_test``: squeeze or spread, strict cones (only ``antipodal-only``);
- ``line_test_abs``: ``|n . d|``, direction forgotten (``sign-blind``: a finger that would pull
  counts);
- ``line_test_closed``: ``|n x d| <= mu (n . d)``, the cone's edge counted as inside
  (``closed-cone``).

They compare ``|n x d|`` with ``mu (n . d)`` (no arccos, no arctan), so on the designed
probes of the audit, whose edges are exact in floating point, only their slip shows: a test
written with ``arccos`` and ``arctan`` is decided on an edge by rounding, and is named
``closed-cone`` where the rounding lets it accept.

They do not import dualgrasp: they stand for anyone's code.
"""

import numpy as np


def _tan_parts(normal, towards):
    """(|n x d|, n . d) of a normal and a direction: tan(angle) = first / second, exact in
    floating point for axis-aligned normals and integer chords (no arccos, no arctan)."""
    n = np.asarray(normal, dtype=float)
    d = np.asarray(towards, dtype=float)
    across = (
        abs(n[0] * d[1] - n[1] * d[0]) if n.size == 2 else float(np.linalg.norm(np.cross(n, d)))
    )
    return across, float(np.dot(n, d))


def _inside(normal, towards, mu, closed=False):
    across, along = _tan_parts(normal, towards)
    if closed:
        return along > 0 and across <= mu * along
    return along > 0 and across < mu * along


def line_test(points, normals, mu):
    """Correct line test: the line inside both cones, fingers squeezing or spreading."""
    if len(points) != 2:
        return None
    p, n = np.asarray(points, dtype=float), np.asarray(normals, dtype=float)
    d = p[1] - p[0]
    return any(_inside(n[0], s * d, mu) and _inside(n[1], -s * d, mu) for s in (1.0, -1.0))


def line_test_abs(points, normals, mu):
    """The line test with |n . d|: which way a finger pushes is forgotten (the bug)."""
    if len(points) != 2:
        return None
    p, n = np.asarray(points, dtype=float), np.asarray(normals, dtype=float)
    d = p[1] - p[0]
    for normal in n:
        across, along = _tan_parts(normal, d)
        if not across < mu * abs(along):
            return False
    return True


def line_test_closed(points, normals, mu):
    """The line test with the cone's edge counted as inside (<= where < belongs: the bug)."""
    if len(points) != 2:
        return None
    p, n = np.asarray(points, dtype=float), np.asarray(normals, dtype=float)
    d = p[1] - p[0]
    return any(
        _inside(n[0], s * d, mu, True) and _inside(n[1], -s * d, mu, True) for s in (1.0, -1.0)
    )
