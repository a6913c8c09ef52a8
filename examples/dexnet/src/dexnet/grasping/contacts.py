"""Contacts as Dex-Net's metrics see them (our re-implementation, not Dex-Net's code)."""

import numpy as np


class Contact3D:
    """A contact point with its outward normal and, optionally, the jaw's approach."""

    def __init__(self, graspable, contact_point, in_direction=None):
        self.graspable_ = graspable
        self.point_ = contact_point
        self.in_direction_ = in_direction
        self.normal_ = graspable.normal_at(contact_point)
        self.friction_cone_ = None
        self.surface_info_ = None

    def tangents(self):
        """Inward normal and a tangent frame whose first axis is nearest the object's x axis."""
        n = -self.normal_ / np.linalg.norm(self.normal_)
        u, _, _ = np.linalg.svd(n.reshape(3, 1))
        x, y = u[:, 1], u[:, 2]
        if np.cross(x, y).dot(n) < 0:
            y = -y
        angles = 2 * np.pi * np.arange(1000) / 1000.0
        dots = np.cos(angles) * x[0] + np.sin(angles) * y[0]
        a = angles[int(np.argmax(dots))] if dots.max() > 0 else 0.0
        t1 = np.cos(a) * x + np.sin(a) * y
        return n, t1, np.cross(n, t1)

    def normal_force_magnitude(self):
        if self.in_direction_ is None:
            return 1.0
        d = self.in_direction_ / np.linalg.norm(self.in_direction_)
        return max(float(np.dot(d, -self.normal_)), 0.0)

    def friction_cone(self, num_cone_faces=8, friction_coef=0.5):
        """(ok, 3 x k cone edges n + mu t, outward normal); not ok when the jaw would slip."""
        n, t1, t2 = self.tangents()
        if self.in_direction_ is not None:
            d = self.in_direction_ / np.linalg.norm(self.in_direction_)
            if friction_coef * self.normal_force_magnitude() < np.hypot(d.dot(t1), d.dot(t2)):
                return False, None, self.normal_
        phi = 2 * np.pi * np.arange(num_cone_faces) / num_cone_faces
        edges = n[:, None] + friction_coef * (np.outer(t1, np.cos(phi)) + np.outer(t2, np.sin(phi)))
        return True, edges, self.normal_

    def torques(self, forces):
        arm = self.graspable_.moment_arm(self.point_)
        return True, np.cross(arm[None, :], forces.T).T
