"""The planar bodies' link tables in the thesis' terms, and the choices every body shares.

A planar body (4.2.1-4.2.2) is a :class:`BodyParameters`: its :class:`Segment`
rods with their masses, lengths and absolute angles at zero joint angles, and
its pads; each body's own table sits in its record (:mod:`bipeds.urdf.bodies`),
built from the parts below, and :mod:`bipeds.urdf.planar` turns it into the
suite's one body description.  Everything the thesis does not give is chosen
here, stated once and used by every body, planar and spatial (URDF, linearised
models, controllers):

* links are uniform rods: centre of mass at mid-length, inertia m l^2 / 12 about
  the pitch axis (this is what reproduces the printed LQR gains of 6.1.1/6.1.2);
* viscous joint damping ``damping`` [N m s/rad] at every actuated revolute joint
  (eq 4.31's rho); 0.1 at the hip and knee of the 3- and 4-link monopeds is the
  value with which the printed gains of 6.1.2 are reproduced, the 2-link gains
  of 6.1.1 are reproduced with none;
* ``torque_driven`` joints; their torque limits are derived from the body (the thesis applied none:
  bipeds.urdf.actuators);
* no joint limits (6.1.2: "the knee joint is allowed to bend backwards");
* spherical foot pads of radius ``PAD_RADIUS`` whose lowest point lies at the
  distal end of the link, so the hip-to-ground distance equals the thesis leg
  length;
* the pads are compliant, as the thesis' spring-damper pads are (4.3):
  PyBullet's contact with stiffness ``PAD_STIFFNESS`` and damping
  ``PAD_DAMPING`` (rigid contact turns a landing into an instantaneous impulse
  that jack-knifes the body before any controller can act); the thesis' own
  anchored pads (``contact_model="thesis"``, :mod:`bipeds.envs.contact`) use
  the same stiffness and damping normal to the ground and along it, and
  ``PAD_INTEGRAL_GAIN`` on the slip since touchdown;
* the 2-link leg extension (4.2.2's kinematic extension) is a prismatic joint
  of travel ``EXTENSION_RANGE`` carrying a 50 g foot (the thesis' is massless;
  a lighter one makes the PyBullet position servo too soft to carry the body),
  servoed in position.

Angles follow the thesis (3.1): absolute link angles counter-clockwise from +x
in the sagittal plane, so an upright body is pi/2 and a hanging leg -pi/2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

from bipeds.checks import checked_mapping

GRAVITY = 9.81  # m/s^2; with uniform rods this reproduces the gains of 6.1.1
PAD_RADIUS = 0.02  # m
EXTENSION_RANGE = (-0.2, 0.2)  # m, 2-link leg extension travel (action 0 = none)
EXTENSION_FORCE = 2000.0  # N, force limit of the extension servo
EXTENSION_MASS = 0.05  # kg, the extension's foot: sits at the pinned point, so it leaves the balance model unchanged
PAD_STIFFNESS = 5000.0  # N/m, pad contact stiffness (6 mm static deflection for 3 kg)
PAD_DAMPING = 300.0  # N s/m, pad contact damping
PAD_INTEGRAL_GAIN = 25000.0  # N/(m s), the thesis pad's integral on its slip (4.3): k / k_i = 0.2 s
ROD_RADIUS = 0.03  # m, radius used for the axial inertia and the drawing
DRAW_RADIUS = 0.1  # m, radius of the drawn rods (drawing only: wide enough to see in a 320 x 240 frame)
COLLISION_MARGIN = 0.12  # m kept free at a leg's distal end: a compliant pad sinks this deep on a hard landing
ANKLE_MARGIN = 0.08  # m of a shank above its ankle without collision geometry
SIDE_COLOURS = {"left": "0.35 0.45 0.75 1", "right": "0.8 0.55 0.25 1", "": "0.35 0.45 0.75 1"}  # legs told apart
BODY_COLOUR = "0.55 0.55 0.6 1"  # the torso and pelvis, apart from the legs
PAD_COLOUR = "0.85 0.3 0.2 1"
# link_masses / link_lengths a user may set: a rod's inertia tensor is physical (PyBullet zeroes it otherwise) while
# twice its m l^2 / 12 across exceeds its axial m r^2 / 2, i.e. l >= sqrt(3) ROD_RADIUS = 0.052 m
LINK_MASS_RANGE = (0.01, 100.0)  # kg
LINK_LENGTH_RANGE = (0.06, 100.0)  # m

UP = math.pi / 2
DOWN = -math.pi / 2
SIDES = ("left", "right")  # the thesis' leg 1 and leg 2
LEG_ROLES = ("leg", "thigh", "shank")  # the rigid links of a leg that hang from the hip


@dataclass(frozen=True)
class Segment:
    """One rigid link of a planar body.

    ``angle`` is the link's absolute angle (thesis convention) when every joint
    is at zero; the link extends ``length`` from its joint along that angle.
    The link spans ``[start, start + length]`` along that axis (a foot starts
    behind its ankle).  ``attach`` is where its joint sits on the parent, as a
    distance along the parent's axis; ``None`` means the parent's distal end;
    ``lateral`` moves the joint off that axis, to its right (a frontal body's
    hips, either side of the pelvis).
    """

    name: str
    mass: float
    length: float
    angle: float
    parent: str | None = None
    joint: str | None = None
    attach: float | None = 0.0
    start: float = 0.0
    torque_driven: bool = False
    damping: float = 0.0
    kind: str = "revolute"  # or "prismatic" (kinematic leg extension)
    lateral: float = 0.0
    role: str = ""  # body, leg, thigh, shank, foot, extension
    side: str = ""  # left, right, or "" (a monoped's leg, the body)

    @property
    def inertia(self) -> float:
        """Uniform-rod moment of inertia about the centre of mass, kg m^2."""
        return self.mass * self.length**2 / 12.0

    @property
    def com(self) -> float:
        """Distance of the centre of mass from the joint along the axis, m."""
        return self.start + self.length / 2.0

    @property
    def end(self) -> float:
        """Distance of the distal end from the joint along the axis, m."""
        return self.start + self.length

    @property
    def axis(self) -> tuple[float, float]:
        """Unit direction (x, z) of the link at zero joint angles."""
        return math.cos(self.angle), math.sin(self.angle)


@dataclass(frozen=True)
class Pad:
    """A spherical ground-contact pad fixed to ``parent``.

    Its centre lies ``along`` the parent's axis (``None``: one radius short of
    the parent's distal end, so the pad's surface ends where the link does) and
    ``below`` it, on the side that faces the ground at zero joint angles.
    """

    name: str
    parent: str
    along: float | None = None
    below: float = 0.0
    radius: float = PAD_RADIUS


@dataclass(frozen=True)
class BodyParameters:
    """A body: its segments (root first), pads and what the thesis calls it."""

    key: str
    thesis: str
    segments: tuple[Segment, ...]
    pads: tuple[Pad, ...]
    pinned_at: str  # where the linearised balance model is pinned (5.8)
    description: str = ""
    variant: str = ""  # which documented parameter set of the body this is ("" = its only one)
    plane: str = "sagittal"  # or "frontal": the model's x axis is then the world's y (lateral)
    # single support (``balance(support="single")``): absolute angles of the links it sets
    # (default: the right leg lifted, see envs.tasks.free_leg_pose)
    single_support_pose: tuple = ()

    @property
    def name(self) -> str:
        """The key, with the variant when the body has several (``b2d-3link-walk``)."""
        return f"{self.key}-{self.variant}" if self.variant else self.key

    @property
    def legs(self) -> tuple[str, ...]:
        """Leg prefixes of a biped (``("left", "right")``); empty for a monoped."""
        return tuple(side for side in SIDES if any(s.side == side for s in self.segments))

    @cached_property
    def _segments_by_name(self) -> dict[str, Segment]:
        return {s.name: s for s in self.segments}

    def segment(self, name: str) -> Segment:
        try:
            return self._segments_by_name[name]
        except KeyError:
            raise KeyError(f"{self.key} has no segment {name!r}") from None

    @property
    def total_mass(self) -> float:
        return sum(s.mass for s in self.segments)

    @property
    def leg_length(self) -> float:
        """Hip to ankle (or foot) of the leg, a biped's first: its rigid links that hang down (extensions at
        zero stroke, feet lying along the ground, left out)."""
        first = self.legs[0] if self.legs else ""
        return sum(s.length for s in self.segments if s.role in LEG_ROLES and s.side == first)

    @property
    def actuated(self) -> tuple[Segment, ...]:
        """Segments whose joint is driven by the action, in action order."""
        return tuple(s for s in self.segments if s.joint is not None)

    def attach_point(self, segment: Segment) -> float:
        """Distance along the parent's axis at which ``segment``'s joint sits."""
        if segment.attach is not None:
            return segment.attach
        return self.segment(segment.parent).end

    def pad_center(self, pad: Pad) -> tuple[float, float]:
        """(along, below) of the pad centre in its parent's axis frame."""
        along = self.segment(pad.parent).end - pad.radius if pad.along is None else pad.along
        return along, pad.below

    def pin_point(self) -> tuple[str, float]:
        """(link, distance along its axis) of the point ``pinned_at`` names: a pad's tip or a joint (5.8)."""
        for pad in self.pads:
            if pad.name == self.pinned_at:
                return pad.parent, self.pad_center(pad)[0] + pad.radius
        seg = next(s for s in self.segments if s.joint == self.pinned_at)
        return seg.name, 0.0

    @property
    def changeable(self) -> tuple[str, ...]:
        """The links whose mass and length a user may change: the thesis' rods (not the extensions' feet)."""
        return tuple(s.name for s in self.segments if s.role != "extension")

    def with_changes(self, masses=None, lengths=None) -> "BodyParameters":
        """A copy with some link masses / lengths (mappings of link names to kg / m) replaced, each checked
        against ``LINK_MASS_RANGE`` / ``LINK_LENGTH_RANGE``."""
        new = {s.name: s for s in self.segments}
        for label, table, attribute, bounds in (("link_masses", masses, "mass", LINK_MASS_RANGE),
                                                 ("link_lengths", lengths, "length", LINK_LENGTH_RANGE)):
            for name, value in checked_mapping(label, table, self.changeable, *bounds, what="link").items():
                new[name] = replace(new[name], **{attribute: value})
        return replace(self, segments=tuple(new[s.name] for s in self.segments))


