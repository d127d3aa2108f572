"""The faces drawn with OpenCV agree with the ray caster: the bottom camera's floor as one
perspective warp (the same pixels but for texel-edge rounding, the same decoded payloads, code
corners within 1 px), and frames with walls in view, both cameras, on every map (walls, floor and
sky in the same pixels, differing only along an edge; the inner corners of L and H hide what is
behind them in both)."""
import numpy as np
import pytest
from pyzbar import pyzbar
from scipy.spatial.transform import Rotation

from dron_path.resources import config_path
from dron_path.sim.planar_render import TOP_GREY, PlanarScene
from dron_path.sim.simulator import _camera, simulator_config
from dron_path.world.maps import load_map
from dron_path.world.room import inside_room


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


def camera(name):
    spec = simulator_config({})["cameras"][name]
    return _camera(name, spec, config_path("cameras"))


def room_views(room, count, seed):
    """Body poses anywhere in the room at least 0.3 m from its walls and obstacles (over a low one
    too), at any heading, a few degrees of tilt, 0.3 m above the floor to 0.2 m under the wall tops."""
    walls, height = room.walls, room.height
    xy = np.array([wall.start for wall in walls])
    rng = np.random.default_rng(seed)
    while count:
        position = np.array([rng.uniform(xy[:, 0].min(), xy[:, 0].max()), rng.uniform(xy[:, 1].min(), xy[:, 1].max()),
                             rng.uniform(0.3, height - 0.2)])
        if not inside_room(position[None, :2], walls, clearance=0.3)[0] \
                or not room.surfaces.is_free(position[None], 0.3)[0]:
            continue
        count -= 1
        yield position, Rotation.from_euler("xyz", [rng.normal(0, 0.1), rng.normal(0, 0.1),
                                                    rng.uniform(-np.pi, np.pi)]).as_matrix()


def off_edges(drawn, cast, reach):
    """The fraction of pixels where the two images differ that have, in the ray-cast image, no
    neighbour within ``reach`` px (a square) of the value drawn there: 0 when every difference is a
    face's edge placed at most ``reach`` px apart.  Past the image's border the ray-cast image is
    taken to go on (a face's edge on the border itself)."""
    rows, columns = np.nonzero(drawn != cast)
    padded = np.pad(cast.astype(int), reach + 1, mode="constant", constant_values=-1)
    near = range(-reach, reach + 1)
    neighbours = np.stack([padded[rows + reach + 1 + dr, columns + reach + 1 + dc] for dr in near for dc in near])
    on_border = (rows < reach) | (columns < reach) | (rows >= cast.shape[0] - reach) | (columns >= cast.shape[1] - reach)
    return np.count_nonzero(~np.any(neighbours == drawn[rows, columns], axis=0) & ~on_border) / drawn.size


def only_along_edges(drawn, cast):
    """Differences are edges a pixel apart, but for a few pixels (at most 0.05 % of the image)
    where three faces meet in a corner a pixel wide, which may be off by up to 3 px."""
    return off_edges(drawn, cast, 1) < 5e-4 and off_edges(drawn, cast, 3) == 0


@pytest.mark.parametrize("map_name", ["square", "L", "H", "office"])
@pytest.mark.parametrize("camera_name", ["bottom", "front"])
def test_faces_draw_the_ray_casters_pixels(map_name, camera_name):
    room = load_map(map_name)
    scene = PlanarScene(room.walls, room.height, room.qr_markers, room.obstacles)
    mounted = camera(camera_name)
    with_walls = 0
    for position, rotation in room_views(room, 30, seed=len(map_name)):
        eye, optical = mounted.pose_in_world(position, rotation)
        drawn = scene.rasterize(mounted, eye, optical)
        cast = scene.ray_cast(mounted, eye, optical)[:, :, 0]
        assert drawn is not None, position
        differing = np.count_nonzero(drawn != cast) / drawn.size
        assert differing < 0.01, f"{100 * differing:.2f} % of pixels differ at {position}"
        assert only_along_edges(drawn, cast), position
        with_walls += bool(np.isin(cast, scene.wall_grey).any())
    assert with_walls >= 10  # the walls themselves were compared, not only floor


