"""The reference policies as a user of SB3 calls them: batches of observations, and a clear error where no
design fits the body."""

import numpy as np
import pytest
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import DummyVecEnv

import bipeds
from bipeds.baselines import reference_policy

# one id per reference design: monoped landing + LQR, virtual leg, one foot, walking state machine
DESIGNS = [("m2d-2link", "drop", {}), ("b2d-5link", "balance", {}), ("bf2d-3link", "balance", {}),
           ("b2d-7link", "walk", {})]


@pytest.mark.parametrize("body, task, kwargs", DESIGNS)
def test_every_row_of_a_batch_gets_its_own_controller(body, task, kwargs):
    """A 3-env DummyVecEnv under one policy gives each env the actions a policy of its own gives it alone."""
    seeds, steps = (0, 1, 2), 150
    vec = DummyVecEnv([lambda: bipeds.make(body, task, **kwargs) for _ in seeds])
    singles = [bipeds.make(body, task, **kwargs) for _ in seeds]
    try:
        shared = reference_policy(vec.envs[0])
        alone = [reference_policy(env) for env in singles]
        for env, seed in zip(vec.envs, seeds):
            env.reset(seed=seed)
        observations = np.stack([env.unwrapped._observation() for env in vec.envs])
        single_obs = [env.reset(seed=seed)[0] for env, seed in zip(singles, seeds)]
        start = np.ones(3, dtype=bool)
        for _ in range(steps):
            batch, _ = shared.predict(observations, episode_start=start)
            start[:] = False
            for k, (env, policy) in enumerate(zip(singles, alone)):
                action, _ = policy.predict(single_obs[k])
                np.testing.assert_array_equal(batch[k], action)
                single_obs[k], *_ = env.step(action)
            observations = np.stack([env.step(a)[0] for env, a in zip(vec.envs, batch)])
    finally:
        vec.close()
        for env in singles:
            env.close()


@pytest.mark.parametrize("body, task, kwargs", DESIGNS)
def test_evaluate_policy_runs_on_a_vector_env_of_three(body, task, kwargs):
    vec = DummyVecEnv([lambda: bipeds.make(body, task, **kwargs) for _ in range(3)])
    try:
        vec.seed(0)
        rewards, lengths = evaluate_policy(reference_policy(vec.envs[0]), vec, n_eval_episodes=3,
                                           return_episode_rewards=True)
        assert len(rewards) == 3 and all(length > 0 for length in lengths)
    finally:
        vec.close()


def test_a_body_no_design_can_balance_says_which_design_and_why():
    env = bipeds.make("bf2d-3link", "balance", link_lengths={"torso": 0.06, "left_leg": 0.06, "right_leg": 0.06})
    try:
        with pytest.raises(ValueError, match=r"reference_policy: the one-foot LQR .* no lean of left_leg within "
                                             r"\+-0.6 rad puts the centre of mass over the foot"):
            reference_policy(env)
    finally:
        env.close()
