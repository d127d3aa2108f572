"""The simulated AR.Drone (dron_path.sim.simulator) in pybullet, without ROS: flight, sensors, cameras."""
from pathlib import Path

import numpy as np
import pytest
import yaml
from pyzbar import pyzbar

from dron_path.ardrone import Command, DroneState
from dron_path.sim.cameras import Calibration, CalibrationError
from dron_path.sim.sensor_noise import NoisyChannel
from dron_path.sim.simulator import CameraSelection, Periodic, Simulator
from dron_path.world.maps import MapFileError, load_map

CONFIG = Path(__file__).resolve().parents[1] / "config" / "simulator.yaml"


def config(**changes):
    values = yaml.safe_load(CONFIG.read_text())
    values["noise"] = {}
    values.update(changes)
    return values


@pytest.fixture(scope="module")
def square():
    return load_map("square")


@pytest.fixture
def sim(square):
    simulator = Simulator(square, config())
    yield simulator
    simulator.close()


def fly(sim, seconds, command=None):
    for _ in range(int(round(seconds / sim.dt))):
        if command is not None:
            sim.firmware.command(command)
        sim.step()


def hovering(sim):
    sim.firmware.takeoff()
    fly(sim, 5.0)
    assert sim.state == DroneState.HOVERING
    return sim


def test_starts_landed_at_the_start_pose(sim, square):
    truth = sim.truth()
    np.testing.assert_allclose(truth.position, square.start_pose[:3], atol=1e-6)
    assert truth.rpy[2] == pytest.approx(square.start_pose[3])
    fields = sim.navdata_fields(sim.sensors())
    assert fields["state"] == DroneState.LANDED and fields["altd"] == 0
    assert fields["rotZ"] == pytest.approx(0.0)             # the heading counts from the start pose
    assert fields["az"] == pytest.approx(1.0, abs=1e-3)   # 1 g at rest


def test_takeoff_reaches_hover_height(sim):
    hovering(sim)
    fields = sim.navdata_fields(sim.sensors())
    assert fields["state"] == DroneState.HOVERING
    assert fields["altd"] == pytest.approx(1000, abs=60)
    assert fields["motor1"] > 0


def test_forward_moves_along_the_heading(sim, square):
    hovering(sim)
    fly(sim, 1.5, Command(forward=0.5))
    truth = sim.truth()
    fields = sim.navdata_fields(sim.sensors())
    assert sim.state == DroneState.FLYING
    assert fields["vx"] > 300 and abs(fields["vy"]) < 20      # mm/s, in the heading frame
    assert truth.position[1] > square.start_pose[1] + 0.3       # the start heading is +y
    assert abs(truth.position[0] - square.start_pose[0]) < 0.02
    assert fields["rotY"] > 0                                   # nose down


def test_yaw_command_turns_counter_clockwise(sim):
    hovering(sim)
    before = sim.truth().rpy[2]
    fly(sim, 0.5, Command(yaw=0.5))
    assert sim.truth().rpy[2] > before + 0.2
    assert sim.truth().angular_velocity[2] > 0


def test_hover_stops_the_drone(sim):
    hovering(sim)
    fly(sim, 1.0, Command(forward=1.0))
    fly(sim, 4.0)
    assert np.linalg.norm(sim.truth().velocity) < 0.05


def test_land_brings_it_to_the_floor(sim):
    hovering(sim)
    sim.firmware.land()
    fly(sim, 4.0)
    assert sim.state == DroneState.LANDED
    assert sim.truth().position[2] == pytest.approx(0.0, abs=0.01)


def test_walls_stop_the_drone(sim, square):
    hovering(sim)
    fly(sim, 6.0, Command(forward=1.0))                          # toward the wall at y = 5
    assert sim.truth().position[1] < 5.0 - 0.2
    assert sim.truth().position[1] > 4.0


def test_emergency_cuts_the_motors(sim):
    hovering(sim)
    sim.firmware.reset()
    fly(sim, 1.0)
    assert sim.state == DroneState.EMERGENCY
    assert sim.truth().position[2] == pytest.approx(0.0, abs=0.02)


def test_battery_drains_only_when_asked(square):
    values = config()
    values["battery"] = {"drain": True, "flight_minutes": 0.05}   # 3 s of flight
    simulator = Simulator(square, values)
    simulator.firmware.takeoff()
    fly(simulator, 8.0)
    assert simulator.battery == 0.0 and simulator.state == DroneState.LANDED  # empty: it landed by itself
    simulator.close()
    values["battery"]["drain"] = False
    simulator = Simulator(square, values)
    simulator.firmware.takeoff()
    fly(simulator, 4.0)
    assert simulator.battery == 100.0
    simulator.close()


def test_world_heading_reference(square):
    simulator = Simulator(square, config(heading_reference="world"))
    assert simulator.navdata_fields(simulator.sensors())["rotZ"] == pytest.approx(90.0)
    simulator.close()
    with pytest.raises(ValueError, match="heading_reference"):
        Simulator(square, config(heading_reference="north"))


