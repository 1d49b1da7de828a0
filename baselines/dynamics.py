"""A body's rigid-body dynamics for model-based control (thesis 4.2: the equations of motion).

``M(q) qdd + h(q, qd) = S u + J' lambda``: PyBullet computes the mass matrix
``M`` and the bias forces ``h`` (gravity, Coriolis and centrifugal terms) on
the body's own URDF, loaded in a private DIRECT client with the planar root
chain (root_x, root_z, root_pitch) as its first joints, so ``q`` is ordered
as the environment's observation.  The client is closed with the object.
"""

from __future__ import annotations

import os
import tempfile
import weakref

import numpy as np
import pybullet as p
from pybullet_utils import bullet_client

from bipeds.urdf.generate import body_urdf
from bipeds.urdf.parameters import GRAVITY, BodyParameters


class BodyDynamics:
    """``mass_matrix(q)`` and ``bias(q, qd)`` of ``params`` (see module docstring)."""

    def __init__(self, params: BodyParameters):
        self._client = bullet_client.BulletClient(p.DIRECT)
        weakref.finalize(self, p.disconnect, physicsClientId=self._client._client)
        handle, path = tempfile.mkstemp(suffix=".urdf")
        try:
            with os.fdopen(handle, "w") as f:
                f.write(body_urdf(params))
            self._robot = self._client.loadURDF(path, useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE)
        finally:
            os.unlink(path)
        self._client.setGravity(0.0, 0.0, -GRAVITY)
        infos = [self._client.getJointInfo(self._robot, j) for j in range(self._client.getNumJoints(self._robot))]
        self.joint_names = tuple(i[1].decode() for i in infos if i[2] != p.JOINT_FIXED)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        return np.array(self._client.calculateMassMatrix(self._robot, [float(v) for v in q]))

    def bias(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Generalised forces that hold the body at zero acceleration: gravity plus velocity terms."""
        zeros = [0.0] * len(q)
        return np.array(self._client.calculateInverseDynamics(
            self._robot, [float(v) for v in q], [float(v) for v in qd], zeros))
