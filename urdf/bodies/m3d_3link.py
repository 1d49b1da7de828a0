"""m3d-3link: the spatial 3-link monoped (4.2.3, Table 4.3, Fig 4.19): a 6-DOF body and a 3-DOF leg (2-DOF hip,
knee), 9 DOF.  Masses and lengths are the planar m2d-3link's (Table 6.3)."""

from bipeds.urdf.bodies._spatial import TORSO_BASE, row
from bipeds.urdf.dh import UP, SpatialBody, SpatialLink
from bipeds.urdf.parameters import PAD_RADIUS
from bipeds.urdf.record import SPATIAL_MONOPED_TASKS, BodyRecord, SagittalTwin

THIGH, SHANK = 0.5, 0.5  # L_2, L_3, m (Table 6.3)

RECORD = BodyRecord(
    parameters=SpatialBody(
        key="m3d-3link",
        thesis="4.2.3, Table 4.3",
        description="spatial monoped: body, thigh and shank on a 2-DOF hip and a knee, point foot, 9 DOF",
        rows=(*TORSO_BASE,
              row(90.0, 0.0, 0.0, -90.0, "hip_frame", "hip", "sagittal_hip"),  # theta_4 - 90 deg
              row(90.0, 0.0, 0.0, 0.0, "thigh", "frontal_hip", "frontal_hip"),  # theta_5
              row(90.0, THIGH, 0.0, 0.0, "shank", "knee", "knee"),  # theta_6
              row(0.0, SHANK, 0.0, 0.0, "shank_end")),
        links={"torso": SpatialLink(2.0, 2.0, "body", direction=UP), "thigh": SpatialLink(0.5, THIGH, "thigh"),
               "shank": SpatialLink(0.5, SHANK, "shank")},
        pads=(("foot_pad", "shank_end", (0.0, 0.0, PAD_RADIUS)),),
        damping=0.1,
    ),
    tasks=SPATIAL_MONOPED_TASKS,
    sagittal_twin=SagittalTwin("5.11", "m2d-3link"),  # Table 6.3's links
)
