"""Every registered id behaves as a Gymnasium environment should."""

import math

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest
from gymnasium.utils.env_checker import check_env

import bipeds
import bipeds.envs
from bipeds.baselines import reference_policy
from bipeds.envs.env import MAX_RATE
from bipeds.envs.registry import registered_ids

IDS = registered_ids()


def test_ids_follow_the_naming_scheme():
    assert "bipeds/M2D2Link-Drop-v0" in IDS and "bipeds/M2D4Link-SlopeDrop-v0" in IDS
    assert "bipeds/M2D4Link-Walk-v0" in IDS and "bipeds/M2D4Link-Incline-v1" in IDS
    assert "bipeds/M2D3Link-Stairs-v0" in IDS
    assert "bipeds/B2D7Link-Stairs-v0" in IDS and "bipeds/B2D3Link-Walk-v0" in IDS
    assert "bipeds/BF2D3Link-Balance-v0" in IDS
    spatial = ["M3D2Link", "M3D3Link", "M3D4Link", "B3D3Link", "B3D3Link10DOF", "B3D5Link", "B3D7Link", "B3D8Link",
               "B3D8Link17DOF", "B3D10Link"]
    assert all(f"bipeds/{body}-{task}-v0" in IDS for body in spatial for task in ("Drop", "Balance"))
    assert all(f"bipeds/B3D7Link-{task}-v0" in IDS for task in ("Walk", "Incline", "Stairs"))
    assert all(f"bipeds/{body}-{task}" in IDS for body in spatial[:3] for task in ("Walk-v0", "Incline-v1", "Stairs-v0"))
    assert len(IDS) == 3 * 6 + 3 * 5 + 1 + 10 * 2 + 3 + 3 * 3
    for env_id in IDS:
        walking = env_id.endswith(("Walk-v0", "Stairs-v0")) or "-Incline-" in env_id
        assert gym.spec(env_id).max_episode_steps == (1440 if walking else 600)


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_check_env(env_id):
    env = gym.make(env_id)
    try:
        check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_sb3_check_env(env_id):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(env_id)
    try:
        sb3_check_env(env.unwrapped, warn=True)
    finally:
        env.close()


def rollout(env, seed, steps=120):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    trace = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        trace.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return trace


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_trajectory(env_id):
    first, second = gym.make(env_id), gym.make(env_id)
    try:
        rollout(second, seed=99)  # a previous episode must not leak into the next
        a, b = rollout(first, seed=7), rollout(second, seed=7)
        assert len(a) == len(b)
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)
        c = rollout(first, seed=8)
        assert not np.array_equal(a[0], c[0])
    finally:
        first.close()
        second.close()


def reference_rollout(env, seed, steps):
    policy = reference_policy(env)
    obs, _ = env.reset(seed=seed)
    trace = [np.append(obs, 0.0)]
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(policy.predict(obs)[0])
        trace.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return np.array(trace)


@pytest.mark.parametrize("env_id", ["bipeds/B2D7Link-Stairs-v0", "bipeds/B2D5Link-Walk-v0"])
def test_an_episode_ending_on_the_ground_does_not_leak(env_id):
    """Contacts held at the end of an episode (PyBullet keeps them through restoreState) must not
    warm-start the next: a reused env replays a fresh one's trajectory exactly."""
    fresh, reused = gym.make(env_id), gym.make(env_id)
    try:
        reference_rollout(reused, seed=5, steps=240)  # ends standing on the ground
        np.testing.assert_array_equal(reference_rollout(fresh, 6, 120), reference_rollout(reused, 6, 120))
    finally:
        fresh.close()
        reused.close()


def zero_action_steps(env, seed, steps):
    env.reset(seed=seed)
    return np.array([env.step(np.zeros(env.action_space.shape, np.float32))[0] for _ in range(steps)])


