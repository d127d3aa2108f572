"""The flown mission's cycle (§3.7, §4.3, flown): plan a pose, fly there, mark what the sonar saw
from where the drone actually is.

``FlownMission`` owns the mission's one seen set: its Coverage, marked with the sonar's full cone
from the estimated pose.  The method plans on a copy whose cone is shrunk by the flight margin (so
a pose stopped short of still sees what was planned) and whose bounds are the flight bounds (clear
of the walls and their tops by the hull, above min_height where the bottom camera reads codes); the
copy takes the seen set over after every mark.  points_acomulador holds a mirror, told through the
injected ``mirror`` callable.  Flying and locating are injected too, so the cycle is tested without
ROS: ``fly(poses) -> (GoalOutcome, reason)``, ``where() -> pose or None``; a proposal with via poses
(a sweep's run) is flown as ``fly(poses, pass_speeds)``, each route pose's speed [m/s] to pass it at
(None: stop there: the last, and the corners of the routes around walls, where cutting the corner
would take the hull into the wall's clearance).  A cycle with no pose to
mark from (no estimate, or a goal given up because the estimate went silent) marks nothing and
tells the method nothing: its reached pose is NaN in the log.
"""

from dataclasses import replace

import numpy as np
import scipy

from dron_path.control.outcome import GoalOutcome
from dron_path.coverage.coverage import Coverage, PoseInObstacle
from dron_path.coverage.reading import Reading
from dron_path.coverage.recommend import clip_pose
from dron_path.mission.log import MissionCycle, MissionLog
from dron_path.planning.experiment import make_method
from dron_path.planning.routes import FreeSpace, NoRoute, route_poses
from dron_path.world.maps import flight_bounds

NO_POSE = np.full(4, np.nan)
SENSING = ("at_pose", "continuous")
BLIND = (GoalOutcome.ODOMETRY_SILENT,)  # goals whose end says the estimate was stale: never marked from


def _known(poses):
    """The rows of ``poses`` (K, 4) that are known: a reading whose stamp no ground truth came near
    has a NaN row beside its pose."""
    return poses[np.all(np.isfinite(poses), axis=1)]


class MissionError(RuntimeError):
    """The mission cannot go on (the drone does not take off); the message says why."""


def _nothing(*_args):
    return None


