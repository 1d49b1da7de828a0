"""One evaluation harness for every policy: reference controllers and PPO agents.

A policy is anything with ``predict(obs, state, episode_start, deterministic)
-> (action, state)`` (the stable-baselines3 shape).  Each episode is seeded,
so the same policy and seeds give the same metrics.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import bipeds.envs  # noqa: F401  (registers the ids)
from bipeds.envs.env import BLOW_UP_REASON
from bipeds.envs.registry import register_all
from bipeds.train.parallel import run_jobs
from bipeds.urdf.parameters import GRAVITY


# the gait figures a walk's info carries (bipeds.envs.gait), or a hop's (bipeds.envs.hopping)
GAIT_KEYS = ("step_count", "step_length", "step_frequency", "stance_fraction", "double_support_fraction",
             "hop_count", "hop_frequency", "flight_fraction", "apex_height", "touchdown_angle", "hop_speed")


@dataclass
class Trajectory:
    """Per-step record of one episode, for plots and image sequences."""

    time: list = field(default_factory=list)
    link_angles: list = field(default_factory=list)
    link_rates: list = field(default_factory=list)
    torques: list = field(default_factory=list)
    pad_forces: list = field(default_factory=list)
    com: list = field(default_factory=list)
    q: list = field(default_factory=list)  # the joint vector (observation order)
    frames: list = field(default_factory=list)
    body_rpy: list = field(default_factory=list)  # a spatial body's roll, pitch, yaw
    pad_positions: list = field(default_factory=list)  # a spatial body's pad centres (world, m)
    joint_angles: list = field(default_factory=list)  # the actuated joints' angles (filled by the plots)


@dataclass
class EpisodeMetrics:
    """What one episode measured (SI units)."""

    seed: int
    is_success: bool
    fell: bool
    termination_reason: str | None
    length: int
    duration: float
    time_to_balance: float | None  # s: the final uninterrupted balanced stretch began then
    final_posture_error: float  # rad: body link's distance from upright at the end
    distance: float  # m the centre of mass moved along x, or along a walk-type task's heading (info["distance"])
    mean_speed: float  # m/s
    speed_error: float | None  # m/s from the task's commanded speed (walk-type tasks only)
    walking_speed: float | None  # m/s: the mean speed the walk-type task judged (info["speed"])
    energy: float  # J: sum |torque * joint rate| dt
    cost_of_transport: float | None  # energy / (m g distance)
    peak_torque: float  # N m
    reward: float = 0.0  # the episode's return (``return`` in saved results)
    gait: dict | None = None  # walk-type tasks: step count, length, frequency, phase fractions (envs.gait)


def posture_error(info: dict) -> float:
    """The body link's angle (rad) from upright: a planar body's from its absolute angle, a spatial one's
    tilt in any direction."""
    if "body_rpy" in info:
        roll, pitch, _ = info["body_rpy"]
        return float(math.acos(max(-1.0, min(1.0, math.cos(roll) * math.cos(pitch)))))
    return float(abs(info["link_angles"][0] - math.pi / 2))


def run_episode(env: gym.Env, policy, seed: int, record: bool = False, frame_every: int = 0):
    """Run ``policy`` on ``env`` for one seeded episode; returns (metrics, trajectory)."""
    base = env.unwrapped
    names = list(base.observation_names)
    rate_columns = [names.index(f"qd_{j}") for j in base.torque_joint_names]
    n = len(base.body.position_names)
    obs, info = env.reset(seed=seed)
    if hasattr(policy, "reset"):
        policy.reset()
    state, start = None, np.ones(1, dtype=bool)
    trajectory = Trajectory()
    total, energy, peak, length = 0.0, 0.0, 0.0, 0
    balanced_since = 0.0 if info["balanced"] else None
    x0 = float(info["com"][0])
    terminated = truncated = False
    last_walk = info if "speed_error" in info else None
    while not (terminated or truncated):
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, reward, terminated, truncated, info = env.step(action)
        if "speed_error" in info:
            last_walk = info
        total += reward
        length += 1
        rates = np.asarray(obs, dtype=float)[rate_columns]
        energy += float(np.sum(np.abs(info["torques"] * rates))) * base.dt
        peak = max(peak, float(np.max(np.abs(info["torques"]))) if len(info["torques"]) else 0.0)
        if info["balanced"]:
            balanced_since = info["time"] if balanced_since is None else balanced_since
        else:
            balanced_since = None
        if record:
            trajectory.time.append(info["time"])
            trajectory.link_angles.append(np.array(info["link_angles"]))
            trajectory.link_rates.append(np.array(info["link_rates"]))
            trajectory.torques.append(np.array(info["torques"]))
            trajectory.pad_forces.append(np.array(info["pad_forces"]))
            trajectory.com.append(np.array(info["com"]))
            trajectory.q.append(np.asarray(obs[:n], dtype=float))
            if "body_rpy" in info:
                trajectory.body_rpy.append(np.array(info["body_rpy"]))
                trajectory.pad_positions.append(np.array(info["pad_positions"]))
            if frame_every and (length - 1) % frame_every == 0:
                trajectory.frames.append(env.render())
    duration = length * base.dt
    distance = float(last_walk["distance"]) if last_walk else float(info["com"][0]) - x0
    weight = base.body.total_mass * GRAVITY
    metrics = EpisodeMetrics(
        seed=int(seed), is_success=bool(info["is_success"]) and not terminated, fell=bool(terminated),
        termination_reason=info.get("termination_reason"), length=length, duration=duration,
        time_to_balance=balanced_since if info["is_success"] else None,
        final_posture_error=posture_error(info),
        distance=distance, mean_speed=distance / duration if duration else 0.0,
        speed_error=abs(float(last_walk["speed_error"])) if last_walk else None,
        walking_speed=float(last_walk["speed"]) if last_walk else None,
        energy=energy,
        cost_of_transport=energy / (weight * abs(distance)) if abs(distance) > 0.05 else None,
        peak_torque=peak, reward=total,
        gait={k: float(last_walk[k]) for k in GAIT_KEYS if k in last_walk} if last_walk else None,
    )
    return metrics, trajectory


def evaluate(env_id: str, policy_factory, seeds, env_kwargs: dict | None = None, progress: bool = True,
             workers: int = 1, ray: str | None = None) -> dict:
    """Evaluate the policy made by ``policy_factory(env)`` on ``env_id`` over ``seeds``, in ``workers``
    processes or as Ray tasks on the cluster at ``ray`` (the seeds split among them: the results are
    the same as in one process, byte for byte).

    Returns a JSON-ready dict: ``env_id``, ``env_kwargs``, ``success_rate``
    (with a 95 % Wilson interval), mean/std of return and time to balance,
    and ``episodes`` (one :class:`EpisodeMetrics` dict each, with ``return``).
    """
    seeds = [int(s) for s in seeds]
    if workers <= 1 and ray is None:
        episodes = _episodes((env_id, policy_factory, seeds, env_kwargs, progress))
    else:
        _check_policy(env_id, policy_factory, env_kwargs)  # a policy that does not fit fails here, not in a worker
        share = max(1, math.ceil(len(seeds) / (2 * max(workers, 1))))  # a few jobs per worker
        jobs = [(env_id, policy_factory, seeds[k:k + share], env_kwargs, False) for k in range(0, len(seeds), share)]
        episodes = [row for rows in run_jobs(_episodes, jobs, workers, ray, env_id, progress) for row in rows]
    return summarise(env_id, env_kwargs or {}, episodes)


def _check_policy(env_id: str, policy_factory, env_kwargs: dict | None) -> None:
    env = gym.make(env_id, **(env_kwargs or {}))
    try:
        policy_factory(env)
    finally:
        env.close()


def _episodes(job: tuple) -> list[dict]:
    """One job of :func:`evaluate`: its seeds' episodes in one environment."""
    env_id, policy_factory, seeds, env_kwargs, progress = job
    register_all()
    env = gym.make(env_id, **(env_kwargs or {}))
    try:
        policy = policy_factory(env)
        episodes = []
        for seed in tqdm(seeds, desc=env_id, leave=False) if progress else seeds:  # tqdm, even disabled, takes a lock
            metrics, _ = run_episode(env, policy, seed)
            episodes.append(episode_row(metrics))
    finally:
        env.close()
    return episodes


