"""Seeded ground: flat, an incline or a flight of stairs, with its friction.

One box whose top face passes through the origin is built once per client;
each reset draws the slope and friction (a number, or a ``(low, high)`` range
sampled from the environment's ``np_random``) and re-orients the box, so the
terrain is as reproducible as everything else.  Stairs (6.3.4) are a fixed
flight of boxes built once: a landing, ``steps`` treads of depth ``run``
each ``rise`` lower (``direction="down"``) or higher (``"up"``), then level
ground.  ``height(x)`` and ``normal(x)`` answer "what is under x" for tasks
and controllers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bipeds.checks import checked_range

MAX_SLOPE_DEG = 45.0
MU_RANGE = (0.0, 5.0)
HALF_LENGTH, HALF_WIDTH, HALF_DEPTH = 60.0, 4.0, 0.5  # m; a spatial body's walk, which may head any way, on
# ground HALF_LENGTH wide too (half_width)


@dataclass(frozen=True)
class Stairs:
    """A flight of ``steps`` treads ``run`` m deep, each ``rise`` m down or up, from ``start`` m."""

    direction: str = "down"
    rise: float = 0.05
    run: float = 0.5
    steps: int = 5
    start: float = 0.6

    @property
    def sign(self) -> float:
        return -1.0 if self.direction == "down" else 1.0

    @property
    def mean_slope(self) -> float:
        """The flight's mean slope (rad, positive up along +x): rise over run."""
        return math.atan(self.sign * self.rise / self.run)

    @property
    def edges(self) -> tuple[float, ...]:
        """x of each step's edge, where the ground drops (or rises) by ``rise``."""
        return tuple(self.start + k * self.run for k in range(self.steps))

    @property
    def end(self) -> float:
        """x where the last tread ends and level ground begins."""
        return self.start + self.steps * self.run

    def height(self, x: float) -> float:
        k = min(max(math.floor((x - self.start) / self.run) + 1, 0), self.steps)
        return self.sign * self.rise * k

    def profile(self, length: float) -> np.ndarray:
        """The surface as a polyline of (x, z) corners, level ground ``length`` m either side."""
        corners = [(self.start - length, 0.0)]
        for k, edge in enumerate(self.edges):
            corners += [(edge, self.sign * self.rise * k), (edge, self.sign * self.rise * (k + 1))]
        corners.append((self.end + length, self.sign * self.rise * self.steps))
        return np.array(corners)


