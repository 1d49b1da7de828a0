"""Spatial bodies from their D-H tables (thesis 4.1, eq 4.4; Tables 4.2-4.10).

A row ``i`` of a table gives ``alpha_{i-1}``, ``a_{i-1}``, ``d_i`` and ``theta_i`` in the
modified (Craig) convention of eq 4.4::

    T_{i-1,i} = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)

with the joint variable in ``theta_i`` (revolute) or ``d_i`` (prismatic) on top of the
row's constant offset.  Every table opens with the floating base: three translations,
then three rotations (rows 1-6); frame 6 is the base link's frame, which PyBullet's free
base carries.  A row whose parent is not the row above it (a table's footnote, "for i = 9,
i-1 = 6") starts a branch; a row with a constant theta is a fixed frame (a link's end,
where its foot, extension or pad sits).

:class:`SpatialBody` holds a table with the links it describes (masses and lengths by
name) and writes them into the suite's one body description
(:class:`~bipeds.urdf.model.BodyModel`) with a ``floating`` mount.  URDF joint ``k`` is D-H
frame ``k``: its origin is the row's constant part ``RotX(alpha) TransX(a) RotZ(theta_0)
TransZ(d_0)`` and it turns (or slides) about its own z, so PyBullet's link frames are the
products of the table's transforms.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from bipeds.checks import checked_mapping
from bipeds.urdf.actuators import with_torque_limits
from bipeds.urdf.joint_ranges import EXTENSION_LIMIT, joint_range
from bipeds.urdf.model import BodyModel, Inertial, Joint, Link, Shape
from bipeds.urdf.parameters import (ANKLE_MARGIN, BODY_COLOUR, COLLISION_MARGIN, DRAW_RADIUS, EXTENSION_MASS, EXTENSION_RANGE,
                                     FOOT_DROP, FOOT_HEEL, HIP_HALF_WIDTH, LINK_LENGTH_RANGE, LINK_MASS_RANGE, PAD_COLOUR, PAD_RADIUS,
                                     ROD_RADIUS, SIDE_COLOURS)

BASE_ROWS = 6  # rows 1-3 translate the base, rows 4-6 turn it
FOOT_WIDTH = 0.1  # m, a spatial foot's width (the four-pad feet's pads lie at its edges)
PELVIS_DEPTH = 0.2  # m, the pelvis' depth and height across the hip line
BODY_SECTION = 2 * HIP_HALF_WIDTH  # m, the torso's width and depth: as wide as the hips
# (width, depth) across the links that are blocks, not thin rods, for their inertia about their length: a rod's
# axial inertia turned by a damped joint (the passive frontal ankles, a pelvis pitching on its hips and waist)
# is unstable at 1/240 s, and a rod torso on a point foot spins about its length under the hips' reactions
SECTIONS = {"foot": (FOOT_WIDTH, FOOT_DROP), "pelvis": (PELVIS_DEPTH, PELVIS_DEPTH),
            "body": (BODY_SECTION, BODY_SECTION)}
UP, FORWARD = (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)


def dh_transform(alpha: float, a: float, d: float, theta: float) -> np.ndarray:
    """``T_{i-1,i}`` of eq 4.4 (angles in rad)."""
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0.0, a],
                     [st * ca, ct * ca, -sa, -sa * d],
                     [st * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class DHRow:
    """One row of a D-H table: ``alpha`` and ``theta`` in degrees (their constant parts), ``a`` and
    ``d`` in m; ``variable`` is ``"theta"`` (revolute), ``"d"`` (prismatic) or ``None`` (fixed);
    ``frame`` names the link whose frame the row defines; ``parent`` is the table row it hangs
    from where a footnote says so (1-based; ``None``: the row above)."""

    alpha: float
    a: float
    d: float
    theta: float
    variable: str | None
    frame: str
    joint: str = ""
    role: str = ""
    parent: int | None = None


def floating_base(base: str, order: str = "zyx", offsets: tuple = (0.0, -90.0, 0.0, 0.0, 90.0, 0.0),
                  alphas: tuple = (0.0, -90.0, -90.0, 0.0, 90.0, 90.0)) -> tuple[DHRow, ...]:
    """Rows 1-6: the base's three translations (in ``order``) and its three rotations
    theta_1-theta_3 with the table's constant offsets; frame 6 is ``base``'s."""
    names = [f"base_{axis}" for axis in order] + ["base_theta_1", "base_theta_2", "base_theta_3"]
    rows = []
    for k, (name, alpha, offset) in enumerate(zip(names, alphas, offsets)):
        prismatic = k < 3
        rows.append(DHRow(alpha, 0.0, 0.0, offset, "d" if prismatic else "theta", base if k == 5 else name, name))
    return tuple(rows)


@dataclass(frozen=True)
class SpatialLink:
    """What the table's frames do not say about a link: its mass and length (Table 6.21, or chosen
    by analogy), its role and side, and, where its rod does not run to its child frame, the world
    direction it runs in at zero joint angles (``UP`` for a torso, ``FORWARD`` for a foot) from
    ``start`` along it (a foot starts behind its ankle, a pelvis at its right hip)."""

    mass: float
    length: float
    role: str
    side: str = ""
    direction: tuple[float, float, float] | None = None
    start: float = 0.0


@dataclass(frozen=True)
class SpatialBody:
    """A spatial body: its D-H ``rows`` (Tables 4.2-4.10) and ``links`` by frame name; the leg-end
    frames that carry a kinematic extension; ``pads`` as (name, link, offset from the link's origin
    in world axes at zero joint angles: x forward, y left, z up)."""

    key: str
    thesis: str
    description: str
    rows: tuple[DHRow, ...]
    links: dict
    pads: tuple = ()
    extensions: tuple[str, ...] = ()
    passive: dict = field(default_factory=dict)  # joint -> (stiffness N m/rad, damping N m s/rad)
    damping: float = 0.0  # N m s/rad at every actuated joint (the planar bodies': 0.1 with knees, 0 without)

    @property
    def name(self) -> str:
        return self.key

    def parent_row(self, i: int) -> int:
        """The 1-based row that row ``i`` hangs from."""
        parent = self.rows[i - 1].parent
        return i - 1 if parent is None else parent

    def frames(self, variables: dict | None = None) -> dict[str, np.ndarray]:
        """World transform of every frame (by ``frame`` name) for joint ``variables`` (by joint name,
        rad or m; zero when left out): the products of eq 4.4 along each branch."""
        variables = variables or {}
        world = {0: np.eye(4)}
        out = {}
        for i, row in enumerate(self.rows, start=1):
            q = variables.get(row.joint, 0.0) if row.variable else 0.0
            theta = math.radians(row.theta) + (q if row.variable == "theta" else 0.0)
            d = row.d + (q if row.variable == "d" else 0.0)
            world[i] = world[self.parent_row(i)] @ dh_transform(math.radians(row.alpha), row.a, d, theta)
            out[row.frame] = world[i]
        return out

    @property
    def changeable(self) -> tuple[str, ...]:
        """The links whose mass a user may change: every rod of the table."""
        return tuple(self.links)

    @property
    def changeable_lengths(self) -> tuple[str, ...]:
        """The links whose length a user may change: the rods between D-H frames and the torso; a foot's
        length is where its pads sit, so it keeps its table's."""
        return tuple(name for name, spec in self.links.items() if spec.role != "foot")

    def with_changes(self, masses=None, lengths=None) -> "SpatialBody":
        """A copy with some link masses / lengths (mappings of link names to kg / m) replaced, each checked
        against ``LINK_MASS_RANGE`` / ``LINK_LENGTH_RANGE``: a rod between two frames is lengthened by
        scaling the ``a`` and ``d`` of the row that spans it."""
        links, rows = dict(self.links), list(self.rows)
        for name, value in checked_mapping("link_masses", masses, self.changeable, *LINK_MASS_RANGE, what="link").items():
            links[name] = replace(links[name], mass=value)
        for name, value in checked_mapping("link_lengths", lengths, self.changeable_lengths, *LINK_LENGTH_RANGE,
                                           what="link").items():
            if links[name].direction is None:
                k = self._spanning_row(name)
                scale = value / links[name].length
                rows[k] = replace(rows[k], a=rows[k].a * scale, d=rows[k].d * scale)
            links[name] = replace(links[name], length=value)
        return replace(self, rows=tuple(rows), links=links)

    def _spanning_row(self, name: str) -> int:
        """The 0-based row whose ``a`` / ``d`` carry link ``name`` from its frame to its distal one."""
        index = {row.frame: k for k, row in enumerate(self.rows)}
        children: dict[str, list[str]] = {}
        for i in range(BASE_ROWS + 1, len(self.rows) + 1):
            children.setdefault(self.rows[self.parent_row(i) - 1].frame, []).append(self.rows[i - 1].frame)
        return next(index[child] for child in self._distal(name, children)
                    if abs(self.rows[index[child]].a) + abs(self.rows[index[child]].d) > 1e-12)

    @functools.cached_property
    def rest_rotation(self) -> np.ndarray:
        """World rotation of the base frame (frame 6) when the base's rotations theta_1-theta_3 are zero:
        the identity for Tables 4.2-4.8, a turn for Tables 4.9-4.10 (their frame 6 has x up); a body
        stands upright in PyBullet with its base turned by it (read-only: controllers read it every step)."""
        rotation = self.frames()[self.rows[BASE_ROWS - 1].frame][:3, :3].copy()
        rotation.setflags(write=False)
        return rotation

    def model(self) -> BodyModel:
        """The body description: frame 6 the floating base, each later row a joint."""
        zero = self.frames()
        base = self.rows[BASE_ROWS - 1].frame
        children: dict[str, list[str]] = {}
        parent_of: dict[str, str] = {}
        for i in range(BASE_ROWS + 1, len(self.rows) + 1):
            parent = self.rows[self.parent_row(i) - 1].frame
            parent_of[self.rows[i - 1].frame] = parent
            children.setdefault(parent, []).append(self.rows[i - 1].frame)
        links = [self._link(base, None, zero, children)]
        for i in range(BASE_ROWS + 1, len(self.rows) + 1):
            row = self.rows[i - 1]
            joint = self._joint(row, parent_of[row.frame])
            links.append(self._link(row.frame, joint, zero, children))
            if row.frame in self.extensions:
                links += self._extension(row.frame, zero)
        for end in self.extensions:  # an extension slides without turning: its frame is its end frame's
            zero[f"{_prefix(end)}extension"] = zero[end]
        links += [self._pad(name, link, offset, zero) for name, link, offset in self.pads]
        return with_torque_limits(BodyModel(
            self.key, "floating", tuple(links),
            f"bipeds/urdf/bodies/{self.key.replace('-', '_')}.py ({self.key}: thesis {self.thesis})"))

    # -- parts ------------------------------------------------------------------------
    def _joint(self, row: DHRow, parent: str) -> Joint:
        T = dh_transform(math.radians(row.alpha), row.a, row.d, math.radians(row.theta))
        xyz, rpy = tuple(T[:3, 3]), rpy_of(T[:3, :3])
        if row.variable is None:
            return Joint(f"{row.frame}_mount", "fixed", parent, xyz, rpy, role="frame")
        spring, limits = self.passive.get(row.joint), joint_range(row.role)
        if spring:
            return Joint(row.joint, "revolute", parent, xyz, rpy, axis=(0.0, 0.0, 1.0), damping=spring[1],
                         role=row.role, passive=True, stiffness=spring[0], limits=limits)
        return Joint(row.joint, "revolute", parent, xyz, rpy, axis=(0.0, 0.0, 1.0), damping=self.damping,
                     role=row.role, torque_driven=True, limits=limits)

    def _distal(self, name: str, children: dict) -> list[str]:
        """The frames hanging from ``name``, looking through frames between joints at one point."""
        out = []
        for child in children.get(name, ()):
            out.append(child)
            if child not in self.links:
                out += self._distal(child, children)
        return out

    def _rod(self, name: str, zero: dict, children: dict) -> tuple[np.ndarray, float, float]:
        """(unit direction in the link frame, start, length) of the link's rod: along its own world
        direction where it has one, else to the frame of its distal end."""
        spec = self.links[name]
        if spec.direction is not None:
            return zero[name][:3, :3].T @ np.array(spec.direction), spec.start, spec.length
        for child in self._distal(name, children):
            offset = (np.linalg.inv(zero[name]) @ zero[child][:, 3])[:3]
            length = float(np.linalg.norm(offset))
            if length > 1e-9:
                if abs(length - spec.length) > 1e-9:
                    raise ValueError(f"{self.key}: link {name!r} is {spec.length} m in its table, "
                                     f"{length:.6g} m between its D-H frames")
                return offset / length, 0.0, length
        raise ValueError(f"{self.key}: link {name!r} has no distal frame; give it a direction")

    def _link(self, name: str, joint: Joint | None, zero: dict, children: dict) -> Link:
        spec = self.links.get(name)
        if spec is None:  # a frame between two joints at one point, or a link's end
            return Link(name, None, joint=joint, role="frame", side=_side(name))
        u, start, length = self._rod(name, zero, children)
        section = SECTIONS.get(spec.role)
        axial = None if section is None else spec.mass * (section[0] ** 2 + section[1] ** 2) / 12.0
        inertial = rod_inertial(spec.mass, u, start, length, axial)
        colour = BODY_COLOUR if spec.role in ("body", "pelvis") else SIDE_COLOURS[spec.side]
        visuals = (rod_shape(u, start, start + length, DRAW_RADIUS, colour, f"{name}_colour"),)
        end = start + length - self._collision_margin(name, children)
        collisions = () if spec.role == "foot" or end - start <= 1e-9 else (
            rod_shape(u, start, end, ROD_RADIUS * 0.5),)
        return Link(name, inertial, visuals, collisions, joint, spec.role, spec.side)

    def _collision_margin(self, name: str, children: dict) -> float:
        """How far short of its distal end a link's collision rod stops: pads and a retracting
        extension meet the ground there, and at an ankle the foot's pads meet a tread's edge."""
        distal = self._distal(name, children)
        if any(end in self.extensions for end in distal):
            return COLLISION_MARGIN - EXTENSION_RANGE[0]  # the pad retracts into the leg
        if any(pad_link in (name, *distal) for _, pad_link, _ in self.pads):
            return COLLISION_MARGIN
        if any(child in self.links and self.links[child].role == "foot" for child in distal):
            return ANKLE_MARGIN
        return 0.0

    def _extension(self, end: str, zero: dict) -> list[Link]:
        """A kinematic leg extension at a leg's end frame: a prismatic joint along the leg, carrying
        a ``EXTENSION_MASS`` foot (as the planar bodies' extensions)."""
        side, prefix = _side(end), _prefix(end)
        leg_axis = (1.0, 0.0, 0.0)  # an end frame continues its leg's x (a constant-theta row)
        inertial = Inertial(EXTENSION_MASS, (0.0, 0.0, 0.0), (1e-8, 0.0, 0.0, 1e-8, 0.0, 1e-8))
        joint = Joint(f"{prefix}leg_extension", "prismatic", end, axis=leg_axis, role="extension",
                      limits=(-EXTENSION_LIMIT, EXTENSION_LIMIT))
        return [Link(f"{prefix}extension", inertial, joint=joint, role="extension", side=side)]

    def _pad(self, name: str, link: str, offset, zero: dict) -> Link:
        xyz = zero[link][:3, :3].T @ np.asarray(offset, float)
        sphere = (PAD_RADIUS,)
        return Link(name, None, (Shape("sphere", sphere, rgba=PAD_COLOUR, material="pad_colour"),),
                    (Shape("sphere", sphere),), Joint(f"{name}_mount", "fixed", link, tuple(xyz)), "pad", _side(link))