def test_noise_is_seeded_and_zero_noise_is_exact(square):
    noisy = config(noise={"velocity": {"sigma": 0.1}, "yaw": {"drift": 0.01}})
    readings = []
    for _ in range(2):
        simulator = Simulator(square, noisy)
        fly(simulator, 0.1)
        readings.append(simulator.sensors()["heading_velocity"])
        simulator.close()
    np.testing.assert_array_equal(readings[0], readings[1])
    assert np.abs(readings[0]).max() > 0.01
    with pytest.raises(ValueError, match="unknown noise"):
        Simulator(square, config(noise={"speed": {"sigma": 1}}))
    with pytest.raises(ValueError, match=r"noise channel velocity: unknown parameter\(s\) sigm"):
        Simulator(square, config(noise={"velocity": {"sigm": 1}}))


def test_the_seed_fixes_the_noise_and_another_seed_changes_it(square):
    """A campaign's flown replicate sets the simulator's seed (the mission's seed argument): the same seed
    twice gives the same sensor noise, two seeds different noise."""
    def readings(seed):
        simulator = Simulator(square, config(noise={"velocity": {"sigma": 0.1}}, seed=seed))
        fly(simulator, 0.1)
        values = np.array(simulator.sensors()["heading_velocity"], dtype=float)
        simulator.close()
        return values

    np.testing.assert_array_equal(readings(7), readings(7))
    assert np.abs(readings(7) - readings(8)).max() > 1e-3


def test_a_bias_with_a_correlation_time_stays_bounded():
    """Over 25 simulated minutes in 50 ms steps, 200 seeded channels: the Gauss-Markov bias settles at
    drift * sqrt(tau / 2) (0.021 m/s for the shipped velocity), the pure random walk goes on growing
    as drift * sqrt(t) (0.116 m/s); each within 15 % of its law."""
    rng = np.random.default_rng(11)
    bounded = NoisyChannel(drift=0.003, size=200, correlation_time=100.0)
    walk = NoisyChannel(drift=0.003, size=200)
    for _ in range(int(1500 / 0.05)):
        bounded.apply(np.zeros(200), 0.05, rng)
        walk.apply(np.zeros(200), 0.05, rng)
    assert np.std(bounded.bias) == pytest.approx(0.003 * np.sqrt(50.0), rel=0.15)
    assert np.std(walk.bias) == pytest.approx(0.003 * np.sqrt(1500.0), rel=0.15)
    with pytest.raises(ValueError, match="must be >= 0"):
        NoisyChannel(drift=0.1, correlation_time=-1.0)


def code_corners(sim, marker, camera="bottom"):
    """Pinhole projection [px] of a code's four corners into the camera."""
    mounted = sim.cameras[camera]
    truth = sim.truth()
    eye, rotation = mounted.pose_in_world(truth.position, truth.rotation)
    half = marker.size / 2
    corners = np.array(marker.position) + np.array([[-half, -half, 0], [half, -half, 0], [half, half, 0], [-half, half, 0]])
    optical = (corners - eye) @ rotation
    pixels = optical[:, :2] / optical[:, 2:] @ np.diag([mounted.calibration.K[0, 0], mounted.calibration.K[1, 1]])
    return pixels + mounted.calibration.K[:2, 2]


@pytest.mark.parametrize("renderer", ["planar", "pybullet"])
def test_bottom_camera_shows_a_code_zbar_reads(square, renderer):
    values = config()
    values["cameras"]["bottom"]["renderer"] = renderer
    simulator = Simulator(square, values)
    marker = square.qr_markers[40]
    simulator.place([marker.position[0], marker.position[1], 1.2], yaw=0.3)
    image = simulator.render("bottom")
    assert image.shape == (240, 320, 3) and image.dtype == np.uint8
    decoded = {d.data.decode(): d for d in pyzbar.decode(image[:, :, 0])}
    assert marker.payload in decoded
    found = np.array([(point.x, point.y) for point in decoded[marker.payload].polygon], dtype=float)
    expected = code_corners(simulator, marker)
    # zbar's polygon is the code's outline, inside the quiet zone; compare the centres and sizes
    np.testing.assert_allclose(found.mean(axis=0), expected.mean(axis=0), atol=2.0)
    simulator.close()


def test_front_camera_sees_a_wall(sim):
    hovering(sim)
    image = sim.render("front")
    assert image.shape == (360, 640, 3)
    assert image[180, 320, 0] > 150                          # a light wall ahead, not the sky


def test_periodic_and_camera_selection():
    schedule = Periodic(10.0)
    fired = [t for t in np.arange(0, 1.0, 0.005) if schedule.due(t)]
    assert len(fired) == 10
    selection = CameraSelection("front")
    assert selection.toggle() == "bottom" and selection.select(0) == "front"
    with pytest.raises(ValueError, match="channel"):
        selection.select(2)


