"""Episodes in worker processes or Ray tasks give the results of one process, byte for byte."""

import json

import pytest

from bipeds.baselines import reference_policy
from bipeds.envs.registry import registered_ids
from bipeds.train.evaluate import evaluate
from bipeds.train.policies import policy_factory

SEEDS = range(3, 8)


def _same(a: dict, b: dict) -> bool:
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def test_eval_in_two_workers_is_byte_identical_to_one():
    one = evaluate("bipeds/M2D3Link-Balance-v0", reference_policy, SEEDS, {"mu": 0.7}, progress=False)
    two = evaluate("bipeds/M2D3Link-Balance-v0", reference_policy, SEEDS, {"mu": 0.7}, progress=False, workers=2)
    assert _same(one, two) and len(two["episodes"]) == len(SEEDS)


def test_a_shipped_agent_evaluates_in_workers_as_in_one_process():
    factory = policy_factory("ppo")
    one = evaluate("bipeds/M2D4Link-Balance-v0", factory, range(2), progress=False)
    two = evaluate("bipeds/M2D4Link-Balance-v0", factory, range(2), progress=False, workers=2)
    assert _same(one, two)


@pytest.fixture
def local_ray():
    ray = pytest.importorskip("ray", reason="Ray is not installed (pip install -e '.[ray]')")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_eval_and_report_cells_as_ray_tasks_match_one_process(local_ray):
    from bipeds.train.report import _table_cells, evaluate_cells

    one = evaluate("bipeds/B2D5Link-Balance-v0", reference_policy, SEEDS, progress=False)
    on_ray = evaluate("bipeds/B2D5Link-Balance-v0", reference_policy, SEEDS, progress=False, ray="auto")
    assert _same(one, on_ray)
    cells = [(eid, seeds[:2], kwargs) for *_, (eid, seeds, kwargs) in _table_cells(0, 2)][:4]
    assert _same(evaluate_cells(cells, 1, "cells"), evaluate_cells(cells, 1, "cells", ray="auto"))


def test_a_quick_report_has_the_main_table_and_no_sweeps(tmp_path, monkeypatch):
    from bipeds.train import report

    monkeypatch.setattr(report, "JOBS", [("m2d-2link", "balance"), ("b2d-5link", "drop")])
    page = report.write_reference_report(tmp_path, episodes=2, media=False, workers=1, quick=True).read_text()
    assert "| `bipeds/M2D2Link-Balance-v0` | random | 2 |" in page and "| `bipeds/B2D5Link-Drop-v0` | thesis | 1 |" in page
    assert "## Limits" not in page and "## The thesis' ground model" not in page


def test_the_reports_media_in_two_workers_match_one(tmp_path, monkeypatch):
    """The filmed episodes run in worker processes; their outcomes and files do not depend on it."""
    from bipeds.train import report

    monkeypatch.setattr(report, "JOBS", [("m2d-2link", "drop"), ("b2d-5link", "balance")])
    pages = []
    for workers in (1, 2):
        out = tmp_path / f"workers-{workers}"
        text = report.write_reference_report(out, episodes=1, workers=workers, quick=True).read_text()
        pages.append(text.split("## One episode per id")[1].split("_Python")[0])
        assert (out / "M2D2Link-Drop-v0.gif").exists() and (out / "B2D5Link-Balance-v0-strip.png").exists()
        assert not list(out.glob("*-response.png"))  # a quick report's film is its strip and GIF, no plots
    assert pages[0] == pages[1] and "M2D2Link-Drop-v0` — thesis scenario (balanced" in pages[0]
    assert " response](" not in pages[0]
    for name in ("M2D2Link-Drop-v0-strip.png", "B2D5Link-Balance-v0.gif"):
        assert (tmp_path / "workers-1" / name).read_bytes() == (tmp_path / "workers-2" / name).read_bytes()


def test_the_filmed_episode_stands_for_its_table_cell(tmp_path, monkeypatch):
    """The filmed named scenario is that scenario's one table episode: the table takes it from the film (no
    second run), with the figures an unfilmed run gives."""
    from bipeds.train import report

    monkeypatch.setattr(report, "JOBS", [("m2d-2link", "drop"), ("b2d-5link", "balance")])
    ran = []
    real = report.run_jobs
    monkeypatch.setattr(report, "run_jobs", lambda job, cells, *a: ran.extend(cells) or real(job, cells, *a))
    filmed = report.write_reference_report(tmp_path / "filmed", episodes=2, workers=1, quick=True)
    assert ("bipeds/M2D2Link-Drop-v0", (0,), {"scenario": "thesis"}) not in ran
    unfilmed = report.write_reference_report(tmp_path / "unfilmed", episodes=2, media=False, workers=1, quick=True)
    assert ("bipeds/M2D2Link-Drop-v0", (0,), {"scenario": "thesis"}) in ran
    for name in ("M2D2Link-Drop-v0-thesis.json", "B2D5Link-Balance-v0-still.json", "M2D2Link-Drop-v0-random.json"):
        assert (filmed.parent / "data" / name).read_text() == (unfilmed.parent / "data" / name).read_text()
    assert filmed.read_text().split("## Balance gains")[0] == unfilmed.read_text().split("## Balance gains")[0]


