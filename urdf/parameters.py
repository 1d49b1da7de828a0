"""The one parameter table every body of the suite is generated from.

Thesis values (masses and lengths) come from Troy (1995): Table 6.1 (m2d-2link),
Table 6.3 (m2d-3link) and Table 6.5 (m2d-4link).  Everything the thesis does
not give is chosen here, stated once and used everywhere (URDF, linearised
models, controllers):

* links are uniform rods: centre of mass at mid-length, inertia m l^2 / 12 about
  the pitch axis (this is what reproduces the printed LQR gains of 6.1.1/6.1.2);
* viscous joint damping ``damping`` [N m s/rad] at every actuated revolute joint
  (eq 4.31's rho); 0.1 at the hip and knee of the 3- and 4-link monopeds is the
  value with which the printed gains of 6.1.2 are reproduced, the 2-link gains
  of 6.1.1 are reproduced with none;
* torque limits ``torque_limit`` [N m] (the thesis applied none);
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

GRAVITY = 9.81  # m/s^2; with uniform rods this reproduces the gains of 6.1.1
PAD_RADIUS = 0.02  # m
EXTENSION_RANGE = (-0.2, 0.2)  # m, 2-link leg extension travel (action 0 = none)
EXTENSION_FORCE = 2000.0  # N, force limit of the extension servo
EXTENSION_MASS = 0.05  # kg, the extension's foot: sits at the pinned point, so it leaves the balance model unchanged
PAD_STIFFNESS = 5000.0  # N/m, pad contact stiffness (6 mm static deflection for 3 kg)
PAD_DAMPING = 300.0  # N s/m, pad contact damping
PAD_INTEGRAL_GAIN = 25000.0  # N/(m s), the thesis pad's integral on its slip (4.3): k / k_i = 0.2 s
ROD_RADIUS = 0.03  # m, radius used for the axial inertia and the drawing

UP = math.pi / 2
DOWN = -math.pi / 2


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
    torque_limit: float = 0.0
    damping: float = 0.0
    kind: str = "revolute"  # or "prismatic" (kinematic leg extension)
    lateral: float = 0.0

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
        return tuple(side for side in SIDES if any(s.name.startswith(side + "_") for s in self.segments))

    def segment(self, name: str) -> Segment:
        for s in self.segments:
            if s.name == name:
                return s
        raise KeyError(f"{self.key} has no segment {name!r}")

    @property
    def total_mass(self) -> float:
        return sum(s.mass for s in self.segments)

    @property
    def leg_length(self) -> float:
        """Hip to ankle (or foot) of the leg, a biped's first: its rigid links that hang down (extensions at
        zero stroke, feet lying along the ground, left out)."""
        first = self.legs[0] + "_" if self.legs else ""
        return sum(s.length for s in self.segments if s.parent and s.kind == "revolute" and s.angle != 0.0
                   and s.name.startswith(first))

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

    def with_changes(self, masses: dict | None = None, lengths: dict | None = None) -> "BodyParameters":
        """A copy with some link masses / lengths replaced, each validated."""
        names = [s.name for s in self.segments if s.mass > EXTENSION_MASS]
        new = {s.name: s for s in self.segments}
        for label, table, attribute in (("link_masses", masses or {}, "mass"), ("link_lengths", lengths or {}, "length")):
            for name, value in table.items():
                if name not in names:
                    raise ValueError(f"{label}: {self.key} has no link {name!r}; its links are {names}")
                if isinstance(value, bool) or not isinstance(value, (int, float)) or not (0.0 < value <= 100.0):
                    raise ValueError(f"{label}[{name!r}] must be a number in (0, 100], got {value!r}")
                new[name] = replace(new[name], **{attribute: float(value)})
        return replace(self, segments=tuple(new[s.name] for s in self.segments))


def _torso(mass: float, length: float) -> Segment:
    return Segment("torso", mass, length, UP)


M2D_2LINK = BodyParameters(
    key="m2d-2link",
    thesis="4.2.1, 6.1.1, Table 6.1",
    description="planar monoped: body + leg with kinematic extension, 4 DOF",
    segments=(
        _torso(2.0, 2.0),
        Segment("leg", 1.0, 1.0, DOWN, "torso", "hip", 0.0, torque_limit=250.0),
        Segment("extension", EXTENSION_MASS, 0.0, DOWN, "leg", "leg_extension", None, kind="prismatic"),
    ),
    pads=(Pad("foot_pad", "extension"),),
    pinned_at="foot_pad",
)

M2D_3LINK = BodyParameters(
    key="m2d-3link",
    thesis="4.2.1, 6.1.2, Table 6.3",
    description="planar monoped: body, thigh, shank, 5 DOF",
    segments=(
        _torso(2.0, 2.0),
        Segment("thigh", 0.5, 0.5, DOWN, "torso", "hip", 0.0, torque_limit=250.0, damping=0.1),
        Segment("shank", 0.5, 0.5, DOWN, "thigh", "knee", None, torque_limit=250.0, damping=0.1),
    ),
    pads=(Pad("foot_pad", "shank"),),
    pinned_at="foot_pad",
)

FOOT_HEEL = 0.1  # m, ankle-to-heel distance along the 0.3 m foot (chosen)
FOOT_DROP = 0.04  # m, how far the sole lies below the ankle (chosen)

M2D_4LINK = BodyParameters(
    key="m2d-4link",
    thesis="4.2.1, 6.1.3, Table 6.5",
    description="planar monoped: body, thigh, shank, foot with heel and toe pads, 6 DOF",
    segments=(
        _torso(2.0, 2.0),
        Segment("thigh", 0.5, 0.5, DOWN, "torso", "hip", 0.0, torque_limit=250.0, damping=0.1),
        Segment("shank", 0.5, 0.5, DOWN, "thigh", "knee", None, torque_limit=250.0, damping=0.1),
        Segment("foot", 0.2, 0.3, 0.0, "shank", "ankle", None, start=-FOOT_HEEL, torque_limit=60.0, damping=0.1),
    ),
    pads=(
        Pad("heel_pad", "foot", -FOOT_HEEL, FOOT_DROP - PAD_RADIUS),
        Pad("toe_pad", "foot", 0.3 - FOOT_HEEL, FOOT_DROP - PAD_RADIUS),
    ),
    pinned_at="ankle",
)



# -- planar sagittal bipeds (4.2.2): two legs hang from the same hip ------------
# Links are named by side; the thesis numbers leg 1 "left" (links 2, 3 and foot
# 6 of the 7-link) and leg 2 "right".  Both legs move in one plane and never
# collide with each other (PyBullet skips self-collision unless asked).
SIDES = ("left", "right")


def _extension_leg(side: str, mass: float, length: float) -> tuple[Segment, ...]:
    return (
        Segment(f"{side}_leg", mass, length, DOWN, "torso", f"{side}_hip", 0.0, torque_limit=250.0),
        Segment(f"{side}_extension", EXTENSION_MASS, 0.0, DOWN, f"{side}_leg", f"{side}_leg_extension", None,
                kind="prismatic"),
    )


def _knee_leg(side: str, feet: bool) -> tuple[Segment, ...]:
    leg = (
        Segment(f"{side}_thigh", 0.5, 0.5, DOWN, "torso", f"{side}_hip", 0.0, torque_limit=250.0, damping=0.1),
        Segment(f"{side}_shank", 0.5, 0.5, DOWN, f"{side}_thigh", f"{side}_knee", None, torque_limit=250.0,
                damping=0.1),
    )
    if feet:
        leg += (Segment(f"{side}_foot", 0.2, 0.3, 0.0, f"{side}_shank", f"{side}_ankle", None, start=-FOOT_HEEL,
                        torque_limit=60.0, damping=0.1),)
    return leg


def _foot_pads(side: str) -> tuple[Pad, ...]:
    return (Pad(f"{side}_heel_pad", f"{side}_foot", -FOOT_HEEL, FOOT_DROP - PAD_RADIUS),
            Pad(f"{side}_toe_pad", f"{side}_foot", 0.3 - FOOT_HEEL, FOOT_DROP - PAD_RADIUS))


B2D_3LINK_BALANCE = BodyParameters(
    key="b2d-3link",
    thesis="4.2.2, 6.2.1, Table 6.7 (balancing set)",
    description="planar biped: body + two unequal legs (1.2 m, 1.0 m) with kinematic extensions, 5 DOF",
    segments=(_torso(2.0, 2.0), *_extension_leg("left", 1.0, 1.2), *_extension_leg("right", 1.0, 1.0)),
    pads=(Pad("left_foot_pad", "left_extension"), Pad("right_foot_pad", "right_extension")),
    pinned_at="left_foot_pad",
    variant="balance",
)

B2D_3LINK_WALK = replace(
    B2D_3LINK_BALANCE,
    thesis="4.2.2, 6.3.1, Table 6.16 (walking set)",
    description="planar biped: body + two 0.5 kg, 0.5 m legs with kinematic extensions, 5 DOF",
    segments=(_torso(2.0, 2.0), *_extension_leg("left", 0.5, 0.5), *_extension_leg("right", 0.5, 0.5)),
    variant="walk",
)

B2D_5LINK = BodyParameters(
    key="b2d-5link",
    thesis="4.2.2, 6.2.2, 6.3.2, Tables 6.9 / 6.18",
    description="planar biped: body + two legs of thigh and shank, 7 DOF",
    segments=(_torso(2.0, 2.0), *_knee_leg("left", False), *_knee_leg("right", False)),
    pads=(Pad("left_foot_pad", "left_shank"), Pad("right_foot_pad", "right_shank")),
    pinned_at="left_foot_pad",
)

B2D_7LINK = BodyParameters(
    key="b2d-7link",
    thesis="4.2.2, 6.2.3, 6.3.3, Tables 6.11 / 6.20",
    description="planar biped: body + two legs of thigh, shank and foot with heel and toe pads, 9 DOF",
    segments=(_torso(2.0, 2.0), *_knee_leg("left", True), *_knee_leg("right", True)),
    pads=(*_foot_pads("left"), *_foot_pads("right")),
    pinned_at="left_ankle",
)

HIP_HALF_WIDTH = 0.1  # m, each frontal hip from the pelvis centre (Fig 4.16's hip spacing is not tabled)
FRONTAL_BODY_TILT = 0.2  # rad the pelvis line tilts, free hip up, at the equilibrium of eq 5.26 (6.2.4)

BF2D_3LINK = BodyParameters(
    key="bf2d-3link",
    thesis="4.2.2 (Figs 4.15, 4.16), 5.10, 6.2.4, Table 6.13",
    description="frontal-plane biped: body, a 1.0 m stance leg and a 0.5 m (retracted) free leg, 5 DOF",
    segments=(_torso(2.0, 2.0),
              Segment("left_leg", 0.5, 1.0, DOWN, "torso", "left_hip", 0.0, torque_limit=250.0,
                      lateral=HIP_HALF_WIDTH),
              Segment("right_leg", 0.5, 0.5, DOWN, "torso", "right_hip", 0.0, torque_limit=250.0,
                      lateral=-HIP_HALF_WIDTH)),
    pads=(Pad("left_foot_pad", "left_leg"), Pad("right_foot_pad", "right_leg")),
    pinned_at="left_foot_pad",
    plane="frontal",
    # eq 5.26: body 0.2 rad (the free, right hip raised), free leg -pi/2; the stance leg starts upright
    single_support_pose=(("torso", UP - FRONTAL_BODY_TILT), ("left_leg", DOWN), ("right_leg", DOWN)),
)

BODIES: dict[str, BodyParameters] = {b.key: b for b in (M2D_2LINK, M2D_3LINK, M2D_4LINK, B2D_3LINK_BALANCE,
                                                        B2D_5LINK, B2D_7LINK, BF2D_3LINK)}
# bodies shipped in more than one documented parameter set, by variant name
VARIANTS: dict[str, dict[str, BodyParameters]] = {
    "b2d-3link": {"balance": B2D_3LINK_BALANCE, "walk": B2D_3LINK_WALK},
}


def body_parameters(key: str, variant: str | None = None) -> BodyParameters:
    """The parameter set of body ``key`` (e.g. ``"m2d-2link"``), and of its
    ``variant`` where it has several (``b2d-3link``: ``"balance"``, Table 6.7,
    the default, or ``"walk"``, Table 6.16)."""
    if key not in BODIES:
        raise ValueError(f"body must be one of {sorted(BODIES)}, got {key!r}")
    if variant is None:
        return BODIES[key]
    choices = VARIANTS.get(key, {})
    if variant not in choices:
        allowed = sorted(choices) or "none (the body has one parameter set)"
        raise ValueError(f"variant must be one of {allowed} for body {key!r}, got {variant!r}")
    return choices[variant]


def all_parameter_sets() -> list[BodyParameters]:
    """Every shipped parameter set: each body, and each variant of those with several."""
    out = []
    for key, body in BODIES.items():
        out.extend(VARIANTS[key].values() if key in VARIANTS else [body])
    return out
