"""simulador_odometry's formulas (§4.1.1): navdata velocities and heading integrated into a pose.

vx, vy arrive in mm/s in the heading frame and rotZ in degrees; each message advances
x += (cos(yaw) vx - sin(yaw) vy) dt and y += (sin(yaw) vx + cos(yaw) vy) dt with dt the difference
of header stamps; z is the sonar altitude (altd, mm), which does not drift.  The covariance is
honest about it: x and y grow by (sigma_v dt)^2 a step, z, the angles and the velocities keep their
sensors' variances.
"""

from dataclasses import dataclass
from math import cos, isfinite, radians, sin

import numpy as np

# What an AR.Drone 2.0 can report: beyond these a message is a glitch and is dropped whole, so one
# bad message cannot throw the integrated pose kilometres off (or freeze it with a stamp from the future).
MAX_SPEED_MM = 10_000.0      # [mm/s] per axis; the drone flies at up to ~5 m/s
MAX_ALTITUDE_MM = 20_000.0   # [mm]
MAX_TILT_DEG = 90.0          # [deg] rotX, rotY
MAX_FUTURE = 0.25            # [s] a stamp this far ahead of the clock is not believed (as the EKF's
                             # max_future_stamp: on sim time the node's clock lags by several /clock periods)


@dataclass(frozen=True)
class DeadReckoningNoise:
    """Standard deviations of the inputs: velocity [m/s], altitude [m], roll/pitch and yaw [rad]."""

    velocity: float = 0.02
    altitude: float = 0.01
    attitude: float = 0.005
    yaw: float = 0.01

    def __post_init__(self):
        for name, value in self.__dict__.items():
            if not value > 0:
                raise ValueError(f"noise {name} must be positive, got {value}")


@dataclass
class OdometryEstimate:
    """Pose (x, y, z [m], roll, pitch, yaw [rad]), heading-frame velocity [m/s], 6x6 covariances."""

    position: np.ndarray
    rpy: np.ndarray
    velocity: np.ndarray
    pose_covariance: np.ndarray
    twist_covariance: np.ndarray


class DeadReckoning:
    """Integrates navdata into an OdometryEstimate, starting at zero (the odom frame)."""

    def __init__(self, noise=DeadReckoningNoise()):
        self.noise = noise
        # the sensors' variances are fixed; only x's and y's grow
        self._pose_covariance = np.diag([0.0, 0.0, noise.altitude ** 2, noise.attitude ** 2, noise.attitude ** 2,
                                         noise.yaw ** 2])
        self._twist_covariance = np.diag([noise.velocity ** 2] * 3 + [1e6] * 3)  # no body rates from navdata
        self.position = np.zeros(3)
        self.xy_variance = 0.0
        self.last_stamp = None

    def update(self, stamp, vx_mm, vy_mm, vz_mm, rot_deg, altd_mm, now=None, ground=0.0):
        """Advance with one navdata message; ValueError on non-finite or implausible input (the
        MAX_* bounds), a stamp that is not after the previous one or (given the clock ``now`` [s])
        more than MAX_FUTURE ahead of it: the message is then ignored.  ``ground`` [m]: the height of
        what the sonar sees below (a table's top; 0 over the floor), added to altd for z."""
        values = (stamp, vx_mm, vy_mm, vz_mm, *rot_deg, altd_mm)
        if not all(isfinite(value) for value in values):
            raise ValueError(f"navdata has non-finite values {[float(value) for value in values]}")
        if max(abs(vx_mm), abs(vy_mm), abs(vz_mm)) > MAX_SPEED_MM or not 0 <= altd_mm <= MAX_ALTITUDE_MM \
                or max(abs(rot_deg[0]), abs(rot_deg[1])) > MAX_TILT_DEG or abs(rot_deg[2]) > 360.0:
            raise ValueError(f"navdata out of what the drone can report: v {[vx_mm, vy_mm, vz_mm]} mm/s, "
                             f"rot {list(rot_deg)} deg, altd {altd_mm} mm")
        if now is not None and stamp > now + MAX_FUTURE:
            raise ValueError(f"navdata stamp {stamp:.3f} is {stamp - now:.3f} s in the future")
        if self.last_stamp is not None and stamp <= self.last_stamp:
            raise ValueError(f"navdata stamp {stamp:.3f} is not after the previous {self.last_stamp:.3f}")
        vx, vy, vz = vx_mm / 1000.0, vy_mm / 1000.0, vz_mm / 1000.0
        yaw = radians(rot_deg[2])
        if self.last_stamp is not None:
            dt = stamp - self.last_stamp
            self.position[0] += (cos(yaw) * vx - sin(yaw) * vy) * dt
            self.position[1] += (sin(yaw) * vx + cos(yaw) * vy) * dt
            self.xy_variance += (self.noise.velocity * dt) ** 2
        self.position[2] = altd_mm / 1000.0 + float(ground)
        self.last_stamp = stamp
        pose_covariance = self._pose_covariance.copy()
        pose_covariance[0, 0] = pose_covariance[1, 1] = self.xy_variance
        return OdometryEstimate(self.position.copy(), np.radians(rot_deg), np.array([vx, vy, vz]),
                                pose_covariance, self._twist_covariance.copy())
