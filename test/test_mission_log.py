"""The mission record (dron_path.mission.log) and the pieces the optimizer node adds to the core."""
import csv

import numpy as np
import pytest

from dron_path.coverage.coverage import Coverage
from dron_path.coverage.sonar import SonarCone
from dron_path.mission.log import MissionCycle, MissionLog
from dron_path.planning.optimization import PoseOptimization
from dron_path.world.maps import load_map


def test_summary_and_files(tmp_path):
    log = MissionLog("square", "Powell", np.array([2.5, 0.5, 0.0, 0.0]), sim_start=10.0)
    for index, (x, coverage) in enumerate([(2.5, 0.3), (3.5, 0.6), (4.5, 1.0)]):
        log.add(MissionCycle(index + 1, "cardinal", "succeeded", np.array([x, 0.5, 0.0, 0.0]),
                             np.array([x, 0.5, 0.0, 0.0]), np.full(4, np.nan), 100, coverage, 20.0 + 10 * index))
    summary = log.summary()
    assert summary["cycles"] == 3 and summary["coverage"] == 1.0
    assert (summary["cycles_to_25"], summary["cycles_to_50"], summary["cycles_to_100"]) == (1, 2, 3)
    assert summary["path_m"] == pytest.approx(2.0) and summary["path_truth_m"] is None
    assert summary["estimate_error_median_m"] is None  # no ground truth, no localization error
    assert summary["sim_seconds"] == 30.0 and summary["failed_goals"] == 0
    # wall time ends with the last cycle too, however long after it the summary is written
    assert summary["wall_seconds"] == pytest.approx(log.wall_end - log.wall_start, abs=0.1)
    folder = log.write(tmp_path / "run")
    rows = list(csv.DictReader(open(folder / "cycles.csv")))
    assert len(rows) == 3 and rows[1]["reached_x"] == "3.5" and rows[0]["truth_x"] == "nan"
    assert (folder / "coverage.png").stat().st_size > 0 and (folder / "summary.csv").exists()
    # the per-cycle rewrite skips the plot and keeps the rows
    log.add(MissionCycle(4, "recommended", "aborted (time limit)", np.zeros(4), np.zeros(4), np.zeros(4), 0, 1.0, 60.0))
    log.write(tmp_path / "quick", plot=False)
    assert log.summary()["estimate_error_max_m"] == 0.0  # cycle 4's truth is its estimate
    assert len(list(csv.DictReader(open(tmp_path / "quick" / "cycles.csv")))) == 4
    assert not (tmp_path / "quick" / "coverage.png").exists()


def test_shrunk_cone_sees_a_subset():
    cone = SonarCone()
    small = cone.shrunk(0.25, np.radians(5))
    assert small.range == pytest.approx(2.75) and small.half_angle == pytest.approx(np.radians(10))
    square = load_map("square")
    full, planning = Coverage(square, cone), Coverage(square, small)
    pose = np.array([2.5, 2.5, 1.5, 0.0])
    assert 0 < planning.new_points(pose) < full.new_points(pose)
    full.mark(pose)
    planning.assign_seen(full.seen)
    assert planning.new_points(pose) == 0 and planning.fraction == full.fraction
    with pytest.raises(ValueError):
        cone.shrunk(3.0)


def test_propose_and_observe_split_a_cycle():
    coverage = Coverage(load_map("square"))
    optimization = PoseOptimization(coverage, "Powell", maxiter=50)
    proposal = optimization.propose()
    assert proposal.kind == "cardinal" and proposal.evaluations > 0
    assert coverage.fraction == 0.0                                            # nothing marked yet
    optimization.observe(0)                                                    # a stalled cycle ...
    assert optimization.next_start()[1] == "recommended"                        # ... recommends next


def test_estimate_errors_against_ground_truth():
    log = MissionLog("square", "setcover", np.zeros(4))
    for index, error in enumerate([0.1, 0.2, 0.4]):
        reached = np.array([1.0, 1.0, 1.0, 0.0])
        log.add(MissionCycle(index + 1, "setcover", "succeeded", reached, reached, reached + [0.0, error, 0.0, 0.5],
                             10, 0.1 * (index + 1), 10.0 * index))
    log.add(MissionCycle(4, "setcover", "succeeded", np.ones(4), np.ones(4), np.full(4, np.nan), 0, 0.5, 40.0))
    summary = log.summary()  # the cycle without truth is left out; yaw does not count
    assert summary["estimate_error_median_m"] == pytest.approx(0.2)
    assert summary["estimate_error_max_m"] == pytest.approx(0.4)
    assert 0.2 < summary["estimate_error_p95_m"] < 0.4
    assert summary["reading_error_p95_m"] is None  # at_pose: no readings


def test_reading_errors_are_taken_at_the_readings_marked_from():
    """With continuous sensing the estimate's error at the readings (the passes), not at the stops."""
    log = MissionLog("square", "setcover", np.zeros(4))
    readings = np.zeros((20, 4))
    truth = readings + np.c_[np.zeros(20), np.linspace(0.0, 0.5, 20), np.zeros(20), np.full(20, 0.3)]
    stop = np.array([0.0, 0.0, 1.0, 0.0])
    log.add(MissionCycle(1, "setcover", "succeeded", stop, stop, stop, 10, 0.5, 10.0), readings, truth)
    log.add(MissionCycle(2, "setcover", "succeeded", stop, stop, stop, 0, 0.5, 12.0), np.zeros((0, 4)), np.zeros((0, 4)))
    summary = log.summary()
    assert summary["estimate_error_max_m"] == 0.0  # the stops were exact
    assert summary["reading_error_max_m"] == pytest.approx(0.5)  # yaw does not count
    assert summary["reading_error_p95_m"] == pytest.approx(np.percentile(np.linspace(0.0, 0.5, 20), 95), abs=1e-3)
