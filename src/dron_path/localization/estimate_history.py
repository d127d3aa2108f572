"""The pose at a reading's stamp: the estimates of the last seconds, and the forward sonar's readings
waiting for theirs (continuous sensing, docs/missions.md "Sensing").

A reading is marked from the estimate nearest its stamp when one lies within ``tolerance`` [s] of it;
otherwise it is dropped and counted, never marked from a stale pose.  A reading whose stamp is newer
than every estimate so far waits: the estimate of its moment may still be on its way (the EKF's
output lags the sensors by a few of its periods), and it is decided once an estimate at or after its
stamp arrives (while the estimate is silent, nothing is decided).
"""

import bisect
from collections import deque

import numpy as np


class EstimateHistory:
    """The estimates (stamp [s], pose (4,)) of the last ``span`` seconds, in stamp order."""

    def __init__(self, span=5.0):
        if not span > 0:
            raise ValueError(f"span must be positive [s], got {span}")
        self.span = float(span)
        self.stamps = deque()
        self.poses = deque()

    def add(self, stamp, pose):
        """Keep an estimate; one older than the newest (a restarted clock) starts the history again."""
        stamp = float(stamp)
        if self.stamps and stamp < self.stamps[-1]:
            self.stamps.clear()
            self.poses.clear()
        self.stamps.append(stamp)
        self.poses.append(np.asarray(pose, float))
        while self.stamps and self.stamps[0] < stamp - self.span:
            self.stamps.popleft()
            self.poses.popleft()

    @property
    def newest(self):
        """The newest estimate's stamp [s], or None."""
        return self.stamps[-1] if self.stamps else None

    def at(self, stamp, tolerance):
        """The estimate nearest ``stamp`` if within ``tolerance`` [s] of it (a copy), else None."""
        if not self.stamps:
            return None
        stamps = self.stamps  # searched in place: a reading at 10 Hz copies no history
        index = bisect.bisect_left(stamps, stamp)
        nearest = min((i for i in (index - 1, index) if 0 <= i < len(stamps)), key=lambda i: abs(stamps[i] - stamp))
        return self.poses[nearest].copy() if abs(stamps[nearest] - stamp) <= tolerance else None


class ReadingPoses:
    """The forward sonar's readings of a flight, each paired with the estimate at its stamp.

    ``reading(stamp)`` on every reading, ``estimate(stamp, pose)`` on every estimate, ``take()`` once a
    cycle: the poses (S, 4) decided since the last take.  ``dropped`` counts the readings no estimate
    came within ``tolerance`` of."""

    def __init__(self, tolerance, span=5.0):
        if not tolerance > 0:
            raise ValueError(f"stamp_tolerance must be positive [s], got {tolerance}")
        self.tolerance = float(tolerance)
        self.history = EstimateHistory(max(span, 4 * tolerance))
        self.waiting = deque()
        self.decided = []
        self.marked = 0
        self.dropped = 0

    def estimate(self, stamp, pose):
        self.history.add(stamp, pose)
        self._decide()

    def reading(self, stamp):
        self.waiting.append(float(stamp))
        self._decide()

    def _decide(self):
        newest = self.history.newest
        while self.waiting and newest is not None and newest >= self.waiting[0]:
            stamp = self.waiting.popleft()
            pose = self.history.at(stamp, self.tolerance)
            if pose is None:
                self.dropped += 1
            else:
                self.decided.append(pose)
                self.marked += 1

    def take(self):
        """(S, 4) the poses of the readings decided since the last call; the undecided wait."""
        self._decide()
        poses, self.decided = self.decided, []
        return np.array(poses, float).reshape(-1, 4)
