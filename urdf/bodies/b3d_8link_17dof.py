"""b3d-8link-17dof: the spatial 8-link biped with 2-DOF universal ankles (4.2.4, Table 4.10, Fig 4.30): the hip
base, the body on a 1-DOF attachment joint, two 5-DOF legs (2-DOF hip, knee, 2-DOF ankle), four pads per foot,
17 DOF.

The frontal ankles are passive spring-dampers (4.2.4: "independent passive (spring-damper) control elements"):
``FRONTAL_ANKLE`` (chosen: a 0.2 kg foot held level in flight, compliant on the ground).  Links as b3d-8link's.
"""

from bipeds.urdf.bodies._spatial import HIP_BASE, row
from bipeds.urdf.bodies.b3d_8link import FOOT, SHANK, THIGH, links
from bipeds.urdf.dh import SpatialBody, foot_pads
from bipeds.urdf.parameters import HIP_HALF_WIDTH
from bipeds.urdf.record import FOOTED_PHYSICS_DT, SPATIAL_TASKS, BodyRecord

FRONTAL_ANKLE = (10.0, 0.05)  # N m/rad, N m s/rad: damping ratio 0.57 on the free foot


def leg(side: str, lateral: float) -> tuple:
    """Rows 8-12 (leg 1, right) or 13-17 (leg 2, left); each hangs from the hip (footnote: i - 1 = 6)."""
    return (row(-90.0, 0.0, lateral, 0.0, f"{side}_hip_frame", f"{side}_hip", "sagittal_hip", parent=6),
            row(90.0, 0.0, 0.0, 0.0, f"{side}_thigh", f"{side}_frontal_hip", "frontal_hip"),
            row(-90.0, -THIGH, 0.0, 0.0, f"{side}_shank", f"{side}_knee", "knee"),
            row(0.0, -SHANK, 0.0, 0.0, f"{side}_ankle_frame", f"{side}_ankle", "ankle"),
            row(90.0, 0.0, 0.0, 0.0, f"{side}_foot", f"{side}_frontal_ankle", "frontal_ankle"))


ROWS = (*HIP_BASE, row(0.0, 0.0, 0.0, 0.0, "torso", "waist", "body_attachment"),  # theta_4
        *leg("right", HIP_HALF_WIDTH), *leg("left", -HIP_HALF_WIDTH))
PADS = (*foot_pads("left", "left_foot", FOOT, corners=True), *foot_pads("right", "right_foot", FOOT, corners=True))
PASSIVE = {f"{side}_frontal_ankle": FRONTAL_ANKLE for side in ("left", "right")}

RECORD = BodyRecord(
    parameters=SpatialBody(
        key="b3d-8link-17dof",
        thesis="4.2.4, Table 4.10",
        description="spatial biped: hip base, body on an attachment joint, two legs of thigh, shank and foot on "
                    "2-DOF hips and 2-DOF ankles (frontal ankles passive), four pads per foot, 17 DOF",
        rows=ROWS,
        links=links(),
        pads=PADS,
        passive=PASSIVE,
        damping=0.1,
    ),
    tasks=SPATIAL_TASKS,
    physics_dt=FOOTED_PHYSICS_DT,
)
