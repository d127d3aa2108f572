"""The flown mission's cycle with fakes for the drone (no ROS): success, abort, time-out, take-off
failure, a server that is gone, a view that sees nothing; one seen set, mirrored."""
import numpy as np
import pytest

from dron_path import settings
from dron_path.control.outcome import GoalOutcome
from dron_path.coverage.coverage import Coverage
from dron_path.coverage.recommend import clip_pose
from dron_path.mission.flown import FlownMission, MissionError
from dron_path.mission.ideal_flight import fly_ideally
from dron_path.planning.optimization import Proposal
from dron_path.world.maps import load_map


@pytest.fixture(scope="module")
def square():
    return load_map("square")


def config():
    values = settings.load("coverage.yaml")
    values["optimizer"]["maxiter"] = 40  # a few hundred evaluations a cycle: quick, still a plan
    return values


class FakeDrone:
    """Flies every goal to its last pose (``reach``) or stays put, and ends it with ``outcome``."""

    def __init__(self, start, outcome=GoalOutcome.SUCCEEDED, reach=True, located=True):
        self.pose = np.asarray(start, float)
        self.outcome, self.reach, self.located = outcome, reach, located
        self.goals, self.mirrored = [], []

    def fly(self, poses):
        self.goals.append(np.asarray(poses))
        if self.reach:
            self.pose = np.asarray(poses[-1], float)
        return self.outcome, "the fake says so"

    def where(self):
        return self.pose.copy() if self.located else None


def mission(coverage_map, drone, method="Powell"):
    return FlownMission(Coverage(coverage_map), method, config(), fly=drone.fly, where=drone.where,
                        mirror=drone.mirrored.append, clock=lambda: 12.5)


def test_reached_goals_mark_the_one_seen_set_and_its_mirror(square):
    drone = FakeDrone([2.5, 2.5, 1.0, 0.0])
    flown = mission(square, drone)
    for _ in range(3):
        cycle = flown.step()
        assert cycle.outcome == "succeeded" and cycle.new_points > 0
        np.testing.assert_allclose(cycle.reached, drone.pose, atol=1e-9)
        np.testing.assert_array_equal(flown.planning.seen, flown.coverage.seen)  # the planning copy follows
    assert len(drone.mirrored) == 3 and flown.log.summary()["failed_goals"] == 0
    # every goal ends inside the flight bounds
    for goal in drone.goals:
        assert np.all(goal[:, :3] >= flown.flight_bounds[:3, 0] - 1e-9)
        assert np.all(goal[:, :3] <= flown.flight_bounds[:3, 1] + 1e-9)
    assert flown.coverage.fraction == pytest.approx(np.mean(flown.coverage.seen))


def test_the_first_cycle_planned_on_the_ground_is_the_one_flown(square):
    """plan_ahead asks the method once, before the take-off; the first step flies that proposal and
    the next ones ask the method again."""
    drone = FakeDrone([2.5, 2.5, 1.0, 0.0])
    flown = mission(square, drone, method="setcover")
    asked = []
    propose = flown.method.propose
    flown.method.propose = lambda: asked.append(1) or propose()
    flown.plan_ahead()
    flown.plan_ahead()                                  # planned once, however often it is called
    assert len(asked) == 1 and not drone.goals
    first = flown.step()
    assert len(asked) == 1 and first.kind == "setcover"
    np.testing.assert_allclose(drone.goals[0][-1], first.planned, atol=1e-9)
    flown.step()
    assert len(asked) == 2


@pytest.mark.parametrize("outcome", [GoalOutcome.TIME_LIMIT, GoalOutcome.TIMED_OUT, GoalOutcome.LOST])
def test_a_goal_that_fails_marks_from_where_the_drone_is(square, outcome):
    start = [2.5, 2.5, 1.0, 0.0]
    drone = FakeDrone(start, outcome=outcome, reach=False)
    cycle = mission(square, drone).step()
    assert cycle.outcome == f"{outcome.value} (the fake says so)"
    np.testing.assert_allclose(cycle.reached, start)
    assert cycle.new_points > 0  # the drone looked from where it stopped


def test_a_goal_given_up_for_a_silent_estimate_marks_nothing_and_is_no_stall(square):
    # the estimate of that moment is the last before the gap: the drone moved on unmeasured
    drone = FakeDrone([2.5, 2.5, 1.0, 0.0], outcome=GoalOutcome.ODOMETRY_SILENT, reach=False)
    flown = mission(square, drone)
    for _ in range(4):  # more blind cycles than recommend_after: none of them is a stall
        cycle = flown.step()
        assert cycle.outcome.startswith("odometry_silent") and cycle.new_points == 0
        assert np.all(np.isnan(cycle.reached)) and cycle.kind != "recommended"
    assert not flown.coverage.seen.any() and not drone.mirrored
    drone.outcome = GoalOutcome.SUCCEEDED  # the estimate is back: the next goal is marked
    assert flown.step().new_points > 0 and len(drone.mirrored) == 1
    summary = flown.log.summary()
    assert summary["failed_goals"] == 4 and np.isfinite(summary["path_m"])


