"""Balance gains by the steady-state LQR (thesis 5.2.1, eqs 5.1-5.6).

Q and R are the thesis' own weighting matrices (6.1.1-6.1.3 monopeds, printed
in the state order of :mod:`bipeds.baselines.linearize`: angle, rate of each
link from the pin upward; 6.2.1-6.2.3 bipeds on one foot, printed in the
thesis' link order theta_1.. = body, stance leg, free leg, with the inputs
stance hip, stance knee (ankle), free hip, free knee).  Each entry names the
links and inputs its diagonals belong to, and is placed into the model's own
order.  The 7-link's Q is not printed (6.2.3 gives only R): the 5-link's is
used.  The gains are always computed from the body's linearised model with
``control.lqr``; they change whenever the body's parameters do.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import control
import numpy as np

from bipeds.baselines.linearize import LinearModel, pinned_model
from bipeds.urdf.parameters import BodyParameters

_FIVE_LINK_Q = (50.0, 10.0, 50.0, 5.0, 50.0, 5.0, 100.0, 10.0, 50.0, 5.0)
_FIVE_LINK_ORDER = ("torso", "left_thigh", "left_shank", "right_thigh", "right_shank")
# key -> (state links in the printed order, diag Q (angle, rate per link), inputs in order, diag R)
THESIS_WEIGHTS = {
    # 6.1.1: Q = diag(50, 1, 50, 1) on (leg, leg rate, body, body rate), R = 100
    "m2d-2link": (("leg", "torso"), (50.0, 1.0, 50.0, 1.0), ("hip",), (100.0,)),
    # 6.1.2: Q = diag(5, 50, 5, 50, 50, 50), R = I (knee, hip)
    "m2d-3link": (("shank", "thigh", "torso"), (5.0, 50.0, 5.0, 50.0, 50.0, 50.0), ("knee", "hip"), (1.0, 1.0)),
    # 6.1.3: the same Q, R = diag(50, 1, 1) (ankle, knee, hip)
    "m2d-4link": (("shank", "thigh", "torso"), (5.0, 50.0, 5.0, 50.0, 50.0, 50.0), ("ankle", "knee", "hip"),
                  (50.0, 1.0, 1.0)),
    # 6.2.1 one foot: Q = diag(50, 8, 50, 5, 120, 5), R = diag(1, 0.5)
    "b2d-3link": (("torso", "left_leg", "right_leg"), (50.0, 8.0, 50.0, 5.0, 120.0, 5.0),
                  ("left_hip", "right_hip"), (1.0, 0.5)),
    # 6.2.2 one foot: Q = diag(50, 10, 50, 5, 50, 5, 100, 10, 50, 5), R = I
    "b2d-5link": (_FIVE_LINK_ORDER, _FIVE_LINK_Q, ("left_hip", "left_knee", "right_hip", "right_knee"),
                  (1.0, 1.0, 1.0, 1.0)),
    # 6.2.3 one foot: R = diag(20, 1, 1, 1, 1) (the ankle's weight matches the printed K best); Q as 6.2.2
    "b2d-7link": (_FIVE_LINK_ORDER, _FIVE_LINK_Q, ("left_ankle", "left_hip", "left_knee", "right_hip", "right_knee"),
                  (20.0, 1.0, 1.0, 1.0, 1.0)),
    # 6.2.4 one foot, frontal plane: Q = diag(50, 8, 2000, 5, 50, 5), R = diag(1, 0.5), on the states of the
    # frontal equations (4.107-4.109, A.5): stance leg, body, free leg, so the 2000 holds the body near its
    # equilibrium as 6.2.4's text says.  (A.5's linear model in that order reproduces the printed K within
    # 0.5 % for a fitted body geometry; with the 2000 on the stance leg no geometry comes within 30 %.)
    "bf2d-3link": (("left_leg", "torso", "right_leg"), (50.0, 8.0, 2000.0, 5.0, 50.0, 5.0),
                   ("left_hip", "right_hip"), (1.0, 0.5)),
}


def thesis_weights(weights_key: str, model: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """The thesis' Q and R for ``weights_key``, in ``model``'s state and input order."""
    links, q_diag, inputs, r_diag = THESIS_WEIGHTS[weights_key]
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

    ``weights`` names the THESIS_WEIGHTS entry (default: the body's key; a
    biped's virtual leg uses its monoped's); ``free_pose`` places a biped's
    free leg (see :func:`~bipeds.baselines.linearize.pinned_model`).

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
