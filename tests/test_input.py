"""Bad input gets a clear error naming the keyword, the allowed values and what was given; documented
values construct; numpy scalars are numbers; actions of the wrong kind are refused."""

import numpy as np
import pytest

import bipeds
from bipeds.baselines import reference_policy
from bipeds.urdf.actuators import TORQUE_LIMIT_WEIGHTS
from bipeds.urdf.parameters import GRAVITY, PAD_RADIUS


def _make(body, task, **kwargs):
    env = bipeds.make(body, task, **kwargs)
    env.close()
    return env


@pytest.mark.parametrize("steps", [6, 12, 20])
def test_long_flights_name_steps_run_and_speed_when_they_do_not_fit(steps):
    """steps x run beyond what the 12 s episode walks at the command: the message names all three and the fix
    (not ``distance``, which stairs do not take)."""
    with pytest.raises(ValueError, match=r"steps=.*run=.*target_speed=.*keep steps x run <= "):
        _make("b2d-7link", "stairs", steps=steps, run=2.0)


@pytest.mark.parametrize("kwargs", [{"steps": 3, "run": 0.25}, {"steps": 5, "run": 0.57}, {"steps": 9, "run": 0.3},
                                    {"steps": 12, "run": 0.5, "target_speed": 1.0},
                                    {"steps": 20, "run": 0.3, "target_speed": 1.2}])
def test_flights_that_fit_construct(kwargs):
    _make("b2d-5link", "stairs", **kwargs)


@pytest.mark.parametrize("speed", [0.1, 0.2, 0.3, 0.39, 1.5])
def test_every_documented_walking_speed_constructs_with_the_default_distance(speed):
    env = bipeds.make("b2d-7link", "walk", target_speed=speed)
    try:
        task = env.unwrapped.task
        assert task.distance == pytest.approx(min(3.0, task.reach(speed)))
    finally:
        env.close()


def test_a_distance_that_does_not_fit_names_distance_and_speed():
    with pytest.raises(ValueError, match=r"distance=5.0 m at target_speed=0.2 m/s.*distance <= 1.50"):
        _make("b2d-7link", "walk", target_speed=0.2, distance=5.0)


@pytest.mark.parametrize("kwargs, name", [
    ({"target_speed": (0.3, 0.6)}, "target_speed"), ({"distance": (1.0, 2.0)}, "distance"),
    ({"physics_dt": (0.001, 0.002)}, "physics_dt"), ({"reset_noise_scale": (0.0, 0.1)}, "reset_noise_scale")])
def test_a_range_for_a_one_number_keyword_is_refused(kwargs, name):
    with pytest.raises(TypeError, match=f"{name} takes one number"):
        _make("b2d-5link", "walk", **kwargs)


def test_a_range_for_the_stairs_rise_is_refused():
    with pytest.raises(TypeError, match="rise takes one number"):
        _make("b2d-5link", "stairs", rise=(0.05, 0.1))


def test_numpy_scalars_are_numbers():
    env = bipeds.make("b2d-5link", "incline", mu=np.float32(0.5), slope_deg=np.int64(3), target_speed=np.float64(0.5),
                      frame_skip=np.int32(2), reward_weights={"speed": np.float32(1.0)},
                      link_masses={"torso": np.float32(2.5)})
    try:
        env.reset(seed=0)
        base = env.unwrapped
        assert base.terrain.mu == pytest.approx(0.5) and base.terrain.slope_deg == pytest.approx(3.0)
        assert base.params.segment("torso").mass == pytest.approx(2.5)
    finally:
        env.close()
    _make("b2d-7link", "stairs", steps=np.int64(4))


@pytest.mark.parametrize("kwargs, error, match", [
    ({"terminate_when_fallen": "no"}, TypeError, "terminate_when_fallen must be True or False"),
    ({"terminate_when_fallen": 0}, TypeError, "terminate_when_fallen"),
    ({"reward_weights": {"upright": True}}, TypeError, r"reward_weights\['upright'\] must be a number"),
    ({"reward_weights": {"upright": "1"}}, TypeError, "reward_weights"),
    ({"reward_weights": {"upright": float("nan")}}, ValueError, "reward_weights"),
    ({"reward_weights": {"balance": 1.0}}, ValueError, "there is no term 'balance'"),
    ({"reward_weights": [1.0]}, TypeError, "reward_weights must be a mapping"),
    ({"link_masses": [2.0]}, TypeError, "link_masses must be a mapping"),
    ({"link_masses": {"torso": True}}, TypeError, "link_masses"),
    ({"link_lengths": {"leg": 0.05}}, ValueError, r"link_lengths\['leg'\] must lie in \[0.06, 100.0\], got 0.05"),
    ({"link_masses": {"leg": 0.0}}, ValueError, r"link_masses\['leg'\] must lie in \[0.01"),
    ({"link_lengths": {"extension": 0.1}}, ValueError, "there is no link 'extension'"),
    ({"torque_limits": {"knee": 10.0}}, ValueError, "there is no actuated joint 'knee'; the actuated joints are"),
    ({"torque_limits": {"hip": 0.0}}, ValueError, r"torque_limits\['hip'\] must lie in \[0.01, 10000.0\], got 0.0"),
    ({"torque_limits": 50.0}, TypeError, "torque_limits must be a mapping"),
    ({"frame_skip": 2.0}, TypeError, "frame_skip must be an integer"),
    ({"render_mode": 1}, ValueError, "render_mode must be one of"),
    ({"contact_model": None}, ValueError, "contact_model must be one of"),
    ({"scenario": 3}, ValueError, "scenario"),
    ({"mu": True}, TypeError, "mu must be a number"),
])
def test_keywords_of_the_wrong_kind_are_refused_by_name(kwargs, error, match):
    with pytest.raises(error, match=match):
        _make("m2d-2link", "drop", **kwargs)


