"""PPO training: a smoke run that saves, loads and predicts; config handling."""

import numpy as np
import pytest
import yaml

from bipeds.train.evaluate import evaluate
from bipeds.train.policies import load_agent
from bipeds.train.training import HYPERPARAMS, best_run, load_config, train, train_seeds

SMOKE = {"total_timesteps": 256, "n_steps": 128, "batch_size": 64, "n_epochs": 2, "eval_freq": 128,
         "eval_episodes": 1, "checkpoint_freq": 128, "n_envs": 2}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    return train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path_factory.mktemp("run"), overrides=SMOKE,
                 progress=False, command="pytest smoke")


def test_run_folder_holds_config_model_statistics_and_logs(run_dir):
    names = {p.name for p in run_dir.iterdir()}
    assert {"config.yaml", "model.zip", "vecnormalize.pkl", "learning_curve.csv", "evaluations.npz",
            "checkpoints", "tb"} <= names
    config = yaml.safe_load((run_dir / "config.yaml").read_text())
    assert config["seed"] == 3 and config["hyperparameters"]["total_timesteps"] == 256
    assert config["command"] == "pytest smoke"
    assert len((run_dir / "learning_curve.csv").read_text().splitlines()) >= 2
    assert any(p.suffix == ".zip" for p in (run_dir / "checkpoints").iterdir())


def test_loaded_agent_predicts_like_the_saved_one(run_dir):
    from stable_baselines3 import PPO

    agent = load_agent(run_dir / "model.zip")
    again = load_agent(run_dir / "model.zip")
    obs = np.random.default_rng(0).normal(size=(5, 11)).astype(np.float32)
    np.testing.assert_array_equal(agent.predict(obs)[0], again.predict(obs)[0])
    raw = PPO.load(run_dir / "model.zip", device="cpu")
    normalised = agent.normaliser.normalize_obs(obs)
    np.testing.assert_array_equal(agent.predict(obs)[0], raw.predict(normalised, deterministic=True)[0])


def test_harness_gives_identical_metrics_for_an_agent(run_dir):
    agent = load_agent(run_dir / "model.zip")
    first = evaluate("bipeds/M2D2Link-Balance-v0", lambda env: agent, [7, 8], progress=False)
    second = evaluate("bipeds/M2D2Link-Balance-v0", lambda env: agent, [7, 8], progress=False)
    assert first == second


def test_resume_continues_from_a_checkpoint(run_dir, tmp_path):
    checkpoint = sorted((run_dir / "checkpoints").glob("ppo_*_steps.zip"))[-1]
    resumed = train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path, overrides={**SMOKE, "total_timesteps": 128},
                    resume=checkpoint, progress=False)
    assert (resumed / "model.zip").exists()
    assert yaml.safe_load((resumed / "config.yaml").read_text())["resumed_from"] == str(checkpoint)


def test_a_new_run_in_a_used_folder_starts_its_own_learning_curve(tmp_path):
    """A second run into the same folder (same id and seed, not resumed) appended its evaluations to the first
    run's curve, and the shipped agent carried both."""
    def curve(run):  # every column but the wall time
        rows = (run / "learning_curve.csv").read_text().splitlines()
        return [row.split(",")[:1] + row.split(",")[2:] for row in rows]

    first = curve(train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path, overrides=SMOKE, progress=False))
    again = curve(train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path, overrides=SMOKE, progress=False))
    assert len(first) >= 2 and again == first  # same seed, same run, recorded once


