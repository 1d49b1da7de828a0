"""bipeds.make_vec: the async vector env steps as Gymnasium's SyncVectorEnv does, entry for entry."""

import gc
import multiprocessing

import numpy as np
import pytest

import bipeds

ENV_ID = "bipeds/M2D4Link-Balance-v0"


def assert_same_infos(a: dict, b: dict):
    assert a.keys() == b.keys()
    for key in b:
        if isinstance(b[key], dict):
            assert_same_infos(a[key], b[key])
        else:
            assert a[key].dtype == b[key].dtype, key
            np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.mark.parametrize("num_envs", [3, 4])
def test_async_steps_as_sync_does_through_autoresets(num_envs):
    polling = bipeds.make_vec(ENV_ID, num_envs, "async", workers=2)
    sync = bipeds.make_vec(ENV_ID, num_envs, "sync")
    try:
        assert polling.observation_space == sync.observation_space and polling.action_space == sync.action_space
        (obs_a, info_a), (obs_s, info_s) = polling.reset(seed=11), sync.reset(seed=11)
        np.testing.assert_array_equal(obs_a, obs_s)
        assert_same_infos(info_a, info_s)
        rng = np.random.default_rng(0)
        ends = 0
        for _ in range(240):
            actions = rng.uniform(-0.5, 0.5, sync.action_space.shape).astype(np.float32)
            *arrays_a, info_a = polling.step(actions)
            *arrays_s, info_s = sync.step(actions)
            for x, y in zip(arrays_a, arrays_s):
                assert x.dtype == y.dtype
                np.testing.assert_array_equal(x, y)
            assert_same_infos(info_a, info_s)
            ends += int(np.sum(arrays_s[2] | arrays_s[3]))
        assert ends > 0  # the envs fell and were reset on the next step, in both
    finally:
        polling.close()
        sync.close()


def test_bad_arguments_are_refused_and_leave_no_worker_behind():
    with pytest.raises(ValueError, match="mu must lie in"):
        bipeds.make_vec(ENV_ID, 2, "async", mu=-1.0)
    assert not multiprocessing.active_children()
    with pytest.raises(ValueError, match="vectorization_mode"):
        bipeds.make_vec(ENV_ID, 2, "threads")
    with pytest.raises(ValueError, match="num_envs"):
        bipeds.make_vec(ENV_ID, 0)
    with pytest.raises(ValueError, match="workers"):
        bipeds.make_vec(ENV_ID, 2, "async", workers=3)
    envs = bipeds.make_vec(ENV_ID, 2, "async", workers=2)
    try:
        with pytest.raises(ValueError, match="actions must have shape"):
            envs.step(np.zeros(3))
        envs.reset(seed=0)
        with pytest.raises(RuntimeError, match="failed in worker 1"):  # the worker's env refuses a NaN action too
            envs.step(np.array([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]], np.float32))
        with pytest.raises(ValueError, match="finite"):  # the main process's env
            envs.step(np.array([[np.nan, 0.0, 0.0], [0.0, 0.0, 0.0]], np.float32))
        assert envs.step(np.zeros((2, 3), np.float32))[0].shape == (2, 14)  # and the envs step on
    finally:
        envs.close()


def test_close_ends_the_worker_processes_and_so_does_dropping_the_env():
    envs = bipeds.make_vec(ENV_ID, 2, "async", workers=2)
    processes = list(envs._processes)
    envs.close()
    assert processes and not any(process.is_alive() for process in processes)
    envs = bipeds.make_vec(ENV_ID, 2, "async", workers=2)
    processes = list(envs._processes)
    del envs
    gc.collect()
    for process in processes:
        process.join(timeout=5)
    assert not any(process.is_alive() for process in processes)


def test_a_worker_that_dies_is_reported_not_waited_for():
    envs = bipeds.make_vec(ENV_ID, 3, "async", workers=3)
    try:
        envs.reset(seed=0)
        envs._processes[0].kill()
        envs._processes[0].join()
        with pytest.raises(RuntimeError, match="worker 1 has gone"):
            envs.step(np.zeros(envs.action_space.shape, np.float32))
        with pytest.raises(RuntimeError, match="broken"):
            envs.step(np.zeros(envs.action_space.shape, np.float32))
    finally:
        envs.close()


def test_infos_of_mixed_types_merge_as_sync_merges_them():
    """Each key takes the type of the first env that has it, across the shards as in SyncVectorEnv."""
    from gymnasium.vector import VectorEnv

    from bipeds.vector import merged_infos

    class Batch:
        num_envs = 3
        _add_info = VectorEnv._add_info

    for infos in ([{"x": 1.5}, {"x": 0}, {"x": 0.5}], [{"x": 3}, {"x": True}, {"x": 2.7}],
                  [{}, {"r": "fall", "d": {"a": np.float32(1.0)}}, {"v": np.ones(2)}], [{"o": np.float32(2.0)}, {}, {}]):
        expected: dict = {}
        for i, info in enumerate(infos):
            expected = Batch()._add_info(expected, info, i)
        assert_same_infos(merged_infos(infos), expected)
