"""The optimizer cycle of §4.3 over the scipy methods."""
import numpy as np
import pytest

from dron_path.coverage.coverage import Coverage
from dron_path.planning.experiment import load_config, run_experiment
from dron_path.planning.optimization import ALL_METHODS, PoseOptimization, cycles_to_reach, thesis_start_poses
from dron_path.world.maps import load_map


def test_thesis_start_poses_for_the_square_room():
    poses = thesis_start_poses(np.array([[0, 5], [0, 5], [0, 3], [0, 2 * np.pi]]))
    assert poses.shape == (20, 4)
    np.testing.assert_allclose(poses[0], [2, 2, 1, 3 * np.pi / 2])
    np.testing.assert_allclose(poses[1], [2, 2, 1, np.pi])
    np.testing.assert_allclose(poses[2], [2, 2, 2, 3 * np.pi / 2])
    np.testing.assert_allclose(poses[15], [3, 3, 2, 0])
    np.testing.assert_allclose(poses[16:], [[3, 2.5, 1.5, 0], [2.5, 3, 1.5, np.pi / 2],
                                            [2, 2.5, 1.5, np.pi], [2.5, 2, 1.5, 3 * np.pi / 2]])


@pytest.mark.parametrize("method", ALL_METHODS)
def test_every_method_runs_a_cycle_that_never_reduces_coverage(method):
    cov = Coverage(load_map("square"))
    po = PoseOptimization(cov, method, maxiter=50)
    before = 0.0
    for _ in range(2):
        cycle = po.step()
        assert cycle.coverage >= before
        assert np.all(cycle.pose[:3] >= cov.map.bounds[:3, 0]) and np.all(cycle.pose[:3] <= cov.map.bounds[:3, 1])
        before = cycle.coverage
    # the pose kept sees at least what its start saw: the best evaluated pose is kept
    assert po.cycles[0].new_points >= Coverage(load_map("square")).new_points(cov.clip(po.cycles[0].start))


def test_stalled_cycle_switches_to_recommend_pose():
    cov = Coverage(load_map("square"))
    # a start pose looking at nothing (the room's centre, facing away from walls 3 m off) stalls
    po = PoseOptimization(cov, "Powell", maxiter=1, start_poses=[[2.5, 2.5, 1.5, 0.0]])
    po._stalled = True
    start, kind = po.next_start()
    assert kind == "recommended" and cov.new_points(start) > 0


def test_a_recommended_view_that_saw_nothing_is_not_asked_for_again():
    """Flown, a recommended pose reached within the tolerance can miss its point; asking for the
    same view again would repeat forever (a Powell mission did, 99.9 % covered).  The failed point
    waits for the others, and its next turn takes its next view."""
    cov = Coverage(load_map("square"))
    cov.seen[:] = True
    cov.seen[[3000, 7000]] = False                  # one point on wall 2 (x = 5), one on wall 4 (x = 0)
    cov.assign_seen(cov.seen)
    po = PoseOptimization(cov, "Powell", maxiter=1)
    starts = []
    for _ in range(4):
        po._stalled = True
        start, kind = po.next_start()
        assert kind == "recommended" and cov.new_points(start) > 0
        starts.append((po._recommended_point, start))
        po.observe(0)                               # the drone saw nothing from there
    points = [point for point, _ in starts]
    assert points[0] != points[1] and sorted(points[:2]) == sorted(points[2:])  # taken in turn
    assert not np.allclose(starts[0][1], starts[2][1])  # the second try at a point is another view
    assert po.view_failures[[3000, 7000]].tolist() == [2, 2]
    po._stalled = True
    po.next_start()
    po.observe(3)                                   # a view that saw something is no failure
    assert po.view_failures.sum() == 4


def test_unknown_method_and_bad_maxiter_are_refused():
    cov = Coverage(load_map("square"))
    with pytest.raises(ValueError, match="unknown method 'Simplex'"):
        PoseOptimization(cov, "Simplex")
    with pytest.raises(ValueError, match="maxiter"):
        PoseOptimization(cov, "Powell", maxiter=0)


def test_cycles_to_reach_levels():
    assert cycles_to_reach([0.1, 0.3, 0.6, 0.8, 1.0]) == [2, 3, 4, 5]
    assert cycles_to_reach([0.1, 0.3]) == [2, None, None, None]


def test_runs_are_deterministic_and_reach_the_target():
    config = load_config()
    config["optimizer"].update(target=0.25, max_cycles=40)
    _, first = run_experiment("square", "COBYLA", config)
    _, second = run_experiment("square", "COBYLA", config)
    assert first[-1].coverage >= 0.25
    assert [c.pose.tolist() for c in first] == [c.pose.tolist() for c in second]
