"""The walking state machine of thesis 5.7 / Fig 5.7, its goals servoed by computed torque.

Regions and phases (Fig 5.7): *double support* (``DOUBLE_SUPPORT_TIME`` after
a touchdown, less when fast: ``DOUBLE_SUPPORT_TRAVEL``; the front leg
loading, the rear one unloading, its share of the weight ramped to zero)
and *single support* (the stance leg carrying the body; the rear foot first
lifted off, its knee folded or its extension retracted, or, still touching,
slid ``DRAG`` forward: the folding knee can drag it up a rising slope until
the body falls over it (without the rule b2d-5link fell so on 2 of 20 seeds
at 5 deg); then *swing* and
*extension*: the foot carried on a lifted path to its touchdown point).  A
touchdown of the swing foot swaps the legs: after ``MIN_SWING_TIME``, or at
once if the stance foot has left the ground and the swing foot carries the
body alone.

Goals chosen by the state machine (the regulator method of 5.7.3):

* body (eq 5.21): the body link at its lean, a linear function of the
  ground slope (6.3.4; b2d-3link leans forward uphill only, the body record's ``walking`` tuning),
  the slope estimated from the last two footholds (each
  stance foot where it stands, loaded and settled, as double support ends),
  on stairs the flight's mean slope (surface information, 5.7.4: footholds
  there read a level tread or a whole step by turns; measured over 10 seeds,
  stairs up b2d-3link 10 -> 70 %, b2d-5link 70 -> 90 %, b2d-7link 50 -> 70 %,
  down 50 -> 100 %, 100 -> 70 %, 90 -> 100 %);
* swing leg (eq 5.23): its foot onto the neutral point (5.7.2, after Raibert)
  ``NEUTRAL_FRACTION v sqrt(h / g)`` ahead of the centre of mass, moved by
  the speed error (``K_SPEED``; when too fast a body's ``brake_gain``) and
  its integral (taken near the command, ``INTEGRATION_FROUDE``; beyond it
  unwound on bodies that ``unwind``, the body record's ``walking`` tuning) to reach the
  commanded speed, and never beyond the capture point of the step's mean
  speed (``VAULT_LIMIT``); the path
  (inverse kinematics of thigh and shank, or of leg and extension) is paced
  by the stance leg's rotation, so the foot arrives as the body falls onto
  it, and lifted by ``clearance`` (more on stairs: the surface information of
  5.7.4);
* knees: the stance knee slightly flexed, the swing knee as its path needs;
  downhill the stance leg (knee or extension) yields as the CG travels, by
  the gradient times the distance since touchdown, so the CG follows the slope
  and the leg, not the forward speed, takes up the descent; down a flight of
  stairs, whose drops come at edges the slope estimate cannot foresee, a
  stance knee lowers the hip onto ``STAIRS_YIELD`` of the flight's ramp (its
  mean slope, known as surface information, 5.7.4; the whole ramp on
  b2d-5link) over the tread the foot stands on, so the CG descends with the
  ramp whichever tread a step lands on (measured over 10 seeds, judged on
  arrival, with b2d-5link's harder braking: b2d-5link 0 -> 100 %, held-out
  seeds 100-109 0 -> 100 %, 90 % in the reference report with the wider
  integration band; yielding 0.4 of the gradient times the travel
  since each touchdown, as on a slope, it ran down the flight at 0.9 m/s;
  b2d-3link's extensions do not yield there: it cost 30 points);
  uphill, steeper than ``PUSH_SLOPE``, the stance knee does the climb's work
  (a point foot and a passive ankle give no push-off, and each step lifts the
  body by its length times the gradient): from touchdown the hip rises
  parallel to the slope, the leg first no longer than it landed and on the
  slope's line through nominal length ``PUSH_LEAD`` ahead of the foot, until
  it is back at its nominal length, while the swing foot's touchdown point
  is raised ``PUSH_AIM`` times the slope's rise from the stance leg's end
  point to it (seeds 0-19: at 8 deg b2d-5link and b2d-7link climb 14 each,
  held-out seeds 100-119 7 and 15, at 7 deg 13 and 15, at 10 deg 8 and 12;
  with neither, none of 16 seeds climbs 8 deg: the walkers walk down
  backwards or run away; the push alone climbs 8 deg on 8 and 9, 10 deg on
  2 and 1, climbers at 0.7-1.0 m/s for 0.5 landing short of the rising
  ground; the aim slows b2d-5link's backward starters, seeds 4-7 at 8 deg,
  below the speed, 0.23-0.32 m/s); below ``PUSH_SLOPE`` the falling body
  pays the climb, and pushing from 2 deg cost b3d-7link's twin 9 of 16
  walks up 5 deg;
  a swing foot level with the ground; the stance ankle passive;
* extensions (b2d-3link): a loaded one lengthens at most
  ``LOADED_EXTENSION_SPEED`` (a faster stroke under load throws the light body
  into the air);
* in the air (no pad touching, a hop on a stair) the joints are brought to
  rest where they are until a foot lands: with nothing to walk on, the
  walking goals would only spin the legs;
* the stance leg is not servoed: it is swept by the body falling over it
  (5.7), so v = L_step f_step (5.20) follows from the placement.

The servos are desired accelerations of these outputs, critically damped at
``BANDWIDTH``; the joint torques that produce them with the supporting pads
held on the ground are solved from the body's dynamics
(:class:`~bipeds.baselines.computed_torque.ComputedTorque`).  This departs from the
thesis' independent PD torques (eqs 5.21-5.25 with Tables 6.15, 6.17, 6.19):
on PyBullet at the 120 Hz control rate those gains let the 2 m body pitch
forward and fall within 2-4 s on all three bodies (measured), because the
stance hip torque that holds the body also rotates the light stance leg.

The policy senses only through the observation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bipeds.baselines.biped_balance import ObservationLayout
from bipeds.baselines.computed_torque import ComputedTorque, Demand
from bipeds.envs.terrain import Stairs
from bipeds.urdf.bodies import record
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.parameters import EXTENSION_RANGE, GRAVITY, LEG_ROLES, BodyParameters

# rad/s, critically damped; "standing": the centre of mass over the feet in a standing start, slow enough that the
# centre of pressure it asks for stays inside the feet
BANDWIDTH = {"body": 8.0, "swing": 15.0, "knee": 15.0, "foot": 15.0, "extension": 30.0, "standing": 3.0}
DOUBLE_SUPPORT_TIME = 0.1  # s the legs share the load before the rear one lifts
# m: above 0.5 m/s double support ends after this much commanded travel, shorter than DOUBLE_SUPPORT_TIME, as
# human double support shortens with speed (b2d-5link at 1.0 m/s over 4 m: 4 -> 7 of 8 seeds)
DOUBLE_SUPPORT_TRAVEL = 0.05
CLEARANCE = 0.08  # m the swing foot rises above the line from liftoff to touchdown
REACH_DOWN = 0.3  # m per unit of swing phase the foot keeps reaching down after its touchdown point
EXTENSION_SPEED = 1.0  # m/s an extension's stroke goal moves at most
LOADED_EXTENSION_SPEED = 0.1  # m/s at most for an extension whose foot bears weight: faster launches the body
MIN_SPAN = 0.15  # rad, the least stance-leg travel a swing phase is spread over
MAX_SWING_TIME = 0.6  # s within which every swing reaches its touchdown point
MIN_SWING_TIME = 0.2  # s before a swing foot's contact counts as a touchdown
DRAG = 0.05  # m a rear foot still touching slides forward (never back) of where it stood before it counts as lifted
NEUTRAL_FRACTION = 0.6  # of the capture point v sqrt(h / g): a foot there lets the CG vault over it
K_SPEED_INTEGRAL = 0.2  # 1/s, foot placement per m of accumulated speed error (removes the steady offset)
MAX_SPEED_INTEGRAL = 0.5  # m, bound on that accumulated error
# ... accumulated while the speed is within half the command, or within this fraction of the
# Froude speed sqrt(g L) of it (L the leg length): slow commands (0.3 m/s) need the integral most, and
# half of them (0.15 m/s) kept it off while b2d-5link and b2d-7link ran at 0.4-0.55 m/s
INTEGRATION_FROUDE = 0.11
K_SPEED = 0.1  # s, foot placement per m/s of speed error (5.7.2)
MAX_REACH = 0.3  # fraction of the leg length a foot may land ahead of / behind the CG
KNEE_FOLD = 0.9  # rad the swing knee folds at mid-swing
STANCE_KNEE = -0.15  # rad, the stance knee's flexion: slack that lets the rear foot lift
TORQUE_CAP = 2.0  # body weights x leg lengths of torque the walker uses at most per joint (~80 N m on the
#                   5- and 7-link, 30 N m on the 3-link's 0.5 m legs): an inconsistent contact guess cannot fling a leg
MIN_YIELD_SLOPE = 0.035  # rad (2 deg), below which a slope estimate is foothold noise: no yield on level ground
STAIRS_YIELD = 0.75  # of a descending flight's ramp (rise / run) a stance knee's hip follows
MAX_YIELD_KNEE = 1.0  # rad, the most the stance knee flexes when yielding downhill
# of the capture point vm sqrt(h / g), vm the CG's mean speed since the stance foot touched down: no foot
# lands farther ahead, where the body could not vault over it.  The instantaneous speed swells while the
# swing leg is thrown forward (b2d-3link: 0.5 -> 0.9 m/s), and a foot placed for that stopped the body and
# rolled it back (its still-start walk stalled at 6 s); over 20 seeds the 15 walking cells are unchanged (266)
VAULT_LIMIT = 1.0
MIN_VAULT_TIME = 0.05  # s of the step before its mean speed counts
LEAN_PER_SLOPE = 0.5  # rad of forward body lean per rad of uphill slope (6.3.4)
PUSH_SLOPE = math.radians(6.0)  # uphill slope estimate at touchdown above which the stance knee pushes
PUSH_LEAD = 0.2  # m the CG leads the stance foot by when the push's slope line reaches the nominal leg length
PUSH_AIM = 0.5  # of the slope's rise from the stance leg's end to the touchdown point a pushing step aims above it


def tracking(kind: str, reference, value: float, rate: float) -> float:
    """Desired acceleration: the reference's, plus a critically damped servo at ``BANDWIDTH[kind]``."""
    w = BANDWIDTH[kind]
    goal, goal_rate, goal_acceleration = reference
    return goal_acceleration + w * w * (goal - value) + 2 * w * (goal_rate - rate)


