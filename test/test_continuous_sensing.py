"""Continuous sensing (config/coverage.yaml sensing: continuous): the forward sonar's readings along
a flight mark the map, offline through the ideal flight; the record keeps them for a resume."""
import math

import numpy as np
import pytest
import yaml

from dron_path.angles import wrap_angle
from dron_path.coverage.coverage import Coverage
from dron_path.coverage.sonar import SonarCone
from dron_path.mission.flown import FlownMission
from dron_path.mission.ideal_flight import IdealFlight, fly_ideally, sample_route
from dron_path.mission.log import MissionRecordError, read_record
from dron_path.planning.experiment import load_config
from dron_path.world.maps import load_map

FACING_WALL_1 = -math.pi / 2  # wall 1 of the square lies along y = 0, its normal +y


def continuous(**optimizer):
    config = load_config()
    config["sensing"]["mode"] = "continuous"
    config["optimizer"].update(optimizer)
    return config


def test_a_route_is_sampled_at_the_sonars_rate_and_ends_on_its_last_pose():
    start = np.array([0.0, 0.0, 1.0, 0.0])
    route = np.array([[1.0, 0.0, 1.0, 0.0], [1.0, 0.0, 1.0, math.pi / 2]])
    stamps, poses, duration = sample_route(start, route, rate=10.0, speed=0.5, yaw_rate=0.5)
    # 1 m at 0.5 m/s, then a quarter turn at 0.5 rad/s: the longer of distance and turn per leg
    assert duration == pytest.approx(2.0 + math.pi)
    assert np.allclose(np.diff(stamps[:-1]), 0.1) and stamps[-1] == pytest.approx(duration)
    assert np.array_equal(poses[-1], route[-1])
    assert np.allclose(poses[9], [0.5, 0.0, 1.0, 0.0])  # 1 s out: half way along the first leg
    assert np.allclose(poses[24], [1.0, 0.0, 1.0, 0.25])  # 0.5 s into the turn
    # a turn goes the shorter way round: from 350 to 10 degrees through 0
    _, turning, _ = sample_route([0, 0, 1, math.radians(350)], [[0, 0, 1, math.radians(10)]], 10.0, 0.5, 0.5)
    assert np.all(np.abs(wrap_angle(turning[:, 3])) <= math.radians(10) + 1e-9)


def test_sample_route_refuses_a_pace_that_is_not_positive():
    with pytest.raises(ValueError, match="positive"):
        sample_route([0, 0, 1, 0], [[1, 0, 1, 0]], rate=0.0, speed=0.5, yaw_rate=0.5)


def _pass_along_wall_1(coverage, x_from=1.5, x_to=3.5, height=1.5, standoff=1.0):
    """The readings of a straight pass facing wall 1 at ``standoff``, and what they marked."""
    _, readings, _ = sample_route([x_from, standoff, height, FACING_WALL_1], [[x_to, standoff, height, FACING_WALL_1]],
                                  rate=10.0, speed=0.5, yaw_rate=0.5)
    newly, firsts = coverage.mark_readings(readings)
    return readings, newly, firsts


def test_a_pass_facing_a_wall_marks_the_band_its_cone_gives():
    coverage = Coverage(load_map("square"), SonarCone())
    _, newly, firsts = _pass_along_wall_1(coverage)
    points = coverage.map.points
    # by hand: 1 m off the wall the cone's 15 degree half-angle reaches tan(15) = 0.268 m up and down
    # the wall (slant 1.04 m, inside the 3 m range; incidence 15 degrees, inside 45), so the pass
    # sees the band |z - 1.5| <= 0.268 between x = 1.5 and 3.5; rows lie every 0.06 m, so the band
    # holds the rows 1.26 .. 1.74 (0.24 m off: inside by 0.028 m even between readings 5 cm apart)
    # and not 1.20 or 1.80 (0.30 m off)
    reach = math.tan(math.radians(15.0))
    on_wall_1 = np.abs(points[:, 1]) < 1e-9
    band = on_wall_1 & (np.abs(points[:, 2] - 1.5) <= 0.241) & (points[:, 0] >= 1.5 - 1e-9) & (points[:, 0] <= 3.5 + 1e-9)
    seen = np.zeros(len(points), dtype=bool)
    seen[newly] = True
    assert np.array_equal(seen & band, band)  # all the band
    assert not np.any(seen & ~on_wall_1)  # nothing off wall 1
    dx = points[:, 0] - np.clip(points[:, 0], 1.5, 3.5)
    assert np.all(np.hypot(dx, points[:, 2] - 1.5)[seen] <= reach + 1e-6)  # nothing outside the swept discs
    assert np.count_nonzero(band) == 21 * 9 and firsts.sum() == len(newly) and coverage.seen[newly].all()


