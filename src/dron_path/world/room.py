"""Plan-view geometry of a room's walls: its polygon, the distance to its walls, whether they cross."""

import numpy as np
from matplotlib.path import Path as Polygon


def room_polygon(walls):
    """The walls (Wall list, in order) as a closed polygon, or None when they do not close."""
    if not walls:
        return None
    for wall, following in zip(walls, walls[1:] + walls[:1]):
        if not np.allclose(wall.end, following.start):
            return None
    return Polygon(np.array([wall.start for wall in walls]))


def wall_distance(xy, walls):
    """Horizontal distance [m] from each point of ``xy`` (N, 2) to the nearest wall segment."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    if not walls:
        return np.full(len(xy), np.inf)
    start = np.array([wall.start for wall in walls], dtype=float)
    direction = np.array([wall.end - wall.start for wall in walls], dtype=float)
    relative = xy[:, None, :] - start[None]
    along = np.clip(np.einsum("nwk,wk->nw", relative, direction) / np.sum(direction ** 2, axis=1), 0.0, 1.0)
    return np.linalg.norm(relative - along[..., None] * direction[None], axis=2).min(axis=1)


def inside_room(xy, walls, clearance=0.0):
    """Which points of ``xy`` (N, 2) lie inside the room (all of them if the walls do not close)
    and at least ``clearance`` [m] from every wall."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    polygon = room_polygon(list(walls))
    inside = np.ones(len(xy), dtype=bool) if polygon is None else polygon.contains_points(xy)
    if clearance > 0:
        inside &= wall_distance(xy, list(walls)) >= clearance
    return inside


def crossing_walls(starts, ends):
    """The first pair (i, j) of walls that touch or cross other than at the end they share with
    their neighbour in the loop; None when there is none."""
    n = len(starts)
    d = ends - starts
    r = starts[None, :, :] - starts[:, None, :]          # from wall i's start to wall j's start

    def cross(a, b):
        return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]

    denominator = cross(d[:, None, :], d[None, :, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(r, d[None, :, :]) / denominator        # along wall i
        u = cross(r, d[:, None, :]) / denominator        # along wall j
    eps = 1e-9
    meets = (np.abs(denominator) > eps) & (t >= -eps) & (t <= 1 + eps) & (u >= -eps) & (u <= 1 + eps)
    # collinear walls that overlap
    collinear = (np.abs(denominator) <= eps) & (np.abs(cross(r, d[:, None, :])) <= eps)
    length2 = np.sum(d * d, axis=1)[:, None]
    along_start = np.einsum("ijk,ik->ij", r, d) / length2
    along_end = np.einsum("ijk,ik->ij", r + d[None, :, :], d) / length2
    overlap = collinear & (np.maximum(along_start, along_end) > eps) & (np.minimum(along_start, along_end) < 1 - eps)
    index = np.arange(n)
    neighbours = (np.abs(index[:, None] - index[None, :]) == 1) | (np.abs(index[:, None] - index[None, :]) == n - 1)
    # neighbours share one end: only an overlap along their length counts
    bad = np.triu((meets & ~neighbours) | overlap, k=1)
    pairs = np.argwhere(bad)
    return tuple(int(k) for k in pairs[0]) if len(pairs) else None


def loops_cross(walls, others):
    """Whether any wall of one loop touches or crosses any wall of another (Wall lists)."""
    a0 = np.array([w.start for w in walls], dtype=float)
    a1 = np.array([w.end for w in walls], dtype=float)
    b0 = np.array([w.start for w in others], dtype=float)
    b1 = np.array([w.end for w in others], dtype=float)
    d, e = a1 - a0, b1 - b0
    r = b0[None, :, :] - a0[:, None, :]

    def cross(p, q):
        return p[..., 0] * q[..., 1] - p[..., 1] * q[..., 0]

    denominator = cross(d[:, None, :], e[None, :, :])
    eps = 1e-9
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(r, e[None, :, :]) / denominator
        u = cross(r, d[:, None, :]) / denominator
    meets = (np.abs(denominator) > eps) & (t >= -eps) & (t <= 1 + eps) & (u >= -eps) & (u <= 1 + eps)
    collinear = (np.abs(denominator) <= eps) & (np.abs(cross(r, d[:, None, :])) <= eps)
    length2 = np.sum(d * d, axis=1)[:, None]
    s0 = np.einsum("ijk,ik->ij", r, d) / length2
    s1 = np.einsum("ijk,ik->ij", r + e[None, :, :], d) / length2
    overlap = collinear & (np.maximum(s0, s1) >= -eps) & (np.minimum(s0, s1) <= 1 + eps)
    return bool(np.any(meets | overlap))


def loop_inside(walls, others):
    """Whether a corner of the loop ``walls`` lies inside the loop ``others`` (Wall lists)."""
    polygon = Polygon(np.array([w.start for w in others], dtype=float))
    return bool(np.any(polygon.contains_points(np.array([w.start for w in walls], dtype=float))))
