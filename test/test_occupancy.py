"""A scanned room with no walls given (dron_path.world.occupancy, dron_path.world.synthetic_scan):
occlusion, free space, normals and what lies below, all from the cloud itself (no roscore)."""
import numpy as np
import pytest
import yaml

from dron_path.world import synthetic_scan
from dron_path.world.maps import MapFileError, load_map

PILLAR = (2.2, 2.0, 2.6, 2.4)  # x0, y0, x1, y1 of the synthetic room's pillar [m]


@pytest.fixture(scope="module")
def scan(tmp_path_factory):
    return load_map(synthetic_scan.write(30_000, 0, tmp_path_factory.mktemp("scan")))


def test_the_generated_scan_has_a_scans_character():
    cloud = synthetic_scan.synthetic_scan(40_000, seed=1)
    assert cloud.shape == (40_000, 3) and cloud.dtype == np.float32
    west = cloud[np.abs(cloud[:, 0]) < 0.03]           # the west wall, x = 0: noise off the plane
    assert 0.003 < np.std(west[:, 0]) < 0.008
    np.testing.assert_array_equal(synthetic_scan.synthetic_scan(40_000, seed=1), cloud)  # seeded
    # returns thin with the distance from the scanner: the wall beside a station against the far end
    north = cloud[np.abs(cloud[:, 1] - 4.5) < 0.03]
    near, far = np.count_nonzero(np.abs(north[:, 0] - 1.5) < 0.5), np.count_nonzero(north[:, 0] > 5.4)
    assert near > 3 * far > 0


def test_the_pillar_hides_the_wall_behind_it_until_the_drone_goes_around(scan):
    room = scan.occupancy
    behind = np.flatnonzero((scan.points[:, 0] > 5.95) & (np.abs(scan.points[:, 1] - 2.2) < 0.15)
                            & (np.abs(scan.points[:, 2] - 1.3) < 0.3))
    assert len(behind) > 10
    targets = scan.points[behind]
    assert room.blocked(np.tile([0.8, 2.2, 1.3], (len(behind), 1)), targets).all()      # the pillar between
    assert not room.blocked(np.tile([4.5, 2.2, 1.3], (len(behind), 1)), targets).any()  # past it
    # a point on a wall is not hidden by its own surface, seen head-on or at the incidence limit
    for bearing in (0.0, np.pi / 4 - 0.05):
        origins = targets + 2.0 * np.column_stack([-np.cos(bearing) * np.ones(len(targets)),
                                                   np.sin(bearing) * np.ones(len(targets)), np.zeros(len(targets))])
        assert not room.blocked(origins, targets).any()


def test_free_space_is_the_room_the_cloud_encloses(scan):
    room = scan.occupancy
    assert room.is_free([synthetic_scan.START[:2] + (1.0,)], 0.3).all()
    inside_pillar = [0.5 * (PILLAR[0] + PILLAR[2]), 0.5 * (PILLAR[1] + PILLAR[3]), 1.0]
    outside = [-0.6, 2.0, 1.0]
    near_wall = [0.4, 2.0, 1.0]
    assert room.is_free([inside_pillar, outside, near_wall], 0.0).tolist() == [False, False, True]
    assert room.is_free([near_wall], 0.35)[0] and not room.is_free([near_wall], 0.45)[0]  # the points' clearance
    # in plan view for a flight at 0.5-2.3 m the table stands in the way, however low
    assert room.plan_free([[3.9, 1.0], [1.5, 1.0]], 0.3, (0.5, 2.3)).tolist() == [False, True]
    assert room.height_below([[3.9, 1.0]])[0] == pytest.approx(0.75, abs=0.11)   # the table's top, a voxel
    assert room.height_below([[1.5, 3.5]])[0] == pytest.approx(0.0, abs=0.11)    # the scanned floor


def test_estimated_normals_face_the_room_on_the_pillars_far_side(scan):
    """The cloud's centre lies east of the pillar: a flip towards it alone turns the pillar's east
    face's normals into the pillar; the occupancy turns them back into the room."""
    east_face = (np.abs(scan.points[:, 0] - PILLAR[2]) < 0.01) & (scan.points[:, 1] > PILLAR[1] + 0.05) \
        & (scan.points[:, 1] < PILLAR[3] - 0.05) & (scan.points[:, 2] > 0.3) & (scan.points[:, 2] < 2.3)
    west_face = (np.abs(scan.points[:, 0] - PILLAR[0]) < 0.01) & (scan.points[:, 1] > PILLAR[1] + 0.05) \
        & (scan.points[:, 1] < PILLAR[3] - 0.05) & (scan.points[:, 2] > 0.3) & (scan.points[:, 2] < 2.3)
    assert east_face.sum() > 20 and west_face.sum() > 20
    assert np.median(scan.normals[east_face, 0]) > 0.95 and np.median(scan.normals[west_face, 0]) < -0.95