def test_the_comparison_in_two_workers_matches_one_and_names_the_ids_without_an_agent(tmp_path, monkeypatch):
    from bipeds.train import comparison

    monkeypatch.setattr(comparison, "shipped_ids", lambda: ["bipeds/M2D4Link-Balance-v0"])
    pages = [comparison.write_comparison(tmp_path / str(workers), episodes=2, media=False, workers=workers)
             .read_text() for workers in (1, 2)]
    assert pages[0] == pages[1]
    assert "| `bipeds/M2D4Link-Balance-v0` | PPO |" in pages[0]
    ids = len(registered_ids())
    assert f"No agent is shipped yet for {ids - 1} of the {ids} ids: `M2D2Link-Drop-v0`" in pages[0]


def test_worker_pools_end_without_leaking_semaphores():
    """Each evaluation's pool of workers was terminated with a tqdm lock held in every worker: the
    comparison report ended on 46 resource_tracker warnings of leaked semaphores."""
    import subprocess
    import sys

    script = ("from bipeds.baselines import reference_policy\n"
              "from bipeds.train.evaluate import evaluate\n"
              "for _ in range(3):\n"
              "    evaluate('bipeds/M2D2Link-Balance-v0', reference_policy, [0, 1], progress=False, workers=2)\n")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "resource_tracker" not in run.stderr and "leaked" not in run.stderr


def test_report_cells_asking_for_the_same_episodes_run_once(monkeypatch):
    """The sweeps' default friction (mu 1.0) and downhill -5 deg cells repeated the main table's episodes
    (28 cells, 560 episodes of the reference report); such a cell now takes the first one's result."""
    from bipeds.envs.env import env_settings
    from bipeds.train import report

    assert env_settings("bipeds/M2D3Link-Drop-v0", {"mu": 1.0}) == env_settings("bipeds/M2D3Link-Drop-v0",
                                                                                 {"scenario": "random"})
    assert env_settings("bipeds/M2D3Link-Drop-v0", {"mu": 0.5}) != env_settings("bipeds/M2D3Link-Drop-v0", {})
    assert env_settings("bipeds/M2D3Link-Drop-v0", {"terminate_when_fallen": 1}) != env_settings(
        "bipeds/M2D3Link-Drop-v0", {"terminate_when_fallen": True})  # the env refuses 1 there: not the same
    assert env_settings("bipeds/B2D5Link-Walk-v0", {"speed_change": [3.0, 0.8]}) == env_settings(
        "bipeds/B2D5Link-Walk-v0", {"speed_change": (3.0, 0.8)})
    run = []
    real = report.run_jobs
    monkeypatch.setattr(report, "run_jobs", lambda job, cells, *a: run.extend(cells) or real(job, cells, *a))
    cells = [("bipeds/M2D3Link-Drop-v0", (3, 4), {"scenario": "random"}), ("bipeds/M2D3Link-Drop-v0", (3, 4), {"mu": 1.0}),
             ("bipeds/M2D3Link-Drop-v0", (3, 4), {"mu": 0.5}), ("bipeds/M2D3Link-Drop-v0", (3,), {"mu": 1.0})]
    results = report.evaluate_cells(cells, 1, "test")
    assert run == [cells[0], cells[2], cells[3]]
    separate = [evaluate(eid, reference_policy, seeds, kwargs, progress=False) for eid, seeds, kwargs in cells]
    assert all(_same(a, b) for a, b in zip(results, separate))
    assert results[1]["env_kwargs"] == {"mu": 1.0} and results[1]["episodes"] is not results[0]["episodes"]


def test_the_landing_speed_sweeps_hold_the_other_horizontal_speed_at_zero():
    """The forward-speed sweep left a spatial drop's sideways speed at its random default (+-1 m/s), so its
    spatial rows did not measure what the column says (m3d-2link 15 % at vx 0.5 m/s; 55 % with vy 0)."""
    from bipeds.envs.env import env_settings
    from bipeds.train import report

    cells = [(key, body, value, cell) for _, body, key, value, cell in report._sweep_cells(0)]
    forward = [c for c in cells if c[0] == "vx_range"]
    sideways = [c for c in cells if c[0] == "vy_range"]
    assert {body for _, body, _, _ in sideways} == {body for body in report.BODY_TASKS if report.is_spatial(body)}
    for key, body, value, (eid, _, kwargs) in forward + sideways:
        env_settings(eid, kwargs)  # every cell's keywords are its env's
        speeds = (kwargs["vx_range"], kwargs.get("vy_range", (0.0, 0.0)))
        assert speeds == (((value, value), (0.0, 0.0)) if key == "vx_range" else ((0.0, 0.0), (value, value)))
