"""The sonar cone of §4.4.3: inside, outside, behind, beyond range, grazing; batch = loop."""
from math import radians

import numpy as np
import pytest

from dron_path.maps import load_map
from dron_path.sonar import SonarCone, sonar_cone_visible, sonar_cone_visible_loop

FACING_X = np.array([[-1.0, 0.0, 0.0]])  # a wall point whose surface faces a drone looking along +x
POSE = np.array([0.0, 0.0, 1.0, 0.0])     # at (0, 0, 1) looking along +x


def seen(point, normal=FACING_X, pose=POSE, cone=SonarCone()):
    return bool(sonar_cone_visible(np.atleast_2d(point), normal, pose, cone)[0])


def test_point_on_the_axis_within_range_is_seen():
    assert seen([2.0, 0.0, 1.0])


def test_point_inside_near_the_cone_edge_is_seen_and_just_outside_is_not():
    r = 2.0 * np.tan(radians(15))
    assert seen([2.0, 0.99 * r, 1.0])
    assert seen([2.0, 0.0, 1.0 - 0.99 * r])
    assert not seen([2.0, 1.01 * r, 1.0])
    assert not seen([2.0, 0.0, 1.0 + 1.01 * r])


def test_points_behind_or_beyond_range_are_not_seen():
    assert not seen([-2.0, 0.0, 1.0])
    assert not seen([3.01, 0.0, 1.0])
    assert seen([2.99, 0.0, 1.0])


def test_grazing_and_backfacing_surfaces_are_not_seen():
    assert seen([2.0, 0.0, 1.0], normal=[[-np.cos(radians(44)), np.sin(radians(44)), 0.0]])
    assert not seen([2.0, 0.0, 1.0], normal=[[-np.cos(radians(46)), np.sin(radians(46)), 0.0]])
    assert not seen([2.0, 0.0, 1.0], normal=[[0.0, 1.0, 0.0]])
    assert not seen([2.0, 0.0, 1.0], normal=[[1.0, 0.0, 0.0]])


def test_yaw_turns_the_cone_counter_clockwise():
    facing_y = np.array([[0.0, -1.0, 0.0]])
    assert seen([0.0, 2.0, 1.0], normal=facing_y, pose=[0.0, 0.0, 1.0, np.pi / 2])
    assert not seen([0.0, 2.0, 1.0], normal=facing_y, pose=[0.0, 0.0, 1.0, -np.pi / 2])


def test_cone_parameters_are_validated():
    with pytest.raises(ValueError, match="half_angle"):
        SonarCone(half_angle=0.0)
    with pytest.raises(ValueError, match="range"):
        SonarCone(range=-1.0)
    narrow = SonarCone(half_angle=radians(5), range=5.0)
    assert seen([4.0, 0.0, 1.0], cone=narrow)
    assert not seen([2.0, 0.5, 1.0], cone=narrow)


def test_batch_matches_single_poses_and_the_thesis_loop():
    m = load_map("square")
    rng = np.random.default_rng(3)
    poses = rng.uniform(m.bounds[:, 0], m.bounds[:, 1], size=(40, 4))
    batch = sonar_cone_visible(m.points, m.normals, poses)
    assert batch.shape == (40, len(m))
    assert batch.any()
    for pose, row in zip(poses[:5], batch[:5]):
        np.testing.assert_array_equal(row, sonar_cone_visible(m.points, m.normals, pose))
        np.testing.assert_array_equal(row, sonar_cone_visible_loop(m.points, m.normals, pose))


def test_figure_5_6_first_pose_sees_its_share_of_the_square():
    # the thesis's first Powell pose (x=4.07, y=2.98, z=1.85, yaw=4.71) saw 3.38 % of the map
    m = load_map("square")
    share = sonar_cone_visible(m.points, m.normals, [4.07, 2.98, 1.85, 4.71]).mean()
    assert share == pytest.approx(0.0338, abs=0.002)
