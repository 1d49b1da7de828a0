"""The URDFs are the generator's output and carry the thesis' masses and lengths."""

import math
import xml.etree.ElementTree as ET

import pybullet as p
import pytest
from pybullet_utils import bullet_client

from bipeds.urdf.bodies import BODIES, RECORDS, all_parameter_sets
from bipeds.urdf.generate import body_urdf, urdf_path
from bipeds.urdf.parameters import GRAVITY, PAD_STIFFNESS, BodyParameters

_KNEE_LEG = {"thigh": (0.5, 0.5), "shank": (0.5, 0.5)}
_FOOT = {"foot": (0.2, 0.3)}


def _legs(**links):
    return {f"{side}_{name}": value for side in ("left", "right") for name, value in links.items()}


# Tables 6.1, 6.3, 6.5 (monopeds), 6.7 / 6.16 (b2d-3link's two sets), 6.9 / 6.18, 6.11 / 6.20:
# (mass kg, length m) per link, keyed by the parameter set's name
THESIS_TABLES = {
    "m2d-2link": {"torso": (2.0, 2.0), "leg": (1.0, 1.0)},
    "m2d-3link": {"torso": (2.0, 2.0), **_KNEE_LEG},
    "m2d-4link": {"torso": (2.0, 2.0), **_KNEE_LEG, **_FOOT},
    "b2d-3link-balance": {"torso": (2.0, 2.0), "left_leg": (1.0, 1.2), "right_leg": (1.0, 1.0)},
    "b2d-3link-walk": {"torso": (2.0, 2.0), **_legs(leg=(0.5, 0.5))},
    "b2d-5link": {"torso": (2.0, 2.0), **_legs(**_KNEE_LEG)},
    "b2d-7link": {"torso": (2.0, 2.0), **_legs(**_KNEE_LEG, **_FOOT)},
    "bf2d-3link": {"torso": (2.0, 2.0), "left_leg": (0.5, 1.0), "right_leg": (0.5, 0.5)},  # Table 6.13
}
SETS = {body.name: body for body in all_parameter_sets() if isinstance(body, BodyParameters)}  # planar; test_dh: spatial


def test_every_parameter_set_has_its_thesis_table():
    assert sorted(SETS) == sorted(THESIS_TABLES)


@pytest.mark.parametrize("name", sorted(SETS))
def test_shipped_urdf_is_the_generator_output(name):
    assert urdf_path(name).read_text() == body_urdf(SETS[name]), "regenerate: python -m bipeds.urdf.generate"


@pytest.mark.parametrize("key", sorted(THESIS_TABLES))
def test_urdf_masses_and_lengths_match_the_thesis_table(key):
    root = ET.parse(urdf_path(key)).getroot()
    links = {link.get("name"): link for link in root.findall("link")}
    for name, (mass, length) in THESIS_TABLES[key].items():
        assert float(links[name].find("inertial/mass").get("value")) == pytest.approx(mass)
        cylinder = links[name].find("visual/geometry/cylinder")
        assert float(cylinder.get("length")) == pytest.approx(length)
        # uniform rod: inertia m l^2 / 12 about the pitch axis (y)
        assert float(links[name].find("inertial/inertia").get("iyy")) == pytest.approx(mass * length**2 / 12)


@pytest.mark.parametrize("key", sorted(THESIS_TABLES))
def test_pybullet_loads_the_thesis_masses(key):
    client = bullet_client.BulletClient(p.DIRECT)
    try:
        robot = client.loadURDF(str(urdf_path(key)), useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE)
        masses = {}
        for j in range(client.getNumJoints(robot)):
            masses[client.getJointInfo(robot, j)[12].decode()] = client.getDynamicsInfo(robot, j)[0]
        for name, (mass, _) in THESIS_TABLES[key].items():
            assert masses[name] == pytest.approx(mass)
        assert masses["slider_x"] == masses["slider_z"] == 0.0
    finally:
        client.disconnect()