@pytest.mark.parametrize("env_id", ["bipeds/B3D8Link-Balance-v0", "bipeds/B3D8Link17DOF-Balance-v0"])
def test_random_histories_do_not_change_the_next_episode(env_id):
    """The contact solver's order does not depend on the episodes before: after random flailing of
    different lengths, a seeded reset steps exactly as a fresh env does (PyBullet's broadphase keeps
    its pairs in an order set by its history unless they are sorted)."""
    fresh, reused = gym.make(env_id).unwrapped, gym.make(env_id).unwrapped
    try:
        expected = zero_action_steps(fresh, 123, 3)
        for history in range(8, 20):
            rng = np.random.default_rng(history)
            reused.reset(seed=history)
            for _ in range(int(rng.integers(1, 200))):
                if reused.step(rng.uniform(-0.1, 0.1, reused.action_space.shape).astype(np.float32))[2]:
                    break
            np.testing.assert_array_equal(zero_action_steps(reused, 123, 3), expected, err_msg=f"history {history}")
    finally:
        fresh.close()
        reused.close()


@pytest.mark.parametrize("env_id", ["bipeds/M2D2Link-Drop-v0", "bipeds/M2D4Link-Balance-v0"])
def test_reward_terms_sum_to_the_reward_and_lie_in_unit_interval(env_id):
    env = gym.make(env_id)
    try:
        env.reset(seed=0)
        for _ in range(50):
            _, reward, terminated, truncated, info = env.step(env.action_space.sample())
            terms = {k: v for k, v in info.items() if k.startswith("reward_")}
            assert set(terms) == {"reward_success", "reward_upright", "reward_over_support", "reward_still",
                                  "reward_effort"}
            assert sum(terms.values()) == pytest.approx(reward)
            assert 0.0 <= reward <= 1.0
            if terminated or truncated:
                break
    finally:
        env.close()


def test_balancing_reward_pays_only_for_what_success_asks():
    from bipeds.envs.posture import Posture
    from bipeds.envs.tasks import reward_terms

    standing = Posture(0.0, 0.0, 0.0, 0.0, True, None)
    hopping = Posture(0.0, 0.0, 0.0, 0.0, False, None)
    spinning = Posture(0.0, 0.0, 0.0, 2.1, True, None)  # 0.1 rad/s bound + 2 rad/s margin
    still = reward_terms(standing, np.zeros(2))
    assert still == {"upright": 1.0, "over_support": 1.0, "still": 1.0, "effort": 1.0}
    assert reward_terms(hopping, np.zeros(2))["over_support"] == 0.0
    assert reward_terms(spinning, np.zeros(2))["still"] == pytest.approx(0.1)


@pytest.mark.parametrize("early_speed, later_speed", [(0.9, 0.3), (0.5, 0.5)])
def test_walk_success_is_judged_on_arrival(early_speed, later_speed):
    """Covering the distance too fast is a failure, however slowly the body walks on afterwards
    (over the whole 12 s the mean would come back within the tolerance)."""
    from types import SimpleNamespace

    from bipeds.envs.walking import STARTUP_TIME, Walk
    from bipeds.urdf.bodies import body_parameters

    task = Walk(target_speed=0.5, distance=3.0)
    params = body_parameters("b2d-5link")
    task.bind(params)
    n = len(params.pads)

    def reading(x):
        return SimpleNamespace(com=np.array([x, 1.0]), pad_contact=np.ones(n, bool), pad_positions=np.zeros((n, 2)))

    task.start(reading(0.0))
    x, dt = 0.0, 0.01
    for k in range(1, 1201):
        time = k * dt
        if time > STARTUP_TIME:
            x += (early_speed if x < 3.0 else later_speed) * dt
        info = task.measure(reading(x), None, time)
    assert abs(x / (12.0 - STARTUP_TIME) - 0.5) < 0.125  # the whole-run mean alone would pass
    assert task.succeeded(0.0) == (early_speed == 0.5)
    assert info["speed"] == pytest.approx(early_speed, abs=0.02)


@pytest.mark.parametrize("body, task", [("m2d-3link", "balance"), ("bf2d-3link", "balance"), ("b2d-7link", "walk")])
def test_a_standing_start_rests_on_its_pads(body, task):
    """Standing starts sink the pads by their static deflection: the ground carries the weight from the
    first step.  Placed just touching, the pads carried 54-81 % of it and the body fell onto them, and
    bf2d-3link's stance foot slipped under its hold torques (it fell in 12 of 30 seeded balances)."""
    env = bipeds.make(body, task, scenario="still")
    try:
        env.reset(seed=0)
        _, _, _, _, info = env.step(np.zeros(env.action_space.shape))
        weight = env.unwrapped.body.total_mass * 9.81
        assert info["pad_forces"][:, 1].sum() == pytest.approx(weight, rel=0.05)
        assert abs(info["com_velocity"][1]) < 0.01
    finally:
        env.close()


