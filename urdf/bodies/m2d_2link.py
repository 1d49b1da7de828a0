"""m2d-2link: the planar 2-link monoped (4.2.1, 6.1.1): body + leg with a kinematic extension, 4 DOF."""

from bipeds.urdf.parameters import BodyParameters, Pad, extension_leg, torso
from bipeds.urdf.record import MONOPED_TASKS, BodyRecord, InitialCondition, LqrWeights

RECORD = BodyRecord(
    # Table 6.1: body 2.0 kg / 2.0 m, leg 1.0 kg / 1.0 m
    parameters=BodyParameters(
        key="m2d-2link",
        thesis="4.2.1, 6.1.1, Table 6.1",
        description="planar monoped: body + leg with kinematic extension, 4 DOF",
        segments=(torso(2.0, 2.0), *extension_leg("", 1.0, 1.0)),
        pads=(Pad("foot_pad", "extension"),),
        pinned_at="foot_pad",
    ),
    tasks=MONOPED_TASKS,
    drop=InitialCondition("Table 6.2", 0.0, 2.0, 1.1, 5.0, {"torso": 1.77, "leg": -1.57}),
    # 6.1.1: Q = diag(50, 1, 50, 1) on (leg, leg rate, body, body rate), R = 100
    lqr_weights=LqrWeights("6.1.1", ("leg", "torso"), (50.0, 1.0, 50.0, 1.0), ("hip",), (100.0,)),
)
