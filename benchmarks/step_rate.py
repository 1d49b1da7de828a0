"""Environment steps per second: each registered id, the same stepping done raw in
PyBullet (with and without the state queries an env must make), and
Gymnasium's MuJoCo Walker2d-v5, measured side by side.

    python benchmarks/step_rate.py [--steps 20000] [--match M2D3Link]

The raw loop steps the same world with only what any PyBullet env must do per
control step: set the joint torques before each of the ``frame_skip`` physics
steps (PyBullet clears them after every step) and read the joint states
once.  Prints steps/s, the ratios env / raw and env / Walker2d-v5, the
"reads cap": raw with the queries / raw, the most any env that reads the
state can reach, and "minimal": a Gymnasium env doing only the raw loop's
calls (no contacts, centre of mass, reward or info) / raw, the most any
Python env can reach.  Walker2d-v5 is also stepped raw (``mj_step`` over its
``frame_skip``, one state read per step), so its own env / raw ratio stands
beside the bipeds' ones.  "thesis pads" is the env on the thesis' ground model
(``contact_model="thesis"``, its pad forces solved in Python every physics
step) and "pads/env" its rate over the default env's.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
import pybullet as p

import bipeds.envs  # noqa: F401
from bipeds.envs.registry import registered_ids
from bipeds.urdf.parameters import EXTENSION_FORCE


def held_extensions(body) -> dict:
    """Position-servo arguments holding the body's extensions at their nominal stroke (the env's zero action)."""
    n = len(body.servo_joints)
    return dict(targetPositions=[0.0] * n, forces=[EXTENSION_FORCE] * n, positionGains=[1.0] * n,
                velocityGains=[1.0] * n)


def env_rate(env_id: str, steps: int, unwrapped: bool = False, **kwargs) -> tuple[float, list[int]]:
    """Steps/s of the env made with ``kwargs`` (through ``gym.make``'s wrappers unless ``unwrapped``)
    and the step indices at which it reset."""
    env = gym.make(env_id, **kwargs)
    target = env.unwrapped if unwrapped else env
    actions = np.random.default_rng(0).uniform(-0.05, 0.05, (steps, *env.action_space.shape)).astype(np.float32)
    resets = []
    target.reset(seed=0)
    start = time.perf_counter()
    for k in range(steps):
        _, _, terminated, truncated, _ = target.step(actions[k])
        if terminated or truncated:
            target.reset(seed=0)
            resets.append(k)
    rate = steps / (time.perf_counter() - start)
    env.close()
    return rate, resets


def raw_rate(env_id: str, steps: int, resets: list[int], reads: bool = False) -> float:
    """The same world (the env's own client, ground, body, pad compliance and
    initial state) stepped with bare PyBullet calls: torques before each of the
    ``frame_skip`` physics steps, one joint-state read per control step, and a
    ``restoreState`` wherever the env reset.  ``reads``: also the two other
    PyBullet queries the env makes per step (link states with velocities, for
    the centre of mass and the pads; contact points, for the ground forces), so
    the rate is the ceiling of any env that reports that state."""
    env = gym.make(env_id).unwrapped
    env.reset(seed=0)
    client, body = env._client, env.body
    start_state = client.saveState()
    scale = body.torque_limits
    actions = np.random.default_rng(0).uniform(-0.05, 0.05, (steps, len(scale))) * scale
    reset_at = set(resets)
    servos = held_extensions(body)
    start = time.perf_counter()
    for k in range(steps):
        torques = actions[k].tolist()
        if body.servo_joints:  # the extensions held at their nominal stroke, as the env's zero action does
            client.setJointMotorControlArray(body.id, body.servo_joints, p.POSITION_CONTROL, **servos)
        for _ in range(env.frame_skip):
            client.setJointMotorControlArray(body.id, body.torque_joints, p.TORQUE_CONTROL, forces=torques)
            client.stepSimulation()
        client.getJointStates(body.id, body.movable)
        if reads:
            client.getLinkStates(body.id, body._read_links, computeLinkVelocity=1, computeForwardKinematics=1)
            client.getContactPoints(bodyA=body.id, bodyB=env.ground)
        if k in reset_at:
            client.restoreState(start_state)
    rate = steps / (time.perf_counter() - start)
    env.close()
    return rate


class MinimalEnv(gym.Env):
    """The raw loop's calls in a Gymnasium env: clip the action, hold the extensions, set the torques before
    each physics step, read the joint states, return them.  No contacts, centre of mass, reward or info: its
    rate over the raw loop's is the ceiling of any env written in Python on these bodies."""

    def __init__(self, env):
        self._client, self._body, self._frame_skip = env._client._client, env.body, env.frame_skip
        self.action_space, self.observation_space = env.action_space, env.observation_space
        self._servos = held_extensions(env.body)

    def step(self, action):
        body, client = self._body, self._client
        torques = (np.clip(action, -1.0, 1.0)[: len(body.torque_joints)] * body.torque_limits).tolist()
        if body.servo_joints:
            p.setJointMotorControlArray(body.id, body.servo_joints, p.POSITION_CONTROL, physicsClientId=client,
                                        **self._servos)
        for _ in range(self._frame_skip):
            p.setJointMotorControlArray(body.id, body.torque_joints, p.TORQUE_CONTROL, forces=torques,
                                        physicsClientId=client)
            p.stepSimulation(physicsClientId=client)
        states = p.getJointStates(body.id, body.movable, physicsClientId=client)
        return np.array([s[0] for s in states] + [s[1] for s in states], np.float32), 0.0, False, False, {}


def minimal_rate(env_id: str, steps: int, resets: list[int]) -> float:
    """Steps/s of :class:`MinimalEnv` on the env's world, restored wherever the env reset."""
    env = gym.make(env_id).unwrapped
    env.reset(seed=0)
    start_state = env._client.saveState()
    minimal = MinimalEnv(env)
    actions = np.random.default_rng(0).uniform(-0.05, 0.05, (steps, *env.action_space.shape)).astype(np.float32)
    reset_at = set(resets)
    start = time.perf_counter()
    for k in range(steps):
        minimal.step(actions[k])
        if k in reset_at:
            env._client.restoreState(start_state)
    rate = steps / (time.perf_counter() - start)
    env.close()
    return rate


def walker_rates(steps: int) -> tuple[float, float] | None:
    """Steps/s of Walker2d-v5 through ``gym.make``, and of its raw MuJoCo loop: ``mj_step`` over the
    env's ``frame_skip`` with the same actions, one state read per step, a reset where it falls."""
    try:
        import mujoco

        env = gym.make("Walker2d-v5")
    except Exception as error:  # mujoco not installed
        print(f"Walker2d-v5 unavailable: {error}")
        return None
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps, *env.action_space.shape)).astype(np.float32)
    env.reset(seed=0)
    start = time.perf_counter()
    for k in range(steps):
        _, _, terminated, truncated, _ = env.step(actions[k])
        if terminated or truncated:
            env.reset()
    rate = steps / (time.perf_counter() - start)
    walker = env.unwrapped
    model, data = walker.model, walker.data
    mujoco.mj_resetData(model, data)
    start = time.perf_counter()
    for k in range(steps):
        data.ctrl[:] = actions[k]
        mujoco.mj_step(model, data, nstep=walker.frame_skip)
        np.concatenate([data.qpos, data.qvel])
        if not walker.is_healthy:  # fell: as the env would, start again
            mujoco.mj_resetData(model, data)
    raw = steps / (time.perf_counter() - start)
    env.close()
    return rate, raw


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--match", default="", help="only the ids containing this text, e.g. M2D3Link")
    args = parser.parse_args()
    rates = walker_rates(args.steps)
    walker = rates[0] if rates else None
    if rates:
        print(f"{'Walker2d-v5 (MuJoCo, gym.make)':40s} {rates[0]:9.0f} steps/s; its raw mj_step loop "
              f"{rates[1]:.0f} steps/s, env/raw {rates[0] / rates[1]:.2f}")
    print(f"{'id':32s} {'env':>9s} {'unwrapped':>10s} {'raw':>9s} {'raw+reads':>10s} {'env/raw':>8s} "
          f"{'unwr/raw':>9s} {'reads cap':>9s} {'minimal':>8s} {'env/walker':>10s} {'thesis pads':>11s} {'pads/env':>8s}")
    for env_id in (i for i in registered_ids() if args.match in i):
        env, resets = env_rate(env_id, args.steps)
        bare, _ = env_rate(env_id, args.steps, unwrapped=True)
        raw = raw_rate(env_id, args.steps, resets)
        read = raw_rate(env_id, args.steps, resets, reads=True)
        least = minimal_rate(env_id, args.steps, resets)
        pads, _ = env_rate(env_id, args.steps, contact_model="thesis")
        versus = f"{env / walker:10.2f}" if walker else f"{'-':>10s}"
        print(f"{env_id:32s} {env:9.0f} {bare:10.0f} {raw:9.0f} {read:10.0f} {env / raw:8.2f} "
              f"{bare / raw:9.2f} {read / raw:9.2f} {least / raw:8.2f} {versus} {pads:11.0f} {pads / env:8.2f}")


if __name__ == "__main__":
    main()
