"""The real driver's frames and dead-reckoning as the simulated drone reproduces them (no roscore)."""
import numpy as np
import pytest

from dron_path.poses import quaternion_from_rpy
from dron_path.sim.ardrone_driver import DriverFrames, DriverOdometry, resolve


@pytest.mark.parametrize("prefix, name, resolved", [
    ("", "odom", "odom"), ("drone2", "odom", "drone2/odom"), ("/drone2", "odom", "drone2/odom"),
    ("drone2", "/odom", "odom"), ("", "/odom", "odom")])
def test_resolve_is_tfs(prefix, name, resolved):
    assert resolve(prefix, name) == resolved


def test_frames_from_prefix_and_stem():
    assert DriverFrames.of("", "ardrone_base") == DriverFrames(
        "ardrone_base_link", "ardrone_base_frontcam", "ardrone_base_bottomcam", "odom")
    assert DriverFrames.of("uav1", "quad") == DriverFrames("uav1/quad_link", "uav1/quad_frontcam",
                                                           "uav1/quad_bottomcam", "uav1/odom")


def navdata(odometry, stamp, rot_z=0.0, vx=0.0, vy=0.0, altd=1000):
    return odometry.update(stamp, 1.0, -2.0, rot_z, vx, vy, 30.0, altd)


def test_first_message_integrates_nothing_then_velocity_times_the_stamps_gap():
    odometry = DriverOdometry()
    position, quaternion, linear = navdata(odometry, 10.0, vx=500.0, altd=1234)
    assert position == pytest.approx([0.0, 0.0, 1.234])
    assert linear == pytest.approx([0.5, 0.0, 0.03])
    assert quaternion == pytest.approx(quaternion_from_rpy(*np.radians([1.0, -2.0, 0.0])))
    position, _, _ = navdata(odometry, 10.5, vx=500.0)
    assert position[:2] == pytest.approx([0.25, 0.0])  # the new message's velocity over the gap


def test_heading_runs_mirrored_as_the_released_driver():
    """Facing +y (rotZ 90 degrees counter-clockwise) and flying forward, the drone moves along +y;
    the driver rotates by the raw clockwise psi, so its odometry goes along -y (its open PR 215)."""
    odometry = DriverOdometry()
    navdata(odometry, 0.0, rot_z=90.0, vx=1000.0)
    position, quaternion, _ = navdata(odometry, 1.0, rot_z=90.0, vx=1000.0)
    assert position[:2] == pytest.approx([0.0, -1.0], abs=1e-9)
    assert quaternion == pytest.approx(quaternion_from_rpy(*np.radians([1.0, -2.0, 90.0])))  # its attitude is right
    straight = DriverOdometry()  # at heading 0 and 180 degrees the mirror does not show
    navdata(straight, 0.0, rot_z=180.0, vx=1000.0)
    assert navdata(straight, 1.0, rot_z=180.0, vx=1000.0)[0][:2] == pytest.approx([-1.0, 0.0], abs=1e-9)
