"""m2d-3link: the planar 3-link monoped (4.2.1, 6.1.2): body, thigh, shank, 5 DOF."""

from bipeds.urdf.parameters import BodyParameters, Pad, knee_leg, torso
from bipeds.urdf.record import MONOPED_TASKS, BodyRecord, InitialCondition, LqrWeights

RECORD = BodyRecord(
    # Table 6.3: body 2.0 kg / 2.0 m, thigh and shank 0.5 kg / 0.5 m
    parameters=BodyParameters(
        key="m2d-3link",
        thesis="4.2.1, 6.1.2, Table 6.3",
        description="planar monoped: body, thigh, shank, 5 DOF",
        segments=(torso(2.0, 2.0), *knee_leg("", thigh=(0.5, 0.5), shank=(0.5, 0.5))),
        pads=(Pad("foot_pad", "shank"),),
        pinned_at="foot_pad",
    ),
    tasks=MONOPED_TASKS,
    drop=InitialCondition("Table 6.4", 0.0, 2.0, 1.0, 5.0, {"torso": 1.47, "thigh": -1.97, "shank": -2.02}),
    # 6.1.2: Q = diag(5, 50, 5, 50, 50, 50), R = I (knee, hip)
    lqr_weights=LqrWeights("6.1.2", ("shank", "thigh", "torso"), (5.0, 50.0, 5.0, 50.0, 50.0, 50.0),
                           ("knee", "hip"), (1.0, 1.0)),
)
