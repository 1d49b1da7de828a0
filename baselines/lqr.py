"""Balance gains by the steady-state LQR (thesis 5.2.1, eqs 5.1-5.6).

Q and R are the thesis' own weighting matrices, kept in each body's record
(:class:`~bipeds.urdf.record.LqrWeights`: 6.1.1-6.1.3 monopeds, printed in the
state order of :mod:`bipeds.urdf.linearize`, angle and rate of each link
from the pin upward; 6.2.1-6.2.4 bipeds on one foot, printed in the thesis'
link order).  Each names the links and inputs its diagonals belong to, and is
placed into the model's own order.  The gains are always computed from the body's linearised model with
``control.lqr``; they change whenever the body's parameters do.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np

from bipeds.urdf.bodies import record
from bipeds.urdf.linearize import LinearModel, pinned_model
from bipeds.urdf.parameters import BodyParameters


def thesis_weights(weights_key: str, model: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """The thesis' Q and R of body ``weights_key``'s record, in ``model``'s state and input order."""
    weights = record(weights_key).lqr_weights
    links, q_diag, inputs, r_diag = weights.links, weights.q_diag, weights.inputs, weights.r_diag
    states = [name for link in links for name in (f"theta_{link}", f"dtheta_{link}")]
    Q = np.zeros((len(model.states),) * 2)
    R = np.zeros((len(model.inputs),) * 2)
    for name, value in zip(states, q_diag):
        Q[model.states.index(name), model.states.index(name)] = value
    for name, value in zip(inputs, r_diag):
        R[model.inputs.index(name), model.inputs.index(name)] = value
    return Q, R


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
def balance_gains(params: BodyParameters, dt: float | None = None, weights: str | None = None,
                  free_pose: tuple = ()) -> BalanceGains:
    """LQR gains of ``params`` about its pinned equilibrium (5.8, 5.9).

    ``weights`` names the body whose record's weights are used (default: the body's key; a
    biped's virtual leg uses its matching monoped's); ``free_pose`` places a biped's
    free leg (see :func:`~bipeds.urdf.linearize.pinned_model`).

    With ``dt=None`` the thesis' continuous design (5.5, 5.6), whose gains
    are the ones printed in 6.1; with a control period ``dt`` the same
    weights on the zero-order-hold model (``control.dlqr``), which is what a
    controller sampled every ``dt`` seconds must use: the continuous 3-link
    design has a closed-loop pole near -360 rad/s that a 60 Hz loop cannot
    follow.  Poles are then reported as continuous equivalents, ln(z) / dt.
    """
    model = pinned_model(params, free_pose)
    Q, R = thesis_weights(weights or params.key, model)
    if dt is None:
        K, _, poles = control.lqr(model.A, model.B, Q, R)
    else:
        discrete = control.c2d(control.ss(model.A, model.B, np.eye(len(model.A)), 0), dt)
        K, _, z = control.dlqr(discrete.A, discrete.B, Q, R)
        poles = np.log(np.asarray(z, dtype=complex)) / dt
    return BalanceGains(np.asarray(K), Q, R, model, np.asarray(poles))
