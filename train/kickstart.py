"""Reference-kickstarted PPO (``bipeds train ID --init reference``).

The reference policy shows PPO the task before PPO explores it, as in
kickstarting (Schmitt et al. 2018) and DAPG (Rajeswaran et al. 2018):

1. **Demonstrations**: ``DEMO_STEPS`` control steps of the reference policy
   on the id's default scenario, from seeds ``DEMO_SEED`` on (neither the
   training's nor its evaluations').
2. **Normalisation**: the observation normaliser starts from the
   demonstrations' mean and variance, the reward normaliser from the spread
   of their discounted returns.
3. **Behaviour cloning**: the policy's mean action regresses on the
   reference's (``BC_EPOCHS`` passes), and the value function on the
   demonstrations' discounted returns, so that the first PPO updates start
   from a critic that knows what the reference's states are worth.
4. **Fine-tuning**: after every PPO update, ``IMITATION_STEPS`` minibatch
   steps of the cloning loss, weighted by ``imitation_weight``: 1 at the
   start, falling linearly to 0 at ``IMITATION_DECAY`` of the training steps.
"""

from __future__ import annotations

import numpy as np

DEMO_STEPS = 40_000
DEMO_SEED = 50_000
DEMO_NOISE = 0.02  # std of the noise on the executed action (a fraction of the full scale)
BC_EPOCHS = 30
BC_BATCH = 256
IMITATION_STEPS = 20
IMITATION_DECAY = 0.5  # of the training steps over which the imitation weight falls to 0


def demonstrations(env_id: str, steps: int = DEMO_STEPS, seed: int = DEMO_SEED,
                   noise: float = DEMO_NOISE) -> dict[str, np.ndarray]:
    """The reference's ``observations``, ``actions`` (clipped to the action space), ``rewards`` and episode
    ``ends`` (terminated or truncated) over ``steps`` control steps, and its ``success`` per episode.  The
    torques executed carry Gaussian ``noise`` (DART, Laskey et al. 2017): the states visited then include
    the reference's recoveries, which a clone needs where its own errors take it.  A kinematic
    extension's position command takes none: 0.01 of its travel, moving the pad every step, topples
    m2d-2link."""
    from bipeds.baselines import reference_policy
    from bipeds.envs.registry import make_id

    env = make_id(env_id)
    try:
        policy = reference_policy(env)
        low, high = env.action_space.low, env.action_space.high
        observations, actions, rewards, ends, success = [], [], [], [], []
        episode = seed
        rng = np.random.default_rng(seed)
        torques = len(env.unwrapped.torque_joint_names)  # the extensions' position servos take no noise
        observation, _ = env.reset(seed=episode)
        while len(observations) < steps:
            action = np.clip(policy.predict(observation, deterministic=True)[0], low, high)
            observations.append(observation)
            actions.append(action)
            executed = action.copy()
            executed[:torques] += rng.normal(0.0, noise, torques)
            executed = np.clip(executed, low, high)
            observation, reward, terminated, truncated, info = env.step(executed)
            rewards.append(reward)
            ends.append(terminated or truncated)
            if terminated or truncated:
                success.append(bool(info["is_success"]))
                episode += 1
                if hasattr(policy, "reset"):
                    policy.reset()
                observation, _ = env.reset(seed=episode)
        ends[-1] = True
    finally:
        env.close()
    return {"observations": np.array(observations, np.float32), "actions": np.array(actions, np.float32),
            "rewards": np.array(rewards), "ends": np.array(ends), "success": np.array(success)}


def discounted_returns(rewards: np.ndarray, ends: np.ndarray, gamma: float) -> np.ndarray:
    """The return-to-go of every step, within its episode."""
    out = np.empty_like(rewards, dtype=float)
    running = 0.0
    for k in range(len(rewards) - 1, -1, -1):
        running = rewards[k] + (0.0 if ends[k] else gamma * running)
        out[k] = running
    return out


def imitation_weight(progress: float) -> float:
    """The cloning loss's weight after ``progress`` (0 .. 1) of the training steps."""
    return max(0.0, 1.0 - progress / IMITATION_DECAY)


def start_normaliser(vec_normalize, demos: dict, gamma: float) -> None:
    """Seed a VecNormalize's observation and return statistics with the demonstrations'."""
    observations = demos["observations"].astype(np.float64)
    vec_normalize.obs_rms.mean = observations.mean(axis=0)
    vec_normalize.obs_rms.var = observations.var(axis=0)
    vec_normalize.obs_rms.count = float(len(observations))
    # VecNormalize scales rewards by the spread of the running discounted return (not return-to-go)
    running, forward = 0.0, np.empty(len(demos["rewards"]))
    for k, (reward, end) in enumerate(zip(demos["rewards"], demos["ends"])):
        running = running * gamma + reward
        forward[k] = running
        if end:
            running = 0.0
    vec_normalize.ret_rms.mean, vec_normalize.ret_rms.var = 0.0, float(forward.var())
    vec_normalize.ret_rms.count = float(len(forward))


class Imitation:
    """The cloning loss on the demonstrations, for a stable-baselines3 PPO model whose observations are
    normalised by ``normalise`` (a function of a batch of raw observations)."""

    def __init__(self, model, demos: dict, normalise, gamma: float, reward_scale, seed: int):
        import torch

        self.model = model
        self.observations = torch.as_tensor(normalise(demos["observations"]), dtype=torch.float32)
        self.actions = torch.as_tensor(demos["actions"], dtype=torch.float32)
        returns = discounted_returns(reward_scale(demos["rewards"]), demos["ends"], gamma)
        self.returns = torch.as_tensor(returns, dtype=torch.float32)
        self.rng = np.random.default_rng(seed)

    def _loss(self, rows, with_value: bool):
        policy = self.model.policy
        observations = self.observations[rows]
        mean = policy.get_distribution(observations).distribution.mean
        loss = ((mean - self.actions[rows]) ** 2).mean()
        if with_value:
            loss = loss + 0.5 * ((policy.predict_values(observations).flatten() - self.returns[rows]) ** 2).mean()
        return loss

    def _steps(self, count: int, weight: float, with_value: bool) -> float:
        optimizer = self.model.policy.optimizer
        last = 0.0
        for _ in range(count):
            rows = self.rng.integers(0, len(self.actions), BC_BATCH)
            loss = self._loss(rows, with_value)
            optimizer.zero_grad()
            (weight * loss).backward()
            optimizer.step()
            last = float(loss.detach())
        return last

    def clone(self) -> float:
        """Behaviour cloning (and the critic's warm start) before PPO; returns the last minibatch's loss."""
        return self._steps(BC_EPOCHS * max(1, len(self.actions) // BC_BATCH), 1.0, with_value=True)

    def fine_tune(self, progress: float) -> None:
        """The imitation term's steps after one PPO update, ``progress`` (0 .. 1) into training."""
        weight = imitation_weight(progress)
        if weight > 0.0:
            self._steps(IMITATION_STEPS, weight, with_value=False)


def kickstarted_ppo_class():
    """stable-baselines3's PPO with the imitation term after each update (``imitation``, set before
    learning)."""
    from stable_baselines3 import PPO

    class KickstartedPPO(PPO):
        imitation: Imitation | None = None

        def _excluded_save_params(self) -> list[str]:
            return [*super()._excluded_save_params(), "imitation"]  # the demonstrations stay out of model.zip

        def train(self) -> None:
            super().train()
            if self.imitation is not None:
                self.imitation.fine_tune(1.0 - self._current_progress_remaining)

    return KickstartedPPO
