"""simulador_odometry's formulas (§4.1.1): navdata velocities and heading integrated into a pose.

vx, vy arrive in mm/s in the heading frame and rotZ in degrees; each message advances
x += (cos(yaw) vx - sin(yaw) vy) dt and y += (sin(yaw) vx + cos(yaw) vy) dt with dt the difference
of header stamps; z is the sonar altitude (altd, mm), which does not drift.  The covariance is
honest about it: x and y grow by (sigma_v dt)^2 a step, z, the angles and the velocities keep their
sensors' variances.
"""

from dataclasses import dataclass
from math import cos, radians, sin

import numpy as np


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
        self.position = np.zeros(3)
        self.xy_variance = 0.0
        self.last_stamp = None

    def update(self, stamp, vx_mm, vy_mm, vz_mm, rot_deg, altd_mm):
        """Advance with one navdata message; ValueError on non-finite input or a stamp that is not
        after the previous one (the message is then ignored)."""
        values = np.array([stamp, vx_mm, vy_mm, vz_mm, *rot_deg, altd_mm], dtype=float)
        if not np.all(np.isfinite(values)):
            raise ValueError(f"navdata has non-finite values {values.tolist()}")
        if self.last_stamp is not None and stamp <= self.last_stamp:
            raise ValueError(f"navdata stamp {stamp:.3f} is not after the previous {self.last_stamp:.3f}")
        vx, vy, vz = vx_mm / 1000.0, vy_mm / 1000.0, vz_mm / 1000.0
        yaw = radians(rot_deg[2])
        if self.last_stamp is not None:
            dt = stamp - self.last_stamp
            self.position[0] += (cos(yaw) * vx - sin(yaw) * vy) * dt
            self.position[1] += (sin(yaw) * vx + cos(yaw) * vy) * dt
            self.xy_variance += (self.noise.velocity * dt) ** 2
        self.position[2] = altd_mm / 1000.0
        self.last_stamp = stamp
        n = self.noise
        pose_covariance = np.diag([self.xy_variance, self.xy_variance, n.altitude ** 2,
                                   n.attitude ** 2, n.attitude ** 2, n.yaw ** 2])
        twist_covariance = np.diag([n.velocity ** 2] * 3 + [1e6] * 3)  # no body rates from navdata
        return OdometryEstimate(self.position.copy(), np.radians(rot_deg), np.array([vx, vy, vz]),
                                pose_covariance, twist_covariance)
