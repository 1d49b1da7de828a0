"""A body loaded into one PyBullet client, and the named readings it gives.

This is what dm_control calls *Physics*: controllers and tasks ask the body for
the centre of mass, pad positions and ground reaction forces, as 3-vectors in
the world, and for a planar body the thesis' absolute link angles (3.1:
counter-clockwise from +x, upright = pi/2) and the same readings projected onto
its plane; nobody else indexes raw PyBullet arrays.  Any mount of
:mod:`bipeds.urdf.model` loads: a planar one on its fixed ``world`` link, a
floating one on PyBullet's free base.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pybullet as p

from bipeds.urdf.kinematics import PlanarKinematics, TreeKinematics
from bipeds.urdf.model import FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES
from bipeds.urdf.parameters import BodyParameters
from bipeds.urdf.record import model_of
from bipeds.urdf.rotations import quaternion_of

CONTACT_DISTANCE = 1e-3  # m: a pad this close to the ground counts as touching
CLEAR_HEIGHT = 1000.0  # m above the terrain: no contact pair survives there


@dataclass(slots=True)
class Reading:
    """Everything measured about the body after one control step (read-only by convention: a frozen
    dataclass's construction would cost a fifth of the reading's own Python time).

    ``q`` / ``qd``: the generalised positions and rates (a floating body's start with its base:
    position, quaternion x, y, z, w; linear then angular velocity).  The ``*_3d`` readings are
    world 3-vectors: the centre of mass and its velocity, each pad's centre (``Body.pad_names``
    order) and the ground's force on it (N).  ``com``, ``com_velocity``, ``pad_positions`` and
    ``pad_forces`` are those projected onto the body's plane, (x, z) with the plane's own x (the
    world's y for a frontal body; a floating body's sagittal x-z); ``link_angles`` / ``link_rates``
    are a planar body's thesis absolute angles (``Body.link_names`` order), empty for a floating one.
    ``body_rotation`` turns the body link's upright orientation (:attr:`Body.upright`) into its
    orientation now; ``body_rate`` is its angular velocity.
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
    com_3d: np.ndarray
    com_velocity_3d: np.ndarray
    pad_positions_3d: np.ndarray
    pad_forces_3d: np.ndarray
    body_rotation: np.ndarray  # 3x3, the body link's orientation relative to upright (world axes)
    body_rate: np.ndarray  # the body link's angular velocity, rad/s (world axes)


