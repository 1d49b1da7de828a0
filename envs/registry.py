"""The body x task table, the ``bipeds/<Body>-<Task>-v0`` ids and ``make``.

Body names are the thesis' program names (Appendix C) in CamelCase
(``m2d-2link`` -> ``M2D2Link``), task names capitalised (``drop`` -> ``Drop``).
The time limit is ``max_episode_steps`` control steps: the task's duration at
the default control period (``physics_dt * frame_skip`` = 1/120 s).
"""

from __future__ import annotations

import gymnasium as gym

from bipeds.envs.tasks import TASKS
from bipeds.urdf.parameters import BODIES

DEFAULT_DT = 2.0 / 240.0
BODY_TASKS: dict[str, tuple[str, ...]] = {
    "m2d-2link": ("drop", "balance", "incline"),
    "m2d-3link": ("drop", "balance", "incline"),
    "m2d-4link": ("drop", "balance", "incline"),
}


def body_id_name(body: str) -> str:
    """``m2d-2link`` -> ``M2D2Link``, ``b3d-8link-17dof`` -> ``B3D8Link17DOF``."""
    parts = body.split("-")
    out = [parts[0].upper()]
    for part in parts[1:]:
        out.append(part.replace("link", "Link") if part.endswith("link") else part.upper())
    return "".join(out)


def env_id(body: str, task: str) -> str:
    """The registered id of ``body`` on ``task``."""
    return f"bipeds/{body_id_name(body)}-{task.capitalize()}-v0"


def registered_ids() -> list[str]:
    """Every id of the suite, in table order."""
    return [env_id(body, task) for body, tasks in BODY_TASKS.items() for task in tasks]


def max_episode_steps(task: str) -> int:
    return int(round(TASKS[task].duration / DEFAULT_DT))


def register_all() -> None:
    for body, tasks in BODY_TASKS.items():
        for task in tasks:
            if env_id(body, task) not in gym.registry:
                gym.register(env_id(body, task), entry_point="bipeds.envs.env:BipedEnv",
                             kwargs={"body": body, "task": task}, max_episode_steps=max_episode_steps(task))


def make(body: str, task: str, **kwargs) -> gym.Env:
    """``gym.make`` of ``body`` on ``task`` without spelling the id."""
    if body not in BODIES:
        raise ValueError(f"body must be one of {sorted(BODIES)}, got {body!r}")
    if task not in BODY_TASKS[body]:
        raise ValueError(f"task must be one of {list(BODY_TASKS[body])} for body {body!r}, got {task!r}")
    register_all()
    return gym.make(env_id(body, task), **kwargs)


def make_id(env_id: str, **kwargs) -> gym.Env:
    """``gym.make(env_id)`` that registers the suite first (for subprocess workers)."""
    register_all()
    return gym.make(env_id, **kwargs)

