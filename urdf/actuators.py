"""Joint torque limits derived from the body: ``TORQUE_LIMIT_WEIGHTS`` body weights at the joint's lever.

The thesis applied no torque limits.  A torque-driven joint here exerts at most

* a leg joint (one with a pad below it): ``TORQUE_LIMIT_WEIGHTS`` x the body's weight x the distance
  from the joint to its farthest pad at the zero pose (a hip: the leg's length; a knee: the shank's;
  an ankle: the foot's reach to heel or toe), the torque that holds the whole body at the end of that
  lever;
* any other joint (a waist, a shoulder): ``TORQUE_LIMIT_WEIGHTS`` x the weight of the links it carries x
  the distance to their centre of mass.

Three body weights covers what the thesis' controllers use on PyBullet (the reference report's peak
torques): the walking reference allows itself two per joint (``TORQUE_CAP`` of
bipeds.baselines.walking), and the 4-link monoped's landing of Table 6.6 needs 2.5 at the hip (77 N m;
with two it falls).  Landings peak higher for a few milliseconds at the impact, which the limit clips
without changing their outcome.  Full-scale random actions then flail the limbs (a light foot or shank
reaches a few hundred rad/s) and topple the body.  The limits follow ``link_masses`` and
``link_lengths``; the env's ``torque_limits`` keyword replaces them per joint.

An actuator's torque also falls with speed, as a motor's does (``speed_envelope``): full up to
``RATED_SPEED``, then linearly to nothing at ``NO_LOAD_SPEED`` while it drives the joint the way it
turns (braking torque is whole at any speed).  The reference policies stay below the rated speed (their
fastest joint, m2d-4link's knee on stairs, turns at 47 rad/s), so the envelope leaves them alone; it
stops a random action from whipping a light shank or foot into a runaway.  The env applies it before
every physics step, from the joints' rates then, so a full torque held through a long control step
leaves a light foot near the no-load speed.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bipeds.urdf.kinematics import TreeKinematics
from bipeds.urdf.model import BodyModel
from bipeds.urdf.parameters import GRAVITY

TORQUE_LIMIT_WEIGHTS = 3.0  # body weights at the joint's lever
RATED_SPEED = 50.0  # rad/s: full torque up to this joint speed
NO_LOAD_SPEED = 100.0  # rad/s: no driving torque from this joint speed on


def speed_envelope(torques: list[float], speeds: list[float]) -> list[float]:
    """The part of ``torques`` (N m) the actuators deliver at joint ``speeds`` (rad/s; module docstring),
    one entry per joint.  Joint by joint in plain floats: a body has a few joints, and the env calls this
    every step."""
    span = NO_LOAD_SPEED - RATED_SPEED
    return [torque * min(max((NO_LOAD_SPEED - abs(speed)) / span, 0.0), 1.0) if torque * speed > 0.0 else torque
            for torque, speed in zip(torques, speeds)]


def with_torque_limits(model: BodyModel) -> BodyModel:
    """``model`` with every torque-driven joint's ``torque_limit`` [N m] derived as the module docstring says."""
    kinematics = TreeKinematics(model)
    frames = kinematics.frames({})
    links = []
    for link in model.links:
        joint = link.joint
        if joint is not None and joint.torque_driven:
            below = model.distal(link.name)
            origin = frames[link.name][:3, 3]
            pads = [frames[b.name][:3, 3] for b in below if b.role == "pad"]
            if pads:
                limit = kinematics.total_mass * max(float(np.linalg.norm(pad - origin)) for pad in pads)
            else:
                carried = [(b.inertial.mass, (frames[b.name] @ [*b.inertial.com, 1.0])[:3])
                           for b in below if b.inertial is not None and b.inertial.mass > 0]
                mass = sum(m for m, _ in carried)
                com = sum(m * c for m, c in carried) / mass
                limit = mass * float(np.linalg.norm(com - origin))
            link = replace(link, joint=replace(joint, torque_limit=TORQUE_LIMIT_WEIGHTS * GRAVITY * limit))
        links.append(link)
    return replace(model, links=tuple(links))
