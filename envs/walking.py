"""Walking tasks of the bipeds: walk, incline and stairs (thesis 6.3, 6.5.1).

Every walk starts standing on both feet (6.3.1: "the model starts from a
balancing state and transitions to a steady-state gait cycle"); scenario
``"random"`` perturbs the joint angles by up to ``reset_noise_scale``,
``"still"`` stands exactly upright.

* ``walk``: reach and hold the commanded forward speed ``target_speed``
  (m/s); ``speed_change=(time, speed)`` changes the command mid-episode.
* ``incline``: the same walk on a slope (``slope_deg``, positive uphill,
  default 5).
* ``stairs``: walk over a flight of ``steps`` treads of ``rise`` by ``run``
  m, going ``direction="down"`` (6.3.4) or ``"up"``.

Success (the one definition for walk-type tasks): the centre of mass has
covered ``distance`` m (for stairs: past the last tread by ``STAIRS_MARGIN``)
without a fall, at a mean speed, measured from the first ``STARTUP_TIME`` s
to the moment the distance is covered, within ``SPEED_TOLERANCE`` (a
fraction) of the mean commanded speed over the same time.  It is judged once,
on arrival: walking on afterwards (the episode runs to its time limit) cannot
average a too fast or too slow stretch away.  ``info`` carries the gait
figures of :class:`~bipeds.envs.gait.GaitTracker` and ``distance``, ``speed``
(that mean: until arrival the mean so far, from arrival on the judged one),
``target_speed`` (now) and ``speed_error`` (the mean minus commanded).

A spatial biped walks the same way along ``heading_deg`` (0 = +x, 90 = +y;
it starts facing it, its feet flat on the slope; slopes and stairs rise along
+x, so there the heading is 0), on ground as wide as it is long: ``distance`` and
``speed`` are along the heading, and success also asks that the centre of
mass be no farther than ``DRIFT_TOLERANCE`` of the distance to either side of
the line it set out on when it arrives (``info["lateral_drift"]``, positive
to the left); ``info`` adds ``heading_error`` (the body link's yaw less the
heading, rad).  The thesis walked b3d-3link and saw it drift sideways (6.5.1,
Fig 6.56).
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.checks import checked_choice, checked_integer, checked_number
from bipeds.envs.gait import GaitTracker
from bipeds.envs.rewards import tolerance, with_success
from bipeds.envs.tasks import Task, lateral_offset
from bipeds.envs.terrain import HALF_LENGTH, Stairs
from bipeds.urdf.model import FREE_BASE_POSITIONS
from bipeds.urdf.parameters import BodyParameters
from bipeds.urdf.poses import level_extensions
from bipeds.urdf.record import model_of
from bipeds.urdf.rotations import turn, wrapped, yaw_of

SPEED_RANGE = (0.1, 1.5)  # m/s, allowed commanded speeds
STARTUP_TIME = 2.0  # s from standing before the speed is measured
SPEED_TOLERANCE = 0.25  # fraction of the commanded speed
STAIRS_MARGIN = 0.3  # m past the last tread that counts as "reached the bottom (top)"
DEFAULT_DISTANCE = 3.0  # m, a walk's distance unless a slow command's episode fits less (Walk.reach)
DISTANCE_RANGE = (0.5, 20.0)  # m
DRIFT_TOLERANCE = 0.1  # a spatial walk's sideways drift at arrival, as a fraction of its distance
WALK_REWARD_WEIGHTS = with_success({"speed": 0.6, "upright": 0.2, "effort": 0.2})


class Walk(Task):
    """Walk from standing at ``target_speed`` for ``distance`` m (6.3, 5.7.2)."""

    name = "walk"
    scenarios = ("random", "still")
    walks = True
    reference = "walking"
    duration = 12.0
    reward_weights = WALK_REWARD_WEIGHTS
    speed_range = SPEED_RANGE
    spatial = False  # a spatial body's walk, along its heading (bind)

    def __init__(self, scenario: str = "random", target_speed: float = 0.5, distance: float | None = None,
                 speed_change=None, reset_noise_scale: float = 0.01, heading_deg: float | None = None):
        super().__init__(scenario, reset_noise_scale)
        self.heading_deg = None if heading_deg is None else checked_number("heading_deg", heading_deg, -180.0, 180.0)
        self.heading = math.radians(self.heading_deg or 0.0)
        self._forward = (math.cos(self.heading), math.sin(self.heading))  # the heading's unit vector
        self.target_speed = checked_number("target_speed", target_speed, *self.speed_range)
        if speed_change is not None:
            if not isinstance(speed_change, (tuple, list)) or len(speed_change) != 2:
                raise TypeError(f"speed_change must be None or a (time, speed) pair, got {speed_change!r}")
            speed_change = (checked_number("speed_change time", speed_change[0], 0.0, self.duration),
                            checked_number("speed_change speed", speed_change[1], *self.speed_range))
        self.speed_change = speed_change
        # the slowest travelling command (a command of 0, a hop in place, covers no distance)
        slowest = min((s for s in (self.target_speed, speed_change[1] if speed_change else 0.0) if s > 0),
                      default=math.inf)
        fits = self.reach(slowest)
        if distance is None:
            self.distance = min(DEFAULT_DISTANCE, fits)
        else:
            self.distance = checked_number("distance", distance, *DISTANCE_RANGE)
            if self.distance > fits:
                raise ValueError(f"distance={self.distance} m at target_speed={slowest} m/s does not fit the "
                                 f"{self.duration} s episode: choose distance <= {fits:.2f} m or a faster target_speed")
        self.gait = None

    @classmethod
    def reach(cls, speed: float) -> float:
        """The longest walk the episode judges at ``speed``: started within ``STARTUP_TIME``, then no slower
        than the tolerance allows."""
        return (cls.duration - STARTUP_TIME) * speed * (1 - SPEED_TOLERANCE)

    def bind(self, params) -> None:
        pads, legs = self._feet(params)
        if not legs:
            raise ValueError(f"task {self.name!r} needs a biped; {params.key} is a monoped")
        self.gait = GaitTracker(pads, legs)

    def _feet(self, params) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """The body's pad names and leg sides (none for a monoped); whether it walks in space (``spatial``)."""
        self.spatial = not isinstance(params, BodyParameters)
        if not self.spatial:
            self._spatial_keywords(params, heading_deg=self.heading_deg)
            return tuple(p.name for p in params.pads), params.legs
        sides = {link.name: link.side for link in model_of(params).pads}
        return tuple(sides), tuple(dict.fromkeys(side for side in sides.values() if side))

    def command(self, time: float) -> float:
        """The commanded forward speed (m/s) at ``time``."""
        if self.speed_change is not None and time >= self.speed_change[0]:
            return self.speed_change[1]
        return self.target_speed

    def goal_distance(self) -> float:
        return self.distance

    def initial_state(self, body, terrain, rng):
        if body.floating:  # upright, facing the heading, the feet flat on the slope
            axes = body.joint_axes()
            ankles = {j.name: -terrain.slope * float(np.sign(axes[j.name][1])) for j in body.model.joints
                      if j.role == "ankle"}
            q = body.pose_vector((0.0, 0.0, 3.0), turn(self.heading), ankles)
            qd = np.zeros(len(body.velocity_names))
            revolute = FREE_BASE_POSITIONS + np.flatnonzero(body.revolute_mask)
        else:
            q = body.joint_vector(0.0, 3.0, {}, extensions=level_extensions(body.params))
            qd = np.zeros_like(q)
            revolute = np.flatnonzero(body.revolute_mask)
        if self.scenario == "random":
            q[revolute] += rng.uniform(-1, 1, len(revolute)) * self.reset_noise_scale
        return self._stand(body, terrain, q, qd)

    def terrain_features(self) -> dict:
        return {"half_width": HALF_LENGTH} if self.spatial else {}

    def along(self, reading) -> float:
        """The centre of mass's position (m) along the walk: its x, or along a spatial body's heading."""
        if not self.spatial:
            return float(reading.com[0])
        return float(reading.com_3d[:2] @ self._forward)

    def speed_along(self, reading) -> float:
        """The centre of mass's speed (m/s) along the walk."""
        if not self.spatial:
            return float(reading.com_velocity[0])
        return float(reading.com_velocity_3d[:2] @ self._forward)

    def pads_along(self, reading) -> np.ndarray:
        """Each pad's position (m) along the walk."""
        if not self.spatial:
            return reading.pad_positions[:, 0]
        return reading.pad_positions_3d[:, :2] @ self._forward

    def start(self, reading) -> None:
        self.gait.reset()
        self._time = 0.0
        self._x0 = self.along(reading)
        self._start = reading.com_3d.copy() if self.spatial else None
        self._x_startup = None
        self._commanded = 0.0  # integral of the command since STARTUP_TIME
        self._arrival = None  # (mean speed, mean command) once the distance is covered: what success is judged by
        self._fell = False  # a fall voids the walk, in an episode that falls do not end (terminate_when_fallen)

    def reward_terms(self, state, reading, action):
        effort = math.sqrt(float(action @ action) / len(action))
        target = self.command(self._time)
        return {
            "speed": tolerance(self.speed_along(reading) - target, (-0.1 * target, 0.1 * target), margin=0.5),
            "upright": tolerance(state.upright_error, (0.0, 0.1), margin=0.5),
            "effort": tolerance(effort, (0.0, 0.0), margin=1.0),
        }

    def _track(self, reading, time: float, dt: float) -> None:
        """Feed the gait tracker one step."""
        self.gait.update(time, dt, reading.pad_contact, self.pads_along(reading))

    def measure(self, reading, state, time):
        self._fell = self._fell or (state is not None and state.fall_reason is not None)
        dt = time - self._time
        self._time = time
        self._track(reading, time, dt)
        x = self.along(reading)
        if time >= STARTUP_TIME - 1e-9:
            if self._x_startup is None:
                self._x_startup, self._t_startup = x, time
            else:
                self._commanded += self.command(time) * dt
        elapsed = time - self._t_startup if self._x_startup is not None else 0.0
        speed = (x - self._x_startup) / elapsed if elapsed > 0 else 0.0
        commanded = self._commanded / elapsed if elapsed > 0 else self.command(time)
        covered = x - self._x0
        drift = self.drift(reading) if self.spatial else 0.0
        if self._arrival is None and covered >= self.goal_distance() and elapsed > 0:  # judged once, on arrival
            self._arrival = (speed, commanded, drift)
        if self._arrival is not None:  # from arrival on, the figures success was judged by
            speed, commanded, drift = self._arrival
        extras = {"distance": covered, "speed": speed, "target_speed": self.command(time),
                  "speed_error": speed - commanded, **self.gait.metrics()}
        if self.spatial:
            extras["heading_error"] = wrapped(yaw_of(reading.body_rotation) - self.heading)
        return extras

    def drift(self, reading) -> float:
        """A spatial body's centre of mass off the line it set out on (m, positive to the left of the heading:
        ``info["lateral_drift"]``)."""
        return lateral_offset(reading.com_3d - self._start, self.heading)

    def succeeded(self, balanced_time: float) -> bool:
        if self._arrival is None or self._fell:
            return False
        speed, commanded, drift = self._arrival
        return (abs(speed - commanded) <= SPEED_TOLERANCE * commanded
                and abs(drift) <= DRIFT_TOLERANCE * self.goal_distance())


