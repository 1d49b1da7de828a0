"""b3d-10link: the 10-link, 22-DOF spatial biped the thesis set out to control and only pictured (6.5.2,
Fig 6.65); defined here.

It is b3d-8link-17dof (Table 4.10: hip base, 2-DOF hips, knees, 2-DOF ankles with passive frontal ankles,
four pads per foot) with a 2-DOF waist (the attachment joint theta_4 and a sagittal waist joint after it)
and two arms, each a 0.2 kg, 0.5 m rod on a 2-DOF shoulder (sagittal, then frontal) 1.5 m up the torso and
0.2 m to its side: 6 + 2 + 4 + 10 = 22 DOF, ten links (pelvis, torso, two arms, two legs of three).  The
added rows follow the modified D-H convention of the rest of the table; the arms' masses and lengths are
chosen (the thesis tables none).
"""

from bipeds.urdf.bodies._spatial import HIP_BASE, row
from bipeds.urdf.bodies.b3d_8link import links
from bipeds.urdf.bodies.b3d_8link_17dof import PADS, PASSIVE, leg
from bipeds.urdf.dh import SpatialBody, SpatialLink
from bipeds.urdf.parameters import HIP_HALF_WIDTH
from bipeds.urdf.record import FOOTED_PHYSICS_DT, SPATIAL_TASKS, BodyRecord

SHOULDER_HEIGHT, SHOULDER_HALF_WIDTH, ARM = 1.5, 0.2, 0.5  # m
TORSO_ROW = 8


def arm(side: str, lateral: float) -> tuple:
    """A shoulder frame on the torso, the arm on a frontal joint after it, and the arm's end."""
    return (row(0.0, SHOULDER_HEIGHT, lateral, 0.0, f"{side}_shoulder_frame", f"{side}_shoulder", "shoulder",
                parent=TORSO_ROW),
            row(90.0, 0.0, 0.0, 0.0, f"{side}_arm", f"{side}_frontal_shoulder", "frontal_shoulder"),
            row(0.0, -ARM, 0.0, 0.0, f"{side}_arm_end"))


RECORD = BodyRecord(
    parameters=SpatialBody(
        key="b3d-10link",
        thesis="6.5.2, Fig 6.65 (defined here on Table 4.10)",
        description="spatial biped: b3d-8link-17dof with a 2-DOF waist and two arms on 2-DOF shoulders, 22 DOF",
        rows=(*HIP_BASE,
              row(0.0, 0.0, 0.0, 0.0, "waist_frame", "waist", "body_attachment"),  # theta_4
              row(90.0, 0.0, 0.0, 0.0, "torso", "sagittal_waist", "waist"),
              *leg("right", HIP_HALF_WIDTH), *leg("left", -HIP_HALF_WIDTH),
              *arm("left", SHOULDER_HALF_WIDTH), *arm("right", -SHOULDER_HALF_WIDTH)),
        links={**links(), **{f"{side}_arm": SpatialLink(0.2, ARM, "arm", side) for side in ("left", "right")}},
        pads=PADS,
        passive=PASSIVE,
        damping=0.1,
    ),
    tasks=SPATIAL_TASKS,
    physics_dt=FOOTED_PHYSICS_DT,
)
