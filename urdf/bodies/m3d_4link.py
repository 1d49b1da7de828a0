"""m3d-4link: the spatial 4-link monoped (4.2.3, Table 4.4, Fig 4.20): a 6-DOF body and a 4-DOF leg (2-DOF hip,
knee, ankle) with a foot on heel and toe pads, 10 DOF.  Masses and lengths are the planar m2d-4link's (Table 6.5);
the ankle height is the foot model's (4.2.3: no frame is added for it)."""

from bipeds.urdf.bodies._spatial import TORSO_BASE, row
from bipeds.urdf.dh import FORWARD, UP, SpatialBody, SpatialLink, foot_pads
from bipeds.urdf.parameters import FOOT_HEEL
from bipeds.urdf.record import SPATIAL_MONOPED_TASKS, BodyRecord, SagittalTwin

THIGH, SHANK, FOOT = 0.5, 0.5, 0.3  # L_2, L_3 and the foot, m (Table 6.5)
ROWS = (*TORSO_BASE,
        row(90.0, 0.0, 0.0, -90.0, "hip_frame", "hip", "sagittal_hip"),  # theta_4 - 90 deg
        row(90.0, 0.0, 0.0, 0.0, "thigh", "frontal_hip", "frontal_hip"),  # theta_5
        row(90.0, THIGH, 0.0, 0.0, "shank", "knee", "knee"),  # theta_6
        row(0.0, SHANK, 0.0, 0.0, "foot", "ankle", "ankle"))  # theta_7

RECORD = BodyRecord(
    parameters=SpatialBody(
        key="m3d-4link",
        thesis="4.2.3, Table 4.4",
        description="spatial monoped: body, thigh, shank and foot (heel and toe pads) on a 2-DOF hip, knee and "
                    "ankle, 10 DOF",
        rows=ROWS,
        links={"torso": SpatialLink(2.0, 2.0, "body", direction=UP), "thigh": SpatialLink(0.5, THIGH, "thigh"),
               "shank": SpatialLink(0.5, SHANK, "shank"),
               "foot": SpatialLink(0.2, FOOT, "foot", direction=FORWARD, start=-FOOT_HEEL)},
        pads=foot_pads("", "foot", FOOT),
        damping=0.1,
    ),
    tasks=SPATIAL_MONOPED_TASKS,
    sagittal_twin=SagittalTwin("5.11", "m2d-4link"),  # Table 6.5's links
)
