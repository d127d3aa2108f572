"""A room's surfaces in 3-D: its outline's walls and its obstacles, for everything that asks where the
drone may be and what it can see.

Every wall is a vertical face from the floor to its top (the room's height, or its obstacle's).
``Surfaces`` answers, vectorised over points: is a point free (inside the room, clear of every
surface by a clearance, over a low obstacle counted from its top), how far is the nearest surface,
what is under a point (an obstacle's top, else the floor), and is the straight segment between
two points blocked by a face before it reaches its end.

Boundaries are decided with a tolerance, never by the last bit: a clearance is kept within
``CLEARANCE_TOLERANCE``, and a segment that ends on a face (the
sonar's target on its own wall) or grazes a face's edge (a corner shared with the target's wall, an
obstacle's corner) is not blocked; it must cross a face's interior ``BLOCK_TOLERANCE`` before its end.

A convex room without obstacles (the thesis's square) hides nothing from a pose inside it: a segment
between two points of a convex prism stays in it, so it meets a face's plane only at its end.  There
``blocked`` tests only the segments with an end outside (``CONVEX_TOLERANCE``), and the others are
not blocked: the full test gives them the same answer except where the target lies within that
tolerance of a face seen at a grazing angle (under 0.06 degrees), which the sonar's incidence limit
has already refused, and where the full test would be deciding by the target's last bits.
"""

import numpy as np
from matplotlib.path import Path as Polygon

from dron_path.world.room import room_polygon

BLOCK_TOLERANCE = 1e-6  # [m] a crossing this close to the segment's end or a face's edge does not block
# [m] a point this little short of a clearance still has it: grids put points exactly a clearance
# from a face (x = 7.0 by the table's 6.7), where the last bit of the distance would decide
CLEARANCE_TOLERANCE = 1e-9
_PAIR_FACES = 2_000_000  # segment x face elements per vectorised block
# From this many segments, a loop over the faces (each a pass over every segment still unblocked)
# beats one (segments x faces) product: measured on H (12 faces), 1,700 against 620 us at 2,000
# segments and 5.3 against 0.7 s at 2,000,000; the product wins below ~1,000 (130 against 620 us at 50)
_BY_FACE = 1_000
_SEGMENTS = 1_000_000  # segments per pass of the loop over the faces
CONVEX_TOLERANCE = 1e-9  # [m] a target this far outside a convex room's outline still counts as in it


