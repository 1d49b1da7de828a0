"""The body x task table, the ``bipeds/<Body>-<Task>-v0`` ids and ``make``.

Body names are the thesis' program names (Appendix C) in CamelCase
(``m2d-2link`` -> ``M2D2Link``), task names capitalised (``drop`` -> ``Drop``).
The time limit is ``max_episode_steps`` control steps: the task's duration at
the default control period (``physics_dt * frame_skip`` = 1/120 s).
"""

from __future__ import annotations

import gymnasium as gym

from bipeds.envs.tasks import Balance, Drop, Incline, Task
from bipeds.envs.walking import InclineWalk, StairsWalk, Walk
from bipeds.urdf.parameters import BODIES

DEFAULT_DT = 2.0 / 240.0
MONOPED_TASKS = ("drop", "balance", "incline")
SAGITTAL_BIPED_TASKS = ("drop", "balance", "walk", "incline", "stairs")
BODY_TASKS: dict[str, tuple[str, ...]] = {
    "m2d-2link": MONOPED_TASKS,
    "m2d-3link": MONOPED_TASKS,
    "m2d-4link": MONOPED_TASKS,
    "b2d-3link": SAGITTAL_BIPED_TASKS,
    "b2d-5link": SAGITTAL_BIPED_TASKS,
    "b2d-7link": SAGITTAL_BIPED_TASKS,
    "bf2d-3link": ("balance",),  # 6.2.4: shift onto one leg and hold eq 5.26's equilibrium
}
# a task name means one class on monopeds and another on bipeds: a monoped's
# incline is a drop onto the slope, a biped's a walk on it (6.3.4)
MONOPED_TASK_CLASSES = {t.name: t for t in (Drop, Balance, Incline)}
BIPED_TASK_CLASSES = {t.name: t for t in (Drop, Balance, Walk, InclineWalk, StairsWalk)}
# b2d-3link has two parameter sets (Tables 6.7 and 6.16): walks use the walking one
DEFAULT_VARIANTS = {("b2d-3link", task): "walk" for task in ("walk", "incline", "stairs")}
DEFAULT_VARIANTS.update({("b2d-3link", task): "balance" for task in ("drop", "balance")})


def task_class(body: str, task: str) -> type[Task]:
    """The task class that ``task`` names on ``body``."""
    if body not in BODY_TASKS:
        raise ValueError(f"body must be one of {sorted(BODY_TASKS)}, got {body!r}")
    if task not in BODY_TASKS[body]:
        raise ValueError(f"task must be one of {list(BODY_TASKS[body])} for body {body!r}, got {task!r}")
    classes = BIPED_TASK_CLASSES if body.startswith("b") else MONOPED_TASK_CLASSES
    return classes[task]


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


def max_episode_steps(body: str, task: str) -> int:
    return int(round(task_class(body, task).duration / DEFAULT_DT))


def register_all() -> None:
    for body, tasks in BODY_TASKS.items():
        for task in tasks:
            if env_id(body, task) not in gym.registry:
                gym.register(env_id(body, task), entry_point="bipeds.envs.env:BipedEnv",
                             kwargs={"body": body, "task": task}, max_episode_steps=max_episode_steps(body, task))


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

