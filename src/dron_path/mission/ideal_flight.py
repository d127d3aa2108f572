"""A drone that flies every route perfectly, at a stated pace: the flown cycle offline.

Each leg of a route is a straight line in x, y, z with the heading turned the shorter way round,
and takes the longer of its length over ``speed`` and its turn over ``yaw_rate`` (config/coverage.yaml
``ideal_flight``).  The forward sonar reads every 1 / ``sonar_rate`` seconds on the way
and once more where the route ends and the drone stops, the pose the thesis's loop marks (§4.3).
So with ``sensing: continuous`` the map is marked along the way, as the flown mission's forward
sonar does (§6.2's future work), and the simulated time is the flight's.
"""

import numpy as np

from dron_path.angles import wrap_angle
from dron_path.control.outcome import GoalOutcome
from dron_path.mission.flown import FlownMission


def sample_route(start, poses, rate, speed, yaw_rate):
    """Where the forward sonar reads along a route flown from ``start`` (4,) through ``poses`` (K, 4):
    (stamps (S,) [s] after leaving, poses (S, 4), the route's duration [s]).  The readings fall every
    1 / ``rate`` [Hz] seconds, and the last at the route's end (its pose exactly); ``speed`` [m/s] and
    ``yaw_rate`` [rad/s] pace each leg."""
    if not (rate > 0 and speed > 0 and yaw_rate > 0):
        raise ValueError(f"rate, speed and yaw_rate must be positive, got {rate}, {speed}, {yaw_rate}")
    waypoints = np.vstack([np.asarray(start, float)[None, :4], np.atleast_2d(np.asarray(poses, float))])
    moves = np.diff(waypoints[:, :3], axis=0)
    turns = wrap_angle(np.diff(waypoints[:, 3]))
    durations = np.maximum(np.linalg.norm(moves, axis=1) / speed, np.abs(turns) / yaw_rate)
    ends = np.cumsum(durations)
    total = float(ends[-1])
    # every full reading period inside the route; the end's reading apart (exactly the last pose),
    # and a period ending within a microsecond of the end is that reading, not a second one
    stamps = np.arange(1, int(np.floor(total * rate + 1e-6)) + 1) / rate
    stamps = stamps[stamps < total - 1e-6]
    leg = np.minimum(np.searchsorted(ends, stamps, side="left"), len(durations) - 1)
    begun = ends[leg] - durations[leg]
    share = np.divide(stamps - begun, durations[leg], out=np.ones_like(stamps), where=durations[leg] > 0)
    samples = np.empty((len(stamps) + 1, 4))
    samples[:-1, :3] = waypoints[leg, :3] + share[:, None] * moves[leg]
    samples[:-1, 3] = wrap_angle(waypoints[leg, 3] + share * turns[leg])
    samples[-1] = waypoints[-1]
    return np.append(stamps, total), samples, total


class IdealFlight:
    """A drone that flies every route to its last pose and knows exactly where it is (python -m
    dron_path.bench.coverage --flight ideal), so the flight envelope's share of a flown run's figures
    can be told apart from the flight's.  ``speed`` [m/s], ``yaw_rate`` [rad/s]: its pace; ``rate``
    [Hz]: its forward sonar's; ``clock()`` is the simulated time flown, ``sensed()`` the readings of
    the last route."""

    def __init__(self, start, speed, yaw_rate, rate):
        self.pose = np.asarray(start, float)
        self.speed, self.yaw_rate, self.rate = float(speed), float(yaw_rate), float(rate)
        self.time = 0.0
        self._readings = np.empty((0, 4))

    @classmethod
    def from_config(cls, start, config):
        """An IdealFlight paced by config/coverage.yaml's ``ideal_flight`` section."""
        pace = config["ideal_flight"]
        return cls(start, pace["speed"], pace["yaw_rate"], pace["sonar_rate"])

    def fly(self, poses, pass_speeds=None):
        """Fly ``poses`` (K, 4) at the ideal pace (never stopping: ``pass_speeds`` changes nothing)."""
        _, self._readings, duration = sample_route(self.pose, poses, self.rate, self.speed, self.yaw_rate)
        self.time += duration
        self.pose = np.asarray(poses[-1], float)
        return GoalOutcome.SUCCEEDED, "flown ideally"

    def where(self):
        return self.pose.copy()

    def clock(self):
        return self.time

    def sensed(self):
        """(S, 4) the poses of the forward sonar's readings since the last call (each exact)."""
        readings, self._readings = self._readings, np.empty((0, 4))
        return readings


def fly_ideally(coverage, method_name, config, target, max_cycles, on_cycle=lambda _cycle: None):
    """The MissionLog of a FlownMission over ``coverage`` flown by an IdealFlight from the map's
    start pose (paced and sensing as ``config`` says) until ``target`` coverage or ``max_cycles``;
    ``on_cycle(cycle)`` after each."""
    drone = IdealFlight.from_config(coverage.map.start_pose, config)
    mission = FlownMission(coverage, method_name, config, fly=drone.fly, where=drone.where, clock=drone.clock,
                           sensed=drone.sensed)
    while not mission.done(target, max_cycles):
        cycle = mission.step()
        if cycle is None:
            break
        on_cycle(cycle)
    return mission.log
