"""PyBullet's rigid-body dynamics against Pinocchio's, body by body: exactness, linearisation and speed.

    python benchmarks/dynamics_backends.py [--bodies b3d-7link b3d-10link b2d-7link] [--repeats 5] [--json]

For each body, both backends load the same URDF text (``bipeds.urdf.model.urdf_text``):
PyBullet through the suite's :class:`bipeds.urdf.dynamics.BodyDynamics` (which meets PyBullet's
free-base conventions, listed in its docstring), Pinocchio with a free-flyer root for a
floating body and on its ``world`` link for a planar one.

1. Exactness: at random states (joint angles in [-0.5, 0.5], a random small base rotation,
   random velocities) PyBullet's mass matrix ``M`` and bias forces ``h`` against Pinocchio's
   (``crba``, ``rnea``), converted to PyBullet's conventions; max absolute difference and max
   difference relative to the largest entry.
2. Linearisation of ``qdd = M^-1 (tau - h)`` at one state and torque: central differences
   (step 1e-6) through PyBullet's ``M`` and ``h``, the base perturbed on Pinocchio's tangent
   space (position along the base axes, orientation by a rotation vector in the base frame),
   against Pinocchio's analytic ``computeABADerivatives``.
3. Speed: median over ``--repeats`` runs of the time per call of each of the above.

PyBullet's free base, as found in its sources and checked here: its frame is the base link's
inertial frame (its centre of mass); its velocities are the angular, then the linear velocity,
both in that frame; its linear acceleration is the classical one (so ``h`` has no
base-linear-velocity term).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pinocchio as pin

from bipeds.console import stdout_to_stderr
from bipeds.urdf.bodies import body_parameters
from bipeds.urdf.dynamics import BodyDynamics
from bipeds.urdf.model import urdf_text
from bipeds.urdf.record import model_of

STATES = 5
STEP = 1e-6
TIMED_SPAN = 0.02  # seconds of calls per timed run


def quaternion(rotation: np.ndarray) -> np.ndarray:
    return pin.Quaternion(rotation).coeffs()  # x, y, z, w


def difference(value: np.ndarray, reference: np.ndarray) -> tuple[float, float]:
    """Max absolute difference and the same relative to the largest entry of ``reference``."""
    error = float(np.abs(value - reference).max())
    return error, error / float(np.abs(reference).max())


class Backends:
    """One body in PyBullet and in Pinocchio, with the maps between their coordinates.

    A state is (p, R, th, v): the URDF root link's position and orientation (unused for a planar
    body), the joint coordinates in Pinocchio's order and Pinocchio's generalised velocity
    (base linear then angular velocity of the link frame, in that frame, then the joint rates).
    """

    def __init__(self, key: str):
        params = body_parameters(key)
        with stdout_to_stderr():
            self.bullet = BodyDynamics(params)
        self.floating = self.bullet.floating
        text = urdf_text(model_of(params))
        self.model = (pin.buildModelFromXML(text, pin.JointModelFreeFlyer()) if self.floating
                      else pin.buildModelFromXML(text))
        self.data = self.model.createData()
        joints = range(2 if self.floating else 1, self.model.njoints)
        if any(self.model.joints[j].nv != 1 for j in joints):
            raise ValueError(f"{key}: only one-degree-of-freedom joints are mapped")
        self.bullet_index = np.array([self.bullet.joint_names.index(self.model.names[j]) for j in joints])
        self.unbounded = [self.model.joints[j].nq == 2 for j in joints]  # continuous joints: (cos, sin)
        base = 6 if self.floating else 0
        self.nv = base + len(self.bullet_index)

        # v_pin = T qd_bullet.  PyBullet's base velocity is the angular velocity, then the velocity
        # of the base's centre of mass c, both in the inertial frame (orientation R_i in the link frame):
        # w = R_i w_b and v_link = R_i v_b - w x c = R_i v_b + [c]x R_i w_b.
        self.T = np.zeros((self.nv, self.nv))
        self.T[base + np.arange(len(self.bullet_index)), base + self.bullet_index] = 1.0
        self.com = np.zeros(3)
        self.inertial_rotation = np.eye(3)
        if self.floating:
            info = self.bullet._client.getDynamicsInfo(self.bullet._robot, -1)
            self.com = np.array(info[3])
            self.inertial_rotation = pin.Quaternion(np.array(info[4])).toRotationMatrix()
            self.T[3:6, 0:3] = self.inertial_rotation
            self.T[0:3, 3:6] = self.inertial_rotation
            self.T[0:3, 0:3] = pin.skew(self.com) @ self.inertial_rotation
        self.T_inv = np.linalg.inv(self.T)

    # --- states in both conventions

    def random_state(self, rng: np.random.Generator):
        return (rng.uniform(-1.0, 1.0, 3), pin.exp3(rng.uniform(-0.5, 0.5, 3)),
                rng.uniform(-0.5, 0.5, self.nv - (6 if self.floating else 0)), rng.normal(size=self.nv))

    def pin_q(self, position, rotation, th) -> np.ndarray:
        joints = np.concatenate([[np.cos(x), np.sin(x)] if u else [x] for x, u in zip(th, self.unbounded)])
        return np.concatenate([position, quaternion(rotation), joints]) if self.floating else joints

    def bullet_joints(self, th) -> np.ndarray:
        joints = np.empty(len(th))
        joints[self.bullet_index] = th
        return joints

    def bullet_q(self, position, rotation, th) -> np.ndarray:
        """PyBullet's q: centre of mass of the base, inertial frame's quaternion, joints."""
        if not self.floating:
            return self.bullet_joints(th)
        return np.concatenate([position + rotation @ self.com, quaternion(rotation @ self.inertial_rotation),
                               self.bullet_joints(th)])

    def retract(self, position, rotation, th, delta):
        """The state moved by ``delta`` on Pinocchio's tangent space (base axes, base-frame rotation vector)."""
        if not self.floating:
            return position, rotation, th + delta
        return position + rotation @ delta[:3], rotation @ pin.exp3(delta[3:6]), th + delta[6:]

    def classical_correction(self, v) -> np.ndarray:
        """Pinocchio's (spatial) acceleration at zero PyBullet acceleration: the base's centre of
        mass at zero classical acceleration, a_link = -w x (w x c) - w x v_link."""
        a = np.zeros(self.nv)
        if self.floating:
            w = pin.skew(v[3:6])  # np.cross costs more than the dynamics here
            a[:3] = -w @ (w @ self.com) - w @ v[:3]
        return a

    # --- PyBullet

    def bullet_forward(self, position, rotation, th, v, tau) -> np.ndarray:
        """Pinocchio's acceleration from PyBullet's M^-1 (tau - h)."""
        q = self.bullet_q(position, rotation, th)
        qd = self.T_inv @ v
        qdd = np.linalg.solve(self.bullet.mass_matrix(q), self.T.T @ tau - self.bullet.bias(q, qd))
        return self.T @ qdd + self.classical_correction(v)

    def numeric_derivatives(self, position, rotation, th, v, tau) -> tuple[np.ndarray, np.ndarray]:
        """d qdd / dq (on the tangent space) and d qdd / dv by central differences through PyBullet."""
        dq, dv = np.empty((self.nv, self.nv)), np.empty((self.nv, self.nv))
        for i, e in enumerate(np.eye(self.nv) * STEP):
            dq[:, i] = (self.bullet_forward(*self.retract(position, rotation, th, e), v, tau)
                        - self.bullet_forward(*self.retract(position, rotation, th, -e), v, tau)) / (2 * STEP)
            dv[:, i] = (self.bullet_forward(position, rotation, th, v + e, tau)
                        - self.bullet_forward(position, rotation, th, v - e, tau)) / (2 * STEP)
        return dq, dv

    # --- Pinocchio

    def pin_mass(self, q) -> np.ndarray:
        upper = pin.crba(self.model, self.data, q)
        return np.triu(upper) + np.triu(upper, 1).T


