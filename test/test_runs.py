"""Runs (dron_path.planning.runs): a tour's poses flown through without stopping with continuous
sensing, the sweep's stations and the set cover's poses (no roscore)."""
import math

import numpy as np
import pytest

from dron_path.coverage.coverage import Coverage
from dron_path.mission.flown import FlownMission
from dron_path.mission.ideal_flight import IdealFlight
from dron_path.planning.experiment import load_config
from dron_path.planning.planners import CoverFinish
from dron_path.planning.registry import find
from dron_path.planning.runs import RunSettings, run_ends
from dron_path.world.maps import load_map

SECTION = {"pass_speed": 0.65, "run_gap": 1.0, "run_turn": 90.0, "run_length": 20.0}


def test_a_tour_is_cut_into_runs_at_gaps_turns_and_length():
    line = np.array([[x, 0.5, 1.0, 0.0] for x in (0.0, 0.5, 1.0, 3.0, 3.5)])   # a 2 m gap after the third
    assert run_ends(line, gap=1.0, turn=math.pi / 2, length=20.0).tolist() == [2, 4]
    turned = line.copy()
    turned[4, 3] = math.pi                                                          # a U-turn before the last
    assert run_ends(turned, gap=5.0, turn=math.pi / 2, length=20.0).tolist() == [3, 4]
    assert run_ends(line, gap=5.0, turn=math.pi / 2, length=1.2).tolist() == [2, 4]  # 0.5 + 0.5 + 2 > 1.2
    assert run_ends(np.empty((0, 4)), 1.0, 1.0, 1.0).tolist() == []
    runs = RunSettings.from_section("setcover", SECTION)
    assert [run.tolist() for run in runs.split(line)] == [[0, 1, 2], [3, 4]]
    assert runs.split(np.empty((0, 4))) == []


@pytest.mark.parametrize("shift", [0.0, 2 * math.pi, -2 * math.pi])
def test_a_step_or_turn_on_its_limit_stays_in_the_run_whatever_the_last_bit(shift):
    """Grid poses sit exactly on the limits: 1.5 m as six 0.25 m steps from an offset grid, a 90 deg
    turn between 45 deg yaw sectors; the same poses with their yaws 2 pi round are one run too."""
    x = 0.1 + 0.25 * np.arange(0, 13, 6)                                       # 0.1, 1.6, 3.1
    yaws = np.array([0.0, math.pi / 4, 3 * math.pi / 4]) + shift              # turns of 45 and 90 deg
    tour = np.column_stack([x, np.full(3, 0.7), np.full(3, 1.3), yaws])
    assert run_ends(tour, gap=1.5, turn=math.radians(90.0), length=3.0).tolist() == [2]
    assert run_ends(tour, gap=1.5 - 1e-3, turn=math.radians(90.0), length=20.0).tolist() == [0, 1, 2]
    assert run_ends(tour, gap=1.5, turn=math.radians(89.9), length=20.0).tolist() == [1, 2]


def test_a_run_is_a_proposal_through_all_its_poses_but_the_last():
    runs = RunSettings.from_section("setcover", SECTION)
    poses = np.array([[0.0, 0.5, 1.0, 0.0], [0.5, 0.5, 1.0, 0.1], [1.0, 0.5, 1.0, 0.2]])
    proposal = runs.proposal(poses, "setcover")
    np.testing.assert_allclose(proposal.pose, poses[-1])
    np.testing.assert_allclose(proposal.via, poses[:-1])
    assert proposal.pass_speed == 0.65 and proposal.kind == "setcover" and proposal.evaluations == 3
    alone = runs.proposal(poses[:1], "setcover")                                  # a run of one pose: a stop
    assert alone.via is None and alone.pass_speed is None


@pytest.mark.parametrize("key", ["pass_speed", "run_gap", "run_turn", "run_length"])
def test_a_run_key_that_is_not_positive_is_refused_by_name(key):
    with pytest.raises(ValueError, match=f"setcover/{key} must be positive"):
        RunSettings.from_section("setcover", {**SECTION, key: 0.0})


def _setcover(sensing, runs=True):
    config = load_config()
    config["sensing"]["mode"] = sensing
    config["setcover"]["runs"] = runs
    return find("setcover").build(Coverage(load_map("square")), config), config


def test_the_set_cover_flies_runs_only_with_continuous_sensing_and_runs_on():
    # at_pose, or runs off: pose by pose (a plan of stops, as before), finished greedily
    assert _setcover("at_pose")[0].runs is None and _setcover("continuous", runs=False)[0].runs is None
    planner, config = _setcover("continuous")
    assert planner.runs == RunSettings.from_section("setcover", config["setcover"])
    run = planner.propose()
    assert len(run.via) >= 1 and run.pass_speed == config["setcover"]["pass_speed"]
    steps = np.linalg.norm(np.diff(np.vstack([run.via, run.pose])[:, :3], axis=0), axis=1)
    assert steps.max() <= config["setcover"]["run_gap"] + 1e-9
    # every pose of the plan is in one run, in tour order
    assert sum(len(r) for r in planner.queue) + len(run.via) + 1 == len(planner.plan.indices)


def test_what_the_runs_leave_is_covered_again_as_a_tour_in_runs():
    planner, config = _setcover("continuous")
    candidates = planner.candidates
    seen = candidates.coverable.copy()
    seen[np.flatnonzero(candidates.coverable)[::40]] = False      # every fortieth point still unseen
    here = planner.coverage.map.start_pose
    finish = CoverFinish(time_limit=10, yaw_weight=0.3, runs=planner.runs)
    assert isinstance(planner.finish, CoverFinish) and planner.finish.runs == planner.runs
    flown = []
    while (proposal := finish.propose(candidates, seen, here)) is not None:
        assert proposal.kind == "finish"
        poses = proposal.pose[None] if proposal.via is None else np.vstack([proposal.via, proposal.pose])
        for pose in poses:                                           # each pose flown sees what it was planned to
            index = int(np.flatnonzero(np.all(np.isclose(candidates.poses, pose), axis=1))[0])
            seen[candidates.sees(index)] = True
        flown.append(len(poses))
        here = proposal.pose
    assert np.all(seen[candidates.coverable])
    assert max(flown) > 1 and len(flown) < sum(flown)                # runs of several poses, fewer stops than poses


@pytest.mark.parametrize("name", ["square", "L"])
def test_the_set_cover_in_runs_sees_every_coverable_point_through_the_ideal_flight(name):
    config = load_config()
    config["sensing"]["mode"] = "continuous"
    coverage = Coverage(load_map(name))
    drone = IdealFlight.from_config(coverage.map.start_pose, config)
    mission = FlownMission(coverage, "setcover", config, fly=drone.fly, where=drone.where, clock=drone.clock,
                           sensed=drone.sensed)
    while not mission.done(1.0, 500):
        if mission.step() is None:
            break
    assert mission.coverage.fraction == 1.0, f"{name}: {100 * mission.coverage.fraction:.2f} %"
    kinds = {c.kind for c in mission.log.cycles}
    assert "setcover" in kinds and kinds <= {"setcover", "finish"}
