"""Which map points may lie in a pose's sonar cone, found through cells instead of all pairs.

The points are bucketed into cubic cells of side ``cell`` [m].  A cell can hold a point of a pose's
cone only if its bounding sphere (radius r, half the cell's diagonal) meets the cone: its centre's
distance along the heading lies in [-r, range + r], and in the (along, off-axis) half-plane the
centre lies within r of the wedge {along >= 0, off-axis <= along tan(half-angle)}, that is
``off_axis cos(h) - along sin(h) <= r`` (the wedge lies on the inner side of that line, and the
off-axis distance is 1-Lipschitz, so the test never drops a point the cone holds).  Given the
normals, a cell also keeps the box of its normals' x and y: the smallest n . heading over the box
(each product at the box's end that minimises it) is at most every point's own, product by product
in floating point too (rounding is monotonic), so a cell whose bound already fails the incidence
limit holds no point the pose sees (a wall's cell, whose points share one normal, is decided
exactly; half a room's cells face away from any one heading).  The bound is widened by MARGIN, so
that a last bit of cos or sin computed apart never decides it.  The points of
the cells that pass are handed to the exact test (dron_path.coverage.sonar.sonar_cone_visible_pairs),
which decides every boundary as ``sonar_cone_visible`` does: the cells only skip pairs that cannot
be seen, and the result is the exact one (test_cone_index.py compares them on every shipped map
under both limit settings).  A pose's cone holds about 1 % of a room's points; the cell test costs
a pose x cell product instead of a pose x point one.
"""

from math import cos, sin, sqrt

import numpy as np
from scipy import sparse

from dron_path.coverage.sonar import sonar_cone_visible_pairs

CELL = 0.25       # [m] cell side: 960 occupied cells in the square, ~10 points each at 10,000 points
MARGIN = 1e-6     # [m] added to every cell test's radius: far beyond the exact test's tolerance (1e-9)
_PAIRS = 4_000_000  # candidate (pose, point) pairs per exact-test block (1M: the same time, 0.5 GB more at 1M points)
_CELL_PAIRS = 2_000_000  # (pose, cell) elements per cell-test block


class ConeIndex:
    """The points of a cloud bucketed into cells, for the candidate pairs of many sonar poses."""

    def __init__(self, points, cell=CELL, normals=None):
        points = np.asarray(points, dtype=float)
        if not cell > 0:
            raise ValueError(f"cell must be positive, got {cell}")
        low = points.min(axis=0) if len(points) else np.zeros(3)
        ijk = np.floor((points - low) / cell).astype(np.int64)
        shape = ijk.max(axis=0) + 1 if len(points) else np.ones(3, dtype=np.int64)
        keys = np.ravel_multi_index(ijk.T, shape) if len(points) else np.zeros(0, dtype=np.int64)
        self.order = np.argsort(keys, kind="stable")              # points grouped cell by cell
        cells, self.starts, self.counts = np.unique(keys[self.order], return_index=True, return_counts=True)
        self.centres = low + (np.column_stack(np.unravel_index(cells, shape)) + 0.5) * cell
        self.radius = cell * sqrt(3.0) / 2.0 + MARGIN
        self.normal_low = self.normal_high = None  # (C, 2): each cell's normals' x, y box
        if normals is not None and len(points):
            grouped = np.asarray(normals, dtype=float)[self.order, :2]
            self.normal_low = np.minimum.reduceat(grouped, self.starts, axis=0)
            self.normal_high = np.maximum.reduceat(grouped, self.starts, axis=0)

    def __len__(self):
        return len(self.centres)

    def cells_near(self, poses, cone):
        """(pose index, cell index) of every cell whose sphere meets a pose's cone (poses (P, 4))."""
        headings = cone.yaws(poses[:, 3])
        c, s = np.cos(headings)[:, None], np.sin(headings)[:, None]
        rows, cols = [], []
        block = max(1, _CELL_PAIRS // max(1, len(self)))
        for first in range(0, len(poses), block):
            part = slice(first, first + block)
            d = self.centres[None] - poses[part, None, :3]         # (B, C, 3)
            along = d[..., 0] * c[part] + d[..., 1] * s[part]
            off_axis = np.sqrt(np.maximum(np.einsum("bck,bck->bc", d, d) - along ** 2, 0.0))
            near = (along >= -self.radius) & (along <= cone.range + self.radius)
            near &= off_axis * cos(cone.half_angle) - along * sin(cone.half_angle) <= self.radius
            if self.normal_low is not None:  # the cell's least n . heading against the incidence limit
                least = np.minimum(self.normal_low[:, 0] * c[part], self.normal_high[:, 0] * c[part])
                least += np.minimum(self.normal_low[:, 1] * s[part], self.normal_high[:, 1] * s[part])
                near &= least <= cone.incidence_bound() + MARGIN
            pose, cell = np.nonzero(near)
            rows.append(pose + first)
            cols.append(cell)
        return (np.concatenate(rows), np.concatenate(cols)) if rows else (np.zeros(0, int), np.zeros(0, int))

    def candidate_pairs(self, pose_index, cell_index):
        """The (pose, point) pairs of the given (pose, cell) pairs: every point of each cell."""
        counts = self.counts[cell_index]
        total = int(counts.sum())
        poses = np.repeat(pose_index, counts)
        # each cell's run of positions in self.order: its start, then 0, 1, ... within it
        offsets = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        return poses, self.order[np.repeat(self.starts[cell_index], counts) + offsets]


def visibility_matrix(points, normals, poses, cone, surfaces=None, index=None):
    """CSR (P, N) bool: which points each pose's sonar cone sees (hidden by ``surfaces`` when the
    cone occludes), the exact test run on the pairs the cells leave.  ``index``: a ConeIndex of
    ``points`` to reuse (built here otherwise).  The pairs come pose by pose, so the matrix is
    assembled row-major directly (a row's column indices in cell order, not sorted), int32 indices
    while the points fit: no (row, column) copy of every pair, whose int64s would take 16 bytes
    a pair (3 GB at a million points)."""
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    index = ConeIndex(points, normals=normals) if index is None else index
    per_pose = np.zeros(len(poses), dtype=np.int64)
    columns = []
    if len(points) and len(poses):
        pose_of, cell_of = index.cells_near(poses, cone)   # ordered by pose, then cell
        points_so_far = np.cumsum(index.counts[cell_of])
        first = 0
        kind = np.int32 if len(points) < np.iinfo(np.int32).max else np.int64
        while first < len(cell_of):  # blocks of (pose, cell) pairs holding about _PAIRS points each
            before = points_so_far[first - 1] if first else 0
            end = max(first + 1, int(np.searchsorted(points_so_far, before + _PAIRS, side="right")))
            pose, point = index.candidate_pairs(pose_of[first:end], cell_of[first:end])
            seen = sonar_cone_visible_pairs(np.take(points, point, axis=0), np.take(normals, point, axis=0), poses,
                                            cone, surfaces, pose_of=pose)  # np.take: the fast row gather
            per_pose += np.bincount(pose[seen], minlength=len(poses))
            columns.append(point[seen].astype(kind))
            first = end
    indices = np.concatenate(columns) if columns else np.zeros(0, dtype=np.int32)
    indptr = np.concatenate([[0], np.cumsum(per_pose)])
    return sparse.csr_matrix((np.ones(len(indices), dtype=bool), indices, indptr), shape=(len(poses), len(points)))
