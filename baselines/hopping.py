"""The monopeds' hopping reference: Raibert's three-part controller (the thesis' ref [111]).

Raibert's hopping machines separate running into three parts that act
almost independently; here each acts on the *virtual leg* from the hip to
the foot (the pad, or the ankle of a foot with heel and toe pads):

* **hopping height**: the thrust in stance delivers the energy of the
  commanded apex (the centre of mass ``HOP_HEIGHT`` above its liftoff
  height, corrected hop by hop by the apex measured).  The 2-link body's
  kinematic extension (Raibert's telescoping leg) holds its touchdown
  stroke through the compression, where the pad's compliance takes the
  landing, and extends at the liftoff speed of that apex after the deepest
  compression.  A jointed leg is a spring-damper along itself made by its
  knee (virtual work in the leg's length and angle: the knee gives
  F dL/dknee, and its share of the hip's turn of the leg, so that the
  attitude torque does not push along the leg too) whose rest length rises
  after the deepest compression by what returns that energy; it crouches
  from standing before the first hop, pulling a straight knee off its dead
  point to the thesis' side;
* **forward speed**: in flight the hip swings the leg so that the foot
  lands ``v T_s / 2 + K_v (v - v_d)`` ahead of the centre of mass (the
  neutral point of a stance of duration ``T_s``, the last one measured,
  plus a speed-error term, plus ``DRIFT_GAIN`` times the speed error's
  integral), and the leg is brought to its touchdown length.  On stairs a
  telescoping leg's touchdown, predicted from the centre of mass's
  ballistic flight to the tread under it, is moved to the nearer side of a
  stair edge it would land within ``EDGE_CLEARANCE`` (beyond the pad) of
  (m2d-2link up the default flight: seeds 0-19 16 -> 20, held-out seeds
  100-119 17 -> 19).  The jointed legs keep their placement: on m2d-3link it
  measures as noise (held out, up 18 -> 17, down 15 -> 18), and m2d-4link's
  0.34 m foot leaves a 0.1 m window per 0.5 m tread (up 12 -> 6 of 20 with
  the ankle kept clear, none with the whole foot);
* **body attitude**: in stance the hip torque is a PD on the body pitch
  (upright, on a slope too) and on the whole body's spin about its centre
  of mass, so that it leaves the ground without one; a foot is kept
  parallel to the ground (the terrain's mean slope).

Every gain follows from the body's parameters (total mass ``m``, leg length
``L``, the inertias the joints drive): the spring holds the body with a
static sag of ``SAG`` L, the flight servos have natural frequency
``FLIGHT_FREQUENCY`` on the inertia they drive (1 / (M^-1)_jj), the attitude
PD ``ATTITUDE_FREQUENCY`` on the body's inertia about the hip, and
``K_v = SPEED_GAIN sqrt(L / g)``.  A ``stop_time`` in the task hands over to
the monoped's landing and balance reference (5.6.2, 5.8) in the flight after
it, which lands and balances.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bipeds.baselines.lqr import balance_gains
from bipeds.baselines.monoped import MonopedReference
from bipeds.envs.terrain import Stairs
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.parameters import EXTENSION_RANGE, GRAVITY, BodyParameters

HOP_HEIGHT = 0.08  # of L: the centre of mass's rise above its liftoff height at the flight's apex
HEIGHT_CORRECTION = 0.5  # of each hop's apex error added to the next hop's commanded apex
SAG = 0.015  # of L: the stance spring's static compression under the body's weight
STANCE_DAMPING = 0.1  # damping ratio of the stance spring while it compresses
TOUCHDOWN_MARGIN = 0.1  # of L: a jointed virtual leg lands this much shorter than straight
LIFTOFF_MARGIN = 0.03  # of L: a jointed leg's thrust ends this much shorter than straight
TOUCHDOWN_STROKE = 0.0  # m: the kinematic extension lands unextended (its travel is for the thrust)
THRUST_RAMP = 0.03  # s over which the kinematic thrust reaches its speed
FLIGHT_FREQUENCY = 30.0  # rad/s, the flight servos (leg angle and length critically damped; the foot's)
FLIGHT_DAMPING = 0.8  # the foot servo's damping ratio
ATTITUDE_FREQUENCY = 12.0  # rad/s, the stance PD on the body pitch
ATTITUDE_DAMPING = 1.0
SPEED_GAIN = 0.5  # K_v in sqrt(L / g)
# the speed the placement aims at follows the command at most this fast (g): a jointed leg started at once
# towards 1 m/s from standing tips over
ACCELERATION = 0.05
# the placement also answers the integral of the speed error (the distance run ahead of or behind the
# command): a bias of the stance (the attitude torque's push on the ground) leaves plain Raibert placement
# a steady speed error, 0.1 m/s hopping in place on m2d-3link
DRIFT_GAIN = 0.1  # m of foot placement per m of drift
MAX_DRIFT = 0.5  # m of drift answered at most
DRIFT_BAND = 0.2  # m/s: the speed error is integrated only while within this of the command
MAX_LEG_ANGLE = 0.6  # rad from vertical the flight servo swings the virtual leg to, at most
CROUCH_TOLERANCE = 0.02  # m and m/s: the crouch before the first hop ends this near its depth, this still
KNEE_BEND = -1.0  # a straight knee crouches to negative angles, like the thesis' drop poses (Tables 6.4, 6.6)
CROUCH_LEVER = 0.025  # of L: the crouch's least leg shortening per radian of knee (a 0.1 rad bend's)
MIN_FLIGHT = 0.03  # s: a contact gap shorter than this is a bounce, not a flight
EDGE_CLEARANCE = 0.06  # m beyond the pad: a telescoping leg's touchdown kept this far from a stair's edge


@dataclass
class HopState:
    """One environment's place in the hop."""

    phase: str = "start"  # "start" (crouching from standing), "compression", "thrust", "flight", "landing"
    time: float = 0.0
    phase_time: float = 0.0
    stance_start: float = 0.0  # s, when the present (or last) stance began
    stance_duration: float | None = None  # s, the last stance's
    rest_length: float = 0.0  # m, a jointed leg's spring rest length (raised for the thrust)
    apex: float = 0.0  # m, the commanded apex (HOP_HEIGHT L, corrected by the apexes measured)
    liftoff_height: float = 0.0  # m, the centre of mass's height at the last liftoff
    highest: float = -math.inf  # m, the centre of mass's highest point in this flight
    goal_speed: float = 0.0  # m/s, the command reached at ACCELERATION from the last one
    share: float = 1.0  # of the command, along the plane the hop is seen in (a spatial twin's: its heading's cosine)
    drift: float = 0.0  # m, the integral of the speed error (centre-of-mass speed minus goal)
    lander: MonopedReference | None = None  # the landing and balance reference, from a stop on


