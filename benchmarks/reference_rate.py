"""What an evaluation step costs: each id's env step beside its reference policy's step.

    python benchmarks/reference_rate.py [--episodes 2] [--repeats 5] [--match B2D5Link] [--contact-model thesis]

The reference report (``bipeds report``) is episodes of the reference policies
and nothing else, so its wall time is these two costs times its steps.  For
every id, ``--episodes`` seeded episodes of the random scenario, ``--repeats``
times; prints the medians of the env's ``step`` and the policy's ``predict``
per control step (microseconds), the policy's share, and evaluation steps/s.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

from bipeds.baselines import reference_policy
from bipeds.envs.registry import registered_ids


def episode_costs(eid: str, seeds, kwargs: dict) -> tuple[float, float, int]:
    """(seconds in env.step, seconds in predict, steps) over one episode per seed."""
    env = gym.make(eid, **kwargs)
    policy = reference_policy(env)
    stepping = predicting = 0.0
    steps = 0
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        policy.reset()
        start, done = np.ones(1, dtype=bool), False
        while not done:
            t0 = time.perf_counter()
            action, _ = policy.predict(obs, episode_start=start, deterministic=True)
            t1 = time.perf_counter()
            obs, _, terminated, truncated, _ = env.step(action)
            stepping += time.perf_counter() - t1
            predicting += t1 - t0
            start, done, steps = np.zeros(1, dtype=bool), terminated or truncated, steps + 1
    env.close()
    return stepping, predicting, steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--match", default="", help="only the ids containing this text, e.g. B2D5Link")
    parser.add_argument("--contact-model", default="pybullet", choices=("pybullet", "thesis"))
    args = parser.parse_args()
    kwargs = {"scenario": "random", "contact_model": args.contact_model}
    print(f"{'id':40s} {'steps':>6s} {'env us':>8s} {'policy us':>10s} {'policy %':>9s} {'steps/s':>8s}")
    for eid in registered_ids():
        if args.match not in eid:
            continue
        runs = [episode_costs(eid, range(args.episodes), kwargs) for _ in range(args.repeats)]
        steps = runs[0][2]
        env_us = float(np.median([r[0] for r in runs])) / steps * 1e6
        policy_us = float(np.median([r[1] for r in runs])) / steps * 1e6
        print(f"{eid:40s} {steps:6d} {env_us:8.0f} {policy_us:10.0f} {100 * policy_us / (env_us + policy_us):8.0f}% "
              f"{1e6 / (env_us + policy_us):8.0f}")


if __name__ == "__main__":
    main()
