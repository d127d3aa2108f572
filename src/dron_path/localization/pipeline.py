"""robot_localization's measurement handling around the EKF: queueing, ordering, bad data, 2-D mode.

Measurements are queued as they arrive and processed in stamp order at the filter's frequency.  A
measurement whose stamp is not newer than the previous one of the same sensor is dropped (out of
order), with the reason kept for diagnostics.  One older than the filter's time (a camera fix that
took 50 ms to compute while the IMU kept the filter current) corrects the state without a
prediction, as robot_localization does without smooth_lagged_data.  While no sensor speaks for
``sensor_timeout`` the filter only predicts.  In ``two_d_mode`` z, roll, pitch and their rates and
z's acceleration are held at zero by a virtual measurement, as robot_localization does.
``set_pose`` places the filter (robot_localization's set_pose): the state becomes the pose at rest,
and measurements stamped before it are dropped.  Stamps are gated too (not in robot_localization,
which trusts them): one more than ``max_future`` ahead of the clock, or more than ``max_lag``
behind the filter, is dropped, so one bad stamp cannot throw the filter's time forward or correct
it with stale data.

With ``smooth`` (robot_localization's smooth_lagged_data), the filter keeps ``history_length``
seconds of what it did: the state before each measurement it used.  A measurement older than the
filter's time then reverts the filter to the state before the first measurement newer than it and
re-filters them all in stamp order, so a late camera fix gives the state the same measurements in
order would have; older than the history, it corrects without a prediction, as without smoothing.
``reset()`` (robot_localization's reset_on_time_jump) forgets everything: the initial state again.
"""

import heapq
from collections import Counter, deque
from dataclasses import dataclass
from itertools import count

import numpy as np

from dron_path.localization.ekf import AZ, PITCH, ROLL, STATE_SIZE, VPITCH, VROLL, VZ, Ekf, Measurement, Z

TWO_D_MEMBERS = (Z, ROLL, PITCH, VZ, VROLL, VPITCH, AZ)
TWO_D_VARIANCE = 1e-6


@dataclass
class Step:
    """One measurement the filter used, and the filter as it was just before."""

    measurement: Measurement
    state: np.ndarray
    covariance: np.ndarray
    last_time: float
    initialized: bool


