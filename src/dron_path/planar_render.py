"""A ray caster for the simulator's world, which is planar: a floor with QR codes and vertical walls.

pybullet's CPU renderer costs 15-80 ms a frame here; casting one ray per pixel against the floor
plane and the wall rectangles in numpy draws the same scene in a few milliseconds, so the bottom
camera can run at the real drone's 60 fps.  The floor with its codes is a texture sampled at a
fraction of a code's module, so a module edge is placed to about a millimetre.  Colours match the
pybullet scene of ``dron_path.simulator`` (grey floor, light walls, black-on-white codes).
"""

import numpy as np

from dron_path.qr_markers import qr_modules

FLOOR_GREY = 128
WALL_GREY = 205
SKY_GREY = 40
TEXELS_PER_MODULE = 4
MAX_TEXELS = 64_000_000  # beyond this the floor texture gets coarser rather than larger


def floor_texture(markers):
    """The floor under the codes as a grey image: (texture, origin (x, y) [m], texel size [m]).

    Texture axis 0 runs along x, axis 1 along y; a one-texel border of bare floor surrounds it, so
    clipping a look-up index into the texture lands on the floor.
    """
    if not markers:
        return np.full((1, 1), FLOOR_GREY, dtype=np.uint8), np.zeros(2), 1.0
    modules = [qr_modules(marker.payload) for marker in markers]
    centres = np.array([marker.position[:2] for marker in markers], dtype=float)
    halves = np.array([marker.size / 2 for marker in markers])
    texel = min(2 * h / len(m) for h, m in zip(halves, modules)) / TEXELS_PER_MODULE
    low = (centres - halves[:, None]).min(axis=0)
    high = (centres + halves[:, None]).max(axis=0)
    texel = max(texel, float(np.sqrt(np.prod(high - low) / MAX_TEXELS)))
    origin = low - texel
    shape = np.ceil((high - low) / texel).astype(int) + 2
    texture = np.full(shape, FLOOR_GREY, dtype=np.uint8)
    for dark, centre, half in zip(modules, centres, halves):
        first = np.ceil((centre - half - origin) / texel - 0.5).astype(int)
        last = np.floor((centre + half - origin) / texel - 0.5).astype(int)
        ix, iy = np.arange(first[0], last[0] + 1), np.arange(first[1], last[1] + 1)
        # texel centres in the code's unit square; image row 0 faces +y, column 0 faces -x
        u = ((origin[0] + (ix + 0.5) * texel) - (centre[0] - half)) / (2 * half)
        v = ((origin[1] + (iy + 0.5) * texel) - (centre[1] - half)) / (2 * half)
        n = len(dark)
        column = np.clip((u * n).astype(int), 0, n - 1)
        row = np.clip(((1.0 - v) * n).astype(int), 0, n - 1)
        texture[first[0]:last[0] + 1, first[1]:last[1] + 1] = np.where(dark[np.ix_(row, column)].T, 0, 255)
    return texture, origin, texel


class PlanarScene:
    """Floor (z = 0) with flat codes, walls (Wall list) of ``wall_height`` [m]."""

    def __init__(self, walls, wall_height, markers):
        self.wall_start = np.array([wall.start for wall in walls], dtype=float).reshape(-1, 2)
        self.wall_dir = np.array([wall.end - wall.start for wall in walls], dtype=float).reshape(-1, 2)
        normals = np.array([wall.normal[:2] for wall in walls]).reshape(-1, 2)
        # shade each wall by its orientation so corners stay visible in the front camera
        self.wall_grey = (WALL_GREY - 25 * np.abs(normals[:, 0])).astype(np.uint8)
        self.wall_height = float(wall_height)
        self.texture, self.texture_origin, self.texel = floor_texture(list(markers))

    def _wall_distance(self, point):
        """Horizontal distance [m] from ``point`` (x, y) to each wall segment."""
        relative = point - self.wall_start
        length2 = np.maximum(np.sum(self.wall_dir ** 2, axis=1), 1e-12)
        s = np.clip(np.sum(relative * self.wall_dir, axis=1) / length2, 0.0, 1.0)
        return np.linalg.norm(relative - s[:, None] * self.wall_dir, axis=1)

    def cast(self, origin, directions):
        """Grey level (uint8) seen along each ray ``origin + t * directions`` (N, 3), t > 0."""
        origin = np.asarray(origin, dtype=np.float32)
        d = np.asarray(directions, dtype=np.float32)
        down = d[:, 2] < 0
        with np.errstate(divide="ignore"):
            t_floor = np.where(down, -origin[2] / np.where(down, d[:, 2], -1.0), np.inf).astype(np.float32)
        t_wall, wall_index = self._walls(origin, d, t_floor)
        grey = self._floor(origin[:2] + np.where(np.isfinite(t_floor), t_floor, 0)[:, None] * d[:, :2])
        grey[~np.isfinite(t_floor)] = SKY_GREY
        wall = t_wall < t_floor
        grey[wall] = self.wall_grey[wall_index[wall]]
        return grey

    def _walls(self, origin, d, t_floor):
        """Nearest wall hit per ray before it meets the floor: t (inf when none), the wall's index."""
        count = len(self.wall_start)
        if count == 0:
            return np.full(len(d), np.inf, dtype=np.float32), np.zeros(len(d), dtype=np.intp)
        # origin_xy + t d_xy = start + s e, by 2-D cross products; the ones involving the ray are
        # one matrix product each (rays x walls), the rest is per wall
        e = self.wall_dir.astype(np.float32)
        offset = (self.wall_start - origin[:2]).astype(np.float32)
        d_xy = np.ascontiguousarray(d[:, :2].T)
        denom = np.column_stack([e[:, 1], -e[:, 0]]) @ d_xy
        s_numerator = np.column_stack([-offset[:, 1], offset[:, 0]]) @ d_xy
        t_numerator = (offset[:, 0] * e[:, 1] - offset[:, 1] * e[:, 0])[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = t_numerator / denom
            s = s_numerator / denom
        z = origin[2] + t * d[:, 2]
        hit = (t > 0) & (s >= 0) & (s <= 1) & (z >= 0) & (z <= self.wall_height)
        t[~hit] = np.inf
        index = np.argmin(t, axis=0)
        nearest = t[index, np.arange(len(d))]
        return np.where(nearest < t_floor, nearest, np.float32(np.inf)), index

    def _floor(self, xy):
        """Grey level of floor points (N, 2) from the floor texture (bare floor outside it)."""
        cell = ((xy - self.texture_origin.astype(np.float32)) / np.float32(self.texel))
        ix = np.clip(cell[:, 0], 0, self.texture.shape[0] - 1).astype(np.intp)
        iy = np.clip(cell[:, 1], 0, self.texture.shape[1] - 1).astype(np.intp)
        return self.texture[ix, iy]

    def render(self, camera, base_position, base_rotation):
        """The (H, W, 3) uint8 image ``camera`` (MountedCamera) sees from the body's pose."""
        eye, rotation = camera.pose_in_world(np.asarray(base_position, float), np.asarray(base_rotation, float))
        rays = camera.rays_optical @ rotation.T.astype(np.float32)
        grey = self.cast(eye, rays)
        calibration = camera.calibration
        return np.repeat(grey.reshape(calibration.height, calibration.width, 1), 3, axis=2)
