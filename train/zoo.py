"""rl-zoo3 on the suite's ids with the suite's hyperparameters.

``bipeds zoo-config`` writes ``train/hyperparams.yaml`` (the ``default`` entry merged into every
registered id's) in the zoo's hyperparameter format, for ``python -m rl_zoo3.train -conf FILE``;
``python -m bipeds.train.zoo SCRIPT ARGS`` runs the zoo's ``train``, ``enjoy`` or ``record_video``
with the ids registered (``record_video`` has no ``--gym-packages`` option).
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

from bipeds.train.training import HYPERPARAMS, PPO_KEYS, load_config

ZOO_SCRIPTS = ("train", "enjoy", "record_video")


def zoo_hyperparameters(path: Path = HYPERPARAMS) -> dict[str, dict]:
    """Every registered id's PPO hyperparameters as rl-zoo3 reads them (its ``ppo.yml`` keys)."""
    from bipeds.envs.registry import registered_ids

    out = {}
    for env_id in registered_ids():
        config = load_config(env_id, path)
        out[env_id] = {
            "n_envs": config["n_envs"], "n_timesteps": config["total_timesteps"], "policy": config["policy"],
            "normalize": "dict(norm_obs=True, norm_reward=True)" if config["normalize"] else False,
            "policy_kwargs": f"dict(net_arch={list(config['net_arch'])}, log_std_init={config['log_std_init']})",
            **{key: config[key] for key in PPO_KEYS},
        }
    return out


def main(argv: list[str] | None = None) -> None:
    """``python -m bipeds.train.zoo {train,enjoy,record_video} ARGS``: the zoo's script, ids registered."""
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] not in ZOO_SCRIPTS:
        sys.exit(f"usage: python -m bipeds.train.zoo {{{','.join(ZOO_SCRIPTS)}}} ARGS (rl-zoo3's own arguments)")
    import bipeds.envs  # noqa: F401 - registers the ids for gymnasium.make

    sys.argv = [f"rl_zoo3.{argv[0]}", *argv[1:]]
    runpy.run_module(f"rl_zoo3.{argv[0]}", run_name="__main__", alter_sys=True)


if __name__ == "__main__":
    main()
