"""The spatial bodies' real-time factors: the env and a raw PyBullet loop, side by side.

    python benchmarks/spatial_rate.py [--steps 1200] [--repeats 5] [--match B3D10Link]

For each spatial body, ``--steps`` control steps of ``<Body>-Balance-v0`` and of its walk where it has one
(scenario ``still``,
episodes from seed 0 up to the time limit) under the reference policy are recorded; their actions
are then replayed from the same resets (untimed), interleaved, ``--repeats`` times each (the median
is printed) through:

* ``env``: ``env.step`` (the observation, posture, reward and ``info``);
* ``raw``: the same world stepped with bare PyBullet calls: the torques (and the passive joints'
  springs) before each of the ``frame_skip`` physics steps, then one read each of the joint states,
  the base state, the link states (with velocities) and the contact points, the reads an env must make.

It prints steps/s, env / raw, the real-time factor (simulated s per wall s) of both, and that of
the env with the reference policy computing its actions (``with policy``).  One process, one core.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import numpy as np
import pybullet as p

import bipeds.envs  # noqa: F401
from bipeds.baselines import reference_policy
from bipeds.envs.registry import registered_ids

SPATIAL = [i for i in registered_ids() if "3D" in i and i.endswith(("-Balance-v0", "-Walk-v0"))]


def recorded_actions(env_id: str, steps: int) -> list[np.ndarray]:
    """The reference policy's actions over ``steps`` control steps, an array per episode (from seed 0)."""
    env = gym.make(env_id, scenario="still")
    policy = reference_policy(env)
    obs, _ = env.reset(seed=0)
    episodes, actions = [], []
    for _ in range(steps):
        action, _ = policy.predict(obs)
        actions.append(action)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            episodes.append(np.array(actions, np.float32))
            obs, actions = env.reset(seed=0)[0], []
            policy.reset()
    env.close()
    return episodes + ([np.array(actions, np.float32)] if actions else [])


def env_seconds(env, episodes: list[np.ndarray]) -> float:
    total = 0.0
    for actions in episodes:
        env.reset(seed=0)
        start = time.perf_counter()
        for action in actions:
            env.step(action)
        total += time.perf_counter() - start
    return total


def raw_seconds(env, episodes: list[np.ndarray]) -> float:
    client, body = env._client, env.body
    total = 0.0
    for actions in episodes:
        env.reset(seed=0)
        torques = (actions[:, : len(body.torque_joints)] * body.torque_limits).tolist()
        start = time.perf_counter()
        for step in torques:
            for _ in range(env.frame_skip):
                client.setJointMotorControlArray(body.id, body.torque_joints, p.TORQUE_CONTROL, forces=step)
                if body.passive_joints:  # the passive ankles' springs, as the env applies them
                    client.setJointMotorControlArray(body.id, body.passive_joints, p.TORQUE_CONTROL,
                                                     forces=body.spring_torques(
                                                         [s[0] for s in client.getJointStates(body.id, body.passive_joints)]))
                client.stepSimulation()
            client.getJointStates(body.id, body.movable)
            client.getBasePositionAndOrientation(body.id)
            client.getBaseVelocity(body.id)
            client.getLinkStates(body.id, body._read_links, computeLinkVelocity=1, computeForwardKinematics=1)
            client.getContactPoints(bodyA=body.id, bodyB=env.ground)
        total += time.perf_counter() - start
    return total


def policy_seconds(env, policy, episodes: list[np.ndarray]) -> float:
    total = 0.0
    for actions in episodes:
        obs, _ = env.reset(seed=0)
        policy.reset()
        start = time.perf_counter()
        for _ in actions:
            obs, *_ = env.step(policy.predict(obs)[0])
        total += time.perf_counter() - start
    return total


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1200, help="control steps per run (default 1200: 10 s)")
    parser.add_argument("--repeats", type=int, default=5, help="interleaved runs of each loop (median printed)")
    parser.add_argument("--match", default="", help="only ids containing this text")
    args = parser.parse_args(argv)
    print(f"{'id':32s} {'DOF':>4s} {'env/s':>8s} {'raw/s':>8s} {'env/raw':>8s} {'env RTF':>8s} {'raw RTF':>8s} "
          f"{'with policy':>12s}")
    for env_id in [i for i in SPATIAL if args.match in i]:
        episodes = recorded_actions(env_id, args.steps)
        env = gym.make(env_id, scenario="still").unwrapped
        policy = reference_policy(env)
        runs = {"env": [], "raw": [], "policy": []}
        for _ in range(args.repeats):
            runs["env"].append(env_seconds(env, episodes))
            runs["raw"].append(raw_seconds(env, episodes))
            runs["policy"].append(policy_seconds(env, policy, episodes))
        simulated = args.steps * env.dt
        env_s, raw_s, policy_s = (statistics.median(runs[k]) for k in ("env", "raw", "policy"))
        dof = 6 + len(env.body.movable)
        print(f"{env_id:32s} {dof:4d} {args.steps / env_s:8.0f} {args.steps / raw_s:8.0f} {raw_s / env_s:8.2f} "
              f"{simulated / env_s:8.1f} {simulated / raw_s:8.1f} {simulated / policy_s:12.1f}", flush=True)
        env.close()


if __name__ == "__main__":
    main()
