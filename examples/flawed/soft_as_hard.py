"""Force closure for soft fingers that forgets their torsional friction.

Meant for soft contacts (|m| <= gamma f_n), but the wrench set has no torsion: two soft
fingers squeezing across an object are rejected (rank 5). Audit with ``--contact soft``;
diagnosed ``soft-as-hard``.
"""

from __future__ import annotations

import numpy as np

from examples.flawed.pyramid_k import positively_spans, primitive_wrenches


def force_closure(points, normals, mu):
    W = primitive_wrenches(np.asarray(points, float), np.asarray(normals, float), mu, edges=32)
    return positively_spans(W)  # the bug: no +-gamma f_n torsion wrenches
