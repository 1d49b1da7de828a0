"""The controllers' own kinematics agree with what PyBullet simulates."""

import numpy as np
import pybullet as p
import pytest

from pybullet_utils import bullet_client

import bipeds

from bipeds.urdf.bodies import all_parameter_sets
from bipeds.urdf.generate import urdf_path
from bipeds.urdf.kinematics import PlanarKinematics, TreeKinematics
from bipeds.urdf.parameters import EXTENSION_RANGE
from bipeds.urdf.physics import Body
from bipeds.urdf.record import model_of

_SETS = {params.name: params for params in all_parameter_sets()}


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


def _pybullet_frames(client, robot):
    frames = {}
    for j in range(client.getNumJoints(robot)):
        state = client.getLinkState(robot, j, computeForwardKinematics=1)
        T = np.eye(4)
        T[:3, :3] = np.array(client.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        T[:3, 3] = state[4]
        frames[client.getJointInfo(robot, j)[12].decode()] = T
    return frames


@pytest.mark.parametrize("name", sorted(_SETS))
def test_tree_kinematics_is_pybullets_in_3d_and_the_planar_kinematics_projected(name):
    """Every link frame, the centre of mass and the pads of every body (planar and spatial) at random joint
    values, from the body description alone, are PyBullet's; a planar body's PlanarKinematics gives the
    same centre of mass and pads, projected onto its plane."""
    params = _SETS[name]
    model = model_of(params)
    kin = TreeKinematics(model)
    client = bullet_client.BulletClient(p.DIRECT)
    rng = np.random.default_rng(7)
    try:
        floating = model.mount == "floating"
        robot = client.loadURDF(str(urdf_path(name)), useFixedBase=not floating, flags=p.URDF_USE_INERTIA_FROM_FILE)
        body = Body(client, params, urdf_path(name))
        client.removeBody(robot)
        q = rng.uniform(-0.6, 0.6, len(kin.joint_names))
        extensions = np.array(["extension" in n for n in body.joint_names], dtype=bool)
        q[extensions] = rng.uniform(*EXTENSION_RANGE, int(extensions.sum()))  # a spatial slide stops at 0.3 m
        base = np.eye(4)
        if floating:
            base[:3, 3] = (0.3, -0.2, 1.5)
            state_q = np.concatenate([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], q])
            body.set_state(state_q, np.zeros(len(state_q) - 1))
            com_local = client.getDynamicsInfo(body.id, -1)[3]  # the base's centre of mass in its frame
            client.resetBasePositionAndOrientation(body.id, (base[:3, 3] + com_local).tolist(), (0, 0, 0, 1))
        else:
            body.set_state(q, np.zeros_like(q))
        frames = kin.frames(dict(zip(body.joint_names, q)), base)  # PyBullet orders joints by its own tree walk
        pybullet = _pybullet_frames(client, body.id)
        for link, T in pybullet.items():
            np.testing.assert_allclose(frames[link], T, atol=1e-6, err_msg=f"{name}: {link}")
        in_order = kin.frames(np.array([dict(zip(body.joint_names, q))[n] for n in kin.joint_names]), base)
        pads = kin.frames(dict(zip(body.joint_names, q)), base, pads_only=True)
        assert all((in_order[link] == T).all() for link, T in frames.items())
        assert {pad.name for pad in model.pads} <= set(pads) <= set(frames)
        assert all((frames[link] == T).all() for link, T in pads.items())
        reading = body.read(-1)
        np.testing.assert_allclose(kin.center_of_mass(frames), reading.com_3d, atol=1e-6)
        np.testing.assert_allclose(kin.pad_positions(frames), reading.pad_positions_3d, atol=1e-6)
        if not floating:
            a = body.plane_axis
            np.testing.assert_allclose(reading.com, reading.com_3d[[a, 2]])
            planar = PlanarKinematics(params, body.joint_names)
            com, _ = planar.center_of_mass(q, np.zeros_like(q))
            np.testing.assert_allclose(com, kin.center_of_mass(frames)[[a, 2]], atol=1e-12)
            plane_frames = planar.frames(q)
            for pad, position in zip(params.pads, kin.pad_positions(frames)):
                along, below = params.pad_center(pad)
                np.testing.assert_allclose(planar.point(plane_frames, pad.parent, along, below)[:2], position[[a, 2]],
                                           atol=1e-12)
    finally:
        client.disconnect()


@pytest.mark.parametrize("body", ["m2d-2link", "b2d-3link", "b2d-7link"])
def test_velocity_jacobians_are_the_frames_of_each_unit_rate_to_the_bit(body):
    """The one-pass Jacobians (computed torque's pad rows, the angular momentum row) are the per-column
    computations they replace, bit for bit: the reference trajectories do not move."""
    base = bipeds.make(body, "balance").unwrapped
    try:
        kin = PlanarKinematics(base.params, base.body.joint_names)
        rng = np.random.default_rng(1)
        n = len(kin.joint_names)
        for _ in range(20):
            q = rng.normal(size=n)
            rows = kin.velocity_jacobians(q)
            for j, unit in enumerate(np.eye(n)):
                single = kin.frames(q, unit)
                for name, entry in single.items():
                    assert entry[:3] == rows[name][:3]
                    assert tuple(float(r[j]) for r in rows[name][3:]) == tuple(float(v) for v in entry[3:])
    finally:
        base.close()


def test_a_segment_the_body_lacks_is_named_in_the_error():
    with pytest.raises(KeyError, match="no segment 'tail'"):
        _SETS["b2d-5link"].segment("tail")
