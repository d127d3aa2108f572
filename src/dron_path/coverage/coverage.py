"""What the drone has seen of a map: the seen flags of §3.8 and the sonar check of a pose."""

import numpy as np

from dron_path import settings
from dron_path.coverage.coverable import coverable_points
from dron_path.coverage.neighbours import neighbour_graph
from dron_path.coverage.reading import Reading
from dron_path.coverage.recommend import UnseenPatches, clip_pose, facing_poses, fan_poses, recommended_point
from dron_path.coverage.sonar import SonarCone, sonar_cone_visible

_COVERABLE = {}  # per map file, cone and clearance: the fan search costs a second or two per map


def _coverable(coverage_map, cone, clearance, reachable=None):
    if reachable is not None:  # a flown mission's own, asked once
        return coverable_points(coverage_map, cone, clearance, reachable=reachable)
    key = (coverage_map.source, len(coverage_map), coverage_map.bounds.tobytes(), cone, clearance)
    if key not in _COVERABLE:
        _COVERABLE[key] = coverable_points(coverage_map, cone, clearance)
    return _COVERABLE[key]


class PoseInObstacle(ValueError):
    """A pose inside an obstacle: nothing is seen from there, nothing is marked."""


_CLEARANCE = settings.defaults("coverage.yaml")["candidates"]["clearance"]
_MARK_BLOCK = 4_000_000  # readings x unseen points visibility flags held at once by mark_readings