def test_a_fine_tune_into_a_used_folder_starts_its_own_learning_curve(run_dir, tmp_path):
    """A run resumed from another run's checkpoint (a fine-tune, as the stairs agents from the walks) into a
    folder an earlier run had used appended its evaluations to that run's curve; a run resumed from its own
    checkpoint goes on with its curve."""
    def steps(run):
        return [row.split(",")[0] for row in (run / "learning_curve.csv").read_text().splitlines()[1:]]

    used = train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path, overrides=SMOKE, progress=False)
    earlier = steps(used)
    checkpoint = max((run_dir / "checkpoints").glob("ppo_*_steps.zip"), key=lambda p: int(p.stem.split("_")[1]))
    tuned = steps(train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path, resume=checkpoint, progress=False,
                        overrides={**SMOKE, "total_timesteps": 128}))
    assert earlier and tuned and min(map(int, tuned)) > max(map(int, earlier))  # its own rows alone
    own = max((tmp_path / "checkpoints").glob("ppo_*_steps.zip"), key=lambda p: int(p.stem.split("_")[1]))
    continued = steps(train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path, resume=own, progress=False,
                            overrides={**SMOKE, "total_timesteps": 128}))
    assert continued[: len(tuned)] == tuned and len(continued) > len(tuned), (earlier, tuned, continued)


def test_a_resumed_run_keeps_its_best_agent_until_one_evaluates_better(run_dir):
    """A run resumed from its own checkpoint started its best-so-far afresh, so its first evaluation replaced
    the best agent it had kept, however it scored."""
    from bipeds.train.training import LearningCurve

    kept = yaml.safe_load((run_dir / "best" / "selection.yaml").read_text())
    assert LearningCurve(run_dir, 0.0).best == (kept["success_rate"], kept["return_mean"])


def test_a_deprecated_ids_agent_ships_where_its_current_id_looks(run_dir, tmp_path):
    from bipeds.train.agents import ship

    target = ship(run_dir, "bipeds/M2D3Link-Incline-v0", agents=tmp_path)
    assert target == tmp_path / "M2D3Link-SlopeDrop-v0"
    table = yaml.safe_load(HYPERPARAMS.read_text())
    table["bipeds/M2D3Link-SlopeDrop-v0"] = {"learning_rate": 1e-4}
    (tmp_path / "hyperparams.yaml").write_text(yaml.safe_dump(table))
    assert load_config("bipeds/M2D3Link-Incline-v0", tmp_path / "hyperparams.yaml")["learning_rate"] == 1e-4


def test_config_merges_default_and_rejects_unknown_keys():
    config = load_config("bipeds/M2D3Link-Drop-v0", overrides={"learning_rate": 1e-3})
    assert config["learning_rate"] == 1e-3 and config["n_envs"] == 2
    with pytest.raises(ValueError, match="unknown hyperparameter"):
        load_config("bipeds/M2D3Link-Drop-v0", overrides={"learning_rat": 1e-3})
    with pytest.raises(ValueError, match="n_envs"):
        load_config("bipeds/M2D3Link-Drop-v0", overrides={"n_envs": 0})


def test_ship_copies_the_best_evaluated_agent(run_dir, tmp_path):
    from bipeds.train.agents import ship

    target = ship(run_dir, "bipeds/M2D2Link-Balance-v0", agents=tmp_path)
    assert {p.name for p in target.iterdir()} == {"model.zip", "vecnormalize.pkl", "config.yaml", "learning_curve.csv"}
    config = yaml.safe_load((target / "config.yaml").read_text())
    assert config["command"] == "pytest smoke" and config["shipped"]["timesteps"] in (128, 256)
    assert (target / "model.zip").read_bytes() == (run_dir / "best" / "model.zip").read_bytes()


def _weights(run_dir):
    from stable_baselines3 import PPO

    return {k: v.numpy() for k, v in PPO.load(run_dir / "model.zip", device="cpu").policy.state_dict().items()}


def _same_runs(first, second):
    for a, b in zip(first, second):
        assert a.name == b.name and {p.name for p in a.iterdir()} == {p.name for p in b.iterdir()}
        wa, wb = _weights(a), _weights(b)
        assert all(np.array_equal(wa[k], wb[k]) for k in wa)
        assert (a / "learning_curve.csv").read_text().splitlines()[1].split(",")[2] == \
            (b / "learning_curve.csv").read_text().splitlines()[1].split(",")[2]  # the evaluated return


@pytest.fixture(scope="module")
def one_process_seeds(tmp_path_factory):
    return train_seeds("bipeds/M2D2Link-Balance-v0", [0, 1], tmp_path_factory.mktemp("seeds"), SMOKE, progress=False)


