"""qr_marker's geometry (dron_path.localization.landmarks) against a simulated view of a code."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dron_path.localization.landmarks import (
    OBJECT_IN_WORLD,
    MapCodes,
    attitude_from_code,
    base_position,
    position_variance,
)
from dron_path.world.maps import load_map
from dron_path.world.qr_markers import parse_payload

MOUNT_ROTATION = Rotation.from_euler("xyz", [np.pi, 0.0, np.pi / 2]).as_matrix()  # ardrone_base_bottomcam
MOUNT_TRANSLATION = np.array([0.0, -0.02, 0.0])


def code_in_camera(base, attitude, code_world):
    """The pose (R_co, t_co) a perfect tracker reports for a floor code."""
    camera_rotation = attitude @ MOUNT_ROTATION
    camera_position = base + attitude @ MOUNT_TRANSLATION
    t_co = camera_rotation.T @ (code_world - camera_position)
    R_co = camera_rotation.T @ OBJECT_IN_WORLD
    return R_co, t_co


@pytest.mark.parametrize("rpy", [(0, 0, 0), (0.05, -0.08, 1.2), (0.0, 0.1, -2.5)])
def test_position_and_attitude_are_recovered(rpy):
    attitude = Rotation.from_euler("xyz", rpy).as_matrix()
    base = np.array([2.3, 1.7, 1.4])
    code = np.array([2.25, 1.85, 0.0])
    R_co, t_co = code_in_camera(base, attitude, code)
    assert t_co[2] > 0                                          # the code is in front of the camera
    np.testing.assert_allclose(attitude_from_code(R_co, MOUNT_ROTATION), attitude, atol=1e-12)
    np.testing.assert_allclose(base_position(code, t_co, MOUNT_ROTATION, MOUNT_TRANSLATION, attitude), base, atol=1e-12)


def test_variance_grows_with_distance():
    assert position_variance(2.0) == pytest.approx(4 * position_variance(1.0))
    assert position_variance(0.0) > 0


def test_a_payload_must_name_one_of_the_maps_codes():
    square = load_map("square")
    codes = MapCodes([marker.position for marker in square.qr_markers], 0.05, square.name)
    for marker in square.qr_markers:
        codes.check(parse_payload(marker.payload))  # every printed payload of the map passes
    first = np.array(square.qr_markers[0].position, float)
    codes.check(first + [0.03, -0.03, 0.0])  # within the tolerance: rounding, a hand-made map
    with pytest.raises(ValueError, match="map square has none"):
        codes.check(first + [0.2, 0.0, 0.0])  # between the codes: a spoofed or foreign code
    with pytest.raises(ValueError, match="has no codes"):
        MapCodes([], 0.05, "bare").check(first)
