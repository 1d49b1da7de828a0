"""m2d-4link: the planar 4-link monoped (4.2.1, 6.1.3): body, thigh, shank, foot with heel and toe pads, 6 DOF."""

from bipeds.urdf.parameters import BodyParameters, foot_pads, knee_leg, torso
from bipeds.urdf.record import MONOPED_TASKS, BodyRecord, InitialCondition, LqrWeights

RECORD = BodyRecord(
    # Table 6.5: body 2.0 kg / 2.0 m, thigh and shank 0.5 kg / 0.5 m, foot 0.2 kg / 0.3 m
    parameters=BodyParameters(
        key="m2d-4link",
        thesis="4.2.1, 6.1.3, Table 6.5",
        description="planar monoped: body, thigh, shank, foot with heel and toe pads, 6 DOF",
        segments=(torso(2.0, 2.0), *knee_leg("", thigh=(0.5, 0.5), shank=(0.5, 0.5), foot=(0.2, 0.3))),
        pads=foot_pads("", 0.3),
        pinned_at="ankle",
    ),
    tasks=MONOPED_TASKS,
    drop=InitialCondition("Table 6.6", 0.0, 2.0, 1.0, 5.0,
                          {"torso": 1.47, "thigh": -1.97, "shank": -2.02, "foot": 0.0}),
    # 6.1.3: 6.1.2's Q, R = diag(50, 1, 1) (ankle, knee, hip)
    lqr_weights=LqrWeights("6.1.3", ("shank", "thigh", "torso"), (5.0, 50.0, 5.0, 50.0, 50.0, 50.0),
                           ("ankle", "knee", "hip"), (50.0, 1.0, 1.0)),
)
