"""Gymnasium environments of the suite; importing this registers every id."""

from bipeds.envs.env import BipedEnv
from bipeds.envs.registry import BODY_TASKS, env_id, make, register_all, registered_ids

register_all()

__all__ = ["BipedEnv", "BODY_TASKS", "env_id", "make", "registered_ids"]
