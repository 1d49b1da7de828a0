"""dm_control-style tolerance rewards in [0, 1] (``dm_control/utils/rewards.py``).

``tolerance`` is 1 inside ``bounds`` and falls off as a Gaussian outside, to
``value_at_margin`` at distance ``margin`` from the nearest bound.
"""

from __future__ import annotations

import math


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
