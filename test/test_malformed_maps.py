"""Forty-odd malformed map files, each refused by the loader with the file and the fault named
(MapFileError, never another exception): YAML that is truncated or of the wrong types, walls that do
not close into one loop or cross, bad PLY and PCD clouds."""
import numpy as np
import pytest
from plyfile import PlyData, PlyElement

from dron_path.resources import config_path
from dron_path.world.maps import MapFileError, load_map

SQUARE = config_path("maps/square.yaml").read_text()
HEAD = "height: 3\nrows: 5\nspacing: 0.5\n"
ROOM = ("walls:\n  - {from: [0, 0], to: [4, 0]}\n  - {from: [4, 0], to: [4, 4]}\n  - {from: [4, 4], to: [0, 4]}\n"
        "  - {from: [0, 4], to: [0, 0]}\n")


def room(**replace):
    """HEAD + ROOM + extra keys, with any line of HEAD replaced."""
    text = HEAD + ROOM
    for key, value in replace.items():
        text += f"{key}: {value}\n"
    return text


YAML_CASES = {
    "truncated_bracket": ("height: [", "not valid YAML"),
    "truncated_mid_walls": (SQUARE[:SQUARE.index("corners: none") + 5], "not valid YAML|walls"),
    "a_list": ("- 1\n- 2\n", "expected a mapping"),
    "a_number": ("42\n", "expected a mapping"),
    "empty": ("", "expected a mapping"),
    "height_a_word": (HEAD.replace("3", "three") + ROOM, "height must be a positive number"),
    "height_negative": (HEAD.replace("3", "-3") + ROOM, "height must be a positive number"),
    "height_true": (HEAD.replace("3", "true") + ROOM, "height must be a positive number"),
    "rows_fraction": (HEAD.replace("rows: 5", "rows: 2.5") + ROOM, "rows must be a whole number"),
    "rows_zero": (HEAD.replace("rows: 5", "rows: 0") + ROOM, "rows must be a positive number"),
    "spacing_missing": (HEAD.replace("spacing: 0.5\n", "") + ROOM, "spacing must be a positive number"),
    "walls_missing": (HEAD, "walls must be a non-empty list"),
    "walls_a_mapping": (HEAD + "walls: {from: [0, 0], to: [1, 0]}\n", "walls must be a non-empty list"),
    "walls_empty": (HEAD + "walls: []\n", "walls must be a non-empty list"),
    "wall_a_list": (HEAD + "walls: [[0, 0, 1, 0]]\n", r"walls\[0\] must be a mapping"),
    "wall_three_numbers": (HEAD + ROOM.replace("from: [0, 0], to: [4, 0]", "from: [0, 0, 0], to: [4, 0]"),
                           "from must be a list of 2 finite numbers"),
    "wall_nan": (HEAD + ROOM.replace("to: [4, 4]}", "to: [4, .nan]}", 1), "to must be a list of 2 finite numbers"),
    "wall_inf": (HEAD + ROOM.replace("from: [0, 4]", "from: [.inf, 4]"), "from must be a list of 2 finite numbers"),
    "wall_words": (HEAD + ROOM.replace("from: [0, 0], to: [4, 0]", "from: 'a,b', to: [4, 0]"), "from must be a list"),
    "wall_zero_length": (HEAD + "walls: [{from: [1, 1], to: [1, 1]}]\n", "zero length"),
    "corners_unknown": (HEAD + ROOM.replace("to: [4, 0]}", "to: [4, 0], corners: some}"), "corners must be one of"),
    "walls_open": (HEAD + "\n".join(ROOM.splitlines()[:4]) + "\n", "the walls do not close"),
    "walls_gap": (HEAD + ROOM.replace("from: [4, 4], to: [0, 4]", "from: [4, 4.5], to: [0, 4]"),
                  r"walls\[1\] ends at \[4.0, 4.0\] but walls\[2\] starts at \[4.0, 4.5\]"),
    "two_loops": (HEAD + ROOM + "  - {from: [1, 1], to: [2, 1]}\n  - {from: [2, 1], to: [2, 2]}\n"
                  "  - {from: [2, 2], to: [1, 1]}\n", "one closed loop"),
    "bow_tie": (HEAD + "walls:\n  - {from: [0, 0], to: [4, 4]}\n  - {from: [4, 4], to: [4, 0]}\n"
                "  - {from: [4, 0], to: [0, 4]}\n  - {from: [0, 4], to: [0, 0]}\n", r"walls\[0\] and walls\[2\] cross"),
    "clockwise": (HEAD + "walls:\n  - {from: [0, 0], to: [0, 4]}\n  - {from: [0, 4], to: [4, 4]}\n"
                  "  - {from: [4, 4], to: [4, 0]}\n  - {from: [4, 0], to: [0, 0]}\n", "run clockwise"),
    "two_walls": (HEAD + "walls:\n  - {from: [0, 0], to: [1, 0]}\n  - {from: [1, 0], to: [0, 0]}\n",
                  "cannot close a room"),
    "bounds_a_list": (room(bounds="[0, 1]"), "bounds must be a mapping"),
    "bounds_reversed": (room(bounds="{x: [4, 0]}"), "bounds.x must be"),
    "bounds_nan": (room(bounds="{y: [0, .nan]}"), "y must be a list of 2 finite numbers"),
    "start_pose_short": (room(start_pose="[1, 2]"), "start_pose must be a list of 4"),
    "start_pose_words": (room(start_pose="here"), "start_pose must be a list of 4"),
    "markers_negative_size": (room(qr_markers="{size: -1, grid: {spacing: 1}}"), "size"),
    "markers_a_string": (room(qr_markers="lots"), "qr_markers"),
    "cloud_missing": ("cloud: nowhere.ply\n", "nowhere.ply"),
}


