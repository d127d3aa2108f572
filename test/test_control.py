"""PID, velocity stage, flight phases and the drone controller's logic (no roscore; one flight in the simulator core)."""
from math import pi, radians

import numpy as np
import pytest
import yaml

from dron_path.angles import wrap_angle
from dron_path.ardrone import DroneState
from dron_path.bench.pid_tuning import fly_targets
from dron_path.control.drone_commands import DroneCommander
from dron_path.control.flight_phases import FlightTolerances, Phase, VelocityStage, WaypointFollower, gains_from_config
from dron_path.control.pid import PID, PidGains
from dron_path.resources import config_path
from dron_path.sim.simulator import Simulator
from dron_path.world.maps import default_map, load_map

TABLE_4_13 = {"x": {"p": 20.118, "i": 0.135, "d": 0.367}, "y": {"p": 0.367, "i": 7.389, "d": 0.049},
              "z": {"p": 7.422, "i": 1.0, "d": 0.018}, "w": {"p": 7.422, "i": 0.0183, "d": 0.018}}


def test_pid_step_response_of_each_term():
    pid = PID(PidGains(kp=0.5), output_limit=10)
    assert pid.update(2.0, 0.0) == 1.0
    pid = PID(PidGains(kp=0.0, ki=1.0), output_limit=10)
    pid.update(1.0, 0.0)
    assert pid.update(1.0, 0.5) == pytest.approx(0.5)        # integral of 1 over 0.5 s
    pid = PID(PidGains(kp=0.0, kd=2.0), output_limit=10)
    pid.update(0.0, 0.0)
    assert pid.update(0.1, 0.1) == pytest.approx(2.0)        # 2 * 0.1 m / 0.1 s


def test_pid_anti_windup_keeps_the_integral_bounded():
    pid = PID(PidGains(kp=1.0, ki=1.0), output_limit=1.0)
    for step in range(1000):
        assert abs(pid.update(5.0, step * 0.1)) <= 1.0
    assert abs(pid.gains.ki * pid.integral) <= 1.0
    # once the error reverses, the output follows at once instead of unwinding a huge integral
    assert pid.update(-0.5, 100.1) < 0.6


def test_pid_skips_repeated_and_old_stamps_and_refuses_nan():
    pid = PID(PidGains(kp=1.0, ki=1.0, kd=1.0), output_limit=10)
    pid.update(1.0, 1.0)
    first = pid.update(1.0, 2.0)
    assert pid.update(5.0, 2.0) == first                      # dt = 0: nothing changes
    assert pid.update(5.0, 1.5) == first                      # dt < 0: nothing changes
    with pytest.raises(ValueError):
        pid.update(float("nan"), 3.0)
    with pytest.raises(ValueError):
        PidGains(kp=-1.0)
    with pytest.raises(ValueError, match="unknown PID"):
        PidGains.from_dict({"kp": 1})


def test_velocity_stage_limits_and_tilt():
    stage = VelocityStage(max_speed=1.0, braking=1.0, approach_gain=1.0)
    assert stage.limit(20.0, 3.0) == 1.0
    assert stage.limit(20.0, 0.5) == pytest.approx(0.5)       # approach_gain * d
    assert stage.limit(-20.0, 0.02) == pytest.approx(-0.02)
    assert stage.tilt(1.0, 0.0) == 1.0                        # full forward tilt to speed up
    assert stage.tilt(0.0, 0.5) < 0                           # brake
    assert abs(stage.tilt(0.0, 0.0)) == 0.0
    assert stage.limit_yaw(1.0, 0.1) == pytest.approx(1.5 * 0.1 / 1.75)   # rad/s as a fraction
    assert stage.limit_vertical(-1.0, -2.0) == -1.0
    with pytest.raises(ValueError):
        VelocityStage(max_speed=0.0)


def follower():
    return WaypointFollower(gains_from_config(TABLE_4_13), FlightTolerances())


