"""b2d-5link: the planar 5-link biped (4.2.2, 6.2.2, 6.3.2): body + two legs of thigh and shank, 7 DOF."""

from bipeds.urdf.parameters import BodyParameters, Pad, knee_leg, torso
from bipeds.urdf.record import SAGITTAL_BIPED_TASKS, BodyRecord, InitialCondition, LqrWeights, WalkingTuning

FIVE_LINK_ORDER = ("torso", "left_thigh", "left_shank", "right_thigh", "right_shank")
FIVE_LINK_Q = (50.0, 10.0, 50.0, 5.0, 50.0, 5.0, 100.0, 10.0, 50.0, 5.0)  # 6.2.2

RECORD = BodyRecord(
    # Tables 6.9 / 6.18: body 2.0 kg / 2.0 m, thighs and shanks 0.5 kg / 0.5 m
    parameters=BodyParameters(
        key="b2d-5link",
        thesis="4.2.2, 6.2.2, 6.3.2, Tables 6.9 / 6.18",
        description="planar biped: body + two legs of thigh and shank, 7 DOF",
        segments=(torso(2.0, 2.0), *knee_leg("left", thigh=(0.5, 0.5), shank=(0.5, 0.5)),
                  *knee_leg("right", thigh=(0.5, 0.5), shank=(0.5, 0.5))),
        pads=(Pad("left_foot_pad", "left_shank"), Pad("right_foot_pad", "right_shank")),
        pinned_at="left_foot_pad",
    ),
    tasks=SAGITTAL_BIPED_TASKS,
    drop=InitialCondition("Table 6.10", 0.0, 0.0, 1.5, 0.0,
                          {"torso": 1.45, "left_thigh": -1.5, "left_shank": -1.5,
                           "right_thigh": -1.5, "right_shank": -1.5}),
    # 6.2.2 one foot: Q = diag(50, 10, 50, 5, 50, 5, 100, 10, 50, 5), R = I
    lqr_weights=LqrWeights("6.2.2", FIVE_LINK_ORDER, FIVE_LINK_Q,
                           ("left_hip", "left_knee", "right_hip", "right_knee"), (1.0, 1.0, 1.0, 1.0)),
    matching_monoped="m2d-3link",
    # On point feet, with no ankle to brake, it ran down a flight at 0.6-0.8 m/s with the shared brake
    # gain of 0.1 s, too fast in 2 of 10 seeds riding 0.75 of the ramp: it brakes harder and yields fully.
    walking=WalkingTuning(brake_gain=0.2, stairs_yield=1.0),
)