@pytest.mark.parametrize("camera_name, position, yaw", [
    ("bottom", [6.1, 1.3, 1.5], 0.3),   # over the table: its top fills much of the view
    ("front", [4.4, 1.3, 1.0], 0.0),    # towards the table from above its top, the wall behind it
    ("front", [1.0, 2.3, 1.0], 0.0),    # towards pillar A: what is behind it hidden
    ("front", [3.5, 2.5, 1.2], 0.0),    # facing the partition at 0.5 m
])
def test_obstacles_faces_and_tops_draw_the_ray_casters_pixels(camera_name, position, yaw):
    office = load_map("office")
    scene = PlanarScene(office.walls, office.height, office.qr_markers, office.obstacles)
    mounted = camera(camera_name)
    eye, optical = mounted.pose_in_world(np.array(position), Rotation.from_euler("z", yaw).as_matrix())
    drawn, cast = scene.rasterize(mounted, eye, optical), scene.ray_cast(mounted, eye, optical)[:, :, 0]
    assert np.count_nonzero(drawn != cast) / drawn.size < 0.01 and only_along_edges(drawn, cast), position
    assert np.isin(cast, scene.wall_grey[scene.wall_owner >= 0]).any() or (cast == TOP_GREY).any()


@pytest.mark.parametrize("map_name, position, yaw", [
    ("L", [4.0, 1.25, 1.0], np.pi * 0.8),   # from the L's foot towards its arm: the inner corner hides
    ("H", [1.0, 1.0, 1.0], np.pi / 2.2),    # up one leg of the H, its inner walls in view
])
def test_an_inner_corner_hides_the_walls_behind_it(map_name, position, yaw):
    room = load_map(map_name)
    scene = PlanarScene(room.walls, room.height, room.qr_markers)
    front = camera("front")
    eye, optical = front.pose_in_world(np.array(position), Rotation.from_euler("z", yaw).as_matrix())
    order = scene._painter_order(eye[:2])
    assert sorted(order) == list(range(len(room.walls)))
    drawn, cast = scene.rasterize(front, eye, optical), scene.ray_cast(front, eye, optical)[:, :, 0]
    assert len(np.unique(cast[np.isin(cast, scene.wall_grey)])) >= 1
    assert np.count_nonzero(drawn != cast) / drawn.size < 0.01 and only_along_edges(drawn, cast)


def test_codes_beside_a_wall_decode_as_the_ray_caster_sees_them(scene, bottom):
    # 0.5-0.9 m up, 0.35-0.6 m from a wall: the wall and a code both in the bottom camera's view
    compared = 0
    rng = np.random.default_rng(11)
    for _ in range(30):
        position = np.array([rng.uniform(0.35, 0.6), rng.uniform(0.5, 4.5), rng.uniform(0.5, 0.9)])
        rotation = Rotation.from_euler("z", rng.uniform(-np.pi, np.pi)).as_matrix()
        eye, optical = bottom.pose_in_world(position, rotation)
        if scene.floor_warp(bottom, eye, optical) is not None:
            continue  # no wall in view
        drawn, cast = scene.rasterize(bottom, eye, optical), scene.ray_cast(bottom, eye, optical)[:, :, 0]
        from_faces = {code.data for code in pyzbar.decode(drawn)}
        from_rays = {code.data for code in pyzbar.decode(cast)}
        compared += len(from_faces & from_rays)
        assert only_along_edges(drawn, cast), position
    assert compared >= 5


def test_render_draws_faces_below_the_walls_and_casts_rays_above():
    square = load_map("square")
    scene = PlanarScene(square.walls, square.height, square.qr_markers)
    front = camera("front")
    level = Rotation.from_euler("z", 0.3).as_matrix()
    eye, optical = front.pose_in_world(np.array([2.5, 2.5, 1.0]), level)
    assert np.array_equal(scene.render(front, np.array([2.5, 2.5, 1.0]), level)[:, :, 0],
                          scene.rasterize(front, eye, optical))
    eye, optical = front.pose_in_world(np.array([2.5, 2.5, square.height + 0.5]), level)
    assert scene.rasterize(front, eye, optical) is None
    assert np.array_equal(scene.render(front, np.array([2.5, 2.5, square.height + 0.5]), level),
                          scene.ray_cast(front, eye, optical))
