"""The EKF core (dron_path.localization.ekf, ekf_measurements, localization) without ROS, and the conformance bag."""
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dron_path.localization.ekf import STATE_SIZE, VX, YAW, Ekf, Measurement, X
from dron_path.localization.measurements import (
    IDENTITY,
    covariance_matrix,
    imu_measurement,
    parse_config,
    pose_measurement,
    twist_measurement,
)
from dron_path.localization.pipeline import LocalizationFilter

BAG = Path(__file__).resolve().parent / "data" / "robot_localization_test2.bag"


def fresh(noise=1e-3):
    return Ekf(np.eye(STATE_SIZE) * noise, np.eye(STATE_SIZE) * 1e-9)


def position(time, x, y, z, variance=0.01):
    mask = np.zeros(STATE_SIZE, dtype=bool)
    mask[:3] = True
    values = np.zeros(STATE_SIZE)
    values[:3] = x, y, z
    return Measurement(time, values, np.eye(STATE_SIZE) * variance, mask, "pose0")


def test_first_measurement_sets_the_state_it_measures():
    ekf = fresh()
    ekf.process(position(1.0, 1.0, 2.0, 3.0, variance=0.04))
    np.testing.assert_allclose(ekf.state[:3], [1, 2, 3])
    assert ekf.covariance[0, 0] == pytest.approx(0.04) and ekf.state[VX] == 0.0


def test_repeated_measurements_converge_and_covariance_stays_symmetric_positive():
    ekf = Ekf(np.eye(STATE_SIZE) * 1e-3, np.eye(STATE_SIZE))
    rng = np.random.default_rng(0)
    ekf.process(position(0.0, 0.0, 0.0, 0.0))
    for step in range(1, 200):
        ekf.process(position(step * 0.02, *(np.array([2.0, -1.0, 0.5]) + rng.normal(0, 0.05, 3)), variance=0.0025))
        P = ekf.covariance
        assert np.allclose(P, P.T, atol=1e-12)
        assert np.all(np.linalg.eigvalsh((P + P.T) / 2) > 0)
    np.testing.assert_allclose(ekf.state[:3], [2.0, -1.0, 0.5], atol=0.05)


def test_velocity_integrates_to_position_in_the_heading():
    ekf = fresh()
    mask = np.zeros(STATE_SIZE, dtype=bool)
    mask[[YAW, VX]] = True
    values = np.zeros(STATE_SIZE)
    values[YAW], values[VX] = np.pi / 2, 1.0
    for step in range(51):
        ekf.process(Measurement(step * 0.02, values, np.eye(STATE_SIZE) * 1e-6, mask, "odom0"))
    np.testing.assert_allclose(ekf.state[:2], [0.0, 1.0], atol=0.03)   # 1 m/s forward for 1 s, facing +y


def test_nan_entries_are_dropped_one_by_one_and_bad_variances_fixed():
    ekf = fresh()
    ekf.process(position(0.0, 0.0, 0.0, 0.0))
    measurement = position(0.1, 1.0, np.nan, 1.0)
    measurement.covariance[2, 2] = -0.01                     # negative: its magnitude is used
    assert ekf.correct(measurement) == 2                     # x and z, not y
    assert ekf.state[1] == pytest.approx(0.0, abs=1e-6) and ekf.state[0] > 0
    tiny = position(0.2, 5.0, 0.0, 0.0, variance=0.0)        # zero variance: floored at 1e-9, no blow-up
    ekf.correct(tiny)
    assert np.all(np.isfinite(ekf.covariance)) and ekf.state[0] == pytest.approx(5.0, abs=1e-3)


def test_out_of_order_stamps_are_dropped_and_late_ones_correct_without_prediction():
    localization = LocalizationFilter(fresh(), sensor_timeout=0.1)
    assert localization.enqueue(position(1.0, 0, 0, 0))[0]
    accepted, reason = localization.enqueue(position(0.5, 1, 1, 1))
    assert not accepted and "out of order" in reason
    localization.update()
    late = position(0.5, 1, 1, 1)
    late.source = "pose1"
    assert localization.enqueue(late)[0]                      # newer for its own sensor ...
    assert localization.update() == 1                         # ... older than the filter: used, as robot_localization
    assert np.all(localization.ekf.state[:3] > 0.1) and localization.ekf.last_time == 1.0
    assert localization.dropped["pose1"] == 0


