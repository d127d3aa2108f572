"""QR landmark layout, payloads and modules (dron_path.world.qr_markers)."""
import numpy as np
import pytest

from dron_path.world.maps import MapFileError, load_map
from dron_path.world.qr_images import qr_modules
from dron_path.world.qr_markers import format_payload, marker_layout, parse_payload

BOX = np.array([[0.0, 2.0], [0.0, 1.0], [0.0, 3.0], [0.0, 6.3]])


def test_payload_round_trip_and_refusals():
    assert format_payload((2.5, 0.25, 0.0)) == "2.50,0.25,0.00"
    assert parse_payload("2.50,0.25,0.00") == (2.5, 0.25, 0.0)
    assert parse_payload(b" 1,2,3 ") == (1.0, 2.0, 3.0)
    for bad in ("", "1,2", "1,2,3,4", "a,b,c", "nan,1,2", "http://example.com"):
        with pytest.raises(ValueError, match="QR payload"):
            parse_payload(bad)


def test_grid_layout_fills_the_bounds():
    markers = marker_layout({"size": 0.3, "grid": {"spacing": 0.5, "margin": 0.25}}, BOX)
    centres = np.array([m.position for m in markers])
    assert len(markers) == 4 * 2
    assert centres[:, 0].min() == 0.25 and centres[:, 0].max() == 1.75
    assert np.all(centres[:, 2] == 0)


def test_list_layout_and_bad_entries():
    markers = marker_layout([{"position": [1, 0.5], "size": 0.2}], BOX)
    assert markers[0].position == (1.0, 0.5, 0.0) and markers[0].payload == "1.00,0.50,0.00"
    for bad in ([{"position": [1]}], [{"size": 0.2}], {"size": 0.3}, {"size": 0.3, "grid": {"spacing": 0.1}}, 3):
        with pytest.raises(ValueError, match="qr_markers"):
            marker_layout(bad, BOX)


def test_shipped_maps_keep_codes_inside_their_walls():
    l_map = load_map("L")
    centres = np.array([m.position[:2] for m in l_map.qr_markers])
    # no code in the L's missing quadrant (x > 2.5 and y > 2.5)
    assert not np.any((centres[:, 0] > 2.5) & (centres[:, 1] > 2.5))
    assert len(load_map("square").qr_markers) == 144


def test_bad_layout_in_a_map_file_names_the_file(tmp_path):
    path = tmp_path / "room.yaml"
    path.write_text("height: 3\nrows: 5\nspacing: 0.5\nwalls:\n  - {from: [0, 0], to: [1, 0]}\n"
                    "  - {from: [1, 0], to: [0, 1]}\n  - {from: [0, 1], to: [0, 0]}\n"
                    "qr_markers: {size: -1, grid: {spacing: 1}}\n")
    with pytest.raises(MapFileError, match="room.yaml.*size"):
        load_map(path)


def test_modules_have_finder_patterns():
    dark = qr_modules("2.50,2.50,0.00", border=2)
    assert dark.shape[0] == dark.shape[1]
    assert not dark[0].any()                        # the quiet zone
    assert dark[2, 2:9].all() and dark[8, 2:9].all()  # top-left finder square's edges
