"""The balanced posture: the one definition of success and falling.

Drop, balance and incline all succeed when, at the end of the episode, the
body is *balanced and still*: a pad on the ground, the body link within
``UPRIGHT_TOLERANCE`` of upright (pi/2, thesis convention), the centre of mass
within ``CG_TOLERANCE`` horizontally of the support (the contacting pads'
span, 3.3.1), and the centre of mass and body link nearly at rest.  A body
falls when a link other than a pad touches the ground or the body link tips
past ``FALL_ANGLE``.
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.envs.body import Reading

UPRIGHT_TOLERANCE = 0.15  # rad
CG_TOLERANCE = 0.05  # m
SPEED_TOLERANCE = 0.10  # m/s, centre-of-mass speed
RATE_TOLERANCE = 0.30  # rad/s, body-link angular rate
FALL_ANGLE = 1.0  # rad from upright


def upright_error(reading: Reading) -> float:
    """|body angle - pi/2| in rad (the body link is the first link)."""
    return abs(reading.link_angles[0] - math.pi / 2)


def support_span(reading: Reading) -> tuple[float, float]:
    """x-interval of the contacting pads, or of all pads when none touches."""
    xs = reading.pad_positions[reading.pad_contact, 0] if reading.pad_contact.any() else reading.pad_positions[:, 0]
    return float(xs.min()), float(xs.max())


def cg_offset(reading: Reading) -> float:
    """Horizontal distance (m) of the centre of mass outside the support span."""
    low, high = support_span(reading)
    x = float(reading.com[0])
    return max(low - x, 0.0, x - high)


def is_balanced(reading: Reading) -> bool:
    """Balanced and still (see the module docstring for the thresholds)."""
    return bool(
        reading.pad_contact.any()
        and upright_error(reading) < UPRIGHT_TOLERANCE
        and cg_offset(reading) < CG_TOLERANCE
        and float(np.hypot(*reading.com_velocity)) < SPEED_TOLERANCE
        and abs(reading.link_rates[0]) < RATE_TOLERANCE
    )


def fall_reason(reading: Reading) -> str | None:
    """Why the body has fallen, or None while it has not."""
    if reading.touching_links:
        return f"fall: {reading.touching_links[0]} touched the ground"
    if upright_error(reading) > FALL_ANGLE:
        return "fall: body tipped past the fall angle"
    return None
