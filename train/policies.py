"""Load a policy for the harness: the reference controller, a saved agent, or uniform random actions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from bipeds.baselines import reference_policy


class NormalisedAgent:
    """A stable-baselines3 model whose observations are normalised as in training; ``env_id`` is the id it
    trained on where its run says (``None`` where not)."""

    def __init__(self, model, normaliser, path: Path | None = None, env_id: str | None = None):
        self.model, self.normaliser, self.path, self.env_id = model, normaliser, path, env_id

    def reset(self) -> None:
        """Stateless: nothing to reset."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=np.float32)
        if self.normaliser is not None:
            obs = self.normaliser.normalize_obs(obs)
        return self.model.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)

    def check(self, env) -> "NormalisedAgent":
        """This agent, after refusing an ``env`` of another id, observation or action shape than it trained on."""
        from bipeds.envs.registry import current_id

        env_id = env.spec.id
        if self.env_id is not None and current_id(self.env_id) != current_id(env_id):  # a renamed id: one env
            raise ValueError(f"--policy: {self.path} is an agent for {self.env_id}, not for {env_id}")
        trained = self.model.observation_space.shape, self.model.action_space.shape
        given = env.observation_space.shape, env.action_space.shape
        if trained != given:
            raise ValueError(f"--policy: {self.path} observes {trained[0]} and acts {trained[1]}; "
                             f"{env_id} observes {given[0]} and acts {given[1]}")
        return self


def load_agent(path: str | Path) -> NormalisedAgent:
    """A PPO agent saved by stable-baselines3 (``.zip``), with ``vecnormalize.pkl`` statistics beside it
    when there are any, and the id from its run's ``config.yaml`` (beside it, or a folder up for ``best/``
    and ``checkpoints/``)."""
    import pickle
    import zipfile

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"--policy: no saved agent at {path}; give reference, ppo or a saved agent's .zip")
    if path.is_dir():
        raise ValueError(f"--policy: {path} is a folder; give the saved agent's .zip (e.g. {path / 'model.zip'})")
    try:
        with zipfile.ZipFile(path) as archive:
            saved = "data" in archive.namelist()
    except zipfile.BadZipFile:
        saved = False
    if not saved:
        raise ValueError(f"--policy: {path} is not an agent saved by stable-baselines3 (a .zip holding 'data')")
    from stable_baselines3 import PPO

    model = PPO.load(str(path), device="cpu")
    stats = path.with_name("vecnormalize.pkl")
    normaliser = None
    if stats.exists():
        with open(stats, "rb") as f:
            normaliser = pickle.load(f)
        normaliser.training = False
    config = next((c for c in (path.parent / "config.yaml", path.parent.parent / "config.yaml") if c.exists()), None)
    env_id = (yaml.safe_load(config.read_text()) or {}).get("env_id") if config else None
    return NormalisedAgent(model, normaliser, path, env_id)


class ShippedAgent:
    """``factory(env)``: the shipped PPO agent of the env's id (picklable, for worker processes)."""

    def __call__(self, env) -> NormalisedAgent:
        from bipeds.train.agents import agent_dir, shipped_ids

        env_id = env.spec.id
        path = agent_dir(env_id) / "model.zip"
        if not path.exists():
            raise FileNotFoundError(f"--policy ppo: no shipped agent for {env_id}; shipped: {shipped_ids()}")
        return load_agent(path).check(env)


class SavedAgent:
    """``factory(env)``: the agent saved at ``path``, loaded once here (so a bad path fails at once) and
    again in a worker process that unpickles the factory."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self._agent = load_agent(self.path)

    def __getstate__(self):
        return {"path": self.path}

    def __setstate__(self, state):
        self.path, self._agent = state["path"], None

    def __call__(self, env) -> NormalisedAgent:
        if self._agent is None:
            self._agent = load_agent(self.path)
        return self._agent.check(env)


class RandomPolicy:
    """Uniform actions over the env's action space (each entry in [-1, 1]: full-scale torques), drawn from a
    generator seeded by the episode's seed, so an episode is the same in any process."""

    def __init__(self, env):
        self.env, self.space = env.unwrapped, env.action_space
        self._rng = np.random.default_rng(0)

    def reset(self) -> None:
        seed = self.env.np_random_seed
        self._rng = np.random.default_rng(seed if seed is not None and seed >= 0 else None)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        low, high = self.space.low, self.space.high
        shape = (*np.shape(observation)[:-1], *self.space.shape)
        return self._rng.uniform(low, high, shape).astype(self.space.dtype), state


def policy_factory(spec: str):
    """``"reference"``, ``"ppo"`` (the shipped agent of the env's id), ``"random"`` (:class:`RandomPolicy`) or
    the path of a saved agent -> ``factory(env) -> policy``, picklable; a saved agent is refused by an env
    it does not fit."""
    if spec == "reference":
        return reference_policy
    if spec == "random":
        return RandomPolicy
    if spec == "ppo":
        return ShippedAgent()
    return SavedAgent(spec)
