"""The frontal plane of a spatial biped's walk: lateral foot placement and hip roll (5.10-5.11).

The sagittal plane walks by the planar twin's state machine
(:mod:`bipeds.baselines.walking` through :mod:`bipeds.baselines.sagittal_twin`);
the frontal plane is controlled independently, as 5.11 proposes, on the
frontal hips, in the vertical plane across the body's heading:

* **hip roll**: the stance leg's frontal hip holds the body link upright
  across the heading (in double support both hips share it), a PD loop at
  ``ROLL_FREQUENCY`` on the inertia of everything the leg carries about the
  hip;
* **lateral foot placement**: on a point or narrow foot the centre of mass
  falls sideways as an inverted pendulum of time constant ``tau = sqrt(h /
  g)`` over the stance foot, so the swing foot lands at the lateral capture
  point ``y + tau y_d`` (where a foot stops the sideways fall; a little
  beyond it, ``CAPTURE_GAIN``, so that a sideways speed dies out) moved
  ``offset`` to its own side: the next fall then carries the centre of mass
  back toward the other foot, a steady sway.  For a periodic sway of step
  time ``T`` the feet stand ``offset (1 + exp(T / tau))`` apart; ``offset``
  is chosen so that they stand the hips' width apart at the twin's step
  time (:func:`sway_offset`).  The swing hip's frontal joint servoes the
  leg's angle across the body to that foothold at ``SWING_FREQUENCY`` on
  the leg's own inertia about the hip.
* **the start**: standing, the centre of mass is between the feet, and a
  first step from there would fall far to the swing side.  The first double
  support (``START_SHIFT_TIME``; the state machine holds the centre of mass
  over the feet meanwhile) leans both legs to carry it smoothly to where a
  fall of one step time ends on the other foot's side, ``start_inset``
  inside the stance foot: both hips' summed torque is that lean's, an
  inverted pendulum of the whole body on its feet.

The thesis walked only b3d-3link, with no frontal control (6.5.1); this is
the frontal controller it recommended.  The point-footed bodies do not walk
with it: their legs' swing turns the light body about the vertical (a rod
torso's yaw inertia is a few hundredths of a kg m^2), up to 1.5 rad a step
on b3d-5link, where a foot's friction holds b3d-7link's heading within 0.1 rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bipeds.baselines.servo import capped_gains
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES
from bipeds.urdf.parameters import GRAVITY
from bipeds.urdf.pinned import PinnedBody
from bipeds.urdf.rotations import body_rotation, yaw_of

ROLL_FREQUENCY = 8.0  # rad/s, the hip-roll servo (the walking state machine's body bandwidth)
SWING_FREQUENCY = 15.0  # rad/s, the swing leg's lateral servo (the state machine's swing bandwidth)
DAMPING_RATIO = 1.0
# the swing foot lands CAPTURE_GAIN tau y_d beyond the centre of mass across the body: at 1 (the capture point) the
# body's mean sideways speed is neutral and drifts with every misplaced foot; beyond it each step takes some back
CAPTURE_GAIN = 1.3
STEP_TIME = 0.5  # s, about a walker's single support (b3d-7link at 0.5 m/s: 0.55 s)
MAX_LEG_ANGLE = 0.4  # rad a leg may be swung across the body from its hip's vertical
START_SHIFT_TIME = 0.6  # s of the first double support, over which the weight shifts toward the first stance foot
SHIFT_FREQUENCY = 8.0  # rad/s, the weight shift's servo


def sway_offset(width: float, tau: float, step_time: float = STEP_TIME) -> float:
    """The foothold's offset (m) beyond the lateral capture point that makes a periodic sway of
    ``step_time`` with the feet ``width`` apart (module docstring)."""
    return width / (1.0 + math.exp(step_time / tau))


@dataclass(frozen=True)
class FrontalHip:
    """One leg's frontal hip: its row in the torques, its q and qd columns, the sign of a turn that swings the
    foot to the heading's left (its axis along +-x), the link it turns, the rows of its pads, and the (kp, kd)
    of the roll servo (on everything the leg carries) and of the swing servo (on the leg)."""

    row: int
    column: int
    rate_column: int
    sign: float
    link: str
    pads: np.ndarray
    roll_gains: tuple
    swing_gains: tuple


class FrontalStepping:
    """Frontal-hip torques for a walking spatial biped (module docstring)."""

    def __init__(self, params, torque_joint_names, dt: float):
        self.body = PinnedBody(params, tuple(torque_joint_names))
        self.params = params
        self.torque_joint_names = tuple(torque_joint_names)
        spec = {j.name: j for j in self.body.model.joints}
        child = {link.joint.name: link for link in self.body.model.links if link.joint is not None}
        names = self.body.joint_names
        q0 = self.body.standing()
        frames = self.body.frames(q0)
        axes = self.body.kinematics.joint_axes(frames)
        self.hips: dict[str, FrontalHip] = {}
        for row, name in enumerate(self.torque_joint_names):
            if spec[name].role != "frontal_hip":
                continue
            side, point = child[name].side, frames[child[name].name][:3, 3]
            sign = frontal_hip_sign(name, axes[name])
            carried = inertia_about(self.body.model, frames, lambda link: link.side != side, point, axes[name])
            leg = inertia_about(self.body.model, frames, lambda link: link.side == side, point, axes[name])
            self.hips[side] = FrontalHip(
                row, FREE_BASE_POSITIONS + names.index(name), FREE_BASE_VELOCITIES + names.index(name),
                sign, child[name].name,
                np.flatnonzero([pad.side == side for pad in self.body.model.pads]),
                capped_gains(carried * ROLL_FREQUENCY**2, 2 * DAMPING_RATIO * ROLL_FREQUENCY * carried, carried, dt),
                capped_gains(leg * SWING_FREQUENCY**2, 2 * DAMPING_RATIO * SWING_FREQUENCY * leg, leg, dt))
        pads = self.body.pads(q0)
        height = float(self.body.kinematics.center_of_mass(frames)[2] - pads[:, 2].min())
        self.tau = math.sqrt(height / GRAVITY)
        left, right = (pads[self.hips[s].pads].mean(axis=0) for s in ("left", "right"))
        self.width = float(left[1] - right[1])
        self.offset = sway_offset(self.width, self.tau)
        # the first single support starts at rest this far inside its stance foot: the sideways fall then
        # reaches the other foot's side after a step time (x0 cosh(T / tau) = width / 2)
        self.start_inset = 0.5 * self.width / math.cosh(STEP_TIME / self.tau)
        mass = self.body.kinematics.total_mass
        # the whole body leaning on its feet: its inertia and gravity's tipping stiffness (N m/rad) about them
        self.sway_height, self.sway_inertia, self.sway_tipping = height, mass * height**2, mass * GRAVITY * height

    def torques(self, q: np.ndarray, qd: np.ndarray, stance: str, swinging: bool,
                starting: float | None = None) -> np.ndarray:
        """The frontal hips' torques (``torque_joint_names`` order, zero elsewhere) for one environment:
        ``stance`` the leg that carries the body, ``swinging`` whether the other is in its swing (lifted),
        ``starting`` in the first double support the fraction of it gone (the weight shifts onto ``stance``)."""
        out = np.zeros(len(self.torque_joint_names))
        body = body_rotation(q, self.params.rest_rotation)
        heading = yaw_of(body)
        across = np.array([-math.sin(heading), math.cos(heading), 0.0])  # the heading's left
        if starting is not None and not swinging:
            return self._shift(q, qd, stance, across, starting, out)
        roll, roll_rate = frontal_angle(q, qd, self.params.rest_rotation, heading)
        if swinging:
            self._place(q, qd, "right" if stance == "left" else "left", across, roll, out)
        # the stance hip (in double support both) turns the body link upright against its leg
        legs = (stance,) if swinging else tuple(self.hips)
        for side in legs:
            hip = self.hips[side]
            kp, kd = hip.roll_gains
            out[hip.row] += hip.sign * (kp * roll + kd * roll_rate) / len(legs)
        return out

    def _place(self, q, qd, swing: str, across: np.ndarray, roll: float, out: np.ndarray) -> None:
        """The swing hip's torque toward the foothold beyond the lateral capture point (module docstring)."""
        frames = self.body.frames(q)
        com = self.body.kinematics.center_of_mass(frames)
        velocity = self.body.com_velocity(q, qd)
        side = 1.0 if swing == "left" else -1.0
        target = float(com @ across) + CAPTURE_GAIN * self.tau * float(velocity @ across) + side * self.offset
        hip = self.hips[swing]
        origin = frames[hip.link][:3, 3]
        foot = self.body.kinematics.pad_positions(frames)[hip.pads].mean(axis=0)
        length = max(float(np.linalg.norm(foot - origin)), 1e-3)
        angle = math.asin(max(-1.0, min(1.0, (target - float(origin @ across)) / length)))
        angle = max(-MAX_LEG_ANGLE, min(MAX_LEG_ANGLE, angle))
        goal = hip.sign * (angle - roll)  # the leg's angle across the body is its joint's turn plus the roll
        kp, kd = hip.swing_gains
        out[hip.row] = kp * (goal - q[hip.column]) - kd * qd[hip.rate_column]

    def _shift(self, q, qd, stance: str, across: np.ndarray, starting: float, out: np.ndarray) -> np.ndarray:
        """The first double support's weight shift.  The legs, the body link and the ground close a
        parallelogram whose one frontal freedom is the sway, driven by the hips' summed torque: their common
        lean phi carries the centre of mass h phi sideways, an inverted pendulum of inertia m h^2 that gravity
        tips at m g h, servoed critically damped at SHIFT_FREQUENCY along a smooth step to the start's goal."""
        frames = self.body.frames(q)
        com = self.body.kinematics.center_of_mass(frames)
        velocity = self.body.com_velocity(q, qd)
        pads = self.body.kinematics.pad_positions(frames)
        foot = float(pads[self.hips[stance].pads].mean(axis=0) @ across)
        middle = float(pads.mean(axis=0) @ across)  # where a standing body's centre of mass starts
        goal = foot - (1.0 if stance == "left" else -1.0) * self.start_inset
        s = min(starting, 1.0)
        goal = middle + s * s * (3.0 - 2.0 * s) * (goal - middle)
        w, inertia = SHIFT_FREQUENCY, self.sway_inertia
        lean = ((inertia * w * w + self.sway_tipping) * (goal - float(com @ across))
                - 2.0 * w * inertia * float(velocity @ across)) / self.sway_height
        for hip in self.hips.values():  # a leg turned toward -y about its foot carries the hips toward +y
            out[hip.row] -= hip.sign * lean / len(self.hips)
        return out


