"""The walking state machine of thesis 5.7 / Fig 5.7 over PD joint servos.

Regions and phases (Fig 5.7): *double support* (the new stance leg
loading, the old one unloading) and *single support* (the stance leg
carrying the body while the other leg swings: *swing*, the knee folded or
the extension retracted for clearance, then *extension*, the leg reaching
for its touchdown point).  A phase ends on an event: a touchdown of the
swing foot (single -> double, the legs swap roles) or ``DOUBLE_SUPPORT_TIME``
spent in double support (-> single), or the swing thigh coming within
``EXTEND_MARGIN`` of its touchdown angle (swing -> extension).

The servos are eqs 5.21-5.25 with the gains of Tables 6.15, 6.17, 6.19
(capped for the control period, :mod:`bipeds.baselines.servo`):

* stance hip ``M1 = tau_body + tau_stance``: ``tau_body`` holds the body link
  at its goal lean; ``tau_stance`` sweeps the stance leg backward at the
  angular rate that moves the hip at the commanded speed (5.7: "swept
  backward at a rate that maintains a constant composite CG velocity");
  the swing hip's reaction on the body is cancelled;
* swing hip ``M2 = tau_swing`` servos the swing leg's absolute angle onto
  the touchdown angle of the neutral-point rule (5.7.2, Raibert):
  the foot lands ``v T_stance / 2 + K_SPEED (v - v*)`` ahead of the hip;
* knees: straight in stance and extension, folded in swing; ankles: the
  swing foot held level, the stance ankle passive;
* the body's goal lean is a linear function of the ground slope (6.3.4),
  the slope estimated from the heights of the last two touchdowns.

Step frequency and length follow from v = L_step f_step (5.20).  The
policy senses only through the observation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bipeds.baselines.biped_balance import ObservationLayout
from bipeds.baselines.servo import capped_gains, joint_inertias
from bipeds.envs.kinematics import PlanarKinematics
from bipeds.urdf.parameters import GRAVITY, BodyParameters

# Tables 6.15 (3-link), 6.17 (5-link), 6.19 (7-link): (Kp, Kd) per servo
THESIS_WALKING_GAINS = {
    "b2d-3link": {"body": (60.0, 8.0), "stance": (30.0, 8.0), "swing": (30.0, 8.0)},
    "b2d-5link": {"body": (60.0, 8.0), "stance": (30.0, 8.0), "swing": (30.0, 8.0), "knee": (70.0, 5.0)},
    "b2d-7link": {"body": (60.0, 8.0), "stance": (50.0, 8.0), "swing": (50.0, 8.0), "knee": (50.0, 4.0),
                  "foot": (40.0, 4.0)},
}
DOUBLE_SUPPORT_TIME = 0.08  # s the legs share the load before the rear one lifts
EXTEND_MARGIN = 0.15  # rad short of its touchdown angle at which the swing leg extends
MAX_SWING_TIME = 0.6  # s after which the swing leg extends regardless
FOLD_TIME = 0.15  # s the swing leg stays folded at least (clearance)
MIN_SWING_TIME = 0.2  # s before a swing foot's contact counts as a touchdown
K_SPEED = 0.2  # s, foot placement per m/s of speed error (5.7.2)
MAX_REACH = 0.45  # fraction of the leg length a foot may land ahead of / behind the hip
KNEE_FOLD = 0.9  # rad the swing knee folds
LEAN_PER_SLOPE = 0.5  # rad of forward body lean per rad of uphill slope (6.3.4)
SWEEP_LIMIT = 0.0  # m/s the stance sweep may differ from the present speed


@dataclass
class Phase:
    """The state machine's memory for one environment."""

    stance: str = "left"
    double: bool = True
    time: float = 0.0
    stance_time: float = 0.4  # s the last single support lasted (neutral-point rule)
    touchdowns: list = field(default_factory=list)  # (x, z) of recent touchdown feet
    lifted: bool = False  # the swing foot has left the ground in this single support

    @property
    def swing(self) -> str:
        return "right" if self.stance == "left" else "left"


