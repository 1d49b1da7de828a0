"""The thesis' ground model (4.3, Fig 4.31): spring-damper foot pads anchored where they land.

``contact_model="thesis"`` replaces PyBullet's contact at the pads (the other
links still collide, so falls are seen as before).  Each pad carries one
element normal to the surface and one along it.  At touchdown the tangential
element attaches to the surface and, like the integral term of a PID
controller (4.3: "error terms are continually summed up between the current
position and the initial contact position"), holds the touchdown point:

    F_n = max(0, k d + c d')                       d: penetration of the pad
    F_t = -(k s + c s' + k_i int s dt)             s: slip since touchdown

with ``k = PAD_STIFFNESS``, ``c = PAD_DAMPING`` (the values PyBullet's own
compliant contact uses, so the two models agree on a standing body) and
``k_i = PAD_INTEGRAL_GAIN``; the thesis gives no numbers.  The touchdown point
is held until ``|F_t|`` would exceed ``mu F_n``: the pad then slides, the
tangential force stays on the friction limit, and a new holding point is
taken where the pad stops (4.3, 6.2.5).  The slip ``s`` is integrated from the
contact point's velocity, so a pad that rolls without slipping stays anchored;
the integral term works on the mean slip of the pads a link holds by (a foot's
heel and toe move together, so it cannot undo a difference between them).

The stiff elements act on light links (a 0.2 kg foot), so they are
integrated implicitly, as stiff contact solvers do: the forces are those of
the elements at the end of the physics step, solved through the body's mass
matrix, the joint torques and the pads' Jacobians (the leg extensions'
position servos held rigid), with no pad pulling and none outside its
friction cone.  Explicit forces needed steps of 1/4800 s on the feet (the
thesis' "smaller time step", 4.3); this runs at the default 1/240 s.
"""

from __future__ import annotations

import functools

import numpy as np
import pybullet as p

from bipeds.urdf.dynamics import BIAS_ORDER
from bipeds.urdf.model import FREE_BASE_VELOCITIES
from bipeds.urdf.parameters import PAD_DAMPING, PAD_INTEGRAL_GAIN, PAD_STIFFNESS

CONTACT_MODELS = ("pybullet", "thesis")


