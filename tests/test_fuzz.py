"""Fuzzed keywords and actions on every id: a valid episode or a clear ValueError / TypeError, never a crash,
a non-finite observation, a hang or a leaked PyBullet client."""

import math

import numpy as np
import pybullet as p
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import bipeds
from bipeds.envs.registry import BODY_TASKS, task_class

NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=32), st.integers(-5, 50),
                    st.floats(-2.0, 2.0), st.sampled_from([0.0, 0.5, 1.0, 2.0]))
ANYTHING = st.one_of(NUMBERS, st.tuples(NUMBERS, NUMBERS), st.booleans(), st.none(), st.text(max_size=4),
                     st.lists(NUMBERS, max_size=3))
PLAUSIBLE_NUMBER = st.one_of(st.floats(0.0, 1.0), st.tuples(st.floats(0.0, 0.3), st.floats(0.3, 0.6)))
# values of each keyword that usually construct (an episode then runs)
PLAUSIBLE = {"contact_model": st.sampled_from(["pybullet", "thesis"]), "terminate_when_fallen": st.booleans(),
             "scenario": st.sampled_from(["random", "still", "thesis"]), "frame_skip": st.integers(1, 4),
             "physics_dt": st.floats(1e-3, 0.01), "support": st.sampled_from(["double", "single"]),
             "direction": st.sampled_from(["down", "up"]), "steps": st.integers(1, 5),
             "target_speed": st.floats(0.3, 1.5), "speed_change": st.tuples(st.floats(0.0, 12.0), st.floats(0.1, 1.5))}


def _plausible(name):
    return st.tuples(st.just(name), PLAUSIBLE.get(name, PLAUSIBLE_NUMBER))


def _anything(name):
    return st.tuples(st.just(name), ANYTHING)
SHARED = ("mu", "slope_deg", "physics_dt", "frame_skip", "reset_noise_scale", "terminate_when_fallen",
          "contact_model", "scenario")
TASK_KEYWORDS = {"drop": ("drop_height", "vx_range", "vz_range"), "slope_drop": ("drop_height", "vx_range"),
                 "balance": ("push_impulse", "push_time", "support"),
                 "walk": ("target_speed", "distance", "speed_change"),
                 "stairs": ("rise", "run", "steps", "direction", "target_speed")}
STEPS = 30
CASES = [(body, task) for body, tasks in BODY_TASKS.items() for task in tasks]


def _connected_clients():
    return sum(p.getConnectionInfo(physicsClientId=k)["isConnected"] for k in range(64))


def _keywords(body, task, value):
    """Up to three of the id's keywords, each drawn by ``value`` (plausible values, or anything)."""
    names = SHARED + TASK_KEYWORDS["walk" if task_class(body, task).walks and task != "stairs" else task]
    return st.lists(st.sampled_from(names).flatmap(value), max_size=3).map(dict)


@pytest.mark.parametrize("body, task", CASES)
def test_fuzzed_keywords_and_actions_give_an_episode_or_a_clear_error(body, task):
    before = _connected_clients()
    episodes = []

    def episode(kwargs, actions, seed):
        try:
            env = bipeds.make(body, task, **kwargs)
        except (ValueError, TypeError) as error:
            assert str(error), "an error must say what is wrong"
            named = [k for k in kwargs if k in str(error)]
            assert named or "action" in str(error) or "scenario" in str(error), f"{error!r} names none of {kwargs}"
            return
        episodes.append(kwargs)
        try:
            obs, _ = env.reset(seed=seed)
            assert np.isfinite(obs).all()
            n = env.action_space.shape[0]
            for k in range(STEPS):
                action = np.resize(np.asarray(actions, np.float32), n) * (1 + k % 3)
                obs, reward, terminated, truncated, info = env.step(action)
                assert np.isfinite(obs).all() and math.isfinite(reward)
                if terminated:
                    assert info["termination_reason"]
                    break
        finally:
            env.close()

    for value in (_plausible, _anything):
        @settings(max_examples=12, deadline=None, derandomize=True, database=None,
                  suppress_health_check=[HealthCheck.too_slow])
        @given(kwargs=_keywords(body, task, value), actions=st.lists(st.floats(-3.0, 3.0), min_size=1, max_size=40),
               seed=st.integers(0, 2**31 - 1))
        def fuzz(kwargs, actions, seed):
            episode(kwargs, actions, seed)

        fuzz()
    assert len(episodes) >= 6, f"{len(episodes)} of 24 fuzzed examples constructed an env"
    assert _connected_clients() == before
