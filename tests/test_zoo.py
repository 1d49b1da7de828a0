"""rl-zoo3 trains, replays and films a bipeds id with the suite's hyperparameters (`bipeds zoo-config`)."""

import subprocess
import sys

import pytest
import yaml

from bipeds import cli
from bipeds.train.training import load_config
from bipeds.train.zoo import zoo_hyperparameters

ID = "bipeds/M2D2Link-Balance-v0"


def test_the_zoo_file_carries_each_ids_merged_hyperparameters(capsys):
    table = zoo_hyperparameters()
    ours = load_config("bipeds/B2D5Link-Balance-v0")
    theirs = table["bipeds/B2D5Link-Balance-v0"]
    assert theirs["n_timesteps"] == ours["total_timesteps"] == 600000 and theirs["gamma"] == ours["gamma"]
    assert theirs["policy_kwargs"] == f"dict(net_arch=[64, 64], log_std_init={ours['log_std_init']})"
    cli.main(["zoo-config"])
    assert yaml.safe_load(capsys.readouterr().out) == table


def _zoo(*args, cwd):
    done = subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def test_zoo_train_enjoy_and_record_video_run_on_an_id(tmp_path):
    pytest.importorskip("rl_zoo3", reason="rl-zoo3 is not installed (pip install -e '.[zoo]')")
    (tmp_path / "ppo.yml").write_text(yaml.safe_dump(zoo_hyperparameters()))
    _zoo("-m", "rl_zoo3.train", "--algo", "ppo", "--env", ID, "--gym-packages", "bipeds.envs", "-conf", "ppo.yml",
         "-n", "256", "--hyperparams", "n_steps:128", "batch_size:64", "n_epochs:1", "--eval-freq", "-1",
         "-f", "logs", "--seed", "0", cwd=tmp_path)
    run = tmp_path / "logs" / "ppo" / "bipeds-M2D2Link-Balance-v0_1"
    assert (run / "bipeds-M2D2Link-Balance-v0.zip").exists()
    assert (run / "bipeds-M2D2Link-Balance-v0" / "vecnormalize.pkl").exists()
    shipped_std = load_config("bipeds/M2D2Link-Balance-v0")["log_std_init"]
    assert f"log_std_init={shipped_std}" in (run / "bipeds-M2D2Link-Balance-v0" / "config.yml").read_text()  # the zoo's record
    out = _zoo("-m", "bipeds.train.zoo", "enjoy", "--algo", "ppo", "--env", ID, "-f", "logs", "--no-render",
               "-n", "200", "--deterministic", cwd=tmp_path)
    assert "Mean episode length" in out
    _zoo("-m", "bipeds.train.zoo", "record_video", "--algo", "ppo", "--env", ID, "-f", "logs", "-n", "60",
         "-o", "videos", "--deterministic", cwd=tmp_path)
    assert list((tmp_path / "videos").glob("*.mp4"))


def test_the_zoo_runner_names_its_scripts():
    done = subprocess.run([sys.executable, "-m", "bipeds.train.zoo", "plot"], capture_output=True, text=True)
    assert done.returncode == 1 and "usage: python -m bipeds.train.zoo {train,enjoy,record_video}" in done.stderr
