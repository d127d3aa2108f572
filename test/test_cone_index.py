"""The cell index's visibility (dron_path.coverage.cone_index) is the exact all-pairs one
(sonar.sonar_cone_visible), pair for pair, on every shipped map and under each reading of the
cone's limits: the cells only skip pairs that cannot be seen."""
import numpy as np
import pytest

from dron_path.coverage.candidates import CandidateGrid, grid_poses
from dron_path.coverage.cone_index import ConeIndex, visibility_matrix
from dron_path.coverage.sonar import SonarCone, sonar_cone_visible, sonar_cone_visible_pairs
from dron_path.world.maps import load_map

STRICT = dict(cone_limit="strict", range_limit="strict", incidence_limit="strict")


def _poses(coverage_map):
    """Every 11th grid pose (every height and heading still present, many of them on a limit: the
    grid's 22.5 deg headings put walls at exactly the 45 deg incidence, and poses at whole metres
    from them), and the first 200 whole."""
    poses = grid_poses(coverage_map, CandidateGrid.from_dict())
    return np.vstack([poses[:200], poses[200::11]])


@pytest.mark.parametrize("limits", [{}, STRICT], ids=["inclusive", "strict"])
@pytest.mark.parametrize("name", ["square", "L", "H", "office"])
def test_the_index_sees_exactly_what_every_pair_tested_sees(name, limits):
    coverage_map = load_map(name)
    cone = SonarCone(occlusion=True, **limits)
    poses = _poses(coverage_map)
    exact = sonar_cone_visible(coverage_map.points, coverage_map.normals, poses, cone, coverage_map.surfaces)
    indexed = visibility_matrix(coverage_map.points, coverage_map.normals, poses, cone, coverage_map.surfaces)
    assert indexed.shape == exact.shape and indexed.dtype == bool
    assert exact.sum() > 0
    np.testing.assert_array_equal(indexed.toarray(), exact)


@pytest.mark.parametrize("cell", [0.05, 0.25, 1.0, 10.0])
def test_any_cell_size_gives_the_same_answer(cell):
    """The cell size trades the cell test against the pairs left; it never changes the answer (a
    cell as big as the room leaves every pair)."""
    coverage_map = load_map("L")
    cone = SonarCone(occlusion=False)
    poses = _poses(coverage_map)[::3]
    exact = sonar_cone_visible(coverage_map.points, coverage_map.normals, poses, cone)
    indexed = visibility_matrix(coverage_map.points, coverage_map.normals, poses, cone,
                                index=ConeIndex(coverage_map.points, cell))
    np.testing.assert_array_equal(indexed.toarray(), exact)


def test_yaw_read_in_degrees_is_indexed_as_the_cone_reads_it():
    coverage_map = load_map("square")
    cone = SonarCone(occlusion=False, yaw_units="degrees")
    poses = _poses(coverage_map)[::4].copy()
    poses[:, 3] = np.degrees(poses[:, 3])
    exact = sonar_cone_visible(coverage_map.points, coverage_map.normals, poses, cone)
    indexed = visibility_matrix(coverage_map.points, coverage_map.normals, poses, cone)
    assert exact.sum() > 0
    np.testing.assert_array_equal(indexed.toarray(), exact)


def test_no_pose_or_no_point_gives_an_empty_matrix_of_the_right_shape():
    cone = SonarCone(occlusion=False)
    points, normals = np.array([[1.0, 0.0, 1.0]]), np.array([[-1.0, 0.0, 0.0]])
    assert visibility_matrix(points, normals, np.zeros((0, 4)), cone).shape == (0, 1)
    empty = visibility_matrix(np.zeros((0, 3)), np.zeros((0, 3)), np.array([[0.0, 0.0, 1.0, 0.0]]), cone)
    assert empty.shape == (1, 0) and empty.nnz == 0
    assert visibility_matrix(points, normals, np.array([[0.0, 0.0, 1.0, 0.0]]), cone).toarray().tolist() == [[True]]


def test_a_cell_size_that_is_not_positive_is_refused():
    with pytest.raises(ValueError, match="cell must be positive"):
        ConeIndex(np.zeros((3, 3)), cell=0.0)


def test_a_heading_written_two_pi_apart_is_indexed_alike():
    """yaw and yaw +- 2 pi: the cells' test and the exact one decide the same pairs (the grid's
    headings put many walls exactly at the incidence limit, where the last bit of cos/sin differs)."""
    coverage_map = load_map("H")
    cone = SonarCone(occlusion=True)
    poses = _poses(coverage_map)[::3]
    plain = visibility_matrix(coverage_map.points, coverage_map.normals, poses, cone, coverage_map.surfaces)
    for turn in (2 * np.pi, -2 * np.pi):
        turned = poses.copy()
        turned[:, 3] += turn
        again = visibility_matrix(coverage_map.points, coverage_map.normals, turned, cone, coverage_map.surfaces)
        assert (again != plain).nnz == 0


def test_pairs_by_pose_index_decide_as_pairs_given_whole_and_the_matrix_is_row_major_without_repeats():
    h_map = load_map("H")
    poses = _poses(h_map)[::7]
    rng = np.random.default_rng(3)
    pose_of = np.sort(rng.integers(len(poses), size=20_000))
    point = rng.integers(len(h_map), size=20_000)
    cone = SonarCone(occlusion=True)
    by_index = sonar_cone_visible_pairs(h_map.points[point], h_map.normals[point], poses, cone, h_map.surfaces,
                                        pose_of=pose_of)
    whole = sonar_cone_visible_pairs(h_map.points[point], h_map.normals[point], poses[pose_of], cone,
                                     h_map.surfaces)
    np.testing.assert_array_equal(by_index, whole)
    matrix = visibility_matrix(h_map.points, h_map.normals, poses, cone, h_map.surfaces)
    assert matrix.indices.dtype == np.int32 and matrix.nnz > 0
    canonical = matrix.copy()
    canonical.sum_duplicates()
    assert canonical.nnz == matrix.nnz  # every (pose, point) pair once
    np.testing.assert_array_equal(matrix.toarray(), sonar_cone_visible(h_map.points, h_map.normals, poses, cone,
                                                                       h_map.surfaces))


@pytest.mark.parametrize("limits", [{}, STRICT], ids=["inclusive", "strict"])
def test_cells_whose_normals_face_away_are_skipped_and_nothing_seen_is_lost(limits):
    office = load_map("office")
    poses = _poses(office)
    cone = SonarCone(occlusion=True, **limits)
    plain, bounded = ConeIndex(office.points), ConeIndex(office.points, normals=office.normals)
    assert len(bounded.cells_near(poses, cone)[0]) < 0.9 * len(plain.cells_near(poses, cone)[0])
    with_bound = visibility_matrix(office.points, office.normals, poses, cone, office.surfaces, bounded)
    without = visibility_matrix(office.points, office.normals, poses, cone, office.surfaces, plain)
    assert with_bound.nnz > 0 and (with_bound != without).nnz == 0
