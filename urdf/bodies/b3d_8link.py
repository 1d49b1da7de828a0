"""b3d-8link: the spatial 8-link biped (4.2.4, Table 4.9, Fig 4.29): the hip is the base link (6 DOF), the body
hangs on a 1-DOF attachment joint, and two 4-DOF legs (2-DOF hip, knee, ankle) end in feet on heel and toe pads,
15 DOF.

Table 4.9 translates the base in y, x, z and makes the hip the base and branching link (4.2.4).  Its leg 1
(rows 8-11) hangs at -y: the right leg here.  Masses and lengths by analogy with b2d-7link (Table 6.11), its
2.0 kg body split into a 0.5 kg pelvis across the hips (2 x ``HIP_HALF_WIDTH``) and a 1.5 kg, 2.0 m torso.
"""

from bipeds.urdf.bodies._spatial import HIP_BASE, row
from bipeds.urdf.dh import FORWARD, UP, SpatialBody, SpatialLink, foot_pads
from bipeds.urdf.parameters import FOOT_HEEL, HIP_HALF_WIDTH
from bipeds.urdf.record import FOOTED_PHYSICS_DT, SPATIAL_TASKS, BodyRecord

THIGH, SHANK, FOOT = 0.5, 0.5, 0.3  # L_3 = L_6, L_4 = L_7, m
LATERAL = (0.0, 1.0, 0.0)


def leg(side: str, lateral: float) -> tuple:
    """Rows 8-11 (leg 1, right) or 12-15 (leg 2, left); each hangs from the hip (footnote: i - 1 = 6)."""
    return (row(-90.0, 0.0, lateral, 0.0, f"{side}_hip_frame", f"{side}_hip", "sagittal_hip", parent=6),
            row(90.0, 0.0, 0.0, 0.0, f"{side}_thigh", f"{side}_frontal_hip", "frontal_hip"),
            row(-90.0, -THIGH, 0.0, 0.0, f"{side}_shank", f"{side}_knee", "knee"),
            row(0.0, -SHANK, 0.0, 0.0, f"{side}_foot", f"{side}_ankle", "ankle"))


def links(feet: str = "foot") -> dict:
    """The links of b3d-8link and of the bodies built on it."""
    return {"pelvis": SpatialLink(0.5, 2 * HIP_HALF_WIDTH, "pelvis", direction=LATERAL, start=-HIP_HALF_WIDTH),
            "torso": SpatialLink(1.5, 2.0, "body", direction=UP),
            **{f"{side}_{part}": SpatialLink(0.5, 0.5, part, side)
               for side in ("left", "right") for part in ("thigh", "shank")},
            **{f"{side}_{feet}": SpatialLink(0.2, FOOT, "foot", side, FORWARD, -FOOT_HEEL) for side in ("left", "right")}}


RECORD = BodyRecord(
    parameters=SpatialBody(
        key="b3d-8link",
        thesis="4.2.4, Table 4.9",
        description="spatial biped: hip base, body on an attachment joint, two legs of thigh, shank and foot "
                    "(heel and toe pads) on 2-DOF hips, 15 DOF",
        rows=(*HIP_BASE,
              row(0.0, 0.0, 0.0, 0.0, "torso", "waist", "body_attachment"),  # theta_4
              *leg("right", HIP_HALF_WIDTH), *leg("left", -HIP_HALF_WIDTH)),
        links=links(),
        pads=(*foot_pads("left", "left_foot", FOOT), *foot_pads("right", "right_foot", FOOT)),
        damping=0.1,
    ),
    tasks=SPATIAL_TASKS,
    physics_dt=FOOTED_PHYSICS_DT,
)