def test_set_pose_places_the_filter_at_rest_and_drops_what_came_before():
    localization = LocalizationFilter(fresh(), sensor_timeout=0.1)
    localization.enqueue(position(1.0, 0.0, 0.0, 0.0))
    localization.update()
    localization.ekf.state[VX] = 0.7
    localization.enqueue(position(1.5, 9.0, 9.0, 9.0))       # queued, not yet used: cleared
    covariance = np.diag([0.04, 0.04, 0.01, 1e-4, 1e-4, 0.02])
    localization.set_pose(2.0, [1.0, 2.0, 1.5, 0.0, 0.0, 0.5], covariance)
    ekf = localization.ekf
    np.testing.assert_allclose(ekf.state[:6], [1.0, 2.0, 1.5, 0.0, 0.0, 0.5])
    assert ekf.state[VX] == 0.0 and ekf.last_time == 2.0 and localization.update() == 0
    np.testing.assert_allclose(ekf.covariance[:6, :6], covariance)
    assert ekf.covariance[VX, VX] == pytest.approx(1e-6)
    accepted, reason = localization.enqueue(position(1.9, 0.0, 0.0, 0.0))   # stamped before it
    assert not accepted and "before the last set_pose" in reason
    assert localization.enqueue(position(2.1, 1.0, 2.0, 1.5))[0]            # the same sensor, after it
    assert localization.update() == 1


def test_stamps_from_the_future_or_long_behind_the_filter_are_dropped():
    localization = LocalizationFilter(fresh(), sensor_timeout=0.1, max_future=0.05, max_lag=1.0)
    assert localization.enqueue(position(10.0, 0.0, 0.0, 1.0), now=10.0)[0]
    localization.update()
    accepted, reason = localization.enqueue(position(10.2, 5.0, 5.0, 5.0), now=10.1)
    assert not accepted and "in the future" in reason
    assert localization.enqueue(position(10.14, 0.0, 0.0, 1.0), now=10.1)[0]   # within max_future
    localization.update()
    stale = position(8.5, 5.0, 5.0, 5.0)
    stale.source = "pose1"
    accepted, reason = localization.enqueue(stale, now=10.2)
    assert not accepted and "behind the filter" in reason
    assert localization.ekf.last_time == pytest.approx(10.14) and np.all(np.abs(localization.ekf.state[:2]) < 1e-6)


@pytest.mark.parametrize("pose, covariance", [
    ([1.0, 2.0, np.nan, 0, 0, 0], np.eye(6)), ([1.0, 2.0], np.eye(6)), ([0.0] * 6, np.full((6, 6), np.inf)),
])
def test_set_pose_refuses_what_is_not_a_pose_and_keeps_the_state(pose, covariance):
    localization = LocalizationFilter(fresh(), sensor_timeout=0.1)
    localization.enqueue(position(1.0, 3.0, 3.0, 1.0))
    localization.update()
    with pytest.raises(ValueError, match="set_pose needs"):
        localization.set_pose(2.0, pose, covariance)
    np.testing.assert_allclose(localization.ekf.state[:3], [3.0, 3.0, 1.0])


def test_prediction_only_while_sensors_are_silent_and_two_d_mode():
    localization = LocalizationFilter(fresh(), sensor_timeout=0.1, two_d_mode=True)
    measurement = position(0.0, 0.0, 0.0, 1.0)
    measurement.values[VX] = 1.0
    measurement.update[VX] = True
    localization.enqueue(measurement)
    localization.update()
    assert localization.ekf.state[2] == pytest.approx(0.0, abs=1e-3)  # 2-D mode holds z at zero
    assert not localization.predict_to(0.05)                  # within sensor_timeout: nothing
    assert localization.predict_to(1.0)
    assert localization.ekf.state[X] == pytest.approx(1.0, rel=1e-3)


