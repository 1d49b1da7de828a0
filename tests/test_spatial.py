"""The spatial bodies' environments (3D readings, pushes, falls) and their reference policy."""

import math

import gymnasium as gym
import numpy as np
import pytest

import bipeds.envs  # noqa: F401  (registers the ids)
from bipeds.baselines import reference_policy
from bipeds.envs.posture import outside_support, tilt
from bipeds.train.evaluate import run_episode
from bipeds.urdf.bodies import RECORDS
from bipeds.urdf.parameters import pad_torsion_lever
from bipeds.urdf.pinned import PinnedBody, pinned_model

SPATIAL = ["M3D2Link", "M3D3Link", "M3D4Link", "B3D3Link", "B3D3Link10DOF", "B3D5Link", "B3D7Link", "B3D8Link",
           "B3D8Link17DOF", "B3D10Link"]


def test_the_observation_names_the_free_base_then_the_joints():
    env = gym.make("bipeds/B3D5Link-Balance-v0")
    names = env.unwrapped.observation_names
    assert names[:7] == ["q_base_x", "q_base_y", "q_base_z", "q_base_qx", "q_base_qy", "q_base_qz", "q_base_qw"]
    obs, info = env.reset(seed=0)
    assert len(names) == env.observation_space.shape[0] == 7 + 6 + 2 * 6 + 2
    assert abs(np.linalg.norm(obs[3:7]) - 1.0) < 1e-5
    assert set(info) >= {"body_rpy", "yaw", "lateral_drift", "pad_forces", "pad_positions"}
    assert info["pad_forces"].shape == (2, 3)
    env.close()


def test_standing_pads_carry_the_weight_in_3d():
    env = gym.make("bipeds/B3D8Link17DOF-Balance-v0", scenario="still")
    policy = reference_policy(env)
    obs, info = env.reset(seed=0)
    for _ in range(120):
        obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
        assert not terminated
    weight = env.unwrapped.body.total_mass * 9.81
    assert info["pad_forces"].shape == (8, 3)
    assert abs(info["pad_forces"][:, 2].sum() - weight) < 0.05 * weight
    env.close()


@pytest.mark.parametrize("direction, axis, sign", [(0.0, 0, 1.0), (90.0, 1, 1.0), (180.0, 0, -1.0), (270.0, 1, -1.0)])
def test_a_push_goes_the_way_push_direction_deg_says(direction, axis, sign):
    env = gym.make("bipeds/B3D7Link-Balance-v0", scenario="random", reset_noise_scale=0.0, push_impulse=2.0,
                   push_time=0.0, push_direction_deg=direction)
    env.reset(seed=0)
    for _ in range(12):  # the 0.1 s push
        _, _, _, _, info = env.step(np.zeros(env.action_space.shape))
    velocity = info["com_velocity"]
    assert sign * velocity[axis] > 0.3 and abs(velocity[1 - axis]) < 0.1 * abs(velocity[axis])
    env.close()


def test_a_point_foot_resists_turning_about_the_ground_normal():
    """m3d-2link's body turns about its own axis with 0.013 kg m^2: on a point contact a small torque spun it
    freely; its pad's torsional friction (pad_torsion_lever) slows that."""
    env = gym.make("bipeds/M3D2Link-Balance-v0", scenario="still")
    base = env.unwrapped
    client, body = base._client, base.body.id
    lever = pad_torsion_lever(base.body.total_mass * 9.81)
    assert [client.getDynamicsInfo(body, link)[7] for link in base.body.pad_links] == pytest.approx([lever])
    rates = {}
    for lever in (0.0, lever):
        env.reset(seed=0)
        for link in base.body.pad_links:
            client.changeDynamics(body, link, spinningFriction=lever)
        for _ in range(120):  # 0.5 s of a 0.05 N m turning torque
            client.applyExternalTorque(body, -1, [0.0, 0.0, 0.05], client.WORLD_FRAME)
            client.stepSimulation()
        rates[lever] = client.getBaseVelocity(body)[1][2]
    free, held = rates.values()
    assert free > 0.0 and abs(held) < 0.95 * free
    env.close()


def test_spatial_keywords_are_refused_on_planar_bodies():
    with pytest.raises(ValueError, match="push_direction_deg"):
        gym.make("bipeds/B2D5Link-Balance-v0", push_direction_deg=90.0)
    with pytest.raises(ValueError, match="vy_range"):
        gym.make("bipeds/M2D2Link-Drop-v0", vy_range=(0.0, 1.0))
    with pytest.raises(ValueError, match="twisted"):
        gym.make("bipeds/B3D5Link-Drop-v0", scenario="twisted")


