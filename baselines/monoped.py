"""The monopeds' reference policy: landing foot placement, then LQR balance (6.1).

In flight the leg is servoed (PD) so the foot meets the ground where the
foot-placement solve of 5.6.2 says the landing ends balanced, with the knee
straight and the foot level; once a pad touches, the pinned-foot LQR of 5.8
(:mod:`bipeds.baselines.lqr`) balances the body.  The policy is model-based
(it knows the body's parameter table) but senses only through the
observation: joint positions, velocities and pad contact flags.
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.baselines.landing import touchdown_angle
from bipeds.baselines.linearize import pin_point
from bipeds.baselines.lqr import balance_gains
from bipeds.envs.kinematics import PlanarKinematics
from bipeds.urdf.parameters import BodyParameters

FLIGHT_FREQUENCY = 15.0  # rad/s, natural frequency of the flight-phase PD servos
FLIGHT_DAMPING = 0.8  # damping ratio of the flight-phase PD servos


class MonopedReference:
    """``predict(obs) -> (action, state)`` in the shape of a stable-baselines3 policy."""

    def __init__(self, params: BodyParameters, observation_names, torque_joint_names, torque_limits, dt: float):
        self.params = params
        self.joint_names = tuple(n[2:] for n in observation_names if n.startswith("q_"))
        self.n = len(self.joint_names)
        self.kin = PlanarKinematics(params, self.joint_names)
        self.torque_joint_names = tuple(torque_joint_names)
        self.torque_limits = np.asarray(torque_limits, dtype=float)
        self.n_actions = len(self.torque_joint_names) + sum(s.kind == "prismatic" for s in params.segments)
        self.gains = balance_gains(params, dt)
        model = self.gains.model
        self._input_rows = [self.torque_joint_names.index(j) for j in model.inputs]
        self._equilibrium = np.array([v for link in model.links for v in (model.equilibrium[link], 0.0)])
        self.pin_link, self.pin_along = pin_point(params)
        self.hip_link = next(s.name for s in params.segments if s.joint == "hip")
        self.leg_links = tuple(s.name for s in params.segments
                               if s.parent is not None and s.length > 0.0 and s.angle != 0.0)
        self.foot_links = tuple(s.name for s in params.segments if s.parent is not None and s.angle == 0.0)
        self._servo_gains = {j: self._pd_gains(j) for j in self.torque_joint_names}

    @classmethod
    def for_env(cls, env) -> "MonopedReference":
        """The reference policy of a (possibly wrapped) bipeds environment."""
        env = env.unwrapped
        return cls(env.params, env.observation_names, env.torque_joint_names, env.body.torque_limits, env.dt)

    def reset(self) -> None:
        """No memory between steps: nothing to reset."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        observation = np.asarray(observation, dtype=float)
        if observation.ndim == 2:
            return np.stack([self._act(o) for o in observation]).astype(np.float32), state
        return self._act(observation).astype(np.float32), state

    # -- control laws ------------------------------------------------------------
    def _act(self, obs: np.ndarray) -> np.ndarray:
        q, qd, contact = obs[: self.n], obs[self.n: 2 * self.n], obs[2 * self.n:] > 0.5
        torques = self._balance(q, qd) if contact.any() else self._land(q, qd)
        action = np.zeros(self.n_actions)
        action[: len(torques)] = np.clip(torques / self.torque_limits, -1.0, 1.0)
        return action

    def pendulum_state(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The LQR state (angle, rate per pendulum link from the pin up)."""
        frames = self.kin.frames(q, qd)
        return np.array([v for link in self.gains.model.links for v in (frames[link][2], frames[link][5])])

    def _balance(self, q, qd) -> np.ndarray:
        u = -self.gains.K @ (self.pendulum_state(q, qd) - self._equilibrium)
        torques = np.zeros(len(self.torque_joint_names))
        torques[self._input_rows] = u
        return torques

    def _land(self, q, qd) -> np.ndarray:
        frames = self.kin.frames(q, qd)
        cg, cg_velocity = self.kin.center_of_mass(q, qd)
        foot = self.kin.point(frames, self.pin_link, self.pin_along)
        l_cg = math.hypot(cg[0] - foot[0], cg[1] - foot[1])
        height = max(cg[1], 1e-3)  # the policy assumes level ground at z = 0
        theta = touchdown_angle(height, cg_velocity[0], cg_velocity[1], l_cg)
        target = self._leg_angle_for(q, l_cg * math.sin(theta), frames)
        goals = {"hip": (target, frames[self.hip_link][2], frames[self.hip_link][5])}
        for seg in self.params.segments:
            if seg.joint in ("hip", None) or seg.kind != "revolute":
                continue
            if seg.name in self.foot_links:  # keep the foot level
                goals[seg.joint] = (0.0, frames[seg.name][2], frames[seg.name][5])
            else:  # keep the knee straight
                goals[seg.joint] = (0.0, frames[seg.name][2] - frames[seg.parent][2],
                                    frames[seg.name][5] - frames[seg.parent][5])
        torques = np.zeros(len(self.torque_joint_names))
        for k, joint in enumerate(self.torque_joint_names):
            goal, angle, rate = goals[joint]
            kp, kd = self._servo_gains[joint]
            torques[k] = kp * (goal - angle) - kd * rate
        return torques

    def _leg_angle_for(self, q, offset: float, frames) -> float:
        """Straight-leg angle that puts the foot ``offset`` ahead of the CG (Newton)."""
        torso = self.params.segments[0].name
        angle = frames[self.hip_link][2]
        extension = {self.joint_names.index(s.joint): q[self.joint_names.index(s.joint)]
                     for s in self.params.segments if s.kind == "prismatic"}

        def error(leg_angle):
            angles = {torso: frames[torso][2], **{link: leg_angle for link in self.leg_links},
                      **{link: 0.0 for link in self.foot_links}}
            pose = self.kin.joint_vector(q[0], q[1], angles)
            for k, value in extension.items():
                pose[k] = value
            cg, _ = self.kin.center_of_mass(pose, np.zeros_like(pose))
            foot = self.kin.point(self.kin.frames(pose), self.pin_link, self.pin_along)
            return foot[0] - cg[0] - offset

        for _ in range(4):
            e = error(angle)
            slope = (error(angle + 1e-4) - e) / 1e-4
            if abs(slope) < 1e-9:
                break
            angle -= e / slope
        return angle

    def _pd_gains(self, joint: str) -> tuple[float, float]:
        """PD gains from the inertia the joint drives (straight upright pose)."""
        child = next(s for s in self.params.segments if s.joint == joint)
        pose = self.kin.joint_vector(0.0, 0.0, {})
        frames = self.kin.frames(pose)
        jx, jz = frames[child.name][0], frames[child.name][1]
        subtree, inertia = {child.name}, 0.0
        for seg in self.params.segments:
            if seg.parent in subtree:
                subtree.add(seg.name)
        for seg in self.params.segments:
            if seg.name in subtree:
                x, z, _, _ = self.kin.point(frames, seg.name, seg.com)
                inertia += seg.inertia + seg.mass * ((x - jx) ** 2 + (z - jz) ** 2)
        return inertia * FLIGHT_FREQUENCY**2, 2.0 * FLIGHT_DAMPING * FLIGHT_FREQUENCY * inertia
