"""A body loaded into one PyBullet client, and the named readings it gives.

This is what dm_control calls *Physics*: controllers and tasks ask the body
for the centre of mass, the thesis' absolute link angles (3.1: counter-clockwise
from +x, upright = pi/2), pad positions and ground reaction forces; nobody else
indexes raw PyBullet arrays.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pybullet as p

from bipeds.envs.kinematics import PlanarKinematics
from bipeds.urdf.parameters import BodyParameters

CONTACT_DISTANCE = 1e-3  # m: a pad this close to the ground counts as touching
CLEAR_HEIGHT = 1000.0  # m above the terrain: no contact pair survives there


@dataclass(frozen=True)
class Reading:
    """Everything measured about the body after one control step.

    Angles and rates are the thesis' absolute link angles, in the order of
    ``Body.link_names``; pad arrays follow ``Body.pad_names``; forces are the
    ground's force on each pad as (Fx, Fz) in N.
    """

    q: np.ndarray
    qd: np.ndarray
    link_angles: np.ndarray
    link_rates: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    pad_positions: np.ndarray
    pad_forces: np.ndarray
    pad_contact: np.ndarray
    touching_links: tuple[str, ...]


class Body:
    """One planar body (its URDF, parameters and joint map) in a client."""

    def __init__(self, client, params: BodyParameters, urdf_path: str):
        self.client = client
        self.params = params
        self.id = client.loadURDF(str(urdf_path), useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE)
        joints = [client.getJointInfo(self.id, j) for j in range(client.getNumJoints(self.id))]
        self.joint_index = {info[1].decode(): info[0] for info in joints}
        self.link_index = {info[12].decode(): info[0] for info in joints}
        self.link_name = {index: name for name, index in self.link_index.items()}
        movable = [info for info in joints if info[2] != p.JOINT_FIXED]
        self.joint_names = tuple(info[1].decode() for info in movable)
        self.movable = [info[0] for info in movable]
        self.revolute_mask = np.array([info[2] == p.JOINT_REVOLUTE for info in movable])

        segments = params.actuated
        self.torque_segments = tuple(s for s in segments if s.kind == "revolute")
        self.servo_segments = tuple(s for s in segments if s.kind == "prismatic")
        self.torque_joints = [self.joint_index[s.joint] for s in self.torque_segments]
        self.servo_joints = [self.joint_index[s.joint] for s in self.servo_segments]
        self.torque_limits = np.array([s.torque_limit for s in self.torque_segments])

        # absolute angle of each rigid link = its zero-pose angle + the
        # revolute joint angles on its path from the root (root_pitch included)
        self.link_names = tuple(s.name for s in params.segments if s.length > 0.0)
        column = {name: k for k, name in enumerate(self.joint_names)}
        self._angle_offset = np.array([params.segment(n).angle for n in self.link_names])
        self._angle_map = np.zeros((len(self.link_names), len(self.movable)))
        for row, name in enumerate(self.link_names):
            seg = params.segment(name)
            while seg is not None:
                self._angle_map[row, column[seg.joint or "root_pitch"]] = 1.0
                seg = params.segment(seg.parent) if seg.parent else None
        self._angle_map[:, ~self.revolute_mask] = 0.0

        self.kinematics = PlanarKinematics(params, self.joint_names)
        self.pad_names = tuple(pad.name for pad in params.pads)
        self.plane_axis = 1 if params.plane == "frontal" else 0  # the world axis the model's x runs along
        self.pad_links = [self.link_index[n] for n in self.pad_names]
        massive = [s for s in params.segments if s.mass > 0.0]
        self._mass_links = [self.link_index[s.name] for s in massive]
        self._masses = np.array([s.mass for s in massive])
        self.total_mass = float(self._masses.sum())
        self._mass_fractions = self._masses / self.total_mass
        self._read_links = self._mass_links + self.pad_links
        # bound once: the client's attribute lookup costs more than the calls
        cid = client._client
        self._joint_states = functools.partial(p.getJointStates, physicsClientId=cid)
        self._link_states = functools.partial(p.getLinkStates, physicsClientId=cid)
        self._contact_points = functools.partial(p.getContactPoints, physicsClientId=cid)
        self._pad_row = {link: k for k, link in enumerate(self.pad_links)}

        client.setJointMotorControlArray(self.id, self.movable, p.VELOCITY_CONTROL, forces=[0.0] * len(self.movable))
        for s in self.servo_segments:
            client.changeDynamics(self.id, self.joint_index[s.joint], jointLowerLimit=-1e3, jointUpperLimit=1e3)

    # -- configuration -------------------------------------------------------
    def absolute_angles(self, q: np.ndarray) -> np.ndarray:
        """Thesis absolute link angles (rad) from the joint vector ``q``."""
        return self._angle_offset + self._angle_map @ q

    def joint_vector(self, hip_x: float, hip_z: float, angles: dict[str, float],
                     extensions: dict[str, float] | None = None) -> np.ndarray:
        """The joint vector placing the hip at (x, z) with the given absolute angles."""
        return self.kinematics.joint_vector(hip_x, hip_z, angles, extensions)

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        for joint, position, velocity in zip(self.movable, q, qd):
            self.client.resetJointState(self.id, joint, float(position), float(velocity))

    def drop_contacts(self) -> None:
        """Lift the body clear of the terrain so that collision detection discards its contact pairs.

        PyBullet's restoreState leaves the contact manifolds alone, and their cached impulses
        warm-start the solver: contacts kept from the last episode would make the next one differ
        from a fresh environment's (seen on B2D7Link-Stairs at the third step).
        """
        q = np.zeros(len(self.movable))
        q[self.joint_names.index("root_z")] = CLEAR_HEIGHT
        self.set_state(q, np.zeros_like(q))
        self.client.performCollisionDetection()

    def pad_clearances(self, ground_height) -> np.ndarray:
        """Height of each pad's surface above the ground (``pad_names`` order), as the body stands now."""
        links = self.client.getLinkStates(self.id, self.pad_links, computeForwardKinematics=1)
        a = self.plane_axis
        return np.array([link[0][2] - pad.radius - ground_height(link[0][a])
                         for link, pad in zip(links, self.params.pads)])

    # -- readings ------------------------------------------------------------
    def read(self, ground_id: int, thesis_pads=None) -> Reading:
        """Measure the body now (one call each for joints, links and contacts); the pad forces and
        contacts come from ``thesis_pads`` (a :class:`~bipeds.envs.contact.ThesisPads`) when given."""
        states = self._joint_states(self.id, self.movable)
        q = np.array([s[0] for s in states])
        qd = np.array([s[1] for s in states])
        links = self._link_states(self.id, self._read_links, computeLinkVelocity=1)
        n = len(self._mass_links)
        com = self._mass_fractions @ np.array([links[k][0] for k in range(n)])
        com_velocity = self._mass_fractions @ np.array([links[k][6] for k in range(n)])
        a = self.plane_axis
        pads = np.array([(links[k][0][a], links[k][0][2]) for k in range(n, len(links))])

        forces = np.zeros((len(self.pad_links), 2))
        contact = np.zeros(len(self.pad_links), dtype=bool)
        touching = []
        for point in self._contact_points(bodyA=self.id, bodyB=ground_id):
            if point[8] > CONTACT_DISTANCE:
                continue
            row = self._pad_row.get(point[3])
            if row is None:
                touching.append(self.link_name[point[3]] if point[3] >= 0 else "world")
                continue
            contact[row] = True
            # PyBullet reports friction as the force on B along its directions
            normal, f_n = point[7], point[9]
            f1, d1, f2, d2 = point[10], point[11], point[12], point[13]
            forces[row, 0] += f_n * normal[a] - f1 * d1[a] - f2 * d2[a]
            forces[row, 1] += f_n * normal[2] - f1 * d1[2] - f2 * d2[2]
        if thesis_pads is not None:
            forces, contact = thesis_pads.forces.copy(), thesis_pads.contact.copy()
        return Reading(
            q=q, qd=qd,
            link_angles=self._angle_offset + self._angle_map @ q,
            link_rates=self._angle_map @ qd,
            com=com[[a, 2]], com_velocity=com_velocity[[a, 2]],
            pad_positions=pads, pad_forces=forces,
            pad_contact=contact,
            touching_links=tuple(touching),
        )
