"""The bottom camera's floor drawn as one perspective warp agrees with the ray caster: the same
pixels (but for texel-edge rounding), the same decoded payloads, code corners within 1 px; frames
with a wall in view go to the ray caster."""
import numpy as np
import pytest
from pyzbar import pyzbar
from scipy.spatial.transform import Rotation

from dron_path.resources import config_path
from dron_path.sim.planar_render import PlanarScene
from dron_path.sim.simulator import _camera, simulator_config
from dron_path.world.maps import load_map


@pytest.fixture(scope="module")
def bottom():
    spec = simulator_config({})["cameras"]["bottom"]
    return _camera("bottom", spec, config_path("cameras"))


@pytest.fixture(scope="module")
def scene():
    square = load_map("square")
    return PlanarScene(square.walls, square.height, square.qr_markers)


def views(count, seed=2, top=2.0):
    """Body poses over the square's middle, level or tilted a few degrees, 0.5 m to ``top`` up."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        position = np.array([rng.uniform(1.5, 3.5), rng.uniform(1.5, 3.5), rng.uniform(0.5, top)])
        rotation = Rotation.from_euler("xyz", [rng.normal(0, 0.05), rng.normal(0, 0.05), rng.uniform(-np.pi, np.pi)])
        yield position, rotation.as_matrix()


def both(scene, camera, position, rotation):
    eye, optical = camera.pose_in_world(position, rotation)
    return scene.floor_warp(camera, eye, optical), scene.ray_cast(camera, eye, optical)[:, :, 0]


def test_the_warp_draws_the_ray_casters_pixels(scene, bottom):
    warped_frames = 0
    for position, rotation in views(40):
        warped, cast = both(scene, bottom, position, rotation)
        if warped is None:
            continue
        warped_frames += 1
        differing = np.count_nonzero(warped != cast) / warped.size
        assert differing < 0.01, f"{100 * differing:.2f} % of pixels differ at {position}"
    assert warped_frames >= 30  # the middle of the room at these heights: floor only


def test_codes_decode_the_same_with_corners_within_a_pixel(scene, bottom):
    compared = 0
    # up to 1.4 m, where a module spans 2 px or more: higher, zbar is at its limit and a 1 % pixel
    # difference can flip a decode either way
    for position, rotation in views(25, seed=7, top=1.4):
        warped, cast = both(scene, bottom, position, rotation)
        if warped is None:
            continue
        from_warp = {code.data: np.array(code.polygon, float) for code in pyzbar.decode(warped)}
        from_rays = {code.data: np.array(code.polygon, float) for code in pyzbar.decode(cast)}
        # a code cut by the frame's edge may decode in one and not the other; any other must match
        for payload in set(from_warp) ^ set(from_rays):
            corners = from_warp.get(payload, from_rays.get(payload))
            assert corners.min() <= 3 or corners[:, 0].max() >= 320 - 4 or corners[:, 1].max() >= 240 - 4, \
                (payload, position)
        for payload, corners in from_warp.items():
            if payload in from_rays and len(corners) == 4 and len(from_rays[payload]) == 4:
                # the same corners, whichever one zbar lists first
                distances = [np.abs(np.roll(corners, k, axis=0) - from_rays[payload]).max() for k in range(4)]
                assert min(distances) <= 1.0, (payload, corners, from_rays[payload])
                compared += 1
    assert compared >= 10


def test_a_wall_in_view_sends_the_frame_to_the_ray_caster(scene, bottom):
    # 2 m up, 0.4 m from the x = 0 wall: the wall is in the bottom camera's view
    eye, optical = bottom.pose_in_world(np.array([0.4, 2.5, 2.0]), np.eye(3))
    assert scene.floor_warp(bottom, eye, optical) is None
    # ... and at 0.5 m up above the same spot it is not
    eye, optical = bottom.pose_in_world(np.array([0.6, 2.5, 0.5]), np.eye(3))
    assert scene.floor_warp(bottom, eye, optical) is not None


def test_render_picks_the_warp_and_agrees(scene, bottom):
    position, rotation = np.array([2.5, 2.5, 1.0]), np.eye(3)
    image = scene.render(bottom, position, rotation)
    eye, optical = bottom.pose_in_world(position, rotation)
    assert image.shape == (240, 320, 3) and np.array_equal(image[:, :, 0], scene.floor_warp(bottom, eye, optical))
