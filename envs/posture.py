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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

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
    """The posture of ``reading`` (see the module docstring); ``body_goal`` is the body link's
    balanced angle (upright, or a tilted one-leg equilibrium: bf2d-3link, eq 5.26)."""
    contact = reading.pad_contact.tolist()
    xs = [x for (x, _), c in zip(reading.pad_positions.tolist(), contact) if c]
    if not xs:  # in the air: the support is where the pads are
        xs = reading.pad_positions[:, 0].tolist()
    x, _ = reading.com.tolist()
    vx, vz = reading.com_velocity.tolist()
    upright = abs(float(reading.link_angles[0]) - body_goal)
    if reading.touching_links:
        reason = f"fall: {reading.touching_links[0]} touched the ground"
    elif upright > FALL_ANGLE:
        reason = "fall: body tipped past the fall angle"
    else:
        reason = None
    return Posture(upright, max(min(xs) - x, 0.0, x - max(xs)), math.hypot(vx, vz),
                   abs(float(reading.link_rates[0])), any(contact), reason)