def test_seeds_train_in_worker_processes_as_in_one(one_process_seeds, tmp_path):
    assert [p.name for p in one_process_seeds] == ["M2D2Link-Balance-v0-seed0", "M2D2Link-Balance-v0-seed1"]
    assert {"config.yaml", "model.zip", "vecnormalize.pkl", "learning_curve.csv", "best"} <= \
        {p.name for p in one_process_seeds[0].iterdir()}
    assert not np.array_equal(*(_weights(p)["action_net.weight"] for p in one_process_seeds))  # two seeds differ
    _same_runs(one_process_seeds, train_seeds("bipeds/M2D2Link-Balance-v0", [0, 1], tmp_path, SMOKE, workers=2,
                                              progress=False))
    assert best_run(one_process_seeds) in one_process_seeds


def test_seeds_train_as_ray_tasks_as_in_one_process(one_process_seeds, tmp_path):
    ray = pytest.importorskip("ray", reason="Ray is not installed (pip install -e '.[ray]')")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        on_ray = train_seeds("bipeds/M2D2Link-Balance-v0", [0, 1], tmp_path, SMOKE, ray="auto", progress=False)
    finally:
        ray.shutdown()
    _same_runs(one_process_seeds, on_ray)


def test_kickstart_records_the_reference_actions_it_executes_with_noise():
    import gymnasium as gym

    from bipeds.baselines import reference_policy
    from bipeds.train import kickstart

    demos = kickstart.demonstrations("bipeds/M2D2Link-Balance-v0", steps=50, seed=7, noise=0.0)
    env = gym.make("bipeds/M2D2Link-Balance-v0")
    try:
        policy = reference_policy(env)
        observation, _ = env.reset(seed=7)
        for k in range(50):
            action = policy.predict(observation)[0]
            np.testing.assert_allclose(demos["observations"][k], observation)
            np.testing.assert_allclose(demos["actions"][k], np.clip(action, -1, 1))
            observation, *_ = env.step(action)
    finally:
        env.close()
    noisy = kickstart.demonstrations("bipeds/M2D2Link-Balance-v0", steps=50, seed=7, noise=0.05)
    assert not np.allclose(noisy["observations"][10:], demos["observations"][10:])  # the noise moves the states


def test_kickstart_returns_and_decay():
    from bipeds.train.kickstart import IMITATION_DECAY, discounted_returns, imitation_weight

    returns = discounted_returns(np.array([1.0, 1.0, 1.0, 2.0]), np.array([False, False, True, True]), 0.5)
    np.testing.assert_allclose(returns, [1.75, 1.5, 1.0, 2.0])
    assert imitation_weight(0.0) == 1.0 and imitation_weight(IMITATION_DECAY / 2) == 0.5
    assert imitation_weight(IMITATION_DECAY) == 0.0 and imitation_weight(1.0) == 0.0
    with pytest.raises(ValueError, match="init must be one of"):
        load_config("bipeds/M2D3Link-Drop-v0", overrides={"init": "expert"})


def test_kickstarted_run_clones_then_trains_and_loads(tmp_path, monkeypatch):
    from bipeds.train import kickstart

    monkeypatch.setattr(kickstart, "DEMO_STEPS", 700)  # one whole reference episode (600 steps) and a part
    monkeypatch.setattr(kickstart, "BC_EPOCHS", 2)
    run = train("bipeds/M2D2Link-Balance-v0", seed=3, run_dir=tmp_path, overrides={**SMOKE, "init": "reference"},
                progress=False, command="pytest kickstart")
    record = yaml.safe_load((run / "kickstart.yaml").read_text())
    assert record["demonstration_steps"] == 700 and record["demonstration_episodes"] == 1
    assert record["demonstration_success_rate"] == 1.0 and np.isfinite(record["cloning_loss"])
    assert yaml.safe_load((run / "config.yaml").read_text())["hyperparameters"]["init"] == "reference"
    agent = load_agent(run / "model.zip")
    assert agent.predict(np.zeros(11, np.float32))[0].shape == (2,)
