"""simulador_odometry's formulas (dron_path.localization.dead_reckoning)."""
import numpy as np
import pytest

from dron_path.localization.dead_reckoning import DeadReckoning, DeadReckoningNoise


def test_thesis_formulas_integrate_heading_frame_velocities():
    odometry = DeadReckoning()
    odometry.update(0.0, 1000.0, 0.0, 0.0, (0, 0, 90.0), 1000)
    estimate = odometry.update(1.0, 1000.0, 500.0, 0.0, (0, 0, 90.0), 1200)
    # facing +y: forward 1 m/s goes +y, left 0.5 m/s goes -x
    np.testing.assert_allclose(estimate.position, [-0.5, 1.0, 1.2], atol=1e-12)
    assert estimate.rpy[2] == pytest.approx(np.pi / 2)
    np.testing.assert_allclose(estimate.velocity, [1.0, 0.5, 0.0])


def test_covariance_grows_in_xy_only():
    odometry = DeadReckoning(DeadReckoningNoise(velocity=0.1))
    first = odometry.update(0.0, 0, 0, 0, (0, 0, 0), 0)
    later = odometry.update(2.0, 0, 0, 0, (0, 0, 0), 0)
    assert later.pose_covariance[0, 0] == pytest.approx(0.04) and first.pose_covariance[0, 0] == 0.0
    assert later.pose_covariance[2, 2] == first.pose_covariance[2, 2]


def test_nan_and_old_stamps_change_nothing():
    odometry = DeadReckoning()
    odometry.update(1.0, 0, 0, 0, (0, 0, 0), 500)
    with pytest.raises(ValueError, match="non-finite"):
        odometry.update(2.0, float("nan"), 0, 0, (0, 0, 0), 500)
    with pytest.raises(ValueError, match="not after"):
        odometry.update(0.5, 1000, 0, 0, (0, 0, 0), 500)
    assert odometry.update(1.5, 0, 0, 0, (0, 0, 0), 500).position[0] == 0.0
    with pytest.raises(ValueError):
        DeadReckoningNoise(velocity=0)


@pytest.mark.parametrize("bad, fault", [
    ({"vx": 1e6}, "out of what the drone can report"), ({"vz": -2e4}, "out of what the drone can report"),
    ({"altd": -5}, "out of what the drone can report"), ({"altd": 1e9}, "out of what the drone can report"),
    ({"rot": (120.0, 0.0, 0.0)}, "out of what the drone can report"), ({"rot": (0.0, 0.0, 1e4)}, "out of what"),
    ({"vy": float("inf")}, "non-finite"), ({"stamp": 12.0}, "in the future"),
])
def test_absurd_navdata_and_stamps_from_the_future_change_nothing(bad, fault):
    odometry = DeadReckoning()
    odometry.update(1.0, 100, 0, 0, (0, 0, 0), 500, now=1.0)
    message = {"stamp": 1.1, "vx": 100, "vy": 0, "vz": 0, "rot": (0.0, 0.0, 0.0), "altd": 500, **bad}
    with pytest.raises(ValueError, match=fault):
        odometry.update(message["stamp"], message["vx"], message["vy"], message["vz"], message["rot"], message["altd"],
                        now=1.1)
    after = odometry.update(1.2, 100, 0, 0, (0, 0, 0), 500, now=1.2)  # the next good message goes on as if
    assert after.position[0] == pytest.approx(0.02) and after.position[2] == pytest.approx(0.5)


def test_over_a_table_z_is_the_sonar_plus_the_tables_height():
    reckoning = DeadReckoning()
    estimate = reckoning.update(1.0, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0), 750.0, ground=0.75)
    assert estimate.position[2] == pytest.approx(1.5)
