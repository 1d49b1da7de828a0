"""The one body description of the suite: a tree of links joined by joints of any axis.

Every body, planar or spatial, is a :class:`BodyModel`: links with their
inertia, drawing and collision shapes, each hung from its parent by a
:class:`Joint` (revolute about any axis, prismatic, fixed), with a ``role``
(``body``, ``thigh``, ``shank``, ``foot``, ``extension``, ``pad``, ...) and a
``side`` as fields, and a ``mount``:

* ``"floating"``: the root link is PyBullet's free base (six DOF);
* ``"sagittal"``: the root hangs from a fixed ``world`` link through
  prismatic x, prismatic z and a pitch joint (``root_x``, ``root_z``,
  ``root_pitch``), so the body moves in the world's x-z plane;
* ``"frontal"``: the same chain turned a quarter about z, so it moves in the
  world's y-z plane (x of the model is the world's y).

The planar bodies are written as such a tree by :mod:`bipeds.urdf.parameters`
(the thesis' absolute-angle tables, 4.2.1-4.2.2) and the spatial ones by
:mod:`bipeds.urdf.dh` (the D-H tables 4.2-4.10); :func:`urdf_text` writes the
URDF of either.
"""

from __future__ import annotations

from dataclasses import dataclass

Vec3 = tuple[float, float, float]
MOUNTS = ("floating", "sagittal", "frontal")
PLANAR_ROOT_JOINTS = ("root_x", "root_z", "root_pitch")
QUARTER_TURN = 1.5707963267948966  # rad, the frontal mount's turn about z
FREE_BASE_POSITIONS, FREE_BASE_VELOCITIES = 7, 6  # a free base's position + quaternion (x, y, z, w); its 6 rates
PITCH_AXIS: Vec3 = (0.0, -1.0, 0.0)  # a positive angle is counter-clockwise seen with +x right, +z up (3.1)


@dataclass(frozen=True)
class Inertial:
    """Mass (kg), centre of mass in the link frame (m) and inertia tensor about it
    (kg m^2: ixx, ixy, ixz, iyy, iyz, izz)."""

    mass: float
    com: Vec3
    tensor: tuple[float, float, float, float, float, float]


@dataclass(frozen=True)
class Shape:
    """A drawing or collision primitive in the link frame: a ``cylinder`` (radius, length,
    along its own z) or a ``sphere`` (radius)."""

    kind: str
    size: tuple[float, ...]
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 | None = None
    rgba: str | None = None  # visual shapes only
    material: str | None = None


@dataclass(frozen=True)
class Joint:
    """The joint that hangs a link from its ``parent``: its frame at ``xyz`` / ``rpy`` in the
    parent's frame, moving about (revolute) or along (prismatic) ``axis`` in its own frame.

    ``kind``: ``"revolute"``, ``"prismatic"``, ``"fixed"``; ``limits`` (lower, upper) in rad or m
    from the joint's zero (a URDF ``revolute`` joint), ``None`` unlimited (``continuous``, or a
    prismatic joint's ``PRISMATIC_LIMIT``).  ``role`` names what it is in the thesis
    (``sagittal_hip``, ``frontal_hip``, ``knee``, ``ankle``, ``frontal_ankle``, ``waist``,
    ``extension``, ...); ``stiffness`` and ``damping`` make it a passive spring-damper (4.2.4's
    frontal ankles) where ``passive``.
    """

    name: str
    kind: str
    parent: str
    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy: Vec3 | None = None
    axis: Vec3 = (1.0, 0.0, 0.0)
    damping: float = 0.0
    role: str = ""
    torque_driven: bool = False  # by the action's torques (not an extension's servo, not a passive spring)
    torque_limit: float = 0.0  # N m, derived by bipeds.urdf.actuators where torque_driven
    passive: bool = False
    stiffness: float = 0.0
    limits: tuple[float, float] | None = None

    @property
    def movable(self) -> bool:
        return self.kind != "fixed"


