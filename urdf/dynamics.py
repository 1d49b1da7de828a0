"""A body's rigid-body dynamics (thesis 4.2: the equations of motion), for any mount.

``M(q) nu_d + h(q, nu) = S u + J' lambda``: PyBullet computes the mass matrix ``M`` and the
bias forces ``h`` (gravity, Coriolis and centrifugal terms) on the body's own URDF, loaded in
a private DIRECT client (it closes when the object is collected).

* A planar body is loaded on its fixed mount: ``q`` and ``nu`` are ordered as the
  environment's observation (root_x, root_z, root_pitch, then the joints).
* A floating body is loaded on PyBullet's free base, whose frame is the base link's centre of
  mass: ``q`` is that point's position, the base quaternion (x, y, z, w) and the joints, as
  :class:`~bipeds.urdf.physics.Reading` gives them; ``nu`` is the base's angular velocity and
  its centre of mass's velocity, both in the base frame, then the joint rates
  (:meth:`BodyDynamics.velocity` makes it from a reading's world velocities).  Two of
  PyBullet's free-base conventions are met here: ``calculateMassMatrix`` reads a free base's
  matrix from the joint positions alone, and ``calculateInverseDynamics`` rebuilds the base
  orientation from its Euler angles in the reverse order (bullet3 issue #2570) and returns the
  base force before the moment.  ``benchmarks/dynamics_backends.py`` checks both against
  Pinocchio (agreement to 1e-14) and times them.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pybullet as p

from bipeds.console import quiet_client
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES, urdf_text
from bipeds.urdf.parameters import GRAVITY
from bipeds.urdf.record import model_of

BIAS_ORDER = [3, 4, 5, 0, 1, 2]  # calculateInverseDynamics' free-base rows (force, moment) in nu's order


class BodyDynamics:
    """``mass_matrix(q)`` and ``bias(q, nu)`` of a parameter set (see module docstring)."""

    def __init__(self, params):
        model = model_of(params)
        self.floating = model.mount == "floating"
        self._client = quiet_client(p.DIRECT)  # disconnects itself when collected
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
        self.n_positions = len(self.joint_names) + (FREE_BASE_POSITIONS if self.floating else 0)
        self.n_velocities = len(self.joint_names) + (FREE_BASE_VELOCITIES if self.floating else 0)

    def _check(self, name: str, values, length: int) -> list[float]:
        if len(values) != length:  # PyBullet answers a wrong length with a bare SystemError
            raise ValueError(f"{name} must have {length} entries for this body, got {len(values)}")
        return [float(v) for v in values]

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        q = self._check("q", q, self.n_positions)
        return np.array(self._client.calculateMassMatrix(self._robot, q[FREE_BASE_POSITIONS:] if self.floating else q))

    def bias(self, q: np.ndarray, nu: np.ndarray) -> np.ndarray:
        """Generalised forces that hold the body at zero acceleration: gravity plus velocity terms."""
        q = self._check("q", q, self.n_positions)
        nu = self._check("nu", nu, self.n_velocities)
        if self.floating:
            q[3:7] = self._inverse_dynamics_quaternion(q[3:7])
        h = np.array(self._client.calculateInverseDynamics(self._robot, q, nu, [0.0] * len(nu)))
        return h[BIAS_ORDER + list(range(FREE_BASE_VELOCITIES, len(h)))] if self.floating else h

    def _inverse_dynamics_quaternion(self, quaternion) -> list[float]:
        """The quaternion that calculateInverseDynamics reads as ``quaternion``: it builds Rx Ry Rz from the
        (roll, pitch, yaw) of Rz Ry Rx, so it is given minus the angles of the inverse rotation."""
        x, y, z, w = quaternion
        roll, pitch, yaw = self._client.getEulerFromQuaternion((-x, -y, -z, w))
        return list(self._client.getQuaternionFromEuler((-roll, -pitch, -yaw)))

    def velocity(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """``nu`` of a reading's ``q`` and ``qd`` (a floating base's world linear, then angular velocity)."""
        if not self.floating:
            return np.asarray(qd, float)
        R = np.array(self._client.getMatrixFromQuaternion([float(v) for v in q[3:7]])).reshape(3, 3)
        return np.concatenate([R.T @ qd[3:6], R.T @ qd[:3], qd[6:]])
