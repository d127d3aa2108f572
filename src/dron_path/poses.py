"""Conversions between the core's (x, y, z, yaw) poses and position/quaternion pairs (REP 103)."""

from math import atan2, cos, sin

import numpy as np

# |q| may differ from 1 by this much (float32 round trips) before a quaternion is refused.
UNIT_TOLERANCE = 1e-3


def pose_from_position_quaternion(position, quaternion):
    """(x, y, z, yaw) from a position (x, y, z) [m] and a quaternion (x, y, z, w).

    Raises ValueError on non-finite values or a quaternion that is not of unit length.
    """
    position = np.asarray(position, dtype=float)
    qx, qy, qz, qw = np.asarray(quaternion, dtype=float)
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite([qx, qy, qz, qw]))):
        raise ValueError("pose has non-finite values")
    norm = np.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if abs(norm - 1.0) > UNIT_TOLERANCE:
        raise ValueError(f"orientation is not a unit quaternion (|q| = {norm:.4f})")
    yaw = atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    return np.array([position[0], position[1], position[2], yaw])


def quaternion_from_yaw(yaw):
    """The (x, y, z, w) quaternion of a rotation of ``yaw`` [rad] about z."""
    return np.array([0.0, 0.0, sin(yaw / 2.0), cos(yaw / 2.0)])


def seen_colours(seen, seen_rgb=(0x2c, 0xa0, 0x2c), unseen_rgb=(0xd6, 0x27, 0x28)):
    """PCL-style packed float32 'rgb' per point: green where seen, red where not (rviz RGB8)."""
    packed = np.where(seen, (seen_rgb[0] << 16) | (seen_rgb[1] << 8) | seen_rgb[2],
                      (unseen_rgb[0] << 16) | (unseen_rgb[1] << 8) | unseen_rgb[2]).astype(np.uint32)
    return packed.view(np.float32)