@dataclass(frozen=True)
class Link:
    """One rigid link: ``inertial`` (``None``: massless), shapes, the joint to its parent
    (``None`` for the root), its ``role`` and ``side`` (``"left"``, ``"right"`` or ``""``)."""

    name: str
    inertial: Inertial | None = None
    visuals: tuple[Shape, ...] = ()
    collisions: tuple[Shape, ...] = ()
    joint: Joint | None = None
    role: str = ""
    side: str = ""

    @property
    def parent(self) -> str | None:
        return None if self.joint is None else self.joint.parent


@dataclass(frozen=True)
class BodyModel:
    """A body's link tree (root first, every parent before its children) and its mount."""

    name: str
    mount: str
    links: tuple[Link, ...]
    source: str = ""  # where the numbers come from, written into the URDF's header

    def __post_init__(self):
        if self.mount not in MOUNTS:
            raise ValueError(f"mount must be one of {MOUNTS}, got {self.mount!r}")
        seen = set()
        for link in self.links:
            if link.parent is not None and link.parent not in seen:
                raise ValueError(f"{self.name}: link {link.name!r} comes before its parent {link.parent!r}")
            seen.add(link.name)

    def link(self, name: str) -> Link:
        for link in self.links:
            if link.name == name:
                return link
        raise KeyError(f"{self.name} has no link {name!r}")

    def distal(self, name: str) -> tuple[Link, ...]:
        """Link ``name`` and every link below it, in the model's order (parents come first)."""
        below = {name}
        for link in self.links:
            if link.parent in below:
                below.add(link.name)
        return tuple(link for link in self.links if link.name in below)

    @property
    def joints(self) -> tuple[Joint, ...]:
        return tuple(link.joint for link in self.links if link.joint is not None)

    @property
    def movable_joints(self) -> tuple[Joint, ...]:
        """Joints that move, in URDF order (the planar mount's root chain first)."""
        return tuple(j for j in self.joints if j.movable)

    @property
    def body_joints(self) -> tuple[Joint, ...]:
        """Movable joints of the body itself: the mount's root chain left out."""
        return tuple(j for j in self.movable_joints if j.name not in PLANAR_ROOT_JOINTS)

    @property
    def dof(self) -> int:
        """Degrees of freedom as the thesis counts them (Table 4.1): six for the floating body
        (three for a planar mount), plus every joint but the kinematic leg extensions."""
        base = 6 if self.mount == "floating" else 3
        return base + sum(1 for j in self.body_joints if j.role != "extension")

    @property
    def total_mass(self) -> float:
        return sum(link.inertial.mass for link in self.links if link.inertial is not None)

    @property
    def pads(self) -> tuple[Link, ...]:
        return tuple(link for link in self.links if link.role == "pad")


def mount_links(mount: str, root: str) -> tuple[Link, ...]:
    """The massless links and joints a planar ``mount`` hangs ``root`` from (none for a floating one)."""
    if mount == "floating":
        return ()
    turn = (0.0, 0.0, QUARTER_TURN) if mount == "frontal" else None
    return (Link("world", role="mount"),
            Link("slider_x", joint=Joint("root_x", "prismatic", "world", rpy=turn, axis=(1.0, 0.0, 0.0)),
                 role="mount"),
            Link("slider_z", joint=Joint("root_z", "prismatic", "slider_x", axis=(0.0, 0.0, 1.0)), role="mount"))


def root_joint(mount: str) -> Joint | None:
    """The joint a planar mount turns its root link by (``root_pitch``); none when floating."""
    return None if mount == "floating" else Joint("root_pitch", "revolute", "slider_z", axis=PITCH_AXIS)


# -- URDF text ------------------------------------------------------------------

PRISMATIC_LIMIT = '\n    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>'
MASSLESS = ('    <inertial>\n      <mass value="0"/>\n'
            '      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>\n    </inertial>\n')


