"""The AR.Drone 2.0 as ardrone_autonomy presents it: navdata states, command limits, units."""

from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from dron_path import settings

GRAVITY = 9.80665  # [m/s^2]; navdata's ax, ay, az are in units of it


class DroneState(IntEnum):
    """``Navdata.state`` values (ardrone_autonomy)."""

    EMERGENCY = 0  # "unknown": ardrone_autonomy reports 0 while the emergency flag is up
    INITED = 1
    LANDED = 2
    FLYING = 3
    HOVERING = 4
    TEST = 5
    TAKING_OFF = 6
    GOTO_FIX_POINT = 7
    LANDING = 8
    LOOPING = 9


AIRBORNE = (DroneState.FLYING, DroneState.HOVERING, DroneState.TAKING_OFF, DroneState.GOTO_FIX_POINT)


# config/ardrone.yaml: the drone's limits in the driver's names and units, and its drag
DRIVER_DEFAULTS = settings.defaults("ardrone.yaml")


@dataclass(frozen=True)
class CommandLimits:
    """What a /cmd_vel value of 1 means (defaults: config/ardrone.yaml).

    euler_angle_max [rad] for linear.x / linear.y, control_vz_max [m/s] for linear.z (the driver's
    parameter is in mm/s), control_yaw [rad/s] for angular.z, altitude_max [m] (mm there).
    """

    euler_angle_max: float = DRIVER_DEFAULTS["euler_angle_max"]
    control_vz_max: float = DRIVER_DEFAULTS["control_vz_max"] / 1000.0
    control_yaw: float = DRIVER_DEFAULTS["control_yaw"]
    altitude_max: float = DRIVER_DEFAULTS["altitude_max"] / 1000.0

    def __post_init__(self):
        for name in ("euler_angle_max", "control_vz_max", "control_yaw", "altitude_max"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")

    @classmethod
    def from_driver_params(cls, params=None):
        """From ardrone_autonomy's parameter names and units (control_vz_max and altitude_max in mm),
        any subset of config/ardrone.yaml over it; settings.ConfigError names an unknown key."""
        values = driver_params(params)
        return cls(euler_angle_max=values["euler_angle_max"], control_vz_max=values["control_vz_max"] / 1000.0,
                   control_yaw=values["control_yaw"], altitude_max=values["altitude_max"] / 1000.0)


def driver_params(params=None):
    """``params`` (any subset of config/ardrone.yaml) over config/ardrone.yaml, read strictly."""
    return settings.merged(DRIVER_DEFAULTS, params, "ardrone")


@dataclass(frozen=True)
class Command:
    """One /cmd_vel, clipped to [-1, 1]: pitch (+ forward), roll (+ left), vertical speed, yaw rate (+ ccw)."""

    forward: float = 0.0
    left: float = 0.0
    up: float = 0.0
    yaw: float = 0.0

    @classmethod
    def from_twist_values(cls, linear_x, linear_y, linear_z, angular_z):
        """Raise ValueError on a non-finite value; clip the others as the driver does."""
        values = np.array([linear_x, linear_y, linear_z, angular_z], dtype=float)
        if not np.all(np.isfinite(values)):
            raise ValueError(f"cmd_vel has non-finite values {values.tolist()}")
        return cls(*np.clip(values, -1.0, 1.0).tolist())

    @property
    def is_hover(self):
        """All zero: the firmware holds position (ardrone_autonomy's hover)."""
        return self.forward == 0.0 and self.left == 0.0 and self.up == 0.0 and self.yaw == 0.0


HOVER = Command()
