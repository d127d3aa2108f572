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
"""

import heapq
from collections import Counter
from itertools import count

import numpy as np

from dron_path.localization.ekf import AZ, PITCH, ROLL, STATE_SIZE, VPITCH, VROLL, VZ, Ekf, Measurement, Z

TWO_D_MEMBERS = (Z, ROLL, PITCH, VZ, VROLL, VPITCH, AZ)
TWO_D_VARIANCE = 1e-6


class LocalizationFilter:
    """An Ekf fed from a queue of Measurements (see the module docstring)."""

    def __init__(self, ekf, sensor_timeout=0.1, two_d_mode=False, max_future=0.25, max_lag=1.0):
        if not isinstance(ekf, Ekf):
            raise TypeError("ekf must be a dron_path.localization.ekf.Ekf")
        if not sensor_timeout > 0:
            raise ValueError(f"sensor_timeout must be positive, got {sensor_timeout}")
        self.ekf = ekf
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
        self.last_stamp.clear()
        self.set_pose_time = float(time)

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
        used = 0
        while self.queue:
            _, _, measurement = heapq.heappop(self.queue)
            if self.ekf.process(measurement):
                used += 1
            if self.two_d_mode:
                self.ekf.correct(self._flat(measurement.time))
        return used

    def predict_to(self, time):
        """Predict to ``time`` [s] when no sensor has spoken for sensor_timeout (robot_localization's
        behaviour while sensors are silent); returns True when it predicted."""
        if not self.ekf.initialized or time - self.ekf.last_time < self.sensor_timeout:
            return False
        self.ekf.predict(time - self.ekf.last_time)
        self.ekf.last_time = time
        if self.two_d_mode:
            self.ekf.correct(self._flat(time))
        return True

    @staticmethod
    def _flat(time):
        update = np.zeros(STATE_SIZE, dtype=bool)
        update[list(TWO_D_MEMBERS)] = True
        return Measurement(time, np.zeros(STATE_SIZE), np.eye(STATE_SIZE) * TWO_D_VARIANCE, update, "two_d_mode")