def episode_row(metrics: "EpisodeMetrics") -> dict:
    """An episode's entry in an evaluation's ``episodes`` (its metrics, the reward summed as ``return``)."""
    row = asdict(metrics)
    row["return"] = row.pop("reward")
    return row


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def summarise(env_id: str, env_kwargs: dict, episodes: list[dict]) -> dict:
    successes = sum(e["is_success"] for e in episodes)
    returns = np.array([e["return"] for e in episodes])
    balance_times = np.array([e["time_to_balance"] for e in episodes if e["time_to_balance"] is not None])
    return {
        "env_id": env_id, "env_kwargs": env_kwargs,
        "success_rate": successes / len(episodes) if episodes else 0.0,
        "success_interval_95": wilson_interval(successes, len(episodes)),
        "return_mean": float(returns.mean()) if len(returns) else 0.0,
        "return_std": float(returns.std()) if len(returns) else 0.0,
        "time_to_balance_mean": float(balance_times.mean()) if len(balance_times) else None,
        "time_to_balance_std": float(balance_times.std()) if len(balance_times) else None,
        "falls": int(sum(e["fell"] for e in episodes)),
        "blow_ups": int(sum(e["termination_reason"] == BLOW_UP_REASON for e in episodes)),
        "duration_median": float(np.median([e["duration"] for e in episodes])) if episodes else 0.0,
        "energy_mean": float(np.mean([e["energy"] for e in episodes])) if episodes else 0.0,
        "energy_std": float(np.std([e["energy"] for e in episodes])) if episodes else 0.0,
        "episodes": episodes,
    }


def save(result: dict, path: Path) -> None:
    """Write ``result`` as JSON (and its episodes as CSV beside it, first): each through a temporary
    name renamed into place, so an interrupted run leaves no half-written file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    episodes = result["episodes"]
    if episodes:
        columns = list(episodes[0])
        lines = [",".join(columns)] + [",".join("" if e[c] is None else str(e[c]) for c in columns) for e in episodes]
        _replace(path.with_suffix(".csv"), "\n".join(lines) + "\n")
    _replace(path, json.dumps(result, indent=2))


def _replace(path: Path, text: str) -> None:
    """``path.write_text(text)`` through a temporary sibling renamed onto ``path``."""
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        temporary.write_text(text)
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)
