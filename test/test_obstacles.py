"""Rooms with obstacles: the map format, the geometry that answers free space and lines of sight, the
sonar's occlusion, and the planners and routes that keep clear of obstacles."""
import numpy as np
import pytest

from dron_path.coverage.candidates import CandidateGrid, CandidateSet
from dron_path.coverage.coverage import Coverage, PoseInObstacle
from dron_path.coverage.sonar import SonarCone, sonar_cone_visible, sonar_cone_visible_pairs
from dron_path.planning.experiment import make_method
from dron_path.planning.routes import FreeSpace
from dron_path.settings import defaults
from dron_path.world.maps import MapFileError, load_map

ROOM = """height: 3.0
rows: 30
spacing: 0.1
walls:
  - {from: [0, 0], to: [3.8, 0]}
  - {from: [3.8, 0], to: [3.8, 4]}
  - {from: [3.8, 4], to: [0, 4]}
  - {from: [0, 4], to: [0, 0]}
"""
PILLAR = """  - walls:
      - {from: [2.0, 1.5], to: [2.0, 2.5]}
      - {from: [2.0, 2.5], to: [2.5, 2.5]}
      - {from: [2.5, 2.5], to: [2.5, 1.5]}
      - {from: [2.5, 1.5], to: [2.0, 1.5]}
"""
OCCLUDING, THESIS = SonarCone(occlusion=True), SonarCone(occlusion=False)


