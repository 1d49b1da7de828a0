"""bipeds: the monopeds and bipeds of Troy (1995) as Gymnasium environments.

``import bipeds.envs`` registers every ``bipeds/<Body>-<Task>-v0`` id;
:func:`make` builds the same environments from a body key and a task name,
:func:`make_vec` a vector of one id (:mod:`bipeds.vector`).
"""

__version__ = "0.1.0"


def make(body: str, task: str, **kwargs):
    """Build the environment of ``body`` (e.g. ``"m2d-2link"``) on ``task``.

    Keyword arguments are the environment's documented keywords
    (``mu``, ``slope_deg``, ``scenario``, ``render_mode``, ...).
    """
    from bipeds.envs.registry import make as _make

    return _make(body, task, **kwargs)


def make_vec(env_id: str, num_envs: int = 1, vectorization_mode: str = "async", **kwargs):
    """``num_envs`` copies of ``env_id`` as one Gymnasium vector env: ``"async"`` steps them over the
    machine's cores (:class:`bipeds.vector.PollingVectorEnv`), ``"sync"`` in this process."""
    import bipeds.envs  # noqa: F401  (registers the ids)
    from bipeds.vector import make_vec as _make_vec

    return _make_vec(env_id, num_envs, vectorization_mode, **kwargs)
