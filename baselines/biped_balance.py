"""The planar bipeds' balance reference policies (thesis 6.2.1-6.2.3).

* Both feet touching: the *virtual leg* (6.2.1, after Raibert): the two legs
  act as one leg of their summed mass, so the monoped's landing solve and
  pinned-foot LQR (:class:`~bipeds.baselines.monoped.MonopedReference`, with
  the Q and R of the matching monoped, 6.1) run on the legs' mean joint
  angles; each leg takes half of every virtual torque, plus a PD servo that
  pulls it onto the mean (equal and opposite, so the virtual leg does not
  feel it).
* One foot touching: LQR on the body's own model pinned at the left foot with
  the free right leg as states (5.9; Q and R of 6.2.1-6.2.3), about the
  equilibrium that holds the free leg lifted and leans the stance leg until
  the centre of mass is over the foot (the static torques ``u0`` added).  A
  free foot is held level by its own joint servo (6.2.3: "an independent
  joint controller").

Both sense only through the observation.
"""

from __future__ import annotations

import numpy as np

from bipeds.baselines.lqr import balance_gains
from bipeds.baselines.monoped import MonopedReference
from bipeds.baselines.servo import capped_gains, joint_inertias
from bipeds.urdf.bodies import record
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.parameters import EXTENSION_RANGE, BodyParameters
from bipeds.urdf.poses import free_leg_pose, level_extensions, virtual_leg

PAIRING_GAINS = (60.0, 6.0)  # N m/rad, N m s/rad: each leg servoed onto the legs' mean
FREE_FOOT_GAINS = (40.0, 4.0)  # N m/rad, N m s/rad: Table 6.19's foot gains hold a free foot level


def one_foot_gains(params: BodyParameters, dt: float | None = None):
    """LQR gains on the left foot with the right leg held as ``balance(support="single")`` lifts it."""
    angles, _ = free_leg_pose(params)
    return balance_gains(params, dt, free_pose=tuple(sorted(angles.items())))


class ObservationLayout:
    """Where each joint's angle and rate and each pad's contact flag sit in an observation."""

    def __init__(self, observation_names):
        self.joints = tuple(n[2:] for n in observation_names if n.startswith("q_"))
        self.pads = tuple(n[8:] for n in observation_names if n.startswith("contact_"))
        self.n = len(self.joints)

    def split(self, obs: np.ndarray):
        n = self.n
        return obs[:n], obs[n:2 * n], obs[2 * n:] > 0.5


def _mean(values: np.ndarray, columns: list[int]) -> float:
    """The mean of one or two entries of ``values``, as numpy's ``mean`` rounds it, without its overhead
    (the controller takes a dozen every step)."""
    if len(columns) == 1:  # numpy's sum starts from 0.0: -0.0 averages to 0.0
        return (0.0 + float(values[columns[0]])) / 1.0
    first, second = columns
    return (0.0 + float(values[first]) + float(values[second])) / 2.0