def exactness(body: Backends, rng: np.random.Generator) -> dict:
    """Worst differences over ``STATES`` random states, Pinocchio converted to PyBullet's conventions:
    M_bullet = T' M_pin T and h_bullet = T' rnea(q, v, a), a the classical correction."""
    rows = {"M": [], "h": []}
    for _ in range(STATES):
        position, rotation, th, v = body.random_state(rng)
        q = body.pin_q(position, rotation, th)
        qd = body.T_inv @ v
        mass = body.T.T @ body.pin_mass(q) @ body.T
        bias = body.T.T @ pin.rnea(body.model, body.data, q, v, body.classical_correction(v))
        bullet_q = body.bullet_q(position, rotation, th)
        rows["M"].append(difference(body.bullet.mass_matrix(bullet_q), mass))
        rows["h"].append(difference(body.bullet.bias(bullet_q, qd), bias))
    return {name: dict(zip(("abs", "rel"), np.max(values, axis=0).tolist())) for name, values in rows.items()}


def linearisation(body: Backends, state, tau) -> dict:
    position, rotation, th, v = state
    q = body.pin_q(position, rotation, th)
    pin.computeABADerivatives(body.model, body.data, q, v, tau)
    dq, dv = body.numeric_derivatives(position, rotation, th, v, tau)
    pairs = {"qdd": (body.bullet_forward(position, rotation, th, v, tau), body.data.ddq),
             "ddq/dq": (dq, body.data.ddq_dq), "ddq/dv": (dv, body.data.ddq_dv)}
    return {name: dict(zip(("abs", "rel"), difference(*pair))) for name, pair in pairs.items()}