class WalkingReference:
    """``predict(obs) -> (action, state)``: the walking state machine (module docstring)."""

    def __init__(self, params: BodyParameters, observation_names, torque_joint_names, torque_limits, dt: float,
                 target_speed):
        self.params, self.dt = params, dt
        self.target_speed = target_speed  # callable time -> m/s (the task's command)
        self.layout = ObservationLayout(observation_names)
        self.joint_names, self.n = self.layout.joints, self.layout.n
        self.kin = PlanarKinematics(params, self.joint_names)
        self.torque_joint_names = tuple(torque_joint_names)
        self._limits = np.asarray(torque_limits, dtype=float)
        self._extensions = [s for s in params.segments if s.kind == "prismatic"]
        inertia = joint_inertias(self.kin, np.zeros(self.n))
        table = THESIS_WALKING_GAINS[params.key]
        self.gains = {}
        for side in params.legs:
            for servo, joint in (("swing", "hip"), ("knee", "knee"), ("foot", "ankle")):
                name = f"{side}_{joint}"
                if servo in table and name in inertia:
                    self.gains[name] = capped_gains(*table[servo], inertia[name], dt)
        self.body_gains, self.stance_gains = table["body"], table["stance"]
        self.leg_length = sum(s.length for s in params.segments
                              if s.name.startswith("left_") and s.angle != 0.0)
        self._pad_rows = {side: [k for k, n in enumerate(self.layout.pads) if n.startswith(side + "_")]
                          for side in params.legs}
        # the leg link whose absolute angle the hip servo sets: the thigh, or the whole leg
        links = {s.name for s in params.segments}
        self._thigh = {side: f"{side}_thigh" if f"{side}_thigh" in links else f"{side}_leg" for side in params.legs}
        self._time = 0.0
        self._phase = Phase()

    @classmethod
    def for_env(cls, env) -> "WalkingReference":
        base = env.unwrapped
        return cls(base.params, base.observation_names, base.torque_joint_names, base.body.torque_limits, base.dt,
                   base.task.command)

    def reset(self) -> None:
        self._time = 0.0
        self._phase = Phase()

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=float)
        if episode_start is not None and np.asarray(episode_start).any():
            self.reset()
        action = self._act(obs.reshape(-1, obs.shape[-1])[0]).astype(np.float32)
        self._time += self.dt
        return (action[None] if obs.ndim == 2 else action), state

    # -- the state machine ----------------------------------------------------------
    def _act(self, obs: np.ndarray) -> np.ndarray:
        q, qd, contact = self.layout.split(obs)
        frames = self.kin.frames(q, qd)
        cg, cg_velocity = self.kin.center_of_mass(q, qd)
        self.cg_height = float(cg[1]) - float(q[1]) + self.leg_length  # above the feet
        phase = self._phase
        phase.time += self.dt
        on_ground = {side: bool(contact[rows].any()) for side, rows in self._pad_rows.items()}
        if phase.double and phase.time >= DOUBLE_SUPPORT_TIME:
            phase.double, phase.time, phase.lifted = False, 0.0, False
        elif not phase.double and not on_ground[phase.swing]:
            phase.lifted = True
        elif not phase.double and phase.lifted and phase.time >= MIN_SWING_TIME and on_ground[phase.swing]:
            foot = self._foot(frames, phase.swing)
            phase.touchdowns = (phase.touchdowns + [foot])[-2:]
            phase.stance_time = phase.time
            phase.stance, phase.double, phase.time = phase.swing, True, 0.0
        return self._servo(q, qd, frames, float(cg_velocity[0]), phase)

    def _foot(self, frames, side: str) -> tuple[float, float]:
        """Position of ``side``'s foot: its pads' mean."""
        points = [self.kin.point(frames, pad.parent, *self.params.pad_center(pad))[:2]
                  for pad in self.params.pads if pad.name.startswith(side + "_")]
        return tuple(np.mean(points, axis=0))

    def slope_estimate(self) -> float:
        """Ground slope (rad) between the last two touchdowns."""
        if len(self._phase.touchdowns) < 2:
            return 0.0
        (x0, z0), (x1, z1) = self._phase.touchdowns
        return math.atan2(z1 - z0, x1 - x0) if abs(x1 - x0) > 0.05 else 0.0

    def _servo(self, q, qd, frames, speed: float, phase: Phase) -> np.ndarray:
        target = self.target_speed(self._time)
        stance, swing = phase.stance, phase.swing
        torques = dict.fromkeys(self.torque_joint_names, 0.0)
        thigh = self._thigh

        # swing hip (5.23): the leg's absolute angle onto the neutral-point touchdown angle
        reach = speed * math.sqrt(self.cg_height / GRAVITY) + K_SPEED * (speed - target)
        reach = float(np.clip(reach, -MAX_REACH * self.leg_length, MAX_REACH * self.leg_length))
        touchdown_angle = -math.pi / 2 + math.asin(reach / self.leg_length)
        if not phase.double:
            kp, kd = self.gains[f"{swing}_hip"]
            angle, rate = frames[thigh[swing]][2], frames[thigh[swing]][5]
            torques[f"{swing}_hip"] = -kp * (angle - touchdown_angle) - kd * rate

        # stance hip (5.21, 5.22, 5.24): body lean + stance sweep, less the swing hip's reaction
        lean = math.pi / 2 - LEAN_PER_SLOPE * self.slope_estimate()
        kp, kd = self.body_gains
        tau_body = kp * (frames["torso"][2] - lean) + kd * frames["torso"][5]
        sweep = float(np.clip(target, speed - SWEEP_LIMIT, speed + SWEEP_LIMIT))
        leg_rate = frames[thigh[stance]][5]
        tau_stance = -self.stance_gains[1] * (leg_rate + sweep / self.leg_length)
        supporting = [stance, swing] if phase.double else [stance]
        for side in supporting:
            torques[f"{side}_hip"] = (tau_body + tau_stance) / len(supporting)
        if not phase.double:
            torques[f"{stance}_hip"] -= torques[f"{swing}_hip"]

        # knees and feet: the swing leg extends once its thigh is near the touchdown angle
        swing_angle = frames[thigh[swing]][2]
        extending = phase.double or phase.time > MAX_SWING_TIME or (
            phase.time > FOLD_TIME and swing_angle > touchdown_angle - EXTEND_MARGIN)
        for side in self.params.legs:
            knee = f"{side}_knee"
            if knee in torques:
                goal = 0.0 if side == stance or extending else -KNEE_FOLD
                column = self.joint_names.index(knee)
                kp, kd = self.gains[knee]
                torques[knee] = -kp * (q[column] - goal) - kd * qd[column]
            ankle = f"{side}_ankle"
            if ankle in torques and (side == swing and not phase.double):
                kp, kd = self.gains[ankle]
                foot = frames[f"{side}_foot"]
                torques[ankle] = -kp * (foot[2] - self.slope_estimate()) - kd * foot[5]
        action = np.array([torques[j] for j in self.torque_joint_names]) / self._limits
        strokes = []
        for seg in self._extensions:
            side = seg.name.split("_")[0]
            lifted = side == swing and not phase.double and not extending
            strokes.append(-1.0 if lifted else 0.0)
        return np.concatenate([np.clip(action, -1.0, 1.0), strokes])
