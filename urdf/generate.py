"""Write the URDF of every body from the parameter table (``parameters.py``).

The planar bodies move in the sagittal x-z plane through a fixed ``world``
link, a prismatic-x / prismatic-z / revolute-pitch root chain (massless
sliders) and the body's own joint tree; the frontal-plane body's chain is
turned 90 degrees about z, so the same model moves in the world's y-z plane.  Every revolute axis is -y, so a
positive joint angle is counter-clockwise seen with +x right and +z up: the
thesis' sign convention (3.1).  Link frames are not rotated at zero joint
angles; each link's geometry is laid along its thesis angle.

Regenerate the shipped files with ``python -m bipeds.urdf.generate``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from bipeds.urdf.parameters import EXTENSION_RANGE, ROD_RADIUS, BodyParameters, Segment, all_parameter_sets

URDF_DIR = Path(__file__).resolve().parent
PITCH_AXIS = "0 -1 0"
DRAW_RADIUS = 0.05  # m, radius of the drawn rods (drawing only)
COLLISION_MARGIN = 0.12  # m kept free at a leg's distal end: a compliant pad sinks this deep on a hard landing
ANKLE_MARGIN = 0.08  # m of a shank above its ankle without collision geometry


def _fmt(*values: float) -> str:
    return " ".join(f"{0.0 if abs(v) < 1e-12 else v:.9g}" for v in values)


def _inertial(mass: float, com: tuple[float, float], inertia: float, axial: float, angle: float) -> str:
    # rod inertia tensor in the link frame: `inertia` perpendicular to the rod,
    # `axial` along it; the rod lies at `angle` in the x-z plane
    c, s = math.cos(angle), math.sin(angle)
    ixx = inertia * s * s + axial * c * c
    izz = inertia * c * c + axial * s * s
    ixz = (axial - inertia) * c * s
    return (
        f'    <inertial>\n      <origin xyz="{_fmt(com[0], 0, com[1])}"/>\n'
        f'      <mass value="{mass:.9g}"/>\n'
        f'      <inertia ixx="{_fmt(ixx)}" ixy="0" ixz="{_fmt(ixz)}" iyy="{_fmt(inertia)}" iyz="0" izz="{_fmt(izz)}"/>\n'
        f"    </inertial>\n"
    )


def _rod_geometry(tag: str, seg: Segment, start: float, end: float, radius: float, rgba: str) -> str:
    if end - start <= 1e-9:
        return ""
    c, s = seg.axis
    mid = (start + end) / 2.0
    pitch = math.pi / 2 - seg.angle  # a URDF cylinder lies along z; tilt it onto the axis
    material = f'\n      <material name="{seg.name}_colour"><color rgba="{rgba}"/></material>' if tag == "visual" else ""
    return (
        f"    <{tag}>\n      <origin xyz=\"{_fmt(mid * c, 0, mid * s)}\" rpy=\"0 {_fmt(pitch)} 0\"/>\n"
        f'      <geometry><cylinder radius="{radius:.9g}" length="{end - start:.9g}"/></geometry>{material}\n'
        f"    </{tag}>\n"
    )


SIDE_COLOURS = {"left": "0.35 0.45 0.75 1", "right": "0.75 0.55 0.3 1"}  # a biped's legs, told apart


def _colour(seg: Segment) -> str:
    side = seg.name.split("_")[0]
    return SIDE_COLOURS.get(side, SIDE_COLOURS["left"])


MASSLESS = ('    <inertial>\n      <mass value="0"/>\n'
            '      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>\n    </inertial>\n')


def _link(name: str, body: str = MASSLESS) -> str:
    return f'  <link name="{name}">\n{body}  </link>\n'


def _joint(name: str, kind: str, parent: str, child: str, xyz=(0.0, 0.0), axis="1 0 0", damping=0.0) -> str:
    limit = '\n    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>' if kind == "prismatic" else ""
    dynamics = f'\n    <dynamics damping="{damping:.9g}" friction="0"/>' if damping else ""
    return (
        f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{_fmt(xyz[0], 0, xyz[1])}"/>\n    <axis xyz="{axis}"/>{limit}{dynamics}\n  </joint>\n'
    )


def _planar_root(root: str, plane: str) -> str:
    """world -> slider_x -> slider_z -> (pitch) root link, in the x-z plane; a frontal body's
    plane is turned 90 degrees about z, so its x slides along the world's y and its pitch is a roll."""
    turn = ' rpy="0 0 1.5707963267948966"' if plane == "frontal" else ""
    return (
        _link("world") + _link("slider_x") + _link("slider_z")
        + _joint("root_x", "prismatic", "world", "slider_x", axis="1 0 0").replace('<origin xyz="0 0 0"/>',
                                                                                  f'<origin xyz="0 0 0"{turn}/>')
        + _joint("root_z", "prismatic", "slider_x", "slider_z", axis="0 0 1")
        + _joint("root_pitch", "continuous", "slider_z", root, axis=PITCH_AXIS)
    )