def test_far_target_behind_turns_first_then_advances():
    f = follower()
    f.set_target([4.0, 0.0, 1.0, 0.0])
    control = f.update([0.0, 0.0, 1.0, pi], np.zeros(3), 0.0)  # facing away, 4 m off
    assert control.phase == Phase.TURN_TO_TARGET
    assert control.pitch == 0.0 and control.yaw_velocity != 0.0
    control = f.update([0.0, 0.0, 1.0, 0.0], np.zeros(3), 0.1)  # facing it
    assert control.phase == Phase.ADVANCE and control.pitch > 0 and control.roll == 0.0


def test_near_target_moves_in_x_and_y_in_the_drone_frame():
    f = follower()
    f.set_target([1.0, 1.0, 1.0, 0.0])
    control = f.update([0.0, 0.0, 1.0, pi / 2], np.zeros(3), 0.0)  # facing +y: target ahead-right
    assert control.phase == Phase.APPROACH
    assert control.pitch > 0 and control.roll < 0                 # forward, and right (negative left)


def test_reorient_only_when_slow_then_settle_then_arrive():
    f = follower()
    f.set_target([1.0, 1.0, 1.0, pi / 2])
    moving = f.update([1.0, 1.0, 1.0, 0.0], np.array([0.3, 0.0, 0.0]), 0.0)
    assert moving.phase == Phase.APPROACH and moving.yaw_velocity == 0.0
    slow = f.update([1.0, 1.0, 1.0, 0.0], np.zeros(3), 0.1)
    assert slow.phase == Phase.REORIENT and slow.yaw_velocity > 0
    settle = f.update([1.05, 1.0, 1.0, pi / 2 - radians(2)], np.zeros(3), 0.2)
    assert settle.phase == Phase.SETTLE and (settle.pitch, settle.roll, settle.yaw_velocity) == (0, 0, 0)
    assert f.update([1.05, 1.0, 1.0, pi / 2], np.zeros(3), 0.7).phase == Phase.SETTLE
    assert f.update([1.05, 1.0, 1.0, pi / 2], np.zeros(3), 1.3).phase == Phase.ARRIVED


def test_drifting_out_during_settle_resumes_control():
    f = follower()
    f.set_target([1.0, 1.0, 1.0, 0.0])
    assert f.update([1.0, 1.0, 1.0, 0.0], np.zeros(3), 0.0).phase == Phase.SETTLE
    assert f.update([1.5, 1.0, 1.0, 0.0], np.zeros(3), 1.5).phase == Phase.APPROACH


def test_altitude_is_corrected_in_every_phase():
    f = follower()
    f.set_target([4.0, 0.0, 2.0, 0.0])
    assert f.update([0.0, 0.0, 1.0, pi], np.zeros(3), 0.0).z_velocity > 0


def test_gains_need_every_axis_and_wrap_angle():
    with pytest.raises(ValueError, match="missing"):
        gains_from_config({"x": {"p": 1}})
    assert wrap_angle(3 * pi / 2) == pytest.approx(-pi / 2)


def test_drone_commander_sends_only_while_flying():
    commander = DroneCommander()
    commander.set_command(roll=0.2, pitch=0.5, yaw_velocity=-0.1, z_velocity=2.0)
    assert commander.command_to_send() is None                 # no navdata yet
    commander.on_navdata(DroneState.LANDED)
    assert commander.command_to_send() is None and commander.may_take_off()
    commander.on_navdata(DroneState.HOVERING)
    command = commander.command_to_send()
    assert (command.forward, command.left, command.up, command.yaw) == (0.5, 0.2, 1.0, -0.1)  # clipped
    assert not commander.may_take_off()
    with pytest.raises(ValueError):
        commander.set_command(pitch=float("nan"))
    assert commander.command_to_send() == command                 # the previous command is kept
    commander.on_navdata(42)
    assert commander.command_to_send() is None