def test_the_summary_leaves_unmarked_cycles_out_of_the_path_and_the_estimate_errors(square):
    drone = FakeDrone([2.5, 2.5, 1.0, 0.0])
    flown = FlownMission(Coverage(square), "greedy", config(), fly=drone.fly, where=drone.where,
                         truth=lambda: drone.pose + [0.1, 0, 0, 0], clock=lambda: 0.0)  # the estimate 0.1 m off
    flown.step()
    drone.located = False
    flown.step()  # no estimate: NaN reached, the truth known
    summary = flown.log.summary()
    assert np.isfinite(summary["path_m"]) and summary["path_m"] > 0
    assert summary["estimate_error_max_m"] == pytest.approx(0.1, abs=1e-3)


def test_an_ideal_flight_reaches_every_planned_pose_and_stops_at_the_target(square):
    log = fly_ideally(Coverage(square), "Powell", config(), target=0.3, max_cycles=40)
    assert log.cycles and log.cycles[-1].coverage >= 0.3 and len(log.cycles) < 40
    for cycle in log.cycles:
        assert cycle.outcome == "succeeded"
        np.testing.assert_allclose(cycle.reached, cycle.planned, atol=1e-9)


def test_a_drone_that_does_not_take_off_ends_the_mission(square):
    drone = FakeDrone([2.5, 0.5, 0.0, 1.57], outcome=GoalOutcome.TAKEOFF_FAILED, reach=False)
    flown = mission(square, drone)
    with pytest.raises(MissionError, match="cannot take off"):
        flown.step()
    assert not flown.coverage.seen.any() and not drone.mirrored and not flown.log.cycles


def test_a_server_that_is_gone_marks_nothing_without_an_estimate(square):
    drone = FakeDrone([2.5, 2.5, 1.0, 0.0], outcome=GoalOutcome.LOST, located=False)
    flown = mission(square, drone)
    cycle = flown.step()
    assert cycle.outcome.startswith("lost") and cycle.new_points == 0 and np.all(np.isnan(cycle.reached))
    assert not flown.coverage.seen.any() and not drone.mirrored


def test_a_view_that_sees_nothing_new_makes_powell_recommend(square):
    drone = FakeDrone([2.5, 2.5, 1.0, 0.0], reach=False)  # the drone never leaves its first view
    flown = mission(square, drone)
    first, second = flown.step(), flown.step()
    assert first.new_points > 0 and second.new_points == 0
    assert flown.step().kind == "recommended"  # a stalled cycle: §4.4.4's recommended start next


def test_goals_behind_a_wall_are_flown_as_a_route_around_it():
    corner = load_map("L")
    drone = FakeDrone(corner.start_pose + [0, 0, 1.0, 0])
    flown = mission(corner, drone, method="greedy")
    turned = 0
    for _ in range(15):
        here = drone.pose[:2].copy()
        flown.step()
        legs = np.vstack([here, drone.goals[-1][:, :2]])
        for start, end in zip(legs[:-1], legs[1:]):
            assert flown.free_space.segment_free(start, end), f"leg {start} -> {end} crosses a wall"
        turned += len(drone.goals[-1]) > 1
    assert turned > 0  # some goal was around the corner, flown as a route of several poses


def test_a_resumed_mission_goes_on_from_the_record(square, tmp_path):
    from dron_path.mission.log import read_record, resume_pose

    drone = FakeDrone([2.5, 2.5, 1.0, 0.0])
    first = mission(square, drone)
    first.log.sim_start = 2.5  # the clock reads 12.5: 10 s of simulated time
    for _ in range(4):
        first.step()
    first.log.write(tmp_path, plot=False)
    record = read_record(tmp_path)
    assert len(record.cycles) == 4 and record.sim_seconds == pytest.approx(10.0)
    assert first.log.summary()["ended"] == "interrupted"  # what a killed mission's record says
    np.testing.assert_allclose(resume_pose(tmp_path, square.start_pose)[[0, 1, 3]], drone.pose[[0, 1, 3]], atol=1e-4)

    again = mission(square, drone)
    again.resume(record)
    np.testing.assert_array_equal(again.coverage.seen, first.coverage.seen)  # the seen set rebuilt exactly
    np.testing.assert_array_equal(again.planning.seen, first.coverage.seen)
    cycle = again.step()
    assert cycle.cycle == 5 and len(again.log.cycles) == 5
    summary = again.log.summary()
    assert summary["cycles"] == 5 and summary["sim_seconds"] == pytest.approx(10.0)