class InclineWalk(Walk):
    """The walk on a slope (6.3.4: the body lean follows the slope)."""

    name = "incline"
    default_slope_deg = 5.0


class StairsWalk(Walk):
    """Walk down (6.3.4) or up (beyond the thesis) a flight of stairs."""

    name = "stairs"

    def __init__(self, scenario: str = "random", direction: str = "down", rise: float = 0.05,
                 run: float = 0.5, steps: int = 5, target_speed: float = 0.5, reset_noise_scale: float = 0.01):
        direction = checked_choice("direction", direction, ("down", "up"))
        self.flight = Stairs(direction, checked_number("rise", rise, 0.0, 0.3), checked_number("run", run, 0.2, 2.0),
                             checked_integer("steps", steps, 1, 20))
        super().__init__(scenario, target_speed, None, None, reset_noise_scale)
        self.distance = self.flight.end + STAIRS_MARGIN  # to the last tread and a margin past it
        fits = self.reach(self.target_speed)
        if self.distance > fits:
            longest = fits - self.flight.start - STAIRS_MARGIN
            raise ValueError(f"steps={steps} x run={run} m makes a {self.distance:.2f} m walk that does not fit the "
                             f"{self.duration} s episode at target_speed={self.target_speed} m/s: keep steps x run "
                             f"<= {longest:.2f} m or raise target_speed")

    def terrain_features(self) -> dict:
        return {**super().terrain_features(), "stairs": self.flight}

