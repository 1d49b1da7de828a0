"""Balance foot placement for a landing (thesis 5.6.2, eqs 5.7-5.19).

A body falling with horizontal velocity must touch down with its foot where
the kinetic energy left after impact just lifts the centre of gravity over the
foot: the CG path is a parabola until touchdown (5.8-5.12), energy is
conserved in flight (5.14, 5.15), and after touchdown the body is a point
mass on a massless virtual leg of length ``l_cg`` (5.16, 5.17) that rotates
from angle theta to the vertical (5.18, 5.19).  The impact keeps only the
velocity component perpendicular to the virtual leg.  With ``v_x`` constant
(5.13) and ``v_z`` at touchdown from (5.12) the condition on theta is::

    v_x cos(theta) + v_z(theta) sin(theta) = 2 sqrt(g l_cg) sin(theta / 2)

(the signed square root of 5.19), solved by Newton-Raphson (Appendix B.2).
theta > 0 puts the foot ahead of the CG (+x).
"""

from __future__ import annotations

import math

from bipeds.urdf.parameters import GRAVITY


def _touchdown_speed(theta: float, height: float, vz: float, l_cg: float, g: float) -> tuple[float, float]:
    """Vertical velocity at touchdown (5.12) and its derivative in theta."""
    s2 = vz * vz + 2.0 * g * (height - l_cg * math.cos(theta))
    if s2 <= 1e-12:
        return 0.0, 0.0
    s = math.sqrt(s2)
    return -s, -g * l_cg * math.sin(theta) / s


def touchdown_angle(height: float, vx: float, vz: float, l_cg: float, g: float = GRAVITY,
                    tolerance: float = 1e-9, max_iterations: int = 50) -> float:
    """Virtual-leg angle (rad from vertical) at which the foot should land.

    Args:
        height: centre-of-gravity height above the landing surface now, m.
        vx, vz: centre-of-gravity velocity now, m/s.
        l_cg: distance from the foot to the centre of gravity, m.
    """
    if l_cg <= 0.0 or height <= 0.0:
        raise ValueError(f"l_cg and height must be > 0, got l_cg={l_cg!r}, height={height!r}")
    root = math.sqrt(g * l_cg)
    theta = 0.0
    for _ in range(max_iterations):
        vz_td, dvz = _touchdown_speed(theta, height, vz, l_cg, g)
        f = vx * math.cos(theta) + vz_td * math.sin(theta) - 2.0 * root * math.sin(theta / 2.0)
        df = -vx * math.sin(theta) + vz_td * math.cos(theta) + dvz * math.sin(theta) - root * math.cos(theta / 2.0)
        step = f / df
        theta = max(-1.2, min(1.2, theta - step))
        if abs(step) < tolerance:
            break
    return theta


def time_to_ground(fall: float, vertical_speed: float) -> float:
    """Seconds until a point ``fall`` m above the ground (at least 0), moving up at ``vertical_speed`` m/s
    on the centre of gravity's parabola, meets it."""
    fall = max(fall, 0.0)
    return (vertical_speed + math.sqrt(vertical_speed ** 2 + 2 * GRAVITY * fall)) / GRAVITY
