"""A renderer for the simulator's world, which is planar: a floor with QR codes, vertical walls and
the obstacles' vertical faces and flat tops.

pybullet's CPU renderer costs 15-80 ms a frame here.  Each face of this world is a plane, so a
frame is drawn face by face with OpenCV (the floor one perspective warp of its texture, each wall
a filled polygon, far to near) in one to two milliseconds, and the bottom camera runs at the real
drone's 60 fps.  A numpy ray caster (one ray per pixel against the floor plane and the wall
rectangles) is the reference the faces are tested against, and draws what they cannot.  The floor
with its codes is a texture sampled at a fraction of a code's module, so a module edge is placed to
about a millimetre.  Colours match the pybullet scene of ``dron_path.sim.simulator`` (grey floor, light walls, black-on-white codes).
"""

import cv2
import numpy as np
from matplotlib.path import Path as Polygon

from dron_path.world.qr_images import qr_modules

FLOOR_GREY = 128
WALL_GREY = 205
OBSTACLE_GREY = 170  # an obstacle's faces, darker than the room's walls
TOP_GREY = 95        # a low obstacle's top, darker than the floor
SKY_GREY = 40
TEXELS_PER_MODULE = 4
MAX_TEXELS = 64_000_000  # beyond this the floor texture gets coarser rather than larger
WARP_MARGIN = 0.02  # [m] a wall this close to the view's floor shadow sends the frame to the ray caster


