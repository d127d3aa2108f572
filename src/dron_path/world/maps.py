"""Room maps: point clouds with normals, built from wall YAML files or read from PLY/PCD clouds.

A map file (``config/maps/*.yaml``) describes walls as vertical segments; the cloud is sampled on
them the way §4.4.2 of the thesis builds its square room: columns every ``spacing`` metres along a
wall, ``rows`` points per column at ``z = k * height / rows``, wall after wall, bottom to top within a
column.  Normals point to the left of each wall's direction of travel (into free space); a column on a
corner shared by two walls gets the bisector of both normals (the thesis's diagonal corner normals).

``walls:`` is the room's outline, one closed loop running counter-clockwise (the room on its left).
A cloud map's YAML (``cloud:``) may list ``obstacles:`` the same way, or name a YAML file beside it
that does (``obstacles: room_obstacles.yaml``).
``obstacles:`` (optional) lists pillars, partitions and furniture, each ``{walls: [...], height: h}``:
one closed loop running clockwise (free space, outside it, on its left), ``height`` [m] where it is
lower than the room (a table; default the room's height), inside the outline, apart from every other
obstacle.  Their faces are sampled like the outline's, with the room's row spacing; a low
obstacle's top is not sampled (a horizontal sonar never meets it head-on).  See config/maps/office.yaml.
"""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from dron_path import settings
from dron_path.poses import inset_bounds
from dron_path.resources import config_path
from dron_path.world import cloud_io
from dron_path.world.geometry import Surfaces
from dron_path.world.occupancy import Occupancy
from dron_path.world.qr_markers import marker_layout
from dron_path.world.room import crossing_walls, loop_inside, loops_cross, room_polygon

PACKAGE_MAPS = config_path("maps")
_CORNER_RULES = {"both": (True, True), "start": (True, False), "end": (False, True), "none": (False, False)}


class MapFileError(ValueError):
    """A map file that cannot be read; the message names the file and what is wrong."""


@dataclass
class Wall:
    """A vertical wall from ``start`` to ``end`` (x, y in metres); the room lies on its left."""

    start: np.ndarray
    end: np.ndarray
    corners: str = "start"

    @property
    def normal(self):
        """Unit horizontal normal pointing into the room (left of start -> end)."""
        direction = (self.end - self.start) / np.linalg.norm(self.end - self.start)
        return np.array([-direction[1], direction[0], 0.0])


@dataclass
class Obstacle:
    """A pillar, partition or piece of furniture: ``walls`` (a closed clockwise Wall loop, free space
    on their left) standing ``height`` [m] above the floor."""

    walls: list
    height: float

    @property
    def footprint(self):
        """(K, 2) the loop's corners in order."""
        return np.array([wall.start for wall in self.walls], dtype=float)


@dataclass
class CoverageMap:
    """A room to cover: N points (N, 3) in ``world`` [m] with unit normals, and the search box.

    ``bounds`` is a (4, 2) array of [min, max] for x, y, z [m] and yaw [rad] (§4.3);
    ``start_pose`` is the landed drone's x, y, z [m], yaw [rad]; ``qr_markers`` the floor's
    QrMarker landmarks (their payload is their position); ``walls`` the outline, ``obstacles``
    the Obstacle list; ``surfaces`` (dron_path.world.geometry.Surfaces) answers free space,
    distances and blocked lines of sight for both.  A scanned cloud with neither walls nor
    obstacles has ``occupancy``, its own voxel occupancy (dron_path.world.occupancy.Occupancy, built
    as it loads), and that is its ``surfaces``.
    """

    name: str
    points: np.ndarray
    normals: np.ndarray
    bounds: np.ndarray
    start_pose: np.ndarray
    source: str = ""
    height: float = 0.0
    walls: list = field(default_factory=list)
    qr_markers: list = field(default_factory=list)
    obstacles: list = field(default_factory=list)
    occupancy: object = None

    def __len__(self):
        return len(self.points)

    @property
    def surfaces(self):
        """The room's and the obstacles' faces (dron_path.world.geometry.Surfaces), built once."""
        if self.occupancy is not None:
            return self.occupancy
        cached = self.__dict__.get("_surfaces")
        if cached is None or cached[0] is not self.walls or cached[1] is not self.obstacles:
            cached = (self.walls, self.obstacles, Surfaces(self.walls, self.height, self.obstacles))
            self.__dict__["_surfaces"] = cached
        return cached[2]


def default_map():
    """The map every program takes when none is named (config/nodes.yaml's shared map)."""
    return settings.defaults(settings.NODES_FILE)["shared"]["map"]


