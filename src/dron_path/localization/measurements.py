"""Sensor messages as EKF measurements, as robot_localization prepares them (no ROS types here).

Poses go into the filter's world frame, twists and IMU data into its base frame; ``rotation`` and
``translation`` are the sensor frame's pose in that target frame (identity when the frames agree).
Covariances are rotated with the values.  Orientation is roll, pitch, yaw about fixed x, y, z.
"""

from dataclasses import replace

import numpy as np
from scipy.spatial.transform import Rotation

from dron_path.ardrone import GRAVITY
from dron_path.localization.ekf import STATE_SIZE, Measurement
from dron_path.poses import quaternion_product, rotation_matrix, rpy_from_quaternion

IDENTITY = np.eye(3)  # "the sensor's frame is the target's": passed as is, the values are not turned
IDENTITY.setflags(write=False)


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
    covariance = np.asarray(covariance, dtype=float).reshape(6, 6)
    quaternion = _normalised(quaternion)
    if rotation is IDENTITY:  # the sensor's frame is the filter's: nothing to turn (most messages)
        m.values[0:3] = position
        m.covariance[0:6, 0:6] = covariance
    else:
        m.values[0:3] = rotation @ np.asarray(position, dtype=float)
        quaternion = quaternion_product(Rotation.from_matrix(rotation).as_quat(), quaternion)
        m.covariance[0:6, 0:6] = rotate_covariance(covariance, rotation)
    m.values[0:3] += translation
    m.values[3:6] = rpy_from_quaternion(quaternion)
    return m


def twist_measurement(time, linear, angular, covariance, mask, rotation=IDENTITY, source=""):
    """vx vy vz vroll vpitch vyaw of a twist (6x6 covariance) turned into the base frame."""
    m = _measurement(time, mask, source)
    covariance = np.asarray(covariance, dtype=float).reshape(6, 6)
    if rotation is IDENTITY:  # the twist's frame is the base's: nothing to turn
        m.values[6:9], m.values[9:12] = linear, angular
        m.covariance[6:12, 6:12] = covariance
        return m
    m.values[6:9] = rotation @ np.asarray(linear, dtype=float)
    m.values[9:12] = rotation @ np.asarray(angular, dtype=float)
    m.covariance[6:12, 6:12] = rotate_covariance(covariance, rotation)
    return m


def imu_measurement(time, quaternion, orientation_covariance, angular, angular_covariance, acceleration,
                    acceleration_covariance, mask, remove_gravity=False, rotation=IDENTITY, state_rpy=None,
                    gravity=GRAVITY, source=""):
    """roll pitch yaw, body rates and linear acceleration of an IMU, in the base frame.

    An orientation covariance starting with -1 means "no orientation" (REP 145): those entries are
    not used, and gravity is then removed with the filter's own attitude ``state_rpy``.
    """
    m = _measurement(time, mask, source)
    turned = rotation is not IDENTITY  # else the IMU's frame is the base's (most messages): no turning

    def turn(covariance):
        covariance = np.asarray(covariance, float).reshape(3, 3)
        return rotation @ covariance @ rotation.T if turned else covariance

    def into_base(vector, covariance, members):
        vector = np.asarray(vector, dtype=float)
        m.values[members] = rotation @ vector if turned else vector
        m.covariance[members, members] = turn(covariance)

    has_orientation = abs(orientation_covariance[0] + 1.0) > 1e-9
    if has_orientation:
        quaternion = _normalised(quaternion)
        base_attitude = quaternion  # the base's attitude: the sensor's turned back by its mount
        if turned:
            base_attitude = quaternion_product(quaternion, Rotation.from_matrix(rotation).inv().as_quat())
        m.values[3:6] = rpy_from_quaternion(base_attitude)
        m.covariance[3:6, 3:6] = turn(orientation_covariance)
    else:
        m.update[3:6] = False
    if abs(angular_covariance[0] + 1.0) > 1e-9:
        into_base(angular, angular_covariance, slice(9, 12))
    else:
        m.update[9:12] = False
    if abs(acceleration_covariance[0] + 1.0) > 1e-9:
        accel = np.asarray(acceleration, dtype=float)
        if remove_gravity:
            if has_orientation:
                sensor_attitude = rotation_matrix(quaternion)
            else:
                sensor_attitude = Rotation.from_euler("xyz", state_rpy).as_matrix() @ rotation
            accel = accel - sensor_attitude.T @ np.array([0.0, 0.0, gravity])
        into_base(accel, acceleration_covariance, slice(12, 15))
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


POSE_MEMBERS, TWIST_MEMBERS = slice(0, 6), slice(6, 12)


def restricted(measurement, members, threshold):
    """``measurement`` updating only the state ``members`` (a slice: POSE_MEMBERS, TWIST_MEMBERS),
    refused beyond ``threshold`` (robot_localization's part of a message and its rejection threshold)."""
    keep = np.zeros_like(measurement.update)
    keep[members] = True
    measurement.update &= keep
    measurement.rejection_threshold = threshold
    return measurement


# an IMU's parts, each gated by its own rejection threshold as robot_localization gates them:
# the orientation (_pose), the angular velocity (_twist) and the linear acceleration
IMU_PARTS = (("_pose", slice(3, 6)), ("_twist", slice(9, 12)), ("_acceleration", slice(12, 15)))


def imu_parts(whole, thresholds):
    """The (part name, Measurement) pieces of an IMU measurement that update something, each with
    ``thresholds[part]`` (robot_localization's _pose_, _twist_ and _linear_acceleration_rejection_threshold)."""
    parts = []
    for part, members in IMU_PARTS:
        update = np.zeros_like(whole.update)
        update[members] = whole.update[members]
        if update.any():
            parts.append((part, replace(whole, update=update, source=whole.source + part,
                                        rejection_threshold=thresholds[part])))
    return parts