def test_a_start_in_the_scan_or_a_bad_setting_is_refused_naming_it(tmp_path):
    path = synthetic_scan.write(5_000, 0, tmp_path)
    spec = yaml.safe_load(path.read_text())
    spec["start_pose"] = [2.4, 2.2, 0.0, 0.0]                       # in the pillar
    (tmp_path / "in_pillar.yaml").write_text(yaml.safe_dump(spec))
    with pytest.raises(MapFileError, match="in_pillar.yaml: occupancy: the start pose .* lies in (the scan's solid"
                                           "|a closed pocket)"):
        load_map(tmp_path / "in_pillar.yaml")
    spec["start_pose"] = list(synthetic_scan.START)
    spec["occupancy"] = {"voxle": 0.1}
    (tmp_path / "typo.yaml").write_text(yaml.safe_dump(spec))
    with pytest.raises(MapFileError, match="unknown parameter.*voxle"):
        load_map(tmp_path / "typo.yaml")
    spec["occupancy"] = {"voxel": 0.0}
    (tmp_path / "zero.yaml").write_text(yaml.safe_dump(spec))
    with pytest.raises(MapFileError, match="voxel must be positive"):
        load_map(tmp_path / "zero.yaml")


def test_routes_end_only_where_they_leave_a_pose_unmoved_and_connected(scan):
    """reachable_from: the scan's pocket between the table and the south wall (free in 3-D, cut off in
    plan view) and a pose over a box are not; the room's open floor is.  The office's poses over
    its table, which a route would move off the table, are not either."""
    from dron_path.planning.experiment import load_config
    from dron_path.planning.routes import FreeSpace
    from dron_path.world.maps import flight_bounds

    margin = load_config()["flight_margin"]
    bounds = flight_bounds(scan, margin)
    free = FreeSpace(scan.walls, scan.bounds[:2], margin["wall_clearance"], surfaces=scan.surfaces, z_range=bounds[2])
    reachable = free.reachable_from(scan.start_pose[:2])
    assert scan.surfaces.is_free([[4.2, 0.34, 0.5]], margin["wall_clearance"])[0]     # free in 3-D
    assert reachable([[4.2, 0.34], [1.5, 3.5], [5.0, 3.0], [2.4, 2.2]]).tolist() == [False, True, True, False]
    office = load_map("office")
    office_free = FreeSpace(office.walls, office.bounds[:2], margin["wall_clearance"], obstacles=office.obstacles,
                            surfaces=office.surfaces)
    table = next(o for o in office.obstacles if o.height < office.height)
    over = np.mean(table.footprint, axis=0)
    assert office_free.reachable_from(office.start_pose[:2])([over, office.start_pose[:2]]).tolist() == [False, True]


def test_a_scan_is_planned_and_flown_ideally_to_every_coverable_point(tmp_path):
    """Offline, the ideal flight: setcover over a small scan sees every coverable point, every goal
    reached (none in a pocket no route reaches), the floor and ceiling not counted."""
    import collections

    from dron_path.coverage.coverage import Coverage
    from dron_path.mission.ideal_flight import fly_ideally
    from dron_path.planning.experiment import load_config

    config = load_config()
    config["sonar"]["occlusion"] = True
    room = load_map(synthetic_scan.write(8_000, 0, tmp_path))
    coverage = Coverage.from_config(room, config)
    log = fly_ideally(coverage, "setcover", config, 1.0, 500)
    assert coverage.fraction == 1.0
    assert collections.Counter(cycle.outcome for cycle in log.cycles) == {"succeeded": len(log.cycles)}
    facing_up_or_down = np.abs(room.normals[:, 2]) > 0.9  # the floor, the ceiling, the tops
    assert facing_up_or_down.mean() > 0.3 and not coverage.coverable[facing_up_or_down].any()
    reached = np.array([cycle.reached for cycle in log.cycles])
    assert room.surfaces.is_free(reached[:, :3], 0.3).all()