def test_info_carries_the_physical_state():
    env = bipeds.make("m2d-4link", "balance", scenario="still")
    policy = reference_policy(env)
    try:
        obs, info = env.reset(seed=0)
        assert info["link_angles"][0] == pytest.approx(math.pi / 2)
        assert info["pad_forces"].shape == (2, 2) and info["pad_contact"].all()
        for _ in range(120):
            obs, _, _, _, info = env.step(policy.predict(obs)[0])
        weight = env.unwrapped.body.total_mass * 9.81
        assert info["pad_forces"][:, 1].sum() == pytest.approx(weight, rel=0.05)
        assert info["is_success"]
        assert set(info) >= {"com", "com_velocity", "link_rates", "torques", "time", "slope_deg", "mu"}
    finally:
        env.close()


@pytest.mark.parametrize("env_id", ["bipeds/B2D5Link-Drop-v0", "bipeds/B3D7Link-Drop-v0"])
def test_info_reads_the_centre_of_mass_velocity_of_the_state_reached(env_id):
    """Read without PyBullet's forward kinematics, the links' velocities were those it computed inside the last
    substep, before that substep's velocity update: under full-scale random actions the centre of mass's
    velocity was up to 0.7 m/s off the state the step reached.  Here it is checked against the body model's own
    kinematics of that state (the observation's joint angles and rates)."""
    from bipeds.urdf.kinematics import PlanarKinematics
    from bipeds.urdf.pinned import PinnedBody

    env = gym.make(env_id, drop_height=(2.0, 2.0))
    base = env.unwrapped
    if base.body.floating:
        pinned = PinnedBody(base.params, base.torque_joint_names)
        velocity = pinned.com_velocity
    else:
        planar = PlanarKinematics(base.params, base.body.joint_names)
        velocity = lambda q, qd: planar.center_of_mass(q, qd)[1]  # noqa: E731
    rng = np.random.default_rng(0)
    env.reset(seed=3)
    worst = 0.0
    for _ in range(12):  # in flight, the legs flailing
        *_, info = env.step(rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32))
        expected = velocity(base._reading.q, base._reading.qd)
        worst = max(worst, float(np.abs(info["com_velocity"] - expected).max()))
    env.close()
    assert worst < 1e-6


def test_a_fall_terminates_and_the_time_limit_truncates():
    env = bipeds.make("m2d-2link", "balance", scenario="still")
    try:
        env.reset(seed=0)
        terminated = truncated = False
        while not (terminated or truncated):
            _, _, terminated, truncated, info = env.step(np.array([0.2, 0.0]))
        assert terminated and not truncated and info["termination_reason"].startswith("fall")
        assert not info["is_success"]
    finally:
        env.close()
    env = bipeds.make("m2d-4link", "balance", scenario="still")
    policy = reference_policy(env)
    try:
        obs, _ = env.reset(seed=0)
        steps, terminated, truncated = 0, False, False
        while not (terminated or truncated):
            obs, _, terminated, truncated, _ = env.step(policy.predict(obs)[0])
            steps += 1
        assert truncated and not terminated and steps == 600
    finally:
        env.close()


@pytest.mark.parametrize("env_id", ["bipeds/M2D3Link-Balance-v0", "bipeds/M2D4Link-Drop-v0", "bipeds/B2D5Link-Walk-v0",
                                    "bipeds/B2D7Link-Balance-v0", "bipeds/M3D3Link-Balance-v0",
                                    "bipeds/B3D3Link10DOF-Balance-v0", "bipeds/B3D5Link-Balance-v0",
                                    "bipeds/B3D7Link-Drop-v0"])
def test_full_scale_random_actions_topple_the_body_without_a_blow_up(env_id):
    """Issue 21: uniform actions in [-1, 1] flail the limbs and the body falls; no episode ends as a
    physics blow-up, and the median one lasts the 0.3 s a standing body takes to topple.  The spatial
    bodies' joints stop at their ranges of motion (``bipeds.urdf.joint_ranges``): unlimited, 7, 19, 16
    and 12 of these four's 20 episodes blew up (median 0.17-0.23 s), a swung-out leg spinning about its axis."""
    assert np.median(_random_episode_durations(env_id, range(20))) >= 0.3


