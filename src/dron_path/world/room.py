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


def _segments_meet(a0, a1, b0, b1, touching):
    """(meets, overlap), each (A, B): segment a of the first set crosses or touches segment b of the
    second at a point; collinear ones overlap along a stretch (``touching``: an end on the other's
    counts, else only a stretch inside both)."""
    d, e = a1 - a0, b1 - b0
    r = b0[None, :, :] - a0[:, None, :]  # from segment a's start to segment b's start

    def cross(p, q):
        return p[..., 0] * q[..., 1] - p[..., 1] * q[..., 0]

    denominator = cross(d[:, None, :], e[None, :, :])
    eps = 1e-9
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(r, e[None, :, :]) / denominator  # along segment a
        u = cross(r, d[:, None, :]) / denominator  # along segment b
    meets = (np.abs(denominator) > eps) & (t >= -eps) & (t <= 1 + eps) & (u >= -eps) & (u <= 1 + eps)
    collinear = (np.abs(denominator) <= eps) & (np.abs(cross(r, d[:, None, :])) <= eps)
    length2 = np.sum(d * d, axis=1)[:, None]
    along_start = np.einsum("ijk,ik->ij", r, d) / length2
    along_end = np.einsum("ijk,ik->ij", r + e[None, :, :], d) / length2
    high, low = np.maximum(along_start, along_end), np.minimum(along_start, along_end)
    overlap = collinear & ((high >= -eps) & (low <= 1 + eps) if touching else (high > eps) & (low < 1 - eps))
    return meets, overlap


def crossing_walls(starts, ends):
    """The first pair (i, j) of walls that touch or cross other than at the end they share with
    their neighbour in the loop; None when there is none."""
    n = len(starts)
    meets, overlap = _segments_meet(starts, ends, starts, ends, touching=False)
    index = np.arange(n)
    neighbours = (np.abs(index[:, None] - index[None, :]) == 1) | (np.abs(index[:, None] - index[None, :]) == n - 1)
    # neighbours share one end: only an overlap along their length counts
    bad = np.triu((meets & ~neighbours) | overlap, k=1)
    pairs = np.argwhere(bad)
    return tuple(int(k) for k in pairs[0]) if len(pairs) else None


def loops_cross(walls, others):
    """Whether any wall of one loop touches or crosses any wall of another (Wall lists)."""
    ends = [np.array([getattr(w, end) for w in loop], dtype=float) for loop in (walls, others) for end in ("start", "end")]
    meets, overlap = _segments_meet(*ends, touching=True)
    return bool(np.any(meets | overlap))


def loop_inside(walls, others):
    """Whether a corner of the loop ``walls`` lies inside the loop ``others`` (Wall lists)."""
    polygon = Polygon(np.array([w.start for w in others], dtype=float))
    return bool(np.any(polygon.contains_points(np.array([w.start for w in walls], dtype=float))))
