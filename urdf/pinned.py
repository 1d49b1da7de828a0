"""Linearise a spatial body standing on its pads pinned to the ground (thesis 5.8, 5.11).

The thesis designs balance on a model whose feet are attached to the ground and
balances a spatial body by sagittal and frontal controllers acting independently
(5.11, 6.4).  This module builds that model numerically from the body's own URDF:

* The configuration is the free base (PyBullet's: the base link's centre of mass
  and orientation) and every joint but the extensions' servoed slides, which are
  held.  A small displacement ``delta`` is taken in the velocity coordinates ``nu``
  of :class:`~bipeds.urdf.dynamics.BodyDynamics` (base rotation and translation in
  the base frame, then the joints), so that ``delta_dot = nu`` at the equilibrium.
* Every pad is pinned where it stands (three constraints each; redundant ones, such
  as two pads on one rigid foot, are dropped by rank).  The admissible motions
  ``delta = N z`` span the constraints' null space; off the equilibrium the
  constraints are kept exactly by a Newton correction across it.
* ``N' M N z_dd + N' D N z_d + H z = N' S (u - u0)``: PyBullet's mass matrix ``M``
  (``calculateMassMatrix``), the joints' damping ``D``, and the Hessian ``H`` of the
  potential (gravity on the centre of mass, the passive joints' springs) in ``z`` by
  central differences; its gradient at the equilibrium, checked against PyBullet's
  inverse dynamics, is held by the static torques ``u0``.
* The left-right mirror (the world's x-z plane) maps the model onto itself, so it
  splits exactly into a mirror-even part, the sagittal plane (pitch, fore-aft
  sway, legs moving together), and a mirror-odd part, the frontal and transverse
  planes (roll, sideways sway, yaw, legs moving against each other); each is a
  model of its own with its own inputs (the joints' even and odd combinations).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from bipeds.urdf.dynamics import BodyDynamics
from bipeds.urdf.kinematics import TreeKinematics
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES
from bipeds.urdf.parameters import GRAVITY
from bipeds.urdf.record import model_of
from bipeds.urdf.rotations import quaternion_matrix, quaternion_of, rotation_matrix, rotation_vector

STEP = 1e-4  # rad or m: the central-difference step
RANK_TOLERANCE = 1e-9
MIRROR = np.diag([1.0, -1.0, 1.0])  # reflection of world vectors in the x-z plane


@dataclass(frozen=True)
class PlaneModel:
    """One plane's model: ``x_d = A x + B v`` with ``x = (a, a_d)``, ``z = basis a`` and ``u = inputs v``."""

    A: np.ndarray
    B: np.ndarray
    basis: np.ndarray  # reduced coordinates z of each of the plane's coordinates a
    inputs: np.ndarray  # joint torques of each of the plane's inputs v
    mass: np.ndarray  # the plane's mass matrix, basis' M basis


@dataclass(frozen=True)
class PinnedModel:
    """The pinned spatial body about its standing equilibrium (see the module docstring)."""

    q0: np.ndarray  # the equilibrium, as a Reading's q (base centre of mass, quaternion, joints)
    null_space: np.ndarray  # N: nu of each reduced coordinate z
    mass: np.ndarray  # N' M N
    stiffness: np.ndarray  # H
    damping: np.ndarray  # N' D N
    forcing: np.ndarray  # N' S
    u0: np.ndarray  # static torques, ``inputs`` order
    inputs: tuple[str, ...]  # the torque-driven joints
    sagittal: PlaneModel
    frontal: PlaneModel
    gravity_residual: float  # |grad V - N' h(q0)|: the potential's gradient against PyBullet's inverse dynamics
    mirror: np.ndarray  # the mirror on the reduced coordinates z
    input_mirror: np.ndarray  # the mirror on the torques, ``inputs`` order

    def plane(self, parity: float, driven: np.ndarray) -> PlaneModel:
        """The plane of ``parity`` (+1: sagittal, -1: frontal) driven only by the inputs ``driven`` marks
        (a mask over ``inputs``; the mirror maps them onto each other)."""
        mirror = np.where(np.outer(driven, driven), self.input_mirror, 0.0)
        return _plane(self.mass, self.damping, self.stiffness, self.forcing, self.mirror, mirror, parity, driven)