def test_measurement_builders():
    assert parse_config([True] * 15).all()
    with pytest.raises(ValueError):
        parse_config([True] * 12)
    assert covariance_matrix([1, 2, 3], 3)[2, 2] == 3 and covariance_matrix(range(9), 3)[1, 0] == 3
    turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # 90 deg about z
    pose = pose_measurement(0.0, (1, 0, 0), (0, 0, 0, 1), np.eye(6), parse_config([True] * 6 + [False] * 9),
                            turn, (1, 1, 0))
    np.testing.assert_allclose(pose.values[:3], [1, 2, 0])
    assert pose.values[5] == pytest.approx(np.pi / 2)
    twist = twist_measurement(0.0, (1, 0, 0), (0, 0, 0), np.eye(6), parse_config([False] * 6 + [True] * 6 + [False] * 3), turn)
    np.testing.assert_allclose(twist.values[6:9], [0, 1, 0], atol=1e-12)
    level = imu_measurement(0.0, (0, 0, 0, 1), [0.01] + [0] * 8, (0, 0, 0), [0.01] + [0] * 8, (0, 0, 9.80665),
                            [0.01] + [0] * 8, parse_config([True] * 15), remove_gravity=True)
    np.testing.assert_allclose(level.values[12:15], 0.0, atol=1e-12)
    no_orientation = imu_measurement(0.0, (0, 0, 0, 1), [-1] + [0] * 8, (0, 0, 0), [0.01] + [0] * 8, (0, 0, 0),
                                     [0.01] + [0] * 8, parse_config([True] * 15))
    assert not no_orientation.update[3:6].any()


def test_measurements_in_the_filters_frame_equal_those_turned_by_an_identity():
    """IDENTITY (the sensor's frame is the filter's) skips the turning; the result is the same as
    turning by an identity matrix, and a mounted IMU's attitude is the base's, as scipy composes it."""
    rng = np.random.default_rng(3)
    everything = parse_config([True] * 15)
    covariance = np.diag(rng.uniform(0.01, 0.1, 3)).ravel()
    mount = Rotation.from_euler("xyz", [0.1, -0.2, 0.3])
    for attitude in Rotation.random(20, random_state=rng):
        q, w, a = attitude.as_quat(), rng.normal(size=3), rng.normal(size=3)
        fast = imu_measurement(0.0, q, covariance, w, covariance, a, covariance, everything, True, IDENTITY)
        turned = imu_measurement(0.0, q, covariance, w, covariance, a, covariance, everything, True, np.eye(3))
        np.testing.assert_allclose(fast.values[3:], turned.values[3:], atol=1e-12)
        np.testing.assert_allclose(fast.covariance, turned.covariance, atol=1e-15)
        mounted = imu_measurement(0.0, q, covariance, w, covariance, a, covariance, everything, False,
                                  mount.as_matrix())
        base = (attitude * mount.inv()).as_euler("xyz")
        if abs(base[1]) < 1.5:
            np.testing.assert_allclose(mounted.values[3:6], base, atol=1e-9)
        np.testing.assert_allclose(mounted.values[9:12], mount.as_matrix() @ w, atol=1e-12)
        pose_fast = pose_measurement(0.0, a, q, np.eye(6), everything, IDENTITY, w)
        pose_turned = pose_measurement(0.0, a, q, np.eye(6), everything, np.eye(3), w)
        np.testing.assert_allclose(pose_fast.values[:6], pose_turned.values[:6], atol=1e-12)
        twist_fast = twist_measurement(0.0, a, w, np.eye(6), everything, IDENTITY)
        twist_turned = twist_measurement(0.0, a, w, np.eye(6), everything, np.eye(3))
        np.testing.assert_allclose(twist_fast.values[6:12], twist_turned.values[6:12], atol=1e-12)
    nan_attitude = imu_measurement(0.0, [np.nan] * 4, covariance, w, covariance, a, covariance, everything)
    assert np.all(np.isnan(nan_attitude.values[3:6]))  # dropped by the filter, never a finite pitch


def test_robot_localization_regression_bag_offline():
    rosbag = pytest.importorskip("rosbag")
    odom = parse_config([False] * 6 + [True] * 3 + [False, False, True] + [False] * 3)
    imu = parse_config([False] * 3 + [True] * 3 + [False] * 3 + [True] * 6)
    noise = np.diag([0.03, 0.03, 0.4, 0.03, 0.03, 0.06, 0.025, 0.025, 0.05, 0.002, 0.002, 0.004, 0.01, 0.01, 0.01])
    localization = LocalizationFilter(Ekf(noise, np.eye(STATE_SIZE) * 1e-9), sensor_timeout=0.1)
    for topic, message, _ in rosbag.Bag(str(BAG)).read_messages():
        stamp = message.header.stamp.to_sec()
        if topic == "/imu/data":
            o, w, a = message.orientation, message.angular_velocity, message.linear_acceleration
            measurement = imu_measurement(stamp, (o.x, o.y, o.z, o.w), message.orientation_covariance, (w.x, w.y, w.z),
                                          message.angular_velocity_covariance, (a.x, a.y, a.z),
                                          message.linear_acceleration_covariance, imu, True, source="imu0")
        else:
            t = message.twist.twist
            measurement = twist_measurement(stamp, (t.linear.x, t.linear.y, t.linear.z), (t.angular.x, t.angular.y,
                                            t.angular.z), np.reshape(message.twist.covariance, (6, 6)), odom, source="odom0")
        localization.enqueue(measurement)
        localization.update()
    final = localization.ekf.state[:3]
    assert np.linalg.norm(final - [1.0206, 3.4292, 0.7419]) < 0.1383  # robot_localization's own tolerance


