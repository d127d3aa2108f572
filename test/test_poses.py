"""Pose conversions and the display helpers of points_acomulador."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dron_path.coverage.display import seen_colours
from dron_path.coverage.sonar import SonarCone, sonar_cone_mesh
from dron_path.poses import (
    pose_from_position_quaternion,
    quaternion_from_rpy,
    quaternion_from_yaw,
    quaternion_product,
    rotation_matrix,
    rpy_from_quaternion,
)


@pytest.mark.parametrize("yaw", [0.0, 1.0, np.pi / 2, -2.5, 3.0])
def test_yaw_round_trips_through_a_quaternion(yaw):
    pose = pose_from_position_quaternion([1, 2, 3], quaternion_from_yaw(yaw))
    np.testing.assert_allclose(pose, [1, 2, 3, yaw], atol=1e-12)


@pytest.mark.parametrize("position, quaternion, complaint", [
    ([np.nan, 0, 0], [0, 0, 0, 1], "non-finite"),
    ([0, 0, 0], [0, 0, np.inf, 1], "non-finite"),
    ([0, 0, 0], [0, 0, 0, 2], "not a unit quaternion"),
    ([0, 0, 0], [0, 0, 0, 0], "not a unit quaternion"),
])
def test_bad_poses_are_refused(position, quaternion, complaint):
    with pytest.raises(ValueError, match=complaint):
        pose_from_position_quaternion(position, quaternion)


def test_seen_colours_are_two_packed_rgb_values():
    packed = seen_colours(np.array([True, False, True])).view(np.uint32)
    assert packed[0] == packed[2] != packed[1]
    assert packed[1] >> 16 > 0xc0  # unseen is red


def test_cone_mesh_lies_inside_the_cone():
    cone = SonarCone()
    triangles = sonar_cone_mesh([1.0, 2.0, 1.5, np.pi / 2], cone, segments=12)
    assert triangles.shape == (12 * 6, 3)
    relative = triangles - [1.0, 2.0, 1.5]
    along = relative[:, 1]  # yaw pi/2: the heading is +y
    assert along.min() >= -1e-12 and along.max() == pytest.approx(cone.range)
    across = np.hypot(relative[:, 0], relative[:, 2])
    assert np.all(across <= along * np.tan(cone.half_angle) + 1e-9)


def test_require_inside_names_the_position_outside_the_bounds():
    from dron_path.poses import require_inside

    bounds = np.array([[0, 5], [0, 5], [0, 3], [0, 2 * np.pi]])
    require_inside(np.array([5.0, 0.0, 3.0, 9.0]), bounds)  # edges and any yaw are inside
    with pytest.raises(ValueError, match=r"position \[7.0, 2.0, 1.0\] is outside the map's bounds"):
        require_inside(np.array([7.0, 2.0, 1.0, 0.0]), bounds)


def test_wall_outline_draws_three_segments_a_wall():
    from dron_path.coverage.display import wall_outline
    from dron_path.world.maps import load_map

    square = load_map("square")
    outline = wall_outline(square.walls, square.height)
    assert outline.shape == (4 * 6, 3)
    np.testing.assert_allclose(outline[:6], [[0, 0, 0], [5, 0, 0], [0, 0, 3], [5, 0, 3], [0, 0, 0], [0, 0, 3]])


def test_inset_bounds_keep_the_hull_off_walls_and_their_tops():
    from dron_path.poses import inset_bounds

    bounds = np.array([[0.0, 5.0], [0.0, 5.0], [0.0, 3.0], [0.0, 6.28]])
    np.testing.assert_allclose(inset_bounds(bounds, 0.3)[:3], [[0.3, 4.7], [0.3, 4.7], [0.0, 2.7]])
    assert bounds[0, 0] == 0.0  # the input is left alone
    np.testing.assert_allclose(inset_bounds(bounds, 0.3, min_height=0.5)[2], [0.5, 2.7])
    with pytest.raises(ValueError):
        inset_bounds(bounds, 0.3, min_height=2.8)   # above the lowered top: nowhere to fly


def test_single_rotations_agree_with_scipy():
    """The plain-arithmetic rotations the EKF and the simulator use, against scipy's Rotation, over
    random attitudes (away from the gimbal lock, where roll and yaw are not unique)."""
    rng = np.random.default_rng(7)
    for a, b in zip(Rotation.random(300, random_state=rng), Rotation.random(300, random_state=rng)):
        rpy = a.as_euler("xyz")
        if abs(rpy[1]) < 1.5:
            np.testing.assert_allclose(rpy_from_quaternion(a.as_quat()), rpy, atol=1e-9)
        np.testing.assert_allclose(rotation_matrix(a.as_quat()), a.as_matrix(), atol=1e-12)
        np.testing.assert_allclose(Rotation.from_quat(quaternion_from_rpy(*rpy)).as_matrix(), a.as_matrix(), atol=1e-12)
        np.testing.assert_allclose(Rotation.from_quat(quaternion_product(a.as_quat(), b.as_quat())).as_matrix(),
                                   (a * b).as_matrix(), atol=1e-12)


def test_rpy_of_a_quaternion_at_and_past_the_pole():
    """Rounding may put sin(pitch) a hair past 1: pitch is then 90 degrees, not a math error; a NaN
    quaternion gives NaN angles (the EKF drops them), never a finite pitch."""
    q = quaternion_from_rpy(0.0, np.pi / 2, 0.0) * (1 + 1e-12)
    assert rpy_from_quaternion(q)[1] == pytest.approx(np.pi / 2)
    assert np.all(np.isnan(rpy_from_quaternion([np.nan] * 4)))
