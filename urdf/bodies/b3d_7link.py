"""b3d-7link: the spatial 7-link biped (4.2.4, Table 4.8, Figs 4.27-4.28): a 6-DOF body and two 4-DOF legs
(2-DOF hip, knee, ankle) with feet on heel and toe pads, 14 DOF.  Masses and lengths by analogy: the planar
b2d-7link's (Table 6.11); the ankle height is the foot model's (4.2.4: no frame is added for it)."""

from bipeds.urdf.bodies._spatial import TORSO_BASE, row
from bipeds.urdf.dh import FORWARD, UP, SpatialBody, SpatialLink, foot_pads
from bipeds.urdf.parameters import FOOT_HEEL, HIP_HALF_WIDTH
from bipeds.urdf.record import FOOTED_PHYSICS_DT, SPATIAL_BIPED_TASKS, BodyRecord, SagittalTwin

THIGH, SHANK, FOOT = 0.5, 0.5, 0.3  # m


def leg(side: str, lateral: float, parent: int | None) -> tuple:
    """Rows 7-10 (leg 1, left) or 11-14 (leg 2, right, footnote: i - 1 = 6)."""
    return (row(90.0, 0.0, lateral, -90.0, f"{side}_hip_frame", f"{side}_hip", "sagittal_hip", parent),
            row(90.0, 0.0, 0.0, 0.0, f"{side}_thigh", f"{side}_frontal_hip", "frontal_hip"),
            row(-90.0, THIGH, 0.0, 0.0, f"{side}_shank", f"{side}_knee", "knee"),
            row(0.0, SHANK, 0.0, 0.0, f"{side}_foot", f"{side}_ankle", "ankle"))


RECORD = BodyRecord(
    parameters=SpatialBody(
        key="b3d-7link",
        thesis="4.2.4, Table 4.8",
        description="spatial biped: body + two legs of thigh, shank and foot (heel and toe pads) on 2-DOF hips, "
                    "14 DOF",
        rows=(*TORSO_BASE, *leg("left", -HIP_HALF_WIDTH, None), *leg("right", HIP_HALF_WIDTH, 6)),
        links={"torso": SpatialLink(2.0, 2.0, "body", direction=UP),
               **{f"{side}_{part}": SpatialLink(0.5, 0.5, part, side)
                  for side in ("left", "right") for part in ("thigh", "shank")},
               **{f"{side}_foot": SpatialLink(0.2, FOOT, "foot", side, FORWARD, -FOOT_HEEL)
                  for side in ("left", "right")}},
        pads=(*foot_pads("left", "left_foot", FOOT), *foot_pads("right", "right_foot", FOOT)),
        damping=0.1,
    ),
    tasks=SPATIAL_BIPED_TASKS,
    physics_dt=FOOTED_PHYSICS_DT,
    sagittal_twin=SagittalTwin("5.11", "b2d-7link"),  # Table 6.11's links
)