class Terrain:
    """Flat ground (``slope_deg=0``) or an incline rising along +x.

    Args:
        slope_deg: slope in degrees, positive uphill along +x, within +-45;
            a ``(low, high)`` pair is sampled at every reset.
        mu: Coulomb friction coefficient of the ground-pad contact, in
            [0, 5] (the thesis swept 0.1 to 1.0, 6.2.5); a pair is sampled.
        stairs: a :class:`Stairs` flight on level ground (``slope_deg`` must be 0).
        half_width: m of ground to either side of the x axis.
    """

    def __init__(self, slope_deg=0.0, mu=1.0, stairs: Stairs | None = None, half_width: float = HALF_WIDTH):
        if stairs is not None and slope_deg not in (0, 0.0):
            raise ValueError(f"slope_deg must be 0 on stairs, got {slope_deg!r}")
        self.stairs = stairs
        self.half_width = half_width
        self.slope_range = checked_range("slope_deg", slope_deg, -MAX_SLOPE_DEG, MAX_SLOPE_DEG)
        self.mu_range = checked_range("mu", mu, *MU_RANGE)
        self.slope = math.radians(self.slope_range[0])
        self.mu = self.mu_range[0]
        self.id = None
        self._client = None
        self._profile = stairs.profile(HALF_LENGTH) if stairs is not None else None  # for penetration()

    def build(self, client) -> int:
        """Create the ground body in ``client`` (once) and return its id."""
        self._client = client
        if self.stairs is not None:
            self.id = self._build_flight(client)
        else:
            half = [HALF_LENGTH, self.half_width, HALF_DEPTH]
            shape = client.createCollisionShape(client.GEOM_BOX, halfExtents=half)
            visual = client.createVisualShape(client.GEOM_BOX, halfExtents=half, rgbaColor=[0.55, 0.62, 0.5, 1])
            self.id = client.createMultiBody(0, shape, visual)
        self._place()
        return self.id

    def _build_flight(self, client) -> int:
        """Landing, treads and level ground beyond as one fixed compound body."""
        flight = self.stairs
        depth = 2.0 * HALF_DEPTH + flight.steps * flight.rise
        edges = [-HALF_LENGTH] + [flight.start + k * flight.run for k in range(flight.steps + 1)] + [HALF_LENGTH]
        shapes, visuals, centres = [], [], []
        for k, (x0, x1) in enumerate(zip(edges[:-1], edges[1:])):
            half = [0.5 * (x1 - x0), self.half_width, 0.5 * depth]
            shade = 0.55 if k % 2 == 0 else 0.65
            shapes.append(client.createCollisionShape(client.GEOM_BOX, halfExtents=half))
            visuals.append(client.createVisualShape(client.GEOM_BOX, halfExtents=half,
                                                    rgbaColor=[shade, shade + 0.07, shade - 0.05, 1]))
            centres.append([0.5 * (x0 + x1), 0.0, flight.height(0.5 * (x0 + x1)) - 0.5 * depth])
        n = len(shapes) - 1
        return client.createMultiBody(
            0, shapes[0], visuals[0], centres[0],
            linkMasses=[0.0] * n, linkCollisionShapeIndices=shapes[1:], linkVisualShapeIndices=visuals[1:],
            linkPositions=[[c[0] - centres[0][0], 0.0, c[2] - centres[0][2]] for c in centres[1:]],
            linkOrientations=[[0, 0, 0, 1]] * n, linkInertialFramePositions=[[0, 0, 0]] * n,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * n, linkParentIndices=[0] * n,
            linkJointTypes=[client.JOINT_FIXED] * n, linkJointAxis=[[0, 0, 1]] * n)

    def reset(self, rng: np.random.Generator) -> None:
        """Draw slope and friction for a new episode and apply them."""
        self.slope = math.radians(self._draw(self.slope_range, rng))
        self.mu = self._draw(self.mu_range, rng)
        self._place()

    @staticmethod
    def _draw(bounds: tuple[float, float], rng: np.random.Generator) -> float:
        low, high = bounds
        return low if low == high else float(rng.uniform(low, high))

    def _place(self) -> None:
        client = self._client
        if self.stairs is not None:
            for link in range(-1, client.getNumJoints(self.id)):
                client.changeDynamics(self.id, link, lateralFriction=self.mu, restitution=0.0,
                                      rollingFriction=0.0, spinningFriction=0.0)
            return
        nx, nz = self.normal(0.0)
        orientation = client.getQuaternionFromEuler([0.0, -self.slope, 0.0])
        client.resetBasePositionAndOrientation(self.id, [-HALF_DEPTH * nx, 0.0, -HALF_DEPTH * nz], orientation)
        client.changeDynamics(self.id, -1, lateralFriction=self.mu, restitution=0.0,
                              rollingFriction=0.0, spinningFriction=0.0)

    @property
    def slope_deg(self) -> float:
        return math.degrees(self.slope)

    @property
    def mean_slope(self) -> float:
        """The ground's mean slope (rad, positive up along +x): the incline's, or a flight's rise over run."""
        return self.stairs.mean_slope if self.stairs is not None else self.slope

    def height(self, x: float) -> float:
        """Ground height (m) under horizontal position ``x``."""
        if self.stairs is not None:
            return self.stairs.height(x)
        return math.tan(self.slope) * x

    def normal(self, x: float) -> tuple[float, float]:
        """Unit ground normal (nx, nz) under ``x``."""
        return -math.sin(self.slope), math.cos(self.slope)

    def penetration(self, centre: np.ndarray, radius: float) -> tuple[float, np.ndarray]:
        """How deep a disc of ``radius`` at ``centre`` (x, z) reaches into the ground, and the unit
        normal along which the ground pushes it out (negative depth: clear of the ground)."""
        if self.stairs is None:  # the incline's surface passes through the origin
            normal = np.array(self.normal(0.0))
            return radius - float(centre @ normal), normal
        start, end = self._profile[:-1], self._profile[1:]
        along = end - start
        share = np.clip(((centre - start) * along).sum(axis=1) / (along * along).sum(axis=1), 0.0, 1.0)
        offsets = centre - (start + share[:, None] * along)
        distances = np.hypot(offsets[:, 0], offsets[:, 1])
        nearest = int(np.argmin(distances))
        distance = float(distances[nearest])
        if distance < 1e-9:
            return radius, np.array([0.0, 1.0])
        outward = offsets[nearest] / distance
        if centre[1] < self.stairs.height(float(centre[0])):  # inside a step: push out the nearest way
            return radius + distance, -outward
        return radius - distance, outward