class Body:
    """One body (its URDF, link table and joint map) in a client."""

    def __init__(self, client, params, urdf_path: str):
        self.client = client
        self.params = params
        self.model = model_of(params)
        self.floating = self.model.mount == "floating"
        self.id = client.loadURDF(str(urdf_path), useFixedBase=not self.floating, flags=p.URDF_USE_INERTIA_FROM_FILE)
        joints = [client.getJointInfo(self.id, j) for j in range(client.getNumJoints(self.id))]
        self.joint_index = {info[1].decode(): info[0] for info in joints}
        self.link_index = {info[12].decode(): info[0] for info in joints}
        self.link_index[self.model.links[0].name if self.floating else "world"] = -1
        self.link_name = {index: name for name, index in self.link_index.items()}
        movable = [info for info in joints if info[2] != p.JOINT_FIXED]
        self.joint_names = tuple(info[1].decode() for info in movable)
        self.movable = [info[0] for info in movable]
        self.revolute_mask = np.array([info[2] == p.JOINT_REVOLUTE for info in movable])

        # actuated joints in the link table's order: torque-driven revolutes, then the extensions' servos
        spec = {j.name: j for j in self.model.joints}
        actuated = [j for j in self.model.body_joints if j.role == "extension" or (j.torque_driven and not j.passive)]
        self.torque_joint_names = tuple(j.name for j in actuated if j.role != "extension")
        self.servo_joint_names = tuple(j.name for j in actuated if j.role == "extension")
        self.passive_joint_names = tuple(j.name for j in self.model.body_joints if j.passive)
        self.passive_joints = [self.joint_index[n] for n in self.passive_joint_names]
        self.passive_stiffness = np.array([spec[n].stiffness for n in self.passive_joint_names])
        self.torque_joints = [self.joint_index[n] for n in self.torque_joint_names]
        self.servo_joints = [self.joint_index[n] for n in self.servo_joint_names]
        self.torque_limits = np.array([spec[n].torque_limit for n in self.torque_joint_names])

        self.pad_names = tuple(link.name for link in self.model.pads)
        self.pad_radii = np.array([link.collisions[0].size[0] for link in self.model.pads])
        self.plane_axis = 1 if self.model.mount == "frontal" else 0  # the world axis the plane's x runs along
        self._plane = slice(1, 3) if self.plane_axis else slice(0, 3, 2)  # a world 3-vector's (plane x, z)
        self.pad_links = [self.link_index[n] for n in self.pad_names]
        # a floating body's base carries mass and is read from its own state; a planar mount's world is massless
        massive = [link for link in self.model.links if link.inertial is not None and link.inertial.mass > 0.0]
        self._base_massive = self.floating and massive[0].joint is None
        self._mass_links = [self.link_index[link.name] for link in massive[int(self._base_massive):]]
        self._masses = np.array([link.inertial.mass for link in massive])
        self.total_mass = float(self._masses.sum())
        self._mass_fractions = self._masses / self.total_mass
        self._read_links = self._mass_links + self.pad_links
        # the body link (role "body": the torso) and its world orientation when the body stands upright
        self.body_link_name = next(link.name for link in self.model.links if link.role == "body")
        self.body_link = self.link_index[self.body_link_name]
        self._body_row = None if self.body_link == -1 else self._read_links.index(self.body_link)
        self.upright = self._upright_rotation()
        self.position_names = (("base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw")
                               if self.floating else ()) + self.joint_names
        self.velocity_names = (("base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz")
                               if self.floating else ()) + self.joint_names
        base = self.model.links[0].inertial
        self._base_com = np.array(base.com if self.floating and base is not None else (0.0, 0.0, 0.0))
        self._planar_readings(params)
        # bound once: the client's attribute lookup costs more than the calls
        cid = client._client
        self._joint_states = functools.partial(p.getJointStates, physicsClientId=cid)
        self._link_states = functools.partial(p.getLinkStates, physicsClientId=cid)
        self._contact_points = functools.partial(p.getContactPoints, physicsClientId=cid)
        self._base_state = functools.partial(p.getBasePositionAndOrientation, physicsClientId=cid)
        self._base_velocity = functools.partial(p.getBaseVelocity, physicsClientId=cid)
        self._pad_row = {link: k for k, link in enumerate(self.pad_links)}

        client.setJointMotorControlArray(self.id, self.movable, p.VELOCITY_CONTROL, forces=[0.0] * len(self.movable))
        # the joints' stops (a spatial body's ranges of motion); PyBullet reports lower > upper for a free joint
        lower, upper = np.array([(info[8], info[9]) for info in movable]).reshape(-1, 2).T
        free = lower > upper
        self._lower, self._upper = np.where(free, -np.inf, lower), np.where(free, np.inf, upper)

    def _planar_readings(self, params) -> None:
        """A planar body's thesis angles: each rigid link's absolute angle is its zero-pose angle plus
        the revolute joint angles on its path from the root (root_pitch included)."""
        if not isinstance(params, BodyParameters):
            self.link_names, self.kinematics, self._angle_offset = (), None, np.zeros(0)
            return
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

    def _rest_frames(self) -> dict[str, np.ndarray]:
        """Every link's world frame with every joint at zero and a floating base turned by its table's rest
        rotation (:attr:`~bipeds.urdf.dh.SpatialBody.rest_rotation`): the body upright at rest."""
        base = np.eye(4)
        if self.floating:
            base[:3, :3] = self.params.rest_rotation
        return TreeKinematics(self.model).frames({}, base)

    def _upright_rotation(self) -> np.ndarray:
        """The body link's world orientation upright at rest."""
        return self._rest_frames()[self.body_link_name][:3, :3]

    def joint_axes(self) -> dict[str, np.ndarray]:
        """The world axis of every movable joint with the body upright at rest."""
        return TreeKinematics(self.model).joint_axes(self._rest_frames())

    def joint_states(self, joints) -> list[tuple]:
        """PyBullet's state (position, rate, reaction, applied torque) of each of ``joints`` now."""
        return self._joint_states(self.id, joints)

    def spring_torques(self, angles) -> list[float]:
        """The passive joints' spring torques at their ``angles`` (rad), -k q (their dampers are the URDF's
        joint damping)."""
        return [-k * angle for k, angle in zip(self.passive_stiffness, angles)]

    # -- configuration -------------------------------------------------------
    def pose_vector(self, position, rotation: np.ndarray, joints: dict[str, float] | None = None) -> np.ndarray:
        """A floating body's ``q``: its base link's frame at world ``position`` (the torso's foot, or the
        pelvis), the body link turned from upright by ``rotation`` (3x3, world axes), joints by name
        (zero when left out)."""
        base = rotation @ self.params.rest_rotation
        q = np.zeros(FREE_BASE_POSITIONS + len(self.movable))
        q[:3] = np.asarray(position, float) + base @ self._base_com
        q[3:7] = quaternion_of(base)
        for name, value in (joints or {}).items():
            q[FREE_BASE_POSITIONS + self.joint_names.index(name)] = value
        return q

    def absolute_angles(self, q: np.ndarray) -> np.ndarray:
        """Thesis absolute link angles (rad) from a planar body's joint vector ``q``."""
        return self._angle_offset + self._angle_map @ q

    def joint_vector(self, hip_x: float, hip_z: float, angles: dict[str, float],
                     extensions: dict[str, float] | None = None) -> np.ndarray:
        """The joint vector placing a planar body's hip at (x, z) with the given absolute angles."""
        return self.kinematics.joint_vector(hip_x, hip_z, angles, extensions)

    def set_state(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Put the body at ``q`` moving at ``qd`` (a floating body's base first, see :class:`Reading`); a joint
        asked past its stop starts at the stop (a start pose on a steep slope, with reset noise)."""
        if self.floating:
            self.client.resetBasePositionAndOrientation(self.id, [float(v) for v in q[:3]], [float(v) for v in q[3:7]])
            self.client.resetBaseVelocity(self.id, [float(v) for v in qd[:3]], [float(v) for v in qd[3:6]])
            q, qd = q[FREE_BASE_POSITIONS:], qd[FREE_BASE_VELOCITIES:]
        q = np.clip(q, self._lower, self._upper)
        for joint, position, velocity in zip(self.movable, q, qd):
            self.client.resetJointState(self.id, joint, float(position), float(velocity))

    def drop_contacts(self) -> None:
        """Lift the body clear of the terrain so that collision detection discards its contact pairs.

        PyBullet's restoreState leaves the contact manifolds alone, and their cached impulses
        warm-start the solver: contacts kept from the last episode would make the next one differ
        from a fresh environment's (seen on B2D7Link-Stairs at the third step).
        """
        if self.floating:
            q = np.zeros(FREE_BASE_POSITIONS + len(self.movable))
            q[2], q[6] = CLEAR_HEIGHT, 1.0
            self.set_state(q, np.zeros(FREE_BASE_VELOCITIES + len(self.movable)))
        else:
            q = np.zeros(len(self.movable))
            q[self.joint_names.index("root_z")] = CLEAR_HEIGHT
            self.set_state(q, np.zeros_like(q))
        self.client.performCollisionDetection()

    def pad_clearances(self, ground_height) -> np.ndarray:
        """Height of each pad's surface above the ground (``pad_names`` order), as the body stands now."""
        links = self.client.getLinkStates(self.id, self.pad_links, computeForwardKinematics=1)
        a = self.plane_axis
        return np.array([link[0][2] - radius - ground_height(link[0][a]) for link, radius in zip(links, self.pad_radii)])

    # -- readings ------------------------------------------------------------
    def read(self, ground_id: int, thesis_pads=None) -> Reading:
        """Measure the body now (one call each for joints, links and contacts); the pad forces and
        contacts come from ``thesis_pads`` (a :class:`~bipeds.envs.contact.ThesisPads`) when given."""
        states = self._joint_states(self.id, self.movable)
        # forward kinematics recomputed: without it PyBullet gives the link frames of the start of the last
        # substep and turns the links' velocities into the world by them, off the state reached by up to
        # 0.7 m/s (the centre of mass) and 7 cm (a link) under full-scale random actions
        links = self._link_states(self.id, self._read_links, computeLinkVelocity=1, computeForwardKinematics=1)
        n = len(self._mass_links)
        centres = [links[k][0] for k in range(n)]
        velocities = [links[k][6] for k in range(n)]
        if self.floating:
            position, orientation = self._base_state(self.id)  # the base's centre of mass
            linear, angular = self._base_velocity(self.id)
            q = np.array([*position, *orientation, *(s[0] for s in states)])
            qd = np.array([*linear, *angular, *(s[1] for s in states)])
            if self._base_massive:
                centres, velocities = [position, *centres], [linear, *velocities]
        else:
            q, qd = np.array([s[0] for s in states]), np.array([s[1] for s in states])
        if self._body_row is None:
            body_orientation, body_rate = orientation, angular
        else:
            body_orientation, body_rate = links[self._body_row][1], links[self._body_row][7]
        body_rotation = np.array(p.getMatrixFromQuaternion(body_orientation)).reshape(3, 3) @ self.upright.T
        com = self._mass_fractions @ np.array(centres)
        com_velocity = self._mass_fractions @ np.array(velocities)
        pads = np.array([links[k][0] for k in range(n, len(links))])
        plane = self._plane

        forces = [[0.0, 0.0, 0.0] for _ in self.pad_links]
        contact = [False] * len(self.pad_links)
        touching = []
        for point in self._contact_points(bodyA=self.id, bodyB=ground_id):
            if point[8] > CONTACT_DISTANCE:
                continue
            row = self._pad_row.get(point[3])
            if row is None:
                touching.append(self.link_name[point[3]])
                continue
            contact[row] = True
            # PyBullet reports friction as the force on B along its directions
            (nx, ny, nz), _, f_n, f1, (ax, ay, az), f2, (bx, by, bz) = point[7:14]
            force = forces[row]
            force[0] += f_n * nx - f1 * ax - f2 * bx
            force[1] += f_n * ny - f1 * ay - f2 * by
            force[2] += f_n * nz - f1 * az - f2 * bz
        forces, contact = np.array(forces), np.array(contact)
        if thesis_pads is not None:
            forces[:] = 0.0
            if self.floating:
                forces[:] = thesis_pads.forces
            else:
                forces[:, plane] = thesis_pads.forces
            contact = thesis_pads.contact.copy()
        return Reading(
            q=q, qd=qd,
            link_angles=self._angle_offset + self._angle_map @ q if self.kinematics else self._angle_offset,
            link_rates=self._angle_map @ qd if self.kinematics else self._angle_offset,
            com=com[plane], com_velocity=com_velocity[plane],
            pad_positions=pads[:, plane], pad_forces=forces[:, plane],
            pad_contact=contact,
            touching_links=tuple(touching),
            com_3d=com, com_velocity_3d=com_velocity, pad_positions_3d=pads, pad_forces_3d=forces,
            body_rotation=body_rotation, body_rate=np.array(body_rate),
        )