def test_leg_length_is_hip_to_ground():
    """A standing 3-link monoped's hip is thigh + shank above the ground, less its pad's static
    deflection under the body's weight (it stands sunk by that much)."""
    import bipeds

    env = bipeds.make("m2d-3link", "balance", scenario="still")
    try:
        obs, _ = env.reset(seed=0)
        deflection = env.unwrapped.body.total_mass * GRAVITY / PAD_STIFFNESS
        assert obs[1] == pytest.approx(1.0 - deflection, abs=1e-6)
    finally:
        env.close()


@pytest.mark.parametrize("key, variant, length", [
    ("m2d-2link", None, 1.0), ("m2d-3link", None, 1.0), ("m2d-4link", None, 1.0),  # Tables 6.1, 6.3, 6.5
    ("b2d-3link", "balance", 1.2), ("b2d-3link", "walk", 0.5),  # Tables 6.7, 6.16: the left leg
    ("b2d-5link", None, 1.0), ("b2d-7link", None, 1.0), ("bf2d-3link", None, 1.0)])  # 6.9, 6.11, 6.13
def test_leg_length_sums_the_tables_hanging_links(key, variant, length):
    from bipeds.urdf.bodies import body_parameters

    assert body_parameters(key, variant).leg_length == pytest.approx(length)


def test_changed_parameters_are_validated():
    body = BODIES["m2d-2link"]
    with pytest.raises(ValueError, match="link_masses"):
        body.with_changes(masses={"torso": -1.0})
    with pytest.raises(ValueError, match="no link"):
        body.with_changes(lengths={"arm": 1.0})
    assert body.with_changes(masses={"torso": 3.0}).segment("torso").mass == 3.0
    assert math.isclose(body.segment("torso").mass, 2.0)


@pytest.mark.parametrize("name", sorted(p.stem for p in urdf_path("x").parent.glob("*.urdf")))
def test_every_shipped_urdf_parses_in_yourdfpy(name):
    """A second parser reads each URDF (planar and spatial) as PyBullet does: same links and joints."""
    yourdfpy = pytest.importorskip("yourdfpy")
    robot = yourdfpy.URDF.load(str(urdf_path(name)), build_scene_graph=True, load_meshes=False)
    root = ET.parse(urdf_path(name)).getroot()
    assert sorted(robot.link_map) == sorted(link.get("name") for link in root.findall("link"))
    assert sorted(robot.joint_map) == sorted(joint.get("name") for joint in root.findall("joint"))
    assert robot.validate()


@pytest.mark.parametrize("key", sorted(RECORDS))
def test_spatial_joints_stop_at_their_range_of_motion_and_planar_ones_turn_freely(key):
    """PyBullet reads each spatial joint's range of motion (``bipeds.urdf.joint_ranges``) from the URDF; the
    planar bodies keep the thesis' unlimited joints."""
    from bipeds.urdf.joint_ranges import EXTENSION_LIMIT, RANGE_OF_MOTION
    from bipeds.urdf.record import model_of

    params = RECORDS[key].parameters
    model = model_of(params)
    roles = {joint.name: joint.role for joint in model.joints}
    client = bullet_client.BulletClient(p.DIRECT)
    try:
        robot = client.loadURDF(str(urdf_path(params.name)), flags=p.URDF_USE_INERTIA_FROM_FILE)
        for j in range(client.getNumJoints(robot)):
            info = client.getJointInfo(robot, j)
            name, kind, lower, upper = info[1].decode(), info[2], info[8], info[9]
            if kind == p.JOINT_FIXED or name.startswith("root_"):
                continue
            if model.mount != "floating":
                assert kind == p.JOINT_PRISMATIC or lower > upper, (name, lower, upper)  # PyBullet: no limit
            elif kind == p.JOINT_REVOLUTE:
                half = RANGE_OF_MOTION[roles[name]]
                assert (lower, upper) == pytest.approx((-half, half)), name
            else:
                assert (lower, upper) == pytest.approx((-EXTENSION_LIMIT, EXTENSION_LIMIT)), name
    finally:
        client.disconnect()
