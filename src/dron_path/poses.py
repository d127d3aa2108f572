"""Conversions between the core's (x, y, z, yaw) poses and position/quaternion pairs (REP 103)."""

from math import asin, atan2, cos, sin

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


def require_inside(pose, bounds):
    """Raise ValueError unless the position of ``pose`` lies within ``bounds`` (4 x [min, max])."""
    if np.any(pose[:3] < bounds[:3, 0]) or np.any(pose[:3] > bounds[:3, 1]):
        raise ValueError(f"position {np.round(pose[:3], 3).tolist()} is outside the map's bounds "
                         f"{np.asarray(bounds[:3]).tolist()}")


def quaternion_from_yaw(yaw):
    """The (x, y, z, w) quaternion of a rotation of ``yaw`` [rad] about z."""
    return np.array([0.0, 0.0, sin(yaw / 2.0), cos(yaw / 2.0)])


def inset_bounds(bounds, clearance, min_height=0.0):
    """``bounds`` (4 x [min, max]) with x and y moved ``clearance`` [m] inward, z's top lowered by it
    and z's bottom raised to ``min_height`` [m]: where a drone's hull of that half-width fits clear of
    the walls and their tops, high enough to fly (and to see the floor's codes)."""
    inset = np.array(bounds, dtype=float)
    inset[:2] += [clearance, -clearance]
    inset[2, 1] -= clearance
    inset[2, 0] = max(inset[2, 0], float(min_height))
    if np.any(inset[:, 0] > inset[:, 1]):
        raise ValueError(f"clearance {clearance} m and min_height {min_height} m leave no room in "
                         f"{np.asarray(bounds).tolist()}")
    return inset


# Single rotations in plain arithmetic: scipy's Rotation costs 10-20 us an object, and the EKF and
# the simulator turn one quaternion at a time, hundreds of times a simulated second.
def quaternion_product(a, b):
    """The Hamilton product a * b of two (x, y, z, w) quaternions (b turned by a)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def rotation_matrix(q):
    """The 3x3 rotation matrix of a unit (x, y, z, w) quaternion."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def rpy_from_quaternion(q):
    """(roll, pitch, yaw) [rad] about fixed x, y, z (scipy's "xyz") of a unit (x, y, z, w) quaternion;
    at pitch +-90 degrees (gimbal lock) roll and yaw are not unique and this one's pair may differ."""
    x, y, z, w = q
    sine_pitch = 2.0 * (w * y - z * x)
    if sine_pitch > 1.0 or sine_pitch < -1.0:  # rounding past the pole (a NaN stays NaN)
        sine_pitch = 1.0 if sine_pitch > 0 else -1.0
    return np.array([atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y)), asin(sine_pitch),
                     atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))])


def quaternion_from_rpy(roll, pitch, yaw):
    """The (x, y, z, w) quaternion of roll, pitch, yaw [rad] about fixed x, y, z (scipy's "xyz")."""
    cr, sr, cp, sp, cy, sy = cos(roll / 2), sin(roll / 2), cos(pitch / 2), sin(pitch / 2), cos(yaw / 2), sin(yaw / 2)
    return np.array([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])
