"""Collision-free routes in plan view, so a flown mission can cross an L's corner or an H's door.

The thesis flies every goal in a straight line, which only works in a convex room (its square):
in the L and H maps a straight line between two poses can run through a wall, where the drone
stops against it until the goal times out.  ``FreeSpace`` rasterises where the hull may be (inside
the walls, ``clearance`` from them and from every obstacle, however low: a route goes around a
table rather than over it) and routes through it: Dijkstra over the 8-connected grid
(scipy.sparse.csgraph), then line-of-sight shortcuts, so a route is the straight line when that is
free and a few corner points otherwise.
"""

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from dron_path.world.geometry import Surfaces

NEIGHBOURS = [(1, 0), (0, 1), (1, 1), (1, -1)]  # each undirected 8-connected edge once


class NoRoute(ValueError):
    """The goal cannot be reached from the start through free space."""


class FreeSpace:
    """Where the drone may fly in plan view, on a grid of ``resolution`` [m] over ``bounds``.

    walls: the map's Wall list; bounds: ((x_min, x_max), (y_min, y_max)) [m]; clearance [m]: the
    distance the hull's centre keeps from every wall and obstacle (dron_path.world.maps.Obstacle).
    """

    def __init__(self, walls, bounds, clearance, resolution=0.1, obstacles=(), surfaces=None, z_range=(0.0, 0.0)):
        """``surfaces``: what answers free space in plan view (``plan_free``), the walls' and the
        obstacles' Surfaces unless given (a scanned room's Occupancy); ``z_range`` [m]: the heights
        a route flies at, which a scan's free space is asked at."""
        if not resolution > 0:
            raise ValueError(f"resolution must be positive, got {resolution}")
        (x0, x1), (y0, y1) = bounds
        self.origin = np.array([x0, y0], dtype=float)
        self.resolution = float(resolution)
        self.shape = (max(int(np.ceil((x1 - x0) / resolution)), 1), max(int(np.ceil((y1 - y0) / resolution)), 1))
        ix, iy = np.meshgrid(np.arange(self.shape[0]), np.arange(self.shape[1]), indexing="ij")
        self.centres = self.origin + (np.stack([ix.ravel(), iy.ravel()], axis=1) + 0.5) * self.resolution
        self.walls, self.clearance = list(walls), float(clearance)
        self.surfaces = Surfaces(self.walls, 1.0, obstacles) if surfaces is None else surfaces
        self.z_range = tuple(float(z) for z in z_range)
        self.free = self._free(self.centres, clearance).reshape(self.shape)
        if not self.free.any():
            raise ValueError(f"no free space {clearance} m from the walls at {resolution} m resolution")
        self.graph = self._grid_graph()

    def _grid_graph(self):
        """Sparse symmetric graph of free cells, edge weight = the centres' distance [m]."""
        index = np.arange(self.free.size).reshape(self.shape)
        free = self.free.ravel()
        (nx, ny), rows, cols, weights = self.shape, [], [], []
        for dx, dy in NEIGHBOURS:  # dx >= 0: pair cell (i, j) with (i + dx, j + dy)
            a = index[:nx - dx, max(0, -dy):ny - max(0, dy)].ravel()
            b = index[dx:, max(0, dy):ny - max(0, -dy)].ravel()
            both = free[a] & free[b]
            rows.append(a[both])
            cols.append(b[both])
            weights.append(np.full(both.sum(), np.hypot(dx, dy) * self.resolution))
        rows, cols, weights = (np.concatenate(part) for part in (rows, cols, weights))
        n = self.free.size
        return coo_matrix((np.r_[weights, weights], (np.r_[rows, cols], np.r_[cols, rows])), shape=(n, n)).tocsr()

    def _free(self, xy, clearance):
        """Plan-view free space, as the surfaces answer it (``plan_free``)."""
        return self.surfaces.plan_free(xy, clearance, self.z_range)

    def _cells(self, xy):
        """Grid indices (N, 2) of points (N, 2), and which of them fall on the grid."""
        cells = np.floor((np.atleast_2d(xy) - self.origin) / self.resolution).astype(int)
        on_grid = np.all((cells >= 0) & (cells < self.shape), axis=1)
        return cells, on_grid

    def is_free(self, xy):
        """Which points (N, 2) lie on the grid, inside the walls and ``clearance`` from them and the obstacles.

        Tested on the points themselves, not their cells: a goal exactly ``clearance`` from a wall
        (the flight bounds' edge) is free, though its cell's centre may not be."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        _, on_grid = self._cells(xy)
        free = np.zeros(len(xy), dtype=bool)
        free[on_grid] = self._free(xy[on_grid], self.clearance - 1e-9)
        return free

    def nearest_free(self, xy):
        """``xy`` itself when free, else the centre of the nearest free cell."""
        xy = np.asarray(xy, dtype=float)
        if self.is_free(xy[None])[0]:
            return xy
        return self.centres[self._nearest_free_cell(xy)]

    def _nearest_free_cell(self, xy):
        """Flat index of the free cell holding ``xy``, or of the free cell nearest to it."""
        cell, on_grid = self._cells(xy)
        if on_grid[0] and self.free[tuple(cell[0])]:
            return int(np.ravel_multi_index(cell[0], self.shape))
        free = np.flatnonzero(self.free.ravel())
        return int(free[np.argmin(np.sum((self.centres[free] - xy) ** 2, axis=1))])

    def reachable_from(self, start):
        """A function of points (K, 2) saying which of them a route from ``start`` (x, y) ends at
        unmoved: free themselves (``route`` moves any other into free space, where its pose no longer
        sees what it was chosen for: over the office's table) and in a free cell of the start's
        region, 8-connected as the route's graph is (not in a pocket between a table and a wall)."""
        regions, _ = ndimage.label(self.free, structure=np.ones((3, 3), dtype=bool))
        own = regions.ravel()[self._nearest_free_cell(np.asarray(start, dtype=float)[:2])]

        def reachable(xy):
            xy = np.atleast_2d(np.asarray(xy, dtype=float))[:, :2]
            cells, _ = self._cells(xy)
            ends = self.is_free(xy)
            region = np.zeros(len(xy), dtype=regions.dtype)
            region[ends] = regions[tuple(cells[ends].T)]
            for k in np.flatnonzero(ends & (region == 0)):  # free, its cell's centre not: as route goes
                region[k] = regions.ravel()[self._nearest_free_cell(xy[k])]
            return ends & (region == own)
        return reachable

    def segment_free(self, start, end):
        """True when the straight segment from ``start`` to ``end`` stays in free space."""
        start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
        samples = max(int(np.ceil(np.linalg.norm(end - start) / (self.resolution / 2))), 1) + 1
        return bool(np.all(self.is_free(np.linspace(start, end, samples))))

    def route(self, start, goal):
        """Points (K, 2) to fly through from ``start`` to ``goal``, both first moved into free space.

        One point (the goal) when the straight line is free; raises NoRoute when the goal's free
        region is not connected to the start's.
        """
        start, goal = self.nearest_free(start), self.nearest_free(goal)
        if self.segment_free(start, goal):
            return goal[None]
        first, last = self._nearest_free_cell(start), self._nearest_free_cell(goal)
        distance, previous = dijkstra(self.graph, indices=first, return_predecessors=True)
        if not np.isfinite(distance[last]):
            raise NoRoute(f"no free path from {np.round(start, 2).tolist()} to {np.round(goal, 2).tolist()}")
        cells = [last]
        while cells[-1] != first:
            cells.append(previous[cells[-1]])
        path = np.vstack([start, self.centres[cells[::-1][1:-1]], goal])
        return self._shortcut(path)

    def _shortcut(self, path):
        """Drop every point the drone can skip by flying straight to a later one (the path's start
        excluded from the result)."""
        kept, current = [], 0
        while current < len(path) - 1:
            following = len(path) - 1
            while following > current + 1 and not self.segment_free(path[current], path[following]):
                following -= 1
            kept.append(path[following])
            current = following
        return np.array(kept)


def route_poses(free_space, start_pose, goal_pose):
    """Poses (K, 4) x, y, z [m], yaw [rad] from ``start_pose`` to ``goal_pose`` around the walls.

    Via points keep the goal's height and face along the leg that leaves them; the last pose is
    the goal (moved into free space if needed) with its own yaw.
    """
    start_pose, goal_pose = np.asarray(start_pose, dtype=float), np.asarray(goal_pose, dtype=float)
    points = free_space.route(start_pose[:2], goal_pose[:2])
    poses = np.empty((len(points), 4))
    poses[:, :2], poses[:, 2], poses[-1, 3] = points, goal_pose[2], goal_pose[3]
    legs = np.diff(points, axis=0)
    poses[:-1, 3] = np.arctan2(legs[:, 1], legs[:, 0])
    return poses


def pass_velocities(start, poses, pass_speeds):
    """The trajectory of a route flown from ``start`` (4,) through ``poses`` (K, 4): (velocities
    (K, 3) [m/s], times (K,) [s]).  A pose with a pass speed (``pass_speeds`` [m/s], None for a stop)
    is passed at that speed along the leg leaving it (the leg reaching it, or its heading, when that
    leg is empty: a passed pose's velocity is never zero); a stop's velocity is zero.  The times are
    when each pose is reached at the pass speeds (a stop's leg at the speed of the pass before it),
    settling left out: a plan's timing, not a promise."""
    poses = np.atleast_2d(np.asarray(poses, float))
    points = np.vstack([np.asarray(start, float)[None, :3], poses[:, :3]])
    legs = np.diff(points, axis=0)
    lengths = np.linalg.norm(legs, axis=1)
    speeds = np.array([np.nan if v is None else float(v) for v in pass_speeds])
    paced = speeds.copy()
    known = np.flatnonzero(np.isfinite(paced))
    if not len(known):
        return np.zeros((len(poses), 3)), np.zeros(len(poses))
    # a stop's leg at the pace before it (the first legs at the first pass speed)
    paced = paced[known[np.maximum(np.searchsorted(known, np.arange(len(paced)), side="right") - 1, 0)]]
    times = np.cumsum(lengths / paced)
    heading = np.column_stack([np.cos(poses[:, 3]), np.sin(poses[:, 3]), np.zeros(len(poses))])
    direction = heading
    for leg in (legs, np.vstack([legs[1:], np.zeros((1, 3))])):  # reaching, then leaving: the latter wins
        norms = np.linalg.norm(leg, axis=1)
        direction = np.where(norms[:, None] > 1e-9, leg / np.maximum(norms, 1e-9)[:, None], direction)
    velocities = np.where(np.isfinite(speeds)[:, None], direction * np.nan_to_num(speeds)[:, None], 0.0)
    return velocities, times
