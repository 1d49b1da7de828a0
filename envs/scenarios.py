"""The thesis' named initial conditions of the planar monopeds and bipeds.

Each is the hip position and velocity and the absolute link angles of the
nonlinear model (x, y of the thesis are the hip; y is height, here z).  The
bipeds' theta_2.. are leg 1 then leg 2 (4.2.2: thigh, shank; the 7-link's
theta_6, theta_7 are the feet, eqs 4.105-4.106); leg 1 is "left" here.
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
    "b2d-3link": InitialCondition("Table 6.8", 0.0, 0.0, 1.65, 0.0,
                                  {"torso": 1.3, "left_leg": -1.3, "right_leg": -1.3}),
    "b2d-5link": InitialCondition("Table 6.10", 0.0, 0.0, 1.5, 0.0,
                                  {"torso": 1.45, "left_thigh": -1.5, "left_shank": -1.5,
                                   "right_thigh": -1.5, "right_shank": -1.5}),
    "b2d-7link": InitialCondition("Table 6.12", 0.0, 1.0, 1.5, 2.0,
                                  {"torso": 1.47, "left_thigh": -1.37, "left_shank": -1.77, "left_foot": -0.2,
                                   "right_thigh": -1.37, "right_shank": -1.77, "right_foot": -0.2}),
}

# balancing test cases given relative to the linearised equilibrium: link -> (angle offset, rate)
THESIS_BALANCES: dict[str, tuple[str, dict]] = {
    # Table 6.14, in the order of the frontal equations (4.107-4.109, A.5) that 6.2.4's Q and K use:
    # theta_1 (stance leg) 0.05, rate 0.5; theta_2 (body) 0, rate -1.0; theta_3 (free leg) -0.1
    "bf2d-3link": ("Table 6.14", {"left_leg": (0.05, 0.5), "torso": (0.0, -1.0), "right_leg": (-0.1, 0.0)}),
}