def test_the_thesis_pads_carry_a_standing_body_in_3d():
    env = gym.make("bipeds/B3D7Link-Balance-v0", scenario="still", contact_model="thesis")
    obs, info = env.reset(seed=0)
    weight = env.unwrapped.body.total_mass * 9.81
    assert info["pad_contact"].all() and abs(info["pad_forces"][:, 2].sum() - weight) < 0.02 * weight
    policy = reference_policy(env)
    for _ in range(240):
        obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
        assert not terminated
    assert abs(info["pad_forces"][:, 2].sum() - weight) < 0.05 * weight
    env.close()


def test_the_thesis_pads_keep_inside_the_friction_cone():
    env = gym.make("bipeds/B3D5Link-Drop-v0", contact_model="thesis", mu=0.2, vy_range=(1.0, 1.0),
                   vx_range=(1.0, 1.0))
    policy = reference_policy(env)
    obs, _ = env.reset(seed=0)
    loaded = 0
    for _ in range(120):
        obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
        for force, touching in zip(info["pad_forces"], info["pad_contact"]):
            if touching:
                loaded += 1
                assert np.hypot(force[0], force[1]) <= 0.2 * force[2] * (1 + 1e-6) + 1e-9
        if terminated:
            break
    env.close()
    assert loaded > 20


@pytest.mark.parametrize("body", ["B3D5Link", "B3D7Link"])
def test_the_reference_balances_on_the_thesis_pads(body):
    env = gym.make(f"bipeds/{body}-Balance-v0", contact_model="thesis")
    policy = reference_policy(env)
    outcomes = [run_episode(env, policy, seed)[0].is_success for seed in range(2)]
    env.close()
    assert all(outcomes)


def test_link_masses_and_lengths_reshape_a_spatial_body():
    base = gym.make("bipeds/B3D5Link-Balance-v0").unwrapped
    changed = gym.make("bipeds/B3D5Link-Balance-v0", link_masses={"torso": 3.0},
                       link_lengths={"left_shank": 0.7, "right_shank": 0.7}).unwrapped
    assert changed.body.total_mass == pytest.approx(base.body.total_mass + 1.0)
    _, info = base.reset(seed=0)
    _, longer = changed.reset(seed=0)
    legs = info["com"][2] - info["pad_positions"][:, 2].mean()
    assert longer["com"][2] - longer["pad_positions"][:, 2].mean() > legs + 0.1
    with pytest.raises(ValueError, match="link_lengths.*left_foot"):
        gym.make("bipeds/B3D7Link-Balance-v0", link_lengths={"left_foot": 0.4})


def test_support_and_tilt_geometry():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    assert outside_support(np.array([0.5, 0.5]), square) == 0.0
    assert outside_support(np.array([1.5, 0.5]), square) == pytest.approx(0.5)
    two_feet = np.array([[0.0, -0.1], [0.0, 0.1]])
    assert outside_support(np.array([0.03, 0.0]), two_feet) == pytest.approx(0.03)
    assert outside_support(np.array([0.0, 0.3]), two_feet) == pytest.approx(0.2)
    c, s = math.cos(0.4), math.sin(0.4)
    assert tilt(np.array([[1, 0, 0], [0, c, -s], [0, s, c]])) == pytest.approx(0.4)


def test_a_body_tipped_sideways_has_fallen():
    env = gym.make("bipeds/B3D5Link-Balance-v0", scenario="still")
    env.reset(seed=0)
    for _ in range(600):
        _, _, terminated, _, info = env.step(np.zeros(env.action_space.shape))
        if terminated:
            break
    assert terminated and info["termination_reason"].startswith("fall")
    env.close()


@pytest.mark.parametrize("body, knee_bend", [("b3d-3link", 0.0), ("b3d-5link", 0.0), ("b3d-8link-17dof", 0.0),
                                             ("b3d-8link", 0.3), ("b3d-8link-17dof", 0.3), ("b3d-10link", 0.3),
                                             ("m3d-3link", 0.0)])
