"""b3d-3link-10dof: the spatial 3-link biped with frontal hip joints (4.2.4, Table 4.6, Figs 4.23-4.24): a 6-DOF
body and two 2-DOF legs with kinematic extensions, 10 DOF.  Masses and lengths by analogy: b3d-3link's (Table 6.21)."""

from bipeds.urdf.bodies._spatial import TORSO_BASE, row
from bipeds.urdf.bodies.b3d_3link import EXTENSIONS, LEG, LINKS, PADS
from bipeds.urdf.dh import SpatialBody
from bipeds.urdf.parameters import HIP_HALF_WIDTH
from bipeds.urdf.record import SPATIAL_TASKS, BodyRecord, SagittalTwin

RECORD = BodyRecord(
    parameters=SpatialBody(
        key="b3d-3link-10dof",
        thesis="4.2.4, Table 4.6",
        description="spatial biped: body + two legs on 2-DOF hips with kinematic extensions, point feet, 10 DOF",
        rows=(*TORSO_BASE,
              row(90.0, 0.0, -HIP_HALF_WIDTH, -90.0, "left_hip_frame", "left_hip", "sagittal_hip"),  # theta_4
              row(90.0, 0.0, 0.0, 0.0, "left_leg", "left_frontal_hip", "frontal_hip"),  # theta_5
              row(0.0, LEG, 0.0, 0.0, "left_leg_end"),
              row(90.0, 0.0, HIP_HALF_WIDTH, -90.0, "right_hip_frame", "right_hip", "sagittal_hip", parent=6),
              row(90.0, 0.0, 0.0, 0.0, "right_leg", "right_frontal_hip", "frontal_hip"),  # theta_7
              row(0.0, LEG, 0.0, 0.0, "right_leg_end")),
        links=LINKS,
        extensions=EXTENSIONS,
        pads=PADS,
    ),
    tasks=SPATIAL_TASKS,
    sagittal_twin=SagittalTwin("5.11", "b2d-3link", "walk"),  # Table 6.16's links
)
