"""Pure body maths on a planar link table that tasks and controllers share.

* :func:`level_extensions`: the extension strokes that stand an extension biped's legs at their
  mean length (Table 6.7's 1.2 m and 1.0 m legs stand at 1.1 m on both feet);
* :func:`free_leg_pose`: the lifted leg of single support (6.2.1-6.2.3 "one foot touching", or a
  body's own equilibrium pose: bf2d-3link's eq 5.26);
* :func:`virtual_leg`: the monoped whose one leg is a biped's two together (6.2.1, after Raibert).
"""

from __future__ import annotations

from dataclasses import replace

from bipeds.urdf.parameters import BodyParameters

FREE_LEG_LIFT = 0.5  # rad the lifted leg's thigh swings forward and its shank back (single support)
FREE_EXTENSION = -0.15  # m the lifted leg of an extension biped retracts (single support)


def level_extensions(params: BodyParameters) -> dict[str, float]:
    """Extensions that make every leg of an extension biped as long as their mean."""
    legs = {s.name: params.segment(s.parent).length for s in params.segments if s.role == "extension"}
    mean = sum(legs.values()) / len(legs) if legs else 0.0
    return {name: mean - length for name, length in legs.items()}


def free_leg_pose(params: BodyParameters, side: str = "right") -> tuple[dict, dict]:
    """Absolute angles and extensions of a biped's lifted ``side`` leg (single support);
    a body's own ``single_support_pose`` where it has one (bf2d-3link: eq 5.26's goals)."""
    if params.single_support_pose:
        return dict(params.single_support_pose), {}
    angles, extensions = {}, {}
    for seg in params.segments:
        if seg.side != side:
            continue
        if seg.role == "extension":
            extensions[seg.name] = FREE_EXTENSION
        elif seg.role in ("thigh", "leg"):
            angles[seg.name] = seg.angle + FREE_LEG_LIFT * (0.5 if seg.role == "leg" else 1.0)
        elif seg.role == "shank":
            angles[seg.name] = seg.angle - FREE_LEG_LIFT
    return angles, extensions


def virtual_leg(params: BodyParameters) -> BodyParameters:
    """The monoped whose one leg is both of ``params``' legs together (6.2.1).

    Each virtual link has the summed mass of its pair and their mean length
    (Table 6.7's legs differ: 1.2 m and 1.0 m), and the links, joints and pads
    drop their side (``left_hip`` -> ``hip``).
    """
    def plain(name: str | None) -> str | None:
        return None if name is None else name.removeprefix("left_")

    segments = []
    for seg in params.segments:
        if seg.side == "right":
            continue
        if seg.side == "left":
            twin = params.segment("right_" + seg.name.removeprefix("left_"))
            seg = replace(seg, name=plain(seg.name), parent=plain(seg.parent), joint=plain(seg.joint),
                          mass=seg.mass + twin.mass, length=0.5 * (seg.length + twin.length),
                          side="")
        segments.append(seg)
    pads = tuple(replace(pad, name=plain(pad.name), parent=plain(pad.parent))
                 for pad in params.pads if params.segment(pad.parent).side == "left")
    return replace(params, key=f"{params.key}-virtual-leg", variant="", segments=tuple(segments), pads=pads,
                   pinned_at=plain(params.pinned_at), description=f"virtual leg of {params.name}")