@dataclass(frozen=True)
class Leg:
    """A leg's chain for the swing inverse kinematics: hip -> ``upper`` (the thigh, or the whole
    leg of a body with extensions) -> knee -> end point (a pad's centre or the ankle)."""

    upper: str
    upper_length: float
    lower_length: float  # knee to end point, or (no knee) hip to end point at zero extension
    end_link: str
    end_along: float
    knee: str | None
    extension: str | None

    def pose(self, hip, point) -> tuple[float, float]:
        """(upper link's absolute angle, knee angle or extension stroke in m) putting the end at ``point``."""
        dx, dz = point[0] - hip[0], point[1] - hip[1]
        direction = math.atan2(dz, dx)
        if self.knee is None:
            stroke = float(np.clip(math.hypot(dx, dz) - self.lower_length, *EXTENSION_RANGE))
            return direction, stroke
        a, b = self.upper_length, self.lower_length
        r = float(np.clip(math.hypot(dx, dz), abs(a - b) + 1e-3, (a + b) * 0.999))
        knee = self.knee_for(r)
        return direction - math.atan2(b * math.sin(knee), a + b * math.cos(knee)), knee

    def length(self, knee: float) -> float:
        """Hip-to-end distance at a knee angle."""
        a, b = self.upper_length, self.lower_length
        return math.sqrt(a * a + b * b + 2 * a * b * math.cos(knee))

    def knee_for(self, length: float) -> float:
        """The (backward-folding) knee angle giving a hip-to-end distance."""
        a, b = self.upper_length, self.lower_length
        return -math.acos(float(np.clip((length * length - a * a - b * b) / (2 * a * b), -1.0, 1.0)))


