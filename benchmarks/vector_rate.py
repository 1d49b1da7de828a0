"""Vectorised stepping on this machine: Gymnasium's and bipeds' vector envs, and the ceiling.

    python benchmarks/vector_rate.py [--id bipeds/M2D4Link-Balance-v0] [--envs 2 8] [--steps 1000] [--repeats 5]

Measured side by side, interleaved, the median of ``--repeats`` runs, zero actions (episodes reset as
they end):

* ``one``: one env stepped alone in one process (steps/s);
* ``two at once``: two processes each stepping its own env at the same time; their summed steps/s
  over ``one`` is the most any two-process vectorisation can gain here (the cores share caches and
  memory bandwidth, and PyBullet's stepping is memory-bound);
* ``sync`` / ``gym async``: ``gymnasium.make_vec(id, n, vectorization_mode=...)`` for each ``--envs`` n;
* ``bipeds async``: ``bipeds.make_vec(id, n, "async")`` (:mod:`bipeds.vector`), and its ratio to sync.
"""

from __future__ import annotations

import argparse
import multiprocessing
import statistics
import time

import gymnasium as gym
import numpy as np

import bipeds
import bipeds.envs  # noqa: F401  (registers the ids)


def single_rate(env_id: str, steps: int) -> float:
    env = gym.make(env_id)
    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, np.float32)
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    elapsed = time.perf_counter() - start
    env.close()
    return steps / elapsed


def _worker(env_id: str, steps: int, barrier, results) -> None:
    barrier.wait()
    results.put(single_rate(env_id, steps))


def concurrent_rate(env_id: str, steps: int, processes: int = 2) -> float:
    """Summed steps/s of ``processes`` processes each stepping its own env at the same time."""
    context = multiprocessing.get_context("fork")
    barrier, results = context.Barrier(processes), context.Queue()
    workers = [context.Process(target=_worker, args=(env_id, steps, barrier, results)) for _ in range(processes)]
    for worker in workers:
        worker.start()
    rates = [results.get() for _ in workers]
    for worker in workers:
        worker.join()
    return sum(rates)


def vector_rate(env_id: str, n: int, mode: str, steps: int) -> float:
    if mode == "bipeds async":
        envs = bipeds.make_vec(env_id, n, "async")
    else:
        envs = gym.make_vec(env_id, num_envs=n, vectorization_mode=mode)
    envs.reset(seed=0)
    actions = np.zeros(envs.action_space.shape, np.float32)
    for _ in range(10):
        envs.step(actions)
    start = time.perf_counter()
    for _ in range(steps):
        envs.step(actions)
    elapsed = time.perf_counter() - start
    envs.close()
    return n * steps / elapsed


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--id", default="bipeds/M2D4Link-Balance-v0", help="the environment id")
    parser.add_argument("--envs", type=int, nargs="+", default=[2, 8], help="vector sizes to time")
    parser.add_argument("--steps", type=int, default=1000, help="steps per run (per env for one / two)")
    parser.add_argument("--repeats", type=int, default=5, help="interleaved runs of each (median printed)")
    args = parser.parse_args(argv)
    runs: dict[str, list[float]] = {}
    for _ in range(args.repeats):
        runs.setdefault("one", []).append(single_rate(args.id, args.steps))
        runs.setdefault("two", []).append(concurrent_rate(args.id, args.steps))
        for n in args.envs:
            for mode in ("sync", "async", "bipeds async"):
                runs.setdefault(f"{mode} {n}", []).append(vector_rate(args.id, n, mode, max(args.steps // n, 50)))
    rate = {key: statistics.median(values) for key, values in runs.items()}
    print(f"{args.id}, zero actions, median of {args.repeats}, steps/s")
    print(f"  one env, one process         {rate['one']:8.0f}")
    print(f"  two processes at once (sum)  {rate['two']:8.0f}   x{rate['two'] / rate['one']:.2f} of one: the ceiling")
    for n in args.envs:
        sync, gym_async, ours = rate[f"sync {n}"], rate[f"async {n}"], rate[f"bipeds async {n}"]
        print(f"  {n:2d} envs  sync {sync:8.0f}   gym async {gym_async:8.0f} (x{gym_async / sync:.2f})   "
              f"bipeds async {ours:8.0f} (x{ours / sync:.2f} of sync)")


if __name__ == "__main__":
    main()
