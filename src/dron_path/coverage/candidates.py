"""A candidate set of poses for a map and what each one sees, held as a sparse matrix.

The candidates are a grid over the room's free space (x, y every ``spacing`` metres at least
``clearance`` from the walls and the obstacles, at each of ``z_levels``, with ``yaw_steps``
headings), plus, for the points no grid pose sees, the poses facing them as recommend_pose builds
them (§4.4.4) where the drone fits, and for any point still missed the pose that found it coverable
(dron_path.coverage.coverable), so the set sees every coverable point.  Every
candidate's sonar view is computed through a cell index of the points (dron_path.coverage.cone_index:
the exact test on the pairs whose cells meet the cone) and stored as a CSR matrix (candidates x
points), so a planner's gain is a sparse product.
"""

from dataclasses import dataclass

import numpy as np
from scipy import sparse

from dron_path import settings
from dron_path.coverage.cone_index import ConeIndex, visibility_matrix
from dron_path.coverage.coverable import coverable_points
from dron_path.coverage.recommend import facing_poses


@dataclass(frozen=True)
class CandidateGrid:
    """How to lay out grid candidates: spacing and clearance [m], heights [m], headings per turn
    (defaults: config/coverage.yaml's ``candidates``, through ``from_dict``)."""

    spacing: float
    clearance: float
    z_levels: tuple
    yaw_steps: int
    standoff: float  # of the poses facing points the grid misses [m]
    offset: tuple = (0.0, 0.0, 0.0)  # the grid moved by (x [m], y [m], yaw [rad]): a campaign replicate's

    def __post_init__(self):
        if not (self.spacing > 0 and self.clearance >= 0 and self.yaw_steps >= 1 and len(self.z_levels) >= 1):
            raise ValueError(f"bad candidate grid {self}")

    @classmethod
    def from_dict(cls, values=None):
        """``values`` (any subset of config/coverage.yaml's ``candidates``) over its defaults."""
        values = settings.merged(settings.defaults("coverage.yaml")["candidates"], values, "candidates")
        values["z_levels"] = tuple(float(z) for z in values["z_levels"])
        return cls(**values)


def grid_poses(coverage_map, grid):
    """(P, 4) grid poses inside the room, clear of the walls and obstacles, within the map's bounds."""
    bounds = coverage_map.bounds
    dx, dy, dyaw = grid.offset
    xs = np.arange(bounds[0, 0] + dx, bounds[0, 1] + 1e-9, grid.spacing)
    ys = np.arange(bounds[1, 0] + dy, bounds[1, 1] + 1e-9, grid.spacing)
    xy = np.array(np.meshgrid(xs, ys, indexing="ij")).reshape(2, -1).T
    zs = np.array([z for z in grid.z_levels if bounds[2, 0] <= z <= bounds[2, 1]])
    xyz = np.column_stack([np.repeat(xy, len(zs), axis=0), np.tile(zs, len(xy))])
    xyz = xyz[coverage_map.surfaces.is_free(xyz, grid.clearance)]
    yaws = bounds[3, 0] + dyaw + np.arange(grid.yaw_steps) * (2 * np.pi / grid.yaw_steps)
    return np.column_stack([np.repeat(xyz, len(yaws), axis=0), np.tile(yaws, len(xyz))])


class CandidateSet:
    """Candidate poses (P, 4) and their visibility (CSR P x N) over a Coverage's map."""

    def __init__(self, coverage, grid=None):
        grid = CandidateGrid.from_dict() if grid is None else grid
        cmap = coverage.map
        poses = self._reachable(coverage, grid_poses(cmap, grid))
        index = ConeIndex(cmap.points, normals=cmap.normals)
        visibility = visibility_matrix(cmap.points, cmap.normals, poses, coverage.cone, coverage.surfaces, index)
        self.grid_count = len(poses)
        missed = np.flatnonzero(np.asarray(visibility.sum(axis=0)).ravel() == 0)
        if len(missed):  # the points the grid misses get their own facing poses (§4.4.4), where they fit
            facing = facing_poses(cmap.points[missed], cmap.normals[missed], cmap.bounds, grid.standoff)
            facing = self._reachable(coverage, facing[cmap.surfaces.is_free(facing[:, :3], grid.clearance)])
            poses = np.vstack([poses, facing])
            visibility = sparse.vstack([visibility, visibility_matrix(cmap.points, cmap.normals, facing,
                                                                      coverage.cone, coverage.surfaces, index)], format="csr")
            missed = np.flatnonzero(np.asarray(visibility.sum(axis=0)).ravel() == 0)
        if len(missed) and (cmap.obstacles or cmap.occupancy is not None):  # a facing pose in or near an
            # obstacle (or a scan's clutter): the coverable's witness
            _, witnesses = coverable_points(cmap, coverage.cone, grid.clearance, witnesses=True,
                                            reachable=coverage.reachable)
            extra = np.unique(witnesses[missed][np.all(np.isfinite(witnesses[missed]), axis=1)], axis=0)
            poses = np.vstack([poses, extra])
            visibility = sparse.vstack([visibility, visibility_matrix(cmap.points, cmap.normals, extra,
                                                                      coverage.cone, coverage.surfaces, index)], format="csr")
        self.poses = poses
        self.visibility = visibility
        self.coverable = np.asarray(visibility.sum(axis=0)).ravel() > 0

    @staticmethod
    def _reachable(coverage, poses):
        """``poses`` without those a flown mission's routes cannot end at (``coverage.reachable``): a
        pose free in 3-D may lie in a pocket that plan-view routes do not reach (between a table and
        a wall), where it would only fail as no_route."""
        return poses if coverage.reachable is None or not len(poses) else poses[coverage.reachable(poses[:, :2])]

    def __len__(self):
        return len(self.poses)

    def gains(self, seen):
        """How many unseen points every candidate sees, (P,) ints."""
        return self.visibility @ (~seen).astype(np.int32)

    def without(self, dropped):
        """A view of this set whose candidates where ``dropped`` (P,) bool is true see nothing (their
        indices kept, so a plan over the view names this set's candidates), and whose coverable points
        are those the others see: what a finish plans over once some of its poses failed for good."""
        view = object.__new__(CandidateSet)
        view.__dict__.update(self.__dict__)
        keep = ~np.asarray(dropped, dtype=bool)
        view.visibility = sparse.csr_matrix(self.visibility.multiply(keep[:, None]), dtype=self.visibility.dtype)
        view.visibility.eliminate_zeros()
        view.coverable = self.coverable & (np.asarray(view.visibility.sum(axis=0)).ravel() > 0)
        return view

    def sees(self, index):
        """Indices of the points candidate ``index`` sees."""
        start, end = self.visibility.indptr[index], self.visibility.indptr[index + 1]
        return self.visibility.indices[start:end]