def test_a_pass_marks_nothing_behind_an_obstacle(tmp_path):
    spec = yaml.safe_load(open(load_map("square").source))
    spec["name"] = "square_with_a_pillar"
    # a pillar 0.4 m wide between the pass (y = 1) and wall 1 (y = 0), at y 0.4 .. 0.6
    spec["obstacles"] = [{"walls": [{"from": [2.3, 0.4], "to": [2.3, 0.6]}, {"from": [2.3, 0.6], "to": [2.7, 0.6]},
                                    {"from": [2.7, 0.6], "to": [2.7, 0.4]}, {"from": [2.7, 0.4], "to": [2.3, 0.4]}]}]
    path = tmp_path / "pillar.yaml"
    path.write_text(yaml.safe_dump(spec))
    coverage = Coverage(load_map(str(path)), SonarCone())
    _, newly, _ = _pass_along_wall_1(coverage)
    points = coverage.map.points[newly]
    # by hand: a reading sees the wall point x = 2.5 only from x within 0.268 of it, and every such
    # line of sight crosses y = 0.5 at x in 2.37 .. 2.63, inside the pillar: the wall behind it stays unseen
    behind = (np.abs(points[:, 1]) < 1e-9) & (np.abs(points[:, 0] - 2.5) <= 0.05 + 1e-9)
    assert not behind.any()
    assert np.any(np.abs(points[:, 1] - 0.6) < 1e-9)  # the pillar's own face toward the pass is seen
    assert np.any((np.abs(points[:, 1]) < 1e-9) & (points[:, 0] < 2.0))  # and the wall beside it


def test_a_reading_inside_an_obstacle_marks_nothing(tmp_path):
    coverage = Coverage(load_map("office"), SonarCone())
    inside = np.array([[2.3, 2.3, 1.0, 0.0]])  # pillar A's middle
    newly, firsts = coverage.mark_readings(inside)
    assert len(newly) == 0 and firsts.tolist() == [-1]
    newly, firsts = coverage.mark_readings(np.empty((0, 4)))
    assert len(newly) == 0 and len(firsts) == 0


def test_continuous_needs_the_readings():
    with pytest.raises(ValueError, match="no sensed callable"):
        FlownMission(Coverage(load_map("square")), "Powell", continuous(), fly=None, where=lambda: None)
    config = load_config()
    config["sensing"]["mode"] = "sideways"
    with pytest.raises(ValueError, match="sensing/mode must be one of at_pose, continuous, got 'sideways'"):
        FlownMission(Coverage(load_map("square")), "Powell", config, fly=None, where=lambda: None)


def test_continuous_sensing_sees_more_per_cycle_than_at_pose_and_says_so():
    at_pose = fly_ideally(Coverage(load_map("square")), "greedy", load_config(), target=0.5, max_cycles=60)
    along = fly_ideally(Coverage(load_map("square")), "greedy", continuous(), target=0.5, max_cycles=60)
    assert along.summary()["sensing"] == "continuous" and at_pose.summary()["sensing"] == "at_pose"
    assert len(along.cycles) < len(at_pose.cycles)
    # the flight's own time: the ideal drone's pace, every cycle later than the one before
    times = [c.sim_time for c in along.cycles]
    assert times[0] > 0 and np.all(np.diff(times) > 0)


