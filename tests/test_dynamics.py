"""A body's dynamics (bipeds.urdf.dynamics) and the walker's computed torque against the table's own kinematics
and against Pinocchio."""

import numpy as np
import pytest

from bipeds.baselines.computed_torque import ComputedTorque, Demand
from bipeds.urdf.bodies import body_parameters
from bipeds.urdf.dynamics import BodyDynamics
from bipeds.urdf.kinematics import PlanarKinematics
from bipeds.urdf.parameters import GRAVITY


@pytest.fixture(params=["b2d-5link", "b2d-7link", "m2d-3link"])
def model(request):
    params = body_parameters(request.param)
    dynamics = BodyDynamics(params)
    return params, dynamics, PlanarKinematics(params, dynamics.joint_names)


def random_pose(kin, rng):
    q = rng.uniform(-0.5, 0.5, len(kin.joint_names))
    q[1] += 1.0
    return q


def test_mass_matrix_matches_the_table(model):
    _, dynamics, kin = model
    q = random_pose(kin, np.random.default_rng(0))
    np.testing.assert_allclose(dynamics.mass_matrix(q), kin.mass_matrix(q), atol=2e-3)


def test_gravity_is_the_gradient_of_potential_energy(model):
    params, dynamics, kin = model

    def potential(q):
        com, _ = kin.center_of_mass(q, np.zeros_like(q))
        return kin.total_mass * GRAVITY * com[1]

    q = random_pose(kin, np.random.default_rng(1))
    gradient = [(potential(q + 1e-6 * e) - potential(q - 1e-6 * e)) / 2e-6 for e in np.eye(len(q))]
    np.testing.assert_allclose(dynamics.bias(q, np.zeros_like(q)), gradient, atol=1e-4)


def test_computed_torque_meets_the_demand():
    """Forward dynamics with the solved torques and the held pad gives the demanded accelerations."""
    params = body_parameters("b2d-5link")
    names = BodyDynamics(params).joint_names
    actuated = ["left_hip", "left_knee", "right_hip", "right_knee"]
    solver = ComputedTorque(params, names, actuated)
    rng = np.random.default_rng(2)
    q, qd = random_pose(solver.kin, rng), rng.normal(0.0, 0.3, len(names))
    pad = next(p for p in params.pads if p.name == "left_foot_pad")
    torso = np.eye(len(names))[names.index("root_pitch")]
    outputs = [(torso, 2.0)] + [(np.eye(len(names))[names.index(j)], -1.0) for j in ("left_knee", "right_hip",
                                                                                       "right_knee")]
    u = solver.solve(q, qd, Demand(outputs, [pad]))
    M, h = solver.dynamics.mass_matrix(q), solver.dynamics.bias(q, qd)
    J = solver.point_jacobian(q, pad)
    ahead = solver.point_jacobian(q + 1e-6 * qd, pad)
    drift = (ahead - J) / 1e-6 @ qd
    # [M -J'; J 0] [qdd; lambda] = [S u - h; -drift]
    K = np.block([[M, -J.T], [J, np.zeros((2, 2))]])
    qdd = np.linalg.solve(K, np.concatenate([solver.S @ u - h, -drift]))[:len(names)]
    for row, value in outputs:
        assert row @ qdd == pytest.approx(value, abs=0.05)


def test_models_release_their_clients():
    import gc

    import pybullet as p

    def connected():
        return sum(p.isConnected(i) for i in range(256))

    before = connected()
    for _ in range(20):
        BodyDynamics(body_parameters("b2d-5link"))
    gc.collect()
    assert connected() == before


@pytest.mark.parametrize("key", ["b3d-7link", "b3d-10link", "b2d-7link"])
def test_mass_matrix_and_bias_agree_with_pinocchio_on_any_mount(key):
    """BodyDynamics (PyBullet, its free-base conventions met) against Pinocchio on the same URDF, at random
    states, through the benchmark's explicit conversion of the two conventions."""
    pytest.importorskip("pinocchio")
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "dynamics_backends.py"
    spec = importlib.util.spec_from_file_location("dynamics_backends", path)
    backends = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(backends)
    result = backends.exactness(backends.Backends(key), np.random.default_rng(1))
    assert result["M"]["rel"] < 1e-12 and result["h"]["rel"] < 1e-12, result
