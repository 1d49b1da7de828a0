"""Parts the spatial bodies' records share: the D-H rows of a base and of a leg, by table."""

from __future__ import annotations

from bipeds.urdf.dh import DHRow, floating_base

# rows 1-6 of Tables 4.2-4.8: translations z, y, x, then theta_1, theta_2 + 90 deg, theta_3
TORSO_BASE = floating_base("torso")
# rows 1-6 of Tables 4.9-4.10: translations y, x, z, then theta_1, theta_2 - 90 deg, theta_3; the hip is the base
HIP_BASE = floating_base("pelvis", order="yxz", offsets=(90.0, 90.0, -90.0, 0.0, -90.0, 0.0),
                         alphas=(-90.0, 90.0, -90.0, 0.0, -90.0, -90.0))


def row(alpha: float, a: float, d: float, theta: float, frame: str, joint: str = "", role: str = "",
        parent: int | None = None) -> DHRow:
    """A joint row (theta variable) or, without ``joint``, a fixed frame."""
    return DHRow(alpha, a, d, theta, "theta" if joint else None, frame, joint, role, parent)