class DoubleSupportReference:
    """Virtual-leg landing and balance on both feet (see module docstring)."""

    def __init__(self, params: BodyParameters, observation_names, torque_joint_names, torque_limits, dt: float):
        self.layout = ObservationLayout(observation_names)
        self.torque_joint_names = tuple(torque_joint_names)
        self._torque_limits = np.asarray(torque_limits, dtype=float)
        self.virtual = virtual_leg(params)
        joints = [j for j in self.layout.joints if not j.startswith("right_")]
        virtual_joints = tuple(j.removeprefix("left_") for j in joints)
        virtual_torques = tuple(j.removeprefix("left_") for j in self.torque_joint_names if j.startswith("left_"))
        limit = dict(zip(self.torque_joint_names, self._torque_limits))
        virtual_limits = [limit[f"left_{j}"] + limit[f"right_{j}"] for j in virtual_torques]  # both legs' torques
        self.monoped = MonopedReference(
            self.virtual, [f"q_{j}" for j in virtual_joints] + [f"qd_{j}" for j in virtual_joints]
            + [f"contact_{p.name}" for p in self.virtual.pads],
            virtual_torques, virtual_limits, dt, weights=record(params.key).matching_monoped)
        index = {j: k for k, j in enumerate(self.layout.joints)}
        # columns averaged into each virtual joint, and the pads OR-ed into each virtual pad
        self._pairs = [[index[j]] if j.startswith("root_") else [index[j], index["right_" + j.removeprefix("left_")]]
                       for j in joints]
        self._pad_pairs = [[self.layout.pads.index(f"{side}_{p.name}") for side in ("left", "right")]
                           for p in self.virtual.pads]
        self._torque_columns = [index[j] for j in self.torque_joint_names]
        inertia = joint_inertias(PlanarKinematics(params, self.layout.joints),
                                 np.zeros(self.layout.n))
        self._pairing = [capped_gains(*PAIRING_GAINS, inertia[j], dt) for j in self.torque_joint_names]
        self._virtual_row = [virtual_torques.index(j.split("_", 1)[1]) for j in self.torque_joint_names]
        self._mean_columns = [self._pairs[joints.index("left_" + j.split("_", 1)[1])] for j in self.torque_joint_names]
        # each extension makes up its leg's difference from the virtual leg's (mean) length
        level = level_extensions(params)
        self._strokes = np.array([level[s.name] / EXTENSION_RANGE[1] for s in params.segments
                                  if s.kind == "prismatic"])

    def reset(self) -> None:
        self.monoped.reset()

    def virtual_observation(self, obs: np.ndarray) -> np.ndarray:
        q, qd, contact = self.layout.split(obs)
        return np.concatenate([[_mean(q, c) for c in self._pairs], [_mean(qd, c) for c in self._pairs],
                               [float(contact[c].any()) for c in self._pad_pairs]])

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=float)
        batch = obs.reshape(-1, obs.shape[-1])
        virtual = np.array([self.virtual_observation(o) for o in batch])
        virtual_action, state = self.monoped.predict(virtual, state, episode_start, deterministic)
        actions = np.array([self._split(o, a) for o, a in zip(batch, virtual_action)], np.float32)
        return (actions if obs.ndim == 2 else actions[0]), state

    def _split(self, obs: np.ndarray, virtual_action: np.ndarray) -> np.ndarray:
        q, qd, _ = self.layout.split(obs)
        virtual_torques = virtual_action[: len(self.monoped.torque_limits)] * self.monoped.torque_limits
        torques = np.array([
            0.5 * virtual_torques[row] - kp * (q[col] - _mean(q, pair)) - kd * (qd[col] - _mean(qd, pair))
            for row, col, pair, (kp, kd) in zip(self._virtual_row, self._torque_columns, self._mean_columns,
                                                 self._pairing)])
        return np.concatenate([np.clip(torques / self._torque_limits, -1, 1), self._strokes])


class SingleSupportReference:
    """LQR on the left foot with the right leg free (see module docstring)."""

    def __init__(self, params: BodyParameters, observation_names, torque_joint_names, torque_limits, dt: float):
        self.layout = ObservationLayout(observation_names)
        self.kin = PlanarKinematics(params, self.layout.joints)
        _, extensions = free_leg_pose(params)
        self.gains = one_foot_gains(params, dt)
        model = self.gains.model
        self.torque_joint_names = tuple(torque_joint_names)
        self._rows = [self.torque_joint_names.index(j) for j in model.inputs]
        self._x0 = np.array([v for link in model.links for v in (model.equilibrium[link], 0.0)])
        self._limits = np.asarray(torque_limits, dtype=float)
        inertia = joint_inertias(self.kin, np.zeros(self.layout.n))
        self._free_feet = [(self.torque_joint_names.index(s.joint), s.name, capped_gains(*FREE_FOOT_GAINS,
                            inertia[s.joint], dt)) for s in params.segments
                           if s.role == "foot" and s.side == "right"]
        self._strokes = np.array([extensions.get(s.name, 0.0) / EXTENSION_RANGE[1]
                                  for s in params.segments if s.role == "extension"])

    def reset(self) -> None:
        """Stateless: nothing to reset."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=float)
        actions = np.array([self._act(o) for o in obs.reshape(-1, obs.shape[-1])], np.float32)
        return (actions if obs.ndim == 2 else actions[0]), state

    def _act(self, obs: np.ndarray) -> np.ndarray:
        q, qd, _ = self.layout.split(obs)
        frames = self.kin.frames(q, qd)
        x = np.array([v for link in self.gains.model.links for v in (frames[link][2], frames[link][5])])
        torques = np.zeros(len(self.torque_joint_names))
        torques[self._rows] = self.gains.model.u0 - self.gains.K @ (x - self._x0)
        for row, foot, (kp, kd) in self._free_feet:
            torques[row] = -kp * frames[foot][2] - kd * frames[foot][5]
        return np.concatenate([np.clip(torques / self._limits, -1, 1), self._strokes])
