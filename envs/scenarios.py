"""The thesis' named initial conditions for the planar monopeds.

Each is the hip position and velocity and the absolute link angles of the
nonlinear model (x, y of the thesis are the hip; y is height, here z).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class InitialCondition:
    """Hip position / velocity and absolute link angles (rad) and rates."""

    source: str
    x: float
    xd: float
    z: float
    zd: float
    angles: dict = field(default_factory=dict)
    rates: dict = field(default_factory=dict)


THESIS_DROPS: dict[str, InitialCondition] = {
    "m2d-2link": InitialCondition("Table 6.2", 0.0, 2.0, 1.1, 5.0, {"torso": 1.77, "leg": -1.57}),
    "m2d-3link": InitialCondition("Table 6.4", 0.0, 2.0, 1.0, 5.0, {"torso": 1.47, "thigh": -1.97, "shank": -2.02}),
    "m2d-4link": InitialCondition(
        "Table 6.6", 0.0, 2.0, 1.0, 5.0, {"torso": 1.47, "thigh": -1.97, "shank": -2.02, "foot": 0.0}
    ),
}