def test_a_record_of_another_map_or_a_broken_one_is_refused_by_name(square, tmp_path):
    from dron_path.mission.log import MissionRecordError, read_record

    drone = FakeDrone([2.5, 2.5, 1.0, 0.0])
    first = mission(square, drone)
    for _ in range(2):
        first.step()
    first.log.write(tmp_path, plot=False)
    other = mission(load_map("H"), FakeDrone([1.0, 1.0, 1.0, 0.0]))
    with pytest.raises(ValueError, match="not a mission of this map"):
        other.resume(read_record(tmp_path))
    lines = (tmp_path / "cycles.csv").read_text().splitlines()
    (tmp_path / "cycles.csv").write_text("\n".join(lines[:2] + [lines[2].replace("succeeded,", "succeeded,x", 1)]))
    with pytest.raises(MissionRecordError, match=r"cycles.csv, line 3"):
        read_record(tmp_path)
    with pytest.raises(MissionRecordError, match="cannot read"):
        read_record(tmp_path / "nowhere")


LOW_BOX = """name: low_box
height: 2.0
rows: 10
spacing: 0.2
walls:
  - {from: [0, 0], to: [4.0, 0], corners: both}
  - {from: [4.0, 0], to: [4.0, 3.0], corners: none}
  - {from: [4.0, 3.0], to: [0, 3.0], corners: both}
  - {from: [0, 3.0], to: [0, 0], corners: none}
obstacles:
  - walls:
      - {from: [1.5, 1.0], to: [1.5, 2.0]}
      - {from: [1.5, 2.0], to: [2.5, 2.0]}
      - {from: [2.5, 2.0], to: [2.5, 1.0]}
      - {from: [2.5, 1.0], to: [1.5, 1.0]}
    height: 0.3
"""


def test_a_flown_mission_counts_what_its_flight_envelope_can_see(tmp_path):
    """A 0.3 m box 1-1.5 m from the walls: its faces' lowest row is seen from a pose near the floor,
    not from the flight bounds (0.5 m up and more, 0.3 m from the walls, with the planning cone).
    The mission counts the points its envelope sees, and covers all of them."""
    path = tmp_path / "low_box.yaml"
    path.write_text(LOW_BOX)
    room = load_map(path)
    anywhere = Coverage(room).coverable
    drone = FakeDrone(room.start_pose + [0, 0, 1.0, 0])
    flown = mission(room, drone, method="greedy")
    envelope = flown.coverage.coverable
    floor_row = (room.points[:, 2] < 0.05) & (np.abs(room.points[:, 0] - 2.0) < 0.6) \
        & (np.abs(room.points[:, 1] - 1.5) < 0.6)  # the box's faces at the floor
    assert floor_row.any() and anywhere[floor_row].all() and not envelope[floor_row].any()
    assert flown.log.coverable_points == np.count_nonzero(envelope) < np.count_nonzero(anywhere)
    for _ in range(200):
        if flown.step() is None or flown.coverage.fraction >= 1.0:
            break
    assert flown.coverage.fraction == 1.0


def test_a_proposals_via_poses_are_passed_and_the_corners_around_walls_stopped_at():
    """A proposal with via poses is one goal: each via pose passed at its speed, the corners of
    the routes around the L's walls and the last pose stopped at (None)."""
    flights = []

    class Fly:
        def __init__(self, start):
            self.pose = np.asarray(start, float)

        def fly(self, poses, pass_speeds=None):
            flights.append((np.asarray(poses), pass_speeds))
            self.pose = np.asarray(poses[-1], float)
            return GoalOutcome.SUCCEEDED, "flown"

    room = load_map("L")
    drone = Fly(room.start_pose)
    flown = FlownMission(Coverage(room), "greedy", config(), fly=drone.fly, where=lambda: drone.pose.copy())
    bounds = flown.flight_bounds
    via = np.array([[1.0, 1.0, 1.0, 0.0], [1.0, 4.0, 1.0, 0.0]])   # L's two arms: the second leg turns its corner
    goal = np.array([4.0, 1.0, 1.0, 0.0])
    poses, speeds = flown.route_through(clip_pose(via, bounds), clip_pose(goal, bounds), 0.5)
    assert len(poses) > 3 and speeds[-1] is None
    passed = [index for index, speed in enumerate(speeds) if speed is not None]
    assert len(passed) == 2 and all(speeds[i] == 0.5 for i in passed)
    np.testing.assert_allclose(poses[passed], clip_pose(via, bounds), atol=0.05)
    # the proposal flies as that goal
    flown.method.propose = lambda: Proposal(goal, goal, "test", 1, via=via, pass_speed=0.5)
    flown.step()
    assert flights and flights[-1][1] is not None and sum(s is not None for s in flights[-1][1]) == 2
