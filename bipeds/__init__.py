"""bipeds: the monopeds and bipeds of Troy (1995) as Gymnasium environments.

``import bipeds.envs`` registers every ``bipeds/<Body>-<Task>-v0`` id;
:func:`make` builds the same environments from a body key and a task name.
"""

__version__ = "0.1.0"


def make(body: str, task: str, **kwargs):
    """Build the environment of ``body`` (e.g. ``"m2d-2link"``) on ``task``.

    Keyword arguments are the environment's documented keywords
    (``mu``, ``slope_deg``, ``scenario``, ``render_mode``, ...).
    """
    from bipeds.envs.registry import make as _make

    return _make(body, task, **kwargs)