def test_rejection_threshold_refuses_outliers_whole():
    ekf = fresh()
    ekf.process(position(0.0, 0.0, 0.0, 0.0, variance=0.01))
    outlier = position(0.1, 3.0, 0.0, 0.0, variance=0.01)
    outlier.rejection_threshold = 5.0
    assert ekf.correct(outlier) == 0 and ekf.state[0] == pytest.approx(0.0)
    near = position(0.1, 0.05, 0.0, 0.0, variance=0.01)
    near.rejection_threshold = 5.0
    assert ekf.correct(near) == 3 and ekf.state[0] > 0


def test_relative_differential_and_map_to_odom():
    from dron_path.localization.measurements import differential_twist, map_to_odom, relative_to

    mask = parse_config([True] * 6 + [False] * 9)
    first = pose_measurement(0.0, (1, 1, 0), (0, 0, 0, 1), np.eye(6) * 0.01, mask)
    later = pose_measurement(0.5, (1, 2, 0), (0, 0, np.sin(np.pi / 4), np.cos(np.pi / 4)), np.eye(6) * 0.01, mask)
    np.testing.assert_allclose(relative_to(pose_measurement(0.0, (2, 1, 0), (0, 0, 0, 1), np.eye(6), mask),
                                           first.values[:6].copy()).values[:3], [1, 0, 0])
    twist = differential_twist(first, later, mask)
    np.testing.assert_allclose(twist.values[6:9], [0, 2, 0], atol=1e-12)        # 1 m in +y over 0.5 s
    assert twist.values[11] == pytest.approx(np.pi)                              # 90 deg in 0.5 s
    assert twist.update[6:12].all() and not twist.update[:6].any()
    assert differential_twist(later, first, mask) is None
    translation, quaternion = map_to_odom((2, 0, 0), (0, 0, 0, 1), (1, 0, 0), (0, 0, 0, 1))
    np.testing.assert_allclose(translation, [1, 0, 0])
    np.testing.assert_allclose(np.abs(quaternion), [0, 0, 0, 1], atol=1e-12)  # the identity (either sign)


def test_shipped_config_holds_the_height_on_the_altimeter_without_codes():
    """config/ekf.yaml fuses altd: a climb to 2.7 m with no code in view (the thesis's z came from
    the codes alone) keeps z on the altimeter even when navdata's vz reads 20 % low."""
    import yaml

    config = yaml.safe_load(open(Path(__file__).resolve().parents[1] / "config" / "ekf.yaml"))
    mask = parse_config(config["odom1_config"])
    thesis_mask = mask.copy()
    thesis_mask[2] = False
    heights = {}
    for name, odometry_mask in (("shipped", mask), ("thesis", thesis_mask)):
        ekf = Ekf(np.diag([0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025, 0.04] + [0.01] * 6), np.eye(STATE_SIZE) * 1e-9)
        for step in range(600):                            # 12 s at 50 Hz: climb at 0.3 m/s, then hold
            t = step * 0.02
            z, vz = (0.3 * t, 0.3) if t < 9.0 else (2.7, 0.0)
            ekf.process(pose_measurement(t, (0, 0, z), (0, 0, 0, 1), np.eye(6) * 2.5e-5, odometry_mask))
            ekf.process(twist_measurement(t + 0.01, (0, 0, 0.8 * vz), (0, 0, 0), np.eye(6) * 4e-4, odometry_mask))
        heights[name] = ekf.state[2]
    assert heights["shipped"] == pytest.approx(2.7, abs=0.02)
    assert heights["thesis"] < 2.3                         # vz alone: 20 % short of the climb