class PinnedBody:
    """The kinematics of a floating body in the coordinates above, and its pinned model."""

    def __init__(self, params, torque_joints: tuple[str, ...]):
        self.params = params
        self.model = model_of(params)
        self.dynamics = BodyDynamics(params)
        self.kinematics = TreeKinematics(self.model)
        self.joint_names = self.dynamics.joint_names
        # each of the kinematics' joints' column in q
        self._kinematic_columns = np.array([FREE_BASE_POSITIONS + self.joint_names.index(name)
                                            for name in self.kinematics.joint_names], dtype=int)
        spec = {j.name: j for j in self.model.joints}
        self.held = [k for k, name in enumerate(self.joint_names) if spec[name].kind == "prismatic"]
        self.free = [k for k in range(len(self.joint_names)) if k not in self.held]
        base = self.model.links[0].inertial
        self.base_com = np.array(base.com if base is not None else (0.0, 0.0, 0.0))
        self.pad_names = tuple(link.name for link in self.model.pads)
        self.inputs = tuple(torque_joints)
        self.springs = np.array([spec[self.joint_names[k]].stiffness if spec[self.joint_names[k]].passive else 0.0
                                 for k in self.free])
        n_v = FREE_BASE_VELOCITIES + len(self.free)
        self.damping = np.zeros(n_v)
        self.damping[FREE_BASE_VELOCITIES:] = [spec[self.joint_names[k]].damping for k in self.free]
        self.S = np.zeros((n_v, len(self.inputs)))
        for col, name in enumerate(self.inputs):
            self.S[FREE_BASE_VELOCITIES + self.free.index(self.joint_names.index(name)), col] = 1.0

    def joint_inertias(self, q: np.ndarray) -> np.ndarray:
        """The inertia (kg m^2) each of ``inputs`` drives with the rest of the body free: 1 / (M^-1)_jj."""
        inverse = np.linalg.inv(self.dynamics.mass_matrix(q))
        return np.array([1.0 / inverse[k, k] for k in
                         (FREE_BASE_VELOCITIES + self.joint_names.index(name) for name in self.inputs)])

    # -- configuration ----------------------------------------------------------------
    def frames(self, q: np.ndarray, pads_only: bool = False) -> dict[str, np.ndarray]:
        R = quaternion_matrix(q[3:7])
        base = np.eye(4)
        base[:3, :3], base[:3, 3] = R, q[:3] - R @ self.base_com
        return self.kinematics.frames(q[self._kinematic_columns], base, pads_only)

    def pads(self, q: np.ndarray) -> np.ndarray:
        return self.kinematics.pad_positions(self.frames(q, pads_only=True))

    def moved(self, q: np.ndarray, delta: np.ndarray) -> np.ndarray:
        """``q`` displaced by ``delta`` (nu coordinates: base rotation, base translation, free joints)."""
        R = quaternion_matrix(q[3:7])
        out = q.copy()
        out[:3] = q[:3] + R @ delta[3:6]
        out[3:7] = quaternion_of(R @ rotation_matrix(delta[:3]))
        out[FREE_BASE_POSITIONS + np.array(self.free, dtype=int)] += delta[FREE_BASE_VELOCITIES:]
        return out

    def displacement(self, q0: np.ndarray, q: np.ndarray) -> np.ndarray:
        """The ``delta`` that moves ``q0`` to ``q`` (the inverse of :meth:`moved`)."""
        R0 = quaternion_matrix(q0[3:7])
        return np.concatenate([rotation_vector(R0.T @ quaternion_matrix(q[3:7])), R0.T @ (q[:3] - q0[:3]),
                               (q - q0)[FREE_BASE_POSITIONS + np.array(self.free, dtype=int)]])

    def velocity(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """nu of a Reading's world rates (the held joints left out)."""
        R = quaternion_matrix(q[3:7])
        return np.concatenate([R.T @ qd[3:6], R.T @ qd[:3], qd[FREE_BASE_VELOCITIES + np.array(self.free, dtype=int)]])

    def com_velocity(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The centre of mass's world velocity (m/s), by differencing the kinematics along the rates of the base
        and the free joints (the held extension slides' rates are left out, as the pinned model holds them)."""
        step = 1e-6
        nu = self.velocity(q, qd)
        ahead = self.kinematics.center_of_mass(self.frames(self.moved(q, step * nu)))
        behind = self.kinematics.center_of_mass(self.frames(self.moved(q, -step * nu)))
        return (ahead - behind) / (2 * step)

    def potential(self, q: np.ndarray) -> np.ndarray:
        """Gravity's potential (J) plus the passive joints' springs'."""
        com = self.kinematics.center_of_mass(self.frames(q))
        joints = q[FREE_BASE_POSITIONS + np.array(self.free, dtype=int)]
        return self.kinematics.total_mass * GRAVITY * com[2] + 0.5 * float(self.springs @ joints**2)

    def standing(self, knee_bend: float = 0.0) -> np.ndarray:
        """The upright equilibrium: the base turned by its rest rotation, every joint at zero but the
        knees, bent by ``knee_bend`` (rad about the world's +y: the knee ahead of its hip and ankle), each
        knee's leg turned at its sagittal hip and ankle so that its foot stands level where the straight
        leg's does; the lowest pads' centres at z = 0 under the origin's vertical."""
        q = np.zeros(FREE_BASE_POSITIONS + len(self.joint_names))
        R = self.params.rest_rotation
        q[3:7] = quaternion_of(R)
        q[:3] = R @ self.base_com
        if knee_bend:
            q = self._bent_legs(q, knee_bend)
        pads = self.pads(q)
        q[:3] -= (pads[:, 0].mean(), pads[:, 1].mean(), pads[:, 2].min())
        return q

    def _bent_legs(self, q: np.ndarray, knee_bend: float) -> np.ndarray:
        """``q`` with the first knee bent by ``knee_bend`` and its leg's sagittal hip and ankle solved (least
        squares) for a level foot over the straight leg's footprint; every other leg's knee, hip and ankle
        solved for the same, its foot at the first one's height (legs of unlike thigh and shank bend unlike).
        ``ValueError`` where no solve stands the feet so (see :meth:`standing`)."""
        spec = {j.name: j for j in self.model.joints}
        side = {link.joint.name: link.side for link in self.model.links if link.joint is not None}
        axes = self.kinematics.joint_axes(self.frames(q))
        column = {name: FREE_BASE_POSITIONS + k for k, name in enumerate(self.joint_names)}
        straight = self.pads(q)
        bent, height = q.copy(), None
        for knee in (n for n in self.joint_names if spec[n].role == "knee"):
            leg = [n for n in self.joint_names if side[n] == side[knee] and spec[n].role in ("sagittal_hip", "ankle")]
            foot = np.array([pad.side == side[knee] for pad in self.model.pads])
            bent[column[knee]] = knee_bend / axes[knee][1]  # the knee's axis: +-y
            if height is not None:
                leg.append(knee)

            def footprint_error(angles, leg=leg, foot=foot, height=height):
                trial = bent.copy()
                trial[[column[n] for n in leg]] = angles
                pads = self.pads(trial)[foot]
                errors = [pads[:, 0].mean() - straight[foot, 0].mean(), *(pads[:, 2] - pads[:, 2].mean())]
                return errors if height is None else [*errors, pads[:, 2].mean() - height]

            start = [bent[column[n]] for n in leg]
            solved = scipy.optimize.least_squares(footprint_error, start, xtol=1e-15, ftol=1e-15, gtol=1e-15)
            if np.abs(solved.fun).max() > 1e-6:  # m
                raise ValueError(f"with its knees bent {knee_bend} rad, {self.params.name}'s {side[knee]} foot "
                                 f"stands {np.abs(solved.fun).max():.2g} m off level or off its footprint")
            bent[[column[n] for n in leg]] = solved.x
            height = self.pads(bent)[foot, 2].mean()
        return bent

    # -- the pinned model -----------------------------------------------------------------
    def linearise(self, knee_bend: float = 0.0) -> PinnedModel:
        """The pinned model about :meth:`standing` with the knees bent by ``knee_bend``."""
        q0 = self.standing(knee_bend)
        n_v = FREE_BASE_VELOCITIES + len(self.free)
        pinned = self.pads(q0)

        def constraint(delta):
            return (self.pads(self.moved(q0, delta)) - pinned).ravel()

        J = np.array([(constraint(STEP * e) - constraint(-STEP * e)) / (2 * STEP) for e in np.eye(n_v)]).T
        N = scipy.linalg.null_space(J, rcond=RANK_TOLERANCE)
        W = scipy.linalg.orth(J.T, rcond=RANK_TOLERANCE)
        JW = J @ W

        def configuration(z):
            delta = N @ z
            for _ in range(8):
                residual = constraint(delta)
                if np.abs(residual).max() < 1e-13:
                    break
                delta = delta - W @ np.linalg.lstsq(JW, residual, rcond=None)[0]
            return self.moved(q0, delta)

        m = N.shape[1]
        V = lambda z: self.potential(configuration(z))  # noqa: E731
        eye = np.eye(m)
        gradient = np.array([(V(STEP * e) - V(-STEP * e)) / (2 * STEP) for e in eye])
        H = np.zeros((m, m))
        for i in range(m):
            for j in range(i, m):
                a, b = STEP * eye[i], STEP * eye[j]
                H[i, j] = H[j, i] = (V(a + b) - V(a - b) - V(b - a) + V(-a - b)) / (4 * STEP**2)
        full_mass = self.dynamics.mass_matrix(q0)
        keep = list(range(FREE_BASE_VELOCITIES)) + [FREE_BASE_VELOCITIES + k for k in self.free]
        M = N.T @ full_mass[np.ix_(keep, keep)] @ N
        D = N.T @ np.diag(self.damping) @ N
        F = N.T @ self.S
        u0 = np.linalg.lstsq(F, gradient, rcond=None)[0]
        bias = self.dynamics.bias(q0, np.zeros(self.dynamics.n_velocities))[keep]
        springs = np.zeros(n_v)
        springs[FREE_BASE_VELOCITIES:] = self.springs * q0[FREE_BASE_POSITIONS + np.array(self.free, dtype=int)]
        residual = float(np.abs(gradient - N.T @ (bias + springs)).max())
        P = N.T @ self.mirror(q0) @ N
        P_u = self.input_mirror()
        return PinnedModel(q0, N, M, H, D, F, np.where(np.abs(u0) < 1e-9, 0.0, u0), self.inputs,
                           _plane(M, D, H, F, P, P_u, +1.0), _plane(M, D, H, F, P, P_u, -1.0), residual, P, P_u)

    # -- the mirror -------------------------------------------------------------------------
    def _partners(self, names) -> list[tuple[int, float]]:
        """For each joint of ``names``: its mirror image's index in ``names`` and the sign that maps a
        turn of the one onto a turn of the other (world axes at the rest pose; an axis is a
        pseudovector, so it reflects as ``-MIRROR a``)."""
        axes = self.kinematics.joint_axes(self.frames(self.standing()))
        out = []
        for name in names:
            partner = _mirror_name(name)
            if partner not in axes:
                raise ValueError(f"joint {name!r} has no mirror image {partner!r}")
            sign = float(-MIRROR @ axes[name] @ axes[partner])
            out.append((list(names).index(partner), round(sign)))
        return out

    def mirror(self, q0: np.ndarray) -> np.ndarray:
        """The mirror as a map of nu (at the equilibrium ``q0``)."""
        n_v = FREE_BASE_VELOCITIES + len(self.free)
        R = quaternion_matrix(q0[3:7])
        P = np.zeros((n_v, n_v))
        P[:3, :3] = -R.T @ MIRROR @ R
        P[3:6, 3:6] = R.T @ MIRROR @ R
        free_names = [self.joint_names[k] for k in self.free]
        for row, (col, sign) in enumerate(self._partners(free_names)):
            P[FREE_BASE_VELOCITIES + col, FREE_BASE_VELOCITIES + row] = sign
        return P

    def input_mirror(self) -> np.ndarray:
        P = np.zeros((len(self.inputs),) * 2)
        for row, (col, sign) in enumerate(self._partners(self.inputs)):
            P[col, row] = sign
        return P


def _mirror_name(name: str) -> str:
    for side, other in (("left_", "right_"), ("right_", "left_")):
        if name.startswith(side):
            return other + name[len(side):]
    return name


def _plane(M, D, H, F, P, P_u, parity: float, driven: np.ndarray | None = None) -> PlaneModel:
    """The part of the model on which the mirror acts as ``parity`` (+1: sagittal, -1: frontal), driven by
    the inputs ``driven`` marks (default all)."""
    values, vectors = np.linalg.eigh((P + P.T) / 2.0)
    basis = vectors[:, np.abs(values - parity) < 1e-6]
    values_u, vectors_u = np.linalg.eigh((P_u + P_u.T) / 2.0)
    inputs = vectors_u[:, np.abs(values_u - parity) < 1e-6]
    if driven is not None:
        inputs = inputs[:, np.abs(inputs[~np.asarray(driven, bool)]).max(axis=0, initial=0.0) < 1e-9]
    k = basis.shape[1]
    mass = basis.T @ M @ basis
    A = np.zeros((2 * k, 2 * k))
    A[:k, k:] = np.eye(k)
    if k:
        A[k:, :k] = -np.linalg.solve(mass, basis.T @ H @ basis)
        A[k:, k:] = -np.linalg.solve(mass, basis.T @ D @ basis)
    B = np.vstack([np.zeros((k, inputs.shape[1])), np.linalg.solve(mass, basis.T @ F @ inputs) if k
                   else np.zeros((0, inputs.shape[1]))])
    return PlaneModel(A, B, basis, inputs, mass)


_MODELS: dict[str, PinnedModel] = {}


def pinned_model(params, torque_joints: tuple[str, ...], knee_bend: float = 0.0) -> PinnedModel:
    """The pinned model of a spatial parameter set standing on all its pads, its knees bent by
    ``knee_bend`` (kept per parameter set: a spatial set holds dicts, so it is keyed by its text)."""
    key = repr((params, tuple(torque_joints), float(knee_bend)))
    if key not in _MODELS:
        _MODELS[key] = PinnedBody(params, torque_joints).linearise(knee_bend)
    return _MODELS[key]
