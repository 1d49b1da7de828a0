"""The spatial bipeds' walks: the task along a heading, and the reference's frontal stepping (5.10-5.11)."""

import math
from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest

import bipeds.envs  # noqa: F401  (registers the ids)
from bipeds.baselines import reference_policy
from bipeds.envs.walking import DRIFT_TOLERANCE, STARTUP_TIME, Walk
from bipeds.urdf.bodies import body_parameters


def walk(env_id, seed=0, **kwargs):
    env = gym.make(env_id, **kwargs)
    policy = reference_policy(env)
    obs, info = env.reset(seed=seed)
    policy.reset()
    start, terminated, truncated, k = info["com"].copy(), False, False, 0
    while not (terminated or truncated):
        action, _ = policy.predict(obs, episode_start=np.array([k == 0]))
        obs, _, terminated, truncated, info = env.step(action)
        k += 1
    env.close()
    return info, info["com"] - start, terminated


def test_b3d_7link_walks_5_m_straight_within_the_drift_bound():
    info, moved, fell = walk("bipeds/B3D7Link-Walk-v0", target_speed=0.7, distance=5.0)
    assert not fell
    assert info["is_success"]  # 5 m at 0.7 m/s (within the speed tolerance), no farther aside than 0.5 m
    assert moved[0] > 5.0


def test_a_spatial_walk_goes_the_way_heading_deg_says():
    info, moved, fell = walk("bipeds/B3D7Link-Walk-v0", heading_deg=90.0, distance=2.0)
    assert not fell and info["is_success"]
    assert moved[1] > 2.0 and abs(moved[0]) < 0.1 * moved[1]
    assert abs(info["heading_error"]) < 0.2


@pytest.mark.parametrize("slope", [5.0, -5.0])
def test_b3d_7link_walks_up_and_down_a_5_degree_slope(slope):
    info, moved, fell = walk("bipeds/B3D7Link-Incline-v0", slope_deg=slope)
    assert not fell and info["is_success"]


def test_b3d_7link_walks_up_a_flight_of_stairs():
    info, moved, fell = walk("bipeds/B3D7Link-Stairs-v0", direction="up")
    assert not fell and info["is_success"]
    assert moved[2] == pytest.approx(5 * 0.05, abs=0.1)  # up the whole flight


def test_a_spatial_walk_on_a_slope_starts_on_flat_feet():
    env = gym.make("bipeds/B3D7Link-Incline-v0", slope_deg=5.0, scenario="still")
    _, info = env.reset(seed=0)
    env.close()
    clearance = info["pad_positions"][:, 2] - np.tan(np.radians(5.0)) * info["pad_positions"][:, 0]
    assert np.ptp(clearance) < 0.002  # heels and toes sunk alike (level feet: 0.026 m apart)


def test_heading_deg_is_a_spatial_keyword_with_a_range():
    with pytest.raises(ValueError, match="heading_deg is a spatial body's keyword"):
        gym.make("bipeds/B2D5Link-Walk-v0", heading_deg=10.0)
    with pytest.raises(ValueError, match="heading_deg"):
        gym.make("bipeds/B3D7Link-Walk-v0", heading_deg=200.0)
    with pytest.raises(ValueError, match="heading_deg must be 0 on a slope"):
        gym.make("bipeds/B3D7Link-Incline-v0", heading_deg=30.0)


@pytest.mark.parametrize("heading_deg", [0.0, 90.0])
@pytest.mark.parametrize("drift_rate, succeeds", [(0.0, True), (0.06, False)])
def test_a_spatial_walk_that_drifts_aside_does_not_succeed(drift_rate, succeeds, heading_deg):
    """At the commanded speed over the distance, a walk whose centre of mass has drifted to its left by more
    than DRIFT_TOLERANCE of the distance when it arrives has not walked straight."""
    task = Walk(target_speed=0.5, distance=3.0, heading_deg=heading_deg)
    params = body_parameters("b3d-7link")
    task.bind(params)
    n = len(params.pads)
    forward = np.array([math.cos(task.heading), math.sin(task.heading), 0.0])
    left = np.array([-forward[1], forward[0], 0.0])

    def reading(position):
        return SimpleNamespace(com_3d=position + (0.0, 0.0, 1.0), com_velocity_3d=0.5 * forward + drift_rate * left,
                               pad_contact=np.ones(n, bool), pad_positions_3d=np.zeros((n, 3)), body_rotation=np.eye(3))

    position = np.zeros(3)
    task.start(reading(position))
    for k in range(1, 1201):
        time = k * 0.01
        if time > STARTUP_TIME and task._arrival is None:
            position = position + (0.5 * forward + drift_rate * left) * 0.01
        task.measure(reading(position), None, time)
    speed, commanded, drift = task._arrival
    assert drift == pytest.approx(task.drift(reading(position))) and drift > -1e-9  # to the left is positive
    assert task.succeeded(0.0) == succeeds == (drift <= DRIFT_TOLERANCE * 3.0)


def test_the_walk_reference_steps_each_environment_of_a_batch_on_its_own():
    """Two environments in one batch walk as each does alone: the state machine and the frontal stepping keep
    one state per row."""
    envs = [gym.make("bipeds/B3D7Link-Walk-v0") for _ in range(2)]
    policy = reference_policy(envs[0])
    assert policy.stepping is not None
    observations = np.array([env.reset(seed=seed)[0] for seed, env in zip((3, 4), envs)])
    policy.reset()
    batch = []
    for k in range(240):
        actions, _ = policy.predict(observations, episode_start=np.array([k == 0] * 2))
        observations = np.array([env.step(a)[0] for env, a in zip(envs, actions)])
        batch.append(observations.copy())
    for column, seed in enumerate((3, 4)):
        env = envs[column]
        obs, _ = env.reset(seed=seed)
        policy.reset()
        for k in range(240):
            obs = env.step(policy.predict(obs, episode_start=np.array([k == 0]))[0])[0]
            assert np.array_equal(obs, batch[k][column])
    for env in envs:
        env.close()
