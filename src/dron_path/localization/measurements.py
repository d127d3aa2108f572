"""Sensor messages as EKF measurements, as robot_localization prepares them (no ROS types here).

Poses go into the filter's world frame, twists and IMU data into its base frame; ``rotation`` and
``translation`` are the sensor frame's pose in that target frame (identity when the frames agree).
Covariances are rotated with the values.  Orientation is roll, pitch, yaw about fixed x, y, z.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from dron_path.ardrone import GRAVITY
from dron_path.localization.ekf import STATE_SIZE, Measurement

IDENTITY = np.eye(3)


def parse_config(values):
    """A sensor's ``_config``: 15 booleans in StateMembers order."""
    mask = np.asarray(values, dtype=bool)
    if mask.shape != (STATE_SIZE,):
        raise ValueError(f"a sensor config needs 15 booleans, got {len(mask)}")
    return mask


def covariance_matrix(values, size):
    """A size x size matrix from a row-major list of size**2 values, or of ``size`` diagonal values."""
    values = np.asarray(values, dtype=float).ravel()
    if values.size == size * size:
        return values.reshape(size, size)
    if values.size == size:
        return np.diag(values)
    raise ValueError(f"expected {size} diagonal or {size * size} values, got {values.size}")


def rotate_covariance(covariance, rotation, size=6):
    """A (size x size) covariance of stacked 3-vectors (position and orientation) turned by ``rotation``."""
    big = np.kron(np.eye(size // 3), rotation)
    return big @ covariance @ big.T


def _measurement(time, mask, source):
    return Measurement(time, np.full(STATE_SIZE, np.nan), np.zeros((STATE_SIZE, STATE_SIZE)), mask.copy(), source)


def pose_measurement(time, position, quaternion, covariance, mask, rotation=IDENTITY, translation=(0, 0, 0),
                     source=""):
    """x y z roll pitch yaw of a pose (6x6 covariance) moved into the world frame."""
    m = _measurement(time, mask, source)
    m.values[0:3] = rotation @ np.asarray(position, dtype=float) + np.asarray(translation, dtype=float)
    orientation = Rotation.from_matrix(rotation) * Rotation.from_quat(_normalised(quaternion))
    m.values[3:6] = orientation.as_euler("xyz")
    m.covariance[0:6, 0:6] = rotate_covariance(np.asarray(covariance, dtype=float).reshape(6, 6), rotation)
    return m


def twist_measurement(time, linear, angular, covariance, mask, rotation=IDENTITY, source=""):
    """vx vy vz vroll vpitch vyaw of a twist (6x6 covariance) turned into the base frame."""
    m = _measurement(time, mask, source)
    m.values[6:9] = rotation @ np.asarray(linear, dtype=float)
    m.values[9:12] = rotation @ np.asarray(angular, dtype=float)
    m.covariance[6:12, 6:12] = rotate_covariance(np.asarray(covariance, dtype=float).reshape(6, 6), rotation)
    return m


def imu_measurement(time, quaternion, orientation_covariance, angular, angular_covariance, acceleration,
                    acceleration_covariance, mask, remove_gravity=False, rotation=IDENTITY, state_rpy=None,
                    gravity=GRAVITY, source=""):
    """roll pitch yaw, body rates and linear acceleration of an IMU, in the base frame.

    An orientation covariance starting with -1 means "no orientation" (REP 145): those entries are
    not used, and gravity is then removed with the filter's own attitude ``state_rpy``.
    """
    m = _measurement(time, mask, source)
    has_orientation = abs(orientation_covariance[0] + 1.0) > 1e-9
    if has_orientation:
        attitude = Rotation.from_quat(_normalised(quaternion))
        base_attitude = attitude * Rotation.from_matrix(rotation).inv()  # the base's attitude
        m.values[3:6] = base_attitude.as_euler("xyz")
        m.covariance[3:6, 3:6] = rotation @ np.asarray(orientation_covariance, float).reshape(3, 3) @ rotation.T
    else:
        m.update[3:6] = False
    if abs(angular_covariance[0] + 1.0) > 1e-9:
        m.values[9:12] = rotation @ np.asarray(angular, dtype=float)
        m.covariance[9:12, 9:12] = rotation @ np.asarray(angular_covariance, float).reshape(3, 3) @ rotation.T
    else:
        m.update[9:12] = False
    if abs(acceleration_covariance[0] + 1.0) > 1e-9:
        accel = np.asarray(acceleration, dtype=float)
        if remove_gravity:
            if has_orientation:
                sensor_attitude = Rotation.from_quat(_normalised(quaternion)).as_matrix()
            else:
                sensor_attitude = Rotation.from_euler("xyz", state_rpy).as_matrix() @ rotation
            accel = accel - sensor_attitude.T @ np.array([0.0, 0.0, gravity])
        m.values[12:15] = rotation @ accel
        m.covariance[12:15, 12:15] = rotation @ np.asarray(acceleration_covariance, float).reshape(3, 3) @ rotation.T
    else:
        m.update[12:15] = False
    return m


def _normalised(quaternion):
    q = np.asarray(quaternion, dtype=float)
    norm = np.linalg.norm(q)
    if not np.isfinite(norm) or norm == 0:
        return np.array([0.0, 0.0, 0.0, 1.0]) * np.nan
    return q / norm


def relative_to(measurement, first_pose):
    """robot_localization's ``_relative``: the pose part (x y z roll pitch yaw) less the first one's."""
    measurement.values[:6] = measurement.values[:6] - first_pose
    return measurement


def differential_twist(previous, current, mask):
    """robot_localization's ``_differential``: two consecutive pose measurements as one body-frame
    velocity measurement (the position change turned into the earlier pose's frame, over dt), with
    their summed covariance over dt^2; ``mask`` is the sensor's 15-element config.  None if dt <= 0."""
    dt = current.time - previous.time
    if dt <= 0:
        return None
    turn = Rotation.from_euler("xyz", previous.values[3:6]).as_matrix()
    update = np.concatenate([[False] * 6, np.asarray(mask, dtype=bool)[:6], [False] * 3])
    return twist_measurement(current.time, turn.T @ (current.values[:3] - previous.values[:3]) / dt,
                             (current.values[3:6] - previous.values[3:6]) / dt,
                             (previous.covariance[:6, :6] + current.covariance[:6, :6]) / (dt * dt), update,
                             source=current.source)


def map_to_odom(map_base_position, map_base_quaternion, odom_base_position, odom_base_quaternion):
    """REP 105's map -> odom = (map -> base) * (odom -> base)^-1: (translation, quaternion x y z w)."""
    map_odom = Rotation.from_quat(map_base_quaternion) * Rotation.from_quat(odom_base_quaternion).inv()
    translation = np.asarray(map_base_position, float) - map_odom.apply(np.asarray(odom_base_position, float))
    return translation, map_odom.as_quat()