def frontal_hip_sign(name: str, axis: np.ndarray) -> float:
    """The sign of a turn of frontal hip ``name`` (its ``axis`` standing, world) that swings the foot to the
    body's left; a hip that does not turn about the body's forward axis is refused."""
    if abs(axis[0]) < 0.5:
        raise ValueError(f"{name} turns about {np.round(axis, 3)} standing: a frontal hip turns about the body's "
                         "forward axis")
    return float(np.sign(axis[0]))


def frontal_angle(q: np.ndarray, qd: np.ndarray, rest_rotation: np.ndarray, heading: float) -> tuple[float, float]:
    """The body link's roll (rad, leaning to the right of ``heading``) and its rate (rad/s)."""
    body = body_rotation(q, rest_rotation)
    across = np.array([-math.sin(heading), math.cos(heading), 0.0])
    up = body[:, 2]
    return (math.atan2(-float(up @ across), float(up[2])),
            float(qd[3:6] @ np.array([math.cos(heading), math.sin(heading), 0.0])))


def inertia_about(model, frames, chosen, point: np.ndarray, axis: np.ndarray) -> float:
    """The inertia (kg m^2) of ``model``'s ``chosen`` links (in ``frames``) about ``axis`` through ``point``:
    at a frontal hip, its leg's (what a swing servo drives) or everything else's (what the stance leg carries)."""
    axis = axis / np.linalg.norm(axis)
    total = 0.0
    for link in model.links:
        if link.inertial is None or link.inertial.mass <= 0 or not chosen(link):
            continue
        R, origin = frames[link.name][:3, :3], frames[link.name][:3, 3]
        offset = origin + R @ np.asarray(link.inertial.com) - point
        across = offset - (offset @ axis) * axis
        xx, xy, xz, yy, yz, zz = link.inertial.tensor
        local = R.T @ axis
        total += link.inertial.mass * float(across @ across) + float(
            local @ np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]) @ local)
    return total
