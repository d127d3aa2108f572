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


def nearest_index(stamps, stamp, tolerance):
    """The index of the stamp in ``stamps`` (sorted, any indexable sequence) nearest ``stamp`` when
    within ``tolerance`` [s] of it, else None."""
    if not stamps:
        return None
    index = bisect.bisect_left(stamps, stamp)
    nearest = min((i for i in (index - 1, index) if 0 <= i < len(stamps)), key=lambda i: abs(stamps[i] - stamp))
    return nearest if abs(stamps[nearest] - stamp) <= tolerance else None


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
        nearest = nearest_index(self.stamps, stamp, tolerance)  # in place: a reading copies no history
        return None if nearest is None else self.poses[nearest].copy()


class ReadingPoses:
    """The forward sonar's readings of a flight, each paired with the estimate at its stamp, and
    (simulated) with the ground truth at the same stamp, in the same row.

    ``reading(stamp)`` on every reading, ``estimate(stamp, pose)`` on every estimate,
    ``truth(stamp, pose)`` on every ground-truth message, ``take_both()`` once a cycle: the poses
    (S, 4) decided since the last take and the truth's (S, 4) beside them (row k the same reading;
    NaN where no truth came within the tolerance; None before any truth came: a real drone).
    ``dropped`` counts the readings no estimate came within ``tolerance`` of: neither row is kept.

    Once a truth has come, a reading waits for the truth of its moment as for the estimate's, at
    most ``truth_wait`` [s] of estimates past its stamp: two streams decided apart split the
    readings between cycles differently, and a truth row would sit beside another reading's pose."""

    def __init__(self, tolerance, span=5.0, truth_wait=1.0):
        if not tolerance > 0:
            raise ValueError(f"stamp_tolerance must be positive [s], got {tolerance}")
        self.tolerance = float(tolerance)
        self.truth_wait = float(truth_wait)
        self.history = EstimateHistory(max(span, 4 * tolerance))
        self.truths = EstimateHistory(max(span, 4 * tolerance, 2 * truth_wait))
        self.waiting = deque()
        self.decided = []
        self.decided_truth = []
        self.marked = 0
        self.dropped = 0

    def estimate(self, stamp, pose):
        self.history.add(stamp, pose)
        self._decide()

    def truth(self, stamp, pose):
        self.truths.add(stamp, pose)
        self._decide()

    def reading(self, stamp):
        self.waiting.append(float(stamp))
        self._decide()

    def _truth_ready(self, stamp, newest):
        truth = self.truths.newest
        return truth is None or truth >= stamp or newest - stamp > self.truth_wait

    def _decide(self):
        newest = self.history.newest
        while self.waiting and newest is not None and newest >= self.waiting[0]:
            if not self._truth_ready(self.waiting[0], newest):
                return
            stamp = self.waiting.popleft()
            pose = self.history.at(stamp, self.tolerance)
            if pose is None:
                self.dropped += 1
                continue
            self.decided.append(pose)
            truth = self.truths.at(stamp, self.tolerance)
            self.decided_truth.append(np.full(4, np.nan) if truth is None else truth)
            self.marked += 1

    def take_both(self):
        """((S, 4) the poses of the readings decided since the last call, (S, 4) the ground truth at
        the same readings or None before any truth came); the undecided wait."""
        self._decide()
        poses, self.decided = self.decided, []
        truths, self.decided_truth = self.decided_truth, []
        truths = None if self.truths.newest is None else np.array(truths, float).reshape(-1, 4)
        return np.array(poses, float).reshape(-1, 4), truths

    def take(self):
        """(S, 4) the poses of the readings decided since the last call; the undecided wait."""
        return self.take_both()[0]
