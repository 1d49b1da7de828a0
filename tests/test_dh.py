"""The spatial bodies are their D-H tables (eq 4.4, Tables 4.2-4.10): frames, joint axes, DOF counts."""

import math

import numpy as np
import pybullet as p
import pytest
from pybullet_utils import bullet_client

from bipeds.urdf.bodies import RECORDS
from bipeds.urdf.dh import BASE_ROWS, dh_transform, rotation_of
from bipeds.urdf.generate import urdf_path
from bipeds.urdf.model import urdf_text

# Table 4.1 / 4.2.3-4.2.4 / 6.5.2: six floating DOF plus the joints, kinematic extensions not counted
THESIS_DOF = {"m3d-2link": 8, "m3d-3link": 9, "m3d-4link": 10, "b3d-3link": 8, "b3d-3link-10dof": 10,
              "b3d-5link": 12, "b3d-7link": 14, "b3d-8link": 15, "b3d-8link-17dof": 17, "b3d-10link": 22}
SPATIAL = sorted(THESIS_DOF)
# where each joint role turns at zero joint angles (x forward, y left, z up)
ROLE_AXES = {"sagittal_hip": 1, "knee": 1, "ankle": 1, "waist": 1, "shoulder": 1,
             "frontal_hip": 0, "frontal_ankle": 0, "body_attachment": 0, "frontal_shoulder": 0}


_KNEE_LEGS = {f"{side}_{part}": (0.5, 0.5) for side in ("left", "right") for part in ("thigh", "shank")}
_FEET = {f"{side}_foot": (0.2, 0.3) for side in ("left", "right")}
_EIGHT_LINK = {"pelvis": (0.5, 0.2), "torso": (1.5, 2.0), **_KNEE_LEGS, **_FEET}
# (mass kg, length m) per link: Table 6.21 for b3d-3link; the planar bodies of the same links for the others
# (Tables 6.1, 6.3, 6.5, 6.9, 6.11), as each body's record documents
LINK_TABLES = {
    "m3d-2link": {"torso": (2.0, 2.0), "leg": (1.0, 1.0)},
    "m3d-3link": {"torso": (2.0, 2.0), "thigh": (0.5, 0.5), "shank": (0.5, 0.5)},
    "m3d-4link": {"torso": (2.0, 2.0), "thigh": (0.5, 0.5), "shank": (0.5, 0.5), "foot": (0.2, 0.3)},
    "b3d-3link": {"torso": (2.0, 2.0), "left_leg": (0.5, 0.5), "right_leg": (0.5, 0.5)},
    "b3d-3link-10dof": {"torso": (2.0, 2.0), "left_leg": (0.5, 0.5), "right_leg": (0.5, 0.5)},
    "b3d-5link": {"torso": (2.0, 2.0), **_KNEE_LEGS},
    "b3d-7link": {"torso": (2.0, 2.0), **_KNEE_LEGS, **_FEET},
    "b3d-8link": _EIGHT_LINK,
    "b3d-8link-17dof": _EIGHT_LINK,
    "b3d-10link": {**_EIGHT_LINK, "left_arm": (0.2, 0.5), "right_arm": (0.2, 0.5)},
}


@pytest.mark.parametrize("key", SPATIAL)
def test_link_masses_and_lengths_are_the_tables(key):
    model = RECORDS[key].models[0]
    massive = {link.name: link for link in model.links if link.inertial is not None and link.inertial.mass > 0.06}
    assert sorted(massive) == sorted(LINK_TABLES[key])
    for name, (mass, length) in LINK_TABLES[key].items():
        link = massive[name]
        assert link.inertial.mass == pytest.approx(mass)
        assert link.visuals[0].size[1] == pytest.approx(length)  # the drawn rod


def test_every_spatial_body_of_the_thesis_has_a_record():
    assert sorted(k for k, r in RECORDS.items() if r.models[0].mount == "floating") == SPATIAL


@pytest.mark.parametrize("key", SPATIAL)
def test_dof_count_is_the_thesis(key):
    model = RECORDS[key].models[0]
    assert model.dof == THESIS_DOF[key]
    client = bullet_client.BulletClient(p.DIRECT)
    try:
        robot = client.loadURDF(str(urdf_path(key)), flags=p.URDF_USE_INERTIA_FROM_FILE)
        infos = [client.getJointInfo(robot, j) for j in range(client.getNumJoints(robot))]
        joints = [i for i in infos if i[2] != p.JOINT_FIXED and not i[1].decode().endswith("leg_extension")]
        assert 6 + len(joints) == THESIS_DOF[key]
    finally:
        client.disconnect()


