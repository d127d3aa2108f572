"""Candidate sets, the greedy and set-cover planners, the LP bound and the tour (no roscore)."""
import numpy as np
import pytest

from dron_path.coverage.candidates import CandidateGrid, CandidateSet, grid_poses
from dron_path.coverage.coverage import Coverage
from dron_path.coverage.sonar import sonar_cone_visible
from dron_path.planning.experiment import load_config, make_method
from dron_path.planning.planners import (
    MAX_TRIES,
    CoverFinish,
    GreedyPlanner,
    LazyGreedy,
    SetCoverPlanner,
    greedy_cover,
    plan_set_cover,
    prune_redundant,
    set_cover_lp,
)
from dron_path.planning.tour import leg_costs, path_length, tour_order
from dron_path.world.maps import load_map

SMALL_GRID = CandidateGrid.from_dict({"spacing": 0.5, "clearance": 0.3, "z_levels": [0.6, 1.4], "yaw_steps": 8})


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    path = tmp_path_factory.mktemp("maps") / "small.yaml"
    path.write_text("name: small\nheight: 2.0\nrows: 10\nspacing: 0.2\nwalls:\n"
                    "  - {from: [0, 0], to: [2.4, 0], corners: both}\n  - {from: [2.4, 0], to: [2.4, 2.0], corners: none}\n"
                    "  - {from: [2.4, 2.0], to: [0, 2.0], corners: both}\n  - {from: [0, 2.0], to: [0, 0], corners: none}\n")
    return load_map(path)


@pytest.fixture(scope="module")
def candidates(small_map):
    return CandidateSet(Coverage(small_map), SMALL_GRID)


def test_grid_candidates_stay_inside_and_clear_of_walls(small_map):
    poses = grid_poses(small_map, SMALL_GRID)
    assert len(poses) and np.all(poses[:, 0] >= 0.3) and np.all(poses[:, 0] <= 2.1)
    assert set(np.round(poses[:, 2], 6)) == {0.6, 1.4}
    assert len(np.unique(np.round(poses[:, 3], 6))) == 8


