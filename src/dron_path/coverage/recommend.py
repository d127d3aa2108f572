"""recommend_pose (§3.8.2, §4.4.4): a pose facing the largest patch of unseen points.

For every unseen point the thesis counts, by breadth-first search through unseen points only,
the unseen points within ``depth`` hops of the neighbour graph, and picks the first point with the
highest count; the drone is sent ``standoff`` metres out along that point's normal, facing it.

The thesis runs one Python BFS per point.  Here all searches run at once as sparse matrix
products: row i of (I + A)^d, A the adjacency among unseen points, is non-zero exactly at the unseen
points within d hops of i.  ``UnseenPatches`` keeps the sizes between calls and searches again only
from the points whose patch can have changed (those within d hops of a point seen since): a stalled
loop asks for the same sizes cycle after cycle, and a cycle changes a few patches.
"""

import numpy as np
from scipy import sparse


def unseen_patch_sizes(graph, seen, depth=10):
    """For each point, the number of other unseen points within ``depth`` hops through unseen points.

    graph: (N, N) symmetric sparse adjacency; seen: (N,) bool.  Seen points get -1.
    """
    if depth < 1:
        raise ValueError(f"depth must be at least 1 hop, got {depth}")
    seen = np.asarray(seen, dtype=bool)
    counts = np.full(len(seen), -1, dtype=np.int64)
    unseen = np.flatnonzero(~seen)
    if unseen.size == 0:
        return counts
    counts[unseen] = _ball_sizes(_step(graph, unseen), slice(None), depth)
    return counts


def _ball_sizes(step, rows, depth):
    """For each of ``rows`` (indices into ``step``, I + A over some points), how many other points
    lie within ``depth`` hops: the non-zeros of those rows of step^depth, less the point itself."""
    reach = step[rows]
    for _ in range(depth - 1):
        grown = reach @ step
        grown.data[:] = 1.0  # keep it a 0/1 pattern: only who is reached matters
        if grown.nnz == reach.nnz:
            break  # a fixed point: these balls already fill their connected components
        reach = grown
    return np.diff(reach.indptr) - 1


def _step(graph, points):
    """I + A of ``graph`` among ``points`` (sorted indices), CSR float32."""
    return (graph[points][:, points].astype(np.float32)
            + sparse.identity(points.size, dtype=np.float32, format="csr")).tocsr()


class UnseenPatches:
    """``unseen_patch_sizes`` of one graph and depth, kept from call to call.

    The patch of an unseen point changes only if its old patch held a point seen since (a path of
    at most ``depth`` hops through unseen points that avoids every newly seen point is still one);
    by symmetry those are the points within ``depth`` hops of the newly seen ones among the points
    unseen before.  Only their rows are searched again; any other change of the mask (a point
    unseen again: a reset, a restored record) searches everything.  The sizes are the ones
    ``unseen_patch_sizes`` gives, exactly (test_recommend.py)."""

    def __init__(self, graph, depth=10):
        if depth < 1:
            raise ValueError(f"depth must be at least 1 hop, got {depth}")
        self.graph, self.depth = graph.tocsr(), int(depth)
        self.seen = None
        self.counts = None

    def sizes(self, seen):
        """(N,) the size of each point's unseen patch (-1 for seen points) under ``seen``."""
        seen = np.asarray(seen, dtype=bool)
        if self.seen is not None and np.array_equal(seen, self.seen):
            return self.counts.copy()
        if self.seen is None or np.any(self.seen & ~seen):
            counts = unseen_patch_sizes(self.graph, seen, self.depth)
        else:
            counts = self._update(seen)
        self.seen, self.counts = seen.copy(), counts
        return counts.copy()

    def _update(self, seen):
        before = np.flatnonzero(~self.seen)              # unseen at the last call
        newly = self.seen[before] != seen[before]       # ... and seen since, as positions in before
        # the points within depth hops of a newly seen one, through the points unseen before
        among = self.graph[before][:, before].tocsr()
        near = newly.copy()
        frontier = newly.copy()
        for _ in range(self.depth):
            frontier = (among @ frontier.astype(np.float32)) > 0
            frontier &= ~near
            if not frontier.any():
                break
            near |= frontier
        counts = self.counts.copy()
        counts[seen] = -1
        affected = before[near & ~newly]
        if affected.size:
            unseen = np.flatnonzero(~seen)
            counts[affected] = _ball_sizes(_step(self.graph, unseen), np.searchsorted(unseen, affected), self.depth)
        return counts


