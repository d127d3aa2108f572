"""Plan-view geometry of a room's walls: its polygon and the distance to its walls."""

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