class Coverage:
    """The seen/unseen state of a CoverageMap under a sonar cone.

    Poses are (x, y, z [m], yaw [rad]) in the map's frame.  The neighbour graph for
    ``recommend`` is built on first use (about half a second for 10,000 points) unless ``graph``
    hands one in.  The map's walls and obstacles hide what is behind them when ``cone.occlusion``;
    ``fraction`` counts the coverable points (dron_path.coverage.coverable, found on first use:
    seen from some pose at least ``clearance`` [m] from every surface).
    """

    def __init__(self, coverage_map, cone=SonarCone(), recommend_depth=10, recommend_standoff=1.0, graph=None,
                 clearance=_CLEARANCE):
        self.map = coverage_map
        self.cone = cone
        self.surfaces = coverage_map.surfaces
        self.clearance = float(clearance)
        self._coverable = None
        self.recommend_depth = recommend_depth
        self.recommend_standoff = recommend_standoff
        self.seen = np.zeros(len(coverage_map), dtype=bool)
        self._graph = graph
        self._patches = None  # the unseen patches' sizes, kept from one recommendation to the next
        # a flown mission's: which poses (K, 2+) its routes can end at (dron_path.planning.routes.
        # FreeSpace.reachable_from); None: every free pose.  Candidate sets leave the others out.
        self.reachable = None
        self._refresh_unseen()

    @classmethod
    def from_config(cls, coverage_map, config):
        """A Coverage with the ``sonar`` and ``recommend`` sections of config/coverage.yaml's layout
        (complete: read through dron_path.settings), its cone read as ``reading`` says."""
        recommend = config["recommend"]
        cone = SonarCone.from_params(config["sonar"]).read_as(Reading.from_dict(config.get("reading")))
        return cls(coverage_map, cone, recommend_depth=int(recommend["depth"]),
                   recommend_standoff=float(recommend["standoff"]),
                   clearance=float(config.get("candidates", {}).get("clearance", _CLEARANCE)))

    def _refresh_unseen(self):
        # the optimizer's objective only ever needs the unseen points: keep them contiguous
        index = np.flatnonzero(~self.seen)
        self._unseen_points = self.map.points[index]
        self._unseen_normals = self.map.normals[index]
        self._unseen_index = index

    def fits(self, pose):
        """Whether the drone fits at ``pose``: ``clearance`` from every obstacle (the bounds keep it
        in the room)."""
        return bool(self.surfaces.clear_of_obstacles(np.asarray(pose, float)[None, :3], self.clearance)[0])

    def visible(self, points, normals, poses):
        """sonar_cone_visible with this coverage's cone and the map's surfaces."""
        return sonar_cone_visible(points, normals, poses, self.cone, self.surfaces)

    @property
    def coverable(self):
        """(N,) the points some pose can see (a seen point counts as coverable whatever the fan found).

        A room of walls without obstacles counts every point, as the thesis does (its rooms' walls all
        face free space: measured, every point of square, L and H is coverable, occluded or not); a
        scanned room's floor, ceiling and clutter are tried as obstacles' faces are."""
        if self._coverable is None:
            self._coverable = _coverable(self.map, self.cone, self.clearance, self.reachable) \
                if self.map.obstacles or self.map.occupancy is not None \
                else np.ones(len(self.map), dtype=bool)
        return self._coverable | self.seen

    def restrict_coverable(self, mask):
        """Count as coverable only the points of ``mask`` (N,) bool (and those seen): a flown mission
        counts what its flight envelope can see (dron_path.mission.flown)."""
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != (len(self.map),):
            raise ValueError(f"a coverable mask needs {len(self.map)} flags, got {mask.shape}")
        self._coverable = self.coverable & mask

    @property
    def fraction(self):
        """Fraction of the coverable points seen so far, in [0, 1] (all the points of a room where
        every point is coverable, as the thesis's)."""
        coverable = np.count_nonzero(self.coverable)
        return np.count_nonzero(self.seen) / coverable if coverable else 1.0

    @property
    def unseen_count(self):
        return len(self._unseen_index)

    def clip(self, pose):
        """The pose clipped into the map's bounds (yaw wrapped)."""
        return clip_pose(pose, self.map.bounds)

    def new_points(self, poses):
        """How many still-unseen points each pose would see: int for one pose, (P,) for a batch."""
        visible = self.visible(self._unseen_points, self._unseen_normals, poses)
        return np.count_nonzero(visible, axis=-1)

    def mark(self, pose):
        """Mark what the sonar sees from ``pose``; returns the indices of the newly seen points.
        PoseInObstacle (nothing marked) when the pose lies inside an obstacle."""
        if not self.surfaces.clear_of_obstacles(np.asarray(pose, float)[None, :3])[0]:
            raise PoseInObstacle(f"pose {np.round(pose, 2).tolist()} lies inside an obstacle of map {self.map.name}: "
                                 "nothing marked")
        visible = self.visible(self._unseen_points, self._unseen_normals, pose)
        newly = self._unseen_index[visible]
        if newly.size:
            self.seen[newly] = True
            self._refresh_unseen()
        return newly

    def mark_readings(self, poses):
        """Mark what the sonar sees from each of ``poses`` (S, 4), in order: the readings of a flight.
        Returns (indices newly seen, (S,) how many each reading saw first); a pose inside an obstacle
        marks nothing (its count is -1).  Readings go in blocks, so a long flight over a big map never
        holds every reading's visibility at once."""
        poses = np.asarray(poses, float).reshape(-1, 4)
        firsts = np.zeros(len(poses), dtype=int)
        inside = ~self.surfaces.clear_of_obstacles(poses[:, :3]) if len(poses) else np.zeros(0, dtype=bool)
        firsts[inside] = -1
        newly = []
        clear = np.flatnonzero(~inside)
        begin = 0
        while begin < len(clear) and self.unseen_count:
            rows = clear[begin:begin + max(1, _MARK_BLOCK // self.unseen_count)]
            begin += len(rows)
            visible = self.visible(self._unseen_points, self._unseen_normals, poses[rows])
            seen_by_any = visible.any(axis=0)
            if not seen_by_any.any():
                continue
            first = np.argmax(visible[:, seen_by_any], axis=0)  # the reading that saw each point first
            firsts[rows] += np.bincount(first, minlength=len(rows))
            index = self._unseen_index[seen_by_any]
            self.seen[index] = True
            newly.append(index)
            self._refresh_unseen()
        return (np.sort(np.concatenate(newly)) if newly else np.zeros(0, dtype=int)), firsts

    def reset(self):
        self.seen[:] = False
        self._refresh_unseen()

    def assign_seen(self, seen):
        """Take over seen flags of the same map (a planning copy's, a mission record's); ValueError
        when there is not one flag per point."""
        seen = np.asarray(seen, dtype=bool)
        if seen.shape != self.seen.shape:
            raise ValueError(f"{seen.size} seen flags for a map of {self.seen.size} points")
        self.seen[:] = seen
        self._refresh_unseen()

    @property
    def graph(self):
        if self._graph is None:
            self._graph = neighbour_graph(self.map.points)
        return self._graph

    def recommend(self, failures=None):
        """The §4.4.4 pose facing the largest unseen patch, or None when all is seen.

        When the bounds clip that pose so that it no longer sees its own point (a drone kept 0.3 m
        off the walls cannot stand in front of a corner), the pose of a fan around the point that
        sees it and the most other unseen points is taken instead; the thesis's bounds, which reach
        the walls, rarely need it.  ``failures``: see ``recommend_view``."""
        view = self.recommend_view(failures)
        return None if view is None else view[1]

    def recommend_view(self, failures=None):
        """(point index, pose) of ``recommend``, or None when all is seen.

        ``failures`` (N,) counts, per point, the recommended views flown that saw nothing (a pose
        reached within the flight tolerance can miss a point on the cone's edge).  The point is
        chosen among those with the fewest, and its k-th failure moves on to its k-th next view:
        §4.4.4's pose when it sees the point, then the fan's poses by how many unseen points they see."""
        if self._patches is None or self._patches.depth != self.recommend_depth:
            self._patches = UnseenPatches(self.graph, self.recommend_depth)
        best = recommended_point(self.graph, self.seen, self.recommend_depth, failures, self._patches)
        if best is None:
            return None
        point, normal = self.map.points[best], self.map.normals[best]
        pose = facing_poses(point[None], normal[None], self.map.bounds, self.recommend_standoff)[0]
        attempt = 0 if failures is None else int(failures[best])
        sees_point = self.visible(point[None], normal[None], pose)[0] and self.fits(pose)
        if sees_point and attempt == 0:
            return best, pose
        fan = fan_poses(point, normal, self.map.bounds, 0.95 * self.cone.range, 0.9 * self.cone.max_incidence)
        fan = fan[self.surfaces.clear_of_obstacles(fan[:, :3], self.clearance)]
        fan = fan[self.visible(point[None], normal[None], fan)[:, 0]]
        views = fan[np.argsort(-self.new_points(fan), kind="stable")]
        if sees_point:
            views = np.vstack([pose, views])
        return best, (views[attempt % len(views)] if len(views) else pose)
