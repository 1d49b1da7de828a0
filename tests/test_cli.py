"""The command line: bad input gets one clear line, stdout carries only the result, Ctrl-C leaves no output."""

import fcntl
import json
import os
import pty
import shutil
import struct
import subprocess
import sys
import termios
import zipfile

import pytest

import bipeds.train.evaluate as evaluation
from bipeds import cli
from bipeds.train.agents import agent_dir

ID = "bipeds/M2D2Link-Balance-v0"
AGENT = agent_dir(ID) / "model.zip"


def fails(capfd, *argv, code=2) -> str:
    """The one line ``bipeds argv`` prints on stderr as it exits with ``code`` (and nothing on stdout)."""
    with pytest.raises(SystemExit) as exit_:
        cli.main(list(argv))
    out, err = capfd.readouterr()
    lines = [line for line in err.splitlines() if line and line != "argv[0]="]  # PyBullet's, on connecting
    assert exit_.value.code == code, err
    assert out == "" and len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture
def no_episodes(monkeypatch):
    """Fail any test that gets as far as running an episode."""
    def run_episode(*args, **kwargs):
        raise AssertionError("an episode ran")

    monkeypatch.setattr(evaluation, "run_episode", run_episode)


@pytest.mark.parametrize("command", ["eval", "run", "train"])
def test_unknown_id_names_the_nearest(capfd, command):
    line = fails(capfd, command, "bipeds/M2D2Link-Balanse-v0")
    assert line.startswith(f"bipeds {command}: argument env_id: unknown id 'bipeds/M2D2Link-Balanse-v0'; the nearest: "
                           f"'{ID}'")
    assert "`bipeds list` prints all" in line


def test_misspelled_body_names_the_nearest(capfd):
    line = fails(capfd, "gains", "m2d-2lnk")
    assert line.startswith("bipeds gains: body must be one of ['b2d-3link'")
    assert "got 'm2d-2lnk'; the nearest: 'm2d-2link'" in line


@pytest.mark.parametrize("pair, message", [
    ("mu", "--env-kwargs: expected key=value, got 'mu'"),
    ("mu=[1,", "--env-kwargs: mu=[1, is not a YAML value"),
    ("foo=1", "unexpected keyword argument 'foo'"),
    ("mu=-3", "mu must lie in [0.0, 5.0]"),
    ("mu=[0.5, 0.2]", "mu must lie in [0.0, 5.0] (a range as low <= high), got (0.5, 0.2)"),
])
def test_bad_env_kwargs_are_one_line(capfd, no_episodes, pair, message):
    assert message in fails(capfd, "eval", ID, "--episodes", "1", "--env-kwargs", pair)


def write_policy(tmp_path, kind: str) -> str:
    """A ``--policy`` argument that is not an agent for ``ID``."""
    path = tmp_path / "model.zip"
    if kind == "missing":
        return str(tmp_path / "nothing.zip")
    if kind == "folder":
        return str(tmp_path)
    if kind == "empty zip":
        zipfile.ZipFile(path, "w").close()
    elif kind == "text named .zip":
        path.write_text("not a zip")
    elif kind == "other id":
        return str(agent_dir("bipeds/M2D2Link-Drop-v0") / "model.zip")
    elif kind == "other size":
        shutil.copy(agent_dir("bipeds/M2D4Link-Balance-v0") / "model.zip", path)  # no config.yaml: no id
    return str(path)


@pytest.mark.parametrize("kind, message", [
    ("missing", "--policy: no saved agent at {path}; give reference, ppo or a saved agent's .zip"),
    ("folder", "--policy: {path} is a folder"),
    ("empty zip", "--policy: {path} is not an agent saved by stable-baselines3"),
    ("text named .zip", "--policy: {path} is not an agent saved by stable-baselines3"),
    ("other id", "--policy: {path} is an agent for bipeds/M2D2Link-Drop-v0, not for " + ID),
    ("other size", "--policy: {path} observes (14,) and acts (3,); " + ID + " observes (11,) and acts (2,)"),
])
def test_a_policy_that_is_no_agent_for_the_id_is_refused(capfd, tmp_path, no_episodes, kind, message):
    path = write_policy(tmp_path, kind)
    assert message.format(path=path) in fails(capfd, "eval", ID, "--policy", path)


@pytest.mark.parametrize("args, message", [
    (["--seed", "-1"], "argument --seed: must be an integer >= 0, got '-1'"),
    (["--episodes", "0"], "argument --episodes: must be an integer >= 1, got '0'"),
    (["--episodes", "-3"], "argument --episodes: must be an integer >= 1, got '-3'"),
    (["--json", ""], "argument --json: needs a file name, or - for stdout; got ''"),
])
def test_bad_numbers_and_names_are_usage_errors(capfd, args, message):
    assert fails(capfd, "eval", ID, *args).startswith(f"bipeds eval: {message}")


