"""m3d-2link: the spatial 2-link monoped (4.2.3, Table 4.2, Figs 4.17-4.18): a 6-DOF body and a 2-DOF leg
with a kinematic extension, 8 DOF.  Masses and lengths are the planar m2d-2link's (Table 6.1)."""

from bipeds.urdf.bodies._spatial import TORSO_BASE, row
from bipeds.urdf.dh import UP, SpatialBody, SpatialLink
from bipeds.urdf.parameters import PAD_RADIUS
from bipeds.urdf.record import SPATIAL_MONOPED_TASKS, BodyRecord, SagittalTwin

LEG = 1.0  # L_2, m (Table 6.1)

RECORD = BodyRecord(
    parameters=SpatialBody(
        key="m3d-2link",
        thesis="4.2.3, Table 4.2",
        description="spatial monoped: body + leg with a 2-DOF hip and a kinematic extension, 8 DOF",
        rows=(*TORSO_BASE,
              row(90.0, 0.0, 0.0, -90.0, "hip_frame", "hip", "sagittal_hip"),  # theta_4 - 90 deg
              row(90.0, 0.0, 0.0, 0.0, "leg", "frontal_hip", "frontal_hip"),  # theta_5
              row(0.0, LEG, 0.0, 0.0, "leg_end")),  # the leg's end, where the extension sits
        links={"torso": SpatialLink(2.0, 2.0, "body", direction=UP), "leg": SpatialLink(1.0, LEG, "leg")},
        extensions=("leg_end",),
        pads=(("foot_pad", "extension", (0.0, 0.0, PAD_RADIUS)),),
    ),
    tasks=SPATIAL_MONOPED_TASKS,
    sagittal_twin=SagittalTwin("5.11", "m2d-2link"),  # Table 6.1's links
)
