"""Dex-Net-style grasp metrics on the wrench hull (our re-implementation, not Dex-Net's code).

Three patterns of hull-based closure tests, kept on purpose:

- ``force_closure_qp``: closure when the origin is *within* ``wrench_norm_thresh`` of the
  hull of the primitive wrenches (the closed hull plus a tolerance), which also accepts flat
  (rank-deficient) hulls that hold the origin;
- soft fingers: two torsion columns +-c n per contact with no normal force behind them, whose
  midpoint is the origin;
- ``ferrari_canny_L1``: the hull's facet distance, positive whenever the QP test passes,
  including just outside the hull.
"""

import numpy as np
from scipy.optimize import nnls
from scipy.spatial import ConvexHull, QhullError

from .grasp import PointGrasp  # the user's classes: placeholders when loaded by dualgrasp
from .graspable_object import GraspableObject3D
from .grasp_quality_config import GraspQualityConfig


class PointGraspMetrics3D:
    @staticmethod
    def force_closure(c1, c2, friction_coef, use_abs_value=True):
        return 0  # the two-contact test is not re-implemented here (examples/flawed/graspnet_style.py)

    @staticmethod
    def grasp_quality(grasp, obj, params, vis=False):
        if not isinstance(grasp, PointGrasp) or not isinstance(params, GraspQualityConfig):
            raise ValueError("expected a PointGrasp and a GraspQualityConfig")
        found, contacts = grasp.close_fingers(obj)
        if not found:
            return 0
        forces, torques, normals = [], [], []
        for c in contacts:
            ok, cone, outward = c.friction_cone(params.num_cone_faces, params.friction_coef)
            if not ok:
                return 0
            _, tq = c.torques(cone)
            m = c.normal_force_magnitude()
            forces.append(m * cone)
            torques.append(m * tq)
            normals.append(-m * outward)
        forces, torques, normals = np.hstack(forces), np.hstack(torques), np.array(normals).T
        method = getattr(PointGraspMetrics3D, params.quality_method)
        return method(forces, torques, normals, soft_fingers=params.soft_fingers, params=params)

    @staticmethod
    def grasp_matrix(forces, torques, normals, soft_fingers=False, finger_radius=0.005, params=None):
        s = params.torque_scaling
        G = np.vstack([forces, s * torques])
        if soft_fingers:
            twist = np.pi * finger_radius**2 * params.friction_coef * s * normals
            zeros = np.zeros_like(twist)
            G = np.hstack([G, np.vstack([zeros, twist]), np.vstack([zeros, -twist])])
        return G

    @staticmethod
    def min_norm(G):
        """Distance of the origin to the convex hull of G's columns (NNLS, sum-to-one penalised)."""
        w = 1e3
        A = np.vstack([G, w * np.ones((1, G.shape[1]))])
        b = np.concatenate([np.zeros(G.shape[0]), [w]])
        lam, _ = nnls(A, b, maxiter=50 * G.shape[1])
        return float(np.linalg.norm(G @ lam))

    @staticmethod
    def force_closure_qp(forces, torques, normals, soft_fingers=False, params=None):
        G = PointGraspMetrics3D.grasp_matrix(forces, torques, normals, soft_fingers, params=params)
        return int(PointGraspMetrics3D.min_norm(G) < params.wrench_norm_thresh)

    @staticmethod
    def ferrari_canny_L1(forces, torques, normals, soft_fingers=False, params=None):
        G = PointGraspMetrics3D.grasp_matrix(forces, torques, normals, soft_fingers, params=params)
        if PointGraspMetrics3D.min_norm(G) > params.wrench_norm_thresh:
            return 0.0
        try:
            hull = ConvexHull(G.T, qhull_options="QJ")  # joggled: a squashed hull still builds
        except (QhullError, ValueError):
            return 0.0
        return float(np.min(np.abs(hull.equations[:, -1])))  # positive even just outside
