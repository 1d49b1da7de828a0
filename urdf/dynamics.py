"""A body's rigid-body dynamics (thesis 4.2: the equations of motion), for any mount.

``M(q) qdd + h(q, qd) = S u + J' lambda``: PyBullet computes the mass matrix ``M`` and the
bias forces ``h`` (gravity, Coriolis and centrifugal terms) on the body's own URDF, loaded in
a private DIRECT client (it closes when the object is collected).  A planar body is loaded
on its fixed mount, so ``q`` is ordered as the environment's observation (root_x, root_z,
root_pitch, then the joints); a floating one on PyBullet's free base, so ``q`` is the base
position, its quaternion (x, y, z, w) and the joints, and ``qd`` the base's angular then
linear velocity (PyBullet's order for a free base) and the joint rates.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pybullet as p
from pybullet_utils import bullet_client

from bipeds.urdf.model import urdf_text
from bipeds.urdf.parameters import GRAVITY
from bipeds.urdf.record import model_of


class BodyDynamics:
    """``mass_matrix(q)`` and ``bias(q, qd)`` of a parameter set (see module docstring)."""

    def __init__(self, params):
        model = model_of(params)
        self.floating = model.mount == "floating"
        self._client = bullet_client.BulletClient(p.DIRECT)  # disconnects itself when collected
        handle, path = tempfile.mkstemp(suffix=".urdf")
        try:
            with os.fdopen(handle, "w") as f:
                f.write(urdf_text(model))
            self._robot = self._client.loadURDF(path, useFixedBase=not self.floating,
                                                flags=p.URDF_USE_INERTIA_FROM_FILE)
        finally:
            os.unlink(path)
        self._client.setGravity(0.0, 0.0, -GRAVITY)
        infos = [self._client.getJointInfo(self._robot, j) for j in range(self._client.getNumJoints(self._robot))]
        self.joint_names = tuple(i[1].decode() for i in infos if i[2] != p.JOINT_FIXED)
        self.n_positions = len(self.joint_names) + (7 if self.floating else 0)
        self.n_velocities = len(self.joint_names) + (6 if self.floating else 0)

    def _check(self, name: str, values, length: int) -> list[float]:
        if len(values) != length:  # PyBullet answers a wrong length with a bare SystemError
            raise ValueError(f"{name} must have {length} entries for this body, got {len(values)}")
        return [float(v) for v in values]

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        return np.array(self._client.calculateMassMatrix(self._robot, self._check("q", q, self.n_positions)))

    def bias(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Generalised forces that hold the body at zero acceleration: gravity plus velocity terms."""
        q = self._check("q", q, self.n_positions)
        qd = self._check("qd", qd, self.n_velocities)
        return np.array(self._client.calculateInverseDynamics(self._robot, q, qd, [0.0] * len(qd)))
