"""The monopeds' reference policy: landing foot placement, then LQR balance (6.1).

In flight the leg is servoed (PD) so the foot meets the ground where the
foot-placement solve of 5.6.2 says the landing ends balanced, the body link
as near upright as the conserved angular momentum allows and the foot level;
once a pad touches, the pinned-foot LQR of 5.8
(:mod:`bipeds.baselines.lqr`) balances the body.  The policy is model-based
(it knows the body's parameter table) but senses only through the
observation: joint positions, velocities and pad contact flags.
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.baselines.landing import time_to_ground, touchdown_angle
from bipeds.baselines.lqr import balance_gains
from bipeds.baselines.servo import MAX_FLIGHT_FREQUENCY, SETTLE, settling_accelerations
from bipeds.urdf.bodies import RECORDS
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.parameters import GRAVITY, BodyParameters

FLIGHT_FREQUENCY = 15.0  # rad/s, natural frequency of the flight-phase PD servos (in a long flight)
FLIGHT_DAMPING = 0.8  # damping ratio of the flight-phase PD servos
# A flight shorter than SETTLE / FLIGHT_FREQUENCY (0.8 s) is too short for those servos to settle in: the
# joints are brought to rest on the touchdown pose by then (bipeds.baselines.servo), decoupled through the
# mass matrix (``_settling_torques``).  At 15 rad/s a drop of 0.15-0.25 s landed the foot still
# swinging at 0.6-1.2 m/s past the CG, and the ground's friction flung the body (random drops, seeds 0-39:
# m2d-3link 23 -> 37, b2d-5link's virtual leg 18 -> 30); per-joint gains designed in continuous time then
# overshot, landing m2d-3link's foot 2.5 cm past the placement point in a 0.17 s flight (seeds 0-39:
# m2d-3link 37 -> 40, b2d-5link 36 -> 38; from 2 m/s sideways, 0.3 m up, m2d-3link and b2d-5link 0 -> 8 of
# 8).  The monopeds' thesis drops (flights of 1.1 s) keep the long-flight servos
# the touchdown pose trades, in least squares: missing the 5.6.2 foot position
# (per m), the body link's predicted tilt at touchdown (per rad) and knee bend (per rad)
MISS_WEIGHT = 10.0
KNEE_WEIGHT = 0.5
HIP_REACH = 1.2  # rad, the largest hip (and knee) angle the landing servo asks for
AIRBORNE_TIME = 0.15  # s without pad contact before a landed body counts as airborne again
# weight of each new balance torque against the last one sent (a first-order low-pass, 12 ms): the sampled
# LQR on a foot touching the ground unloaded chattered at the control rate (b2d-5link's knees +-250 N m,
# alternating every step, until the joints ran away), and its spikes of traction slipped low-friction feet.
# Random drops, seeds 0-39: b2d-5link 30 -> 36, the others within a seed; at mu = 0.1 (seeds 0-3) m2d-2link,
# m2d-4link and b2d-7link 0 -> 4 of 4, b2d-5link 0 -> 3
TORQUE_SMOOTHING = 0.5
# the most torque the balance LQR asks of any joint, in body weights x leg length (the torque vector scaled
# down, its direction kept; about 120 N m on the monopeds, 160-180 on the bipeds' virtual legs): at a sliding
# touchdown the LQR saturated the 250 N m joints in alternating kicks that threw the foot off low-friction
# ground.  Random drops at mu = 0.1 (seeds 4-11): m2d-3link 0 -> 5 of 8, b2d-5link 6 -> 8; at mu = 0.2
# m2d-3link 1 -> 7 of 8; at mu = 1 (seeds 0-39) and the thesis drops unchanged; m2d-3link's 0.3 m drops at
# 2 m/s sideways 8 -> 5 of 8.  At 2 body weights x leg length m2d-4link's Table 6.6 drop, landing pitched
# 0.9 rad, fell
BALANCE_TORQUE_CAP = 4.0


class MonopedReference:
    """``predict(obs) -> (action, state)`` in the shape of a stable-baselines3 policy.

    ``state`` is the number of control steps since a pad last touched the
    ground, one per environment (``AIRBORNE_TIME`` worth at the episode's
    start); contact bounces shorter than ``AIRBORNE_TIME`` after a touchdown
    keep the balance controller in charge.
    """

    def __init__(self, params: BodyParameters, observation_names, torque_joint_names, torque_limits, dt: float,
                 weights: str | None = None):
        self.params = params
        self.joint_names = tuple(n[2:] for n in observation_names if n.startswith("q_"))
        self.n = len(self.joint_names)
        self.kin = PlanarKinematics(params, self.joint_names)
        self.torque_joint_names = tuple(torque_joint_names)
        self.torque_limits = np.asarray(torque_limits, dtype=float)
        self.n_actions = len(self.torque_joint_names) + sum(s.kind == "prismatic" for s in params.segments)
        self.gains = balance_gains(params, dt, weights)
        self._balance_cap = BALANCE_TORQUE_CAP * self.kin.total_mass * GRAVITY * params.leg_length
        model = self.gains.model
        self._input_rows = [self.torque_joint_names.index(j) for j in model.inputs]
        self._equilibrium = np.array([v for link in model.links for v in (model.equilibrium[link], 0.0)])
        self.pin_link, self.pin_along = params.pin_point()
        self.foot_links = tuple(s.name for s in params.segments if s.role == "foot")
        self._joint_child = {s.joint: s.name for s in params.segments if s.joint}
        self._knee_joints = [self.joint_names.index(s.joint) for s in params.segments
                                 if s.kind == "revolute" and s.joint not in (None, "hip") and s.name not in self.foot_links]
        self._kp, self._kd = np.array([self._pd_gains(j) for j in self.torque_joint_names]).T
        self._torque_columns = [self.joint_names.index(j) for j in self.torque_joint_names]
        self._airborne_steps = max(1, int(round(AIRBORNE_TIME / dt)))
        self.dt = dt
        self._state = None
        self._sent = None  # per environment, the balance torques last sent (NaN after a flight)

    @classmethod
    def for_env(cls, env) -> "MonopedReference":
        """The reference policy of a (possibly wrapped) bipeds environment."""
        env = env.unwrapped
        return cls(env.params, env.observation_names, env.torque_joint_names, env.body.torque_limits, env.dt)

    def reset(self) -> None:
        """Forget the contact history kept when ``predict`` is called without ``state``."""
        self._state = None
        self._sent = None

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        observation = np.asarray(observation, dtype=float)
        batch = observation.reshape(-1, observation.shape[-1])
        keep = state is None
        state = self._state if keep else state
        if state is None or len(state) != len(batch):
            state = np.full(len(batch), self._airborne_steps - 1)  # airborne from the first step on
        state = np.array(state, dtype=np.int64)
        if self._sent is None or len(self._sent) != len(batch):
            self._sent = np.full((len(batch), len(self.torque_joint_names)), np.nan)
        if episode_start is not None:
            starting = np.asarray(episode_start, dtype=bool).reshape(-1)
            state[starting] = self._airborne_steps - 1
            self._sent[starting] = np.nan
        actions = np.empty((len(batch), self.n_actions), np.float32)
        for k, obs in enumerate(batch):
            state[k] = 0 if (obs[2 * self.n:] > 0.5).any() else state[k] + 1
            actions[k] = self._act(obs, steps=int(state[k]), sent=self._sent[k])
        if keep:
            self._state = state
        return (actions if observation.ndim == 2 else actions[0]), (None if keep else state)

    # -- control laws ------------------------------------------------------------
    def _act(self, obs: np.ndarray, steps: int, sent: np.ndarray) -> np.ndarray:
        """``steps``: control steps since a pad last touched (the policy's state); ``sent``: this
        environment's last balance torques, updated in place."""
        q, qd = obs[: self.n], obs[self.n: 2 * self.n]
        if steps < self._airborne_steps:
            torques = self._balance(q, qd)
            if not np.isnan(sent).any():
                torques = TORQUE_SMOOTHING * torques + (1.0 - TORQUE_SMOOTHING) * sent
            sent[:] = torques
        else:
            torques = self._land(q, qd, (steps - self._airborne_steps) * self.dt)
            sent[:] = np.nan
        action = np.zeros(self.n_actions)
        scaled = torques / self.torque_limits
        action[: len(torques)] = scaled / max(1.0, float(np.abs(scaled).max(initial=0.0)))  # keep u's direction
        return action

    def pendulum_state(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The LQR state (angle, rate per pendulum link from the pin up)."""
        frames = self.kin.frames(q, qd)
        return np.array([v for link in self.gains.model.links for v in (frames[link][2], frames[link][5])])

    def _balance(self, q, qd) -> np.ndarray:
        u = -self.gains.K @ (self.pendulum_state(q, qd) - self._equilibrium)
        torques = np.zeros(len(self.torque_joint_names))
        torques[self._input_rows] = u
        return torques * min(1.0, self._balance_cap / max(float(np.abs(u).max(initial=0.0)), 1e-9))

    def _land(self, q, qd, elapsed: float) -> np.ndarray:
        """Flight: servo the joints to the touchdown pose of 5.6.2; in a flight too short for the
        servos to settle in (``elapsed`` s airborne so far, plus the time to touchdown) they settle by
        touchdown instead (:meth:`_settling_torques`)."""
        remaining = self.time_to_touchdown(q, qd)
        targets = self.touchdown_pose(q, qd, remaining)
        frames = self.kin.frames(q, qd)
        errors, rates = np.zeros(len(self.torque_joint_names)), np.zeros(len(self.torque_joint_names))
        for k, joint in enumerate(self.torque_joint_names):
            child = self._joint_child[joint]
            if child in self.foot_links:  # keep the foot level: servo its absolute angle
                errors[k], rates[k] = -frames[child][2], frames[child][5]
            else:
                column = self.joint_names.index(joint)
                errors[k], rates[k] = targets[column] - q[column], qd[column]
        if elapsed + remaining >= SETTLE / FLIGHT_FREQUENCY:
            return self._kp * errors - self._kd * rates
        frequency = min(max(FLIGHT_FREQUENCY, SETTLE / max(remaining, 1e-3)), MAX_FLIGHT_FREQUENCY)
        return self._settling_torques(q, errors, rates, frequency)

    def _settling_torques(self, q, errors: np.ndarray, rates: np.ndarray, frequency: float) -> np.ndarray:
        """Torques that bring the joints to rest on their goals, critically damped at ``frequency`` in
        sampled time (:func:`~bipeds.baselines.servo.settling_accelerations`); the free body's inverse mass
        matrix turns the accelerations into torques, so that the joints do not throw each other past their
        goals."""
        accelerations = settling_accelerations(errors, rates, frequency, self.dt)
        columns = self._torque_columns
        return np.linalg.solve(np.linalg.inv(self.kin.mass_matrix(q))[np.ix_(columns, columns)], accelerations)

    def time_to_touchdown(self, q: np.ndarray, qd: np.ndarray) -> float:
        """Seconds until the pin point, falling with the CG's vertical velocity, meets level ground at z = 0."""
        _, cg_velocity = self.kin.center_of_mass(q, qd)
        return time_to_ground(self.kin.point(self.kin.frames(q, qd), self.pin_link, self.pin_along)[1], cg_velocity[1])

    def touchdown_pose(self, q: np.ndarray, qd: np.ndarray, t_touchdown: float) -> np.ndarray:
        """Joint vector to land in: hip (and knee) angles that put the foot
        ``l_cg sin(theta)`` ahead of the CG at touchdown (eqs 5.7-5.19) with
        the body link near upright and the knee near straight (the weights
        above, solved by Gauss-Newton).  ``l_cg`` is the virtual leg of the
        touchdown pose itself (5.16-5.19); taken from the pose of the moment,
        the goal moved by up to 0.3 rad of hip as the leg swung towards it.

        The body link cannot be held in flight: it turns so as to keep the
        angular momentum about the CG, so its pitch at touchdown is predicted
        from the momentum row (first order in the joint motion, plus the drift
        of the present momentum over ``t_touchdown``, :meth:`time_to_touchdown`).
        """
        cg, cg_velocity = self.kin.center_of_mass(q, qd)
        height = max(cg[1], 1e-3)  # above level ground at z = 0
        momentum = self.kin.angular_momentum_row(q)
        pitch, hip = self.joint_names.index("root_pitch"), self.joint_names.index("hip")
        drift = momentum @ qd / momentum[pitch] * t_touchdown

        knees = self._knee_joints

        def pose(angles: np.ndarray) -> np.ndarray:
            target = q.copy()
            target[hip] = angles[0]
            target[knees] = angles[1:]
            moved = target - q
            moved[[0, 1, pitch]] = 0.0
            target[pitch] = q[pitch] - (momentum @ moved) / momentum[pitch] + drift
            return target

        def residual(angles: np.ndarray) -> np.ndarray:
            target = pose(angles)
            cg_td, _ = self.kin.center_of_mass(target, np.zeros_like(target))
            foot = self.kin.point(self.kin.frames(target), self.pin_link, self.pin_along)
            l_cg = math.hypot(cg_td[0] - foot[0], cg_td[1] - foot[1])  # the virtual leg of this pose
            theta = touchdown_angle(height, cg_velocity[0], cg_velocity[1], l_cg)
            miss = foot[0] - cg_td[0] - l_cg * math.sin(theta)
            return np.concatenate([[MISS_WEIGHT * miss, target[pitch]], KNEE_WEIGHT * angles[1:]])

        angles = np.concatenate([[q[hip]], np.zeros(len(knees))])
        for _ in range(6):
            r = residual(angles)
            J = np.array([(residual(angles + 1e-4 * e) - r) / 1e-4 for e in np.eye(len(angles))]).T
            step = np.linalg.lstsq(J, r, rcond=None)[0]
            angles = np.clip(angles - step, -HIP_REACH, HIP_REACH)
            if np.abs(step).max() < 1e-6:
                break
        return pose(angles)

    def _pd_gains(self, joint: str) -> tuple[float, float]:
        """PD gains from the inertia the joint drives in flight, 1 / (M^-1)_jj.

        M is the free body's mass matrix in the thesis' drop pose (Tables 6.2,
        6.4, 6.6 angles; upright for a biped's virtual leg); the servos then have natural frequency
        ``FLIGHT_FREQUENCY`` and damping ratio ``FLIGHT_DAMPING``.
        """
        body = RECORDS.get(self.params.key)
        drop = body.drop if body else None
        pose = self.kin.joint_vector(0.0, 0.0, drop.angles if drop else {})
        k = self.joint_names.index(joint)
        inertia = 1.0 / np.linalg.inv(self.kin.mass_matrix(pose))[k, k]
        return inertia * FLIGHT_FREQUENCY**2, 2.0 * FLIGHT_DAMPING * FLIGHT_FREQUENCY * inertia