def torso(mass: float, length: float) -> Segment:
    """The body link, upright (thesis link 1)."""
    return Segment("torso", mass, length, UP, role="body")


def extension_leg(side: str, mass: float, length: float) -> tuple[Segment, ...]:
    """A rigid leg with a kinematic extension at its end (4.2.1-4.2.2's 2- and 3-link bodies)."""
    name = f"{side}_" if side else ""
    return (
        Segment(f"{name}leg", mass, length, DOWN, "torso", f"{name}hip", 0.0, torque_driven=True, role="leg",
                side=side),
        Segment(f"{name}extension", EXTENSION_MASS, 0.0, DOWN, f"{name}leg", f"{name}leg_extension", None,
                kind="prismatic", role="extension", side=side),
    )


def knee_leg(side: str, thigh: tuple[float, float], shank: tuple[float, float],
             foot: tuple[float, float] | None = None) -> tuple[Segment, ...]:
    """Thigh and shank ((mass, length) each), and a foot lying forward of its ankle where given."""
    name = f"{side}_" if side else ""
    leg = (
        Segment(f"{name}thigh", *thigh, DOWN, "torso", f"{name}hip", 0.0, torque_driven=True, damping=0.1,
                role="thigh", side=side),
        Segment(f"{name}shank", *shank, DOWN, f"{name}thigh", f"{name}knee", None, torque_driven=True, damping=0.1,
                role="shank", side=side),
    )
    if foot:
        leg += (Segment(f"{name}foot", *foot, 0.0, f"{name}shank", f"{name}ankle", None, start=-FOOT_HEEL,
                        torque_driven=True, damping=0.1, role="foot", side=side),)
    return leg


