"""Forward kinematics from a body's description alone (no simulator).

Model-based controllers sense only through the observation (the joint vector
``q`` and its rate ``qd``); this turns them into the body's geometry.

* :class:`TreeKinematics`: any body of :mod:`bipeds.urdf.model`, any mount, in
  3D: every link's world frame, the composite centre of mass (4.2.1,
  "Composite body properties") and the pads' centres.
* :class:`PlanarKinematics`: a planar body in the thesis' own quantities, the
  absolute link angles (3.1), the centre of mass and its velocity and points on
  the links (foot pads, the pinned point of 5.8), as (x, z) in its plane; its
  positions are :class:`TreeKinematics`' projected onto that plane (tested),
  computed in the plane's angles because the planar controllers run on them
  every control step.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from bipeds.urdf.model import BodyModel, Joint
from bipeds.urdf.parameters import BodyParameters

MAX_LEAN = 0.6  # rad a stance leg may lean to bring the centre of mass over its foot (eq 5.26)


def _cross_matrix(axis) -> np.ndarray:
    """The cross-product matrix of unit ``axis``: Rodrigues' constant."""
    x, y, z = axis
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


_IDENTITY3, _IDENTITY4 = np.eye(3), np.eye(4)


def _rotation(axis, angle: float, cross: np.ndarray | None = None) -> np.ndarray:
    """Rodrigues' rotation about unit ``axis`` (``cross``: its :func:`_cross_matrix`, when kept)."""
    K = _cross_matrix(axis) if cross is None else cross
    c, s = math.cos(angle), math.sin(angle)
    return _IDENTITY3 + s * K + (1.0 - c) * K @ K


