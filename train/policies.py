"""Load a policy for the harness: the reference controller or a saved agent."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bipeds.baselines import reference_policy


class NormalisedAgent:
    """A stable-baselines3 model whose observations are normalised as in training."""

    def __init__(self, model, normaliser):
        self.model, self.normaliser = model, normaliser

    def reset(self) -> None:
        """Stateless: nothing to reset."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=np.float32)
        if self.normaliser is not None:
            obs = self.normaliser.normalize_obs(obs)
        return self.model.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)


def load_agent(path: str | Path) -> NormalisedAgent:
    """A PPO agent saved by stable-baselines3 (``.zip``), with ``vecnormalize.pkl``
    statistics beside it when there are any."""
    import pickle

    from stable_baselines3 import PPO

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"--policy: no saved agent at {path}")
    model = PPO.load(str(path), device="cpu")
    stats = path.with_name("vecnormalize.pkl")
    normaliser = None
    if stats.exists():
        with open(stats, "rb") as f:
            normaliser = pickle.load(f)
        normaliser.training = False
    return NormalisedAgent(model, normaliser)


def policy_factory(spec: str):
    """``"reference"``, ``"ppo"`` (the shipped agent of the env's id) or the path
    of a saved agent -> ``factory(env) -> policy``."""
    if spec == "reference":
        return reference_policy
    if spec == "ppo":
        from bipeds.train.agents import agent_dir, shipped_ids

        def shipped(env):
            env_id = env.spec.id
            if env_id not in shipped_ids():
                raise FileNotFoundError(f"--policy ppo: no shipped agent for {env_id}; shipped: {shipped_ids()}")
            return load_agent(agent_dir(env_id) / "model.zip")

        return shipped
    agent = load_agent(spec)
    return lambda env: agent
