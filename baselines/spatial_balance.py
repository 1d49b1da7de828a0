"""The spatial bodies' sagittal and frontal LQRs on their pinned model (5.11, 6.4).

On the ground the body is balanced about its upright pose standing on all its
pads (a pelvis body's knees bent by ``KNEE_BEND``, and guarded from passing
straight) by state feedback on the pinned model of :mod:`bipeds.urdf.pinned`: one
steady-state LQR (5.2.1, ``control.dlqr`` at the control period) for the
sagittal part of the model and one for the frontal part, each computed from
that part's own linearisation, never copied.  Modes no input can reach (a point
foot's yaw) are left out of the design.  The pelvis-based bodies (b3d-8link,
b3d-8link-17dof, b3d-10link) use both; the bodies with a planar twin use the
frontal one beside the twin's sagittal controller
(:mod:`bipeds.baselines.sagittal_twin`).

The state is read from the observation relative to the stance: the feet's
centre on the ground and, for a biped, the heading of the line between its
feet (a monoped's own yaw), so that the pinned model's equilibrium stands
wherever the feet landed.

In flight the joints are servoed to the touchdown pose of the 5.6.2 foot
placement in both planes (:mod:`bipeds.baselines.spatial_landing`).

Weights (the thesis prints none for a spatial body): an error is weighed by the
energy it stands for, ``x' Q x = a_d' M a_d + BANDWIDTH^2 a' M a`` with ``M`` the
plane's mass matrix (so a light link's error does not call for the gain of a
heavy one's), and a joint's torque ``u`` by the energy of the motion it drives,
``u^2 / (I EFFORT_BANDWIDTH^2)``, ``I`` the inertia the joint drives in the free
body (``1 / (M^-1)_jj``): a light link is not driven faster than the control
period allows.
"""

from __future__ import annotations

import math

import control
import numpy as np
import scipy.linalg

from bipeds.baselines.spatial_landing import FlightServo
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES
from bipeds.urdf.parameters import GRAVITY
from bipeds.urdf.pinned import PinnedBody, PlaneModel, pinned_model
from bipeds.urdf.rotations import body_rotation, quaternion_matrix, quaternion_of, unturn, yaw_of

BANDWIDTH = 5.0  # rad/s: errors weighed as the energy of motion at this frequency
EFFORT_BANDWIDTH = 20.0  # rad/s: a torque weighed as the energy of the motion it drives at this frequency
CONTROLLABLE_TOLERANCE = 1e-8  # relative size below which a Krylov direction counts as unreached
TORQUE_SMOOTHING = 0.5  # weight of each new torque against the last one sent (the planar monopeds' low-pass)
# the most torque the LQR asks of any joint, in body weights x leg length (the planar monopeds' cap): at a
# touchdown far from the stance its full torques flung the light leg, whose foot carried no load yet
BALANCE_TORQUE_CAP = 4.0
AIRBORNE_TIME = 0.15  # s without pad contact before the body counts as airborne again (as the planar monopeds)
# s over which a touchdown hands the joints from the flight servo to the LQR, linearly.  The pinned model reads
# the landing's vertical speed as joint rates: its full torques at the impact bounced the body off its pads,
# and the waist and frontal hips chattered at the control rate until it fell (0.3 m drops with 0.02 rad of pose
# noise, seeds 0-5: b3d-8link and b3d-10link 0 -> 6 of 6; random drops, seeds 0-19: b3d-8link 0 -> 5)
LANDING_BLEND = 0.1
# rad the knees bend (about the world's +y, knees ahead) in the stance the pelvis bodies balance about and land
# on.  Straight, a landing's impact bounced them off their pads, the LQR linearised at straight knees had little
# hold on them, and they folded, either way, until a shank touched (random drops, seeds 0-19: b3d-8link 10 -> 14,
# b3d-8link-17dof 4 -> 11, b3d-10link 2 -> 5; seeds 0-59: 24 -> 37, 12 -> 31, 8 -> 22)
KNEE_BEND = 0.3
# rad of bend short of straight at which a guard pushes a bent knee back: a spring of KNEE_GUARD_FREQUENCY on the
# inertia the knee drives, damped at KNEE_GUARD_DAMPING against straightening only.  The pinned model is linear
# about the bent stance and cannot see a knee pass straight onto its other side, where it bends backwards and the
# LQR's feedback no longer holds the body (random drops, seeds 0-59: b3d-8link 37 -> 41, b3d-8link-17dof
# 31 -> 35, b3d-10link 22 -> 23)
KNEE_GUARD = 0.15
KNEE_GUARD_FREQUENCY = 30.0  # rad/s
KNEE_GUARD_DAMPING = 0.8


