"""The evaluation harness and the command line."""

import json
import subprocess
import sys

import numpy as np

from bipeds.baselines import reference_policy
from bipeds.train.evaluate import evaluate, wilson_interval


def test_same_seeds_same_metrics():
    first = evaluate("bipeds/M2D2Link-Drop-v0", reference_policy, [3, 4], progress=False)
    second = evaluate("bipeds/M2D2Link-Drop-v0", reference_policy, [3, 4], progress=False)
    assert first == second
    episode = first["episodes"][0]
    assert {"seed", "is_success", "return", "length", "time_to_balance", "energy", "peak_torque",
            "final_posture_error", "distance", "mean_speed", "cost_of_transport", "fell"} <= set(episode)
    assert episode["energy"] > 0 and episode["peak_torque"] > 0


def test_wilson_interval():
    low, high = wilson_interval(20, 20)
    assert high == 1.0 and 0.8 < low < 0.9
    assert wilson_interval(0, 10)[0] == 0.0


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "bipeds.cli", *args], capture_output=True, text=True)


def test_cli_list_and_eval(tmp_path):
    listing = run_cli("list")
    assert listing.returncode == 0 and "bipeds/M2D3Link-SlopeDrop-v0" in listing.stdout
    out = tmp_path / "eval.json"
    result = run_cli("eval", "bipeds/M2D4Link-Balance-v0", "--policy", "reference", "--episodes", "2",
                     "--seed", "5", "--env-kwargs", "mu=0.8", "push_impulse=[0.1, 0.2]", "--json", str(out))
    assert result.returncode == 0, result.stderr
    data = json.loads(out.read_text())
    assert data["env_id"] == "bipeds/M2D4Link-Balance-v0" and data["policy"] == "reference"
    assert data["env_kwargs"] == {"mu": 0.8, "push_impulse": [0.1, 0.2]}
    assert [e["seed"] for e in data["episodes"]] == [5, 6] and data["success_rate"] == 1.0
    assert out.with_suffix(".csv").exists()


def test_cli_reports_bad_arguments_clearly():
    result = run_cli("eval", "bipeds/M2D2Link-Drop-v0", "--episodes", "1", "--env-kwargs", "mu=-3")
    assert result.returncode == 2 and "mu must lie in" in result.stderr
    result = run_cli("gains", "m2d-7link")
    assert result.returncode == 2 and "body must be one of" in result.stderr


def test_cli_run_writes_plots_and_gif(tmp_path):
    result = run_cli("run", "bipeds/M2D2Link-Balance-v0", "--env-kwargs", "scenario=still", "--out", str(tmp_path),
                     "--frame-every", "60")
    assert result.returncode == 0, result.stderr
    names = {p.name for p in tmp_path.iterdir()}
    assert names == {"M2D2Link-Balance-v0-response.png", "M2D2Link-Balance-v0-strip.png", "M2D2Link-Balance-v0.gif"}
    assert np.all([p.stat().st_size > 1000 for p in tmp_path.iterdir()])


def test_the_gif_plays_at_the_frames_rate(tmp_path):
    """Each frame shows for 1 / fps (imageio's mimsave took the duration in ms and wrote none), and the
    frames keep their colours on the GIF's one palette."""
    from PIL import Image

    from bipeds.train.plots import gif

    rng = np.random.default_rng(0)
    colours = rng.integers(0, 256, (4, 3))
    frames = [np.tile(colours[k % 4], (12, 16, 1)).astype(np.uint8) for k in range(9)]
    frames[4][:6] = colours[1]  # a frame of two colours
    with Image.open(gif(frames, tmp_path / "a.gif", fps=20.0)) as image:
        assert image.n_frames == 9 and image.info["duration"] == 50 and image.info["loop"] == 0
        for k in range(9):
            image.seek(k)
            assert np.array_equal(np.asarray(image.convert("RGB")), frames[k])


def test_cli_evaluates_a_shipped_agent(tmp_path):
    from bipeds.envs.registry import registered_ids
    from bipeds.train.agents import shipped_ids

    assert "bipeds/M2D2Link-Balance-v0" in shipped_ids()
    out = tmp_path / "ppo.json"
    result = run_cli("eval", "bipeds/M2D2Link-Balance-v0", "--policy", "ppo", "--episodes", "2", "--seed", "1000",
                     "--json", str(out))
    assert result.returncode == 0, result.stderr
    data = json.loads(out.read_text())
    assert data["policy"] == "ppo" and len(data["episodes"]) == 2
    assert {"seed", "is_success", "return", "length"} <= set(data["episodes"][0])
    without = next(i for i in registered_ids() if i not in shipped_ids())
    missing = run_cli("eval", without, "--policy", "ppo", "--episodes", "1")
    assert missing.returncode == 2 and "no shipped agent" in missing.stderr


def test_comparison_gives_speed_error_and_energy_per_metre_for_walks_only():
    from bipeds.train.comparison import economy_cells

    walk = {"episodes": [{"speed_error": 0.02, "energy": 80.0, "distance": 4.0},
                         {"speed_error": 0.04, "energy": 120.0, "distance": 4.0}]}
    assert economy_cells(walk) == "0.03 ± 0.01 | 25.0 ± 5.0"
    assert economy_cells({"episodes": [{"speed_error": None, "energy": 3.0, "distance": 0.0}]}) == "- | -"


def test_a_deprecated_id_evaluates_its_current_ids_shipped_agent():
    """``--policy ppo`` on a monoped's Incline-v0 (the drop onto a slope, now SlopeDrop-v0) said it had no
    shipped agent, though the same environment has one under its current id."""
    import warnings

    from bipeds.train.agents import agent_dir
    from bipeds.train.policies import policy_factory

    assert agent_dir("bipeds/M2D3Link-Incline-v0") == agent_dir("bipeds/M2D3Link-SlopeDrop-v0")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        old = evaluate("bipeds/M2D3Link-Incline-v0", policy_factory("ppo"), [1000], progress=False)
    new = evaluate("bipeds/M2D3Link-SlopeDrop-v0", policy_factory("ppo"), [1000], progress=False)
    assert old["episodes"] == new["episodes"]


def test_a_walk_along_a_heading_measures_its_distance_and_cost_of_transport_along_it():
    """The harness measured a walk's distance as the centre of mass's x travel, so a spatial hop along
    heading 90 deg (along +y) reported 0.00 m and no cost of transport, though it covered its distance."""
    result = evaluate("bipeds/M3D2Link-Walk-v0", reference_policy, [0], {"heading_deg": 90.0, "distance": 2.0},
                      progress=False)
    episode = result["episodes"][0]
    assert episode["is_success"]
    assert 2.0 <= episode["distance"] <= 8.0
    assert episode["mean_speed"] > 0.3 and episode["cost_of_transport"] is not None