def flight_bounds(room, flight_margin=None):
    """Where a mission flies in ``room`` (a CoverageMap): its bounds inset by ``flight_margin``'s
    wall_clearance and raised to its min_height (default: config/coverage.yaml's flight_margin).
    The optimizer plans inside them, flight_guard's geofence is them, preflight checks them."""
    margin = settings.defaults("coverage.yaml")["flight_margin"] if flight_margin is None else flight_margin
    return inset_bounds(room.bounds, margin["wall_clearance"], margin["min_height"])


def map_label(name_or_path):
    """A map's short name for ids and file names: a shipped map's name, or a map file's stem (no
    folders), so ``config/maps/density/square_0.05.yaml`` is ``square_0.05``."""
    text = str(name_or_path)
    return Path(text).stem if "/" in text or text.endswith((".yaml", ".yml", ".ply", ".pcd")) else text


def resolve_map_path(name_or_path):
    """A shipped map's name (``square``, ``L``, ``H``) or a file path -> an existing Path."""
    path = Path(name_or_path)
    if path.suffix == "" and not path.exists():
        path = PACKAGE_MAPS / f"{name_or_path}.yaml"
    if not path.is_file():
        shipped = ", ".join(sorted(p.stem for p in PACKAGE_MAPS.glob("*.yaml")))
        raise MapFileError(f"{name_or_path}: no such map file (shipped maps: {shipped})")
    return path


def load_map(name_or_path):
    """Load a map from a YAML wall file, or from a PLY/PCD cloud; raises MapFileError."""
    path = resolve_map_path(name_or_path)
    if path.suffix.lower() in (".ply", ".pcd"):
        return _map_from_cloud(path, {})
    try:
        spec = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise MapFileError(f"{path}: not valid YAML ({exc})") from None
    if not isinstance(spec, dict):
        raise MapFileError(f"{path}: expected a mapping of map keys, got {type(spec).__name__}")
    if "cloud" in spec:
        return _map_from_cloud(path, spec)
    return _map_from_walls(path, spec)


def _number_list(path, spec, key, length):
    value = spec.get(key)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        array = None
    if array is None or array.shape != (length,) or not np.all(np.isfinite(array)):
        raise MapFileError(f"{path}: {key} must be a list of {length} finite numbers, got {value!r}")
    return array


def _positive(path, spec, key, kind=float):
    value = spec.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise MapFileError(f"{path}: {key} must be a positive number, got {value!r}")
    if kind is int and int(value) != value:
        raise MapFileError(f"{path}: {key} must be a whole number, got {value!r}")
    return kind(value)


def _parse_walls(path, spec, where="walls", outline=True):
    """The Wall loop of ``spec["walls"]``; ``where`` names it in errors (walls, obstacles[i].walls);
    the outline runs counter-clockwise, an obstacle clockwise."""
    walls_spec = spec.get("walls")
    if not isinstance(walls_spec, list) or not walls_spec:
        raise MapFileError(f"{path}: {where} must be a non-empty list of {{from, to}} segments")
    walls = []
    for i, item in enumerate(walls_spec):
        if not isinstance(item, dict):
            raise MapFileError(f"{path}: {where}[{i}] must be a mapping with from and to")
        start = _number_list(path, item, "from", 2)
        end = _number_list(path, item, "to", 2)
        corners = item.get("corners", "start")
        if corners not in _CORNER_RULES:
            raise MapFileError(f"{path}: {where}[{i}].corners must be one of {sorted(_CORNER_RULES)}, got {corners!r}")
        if np.allclose(start, end):
            raise MapFileError(f"{path}: {where}[{i}] has zero length")
        walls.append(Wall(start, end, corners))
    _check_loop(path, walls, where, outline)
    return walls


LOOP_TOLERANCE = 1e-6  # [m] how near a wall's end must be to the next wall's start


