"""Computed torque on a body's dynamics (:mod:`bipeds.urdf.dynamics`): the actuator forces
that give chosen output accelerations while the supporting foot pads stay on the ground.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bipeds.urdf.dynamics import BodyDynamics
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.parameters import BodyParameters, Pad

FRICTION = 0.6  # traction / normal force asked of a support at most (below any mu the suite offers but 0.1-0.5)
HARD = 10.0  # weight of the friction cap and of a passive joint's zero force against the outputs
DAMPING = 1e-3  # weight of the penalty on every unknown: singular poses (straight knees) stay finite
STEP = 1e-6  # s, finite-difference step of the contact drift


@dataclass
class Demand:
    """What one solve asks for: output rows ``C`` (over qdd) with their accelerations, the pads
    held on the ground, the normal force fixed at some of them (their traction then zero), and
    actuators left passive (zero force)."""

    outputs: list = field(default_factory=list)  # (row over q, desired acceleration)
    supports: list = field(default_factory=list)  # Pads
    normal_forces: dict = field(default_factory=dict)  # index into supports -> N
    passive: list = field(default_factory=list)  # actuator indices


class ComputedTorque:
    """Actuator forces ``u`` meeting a :class:`Demand` on ``params``' dynamics.

    Unknowns ``[qdd, u, lambda]`` (lambda: each support's traction and normal
    force): ``M qdd - S u - J' lambda = -h``, ``J qdd = -Jd qd`` for the
    supports, ``C qdd = y_dd*``, the fixed forces and passive actuators, all
    in damped least squares; a support asked for more traction than
    ``FRICTION`` times its normal force is capped there and the rest solved
    again.  ``actuated``: the joints of ``u``, in order.
    """

    def __init__(self, params: BodyParameters, joint_names, actuated):
        self.params = params
        self.dynamics = BodyDynamics(params)
        if self.dynamics.joint_names != tuple(joint_names):
            raise ValueError(f"observation joints {tuple(joint_names)} differ from the URDF's "
                             f"{self.dynamics.joint_names}")
        self.kin = PlanarKinematics(params, tuple(joint_names))
        self.n = len(joint_names)
        self.S = np.zeros((self.n, len(actuated)))
        for k, joint in enumerate(actuated):
            self.S[list(joint_names).index(joint), k] = 1.0

    def point_jacobian(self, q: np.ndarray, pad: Pad, jacobians: dict | None = None) -> np.ndarray:
        """2 x n: the velocity of ``pad``'s centre per unit joint rate (``jacobians``: the kinematics'
        ``velocity_jacobians(q)``, when the caller has them)."""
        along, below = self.params.pad_center(pad)
        jacobians = self.kin.velocity_jacobians(q) if jacobians is None else jacobians
        return np.array(self.kin.point(jacobians, pad.parent, along, below)[2:])

    def solve(self, q: np.ndarray, qd: np.ndarray, demand: Demand) -> np.ndarray:
        n, m = self.n, self.S.shape[1]
        frames, ahead = self.kin.frames(q, qd), self.kin.frames(q + STEP * qd, qd)
        jacobians, drifts = [], []
        rows_per_rate = self.kin.velocity_jacobians(q) if demand.supports else None
        for pad in demand.supports:
            along, below = self.params.pad_center(pad)
            jacobians.append(self.point_jacobian(q, pad, rows_per_rate))
            now = np.array(self.kin.point(frames, pad.parent, along, below)[2:])
            drifts.append((np.array(self.kin.point(ahead, pad.parent, along, below)[2:]) - now) / STEP)
        J = np.vstack(jacobians) if jacobians else np.zeros((0, n))
        c = J.shape[0]
        unknowns = n + m + c
        rows = [np.hstack([self.dynamics.mass_matrix(q), -self.S, -J.T]), np.hstack([J, np.zeros((c, m + c))]),
                np.hstack([np.array([row for row, _ in demand.outputs]).reshape(-1, n),
                           np.zeros((len(demand.outputs), m + c))])]
        rhs = [-self.dynamics.bias(q, qd), -np.concatenate(drifts) if drifts else np.zeros(0),
               np.array([value for _, value in demand.outputs])]

        def fix(column: int, value: float, weight: float = 1.0) -> None:
            row = np.zeros((1, unknowns))
            row[0, column] = weight
            rows.append(row)
            rhs.append(np.array([weight * value]))

        for k, normal in demand.normal_forces.items():
            fix(n + m + 2 * k, 0.0)
            fix(n + m + 2 * k + 1, normal)
        for k in demand.passive:
            fix(n + k, 0.0, HARD)
        rows.append(DAMPING * np.eye(unknowns))
        rhs.append(np.zeros(unknowns))
        A, b = np.vstack(rows), np.concatenate(rhs)
        solution = np.linalg.lstsq(A, b, rcond=None)[0]
        capped = []
        for k in range(c // 2):
            traction, normal = solution[n + m + 2 * k], solution[n + m + 2 * k + 1]
            if abs(traction) > FRICTION * max(normal, 0.0):
                row = np.zeros(unknowns)
                row[n + m + 2 * k], row[n + m + 2 * k + 1] = 1.0, -math.copysign(FRICTION, traction)
                capped.append(HARD * row)
        if capped:
            solution = np.linalg.lstsq(np.vstack([A] + capped), np.concatenate([b, np.zeros(len(capped))]),
                                       rcond=None)[0]
        return solution[n:n + m]