class FlownMission:
    """The cycles of one flown mission over ``coverage`` (the authority on what has been seen).

    config: config/coverage.yaml's sections (flight_margin, and what ``make_method`` reads);
    fly, where: the injected flight and estimate; truth: the ground truth (None without a
    simulator); mirror(poses): tell the map node what was marked, once a cycle, from the (K, 4)
    poses it was marked from (the pose reached, or with continuous sensing each reading that saw
    something new); clock(): the time [s] logged; sensed(): the readings' poses (S, 4) since the
    last call (continuous sensing only); sensed_truth(): the ground truth (S, 4) at those readings'
    stamps, or None without one.  With a ground truth the sonar's view is also marked from where
    the drone truly was (the pose at the end of a cycle that marked, or sensed_truth's): the
    summary's coverage_truth.
    """

    def __init__(self, coverage, method_name, config, fly, where, truth=_nothing, mirror=_nothing,
                 clock=_nothing, sensed=None, sensed_truth=None):
        margin = config["flight_margin"]
        self.sensing = config["sensing"]["mode"]
        if self.sensing not in SENSING:
            raise ValueError(f"sensing/mode must be one of {', '.join(SENSING)}, got {self.sensing!r}")
        if self.sensing == "continuous" and sensed is None:
            raise ValueError("sensing/mode: continuous marks the forward sonar's readings, and this mission has none "
                             "(no sensed callable)")
        if coverage.cone.yaw_units != "radians":
            raise ValueError("reading/yaw_units: degrees is the listing's offline loop's reading; a flown cycle's yaw "
                             "is the drone's heading, in radians")
        self.coverage = coverage
        self.flight_bounds = flight_bounds(coverage.map, margin)
        self.free_space = FreeSpace(coverage.map.walls, coverage.map.bounds[:2], margin["wall_clearance"],
                                    obstacles=coverage.map.obstacles, surfaces=coverage.map.surfaces,
                                    z_range=self.flight_bounds[2])
        self.planning = Coverage(replace(coverage.map, bounds=self.flight_bounds),
                                 coverage.cone.shrunk(margin["range"], margin["angle"]),
                                 coverage.recommend_depth, coverage.recommend_standoff)
        self.planning.assign_seen(coverage.seen)
        self.planning.reachable = self.free_space.reachable_from(coverage.map.start_pose[:2])
        # the mission counts what its flight envelope can see: a point only a pose below the bounds'
        # floor or outside them sees (the office table's lowest quarter metre, which would need the
        # drone 1.7 m off the face at 0.5 m up: outside the room) is not its to cover
        coverage.restrict_coverable(self.planning.coverable)
        # what the sonar saw from the true poses: the mission's marks judged against the ground truth
        self.truth_coverage = Coverage(coverage.map, coverage.cone, coverage.recommend_depth, coverage.recommend_standoff)
        self.truth_coverage.restrict_coverable(self.planning.coverable)
        self.sensed_truth = sensed_truth
        self._truth_lost = False  # resumed from a record with no ground truth: coverage_truth unknown
        self.config = config
        self.method = make_method(self.planning, method_name, config)  # ValueError on an unknown method
        self.fly, self.where, self.truth, self.mirror, self.clock = fly, where, truth, mirror, clock
        self.sensed = sensed
        self._ahead = None  # the first proposal, when planned on the ground (plan_ahead)
        self.log = MissionLog(coverage.map.name, method_name, coverage.map.start_pose, points=len(coverage.map),
                              coverable_points=int(np.count_nonzero(coverage.coverable)),
                              settings={"sonar": "occluded" if coverage.cone.occlusion else "thesis",
                                        "wall_clearance": margin["wall_clearance"], "min_height": margin["min_height"],
                                        "reading": Reading.from_dict(config.get("reading")).label(),
                                        "sensing": self.sensing,
                                        "scipy": scipy.__version__})

    def route(self, goal, start=None):
        """Poses (K, 4) from ``start`` (by default the estimated pose) to ``goal`` around the walls,
        inside the flight bounds (the goal alone, moved into free space, while there is no
        estimate); NoRoute when it cannot be reached."""
        here = self.where() if start is None else start
        return clip_pose(route_poses(self.free_space, goal if here is None else here, goal), self.flight_bounds)

    def route_through(self, via, goal, pass_speed):
        """(poses (K, 4), pass speeds (K,)) of a route through ``via`` (V, 4) to ``goal``: each via
        pose passed at ``pass_speed`` [m/s], every other pose (a corner around a wall, the goal)
        stopped at (None)."""
        legs, speeds, start = [], [], None
        for index, stop in enumerate([*via, goal]):
            leg = self.route(stop, start)
            passing = pass_speed if index < len(via) else None
            legs.append(leg)
            speeds += [None] * (len(leg) - 1) + [passing]
            start = leg[-1]
        return np.vstack(legs), speeds

    def plan_ahead(self):
        """Plan the first cycle now, before the take-off: a set cover's plan of a room takes seconds
        (H: 8 s here, the office more) that the drone would otherwise spend hovering in the air.
        The next ``step`` flies it."""
        if self._ahead is None:
            self._ahead = [self.method.propose()]

    def step(self):
        """One cycle: plan, fly, mark; returns its MissionCycle, or None when the method has nothing
        left to propose.  Raises MissionError when the drone cannot take off."""
        proposal = self.method.propose() if self._ahead is None else self._ahead.pop()
        self._ahead = None
        if proposal is None:
            return None
        planned = clip_pose(proposal.pose, self.flight_bounds)
        via = () if proposal.via is None else clip_pose(np.atleast_2d(proposal.via), self.flight_bounds)
        try:
            route, speeds = self.route_through(via, planned, proposal.pass_speed)
            # a plan of stops keeps the one-argument call every injected flight takes
            outcome, reason = self.fly(route, speeds) if len(via) else self.fly(route)
            planned = route[-1]  # moved into free space when the method chose a pose in or behind a wall
        except NoRoute as error:
            outcome, reason = GoalOutcome.NO_ROUTE, str(error)
        if outcome is GoalOutcome.TAKEOFF_FAILED:
            raise MissionError(f"the drone cannot take off ({reason})")
        # a goal given up for the estimate's silence ended blind: the estimate of that moment is the
        # last one before the gap, and the drone went on moving while nothing measured it, so what
        # it marks is not what the sonar saw.  No pose, nothing marked, and the method is told
        # nothing (a blind cycle is no stall of the plan); the next cycle waits for the estimate.
        reached = None if outcome in BLIND else self.where()
        readings = None
        if self.sensing == "continuous":
            # each reading comes with its own estimate (the flown node drops one with none near its
            # stamp), so a blind goal's readings still count: only its end pose is unknown
            readings = np.asarray(self.sensed(), float).reshape(-1, 4)
            new = self._mark_readings(readings)
        elif reached is not None:
            new = self._mark_at(self.coverage.clip(reached))
        else:
            new = 0
        truth = self.truth()
        readings_truth = self._mark_truth(None if reached is None else truth)
        reached = NO_POSE if reached is None else self.coverage.clip(reached)
        cycle = MissionCycle(len(self.log.cycles) + 1, proposal.kind,
                             outcome.value if outcome.succeeded else f"{outcome.value} ({reason})", planned, reached,
                             NO_POSE if truth is None else np.asarray(truth, float), new, self.coverage.fraction,
                             self.clock())
        self.log.add(cycle, readings, readings_truth)
        return cycle

    def _mark_truth(self, truth):
        """Mark the truth's copy from the true poses of this cycle: the readings' (continuous, when
        sensed_truth is given) or ``truth``, the one at its end (None when the cycle marked
        nothing); those readings' true poses, or None."""
        readings = None
        if self.sensing == "continuous":
            readings = None if self.sensed_truth is None else self.sensed_truth()
            if readings is None:  # no ground truth (a real drone)
                return None
            readings = np.asarray(readings, float).reshape(-1, 4)
            self.truth_coverage.mark_readings(self.truth_coverage.clip(_known(readings)))
        elif truth is not None and np.all(np.isfinite(truth)):
            try:
                self.truth_coverage.mark(self.truth_coverage.clip(np.asarray(truth, float)))
            except PoseInObstacle:
                pass
        else:
            return None
        if not self._truth_lost:
            self.log.coverage_truth = self.truth_coverage.fraction
        return readings

    def _mark_at(self, pose):
        """Mark from one pose (at_pose sensing); the points new, told to the method and the mirror."""
        try:
            new = len(self.coverage.mark(pose))
        except PoseInObstacle:  # an estimate inside an obstacle: neither copy marks anything
            new = 0
        else:
            self.planning.assign_seen(self.coverage.seen)
            self.mirror(np.asarray(pose, float)[None])
        self.method.observe(new)
        return new

    def _mark_readings(self, readings):
        """Mark from a flight's readings (continuous sensing); the points new, told to the method."""
        readings = self.coverage.clip(readings)
        newly, firsts = self.coverage.mark_readings(readings)
        self.planning.assign_seen(self.coverage.seen)
        if np.any(firsts > 0):
            self.mirror(readings[firsts > 0])
        self.method.observe(len(newly))
        return len(newly)

    def resume(self, record):
        """Go on from an earlier mission's Record (``mission.log.read_record``): what it marked is
        marked again in order (its reached poses, or with continuous sensing its readings), which
        rebuilds its seen set exactly, and its cycles stay in the log, so the count goes on.  The
        method starts afresh from that seen set.  ValueError when the record is of another map or
        sensing, or its coverage does not come out the same."""
        if record.sensing != self.sensing:
            raise ValueError(f"the record was marked with sensing {record.sensing}, this mission's is {self.sensing}: "
                             "it would not come out the same")
        for cycle in record.cycles:
            if self.sensing == "continuous":
                self.coverage.mark_readings(self.coverage.clip(record.readings.get(cycle.cycle, np.empty((0, 4)))))
                truth = record.readings_truth.get(cycle.cycle)
                if truth is not None:
                    self.truth_coverage.mark_readings(self.truth_coverage.clip(_known(truth)))
            elif np.all(np.isfinite(cycle.reached)):  # a blind cycle marked nothing, from either
                for copy, pose in ((self.coverage, cycle.reached), (self.truth_coverage, cycle.truth)):
                    if np.all(np.isfinite(pose)):
                        try:
                            copy.mark(copy.clip(pose))
                        except PoseInObstacle:  # marked nothing then either
                            pass
        if record.cycles and abs(self.coverage.fraction - record.cycles[-1].coverage) > 1e-4:
            raise ValueError(f"the record's poses cover {100 * self.coverage.fraction:.2f} % of map "
                             f"{self.coverage.map.name}, the record says {100 * record.cycles[-1].coverage:.2f} %: "
                             "not a mission of this map and sonar")
        self.planning.assign_seen(self.coverage.seen)
        self.method = make_method(self.planning, self.log.method, self.config)
        self.log.resume(record)
        # a record with no truth of its readings (a real drone, or from before readings_truth.csv)
        # leaves the truth's coverage unknown rather than counted from the resumed cycles alone
        truthful = record.readings_truth if self.sensing == "continuous" else \
            [c for c in record.cycles if np.all(np.isfinite(c.truth))]
        self.log.coverage_truth = self.truth_coverage.fraction if truthful or not record.cycles else None
        self._truth_lost = bool(record.cycles) and not truthful

    def done(self, target, max_cycles):
        """True once ``target`` coverage is reached or ``max_cycles`` cycles are flown."""
        return self.coverage.fraction >= target or len(self.log.cycles) >= max_cycles
