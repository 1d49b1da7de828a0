"""Rotations as the free base carries them: axis-angle vectors, matrices and unit quaternions (x, y, z, w)."""

from __future__ import annotations

import math

import numpy as np


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """The axis-angle vector of a rotation matrix (log map)."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = np.asarray(R).tolist()
    cosine = max(-1.0, min(1.0, (r00 + r11 + r22 - 1.0) / 2.0))
    angle = math.acos(cosine)
    skew = np.array([r21 - r12, r02 - r20, r10 - r01])
    if angle < 1e-9:
        return skew / 2.0
    return angle / (2.0 * math.sin(angle)) * skew


def rotation_matrix(v: np.ndarray) -> np.ndarray:
    """The rotation of an axis-angle vector (exp map, Rodrigues)."""
    angle = float(np.linalg.norm(v))
    if angle < 1e-12:
        return np.eye(3)
    x, y, z = np.asarray(v) / angle
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * K @ K


def quaternion_matrix(quaternion) -> np.ndarray:
    """The rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = quaternion.tolist() if isinstance(quaternion, np.ndarray) else (float(v) for v in quaternion)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def body_rotation(q: np.ndarray, rest_rotation: np.ndarray) -> np.ndarray:
    """The body link's orientation from a free-base joint vector ``q`` (its quaternion at ``q[3:7]``): the
    base's rotation with the link's rest rotation taken off, so that a body standing as built reads the
    identity."""
    return quaternion_matrix(q[3:7]) @ rest_rotation.T


def quaternion_of(R: np.ndarray) -> np.ndarray:
    """The unit quaternion (x, y, z, w) of a rotation matrix (Shepperd's method)."""
    R = np.asarray(R).tolist()
    trace = R[0][0] + R[1][1] + R[2][2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [(R[2][1] - R[1][2]) / s, (R[0][2] - R[2][0]) / s, (R[1][0] - R[0][1]) / s, s / 4.0]
    else:
        diagonal = [R[0][0], R[1][1], R[2][2]]
        i = diagonal.index(max(diagonal))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(1.0 + R[i][i] - R[j][j] - R[k][k])
        q = [0.0] * 4
        q[i], q[j], q[k] = s / 4.0, (R[j][i] + R[i][j]) / s, (R[k][i] + R[i][k]) / s
        q[3] = (R[k][j] - R[j][k]) / s
    q = np.array(q)
    return q / np.linalg.norm(q)


def yaw_of(R: np.ndarray) -> float:
    """The yaw (rad, about world z) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return math.atan2(float(R[1, 0]), float(R[0, 0]))


def wrapped(angle: float) -> float:
    """``angle`` (rad) wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def turn(yaw: float) -> np.ndarray:
    """Rz(yaw): a turn by ``yaw`` about world z."""
    return unturn(-yaw)


def unturn(yaw: float) -> np.ndarray:
    """Rz(-yaw): world vectors seen from a frame turned by ``yaw`` about z."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