def test_the_pinned_model_agrees_with_pybullets_inverse_dynamics(body, knee_bend):
    params = RECORDS[body].parameters
    joints = tuple(j.name for j in params.model().body_joints if j.torque_driven and not j.passive
                   and j.role != "extension")
    model = pinned_model(params, joints, knee_bend)
    assert model.gravity_residual < 1e-6
    mirror = PinnedBody(params, joints).mirror(model.q0)
    P = model.null_space.T @ mirror @ model.null_space
    assert np.abs(P @ model.mass - model.mass @ P).max() < 1e-9  # the planes separate
    assert np.abs(P @ model.stiffness - model.stiffness @ P).max() < 1e-4


@pytest.mark.parametrize("env_id, link_lengths", [("bipeds/B3D8Link-Balance-v0", None),
                                                  ("bipeds/B3D10Link-Balance-v0", None),
                                                  ("bipeds/B3D8Link-Balance-v0", {"left_thigh": 0.6, "left_shank": 0.4})])
def test_a_bent_stance_stands_its_feet_level_on_the_straight_footprint(env_id, link_lengths):
    env = gym.make(env_id, **({"link_lengths": link_lengths} if link_lengths else {}))
    params, joints = env.unwrapped.params, env.unwrapped.torque_joint_names
    env.close()
    pinned = PinnedBody(params, joints)
    straight, bent = pinned.standing(), pinned.standing(0.3)
    frames = pinned.frames(bent)
    axes = pinned.kinematics.joint_axes(frames)
    roles = {j.name: j.role for j in pinned.model.joints}
    knees = [k for k, name in enumerate(pinned.joint_names) if roles[name] == "knee"]
    assert len(knees) == 2
    child = {link.joint.name: link.name for link in pinned.model.links if link.joint is not None}
    parent = {link.name: link.joint.parent for link in pinned.model.links if link.joint is not None}
    bends = [bent[7 + k] * axes[pinned.joint_names[k]][1] for k in knees]  # about the world's +y
    assert bends[0] == pytest.approx(0.3)  # the first knee as asked, the other as its foot's height needs
    assert bends[1] == pytest.approx(0.3) if link_lengths is None else abs(bends[1] - 0.3) > 1e-3
    for k in knees:  # the shank turned back: the knee ahead of the hip
        shank, thigh = child[pinned.joint_names[k]], parent[child[pinned.joint_names[k]]]
        assert frames[shank][0, 3] > frames[thigh][0, 3] + 0.05
    pads = pinned.pads(bent)
    assert np.abs(pads[:, 2]).max() < 1e-9  # every pad on the ground: both feet level, at one height
    np.testing.assert_allclose(pads[:, :2], pinned.pads(straight)[:, :2], atol=1e-6)
    assert pinned.kinematics.center_of_mass(frames)[2] < pinned.kinematics.center_of_mass(pinned.frames(straight))[2]


def test_the_flight_servo_lands_on_the_bent_stance():
    """At rest above the ground the flight's goals are the stance's: the knees bent, each foot level."""
    env = gym.make("bipeds/B3D8Link-Drop-v0")
    policy = reference_policy(env)
    env.close()
    flight, q = policy.flight, policy._q0.copy()
    q[2] += 0.5
    goals = flight.goals(q, np.zeros(3))
    names = policy.torque_joint_names
    for k, name in enumerate(names):
        if name.endswith("knee"):
            assert goals[k] == pytest.approx(q[flight._column[name]])
    for side in ("left", "right"):  # the foot's pitch: the sum of its leg's sagittal turns
        leg = [k for k, name in enumerate(names) if name.startswith(side) and name.split("_", 1)[1] in
               ("hip", "knee", "ankle")]
        assert len(leg) == 3
        assert sum(goals[k] * flight._axis[names[k]][1] for k in leg) == pytest.approx(0.0, abs=1e-9)
        assert goals[leg[1]] != 0.0


@pytest.mark.parametrize("body, seeds", [("B3D8Link", (2, 5, 6)), ("B3D8Link17DOF", (2, 6)), ("B3D10Link", (0, 2))])
def test_pelvis_bipeds_land_random_drops_on_bent_knees(body, seeds):
    """Balanced about straight knees (``KNEE_BEND`` 0), these drops fall: the impact bounces the body off its
    pads or the knees fold until a shank or the body touches."""
    env = gym.make(f"bipeds/{body}-Drop-v0")
    policy = reference_policy(env)
    outcomes = [run_episode(env, policy, seed)[0].is_success for seed in seeds]
    env.close()
    assert all(outcomes)