def _origin(joint: Joint) -> np.ndarray:
    """The joint frame in its parent's frame: URDF ``xyz`` then ``rpy`` (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    T = np.eye(4)
    if joint.rpy is not None:
        roll, pitch, yaw = joint.rpy
        T[:3, :3] = _rotation((0, 0, 1), yaw) @ _rotation((0, 1, 0), pitch) @ _rotation((1, 0, 0), roll)
    T[:3, 3] = joint.xyz
    return T


class TreeKinematics:
    """World frames of every link of ``model`` from its joint values (``joint_names`` order: the
    model's movable joints, a planar mount's root chain first) and, for a floating body, the base
    frame's pose."""

    def __init__(self, model: BodyModel):
        self.model = model
        self.joint_names = tuple(j.name for j in model.movable_joints)
        self._column = {name: k for k, name in enumerate(self.joint_names)}
        revolute = [link for link in model.links if link.joint is not None and link.joint.kind == "revolute"]
        prismatic = [link for link in model.links if link.joint is not None and link.joint.kind == "prismatic"]
        # Rodrigues' rotation as a 4x4 motion, I + sin K + (1 - cos) K^2, for every revolute joint at once
        cross = np.zeros((len(revolute), 4, 4))
        cross[:, :3, :3] = [_cross_matrix(link.joint.axis) for link in revolute]
        self._revolute = (np.array([self._column[link.joint.name] for link in revolute], dtype=int), cross,
                          cross @ cross)
        self._prismatic = (np.array([self._column[link.joint.name] for link in prismatic], dtype=int),
                           np.array([link.joint.axis for link in prismatic], float).reshape(-1, 3))
        row = {link.name: ("revolute", k) for k, link in enumerate(revolute)}
        row.update((link.name, ("prismatic", k)) for k, link in enumerate(prismatic))
        # per link, parents first: (name, parent, origin, its joint's kind and row among that kind's; None: fixed)
        self._chain = tuple(
            (link.name, None, None, None) if link.joint is None else
            (link.name, link.joint.parent, _origin(link.joint), row.get(link.name))
            for link in model.links)
        pad_links = {pad.name for pad in model.pads}
        parent = {link.name: link.joint.parent for link in model.links if link.joint is not None}
        for name in list(pad_links):
            while name in parent:
                name = parent[name]
                pad_links.add(name)
        self._pad_chain = tuple(entry for entry in self._chain if entry[0] in pad_links)
        masses = [(link.name, link.inertial) for link in model.links if link.inertial and link.inertial.mass > 0]
        self._masses = [(name, inertial.mass, np.array([*inertial.com, 1.0])) for name, inertial in masses]
        self.total_mass = sum(m for _, m, _ in self._masses)

    def frames(self, q, base: np.ndarray | None = None, pads_only: bool = False) -> dict[str, np.ndarray]:
        """4x4 world transform of every link frame for joint values ``q`` (array or name -> value; a joint
        left out is at 0); ``pads_only``: only the pads' frames and those of the links they hang from."""
        values = np.zeros(len(self.joint_names))
        if isinstance(q, dict):
            for name, value in q.items():
                values[self._column[name]] = value
        else:
            q = np.asarray(q, float)[: len(values)]
            values[: len(q)] = q
        columns, cross, cross_squared = self._revolute
        angles = values[columns][:, None, None]
        motions = {"revolute": _IDENTITY4 + np.sin(angles) * cross + (1.0 - np.cos(angles)) * cross_squared}
        columns, axes = self._prismatic
        if len(columns):
            motions["prismatic"] = np.tile(_IDENTITY4, (len(columns), 1, 1))
            motions["prismatic"][:, :3, 3] = axes * values[columns][:, None]
        out = {}
        for name, parent, origin, motion in self._pad_chain if pads_only else self._chain:
            if parent is None:
                out[name] = np.eye(4) if base is None else np.asarray(base, float)
            elif motion is None:
                out[name] = out[parent] @ origin
            else:
                kind, row = motion
                out[name] = out[parent] @ origin @ motions[kind][row]
        return out

    def center_of_mass(self, frames: dict[str, np.ndarray]) -> np.ndarray:
        """The composite centre of mass (world, m) of a pose's ``frames``."""
        return sum(m * (frames[name] @ com)[:3] for name, m, com in self._masses) / self.total_mass

    def joint_axes(self, frames: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The world axis of every movable joint in a pose's ``frames``."""
        return {link.joint.name: frames[link.name][:3, :3] @ np.asarray(link.joint.axis, float)
                for link in self.model.links if link.joint is not None and link.joint.movable}

    def pad_positions(self, frames: dict[str, np.ndarray]) -> np.ndarray:
        """World centre of each pad (the model's pad order), one row each."""
        return np.array([frames[pad.name][:3, 3] for pad in self.model.pads])


class PlanarKinematics:
    """Forward kinematics of ``params`` for joint vectors ordered as ``joint_names``."""

    def __init__(self, params: BodyParameters, joint_names: tuple[str, ...]):
        self.params = params
        self.joint_names = tuple(joint_names)
        self._column = {name: k for k, name in enumerate(self.joint_names)}
        self.total_mass = params.total_mass
        self._identity = np.eye(len(self.joint_names))
        self._identity.setflags(write=False)  # velocity_jacobians hands out views of its rows
        # per segment, parents first: (name, parent, prismatic, joint column, attach point, lateral offset,
        # zero-pose angle, parent's zero-pose angle); frames() runs every control step
        self._chain = tuple(
            (seg.name, None, False, self._column["root_pitch"], 0.0, 0.0, seg.angle, 0.0) if seg.parent is None else
            (seg.name, seg.parent, seg.kind == "prismatic", self._column[seg.joint], params.attach_point(seg),
             seg.lateral, seg.angle, params.segment(seg.parent).angle)
            for seg in params.segments)

    def joint_vector(self, hip_x: float, hip_z: float, angles: dict[str, float],
                     extensions: dict[str, float] | None = None) -> np.ndarray:
        """The joint vector placing the hip at (x, z) with the given absolute angles.

        ``angles`` maps link names to thesis angles (Tables 6.2-6.12 list
        initial conditions this way); a link left out keeps its zero-pose
        angle relative to its parent; ``extensions`` maps leg-extension links
        to their stroke in m (0 when left out).
        """
        extensions = extensions or {}
        named = {s.name for s in self.params.segments if s.length > 0.0}
        unknown = set(angles) - named
        if unknown:
            raise ValueError(f"angles: {self.params.key} has no links {sorted(unknown)}; links are {sorted(named)}")
        q = np.zeros(len(self.joint_names))
        q[0], q[1] = hip_x, hip_z
        absolute = {}
        for seg in self.params.segments:
            if seg.parent is None:
                absolute[seg.name] = angles.get(seg.name, seg.angle)
                q[self._column["root_pitch"]] = absolute[seg.name] - seg.angle
                continue
            k = self._column[seg.joint]
            if seg.kind == "prismatic":
                absolute[seg.name] = absolute[seg.parent]
                q[k] = extensions.get(seg.name, 0.0)
                continue
            relative_zero = seg.angle - self.params.segment(seg.parent).angle
            absolute[seg.name] = angles.get(seg.name, absolute[seg.parent] + relative_zero)
            q[k] = absolute[seg.name] - absolute[seg.parent] - relative_zero
        return q

    def frames(self, q: np.ndarray, qd: np.ndarray | None = None) -> dict[str, tuple]:
        """Per segment: (origin x, z, angle, origin vx, vz, angular rate).  A 2D ``qd`` (one row per
        joint) gives velocities that are rows too: see :meth:`velocity_jacobians`."""
        q = q.tolist() if isinstance(q, np.ndarray) else q
        if qd is None:
            qd = [0.0] * len(q)
        elif np.ndim(qd) == 1:
            qd = qd.tolist() if isinstance(qd, np.ndarray) else qd
        out = {}
        for name, parent, prismatic, k, at, lateral, angle, parent_zero in self._chain:
            if parent is None:
                out[name] = (q[0], q[1], angle + q[k], qd[0], qd[1], qd[k])
                continue
            px, pz, pa, pvx, pvz, pw = out[parent]
            c, s = math.cos(pa), math.sin(pa)
            rx, rz = at * c + lateral * s, at * s - lateral * c  # along the parent's axis, then to its right
            x, z = px + rx, pz + rz
            vx, vz = pvx - pw * rz, pvz + pw * rx
            if prismatic:  # slides along the parent's axis
                out[name] = (x + q[k] * c, z + q[k] * s, pa,
                             vx + qd[k] * c - q[k] * pw * s, vz + qd[k] * s + q[k] * pw * c, pw)
            else:
                out[name] = (x, z, pa + angle - parent_zero + q[k], vx, vz, pw + qd[k])
        return out

    def velocity_jacobians(self, q: np.ndarray) -> dict[str, tuple]:
        """:meth:`frames` with every velocity entry a row over the joint rates: entry ``j`` is what
        ``frames(q, e_j)`` gives for the unit rate ``e_j``, so :meth:`point` on them gives a point's
        velocity Jacobian."""
        return self.frames(q, self._identity)

    def absolute_angles(self, q: np.ndarray) -> dict[str, float]:
        """Thesis absolute angle of every link with length, by name."""
        frames = self.frames(q)
        return {s.name: frames[s.name][2] for s in self.params.segments if s.length > 0.0}

    def point(self, frames: dict, link: str, along: float, below: float = 0.0) -> tuple[float, float, float, float]:
        """Position and velocity (x, z, vx, vz) of a point fixed on ``link``."""
        x, z, a, vx, vz, w = frames[link]
        c, s = math.cos(a), math.sin(a)
        rx, rz = along * c + below * s, along * s - below * c
        return x + rx, z + rz, vx - w * rz, vz + w * rx

    def center_of_mass(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Composite centre of mass (x, z) and its velocity."""
        frames = self.frames(q, qd)
        position, velocity = np.zeros(2), np.zeros(2)
        for seg in self.params.segments:
            x, z, vx, vz = self.point(frames, seg.name, seg.com)
            position += seg.mass * np.array([x, z])
            velocity += seg.mass * np.array([vx, vz])
        return position / self.total_mass, velocity / self.total_mass

    def mass_matrix(self, q: np.ndarray, step: float = 1e-6) -> np.ndarray:
        """Joint-space mass matrix sum(m Jc'Jc + Ic Jw'Jw) by central differences."""
        n = len(q)
        jacobians = []
        for e in np.eye(n):
            plus, minus = self.frames(q + step * e), self.frames(q - step * e)
            column = []
            for seg in self.params.segments:
                xp, zp, _, _ = self.point(plus, seg.name, seg.com)
                xm, zm, _, _ = self.point(minus, seg.name, seg.com)
                column.append(((xp - xm) / (2 * step), (zp - zm) / (2 * step),
                               (plus[seg.name][2] - minus[seg.name][2]) / (2 * step)))
            jacobians.append(column)
        M = np.zeros((n, n))
        for k, seg in enumerate(self.params.segments):
            J = np.array([jacobians[i][k] for i in range(n)]).T  # rows: x, z, angle
            M += seg.mass * (J[:2].T @ J[:2]) + seg.inertia * np.outer(J[2], J[2])
        return M

    def balancing_lean(self, angles: dict[str, float], leaning, pin: tuple[str, float]) -> float:
        """The angle (rad) to turn the ``leaning`` links by, together, so that the centre of mass
        lies over ``pin`` = (link, distance along it): a stance leg leaned under a one-leg pose
        (eq 5.26)."""
        def offset(lean: float) -> float:
            q = self.joint_vector(0.0, 0.0, {**angles, **{n: angles[n] + lean for n in leaning}})
            frames = self.frames(q)
            return self.center_of_mass(q, np.zeros(len(q)))[0][0] - self.point(frames, *pin)[0]

        low, high = offset(-MAX_LEAN), offset(MAX_LEAN)
        if low * high > 0:
            raise ValueError(f"{self.params.name}: no lean of {', '.join(leaning)} within +-{MAX_LEAN} rad puts the "
                             f"centre of mass over the foot in the one-leg pose (eq 5.26): it stays {low:+.3f} .. "
                             f"{high:+.3f} m from it, so these link masses and lengths cannot stand on one leg")
        return brentq(offset, -MAX_LEAN, MAX_LEAN)

    def angular_momentum_row(self, q: np.ndarray) -> np.ndarray:
        """Row ``a`` with ``a @ qd`` the angular momentum about the centre of mass.

        Counter-clockwise positive (x right, z up); it is conserved in flight.
        """
        n = len(q)
        com, _ = self.center_of_mass(q, np.zeros(n))
        frames = self.velocity_jacobians(q)
        row = np.zeros(n)
        for seg in self.params.segments:
            x, z, vx, vz = self.point(frames, seg.name, seg.com)
            row += seg.inertia * frames[seg.name][5] + seg.mass * ((x - com[0]) * vz - (z - com[1]) * vx)
        return row

