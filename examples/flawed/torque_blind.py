"""n-contact "force closure" that balances forces only: the torques are never checked.

A common slip when code written for point masses is reused for grasps: any set of
contacts whose friction cones positively span the force space passes, even two fingers
on the same side of a long object. ``--method examples.flawed.torque_blind:force_closure``
is diagnosed ``torque-blind``.
"""

from __future__ import annotations

import numpy as np

from examples.flawed.pyramid_k import positively_spans, primitive_wrenches


def force_closure(points, normals, mu):
    d = np.asarray(points).shape[1]
    W = primitive_wrenches(np.asarray(points, float), np.asarray(normals, float), mu, edges=32)
    return positively_spans(W[:, :d])  # the bug: the torque columns are dropped