class Surfaces:
    """The vertical faces of ``walls`` (the outline, ``height`` [m] high) and of ``obstacles``
    (dron_path.world.maps.Obstacle, each its own height), with the obstacles' footprints."""

    def __init__(self, walls, height, obstacles=()):
        walls, obstacles = list(walls), list(obstacles)
        faces = [(w.start, w.end, float(height)) for w in walls]
        faces += [(w.start, w.end, float(o.height)) for o in obstacles for w in o.walls]
        self.start = np.array([f[0] for f in faces], dtype=float).reshape(-1, 2)
        self.direction = np.array([f[1] - f[0] for f in faces], dtype=float).reshape(-1, 2)
        self.top = np.array([f[2] for f in faces], dtype=float)
        self.height = float(height)
        self.outline = room_polygon(walls)
        self.outline_faces = len(walls)
        self.footprints = [Polygon(o.footprint) for o in obstacles]
        self.obstacle_tops = np.array([o.height for o in obstacles], dtype=float)
        # the outline's inward normals when it is convex and nothing stands in it (None otherwise)
        self._convex_inward = _convex_inward_normals(self.start, self.direction) \
            if self.outline is not None and not obstacles else None

    def __len__(self):
        return len(self.top)

    # --- where the drone may be ---------------------------------------------------------------------
    def _horizontal_distance(self, xy, faces=slice(None)):
        """(N, F) horizontal distance from each point to each face's segment."""
        start, direction = self.start[faces], self.direction[faces]
        relative = xy[:, None, :] - start[None]
        along = np.clip(np.einsum("nfk,fk->nf", relative, direction) / np.sum(direction ** 2, axis=1), 0.0, 1.0)
        return np.linalg.norm(relative - along[..., None] * direction[None], axis=2)

    def inside_obstacle(self, xy):
        """(N,) index of the obstacle whose footprint holds each point (x, y), -1 for none."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        which = np.full(len(xy), -1)
        for index, footprint in enumerate(self.footprints):
            which[(which < 0) & footprint.contains_points(xy)] = index
        return which

    def height_below(self, xy):
        """(N,) the height [m] of what is under each point (x, y): an obstacle's top, else 0 (the floor)."""
        which = self.inside_obstacle(xy)
        below = np.zeros(len(which))
        below[which >= 0] = self.obstacle_tops[which[which >= 0]]
        return below

    def distance(self, points):
        """(N,) distance [m] from each point (x, y, z) to the nearest wall or obstacle surface (faces
        and the tops of low obstacles; not the floor)."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        if not len(self):
            return np.full(len(points), np.inf)
        horizontal = self._horizontal_distance(points[:, :2])
        above = np.maximum(points[:, 2:3] - self.top[None], 0.0)
        nearest = np.sqrt(horizontal ** 2 + above ** 2).min(axis=1)
        which = self.inside_obstacle(points[:, :2])
        over = which >= 0  # above a footprint: its top is nearer than its faces' edges
        nearest[over] = np.minimum(nearest[over], np.abs(points[over, 2] - self.obstacle_tops[which[over]]))
        return nearest

    def clear_of_obstacles(self, points, clearance=0.0):
        """(N,) whether each point (x, y, z) is outside every obstacle by ``clearance`` [m] (over a
        low obstacle: ``clearance`` above its top)."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        clear = np.ones(len(points), dtype=bool)
        if not self.footprints:
            return clear
        faces = slice(self.outline_faces, None)
        horizontal = self._horizontal_distance(points[:, :2], faces)
        above = np.maximum(points[:, 2:3] - self.top[None, faces], 0.0)
        clear &= np.sqrt(horizontal ** 2 + above ** 2).min(axis=1) >= clearance - CLEARANCE_TOLERANCE
        which = self.inside_obstacle(points[:, :2])
        inside = which >= 0
        inside[inside] = points[inside, 2] < self.obstacle_tops[which[inside]] + clearance - CLEARANCE_TOLERANCE
        return clear & ~inside

    def is_free(self, points, clearance=0.0):
        """(N,) whether each point (x, y, z) is inside the room, ``clearance`` [m] from its walls, and
        clear of every obstacle by ``clearance`` (``clear_of_obstacles``)."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        free = np.ones(len(points), dtype=bool) if self.outline is None else self.outline.contains_points(points[:, :2])
        if self.outline_faces and clearance > 0:
            free &= self._horizontal_distance(points[:, :2], slice(0, self.outline_faces)).min(axis=1) \
                >= clearance - CLEARANCE_TOLERANCE
        return free & self.clear_of_obstacles(points, clearance)

    def plan_free(self, xy, clearance, z_range=(0.0, 0.0)):
        """(N,) whether each point (x, y) is free in plan view: on the floor, where every obstacle
        stands in the way however low (a route goes around a table); ``z_range`` is not needed."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        return self.is_free(np.column_stack([xy, np.zeros(len(xy))]), clearance)

    # --- what can be seen ---------------------------------------------------------------------------
    def blocked(self, origins, targets):
        """(K,) whether the segment from each origin (x, y, z) to its target crosses a face's interior
        more than BLOCK_TOLERANCE before the target."""
        origins = np.atleast_2d(np.asarray(origins, dtype=float))
        targets = np.atleast_2d(np.asarray(targets, dtype=float))
        out = np.zeros(len(origins), dtype=bool)
        if not len(self):
            return out
        if self._convex_inward is not None:  # only a segment with an end outside the room can cross a face
            outside = np.flatnonzero(~self._in_convex_room(origins, BLOCK_TOLERANCE)
                                     | ~self._in_convex_room(targets, -CONVEX_TOLERANCE))
            if len(outside) < len(origins):
                out[outside] = self._blocked_all(origins[outside], targets[outside])
                return out
        return self._blocked_all(origins, targets)

    def _in_convex_room(self, points, margin):
        """(K,) whether each point lies inside the convex outline by ``margin`` [m] (negative: at most
        that far outside), between the floor and the walls' top by the same margin."""
        inside = (points[:, 2] >= margin) & (points[:, 2] <= self.height - margin)
        for start, inward in zip(self.start, self._convex_inward):
            inside &= (points[:, 0] - start[0]) * inward[0] + (points[:, 1] - start[1]) * inward[1] >= margin
        return inside

    def _blocked_all(self, origins, targets):
        out = np.zeros(len(origins), dtype=bool)
        by_face = len(origins) >= _BY_FACE  # both ways compute the same expressions, element by element
        block = _SEGMENTS if by_face else max(1, _PAIR_FACES // len(self))
        test = self._blocked_by_face if by_face else self._blocked_block
        for first in range(0, len(origins), block):
            out[first:first + block] = test(origins[first:first + block], targets[first:first + block])
        return out

    def _blocked_by_face(self, origins, targets):
        """``_blocked_block``'s test a face at a time: each face's crossing is found on the segments no
        face before it blocked, and its position along the face and height only where it crosses."""
        ray = targets[:, :2] - origins[:, :2]
        length = np.maximum(np.linalg.norm(ray, axis=1), 1e-12)
        face_length = np.linalg.norm(self.direction, axis=1)
        blocked = np.zeros(len(origins), dtype=bool)
        for face in range(len(self)):
            sx, sy = self.direction[face]
            qx, qy = self.start[face, 0] - origins[:, 0], self.start[face, 1] - origins[:, 1]
            denominator = ray[:, 0] * sy - ray[:, 1] * sx
            parallel = np.abs(denominator) < 1e-12
            denominator[parallel] = 1.0
            t = (qx * sy - qy * sx) / denominator
            crossing = np.flatnonzero(~parallel & ~blocked & (t * length > BLOCK_TOLERANCE)
                                      & ((1.0 - t) * length > BLOCK_TOLERANCE))
            if not len(crossing):
                continue
            t = t[crossing]
            u = (qx[crossing] * ray[crossing, 1] - qy[crossing] * ray[crossing, 0]) / denominator[crossing]
            z = origins[crossing, 2] + t * (targets[crossing, 2] - origins[crossing, 2])
            hit = (u * face_length[face] > BLOCK_TOLERANCE) & ((1.0 - u) * face_length[face] > BLOCK_TOLERANCE) \
                & (z < self.top[face] - BLOCK_TOLERANCE) & (z > BLOCK_TOLERANCE)
            blocked[crossing[hit]] = True
        return blocked

    def _blocked_block(self, origins, targets):
        ray = targets[:, :2] - origins[:, :2]                         # (K, 2)
        length = np.maximum(np.linalg.norm(ray, axis=1), 1e-12)        # horizontal length [m]
        q = self.start[None] - origins[:, None, :2]                    # (K, F, 2)
        s = self.direction[None]
        denominator = ray[:, None, 0] * s[..., 1] - ray[:, None, 1] * s[..., 0]
        parallel = np.abs(denominator) < 1e-12
        denominator = np.where(parallel, 1.0, denominator)
        t = (q[..., 0] * s[..., 1] - q[..., 1] * s[..., 0]) / denominator       # along the segment
        u = (q[..., 0] * ray[:, None, 1] - q[..., 1] * ray[:, None, 0]) / denominator  # along the face
        face_length = np.linalg.norm(self.direction, axis=1)[None]
        crossing = ~parallel & (t * length[:, None] > BLOCK_TOLERANCE) \
            & ((1.0 - t) * length[:, None] > BLOCK_TOLERANCE) \
            & (u * face_length > BLOCK_TOLERANCE) & ((1.0 - u) * face_length > BLOCK_TOLERANCE)
        z = origins[:, None, 2] + t * (targets[:, None, 2] - origins[:, None, 2])
        return np.any(crossing & (z < self.top[None] - BLOCK_TOLERANCE) & (z > BLOCK_TOLERANCE), axis=1)


def _convex_inward_normals(start, direction):
    """(F, 2) unit normals pointing into the polygon of the faces (start, direction), in loop order,
    when it is convex (every turn the same way, by more than a rounding); None when it is not."""
    if len(start) < 3:
        return None
    turns = np.cross(direction, np.roll(direction, -1, axis=0))
    lengths = np.linalg.norm(direction, axis=1)
    straight = np.abs(turns) <= 1e-9 * lengths * np.roll(lengths, -1)
    if not (np.all(turns[~straight] > 0) or np.all(turns[~straight] < 0)) or np.all(straight):
        return None
    winding = np.sum(np.arctan2(turns, np.einsum("fk,fk->f", direction, np.roll(direction, -1, axis=0))))
    if abs(abs(winding) - 2 * np.pi) > 1e-6:  # a star's turns all go one way too, twice round
        return None
    side = 1.0 if np.all(turns[~straight] > 0) else -1.0  # counter-clockwise: the inside is on the left
    return side * np.column_stack([-direction[:, 1], direction[:, 0]]) / lengths[:, None]