def test_a_continuous_record_resumes_from_its_readings(tmp_path):
    config = continuous()
    first = fly_ideally(Coverage(load_map("square")), "Powell", config, target=0.3, max_cycles=100)
    first.write(tmp_path, plot=False)
    record = read_record(tmp_path)
    assert record.sensing == "continuous" and set(record.readings) == {c.cycle for c in first.cycles}
    drone = IdealFlight.from_config(first.cycles[-1].reached, config)
    mission = FlownMission(Coverage(load_map("square")), "Powell", config, fly=drone.fly, where=drone.where,
                           clock=drone.clock, sensed=drone.sensed)
    mission.resume(record)
    assert mission.coverage.fraction == pytest.approx(first.cycles[-1].coverage, abs=1e-6)
    cycle = mission.step()
    assert cycle.cycle == len(first.cycles) + 1 and cycle.coverage >= first.cycles[-1].coverage
    # an at_pose mission refuses it: its poses would not mark the same points
    at_pose = FlownMission(Coverage(load_map("square")), "Powell", load_config(), fly=drone.fly, where=drone.where)
    with pytest.raises(ValueError, match="sensing continuous"):
        at_pose.resume(record)


def test_a_continuous_record_without_its_readings_is_refused(tmp_path):
    fly_ideally(Coverage(load_map("square")), "Powell", continuous(), target=0.05, max_cycles=5).write(tmp_path, plot=False)
    (tmp_path / "readings.csv").unlink()
    with pytest.raises(MissionRecordError, match="readings.csv: a continuous-sensing record needs its readings"):
        read_record(tmp_path)
    (tmp_path / "readings.csv").write_text("cycle,x,y,z,yaw\n99,1,1,1,0\n")
    with pytest.raises(MissionRecordError, match="line 2: cycle 99 is not one of"):
        read_record(tmp_path)


def test_the_bench_flies_continuous_sensing_and_refuses_it_without_a_flight(tmp_path, capsys):
    import csv

    from dron_path.bench import coverage as bench_coverage

    config = load_config()
    config["optimizer"].update(max_cycles=6, target=0.2)
    config_path = tmp_path / "coverage.yaml"
    config_path.write_text(yaml.safe_dump(config))
    with pytest.raises(SystemExit):
        bench_coverage.main(["--maps", "square", "--methods", "greedy", "--sensing", "continuous", "--out",
                             str(tmp_path)])
    assert "--sensing continuous marks the readings of a flight: take --flight ideal" in capsys.readouterr().err
    bench_coverage.main(["--maps", "square", "--methods", "greedy", "--config", str(config_path), "--out",
                         str(tmp_path), "--jobs", "1", "--occlusion", "on", "--flight", "ideal", "--sensing", "continuous"])
    printed = capsys.readouterr().out
    assert "sensing continuous" in printed and "sim [s]" in printed and "path [m]" in printed
    with open(tmp_path / "summary.csv") as stream:
        (row,) = list(csv.DictReader(stream))
    assert row["sensing"] == "continuous" and float(row["sim_seconds"]) > 0 and float(row["path_m"]) > 0
    from dron_path.bench.coverage import run_rows

    config["sensing"]["mode"] = "continuous"
    with pytest.raises(ValueError, match="take flight ideal"):
        run_rows("square", "greedy", config, flight="none")


def test_a_campaigns_offline_run_records_its_sensing_and_simulated_time(tmp_path):
    import json

    from dron_path.campaign import offline

    run = {"id": "swept", "group": "g", "kind": "offline", "map": "square", "method": "greedy", "replicate": 0,
           "seed": 1, "flight": "ideal", "sonar": "occluded",
           "config": {"sensing": {"mode": "continuous"}, "optimizer": {"target": 0.1}}}
    (tmp_path / "run.json").write_text(json.dumps({"run": run}))
    offline.execute(tmp_path)
    figures = json.loads((tmp_path / "figures.json").read_text())
    assert figures["sensing"] == "continuous" and figures["sim_seconds"] > 0 and figures["coverage"] >= 0.1


