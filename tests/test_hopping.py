"""The monopeds' hopping tasks and their Raibert reference (bipeds.envs.hopping, bipeds.baselines.hopping)."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import bipeds.envs
from bipeds.baselines import HoppingReference, reference_policy
from bipeds.envs.hopping import IN_PLACE_RADIUS
from bipeds.urdf.model import FREE_BASE_POSITIONS
from bipeds.urdf.rotations import wrapped

MONOPEDS = ["m2d-2link", "m2d-3link", "m2d-4link"]


def hop(body, task="walk", seed=0, seconds=None, **kwargs):
    """The reference's episode: (last info, infos)."""
    env = bipeds.envs.make(body, task, **({"max_episode_steps": int(seconds * 120)} if seconds else {}), **kwargs)
    policy = reference_policy(env)
    obs, info = env.reset(seed=seed)
    infos = [info]
    while True:
        action, _ = policy.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        infos.append(info)
        if terminated or truncated:
            env.close()
            return info, infos


@pytest.mark.parametrize("body", MONOPEDS)
def test_each_monoped_hops_10_m_at_half_a_metre_per_second_from_standing(body):
    info, infos = hop(body, target_speed=0.5, seconds=24.0)
    assert "termination_reason" not in info
    assert info["distance"] >= 10.0 and info["is_success"]
    assert info["hop_count"] >= 20 and 0.0 < info["stance_fraction"] < 1.0
    assert abs(info["speed"] - 0.5) <= 0.1


