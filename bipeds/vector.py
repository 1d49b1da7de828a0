"""Vectorised environments: ``make_vec(env_id, num_envs, vectorization_mode)``.

``"sync"`` is Gymnasium's ``SyncVectorEnv``.  ``"async"`` is :class:`PollingVectorEnv`: the envs
are split into shards (by default one per ``MIN_SHARD`` envs, at most one per core); the main
process steps the first shard itself while a worker process steps each other shard, and both sides
wait by polling their pipe rather than sleeping in it.  A bipeds step costs about 0.1 ms, and a process woken from a blocking read on this kind of
machine (a virtual one) takes longer than that, which is why Gymnasium's ``AsyncVectorEnv`` runs
slower than ``SyncVectorEnv`` here (``benchmarks/vector_rate.py``).  A worker polls for
``POLL_SECONDS`` after each step, then blocks: between rollouts (a policy update) it sleeps.

Results are those of ``SyncVectorEnv`` with the same seeds, entry for entry: each env steps in
whichever process holds it, with Gymnasium's next-step autoreset, and the infos are merged in env
order the way ``SyncVectorEnv`` merges them.
"""

from __future__ import annotations

import multiprocessing
import os
import time
import traceback
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from bipeds.checks import checked_choice, checked_integer

VECTORIZATION_MODES = ("sync", "async")
POLL_SECONDS = 0.05  # s a worker (or the main process) polls its pipe before blocking on it
MAX_ENVS = 4096
MIN_SHARD = 4  # envs per process by default: a process's round trip costs about what 2-3 env steps do


