"""The balanced posture: the one definition of success and falling.

Drop, balance and incline all succeed when, at the end of the episode, the
body has been *balanced and still* for the last ``SETTLE_TIME`` seconds
without a break (so a foot that chatters on and off the ground, or a body
that swings through upright, does not count): a pad on the ground, the body link within
``UPRIGHT_TOLERANCE`` of upright (pi/2, thesis convention), the centre of mass
within ``CG_TOLERANCE`` horizontally of the support (the contacting pads'
span, 3.3.1), and the centre of mass and body link nearly at rest.  A body
falls when a link other than a pad touches the ground or the body link tips
past ``FALL_ANGLE``.

A spatial body is judged the same way in 3D: its body link's tilt is the angle
between its upright axis and the vertical (in any direction), the support is the
convex hull of the contacting pads on the ground plane (a segment for two point
feet), and the speeds are of the 3D centre-of-mass velocity and angular velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bipeds.urdf.physics import Reading

UPRIGHT_TOLERANCE = 0.15  # rad
CG_TOLERANCE = 0.05  # m
SPEED_TOLERANCE = 0.10  # m/s, centre-of-mass speed
RATE_TOLERANCE = 0.30  # rad/s, body-link angular rate
FALL_ANGLE = 1.0  # rad from upright
SETTLE_TIME = 0.25  # s the posture must hold before it counts as success


@dataclass(frozen=True, slots=True)
class Posture:
    """The posture figures of one reading (computed once per step)."""

    upright_error: float  # rad, |body angle - its balanced angle| (pi/2: upright)
    cg_offset: float  # m the centre of mass lies outside the support span
    speed: float  # m/s of the centre of mass
    rate: float  # rad/s of the body link
    supported: bool  # a pad touches the ground
    fall_reason: str | None

    @property
    def balanced(self) -> bool:
        """Balanced and still, and not fallen."""
        return (self.supported and self.fall_reason is None and self.upright_error < UPRIGHT_TOLERANCE
                and self.cg_offset < CG_TOLERANCE and self.speed < SPEED_TOLERANCE
                and self.rate < RATE_TOLERANCE)


def assess(reading: Reading, body_goal: float = math.pi / 2) -> Posture:
    """The posture of ``reading`` (see the module docstring); ``body_goal`` is a planar body link's
    balanced angle (upright, or a tilted one-leg equilibrium: bf2d-3link, eq 5.26)."""
    if not len(reading.link_angles):
        return _assess_spatial(reading)
    contact = reading.pad_contact.tolist()
    xs = [x for (x, _), c in zip(reading.pad_positions.tolist(), contact) if c]
    if not xs:  # in the air: the support is where the pads are
        xs = reading.pad_positions[:, 0].tolist()
    x, _ = reading.com.tolist()
    vx, vz = reading.com_velocity.tolist()
    upright = abs(float(reading.link_angles[0]) - body_goal)
    return Posture(upright, max(min(xs) - x, 0.0, x - max(xs)), math.hypot(vx, vz),
                   abs(float(reading.link_rates[0])), any(contact), fall_reason(reading, upright))


def fall_reason(reading: Reading, upright: float) -> str | None:
    """Why the body has fallen (a non-pad link on the ground, or tipped ``upright`` rad past
    ``FALL_ANGLE``), or ``None``."""
    if reading.touching_links:
        return f"fall: {reading.touching_links[0]} touched the ground"
    if upright > FALL_ANGLE:
        return "fall: body tipped past the fall angle"
    return None


def tilt(body_rotation: np.ndarray) -> float:
    """Angle (rad) between the body link's upright axis and the vertical."""
    return math.acos(max(-1.0, min(1.0, float(body_rotation[2, 2]))))


def _assess_spatial(reading: Reading) -> Posture:
    contact = reading.pad_contact.tolist()
    pads = reading.pad_positions_3d.tolist()
    points = [pad for pad, touching in zip(pads, contact) if touching] or pads
    upright = tilt(reading.body_rotation)
    vx, vy, vz = reading.com_velocity_3d.tolist()
    wx, wy, wz = reading.body_rate.tolist()
    return Posture(upright, outside_support(reading.com_3d, points), math.sqrt(vx * vx + vy * vy + vz * vz),
                   math.sqrt(wx * wx + wy * wy + wz * wz), any(contact), fall_reason(reading, upright))


def outside_support(point, pads) -> float:
    """How far (m) ``point`` (x, y) lies outside the convex hull of ``pads`` (rows of x, y) on the ground
    plane (0 inside).  Plain floats: a handful of points costs less this way than through numpy."""
    x, y = float(point[0]), float(point[1])
    hull = _convex_hull([(float(a), float(b)) for a, b, *_ in pads])
    if len(hull) == 1:
        return math.hypot(x - hull[0][0], y - hull[0][1])
    inside = len(hull) > 2
    nearest = math.inf
    for (ax, ay), (bx, by) in zip(hull, hull[1:] + hull[:1]):
        ex, ey, ox, oy = bx - ax, by - ay, x - ax, y - ay
        if inside and ex * oy - ey * ox < 0.0:  # right of a counter-clockwise edge
            inside = False
        along = min(max((ox * ex + oy * ey) / max(ex * ex + ey * ey, 1e-18), 0.0), 1.0)
        nearest = min(nearest, math.hypot(ox - along * ex, oy - along * ey))
    return 0.0 if inside else nearest


def _convex_hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The convex hull of a few 2D points, counter-clockwise (Andrew's monotone chain); one or two
    points where they are all one point or on one line."""
    order = sorted(points)

    def half(sequence):
        chain = []
        for p in sequence:
            px, py = p
            while len(chain) >= 2:
                (ax, ay), (bx, by) = chain[-2], chain[-1]
                if (bx - ax) * (py - ay) - (by - ay) * (px - ax) > 0.0:  # a left turn: b stays
                    break
                chain.pop()
            chain.append(p)
        return chain[:-1]

    hull = half(order) + half(order[::-1])
    if len(hull) > 2:
        return hull
    return [order[0]] if order[0] == order[-1] else [order[0], order[-1]]