def test_the_knee_guard_pushes_a_straightening_knee_back_to_its_bent_side():
    from bipeds.baselines.spatial_balance import KNEE_GUARD

    env = gym.make("bipeds/B3D8Link-Balance-v0")
    policy = reference_policy(env)
    env.close()
    q0, qd = policy._q0.copy(), np.zeros(len(policy.body.dynamics.joint_names) + 6)
    assert not policy.knee_guard(q0, qd).any()  # bent by KNEE_BEND: clear of the guard
    rows = [k for k, name in enumerate(policy.torque_joint_names) if name.endswith("knee")]
    columns = [7 + policy.body.joint_names.index(policy.torque_joint_names[k]) for k in rows]
    bent_side = np.sign(q0[columns])
    for bend in (KNEE_GUARD / 2, 0.0, -0.2):  # near straight, straight, and past it onto the other side
        q = q0.copy()
        q[columns] = bend * bent_side
        guard = policy.knee_guard(q, qd)
        assert (np.sign(guard[rows]) == bent_side).all()  # a torque that bends the knee back
        assert not np.delete(guard, rows).any()
    q = q0.copy()
    q[columns] = 0.0
    straightening = qd.copy()
    straightening[[6 + c - 7 for c in columns]] = -bent_side
    assert (np.abs(policy.knee_guard(q, straightening)[rows]) > np.abs(policy.knee_guard(q, qd)[rows])).all()


@pytest.mark.parametrize("env_id", [f"bipeds/{b}-Balance-v0" for b in SPATIAL])
def test_every_spatial_body_stands_under_its_reference(env_id):
    env = gym.make(env_id, scenario="still")
    metrics, _ = run_episode(env, reference_policy(env), seed=0)
    env.close()
    assert metrics.is_success


@pytest.mark.parametrize("body", ["B3D7Link", "B3D8Link17DOF"])
def test_footed_bipeds_balance_pushes_from_any_direction(body):
    env = gym.make(f"bipeds/{body}-Balance-v0")
    policy = reference_policy(env)
    outcomes = [run_episode(env, policy, seed)[0].is_success for seed in range(4)]
    env.close()
    assert all(outcomes)


@pytest.mark.parametrize("body", ["B3D5Link", "B3D7Link", "B3D3Link10DOF"])
def test_bipeds_with_frontal_hips_land_forward_drops(body):
    env = gym.make(f"bipeds/{body}-Drop-v0", vy_range=(0.0, 0.0), reset_noise_scale=0.02)
    policy = reference_policy(env)
    outcomes = [run_episode(env, policy, seed)[0].is_success for seed in range(3)]
    env.close()
    assert all(outcomes)


@pytest.mark.parametrize("body", ["M3D2Link", "M3D3Link"])
@pytest.mark.parametrize("seed", [0, 1])
def test_point_footed_monopeds_land_a_sideways_drop(body, seed):
    """A short flight (0.1-0.3 s) lands the foot at rest on its 5.6.2 point across the body: still swinging
    sideways, its friction flung the body (both seeds fell or blew up)."""
    env = gym.make(f"bipeds/{body}-Drop-v0", vx_range=(0.0, 0.0), vy_range=(0.3, 0.3), reset_noise_scale=0.0)
    metrics, _ = run_episode(env, reference_policy(env), seed=seed)
    env.close()
    assert metrics.is_success


@pytest.mark.parametrize("body", ["B3D8Link", "B3D10Link"])
def test_pelvis_bipeds_land_a_vertical_drop(body):
    """The touchdown hands the joints from the flight servo to the LQR over LANDING_BLEND: the LQR's full
    torques at the impact bounced these bodies off their pads and they fell, every seed."""
    env = gym.make(f"bipeds/{body}-Drop-v0", vx_range=(0.0, 0.0), vy_range=(0.0, 0.0), vz_range=(0.0, 0.0),
                   drop_height=(0.3, 0.3), reset_noise_scale=0.02)
    policy = reference_policy(env)
    outcomes = [run_episode(env, policy, seed)[0].is_success for seed in range(3)]
    env.close()
    assert all(outcomes)


def test_the_legs_reach_the_ground_without_running_away_in_flight():
    """In flight the planar twin's plane keeps the heading the body left the ground with: turned with the
    torso, which yaws in reaction to the legs' swing, it moved the landing goals and the joints ran away
    before touchdown (seed 13 at 0.32 s)."""
    env = gym.make("bipeds/B3D7Link-Drop-v0")
    policy = reference_policy(env)
    try:
        obs, info = env.reset(seed=13)
        while not info["pad_contact"].any():
            obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
            assert not terminated, info["termination_reason"]
    finally:
        env.close()


