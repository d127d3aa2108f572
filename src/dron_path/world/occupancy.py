"""A scanned room's surfaces taken from its own cloud: a voxel occupancy, for a map with no walls.

A real scan (a phone LiDAR, a terrestrial scanner) has points and no wall polygons.  ``Occupancy``
answers what ``dron_path.world.geometry.Surfaces`` answers for a map of walls, from the points alone:

- the voxels (side ``voxel``) holding a point are solid, grown by ``seal`` voxels (a full 3x3x3
  neighbourhood each step) so that a sparse or noisy wall has no holes;
- the room is the free voxels connected to the start pose, between the cloud's lowest and highest
  point (the scan's floor and ceiling close it, scanned or not); a pillar's inside, or the space
  behind a wall, is not connected to it;
- a point is free when it lies in the room and ``clearance`` from every scanned point (a k-d tree
  of the cloud, so the clearance is the points', not the voxels');
- a line of sight is blocked when it passes through a solid voxel before it comes ``target_margin``
  of its target (the target's own sealed surface must not hide it).  The segments are marched by
  sphere tracing over the distance to the nearest solid voxel: a step never passes a solid voxel's
  centre by more than half a voxel, so a solid voxel is found unless the line only clips its corner
  (the occupancy's resolution, not a tolerance on the last bit);
- under a point is the top of its column's highest solid voxel in the lower half of the room (a
  table's), or else the cloud's lowest point (the floor, scanned or not): a scanned ceiling is not
  what the downward sonar reads.
"""

from math import sqrt

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from dron_path import settings

_SEGMENTS = 2_000_000  # segments marched at once
_STEPS = 400           # a march gives up (not blocked) after this many steps: far beyond any room's
CLEARANCE_CELLS = 4    # cells a voxel's side of the clearance field: its slack is a quarter voxel's diagonal


