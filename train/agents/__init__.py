"""Shipped PPO agents: one folder per id, made by ``bipeds train <id> --ship``.

Each folder holds ``model.zip``, ``vecnormalize.pkl`` (when trained
normalised), ``config.yaml`` (hyperparameters, seed, the exact command and
which evaluation selected the agent) and ``learning_curve.csv``.  The agent
shipped is the one that evaluated best during training (success, then
return, on the training-time evaluation seeds), not necessarily the last.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml

AGENTS_DIR = Path(__file__).resolve().parent


def agent_dir(env_id: str) -> Path:
    """Where the shipped agent of ``env_id`` lives (it may not exist); a deprecated id's is its current
    id's, which makes the same environment (``Incline-v0``: ``SlopeDrop-v0``)."""
    from bipeds.envs.registry import current_id

    return AGENTS_DIR / current_id(env_id).split("/")[-1]


def shipped_ids() -> list[str]:
    """Ids with a shipped agent."""
    return sorted(f"bipeds/{p.name}" for p in AGENTS_DIR.iterdir() if (p / "model.zip").exists())


def ship(run_dir: Path, env_id: str, agents: Path = AGENTS_DIR) -> Path:
    """Copy a finished run's best agent (else its final one) into the shipped agents."""
    from bipeds.envs.registry import current_id

    run_dir, target = Path(run_dir), Path(agents) / current_id(env_id).split("/")[-1]  # where agent_dir looks
    source = run_dir / "best" if (run_dir / "best" / "model.zip").exists() else run_dir
    target.mkdir(parents=True, exist_ok=True)
    for name in ("model.zip", "vecnormalize.pkl"):
        if (source / name).exists():
            shutil.copy2(source / name, target / name)
    shutil.copy2(run_dir / "learning_curve.csv", target / "learning_curve.csv")
    config = yaml.safe_load((run_dir / "config.yaml").read_text())
    selection = source / "selection.yaml"
    config["shipped"] = yaml.safe_load(selection.read_text()) if selection.exists() else "final model"
    (target / "config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    return target