def make_vec(env_id: str, num_envs: int = 1, vectorization_mode: str = "async", *, workers: int | None = None,
             **kwargs) -> VectorEnv:
    """``num_envs`` copies of ``env_id`` (keyword arguments go to each env) as one vector env:
    ``"sync"`` (Gymnasium's ``SyncVectorEnv``) or ``"async"`` (:class:`PollingVectorEnv` over
    ``workers`` processes, the main one included; default one per ``MIN_SHARD`` envs, at most the
    machine's cores)."""
    num_envs = checked_integer("num_envs", num_envs, 1, MAX_ENVS)
    checked_choice("vectorization_mode", vectorization_mode, VECTORIZATION_MODES)
    if vectorization_mode == "sync":
        if workers is not None:
            raise ValueError(f"workers applies to vectorization_mode='async' only, got workers={workers!r}")
        return gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="sync", **kwargs)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    workers = (min(cores, max(1, num_envs // MIN_SHARD)) if workers is None
               else checked_integer("workers", workers, 1, num_envs))
    return PollingVectorEnv(env_id, num_envs, workers, kwargs)


def _shards(num_envs: int, parts: int) -> list[range]:
    """``num_envs`` env indices in ``parts`` contiguous runs, as even as they go."""
    bounds = np.linspace(0, num_envs, parts + 1).round().astype(int)
    return [range(a, b) for a, b in zip(bounds[:-1], bounds[1:])]


class _Shard:
    """Envs stepped in one process, with Gymnasium's next-step autoreset."""

    def __init__(self, env_id: str, count: int, kwargs: dict):
        self.envs = [gym.make(env_id, **kwargs) for _ in range(count)]
        self.ended = [False] * count

    def reset(self, seeds, options):
        """The shard's observations and its envs' infos."""
        self.ended = [False] * len(self.envs)
        results = [env.reset(seed=seed, options=options) for env, seed in zip(self.envs, seeds)]
        return np.stack([obs for obs, _ in results]), [info for _, info in results]

    def step(self, actions):
        """The shard's observations, rewards, terminations, truncations and its envs' infos."""
        out = []
        for k, (env, action) in enumerate(zip(self.envs, actions)):
            if self.ended[k]:
                obs, info = env.reset()
                out.append((obs, 0.0, False, False, info))
            else:
                obs, reward, terminated, truncated, info = env.step(action)
                out.append((obs, float(reward), bool(terminated), bool(truncated), info))
            self.ended[k] = out[-1][2] or out[-1][3]
        return (np.stack([r[0] for r in out]), np.array([r[1] for r in out], np.float64),
                np.array([r[2] for r in out]), np.array([r[3] for r in out]), [r[4] for r in out])

    def close(self):
        for env in self.envs:
            env.close()


_ABSENT = object()


def merged_infos(infos: list[dict]) -> dict:
    """The envs' infos as one vector info, as Gymnasium's ``VectorEnv._add_info`` builds it (each key an
    array over the envs in the type of the first env that has it, zeros or ``None`` where an env lacks
    it, and its ``_key`` mask; dicts recursively; ``final_obs`` an object array), but a key at a time
    rather than an env at a time: half the time at 16 envs."""
    n = len(infos)
    merged: dict = {}
    for key in dict.fromkeys(key for info in infos for key in info):
        values = [info.get(key, _ABSENT) for info in infos]
        first = next(value for value in values if value is not _ABSENT)
        if key != "final_obs" and isinstance(first, dict):
            merged[key] = merged_infos([{} if value is _ABSENT else value for value in values])
        else:
            if key != "final_obs" and (type(first) in (int, float, bool) or isinstance(first, np.number)):
                array = np.zeros(n, dtype=type(first))
            elif key != "final_obs" and isinstance(first, np.ndarray):
                array = np.zeros((n, *first.shape), dtype=first.dtype)
            else:
                array = np.full(n, None, dtype=object)
            for k, value in enumerate(values):
                if value is not _ABSENT:
                    array[k] = value
            merged[key] = array
        merged[f"_{key}"] = np.array([value is not _ABSENT for value in values])
    return merged


def _wait(connection) -> None:
    """Poll ``connection`` for up to ``POLL_SECONDS``, then block on it."""
    deadline = time.perf_counter() + POLL_SECONDS
    while not connection.poll(0):
        if time.perf_counter() > deadline:
            connection.poll(None)
            return


def _serve(connection, inherited, env_id: str, count: int, kwargs: dict) -> None:
    """A worker process: build a shard, then answer ``reset`` / ``step`` / ``close`` commands.  The
    main process's ends of the pipes (``inherited`` by the fork) are closed here, so that the worker
    reads an end of file, and exits, when the main process goes."""
    for parent_end in inherited:
        parent_end.close()
    try:
        shard = _Shard(env_id, count, kwargs)
        connection.send(("ready", None))
    except Exception:  # noqa: BLE001 - reported to the main process, which raises it
        connection.send(("error", traceback.format_exc()))
        return
    while True:
        _wait(connection)
        try:
            command, data = connection.recv()
        except (EOFError, OSError):  # the main process has gone
            shard.close()
            return
        if command == "close":
            shard.close()
            connection.send(("closed", None))
            return
        try:
            result = shard.reset(*data) if command == "reset" else shard.step(data)
            connection.send(("ok", result))
        except Exception:  # noqa: BLE001 - reported to the main process, which raises it
            connection.send(("error", traceback.format_exc()))


class PollingVectorEnv(VectorEnv):
    """``num_envs`` envs over ``workers`` processes, the main one included (see the module docstring).
    ``reset`` and ``step`` are Gymnasium's; ``render``, ``call``, ``get_attr`` and ``set_attr`` are not
    offered (the envs live in other processes): use ``"sync"`` for those."""

    def __init__(self, env_id: str, num_envs: int, workers: int, kwargs: dict | None = None):
        kwargs = dict(kwargs or {})
        self.num_envs = num_envs
        self.shards = _shards(num_envs, workers)
        self.closed, self._main, self._broken = True, None, None
        context = multiprocessing.get_context("fork")
        self._connections, self._processes = [], []
        for shard in self.shards[1:]:  # started before the main shard: a fork copies no PyBullet client
            mine, theirs = context.Pipe()
            process = context.Process(target=_serve, args=(theirs, [*self._connections, mine], env_id, len(shard),
                                                           kwargs), daemon=True)
            process.start()
            theirs.close()
            self._connections.append(mine)
            self._processes.append(process)
        self.closed = False
        try:
            self._main = _Shard(env_id, len(self.shards[0]), kwargs)
            self._gather(lambda: None)  # the workers' shards are built
        except Exception:
            self.close()
            raise
        first = self._main.envs[0]
        self.single_observation_space, self.single_action_space = first.observation_space, first.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.metadata = {**first.metadata, "autoreset_mode": AutoresetMode.NEXT_STEP}
        self.spec = first.spec
        self.render_mode = None

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None):
        if seed is None or isinstance(seed, int):
            seeds = [None if seed is None else seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed as a list must have num_envs={self.num_envs} entries, got {len(seeds)}")
        if options is not None and "reset_mask" in options:
            raise ValueError("options['reset_mask'] is not taken by this vector env: it resets each env on the "
                             "step after the env ends (Gymnasium's next-step autoreset); reset() resets them all")
        self._send("reset", [([seeds[i] for i in shard], options) for shard in self.shards[1:]])
        parts = self._gather(lambda: self._main.reset([seeds[i] for i in self.shards[0]], options))
        return np.concatenate([p[0] for p in parts]), merged_infos([info for p in parts for info in p[1]])

    def step(self, actions):
        actions = np.asarray(actions)
        if actions.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {actions.shape}")
        self._send("step", [actions[shard.start:shard.stop] for shard in self.shards[1:]])
        parts = self._gather(lambda: self._main.step(actions[: len(self.shards[0])]))
        return (*(np.concatenate([p[k] for p in parts]) for k in range(4)),
                merged_infos([info for p in parts for info in p[4]]))

    def close_extras(self, **kwargs):
        for connection in self._connections:
            try:
                connection.send(("close", None))
                _wait(connection)
                connection.recv()
            except (OSError, EOFError):
                pass
            connection.close()
        for process in self._processes:
            process.join(timeout=5)
            if process.is_alive():
                process.terminate()
        if self._main is not None:
            self._main.close()

    def __del__(self):
        if not getattr(self, "closed", True):
            self.close()

    def _send(self, command: str, payloads: list) -> None:
        if self._broken:
            raise RuntimeError(f"this vector env is broken ({self._broken}); close it and make another")
        for k, (connection, payload) in enumerate(zip(self._connections, payloads)):
            try:
                connection.send((command, payload))
            except OSError:
                self._broken = f"worker {k + 1} has gone"
                # the workers sent to before it answer; hear them out before raising
                for earlier in self._connections[:k]:
                    self._answer(earlier)
                raise RuntimeError(f"this vector env is broken ({self._broken}); close it and make another")

    def _gather(self, main_shard) -> list:
        """The main shard's result (``main_shard()``) and every worker's answer to the command just sent;
        the workers are heard out even when the main shard raises, so that no answer is left unread."""
        try:
            parts = [main_shard()]
        finally:
            answers = [self._answer(connection) for connection in self._connections]
        for k, (status, data) in enumerate(answers):
            if status == "gone":
                self._broken = f"worker {k + 1} has gone"
                raise RuntimeError(f"this vector env is broken ({self._broken}); close it and make another")
            if status == "error":
                raise RuntimeError(f"an environment failed in worker {k + 1}:\n{data}")
        return parts + [data for _, data in answers]

    def _answer(self, connection):
        """A worker's answer: ``(status, data)``; ``("gone", None)`` when the worker has died."""
        try:
            _wait(connection)
            return connection.recv()
        except (EOFError, OSError):
            return "gone", None