def test_torque_limits_scale_the_action_and_the_reference_keeps_within_them():
    env = bipeds.make("b2d-5link", "balance", torque_limits={"left_knee": 20.0, "right_knee": 20.0})
    try:
        base = env.unwrapped
        knees = [base.torque_joint_names.index(n) for n in ("left_knee", "right_knee")]
        env.reset(seed=0)
        _, _, _, _, info = env.step(np.ones(env.action_space.shape, np.float32))
        np.testing.assert_allclose(info["torques"][knees], 20.0)
        hip = base.body.torque_limits[base.torque_joint_names.index("left_hip")]
        assert hip == pytest.approx(TORQUE_LIMIT_WEIGHTS * 4.0 * GRAVITY * (1.0 - PAD_RADIUS))  # derived: 4 kg, 1 m leg
        policy, (obs, _) = reference_policy(env), env.reset(seed=1)
        for _ in range(120):
            obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
            assert np.abs(info["torques"][knees]).max() <= 20.0 + 1e-9 and not terminated
    finally:
        env.close()


def test_torque_limits_are_body_weights_at_each_joints_lever_and_follow_the_body():
    """bipeds.urdf.actuators: a leg joint holds TORQUE_LIMIT_WEIGHTS body weights at its farthest pad."""
    def limits(body, **kwargs):
        env = bipeds.make(body, "balance", **kwargs)
        try:
            return dict(zip(env.unwrapped.torque_joint_names, env.unwrapped.body.torque_limits))
        finally:
            env.close()

    weight = TORQUE_LIMIT_WEIGHTS * 3.0 * GRAVITY  # Table 6.3: body 2, thigh 0.5, shank 0.5 kg
    default = limits("m2d-3link")
    assert default["hip"] == pytest.approx(weight * (1.0 - PAD_RADIUS))  # to the foot pad's centre
    assert default["knee"] == pytest.approx(weight * (0.5 - PAD_RADIUS))
    assert limits("m2d-3link", link_masses={"torso": 4.0})["hip"] == pytest.approx(default["hip"] * 5.0 / 3.0)
    assert limits("m2d-3link", link_lengths={"shank": 0.7})["knee"] == pytest.approx(weight * (0.7 - PAD_RADIUS))
    footed = limits("m2d-4link")
    assert footed["ankle"] < footed["knee"] < footed["hip"]


def test_the_smallest_links_allowed_keep_their_inertia_in_pybullet_and_step():
    env = bipeds.make("m2d-3link", "drop", link_masses={"thigh": 0.01, "shank": 0.01},
                      link_lengths={"thigh": 0.06, "shank": 0.06})
    try:
        obs, _ = env.reset(seed=0)
        base = env.unwrapped
        for link in ("thigh", "shank"):
            inertia = base._client.getDynamicsInfo(base.body.id, base.body.link_index[link])[2]
            assert min(inertia) > 0.0, f"PyBullet zeroed the inertia of {link}: {inertia}"
        obs, *_ = env.step(env.action_space.sample())
        assert np.isfinite(obs).all()
    finally:
        env.close()


@pytest.mark.parametrize("action", [np.array([True, False, True]), np.array([1 + 2j, 0.0, 0.0]), np.array(["a", "b", "c"]),
                                    "left", None, [0.0, "x", 0.0], {"hip": 1.0}])
def test_non_numeric_actions_are_refused(action):
    env = bipeds.make("m2d-3link", "drop")
    try:
        env.reset(seed=0)
        with pytest.raises(ValueError, match="action must be an array of 2 real numbers"):
            env.unwrapped.step(action)
        with pytest.raises(TypeError):
            env.unwrapped.step(action)
    finally:
        env.close()


def test_out_of_range_actions_are_clipped_as_documented():
    a, b = (bipeds.make("m2d-3link", "drop") for _ in range(2))
    try:
        a.reset(seed=4)
        b.reset(seed=4)
        big, _, _, _, info_big = a.step(np.array([5.0, -7.0]))
        unit, _, _, _, info_unit = b.step(np.array([1.0, -1.0]))
        np.testing.assert_array_equal(big, unit)
        np.testing.assert_array_equal(info_big["torques"], info_unit["torques"])
    finally:
        a.close()
        b.close()


