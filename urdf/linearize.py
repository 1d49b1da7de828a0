"""Linearise a body about upright with its foot pinned to the ground (thesis 5.8).

The thesis designs every balance controller on a model whose foot is attached
to the ground by a revolute joint: a double inverted pendulum for the 2-link
monoped, a triple one for the 3-link, and for the 4-link a triple pendulum
standing on a fixed foot with the ankle torque as an extra input (5.8).  This
module builds that model numerically from the body's own URDF: the pendulum's
coordinates are the absolute angles of the links from the pin up to the body
(3.1), every other link keeps its upright pose, the hip position follows from
the pin, and PyBullet supplies the mass matrix and the gravity forces
(``calculateMassMatrix`` and ``calculateInverseDynamics`` with zero rates and
accelerations).  Reduced by the velocity map ``qd = T(theta) theta_d``::

    (T' M T) theta_dd + T' G(q(theta)) + T' D T theta_d = T' S u

which is linearised by central differences into ``x_d = A x + B u`` with the
state ordered as the thesis prints its gains: angle then rate of each link
from the pin upward (6.1.1: leg, body).

A biped pinned at one foot (single support, 6.2.1-6.2.3 "one foot touching")
adds its free leg's links after the body, from the hip down (its foot, under
an independent joint servo, is held).  The free leg is held at ``free_pose``
and the stance leg leans, straight, until the centre of mass is over the pin:
that equilibrium needs the static torques ``u0``, part of the model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bipeds.urdf.dynamics import BodyDynamics
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.parameters import BodyParameters

STEP = 1e-5  # rad, central-difference step


@dataclass(frozen=True)
class LinearModel:
    """``x_d = A x + B u`` about the pinned upright equilibrium."""

    A: np.ndarray
    B: np.ndarray
    states: tuple[str, ...]  # e.g. ("theta_leg", "dtheta_leg", "theta_torso", "dtheta_torso")
    inputs: tuple[str, ...]  # joint names, from the pin upward
    links: tuple[str, ...]  # state links: the pendulum from the pin upward, then a free leg from the hip down
    equilibrium: dict  # absolute angle of every state link at equilibrium
    u0: np.ndarray  # static input torques that hold the equilibrium (zero when upright)


def pendulum_links(params: BodyParameters) -> tuple[str, ...]:
    """Links of the pinned pendulum, from the pin up to the body (5.8)."""
    if params.pinned_at in {pad.name for pad in params.pads}:
        name = next(pad.parent for pad in params.pads if pad.name == params.pinned_at)
    else:  # pinned at a joint: the pendulum starts at that joint's parent
        name = next(s.parent for s in params.segments if s.joint == params.pinned_at)
    chain = []
    while name is not None:
        seg = params.segment(name)
        if seg.length > 0.0:
            chain.append(seg.name)
        name = seg.parent
    return tuple(chain)


def free_links(params: BodyParameters) -> tuple[str, ...]:
    """Links of a biped's free leg (not the pendulum, not a foot), from the hip down."""
    chain = pendulum_links(params)
    return tuple(s.name for s in params.segments
                 if s.length > 0.0 and s.name not in chain and s.role != "foot")


def pinned_model(params: BodyParameters, free_pose: tuple = ()) -> LinearModel:
    """The thesis' pinned-foot linear model of ``params`` (see module docstring).

    ``free_pose``: (link, absolute angle) pairs placing the free leg's links.
    """
    dynamics = BodyDynamics(params)
    return _linearise(params, dynamics.joint_names, dict(free_pose), mass_matrix=dynamics.mass_matrix,
                      gravity=lambda q: dynamics.bias(q, np.zeros(len(q))))


def _linearise(params, joint_names, free_pose, mass_matrix, gravity) -> LinearModel:
    kin = PlanarKinematics(params, joint_names)
    chain, free = pendulum_links(params), free_links(params)
    links = chain + free
    equilibrium = {name: free_pose.get(name, params.segment(name).angle) for name in links}
    held = {s.name: s.angle for s in params.segments if s.length > 0.0 and s.name not in links}
    pin_link, pin_along = params.pin_point()
    column = {name: k for k, name in enumerate(joint_names)}

    def q_of(theta: np.ndarray) -> np.ndarray:
        q = kin.joint_vector(0.0, 0.0, {**held, **dict(zip(links, theta))})
        x, z, _, _ = kin.point(kin.frames(q), pin_link, pin_along)
        q[0], q[1] = -x, -z  # the pin stays at the origin
        return q

    def velocity_map(theta: np.ndarray) -> np.ndarray:
        columns = [(q_of(theta + STEP * e) - q_of(theta - STEP * e)) / (2 * STEP) for e in np.eye(len(theta))]
        return np.array(columns).T

    if free:  # lean the straight stance leg until the centre of mass is over the pin
        lean = kin.balancing_lean({**held, **equilibrium}, chain[:-1], (pin_link, pin_along))
        equilibrium.update({n: equilibrium[n] + lean for n in chain[:-1]})
    theta0 = np.array([equilibrium[n] for n in links])
    T = velocity_map(theta0)
    M = T.T @ mass_matrix(q_of(theta0)) @ T

    def generalised_gravity(theta):
        return velocity_map(theta).T @ gravity(q_of(theta))

    stiffness = np.array([(generalised_gravity(theta0 + STEP * 10 * e) - generalised_gravity(theta0 - STEP * 10 * e))
                          / (2 * STEP * 10) for e in np.eye(len(links))]).T

    # the pin joint (an ankle), then the joints of the state links: from the pin upward, then the free leg
    inputs = [params.pinned_at] if params.pinned_at in column else []
    inputs += [params.segment(n).joint for n in links if params.segment(n).joint is not None]
    S = np.zeros((len(joint_names), len(inputs)))
    damping = np.zeros(len(joint_names))
    for k, joint in enumerate(inputs):
        S[column[joint], k] = 1.0
        damping[column[joint]] = next(s.damping for s in params.segments if s.joint == joint)
    M_inv = np.linalg.inv(M)
    n = len(links)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -M_inv @ stiffness
    A[n:, n:] = -M_inv @ (T.T @ np.diag(damping) @ T)
    B = np.vstack([np.zeros((n, len(inputs))), M_inv @ T.T @ S])
    u0 = np.linalg.lstsq(T.T @ S, generalised_gravity(theta0), rcond=None)[0]
    order = [i for k in range(n) for i in (k, n + k)]  # angle, rate per link
    states = tuple(name for link in links for name in (f"theta_{link}", f"dtheta_{link}"))
    return LinearModel(A[np.ix_(order, order)], B[order], states, tuple(inputs), links, equilibrium,
                       np.where(np.abs(u0) < 1e-9, 0.0, u0))
