"""A two-finger closure test in the calling convention of graspnetAPI and Dex-Net.

Our own re-implementation of the pattern of their ``PointGraspMetrics3D.force_closure``
(not their code): two contact objects with ``.point`` and an **outward** ``.normal``, the
friction coefficient, and ``use_abs_value`` (default True: the direction of a normal is
ignored, "useful when the mesh is not oriented"). It tests the contact line against each
cone with ``alpha > atan(mu)`` as the failure, so the cone's edge counts as inside. Three
slips at once: ``antipodal-only`` (the line, not the soft fingers' force closure),
``sign-blind`` (``use_abs_value``) and ``closed-cone``.

``dualgrasp score --grasps FILE --graspnet examples/flawed/graspnet_style.py`` loads it as it
would load a graspnetAPI checkout's ``quality.py``.
"""

import numpy as np


class PointGraspMetrics3D:
    """Only the two-contact test."""

    @staticmethod
    def force_closure(c1, c2, friction_coef, use_abs_value=True):
        """1 if the contact line lies inside both (closed) friction cones, else 0."""
        p1, p2 = c1.point, c2.point
        n1, n2 = -c1.normal, -c2.normal  # inward
        if np.array_equal(p1, p2):
            return 0
        for normal, here, there in ((n1, p1, p2), (n2, p2, p1)):
            diff = there - here
            along = normal.dot(diff) / np.linalg.norm(normal)
            if use_abs_value:
                along = abs(along)
            if along < 0:
                return 0
            alpha = np.arccos(min(1.0, along / np.linalg.norm(diff)))
            if alpha > np.arctan(friction_coef):
                return 0
        return 1
