"""An order to fly a set of poses in: nearest neighbour, then 2-opt, over flight distance with yaw turns.

The cost of a leg is its straight-line distance [m] plus ``yaw_weight`` [m/rad] times the turn it
needs, so a tour that keeps facing the same way is preferred.  The tour is an open path from a fixed
start pose (the drone's), visiting every pose once.
"""

import numpy as np

from dron_path.angles import wrap_angle


def leg_costs(poses_a, poses_b, yaw_weight=0.3):
    """(A, B) cost of flying from each pose of ``poses_a`` to each of ``poses_b`` ((N, 4) arrays)."""
    a, b = np.atleast_2d(poses_a), np.atleast_2d(poses_b)
    distance = np.linalg.norm(a[:, None, :3] - b[None, :, :3], axis=2)
    turn = np.abs(wrap_angle(a[:, None, 3] - b[None, :, 3]))
    return distance + yaw_weight * turn


def path_length(poses):
    """Length [m] of the straight legs through ``poses`` (N, 4) in order (yaw turns not counted)."""
    poses = np.atleast_2d(poses)
    return float(np.linalg.norm(np.diff(poses[:, :3], axis=0), axis=1).sum()) if len(poses) > 1 else 0.0


def tour_order(start, poses, yaw_weight=0.3, max_passes=50):
    """Indices into ``poses`` (N, 4) ordering an open tour from ``start`` (4,) that is short in
    ``leg_costs``: nearest neighbour from the start, improved by 2-opt segment reversals."""
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    n = len(poses)
    if n <= 1:
        return np.arange(n)
    nodes = np.vstack([start, poses])  # node 0 is the start, fixed
    cost = leg_costs(nodes, nodes, yaw_weight)
    order = [0]
    left = np.ones(n + 1, dtype=bool)
    left[0] = False
    for _ in range(n):
        candidates = np.flatnonzero(left)
        nearest = candidates[np.argmin(cost[order[-1], candidates])]
        order.append(nearest)
        left[nearest] = False
    order = np.array(order)
    for _ in range(max_passes):
        improved = False
        for i in range(1, n):
            # reverse order[i..j] for every j > i at once: legs (i-1, i) and (j, j+1) become (i-1, j), (i, j+1)
            j = np.arange(i + 1, n + 1)
            before, first, last = order[i - 1], order[i], order[j]
            after = np.append(order[j[:-1] + 1], -1)
            old = cost[before, first] + cost[last, np.maximum(after, 0)] * (after >= 0)
            new = cost[before, last] + cost[first, np.maximum(after, 0)] * (after >= 0)
            gain = old - new
            best = int(np.argmax(gain))
            if gain[best] > 1e-9:
                order[i:j[best] + 1] = order[i:j[best] + 1][::-1].copy()
                improved = True
        if not improved:
            break
    return order[1:] - 1
