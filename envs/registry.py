"""The ``bipeds/<Body>-<Task>-v<N>`` ids, generated from the body records, and ``make``.

Each body's record (:mod:`bipeds.urdf.bodies`) lists its tasks and the task class each
stands for; body names are the thesis' program names (Appendix C) in CamelCase
(``m2d-2link`` -> ``M2D2Link``), task names too (``drop`` -> ``Drop``, ``slope_drop`` ->
``SlopeDrop``).  The time limit is ``max_episode_steps`` control steps: the task's duration
at the default control period (``physics_dt * frame_skip`` = 1/120 s).

Versions: every id is ``v0`` except the monopeds' hop up or down a slope,
``<Monoped>-Incline-v1``.  Their ``Incline-v0`` was the drop onto a slope, now
``<Monoped>-SlopeDrop-v0``; ``Incline-v0`` still makes that drop, with a deprecation
warning (and Gymnasium's own, that a newer version exists).
"""

from __future__ import annotations

import gymnasium as gym

from bipeds.envs.hopping import Hop, InclineHop, StairsHop
from bipeds.envs.tasks import Balance, Drop, SlopeDrop, Task
from bipeds.envs.walking import InclineWalk, StairsWalk, Walk
from bipeds.urdf.bodies import RECORDS, record

DEFAULT_DT = 2.0 / 240.0
TASK_CLASSES: dict[str, type[Task]] = {t.__name__: t for t in (Drop, Balance, SlopeDrop, Walk, InclineWalk, StairsWalk,
                                                               Hop, InclineHop, StairsHop)}
TASK_VERSIONS = {"InclineHop": 1}  # an id's version by its task class (others: 0)
# ids whose task was renamed: id -> (the task it still makes, the id it is now, what became of the old name)
DEPRECATED = {"Incline-v0": ("slope_drop", "SlopeDrop-v0", "the monopeds' Incline is the hop up or down the slope, "
                                                         "-Incline-v1")}
# every body with tasks, and its task names in the record's order
BODY_TASKS: dict[str, tuple[str, ...]] = {key: tuple(r.tasks) for key, r in RECORDS.items() if r.tasks}


def task_class(body: str, task: str) -> type[Task]:
    """The task class that ``task`` names on ``body`` (a monoped's incline is a drop onto the slope,
    a biped's a walk on it: 6.1, 6.3.4)."""
    tasks = record(body).tasks
    if task not in tasks:
        allowed = list(tasks) or "none yet (the body has no environments)"
        raise ValueError(f"task must be one of {allowed} for body {body!r}, got {task!r}")
    return TASK_CLASSES[tasks[task]]


def task_variant(body: str, task: str) -> str | None:
    """The parameter set ``task`` runs on for ``body`` (b2d-3link walks on Table 6.16's)."""
    return record(body).task_variants.get(task)


def body_id_name(body: str) -> str:
    """``m2d-2link`` -> ``M2D2Link``, ``b3d-8link-17dof`` -> ``B3D8Link17DOF``."""
    parts = body.split("-")
    out = [parts[0].upper()]
    for part in parts[1:]:
        out.append(part.replace("link", "Link") if part.endswith("link") else part.upper())
    return "".join(out)


def env_id(body: str, task: str) -> str:
    """The registered id of ``body`` on ``task``."""
    version = TASK_VERSIONS.get(record(body).tasks.get(task), 0)
    return f"bipeds/{body_id_name(body)}-{task.title().replace('_', '')}-v{version}"


def deprecated_ids() -> dict[str, tuple[str, str, str, str]]:
    """Registered ids kept for their old task: id -> (body, task it makes, its id now, why it moved)."""
    current = set(registered_ids())
    out = {}
    for body, tasks in BODY_TASKS.items():
        for old, (task, new, why) in DEPRECATED.items():
            old_id = f"bipeds/{body_id_name(body)}-{old}"
            if task in tasks and old_id not in current:
                out[old_id] = (body, task, f"bipeds/{body_id_name(body)}-{new}", why)
    return out


def current_id(env_id: str) -> str:
    """The id that names ``env_id``'s environment now: a deprecated id's new one, else ``env_id``."""
    renamed = deprecated_ids().get(env_id)
    return renamed[2] if renamed else env_id


def registered_ids() -> list[str]:
    """Every id of the suite, in table order."""
    return [env_id(body, task) for body, tasks in BODY_TASKS.items() for task in tasks]


def max_episode_steps(body: str, task: str) -> int:
    return int(round(task_class(body, task).duration / DEFAULT_DT))


def register_all() -> None:
    for body, tasks in BODY_TASKS.items():
        for task in tasks:
            if env_id(body, task) not in gym.registry:
                gym.register(env_id(body, task), entry_point="bipeds.envs.env:make_env",
                             kwargs={"body": body, "task": task}, max_episode_steps=max_episode_steps(body, task))
    for old_id, (body, task, new_id, why) in deprecated_ids().items():
        if old_id not in gym.registry:
            gym.register(old_id, entry_point="bipeds.envs.env:make_deprecated_env",
                         kwargs={"body": body, "task": task, "old_id": old_id, "new_id": new_id, "why": why},
                         max_episode_steps=max_episode_steps(body, task))


def make(body: str, task: str, **kwargs) -> gym.Env:
    """``gym.make`` of ``body`` on ``task`` without spelling the id."""
    task_class(body, task)  # a clear error for an unknown body or task
    register_all()
    return gym.make(env_id(body, task), **kwargs)


def make_id(env_id: str, **kwargs) -> gym.Env:
    """``gym.make(env_id)`` that registers the suite first (for subprocess workers)."""
    register_all()
    return gym.make(env_id, **kwargs)