def test_every_point_is_coverable_and_visibility_matches_the_sonar(small_map, candidates):
    assert candidates.coverable.all()  # facing poses fill what the grid misses
    cone = Coverage(small_map).cone
    for index in (0, len(candidates) // 2, len(candidates) - 1):
        visible = np.flatnonzero(sonar_cone_visible(small_map.points, small_map.normals, candidates.poses[index], cone))
        np.testing.assert_array_equal(np.sort(candidates.sees(index)), visible)


def test_lazy_greedy_pick_equals_brute_force(small_map, candidates):
    rng = np.random.default_rng(3)
    seen = rng.random(len(small_map)) < 0.3
    greedy = LazyGreedy(candidates, np.zeros(len(small_map), dtype=bool))
    for _ in range(5):
        index, gain, _ = greedy.pick(seen)
        gains = candidates.gains(seen)
        assert index == int(np.argmax(gains)) and gain == gains.max()
        seen[candidates.sees(index)] = True


def test_a_view_that_saw_less_than_planned_is_offered_again_a_few_times(small_map, candidates):
    """Flown, a view may miss what it was planned for (the pose is reached within a tolerance): once
    every gaining candidate was taken, each is offered again, MAX_TRIES times in all, then none."""
    left = candidates.sees(0)[0]  # the one point left unseen, which no flight of a view marks
    seen = np.ones(len(small_map), dtype=bool)
    seen[left] = False
    greedy = LazyGreedy(candidates, seen)
    offered = []
    while (picked := greedy.pick(seen)[0]) is not None:
        offered.append(picked)  # flown, and its point still not seen
        assert len(offered) <= len(candidates) * MAX_TRIES
    seeing = [i for i in range(len(candidates)) if left in candidates.sees(i)]
    assert sorted(offered) == sorted(seeing * MAX_TRIES)


def test_lp_bound_never_exceeds_a_feasible_cover(small_map, candidates):
    seen = np.zeros(len(small_map), dtype=bool)
    bound, x = set_cover_lp(candidates, seen)
    greedy = greedy_cover(candidates, seen)
    plan = plan_set_cover(candidates, seen, time_limit=20)
    assert 0 < bound <= len(plan.indices) + 1e-6 <= len(greedy) + 1e-6
    assert np.all((x >= -1e-9) & (x <= 1 + 1e-9))


def test_set_cover_sees_every_coverable_point(small_map, candidates):
    seen = np.zeros(len(small_map), dtype=bool)
    plan = plan_set_cover(candidates, seen, time_limit=20)
    for index in plan.indices:
        seen[candidates.sees(index)] = True
    assert np.all(seen[candidates.coverable])


def test_the_cover_finish_flies_a_tour_of_a_cover_of_what_is_left_then_plans_again(small_map, candidates):
    seen = candidates.coverable.copy()
    left = np.flatnonzero(candidates.coverable)[::7]      # every seventh point still unseen
    seen[left] = False
    finish = CoverFinish(time_limit=20, yaw_weight=0.3)
    here = np.array([1.2, 1.0, 1.0, 0.0])
    plan = plan_set_cover(candidates, seen, time_limit=20)
    first = finish.propose(candidates, seen, here)
    assert first.kind == "finish" and len(finish.queue) == len(plan.indices) - 1
    # in tour order from here: the first pose is the tour's first
    order = tour_order(here, candidates.poses[plan.indices], 0.3)
    np.testing.assert_allclose(first.pose, candidates.poses[plan.indices[order[0]]])
    flown = [first.pose]
    while True:                                          # each pose flown sees what it was planned to
        index = int(np.flatnonzero(np.all(np.isclose(candidates.poses, flown[-1]), axis=1))[0])
        seen[candidates.sees(index)] = True
        proposal = finish.propose(candidates, seen, flown[-1])
        if proposal is None:
            break
        flown.append(proposal.pose)
    assert np.all(seen[candidates.coverable]) and len(flown) == len(plan.indices)
    # a pose that saw less than planned leaves points: a new cover of them is planned
    seen[left[:3]] = False
    assert finish.propose(candidates, seen, flown[-1]) is not None


def test_the_cover_finish_gives_up_on_points_its_flown_poses_never_see(small_map, candidates):
    """Flown, a pose may be reached and still not see the edge of its view: each candidate is
    proposed at most MAX_TRIES times, then the plans leave it out, and the finish ends."""
    seen = candidates.coverable.copy()
    left = np.flatnonzero(candidates.coverable)[[5, 40]]  # two points that stay unseen however flown
    seen[left] = False
    seers = {int(i) for point in left for i in candidates.visibility[:, point].nonzero()[0]}
    finish = CoverFinish(time_limit=20, yaw_weight=0.3)
    here, proposed = np.array([1.2, 1.0, 1.0, 0.0]), []
    while (proposal := finish.propose(candidates, seen, here)) is not None:
        proposed.append(int(np.flatnonzero(np.all(np.isclose(candidates.poses, proposal.pose), axis=1))[0]))
        assert len(proposed) <= MAX_TRIES * len(seers)
    counts = np.bincount(proposed, minlength=len(candidates))
    assert set(proposed) <= seers and counts.max() == MAX_TRIES
    assert np.all(finish.tries[sorted(seers)] == MAX_TRIES)  # every pose that could see them, tried out
    # a view of the set without the spent poses sees neither point, and names the same candidates
    view = candidates.without(finish.tries >= MAX_TRIES)
    assert len(view) == len(candidates) and not view.coverable[left].any()
    np.testing.assert_array_equal(view.visibility[0].toarray() > 0, candidates.visibility[0].toarray() > 0)


def test_set_cover_is_never_worse_than_greedy_whatever_its_time(small_map, candidates, monkeypatch):
    """The greedy cover (pruned) is the incumbent: an integer program cut short, or finding nothing,
    cannot make the plan larger."""
    import dron_path.planning.planners as planners

    seen = np.zeros(len(small_map), dtype=bool)
    points = np.flatnonzero(candidates.coverable)
    greedy = prune_redundant(candidates, greedy_cover(candidates, seen), points)

    class Nothing:
        x, status = None, 1

    monkeypatch.setattr(planners, "milp", lambda *args, **kwargs: Nothing())
    plan = plan_set_cover(candidates, seen, time_limit=20)
    assert plan.solver == "greedy" and len(plan.indices) == len(greedy)
    doubled = np.concatenate([greedy, greedy[:3]])                      # three poses twice: redundant
    assert len(prune_redundant(candidates, doubled, points)) == len(greedy)


def test_planners_cover_the_map(small_map, candidates):
    for planner in (GreedyPlanner(Coverage(small_map), candidates),
                    SetCoverPlanner(Coverage(small_map), candidates, time_limit=20)):
        cycles = planner.run(max_cycles=200, target=1.0)
        assert planner.coverage.fraction == 1.0
        assert all(c.new_points > 0 for c in cycles)
        assert [c.index for c in cycles] == list(range(1, len(cycles) + 1))


def test_tour_visits_every_pose_once_and_is_no_longer(small_map):
    rng = np.random.default_rng(0)
    poses = np.column_stack([rng.uniform(0, 5, (30, 3)), rng.uniform(0, 2 * np.pi, 30)])
    start = np.array([2.5, 0.5, 0.0, 0.0])
    order = tour_order(start, poses)
    assert sorted(order) == list(range(30))

    def cost(sequence):
        nodes = np.vstack([start, poses[sequence]])
        return sum(leg_costs(a, b)[0, 0] for a, b in zip(nodes[:-1], nodes[1:]))

    assert cost(order) <= cost(np.arange(30)) + 1e-9
    assert path_length(np.vstack([start, poses[order]])) > 0
    assert list(tour_order(start, poses[:1])) == [0]


def test_make_method_builds_planners_and_refuses_unknown(small_map):
    config = load_config()
    config["candidates"] = {"spacing": 0.5, "z_levels": [1.0], "yaw_steps": 4}
    assert isinstance(make_method(Coverage(small_map), "greedy", config), GreedyPlanner)
    assert isinstance(make_method(Coverage(small_map), "setcover", config), SetCoverPlanner)
    with pytest.raises(ValueError, match="unknown method"):
        make_method(Coverage(small_map), "simplex", config)