def per_call(call, repeats: int) -> float:
    """Median over ``repeats`` runs of the seconds per call, each run about ``TIMED_SPAN`` long."""
    start = time.perf_counter()
    call()
    number = max(1, int(TIMED_SPAN / (time.perf_counter() - start)))
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(number):
            call()
        runs.append((time.perf_counter() - start) / number)
    return float(np.median(runs))


def timings(body: Backends, state, tau, repeats: int) -> dict:
    position, rotation, th, v = state
    q = body.pin_q(position, rotation, th)
    bullet_q, qd = body.bullet_q(position, rotation, th), body.T_inv @ v
    model, data = body.model, body.data
    calls = {
        "PyBullet M": lambda: body.bullet.mass_matrix(bullet_q),
        "PyBullet h": lambda: body.bullet.bias(bullet_q, qd),
        "Pinocchio crba": lambda: pin.crba(model, data, q),
        "Pinocchio nonLinearEffects": lambda: pin.nonLinearEffects(model, data, q, v),
        "numeric linearisation (PyBullet)": lambda: body.numeric_derivatives(position, rotation, th, v, tau),
        "Pinocchio computeABADerivatives": lambda: pin.computeABADerivatives(model, data, q, v, tau),
    }
    return {name: per_call(call, repeats) * 1e6 for name, call in calls.items()}


def measure(key: str, repeats: int) -> dict:
    rng = np.random.default_rng(0)
    body = Backends(key)
    result = {"dofs": body.nv, "exactness": exactness(body, rng)}
    state, tau = body.random_state(rng), rng.normal(size=body.nv)
    result["linearisation"] = linearisation(body, state, tau)
    us = timings(body, state, tau, repeats)
    result["time_us"] = us
    result["ratios"] = {
        "M: PyBullet / crba": us["PyBullet M"] / us["Pinocchio crba"],
        "h: PyBullet / nonLinearEffects": us["PyBullet h"] / us["Pinocchio nonLinearEffects"],
        "linearisation: numeric / analytic":
            us["numeric linearisation (PyBullet)"] / us["Pinocchio computeABADerivatives"],
    }
    return result


def table(results: dict, repeats: int) -> str:
    lines = []
    for key, r in results.items():
        lines += [f"{key} ({r['dofs']} velocity DOF)",
                  f"  {'exactness over ' + str(STATES) + ' states':<44}{'max abs':>10}{'max rel':>10}"]
        lines += [f"    {name:<42}{d['abs']:>10.1e}{d['rel']:>10.1e}" for name, d in r["exactness"].items()]
        lines.append(f"  {'linearisation, numeric vs analytic':<44}{'max abs':>10}{'max rel':>10}")
        lines += [f"    {name:<42}{d['abs']:>10.1e}{d['rel']:>10.1e}" for name, d in r["linearisation"].items()]
        lines.append(f"  {'time per call, median of ' + str(repeats):<44}{'us':>10}")
        lines += [f"    {name:<42}{t:>10.1f}" for name, t in r["time_us"].items()]
        lines += [f"    {name:<42}{x:>10.1f}x" for name, x in r["ratios"].items()]
        lines.append("")
    return "\n".join(lines).rstrip()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bodies", nargs="+", default=["b3d-7link", "b3d-10link", "b2d-7link"])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    args = parser.parse_args()
    results = {key: measure(key, args.repeats) for key in args.bodies}
    print(json.dumps(results, indent=2) if args.json else table(results, args.repeats))


if __name__ == "__main__":
    main()