def _random_episode_durations(env_id: str, seeds) -> list[float]:
    """The duration (s) of a uniform-random episode of ``env_id`` from each seed; none may blow up."""
    env = gym.make(env_id)
    try:
        durations = []
        for seed in seeds:
            env.reset(seed=seed)
            env.action_space.seed(seed)
            steps, done = 0, False
            while not done:
                _, _, terminated, truncated, info = env.step(env.action_space.sample())
                steps, done = steps + 1, terminated or truncated
            assert not info.get("termination_reason", "").startswith("physics blow-up"), (seed, info)
            durations.append(steps * env.unwrapped.dt)
        return durations
    finally:
        env.close()


@pytest.mark.parametrize("env_id", ["bipeds/B3D8Link-Drop-v0", "bipeds/B3D8Link17DOF-Balance-v0",
                                    "bipeds/B3D10Link-Balance-v0"])
def test_the_pelvis_bodies_flail_without_a_blow_up(env_id):
    """Issue 21: uniform random actions blew the pelvis bodies up at 1/240 s (the reference report's 100
    episodes of drop and balance: b3d-8link 4 and 1, b3d-8link-17dof 2 and 3, b3d-10link 19 and 17, after a
    median 0.06 s); at their 1/480 s physics step with the speed envelope held at every physics step, none of
    these 30 does.
    b3d-10link's last a median 0.23 s, each ending with the torso tipped past the fall angle (the waist bent
    a median 0.56 rad of it)."""
    assert np.median(_random_episode_durations(env_id, range(30))) >= (0.2 if "B3D10Link" in env_id else 0.3)


def test_the_speed_envelope_holds_within_a_control_step():
    """A full-scale ankle torque held over a long control step (24 physics steps) drives the light foot no
    faster than the envelope's no-load speed; the envelope read once per control step let it reach 248 rad/s."""
    from bipeds.urdf.actuators import NO_LOAD_SPEED

    env = gym.make("bipeds/B2D7Link-Drop-v0", physics_dt=1 / 240, frame_skip=24).unwrapped
    try:
        env.reset(seed=0)
        ankle = env.torque_joint_names.index("left_ankle")
        action = np.zeros(env.action_space.shape, np.float32)
        action[ankle] = 1.0
        env.step(action)
        assert abs(env._reading.qd[env._torque_rates[ankle]]) < 1.1 * NO_LOAD_SPEED
    finally:
        env.close()


def test_the_physics_step_defaults_to_the_body_s_and_the_control_step_to_1_120_s():
    """The spatial bipeds on feet step their physics at 1/480 s, the others at 1/240 s; a ``physics_dt`` given alone
    keeps the control at 120 Hz (the registered time limits count control steps of 1/120 s)."""
    for env_id, physics_dt, frame_skip in [("bipeds/B3D10Link-Balance-v0", 1 / 480, 4),
                                           ("bipeds/B3D7Link-Balance-v0", 1 / 480, 4), ("bipeds/B3D5Link-Balance-v0", 1 / 240, 2),
                                           ("bipeds/M2D2Link-Drop-v0", 1 / 240, 2)]:
        env = gym.make(env_id).unwrapped
        assert (env.physics_dt, env.frame_skip, env.dt) == (physics_dt, frame_skip, physics_dt * frame_skip)
        env.close()
    env = gym.make("bipeds/M2D2Link-Drop-v0", physics_dt=1 / 960).unwrapped
    assert env.frame_skip == 8 and env.dt == pytest.approx(1 / 120)
    env.close()
    env = gym.make("bipeds/M2D2Link-Drop-v0", physics_dt=1 / 960, frame_skip=2).unwrapped
    assert env.dt == pytest.approx(1 / 480)
    env.close()


def test_random_actions_that_whipped_a_knee_into_a_runaway_topple_the_body():
    """Issue 21: `bipeds eval bipeds/B2D5Link-Balance-v0 --policy random --episodes 1000` blew up on seeds
    285, 871 and 964 (a knee past 300 rad/s); the actuators' speed envelope now holds them."""
    from bipeds.train.evaluate import evaluate
    from bipeds.train.policies import RandomPolicy

    result = evaluate("bipeds/B2D5Link-Balance-v0", RandomPolicy, [285, 871, 964], progress=False)
    assert result["blow_ups"] == 0 and result["falls"] == 3


