"""Balance gains by the steady-state LQR (thesis 5.2.1, eqs 5.1-5.6).

Q and R are the thesis' own weighting matrices (6.1.1-6.1.3), in the state
order of :mod:`bipeds.baselines.linearize` (angle, rate of each link from the
pin upward) and its input order (joints from the pin upward).  The gains are
always computed from the body's linearised model with ``control.lqr``; they
change whenever the body's parameters do.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np

from bipeds.baselines.linearize import LinearModel, pinned_model
from bipeds.urdf.parameters import BodyParameters

THESIS_WEIGHTS = {
    # 6.1.1: Q = diag(50, 1, 50, 1) on (leg, leg rate, body, body rate), R = 100
    "m2d-2link": (np.diag([50.0, 1.0, 50.0, 1.0]), np.array([[100.0]])),
    # 6.1.2: Q = diag(5, 50, 5, 50, 50, 50), R = I (knee, hip)
    "m2d-3link": (np.diag([5.0, 50.0, 5.0, 50.0, 50.0, 50.0]), np.eye(2)),
    # 6.1.3: the same Q, R = diag(50, 1, 1) (ankle, knee, hip)
    "m2d-4link": (np.diag([5.0, 50.0, 5.0, 50.0, 50.0, 50.0]), np.diag([50.0, 1.0, 1.0])),
}


@dataclass(frozen=True)
class BalanceGains:
    """State feedback ``u = -K (x - x*)`` with its model, weights and poles."""

    K: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    model: LinearModel
    closed_loop_poles: np.ndarray

    def as_dict(self) -> dict:
        poles = self.closed_loop_poles
        return {
            "K": self.K.tolist(), "states": list(self.model.states), "inputs": list(self.model.inputs),
            "Q": self.Q.tolist(), "R": self.R.tolist(),
            "closed_loop_eigenvalues": [[float(z.real), float(z.imag)] for z in poles],
        }


@lru_cache(maxsize=32)
def balance_gains(params: BodyParameters, dt: float | None = None) -> BalanceGains:
    """LQR gains of ``params`` about its pinned upright equilibrium (5.8).

    With ``dt=None`` the thesis' continuous design (5.5, 5.6), whose gains
    are the ones printed in 6.1; with a control period ``dt`` the same
    weights on the zero-order-hold model (``control.dlqr``), which is what a
    controller sampled every ``dt`` seconds must use: the continuous 3-link
    design has a closed-loop pole near -360 rad/s that a 60 Hz loop cannot
    follow.  Poles are then reported as continuous equivalents, ln(z) / dt.
    """
    model = pinned_model(params)
    Q, R = THESIS_WEIGHTS[params.key]
    if dt is None:
        K, _, poles = control.lqr(model.A, model.B, Q, R)
    else:
        discrete = control.c2d(control.ss(model.A, model.B, np.eye(len(model.A)), 0), dt)
        K, _, z = control.dlqr(discrete.A, discrete.B, Q, R)
        poles = np.log(np.asarray(z, dtype=complex)) / dt
    return BalanceGains(np.asarray(K), Q, R, model, np.asarray(poles))