@pytest.mark.parametrize("case", sorted(YAML_CASES))
def test_a_malformed_yaml_map_is_refused_by_file_and_fault(tmp_path, case):
    text, fault = YAML_CASES[case]
    path = tmp_path / f"{case}.yaml"
    path.write_text(text)
    with pytest.raises(MapFileError, match=fault) as refused:
        load_map(path)
    assert str(path.name) in str(refused.value)


def _ply(path, elements, text=False):
    PlyData(elements, text=text).write(str(path))


def _pcd_header(points, count=None, data="binary", size="4 4 4"):
    count = len(points) if count is None else count
    return (f"VERSION 0.7\nFIELDS x y z\nSIZE {size}\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {count}\nHEIGHT 1\n"
            f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {count}\nDATA {data}\n").encode()


POINTS = np.random.default_rng(0).uniform(0, 4, (50, 3)).astype(np.float32)


def write_cloud(path, case):
    xyz = np.array([tuple(p) for p in POINTS], dtype=[(k, "f4") for k in "xyz"])
    if case == "ply_no_points":
        _ply(path, [PlyElement.describe(xyz[:0], "vertex")])
    elif case == "ply_no_vertex_element":
        _ply(path, [PlyElement.describe(np.array([(1,)], dtype=[("flag", "i4")]), "face")])
    elif case == "ply_garbage":
        path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 9\ngarbage\x00\x01")
    elif case == "ply_empty_file":
        path.write_bytes(b"")
    elif case == "ply_no_z":
        _ply(path, [PlyElement.describe(np.array([tuple(p[:2]) for p in POINTS], dtype=[("x", "f4"), ("y", "f4")]),
                                        "vertex")])
    elif case == "ply_nan_points":
        bad = xyz.copy()
        bad["z"][3] = np.nan
        _ply(path, [PlyElement.describe(bad, "vertex")], text=True)
    elif case == "pcd_binary_header_lies":
        path.write_bytes(_pcd_header(POINTS, count=1000) + POINTS.tobytes())
    elif case == "pcd_ascii_count_lies":
        body = "\n".join(" ".join(map(str, p)) for p in POINTS)
        path.write_bytes(_pcd_header(POINTS, count=60, data="ascii") + body.encode())
    elif case == "pcd_no_data_line":
        path.write_bytes(b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n")
    elif case == "pcd_bad_size":
        path.write_bytes(_pcd_header(POINTS, size="4 4 three") + POINTS.tobytes())
    elif case == "pcd_three_points":
        path.write_bytes(_pcd_header(POINTS[:3]) + POINTS[:3].tobytes())


CLOUD_CASES = {
    "ply_no_points": ("ply", "at least 4 points"),
    "ply_no_vertex_element": ("ply", "no vertex element"),
    "ply_garbage": ("ply", "unreadable PLY"),
    "ply_empty_file": ("ply", "unreadable PLY"),
    "ply_no_z": ("ply", "no z field"),
    "ply_nan_points": ("ply", "non-finite coordinates"),
    "pcd_binary_header_lies": ("pcd", "shorter than 1000 points"),
    "pcd_ascii_count_lies": ("pcd", "says 60 points, found 50"),
    "pcd_no_data_line": ("pcd", "header ends before DATA"),
    "pcd_bad_size": ("pcd", "bad PCD header"),
    "pcd_three_points": ("pcd", "at least 4 points"),
}


@pytest.mark.parametrize("case", sorted(CLOUD_CASES))
def test_a_malformed_cloud_is_refused_by_file_and_fault(tmp_path, case):
    suffix, fault = CLOUD_CASES[case]
    path = tmp_path / f"{case}.{suffix}"
    write_cloud(path, case)
    with pytest.raises(MapFileError, match=fault) as refused:
        load_map(path)
    assert path.name in str(refused.value)


def test_at_least_thirty_cases():
    assert len(YAML_CASES) + len(CLOUD_CASES) >= 30


def test_the_shipped_maps_are_single_counter_clockwise_loops():
    for name in ("square", "L", "H"):
        assert len(load_map(name).walls) >= 4
