"""Gait measurement from foot contacts (thesis 3.2, 6.6).

A leg is in *stance* while any of its pads touches the ground and in *swing*
otherwise; a *step* is a touchdown of one leg after at least ``MIN_SWING``
seconds in the air (shorter gaps are contact chatter, not steps).  From the
touchdowns come the step count, step length (horizontal distance between
successive touchdowns), step frequency (steps per second between the first
and the last touchdown) and the stance / swing / double-support fractions of
the time since the first step, to set beside the human figures of 3.2 (stance
about 60 % of the cycle, double support about 25 %, 80-100 steps/min), for
both legs together and for each.
"""

from __future__ import annotations

import numpy as np

MIN_SWING = 0.08  # s a foot must be off the ground before its touchdown counts as a step


class GaitTracker:
    """Touchdowns and support phases of each leg over one episode."""

    def __init__(self, pad_names: tuple[str, ...], legs: tuple[str, ...]):
        self.legs = legs
        self._pads_of = [[k for k, n in enumerate(pad_names) if n.startswith(leg + "_")] for leg in legs]
        self.reset()

    def reset(self) -> None:
        self.touchdowns: list[tuple[float, str, float]] = []  # (time, leg, pad position along the walk)
        self._stance = [True] * len(self.legs)
        self._air_time = [0.0] * len(self.legs)
        self._time_since_first = 0.0
        self._stance_time = 0.0
        self._double_time = 0.0
        self._leg_stance_time = [0.0] * len(self.legs)
        self._step_figures = self._touchdown_figures()  # what the touchdowns give, recomputed at each one

    def update(self, time: float, dt: float, pad_contact: np.ndarray, pad_along: np.ndarray) -> None:
        """One step: each pad's contact flag and its position (m) along the walk."""
        contact = pad_contact.tolist()
        stance = [any(contact[i] for i in pads) for pads in self._pads_of]
        for k, (leg, pads) in enumerate(zip(self.legs, self._pads_of)):
            if stance[k] and not self._stance[k] and self._air_time[k] >= MIN_SWING:
                self.touchdowns.append((time, leg, float(pad_along[pads].mean())))
                self._step_figures = self._touchdown_figures()
            self._air_time[k] = 0.0 if stance[k] else self._air_time[k] + dt
        self._stance = stance
        if self.touchdowns:
            self._time_since_first += dt
            self._stance_time += dt * sum(stance) / len(stance)
            self._double_time += dt * all(stance)
            for k, down in enumerate(stance):
                self._leg_stance_time[k] += dt * down

    @property
    def step_count(self) -> int:
        return len(self.touchdowns)

    def metrics(self) -> dict[str, float]:
        """Step count, mean step length (m), step frequency (1/s) and phase fractions; per leg
        (``<leg>_step_length``, ``<leg>_stance_fraction``) the steps it lands and the time it stands."""
        step_count, step_length, step_frequency, leg_step_lengths = self._step_figures
        elapsed = self._time_since_first
        out = {
            "step_count": step_count,
            "step_length": step_length,
            "step_frequency": step_frequency,
            "stance_fraction": self._stance_time / elapsed if elapsed > 0 else 0.0,
            "double_support_fraction": self._double_time / elapsed if elapsed > 0 else 0.0,
        }
        for k, leg in enumerate(self.legs):
            out[f"{leg}_step_length"] = leg_step_lengths[k]
            out[f"{leg}_stance_fraction"] = self._leg_stance_time[k] / elapsed if elapsed > 0 else 0.0
        return out

    def _touchdown_figures(self) -> tuple[int, float, float, list[float]]:
        """Step count, mean step length, step frequency and each leg's mean step length (a leg's step: from
        the last touchdown before its own) of the touchdowns so far."""
        xs = [x for _, _, x in self.touchdowns]
        times = [t for t, _, _ in self.touchdowns]
        span = times[-1] - times[0] if len(times) > 1 else 0.0
        leg_steps = [[abs(x - xs[j - 1]) for j, (_, landed, x) in enumerate(self.touchdowns) if j and landed == leg]
                     for leg in self.legs]
        return (len(self.touchdowns), float(np.mean(np.abs(np.diff(xs)))) if len(xs) > 1 else 0.0,
                (len(times) - 1) / span if span > 0 else 0.0,
                [float(np.mean(steps)) if steps else 0.0 for steps in leg_steps])
