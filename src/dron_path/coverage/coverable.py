"""The room's coverable points: those some pose the drone can reach can see.

A point on an obstacle's face a hand's width from a wall, or low behind a table, may be seen from
nowhere the drone can be.  Coverage, the mission's target and the tables count the coverable
points; the rest are reported apart.  Each point is tried from a fan of poses facing it (every
standoff, bearing and height below), kept where the drone fits (inside the bounds, ``clearance``
from every obstacle: the thesis's bounds reach its walls), each pose against its own point only,
so the cost grows with the points, not with points x poses.
"""

import numpy as np

from dron_path.coverage.recommend import clip_pose
from dron_path.coverage.sonar import sonar_cone_visible_pairs

STANDOFFS = (0.5, 1.0, 1.75, 2.5)  # [m] from the point, along the bearing
BEARINGS = 7                       # directions spread over the incidence the sonar accepts
_POINTS_PER_BLOCK = 500


def coverable_points(coverage_map, cone, clearance, witnesses=False, reachable=None):
    """(N,) bool: whether some free pose within the map's bounds sees each point (module docstring);
    with ``witnesses``, also (N, 4) a pose that sees each coverable point (NaN for the others);
    ``reachable``: which poses (K, 2+) a flown mission's routes can end at (None: every free one)."""
    points, normals, bounds = coverage_map.points, coverage_map.normals, coverage_map.bounds
    surfaces = coverage_map.surfaces
    heights = np.linspace(bounds[2, 0], bounds[2, 1], 5)
    coverable = np.zeros(len(points), dtype=bool)
    seen_from = np.full((len(points), 4), np.nan)
    spread = 0.9 * cone.max_incidence
    for first in range(0, len(points), _POINTS_PER_BLOCK):
        block = np.arange(first, min(first + _POINTS_PER_BLOCK, len(points)))
        p, n = points[block], normals[block]
        along = np.arctan2(n[:, 1], n[:, 0])[:, None, None, None] \
            + np.linspace(-spread, spread, BEARINGS)[None, :, None, None]
        distance = np.asarray(STANDOFFS)[None, None, :, None]
        z = np.concatenate([np.broadcast_to(heights, (len(block), len(heights))), p[:, 2:3]], axis=1)
        shape = (len(block), BEARINGS, len(STANDOFFS), z.shape[1])
        x = np.broadcast_to(p[:, 0, None, None, None] + distance * np.cos(along), shape)
        y = np.broadcast_to(p[:, 1, None, None, None] + distance * np.sin(along), shape)
        zz = np.broadcast_to(z[:, None, None, :], shape)
        owner = np.broadcast_to(np.arange(len(block))[:, None, None, None], shape).ravel()
        poses = np.column_stack([x.ravel(), y.ravel(), zz.ravel(), np.zeros(x.size)])
        poses = clip_pose(poses, bounds)
        poses[:, 3] = np.arctan2(p[owner, 1] - poses[:, 1], p[owner, 0] - poses[:, 0])
        # a bearing at a time, each on the points no bearing before it found: a point's first pose
        # in the fan's order is the one found, as over the whole fan at once (a scan's million
        # points are mostly found at the first bearing)
        poses = poses.reshape(len(block), BEARINGS, -1, 4)
        remaining = np.arange(len(block))
        for bearing in range(BEARINGS):
            if not len(remaining):
                break
            fan = poses[remaining, bearing].reshape(-1, 4)
            own = np.repeat(remaining, poses.shape[2])
            # the cone first (cheap), then where the drone fits, then what hides the point
            tried = np.flatnonzero(sonar_cone_visible_pairs(p[own], n[own], fan, cone))  # no surfaces: the cone alone
            tried = tried[surfaces.clear_of_obstacles(fan[tried, :3], clearance)]  # the bounds keep it in the room
            if reachable is not None and len(tried):
                tried = tried[reachable(fan[tried, :2])]
            if cone.occlusion:
                tried = tried[~surfaces.blocked(fan[tried, :3], p[own[tried]])]
            found, at = np.unique(own[tried], return_index=True)
            coverable[block[found]] = True
            seen_from[block[found]] = fan[tried[at]]
            remaining = np.setdiff1d(remaining, found, assume_unique=True)
    return (coverable, seen_from) if witnesses else coverable