@pytest.mark.parametrize("args, message", [
    (["--seeds", "0", "0"], "--seeds must not repeat a seed, got [0, 0]"),
    (["--seeds", "0", "1", "--resume", "x.zip"], "--resume continues one run: it takes --seed, not --seeds or --ray"),
    (["--seed", "0", "--seeds", "1"], "argument --seeds: not allowed with argument --seed"),
    (["--seeds", "0", "--set", "n_envs=0"], "n_envs must be a positive integer, got 0"),
])
def test_bad_seed_runs_are_usage_errors_before_any_training(capfd, monkeypatch, args, message):
    monkeypatch.setattr("bipeds.train.training.train", lambda *args, **kwargs: pytest.fail("trained"))
    assert message in fails(capfd, "train", ID, *args)


@pytest.mark.parametrize("where, message", [
    ("file/x.json", "cannot write into {tmp}/file, a file, not a folder"),
    ("file/deeper/x.json", "cannot write into {tmp}/file/deeper (Not a directory)"),
    ("/proc/bipeds/x.json", "cannot write into /proc/bipeds"),
    ("/proc/x.json", "cannot write into /proc"),
    (".", "is a folder; give a file name"),
])
def test_an_unwritable_json_fails_before_the_evaluation(capfd, tmp_path, monkeypatch, where, message):
    (tmp_path / "file").write_text("")
    monkeypatch.setattr(evaluation, "evaluate", lambda *args, **kwargs: pytest.fail("evaluated"))
    line = fails(capfd, "eval", ID, "--json", str(tmp_path / where))
    assert line.startswith("bipeds eval: --json: ") and message.format(tmp=tmp_path) in line


@pytest.mark.parametrize("command, module, name", [
    (["run", ID], "bipeds.train.plots", "episode_media"),
    (["train", ID], "bipeds.train.training", "train"),
    (["report"], "bipeds.train.report", "write_reference_report"),
])
def test_an_unwritable_out_fails_before_the_work(capfd, tmp_path, monkeypatch, command, module, name):
    (tmp_path / "file").write_text("")
    monkeypatch.setattr(f"{module}.{name}", lambda *args, **kwargs: pytest.fail("worked"))
    line = fails(capfd, *command, "--out", str(tmp_path / "file" / "out"))
    assert line == f"bipeds {command[0]}: --out: cannot write into {tmp_path}/file/out (Not a directory)"


def run_cli(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", "bipeds.cli", *args], text=True, stdout=subprocess.PIPE, **kwargs)


def test_json_on_stdout_is_all_stdout_carries():
    gains = run_cli("gains", "m2d-2link", "--json", stderr=subprocess.PIPE)
    assert gains.returncode == 0 and json.loads(gains.stdout)["body"] == "m2d-2link"
    result = run_cli("eval", ID, "--policy", "reference", "--episodes", "2", "--json", "-", stderr=subprocess.PIPE)
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["policy"] == "reference" and [e["seed"] for e in data["episodes"]] == [0, 1]
    assert f"{ID} policy=reference: success" in result.stderr
    assert "argv[0]=" not in result.stdout + result.stderr  # PyBullet's connection line, silenced


def read_terminal(fd: int) -> str:
    """What was written to a pseudo-terminal whose other end is closed."""
    chunks = []
    try:
        while chunk := os.read(fd, 4096):
            chunks.append(chunk)
    except OSError:  # EIO: nothing more to read
        pass
    os.close(fd)
    return b"".join(chunks).decode()


def test_progress_shows_on_a_terminal_only():
    piped = run_cli("eval", ID, "--episodes", "2", stderr=subprocess.PIPE)
    assert piped.returncode == 0 and "0/2" not in piped.stderr
    main, terminal = pty.openpty()
    fcntl.ioctl(terminal, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))  # tqdm draws nothing 0 wide
    shown = run_cli("eval", ID, "--episodes", "2", stderr=terminal)
    os.close(terminal)
    assert shown.returncode == 0 and f"{ID}:   0%|" in read_terminal(main)


