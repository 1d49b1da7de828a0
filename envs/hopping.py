"""Hopping tasks of the monopeds: walk, incline and stairs by hopping.

A one-legged body travels by hopping, as Raibert's machines (the thesis'
ref [111]) did; the thesis' own monopeds only land and balance (6.1).  The
tasks are the bipeds' walks (:mod:`bipeds.envs.walking`: the same
``target_speed``, ``speed_change``, ``distance``, terrain keywords and
success on arrival), started standing on the foot, with these differences:

* ``target_speed`` may be 0: hopping in place.  A command of 0 succeeds
  while the body has hopped for ``IN_PLACE_TIME`` s since the command began,
  at least ``MIN_HOP_RATE`` hops a second over the last ``IN_PLACE_TIME`` s
  (standing still is not hopping), without its centre of mass straying more
  than ``IN_PLACE_RADIUS`` from where it was then.
* ``stop_time`` (s): from then on the command is to land and balance; the
  episode succeeds as a balance does (balanced and still for
  ``posture.SETTLE_TIME`` at the end, :mod:`bipeds.envs.posture`).

A spatial monoped hops the way a spatial biped walks, along ``heading_deg``
(:mod:`bipeds.envs.walking`); hopping in place it may stray ``IN_PLACE_RADIUS``
in any direction; its stairs rise or fall along +x, as its slopes do.

``info`` adds the hop figures of :class:`HopTracker`.
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.checks import checked_number
from bipeds.envs import posture
from bipeds.envs.walking import SPEED_RANGE, InclineWalk, StairsWalk, Walk

HOP_SPEED_RANGE = (0.0, SPEED_RANGE[1])  # m/s: 0 is hopping in place
IN_PLACE_TIME = 5.0  # s of hopping in place that a command of 0 asks for
IN_PLACE_RADIUS = 0.5  # m the centre of mass may stray while hopping in place
MIN_HOP_RATE = 1.0  # hops per second that hopping in place asks for
MIN_FLIGHT = 0.04  # s off the ground before a touchdown counts as a hop (shorter: contact chatter)


class HopTracker:
    """Touchdowns, flights and apexes of one leg over an episode.

    A *hop* is a touchdown after at least ``MIN_FLIGHT`` s in the air.  The
    figures: ``hop_count``, ``hop_frequency`` (hops per second between the
    first and the last touchdown), ``stance_fraction`` / ``flight_fraction``
    (of the time since the first touchdown), ``apex_height`` (m, the centre
    of mass above the ground under it at the top of each flight, mean over
    flights), ``touchdown_angle`` (rad from vertical of the line from the
    centre of mass to the pad at the last touchdown, positive with the foot
    ahead) and ``hop_speed`` (m/s, the centre of mass's forward speed over
    the last hop, touchdown to touchdown).
    """

    def __init__(self):
        self.reset()

    def reset(self) -> None:
        self.touchdowns: list[tuple[float, float]] = []  # (time, centre of mass along the hop)
        self.touchdown_angle = 0.0
        self._apexes: list[float] = []
        self._stance = True
        self._air_time = 0.0
        self._apex = -math.inf
        self._since_first = 0.0
        self._stance_time = 0.0

    def update(self, time: float, dt: float, reading, ground_height, x: float, pads_x: np.ndarray) -> None:
        """One step: ``x`` is the centre of mass's position along the hop, ``pads_x`` the pads' (m)."""
        stance = bool(reading.pad_contact.any())
        z = float(reading.com[1])
        if not stance:
            self._apex = max(self._apex, z - ground_height(float(reading.com[0])))
        elif not self._stance and self._air_time >= MIN_FLIGHT:
            self.touchdowns.append((time, x))
            self._apexes.append(self._apex)
            touching = reading.pad_contact > 0.5
            pad_x, pad_z = float(pads_x[touching].mean()), float(reading.pad_positions[touching, 1].mean())
            self.touchdown_angle = math.atan2(pad_x - x, z - pad_z)
        if stance:
            self._apex = -math.inf
        self._air_time = 0.0 if stance else self._air_time + dt
        self._stance = stance
        if self.touchdowns:
            self._since_first += dt
            self._stance_time += dt * stance

    def metrics(self) -> dict[str, float]:
        times = [t for t, _ in self.touchdowns]
        span = times[-1] - times[0] if len(times) > 1 else 0.0
        elapsed = self._since_first
        stance = self._stance_time / elapsed if elapsed > 0 else 0.0
        hop_speed = 0.0
        if len(times) > 1:
            (t0, x0), (t1, x1) = self.touchdowns[-2:]
            hop_speed = (x1 - x0) / (t1 - t0)
        return {
            "hop_count": len(times),
            "hop_frequency": (len(times) - 1) / span if span > 0 else 0.0,
            "stance_fraction": stance,
            "flight_fraction": 1.0 - stance if elapsed > 0 else 0.0,
            "apex_height": float(np.mean(self._apexes)) if self._apexes else 0.0,
            "touchdown_angle": self.touchdown_angle,
            "hop_speed": hop_speed,
        }


class Hopping:
    """What hopping changes in a walk-type task (mixed in before the walk's class)."""

    speed_range = HOP_SPEED_RANGE
    reference = "hopping"
    stop_time: float | None = None

    def bind(self, params) -> None:
        if self._feet(params)[1]:
            raise ValueError(f"task {self.name!r} hops on one leg; {params.key} is a biped (use its walk)")
        self.gait = HopTracker()

    def stopping(self, time: float) -> bool:
        """Whether the command at ``time`` is to land and balance."""
        return self.stop_time is not None and time >= self.stop_time

    def command(self, time: float) -> float:
        return 0.0 if self.stopping(time) else super().command(time)

    def initial_state(self, body, terrain, rng):
        self._ground_height = terrain.height
        return super().initial_state(body, terrain, rng)

    def start(self, reading) -> None:
        super().start(reading)
        self._in_place_since = None  # (time, position) where the present command of 0 began
        self._stray = 0.0

    def _track(self, reading, time, dt):
        self.gait.update(time, dt, reading, self._ground_height, self.along(reading), self.pads_along(reading))
        # where the centre of mass is: along the hop, or on the ground's plane for a spatial body
        where = reading.com_3d[:2] if self.spatial else reading.com[:1]
        if self.command(time) > 0 or self.stopping(time):
            self._in_place_since = None
        elif self._in_place_since is None:
            self._in_place_since, self._stray = (time, where.copy()), 0.0
        else:
            self._stray = max(self._stray, float(np.linalg.norm(where - self._in_place_since[1])))

    def measure(self, reading, state, time):
        return {**super().measure(reading, state, time), "stray": self._stray}

    def succeeded(self, balanced_time: float) -> bool:
        if self._fell:
            return False
        if self.stopping(self._time):
            return balanced_time >= posture.SETTLE_TIME - 1e-9
        if self._in_place_since is not None:
            window = self._time - IN_PLACE_TIME
            recent = sum(t > window for t, _ in self.gait.touchdowns[-math.ceil(MIN_HOP_RATE * IN_PLACE_TIME):])
            return (window >= self._in_place_since[0] - 1e-9 and self._stray <= IN_PLACE_RADIUS
                    and recent >= MIN_HOP_RATE * IN_PLACE_TIME)
        return super().succeeded(balanced_time)


class Hop(Hopping, Walk):
    """Hop from standing at ``target_speed`` (0: in place) for ``distance`` m; from ``stop_time`` on,
    land and balance."""

    def __init__(self, scenario: str = "random", target_speed: float = 0.5, distance: float | None = None,
                 speed_change=None, stop_time: float | None = None, reset_noise_scale: float = 0.01,
                 heading_deg: float | None = None):
        super().__init__(scenario, target_speed, distance, speed_change, reset_noise_scale, heading_deg)
        self.stop_time = None if stop_time is None else checked_number("stop_time", stop_time, 0.0, self.duration)


class InclineHop(Hop):
    """The hop on a slope (``slope_deg``, positive uphill, default 5)."""

    name = InclineWalk.name
    default_slope_deg = InclineWalk.default_slope_deg


class StairsHop(Hopping, StairsWalk):
    """Hop down or up a flight of stairs (``rise``, ``run``, ``steps``, ``direction``)."""