def test_bad_calibration_and_renderer_are_refused(tmp_path, square):
    broken = tmp_path / "bottom.yaml"
    broken.write_text("image_width: 320\n")
    with pytest.raises(CalibrationError, match="bottom.yaml"):
        Calibration.from_file(broken)
    with pytest.raises(CalibrationError):
        Simulator(square, config(), calibration_dir=tmp_path)
    values = config()
    values["cameras"]["front"]["renderer"] = "opengl"
    with pytest.raises(ValueError, match="renderer"):
        Simulator(square, values)


def test_missing_map_is_a_clear_error():
    with pytest.raises(MapFileError, match="no_such_room"):
        load_map("no_such_room")


def test_the_drivers_last_command_holds_until_the_link_drops(sim, square):
    """As ardrone_autonomy: the last /cmd_vel is resent, so a silent commander leaves the drone flying
    it (flight_guard's job); with the link down the firmware's watchdog hovers the drone."""
    hovering(sim)
    sim.driver_command = Command(forward=0.3)
    fly(sim, 2.0)
    assert sim.state == DroneState.FLYING and np.linalg.norm(sim.truth().velocity[:2]) > 0.3
    sim.link_up = False
    fly(sim, 4.0)
    assert sim.state == DroneState.HOVERING and np.linalg.norm(sim.truth().velocity) < 0.05


def test_hidden_codes_leave_a_bare_floor(sim, square):
    hovering(sim)
    assert pyzbar.decode(sim.render("bottom"))
    sim.codes_hidden = True
    assert not pyzbar.decode(sim.render("bottom"))
    sim.codes_hidden = False
    assert pyzbar.decode(sim.render("bottom"))


@pytest.fixture
def office_sim():
    office = load_map("office")
    simulator = Simulator(office, config())
    yield simulator
    simulator.close()


def test_a_pillar_stops_the_drone_and_a_table_lifts_its_sonar(office_sim):
    """The office's pillar A (x 2.0-2.6, y 2.0-2.6) is a body the drone stops at; over the table
    (top at 0.75 m) altd reads the distance to its top and the firmware, holding its sonar height,
    climbs as a real AR.Drone does."""
    sim = hovering(office_sim)
    sim.place([1.0, 2.3, 1.0], 0.0)  # facing +x, the pillar 1 m ahead
    fly(sim, 6.0, Command(forward=1.0))
    x = sim.truth().position[0]
    assert 1.5 < x < 2.0 - 0.2, x
    sim.place([6.1, 2.4, 1.5], 0.0)  # north of the table, then over it
    fly(sim, 2.0)
    altitude = sim.navdata_fields(sim.sensors())["altd"]
    assert altitude == pytest.approx(1500, abs=60)
    sim.place([6.1, 1.3, 1.5], 0.0)
    assert sim.navdata_fields(sim.sensors())["altd"] == pytest.approx(750, abs=60)
    fly(sim, 6.0)  # hovering on the sonar: up to 0.75 m over the top again
    assert sim.truth().position[2] == pytest.approx(1.5 + 0.75, abs=0.1)


def test_a_timed_link_drop_ends_at_its_simulated_second(square):
    simulator = Simulator(square, config())
    try:
        fly(simulator, 0.5)
        simulator.drop_link(2.0)
        assert not simulator.link_up
        fly(simulator, 1.99)
        assert not simulator.link_up
        fly(simulator, 0.02)
        assert simulator.link_up and simulator.link_back_at is None
        with pytest.raises(ValueError, match="a link drop lasts a positive time"):
            simulator.drop_link(0.0)
    finally:
        simulator.close()


def test_the_forward_sonar_reads_the_nearest_surface_in_its_cone(sim, office_sim):
    half_angle, reach = np.radians(15.0), 3.0
    sim.place([2.5, 3.0, 1.5], np.pi / 2)  # facing the square's wall y = 5 from 2 m (the mount 0.27 m ahead)
    assert sim.front_sonar_reading(half_angle, reach) == pytest.approx(2.0 - 0.27, abs=1e-3)
    sim.place([2.5, 1.0, 1.5], np.pi / 2)  # 4 m off: nothing within its 3 m
    assert sim.front_sonar_reading(half_angle, reach) == np.inf
    sim.place([2.5, 5.0 - 0.27 - 0.01, 1.5], np.pi / 2)  # 1 cm off the wall: closer than its min_range
    assert sim.front_sonar_reading(half_angle, reach) == pytest.approx(0.03)
    # the office's pillar A (x 2.0-2.6, y 2.0-2.6) stands between the sonar and the wall y = 0
    office_sim.place([2.3, 3.5, 1.5], -np.pi / 2)
    assert office_sim.front_sonar_reading(half_angle, reach) == pytest.approx(3.5 - 2.6 - 0.27, abs=1e-3)
