"""Flight and landing of a spatial body: the 5.6.2 foot placement in both planes.

In flight the feet are servoed to where the landing ends balanced, on the stance
``q0`` the body balances about (its knees, and the hips' turns that keep a bent
leg's foot under its hip).  The centre of gravity falls on its parabola; the
touchdown angle of the virtual leg (eqs 5.7-5.19,
:func:`~bipeds.baselines.landing.touchdown_angle`) is solved in the vertical plane of
the centre of gravity's horizontal velocity, so the feet's centre lands ``l_cg
sin(theta)`` ahead of it along that velocity: its sagittal part sets the legs'
sagittal hips, its frontal part the frontal hips.  Each leg's world angle in each
plane follows from the offset and its length; its joint goal is the stance's angle
plus that angle less the body link's tilt in the plane, and the feet are held level
by their ankles.  The
servos are PD loops whose gains come from the inertia each joint drives in the free
body (``1 / (M^-1)_jj``, PyBullet's mass matrix), at ``FLIGHT_FREQUENCY`` and
``FLIGHT_DAMPING``, capped for stability at the control period
(:mod:`bipeds.baselines.servo`).  A flight too short for them to settle in (under
``SETTLE / FLIGHT_FREQUENCY``) brings the joints to rest on their goals by the touchdown
instead, as the planar monopeds' servos do (:mod:`bipeds.baselines.servo`): landing
still swinging sideways, the foot's friction flung the spatial monopeds (drops at 0.3 m/s
sideways, seeds 0-9: m3d-2link 1 -> 7, m3d-3link 2 -> 9; random drops, seeds 0-19, all
ten bodies 52 -> 60 of 200).
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.baselines.landing import time_to_ground, touchdown_angle
from bipeds.baselines.servo import DAMPING_CAP, MAX_FLIGHT_FREQUENCY, SETTLE, STIFFNESS_CAP, settling_accelerations
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES
from bipeds.urdf.pinned import PinnedBody
from bipeds.urdf.rotations import body_rotation

FLIGHT_FREQUENCY = 15.0  # rad/s, the flight servos' natural frequency (the planar monopeds')
FLIGHT_DAMPING = 0.8
MAX_LEG_ANGLE = 0.6  # rad a leg may be swung from vertical for a landing


class FlightServo:
    """Joint goals and torques for the flight phase of one spatial body (see module docstring)."""

    def __init__(self, body: PinnedBody, q0: np.ndarray, torque_joint_names, dt: float):
        self.body = body
        self.dt = dt
        self.torque_joint_names = tuple(torque_joint_names)
        spec = {j.name: j for j in body.model.joints}
        names = body.joint_names
        self._column = {name: FREE_BASE_POSITIONS + names.index(name) for name in self.torque_joint_names}
        self._velocity_columns = [FREE_BASE_VELOCITIES + names.index(name) for name in self.torque_joint_names]
        frames = body.frames(q0)
        child = {link.joint.name: link for link in body.model.links if link.joint is not None}
        # each actuated joint's world axis upright: +-y turns in the sagittal plane, +-x in the frontal one
        self._axis = body.kinematics.joint_axes(frames)
        self._role = {n: spec[n].role for n in self.torque_joint_names}
        self._child = {n: link.name for n, link in child.items()}
        pads = body.pads(q0)
        com = body.kinematics.center_of_mass(frames)
        self.l_cg = float(com[2] - pads[:, 2].min())
        hips = [n for n in self.torque_joint_names if self._role[n] == "sagittal_hip"]
        self._hips = hips
        # the stance's knees and the hips' turns that keep a bent leg's foot under its hip (``q0``'s)
        self._stance = np.array([q0[self._column[n]] if self._role[n] in ("sagittal_hip", "knee") else 0.0
                                 for n in self.torque_joint_names])
        # the sagittal hip of each joint's leg (its link's side); none for a joint off the legs
        self._hip_of = {n: next((h for h in hips if child[h].side == child[n].side), None)
                        for n in self.torque_joint_names}
        hip_heights = [frames[self._child[h]][2, 3] for h in hips]
        self.leg_length = float(np.mean(hip_heights) - pads[:, 2].min()) if hips else self.l_cg
        M = body.dynamics.mass_matrix(q0)
        inverse = np.linalg.inv(M)
        self._kp, self._kd = [], []
        for n in self.torque_joint_names:
            k = FREE_BASE_VELOCITIES + names.index(n)
            inertia = 1.0 / inverse[k, k]
            kp = min(inertia * FLIGHT_FREQUENCY**2, STIFFNESS_CAP * inertia / dt**2)
            kd = min(2.0 * FLIGHT_DAMPING * FLIGHT_FREQUENCY * inertia, DAMPING_CAP * inertia / dt)
            self._kp.append(kp)
            self._kd.append(kd)
        self._kp, self._kd = np.array(self._kp), np.array(self._kd)

    def goals(self, q: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        """The joint goals (``torque_joint_names`` order) that land the feet's centre on the 5.6.2 point,
        each foot under its own hip across the body; ``velocity``: the centre of mass's."""
        frames = self.body.frames(q)
        com = self.body.kinematics.center_of_mass(frames)
        height = max(float(com[2]), 1e-3)  # above level ground at z = 0
        horizontal = float(np.hypot(velocity[0], velocity[1]))
        theta = touchdown_angle(max(height, self.l_cg * 1.001), horizontal, float(velocity[2]), self.l_cg)
        direction = velocity[:2] / horizontal if horizontal > 1e-6 else np.zeros(2)
        centre = com[:2] + self.l_cg * math.sin(theta) * direction  # where the feet's centre should land
        hips = {name: frames[self._child[name]][:2, 3] for name in self._hips}
        middle = np.mean(list(hips.values()), axis=0)
        up = body_rotation(q, self.body.params.rest_rotation)[:, 2]
        body_pitch, body_roll = math.atan2(up[0], up[2]), math.atan2(-up[1], up[2])
        goals = self._stance.copy()
        for k, name in enumerate(self.torque_joint_names):
            axis, role, hip = self._axis[name], self._role[name], self._hip_of[name]
            if hip is None:
                continue
            reach = (centre - middle) / self.leg_length  # the foot's offset from its hip, per leg length
            sagittal, frontal = (max(-MAX_LEG_ANGLE, min(MAX_LEG_ANGLE, math.asin(max(-1.0, min(1.0, v)))))
                                 for v in reach)
            if role == "sagittal_hip":  # a turn by phi about +-y swings the foot back / forward by L phi
                goals[k] -= (sagittal + body_pitch) / axis[1]
            elif role == "frontal_hip":  # a turn by phi about +-x swings the foot to -+y
                goals[k] = (frontal - body_roll) / axis[0]
        for k, name in enumerate(self.torque_joint_names):
            hip = self._hip_of[name]
            if self._role[name] == "ankle" and hip is not None:  # the foot level: the body's pitch plus the leg's
                leg = [n for n in self.torque_joint_names if self._hip_of[n] == hip and self._role[n] in
                       ("sagittal_hip", "knee")]
                pitch = body_pitch + sum(goals[self.torque_joint_names.index(n)] * self._axis[n][1] for n in leg)
                goals[k] = -pitch / self._axis[name][1]
        return goals

    def torques(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        velocity = self.body.com_velocity(q, qd)
        goals = self.goals(q, velocity)
        angles = np.array([q[self._column[n]] for n in self.torque_joint_names])
        rates = np.array([qd[FREE_BASE_VELOCITIES + self._column[n] - FREE_BASE_POSITIONS]
                          for n in self.torque_joint_names])
        remaining = time_to_ground(float(self.body.pads(q)[:, 2].min()), float(velocity[2]))
        if remaining * FLIGHT_FREQUENCY < SETTLE:  # too short a flight for the servos to settle in
            return self._settling_torques(q, goals - angles, rates,
                                          min(SETTLE / max(remaining, 1e-3), MAX_FLIGHT_FREQUENCY))
        return self._kp * (goals - angles) - self._kd * rates

    def _settling_torques(self, q, errors, rates, frequency: float) -> np.ndarray:
        """Torques that bring the joints to rest on their goals, critically damped at ``frequency`` in
        sampled time, decoupled through the free body's inverse mass matrix (as the planar monopeds')."""
        accelerations = settling_accelerations(errors, rates, frequency, self.dt)
        columns = np.ix_(self._velocity_columns, self._velocity_columns)
        return np.linalg.solve(np.linalg.inv(self.body.dynamics.mass_matrix(q))[columns], accelerations)
