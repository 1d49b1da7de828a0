"""PD joint servos that stay stable at the environment's control period.

The thesis' PD gains (Tables 6.15, 6.17, 6.19) were tuned on its own,
finer integration.  A PD torque held for one control step ``dt`` on a joint
of inertia ``I`` is stable only while ``kd dt / I`` and ``kp dt^2 / I`` stay
small; a 0.2 kg foot under Table 6.19's Kd = 4 at 120 Hz is not.  Each servo
therefore uses the table's gains, capped at ``DAMPING_CAP I / dt`` and
``STIFFNESS_CAP I / dt^2`` with ``I`` the inertia the joint drives when its
link swings free (1 / (M^-1)_jj of the free body's mass matrix).
"""

from __future__ import annotations

import math

import numpy as np

from bipeds.urdf.kinematics import PlanarKinematics

DAMPING_CAP = 0.5
STIFFNESS_CAP = 0.25
# a flight shorter than SETTLE / (the flight servos' frequency) is too short for them to settle in: the
# joints are brought to rest on their goals by the touchdown instead (settling_accelerations), critically
# damped at SETTLE / (time to touchdown), up to MAX_FLIGHT_FREQUENCY (frequency x dt = 0.5 at 120 Hz)
SETTLE = 12.0
MAX_FLIGHT_FREQUENCY = 60.0  # rad/s


def joint_inertias(kin: PlanarKinematics, pose: np.ndarray) -> dict[str, float]:
    """Inertia (kg m^2) each joint drives in ``pose`` with the rest of the body free."""
    inverse = np.linalg.inv(kin.mass_matrix(pose))
    return {name: 1.0 / inverse[k, k] for k, name in enumerate(kin.joint_names)}


def capped_gains(kp: float, kd: float, inertia: float, dt: float) -> tuple[float, float]:
    """(kp, kd) capped for stability at control period ``dt`` (see module docstring)."""
    return min(kp, STIFFNESS_CAP * inertia / dt**2), min(kd, DAMPING_CAP * inertia / dt)


def settling_accelerations(errors: np.ndarray, rates: np.ndarray, frequency: float, dt: float) -> np.ndarray:
    """Joint accelerations that bring the joints to rest on their goals (``errors`` from them, at
    ``rates``), critically damped at ``frequency`` in sampled time: both poles of a double integrator,
    held over the control period ``dt``, at z = exp(-frequency dt) (the continuous design rings where
    frequency dt nears 0.5)."""
    pole = math.exp(-frequency * dt)
    return (1.0 - pole) ** 2 / dt**2 * errors - (1.0 - pole) * (3.0 + pole) / (2.0 * dt) * rates
