"""The firmware model and flight states (dron_path.sim.quadrotor, dron_path.ardrone), no physics engine."""
from math import exp

import numpy as np
import pytest

from dron_path.ardrone import GRAVITY, Command, CommandLimits, DroneState
from dron_path.sim.quadrotor import ArDroneFirmware, FirmwareResponse, body_rates_from_euler_rates

DT = 0.005


def airborne(**kwargs):
    firmware = ArDroneFirmware(0.42, **kwargs)
    firmware.takeoff()
    firmware.step(DT, altitude=1.0, velocity=np.zeros(3), touching=False)
    assert firmware.state == DroneState.HOVERING
    return firmware


def test_command_is_clipped_and_nan_refused():
    assert Command.from_twist_values(2.0, -3.0, 0.5, 0.0) == Command(1.0, -1.0, 0.5, 0.0)
    with pytest.raises(ValueError, match="non-finite"):
        Command.from_twist_values(float("nan"), 0, 0, 0)
    with pytest.raises(ValueError):
        Command.from_twist_values(0, 0, float("inf"), 0)


def test_limits_from_driver_units_and_bad_config():
    limits = CommandLimits.from_driver_params({"control_vz_max": 1000.0, "altitude_max": 3000})
    assert limits.control_vz_max == 1.0 and limits.altitude_max == 3.0
    with pytest.raises(ValueError, match="euler_angle_max"):
        CommandLimits(euler_angle_max=0.0)
    with pytest.raises(ValueError, match="unknown firmware"):
        FirmwareResponse.from_dict({"atitude_gain": 3})
    with pytest.raises(ValueError, match="mass"):
        ArDroneFirmware(0.0)


def test_state_machine_follows_the_driver():
    firmware = ArDroneFirmware(0.42)
    assert firmware.state == DroneState.LANDED
    assert not firmware.land()                      # nothing to land
    assert firmware.takeoff() and firmware.state == DroneState.TAKING_OFF
    assert not firmware.takeoff()                   # takeoff only when landed
    firmware.step(DT, 0.5, np.zeros(3), False)
    assert firmware.state == DroneState.TAKING_OFF
    firmware.step(DT, 1.0, np.zeros(3), False)
    assert firmware.state == DroneState.HOVERING
    firmware.command(Command(forward=0.2))
    firmware.step(DT, 1.0, np.zeros(3), False)
    assert firmware.state == DroneState.FLYING
    assert firmware.land() and firmware.state == DroneState.LANDING
    firmware.step(DT, 0.01, np.array([0.0, 0.0, -0.3]), touching=True)
    assert firmware.state == DroneState.LANDING             # still coming down
    firmware.step(DT, 0.01, np.zeros(3), touching=True)
    assert firmware.state == DroneState.LANDED
    firmware.takeoff()
    firmware.reset()
    assert firmware.state == DroneState.EMERGENCY
    actuation = firmware.step(DT, 0.3, np.zeros(3), False)
    assert not actuation.motors_on                  # emergency cuts the motors
    assert not firmware.takeoff()
    firmware.reset()
    assert firmware.state == DroneState.LANDED


def test_pitch_follows_a_first_order_response():
    firmware = airborne()
    firmware.command(Command(forward=1.0))
    steps = int(0.1 / DT)  # one time constant of attitude_gain 10 1/s
    for _ in range(steps):
        actuation = firmware.step(DT, 1.0, np.zeros(3), False)
    expected = 0.21 * (1 - exp(-10.0 * steps * DT))
    assert actuation.rpy[1] == pytest.approx(expected, rel=1e-6)
    assert actuation.force[0] > 0                   # nose down pushes forward (REP 103)


def test_left_is_a_negative_roll_and_yaw_is_counter_clockwise():
    firmware = airborne()
    for _ in range(200):
        firmware.command(Command(left=1.0, yaw=1.0))
        actuation = firmware.step(DT, 1.0, np.zeros(3), False)
    assert actuation.rpy[0] == pytest.approx(-0.21, abs=1e-4)
    yaw = actuation.rpy[2]
    assert -np.sin(yaw) * actuation.force[0] + np.cos(yaw) * actuation.force[1] > 0  # toward the drone's left
    assert firmware.yaw_rate == pytest.approx(1.75, rel=1e-3)
    assert actuation.body_rates[2] > 0


def test_hover_brakes_and_holds_altitude():
    firmware = airborne()
    actuation = firmware.step(DT, 1.0, np.array([1.0, 0.0, 0.0]), False)  # moving forward, hover command
    assert actuation.rpy[1] < 0                     # pitched back to brake
    # below the held altitude the thrust exceeds the weight
    actuation = firmware.step(DT, 0.9, np.zeros(3), False)
    assert actuation.force[2] > 0.42 * GRAVITY


def test_command_timeout_means_hover():
    firmware = airborne()
    firmware.command(Command(forward=1.0))
    for _ in range(int(0.6 / DT)):
        firmware.step(DT, 1.0, np.zeros(3), False)
    assert firmware.state == DroneState.HOVERING


def test_vertical_speed_limit_and_altitude_max():
    firmware = airborne(limits=CommandLimits(altitude_max=2.0))
    firmware.command(Command(up=1.0))
    climbing = firmware.step(DT, 1.0, np.zeros(3), False)
    assert climbing.force[2] == pytest.approx(0.42 * (GRAVITY + 0.7 / 0.7), rel=1e-3)
    at_ceiling = firmware.step(DT, 2.0, np.zeros(3), False)
    assert at_ceiling.force[2] <= 0.42 * GRAVITY + 1e-9


def test_body_rates_of_a_level_yaw_are_the_yaw_rate():
    np.testing.assert_allclose(body_rates_from_euler_rates([0, 0, 1.0], [0, 0, 0.5]), [0, 0, 0.5])