def test_the_speed_envelope_takes_only_driving_torque_past_the_rated_speed():
    from bipeds.urdf.actuators import NO_LOAD_SPEED, RATED_SPEED, speed_envelope

    torques = np.array([10.0, 10.0, 10.0, -10.0, 10.0, -10.0])
    speeds = np.array([RATED_SPEED, (RATED_SPEED + NO_LOAD_SPEED) / 2, NO_LOAD_SPEED + 1, -NO_LOAD_SPEED,
                       -NO_LOAD_SPEED - 1, 2 * NO_LOAD_SPEED])
    np.testing.assert_allclose(speed_envelope(torques.tolist(), speeds.tolist()), [10.0, 5.0, 0.0, 0.0, 10.0, -10.0])


def test_physics_blow_up_ends_the_episode_with_a_reason():
    env = bipeds.make("m2d-3link", "drop", scenario="still", terminate_when_fallen=False)
    try:
        env.reset(seed=0)
        base = env.unwrapped
        base.body.set_state(np.array([0.0, 2.0, 0.0, 0.0, 0.0]), np.full(5, 2.0 * MAX_RATE))
        observation, reward, terminated, _, info = env.step(np.zeros(2))
        assert terminated and info["termination_reason"].startswith("physics blow-up") and reward == 0.0
        # the terminal observation is the state reached (Gymnasium's terminal step), not a placeholder
        reading = base._reading
        np.testing.assert_array_equal(observation, np.concatenate([reading.q, reading.qd, reading.pad_contact])
                                      .astype(np.float32))
        assert np.isfinite(observation).all() and np.abs(observation[5:10]).max() > MAX_RATE
    finally:
        env.close()


@pytest.mark.parametrize("action, error", [
    (np.zeros(3), ValueError), (np.array([np.nan, 0.0]), ValueError), (np.array([np.inf, 0.0]), ValueError),
    ("left", TypeError), (None, TypeError)])
def test_bad_actions_raise_clear_errors(action, error):
    env = bipeds.make("m2d-2link", "drop")
    try:
        env.reset(seed=0)
        with pytest.raises(error, match="action"):
            env.unwrapped.step(action)
    finally:
        env.close()


@pytest.mark.parametrize("kwargs, match", [
    ({"mu": -0.1}, "mu"), ({"slope_deg": 46.0}, "slope_deg"), ({"slope_deg": (10.0, 5.0)}, "slope_deg"),
    ({"link_masses": {"torso": -2.0}}, "link_masses"), ({"link_lengths": {"tail": 1.0}}, "link_lengths"),
    ({"scenario": "moon"}, "scenario"), ({"frame_skip": 0}, "frame_skip"), ({"physics_dt": 1.0}, "physics_dt"),
    ({"drop_height": (-1.0, 0.5)}, "drop_height"), ({"reward_weights": {"speed": 1.0}}, "reward_weights"),
    ({"render_mode": "video"}, "render_mode"), ({"mu": "high"}, "mu")])
