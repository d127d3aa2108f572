"""Maps: the thesis's square room exactly, L and H, PLY/PCD clouds, and refused bad files."""
import numpy as np
import pytest

from dron_path.world.maps import MapFileError, load_map

SQ = np.sqrt(0.5)


@pytest.fixture(scope="module")
def square():
    return load_map("square")


def test_square_has_the_thesis_point_count_bounds_and_order(square):
    assert len(square) == (2 * 51 + 2 * 49) * 50 == 10000
    np.testing.assert_allclose(square.points.min(axis=0), [0, 0, 0])
    np.testing.assert_allclose(square.points.max(axis=0), [5, 5, 2.94])
    # wall 1 (y = 0) holds x = 0 .. 5 including both corners, z fastest (§4.4.2's loops)
    np.testing.assert_allclose(square.points[:3], [[0, 0, 0], [0, 0, 0.06], [0, 0, 0.12]])
    np.testing.assert_allclose(square.points[50], [0.1, 0, 0])
    np.testing.assert_allclose(square.points[2549], [5, 0, 2.94])
    # wall 2 (x = 5) from y = 0.1 to 4.9, wall 3 (y = 5) from x = 5 back to 0, wall 4 (x = 0) 4.9 .. 0.1
    np.testing.assert_allclose(square.points[2550], [5, 0.1, 0])
    np.testing.assert_allclose(square.points[2550 + 49 * 50 - 1], [5, 4.9, 2.94])
    np.testing.assert_allclose(square.points[5000], [5, 5, 0])
    np.testing.assert_allclose(square.points[7550 - 50], [0, 5, 0])
    np.testing.assert_allclose(square.points[7550], [0, 4.9, 0])
    np.testing.assert_allclose(square.points[-1], [0, 0.1, 2.94])
    assert len(np.unique(square.points.round(6), axis=0)) == 10000
    np.testing.assert_allclose(square.bounds, [[0, 5], [0, 5], [0, 3], [0, 2 * np.pi]])


def test_square_normals_point_into_the_room_with_diagonal_corners(square):
    n = square.normals
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0)
    np.testing.assert_allclose(n[0], [SQ, SQ, 0])          # corner (0, 0): thesis (0.5, 0.5, 0)
    np.testing.assert_allclose(n[2500], [-SQ, SQ, 0])      # corner (5, 0)
    np.testing.assert_allclose(n[5000], [-SQ, -SQ, 0])     # corner (5, 5)
    np.testing.assert_allclose(n[7500], [SQ, -SQ, 0])      # corner (0, 5)
    np.testing.assert_allclose(n[100], [0, 1, 0])
    np.testing.assert_allclose(n[3000], [-1, 0, 0])
    np.testing.assert_allclose(n[6000], [0, -1, 0])
    np.testing.assert_allclose(n[9000], [1, 0, 0])
    inward = (np.array([2.5, 2.5, 0]) - square.points)[:, :2]
    assert np.all(np.einsum("ij,ij->i", n[:, :2], inward) > 0)


@pytest.mark.parametrize("name, count", [("L", 12000), ("H", 18000)])
def test_L_and_H_share_the_square_sampling(name, count):
    m = load_map(name)
    assert len(m) == count
    assert len(np.unique(m.points.round(6), axis=0)) == count
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0)
    z = np.unique(m.points[:, 2].round(6))
    np.testing.assert_allclose(z, np.arange(50) * 0.06, atol=1e-9)


def test_L_inner_corner_normal_points_into_the_corridor():
    m = load_map("L")
    corner = np.flatnonzero(np.all(np.isclose(m.points[:, :2], [2.5, 2.5]), axis=1))
    assert len(corner) == 50
    np.testing.assert_allclose(m.normals[corner[0]], [-SQ, -SQ, 0])


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, complaint", [
    ("height: [", "not valid YAML"),
    ("- 1\n- 2\n", "expected a mapping"),
    ("height: 3\nrows: 50\nspacing: 0.1\n", "walls must be a non-empty list"),
    ("height: -3\nrows: 50\nspacing: 0.1\nwalls: [{from: [0, 0], to: [1, 0]}]\n", "height must be a positive"),
    ("height: 3\nrows: 2.5\nspacing: 0.1\nwalls: [{from: [0, 0], to: [1, 0]}]\n", "rows must be a whole number"),
    ("height: 3\nrows: 50\nspacing: 0.1\nwalls: [{from: [0, 0], to: [1]}]\n", "walls.to|to must be a list of 2"),
    ("height: 3\nrows: 50\nspacing: 0.1\nwalls: [{from: [0, 0], to: [0, 0]}]\n", "zero length"),
    ("height: 3\nrows: 50\nspacing: 0.1\nwalls: [{from: [0, .nan], to: [1, 0]}]\n", "finite numbers"),
    ("height: 3\nrows: 50\nspacing: 0.1\nwalls: [{from: [0, 0], to: [1, 0], corners: some}]\n", "corners must be one of"),
])  # bounds, start_pose, open and crossing walls, clouds: test_malformed_maps.py
def test_bad_map_files_are_refused_naming_file_and_fault(tmp_path, text, complaint):
    path = _write(tmp_path, "bad.yaml", text)
    with pytest.raises(MapFileError, match=complaint) as error:
        load_map(path)
    assert str(path) in str(error.value)