def swing_path(s: float, start, end, clearance: float) -> np.ndarray:
    """The swing foot's point at phase ``s``: a cubic from ``start`` to ``end`` in x, lifted by
    ``clearance`` at mid-swing, and past s = 1 still reaching down (a lower tread, a late ground)."""
    c = min(max(s, 0.0), 1.0)
    x = start[0] + (end[0] - start[0]) * c * c * (3 - 2 * c)
    z = start[1] + (end[1] - start[1]) * c + clearance * math.sin(math.pi * c) - REACH_DOWN * max(s - 1.0, 0.0)
    return np.array([x, z])


@dataclass
class Phase:
    """The state machine's memory for one environment."""

    stance: str = "left"
    double: bool = True
    time: float = 0.0
    footholds: list = field(default_factory=list)  # (x, z) of the last two stance feet as double support ended
    lifted: bool = False  # the swing foot has left the ground in this single support
    swing_time: float = 0.0  # s since the swing foot lifted
    stance_angle: float = 0.0  # rad, the stance leg's hip-to-foot angle (forward of vertical) at liftoff
    speed_error_integral: float = 0.0  # m, the integral of (CG speed - command)
    liftoff_point: tuple = (0.0, 0.0)  # (x, z) of the swing leg's end point when its foot lifted
    touchdown_x: float | None = None  # m, the CG's x when the stance foot touched down
    touchdown_time: float = 0.0  # s, when it did
    rear_x: float = 0.0  # m, the rear foot's x when double support ended
    push_from: float | None = None  # m (<= 0), the stance leg's length less nominal at touchdown, when it pushes uphill

    @property
    def swing(self) -> str:
        return "right" if self.stance == "left" else "left"


