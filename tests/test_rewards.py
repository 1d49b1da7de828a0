"""Rewards aligned with success (bipeds.envs.rewards): the success term pays only while the episode
succeeds, so the known exploits (hopping in place on a balance, standing still on a walk, sliding on the
pads) earn at most half the maximum, and clearly less than the reference policy's successful episodes."""

import gymnasium as gym
import numpy as np
import pytest

import bipeds.envs  # noqa: F401  (registers the ids)
from bipeds.baselines import DoubleSupportReference, HoppingReference, MonopedReference, reference_policy
from bipeds.envs.rewards import SUCCESS_WEIGHT

MARGIN = 0.25  # of the maximum return: how much more the reference's successful episode earns than an exploit


def hop_in_place(env):
    """Raibert hopping with a command of 0: hops on the spot, never still."""
    b = env.unwrapped
    return HoppingReference(b.params, b.observation_names, b.torque_joint_names, b.body.torque_limits, b.dt,
                            lambda time: 0.0)


def stand_on_one_leg(env):
    """The monoped's balance LQR: stands upright, never travels."""
    return MonopedReference.for_env(env)


def stand_on_two_legs(env):
    """The biped's double-support LQR: stands upright, never travels."""
    b = env.unwrapped
    return DoubleSupportReference(b.params, b.observation_names, b.torque_joint_names, b.body.torque_limits, b.dt)


def episode(env_id, make_policy, seed=0, **kwargs):
    """Return, steps, whether any step succeeded, and the maximum return (one per step of the time limit)."""
    env = gym.make(env_id, **kwargs)
    try:
        policy = make_policy(env)
        observation, _ = env.reset(seed=seed)
        total, steps, succeeded = 0.0, 0, False
        while True:
            observation, reward, terminated, truncated, info = env.step(policy.predict(observation)[0])
            total, steps = total + reward, steps + 1
            assert reward <= 1.0 + 1e-9
            assert info["reward_success"] == pytest.approx(SUCCESS_WEIGHT * info["is_success"])
            if not info["is_success"]:  # the shaping terms share the rest
                assert reward <= 1.0 - SUCCESS_WEIGHT + 1e-9
            succeeded |= info["is_success"]
            if terminated or truncated:
                return total, steps, succeeded, env.spec.max_episode_steps
    finally:
        env.close()


EXPLOITS = {  # id, the exploit's policy and keywords, the reference's keywords
    "hopping in place on a balance": ("bipeds/M2D2Link-Balance-v0", hop_in_place, {}, {}),
    "sliding on the pads": ("bipeds/M2D2Link-Drop-v0", reference_policy, {"mu": 0.01, "vx_range": (0.4, 0.4)}, {}),
    "standing still on a hop": ("bipeds/M2D2Link-Walk-v0", stand_on_one_leg, {}, {}),
    "standing still on a hop in place": ("bipeds/M2D2Link-Walk-v0", stand_on_one_leg, {"target_speed": 0.0},
                                         {"target_speed": 0.0}),
    "standing still on a walk": ("bipeds/B2D5Link-Walk-v0", stand_on_two_legs, {}, {}),
}


@pytest.mark.parametrize("exploit", EXPLOITS)
def test_the_reference_out_earns_the_exploit(exploit):
    env_id, make_exploit, exploit_kwargs, reference_kwargs = EXPLOITS[exploit]
    exploited, steps, exploit_succeeded, maximum = episode(env_id, make_exploit, **exploit_kwargs)
    assert steps == maximum, "the exploit stays up to the time limit"
    assert not exploit_succeeded
    assert exploited <= (1.0 - SUCCESS_WEIGHT) * maximum
    earned, _, reference_succeeded, _ = episode(env_id, reference_policy, **reference_kwargs)
    assert reference_succeeded
    assert earned >= exploited + MARGIN * maximum, f"reference {earned:.0f} against {exploit} {exploited:.0f}"


def test_the_success_weight_is_a_reward_weight():
    """``reward_weights={"success": 0}`` leaves the shaping alone, rescaled to sum to 1."""
    env = gym.make("bipeds/M2D2Link-Balance-v0", reward_weights={"success": 0.0})
    try:
        weights = env.unwrapped.reward_weights
        assert weights["success"] == 0.0 and sum(weights.values()) == pytest.approx(1.0)
        assert weights["upright"] == pytest.approx(0.35)
    finally:
        env.close()


def test_random_actions_never_earn_more_than_the_shaping_share():
    env = gym.make("bipeds/M2D3Link-Balance-v0")
    try:
        env.action_space.seed(0)
        for seed in range(3):
            env.reset(seed=seed)
            total = 0.0
            while True:
                _, reward, terminated, truncated, info = env.step(env.action_space.sample())
                assert not info["is_success"]
                total += reward
                if terminated or truncated:
                    break
            assert total <= (1.0 - SUCCESS_WEIGHT) * env.spec.max_episode_steps
            assert np.isfinite(total)
    finally:
        env.close()
