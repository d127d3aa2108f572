"""What ardrone_autonomy's driver derives from navdata on its own: its frame names and its
dead-reckoning on ``ardrone/odometry`` (ardrone_driver.cpp, the indigo-devel head).

The simulated drone in its ``ardrone_autonomy`` interface publishes both exactly so, so that the
graph beside it is the graph beside a real drone (docs/design.md, "Frames").  Written from the
driver's behaviour, in the legacy Navdata's units and signs (degrees, mm, mm/s; rotZ counter-clockwise).
"""

from dataclasses import dataclass
from math import cos, radians, sin

import numpy as np

from dron_path.poses import quaternion_from_rpy

CAMERA_TF_RATE = 10.0  # [Hz] the driver sends the camera frames every 5th turn of its 50 Hz loop
LED_ANIMATIONS = 14    # LedAnim's types; the driver takes the type modulo these
FLIGHT_ANIMATIONS = ("PHI_M30_DEG", "PHI_30_DEG", "THETA_M30_DEG", "THETA_30_DEG", "THETA_20DEG_YAW_200DEG",
                     "THETA_20DEG_YAW_M200DEG", "TURNAROUND", "TURNAROUND_GODOWN", "YAW_SHAKE", "YAW_DANCE",
                     "PHI_DANCE", "THETA_DANCE", "VZ_DANCE", "WAVE", "PHI_THETA_MIXED", "DOUBLE_PHI_THETA_MIXED",
                     "FLIP_AHEAD", "FLIP_BEHIND", "FLIP_LEFT", "FLIP_RIGHT")  # FlightAnim's types, in order


def resolve(prefix, name):
    """tf's resolve(prefix, frame): a name with a leading '/' is taken as it is (the slash dropped);
    otherwise it goes under ``prefix`` (its own leading '/' dropped), or stays bare without one."""
    if name.startswith("/"):
        return name.lstrip("/")
    prefix = prefix.lstrip("/")
    return f"{prefix}/{name}" if prefix else name


@dataclass(frozen=True)
class DriverFrames:
    """The frames the driver names: its body (navdata, IMU, mag), cameras and odometry frame."""

    base: str
    front_camera: str
    bottom_camera: str
    odom: str

    @classmethod
    def of(cls, tf_prefix, drone_frame_id):
        """As the driver builds them from its ~tf_prefix (searched up the namespace) and ~drone_frame_id."""
        return cls(base=resolve(tf_prefix, f"{drone_frame_id}_link"),
                   front_camera=resolve(tf_prefix, f"{drone_frame_id}_frontcam"),
                   bottom_camera=resolve(tf_prefix, f"{drone_frame_id}_bottomcam"),
                   odom=resolve(tf_prefix, "odom"))


ODOMETRY_FRAME = "odom"  # the header of ardrone/odometry says "odom" whatever the tf_prefix (the driver's own)


class DriverOdometry:
    """The driver's dead-reckoning: x, y integrated from navdata's body velocities and heading over
    the navdata's receive stamps (nothing on the first message), z the altitude, the attitude and
    body velocities as navdata gives them, no covariance.

    Its heading, as released: the rotation of the velocities uses the raw clockwise psi where the
    counter-clockwise rotZ is meant, so away from a heading of 0 or 180 degrees x, y run mirrored
    (ardrone_autonomy's open pull request 215 corrects it).  Nothing of ours reads those x, y: beside
    the driver the EKF fuses our own dead-reckoning and owns the correction above odom."""

    def __init__(self):
        self.x = self.y = 0.0
        self.last_stamp = None

    def update(self, stamp, rot_x, rot_y, rot_z, vx, vy, vz, altd):
        """One navdata (its legacy fields: degrees, mm/s, mm) received at ``stamp`` [s]; returns
        (position [m], quaternion (x, y, z, w), body linear velocity [m/s]) as the driver fills them."""
        if self.last_stamp is not None:
            dt = stamp - self.last_stamp
            psi = radians(-rot_z)  # the raw navdata_demo.psi (clockwise), used as the rotation angle
            # the driver's lines, its raw vy being -vy: (cos psi * vx - sin psi * -vy_raw) * dt / 1000
            self.x += (cos(psi) * vx - sin(psi) * vy) * dt / 1000.0
            self.y += (sin(psi) * vx + cos(psi) * vy) * dt / 1000.0
        self.last_stamp = stamp
        position = np.array([self.x, self.y, altd / 1000.0])
        quaternion = quaternion_from_rpy(radians(rot_x), radians(rot_y), radians(rot_z))
        return position, quaternion, np.array([vx, vy, vz]) / 1000.0
