"""PPO training throughput: env steps per wall second of ``model.learn`` with the shipped hyperparameters.

    python benchmarks/train_rate.py [--id bipeds/M2D4Link-Balance-v0] [--steps 8192] [--repeats 3]

For each vector env (SB3's ``DummyVecEnv`` and ``SubprocVecEnv``, ``n_envs`` of
``train/hyperparams.yaml``), one torch thread as ``bipeds train`` runs, measured interleaved, the
median of ``--repeats``:

* ``learn``: ``PPO.learn(--steps)`` from a fresh model (rollouts and updates, no evaluation);
* ``rollouts``: the same number of steps collected by the policy alone (``policy.predict`` and
  ``env.step``), the most ``learn`` could reach with free updates.
"""

from __future__ import annotations

import argparse
import functools
import statistics
import time


def build(env_id: str, vec: str, config: dict):
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    from bipeds.envs.registry import make_id
    from bipeds.train.training import PPO_KEYS

    env = make_vec_env(functools.partial(make_id, env_id), n_envs=config["n_envs"], seed=0,
                       vec_env_cls=SubprocVecEnv if vec == "subproc" else DummyVecEnv)
    if config["normalize"]:
        env = VecNormalize(env, norm_obs=True, norm_reward=True, gamma=config["gamma"])
    model = PPO(config["policy"], env, seed=0, device="cpu", verbose=0,
                policy_kwargs={"net_arch": list(config["net_arch"]), "log_std_init": config["log_std_init"]},
                **{k: config[k] for k in PPO_KEYS})
    return model, env


def learn_rate(env_id: str, vec: str, config: dict, steps: int) -> float:
    model, env = build(env_id, vec, config)
    start = time.perf_counter()
    model.learn(total_timesteps=steps)
    elapsed = time.perf_counter() - start
    env.close()
    return model.num_timesteps / elapsed


def rollout_rate(env_id: str, vec: str, config: dict, steps: int) -> float:
    model, env = build(env_id, vec, config)
    obs = env.reset()
    start = time.perf_counter()
    for _ in range(steps // env.num_envs):
        actions, _ = model.predict(obs, deterministic=False)
        obs, *_ = env.step(actions)
    elapsed = time.perf_counter() - start
    env.close()
    return steps // env.num_envs * env.num_envs / elapsed


def main(argv=None) -> None:
    import torch

    from bipeds.train.training import load_config

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--id", default="bipeds/M2D4Link-Balance-v0", help="the environment id")
    parser.add_argument("--steps", type=int, default=8192, help="env steps per run")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved runs of each (median printed)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    config = load_config(args.id)
    runs: dict[tuple[str, str], list[float]] = {}
    for _ in range(args.repeats):
        for vec in ("dummy", "subproc"):
            runs.setdefault((vec, "learn"), []).append(learn_rate(args.id, vec, config, args.steps))
            runs.setdefault((vec, "rollouts"), []).append(rollout_rate(args.id, vec, config, args.steps))
    print(f"{args.id}: PPO, n_envs {config['n_envs']}, n_steps {config['n_steps']}, batch {config['batch_size']}, "
          f"{config['n_epochs']} epochs, one torch thread; env steps/s, median of {args.repeats}")
    for vec in ("dummy", "subproc"):
        learn, rollouts = (statistics.median(runs[(vec, kind)]) for kind in ("learn", "rollouts"))
        print(f"  {vec:8s} learn {learn:7.0f}   rollouts alone {rollouts:7.0f}   "
              f"updates take {1 - learn / rollouts:.0%} of the time")


if __name__ == "__main__":
    main()