def room(tmp_path, obstacles="", name="room"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(ROOM + (f"obstacles:\n{obstacles}" if obstacles else ""))
    return load_map(path)


def east_wall_shadow(cmap):
    """The points on the east wall (x = 3.8) behind the pillar's y range, at the cone's heights."""
    p = cmap.points
    return (np.abs(p[:, 0] - 3.8) < 1e-9) & (p[:, 1] > 1.6) & (p[:, 1] < 2.4)


# --- the map file -------------------------------------------------------------------------------
def test_the_office_map_has_its_obstacles_and_no_code_under_them():
    office = load_map("office")
    assert [o.height for o in office.obstacles] == [3.0, 3.0, 2.0, 0.75]
    surfaces = office.surfaces
    codes = np.array([m.position for m in office.qr_markers])
    assert len(codes) > 100
    assert np.all(surfaces.clear_of_obstacles(codes, 0.3 / np.sqrt(2) - 1e-9))
    on_obstacles = len(office) - 20 * 8 * 3 * 50 // 3  # more points than the bare outline's
    assert on_obstacles > 0
    assert np.all(office.points[:, 2] < 3.0)


BAD_OBSTACLES = {
    "open": ("  - walls:\n      - {from: [1, 1], to: [1, 2]}\n      - {from: [1, 2], to: [2, 2]}\n",
             r"obstacles\[0\].walls do not close"),
    "counter_clockwise": ("  - walls:\n      - {from: [1, 1], to: [2, 1]}\n      - {from: [2, 1], to: [2, 2]}\n"
                          "      - {from: [2, 2], to: [1, 1]}\n", r"obstacles\[0\].walls run counter-clockwise"),
    "outside": ("  - walls:\n      - {from: [3.5, 1], to: [3.5, 2]}\n      - {from: [3.5, 2], to: [4.5, 2]}\n"
                "      - {from: [4.5, 2], to: [3.5, 1]}\n", r"obstacles\[0\] is not inside the room's walls"),
    "overlapping": (PILLAR + PILLAR, r"obstacles\[1\] overlaps obstacles\[0\]"),
    "too_tall": (PILLAR + "    height: 3.5\n", r"obstacles\[0\].height 3.5 m is above the room's 3 m"),
    "no_height": (PILLAR + "    height: -1\n", r"obstacles\[0\].height must be a positive number"),
    "unknown_key": (PILLAR + "    colour: red\n", r"obstacles\[0\] must be a mapping with walls"),
    "bow_tie": ("  - walls:\n      - {from: [1, 1], to: [1, 2]}\n      - {from: [1, 2], to: [2, 1]}\n"
                "      - {from: [2, 1], to: [2, 2]}\n      - {from: [2, 2], to: [1, 1]}\n", r"cross"),
}


@pytest.mark.parametrize("case", sorted(BAD_OBSTACLES))
def test_a_malformed_obstacle_is_refused_by_file_and_loop(tmp_path, case):
    text, fault = BAD_OBSTACLES[case]
    with pytest.raises(MapFileError, match=fault) as refused:
        room(tmp_path, text, name=case)
    assert f"{case}.yaml" in str(refused.value)


def test_a_second_loop_in_walls_says_how_to_write_an_obstacle(tmp_path):
    path = tmp_path / "two_loops.yaml"
    path.write_text(ROOM + "  - {from: [2, 1.5], to: [2, 2.5]}\n  - {from: [2, 2.5], to: [2.5, 2.5]}\n"
                    "  - {from: [2.5, 2.5], to: [2.5, 1.5]}\n  - {from: [2.5, 1.5], to: [2, 1.5]}\n")
    with pytest.raises(MapFileError, match="as an entry of obstacles:"):
        load_map(path)


# --- the geometry --------------------------------------------------------------------------------
def test_free_space_keeps_clear_of_a_pillar_and_flies_over_a_table(tmp_path):
    pillar = room(tmp_path, PILLAR).surfaces
    table = room(tmp_path, PILLAR + "    height: 0.8\n", name="table").surfaces
    inside, near, clear = [2.25, 2.0, 1.0], [1.85, 2.0, 1.0], [1.6, 2.0, 1.0]
    assert pillar.is_free([inside, near, clear], 0.3).tolist() == [False, False, True]
    above, low = [2.25, 2.0, 1.2], [2.25, 2.0, 1.0]
    assert table.is_free([above, low], 0.3).tolist() == [True, False]
    assert table.height_below([[2.25, 2.0], [1.0, 1.0]]).tolist() == [0.8, 0.0]
    assert table.distance([above])[0] == pytest.approx(0.4)
    assert pillar.distance([clear])[0] == pytest.approx(0.4)


def test_blocked_lines_of_sight_and_their_boundaries(tmp_path):
    surfaces = room(tmp_path, PILLAR).surfaces
    origin = np.array([1.0, 2.0, 1.5])
    through = [3.8, 2.0, 1.5]            # straight through the pillar
    on_face = [2.0, 2.0, 1.5]            # ends on the pillar's own face: not hidden by it
    past_corner = [3.0, 3.0, 1.5]        # passes exactly through the corner (2.5, 2.5): grazing
    beside = [3.8, 3.5, 1.5]             # passes north of the pillar
    assert surfaces.blocked(np.tile(origin, (4, 1)), [through, on_face, past_corner, beside]).tolist() == \
        [True, False, False, False]
    # equivalent inputs decide alike: the segment reversed, and translated by a tiny amount
    assert surfaces.blocked([through], [origin]).tolist() == [True]
    assert surfaces.blocked([origin + 1e-12], [past_corner]).tolist() == [False]
    # the loop over the faces, which many segments take, decides these as the product does
    assert surfaces._blocked_by_face(np.tile(origin, (4, 1)), np.array([through, on_face, past_corner, beside])
                                     ).tolist() == [True, False, False, False]


@pytest.mark.parametrize("name", ["square", "L", "H", "office"])
def test_many_segments_are_decided_face_by_face_as_few_are_all_at_once(name):
    """blocked() takes the loop over the faces from 1,000 segments on, the (segments x faces)
    product below: the same expressions element by element, so the same answers, on segments from
    free poses to the map's points (ending on their own faces) and to the drone's other poses."""
    cmap = load_map(name)
    rng = np.random.default_rng(7)
    origins = rng.uniform(cmap.bounds[:3, 0], cmap.bounds[:3, 1], size=(6000, 3))
    targets = np.vstack([cmap.points[rng.integers(0, len(cmap), 3000)], origins[::-1][:3000]])
    product = cmap.surfaces._blocked_block(origins, targets)
    assert product.sum() < len(product) and (product.any() or name == "square")  # a convex room hides nothing
    np.testing.assert_array_equal(cmap.surfaces._blocked_by_face(origins, targets), product)
    np.testing.assert_array_equal(cmap.surfaces.blocked(origins, targets), product)


def test_a_convex_room_tests_only_the_segments_leaving_it_and_answers_as_the_full_test():
    """The square (convex, nothing in it) skips the segments between two of its points, and tests
    the others in full: from inside to past a wall, from outside in, above the walls' top and in the
    floor, the answers the full test gives (some blocked, some not); L, H and the office, which are
    not convex or hold obstacles, test every segment."""
    from dron_path.world.geometry import _convex_inward_normals

    square = load_map("square")
    assert square.surfaces._convex_inward is not None
    assert all(load_map(name).surfaces._convex_inward is None for name in ("L", "H", "office"))
    rng = np.random.default_rng(11)
    inside = rng.uniform([0.3, 0.3, 0.2], [4.7, 4.7, 2.8], size=(3000, 3))
    outside = rng.uniform([-3.0, -3.0, -1.0], [8.0, 8.0, 4.5], size=(3000, 3))
    origins = np.vstack([inside, outside, inside])
    targets = np.vstack([outside, inside, square.points[rng.integers(0, len(square), 3000)]])
    full = square.surfaces._blocked_all(origins, targets)
    assert 100 < full.sum() < 6000 and not full[6000:].any()
    np.testing.assert_array_equal(square.surfaces.blocked(origins, targets), full)
    # clockwise loops are convex too, a star (its turns all one way, twice round) is not
    box = np.array([[0.0, 0.0], [0.0, 2.0], [3.0, 2.0], [3.0, 0.0]])
    inward = _convex_inward_normals(box, np.roll(box, -1, axis=0) - box)
    np.testing.assert_allclose(inward, [[1, 0], [0, -1], [-1, 0], [0, 1]], atol=1e-12)
    star = np.array([[np.cos(a), np.sin(a)] for a in np.arange(5) * 4 * np.pi / 5])
    assert _convex_inward_normals(star, np.roll(star, -1, axis=0) - star) is None


# --- occlusion --------------------------------------------------------------------------------------
def test_a_point_behind_a_pillar_is_hidden_until_the_drone_goes_around(tmp_path):
    cmap = room(tmp_path, PILLAR)
    shadow = east_wall_shadow(cmap)
    behind, around = np.array([1.0, 2.0, 1.5, 0.0]), np.array([3.0, 2.0, 1.5, 0.0])
    seen_through = sonar_cone_visible(cmap.points, cmap.normals, behind, THESIS, cmap.surfaces)
    assert np.count_nonzero(seen_through & shadow) > 10  # the thesis's model sees through it
    hidden = sonar_cone_visible(cmap.points, cmap.normals, behind, OCCLUDING, cmap.surfaces)
    assert np.count_nonzero(hidden & shadow) == 0
    assert np.count_nonzero(sonar_cone_visible(cmap.points, cmap.normals, around, OCCLUDING, cmap.surfaces) & shadow) > 10


def test_a_point_beyond_a_low_table_is_seen_over_it(tmp_path):
    cmap = room(tmp_path, PILLAR + "    height: 0.8\n")
    pose = np.array([1.0, 2.0, 1.5, 0.0])
    over = sonar_cone_visible(cmap.points, cmap.normals, pose, OCCLUDING, cmap.surfaces)
    through = sonar_cone_visible(cmap.points, cmap.normals, pose, THESIS, cmap.surfaces)
    shadow = east_wall_shadow(cmap)
    assert np.count_nonzero(over & shadow) > 10
    assert np.array_equal(over & shadow, through & shadow)


def test_a_convex_room_hides_nothing():
    """The thesis's square: occlusion on and off agree for every point, corners included, from
    random poses and their equivalents (yaw + 2 pi)."""
    square = load_map("square")
    rng = np.random.default_rng(3)
    poses = np.column_stack([rng.uniform(0.05, 4.95, (400, 2)), rng.uniform(0.0, 3.0, 400),
                             rng.choice(np.arange(16) * np.pi / 8, 400)])
    for batch in (poses, poses + [0, 0, 0, 2 * np.pi]):
        on = sonar_cone_visible(square.points, square.normals, batch, OCCLUDING, square.surfaces)
        off = sonar_cone_visible(square.points, square.normals, batch, THESIS, square.surfaces)
        assert np.array_equal(on, off)
    pairs = np.flatnonzero(off[0])
    assert sonar_cone_visible_pairs(square.points[pairs], square.normals[pairs], np.tile(poses[0], (len(pairs), 1)),
                                    OCCLUDING, square.surfaces).all()


def test_the_office_counts_its_coverable_points():
    coverage = Coverage(load_map("office"))
    assert coverage.coverable.sum() == len(coverage.map)
    assert coverage.fraction == 0.0


# --- planners, routes, marking -------------------------------------------------------------------------
def test_no_candidate_or_planned_pose_is_inside_an_obstacle_or_its_clearance(tmp_path):
    """The candidate set (greedy's and setcover's poses), Powell's cycles and the recommended views
    in a room with a pillar and a table: every pose clear of every obstacle by the candidates'
    clearance, and the set sees every coverable point."""
    table = PILLAR.replace("2.0, 1.5", "0.8, 0.6").replace("2.0, 2.5", "0.8, 1.0").replace("2.5, 2.5", "1.4, 1.0") \
        .replace("2.5, 1.5", "1.4, 0.6") + "    height: 0.75\n"
    cmap = room(tmp_path, PILLAR + table)
    assert [o.height for o in cmap.obstacles] == [3.0, 0.75]
    config = {section: values for section, values in defaults("coverage.yaml").items()}
    clearance = CandidateGrid.from_dict().clearance
    candidates = CandidateSet(Coverage.from_config(cmap, config))
    assert np.all(cmap.surfaces.clear_of_obstacles(candidates.poses[:, :3], clearance - 1e-9))
    assert candidates.coverable.all()
    powell = make_method(Coverage.from_config(cmap, config), "Powell", config)
    powell.run(max_cycles=6)
    poses = np.array([cycle.pose for cycle in powell.cycles])
    assert np.all(cmap.surfaces.clear_of_obstacles(poses[:, :3], clearance - 1e-9))
    recommended = Coverage.from_config(cmap, config)
    for _ in range(5):
        pose = recommended.recommend()
        assert recommended.fits(pose)
        recommended.mark(pose)


def test_marking_from_inside_an_obstacle_is_refused_and_marks_nothing():
    coverage = Coverage(load_map("office"))
    with pytest.raises(PoseInObstacle, match="inside an obstacle"):
        coverage.mark([2.3, 2.3, 1.0, 0.0])
    assert not coverage.seen.any()


def test_routes_between_the_sides_of_a_pillar_go_around_it(tmp_path):
    cmap = room(tmp_path, PILLAR)
    free = FreeSpace(cmap.walls, cmap.bounds[:2], 0.3, obstacles=cmap.obstacles)
    for start, goal in (([1.0, 2.0], [3.2, 2.0]), ([3.2, 1.9], [1.0, 2.1]), ([2.25, 0.6], [2.25, 3.4])):
        path = np.vstack([start, free.route(start, goal)])
        samples = np.vstack([np.linspace(a, b, 50) for a, b in zip(path[:-1], path[1:])])
        floor = np.column_stack([samples, np.zeros(len(samples))])
        assert np.all(cmap.surfaces.clear_of_obstacles(floor, 0.3 - 0.05)), (start, goal, path)
        assert np.allclose(path[-1], goal)


def test_a_cloud_map_takes_its_obstacles_from_a_file_beside_it(tmp_path):
    from plyfile import PlyData, PlyElement

    cmap = room(tmp_path, PILLAR)
    vertex = np.array([tuple(p) + tuple(n) for p, n in zip(cmap.points, cmap.normals)],
                      dtype=[(k, "f4") for k in ("x", "y", "z", "nx", "ny", "nz")])
    PlyData([PlyElement.describe(vertex, "vertex")]).write(str(tmp_path / "room.ply"))
    (tmp_path / "pillars.yaml").write_text("obstacles:\n" + PILLAR)
    (tmp_path / "cloud_room.yaml").write_text("cloud: room.ply\nobstacles: pillars.yaml\n")
    cloud = load_map(tmp_path / "cloud_room.yaml")
    assert len(cloud.obstacles) == 1 and not cloud.surfaces.is_free([[2.25, 2.0, 1.0]])[0]
    (tmp_path / "bad_room.yaml").write_text("cloud: room.ply\nobstacles: missing.yaml\n")
    with pytest.raises(MapFileError, match="obstacles file"):
        load_map(tmp_path / "bad_room.yaml")


def test_a_clearance_is_kept_whatever_the_last_bit():
    """x = 7.0 is 0.3 m from the office table's face at 6.7 m, though 7.0 - 6.7 rounds to
    0.2999999999999998: a clearance within CLEARANCE_TOLERANCE counts as kept, the same for the
    point written another way, and a centimetre short is not."""
    surfaces = load_map("office").surfaces
    on_the_clearance = [[7.0, 1.3, 0.5], [7.0 + 1e-12, 1.3, 0.5], [6.7 + 0.3, 1.3, 0.5]]
    assert surfaces.clear_of_obstacles(on_the_clearance, 0.3).all()
    assert not surfaces.clear_of_obstacles([[6.99, 1.3, 0.5]], 0.3)[0]