def segment_link(body: BodyParameters, seg: Segment) -> str:
    """The URDF <link> of one segment: uniform rod inertia, rod visual and collision."""
    c, s = seg.axis
    if seg.length == 0.0:  # the extension's foot: a point mass (a tiny tensor keeps PyBullet quiet)
        inertia = axial = 1e-8
    else:
        inertia, axial = seg.inertia, 0.5 * seg.mass * ROD_RADIUS**2
    parts = _inertial(seg.mass, (seg.com * c, seg.com * s), inertia, axial, seg.angle)
    parts += _rod_geometry("visual", seg, seg.start, seg.end, DRAW_RADIUS, _colour(seg))
    if seg.angle == 0.0:  # a foot: its pads, not its bar, meet the ground
        return _link(seg.name, parts)
    end = seg.end
    if any(p.parent == seg.name for p in body.pads):
        end -= COLLISION_MARGIN
    if any(other.parent == seg.name and other.kind == "prismatic" for other in body.segments):
        end -= COLLISION_MARGIN - EXTENSION_RANGE[0]  # the pad retracts into the leg
    if any(other.parent == seg.name and other.angle == 0.0 for other in body.segments):
        end -= ANKLE_MARGIN  # a shank stops short of its ankle: the foot's pads, not the shank, meet a tread's edge
    parts += _rod_geometry("collision", seg, seg.start, end, ROD_RADIUS * 0.5, "")
    return _link(seg.name, parts)


def body_urdf(body: BodyParameters) -> str:
    """The complete URDF text of ``body``."""
    root = body.segments[0]
    out = [f'<?xml version="1.0"?>\n<!-- generated by `python -m bipeds.urdf.generate` from '
           f"bipeds/urdf/parameters.py ({body.name}: thesis {body.thesis}); do not edit -->\n"
           f'<robot name="{body.name}">\n', _planar_root(root.name, body.plane)]
    for seg in body.segments:
        out.append(segment_link(body, seg))
        if seg.parent is None:
            continue
        parent = body.segment(seg.parent)
        pc, ps = parent.axis
        at = body.attach_point(seg)
        origin = (at * pc + seg.lateral * ps, at * ps - seg.lateral * pc)  # along the parent, then to its right
        if seg.kind == "prismatic":
            axis = _fmt(seg.axis[0], 0, seg.axis[1])
            out.append(_joint(seg.joint, "prismatic", parent.name, seg.name, origin, axis))
        else:
            out.append(_joint(seg.joint, "continuous", parent.name, seg.name, origin, PITCH_AXIS, seg.damping))
    for pad in body.pads:
        parent = body.segment(pad.parent)
        along, below = body.pad_center(pad)
        c, s = parent.axis
        x, z = along * c + below * s, along * s - below * c
        sphere = f'<geometry><sphere radius="{pad.radius:.9g}"/></geometry>'
        out.append(_link(pad.name, MASSLESS + (
            f'    <visual>\n      <geometry><sphere radius="{pad.radius:.9g}"/></geometry>\n'
            f'      <material name="pad_colour"><color rgba="0.85 0.3 0.2 1"/></material>\n    </visual>\n'
            f"    <collision>\n      {sphere}\n    </collision>\n")))
        out.append(_joint(f"{pad.name}_mount", "fixed", parent.name, pad.name, (x, z)))
    out.append("</robot>\n")
    return "".join(out)


def urdf_path(name: str) -> Path:
    """Where the shipped URDF of parameter set ``name`` (``BodyParameters.name``) lives."""
    return URDF_DIR / f"{name}.urdf"


def write_all(directory: Path = URDF_DIR) -> list[Path]:
    """Write every parameter set's URDF into ``directory``; returns the paths."""
    paths = []
    for body in all_parameter_sets():
        path = Path(directory) / f"{body.name}.urdf"
        path.write_text(body_urdf(body))
        paths.append(path)
    return paths


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=URDF_DIR, help="directory to write into")
    for path in write_all(parser.parse_args(argv).out):
        print(path)


if __name__ == "__main__":
    main()