def test_b3d_3link_is_balanced_by_its_planar_twin_alone():
    env = gym.make("bipeds/B3D3Link-Balance-v0")
    assert reference_policy(env).planes == "sagittal (the planar twin's controller)"
    twin = reference_policy(gym.make("bipeds/B3D5Link-Balance-v0"))
    assert twin.planes == "sagittal (the planar twin's controller) and frontal"
    assert reference_policy(gym.make("bipeds/B3D8Link-Balance-v0")).planes == "sagittal and frontal"


def test_the_planar_twin_lands_on_the_spatial_bodys_centre_of_mass_velocity():
    """Falling from rest with 0.1 rad of pose noise, the twin's own reading of its centre of mass's velocity
    strays 0.5 m/s from the body's within 0.1 s as the frontal hips swing the legs: the projection its landing
    servo is given moves its centre of mass as the body's."""
    from bipeds.baselines.sagittal_twin import twin_parameters
    from bipeds.urdf.kinematics import PlanarKinematics
    from bipeds.urdf.rotations import unturn

    env = gym.make("bipeds/B3D7Link-Drop-v0", vx_range=(0.0, 0.0), vy_range=(0.0, 0.0), vz_range=(0.0, 0.0))
    policy = reference_policy(env)
    base = env.unwrapped
    twin = PlanarKinematics(twin_parameters(base.params), policy.planar.layout.joints)
    n = len(policy.planar.layout.joints)
    given = []
    predict = policy.planar.predict
    policy.planar.predict = lambda planar, *args: given.append(np.array(planar)) or predict(planar, *args)
    obs, _ = env.reset(seed=10)
    worst = 0.0
    for step in range(24):  # 0.2 s of the flight
        heading = policy.flight_headings(np.asarray(obs, float)[None])[0]  # held since the start
        moving = (unturn(heading) @ base._reading.com_velocity_3d)[[0, 2]]
        obs, *_ = env.step(policy.predict(obs, episode_start=np.array([step == 0]))[0])
        _, seen = twin.center_of_mass(given[-1][0, :n], given[-1][0, n: 2 * n])
        worst = max(worst, float(np.abs(seen - moving).max()))
    env.close()
    assert not base._reading.pad_contact.any()  # still in flight
    assert worst < 1e-3


def test_b3d_3link_balances_the_symmetric_drop_of_table_6_22():
    env = gym.make("bipeds/B3D3Link-Drop-v0", scenario="thesis")
    metrics, _ = run_episode(env, reference_policy(env), seed=0)
    env.close()
    assert metrics.is_success


def test_b3d_3link_balances_the_twisted_drop_of_table_6_23():
    """The lower foot lands 0.13 m before the other; on point contacts, without the pads' torsional
    friction, the body turned about it and fell at 0.58 s."""
    env = gym.make("bipeds/B3D3Link-Drop-v0", scenario="twisted")
    metrics, _ = run_episode(env, reference_policy(env), seed=0)
    env.close()
    assert metrics.is_success


def test_b3d_3link_falls_from_a_twist_that_puts_its_centre_of_mass_outside_its_feet():
    env = gym.make("bipeds/B3D3Link-Drop-v0", scenario="twisted", twist=0.8)
    metrics, _ = run_episode(env, reference_policy(env), seed=0)
    env.close()
    assert metrics.fell


def test_passive_frontal_ankles_spring_back():
    env = gym.make("bipeds/B3D8Link17DOF-Drop-v0", drop_height=2.0, vx_range=0.0, vy_range=0.0, vz_range=0.0,
                   reset_noise_scale=0.0)
    base = env.unwrapped
    env.reset(seed=0)
    q, qd = base._reading.q.copy(), np.zeros_like(base._reading.qd)
    column = base.body.position_names.index("left_frontal_ankle")
    q[column] = 0.3
    base.body.set_state(q, qd)
    angles = []
    for _ in range(10):
        obs, *_ = env.step(np.zeros(env.action_space.shape))
        angles.append(obs[column])
    env.close()
    assert min(np.abs(angles)) < 0.1  # a 10 N m/rad spring on a 0.2 kg foot: back within a few steps


@pytest.mark.parametrize("env_id, column", [("bipeds/BF2D3Link-Balance-v0", 0), ("bipeds/B3D5Link-Balance-v0", 0),
                                            ("bipeds/B3D5Link-Balance-v0", 1)])