def foot_pads(side: str, foot_length: float) -> tuple[Pad, ...]:
    """Heel and toe pads under a foot, the sole ``FOOT_DROP`` below the ankle."""
    name = f"{side}_" if side else ""
    return (Pad(f"{name}heel_pad", f"{name}foot", -FOOT_HEEL, FOOT_DROP - PAD_RADIUS),
            Pad(f"{name}toe_pad", f"{name}foot", foot_length - FOOT_HEEL, FOOT_DROP - PAD_RADIUS))


FOOT_HEEL = 0.1  # m, ankle-to-heel distance along the foot (chosen)
FOOT_DROP = 0.04  # m, how far the sole lies below the ankle (chosen)
HIP_HALF_WIDTH = 0.1  # m, each hip from the pelvis centre (Fig 4.16's hip spacing is not tabled)


def pad_torsion_lever(load: float) -> float:
    """The lever (m) of a pad's torsional friction about the ground normal under ``load`` N: the pad
    sinks ``load / PAD_STIFFNESS`` and touches on a Hertz patch of radius ``a = sqrt(PAD_RADIUS x
    sink)``, whose friction holds at most ``(3 pi / 16) a`` times the tangential friction force."""
    return 3.0 * math.pi / 16.0 * math.sqrt(PAD_RADIUS * max(load, 0.0) / PAD_STIFFNESS)
