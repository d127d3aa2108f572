"""The preflight checks' verdicts (dron_path.mission.preflight), fed by hand."""
import numpy as np
import pytest

from dron_path.ardrone import DroneState, driver_params
from dron_path.mission import preflight

BOUNDS = np.array([[0.3, 4.7], [0.3, 4.7], [0.5, 2.7]])


def test_each_check_passes_on_what_the_mission_assumes():
    checks = [preflight.navdata_rate(200.0, 200.0), preflight.drone_state(int(DroneState.LANDED)),
              preflight.driver_limits(driver_params(), driver_params()), preflight.camera(60.0, 60.0, True),
              preflight.landmark(5, 3), preflight.battery(80.0, 25.0), preflight.inside_bounds(np.array([2.5, 0.5, 0.0]),
                                                                                           BOUNDS),
              preflight.transforms([])]
    assert preflight.all_passed(checks), [c.line() for c in checks]
    assert all(c.line().startswith("PASS ") and "fix:" not in c.line() for c in checks)


def test_each_check_fails_with_its_reason_and_fix():
    wrong = {**driver_params(), "control_yaw": 3.0}
    cases = {
        preflight.navdata_rate(15.0, 200.0): "15 Hz (expected 200 Hz)",       # demo navdata
        preflight.drone_state(int(DroneState.EMERGENCY)): "EMERGENCY",
        preflight.drone_state(None): "no navdata",
        preflight.driver_limits(wrong, driver_params()): "control_yaw 3.0 (ours 1.75)",
        preflight.driver_limits({}, driver_params()): "euler_angle_max None",
        preflight.camera(0.0, 60.0, False): "camera_info missing",
        preflight.landmark(0, 0): "0 code readings",
        preflight.battery(12.0, 25.0): "12 % (at least 25 %",
        preflight.inside_bounds(np.array([6.0, 1.0, 0.0]), BOUNDS): "(6.00, 1.00) m",
        preflight.inside_bounds(None, BOUNDS): "no estimate",
        preflight.transforms(["world -> odom"]): "missing world -> odom",
    }
    for check, reason in cases.items():
        assert not check.passed and reason in check.detail, check
        assert check.line().startswith(f"FAIL {check.name}: ") and " -- fix: " in check.line()


def test_a_code_not_required_passes_saying_so():
    check = preflight.landmark(0, 0, required=False)
    assert check.passed and "not required" in check.detail


def test_a_rate_is_measured_on_the_stamps_whatever_the_arrival():
    stamps = [10.0 + 0.005 * i for i in range(201)]  # 200 Hz over 1 s of the publisher's clock
    assert preflight.stamped_rate(stamps) == pytest.approx(200.0)
    assert preflight.stamped_rate(stamps[::-1]) == pytest.approx(200.0)  # the order they arrived in
    assert preflight.stamped_rate(stamps[:1]) == 0.0 and preflight.stamped_rate([]) == 0.0
    assert preflight.stamped_rate([3.0, 3.0, 3.0]) == 0.0  # no span: no rate, not a division by zero


def test_the_graph_passes_with_one_publisher_and_one_parent_each():
    found = {"/ardrone/odometry": ["/ardrone_driver"], "/landmark_odom": ["/qr_marker"], "/rosout": ["/a", "/b"]}
    assert preflight.publishers(found, {"/ardrone/odometry": 1, "/landmark_odom": 1}).passed
    edges = {("world", "odom_start", "/world_to_odom"), ("odom_start", "odom", "/ekf_localization"),
             ("odom", "ardrone_base_link", "/ardrone_driver"), ("odom", "ardrone_base_link", "/ardrone_driver")}
    assert preflight.frame_parents(edges).passed


def test_a_second_publisher_fails_naming_both_and_a_missing_one_fails_too():
    found = {"/ardrone/odometry": ["/simulador_odometry", "/ardrone_driver"]}
    check = preflight.publishers(found, {"/ardrone/odometry": 1, "/landmark_odom": 1})
    assert not check.passed
    assert "/ardrone/odometry has 2 (/ardrone_driver, /simulador_odometry), expected 1" in check.detail
    assert "/landmark_odom has 0 (none), expected 1" in check.detail
    assert "sim:=false" in check.line()


def test_a_frame_with_two_parents_or_two_broadcasters_fails_naming_them():
    two_broadcasters = {("odom", "ardrone_base_link", "/ardrone_driver"),
                        ("odom", "ardrone_base_link", "/ekf_localization")}
    check = preflight.frame_parents(two_broadcasters)
    assert not check.passed
    assert "ardrone_base_link from odom (/ardrone_driver), odom (/ekf_localization)" in check.detail
    two_parents = {("odom", "ardrone_base_link", "/a"), ("map", "ardrone_base_link", "/a")}
    assert "ardrone_base_link from map (/a), odom (/a)" in preflight.frame_parents(two_parents).detail