def test_the_follow_camera_keeps_the_body_in_frame(env_id, column):
    """Moved 1.5 m along its plane (a spatial body: along x or y), the body is drawn where it was: its pixels
    are those that change when it is lifted out of the camera's view."""
    env = gym.make(env_id, scenario="still", render_mode="rgb_array")
    base = env.unwrapped
    env.reset(seed=0)
    q, qd = base._reading.q.copy(), np.zeros_like(base._reading.qd)
    height = 2 if base.body.floating else 1  # the vertical coordinate of q
    columns = []
    for shift in (0.0, 1.5):
        moved = q.copy()
        moved[column] += shift
        base.body.set_state(moved, qd)
        base._reading = base.body.read(base.ground)  # the camera follows this reading
        drawn = env.render().astype(float)
        moved[height] += 100.0
        base.body.set_state(moved, qd)
        empty = env.render().astype(float)
        mask = np.abs(drawn - empty).sum(axis=2) > 30
        columns.append(np.flatnonzero(mask.any(axis=0)).mean())
    env.close()
    assert abs(columns[0] - columns[1]) < 0.05 * base.width


@pytest.mark.parametrize("env_id, kwargs, seed", [
    ("bipeds/B3D7Link-Walk-v0", {}, 0),
    ("bipeds/B3D5Link-Drop-v0", {"vy_range": (0.0, 0.0), "reset_noise_scale": 0.02}, 0),
    ("bipeds/M3D2Link-Drop-v0", {"vx_range": (0.0, 0.0), "vy_range": (0.3, 0.3), "reset_noise_scale": 0.0}, 0),
    ("bipeds/B3D10Link-Balance-v0", {}, 0),
])
def test_the_reference_moves_inside_the_joints_ranges_of_motion(env_id, kwargs, seed):
    """The joint limits (``bipeds.urdf.joint_ranges``) stop flailing limbs, not the reference: its successful
    episodes keep every joint a margin short of its stop."""
    from bipeds.urdf.joint_ranges import RANGE_OF_MOTION

    env = gym.make(env_id, **kwargs)
    base = env.unwrapped
    roles = {joint.name: joint.role for joint in base.body.model.joints}
    names = [name for name, revolute in zip(base.body.joint_names, base.body.revolute_mask) if revolute]
    half = np.array([RANGE_OF_MOTION[roles[name]] for name in names])
    policy = reference_policy(env)
    try:
        obs, info = env.reset(seed=seed)
        widest = np.zeros(len(names))
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
            done = terminated or truncated
            q = base._reading.q[7:][base.body.revolute_mask]
            widest = np.maximum(widest, np.abs(q))
        assert info["is_success"]
        assert (widest < half - 0.1).all(), dict(zip(names, widest.round(2)))
    finally:
        env.close()


def test_a_start_pose_past_a_stop_starts_at_the_stop():
    """Review: a 45 degree incline with reset noise 0.2 (seed 1) started b3d-7link's left ankle at 0.965 rad, past
    its 0.9 stop, and it stayed there."""
    from bipeds.urdf.joint_ranges import RANGE_OF_MOTION

    env = gym.make("bipeds/B3D7Link-Incline-v0", slope_deg=45, reset_noise_scale=0.2)
    try:
        env.reset(seed=1)
        base = env.unwrapped
        ankles = [base.body.joint_names.index(n) for n in ("left_ankle", "right_ankle")]
        assert np.abs(base._reading.q[7:][ankles]).max() <= RANGE_OF_MOTION["ankle"] + 1e-9
    finally:
        env.close()


def test_a_kinematic_extension_stops_past_its_stroke():
    """The env kept PyBullet's slide unlimited (+-1000 m) under the URDF's stop: an extension pushed off its
    servo ran out 33 m; a failing drop's extension reached 59 m before the episode blew up."""
    import pybullet as p

    from bipeds.urdf.joint_ranges import EXTENSION_LIMIT

    env = gym.make("bipeds/M3D2Link-Drop-v0")
    try:
        env.reset(seed=0)
        base = env.unwrapped
        client, body = base._client, base.body
        joint = body.joint_index["leg_extension"]
        client.setGravity(0.0, 0.0, 0.0)  # the dropped body stays in the air
        client.setJointMotorControl2(body.id, joint, p.VELOCITY_CONTROL, force=0.0)
        for _ in range(120):
            client.setJointMotorControl2(body.id, joint, p.TORQUE_CONTROL, force=5.0)
            client.stepSimulation()
        assert client.getJointState(body.id, joint)[0] == pytest.approx(EXTENSION_LIMIT, abs=0.01)
    finally:
        env.close()
