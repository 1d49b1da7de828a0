"""A spatial body balanced by its planar twin's sagittal controller (thesis 6.4.1).

The thesis balanced b3d-3link with "the same sagittal plane controller as the
3-link planar biped": the spatial body is seen in its sagittal plane (the hip's
x and z, the body link's pitch, the joints, the pads' contacts), the planar
biped's reference policy (:mod:`bipeds.baselines.biped_balance`: the virtual-leg
landing and LQR) acts on that projection, and its torques drive the spatial
joints.  The planar twin's link table is the spatial body's own masses and
lengths, so its gains follow ``link_masses`` / ``link_lengths``.  Nothing
controls the frontal plane: a twist whose projected centre of mass stays between
the feet settles on the ground, a larger one falls (6.4.1).
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.baselines.biped_balance import DoubleSupportReference
from bipeds.urdf.bodies import body_parameters, record
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES
from bipeds.urdf.pinned import quaternion_matrix
from bipeds.urdf.planar import planar_model


def twin_parameters(params):
    """The planar twin's link table with the spatial body's masses and lengths (same link names)."""
    twin = record(params.key).sagittal_twin
    table = body_parameters(twin.body, twin.variant)
    links = params.links
    return table.with_changes({n: s.mass for n, s in links.items()}, {n: s.length for n, s in links.items()})


class SagittalTwinReference:
    """``predict(obs) -> (action, state)`` in the shape of a stable-baselines3 policy (see module docstring)."""

    def __init__(self, env):
        base = env.unwrapped
        self.params = base.params
        self.planes = "sagittal (the planar twin's controller)"
        self.torque_joint_names = base.torque_joint_names
        self._limits = base.body.torque_limits
        planar = twin_parameters(self.params)
        model = planar_model(planar)
        self._planar_joints = tuple(j.name for j in model.movable_joints)
        names = ([f"q_{j}" for j in self._planar_joints] + [f"qd_{j}" for j in self._planar_joints]
                 + [f"contact_{link.name}" for link in model.pads])
        torque_names = tuple(j.name for j in model.body_joints if j.role != "extension" and j.torque_limit > 0)
        planar_limits = np.array([next(j.torque_limit for j in model.joints if j.name == n) for n in torque_names])
        self.planar = DoubleSupportReference(planar, names, torque_names, planar_limits, base.dt)
        self._planar_limits = planar_limits
        self._joints = base.body.joint_names
        self._n_q, self._n_qd = len(base.body.position_names), len(base.body.velocity_names)
        self._base_com = np.asarray(base.body.model.links[0].inertial.com, float)
        self._rest = self.params.rest_rotation
        self._torque_rows = [torque_names.index(n) for n in self.torque_joint_names]

    @classmethod
    def for_env(cls, env) -> "SagittalTwinReference":
        return cls(env)

    def reset(self) -> None:
        self.planar.reset()

    def projection(self, obs: np.ndarray) -> np.ndarray:
        """The planar twin's observation of the spatial body's sagittal plane: the vertical plane along its
        heading (its yaw)."""
        q, qd = obs[: self._n_q], obs[self._n_q: self._n_q + self._n_qd]
        contact = obs[self._n_q + self._n_qd:]
        R = quaternion_matrix(q[3:7])
        lever = R @ self._base_com
        body = R @ self._rest.T
        heading = math.atan2(body[1, 0], body[0, 0])  # the sagittal plane turns with the body's yaw
        c, s = math.cos(heading), math.sin(heading)
        turn = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        hip = turn @ (q[:3] - lever)
        hip_velocity = turn @ (qd[:3] - np.cross(qd[3:6], lever))
        up, rate = turn @ body[:, 2], turn @ qd[3:6]
        pitch = -math.atan2(up[0], up[2])  # the planar pitch turns about -y: positive leans back
        joints = dict(zip(self._joints, q[FREE_BASE_POSITIONS:]))
        rates = dict(zip(self._joints, qd[FREE_BASE_VELOCITIES:]))
        positions = {"root_x": hip[0], "root_z": hip[2], "root_pitch": pitch, **joints}
        velocities = {"root_x": hip_velocity[0], "root_z": hip_velocity[2], "root_pitch": -rate[1], **rates}
        return np.concatenate([[positions[j] for j in self._planar_joints],
                               [velocities[j] for j in self._planar_joints], contact])

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        observation = np.asarray(observation, dtype=float)
        batch = observation.reshape(-1, observation.shape[-1])
        planar = np.array([self.projection(o) for o in batch])
        actions, state = self.planar.predict(planar, state, episode_start, deterministic)
        n = len(self._planar_limits)
        torques = actions[:, :n] * self._planar_limits
        spatial = np.concatenate([np.clip(torques[:, self._torque_rows] / self._limits, -1, 1), actions[:, n:]], axis=1)
        spatial = spatial.astype(np.float32)
        return (spatial if observation.ndim == 2 else spatial[0]), state

