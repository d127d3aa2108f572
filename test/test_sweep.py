"""The sweep planner (method sweep): rings facing the surfaces, swept by the forward sonar between
the stops; offline through the ideal flight with continuous sensing."""
import math

import numpy as np
import pytest

from dron_path.coverage.coverage import Coverage
from dron_path.mission.flown import FlownMission
from dron_path.mission.ideal_flight import IdealFlight
from dron_path.planning.experiment import load_config
from dron_path.planning.registry import find
from dron_path.planning.sweep import SweepSettings, ring_heights, sweep_rings
from dron_path.world.maps import load_map


def test_ring_heights_bands_overlap_from_the_lowest_point_to_the_highest():
    z = np.linspace(0.0, 2.94, 50)
    heights = ring_heights(z, (0.0, 3.0), band_half=0.4, overlap=0.25)
    assert heights[0] - 0.4 <= 0.0 + 1e-9 and heights[-1] + 0.4 >= 2.94 - 1e-9
    assert np.all(np.diff(heights) <= 2 * 0.4 * 0.75 + 1e-9)  # each band shares a quarter with the next
    clipped = ring_heights(z, (0.5, 2.7), band_half=0.4, overlap=0.25)
    assert clipped.min() >= 0.5 and clipped.max() <= 2.7


@pytest.mark.parametrize("values, says", [({"standoffs": []}, "standoffs must be positive"),
                                          ({"standoffs": [1.0, -1.0]}, "standoffs must be positive"),
                                          ({"spacing": 0}, "spacing must be positive"),
                                          ({"overlap": 1.0}, "overlap must be in"),
                                          ({"pass_speed": 0.0}, "pass_speed must be positive"),
                                          ({"run_turn": -5}, "run_turn must be positive")])
def test_bad_sweep_settings_are_refused(values, says):
    with pytest.raises(ValueError, match=says):
        SweepSettings.from_dict(values)


def test_a_squares_stations_face_its_walls_from_inside_the_bounds():
    coverage = Coverage(load_map("square"))
    rings = sweep_rings(coverage, SweepSettings(), clearance=0.3)
    stations = np.vstack(rings)
    bounds = coverage.map.bounds
    assert np.all((stations[:, :3] >= bounds[:3, 0]) & (stations[:, :3] <= bounds[:3, 1]))
    assert coverage.map.surfaces.is_free(stations[:, :3], 0.3).all()
    # every station faces a wall square on, or a corner; the rings go bottom up
    quarter = np.mod(stations[:, 3], math.pi / 4)
    assert np.all(np.minimum(quarter, math.pi / 4 - quarter) < 1e-6)
    assert [ring[0, 2] for ring in rings] == sorted(ring[0, 2] for ring in rings)


def _fly_sweep(name):
    config = load_config()
    config["sensing"]["mode"] = "continuous"
    coverage = Coverage(load_map(name))
    drone = IdealFlight.from_config(coverage.map.start_pose, config)
    readings = []

    def sensed():
        poses = drone.sensed()
        readings.append(poses)
        return poses

    mission = FlownMission(coverage, "sweep", config, fly=drone.fly, where=drone.where, clock=drone.clock,
                           sensed=sensed)
    while not mission.done(1.0, 500):
        if mission.step() is None:
            break
    return mission, np.vstack(readings)


@pytest.mark.parametrize("name", ["square", "L", "H", "office"])
def test_the_sweep_sees_every_coverable_point_and_flies_through_no_surface(name):
    mission, readings = _fly_sweep(name)
    assert mission.coverage.fraction == 1.0, f"{name}: {100 * mission.coverage.fraction:.2f} %"
    surfaces = mission.coverage.map.surfaces
    # every reading (the ideal flight samples each route at the sonar's rate) lies in the room and
    # outside every obstacle: no route passes through a wall or an obstacle
    assert surfaces.is_free(readings[:, :3], 0.0).all() and surfaces.clear_of_obstacles(readings[:, :3]).all()
    kinds = {c.kind for c in mission.log.cycles}
    assert "sweep" in kinds and kinds <= {"sweep", "finish"}


def test_sweep_is_registered_and_reads_its_section():
    registration = find("sweep")
    assert "sweep" in registration.reads and registration.origin == "built-in"


def test_with_continuous_sensing_the_sweep_proposes_runs_passed_at_its_speed():
    config = load_config()
    coverage = Coverage(load_map("square"))
    stops = find("sweep").build(coverage, config).propose()
    assert stops.via is None and stops.pass_speed is None                 # at_pose: a station a cycle
    config["sensing"]["mode"] = "continuous"
    run = find("sweep").build(coverage, config).propose()
    assert len(run.via) > 1 and run.pass_speed == SweepSettings().pass_speed
    steps = np.linalg.norm(np.diff(np.vstack([run.via, run.pose])[:, :3], axis=0), axis=1)
    assert steps.max() <= SweepSettings().run_gap + 1e-9


def test_the_pass_speed_gives_every_point_two_readings_of_the_narrowest_cone():
    """The default pass speed is within half the cone's footprint at the nearest standoff per
    forward-sonar period: a point on the wall stays in the cone for two readings at least."""
    config = load_config()
    cone = Coverage.from_config(load_map("square"), config).cone
    footprint = 2 * min(SweepSettings().standoffs) * math.tan(cone.half_angle)
    assert SweepSettings().pass_speed <= footprint * config["ideal_flight"]["sonar_rate"] / 2
