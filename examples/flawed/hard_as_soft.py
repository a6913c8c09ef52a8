"""Force closure for hard fingers that lets every contact transmit a torsional moment.

Written for hard (point) contacts, but the wrench set adds the soft-finger torsion
|m| <= 0.1 rho f_n at each contact: two hard fingers then "hold" an object that turns
freely about the line between them. Audit with ``--contact hard``; diagnosed
``hard-as-soft``.
"""

from __future__ import annotations

import numpy as np

from examples.flawed.pyramid_k import positively_spans, primitive_wrenches


def force_closure(points, normals, mu):
    W = primitive_wrenches(np.asarray(points, float), np.asarray(normals, float), mu, edges=32, torsion=0.1)  # fmt: skip
    return positively_spans(W)