def _check_loop(path, walls, where="walls", outline=True):
    """The walls, in order, must be one closed loop that does not cross itself, free space on its
    left: counter-clockwise for the outline, clockwise for an obstacle."""
    starts = np.array([wall.start for wall in walls])
    ends = np.array([wall.end for wall in walls])
    gaps = np.flatnonzero(np.linalg.norm(ends - np.roll(starts, -1, axis=0), axis=1) > LOOP_TOLERANCE)
    if len(gaps) == 1 and gaps[0] == len(walls) - 1:
        label = "the walls" if where == "walls" else where
        raise MapFileError(f"{path}: {label} do not close: {where}[{len(walls) - 1}] ends at {ends[-1].tolist()}, "
                           f"{where}[0] starts at {starts[0].tolist()}")
    if len(gaps):
        i = int(gaps[0])
        following = (i + 1) % len(walls)
        raise MapFileError(f"{path}: {where}[{i}] ends at {ends[i].tolist()} but {where}[{following}] starts at "
                           f"{starts[following].tolist()}: {where} must be one closed loop, each starting where "
                           "the one before ends (write a pillar, a partition or a table as an entry of obstacles:, "
                           "see config/maps/office.yaml)")
    if len(walls) < 3:
        raise MapFileError(f"{path}: {len(walls)} walls cannot close a room ({where}: a loop needs at least 3)")
    crossing = crossing_walls(starts, ends)
    if crossing:
        raise MapFileError(f"{path}: {where}[{crossing[0]}] and {where}[{crossing[1]}] cross: the loop must not "
                           "cross itself")
    twice_area = np.sum(starts[:, 0] * ends[:, 1] - ends[:, 0] * starts[:, 1])
    if outline and twice_area <= 0:
        raise MapFileError(f"{path}: the walls run clockwise: the room must lie on the left of each from -> to "
                           "(list them in the opposite order, from and to swapped)")
    if not outline and twice_area >= 0:
        raise MapFileError(f"{path}: {where} run counter-clockwise: free space (outside the obstacle) must lie on "
                           "the left of each from -> to (list them in the opposite order, from and to swapped)")



def _parse_obstacles(path, spec, outline, height):
    """The Obstacle list of ``spec["obstacles"]``: loops inside the outline, apart from each other."""
    entries = spec.get("obstacles", [])
    if isinstance(entries, str):  # a file beside this one holding the list (a cloud's obstacles)
        listed = path.parent / entries
        try:
            entries = (yaml.safe_load(listed.read_text()) or {}).get("obstacles")
        except (OSError, yaml.YAMLError, AttributeError) as error:
            raise MapFileError(f"{path}: obstacles file {listed}: {error}") from None
    if not isinstance(entries, list):
        raise MapFileError(f"{path}: obstacles must be a list of {{walls: [...], height: h}}")
    room = room_polygon(outline)
    obstacles = []
    for i, entry in enumerate(entries):
        where = f"obstacles[{i}]"
        if not isinstance(entry, dict) or set(entry) - {"walls", "height"}:
            raise MapFileError(f"{path}: {where} must be a mapping with walls (and height), got {entry!r}")
        walls = _parse_walls(path, entry, f"{where}.walls", outline=False)
        tall = _positive(path, {f"{where}.height": entry.get("height", height)}, f"{where}.height")
        if tall > height:
            raise MapFileError(f"{path}: {where}.height {tall:g} m is above the room's {height:g} m")
        corners = np.array([wall.start for wall in walls])
        if room is not None and (not np.all(room.contains_points(corners)) or loops_cross(walls, outline)):
            raise MapFileError(f"{path}: {where} is not inside the room's walls")
        for j, other in enumerate(obstacles):
            if loops_cross(walls, other.walls) or loop_inside(walls, other.walls) or loop_inside(other.walls, walls):
                raise MapFileError(f"{path}: {where} overlaps obstacles[{j}]")
        obstacles.append(Obstacle(walls, tall))
    return obstacles


def _corner_normal(walls, vertex, own_normal):
    """The bisector of the normals of every wall with an end at ``vertex`` (§4.4.2 corners)."""
    total = np.zeros(3)
    for wall in walls:
        if np.allclose(wall.start, vertex) or np.allclose(wall.end, vertex):
            total += wall.normal
    norm = np.linalg.norm(total)
    return total / norm if norm > 1e-9 else own_normal


def sample_walls(walls, height, rows, spacing):
    """Sample points and normals on ``walls`` in the thesis's order (§4.4.2).

    Returns (points (N, 3), normals (N, 3), wall_of_point (N,)).
    """
    z = np.arange(rows) * (height / rows)
    points, normals, owner = [], [], []
    for index, wall in enumerate(walls):
        intervals = max(1, int(round(np.linalg.norm(wall.end - wall.start) / spacing)))
        include_start, include_end = _CORNER_RULES[wall.corners]
        steps = np.arange(0 if include_start else 1, intervals + (1 if include_end else 0))
        if steps.size == 0:
            continue
        columns = wall.start + np.outer(steps / intervals, wall.end - wall.start)
        column_normals = np.tile(wall.normal, (len(columns), 1))
        if include_start:
            column_normals[0] = _corner_normal(walls, wall.start, wall.normal)
        if include_end:
            column_normals[-1] = _corner_normal(walls, wall.end, wall.normal)
        # column-major: every z of a column before the next column, as the thesis's loops
        points.append(np.column_stack([np.repeat(columns, rows, axis=0), np.tile(z, len(columns))]))
        normals.append(np.repeat(column_normals, rows, axis=0))
        owner.append(np.full(len(columns) * rows, index))
    return np.vstack(points), np.vstack(normals), np.concatenate(owner)


