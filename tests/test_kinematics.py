"""The controllers' own kinematics agree with what PyBullet simulates."""

import numpy as np
import pybullet as p
import pytest

import bipeds
from bipeds.urdf.kinematics import PlanarKinematics


@pytest.mark.parametrize("body", ["m2d-2link", "m2d-3link", "m2d-4link"])
def test_centre_of_mass_angles_and_mass_matrix_match_pybullet(body):
    env = bipeds.make(body, "drop")
    base = env.unwrapped
    try:
        kin = PlanarKinematics(base.params, base.body.joint_names)
        rng = np.random.default_rng(3)
        for _ in range(5):
            n = len(base.body.movable)
            q, qd = rng.normal(size=n) * 0.5, rng.normal(size=n)
            q[1] += 3.0
            base.body.set_state(q, qd)
            reading = base.body.read(base.ground)
            com, com_velocity = kin.center_of_mass(q, qd)
            np.testing.assert_allclose(com, reading.com, atol=1e-9)
            np.testing.assert_allclose(com_velocity, reading.com_velocity, atol=1e-9)
            np.testing.assert_allclose(list(kin.absolute_angles(q).values()), reading.link_angles, atol=1e-12)
            M = np.array(p.calculateMassMatrix(base.body.id, list(q), physicsClientId=base._client._client))
            np.testing.assert_allclose(kin.mass_matrix(q), M, atol=1e-4)
    finally:
        env.close()


def test_angular_momentum_is_conserved_in_flight():
    env = bipeds.make("m2d-3link", "drop", scenario="still")
    base = env.unwrapped
    try:
        obs, _ = env.reset(seed=0)
        kin = PlanarKinematics(base.params, base.body.joint_names)
        n = len(base.body.movable)
        base.body.set_state(obs[:n], np.array([0.0, 0.0, 0.5, -2.0, 3.0]))
        momenta = []
        for _ in range(10):
            obs, *_ = env.step(np.zeros(2))  # joint damping only: internal torques
            q, qd = obs[:n].astype(float), obs[n:2 * n].astype(float)
            momenta.append(kin.angular_momentum_row(q) @ qd)
        assert np.ptp(momenta) < 0.005 * np.max(np.abs(momenta))
    finally:
        env.close()
