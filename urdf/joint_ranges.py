"""Ranges of motion of the spatial bodies' joints, about the standing pose (every D-H angle zero).

The thesis simulates without joint limits ("Joint limit constraints were not included here, but can be
implemented if necessary", 6.1.2) and lets the knees bend both ways.  Unlimited, a 2-DOF hip (or shoulder)
swings its leg out to a right angle, where the sagittal joint's axis runs along the leg: a full-scale torque
then spins the thin rod about its own axis, and a light pelvis between two hips spins about its length, faster
than PyBullet's step can follow (a physics blow-up within 0.05-0.25 s of random actions).  Each joint here
stops at about a person's range of motion, taken symmetric because the thesis' joints bend both ways; the
frontal joints stop well short of the right angle.  The reference policies' successful episodes keep clear of
the stops (``tests/test_spatial.py`` checks a walk, two drops and a balance); a start pose asked past a stop
starts at it (``Body.set_state``).  The planar bodies keep the thesis' unlimited joints.
"""

from __future__ import annotations

RANGE_OF_MOTION = {  # joint role: half-width, rad, about the standing pose
    "sagittal_hip": 1.6,  # a person's hip flexion with the knee straight, 90 deg
    "frontal_hip": 0.8,  # abduction, 45 deg
    "knee": 2.4,  # knee flexion, 140 deg
    "ankle": 0.9,  # plantar flexion, 50 deg
    "frontal_ankle": 0.6,  # inversion 35 deg (4.2.4's passive spring-damper)
    "body_attachment": 0.6,  # the trunk's sideways bend, 35 deg (b3d-8link's theta_4)
    "waist": 1.0,  # the trunk's flexion, 60 deg
    "shoulder": 1.6,  # shoulder flexion and extension to the horizontal (b3d-10link's arms balance, not reach)
    "frontal_shoulder": 0.6,  # abduction, held well short of the right angle
}
EXTENSION_LIMIT = 0.3  # m each way: a kinematic extension's slide stops past its servo's stroke (+-0.2)


def joint_range(role: str) -> tuple[float, float]:
    """(lower, upper) of a spatial body's revolute joint of ``role``, rad from its standing angle."""
    try:
        half = RANGE_OF_MOTION[role]
    except KeyError:
        raise ValueError(f"no range of motion for a joint of role {role!r}; RANGE_OF_MOTION has "
                         f"{sorted(RANGE_OF_MOTION)}") from None
    return (-half, half)