def _walls_meet_polygon(starts, directions, polygon):
    """True when any wall segment (start, start + direction) touches the convex polygon (K, 2, ccw)."""
    if len(starts) == 0:
        return False
    edges = np.roll(polygon, -1, axis=0) - polygon
    ends = starts + directions

    def inside(points):  # (N, 2) strictly inside or on the ccw polygon
        cross = edges[None, :, 0] * (points[:, None, 1] - polygon[None, :, 1]) \
            - edges[None, :, 1] * (points[:, None, 0] - polygon[None, :, 0])
        return np.all(cross >= 0, axis=1)

    if np.any(inside(starts)) or np.any(inside(ends)):
        return True
    # a segment crossing an edge: each one's ends on opposite sides of the other
    d = directions[:, None, :]
    r = polygon[None, :, :] - starts[:, None, :]
    denominator = d[..., 0] * edges[None, :, 1] - d[..., 1] * edges[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (r[..., 0] * edges[None, :, 1] - r[..., 1] * edges[None, :, 0]) / denominator
        u = (r[..., 0] * d[..., 1] - r[..., 1] * d[..., 0]) / denominator
    return bool(np.any((t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)))


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _hides(starts, ends, eps):
    """``hides[a, b]``: wall a lies between the eye (the origin) and part of wall b, for walls given
    by their ends relative to the eye, (N, 2) each, that do not cross.

    Two walls' views overlap when a direction (not a shared end) sees both.  Of two such walls one
    lies wholly on one side of the other's line, which decides which is in front; collinear ones go
    by distance."""
    a0, a1 = starts[:, None, :], ends[:, None, :]
    b0, b1 = starts[None, :, :], ends[None, :, :]

    def inside(d, u0, u1):  # direction d strictly within the view of (u0, u1), less than half a turn
        turn = _cross(u0, u1)
        return (turn * _cross(u0, d) > eps) & (turn * _cross(d, u1) > eps)

    same_view = (((np.abs(_cross(a0, b0)) <= eps) & (np.abs(_cross(a1, b1)) <= eps))
                 | ((np.abs(_cross(a0, b1)) <= eps) & (np.abs(_cross(a1, b0)) <= eps))) \
        & (np.sum((a0 + a1) * (b0 + b1), axis=-1) > 0)
    overlap = inside(b0, a0, a1) | inside(b1, a0, a1) | inside(a0, b0, b1) | inside(a1, b0, b1) | same_view
    edge_a, edge_b = a1 - a0, b1 - b0
    eye_a, eye_b = _cross(edge_a, -a0), _cross(edge_b, -b0)  # the eye's side of each line
    b_side = np.stack([_cross(edge_a, b0 - a0), _cross(edge_a, b1 - a0)]) * eye_a
    a_side = np.stack([_cross(edge_b, a0 - b0), _cross(edge_b, a1 - b0)]) * eye_b
    b_near, a_near = b_side.min(axis=0) >= -eps, a_side.min(axis=0) >= -eps
    a_beyond, b_beyond = a_side.max(axis=0) <= eps, b_side.max(axis=0) <= eps
    nearer = np.hypot(*np.moveaxis(a0 + a1, -1, 0)) < np.hypot(*np.moveaxis(b0 + b1, -1, 0))
    in_front = np.where(b_near != a_near, a_near,
                        np.where(~b_near & a_beyond, False, np.where(~b_near & b_beyond, True, nearer)))
    hides = overlap & in_front
    np.fill_diagonal(hides, False)
    return hides


def _clip(polygon, normal, offset):
    """The part of a convex polygon (N, D) where ``points @ normal >= offset`` (Sutherland-Hodgman)."""
    if len(polygon) == 0:
        return polygon
    side = polygon @ normal - offset
    kept = []
    for i in range(len(polygon)):
        j = (i + 1) % len(polygon)
        if side[i] >= 0:
            kept.append(polygon[i])
        if (side[i] >= 0) != (side[j] >= 0):
            kept.append(polygon[i] + (polygon[j] - polygon[i]) * (side[i] / (side[i] - side[j])))
    return np.array(kept).reshape(-1, polygon.shape[1])


NEAR = 1e-3  # [m] the near clipping distance of the wall polygons
WALL_NEAREST = 0.01  # [m] a camera nearer a wall than this goes to the ray caster: the near clip would show
# (a ray within 70 degrees of the optical axis meets a wall this far at an optical depth > 3 NEAR)
SUBPIXEL_BITS = 4


def _frustum_planes(calibration):
    """The view frustum in the optical frame, a pixel beyond the image on every side, as
    (normal, offset) half-spaces ``p @ normal >= offset``: so clipped polygons project to bounded pixels."""
    K = calibration.K
    width, height = calibration.width, calibration.height
    z = np.array([0.0, 0.0, 1.0])
    return [(z, NEAR),
            (K[0] + 1.5 * z, 0.0),                 # u >= -1.5
            ((width + 0.5) * z - K[0], 0.0),       # u <= width + 0.5
            (K[1] + 1.5 * z, 0.0),                 # v >= -1.5
            ((height + 0.5) * z - K[1], 0.0)]      # v <= height + 0.5


def _fill(image, pixels, grey, convex=True):
    """Fill the polygon with vertices at ``pixels`` (N, 2; pixel centres at integers); a concave one
    (an obstacle's top) through fillPoly."""
    points = np.round(pixels * (1 << SUBPIXEL_BITS)).astype(np.int32)
    if convex:
        cv2.fillConvexPoly(image, points, grey, lineType=cv2.LINE_8, shift=SUBPIXEL_BITS)
    else:
        cv2.fillPoly(image, [points], grey, lineType=cv2.LINE_8, shift=SUBPIXEL_BITS)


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
    """Floor (z = 0) with flat codes, walls (Wall list) of ``wall_height`` [m], and obstacles
    (dron_path.world.maps.Obstacle): their faces, and the tops of those lower than the walls.

    The room's walls and the obstacles' faces are one list of faces, each with its own top; a low
    obstacle's top is drawn with its obstacle's faces, after those facing away from the eye."""

    def __init__(self, walls, wall_height, markers, obstacles=()):
        faces = [(w, float(wall_height), -1) for w in walls]
        faces += [(w, float(o.height), k) for k, o in enumerate(obstacles) for w in o.walls]
        self.wall_start = np.array([w.start for w, _, _ in faces], dtype=float).reshape(-1, 2)
        self.wall_dir = np.array([w.end - w.start for w, _, _ in faces], dtype=float).reshape(-1, 2)
        self.wall_top = np.array([top for _, top, _ in faces], dtype=float)
        self.wall_owner = np.array([owner for _, _, owner in faces], dtype=int)
        normals = np.array([w.normal[:2] for w, _, _ in faces]).reshape(-1, 2)
        self.wall_normal = normals
        # shade each face by its orientation so corners stay visible in the front camera
        base = np.where(self.wall_owner < 0, WALL_GREY, OBSTACLE_GREY)
        self.wall_grey = (base - 25 * np.abs(normals[:, 0])).astype(np.uint8)
        self.wall_height = float(wall_height)
        # the tops below the walls' (a full-height obstacle's top is never seen from inside the room)
        self.tops = [(k, np.array([w.start for w in o.walls], dtype=float), float(o.height))
                     for k, o in enumerate(obstacles) if o.height < wall_height]
        self.top_paths = [Polygon(footprint) for _, footprint, _ in self.tops]
        self.texture, self.texture_origin, self.texel = floor_texture(list(markers))

    def _wall_distance(self, point):
        """Horizontal distance [m] from ``point`` (x, y) to each wall segment."""
        relative = point - self.wall_start
        length2 = np.maximum(np.sum(self.wall_dir ** 2, axis=1), 1e-12)
        s = np.clip(np.sum(relative * self.wall_dir, axis=1) / length2, 0.0, 1.0)
        return np.linalg.norm(relative - s[:, None] * self.wall_dir, axis=1)

    def cast(self, origin, directions):
        """Grey level (uint8) seen along each ray ``origin + t * directions`` (N, 3), t > 0."""
        origin = np.asarray(origin, dtype=float)
        d = np.asarray(directions, dtype=np.float32)
        dz = d[:, 2]
        with np.errstate(divide="ignore"):
            # a ray ends on the floor, or where it rises above the walls (then it sees the sky)
            t_end = np.where(dz < 0, np.float32(-origin[2]) / dz,
                             np.float32(self.wall_height - origin[2]) / dz).astype(np.float32)
        t_end[dz == 0] = np.inf
        down = dz < 0
        t_wall, wall_index = self._walls(origin, d, t_end)
        t_top, top_index = self._tops(origin, d, np.where(np.isfinite(t_wall), t_wall, t_end))
        on_top = np.isfinite(t_top)
        wall = np.isfinite(t_wall) & ~on_top
        on_floor = down & ~np.isfinite(t_wall) & ~on_top
        grey = np.full(len(d), SKY_GREY, dtype=np.uint8)
        grey[on_floor] = self._floor(origin[:2] + t_end[on_floor, None] * d[on_floor, :2])
        grey[wall] = self.wall_grey[wall_index[wall]]
        grey[on_top] = TOP_GREY
        return grey

    def _tops(self, origin, d, before):
        """The low obstacles' tops each ray meets (from above) before ``before``: t (inf when none)
        and the top's index."""
        nearest = np.full(len(d), np.inf, dtype=np.float32)
        index = np.full(len(d), -1, dtype=np.intp)
        for k, (_, _, height) in enumerate(self.tops):
            if origin[2] <= height:
                continue  # seen from below a top is hidden by its own faces
            down = np.flatnonzero(d[:, 2] < 0)
            t = np.float32(height - origin[2]) / d[down, 2]
            ahead = (t > 0) & (t < before[down]) & (t < nearest[down])
            rays, t = down[ahead], t[ahead]
            inside = self.top_paths[k].contains_points(origin[:2] + t[:, None] * d[rays, :2])
            nearest[rays[inside]], index[rays[inside]] = t[inside], k
        return nearest, index

    def _walls(self, origin, d, t_end):
        """The nearest face each ray meets before it ends: t (inf when none) and the face's index.

        Below the wall tops and before the floor, a ray meets a wall plane inside the wall exactly
        when 0 <= s <= 1 along it; a lower face (an obstacle's) also needs the hit below its top.
        """
        nearest = t_end.copy()
        index = np.full(len(d), -1, dtype=np.intp)
        reach = t_end * np.hypot(d[:, 0], d[:, 1])  # how far each ray travels horizontally
        for wall, distance in enumerate(self._wall_distance(origin[:2])):
            rays = np.flatnonzero(reach >= distance) if np.any(reach < distance) else slice(None)
            dx, dy = d[rays, 0], d[rays, 1]
            if len(dx) == 0:
                continue
            (ax, ay), (ex, ey) = (self.wall_start[wall] - origin[:2]).astype(np.float32), \
                self.wall_dir[wall].astype(np.float32)
            # origin_xy + t d_xy = start + s e, solved with 2-D cross products
            denom = dx * ey - dy * ex
            with np.errstate(divide="ignore", invalid="ignore"):
                t = (ax * ey - ay * ex) / denom
                s = (ax * dy - ay * dx) / denom
            hit = (t > 0) & (t < nearest[rays]) & (s >= 0) & (s <= 1)
            if self.wall_top[wall] < self.wall_height:
                hit &= origin[2] + t * d[rays, 2] <= self.wall_top[wall]
            if isinstance(rays, slice):
                nearest[hit], index[hit] = t[hit], wall
            else:
                nearest[rays[hit]], index[rays[hit]] = t[hit], wall
        return np.where(index >= 0, nearest, np.float32(np.inf)), index

    def _floor(self, xy):
        """Grey level of floor points (N, 2) from the floor texture (bare floor outside it)."""
        cell = (xy - self.texture_origin.astype(np.float32)) / np.float32(self.texel)
        ix = np.clip(cell[:, 0], 0, self.texture.shape[0] - 1).astype(np.intp)
        iy = np.clip(cell[:, 1], 0, self.texture.shape[1] - 1).astype(np.intp)
        return self.texture[ix, iy]

    def render(self, camera, base_position, base_rotation):
        """The (H, W, 3) uint8 image ``camera`` (MountedCamera) sees from the body's pose.

        Below the wall tops (every flight) the image is drawn face by face: a frame of nothing but
        floor (the bottom camera, most of a flight) as one perspective warp of the floor texture
        (``floor_warp``, under a millisecond), any other as the floor, the sky and the walls far to
        near (``rasterize``, one to two ms); above the walls, or for a coarse pixel_step, by one ray
        per pixel (``ray_cast``, 5-30 ms)."""
        eye, rotation = camera.pose_in_world(np.asarray(base_position, float), np.asarray(base_rotation, float))
        grey = self.floor_warp(camera, eye, rotation)
        if grey is None:
            grey = self.rasterize(camera, eye, rotation)
        if grey is not None:
            return cv2.cvtColor(grey, cv2.COLOR_GRAY2RGB)
        return self.ray_cast(camera, eye, rotation)

    def rasterize(self, camera, eye, rotation):
        """The (H, W) grey image drawn as planar faces, or None where only the ray caster can draw
        it (a camera at or above the wall tops, a coarse pixel_step, walls in no visibility order).

        Painter's algorithm: the floor first (seen from above it hides nothing), then the sky's
        half-plane of the image (rays pointing up), then each wall's rectangle clipped to the view
        frustum, projected and filled, far to near.  Walls that do not cross each other always have
        such an order from a point; ``_painter_order`` finds it.
        """
        if camera.pixel_step != 1 or not 0 < eye[2] < self.wall_height \
                or np.any(self._wall_distance(eye[:2]) < WALL_NEAREST) or self._near_a_top(eye):
            return None
        calibration = camera.calibration
        to_world = rotation @ camera.inverse_intrinsics  # pixel (u, v, 1) -> ray in world
        order = self._painter_order(eye[:2])
        if order is None:
            return None
        grey = self._warp_floor(camera, eye, to_world)
        width, height = calibration.width, calibration.height
        frame = np.array([[-0.5, -0.5, 1.0], [width - 0.5, -0.5, 1.0], [width - 0.5, height - 0.5, 1.0],
                          [-0.5, height - 0.5, 1.0]])
        sky = _clip(frame, to_world[2], 0.0)  # pixels whose ray does not point down
        if len(sky) >= 3:
            _fill(grey, sky[:, :2], SKY_GREY)
        planes = _frustum_planes(calibration)
        for face in self._with_tops(order, eye):
            if face >= 0:
                self._draw(grey, self._wall_corners(face) - eye, rotation, calibration, planes, int(self.wall_grey[face]))
            else:
                _, footprint, height = self.tops[-face - 1]
                corners = np.column_stack([footprint, np.full(len(footprint), height)])
                self._draw(grey, corners - eye, rotation, calibration, planes, TOP_GREY, convex=False)
        return grey

    def _draw(self, grey, corners, rotation, calibration, planes, shade, convex=True):
        """Fill a planar polygon (K, 3, relative to the eye) clipped to the frustum (a clipped
        concave top keeps its shape, its cuts along the frustum's planes)."""
        optical = corners @ rotation  # world -> optical frame
        for normal, offset in planes:
            optical = _clip(optical, normal, offset)
            if len(optical) < 3:
                return
        pixels = optical @ calibration.K.T
        _fill(grey, pixels[:, :2] / pixels[:, 2:], shade, convex)

    def _with_tops(self, order, eye):
        """The faces' drawing order without the faces turned away from the eye (the walls and the
        obstacles are closed solids: a ray reaches such a face only through another one, and an
        edge-on face would leave a pixel-wide line), each visible top (as -1 - its index) placed
        before the first face of its obstacle: after what it hides, before its faces."""
        facing = np.einsum("fk,fk->f", eye[:2] - self.wall_start, self.wall_normal) > 1e-9
        pending = {k: -1 - i for i, (k, _, height) in enumerate(self.tops) if eye[2] > height}
        out = []
        for face in order:
            if not facing[face]:
                continue
            owner = self.wall_owner[face]
            if owner in pending:
                out.append(pending.pop(owner))
            out.append(face)
        return out + list(pending.values())

    def _near_a_top(self, eye):
        """Whether the eye is within WALL_NEAREST of a low obstacle's top (over its footprint)."""
        return any(abs(eye[2] - height) < WALL_NEAREST and path.contains_point(eye[:2])
                   for (_, _, height), path in zip(self.tops, self.top_paths))

    def floor_warp(self, camera, eye, rotation):
        """The (H, W) grey image as a warp of the floor texture, or None when anything but floor may
        be in view (a wall, the sky, a camera at or above the wall tops, a coarse pixel_step).

        The floor is all there is when every corner ray points down and no wall crosses the shadow of
        the view pyramid (the hull of the eye and the four floor corners), inflated for a margin.
        """
        calibration = camera.calibration
        if camera.pixel_step != 1 or not 0 < eye[2] < self.wall_height:
            return None
        width, height = calibration.width, calibration.height
        to_world = rotation @ camera.inverse_intrinsics
        corners = to_world @ np.array([[-0.5, -0.5, 1], [width - 0.5, -0.5, 1], [width - 0.5, height - 0.5, 1],
                                       [-0.5, height - 0.5, 1]]).T
        if np.any(corners[2] > -1e-6):
            return None
        footprint = eye[:2, None] - eye[2] * corners[:2] / corners[2]
        shadow = np.column_stack([eye[:2, None], footprint]).T
        centre = shadow.mean(axis=0)
        shadow = centre + (shadow - centre) * 1.01 + WARP_MARGIN * np.sign(shadow - centre)
        # most frames: every wall is farther from the centre than the farthest corner, so none can
        # meet the shadow (a wall near that circle goes to the exact test below)
        radius = np.sqrt(np.max(np.sum((shadow - centre) ** 2, axis=1)))
        if np.min(self._wall_distance(centre), initial=np.inf) > radius + WARP_MARGIN:
            return self._warp_floor(camera, eye, to_world)
        # OpenCV's hull, counter-clockwise with y up (scipy's opens a temporary file a call); float32
        # moves a corner by micrometres, far inside the margin just added
        hull = cv2.convexHull(shadow.astype(np.float32), clockwise=False)[:, 0].astype(float)
        if _walls_meet_polygon(self.wall_start, self.wall_dir, hull):
            return None
        return self._warp_floor(camera, eye, to_world)

    def _warp_floor(self, camera, eye, to_world):
        """The floor texture warped into the image, every pixel (rays that miss the floor included).

        A pixel's ray ``R K^-1 (u, v, 1)`` meets the floor at ``eye_xy - eye_z d_xy / d_z``: a
        homography of the pixel, which composed with the texture's affine map is the warp."""
        floor = np.array([[-eye[2], 0.0, eye[0]], [0.0, -eye[2], eye[1]], [0.0, 0.0, 1.0]])  # ray -> floor (x, y, 1)
        # floor (x, y) -> texture (column = y axis, row = x axis), shifted so nearest rounding picks
        # the texel a point falls in, as the ray caster's truncation does
        ox, oy = self.texture_origin
        texel = self.texel
        to_texture = np.array([[0.0, 1 / texel, -oy / texel - 0.5], [1 / texel, 0.0, -ox / texel - 0.5],
                               [0.0, 0.0, 1.0]])
        homography = to_texture @ floor @ to_world
        size = (camera.calibration.width, camera.calibration.height)
        return cv2.warpPerspective(self.texture, homography, size, flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP,
                                   borderMode=cv2.BORDER_CONSTANT, borderValue=FLOOR_GREY)

    def _wall_corners(self, wall):
        """Face ``wall``'s rectangle (4, 3) in world [m]: bottom start, bottom end, top end, top start."""
        start, end = self.wall_start[wall], self.wall_start[wall] + self.wall_dir[wall]
        h = self.wall_top[wall]
        return np.array([[start[0], start[1], 0.0], [end[0], end[1], 0.0], [end[0], end[1], h],
                         [start[0], start[1], h]])

    def _painter_order(self, eye):
        """Wall indices ordered so that no wall is drawn before one it hides, from ``eye`` (x, y);
        None when the walls (crossing ones) have no such order."""
        relative_start = self.wall_start - eye
        count = len(relative_start)
        scale = max(1.0, float(np.abs(self.wall_dir).max(initial=1.0)), float(np.abs(relative_start).max(initial=1.0)))
        hides = _hides(relative_start, relative_start + self.wall_dir, 1e-9 * scale * scale)
        distance = self._wall_distance(eye)  # draw the farthest first among those free to go
        order, placed = [], np.zeros(count, dtype=bool)
        for _ in range(count):
            free = np.flatnonzero(~placed & ~np.any(hides & ~placed, axis=1))  # all they hide is drawn
            if len(free) == 0:
                return None
            wall = free[np.argmax(distance[free])]
            order.append(wall)
            placed[wall] = True
        return order

    def ray_cast(self, camera, eye, rotation):
        """The (H, W, 3) uint8 image by one ray per pixel (per pixel_step block)."""
        rays = camera.rays_optical @ rotation.T.astype(np.float32)
        grey = self.cast(eye, rays)
        step = camera.pixel_step
        shape = (camera.calibration.height // step, camera.calibration.width // step, 1)
        return camera.upsample(np.repeat(grey.reshape(shape), 3, axis=2))
