"""b2d-3link: the planar 3-link biped (4.2.2, 6.2.1, 6.3.1): body + two legs with kinematic extensions, 5 DOF.

The thesis gives two parameter sets: unequal legs for balancing (Table 6.7) and equal
0.5 m legs for walking (Table 6.16); each task runs on the set its thesis section used.
"""

from dataclasses import replace

from bipeds.urdf.parameters import BodyParameters, Pad, extension_leg, torso
from bipeds.urdf.record import SAGITTAL_BIPED_TASKS, BodyRecord, InitialCondition, LqrWeights, WalkingTuning

BALANCE = BodyParameters(
    key="b2d-3link",
    thesis="4.2.2, 6.2.1, Table 6.7 (balancing set)",
    description="planar biped: body + two unequal legs (1.2 m, 1.0 m) with kinematic extensions, 5 DOF",
    # Table 6.7: body 2.0 kg / 2.0 m, leg 1 1.0 kg / 1.2 m, leg 2 1.0 kg / 1.0 m
    segments=(torso(2.0, 2.0), *extension_leg("left", 1.0, 1.2), *extension_leg("right", 1.0, 1.0)),
    pads=(Pad("left_foot_pad", "left_extension"), Pad("right_foot_pad", "right_extension")),
    pinned_at="left_foot_pad",
    variant="balance",
)
WALK = replace(
    BALANCE,
    thesis="4.2.2, 6.3.1, Table 6.16 (walking set)",
    description="planar biped: body + two 0.5 kg, 0.5 m legs with kinematic extensions, 5 DOF",
    # Table 6.16: body 2.0 kg / 2.0 m, legs 0.5 kg / 0.5 m
    segments=(torso(2.0, 2.0), *extension_leg("left", 0.5, 0.5), *extension_leg("right", 0.5, 0.5)),
    variant="walk",
)

RECORD = BodyRecord(
    parameters=BALANCE,
    variants={"balance": BALANCE, "walk": WALK},
    tasks=SAGITTAL_BIPED_TASKS,
    task_variants={"drop": "balance", "balance": "balance", "walk": "walk", "incline": "walk", "stairs": "walk"},
    drop=InitialCondition("Table 6.8", 0.0, 0.0, 1.65, 0.0, {"torso": 1.3, "left_leg": -1.3, "right_leg": -1.3}),
    # 6.2.1 one foot: Q = diag(50, 8, 50, 5, 120, 5), R = diag(1, 0.5)
    lqr_weights=LqrWeights("6.2.1", ("torso", "left_leg", "right_leg"), (50.0, 8.0, 50.0, 5.0, 120.0, 5.0),
                           ("left_hip", "right_hip"), (1.0, 0.5)),
    matching_monoped="m2d-2link",
    # Slow on a flight (0.35-0.45 m/s, integral near -0.35 m), a held speed integral ran away to
    # 1-2.5 m/s on the level beyond and fell: it unwinds (stairs down, seeds 0-29: 29 of 30).  Leaning
    # its 2 m body back downhill shifts the CG about 3 cm back at -5 deg, a fifth of its 0.17 m steps,
    # and brakes it until it dawdles: it leans forward uphill only (-5 deg, seeds 0-49: 50 of 50).
    walking=WalkingTuning(unwinds=True, leans_back=False),
)
