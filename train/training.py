"""PPO training on any registered id (stable-baselines3), thin over a config.

A run folder holds ``config.yaml`` (the resolved hyperparameters and the
command), the final ``model.zip`` and ``vecnormalize.pkl``, ``best/`` (the
agent that evaluated best, with its statistics), ``evaluations.npz`` and
``learning_curve.csv`` (return and success against environment steps and wall
time), ``checkpoints/`` and TensorBoard logs under ``tb/``.
"""

from __future__ import annotations

import copy
import csv
import functools
import io
import shutil
import tarfile
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from stable_baselines3.common.callbacks import BaseCallback

from bipeds.envs.registry import current_id
from bipeds.train import kickstart

HYPERPARAMS = Path(__file__).resolve().parent / "hyperparams.yaml"
INITS = ("none", "reference")  # PPO from scratch, or kickstarted by the reference policy (bipeds.train.kickstart)
PPO_KEYS = ("learning_rate", "n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "clip_range", "ent_coef")


def load_config(env_id: str, path: Path = HYPERPARAMS, overrides: dict | None = None) -> dict:
    """``default`` merged with the id's own entry, then ``overrides`` (validated)."""
    table = yaml.safe_load(Path(path).read_text())
    if not isinstance(table, dict) or "default" not in table:
        raise ValueError(f"{path}: a hyperparameter file needs a 'default' entry")
    config = copy.deepcopy(table["default"])
    config.update(table.get(current_id(env_id)) or {})  # a deprecated id trains as its current id
    for key, value in (overrides or {}).items():
        if key not in config:
            raise ValueError(f"unknown hyperparameter {key!r}; known: {sorted(config)}")
        config[key] = value
    if config["vec_env"] not in ("dummy", "subproc"):
        raise ValueError(f"vec_env must be 'dummy' or 'subproc', got {config['vec_env']!r}")
    if config["init"] not in INITS:
        raise ValueError(f"init must be one of {INITS}, got {config['init']!r}")
    for key in ("n_envs", "total_timesteps", "n_steps", "batch_size", "eval_freq", "eval_episodes"):
        if not isinstance(config[key], int) or config[key] < 1:
            raise ValueError(f"{key} must be a positive integer, got {config[key]!r}")
    return config


class LearningCurve(BaseCallback):
    """Run after each evaluation: appends (steps, wall time, mean return,
    success rate) to ``learning_curve.csv`` and keeps the best agent so far
    (success first, then return, on the evaluation seeds) with its
    normalisation statistics in ``best/``."""

    def __init__(self, run_dir: Path, started: float):
        super().__init__()
        self.path, self.best_dir, self.started = Path(run_dir) / "learning_curve.csv", Path(run_dir) / "best", started
        selection = self.best_dir / "selection.yaml"  # a resumed run's best so far
        kept = yaml.safe_load(selection.read_text()) if selection.exists() else None
        self.best = (kept["success_rate"], kept["return_mean"]) if kept else (-1.0, -np.inf)
        if not self.path.exists():
            with open(self.path, "w", newline="") as f:
                csv.writer(f).writerow(["timesteps", "wall_time_s", "return_mean", "return_std", "success_rate"])

    def _on_step(self) -> bool:
        evaluation = self.parent
        returns = evaluation.evaluations_results[-1]
        successes = evaluation.evaluations_successes[-1] if evaluation.evaluations_successes else [np.nan]
        score = (float(np.mean(successes)), float(np.mean(returns)))
        with open(self.path, "a", newline="") as f:
            csv.writer(f).writerow([evaluation.num_timesteps, round(time.time() - self.started, 2),
                                    score[1], float(np.std(returns)), score[0]])
        if score > self.best:
            self.best = score
            self.best_dir.mkdir(exist_ok=True)
            self.model.save(self.best_dir / "model.zip")
            if self.model.get_vec_normalize_env() is not None:
                self.model.get_vec_normalize_env().save(str(self.best_dir / "vecnormalize.pkl"))
            (self.best_dir / "selection.yaml").write_text(yaml.safe_dump(
                {"timesteps": int(evaluation.num_timesteps), "success_rate": score[0], "return_mean": score[1]}))
        return True


def train(env_id: str, seed: int = 0, run_dir: Path | None = None, overrides: dict | None = None,
          config_path: Path = HYPERPARAMS, resume: Path | None = None, progress: bool = True,
          command: str = "") -> Path:
    """Train PPO on ``env_id``; returns the run folder."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    from bipeds.envs.registry import make_id

    torch.set_num_threads(1)  # 2 cores: more threads make SB3 far slower, not faster
    config = load_config(env_id, config_path, overrides)
    run_dir = Path(run_dir or Path("runs") / f"{env_id.split('/')[-1]}-seed{seed}")
    run_dir.mkdir(parents=True, exist_ok=True)
    if not (resume and Path(resume).resolve().is_relative_to(run_dir.resolve())):
        # a new run, or a fine-tune from another run's checkpoint: what an earlier run left in this folder is
        # not its own; a run resumed from its own checkpoint goes on with its curve and best agent
        for name in ("learning_curve.csv", "kickstart.yaml", "evaluations.npz"):
            (run_dir / name).unlink(missing_ok=True)
        for name in ("best", "checkpoints", "tb"):
            shutil.rmtree(run_dir / name, ignore_errors=True)
    (run_dir / "config.yaml").write_text(yaml.safe_dump(
        {"env_id": env_id, "seed": seed, "command": command, "resumed_from": str(resume) if resume else None,
         "hyperparameters": config}, sort_keys=False))

    vec_cls = SubprocVecEnv if config["vec_env"] == "subproc" else DummyVecEnv
    maker = functools.partial(make_id, env_id)  # picklable, registers the ids in subprocess workers
    env = make_vec_env(maker, n_envs=config["n_envs"], seed=seed, vec_env_cls=vec_cls)
    eval_env = make_vec_env(maker, n_envs=1, seed=seed + 10_000, vec_env_cls=DummyVecEnv)
    if config["normalize"]:
        stats = Path(resume).with_name("vecnormalize.pkl") if resume else None
        if stats is not None and stats.exists():
            env = VecNormalize.load(str(stats), env)
        else:
            env = VecNormalize(env, norm_obs=True, norm_reward=True, gamma=config["gamma"])
        eval_env = VecNormalize(eval_env, norm_obs=True, norm_reward=False, training=False)

    ppo_kwargs = {k: config[k] for k in PPO_KEYS}
    kickstarted = config["init"] == "reference" and not resume
    if resume:
        model = PPO.load(str(resume), env=env, device="cpu", tensorboard_log=str(run_dir / "tb"))
    else:
        algorithm = kickstart.kickstarted_ppo_class() if kickstarted else PPO
        model = algorithm(config["policy"], env, seed=seed, device="cpu", verbose=0,
                          tensorboard_log=str(run_dir / "tb"),
                          policy_kwargs={"net_arch": list(config["net_arch"]), "log_std_init": config["log_std_init"]},
                          **ppo_kwargs)
    if kickstarted:
        _kickstart(model, env_id, env if config["normalize"] else None, config["gamma"], seed, run_dir)

    started = time.time()
    every = max(1, config["eval_freq"] // config["n_envs"])
    evaluation = EvalCallback(eval_env, n_eval_episodes=config["eval_episodes"], eval_freq=every,
                              log_path=str(run_dir), deterministic=True, verbose=0,
                              callback_after_eval=LearningCurve(run_dir, started))
    checkpoints = CheckpointCallback(max(1, config["checkpoint_freq"] // config["n_envs"]),
                                     str(run_dir / "checkpoints"), name_prefix="ppo", save_vecnormalize=True)
    model.learn(total_timesteps=config["total_timesteps"], callback=CallbackList([evaluation, checkpoints]),
                progress_bar=progress, reset_num_timesteps=resume is None, tb_log_name="ppo")
    model.save(run_dir / "model.zip")
    if config["normalize"]:
        env.save(str(run_dir / "vecnormalize.pkl"))
    env.close()
    eval_env.close()
    return run_dir


def _kickstart(model, env_id: str, normaliser, gamma: float, seed: int, run_dir: Path) -> None:
    """Clone the reference into ``model`` before PPO (bipeds.train.kickstart); ``kickstart.yaml`` records
    the demonstrations and the cloning loss."""
    started = time.time()
    demos = kickstart.demonstrations(env_id, kickstart.DEMO_STEPS)
    if normaliser is not None:
        kickstart.start_normaliser(normaliser, demos, gamma)
        normalise, scale = normaliser.normalize_obs, normaliser.normalize_reward
    else:
        normalise = scale = np.asarray
    model.imitation = kickstart.Imitation(model, demos, normalise, gamma, scale, seed)
    loss = model.imitation.clone()
    (run_dir / "kickstart.yaml").write_text(yaml.safe_dump({
        "demonstration_steps": len(demos["actions"]), "demonstration_episodes": len(demos["success"]),
        "demonstration_success_rate": float(np.mean(demos["success"])) if len(demos["success"]) else None,
        "cloning_loss": loss, "wall_time_s": round(time.time() - started, 2)}, sort_keys=False))


def train_seeds(env_id: str, seeds, out: Path | None = None, overrides: dict | None = None,
                config_path: Path = HYPERPARAMS, command: str = "", workers: int = 1, ray: str | None = None,
                progress: bool = True) -> list[Path]:
    """One :func:`train` run per seed, in ``workers`` processes or as Ray tasks on the cluster at ``ray``
    (:mod:`bipeds.train.parallel`); each run folder is packed where it ran and unpacked here into
    ``out/<Id>-seed<S>`` (default ``runs/``), so a cluster needs no shared file system.  A run is the same
    wherever it ran: PPO is seeded, and every process steps its envs with one torch thread."""
    from bipeds.train.parallel import run_jobs

    load_config(env_id, config_path, overrides)  # a bad hyperparameter fails here, before any run starts
    jobs = [(env_id, int(seed), overrides, Path(config_path).read_text(), command) for seed in seeds]
    folders = []
    for (_, seed, *_), packed in zip(jobs, run_jobs(_train_job, jobs, workers, ray, f"training {env_id}", progress)):
        run_dir = Path(out or "runs") / f"{env_id.split('/')[-1]}-seed{seed}"
        run_dir.mkdir(parents=True, exist_ok=True)
        with tarfile.open(fileobj=io.BytesIO(packed), mode="r:gz") as archive:
            # the data filter (Python 3.10.12+) refuses links and paths out of the folder
            archive.extractall(run_dir, **({"filter": "data"} if hasattr(tarfile, "data_filter") else {}))
        folders.append(run_dir)
    return folders


def _train_job(job: tuple) -> bytes:
    """One seed's run, trained in a temporary folder and returned as a gzipped tar of it."""
    env_id, seed, overrides, config_text, command = job
    with tempfile.TemporaryDirectory(prefix="bipeds-train-") as folder:
        config_path = Path(folder) / "hyperparams.yaml"
        config_path.write_text(config_text)
        run_dir = train(env_id, seed, Path(folder) / "run", overrides, config_path, progress=False, command=command)
        packed = io.BytesIO()
        with tarfile.open(fileobj=packed, mode="w:gz") as archive:
            for path in sorted(run_dir.rglob("*")):
                archive.add(path, arcname=str(path.relative_to(run_dir)), recursive=False)
        return packed.getvalue()


def best_run(run_dirs: list[Path]) -> Path:
    """The run whose best evaluated agent did best (success, then return, as :class:`LearningCurve` ranks)."""
    def score(run_dir: Path) -> tuple[float, float]:
        selection = Path(run_dir) / "best" / "selection.yaml"
        if not selection.exists():
            return -1.0, -np.inf
        chosen = yaml.safe_load(selection.read_text())
        return float(chosen["success_rate"]), float(chosen["return_mean"])

    return max(run_dirs, key=score)