class LocalizationFilter:
    """An Ekf fed from a queue of Measurements (see the module docstring)."""

    def __init__(self, ekf, sensor_timeout=0.1, two_d_mode=False, max_future=0.25, max_lag=1.0, smooth=False,
                 history_length=0.0):
        if not isinstance(ekf, Ekf):
            raise TypeError("ekf must be a dron_path.localization.ekf.Ekf")
        if not sensor_timeout > 0:
            raise ValueError(f"sensor_timeout must be positive, got {sensor_timeout}")
        self.ekf = ekf
        self.initial = (ekf.state.copy(), ekf.covariance.copy())
        self.smooth, self.history_length = bool(smooth), abs(float(history_length))
        self.history = deque()  # Steps, oldest first, at most history_length behind the filter
        self.corrected = False  # the last update() re-filtered the past (permit_corrected_publication)
        self.debug = None       # a callable(text) told each step (robot_localization's debug), or None
        self.sensor_timeout = float(sensor_timeout)
        self.two_d_mode = bool(two_d_mode)
        self.max_future, self.max_lag = float(max_future), float(max_lag)
        self.queue = []
        self._order = count()
        self.last_stamp = {}
        self.dropped = Counter()
        self.last_problem = ""
        self.set_pose_time = -np.inf

    def set_pose(self, time, pose, covariance):
        """Place the filter at ``pose`` (x, y, z, roll, pitch, yaw) [m, rad] at ``time`` [s], with its
        6x6 ``covariance``, as robot_localization's set_pose does: velocities and accelerations
        zero, their variances 1e-6, the queue cleared, anything stamped before ``time`` dropped."""
        pose = np.asarray(pose, dtype=float)
        covariance = np.asarray(covariance, dtype=float)
        if pose.shape != (6,) or covariance.shape != (6, 6) or not (np.all(np.isfinite(pose))
                                                                 and np.all(np.isfinite(covariance))):
            raise ValueError("set_pose needs 6 finite pose values and a finite 6x6 covariance")
        if not np.isfinite(time):
            raise ValueError("set_pose needs a finite stamp")
        ekf = self.ekf
        ekf.state = np.zeros(STATE_SIZE)
        ekf.state[:6] = pose
        ekf.covariance = np.eye(STATE_SIZE) * 1e-6
        ekf.covariance[:6, :6] = covariance
        ekf.initialized, ekf.last_time = True, float(time)
        self.queue.clear()
        self.history.clear()
        self.last_stamp.clear()
        self.set_pose_time = float(time)

    def reset(self):
        """Back to the initial state and covariance, uninitialised, with nothing queued or kept
        (robot_localization's reset_on_time_jump: time went back, every stamp before is meaningless)."""
        self.ekf.state, self.ekf.covariance = self.initial[0].copy(), self.initial[1].copy()
        self.ekf.initialized, self.ekf.last_time = False, None
        self.queue.clear()
        self.history.clear()
        self.last_stamp.clear()
        self.set_pose_time = -np.inf
        self._tell("reset: time jumped back")

    def enqueue(self, measurement, now=None):
        """Queue a measurement; returns (accepted, reason).  ``now`` [s] (the clock) gates stamps
        from the future; without it only the lag behind the filter is checked."""
        source = measurement.source
        previous = self.last_stamp.get(source)
        if previous is not None and measurement.time <= previous:
            return self._drop(source, f"{source}: stamp {measurement.time:.3f} is not after the previous "
                                      f"{previous:.3f} (out of order)")
        if not np.isfinite(measurement.time):
            return self._drop(source, f"{source}: non-finite stamp")
        if now is not None and measurement.time > now + self.max_future:
            return self._drop(source, f"{source}: stamp {measurement.time:.3f} is {measurement.time - now:.3f} s "
                                      f"in the future (more than max_future {self.max_future:g} s)")
        if self.ekf.initialized and measurement.time < self.ekf.last_time - self.max_lag:
            return self._drop(source, f"{source}: stamp {measurement.time:.3f} is {self.ekf.last_time - measurement.time:.3f}"
                                      f" s behind the filter (more than max_lag {self.max_lag:g} s)")
        if measurement.time < self.set_pose_time:
            return self._drop(source, f"{source}: stamp {measurement.time:.3f} is before the last set_pose "
                                      f"({self.set_pose_time:.3f})")
        self.last_stamp[source] = measurement.time
        heapq.heappush(self.queue, (measurement.time, next(self._order), measurement))
        return True, ""

    def _drop(self, source, reason):
        self.dropped[source] += 1
        self.last_problem = reason
        return False, reason

    def update(self):
        """Process every queued measurement in stamp order; returns how many were used."""
        self.corrected = False
        ekf = self.ekf
        if self.smooth and self.queue and ekf.initialized and self.queue[0][0] < ekf.last_time:
            self._revert_to(self.queue[0][0])
        used = 0
        while self.queue:
            _, _, measurement = heapq.heappop(self.queue)
            if self.smooth:
                self.history.append(Step(measurement, ekf.state.copy(), ekf.covariance.copy(), ekf.last_time,
                                         ekf.initialized))
            if ekf.process(measurement):
                used += 1
            if self.two_d_mode:
                ekf.correct(self._flat(measurement.time))
            self._tell(f"measurement {measurement.source} at {measurement.time:.6f}: state "
                       f"{np.round(ekf.state, 6).tolist()}")
        while self.history and ekf.last_time is not None and \
                self.history[0].measurement.time < ekf.last_time - self.history_length:
            self.history.popleft()
        return used

    def _revert_to(self, time):
        """Put the filter back to before the first kept measurement newer than ``time`` [s] and queue
        those measurements again; nothing when the history does not reach back that far."""
        if not self.history:
            return
        oldest = self.history[0].last_time  # None: kept from before the first measurement
        if oldest is not None and time < oldest:
            return
        first = next((i for i, step in enumerate(self.history) if step.measurement.time > time), None)
        if first is None:  # newer than every kept measurement: only a silent prediction came after it
            return
        step = self.history[first]
        ekf = self.ekf
        ekf.state, ekf.covariance = step.state.copy(), step.covariance.copy()
        ekf.last_time, ekf.initialized = step.last_time, step.initialized
        while len(self.history) > first:
            again = self.history.pop().measurement
            heapq.heappush(self.queue, (again.time, next(self._order), again))
        self.corrected = True
        self._tell(f"reverted to {step.last_time:.6f} for a measurement at {time:.6f}")

    def _tell(self, text):
        if self.debug is not None:
            self.debug(text)

    def predict_to(self, time):
        """Predict to ``time`` [s] when no sensor has spoken for sensor_timeout (robot_localization's
        behaviour while sensors are silent); returns True when it predicted."""
        if not self.ekf.initialized or time - self.ekf.last_time < self.sensor_timeout:
            return False
        self.ekf.predict(time - self.ekf.last_time, time)
        self.ekf.last_time = time
        if self.two_d_mode:
            self.ekf.correct(self._flat(time))
        return True

    @staticmethod
    def _flat(time):
        update = np.zeros(STATE_SIZE, dtype=bool)
        update[list(TWO_D_MEMBERS)] = True
        return Measurement(time, np.zeros(STATE_SIZE), np.eye(STATE_SIZE) * TWO_D_VARIANCE, update, "two_d_mode")