def recommended_point(graph, seen, depth=10, failures=None, patches=None):
    """§4.4.4's choice: the index of the unseen point with the largest unseen patch, or None.

    ``failures`` (N,) counts the views of each point that saw nothing when flown; when given, the
    choice is among the unseen points with the fewest, so a point the drone failed to see waits
    until the others have had as many tries (without it a flown mission can ask for the same view
    forever).  Offline every recommended view is reached exactly and no count grows.  ``patches``:
    an UnseenPatches of ``graph`` and ``depth`` to take the sizes from (searched afresh otherwise)."""
    counts = unseen_patch_sizes(graph, seen, depth) if patches is None else patches.sizes(seen)
    if counts.max() < 0:
        return None
    if failures is not None:
        unseen = counts >= 0
        counts = np.where(unseen & (failures == failures[unseen].min()), counts, -1)
    return int(np.argmax(counts))  # first of the highest, as the thesis's strict '<' keeps it


def recommend_pose(points, normals, seen, graph, bounds, depth=10, standoff=1.0):
    """The §4.4.4 pose (x, y, z, yaw) facing the unseen point with the largest unseen patch.

    Returns None when every point is seen.  The pose is ``standoff`` metres out along the point's
    normal at the point's height, yaw facing the point, clipped into ``bounds`` (4 x [min, max]).
    """
    best = recommended_point(graph, seen, depth)
    if best is None:
        return None
    return facing_poses(points[best:best + 1], normals[best:best + 1], bounds, standoff)[0]


def fan_poses(point, normal, bounds, reach, spread, standoffs=6, bearings=9, heights=5):
    """Poses around ``point`` facing it, clipped into ``bounds``: ``standoffs`` distances from 0.5 m to
    ``reach`` [m], ``bearings`` directions within ``spread`` [rad] of its normal, at ``heights``
    levels across the bounds' z range and at the point's own height.  Returns (K, 4)."""
    distance = np.linspace(0.5, reach, standoffs)
    along = np.arctan2(normal[1], normal[0]) + np.linspace(-spread, spread, bearings)
    z = np.append(np.linspace(bounds[2, 0], bounds[2, 1], heights), np.clip(point[2], *bounds[2]))
    d, b, h = (grid.ravel() for grid in np.meshgrid(distance, along, z, indexing="ij"))
    poses = np.column_stack([point[0] + d * np.cos(b), point[1] + d * np.sin(b), h, np.zeros_like(d)])
    poses[:, :3] = np.clip(poses[:, :3], bounds[:3, 0], bounds[:3, 1])
    poses[:, 3] = np.arctan2(point[1] - poses[:, 1], point[0] - poses[:, 0])  # face it from where it landed
    return clip_pose(poses, bounds)


def facing_poses(points, normals, bounds, standoff=1.0):
    """(N, 4) poses ``standoff`` metres out along each point's normal at its height, facing it,
    clipped into ``bounds`` (4 x [min, max])."""
    poses = np.column_stack([points[:, 0] + standoff * normals[:, 0], points[:, 1] + standoff * normals[:, 1],
                             points[:, 2], np.arctan2(-normals[:, 1], -normals[:, 0])])
    return clip_pose(poses, bounds)


def clip_pose(pose, bounds):
    """Clip x, y, z into ``bounds`` and wrap yaw into the yaw range (a 2*pi-periodic angle).

    ``pose`` is one (4,) pose or a (P, 4) batch.
    """
    pose = np.array(pose, dtype=float)
    pose[..., :3] = np.clip(pose[..., :3], bounds[:3, 0], bounds[:3, 1])
    lo, hi = bounds[3]
    if hi - lo >= 2 * np.pi - 1e-9:
        pose[..., 3] = lo + np.mod(pose[..., 3] - lo, 2 * np.pi)
    else:
        pose[..., 3] = np.clip(pose[..., 3], lo, hi)
    return pose