def test_the_2link_monoped_hops_in_place_for_20_s():
    info, infos = hop("m2d-2link", target_speed=0.0, seconds=20.0)
    assert "termination_reason" not in info and info["time"] == pytest.approx(20.0)
    x0 = infos[0]["com"][0]
    assert max(abs(i["com"][0] - x0) for i in infos) <= IN_PLACE_RADIUS
    assert info["is_success"] and info["hop_count"] >= 30
    assert not infos[int(4.5 * 120)]["is_success"] and infos[int(5.5 * 120)]["is_success"]  # IN_PLACE_TIME, 5 s
    apexes = [i["com"][1] for i in infos[len(infos) // 2:]]
    assert max(apexes) - min(apexes) > 0.05  # it hops, it does not stand


def test_the_spatial_2link_monoped_hops_in_place_for_20_s():
    """Raibert's placement and attitude in both planes (bipeds.baselines.spatial_hopping)."""
    info, infos = hop("m3d-2link", target_speed=0.0, seconds=20.0)
    assert "termination_reason" not in info and info["time"] == pytest.approx(20.0)
    start = np.asarray(infos[0]["com"][:2])
    assert max(np.linalg.norm(np.asarray(i["com"][:2]) - start) for i in infos) <= IN_PLACE_RADIUS
    assert info["is_success"] and info["hop_count"] >= 30 and info["stray"] <= IN_PLACE_RADIUS


@pytest.mark.parametrize("body, aside", [("m3d-2link", 0.05), ("m3d-3link", 0.1)])
@pytest.mark.parametrize("heading_deg", [0.0, 90.0])
def test_the_spatial_monopeds_hop_10_m_along_their_heading(body, aside, heading_deg):
    """m3d-3link's hops turn its body about the vertical (nothing turns it back); its command resolved into the
    body's own planes, it hops along the line with its foot placed obliquely (bipeds.baselines.sagittal_twin)."""
    info, infos = hop(body, target_speed=0.5, seconds=24.0, heading_deg=heading_deg)
    assert "termination_reason" not in info and info["is_success"]
    assert info["distance"] >= 10.0 and abs(info["speed"] - 0.5) <= 0.1
    heading = np.radians(heading_deg)
    travel = np.asarray(info["com"][:2]) - np.asarray(infos[0]["com"][:2])
    assert travel @ [np.cos(heading), np.sin(heading)] >= 10.0
    assert abs(travel @ [-np.sin(heading), np.cos(heading)]) <= aside * 10.0  # it keeps to its line
    if body == "m3d-3link":
        assert max(abs(wrapped(i["yaw"] - infos[0]["yaw"])) for i in infos) > 1.5


@pytest.mark.parametrize("heading_deg", [0.0, 90.0])
def test_the_spatial_2link_monoped_holds_its_heading_at_1_m_per_s(heading_deg):
    """The stance's sideways force turns the body back to the task's heading (bipeds.baselines.spatial_hopping's
    yaw term); without it the body turns 0.7-0.9 rad and falls within 9.5-10.6 s on 5 of 6 seeds."""
    info, infos = hop("m3d-2link", target_speed=1.0, heading_deg=heading_deg)
    assert "termination_reason" not in info and info["is_success"] and info["time"] == pytest.approx(12.0)
    assert info["distance"] >= 10.0
    assert max(abs(wrapped(i["yaw"] - np.radians(heading_deg))) for i in infos) < 0.2


def test_the_spatial_3link_monoped_hops_in_place_for_20_s():
    info, infos = hop("m3d-3link", target_speed=0.0, seconds=20.0)
    assert "termination_reason" not in info and info["is_success"] and info["stray"] <= IN_PLACE_RADIUS
    assert info["hop_count"] >= 30


def test_the_frontal_swing_servo_drives_the_inertia_the_leg_has_now():
    """Swung fore, the frontal hip's axis tilts towards the vertical, about which the light body turns: the hip
    drives less inertia with the body free, and the flight servo's gains follow it (on the inertia at standing
    the servo rang at the control rate with the leg swung forward, turning the body at +-8 rad/s by turns)."""
    env = bipeds.envs.make("m3d-3link", "walk")
    frontal = reference_policy(env).hopping
    q = frontal.body.standing()
    swung = q.copy()
    swung[FREE_BASE_POSITIONS + frontal.body.joint_names.index("hip")] = 0.6
    assert frontal.swing_gains(swung)[0] < 0.8 * frontal.swing_gains(q)[0]
    env.close()


@pytest.mark.parametrize("slope_deg", [5.0, -5.0])
def test_the_spatial_2link_monoped_hops_up_and_down_a_slope(slope_deg):
    info, _ = hop("m3d-2link", "incline", slope_deg=slope_deg)
    assert "termination_reason" not in info and info["is_success"]


def test_a_reset_spatial_hop_forgets_its_sideways_drift():
    """``reset()`` without ``episode_start`` (as the kickstart's demonstrations call it) starts every part of the
    controller afresh, the frontal drift included."""
    env = bipeds.envs.make("m3d-2link", "walk", target_speed=0.5)
    policy = reference_policy(env)

    def actions(seed):
        obs, _ = env.reset(seed=seed)
        out = []
        for _ in range(240):
            action, _ = policy.predict(obs)
            out.append(action)
            obs, *_ = env.step(action)
        return np.array(out)

    fresh = actions(1)
    policy.reset()
    actions(0)
    policy.reset()
    np.testing.assert_array_equal(actions(1), fresh)
    env.close()


def test_a_stop_lands_and_balances():
    info, infos = hop("m2d-2link", target_speed=0.5, stop_time=6.0)
    assert "termination_reason" not in info and info["is_success"] and info["balanced"]
    assert infos[int(5.0 * 120)]["hop_count"] >= 8  # it hopped before it stopped


@pytest.mark.parametrize("seed", [0, 5])
def test_a_spatial_stop_lands_on_the_heading_the_body_held(seed):
    """The stop's landing sees the body in the plane of the heading it held through the flight, as a drop
    does; on the task's heading these seeds fell (the report's cell: 9 of 20 seeds, now 15)."""
    info, infos = hop("m3d-2link", seed=seed, target_speed=0.5, stop_time=6.0)
    assert "termination_reason" not in info and info["is_success"] and info["balanced"]
    assert infos[int(5.0 * 120)]["hop_count"] >= 8


@pytest.mark.parametrize("direction", ["up", "down"])
def test_the_2link_monoped_hops_a_flight_of_stairs(direction):
    info, _ = hop("m2d-2link", "stairs", direction=direction, steps=5)
    assert "termination_reason" not in info and info["is_success"]


@pytest.mark.parametrize("seed", [5, 14])
def test_the_2link_monoped_lands_clear_of_the_stair_edges_going_up(seed):
    """On these seeds the telescoping leg landed on a nosing going up and fell (4 of 20 seeds in the report)."""
    info, _ = hop("m2d-2link", "stairs", seed=seed, direction="up")
    assert "termination_reason" not in info and info["is_success"]


@pytest.mark.parametrize("body", ["m3d-2link", "m3d-3link"])
@pytest.mark.parametrize("direction", ["up", "down"])
def test_the_spatial_monopeds_hop_a_flight_of_stairs(body, direction):
    info, _ = hop(body, "stairs", direction=direction, steps=5)
    assert "termination_reason" not in info and info["is_success"]
    assert info["distance"] >= 0.6 + 5 * 0.5  # past the last tread (the flight starts 0.6 m ahead)


@pytest.mark.parametrize("slope_deg", [5.0, -5.0])
def test_the_monopeds_hop_up_and_down_a_slope(slope_deg):
    info, _ = hop("m2d-2link", "incline", slope_deg=slope_deg)
    assert "termination_reason" not in info and info["is_success"]


def test_hop_metrics_are_in_info():
    info, _ = hop("m2d-2link", target_speed=0.5)
    assert 1.5 < info["hop_frequency"] < 4.0
    assert info["stance_fraction"] + info["flight_fraction"] == pytest.approx(1.0)
    assert info["apex_height"] > 1.5  # the centre of mass above the ground at the top of a flight
    assert 0.0 < info["touchdown_angle"] < 0.5 and info["hop_speed"] == pytest.approx(0.5, abs=0.15)


def test_the_reference_dispatch_hops_on_walk_type_tasks_only():
    env = bipeds.envs.make("m2d-3link", "walk")
    assert isinstance(reference_policy(env), HoppingReference)
    env.close()
    env = bipeds.envs.make("m2d-3link", "slope_drop")
    assert not isinstance(reference_policy(env), HoppingReference)
    env.close()


def test_the_old_incline_id_still_drops_onto_the_slope_with_a_warning():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env = gym.make("bipeds/M2D2Link-Incline-v0")
    assert any("SlopeDrop-v0" in str(w.message) for w in caught)
    assert env.unwrapped.task.name == "slope_drop" and env.unwrapped.terrain.slope_deg == 5.0
    env.close()
    env = gym.make("bipeds/M2D2Link-Incline-v1")
    assert env.unwrapped.task.walks and env.unwrapped.terrain.slope_deg == 5.0
    env.close()


def test_hop_keywords_are_checked():
    with pytest.raises(ValueError, match=r"stop_time.*12"):
        bipeds.envs.make("m2d-2link", "walk", stop_time=30.0)
    with pytest.raises(ValueError, match="target_speed"):
        bipeds.envs.make("m2d-2link", "walk", target_speed=-0.5)
    with pytest.raises(ValueError, match="target_speed"):
        bipeds.envs.make("b2d-5link", "walk", target_speed=0.0)  # a biped walks: 0 is not its speed
    with pytest.raises(ValueError, match="heading_deg is a spatial body's keyword"):
        bipeds.envs.make("m2d-2link", "walk", heading_deg=90.0)
    with pytest.raises(ValueError, match=r"heading_deg.*-180.*180.*270"):
        bipeds.envs.make("m3d-2link", "walk", heading_deg=270.0)


def test_the_harness_evaluates_and_films_a_hop(tmp_path):
    from bipeds.train.evaluate import evaluate
    from bipeds.train.plots import episode_media

    result = evaluate("bipeds/M2D2Link-Walk-v0", reference_policy, (0,), progress=False)
    assert result["success_rate"] == 1.0
    metrics, files = episode_media("bipeds/M2D2Link-Walk-v0", reference_policy, 0, tmp_path, "hop", "a hop",
                                   {"scenario": "still"}, 12)
    assert metrics.is_success and metrics.gait["hop_count"] >= 20 and all(f.exists() for f in files)
    assert (tmp_path / "hop-hop.png").exists()  # height, speed and ground force over time


def test_the_hopping_gains_follow_the_body():
    light = reference_policy(bipeds.envs.make("m2d-3link", "walk"))
    heavy = reference_policy(bipeds.envs.make("m2d-3link", "walk", link_masses={"torso": 4.0},
                                              link_lengths={"thigh": 0.6, "shank": 0.6}))
    assert heavy.stiffness / light.stiffness == pytest.approx((5.0 / 3.0) / 1.2)  # m g / (SAG L)
    assert heavy.touchdown_length == pytest.approx(1.2 * light.touchdown_length)
    assert heavy.speed_gain == pytest.approx(light.speed_gain * 1.2 ** 0.5)


def test_each_environment_of_a_batch_lands_on_its_own_state():
    """Two environments stopping in one batch: each row's landing is the one it makes alone (one landing
    reference per environment, not one shared by the rows)."""
    envs = [bipeds.envs.make("m2d-2link", "walk", stop_time=2.0) for _ in range(2)]
    alone = bipeds.envs.make("m2d-2link", "walk", stop_time=2.0)
    batch_policy, alone_policy = reference_policy(envs[0]), reference_policy(alone)
    observations = [env.reset(seed=seed)[0] for env, seed in zip(envs, (0, 1))]
    obs = alone.reset(seed=1)[0]
    for _ in range(int(4.0 * 120)):
        actions, _ = batch_policy.predict(np.stack(observations))
        action, _ = alone_policy.predict(obs)
        assert actions[1] == pytest.approx(action)
        observations = [env.step(a)[0] for env, a in zip(envs, actions)]
        obs = alone.step(action)[0]
    assert batch_policy._hops[1].phase == "landing"
    for env in (*envs, alone):
        env.close()


@pytest.mark.parametrize("body", ["m2d-3link", "m2d-4link"])
def test_a_jointed_leg_hops_from_a_straight_knee(body):
    """The ``still`` start stands on an exactly straight knee, the leg length's dead point: the crouch must
    bend it, where a spring along the leg alone cannot (m2d-3link stood there for 5.7 s, then fell)."""
    info, infos = hop(body, scenario="still")
    assert "termination_reason" not in info and info["is_success"]
    assert infos[120]["hop_count"] >= 1  # the first hop comes within a second


def test_the_attitude_torque_does_not_push_along_the_leg():
    """In stance the knee takes its share of the hip's turn of the virtual leg: the joint torques amount to
    the spring's force along the leg (none here) and a pure turn about the hip."""
    from bipeds.baselines.hopping import HopState

    policy = reference_policy(bipeds.envs.make("m2d-3link", "walk"))
    q = np.zeros(policy.n)
    q[policy._columns["root_z"]], q[policy._columns["hip"]], q[policy._columns["knee"]] = 0.9, 0.4, -0.8
    leg = policy._virtual_leg(policy.kin.frames(q, np.zeros(policy.n)), q, np.zeros(policy.n))
    hop_state = HopState(phase="thrust", rest_length=leg[0])  # the spring at rest: no force along the leg
    torques = np.array([20.0, 0.0])  # the attitude PD's hip torque
    policy._stance_leg(q, hop_state, leg, torques)
    jacobian = np.array(policy._polar_jacobian(q, ("hip", "knee"))).T  # rows (angle, length), columns joints
    turn, along = np.linalg.solve(jacobian.T, torques)
    assert turn * jacobian[0, 0] == pytest.approx(20.0)
    assert abs(along) < 1e-9 * abs(turn)