def _side(name: str) -> str:
    return next((side for side in ("left", "right") if name.startswith(side + "_")), "")


def _prefix(name: str) -> str:
    side = _side(name)
    return f"{side}_" if side else ""


def rpy_of(R: np.ndarray) -> tuple[float, float, float] | None:
    """URDF roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation; ``None`` for the identity."""
    if np.allclose(R, np.eye(3), atol=1e-15):
        return None
    if abs(R[2, 0]) < 1.0 - 1e-12:
        pitch = -math.asin(R[2, 0])
        roll = math.atan2(R[2, 1], R[2, 2])
        yaw = math.atan2(R[1, 0], R[0, 0])
    else:  # pitch at +-90 deg: only roll -/+ yaw is defined; take yaw = 0
        pitch = math.copysign(math.pi / 2, -R[2, 0])
        roll = math.atan2(-R[1, 2], R[1, 1])
        yaw = 0.0
    return tuple(0.0 if abs(v) < 1e-15 else v for v in (roll, pitch, yaw))


def rotation_of(rpy) -> np.ndarray:
    """The rotation matrix of URDF roll, pitch, yaw."""
    if rpy is None:
        return np.eye(3)
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def rod_inertial(mass: float, u: np.ndarray, start: float, length: float, axial: float | None = None) -> Inertial:
    """A uniform rod of ``length`` along unit ``u`` from ``start``: m l^2 / 12 across it, and along it
    ``axial`` (default: a ``ROD_RADIUS`` cylinder's)."""
    across = mass * length**2 / 12.0
    axial = 0.5 * mass * ROD_RADIUS**2 if axial is None else axial
    I = across * (np.eye(3) - np.outer(u, u)) + axial * np.outer(u, u)
    com = tuple((start + length / 2.0) * u)
    return Inertial(mass, com, (I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]))


