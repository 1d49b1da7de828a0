"""b3d-3link: the spatial 3-link biped (4.2.4, Table 4.5, Figs 4.21-4.22; 6.4.1, Tables 6.21-6.23): a 6-DOF body
and two 1-DOF legs with kinematic extensions and point feet, 8 DOF.

Table 6.21: body 2.0 kg / 2.0 m, legs 0.5 kg / 0.5 m.  The hips' offsets L_2 and L_4 along the body's lateral
axis are not tabled: ``HIP_OFFSET``, chosen from 6.4.1, which says Table 6.23's twisted drop starts "with the
projected CG located inside the ground support positions".  At that start the centre of mass lies 0.12 m to
the twist's side of the hips' centre, so the lower foot must reach past it: 0.25 m is the least such offset,
and 0.3 m leaves it 0.07 m inside (the spatial bipeds with frontal hips keep the planar bodies' 0.1 m).  Leg 1
hangs at +y: the left leg.
"""

from bipeds.urdf.bodies._spatial import TORSO_BASE, row
from bipeds.urdf.dh import UP, SpatialBody, SpatialLink
from bipeds.urdf.parameters import PAD_RADIUS
from bipeds.urdf.record import SPATIAL_TASKS, BodyRecord, SagittalTwin, SpatialDrop

LEG = 0.5  # L_3, L_5, m (Table 6.21)
HIP_OFFSET = 0.3  # L_2, L_4, m (see above)
LINKS = {"torso": SpatialLink(2.0, 2.0, "body", direction=UP),
         "left_leg": SpatialLink(0.5, LEG, "leg", "left"), "right_leg": SpatialLink(0.5, LEG, "leg", "right")}
EXTENSIONS = ("left_leg_end", "right_leg_end")
# Tables 6.22 and 6.23: the hip 1 m up, the body pitched 0.1 rad forward, both hips at 0.2 rad; test case (b)
# adds a 0.22 rad twist in the frontal plane (theta_1, a roll)
DROP = {"base_x": 0.0, "base_y": 0.0, "base_z": 1.0, "base_theta_1": 0.0, "base_theta_2": 0.1, "base_theta_3": 0.0}
HIPS = {"left_hip": 0.2, "right_hip": 0.2}
PADS = tuple((f"{side}_foot_pad", f"{side}_extension", (0.0, 0.0, PAD_RADIUS)) for side in ("left", "right"))

RECORD = BodyRecord(
    parameters=SpatialBody(
        key="b3d-3link",
        thesis="4.2.4, 6.4.1, Tables 4.5, 6.21",
        description="spatial biped: body + two 1-DOF legs with kinematic extensions, point feet, 8 DOF",
        rows=(*TORSO_BASE,
              row(90.0, 0.0, -HIP_OFFSET, -90.0, "left_leg", "left_hip", "sagittal_hip"),  # theta_4 - 90 deg
              row(0.0, LEG, 0.0, 0.0, "left_leg_end"),
              row(90.0, 0.0, HIP_OFFSET, -90.0, "right_leg", "right_hip", "sagittal_hip", parent=6),  # theta_5
              row(0.0, LEG, 0.0, 0.0, "right_leg_end")),
        links=LINKS,
        extensions=EXTENSIONS,
        pads=PADS,
    ),
    tasks=SPATIAL_TASKS,
    drop=SpatialDrop("Table 6.22", DROP, HIPS),
    twisted_drop=SpatialDrop("Table 6.23", {**DROP, "base_theta_1": 0.22}, HIPS),
    sagittal_twin=SagittalTwin("6.4.1", "b2d-3link", "walk"),  # Table 6.16's links are Table 6.21's
)
