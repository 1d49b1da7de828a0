"""Shipped PPO agents: one folder per id, made by ``bipeds train <id> --ship``.

Each folder holds ``model.zip``, ``vecnormalize.pkl`` (when trained
normalised), ``config.yaml`` (hyperparameters, seed and the exact command) and
``learning_curve.csv``.
"""

from __future__ import annotations

import shutil
from pathlib import Path

AGENTS_DIR = Path(__file__).resolve().parent
SHIPPED_FILES = ("model.zip", "vecnormalize.pkl", "config.yaml", "learning_curve.csv")


def agent_dir(env_id: str) -> Path:
    """Where the shipped agent of ``env_id`` lives (it may not exist)."""
    return AGENTS_DIR / env_id.split("/")[-1]


def shipped_ids() -> list[str]:
    """Ids with a shipped agent."""
    return sorted(f"bipeds/{p.name}" for p in AGENTS_DIR.iterdir() if (p / "model.zip").exists())


def ship(run_dir: Path, env_id: str) -> Path:
    """Copy a finished run's agent into the shipped agents."""
    target = agent_dir(env_id)
    target.mkdir(parents=True, exist_ok=True)
    for name in SHIPPED_FILES:
        if (Path(run_dir) / name).exists():
            shutil.copy2(Path(run_dir) / name, target / name)
    return target