def test_the_transform_is_eq_4_4():
    alpha, a, d, theta = 0.3, 0.2, -0.4, 1.1
    rot_x = np.eye(4)
    rot_x[1:3, 1:3] = [[math.cos(alpha), -math.sin(alpha)], [math.sin(alpha), math.cos(alpha)]]
    rot_z = np.eye(4)
    rot_z[:2, :2] = [[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]]
    trans_x, trans_z = np.eye(4), np.eye(4)
    trans_x[0, 3], trans_z[2, 3] = a, d
    np.testing.assert_allclose(dh_transform(alpha, a, d, theta), rot_x @ trans_x @ rot_z @ trans_z, atol=1e-15)


def _pose(client, robot, link):
    """World transform of a link's URDF frame (-1: the base, whose PyBullet pose is its inertial frame's)."""
    if link == -1:
        position, orientation = client.getBasePositionAndOrientation(robot)
        local = client.getDynamicsInfo(robot, -1)[3:5]
        position, orientation = client.multiplyTransforms(position, orientation,
                                                          *client.invertTransform(*local))
    else:
        state = client.getLinkState(robot, link, computeForwardKinematics=1)
        position, orientation = state[4], state[5]
    T = np.eye(4)
    T[:3, :3] = np.array(client.getMatrixFromQuaternion(orientation)).reshape(3, 3)
    T[:3, 3] = position
    return T


@pytest.mark.parametrize("key", SPATIAL)
def test_pybullet_frames_are_the_products_of_the_dh_transforms(key):
    """At random base poses and joint angles every D-H frame (joints, fixed end frames, the base) is
    where PyBullet puts the link of that name."""
    body = RECORDS[key].parameters
    client = bullet_client.BulletClient(p.DIRECT)
    rng = np.random.default_rng(len(key))
    try:
        robot = client.loadURDF(str(urdf_path(key)), flags=p.URDF_USE_INERTIA_FROM_FILE)
        link_index = {client.getJointInfo(robot, j)[12].decode(): j for j in range(client.getNumJoints(robot))}
        joint_index = {client.getJointInfo(robot, j)[1].decode(): j for j in range(client.getNumJoints(robot))}
        base_name = body.rows[BASE_ROWS - 1].frame
        link_index[base_name] = -1
        for _ in range(3):
            variables = {row.joint: rng.uniform(-1.0, 1.0) for row in body.rows if row.variable}
            frames = body.frames(variables)
            base = frames[base_name]
            com = client.getDynamicsInfo(robot, -1)[3]
            client.resetBasePositionAndOrientation(robot, (base[:3, :3] @ com + base[:3, 3]).tolist(),
                                                   _quaternion(client, base[:3, :3]))
            for row in body.rows[BASE_ROWS:]:
                if row.variable:
                    client.resetJointState(robot, joint_index[row.joint], variables[row.joint])
            checked = 0
            for row in body.rows[BASE_ROWS - 1:]:
                np.testing.assert_allclose(_pose(client, robot, link_index[row.frame]), frames[row.frame],
                                           atol=1e-6, err_msg=f"{key}: frame {row.frame}")
                checked += 1
            assert checked == len(body.rows) - BASE_ROWS + 1
    finally:
        client.disconnect()


def _quaternion(client, R):
    """xyzw of a rotation matrix, through roll-pitch-yaw (PyBullet's getQuaternionFromEuler)."""
    yaw = math.atan2(R[1, 0], R[0, 0])
    pitch = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    roll = math.atan2(R[2, 1], R[2, 2])
    q = client.getQuaternionFromEuler((roll, pitch, yaw))
    assert np.allclose(rotation_of((roll, pitch, yaw)), R, atol=1e-9), "gimbal lock in the test's random pose"
    return q


@pytest.mark.parametrize("key", SPATIAL)
def test_joint_axes_are_the_tables(key):
    """Each joint turns about the axis its role names at zero joint angles: sagittal hips, knees and
    ankles about the lateral y, frontal hips and ankles and the 8-link bodies' attachment joint about x."""
    body = RECORDS[key].parameters
    frames = body.frames()
    roles = [row.role for row in body.rows[BASE_ROWS:] if row.variable]
    assert "sagittal_hip" in roles
    for row in body.rows[BASE_ROWS:]:
        if not row.variable:
            continue
        axis = frames[row.frame][:3, 2]
        expected = np.zeros(3)
        expected[ROLE_AXES[row.role]] = 1.0
        assert abs(axis @ expected) == pytest.approx(1.0, abs=1e-9), f"{row.joint} ({row.role}) turns about {axis}"
    if key.startswith("b3d-8link") or key == "b3d-10link":
        assert "body_attachment" in roles
    if key not in ("b3d-3link",):
        assert "frontal_hip" in roles