class Occupancy:
    """The solid voxels of ``points`` (N, 3) and the room around ``start`` (x, y, z [m]), with
    ``settings`` over config/occupancy.yaml's.  ValueError when the start lies in a solid voxel."""

    def __init__(self, points, start, given=None, where="occupancy"):
        values = settings.merged(settings.defaults("occupancy.yaml"), given, where)
        self.voxel, self.seal, self.target_margin = float(values["voxel"]), int(values["seal"]), \
            float(values["target_margin"])
        if not (self.voxel > 0 and self.seal >= 0 and self.target_margin >= 0):
            raise ValueError(f"{where}: voxel must be positive, seal and target_margin at least 0, got {values}")
        points = np.asarray(points, dtype=float)
        pad = (self.seal + 2) * self.voxel
        self.low = np.array([*(points[:, :2].min(axis=0) - pad), points[:, 2].min()])
        high = np.array([*(points[:, :2].max(axis=0) + pad), points[:, 2].max()])
        self.shape = np.maximum(np.ceil((high - self.low) / self.voxel).astype(int), 1)
        solid = np.zeros(self.shape, dtype=bool)
        solid[tuple(self._cells(points).T)] = True
        # [m] from each cell's centre (a quarter voxel) to the nearest cell holding a point: a pose's
        # clearance is this within a cell's diagonal, so the k-d tree is asked only where that decides
        self.fine = self.voxel / CLEARANCE_CELLS
        holding = np.zeros(self.shape * CLEARANCE_CELLS, dtype=bool)
        holding[tuple(self._fine_cells(points).T)] = True
        self.point_clear = ndimage.distance_transform_edt(~holding).astype(np.float32) * self.fine
        lower = solid[:, :, :max(1, self.shape[2] // 2)]  # the scan's own voxels, before sealing
        highest = lower.shape[2] - 1 - np.argmax(lower[:, :, ::-1], axis=2)  # each column's highest there
        self.floor = np.where(lower.any(axis=2), self.low[2] + (highest + 1) * self.voxel, self.low[2])
        if self.seal:
            solid = ndimage.binary_dilation(solid, np.ones((3, 3, 3), dtype=bool), iterations=self.seal)
        start_cell = self._cells(np.asarray(start, dtype=float)[None, :3])[0]
        if solid[tuple(start_cell)]:
            raise ValueError(f"{where}: the start pose {np.round(start[:3], 3).tolist()} lies in the scan's solid "
                             f"voxels ({self.voxel} m, sealed by {self.seal}): move it into the room")
        components, _ = ndimage.label(~solid)
        sizes = np.bincount(components.ravel())
        sizes[0] = 0  # the solid voxels
        own = components[tuple(start_cell)]
        if sizes[own] < sizes.max():  # a pillar's or a cabinet's inside, sealed off: not the room
            raise ValueError(f"{where}: the start pose {np.round(start[:3], 3).tolist()} lies in a closed pocket of "
                             f"the scan ({sizes[own]} free voxels; the largest free region holds {sizes.max()}): "
                             "move it into the room")
        self.solid = solid
        self.room = components == own
        # distance [m] from each voxel's centre to the nearest solid voxel's centre, for the march
        self.clear = ndimage.distance_transform_edt(~solid).astype(np.float32) * self.voxel
        self.tree = cKDTree(points)
        self._plan_tree = None  # plan_free's: the plan-view tree of the points at the heights flown

    def __len__(self):
        """The solid voxels: nonzero, so the sonar's occlusion asks ``blocked``."""
        return int(np.count_nonzero(self.solid))

    def _cells(self, points):
        """(K, 3) voxel indices of points (K, 3), clipped to the grid."""
        cells = np.floor((points - self.low) / self.voxel).astype(np.int64)
        return np.clip(cells, 0, self.shape - 1)

    def _fine_cells(self, points):
        cells = np.floor((points - self.low) / self.fine).astype(np.int64)
        return np.clip(cells, 0, self.shape * CLEARANCE_CELLS - 1)

    def _on_grid(self, points):
        return np.all((points >= self.low) & (points < self.low + self.shape * self.voxel), axis=1)

    # --- where the drone may be ---------------------------------------------------------------------
    def is_free(self, points, clearance=0.0):
        """(N,) whether each point (x, y, z) lies in the room and ``clearance`` [m] from every
        scanned point."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        free = self._on_grid(points)
        free[free] = self.room[tuple(self._cells(points[free]).T)]
        if clearance > 0 and free.any():
            inside = np.flatnonzero(free)
            near = self.point_clear[tuple(self._fine_cells(points[inside]).T)]
            slack = sqrt(3.0) * self.fine
            undecided = inside[np.abs(near - clearance) <= slack]
            free[inside[near + slack < clearance]] = False
            if len(undecided):
                distance, _ = self.tree.query(points[undecided], distance_upper_bound=clearance)
                free[undecided] = distance >= clearance
        return free

    def clear_of_obstacles(self, points, clearance=0.0):
        """``is_free``: in a scan the walls and the obstacles are one cloud."""
        return self.is_free(points, clearance)

    def plan_free(self, xy, clearance, z_range):
        """(N,) whether each point (x, y) is free in plan view for a route flown in ``z_range`` [m]:
        in the room at the range's mid-height, and ``clearance`` in plan from every scanned point
        the drone could come within ``clearance`` of at those heights, however low (a route goes
        around a table, not over it).  The floor and the ceiling, which flight bounds inset by the
        clearance put exactly at that distance, are left out by half a voxel."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        key = (float(z_range[0]), float(z_range[1]), float(clearance))
        if self._plan_tree is None or self._plan_tree[0] != key:
            z = self.tree.data[:, 2]
            band = (z > key[0] - clearance + 0.5 * self.voxel) & (z < key[1] + clearance - 0.5 * self.voxel)
            self._plan_tree = (key, cKDTree(self.tree.data[band, :2]) if band.any() else None)
        free = self.is_free(np.column_stack([xy, np.full(len(xy), 0.5 * (key[0] + key[1]))]))
        tree = self._plan_tree[1]
        if clearance > 0 and tree is not None and free.any():
            distance, _ = tree.query(xy[free], distance_upper_bound=clearance)
            free[free] = distance >= clearance
        return free

    def facing_room(self, points, normals):
        """``normals`` (N, 3) of ``points``, each turned to face the room: flipped where the room
        lies behind the point and not in front of it, a sealed surface's depth away (a pillar's far
        side, whose normals a flip towards the cloud's centre turns into the pillar)."""
        points, normals = np.asarray(points, dtype=float), np.array(normals, dtype=float)
        reach = (self.seal + 1.5) * self.voxel
        front = self.is_free(points + reach * normals)
        behind = self.is_free(points - reach * normals)
        normals[behind & ~front] *= -1
        return normals

    def height_below(self, xy):
        """(N,) the height [m] of what is under each point (x, y): a low solid's top, else the floor."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        cells = self._cells(np.column_stack([xy, np.full(len(xy), self.low[2])]))
        return self.floor[cells[:, 0], cells[:, 1]]

    # --- what can be seen ---------------------------------------------------------------------------
    def blocked(self, origins, targets):
        """(K,) whether the segment from each origin (x, y, z) to its target meets a solid voxel
        before it comes ``target_margin`` of the target."""
        origins = np.atleast_2d(np.asarray(origins, dtype=float))
        targets = np.atleast_2d(np.asarray(targets, dtype=float))
        out = np.zeros(len(origins), dtype=bool)
        for first in range(0, len(origins), _SEGMENTS):
            part = slice(first, first + _SEGMENTS)
            out[part] = self._march(origins[part], targets[part])
        return out

    def _march(self, origins, targets):
        ray = targets - origins
        stop = np.linalg.norm(ray, axis=1) - self.target_margin  # [m] along the ray
        active = np.flatnonzero(stop > 0)
        ray = ray[active] / (stop[active] + self.target_margin)[:, None]
        origin, stop = origins[active], stop[active]
        travelled = np.zeros(len(active))
        blocked = np.zeros(len(origins), dtype=bool)
        least = 0.5 * self.voxel
        slack = sqrt(3.0) * self.voxel  # a point anywhere in its voxel, a solid voxel's corner
        flat = self.solid.ravel()
        clear = self.clear.ravel()
        strides = np.array([self.shape[1] * self.shape[2], self.shape[2], 1])
        for _ in range(_STEPS):
            if not len(active):
                break
            at = origin + travelled[:, None] * ray
            inside = self._on_grid(at)
            cell = self._cells(at) @ strides
            hit = inside & flat[cell]
            blocked[active[hit]] = True
            step = np.where(inside, np.maximum(clear[cell] - slack, least), least)
            travelled += step
            going = ~hit & (travelled < stop)
            active, origin, ray, travelled, stop = active[going], origin[going], ray[going], travelled[going], \
                stop[going]
        return blocked