def _bounds(path, spec, points, height):
    box = spec.get("bounds", {})
    if not isinstance(box, dict):
        raise MapFileError(f"{path}: bounds must be a mapping with x, y, z, yaw ranges")
    default = {
        "x": [points[:, 0].min(), points[:, 0].max()],
        "y": [points[:, 1].min(), points[:, 1].max()],
        "z": [0.0, height],
        "yaw": [0.0, 2 * np.pi],
    }
    rows = []
    for axis in ("x", "y", "z", "yaw"):
        lo_hi = _number_list(path, {axis: box.get(axis, default[axis])}, axis, 2)
        if not lo_hi[0] < lo_hi[1]:
            raise MapFileError(f"{path}: bounds.{axis} must be [min, max] with min < max, got {lo_hi.tolist()}")
        rows.append(lo_hi)
    return np.array(rows)


def _common(path, spec, points, normals, height, walls, obstacles=()):
    bounds = _bounds(path, spec, points, height)
    if "start_pose" in spec:
        start = _number_list(path, spec, "start_pose", 4)
    else:
        start = np.array([bounds[0].mean(), bounds[1].mean(), 0.0, 0.0])
    try:
        markers = marker_layout(spec.get("qr_markers"), bounds, walls, obstacles)
    except ValueError as error:
        raise MapFileError(f"{path}: {error}") from None
    return CoverageMap(
        name=str(spec.get("name", path.stem)),
        points=points,
        normals=normals,
        bounds=bounds,
        start_pose=start,
        source=str(path),
        height=height,
        walls=walls,
        qr_markers=markers,
        obstacles=list(obstacles),
    )


def _map_from_walls(path, spec):
    height = _positive(path, spec, "height")
    rows = _positive(path, spec, "rows", int)
    spacing = _positive(path, spec, "spacing")
    walls = _parse_walls(path, spec)
    obstacles = _parse_obstacles(path, spec, walls, height)
    points, normals, _ = sample_walls(walls, height, rows, spacing)
    for obstacle in obstacles:  # the room's row spacing up to the obstacle's top
        obstacle_rows = max(1, int(round(obstacle.height / (height / rows))))
        more, more_normals, _ = sample_walls(obstacle.walls, obstacle.height, obstacle_rows, spacing)
        points, normals = np.vstack([points, more]), np.vstack([normals, more_normals])
    return _common(path, spec, points, normals, height, walls, obstacles)


def _map_from_cloud(path, spec):
    """A map whose points come from a PLY/PCD file (``path`` itself or the YAML's ``cloud`` key)."""
    cloud_path = path
    if spec:
        cloud_path = Path(str(spec["cloud"]))
        if not cloud_path.is_absolute():
            cloud_path = path.parent / cloud_path
    try:
        points, normals = cloud_io.read_cloud(cloud_path)
    except (OSError, ValueError) as exc:
        named = f"{path}: cloud {cloud_path}" if spec else str(cloud_path)
        raise MapFileError(f"{named}: {exc}") from None
    estimated = normals is None
    if estimated:
        viewpoint = spec.get("normals_viewpoint")
        viewpoint = None if viewpoint is None else _number_list(path, spec, "normals_viewpoint", 3)
        normals = cloud_io.estimate_normals(points, viewpoint=viewpoint)
    height = float(points[:, 2].max()) if len(points) else 0.0
    # the cloud holds the obstacles' points already; their loops (beside it in the YAML) make them
    # solid: free space, occlusion, the simulator's bodies
    obstacles = _parse_obstacles(path, spec, [], height) if spec else []
    cloud_map = _common(path, spec, points, normals, height, [], obstacles)
    if not obstacles:  # a scan alone: its own voxels stand in for walls and obstacles
        # the room is found from the start's x, y at the cloud's mid-height (a landed drone's z lies
        # in a scanned floor)
        seed = [*cloud_map.start_pose[:2], 0.5 * (points[:, 2].min() + points[:, 2].max())]
        try:
            cloud_map.occupancy = Occupancy(points, seed, spec.get("occupancy") if spec else None, f"{path}: occupancy")
        except ValueError as error:  # a bad setting (ConfigError) or a start in the scan's solid
            raise MapFileError(str(error)) from None
        if estimated and spec.get("normals_viewpoint") is None:  # a given viewpoint is the user's word
            cloud_map.normals = cloud_map.occupancy.facing_room(points, normals)
    return cloud_map
