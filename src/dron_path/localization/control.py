"""robot_localization's control term: a commanded velocity as a known input of the prediction.

With ``use_control``, each prediction first turns the latest command (vx vy vz [m/s], vroll vpitch
vyaw [rad/s], in the body frame) into accelerations toward it, limited and scaled per member
(``acceleration_limits`` / ``_gains`` while speeding up, ``deceleration_*`` while slowing down),
as robot_localization's FilterBase::computeControlAcceleration does: the linear ones replace the
state's accelerations ax ay az, the angular ones are added to the body rates.  A command older than
``control_timeout`` counts as zero (the robot is told to stop).
"""

from dataclasses import dataclass, field

import numpy as np

TWIST_SIZE = 6  # vx vy vz vroll vpitch vyaw: robot_localization's ControlMembers
CONTROL_NAMES = ("vx", "vy", "vz", "vroll", "vpitch", "vyaw")


def control_acceleration(state, control, acceleration_limit, acceleration_gain, deceleration_limit,
                         deceleration_gain):
    """robot_localization's computeControlAcceleration for one member: the acceleration [m/s^2 or
    rad/s^2] that takes the state's velocity ``state`` toward the commanded ``control``."""
    error = control - state
    same_sign = abs(error) <= abs(control) + 0.01
    set_point = control if same_sign else 0.0
    decelerating = abs(set_point) < abs(state)
    limit, gain = (deceleration_limit, deceleration_gain) if decelerating else (acceleration_limit, acceleration_gain)
    return min(max(gain * error, -limit), limit)


@dataclass
class ControlInput:
    """The control term's configuration and its latest command."""

    update: np.ndarray                  # (6,) bool: control_config
    timeout: float                      # [s] control_timeout
    acceleration_limits: np.ndarray     # (6,)
    acceleration_gains: np.ndarray      # (6,)
    deceleration_limits: np.ndarray     # (6,)
    deceleration_gains: np.ndarray      # (6,)
    command: np.ndarray = field(default_factory=lambda: np.zeros(TWIST_SIZE))
    command_time: float = -np.inf       # [s] when the latest command was given

    def __post_init__(self):
        for name in ("update", "acceleration_limits", "acceleration_gains", "deceleration_limits",
                     "deceleration_gains"):
            value = np.asarray(getattr(self, name), dtype=bool if name == "update" else float)
            if value.shape != (TWIST_SIZE,):
                raise ValueError(f"{name} must have {TWIST_SIZE} values (vx vy vz vroll vpitch vyaw), got {value.size}")
            setattr(self, name, value)
        if not self.timeout > 0:
            raise ValueError(f"control_timeout must be positive, got {self.timeout}")

    def set_command(self, command, time):
        """The latest commanded twist (6 values) at ``time`` [s]; a non-finite one is refused."""
        command = np.asarray(command, dtype=float)
        if command.shape != (TWIST_SIZE,) or not np.all(np.isfinite(command)):
            raise ValueError(f"a control command needs {TWIST_SIZE} finite values, got {command.tolist()}")
        self.command, self.command_time = command, float(time)

    def accelerations(self, velocities, reference_time):
        """(6,) accelerations toward the command from the state's body velocities and rates; zero
        for members not in control_config, and toward rest once the command is older than the timeout."""
        timed_out = abs(reference_time - self.command_time) >= self.timeout
        out = np.zeros(TWIST_SIZE)
        for i in np.flatnonzero(self.update):
            out[i] = control_acceleration(float(velocities[i]), 0.0 if timed_out else float(self.command[i]),
                                          self.acceleration_limits[i], self.acceleration_gains[i],
                                          self.deceleration_limits[i], self.deceleration_gains[i])
        return out