def controllable_subspace(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """An orthonormal basis of the states the inputs reach: the controllability staircase, each new
    Krylov direction orthogonalised against the last before its rank is judged (powers of ``A`` alone
    lose the slow directions to rounding)."""
    scale = max(float(np.linalg.norm(A)), float(np.linalg.norm(B)), 1.0)
    V = scipy.linalg.orth(B, rcond=CONTROLLABLE_TOLERANCE)
    while V.shape[1] < A.shape[0]:
        W = A @ V
        W -= V @ (V.T @ W)
        sigma = np.linalg.svd(W, compute_uv=False)
        if not len(sigma) or sigma[0] <= CONTROLLABLE_TOLERANCE * scale:
            break
        V = np.hstack([V, scipy.linalg.orth(W, rcond=CONTROLLABLE_TOLERANCE * scale / sigma[0])])
    return V


def plane_gains(plane: PlaneModel, inertias: np.ndarray, dt: float) -> np.ndarray:
    """The gain ``K`` on the plane's state (a, a_d) of the LQR on its controllable part; a mode the
    inputs cannot reach must not grow (else ``ValueError``)."""
    n = plane.A.shape[0]
    if n == 0 or plane.B.shape[1] == 0:
        return np.zeros((plane.inputs.shape[1], n))
    reached = controllable_subspace(plane.A, plane.B)
    missed = scipy.linalg.null_space(reached.T)
    if missed.shape[1]:
        growth = np.linalg.eigvals(missed.T @ plane.A @ missed).real.max()
        if growth > 1e-6:
            raise ValueError(f"the pinned model has a mode no input reaches that grows at {growth:.3g} /s")
    discrete = control.c2d(control.ss(reached.T @ plane.A @ reached, reached.T @ plane.B, np.eye(reached.shape[1]),
                                      0), dt)
    k = n // 2
    metric = np.block([[BANDWIDTH**2 * plane.mass, np.zeros((k, k))], [np.zeros((k, k)), plane.mass]])
    Q = reached.T @ metric @ reached
    R = plane.inputs.T @ np.diag(1.0 / (inertias * EFFORT_BANDWIDTH**2)) @ plane.inputs
    K, _, _ = control.dlqr(np.asarray(discrete.A), np.asarray(discrete.B), (Q + Q.T) / 2, (R + R.T) / 2)
    return np.asarray(K) @ reached.T


class SpatialReference:
    """``predict(obs) -> (action, state)`` in the shape of a stable-baselines3 policy (see module docstring)."""

    def __init__(self, params, observation_names, torque_joint_names, torque_limits, dt: float,
                 frontal_only: bool = False):
        """``frontal_only``: the frontal LQR alone (the mirror-odd part, which every joint's odd combination
        drives), beside a sagittal controller of another kind (:mod:`bipeds.baselines.sagittal_twin`)."""
        self.params = params
        self.torque_joint_names = tuple(torque_joint_names)
        self.limits = np.asarray(torque_limits, dtype=float)
        self.body = PinnedBody(params, self.torque_joint_names)
        self.model = pinned_model(params, self.torque_joint_names, 0.0 if frontal_only else KNEE_BEND)
        names = list(observation_names)
        self._n_q = sum(n.startswith("q_") for n in names)
        self._n_qd = sum(n.startswith("qd_") for n in names)
        self._n_servo = len([j for j in self.body.model.joints if j.role == "extension"])
        self.biped = bool(any(link.side for link in self.body.model.pads))
        left = np.array([link.side == "left" for link in self.body.model.pads])
        self._left_pads, self._right_pads = np.flatnonzero(left), np.flatnonzero(~left)
        spec = {j.name: j for j in self.body.model.joints}
        frontal = any(j.role.startswith("frontal") for j in self.body.model.joints if not j.passive)
        # the joints its flight servo drives: all, or beside another sagittal controller the frontal ones
        self._flight_joints = np.array([not frontal_only or spec[n].role.startswith("frontal")
                                        for n in self.torque_joint_names])
        if frontal_only:
            named = (("frontal", self.model.frontal),)
        else:
            named = (("sagittal", self.model.sagittal),) + ((("frontal", self.model.frontal),) if frontal else ())
        self.planes = " and ".join(name for name, _ in named)
        # u = u0 - K (z, z_d), the planes' gains mapped back onto the reduced coordinates and the joints
        m = self.model.null_space.shape[1]
        self.K = np.zeros((len(self.torque_joint_names), 2 * m))
        inertias = self.body.joint_inertias(self.model.q0)
        self._gains, self._planes = {}, dict(named)
        for name, plane in named:
            gains = self._gains[name] = plane_gains(plane, inertias, dt)
            k = plane.basis.shape[1]
            self.K += plane.inputs @ gains @ np.block([[plane.basis.T, np.zeros((k, m))],
                                                       [np.zeros((k, m)), plane.basis.T]])
        self._q0 = self.model.q0
        self._pads0 = self.body.pads(self._q0)
        self._centre0 = self._pads0[:, :2].sum(axis=0) / len(self._pads0)
        self._airborne_steps = max(1, int(round(AIRBORNE_TIME / dt)))
        self.flight = FlightServo(self.body, self._q0, self.torque_joint_names, dt)
        # each ankle and the pads of the foot it turns (its side's): the pinned model's ankle torque assumes a
        # flat foot
        side = {link.joint.name: link.side for link in self.body.model.links if link.joint is not None}
        self._ankles = [(row, np.flatnonzero([pad.side == side[name] for pad in self.body.model.pads]))
                        for row, name in enumerate(self.torque_joint_names)
                        if spec[name].role == "ankle" and self._flight_joints[row]]
        # each bent knee: its row, its column in q, its world axis's y-component (+-1), its guard's gains
        axes = self.body.kinematics.joint_axes(self.body.frames(self._q0))
        column = {name: FREE_BASE_POSITIONS + k for k, name in enumerate(self.body.joint_names)}
        self._knees = [(row, column[name], axes[name][1], inertias[row] * KNEE_GUARD_FREQUENCY**2,
                        2.0 * KNEE_GUARD_DAMPING * KNEE_GUARD_FREQUENCY * inertias[row])
                       for row, name in enumerate(self.torque_joint_names)
                       if spec[name].role == "knee" and self._q0[column[name]] != 0.0]
        self._balance_cap = BALANCE_TORQUE_CAP * self.body.kinematics.total_mass * GRAVITY * self.flight.leg_length
        self.dt = dt
        self._sent = None  # per environment, the torques last sent (NaN at an episode's start or in flight)
        self._airborne = None  # per environment, control steps since a pad last touched
        self._grounded = None  # per environment, control steps on the ground since the last flight

    def closed_loop_poles(self) -> dict[str, np.ndarray]:
        """Each controlled plane's closed-loop poles, as continuous equivalents ln(z) / dt."""
        out = {}
        for name, plane in self._planes.items():
            discrete = control.c2d(control.ss(plane.A, plane.B, np.eye(len(plane.A)), 0), self.dt)
            z = np.linalg.eigvals(np.asarray(discrete.A) - np.asarray(discrete.B) @ self._gains[name])
            out[name] = np.log(z.astype(complex)) / self.dt
        return out

    @classmethod
    def for_env(cls, env) -> "SpatialReference":
        env = env.unwrapped
        return cls(env.params, env.observation_names, env.torque_joint_names, env.body.torque_limits, env.dt)

    def reset(self) -> None:
        """Forget the contact and torque history kept between ``predict`` calls."""
        self._sent = None
        self._airborne = None
        self._grounded = None

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        observation = np.asarray(observation, dtype=float)
        batch = observation.reshape(-1, observation.shape[-1])
        self.start(len(batch), episode_start)
        actions = np.empty((len(batch), len(self.torque_joint_names) + self._n_servo), np.float32)
        for k, obs in enumerate(batch):
            scaled = self.torques(obs, k) / self.limits
            actions[k] = 0.0
            actions[k, : len(scaled)] = scaled / max(1.0, float(np.abs(scaled).max(initial=0.0)))  # u's direction kept
        return (actions if observation.ndim == 2 else actions[0]), state

    # -- control laws ------------------------------------------------------------------
    def split(self, obs: np.ndarray):
        q, qd = obs[: self._n_q], obs[self._n_q: self._n_q + self._n_qd]
        return q, qd, obs[self._n_q + self._n_qd:] > 0.5

    def stance_state(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """(z, z_d): the reduced coordinates of the pinned model, relative to the stance (module docstring)."""
        pads = self.body.pads(q)
        centre = pads[:, :2].sum(axis=0) / len(pads) - self._centre0
        if self.biped:
            left, right = self._left_pads, self._right_pads
            across = pads[left].sum(axis=0) / len(left) - pads[right].sum(axis=0) / len(right)
            heading = math.atan2(-across[0], across[1])
        else:
            heading = yaw_of(body_rotation(q, self.params.rest_rotation))
        turn = unturn(heading)
        local = q.copy()
        local[:3] = turn @ (q[:3] - (*centre, 0.0))
        local[3:7] = quaternion_of(turn @ quaternion_matrix(q[3:7]))
        delta = self.body.displacement(self._q0, local)
        nu = self.body.velocity(q, qd)
        N = self.model.null_space
        return np.concatenate([N.T @ delta, N.T @ nu])

    def balance_torques(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The LQR's torques, scaled down (their direction kept) to at most ``BALANCE_TORQUE_CAP`` body
        weights x leg length on any joint."""
        u = self.model.u0 - self.K @ self.stance_state(q, qd)
        return u * min(1.0, self._balance_cap / max(float(np.abs(u).max(initial=0.0)), 1e-9))

    def start(self, batch: int, episode_start=None) -> None:
        """Size the per-environment history for ``batch`` rows; forget it where an episode starts."""
        if self._sent is None or len(self._sent) != batch:
            self._sent = np.full((batch, len(self.torque_joint_names)), np.nan)
            self._airborne = np.full(batch, self._airborne_steps)  # airborne from the first step on
            self._grounded = np.zeros(batch, dtype=int)
        if episode_start is not None:
            starting = np.asarray(episode_start, dtype=bool).reshape(-1)
            self._sent[starting], self._airborne[starting] = np.nan, self._airborne_steps
            self._grounded[starting] = 0

    def airborne(self, row: int) -> bool:
        """Whether environment ``row`` was in flight at its last :meth:`torques`."""
        return bool(self._airborne[row] >= self._airborne_steps)

    def torques(self, obs: np.ndarray, row: int) -> np.ndarray:
        """The joint torques for environment ``row`` of the batch (:meth:`start` sized it)."""
        q, qd, contact = self.split(obs)
        self._airborne[row] = 0 if contact.any() else self._airborne[row] + 1
        sent = self._sent[row]
        if self._airborne[row] < self._airborne_steps:
            self._grounded[row] += 1
            landed = min(1.0, self._grounded[row] * self.dt / LANDING_BLEND)
            torques = self.balance_torques(q, qd)
            if landed < 1.0:
                torques = landed * torques + (1.0 - landed) * self._flight_torques(q, qd)
            if not np.isnan(sent).any():
                torques = TORQUE_SMOOTHING * torques + (1.0 - TORQUE_SMOOTHING) * sent
            sent[:] = torques
            rocking = [row for row, pads in self._ankles if not contact[pads].all()]
            if rocking:  # a foot on part of its sole: its ankle keeps it level, as in flight
                torques = torques.copy()
                torques[rocking] = self.flight.torques(q, qd)[rocking]
            return torques + self.knee_guard(q, qd)
        sent[:] = np.nan
        self._grounded[row] = 0
        return self._flight_torques(q, qd)

    def knee_guard(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The torques that push each bent knee back from within ``KNEE_GUARD`` of straight (none elsewhere)."""
        guard = np.zeros(len(self.torque_joint_names))
        for row, column, sign, stiffness, damping in self._knees:
            bend = q[column] * sign
            if bend < KNEE_GUARD:
                straightening = min(0.0, qd[column - FREE_BASE_POSITIONS + FREE_BASE_VELOCITIES] * sign)
                guard[row] = (stiffness * (KNEE_GUARD - bend) - damping * straightening) / sign
        return guard

    def _flight_torques(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The flight servo's torques on the joints it drives, none on the others."""
        return np.where(self._flight_joints, self.flight.torques(q, qd), 0.0)