def test_a_via_point_is_flown_at_its_speed_toward_it_and_turned_to():
    f = follower()
    f.set_target([2.0, 0.0, 1.0, 0.3], pass_speed=0.5)
    control = f.update([0.0, 0.0, 1.0, 0.0], np.zeros(3), 0.0)
    assert control.phase == Phase.PASS
    assert control.setpoint[:2] == pytest.approx((0.5, 0.0))      # straight at it, at its speed
    assert control.pitch > 0 and control.yaw_velocity > 0           # no turn first: flown holonomically
    f.set_target([0.0, 2.0, 1.0, 0.0], pass_speed=5.0)              # capped by the stage's max_speed
    control = f.update([0.0, 0.0, 1.0, 0.0], np.array([0.0, 0.5, 0.0]), 0.1)
    assert control.setpoint[:2] == pytest.approx((0.0, VelocityStage().max_speed))
    with pytest.raises(ValueError, match="pass speed"):
        f.set_target([0.0, 0.0, 1.0, 0.0], pass_speed=0.0)


def test_a_via_point_is_passed_near_it_or_past_it_once_turned_and_never_settled_at():
    tol = FlightTolerances()
    f = follower()
    f.set_target([2.0, 0.0, 1.0, 0.0], pass_speed=0.5)
    assert f.update([0.0, 0.0, 1.0, 0.0], np.array([0.5, 0, 0]), 0.0).phase == Phase.PASS
    # inside the radius (but not the 20 cm of a stop), still moving: passed, no settling
    near = f.update([2.0 - 0.9 * tol.pass_radius, 0.0, 1.0, 0.0], np.array([0.5, 0, 0]), 0.1)
    assert near.phase == Phase.PASSED
    # beyond the plane across the leg, 1 m to the side of it: passed too (no orbiting back)
    f.set_target([2.0, 0.0, 1.0, 0.0], pass_speed=0.5)
    f.update([0.0, 0.0, 1.0, 0.0], np.zeros(3), 0.0)
    assert f.update([2.05, 1.0, 1.0, 0.0], np.array([0.5, 0, 0]), 0.1).phase == Phase.PASSED
    # at the point with the heading still 30 degrees off: not passed, and slowed while it turns
    f.set_target([2.0, 0.0, 1.0, radians(30)], pass_speed=0.5)
    f.update([0.0, 0.0, 1.0, 0.0], np.zeros(3), 0.0)
    turning = f.update([1.95, 0.0, 1.0, 0.0], np.array([0.5, 0, 0]), 0.1)
    assert turning.phase == Phase.PASS and turning.yaw_velocity > 0
    assert np.hypot(*turning.setpoint[:2]) < 0.5
    assert f.update([1.95, 0.0, 1.0, radians(30 - 0.9 * 15)], np.zeros(3), 0.2).phase == Phase.PASSED


def test_a_trajectory_through_via_points_is_flown_without_stopping():
    """The simulator core (no ROS) flies x = 1 -> 2 -> 3 -> 4 m: passing the two middle points at
    0.5 m/s never slows the drone below slow_speed there, and ends sooner than stopping at each."""
    sim_config = yaml.safe_load((config_path() / "simulator.yaml").read_text())
    room = load_map(default_map())
    route = [[x, 2.5, 1.0, 0.0] for x in (2.0, 3.0, 4.0)]

    def fly(speed):
        sim = Simulator(room, dict(sim_config, seed=3, cameras={}))
        try:
            sim.firmware.takeoff()
            while sim.state != DroneState.HOVERING:
                sim.step()
            sim.place(np.array([1.0, 2.5, 1.0]), 0.0)
            passing = []  # the drone's speed each time it passes a via point

            def watch(truth, control):
                if control.phase == Phase.PASSED:
                    passing.append(float(np.hypot(*truth.velocity[:2])))
            seconds, _ = fly_targets(sim, follower(), [(route[0], speed), (route[1], speed), (route[2], None)],
                                     np.random.default_rng(3), on_control=watch)
            assert np.linalg.norm(sim.truth().position - route[-1][:3]) <= FlightTolerances().position + 0.05
            return seconds, passing
        finally:
            sim.close()

    passed, speeds = fly(0.5)
    stopped, _ = fly(None)
    assert passed is not None and stopped is not None
    assert len(speeds) == 2 and min(speeds) > FlightTolerances().slow_speed
    assert passed < stopped - 2 * FlightTolerances().settle_time   # two settles, at least, saved
