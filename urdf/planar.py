"""A planar body's link tree from its absolute-angle table (:mod:`bipeds.urdf.parameters`).

Each rod is laid along its thesis angle in an unrotated link frame; every revolute axis is
-y, so a positive joint angle is counter-clockwise seen with +x right and +z up (the
thesis' sign convention, 3.1); the planar mount (:func:`~bipeds.urdf.model.mount_links`)
carries the root, and the pads are spheres on fixed mounts.
"""

from __future__ import annotations

import math

from bipeds.urdf.actuators import with_torque_limits
from bipeds.urdf.model import PITCH_AXIS, BodyModel, Inertial, Joint, Link, Shape, mount_links, root_joint
from bipeds.urdf.parameters import (ANKLE_MARGIN, BODY_COLOUR, COLLISION_MARGIN, DRAW_RADIUS, EXTENSION_RANGE, PAD_COLOUR,
                                     ROD_RADIUS, SIDE_COLOURS, BodyParameters, Segment)

JOINT_ROLES = {"hip": "sagittal_hip", "knee": "knee", "ankle": "ankle", "leg_extension": "extension"}


def _rod_inertial(seg: Segment) -> Inertial:
    """Uniform rod along the segment's thesis angle in the x-z plane: ``inertia`` across it, the
    axial inertia of a ``ROD_RADIUS`` cylinder along it (an extension's foot: a point mass, whose
    tiny tensor keeps PyBullet quiet)."""
    c, s = seg.axis
    inertia, axial = (1e-8, 1e-8) if seg.length == 0.0 else (seg.inertia, 0.5 * seg.mass * ROD_RADIUS**2)
    ixx = inertia * s * s + axial * c * c
    izz = inertia * c * c + axial * s * s
    ixz = (axial - inertia) * c * s
    return Inertial(seg.mass, (seg.com * c, 0.0, seg.com * s), (ixx, 0.0, ixz, inertia, 0.0, izz))


def _rod(seg: Segment, start: float, end: float, radius: float, rgba: str | None) -> tuple[Shape, ...]:
    if end - start <= 1e-9:
        return ()
    c, s = seg.axis
    mid = (start + end) / 2.0
    pitch = math.pi / 2 - seg.angle  # a URDF cylinder lies along z; tilt it onto the axis
    return (Shape("cylinder", (radius, end - start), (mid * c, 0.0, mid * s), (0.0, pitch, 0.0), rgba,
                  f"{seg.name}_colour" if rgba else None),)


def _collision_end(body: BodyParameters, seg: Segment) -> float:
    """Where a leg link's collision rod stops short of its distal end: pads, a retracting
    extension and an ankle meet the ground there, not the rod."""
    end = seg.end
    if any(p.parent == seg.name for p in body.pads):
        end -= COLLISION_MARGIN
    children = [other for other in body.segments if other.parent == seg.name]
    if any(other.role == "extension" for other in children):
        end -= COLLISION_MARGIN - EXTENSION_RANGE[0]  # the pad retracts into the leg
    if any(other.role == "foot" for other in children):
        end -= ANKLE_MARGIN  # the foot's pads, not the shank, meet a tread's edge
    return end


def _segment_joint(body: BodyParameters, seg: Segment) -> Joint:
    parent = body.segment(seg.parent)
    pc, ps = parent.axis
    at = body.attach_point(seg)
    origin = (at * pc + seg.lateral * ps, 0.0, at * ps - seg.lateral * pc)  # along the parent, then to its right
    role = JOINT_ROLES[seg.joint.removeprefix(seg.side + "_") if seg.side else seg.joint]
    if role == "sagittal_hip" and body.plane == "frontal":
        role = "frontal_hip"
    if seg.kind == "prismatic":
        return Joint(seg.joint, "prismatic", parent.name, origin, axis=(seg.axis[0], 0.0, seg.axis[1]), role=role)
    return Joint(seg.joint, "revolute", parent.name, origin, axis=PITCH_AXIS, damping=seg.damping, role=role,
                 torque_driven=seg.torque_driven)


def planar_model(body: BodyParameters) -> BodyModel:
    """The link tree of a planar body: its mount, its segments (rod inertia, rod drawing and
    collision), then its spherical pads on fixed mounts."""
    links = list(mount_links(body.plane, body.segments[0].name))
    for seg in body.segments:
        colour = BODY_COLOUR if seg.role == "body" else SIDE_COLOURS[seg.side]
        collisions = () if seg.role == "foot" else _rod(seg, seg.start, _collision_end(body, seg), ROD_RADIUS * 0.5, None)
        joint = root_joint(body.plane) if seg.parent is None else _segment_joint(body, seg)
        links.append(Link(seg.name, _rod_inertial(seg), _rod(seg, seg.start, seg.end, DRAW_RADIUS, colour),
                          collisions, joint, seg.role, seg.side))
    for pad in body.pads:
        parent = body.segment(pad.parent)
        along, below = body.pad_center(pad)
        c, s = parent.axis
        sphere = (pad.radius,)
        links.append(Link(pad.name, None, (Shape("sphere", sphere, rgba=PAD_COLOUR, material="pad_colour"),),
                          (Shape("sphere", sphere),),
                          Joint(f"{pad.name}_mount", "fixed", parent.name, (along * c + below * s, 0.0, along * s - below * c)),
                          "pad", parent.side))
    source = f"bipeds/urdf/bodies/{body.key.replace('-', '_')}.py ({body.name}: thesis {body.thesis})"
    return with_torque_limits(BodyModel(body.name, body.plane, tuple(links), source))