def rod_shape(u: np.ndarray, start: float, end: float, radius: float, rgba: str | None = None,
              material: str | None = None) -> Shape:
    """A cylinder from ``start`` to ``end`` along unit ``u`` (a URDF cylinder lies along its z)."""
    z = np.asarray(u, float)
    x = np.cross((0.0, 1.0, 0.0) if abs(z[1]) < 0.9 else (1.0, 0.0, 0.0), z)
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    mid = (start + end) / 2.0
    return Shape("cylinder", (radius, end - start), tuple(mid * z), rpy_of(R) or (0.0, 0.0, 0.0), rgba, material)


def foot_pads(side: str, foot: str, length: float, corners: bool = False, half_width: float = FOOT_WIDTH / 2) -> tuple:
    """Heel and toe pads (``corners``: four, inner and outer edge) under ``foot``: the sole
    ``FOOT_DROP`` below the ankle, the heel ``FOOT_HEEL`` behind it (the planar feet's choices)."""
    prefix = f"{side}_" if side else ""
    down = -FOOT_DROP + PAD_RADIUS
    lateral = {"inner": -half_width, "outer": half_width} if corners else {"": 0.0}
    pads = []
    for end, along in (("heel", -FOOT_HEEL), ("toe", length - FOOT_HEEL)):
        for edge, across in lateral.items():
            outward = -across if side == "right" else across
            name = f"{prefix}{end}_{edge}_pad" if edge else f"{prefix}{end}_pad"
            pads.append((name, foot, (along, outward, down)))
    return tuple(pads)