def _truthful_mission(config, offset, unknown_every=None):
    """An ideal flight whose ground truth at each reading is its pose moved ``offset`` [m] in x
    (with ``unknown_every`` k, every k-th reading's truth NaN: none came near its stamp)."""
    coverage = Coverage(load_map("square"))
    drone = IdealFlight.from_config(coverage.map.start_pose, config)
    taken = []

    def sensed():
        taken.append(drone.sensed())
        return taken[-1]

    def sensed_truth():
        truth = taken.pop() + np.array([offset, 0.0, 0.0, 0.0]) if taken else np.empty((0, 4))
        if unknown_every:
            truth[::unknown_every] = np.nan
        return truth

    mission = FlownMission(coverage, "Powell", config, fly=drone.fly, where=drone.where, clock=drone.clock,
                           truth=lambda: drone.where() + np.array([offset, 0, 0, 0]), sensed=sensed,
                           sensed_truth=sensed_truth)
    return mission, drone


def test_the_coverage_is_also_marked_from_the_ground_truth_and_resumed_with_it(tmp_path):
    config = continuous(maxiter=40)
    exact, _ = _truthful_mission(config, 0.0)
    off, _ = _truthful_mission(config, 0.4)
    for mission in (exact, off):
        for _ in range(3):
            mission.step()
    # a true pose the estimate's: the truth saw what was marked; 0.4 m off: it saw other points
    assert exact.log.summary()["coverage_truth"] == pytest.approx(exact.coverage.fraction, abs=1e-6)
    assert off.log.summary()["coverage_truth"] != pytest.approx(off.coverage.fraction, abs=1e-3)
    off.log.write(tmp_path, plot=False)
    record = read_record(tmp_path)
    assert set(record.readings_truth) == set(record.readings)
    again, _ = _truthful_mission(config, 0.4)
    again.resume(record)
    assert again.log.coverage_truth == pytest.approx(off.log.coverage_truth, abs=1e-4)
    # a record without the readings' truth: coverage_truth unknown from then on, not undercounted
    (tmp_path / "readings_truth.csv").unlink()
    blind, _ = _truthful_mission(config, 0.4)
    blind.resume(read_record(tmp_path))
    blind.step()
    assert blind.log.summary()["coverage_truth"] is None


def test_without_a_ground_truth_there_is_no_coverage_truth():
    config = continuous(maxiter=40)
    coverage = Coverage(load_map("square"))
    drone = IdealFlight.from_config(coverage.map.start_pose, config)
    mission = FlownMission(coverage, "Powell", config, fly=drone.fly, where=drone.where, clock=drone.clock,
                           sensed=drone.sensed, sensed_truth=lambda: None)
    mission.step()
    assert mission.log.summary()["coverage_truth"] is None
    at_pose_config = dict(load_config(), optimizer=dict(load_config()["optimizer"], maxiter=40))
    at_pose = FlownMission(Coverage(load_map("square")), "Powell", at_pose_config, fly=drone.fly, where=drone.where,
                           clock=drone.clock)
    at_pose.step()
    assert at_pose.log.summary()["coverage_truth"] is None
    # at_pose with a truth: marked from the true pose at each cycle's end
    drone = IdealFlight.from_config(coverage.map.start_pose, config)
    truthful = FlownMission(Coverage(load_map("square")), "Powell", at_pose_config, fly=drone.fly, where=drone.where,
                            clock=drone.clock, truth=drone.where)
    truthful.step()
    assert truthful.log.summary()["coverage_truth"] == pytest.approx(truthful.coverage.fraction, abs=1e-6)


def test_a_reading_with_no_truth_near_it_is_left_out_of_the_truths_marks_and_errors(tmp_path):
    """ReadingPoses gives a NaN truth row for a reading no ground truth came near: the truth's copy
    marks the others, the summary's reading error leaves it out, and a resume reads it back."""
    config = continuous(maxiter=40)
    mission, _ = _truthful_mission(config, 0.0, unknown_every=2)
    for _ in range(3):
        mission.step()
    summary = mission.log.summary()
    assert 0 < summary["coverage_truth"] <= mission.coverage.fraction + 1e-9
    assert summary["reading_error_max_m"] == pytest.approx(0.0, abs=1e-9)  # the known ones: exact
    mission.log.write(tmp_path, plot=False)
    again, _ = _truthful_mission(config, 0.0)
    again.resume(read_record(tmp_path))
    assert again.log.coverage_truth == pytest.approx(mission.log.coverage_truth, abs=1e-6)
