"""b2d-7link: the planar 7-link biped (4.2.2, 6.2.3, 6.3.3): body + two legs of thigh, shank and foot with
heel and toe pads, 9 DOF."""

from bipeds.urdf.bodies.b2d_5link import FIVE_LINK_ORDER, FIVE_LINK_Q
from bipeds.urdf.parameters import BodyParameters, foot_pads, knee_leg, torso
from bipeds.urdf.record import SAGITTAL_BIPED_TASKS, BodyRecord, InitialCondition, LqrWeights

RECORD = BodyRecord(
    # Tables 6.11 / 6.20: body 2.0 kg / 2.0 m, thighs and shanks 0.5 kg / 0.5 m, feet 0.2 kg / 0.3 m
    parameters=BodyParameters(
        key="b2d-7link",
        thesis="4.2.2, 6.2.3, 6.3.3, Tables 6.11 / 6.20",
        description="planar biped: body + two legs of thigh, shank and foot with heel and toe pads, 9 DOF",
        segments=(torso(2.0, 2.0),
                  *knee_leg("left", thigh=(0.5, 0.5), shank=(0.5, 0.5), foot=(0.2, 0.3)),
                  *knee_leg("right", thigh=(0.5, 0.5), shank=(0.5, 0.5), foot=(0.2, 0.3))),
        pads=(*foot_pads("left", 0.3), *foot_pads("right", 0.3)),
        pinned_at="left_ankle",
    ),
    tasks=SAGITTAL_BIPED_TASKS,
    drop=InitialCondition("Table 6.12", 0.0, 1.0, 1.5, 2.0,
                          {"torso": 1.47, "left_thigh": -1.37, "left_shank": -1.77, "left_foot": -0.2,
                           "right_thigh": -1.37, "right_shank": -1.77, "right_foot": -0.2}),
    # 6.2.3 one foot gives only R: R = diag(20, 1, 1, 1, 1), the 20 on the ankle (on the hip the gains are 85 %
    # off); the thesis prints no Q for it, so 6.2.2's is used, and it reproduces the printed K within 1.1 %
    # (median) on 4.2.2's model with a decoupled free foot (tests/test_bipeds.py)
    lqr_weights=LqrWeights("6.2.3 (R), 6.2.2 (Q)", FIVE_LINK_ORDER, FIVE_LINK_Q,
                           ("left_ankle", "left_hip", "left_knee", "right_hip", "right_knee"),
                           (20.0, 1.0, 1.0, 1.0, 1.0)),
    matching_monoped="m2d-4link",
)