def test_eval_help_names_the_policies(capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["eval", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert exit_.value.code == 0
    assert ("'reference' (the thesis controller), 'ppo' (the id's shipped agent), 'random' (uniform full-scale "
            "actions) or the path of a saved agent") in text


def test_eval_runs_random_actions_the_same_in_any_number_of_processes(tmp_path):
    """--policy random draws each episode's actions from its seed: workers change nothing."""
    outputs = []
    for workers in (1, 2):
        out = tmp_path / f"random-{workers}.json"
        cli.main(["eval", "bipeds/M2D4Link-Balance-v0", "--policy", "random", "--episodes", "4",
                  "--workers", str(workers), "--json", str(out)])
        outputs.append(json.loads(out.read_text()))
    assert outputs[0]["episodes"] == outputs[1]["episodes"]
    assert outputs[0]["blow_ups"] == 0 and outputs[0]["falls"] == 4


def test_a_runtime_failure_is_one_line_and_code_1(capfd, monkeypatch):
    def evaluate(*args, **kwargs):
        raise RuntimeError("the physics server\nwent away")

    monkeypatch.setattr(evaluation, "evaluate", evaluate)
    assert fails(capfd, "eval", ID, code=1) == "bipeds eval: RuntimeError: the physics server went away"


def interrupt(*args, **kwargs):
    raise KeyboardInterrupt


def test_an_interrupted_eval_exits_130_and_writes_nothing(capfd, tmp_path, monkeypatch):
    monkeypatch.setattr(evaluation, "evaluate", interrupt)
    assert fails(capfd, "eval", ID, "--json", str(tmp_path / "eval.json"), code=130) == "bipeds eval: interrupted"
    assert list(tmp_path.iterdir()) == []


def test_an_interrupted_save_leaves_no_half_written_file(tmp_path, monkeypatch):
    result = evaluation.summarise(ID, {}, [{"seed": 0, "is_success": True, "return": 1.0, "time_to_balance": 0.5,
                                            "fell": False, "energy": 2.0, "duration": 5.0,
                                            "termination_reason": None}])
    monkeypatch.setattr(evaluation.os, "replace", interrupt)
    with pytest.raises(KeyboardInterrupt):
        evaluation.save(result, tmp_path / "eval.json")
    assert list(tmp_path.iterdir()) == []
    monkeypatch.undo()
    evaluation.save(result, tmp_path / "eval.json")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["eval.csv", "eval.json"]
    assert json.loads((tmp_path / "eval.json").read_text()) == json.loads(json.dumps(result))


def test_an_interrupted_train_exits_130(capfd, monkeypatch):
    monkeypatch.setattr("bipeds.train.training.train", interrupt)
    assert fails(capfd, "train", ID, code=130) == "bipeds train: interrupted"


def test_report_replaces_its_folder_only_when_complete(capfd, tmp_path, monkeypatch):
    old = tmp_path / "reference"
    old.mkdir()
    (old / "README.md").write_text("# the last report")

    def half_written(folder, **kwargs):
        (folder / "README.md").write_text("# half")
        raise KeyboardInterrupt

    monkeypatch.setattr("bipeds.train.report.write_reference_report", half_written)
    line = fails(capfd, "report", "--reference-only", "--out", str(tmp_path), code=130)
    assert line == "bipeds report: interrupted"
    assert [p.name for p in tmp_path.iterdir()] == ["reference"]
    assert (old / "README.md").read_text() == "# the last report"

    def complete(folder, **kwargs):
        (folder / "README.md").write_text("# new")
        return folder / "README.md"

    monkeypatch.setattr("bipeds.train.report.write_reference_report", complete)
    cli.main(["report", "--reference-only", "--out", str(tmp_path)])
    assert capfd.readouterr().out.split() == [str(old / "README.md"), str(old / "README.html")]
    assert [p.name for p in tmp_path.iterdir()] == ["reference"]
    assert sorted(p.name for p in old.iterdir()) == ["README.html", "README.md"]
    assert (old / "README.md").read_text() == "# new"


def test_report_progress_stays_quiet_off_a_terminal_and_workers_give_the_same_cells(capfd):
    """The report's cells from 2 worker processes are those of 1, and no progress bar reaches a pipe."""
    from bipeds.train.report import _table_cells, evaluate_cells

    cells = [(eid, seeds[:2], kwargs) for *_, (eid, seeds, kwargs) in _table_cells(0, 2)][:5]
    one, two = evaluate_cells(cells, 1, "cells"), evaluate_cells(cells, 2, "cells")
    assert json.dumps(one, sort_keys=True) == json.dumps(two, sort_keys=True)
    assert "cells" not in capfd.readouterr().err


def test_gains_of_a_spatial_body_print_both_planes():
    out = run_cli("gains", "b3d-8link", "--json")
    data = json.loads(out.stdout)
    assert data["planes"] == "sagittal and frontal" and len(data["K"]) == 9
    assert all(z[0] < 0 for plane in data["closed_loop_eigenvalues"].values() for z in plane)