def test_missing_map_file_is_refused(tmp_path):
    with pytest.raises(MapFileError, match="no such map file.*shipped maps: H, L, office, square"):
        load_map("nowhere")
    with pytest.raises(MapFileError, match="no such map file"):
        load_map(tmp_path / "gone.yaml")


def _facing_patches():
    """Two 1 x 1 m wall patches facing each other across x = 0 .. 2 (normals +x and -x)."""
    y, z = np.meshgrid(np.arange(0, 1.0, 0.1), np.arange(0, 1.0, 0.1))
    wall = np.column_stack([np.zeros(y.size), y.ravel(), z.ravel()])
    return np.vstack([wall, wall + [2.0, 0.0, 0.0]])


def test_ply_cloud_with_and_without_normals(tmp_path):
    from plyfile import PlyData, PlyElement

    points = load_map("square").points
    normals = load_map("square").normals
    with_normals = np.array([tuple(p) + tuple(n) for p, n in zip(points, normals)],
                            dtype=[(k, "f4") for k in ("x", "y", "z", "nx", "ny", "nz")])
    PlyData([PlyElement.describe(with_normals, "vertex")]).write(str(tmp_path / "room.ply"))
    m = load_map(tmp_path / "room.ply")
    assert len(m) == 10000
    np.testing.assert_allclose(m.normals, normals, atol=1e-6)
    bare = np.array([tuple(p) for p in points], dtype=[(k, "f4") for k in "xyz"])
    PlyData([PlyElement.describe(bare, "vertex")], text=True).write(str(tmp_path / "bare.ply"))
    estimated = load_map(tmp_path / "bare.ply").normals
    # away from corners and edges the estimate is the wall's normal, facing into the room
    plain = (np.max(np.minimum(points[:, :2], 5 - points[:, :2]), axis=1) > 0.3) & (points[:, 2] > 0.2) & (points[:, 2] < 2.7)
    assert plain.sum() > 7000
    np.testing.assert_allclose(np.einsum("ij,ij->i", estimated[plain], normals[plain]), 1.0, atol=1e-3)


def test_pcd_ascii_and_binary(tmp_path):
    pts = _facing_patches().astype(np.float32)
    header = ("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
              f"WIDTH {len(pts)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\n")
    _write(tmp_path, "a.pcd", header + "DATA ascii\n" + "\n".join(" ".join(map(str, p)) for p in pts) + "\n")
    (tmp_path / "b.pcd").write_bytes((header + "DATA binary\n").encode() + pts.tobytes())
    for name in ("a.pcd", "b.pcd"):
        m = load_map(tmp_path / name)
        np.testing.assert_allclose(m.points, pts, atol=1e-6)
        np.testing.assert_allclose(m.normals[:, 0], np.sign(1.0 - pts[:, 0]), atol=1e-6)
    (tmp_path / "c.pcd").write_bytes((header + "DATA binary_compressed\n").encode() + b"\0" * 16)
    with pytest.raises(MapFileError, match="c.pcd: PCD DATA 'binary_compressed' is not supported"):
        load_map(tmp_path / "c.pcd")
    _write(tmp_path, "d.pcd", "VERSION 0.7\nFIELDS x y\n")
    with pytest.raises(MapFileError, match="d.pcd: PCD header"):
        load_map(tmp_path / "d.pcd")
    _write(tmp_path, "e.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n")
    with pytest.raises(MapFileError, match="e.ply"):
        load_map(tmp_path / "e.ply")


def test_yaml_can_point_at_a_cloud(tmp_path):
    pts = _facing_patches()
    header = ("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
              f"WIDTH {len(pts)}\nHEIGHT 1\nPOINTS {len(pts)}\nDATA ascii\n")
    _write(tmp_path, "patch.pcd", header + "\n".join(" ".join(map(str, p)) for p in pts) + "\n")
    path = _write(tmp_path, "patch.yaml", "cloud: patch.pcd\nnormals_viewpoint: [1, 0.5, 0.5]\nstart_pose: [1, 0.5, 0, 3.14]\n")
    m = load_map(path)
    np.testing.assert_allclose(m.normals[:, 0], np.sign(1.0 - pts[:, 0]), atol=1e-6)
    np.testing.assert_allclose(m.start_pose, [1, 0.5, 0, 3.14])
    _write(tmp_path, "gone.yaml", "cloud: nothing.ply\n")
    with pytest.raises(MapFileError, match="nothing.ply: no such file"):
        load_map(tmp_path / "gone.yaml")