def test_human_rendering_without_a_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="needs a display"):
        bipeds.make("m2d-2link", "drop", render_mode="human")


def test_gymnasiums_full_check_env_passes_headless():
    """check_env with its render check makes an env of every declared mode; headless, that must not open a
    GUI (which exits the interpreter): run it in a child process with no display."""
    import os
    import subprocess
    import sys

    code = ("import bipeds, gymnasium.utils.env_checker as c; env = bipeds.make('b2d-5link', 'balance'); "
            "c.check_env(env.unwrapped); print('checked', env.unwrapped.metadata['render_modes'])")
    environment = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=environment, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "checked ['rgb_array']" in done.stdout


def test_copies_are_refused_with_the_way_to_a_second_env_and_the_original_lives_on():
    import copy
    import pickle

    env = bipeds.make("m2d-3link", "balance")
    try:
        env.reset(seed=0)
        for attempt in (lambda: copy.deepcopy(env), lambda: copy.copy(env.unwrapped), lambda: pickle.dumps(env),
                        lambda: pickle.dumps(env.unwrapped)):
            with pytest.raises(TypeError, match=r"cannot be copied or pickled; make a second env with gymnasium.make"):
                attempt()
        obs, *_ = env.step(np.zeros(2))
        assert np.isfinite(obs).all()
    finally:
        env.close()


def _factory():
    return bipeds.make("m2d-3link", "balance")


def test_gymnasium_async_vector_env_and_sb3_subproc_vec_env_run_the_ids():
    import gymnasium as gym
    from stable_baselines3.common.vec_env import SubprocVecEnv

    vec = gym.vector.AsyncVectorEnv([_factory, _factory])
    try:
        obs, _ = vec.reset(seed=3)
        obs, reward, *_ = vec.step(np.zeros((2, 2)))
        assert obs.shape == (2, 11) and np.isfinite(obs).all()  # q, qd of 5 joints, 1 pad
    finally:
        vec.close()
    sb3 = SubprocVecEnv([_factory, _factory])
    try:
        sb3.seed(3)
        first = sb3.reset()
        assert first.shape == (2, 11)
        obs, *_ = sb3.step(np.zeros((2, 2)))
        assert np.isfinite(obs).all()
    finally:
        sb3.close()


def test_record_video_writes_an_episode(tmp_path):
    """Gymnasium's RecordVideo on an id (moviepy, the ``video`` extra)."""
    pytest.importorskip("moviepy")
    import gymnasium as gym
    from gymnasium.wrappers import RecordVideo

    import bipeds.envs  # noqa: F401  (registers the ids)

    env = RecordVideo(gym.make("bipeds/M2D2Link-Balance-v0", render_mode="rgb_array"), str(tmp_path),
                      episode_trigger=lambda episode: True, disable_logger=True)
    try:
        env.reset(seed=0)
        for _ in range(30):
            env.step(np.zeros(env.action_space.shape))
    finally:
        env.close()
    videos = list(tmp_path.glob("*.mp4"))
    assert videos and videos[0].stat().st_size > 1000


def test_the_default_camera_frames_the_body_on_the_ground_line_with_visible_links():
    """rgb_array: the body fills about half the frame height, stands on the ground's edge, its torso several
    pixels wide, its legs in two colours."""
    env = bipeds.make("b2d-7link", "balance", scenario="still", render_mode="rgb_array")
    try:
        env.reset(seed=0)
        image = env.render().astype(int)
    finally:
        env.close()
    height, width, _ = image.shape
    drawn = (image < 240).any(axis=2)
    ground_top = int(np.flatnonzero(drawn.mean(axis=1) > 0.9)[0])  # the first row that is all ground
    body = drawn[:ground_top]
    rows = np.flatnonzero(body.any(axis=1))
    assert 0.35 <= (rows.max() - rows.min() + 1) / height <= 0.65
    assert ground_top - rows.max() <= 3, "the feet stand on the ground's edge"
    front = ground_top + int(np.argmax(np.abs(image[ground_top:, 0] - image[-1, 0]).sum(axis=1) < 10))
    assert front - ground_top <= 12, "the ground's top face is seen edge-on: a thin band"
    assert not (np.abs(image[front:] - image[-1, 0]).sum(axis=2) > 60).any(), "no body below the ground's edge"
    torso_row = body[rows.min() + (rows.max() - rows.min()) // 4]
    assert torso_row.sum() >= 5, "the torso is drawn several pixels wide"
    red, blue = image[:ground_top, :, 0], image[:ground_top, :, 2]
    assert ((blue > red + 40) & body).sum() > 20 and ((red > blue + 40) & body).sum() > 20, "legs in two colours"
