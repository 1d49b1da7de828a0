"""The spatial bipeds' walks: the task along a heading, and the reference's frontal stepping (5.10-5.11)."""

import math
from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest

import bipeds.envs  # noqa: F401  (registers the ids)
from bipeds.baselines import reference_policy
from bipeds.baselines.spatial_walking import sway_offset
from bipeds.envs.walking import DRIFT_TOLERANCE, STARTUP_TIME, Walk
from bipeds.train.evaluate import run_episode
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


@pytest.mark.parametrize("drift_rate, succeeds", [(0.0, True), (0.06, False)])
def test_a_spatial_walk_that_drifts_aside_does_not_succeed(drift_rate, succeeds):
    """At the commanded speed over the distance, a walk whose centre of mass has drifted more than
    DRIFT_TOLERANCE of it to one side has not walked straight."""
    task = Walk(target_speed=0.5, distance=3.0)
    params = body_parameters("b3d-7link")
    task.bind(params)
    n = len(params.pads)

    def reading(x, y):
        return SimpleNamespace(com_3d=np.array([x, y, 1.0]), com_velocity_3d=np.array([0.5, drift_rate, 0.0]),
                               pad_contact=np.ones(n, bool), pad_positions_3d=np.zeros((n, 3)),
                               body_rotation=np.eye(3))

    task.start(reading(0.0, 0.0))
    x = y = 0.0
    for k in range(1, 1201):
        time = k * 0.01
        if time > STARTUP_TIME:
            x, y = x + 0.5 * 0.01, y + drift_rate * 0.01
        task.measure(reading(x, y), None, time)
    assert x > 3.0
    assert task.succeeded(0.0) == succeeds
    assert (abs(task.drift(reading(x, y))) > DRIFT_TOLERANCE * 3.0) != succeeds


def test_the_sway_offset_makes_a_periodic_sway():
    """A foothold ``offset`` beyond the lateral capture point: the capture point's offset from the stance foot
    grows by exp(T / tau) over a step, so that the next foothold lands the feet ``width`` apart."""
    width, tau, step = 0.2, 0.35, 0.5
    offset = sway_offset(width, tau, step)
    assert offset * math.exp(step / tau) + offset == pytest.approx(width)


def test_the_walk_reference_names_both_planes():
    env = gym.make("bipeds/B3D7Link-Walk-v0")
    policy = reference_policy(env)
    assert "frontal" in policy.planes and "sagittal" in policy.planes
    metrics, _ = run_episode(env, policy, seed=1)
    env.close()
    assert metrics.is_success
