"""The neighbour graph and recommend_pose (§4.4.4)."""
import numpy as np
import pytest

from dron_path.coverage.coverage import Coverage
from dron_path.coverage.neighbours import neighbour_graph
from dron_path.coverage.recommend import UnseenPatches, clip_pose, recommend_pose, unseen_patch_sizes
from dron_path.coverage.sonar import sonar_cone_visible
from dron_path.world.maps import load_map


@pytest.fixture(scope="module")
def square():
    m = load_map("square")
    return m, neighbour_graph(m.points)


def test_graph_links_grid_neighbours_and_wraps_the_corners(square):
    m, graph = square
    degree = np.asarray(graph.sum(axis=1)).ravel()
    assert (graph != graph.T).nnz == 0
    assert degree.max() == 8 and degree.min() >= 3  # 8-neighbourhood inside a wall
    # point 100 is (0.2, 0, 0): neighbours at x +-0.1 and z + 0.06
    assert set(graph[100].indices) == {50, 51, 101, 150, 151}
    # across the (5, 0) corner: (5, 0, 0) index 2500 links to (5, 0.1, 0) index 2550
    assert graph[2500, 2550]
    # the loop closes: wall 4's last column (0, 0.1) links to wall 1's first (0, 0)
    assert graph[9950, 0]


def _brute_force_ball(graph, seen, start, depth):
    """Breadth-first search through unseen points, as §4.4.4's listing runs it."""
    from collections import deque

    visited = seen.copy()
    visited[start] = True
    queue, count = deque([(start, 0)]), 0
    while queue:
        node, d = queue.popleft()
        for nb in graph[node].indices:
            if not visited[nb] and d < depth:
                visited[nb] = True
                queue.append((nb, d + 1))
                count += 1
    return count


def test_patch_sizes_equal_a_per_point_bfs(square):
    m, graph = square
    rng = np.random.default_rng(1)
    seen = rng.random(len(m)) < 0.6
    sizes = unseen_patch_sizes(graph, seen, depth=4)
    assert np.all(sizes[seen] == -1)
    for start in rng.choice(np.flatnonzero(~seen), 40, replace=False):
        assert sizes[start] == _brute_force_ball(graph, seen, start, 4)


@pytest.mark.parametrize("map_name, depth", [("square", 6), ("H", 4), ("L", 2)])
def test_kept_patch_sizes_equal_a_fresh_search_as_the_seen_set_grows_and_resets(map_name, depth):
    m = load_map(map_name)
    graph = neighbour_graph(m.points)
    patches = UnseenPatches(graph, depth)
    rng = np.random.default_rng(7)
    seen = np.zeros(len(m), dtype=bool)
    for step in range(10):
        if step == 6:
            seen[rng.random(len(m)) < 0.3] = False          # points unseen again: searched afresh
        elif step % 4 != 3:                                 # (every fourth: the same mask again)
            centre = m.points[rng.integers(len(m))]          # a sonar-like blob seen, and a few strays
            seen |= np.linalg.norm(m.points - centre, axis=1) < rng.uniform(0.2, 0.8)
            seen[rng.integers(len(m), size=5)] = True
        np.testing.assert_array_equal(patches.sizes(seen), unseen_patch_sizes(graph, seen, depth))


def test_recommend_picks_the_largest_unseen_patch_and_faces_it(square):
    m, graph = square
    seen = np.ones(len(m), dtype=bool)
    seen[3000:3010] = False                          # a small patch on wall 2 (x = 5)
    big = np.flatnonzero((m.points[:, 1] == 5.0) & (np.abs(m.points[:, 0] - 2.5) < 0.45)
                         & (np.abs(m.points[:, 2] - 1.5) < 0.45))
    seen[big] = False                                # a large patch on wall 3 (y = 5)
    pose = recommend_pose(m.points, m.normals, seen, graph, m.bounds)
    assert pose[1] == pytest.approx(4.0)             # 1 m out from y = 5 along the normal (0, -1)
    assert abs(pose[0] - 2.5) < 0.45 and abs(pose[2] - 1.5) < 0.45
    assert pose[3] == pytest.approx(np.pi / 2)       # facing +y, the wall
    visible = sonar_cone_visible(m.points, m.normals, pose)
    assert np.count_nonzero(visible & ~seen) > 0


def test_recommend_returns_none_when_all_is_seen(square):
    m, graph = square
    assert recommend_pose(m.points, m.normals, np.ones(len(m), bool), graph, m.bounds) is None


def test_recommend_pose_stays_inside_the_bounds():
    bounds = np.array([[0, 5], [0, 5], [0.5, 3], [0, 2 * np.pi]])
    np.testing.assert_allclose(clip_pose([-1, 6, 0.1, -np.pi / 2], bounds), [0, 5, 0.5, 1.5 * np.pi])


def test_depth_must_be_positive(square):
    m, graph = square
    with pytest.raises(ValueError, match="depth"):
        unseen_patch_sizes(graph, np.zeros(len(m), bool), depth=0)


def test_coverage_recommend_uses_the_lazy_graph():
    cov = Coverage(load_map("square"))
    cov.mark([4.07, 2.98, 1.85, 4.71])
    pose = cov.recommend()
    assert cov.new_points(pose) > 0


def test_recommended_pose_sees_its_point_from_flight_bounds():
    """Bounds kept off the walls and the floor (a flown drone's) clip §4.4.4's pose so it misses a
    corner's foot; the fan around the point then gives a pose inside them that sees it."""
    from dataclasses import replace

    from dron_path.coverage.recommend import facing_poses, fan_poses
    from dron_path.poses import inset_bounds

    m = load_map("square")
    flown = replace(m, bounds=inset_bounds(m.bounds, 0.3, min_height=0.5))
    coverage = Coverage(flown)
    corner_foot = int(np.argmin(np.linalg.norm(m.points - [0.0, 0.0, 0.0], axis=1)))
    coverage.seen[:] = True
    coverage.seen[corner_foot] = False
    coverage.assign_seen(coverage.seen)
    point, normal = m.points[corner_foot], m.normals[corner_foot]
    clipped = facing_poses(point[None], normal[None], flown.bounds)[0]
    assert not sonar_cone_visible(point[None], normal[None], clipped, coverage.cone)[0]
    pose = coverage.recommend()
    assert np.all(pose[:3] >= flown.bounds[:3, 0]) and np.all(pose[:3] <= flown.bounds[:3, 1])
    assert sonar_cone_visible(point[None], normal[None], pose, coverage.cone)[0]
    fan = fan_poses(point, normal, flown.bounds, reach=2.8, spread=0.7)
    assert fan.shape == (6 * 9 * 6, 4)
    # with the thesis's bounds §4.4.4's own pose is kept
    thesis = Coverage(m)
    thesis.assign_seen(coverage.seen)
    np.testing.assert_allclose(thesis.recommend(), facing_poses(point[None], normal[None], m.bounds)[0])
