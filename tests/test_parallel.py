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
    assert pages[0] == pages[1] and "M2D2Link-Drop-v0` — thesis scenario (balanced" in pages[0]
    for name in ("M2D2Link-Drop-v0-strip.png", "B2D5Link-Balance-v0.gif"):
        assert (tmp_path / "workers-1" / name).read_bytes() == (tmp_path / "workers-2" / name).read_bytes()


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