class ThesisPads:
    """The pads of one body on one terrain, stepped with the physics."""

    def __init__(self, client, body, terrain, ground_id: int, physics_dt: float):
        self.body, self.terrain, self.dt = body, terrain, physics_dt
        self.links = list(body.pad_links)
        self.radii = list(body.pad_radii)
        self.axis = body.plane_axis
        for link in self.links:  # the pads leave PyBullet's contact to this model
            for ground_link in range(-1, client.getNumJoints(ground_id)):
                client.setCollisionFilterPair(body.id, ground_id, link, ground_link, 0)
        servoed = set(body.servo_joints)
        self._free = np.array([k for k, joint in enumerate(body.movable) if joint not in servoed])
        self._torque_columns = [body.movable.index(joint) for joint in body.torque_joints]
        # bound once, as the env does: BulletClient's attribute lookup costs more than some of these calls
        self._pb = {name: functools.partial(getattr(p, name), physicsClientId=client._client)
                    for name in ("getLinkStates", "getJointStates", "getMatrixFromQuaternion", "calculateJacobian",
                                 "calculateMassMatrix", "calculateInverseDynamics", "applyExternalForce")}
        n = len(self.links)
        self.forces = np.zeros((n, 2))
        self.contact = np.zeros(n, dtype=bool)
        self._slip = np.zeros(n)
        # the integral acts on each link's mean slip: two pads anchored on one rigid foot cannot undo a
        # difference in their anchors, and integrating it squeezed heel against toe until one slid
        parents = [pad.parent for pad in body.params.pads]
        self._group = [sorted(set(parents)).index(parent) for parent in parents]
        self._slip_integral = np.zeros(len(set(parents)))

    def reset(self) -> None:
        """Lift every pad off: no anchor, no accumulated error."""
        for array in (self.forces, self._slip, self._slip_integral):
            array[...] = 0.0
        self.contact[:] = False

    def apply(self, torques) -> None:
        """Compute each pad's ground force for the coming physics step, in which the joints apply
        ``torques`` (``Body.torque_joints`` order), and apply it."""
        a, push = self.axis, self._pb["applyExternalForce"]
        for k, point in self._update(self.dt, torques):
            force = [0.0, 0.0, self.forces[k, 1]]
            force[a] = self.forces[k, 0]
            push(self.body.id, self.links[k], force, point, p.WORLD_FRAME)

    def measure(self) -> None:
        """Refresh ``forces`` and ``contact`` for the body as it is now, accumulating nothing."""
        self._update(0.0, None)

    def _update(self, dt: float, torques) -> list[tuple[int, list]]:
        """Each pad's force (into ``forces``); returns (pad, world point) for the pads that carry one."""
        touching = self._touching()
        self.contact[:] = False
        if not touching:
            return []
        joints = self._pb["getJointStates"](self.body.id, self.body.movable)
        q = [s[0] for s in joints]
        qd = np.array([s[1] for s in joints])
        jacobian, points = self._contact_rows(touching, q)
        rates = jacobian @ qd  # (normal, tangential) velocity of each contact point
        # f = -(k e + c e' + k_i int e), e = (-depth, slip) per pad
        drive = PAD_DAMPING * rates + np.ravel(
            [(-PAD_STIFFNESS * depth, PAD_STIFFNESS * self._slip[k] + PAD_INTEGRAL_GAIN * self._slip_integral[self._group[k]])
             for k, depth, _, _ in touching])
        system = np.eye(len(drive))
        if dt > 0.0:
            coupling, drive = self._step_end(jacobian, rates, drive, q, qd, torques, dt)
            system += coupling
        forces, sliding = self._solve(system, -drive, rates[1::2])
        carried, holding = [], []
        for j, (k, depth, normal, _) in enumerate(touching):
            f_n, f_t = forces[2 * j], forces[2 * j + 1]
            if f_n <= 0.0:  # touching, but carrying nothing: not anchored
                self._lift(k)
                continue
            slip_rate = rates[2 * j + 1]
            if sliding[j] and dt > 0.0:  # re-anchor where the spring agrees with the friction force
                self._slip[k] = -(f_t + PAD_DAMPING * slip_rate) / PAD_STIFFNESS
            elif dt > 0.0:
                self._slip[k] += slip_rate * dt
                holding.append(k)
            self.contact[k] = True
            self.forces[k] = f_n * normal + f_t * np.array([normal[1], -normal[0]])
            carried.append((k, points[j]))
        for group in range(len(self._slip_integral) if dt > 0.0 else 0):
            held = [k for k in holding if self._group[k] == group]
            if held:
                self._slip_integral[group] += float(np.mean(self._slip[held])) * dt
            else:  # lifted or sliding: a new holding point will be taken
                self._slip_integral[group] = 0.0
        return carried

    def _touching(self) -> list[tuple[int, float, np.ndarray, tuple]]:
        """(pad, depth, ground normal, link state) of each pad reaching into the ground; the others lift."""
        a, touching = self.axis, []
        states = self._pb["getLinkStates"](self.body.id, self.links, computeLinkVelocity=1, computeForwardKinematics=1)
        for k, state in enumerate(states):
            if a == 0:
                depth, normal = self.terrain.penetration(np.array([state[0][0], state[0][2]]), self.radii[k])
            else:  # a frontal body: the ground is level across its plane
                depth, normal = self.radii[k] - state[0][2] + self.terrain.height(state[0][0]), np.array([0.0, 1.0])
            if depth > 0.0:
                touching.append((k, depth, normal, state))
            else:
                self._lift(k)
        return touching

    def _contact_rows(self, touching, q: list) -> tuple[np.ndarray, list]:
        """The contact points' Jacobian rows (normal, then tangent, per pad) and their world positions."""
        a, zeros = self.axis, [0.0] * len(q)
        rows, points = [], []
        for k, _, normal, state in touching:
            lever = [0.0, 0.0, -self.radii[k] * normal[1]]  # centre to contact point
            lever[a] = -self.radii[k] * normal[0]
            rotation = np.array(self._pb["getMatrixFromQuaternion"](state[1])).reshape(3, 3)
            linear, _ = self._pb["calculateJacobian"](self.body.id, self.links[k], list(rotation.T @ lever),
                                                      q, zeros, zeros)
            in_plane = np.array(linear)[[a, 2]]
            rows += [normal @ in_plane, np.array([normal[1], -normal[0]]) @ in_plane]
            points.append([c + l for c, l in zip(state[0], lever)])
        return np.array(rows), points

    def _step_end(self, jacobian, rates, drive, q, qd, torques, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The implicit system for the elements' forces at the step's end, when the contact points move at
        ``rates + dt J M^-1 (tau - h + J^T f)``:  ``(1 + dt (c + k dt) J M^-1 J^T) f = -drive``."""
        free = self._free
        mass = np.array(self._pb["calculateMassMatrix"](self.body.id, q))[np.ix_(free, free)]
        generalised = -np.array(self._pb["calculateInverseDynamics"](self.body.id, q, list(qd), [0.0] * len(q)))
        generalised[self._torque_columns] += torques
        reduced = jacobian[:, free]
        response = np.linalg.solve(mass, np.column_stack([reduced.T, generalised[free]]))
        gain = dt * (PAD_DAMPING + PAD_STIFFNESS * dt)
        return gain * (reduced @ response[:, :-1]), drive + PAD_STIFFNESS * dt * rates + gain * (reduced @ response[:, -1])

    def _solve(self, system: np.ndarray, target: np.ndarray, slip_rates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Solve ``system f = target`` for (normal, tangential) pad forces with no pad pulling and none
        outside its friction cone: a pad that would pull carries nothing, one that would slip has its
        tangential row replaced by ``f_t = -mu f_n sign(slip rate)`` (tested first: a stuck pad's tangential
        demand can drag its normal force negative), and a pad taken off that the others would press down
        again is put back, frictionless for this step (a few passes of this active-set search)."""
        n = len(target) // 2
        on, sliding, sign = np.ones(n, dtype=bool), np.zeros(n, dtype=bool), np.zeros(n)
        mu = self.terrain.mu
        for _ in range(4 * n + 1):
            matrix, rhs = system.copy(), target.copy()
            for j in range(n):
                if not on[j]:
                    matrix[2 * j:2 * j + 2] = 0.0
                    matrix[2 * j, 2 * j] = matrix[2 * j + 1, 2 * j + 1] = 1.0
                    rhs[2 * j:2 * j + 2] = 0.0
                elif sliding[j]:
                    matrix[2 * j + 1] = 0.0
                    matrix[2 * j + 1, 2 * j + 1], matrix[2 * j + 1, 2 * j] = 1.0, -sign[j] * mu
                    rhs[2 * j + 1] = 0.0
            forces = np.linalg.solve(matrix, rhs)
            normal, tangential = forces[0::2], forces[1::2]
            # first the friction limit: a stuck pad's tangential demand can drag its normal force negative
            slipping = on & ~sliding & (np.abs(tangential) > mu * np.maximum(normal, 0.0))
            if slipping.any():
                sliding |= slipping
                moving = np.abs(slip_rates) > 1e-3  # friction opposes the slip; at rest, the pull
                sign[slipping] = np.where(moving, -np.sign(slip_rates), np.sign(tangential))[slipping]
                continue
            pulling = on & (normal <= 0.0)
            if pulling.any():
                on &= ~pulling
                continue
            # the normal force an off pad would carry, the others as they are
            pressed = [j for j in np.flatnonzero(~on)
                       if target[2 * j] - system[2 * j] @ forces > 0.0]
            if not pressed:
                break
            # back on without friction: its own friction, through the foot's rotation, had lifted it
            # (Painleve's paradox of a stiff contact), and it would be taken off again
            on[pressed], sliding[pressed], sign[pressed] = True, True, 0.0
        return forces, sliding

    def _lift(self, k: int) -> None:
        self.forces[k] = 0.0
        self._slip[k] = 0.0


class SpatialThesisPads:
    """The thesis' pads in 3D (4.2.3: "a 3D version of the spring-damper foot pad") for a floating body:
    each pad carries one element normal to the ground and two along it (along the slope and across it),
    anchored at touchdown with the integral on the slip as in 2D; the tangential force stays inside the
    friction cone ``|F_t| <= mu F_n`` and, sliding, opposes the slip.  Solved implicitly as
    :class:`ThesisPads` through the body's mass matrix in PyBullet's free-base velocities (the base's angular
    and linear velocity in its own frame, then the joints), whose Jacobians give base-frame velocities."""

    def __init__(self, client, body, terrain, ground_id: int, physics_dt: float):
        self.body, self.terrain, self.dt = body, terrain, physics_dt
        self.links = list(body.pad_links)
        self.radii = list(body.pad_radii)
        for link in self.links:
            for ground_link in range(-1, client.getNumJoints(ground_id)):
                client.setCollisionFilterPair(body.id, ground_id, link, ground_link, 0)
        servoed = set(body.servo_joints)
        n_joints = len(body.movable)
        self._free = np.array(list(range(FREE_BASE_VELOCITIES))
                              + [FREE_BASE_VELOCITIES + k for k, j in enumerate(body.movable) if j not in servoed])
        self._torque_columns = [FREE_BASE_VELOCITIES + body.movable.index(joint) for joint in body.torque_joints]
        self._passive = [body.movable.index(joint) for joint in body.passive_joints]
        self._zeros = [0.0] * n_joints
        self._pb = {name: functools.partial(getattr(p, name), physicsClientId=client._client)
                    for name in ("getLinkStates", "getJointStates", "calculateJacobian", "calculateMassMatrix",
                                 "calculateInverseDynamics", "applyExternalForce", "getBasePositionAndOrientation",
                                 "getBaseVelocity", "getMatrixFromQuaternion", "getEulerFromQuaternion",
                                 "getQuaternionFromEuler")}
        n = len(self.links)
        self.forces = np.zeros((n, 3))
        self.contact = np.zeros(n, dtype=bool)
        self._slip = np.zeros((n, 2))
        parents = [link.parent for link in body.model.pads]
        self._group = [sorted(set(parents)).index(parent) for parent in parents]
        self._slip_integral = np.zeros((len(set(parents)), 2))

    def reset(self) -> None:
        for array in (self.forces, self._slip, self._slip_integral):
            array[...] = 0.0
        self.contact[:] = False

    def apply(self, torques) -> None:
        for k, point in self._update(self.dt, torques):
            self._pb["applyExternalForce"](self.body.id, self.links[k], self.forces[k].tolist(), point, p.WORLD_FRAME)

    def measure(self) -> None:
        self._update(0.0, None)

    def _frames(self, normal2: np.ndarray) -> np.ndarray:
        """Rows: the ground's normal, the tangent along the slope, the tangent across it (world 3-vectors)."""
        nx, nz = normal2
        return np.array([[nx, 0.0, nz], [nz, 0.0, -nx], [0.0, 1.0, 0.0]])

    def _update(self, dt: float, torques) -> list:
        states = self._pb["getLinkStates"](self.body.id, self.links, computeLinkVelocity=1, computeForwardKinematics=1)
        touching = []
        for k, state in enumerate(states):
            depth, normal = self.terrain.penetration(np.array([state[0][0], state[0][2]]), self.radii[k])
            if depth > 0.0:
                touching.append((k, depth, self._frames(normal), state))
            else:
                self.forces[k], self._slip[k] = 0.0, 0.0
        self.contact[:] = False
        if not touching:
            return []
        position, orientation = self._pb["getBasePositionAndOrientation"](self.body.id)
        linear, angular = self._pb["getBaseVelocity"](self.body.id)
        R = np.array(self._pb["getMatrixFromQuaternion"](orientation)).reshape(3, 3)
        joints = self._pb["getJointStates"](self.body.id, self.body.movable)
        q = [s[0] for s in joints]
        nu = np.concatenate([R.T @ np.array(angular), R.T @ np.array(linear), [s[1] for s in joints]])
        rows, points = [], []
        for k, _, frame, state in touching:
            lever = -self.radii[k] * frame[0]  # centre to contact point, world
            link_R = np.array(self._pb["getMatrixFromQuaternion"](state[1])).reshape(3, 3)
            jacobian, _ = self._pb["calculateJacobian"](self.body.id, self.links[k], list(link_R.T @ lever), q,
                                                        self._zeros, self._zeros)
            rows.append(frame @ R @ np.array(jacobian))
            points.append([c + l for c, l in zip(state[0], lever)])
        jacobian = np.vstack(rows)
        rates = jacobian @ nu  # (normal, along, across) velocity of each contact point
        elastic = []
        for j, (k, depth, _, _) in enumerate(touching):
            held = PAD_STIFFNESS * self._slip[k] + PAD_INTEGRAL_GAIN * self._slip_integral[self._group[k]]
            elastic += [-PAD_STIFFNESS * depth, *held]
        drive = PAD_DAMPING * rates + np.array(elastic)
        system = np.eye(len(drive))
        if dt > 0.0:
            free = self._free
            mass = np.array(self._pb["calculateMassMatrix"](self.body.id, q))[np.ix_(free, free)]
            generalised = -self._bias(position, orientation, q, nu)
            generalised[self._torque_columns] += torques
            for column in self._passive:  # the passive springs the env applies this step
                generalised[FREE_BASE_VELOCITIES + column] -= self.body.passive_stiffness[self._passive.index(column)] * q[column]
            reduced = jacobian[:, free]
            response = np.linalg.solve(mass, np.column_stack([reduced.T, generalised[free]]))
            gain = dt * (PAD_DAMPING + PAD_STIFFNESS * dt)
            system += gain * (reduced @ response[:, :-1])
            drive = drive + PAD_STIFFNESS * dt * rates + gain * (reduced @ response[:, -1])
        forces, sliding = self._solve(system, -drive, rates)
        carried, holding = [], []
        for j, (k, _, frame, _) in enumerate(touching):
            f_n, f_t = forces[3 * j], forces[3 * j + 1: 3 * j + 3]
            if f_n <= 0.0:
                self.forces[k], self._slip[k] = 0.0, 0.0
                continue
            slip_rate = rates[3 * j + 1: 3 * j + 3]
            if sliding[j] and dt > 0.0:
                self._slip[k] = -(f_t + PAD_DAMPING * slip_rate) / PAD_STIFFNESS
            elif dt > 0.0:
                self._slip[k] += slip_rate * dt
                holding.append(k)
            self.contact[k] = True
            self.forces[k] = frame.T @ forces[3 * j: 3 * j + 3]
            carried.append((k, points[j]))
        for group in range(len(self._slip_integral) if dt > 0.0 else 0):
            held = [k for k in holding if self._group[k] == group]
            if held:
                self._slip_integral[group] += self._slip[held].mean(axis=0) * dt
            else:
                self._slip_integral[group] = 0.0
        return carried

    def _bias(self, position, orientation, q, nu) -> np.ndarray:
        """PyBullet's bias forces in nu's order (the free-base conventions of bipeds.urdf.dynamics)."""
        x, y, z, w = orientation
        roll, pitch, yaw = self._pb["getEulerFromQuaternion"]((-x, -y, -z, w))
        turned = list(self._pb["getQuaternionFromEuler"]((-roll, -pitch, -yaw)))
        h = np.array(self._pb["calculateInverseDynamics"](self.body.id, [*position, *turned, *q], nu.tolist(),
                                                          [0.0] * len(nu)))
        return h[BIAS_ORDER + list(range(FREE_BASE_VELOCITIES, len(h)))]

    def _solve(self, system: np.ndarray, target: np.ndarray, rates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Solve ``system f = target`` for (normal, along, across) pad forces with no pad pulling and none
        outside its friction cone: a pad that would leave the cone slides, its tangential rows replaced by
        ``f_t = mu f_n s`` along the direction ``s`` opposing its slip (at rest, its demand); a pad that would
        pull carries nothing; one taken off that the others would press down is put back frictionless."""
        n = len(target) // 3
        on, sliding, direction = np.ones(n, dtype=bool), np.zeros(n, dtype=bool), np.zeros((n, 2))
        mu = self.terrain.mu
        for _ in range(4 * n + 1):
            matrix, rhs = system.copy(), target.copy()
            for j in range(n):
                rows = slice(3 * j, 3 * j + 3)
                if not on[j]:
                    matrix[rows] = 0.0
                    matrix[rows, rows] = np.eye(3)
                    rhs[rows] = 0.0
                elif sliding[j]:
                    for axis in (1, 2):
                        matrix[3 * j + axis] = 0.0
                        matrix[3 * j + axis, 3 * j + axis] = 1.0
                        matrix[3 * j + axis, 3 * j] = -mu * direction[j, axis - 1]
                        rhs[3 * j + axis] = 0.0
            forces = np.linalg.solve(matrix, rhs)
            normal, tangential = forces[0::3], np.column_stack([forces[1::3], forces[2::3]])
            magnitude = np.linalg.norm(tangential, axis=1)
            slipping = on & ~sliding & (magnitude > mu * np.maximum(normal, 0.0))
            if slipping.any():
                sliding |= slipping
                slip = np.column_stack([rates[1::3], rates[2::3]])
                speed = np.linalg.norm(slip, axis=1)
                for j in np.flatnonzero(slipping):
                    direction[j] = (-slip[j] / speed[j] if speed[j] > 1e-3
                                    else tangential[j] / max(magnitude[j], 1e-12))
                continue
            pulling = on & (normal <= 0.0)
            if pulling.any():
                on &= ~pulling
                continue
            pressed = [j for j in np.flatnonzero(~on) if target[3 * j] - system[3 * j] @ forces > 0.0]
            if not pressed:
                break
            on[pressed], sliding[pressed] = True, True
            direction[pressed] = 0.0
        return forces, sliding
