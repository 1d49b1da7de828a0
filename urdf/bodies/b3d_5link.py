"""b3d-5link: the spatial 5-link biped (4.2.4, Table 4.7, Figs 4.25-4.26): a 6-DOF body and two 3-DOF legs
(2-DOF hip, knee) on point feet, 12 DOF.  Masses and lengths by analogy: the planar b2d-5link's (Table 6.9)."""

from bipeds.urdf.bodies._spatial import TORSO_BASE, row
from bipeds.urdf.dh import UP, SpatialBody, SpatialLink
from bipeds.urdf.parameters import HIP_HALF_WIDTH, PAD_RADIUS
from bipeds.urdf.record import SPATIAL_TASKS, BodyRecord, SagittalTwin

THIGH, SHANK = 0.5, 0.5  # L_3 = L_6, L_4 = L_7, m


def leg(side: str, lateral: float, parent: int | None) -> tuple:
    """Rows 7-10 (leg 1, left) or 11-14 (leg 2, right, footnote: i - 1 = 6)."""
    return (row(90.0, 0.0, lateral, -90.0, f"{side}_hip_frame", f"{side}_hip", "sagittal_hip", parent),
            row(90.0, 0.0, 0.0, 0.0, f"{side}_thigh", f"{side}_frontal_hip", "frontal_hip"),
            row(-90.0, THIGH, 0.0, 0.0, f"{side}_shank", f"{side}_knee", "knee"),
            row(0.0, SHANK, 0.0, 0.0, f"{side}_shank_end"))


RECORD = BodyRecord(
    parameters=SpatialBody(
        key="b3d-5link",
        thesis="4.2.4, Table 4.7",
        description="spatial biped: body + two legs of thigh and shank on 2-DOF hips, point feet, 12 DOF",
        rows=(*TORSO_BASE, *leg("left", -HIP_HALF_WIDTH, None), *leg("right", HIP_HALF_WIDTH, 6)),
        links={"torso": SpatialLink(2.0, 2.0, "body", direction=UP),
               **{f"{side}_{part}": SpatialLink(0.5, 0.5, part, side)
                  for side in ("left", "right") for part in ("thigh", "shank")}},
        pads=tuple((f"{side}_foot_pad", f"{side}_shank_end", (0.0, 0.0, PAD_RADIUS)) for side in ("left", "right")),
        damping=0.1,
    ),
    tasks=SPATIAL_TASKS,
    sagittal_twin=SagittalTwin("5.11", "b2d-5link"),  # Table 6.9's links
)
