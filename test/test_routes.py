"""Routes around the walls (dron_path.planning.routes): straight in a convex room, around the L's corner
and through the H's door, never through a wall."""
import numpy as np
import pytest

from dron_path.planning.routes import FreeSpace, NoRoute, pass_velocities, route_poses
from dron_path.world.maps import load_map
from dron_path.world.room import wall_distance


def free_space(name, clearance=0.3):
    room = load_map(name)
    return room, FreeSpace(room.walls, room.bounds[:2], clearance)


def flown_segments(start, points):
    path = np.vstack([start, points])
    return zip(path[:-1], path[1:])


def test_a_convex_room_is_crossed_in_a_straight_line():
    _, space = free_space("square")
    assert np.allclose(space.route([1.0, 1.0], [4.0, 4.0]), [[4.0, 4.0]])


@pytest.mark.parametrize("name, start, goal", [("L", [5.0, 1.2], [1.2, 5.0]),   # one arm to the other
                                               ("H", [2.0, 2.5], [7.0, 1.0]),   # through the door
                                               ("H", [1.0, 4.5], [8.0, 4.5])])
def test_routes_go_around_the_walls(name, start, goal):
    room, space = free_space(name)
    assert not space.segment_free(start, goal)          # the straight line would hit a wall
    points = space.route(start, goal)
    assert 2 <= len(points) <= 4 and np.allclose(points[-1], goal)
    for a, b in flown_segments(start, points):
        samples = np.linspace(a, b, 50)
        assert wall_distance(samples, room.walls).min() >= 0.3 - space.resolution
        assert space.segment_free(a, b)


def test_goals_in_walls_or_outside_are_moved_into_free_space():
    room, space = free_space("L")
    outside = np.array([5.0, 5.0])                      # in the L's bounding box, outside its walls
    moved = space.route([1.0, 1.0], outside)[-1]
    assert space.is_free(moved[None])[0] and np.linalg.norm(moved - outside) < 2.8 + 0.1
    near_wall = space.nearest_free([0.05, 3.0])         # inside the clearance
    assert wall_distance(near_wall[None], room.walls)[0] >= 0.3


@pytest.mark.parametrize("name, start, goal", [("square", [2.5, 2.5], [0.3, 1.0]),  # straight
                                               ("L", [5.0, 1.2], [0.3, 4.7])])      # around the corner
def test_a_goal_on_the_clearance_edge_is_flown_as_planned(name, start, goal):
    # the flight bounds put goals exactly 0.3 m from a wall; their 0.1 m cells' centres are nearer
    # (0.25 m) and not free, which once moved every such goal 5-7 cm and out of its planned view
    _, space = free_space(name)
    assert space.is_free(np.array([goal]))[0]
    assert np.array_equal(space.route(start, goal)[-1], goal)


def test_route_poses_face_along_their_legs_and_end_on_the_goal():
    _, space = free_space("H")
    poses = route_poses(space, [2.0, 2.5, 1.0, 0.0], [7.0, 1.0, 1.5, 2.0])
    assert np.allclose(poses[-1], [7.0, 1.0, 1.5, 2.0]) and np.all(poses[:, 2] == 1.5)
    legs = np.diff(poses[:, :2], axis=0)
    assert np.allclose(poses[:-1, 3], np.arctan2(legs[:, 1], legs[:, 0]))


def test_disconnected_free_space_and_bad_config_are_refused():
    room = load_map("H")
    # 0.6 m from every wall closes the 1 m door: the two rooms are no longer connected
    space = FreeSpace(room.walls, room.bounds[:2], 0.6)
    with pytest.raises(NoRoute):
        space.route([2.0, 2.5], [7.0, 2.5])
    with pytest.raises(ValueError):
        FreeSpace(room.walls, room.bounds[:2], 0.3, resolution=0.0)
    with pytest.raises(ValueError):
        FreeSpace(room.walls, room.bounds[:2], 3.0)      # nothing is 3 m from every wall


def test_pass_velocities_run_along_the_leg_leaving_each_passed_pose_and_stops_have_none():
    start = [0.0, 0.0, 1.0, 0.0]
    poses = [[1.0, 0.0, 1.0, 0.0], [1.0, 2.0, 1.0, 0.0], [3.0, 2.0, 1.0, 0.0], [3.0, 2.0, 1.0, np.pi / 2]]
    velocities, times = pass_velocities(start, poses, [0.5, None, 0.5, None])
    np.testing.assert_allclose(velocities[0], [0.0, 0.5, 0.0], atol=1e-12)       # toward the next pose
    np.testing.assert_allclose(velocities[1], 0.0)                               # a stop
    # the third pose's leaving leg is empty (only the yaw turns): the leg reaching it gives the way
    np.testing.assert_allclose(velocities[2], [0.5, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(velocities[3], 0.0)
    np.testing.assert_allclose(times, [2.0, 6.0, 10.0, 10.0])                   # 1 m, 2 m, 2 m at 0.5 m/s
    none, untimed = pass_velocities(start, poses[:1], [None])
    assert not none.any() and not untimed.any()