class HoppingReference:
    """``predict(obs) -> (action, state)``: Raibert's hopping controller (module docstring).

    ``command`` is the task's commanded speed (a function of time), ``ground_slope`` the terrain's
    slope (rad; a flight of stairs' mean slope) that a foot lands parallel to, ``stop_time`` when to
    land and balance (None: never), ``stairs`` the flight a telescoping leg's touchdowns keep clear of the
    edges of (the terrain's surface information, as in the walking reference).
    """

    def __init__(self, params: BodyParameters, observation_names, torque_joint_names, torque_limits, dt: float,
                 command, ground_slope: float = 0.0, stop_time: float | None = None, stairs: Stairs | None = None):
        self.params, self.dt = params, dt
        self.command = command
        self.slope = ground_slope
        self.stairs = stairs
        self.stop_time = stop_time
        self.joint_names = tuple(n[2:] for n in observation_names if n.startswith("q_"))
        self.n = len(self.joint_names)
        self.kin = PlanarKinematics(params, self.joint_names)
        self.torque_joint_names = tuple(torque_joint_names)
        self.limits = np.asarray(torque_limits, dtype=float)
        self.n_actions = len(self.torque_joint_names) + sum(s.kind == "prismatic" for s in params.segments)
        self._observation_names = tuple(observation_names)
        if stop_time is not None:  # the landing a stop hands over to must have its design
            balance_gains(params, dt, None)  # the call MonopedReference makes, so the cache serves it
        self.mass, self.leg = self.kin.total_mass, params.leg_length
        self.stiffness = self.mass * GRAVITY / (SAG * self.leg)
        self.omega = math.sqrt(self.stiffness / self.mass)
        self.speed_gain = SPEED_GAIN * math.sqrt(self.leg / GRAVITY)
        roles = {s.role: s for s in params.segments}
        self.extension = roles.get("extension")
        self.foot = roles.get("foot")
        if self.foot is not None:
            self.tip = (roles["shank"].name, roles["shank"].length)  # the ankle
        else:
            pad = params.pads[0]
            self.tip = (pad.parent, params.pad_center(pad)[0] + pad.radius)
        self._columns = {j: k for k, j in enumerate(self.joint_names)}
        self._rows = {j: k for k, j in enumerate(self.torque_joint_names)}
        standing = self.kin.joint_vector(0.0, 0.0, {})
        straight = self._leg_length(standing)
        self.touchdown_length = straight - (0.0 if self.extension else TOUCHDOWN_MARGIN * self.leg)
        self.liftoff_length = straight - LIFTOFF_MARGIN * self.leg  # where a jointed leg's thrust ends
        if self.foot is not None:  # the foot's servo drives the inertia its ankle sees, the rest of the body free
            ankle = self._columns["ankle"]
            self._foot_servo = self._pd(1.0 / np.linalg.inv(self.kin.mass_matrix(standing))[ankle, ankle],
                                        FLIGHT_FREQUENCY, FLIGHT_DAMPING)
        torso = params.segments[0]
        self._attitude = self._pd(torso.inertia + torso.mass * torso.com**2, ATTITUDE_FREQUENCY, ATTITUDE_DAMPING)
        self._hops: list[HopState] = []

    @staticmethod
    def _pd(inertia: float, frequency: float, damping: float) -> tuple[float, float]:
        return inertia * frequency**2, 2.0 * damping * frequency * inertia

    @classmethod
    def for_env(cls, env) -> "HoppingReference":
        base = env.unwrapped
        terrain = base.terrain
        return cls(base.params, base.observation_names, base.torque_joint_names, base.body.torque_limits, base.dt,
                   base.task.command, terrain.mean_slope, base.task.stop_time, terrain.stairs)

    def reset(self) -> None:
        """Every environment's hop starts again from standing."""
        self._hops = []

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True, shares=None):
        """One action per observation row; each row (a vector env's environment) hops on its own state,
        started again where ``episode_start`` says so; ``shares``: per row, the share of the command along
        the plane the row is seen in (default 1)."""
        obs = np.asarray(observation, dtype=float)
        batch = obs.reshape(-1, obs.shape[-1])
        if len(self._hops) != len(batch):
            self._hops = [self._new_hop() for _ in batch]
        if episode_start is not None:
            for k in np.flatnonzero(np.asarray(episode_start, dtype=bool).reshape(-1)):
                self._hops[k] = self._new_hop()
        actions = np.empty((len(batch), self.n_actions), np.float32)
        for k, row in enumerate(batch):
            if shares is not None:
                self._hops[k].share = float(shares[k])
            actions[k] = self._act(row, self._hops[k])
        return (actions if obs.ndim == 2 else actions[0]), state

    def phase(self, row: int) -> HopState:
        """Where environment ``row`` of the last batch is in its hop."""
        return self._hops[row]

    def lands(self, row: int, rows: int) -> bool:
        """Whether environment ``row`` of a batch of ``rows`` lands at its next step: it has handed over to the
        landing of a stop, or hands over in this flight (a new batch starts from standing)."""
        if len(self._hops) != rows:
            return False
        hop = self._hops[row]
        return hop.phase == "landing" or (hop.phase == "flight" and self.stop_time is not None
                                          and hop.time + self.dt >= self.stop_time)

    def stance_time(self, hop: HopState) -> float:
        """The stance duration (s) a placement assumes: the last one measured, else the spring's half period."""
        return hop.stance_duration if hop.stance_duration else math.pi / self.omega

    def _new_hop(self) -> HopState:
        return HopState(apex=HOP_HEIGHT * self.leg)

    # -- geometry -------------------------------------------------------------------
    def _tip(self, frames) -> tuple[float, float, float, float]:
        return self.kin.point(frames, *self.tip)

    def _leg_length(self, q: np.ndarray) -> float:
        x, z, _, _ = self._tip(self.kin.frames(q))
        return math.hypot(x - q[0], z - q[1])

    def _virtual_leg(self, frames, q, qd) -> tuple[float, float, float, float, float]:
        """Length (m), its rate, angle from vertical (rad, foot ahead positive), its rate, and the length's
        rate were the foot at rest (the hip's velocity along the leg), from the ``frames`` of (q, qd)."""
        x, z, vx, vz = self._tip(frames)
        dx, dz, dvx, dvz = x - q[0], z - q[1], vx - qd[0], vz - qd[1]
        length = math.hypot(dx, dz)
        return (length, (dx * dvx + dz * dvz) / length, math.atan2(dx, -dz), (-dz * dvx + dx * dvz) / length**2,
                -(dx * qd[0] + dz * qd[1]) / length)

    def _spin(self, q, qd) -> float:
        """The body's pitch rate that the angular momentum about the centre of mass amounts to: it is the
        body's rate at which the whole body leaves the ground without spin, the rest of it moving as it
        does now, so the attitude PD damps it instead of the body's own rate."""
        row = self.kin.angular_momentum_row(q)
        return float(row @ qd) / row[self._columns["root_pitch"]]

    # -- the controller ----------------------------------------------------------------
    def _act(self, obs: np.ndarray, hop: HopState) -> np.ndarray:
        q, qd, contact = obs[: self.n], obs[self.n: 2 * self.n], obs[2 * self.n:] > 0.5
        hop.time += self.dt
        hop.phase_time += self.dt
        if hop.phase != "landing":
            cg, cg_velocity = self.kin.center_of_mass(q, qd)
            step = ACCELERATION * GRAVITY * self.dt
            hop.goal_speed += max(-step, min(step, self.command(hop.time) - hop.goal_speed))
            error = float(cg_velocity[0]) - hop.share * hop.goal_speed
            if hop.phase != "start" and abs(error) <= DRIFT_BAND:  # no wind-up while starting or changing speed
                hop.drift += error * self.dt
            frames = self.kin.frames(q, qd)
            leg = self._virtual_leg(frames, q, qd)
            self._advance(hop, bool(contact.any()), leg[0], leg[4], float(cg[1]))
        if hop.phase == "landing":
            return hop.lander.predict(obs)[0]
        torques = np.zeros(len(self.torque_joint_names))
        if hop.phase == "flight":
            self._flight_leg(q, leg, self._placement(q, cg, cg_velocity, hop), torques)
            stroke = TOUCHDOWN_STROKE
        else:
            kp, kd = self._attitude
            pitch = self._columns["root_pitch"]
            torques[self._rows["hip"]] = kp * q[pitch] + kd * self._spin(q, qd)
            stroke = self._stance_leg(q, hop, leg, torques)
        if self.foot is not None:  # the foot kept parallel to the ground, in flight and in stance
            kp, kd = self._foot_servo
            _, _, foot_angle, _, _, foot_rate = frames[self.foot.name]
            torques[self._rows["ankle"]] = kp * (self.slope - foot_angle) - kd * foot_rate
        action = np.zeros(self.n_actions)
        action[: len(torques)] = np.clip(torques / self.limits, -1.0, 1.0)
        if self.extension is not None:
            low, high = EXTENSION_RANGE
            action[-1] = stroke / high if stroke >= 0 else -stroke / low
        return action

    def _advance(self, hop: HopState, on_ground: bool, length: float, pinned_rate: float, height: float) -> None:
        """The phase transitions of the hop (``pinned_rate``: the virtual leg's rate of change were its foot
        at rest, as it is from touchdown on; ``height``: the centre of mass's)."""
        def enter(phase):
            hop.phase, hop.phase_time = phase, 0.0

        stopping = self.stop_time is not None and hop.time >= self.stop_time
        if hop.phase == "start" and (self.extension is not None or (
                length <= self._bottom_length() + CROUCH_TOLERANCE and pinned_rate >= -CROUCH_TOLERANCE)):
            hop.rest_length = self._thrust_length(length, hop.apex)
            hop.stance_start = hop.time
            enter("thrust")
        elif hop.phase in ("compression", "thrust") and not on_ground:
            if hop.phase == "thrust" or hop.phase_time >= MIN_FLIGHT:
                hop.stance_duration = hop.time - hop.stance_start
                hop.liftoff_height, hop.highest = height, height
                enter("flight")
        elif hop.phase == "flight" and stopping:
            enter("landing")
            hop.lander = MonopedReference(self.params, self._observation_names, self.torque_joint_names,
                                          self.limits, self.dt)
        elif hop.phase == "flight" and on_ground:
            rise = hop.highest - hop.liftoff_height  # the flight's apex corrects the next one's
            hop.apex = max(hop.apex + HEIGHT_CORRECTION * (HOP_HEIGHT * self.leg - rise), 0.0)
            hop.stance_start = hop.time
            hop.rest_length = self.touchdown_length
            enter("compression")
        elif hop.phase == "flight":
            hop.highest = max(hop.highest, height)
        elif hop.phase == "compression" and pinned_rate >= 0.0:
            hop.rest_length = self._thrust_length(length, hop.apex)
            enter("thrust")

    def _bottom_length(self) -> float:
        """Where the spring's compression ends when the body lands from the commanded apex (no losses)."""
        sag = GRAVITY / self.omega**2
        return self.touchdown_length - sag - math.sqrt(2 * GRAVITY * HOP_HEIGHT * self.leg / self.omega**2 + sag**2)

    def _thrust_length(self, bottom: float, apex: float) -> float:
        """The spring's rest length for the thrust from ``bottom``: it returns what lifts the body to the
        liftoff length with the speed of an ``apex`` m rise (vertical leg, no losses)."""
        stroke = max(self.liftoff_length - bottom, 1e-3)
        work = self.mass * GRAVITY * (stroke + apex)
        return 0.5 * (bottom + self.liftoff_length) + work / (self.stiffness * stroke)

    def _stance_leg(self, q, hop: HopState, leg: tuple, torques) -> float:
        """The stance leg (``leg``: the virtual leg's figures): a jointed one's knee torque (into ``torques``),
        or the kinematic extension's stroke (m, returned)."""
        length, _, angle, _, rate = leg
        if self.extension is not None:
            stroke = q[self._columns[self.extension.joint]]
            if hop.phase == "thrust":
                speed = math.sqrt(2.0 * GRAVITY * hop.apex) / max(math.cos(angle), 0.5)
                stroke += speed * min(1.0, (hop.phase_time + self.dt) / THRUST_RAMP) * self.dt
                return min(stroke, EXTENSION_RANGE[1])
            return stroke
        if hop.phase == "start":  # crouch from standing: the body's weight, and a critically damped spring
            force = self.mass * GRAVITY + self.stiffness * (self._bottom_length() - length) - (
                2.0 * self.omega * self.mass * rate)
        else:
            damping = 2.0 * STANCE_DAMPING * self.omega * self.mass if hop.phase == "compression" else 0.0
            force = self.stiffness * (hop.rest_length - length) - damping * rate
        if hop.phase == "thrust" and length >= self.liftoff_length:
            force = 0.0  # the thrust ends short of the straight knee
        (angle_by_hip, _), (angle_by_knee, length_by_knee) = self._polar_jacobian(q, ("hip", "knee"))
        hip = self._rows["hip"]
        torques[hip] = float(np.clip(torques[hip], -self.limits[hip], self.limits[hip]))
        # virtual work in the leg's (length, angle): the hip's torque is a turn of the leg about the hip, and
        # the knee gives its share of that turn too, or the attitude torque would also push along the leg
        turn = torques[hip] / angle_by_hip
        if hop.phase == "start" and KNEE_BEND * length_by_knee > -CROUCH_LEVER * self.leg:
            # the crouch pulls a straight knee off its dead point, to the side it bends to
            length_by_knee = -KNEE_BEND * CROUCH_LEVER * self.leg
        else:
            force = max(force, 0.0)
        torques[self._rows["knee"]] = force * length_by_knee + turn * angle_by_knee
        return 0.0

    def _polar_jacobian(self, q, joints) -> list[tuple[float, float]]:
        """The virtual leg's (angle, length) rates per unit rate of each of ``joints``, the body held: the
        leg's figures on the frames of every unit rate at once (``velocity_jacobians``)."""
        _, length_rows, _, angle_rows, _ = self._virtual_leg(self.kin.velocity_jacobians(q), q, np.eye(len(q)))
        return [(angle_rows[self._columns[joint]], length_rows[self._columns[joint]]) for joint in joints]

    def _flight_leg(self, q, leg: tuple, angle_goal: float, torques) -> None:
        """In flight the virtual leg is servoed to ``angle_goal`` and (a jointed one) to its touchdown
        length: critically damped goals for the leg's angle and length at ``FLIGHT_FREQUENCY``, turned
        into hip (and knee) accelerations through the leg's Jacobian and into torques through the free
        body's mass matrix, so that the swing does not throw the other joint (or the body) about."""
        length, length_rate, angle, angle_rate, _ = leg
        omega = FLIGHT_FREQUENCY
        wanted = [omega**2 * (angle_goal - angle) - 2.0 * omega * angle_rate]
        joints = ["hip"]
        if self.extension is None:
            wanted.append(omega**2 * (self.touchdown_length - length) - 2.0 * omega * length_rate)
            joints.append("knee")
        jacobian = np.array(self._polar_jacobian(q, joints)).T[: len(joints)]
        accelerations = np.linalg.solve(jacobian, wanted)
        inverse = np.linalg.inv(self.kin.mass_matrix(q))
        rows = [self._columns[j] for j in self.torque_joint_names]
        # torques on every actuated joint that give these joints the accelerations and the others none
        goal = np.zeros(len(rows))
        for joint, acceleration in zip(joints, accelerations):
            goal[self.torque_joint_names.index(joint)] = acceleration
        solved = np.linalg.solve(inverse[np.ix_(rows, rows)], goal)
        for joint in joints:
            torques[self._rows[joint]] = solved[self._rows[joint]]

    def _placement(self, q, cg, cg_velocity, hop: HopState) -> float:
        """The virtual leg's touchdown angle: the foot ``v T_s / 2 + K_v (v - v_d)`` ahead of the CG."""
        speed = float(cg_velocity[0])
        ahead = (speed * self.stance_time(hop) / 2.0 + self.speed_gain * (speed - hop.share * hop.goal_speed)
                 + DRIFT_GAIN * max(-MAX_DRIFT, min(MAX_DRIFT, hop.drift)))
        if self.stairs is not None and self.extension is not None:
            foot = self._touchdown_x(cg, cg_velocity, ahead)
            ahead += self._clear_of_edges(foot) - foot
        reach = (ahead + float(cg[0]) - float(q[0])) / self.touchdown_length
        return math.asin(max(-math.sin(MAX_LEG_ANGLE), min(math.sin(MAX_LEG_ANGLE), reach)))

    def _touchdown_x(self, cg, cg_velocity, ahead: float) -> float:
        """Where a foot placed ``ahead`` of the centre of mass lands (m along x): the centre of mass's
        ballistic flight down to the touchdown length above the tread under the foot (the tread found in
        two passes)."""
        x, z, vx, vz = float(cg[0]), float(cg[1]), float(cg_velocity[0]), float(cg_velocity[1])
        foot = x + ahead
        for _ in range(2):
            drop = z - self.stairs.height(foot) - self.touchdown_length
            fall = (vz + math.sqrt(max(vz * vz + 2.0 * GRAVITY * drop, 0.0))) / GRAVITY
            foot = x + vx * fall + ahead
        return foot

    def _clear_of_edges(self, foot: float) -> float:
        """``foot`` (m along x) moved to the nearer side of a stair edge whose ``EDGE_CLEARANCE`` (beyond the
        pad) it lies within."""
        keep = self.params.pads[0].radius + EDGE_CLEARANCE
        for edge in self.stairs.edges:
            if abs(foot - edge) < keep:
                return edge - keep if foot < edge else edge + keep
        return foot
