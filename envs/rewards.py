"""Rewards: dm_control-style tolerance terms (``dm_control/utils/rewards.py``) and the success term.

``tolerance`` is 1 inside ``bounds`` and falls off as a Gaussian outside, to
``value_at_margin`` at distance ``margin`` from the nearest bound.

Every task's reward is a weighted sum of terms in [0, 1], the weights summing
to 1, so a step earns at most 1.  One term is ``success``: 1 on every step at
which the episode meets its success condition (``info["is_success"]``), 0
otherwise, with weight ``SUCCESS_WEIGHT``; the task's shaping terms share the
rest.  An episode that never meets its success condition therefore earns at
most ``1 - SUCCESS_WEIGHT`` (one half) of the maximum return (one per step of
the time limit): a policy that maximises return succeeds, and succeeds early.
"""

from __future__ import annotations

import math

SUCCESS_WEIGHT = 0.5  # of each step's reward, paid only while the episode meets its success condition


def with_success(shaping: dict[str, float]) -> dict[str, float]:
    """Reward weights: ``success`` at ``SUCCESS_WEIGHT`` and the ``shaping`` weights (summing to 1)
    scaled to share the rest."""
    total = sum(shaping.values())
    return {"success": SUCCESS_WEIGHT, **{k: (1.0 - SUCCESS_WEIGHT) * v / total for k, v in shaping.items()}}


def tolerance(x: float, bounds: tuple[float, float] = (0.0, 0.0), margin: float = 1.0,
              value_at_margin: float = 0.1) -> float:
    """1 inside ``bounds``, a Gaussian tail outside (``value_at_margin`` at ``margin``)."""
    low, high = bounds
    if low <= x <= high:
        return 1.0
    if margin <= 0.0:
        return 0.0
    distance = (low - x if x < low else x - high) / margin
    scale = math.sqrt(-2.0 * math.log(value_at_margin))
    return math.exp(-0.5 * (distance * scale) ** 2)