@pytest.mark.parametrize("key", SPATIAL)
def test_spatial_urdf_is_the_generator_output_and_has_a_positive_mass_matrix(key):
    model = RECORDS[key].models[0]
    assert urdf_path(key).read_text() == urdf_text(model), "regenerate: python -m bipeds.urdf.generate"
    client = bullet_client.BulletClient(p.DIRECT)
    try:
        robot = client.loadURDF(str(urdf_path(key)), flags=p.URDF_USE_INERTIA_FROM_FILE)
        n = len([j for j in range(client.getNumJoints(robot)) if client.getJointInfo(robot, j)[2] != p.JOINT_FIXED])
        q = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0] + [0.1] * n
        M = np.array(client.calculateMassMatrix(robot, q))
        assert M.shape == (6 + n, 6 + n)
        assert np.linalg.eigvalsh(M).min() > 0.0
        # PyBullet orders a free base's velocities angular first: the linear block is m I
        np.testing.assert_allclose(M[3:6, 3:6], model.total_mass * np.eye(3), atol=1e-9)
    finally:
        client.disconnect()


def test_passive_frontal_ankles_have_springs_and_no_torque():
    for key in ("b3d-8link-17dof", "b3d-10link"):
        ankles = [j for j in RECORDS[key].models[0].joints if j.role == "frontal_ankle"]
        assert len(ankles) == 2
        assert all(j.passive and j.stiffness > 0 and j.damping > 0 and not j.torque_driven for j in ankles)


@pytest.mark.parametrize("key", ["m3d-4link", "b3d-7link", "b3d-8link", "b3d-8link-17dof", "b3d-10link"])
def test_footed_spatial_bodies_stand_on_their_pads(key):
    """Upright (the base turned by the table's rest rotation) with every joint servoed at zero, a footed
    body stands on its pads: their 3D ground forces carry its weight, push it nowhere sideways, and no
    other link touches the ground."""
    from scipy.spatial.transform import Rotation

    from bipeds.urdf.parameters import GRAVITY, PAD_DAMPING, PAD_STIFFNESS
    from bipeds.urdf.physics import Body

    body = RECORDS[key].parameters
    client = bullet_client.BulletClient(p.DIRECT)
    try:
        client.setGravity(0.0, 0.0, -GRAVITY)
        ground = client.createMultiBody(0, client.createCollisionShape(p.GEOM_PLANE))
        robot = Body(client, body, urdf_path(key))
        for link in robot.pad_links:
            client.changeDynamics(robot.id, link, contactStiffness=PAD_STIFFNESS, contactDamping=PAD_DAMPING)
        n = len(robot.movable)
        q = np.zeros(7 + n)
        q[2], q[3:7] = 5.0, Rotation.from_matrix(body.rest_rotation).as_quat()
        robot.set_state(q, np.zeros(6 + n))
        q[2] -= robot.pad_clearances(lambda x: 0.0).min() + 1e-3
        robot.set_state(q, np.zeros(6 + n))
        client.setJointMotorControlArray(robot.id, robot.movable, p.POSITION_CONTROL, targetPositions=[0.0] * n,
                                         forces=[500.0] * n)
        for _ in range(480):
            client.stepSimulation()
        reading = robot.read(ground)
        weight = robot.total_mass * GRAVITY
        total = reading.pad_forces_3d.sum(axis=0)
        assert reading.pad_contact.all() and not reading.touching_links
        assert total[2] == pytest.approx(weight, rel=0.01)
        assert np.hypot(total[0], total[1]) < 0.01 * weight
        np.testing.assert_allclose(reading.pad_forces, reading.pad_forces_3d[:, [0, 2]])
    finally:
        client.disconnect()


def test_list_bodies_prints_every_record_with_its_dof(capsys):
    from bipeds import cli

    cli.main(["list", "--bodies"])
    lines = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()}
    assert len(lines) == len(RECORDS) == 17
    for key, dof in THESIS_DOF.items():
        assert f"dof={dof} " in lines[key] and "mount=floating" in lines[key]
    assert "tasks=drop,balance,walk,incline,stairs" in lines["b2d-7link"]