def fmt(*values: float) -> str:
    """Numbers as the URDF writes them: 9 significant digits, exact zeros."""
    return " ".join(f"{0.0 if abs(v) < 1e-12 else v:.9g}" for v in values)


def fmt_angle(*values: float) -> str:
    """Joint-frame angles at full double precision (a quarter turn must be exact)."""
    return " ".join(f"{0.0 if abs(v) < 1e-15 else v:.17g}" for v in values)


def _origin(xyz: Vec3, rpy: Vec3 | None, angle=fmt) -> str:
    turn = f' rpy="{angle(*rpy)}"' if rpy is not None else ""
    return f'<origin xyz="{fmt(*xyz)}"{turn}/>'


def _inertial(inertial: Inertial | None) -> str:
    if inertial is None:
        return MASSLESS
    ixx, ixy, ixz, iyy, iyz, izz = inertial.tensor
    return (f'    <inertial>\n      <origin xyz="{fmt(*inertial.com)}"/>\n'
            f'      <mass value="{inertial.mass:.9g}"/>\n'
            f'      <inertia ixx="{fmt(ixx)}" ixy="{fmt(ixy)}" ixz="{fmt(ixz)}" iyy="{fmt(iyy)}" '
            f'iyz="{fmt(iyz)}" izz="{fmt(izz)}"/>\n    </inertial>\n')


def _geometry(shape: Shape) -> str:
    if shape.kind == "sphere":
        return f'<geometry><sphere radius="{shape.size[0]:.9g}"/></geometry>'
    radius, length = shape.size
    return f'<geometry><cylinder radius="{radius:.9g}" length="{length:.9g}"/></geometry>'


def _shape(tag: str, shape: Shape) -> str:
    origin = "" if shape.xyz == (0.0, 0.0, 0.0) and shape.rpy is None else f"\n      {_origin(shape.xyz, shape.rpy)}"
    material = (f'\n      <material name="{shape.material}"><color rgba="{shape.rgba}"/></material>'
                if tag == "visual" and shape.rgba else "")
    return f"    <{tag}>{origin}\n      {_geometry(shape)}{material}\n    </{tag}>\n"


def _link(link: Link) -> str:
    shapes = "".join(_shape("visual", s) for s in link.visuals) + "".join(_shape("collision", s) for s in link.collisions)
    return f'  <link name="{link.name}">\n{_inertial(link.inertial)}{shapes}  </link>\n'


def _joint(joint: Joint, child: str) -> str:
    kind = "continuous" if joint.kind == "revolute" and joint.limits is None else joint.kind
    axis = "" if joint.kind == "fixed" else f'\n    <axis xyz="{fmt(*joint.axis)}"/>'
    if joint.limits is not None:
        limit = (f'\n    <limit lower="{fmt(joint.limits[0])}" upper="{fmt(joint.limits[1])}" '
                 f'effort="{fmt(joint.torque_limit)}" velocity="1000"/>')
    else:
        limit = PRISMATIC_LIMIT if joint.kind == "prismatic" else ""
    dynamics = f'\n    <dynamics damping="{joint.damping:.9g}" friction="0"/>' if joint.damping else ""
    return (f'  <joint name="{joint.name}" type="{kind}">\n    <parent link="{joint.parent}"/>\n'
            f'    <child link="{child}"/>\n    {_origin(joint.xyz, joint.rpy, fmt_angle)}{axis}{limit}{dynamics}\n'
            f"  </joint>\n")


def urdf_text(model: BodyModel) -> str:
    """The URDF of ``model``: each link, then the joint that hangs it from its parent."""
    out = [f'<?xml version="1.0"?>\n<!-- generated by `python -m bipeds.urdf.generate` from {model.source}; '
           f'do not edit -->\n<robot name="{model.name}">\n']
    for link in model.links:
        out.append(_link(link))
        if link.joint is not None:
            out.append(_joint(link.joint, link.name))
    out.append("</robot>\n")
    return "".join(out)
