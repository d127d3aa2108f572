"""The map's neighbour graph, from a Delaunay triangulation (§2.2.6, §4.4.2).

The thesis triangulates one unrolled wall and stitches the others to it by index arithmetic, which
only fits its square room.  Here the whole cloud is triangulated in 3-D (Qhull, joggled so that
the coplanar wall grids are not degenerate) and the edges longer than the surface's sampling
allow are dropped: what stays connects each point to its neighbours on the same surface, and
across a corner, for any map.
"""

import numpy as np
from scipy import sparse
from scipy.spatial import Delaunay, cKDTree

# Edge kept when at most this multiple of the median hypot(1st, 4th neighbour distance): on a
# rectangular grid that is the cell's diagonal, so sides and diagonals stay and nothing longer.
_EDGE_SLACK = 1.01


def neighbour_graph(points, max_edge=None):
    """Symmetric sparse adjacency (N x N, CSR, bool) of the Delaunay edges no longer than max_edge [m].

    ``max_edge`` defaults to the sampling cell's diagonal, estimated from nearest-neighbour distances.
    """
    points = np.asarray(points, dtype=float)
    if max_edge is None:
        distances, _ = cKDTree(points).query(points, k=min(5, len(points)))
        max_edge = _EDGE_SLACK * np.median(np.hypot(distances[:, 1], distances[:, -1]))
    simplices = Delaunay(points, qhull_options="QJ Qbb").simplices
    corners = simplices.shape[1]
    pairs = np.concatenate([simplices[:, [a, b]] for a in range(corners) for b in range(a + 1, corners)])
    pairs = np.unique(np.sort(pairs, axis=1), axis=0)
    lengths = np.linalg.norm(points[pairs[:, 0]] - points[pairs[:, 1]], axis=1)
    pairs = pairs[lengths <= max_edge]
    n = len(points)
    rows = np.concatenate([pairs[:, 0], pairs[:, 1]])
    cols = np.concatenate([pairs[:, 1], pairs[:, 0]])
    return sparse.csr_matrix((np.ones(len(rows), dtype=bool), (rows, cols)), shape=(n, n))


def point_spacing(points):
    """[m] the median distance from each point to its nearest other point: the map's sampling."""
    points = np.asarray(points, dtype=float)
    if len(points) < 2:
        return 0.0
    distances, _ = cKDTree(points).query(points, k=2)
    return float(np.median(distances[:, 1]))
