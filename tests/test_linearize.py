"""The numerical pinned-foot model equals hand-derived inverted pendulums.

Derivation (uniform rods, absolute angles theta_i from the pin upward, link i
of mass m_i, length l_i, centre at c_i = l_i / 2, inertia I_i = m_i l_i^2/12,
mu_i = sum of the masses above link i):

    M_ii = I_i + m_i c_i^2 + l_i^2 mu_i
    M_ij = l_i (m_j c_j + l_j mu_j) cos(theta_i - theta_j)        (i < j)
    V    = g sum_i (m_i c_i + l_i mu_i) sin(theta_i)

so about the upright pose (theta_i = pi/2) the linear model is
M dd(theta) = g diag(m_i c_i + l_i mu_i) d(theta) - D d(theta)/dt + S u,
with u_k the torque of the joint below link k (+ on link k, - on link k-1)
and D the joint damping mapped onto the absolute rates.  A URDF joint's torque
acts + on its child, which for these bodies is the *lower* link (the tree is
rooted at the body link), so the suite's inputs are the negative of u.  (The thesis' printed
linear equations 4.41-4.44 drop the coupling terms; this keeps them.)
"""

import numpy as np
import pytest

from bipeds.urdf.bodies import BODIES
from bipeds.urdf.linearize import pinned_model
from bipeds.urdf.parameters import GRAVITY


def analytic_chain(masses, lengths, joint_damping, torque_joints):
    """(A, B) in (angles, rates) order for a pinned chain of uniform rods."""
    n = len(masses)
    c = [l / 2 for l in lengths]
    above = [sum(masses[k + 1:]) for k in range(n)]
    M = np.zeros((n, n))
    for i in range(n):
        M[i, i] = masses[i] * lengths[i] ** 2 / 12 + masses[i] * c[i] ** 2 + lengths[i] ** 2 * above[i]
        for j in range(i + 1, n):
            M[i, j] = M[j, i] = lengths[i] * (masses[j] * c[j] + lengths[j] * above[j])
    G = np.diag([GRAVITY * (masses[i] * c[i] + lengths[i] * above[i]) for i in range(n)])
    relative = np.eye(n) - np.eye(n, k=-1)  # joint k rate = theta_k - theta_{k-1}; joint 0 is the pin
    D = relative.T @ np.diag(joint_damping) @ relative
    S = relative.T[:, torque_joints]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [Minv @ G, -Minv @ D]])
    B = np.vstack([np.zeros((n, len(torque_joints))), Minv @ S])
    return A, B


def interleaved(model):
    n = len(model.links)
    order = np.argsort([i for k in range(n) for i in (k, n + k)])
    return model.A[np.ix_(order, order)], model.B[order]


def test_double_inverted_pendulum_2link():
    model = pinned_model(BODIES["m2d-2link"])
    A, B = interleaved(model)
    A_ref, B_ref = analytic_chain([1.0, 2.0], [1.0, 2.0], [0.0, 0.0], [1])
    # the extension's 50 g foot is a point mass at the pin: it leaves the model unchanged
    np.testing.assert_allclose(A, A_ref, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(B, -B_ref, rtol=1e-5, atol=1e-6)
    assert model.links == ("leg", "torso") and model.inputs == ("hip",)


def test_triple_inverted_pendulum_3link():
    model = pinned_model(BODIES["m2d-3link"])
    A, B = interleaved(model)
    A_ref, B_ref = analytic_chain([0.5, 0.5, 2.0], [0.5, 0.5, 2.0], [0.0, 0.1, 0.1], [1, 2])
    np.testing.assert_allclose(A, A_ref, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(B, -B_ref, rtol=1e-5, atol=1e-6)
    assert model.inputs == ("knee", "hip")


def test_4link_is_a_triple_pendulum_on_a_fixed_foot_with_ankle_input():
    model = pinned_model(BODIES["m2d-4link"])
    A, B = interleaved(model)
    A_ref, B_ref = analytic_chain([0.5, 0.5, 2.0], [0.5, 0.5, 2.0], [0.1, 0.1, 0.1], [0, 1, 2])
    np.testing.assert_allclose(A, A_ref, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(B, -B_ref, rtol=1e-5, atol=1e-6)
    assert model.inputs == ("ankle", "knee", "hip")


@pytest.mark.parametrize("scale", [0.5, 2.0])
def test_linearisation_follows_the_parameters(scale):
    body = BODIES["m2d-3link"].with_changes(masses={"torso": 2.0 * scale}, lengths={"thigh": 0.5 * scale})
    A, _ = interleaved(pinned_model(body))
    A_ref, _ = analytic_chain([0.5, 0.5, 2.0 * scale], [0.5, 0.5 * scale, 2.0], [0.0, 0.1, 0.1], [2, 1])
    np.testing.assert_allclose(A, A_ref, rtol=1e-5, atol=1e-6)
