"""PPO against the reference policy, side by side (part of ``bipeds report``).

For every id with a shipped agent: both policies on the same held-out seeds
(never used in training or its evaluations), the training budget behind the
agent, its learning curves (return and success against environment steps and
wall time) and the same response plots and image sequences as the reference
report.
"""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

from bipeds.envs.registry import registered_ids  # noqa: E402
from bipeds.train.agents import agent_dir, shipped_ids  # noqa: E402
from bipeds.train.evaluate import save  # noqa: E402
from bipeds.train.plots import episode_media  # noqa: E402
from bipeds.train.policies import policy_factory  # noqa: E402
from bipeds.train.report import evaluate_cells, mean_std, result_cells  # noqa: E402

HELD_OUT_SEED = 1000  # first held-out seed: training used 0.., its evaluations 10000..


def read_curve(path: Path) -> dict[str, list[float]]:
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {key: [float(r[key]) for r in rows] for key in rows[0]} if rows else {}


def learning_curve_plot(curve: dict, reference_success: float, title: str, path: Path) -> Path:
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharey="row")
    for column, x_key, x_label in ((0, "timesteps", "environment steps"), (1, "wall_time_s", "wall time [s]")):
        axes[0, column].plot(curve[x_key], curve["return_mean"], marker="o")
        axes[0, column].set_ylabel("evaluation return")
        axes[1, column].plot(curve[x_key], curve["success_rate"], marker="o", label="PPO")
        axes[1, column].axhline(reference_success, color="k", linestyle="--", label="reference policy")
        axes[1, column].set_ylabel("success rate")
        axes[1, column].set_xlabel(x_label)
        axes[1, column].set_ylim(-0.05, 1.05)
    axes[1, 0].legend(loc="lower right")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def economy_cells(result: dict) -> str:
    """``speed error | energy per metre`` cells: walk-type tasks only (``-`` for the others)."""
    walks = [e for e in result["episodes"] if e.get("speed_error") is not None]
    if not walks:
        return "- | -"
    errors = [e["speed_error"] for e in walks]
    per_metre = [e["energy"] / e["distance"] for e in walks if e["distance"] > 0.1]
    economy = mean_std(float(np.mean(per_metre)), float(np.std(per_metre)), 1) if per_metre else "-"
    return f"{mean_std(float(np.mean(errors)), float(np.std(errors)))} | {economy}"


def _row(eid, name, result):
    return (f"| `{eid}` | {name} | {result_cells(result)} | {mean_std(result['energy_mean'], result['energy_std'], 1)}"
            f" | {economy_cells(result)} |")


def write_comparison(out: Path = Path("reports/comparison"), episodes: int = 20, media: bool = True,
                     workers: int = 1, ray: str | None = None) -> Path:
    """Evaluate every shipped agent against the reference policy (the episodes in ``workers`` processes or as
    Ray tasks on the cluster at ``ray``; the figures do not depend on where); writes ``out/README.md``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(HELD_OUT_SEED, HELD_OUT_SEED + episodes))
    table, budget, sections = [], [], []
    agent_ids = shipped_ids()
    # every agent's and its reference's episodes in one pool of workers (a pool per evaluation cost more
    # in process starts than the episodes took)
    cells = [cell for eid in agent_ids for cell in ((eid, seeds, {}), (eid, seeds, {}, "ppo"))]
    results = evaluate_cells(cells, workers, "PPO vs reference", ray)
    for k, eid in enumerate(agent_ids):
        stem = eid.split("/")[-1]
        reference, ppo = results[2 * k], results[2 * k + 1]
        save(reference, out / "data" / f"{stem}-reference.json")
        save(ppo, out / "data" / f"{stem}-ppo.json")
        table += [_row(eid, "reference", reference), _row(eid, "PPO", ppo)]
        config = yaml.safe_load((agent_dir(eid) / "config.yaml").read_text())
        curve = read_curve(agent_dir(eid) / "learning_curve.csv")
        steps = config["hyperparameters"]["total_timesteps"]
        shipped = config.get("shipped")
        # a fine-tune (--resume) counts on from the resumed agent's steps: its first evaluation is eval_freq on
        start = int(curve["timesteps"][0]) - config["hyperparameters"]["eval_freq"] if config.get("resumed_from") and curve \
            else 0
        at = shipped["timesteps"] if isinstance(shipped, dict) else start + steps
        wall = next((w for t, w in zip(curve["timesteps"], curve["wall_time_s"]) if t >= at), float("nan"))
        success = shipped["success_rate"] if isinstance(shipped, dict) else float("nan")
        step = f"{at - start:,}" + (f" (after the resumed agent's {start:,})" if start else "")
        budget.append(f"| `{eid}` | {steps:,} | {step} | {wall:.0f} | {success:.0%} | {config['seed']} | "
                      f"`{config['command']}` |")
        section = [f"### `{eid}`", ""]
        if curve:
            plot = learning_curve_plot(curve, reference["success_rate"], f"{eid}: PPO learning curve",
                                       out / f"{stem}-learning.png")
            section += [f"![{eid} learning curve]({plot.name})", ""]
        if media:
            metrics, _ = episode_media(eid, policy_factory("ppo"), seeds[0], out, f"{stem}-ppo",
                                       f"{eid} (seed {seeds[0]}): PPO")
            outcome = "balanced" if metrics.is_success else (metrics.termination_reason or "not balanced")
            section += [f"PPO, seed {seeds[0]}: {outcome}.", "", f"![{eid} PPO image sequence]({stem}-ppo-strip.png)",
                        "", f"![{eid} PPO response]({stem}-ppo-response.png)", "",
                        f"Animation: [{stem}-ppo.gif]({stem}-ppo.gif)", ""]
        sections += section
    lines = [
        "# PPO against the reference policy", "",
        "Generated by `bipeds report` (bipeds.train.comparison); do not edit.  Both policies ran the same "
        f"{episodes} held-out seeds ({seeds[0]}-{seeds[-1]}) of each id's default (random) scenario, "
        "deterministically, through one harness (bipeds.train.evaluate).  Success = balanced and still at the "
        "end (walk: the distance at the commanded speed without a fall); interval: 95 % Wilson score; "
        "energy = sum |torque x joint speed| dt, per metre of the distance walked for the walks.", "",
        "| id | policy | success [95 % CI] | falls | time to balance [s] | return | energy [J] | "
        "speed error [m/s] | energy per metre [J/m] |",
        "|---|---|---|---|---|---|---|---|---|", *table, "",
        "## Training budget", "",
        "The agent shipped is the one that evaluated best during training (10 episodes on the training-time "
        "evaluation seeds), not necessarily the last.", "",
        "| id | steps trained | shipped agent at step | wall time to it [s] | its evaluation success | seed | "
        "command |", "|---|---|---|---|---|---|---|", *budget, "",
        "## Learning curves and one held-out episode per agent", "", *sections,
    ]
    ids = registered_ids()
    untrained = [eid for eid in ids if eid not in agent_ids]
    if untrained:
        lines.insert(2, f"No agent is shipped yet for {len(untrained)} of the {len(ids)} ids: "
                        + ", ".join(f"`{eid.split('/')[-1]}`" for eid in untrained) + ".  Train one with "
                        "`bipeds train <id> --ship`.\n")
    path = out / "README.md"
    path.write_text("\n".join(lines))
    return path