def test_bad_keywords_raise_clear_errors(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        bipeds.make("m2d-2link", "drop", **kwargs)


def test_unknown_body_and_task_names():
    with pytest.raises(ValueError, match="body must be one of"):
        bipeds.make("m2d-9link", "drop")
    with pytest.raises(ValueError, match="task must be one of"):
        bipeds.make("m2d-2link", "fly")


def test_rgb_array_renders_headless():
    env = bipeds.make("m2d-3link", "drop", render_mode="rgb_array", width=160, height=120)
    try:
        env.reset(seed=0)
        frame = env.render()
        assert frame.shape == (120, 160, 3) and frame.dtype == np.uint8 and frame.std() > 1
    finally:
        env.close()


def test_changed_link_masses_change_the_simulated_body():
    env = bipeds.make("m2d-2link", "balance", link_masses={"torso": 4.0})
    try:
        assert env.unwrapped.body.total_mass == pytest.approx(5.05)
    finally:
        env.close()


def _connected_clients():
    return sum(p.getConnectionInfo(physicsClientId=k)["isConnected"] for k in range(64))


def _rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 2**20


def test_200_create_reset_close_cycles_leak_no_clients_or_memory():
    before = _connected_clients()
    for _ in range(20):  # warm-up: allocator pools, import caches
        env = gym.make("bipeds/M2D3Link-Drop-v0")
        env.reset(seed=0)
        env.close()
    rss = _rss_mb()
    for k in range(200):
        env = gym.make("bipeds/M2D3Link-Drop-v0")
        env.reset(seed=k)
        env.step(env.action_space.sample())
        env.close()
    assert _connected_clients() == before
    assert _rss_mb() - rss < 30.0


def test_many_resets_of_one_env_do_not_grow_memory():
    env = gym.make("bipeds/M2D4Link-Drop-v0")
    try:
        for k in range(50):
            env.reset(seed=k)
        rss = _rss_mb()
        for k in range(1000):
            env.reset(seed=k)
        assert _rss_mb() - rss < 10.0
    finally:
        env.close()


def _trajectory_digests(ids, steps=120):
    """A digest of every id's seeded rollout (observations and rewards under seeded random actions)."""
    import hashlib

    digests = {}
    for env_id in ids:
        env = gym.make(env_id)
        actions = np.random.default_rng(11).uniform(-1, 1, (steps,) + env.action_space.shape)
        digest = hashlib.sha256()
        obs, _ = env.reset(seed=11)
        digest.update(obs.tobytes())
        for action in actions:
            obs, reward, terminated, truncated, _ = env.step(action)
            digest.update(obs.tobytes() + np.float64(reward).tobytes())
            if terminated or truncated:
                break
        env.close()
        digests[env_id] = digest.hexdigest()
    return digests


def test_every_id_is_bit_exact_across_processes():
    """The same seed gives the same trajectory in a fresh interpreter as here."""
    import json
    import subprocess
    import sys

    code = ("import json, sys; sys.path.insert(0, 'tests'); import bipeds.envs; from test_envs import "
            f"_trajectory_digests; print(json.dumps(_trajectory_digests({IDS!r})))")
    child = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600,
                           cwd=str(__import__("pathlib").Path(__file__).resolve().parents[1]))
    assert child.returncode == 0, child.stderr[-2000:]
    theirs = json.loads(child.stdout.strip().splitlines()[-1])
    assert _trajectory_digests(IDS) == theirs


@pytest.mark.parametrize("body, task", [("b2d-5link", "walk"), ("m2d-2link", "walk")])
def test_a_walk_that_falls_after_arriving_does_not_succeed_when_falls_do_not_end_it(body, task):
    """With terminate_when_fallen=False the episode goes on past a fall; the walk's success asks for no
    fall, so a fall after the distance was covered takes it back (it used to stay True)."""
    from bipeds.baselines import reference_policy

    env = bipeds.make(body, task, scenario="still", terminate_when_fallen=False)
    try:
        obs, info = env.reset(seed=0)
        policy = reference_policy(env)
        for _ in range(1440):
            obs, _, _, _, info = env.step(policy.predict(obs)[0])
            if info["is_success"]:
                break
        assert info["is_success"], "the reference should cover the walk's distance"
        base = env.unwrapped
        q = base._reading.q.copy()
        q[base.body.joint_names.index("root_z")] = 0.3  # the body lying on the ground
        q[base.body.joint_names.index("root_pitch")] = 1.4
        base.body.set_state(q, np.zeros_like(q))
        _, _, terminated, _, info = env.step(np.zeros(env.action_space.shape))
        assert not terminated and not info["is_success"]
        for _ in range(60):
            _, _, _, _, info = env.step(np.zeros(env.action_space.shape))
            assert not info["is_success"]
    finally:
        env.close()


def test_making_an_env_writes_nothing_on_stdout(capfd):
    """PyBullet's C code prints ``argv[0]=`` on stdout at every connection: a user's piped output (or a
    worker's) filled with it, one line per env and per dynamics model."""
    from bipeds.baselines import reference_policy

    env = gym.make("bipeds/B3D5Link-Balance-v0")
    reference_policy(env)  # its dynamics model connects a client of its own
    env.reset(seed=0)
    env.close()
    assert "argv" not in capfd.readouterr().out
