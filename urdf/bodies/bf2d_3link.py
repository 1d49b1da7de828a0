"""bf2d-3link: the frontal-plane 3-link biped (4.2.2 Figs 4.15-4.16, 5.10, 6.2.4): body, a 1.0 m stance leg and
a 0.5 m (retracted) free leg, 5 DOF."""

from bipeds.urdf.parameters import DOWN, HIP_HALF_WIDTH, UP, BodyParameters, Pad, Segment, torso
from bipeds.urdf.record import BalanceCase, BodyRecord, LqrWeights

FRONTAL_BODY_TILT = 0.2  # rad the pelvis line tilts, free hip up, at the equilibrium of eq 5.26 (6.2.4)

RECORD = BodyRecord(
    # Table 6.13: body 2.0 kg / 2.0 m, stance leg 0.5 kg / 1.0 m, free leg 0.5 kg / 0.5 m
    parameters=BodyParameters(
        key="bf2d-3link",
        thesis="4.2.2 (Figs 4.15, 4.16), 5.10, 6.2.4, Table 6.13",
        description="frontal-plane biped: body, a 1.0 m stance leg and a 0.5 m (retracted) free leg, 5 DOF",
        segments=(torso(2.0, 2.0),
                  Segment("left_leg", 0.5, 1.0, DOWN, "torso", "left_hip", 0.0, torque_driven=True,
                          lateral=HIP_HALF_WIDTH, role="leg", side="left"),
                  Segment("right_leg", 0.5, 0.5, DOWN, "torso", "right_hip", 0.0, torque_driven=True,
                          lateral=-HIP_HALF_WIDTH, role="leg", side="right")),
        pads=(Pad("left_foot_pad", "left_leg"), Pad("right_foot_pad", "right_leg")),
        pinned_at="left_foot_pad",
        plane="frontal",
        # eq 5.26: body 0.2 rad (the free, right hip raised), free leg -pi/2; the stance leg starts upright
        single_support_pose=(("torso", UP - FRONTAL_BODY_TILT), ("left_leg", DOWN), ("right_leg", DOWN)),
    ),
    tasks={"balance": "Balance"},  # 6.2.4: shift onto one leg and hold eq 5.26's equilibrium
    # Table 6.14, in the order of the frontal equations (4.107-4.109, A.5) that 6.2.4's Q and K use:
    # theta_1 (stance leg) 0.05, rate 0.5; theta_2 (body) 0, rate -1.0; theta_3 (free leg) -0.1
    balance_case=BalanceCase("Table 6.14", {"left_leg": (0.05, 0.5), "torso": (0.0, -1.0), "right_leg": (-0.1, 0.0)}),
    # 6.2.4 one foot: Q = diag(50, 8, 2000, 5, 50, 5), R = diag(1, 0.5), on the states of the frontal
    # equations (4.107-4.109, A.5): stance leg, body, free leg, so the 2000 holds the body near its
    # equilibrium as 6.2.4's text says.  These gains are 38 % off the printed K (median).  A.5's linear model
    # in that order reproduces the print within 0.6 % (2.1 % max) only for a body the text does not give:
    # its centre of mass 0.59 m above the hip line, 0.16 kg m^2 about it (a 1.1 m rod's; Table 6.13's 2.0 m
    # body as a uniform rod has 0.67) and the free hip lowered by the 0.2 rad tilt, not raised; the hips'
    # spacing barely matters.  With the 2000 on the stance leg no geometry comes within 30 %.
    lqr_weights=LqrWeights("6.2.4", ("left_leg", "torso", "right_leg"), (50.0, 8.0, 2000.0, 5.0, 50.0, 5.0),
                           ("left_hip", "right_hip"), (1.0, 0.5)),
)
