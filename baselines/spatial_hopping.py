"""The frontal plane of a spatial monoped's hop: Raibert's placement and attitude across the heading.

Raibert's 3D hopping machine (the thesis' ref [111]) ran with the planar
algorithm applied in each of two vertical planes: the thrust once, along the
leg, and the foot placement and the body attitude once forward and once
sideways.  The sagittal plane hops by the planar twin's controller
(:mod:`bipeds.baselines.hopping` through :mod:`bipeds.baselines.sagittal_twin`:
thrust, forward placement, pitch); this is the other plane, on the frontal hip:

* **placement**, in flight: the foot lands ``y_d T_s / 2 + K_v (y_d - u) +
  DRIFT_GAIN y`` to the left of the centre of mass, with ``y_d`` the sideways
  speed, ``u`` the commanded speed across the plane (not zero where the
  plane is the body's and the body has turned off the task's heading),
  ``T_s`` the last stance's duration (the twin's), ``K_v`` the twin's speed
  gain and ``y`` the integral of the sideways speed error (the twin's drift
  term); the frontal hip servoes the leg's angle across the plane (measured
  from the foot) to it, a PD at
  the twin's ``FLIGHT_FREQUENCY``: on a jointed leg, on the inertia the hip
  drives now with the rest of the body free (1 / (M^-1)_jj; swung fore or
  aft, the hip's axis tilts towards the vertical, about which the light body
  turns, and that inertia falls to a third: a PD on the leg's inertia rings at
  the control rate and turns the body at +-8 rad/s by turns); on the
  telescoping leg, on the leg's inertia about the hip at standing (on the
  free body's, m3d-2link falls on 1 of 8 seeds at 0.8 m/s);
* **attitude**, in stance: the frontal hip holds the body link upright across
  the heading, a PD at the twin's ``ATTITUDE_FREQUENCY`` on the inertia of
  everything the leg carries about the hip;
* **yaw**, in stance, on the telescoping leg: the leg has no yaw joint and
  the point of a foot carries no torsion, but the ground's sideways force on
  a foot ``r`` ahead of the centre of mass turns the body about the vertical
  by ``M_z = r F_y``.  The moment a PD asks for (``YAW_FREQUENCY``,
  ``YAW_DAMPING`` on the whole body's yaw inertia about its centre of mass at
  standing) returns the body link to the task's heading: the frontal hip adds
  the sideways force ``M_z r / (r^2 + YAW_LEVER^2)`` (a foot under the centre
  of mass has no lever) at the hip's height above the foot.  The foot passes
  from ahead of the centre of mass to behind it in every stance, so the
  force's sideways impulse nearly cancels while its moment adds up.  Without
  it the hops turn the light body (0.014 kg m^2 about the vertical): each
  stance leaves a little yaw momentum (m3d-2link at 1.0 m/s: 0.0005-0.0017
  N m s at liftoff), which the flight carries as 0.1-0.25 rad/s, and the
  twin's planes then lie off the leg's (m3d-2link falls on 5 of 6 seeds within
  9.5-10.6 s at 1.0 m/s, turned 0.7-0.9 rad).  A jointed leg's body also
  turns by the leg's own shape as the knee bends in stance (the point foot
  spins under it); the moment does not hold that (m3d-3link at 0.5 m/s still
  turns 2.1 rad in 12 s with it, its hops no surer over 8 seeds), and those
  legs go without it.

The heading is the one the twin's plane lies along (a jointed leg's: the
body's own; the telescoping leg's: the task's).
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.baselines.hopping import (ATTITUDE_DAMPING, ATTITUDE_FREQUENCY, DRIFT_BAND, DRIFT_GAIN, FLIGHT_FREQUENCY,
                                      MAX_DRIFT, MAX_LEG_ANGLE)
from bipeds.baselines.servo import capped_gains
from bipeds.baselines.spatial_walking import frontal_angle, frontal_hip_sign, inertia_about
from bipeds.urdf.model import FREE_BASE_VELOCITIES
from bipeds.urdf.pinned import PinnedBody
from bipeds.urdf.rotations import body_rotation, wrapped, yaw_of

YAW_FREQUENCY = 7.0  # rad/s, the stance yaw PD on the whole body's yaw inertia
YAW_DAMPING = 1.0
YAW_LEVER = 0.05  # m, the foot's distance ahead of or behind the centre of mass below which a force turns little


class FrontalHopping:
    """Frontal-hip torques for a hopping spatial monoped (module docstring)."""

    def __init__(self, params, torque_joint_names, dt: float, speed_gain: float, jointed: bool):
        """``speed_gain``: the twin's ``K_v`` (s); ``jointed``: the leg bends at a knee (module docstring)."""
        self.body = PinnedBody(params, tuple(torque_joint_names))
        self.params, self.dt = params, dt
        self.torque_joint_names = tuple(torque_joint_names)
        model = self.body.model
        spec = {j.name: j for j in model.joints}
        hips = [n for n in self.torque_joint_names if spec[n].role == "frontal_hip"]
        if len(hips) != 1:
            raise ValueError(f"{params.key} has frontal hips {hips}: a hopping monoped has one")
        (name,) = hips
        child = next(link for link in model.links if link.joint is not None and link.joint.name == name)
        q0 = self.body.standing()
        frames = self.body.frames(q0)
        axis = self.body.kinematics.joint_axes(frames)[name]
        self.sign = frontal_hip_sign(name, axis)  # a turn of this sign swings the foot to the heading's left
        leg = {link.name for link in model.distal(child.name)}
        self.row = self.torque_joint_names.index(name)
        self.rate_column = FREE_BASE_VELOCITIES + self.body.joint_names.index(name)
        self.link = child.name
        point = frames[child.name][:3, 3]
        carried = inertia_about(model, frames, lambda link: link.name not in leg, point, axis)
        self.jointed = jointed
        self._leg_inertia = inertia_about(model, frames, lambda link: link.name in leg, point, axis)
        w, z = ATTITUDE_FREQUENCY, ATTITUDE_DAMPING
        self.attitude_gains = capped_gains(carried * w * w, 2 * z * w * carried, carried, dt)
        yaw_inertia = inertia_about(model, frames, lambda link: True, self.body.kinematics.center_of_mass(frames),
                                    np.array([0.0, 0.0, 1.0]))
        w, z = YAW_FREQUENCY, YAW_DAMPING
        self.yaw_gains = capped_gains(yaw_inertia * w * w, 2 * z * w * yaw_inertia, yaw_inertia, dt)
        self.speed_gain = speed_gain
        self._drift: np.ndarray | None = None  # per environment, the sideways distance hopped (m)

    def swing_gains(self, q: np.ndarray) -> tuple[float, float]:
        """The flight servo's (kp, kd) at ``q`` (module docstring)."""
        inertia = float(self.body.joint_inertias(q)[self.row]) if self.jointed else self._leg_inertia
        w = FLIGHT_FREQUENCY
        return capped_gains(inertia * w * w, 2 * w * inertia, inertia, self.dt)

    def reset(self) -> None:
        """Forget every environment's drift."""
        self._drift = None

    def start(self, batch: int, episode_start=None) -> None:
        """Size the per-environment drift for ``batch`` rows; forget it where an episode starts."""
        if self._drift is None or len(self._drift) != batch:
            self._drift = np.zeros(batch)
        if episode_start is not None:
            self._drift[np.asarray(episode_start, dtype=bool).reshape(-1)] = 0.0

    def torques(self, q: np.ndarray, qd: np.ndarray, heading: float, phase: str, stance_duration: float,
                row: int, command: float, task_heading: float) -> np.ndarray:
        """The frontal hip's torque (``torque_joint_names`` order, zero elsewhere) for environment ``row``:
        ``heading`` the plane's, ``phase`` the twin's hop phase (:class:`~bipeds.baselines.hopping.HopState`),
        ``stance_duration`` the last stance's (s), ``command`` the commanded speed to the plane's left (m/s),
        ``task_heading`` the heading the body link is turned to (rad)."""
        out = np.zeros(len(self.torque_joint_names))
        across = np.array([-math.sin(heading), math.cos(heading), 0.0])  # the heading's left
        roll, roll_rate = frontal_angle(q, qd, self.params.rest_rotation, heading)
        speed = float(self.body.com_velocity(q, qd) @ across)
        error = speed - command
        if phase != "start" and abs(error) <= DRIFT_BAND:  # as the twin's: no wind-up while starting
            self._drift[row] += error * self.dt
        if phase != "flight":
            kp, kd = self.attitude_gains
            out[self.row] = self.sign * (kp * roll + kd * roll_rate)
            if not self.jointed:  # a sideways force on the body: the hip turns the leg the other way
                out[self.row] -= self.sign * self._yaw_force(q, qd, heading, task_heading)
            return out
        frames = self.body.frames(q)
        com = self.body.kinematics.center_of_mass(frames)
        aside = (speed * stance_duration / 2.0 + self.speed_gain * error
                 + DRIFT_GAIN * max(-MAX_DRIFT, min(MAX_DRIFT, float(self._drift[row]))))
        origin = frames[self.link][:3, 3]
        foot = self.body.kinematics.pad_positions(frames).mean(axis=0)
        length = max(float(np.linalg.norm(foot - origin)), 1e-3)
        reach = (float(com @ across) + aside - float(origin @ across)) / length
        angle = math.asin(max(-math.sin(MAX_LEG_ANGLE), min(math.sin(MAX_LEG_ANGLE), reach)))
        now = math.asin(max(-1.0, min(1.0, float((foot - origin) @ across) / length)))
        kp, kd = self.swing_gains(q)
        out[self.row] = self.sign * kp * (angle - now) - kd * qd[self.rate_column]
        return out

    def _yaw_force(self, q, qd, heading: float, task_heading: float) -> float:
        """The sideways force (N, to the left of ``heading``) on the body times the hip's height above the foot
        (N m) that turns the body link back to ``task_heading`` (module docstring)."""
        yaw = yaw_of(body_rotation(q, self.params.rest_rotation))
        kp, kd = self.yaw_gains
        moment = -(kp * wrapped(yaw - task_heading) + kd * float(qd[5]))
        frames = self.body.frames(q)
        com = self.body.kinematics.center_of_mass(frames)
        foot = self.body.kinematics.pad_positions(frames).mean(axis=0)
        ahead = float((foot - com) @ np.array([math.cos(heading), math.sin(heading), 0.0]))
        height = float(frames[self.link][2, 3] - foot[2])
        return moment * ahead / (ahead * ahead + YAW_LEVER * YAW_LEVER) * height


__all__ = ["FrontalHopping"]