class WalkingReference:
    """``predict(obs) -> (action, state)``: the walking state machine (module docstring)."""

    def __init__(self, params: BodyParameters, observation_names, torque_joint_names, torque_limits, dt: float,
                 target_speed, stairs: Stairs | None = None, start_time: float | None = None):
        """``start_time``: the first double support's length (s), when it differs from the others (a spatial
        body shifts its weight onto its first stance foot then, :mod:`bipeds.baselines.spatial_walking`)."""
        self.params, self.dt = params, dt
        self.start_time = start_time
        self.target_speed = target_speed  # callable time -> m/s (the task's command)
        # surface information (5.7.4): a flight of stairs' rise adds to the swing foot's lift, its mean slope
        # sets the lean, and going down it a stance knee follows its ramp (its drops come at edges no estimate
        # foresees)
        self.stairs = stairs
        self.clearance = CLEARANCE + (stairs.rise if stairs is not None else 0.0)
        self.layout = ObservationLayout(observation_names)
        self.joint_names, self.n = self.layout.joints, self.layout.n
        self.kin = PlanarKinematics(params, self.joint_names)
        self.torque_joint_names = tuple(torque_joint_names)
        self._limits = np.asarray(torque_limits, dtype=float)
        self._extensions = [s for s in params.segments if s.role == "extension"]
        self.solver = ComputedTorque(params, self.joint_names,
                                     list(self.torque_joint_names) + [s.joint for s in self._extensions])
        # each link's absolute angle is linear in q: its row of unit-rate responses
        zero = np.zeros(self.n)
        self._angle_rows = {s.name: np.array([self.kin.frames(zero, e)[s.name][5] for e in np.eye(self.n)])
                            for s in params.segments}
        self._pads = {side: [pad for pad in params.pads if params.segment(pad.parent).side == side] for side in params.legs}
        self._pad_rows = {side: [self.layout.pads.index(pad.name) for pad in pads]
                          for side, pads in self._pads.items()}
        self._legs = {side: self._leg(side) for side in params.legs}
        self.leg_length = params.leg_length
        self._integration_band = INTEGRATION_FROUDE * math.sqrt(GRAVITY * self.leg_length)
        self._torque_caps = np.minimum(self._limits, TORQUE_CAP * self.kin.total_mass * GRAVITY * self.leg_length)
        self.tuning = record(params.key).walking
        self._brake_gain = K_SPEED if self.tuning.brake_gain is None else self.tuning.brake_gain
        self._stairs_yield = STAIRS_YIELD if self.tuning.stairs_yield is None else self.tuning.stairs_yield
        self.n_actions = len(self.torque_joint_names) + len(self._extensions)
        self.reset()

    def _leg(self, side: str) -> Leg:
        segs = [s for s in self.params.segments if s.side == side and s.role in LEG_ROLES]
        pad = self._pads[side][0]
        knee = f"{side}_knee" if f"{side}_knee" in self.joint_names else None
        extension = next((s for s in self.params.segments if s.role == "extension" and s.side == side), None)
        if knee is None:
            along, _ = self.params.pad_center(pad)  # on the extension, whose origin slides from the leg's end
            reach = along + (self.params.attach_point(extension) if extension else 0.0)
            return Leg(segs[0].name, 0.0, reach, pad.parent, along, None, extension.joint if extension else None)
        thigh, shank = segs[:2]
        has_foot = any(s.parent == shank.name for s in self.params.segments)
        along = shank.length if has_foot else self.params.pad_center(pad)[0]
        return Leg(thigh.name, thigh.length, along, shank.name, along, knee, None)

    @classmethod
    def for_env(cls, env) -> "WalkingReference":
        base = env.unwrapped
        return cls(base.params, base.observation_names, base.torque_joint_names, base.body.torque_limits, base.dt,
                   base.task.command, base.terrain.stairs)

    def reset(self) -> None:
        """Every environment's walk starts again (standing, its first double support)."""
        self._time = 0.0
        self._phase = Phase()
        self._walks = []

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        """One action per observation row; each row (a vector env's environment) walks its own state
        machine, started again where ``episode_start`` says so."""
        obs = np.asarray(observation, dtype=float)
        batch = obs.reshape(-1, obs.shape[-1])
        if len(self._walks) != len(batch):
            self._walks = [(0.0, Phase()) for _ in batch]
        if episode_start is not None:
            for k in np.flatnonzero(np.asarray(episode_start, dtype=bool).reshape(-1)):
                self._walks[k] = (0.0, Phase())
        actions = np.empty((len(batch), self.n_actions), np.float32)
        for k, row in enumerate(batch):
            self._time, self._phase = self._walks[k]
            actions[k] = self._act(row)
            self._walks[k] = (self._time + self.dt, self._phase)
        return (actions if obs.ndim == 2 else actions[0]), state

    def phase(self, row: int) -> Phase:
        """Environment ``row``'s state machine (after its last ``predict``)."""
        return self._walks[row][1]

    # -- the state machine ----------------------------------------------------------
    def _act(self, obs: np.ndarray) -> np.ndarray:
        q, qd, contact = self.layout.split(obs)
        frames = self.kin.frames(q, qd)
        phase = self._phase
        phase.time += self.dt
        phase.swing_time += self.dt
        on_ground = {side: bool(contact[rows].any()) for side, rows in self._pad_rows.items()}
        if not any(on_ground.values()):
            return self._hold(q, qd)
        double_time = self._double_support_time()
        if phase.double and phase.time >= double_time:
            phase.double, phase.time, phase.lifted = False, 0.0, False
            phase.footholds = (phase.footholds + [self._foot(frames, phase.stance)])[-2:]  # settled, loaded
            phase.rear_x = self._foot(frames, phase.swing)[0]
        elif (not phase.double and not phase.lifted
              and (not on_ground[phase.swing] or self._foot(frames, phase.swing)[0] - phase.rear_x > DRAG)):
            phase.lifted, phase.swing_time = True, 0.0
            phase.liftoff_point = self._end_point(frames, phase.swing)
            phase.stance_angle = self._leg_angle(frames, phase.stance)[0]
        elif (not phase.double and phase.lifted and on_ground[phase.swing]
              and (phase.swing_time >= MIN_SWING_TIME or not on_ground[phase.stance])):  # early, if it bears alone
            phase.stance, phase.double, phase.time = phase.swing, True, 0.0
            phase.touchdown_x = float(self.kin.center_of_mass(q, qd)[0][0])
            phase.touchdown_time = self._time
            phase.push_from = self._push_from(frames, phase.stance)
        # while the rear foot touches it is a support whose load ramps to zero (unloading, Fig 5.7)
        rear_down = on_ground[phase.swing] and not phase.lifted
        goals, strokes = self._goals(q, qd, frames, phase, rear_down, on_ground[phase.swing])
        supporting = self.params.legs if rear_down else (phase.stance,)
        supports = [pad for side in supporting for pad, row in zip(self._pads[side], self._pad_rows[side])
                    if contact[row]]
        if self.start_time is not None and phase.double and not phase.footholds:
            # a standing start: the centre of mass held over the feet, both legs as long (the rear knee flexed as
            # the stance one), the load shared as it falls
            goals.append(self._standing_goal(q, qd, frames, contact))
            rear = self._legs[phase.swing]
            if rear.knee is not None:
                goals.append(self._joint_servo("knee", self.joint_names.index(rear.knee), q, qd,
                                               (STANCE_KNEE, 0.0, 0.0)))
            forces = self.solver.solve(q, qd, Demand(goals, supports))
            return np.concatenate([self._torque_action(forces), strokes])
        ramp = max(1.0 - phase.time / double_time, 0.0) if phase.double else 0.0
        share = self.kin.total_mass * GRAVITY * ramp / len(self._pads[phase.swing])
        unloading = {k: share for k, pad in enumerate(supports) if pad in self._pads[phase.swing]}
        # the stance ankle is left passive: the centre of pressure stays under it, inside the foot
        passive = [self.torque_joint_names.index(f"{side}_ankle") for side in (phase.stance,)
                   if f"{side}_ankle" in self.torque_joint_names]
        forces = self.solver.solve(q, qd, Demand(goals, supports, unloading, passive))
        return np.concatenate([self._torque_action(forces), strokes])

    def _standing_goal(self, q, qd, frames, contact):
        """The centre of mass's horizontal acceleration that holds it over the middle of the pads on the
        ground (critically damped at ``BANDWIDTH["standing"]``): a row over qdd and its value."""
        cg, cg_velocity = self.kin.center_of_mass(q, qd)
        row = np.array([(self.kin.center_of_mass(q + 1e-6 * e, qd)[0][0] - cg[0]) / 1e-6 for e in np.eye(self.n)])
        pads = [self.kin.point(frames, pad.parent, *self.params.pad_center(pad))[0]
                for side in self.params.legs for pad, r in zip(self._pads[side], self._pad_rows[side]) if contact[r]]
        middle = float(np.mean(pads)) if pads else float(cg[0])
        return row, tracking("standing", (middle, 0.0, 0.0), float(cg[0]), float(cg_velocity[0]))

    def _double_support_time(self) -> float:
        """DOUBLE_SUPPORT_TIME, or DOUBLE_SUPPORT_TRAVEL at the commanded speed where that is shorter; the
        first one ``start_time`` where that is given."""
        if self.start_time is not None and not self._phase.footholds:
            return self.start_time
        return min(DOUBLE_SUPPORT_TIME, DOUBLE_SUPPORT_TRAVEL / self.target_speed(self._time))

    def _hold(self, q, qd) -> np.ndarray:
        """In the air: the joints brought to rest where they are (no support to walk on)."""
        columns = [self.joint_names.index(joint) for joint in self.torque_joint_names]
        goals = [self._joint_servo("swing", k, q, qd, (q[k], 0.0, 0.0)) for k in columns]
        strokes = [q[self.joint_names.index(seg.joint)] / EXTENSION_RANGE[1] for seg in self._extensions]
        return np.concatenate([self._torque_action(self.solver.solve(q, qd, Demand(goals))), strokes])

    def _torque_action(self, forces: np.ndarray) -> np.ndarray:
        """The solved joint torques within the walker's caps, as actions in [-1, 1]."""
        torques = forces[: len(self.torque_joint_names)]
        return np.clip(torques, -self._torque_caps, self._torque_caps) / self._limits

    def _leg_angle(self, frames, side: str) -> tuple[float, float]:
        """Angle (forward of the downward vertical) and rate of ``side``'s hip-to-foot line."""
        hx, hz, _, hvx, hvz, _ = frames[self._legs[side].upper]
        points = [self.kin.point(frames, pad.parent, *self.params.pad_center(pad)) for pad in self._pads[side]]
        fx, fz, fvx, fvz = np.mean(points, axis=0)
        a, b, a_rate, b_rate = fx - hx, hz - fz, fvx - hvx, hvz - fvz
        return math.atan2(a, b), (b * a_rate - a * b_rate) / (a * a + b * b)

    def _end_point(self, frames, side: str) -> tuple[float, float]:
        leg = self._legs[side]
        return self.kin.point(frames, leg.end_link, leg.end_along)[:2]

    def _foot(self, frames, side: str) -> tuple[float, float]:
        """Position of ``side``'s foot: its pads' mean."""
        points = [self.kin.point(frames, pad.parent, *self.params.pad_center(pad))[:2] for pad in self._pads[side]]
        return tuple(np.mean(points, axis=0))

    def slope_estimate(self) -> float:
        """Ground slope (rad) between the last two footholds, whichever lies ahead."""
        if len(self._phase.footholds) < 2:
            return 0.0
        (x0, z0), (x1, z1) = self._phase.footholds
        return math.atan((z1 - z0) / (x1 - x0)) if abs(x1 - x0) > 0.05 else 0.0

    def _goals(self, q, qd, frames, phase: Phase, rear_down: bool, swing_down: bool):
        """Desired output accelerations ``[(row, y_dd*)]`` and the extension strokes."""
        stance, swing = phase.stance, phase.swing
        cg, cg_velocity = self.kin.center_of_mass(q, qd)
        speed, target = float(cg_velocity[0]), self.target_speed(self._time)
        stance_foot = self._foot(frames, stance)
        height = max(float(cg[1]) - stance_foot[1], 0.1)
        # integrating only near the command: no wind-up while starting
        error, band = speed - target, max(0.5 * target, self._integration_band)
        if abs(error) >= band:  # outside the band: held, or on an unwinding body run back at the band's rate
            error = math.copysign(band, error) if self.tuning.unwinds and phase.speed_error_integral * error < 0 else 0.0
        phase.speed_error_integral = float(np.clip(phase.speed_error_integral + error * self.dt,
                                                   -MAX_SPEED_INTEGRAL, MAX_SPEED_INTEGRAL))
        gain = self._brake_gain if speed > target else K_SPEED
        reach = (NEUTRAL_FRACTION * speed * math.sqrt(height / GRAVITY) + gain * (speed - target)
                 + K_SPEED_INTEGRAL * phase.speed_error_integral)
        reach = float(np.clip(reach, -MAX_REACH * self.leg_length, MAX_REACH * self.leg_length))
        elapsed = self._time - phase.touchdown_time
        if phase.touchdown_x is not None and elapsed > MIN_VAULT_TIME:  # never beyond what the step can vault
            mean_speed = (float(cg[0]) - phase.touchdown_x) / elapsed
            reach = min(reach, VAULT_LIMIT * max(mean_speed, 0.0) * math.sqrt(height / GRAVITY))
        hip = frames[self._legs[swing].upper][:2]
        slope = self.slope_estimate()
        pushing = self.stairs is None and phase.push_from is not None and slope > MIN_YIELD_SLOPE
        end = self._end_point(frames, stance)
        landing_x = float(cg[0]) + reach
        # a climbing step aims its foot part way up the rising ground
        rise = PUSH_AIM * math.tan(slope) * (landing_x - end[0]) if pushing else 0.0
        touchdown = (landing_x, end[1] + rise)
        touchdown_angle = math.atan2(touchdown[0] - hip[0], hip[1] - touchdown[1])  # forward of vertical
        # on stairs the footholds read a level tread or a step by turns: the body leans to the flight's mean slope
        lean_slope = self.stairs.mean_slope if self.stairs is not None else slope
        if self.stairs is None and not self.tuning.leans_back:
            lean_slope = max(lean_slope, -MIN_YIELD_SLOPE)
        goals = [self._servo("body", "torso", frames, (math.pi / 2 - LEAN_PER_SLOPE * lean_slope, 0.0, 0.0))]
        swinging = not (phase.double or rear_down)
        stance_leg = self._legs[stance]
        if self.stairs is not None:
            sink, sink_rate = self._stairs_sink(float(cg[0]), speed, stance_foot[0], stance_leg.knee is not None)
        elif pushing:
            sink, sink_rate = self._uphill_push(phase, float(cg[0]), speed, stance_foot[0], slope)
        else:
            sink, sink_rate = self._downhill_sink(phase, float(cg[0]), speed, slope)
        strokes = {seg.joint: 0.0 for seg in self._extensions}
        if swinging:
            # the swing phase s runs 0 -> 1 as the stance leg turns from its liftoff angle to the mirror
            # of the touchdown angle: the swing foot keeps pace with the body, whatever the speed
            angle, rate = self._leg_angle(frames, stance)
            span = max(phase.stance_angle + touchdown_angle, MIN_SPAN)
            progress, progress_rate = (phase.stance_angle - angle) / span, -rate / span
            if phase.swing_time / MAX_SWING_TIME > progress:  # a slow or backward body: the clock paces it
                progress, progress_rate = phase.swing_time / MAX_SWING_TIME, 1.0 / MAX_SWING_TIME
            leg = self._legs[swing]
            now = leg.pose(hip, swing_path(progress, phase.liftoff_point, touchdown, self.clearance))
            ahead = leg.pose(hip, swing_path(progress + 1e-3, phase.liftoff_point, touchdown, self.clearance))
            rates = [(b - a) / 1e-3 * progress_rate for a, b in zip(now, ahead)]
            goals.append(self._servo("swing", leg.upper, frames, (now[0], rates[0], 0.0)))
            if leg.knee is not None:
                goals.append(self._joint_servo("knee", self.joint_names.index(leg.knee), q, qd,
                                               (now[1], rates[1], 0.0)))
            else:  # an extension touching down does not push on: its servo would launch the body
                column = self.joint_names.index(leg.extension)
                strokes[leg.extension] = min(now[1], q[column]) if swing_down else now[1]
        if stance_leg.extension is not None:
            strokes[stance_leg.extension] = max(sink, EXTENSION_RANGE[0])
        if stance_leg.knee is not None:  # slightly flexed
            length = stance_leg.length(STANCE_KNEE) + sink
            if length < stance_leg.length(-MAX_YIELD_KNEE):
                length, sink_rate = stance_leg.length(-MAX_YIELD_KNEE), 0.0
            knee = stance_leg.knee_for(length)
            knee_rate = (stance_leg.knee_for(length + 1e-4) - knee) / 1e-4 * sink_rate
            goals.append(self._joint_servo("knee", self.joint_names.index(stance_leg.knee), q, qd,
                                           (knee, knee_rate, 0.0)))
        rear = self._legs[swing]
        if rear_down and not phase.double:  # lifting the unloaded rear foot: knee folded, extension retracted
            if rear.knee is not None:
                goals.append(self._joint_servo("knee", self.joint_names.index(rear.knee), q, qd, (-KNEE_FOLD, 0.0, 0.0)))
            else:
                strokes[rear.extension] = EXTENSION_RANGE[0]
        if f"{swing}_foot" in frames and not phase.double:  # the swing foot level with the ground
            goals.append(self._servo("foot", f"{swing}_foot", frames, (slope, 0.0, 0.0)))
        loaded = {self._legs[stance].extension, self._legs[swing].extension if phase.double else None}
        for joint, stroke in strokes.items():  # slewed: a loaded extension snapping shut would kick the body
            column = self.joint_names.index(joint)
            step = (LOADED_EXTENSION_SPEED if joint in loaded else EXTENSION_SPEED) * self.dt
            strokes[joint] = float(np.clip(stroke, q[column] - step, q[column] + step))
            goals.append(self._joint_servo("extension", column, q, qd, (strokes[joint], 0.0, 0.0)))
        return goals, np.array([stroke / EXTENSION_RANGE[1] for stroke in strokes.values()])

    def _downhill_sink(self, phase: Phase, cg_x: float, speed: float, slope: float) -> tuple[float, float]:
        """How far (m, and at what rate) the stance leg yields below its nominal length downhill: the
        CG's travel since touchdown times the slope's gradient (module docstring)."""
        travelled = cg_x - phase.touchdown_x if phase.touchdown_x is not None else 0.0
        if travelled <= 0.0 or slope > -MIN_YIELD_SLOPE:
            return 0.0, 0.0
        gradient = math.tan(slope)
        return gradient * travelled, gradient * speed

    def _push_from(self, frames, stance: str) -> float | None:
        """At a touchdown: how much shorter than nominal (m, <= 0) the new stance leg landed, where its knee
        pushes uphill (a slope estimate steeper than ``PUSH_SLOPE``); None where it does not."""
        leg = self._legs[stance]
        if leg.knee is None or self.slope_estimate() <= PUSH_SLOPE:
            return None
        hip, end = frames[leg.upper][:2], self._end_point(frames, stance)
        return min(math.hypot(end[0] - hip[0], end[1] - hip[1]) - leg.length(STANCE_KNEE), 0.0)

    def _uphill_push(self, phase: Phase, cg_x: float, speed: float, foot_x: float, slope: float) -> tuple[float, float]:
        """How far (m, and at what rate) the pushing stance leg stays below its nominal length uphill: the hip
        rises parallel to the slope from touchdown, never longer than the leg landed and on the slope's line
        through nominal length ``PUSH_LEAD`` ahead of the foot, until the leg is back at nominal."""
        gradient = math.tan(slope)
        line = gradient * (cg_x - foot_x - PUSH_LEAD)
        landed = phase.push_from + gradient * max(cg_x - phase.touchdown_x, 0.0)
        sink = min(line, landed)
        return (sink, gradient * speed) if sink < 0.0 else (0.0, 0.0)

    def _stairs_sink(self, cg_x: float, speed: float, foot_x: float, knee: bool) -> tuple[float, float]:
        """Down a flight, how far (m, and at what rate) a stance knee yields below its nominal length: the
        hip rides the flight's ramp, ``rise`` per ``run`` from a tread before the first edge down to the
        last one (never above a tread), over the tread the stance foot stands on.  The CG then descends
        with the mean slope whichever tread each step lands on, and the knees take up the drop."""
        flight = self.stairs
        if flight.direction != "down" or not knee:
            return 0.0, 0.0
        gradient = flight.rise / flight.run
        top, bottom = flight.start - flight.run, flight.edges[-1]
        ramp = -gradient * (min(max(cg_x, top), bottom) - top)
        sink = self._stairs_yield * (ramp - flight.height(foot_x))
        if sink >= 0.0:
            return 0.0, 0.0
        return sink, (-self._stairs_yield * gradient * speed if top < cg_x < bottom else 0.0)

    def _servo(self, kind: str, link: str, frames, reference):
        """Goal for ``link``'s absolute angle tracking ``reference`` = (angle, rate, acceleration)."""
        return self._angle_rows[link], tracking(kind, reference, frames[link][2], frames[link][5])

    def _joint_servo(self, kind: str, column: int, q, qd, reference):
        row = np.zeros(self.n)
        row[column] = 1.0
        return row, tracking(kind, reference, q[column], qd[column])
