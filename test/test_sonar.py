"""The sonar cone of §4.4.3: inside, outside, behind, beyond range, grazing; batch = loop; boundary
decisions stable across equivalent yaws and SIMD paths."""
import os
import subprocess
import sys
from math import radians
from pathlib import Path

import numpy as np
import pytest

from dron_path.coverage.sonar import BOUNDARY_TOLERANCE, SonarCone, sonar_cone_visible, sonar_cone_visible_loop
from dron_path.poses import pose_from_position_quaternion, quaternion_from_yaw
from dron_path.world.maps import load_map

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


# --- boundary decisions: the same answer for equivalent poses and on any CPU (BOUNDARY_TOLERANCE)

def _equivalent_yaws(yaws):
    """yaw, yaw - 2 pi, yaw + 2 pi and the quaternion round trip that check_pose applies."""
    round_trip = [pose_from_position_quaternion([0.0, 0.0, 0.0], quaternion_from_yaw(y))[3] for y in yaws]
    return [yaws, yaws - 2 * np.pi, yaws + 2 * np.pi, np.array(round_trip)]


@pytest.mark.parametrize("name", ["square", "L", "H"])
def test_equivalent_yaws_see_the_same_points(name):
    # random positions at the candidate grid's 16 headings, and on the grid's own 0.25 m lattice
    # (where ranges and incidences sit exactly on the cone's limits)
    m = load_map(name)
    rng = np.random.default_rng(13)
    count = 1500
    positions = rng.uniform(m.bounds[:3, 0], m.bounds[:3, 1], size=(count, 3))
    positions[count // 2:, :2] = np.round(positions[count // 2:, :2] * 4) / 4
    positions[count // 2:, 2] = rng.choice([0.5, 1.0, 1.5, 2.0, 2.5], size=count - count // 2)
    yaws = rng.integers(0, 16, size=count) * (2 * np.pi / 16)
    rows = [sonar_cone_visible(m.points, m.normals, np.column_stack([positions, y])) for y in _equivalent_yaws(yaws)]
    for variant in rows[1:]:
        differing = np.flatnonzero((variant != rows[0]).any(axis=1))
        assert differing.size == 0, f"{differing.size} poses see other points, e.g. {positions[differing[0]]}"


def test_the_recommended_square_pose_sees_the_same_through_the_quaternion():
    # the pose of the fresh-machine failure: heading exactly 45 degrees from both walls' normals
    m = load_map("square")
    pose = np.array([np.sqrt(0.5), np.sqrt(0.5), 0.66, 5 * np.pi / 4])
    checked = pose_from_position_quaternion(pose[:3], quaternion_from_yaw(pose[3]))
    assert checked[3] == pytest.approx(pose[3] - 2 * np.pi)
    np.testing.assert_array_equal(sonar_cone_visible(m.points, m.normals, pose),
                                  sonar_cone_visible(m.points, m.normals, checked))


def test_points_on_each_limit_count_as_seen_within_the_tolerance():
    cone = SonarCone()
    at_range = [cone.range, 0.0, 1.0]
    assert seen(at_range) and not seen([cone.range + 1e-6, 0.0, 1.0])
    r = 2.0 * np.tan(cone.half_angle)
    assert seen([2.0, r, 1.0]) and not seen([2.0, r + 1e-6, 1.0])
    limit = np.pi - cone.max_incidence
    assert seen([2.0, 0.0, 1.0], normal=[[np.cos(limit), np.sin(limit), 0.0]])
    assert not seen([2.0, 0.0, 1.0], normal=[[np.cos(limit - 1e-6), np.sin(limit - 1e-6), 0.0]])
    assert not seen([0.0, 0.0, 1.0]) and not seen([BOUNDARY_TOLERANCE / 2, 0.0, 1.0])


_FINGERPRINT = """
import hashlib, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from dron_path.world.maps import load_map
from dron_path.coverage.sonar import sonar_cone_visible
m = load_map("square")
rng = np.random.default_rng(5)
poses = rng.uniform(m.bounds[:, 0], m.bounds[:, 1], size=(400, 4))
poses[:, :2] = np.round(poses[:, :2] * 4) / 4
poses[:, 3] = rng.integers(-16, 32, size=400) * (np.pi / 8)
print(hashlib.sha256(np.packbits(sonar_cone_visible(m.points, m.normals, poses)).tobytes()).hexdigest())
"""


def test_other_simd_paths_see_the_same_points():
    # numpy dispatches cos/sin and the comparisons to the CPU's widest SIMD path; turning the
    # dispatched ones off runs the baseline's kernels, as a CPU without them would
    from numpy.core._multiarray_umath import __cpu_baseline__, __cpu_features__
    dispatched = [f for f, on in __cpu_features__.items() if on and f not in __cpu_baseline__]
    if not dispatched:
        pytest.skip("this CPU has no SIMD path beyond numpy's baseline")
    src = str(Path(__file__).resolve().parents[1] / "src")

    def fingerprint(env):
        run = subprocess.run([sys.executable, "-c", _FINGERPRINT, src], env=env, capture_output=True,
                             text=True, check=True)
        return run.stdout.strip()

    env = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    default = fingerprint(env)
    assert fingerprint({**env, "NPY_DISABLE_CPU_FEATURES": " ".join(dispatched)}) == default
