"""The AR.Drone 2.0's on-board firmware loop as a first-order model, and its flight state machine.

The firmware turns a /cmd_vel into attitude and vertical-speed set-points and holds them; the
identified response (Engel et al., tum_ardrone's DroneKalmanFilter) is first order:
roll/pitch d(phi)/dt = k (u * euler_angle_max - phi), yaw rate and vertical speed likewise, and
the tilted thrust against linear drag gives dv/dt = c (v_max(tilt) - v) with c = 0.58 1/s.
``ArDroneFirmware.step`` returns the attitude it commands and the force on the body; the physics
engine moves the body (so walls and the floor stop it).  All values SI, REP 103 axes.
"""

from dataclasses import dataclass, fields
from math import atan, cos, exp, sin

import numpy as np

from dron_path import settings
from dron_path.angles import wrap_angle
from dron_path.ardrone import AIRBORNE, DRIVER_DEFAULTS, GRAVITY, HOVER, CommandLimits, DroneState

_FIRMWARE = settings.defaults("simulator.yaml")["firmware"]


@dataclass(frozen=True)
class FirmwareResponse:
    """Time constants and set-points of the firmware loop (defaults: config/simulator.yaml's
    ``firmware``, and config/ardrone.yaml's drag).

    attitude_gain [1/s]: roll/pitch follow their set-point at this rate (10: tau = 0.1 s).
    yaw_rate_gain [1/s]: the yaw rate likewise.  vz_time_constant [s]: vertical speed (0.7 s).
    drag [1/s]: horizontal linear drag per unit mass (0.58).
    hover_velocity_gain [1/s]: in hover the firmware brakes horizontal speed at this rate.
    altitude_hold_gain [1/s]: with no vertical command the altitude is held by this P term.
    takeoff_altitude [m], takeoff_speed [m/s], landing_speed [m/s]: the automatic manoeuvres.
    command_timeout [s]: the communication watchdog: no command for this long while flying means
    hover (the driver resends the last /cmd_vel, so it fires only when the link is down).
    """

    attitude_gain: float = _FIRMWARE["attitude_gain"]
    yaw_rate_gain: float = _FIRMWARE["yaw_rate_gain"]
    vz_time_constant: float = _FIRMWARE["vz_time_constant"]
    drag: float = DRIVER_DEFAULTS["drag"]
    hover_velocity_gain: float = _FIRMWARE["hover_velocity_gain"]
    altitude_hold_gain: float = _FIRMWARE["altitude_hold_gain"]
    takeoff_altitude: float = _FIRMWARE["takeoff_altitude"]
    takeoff_speed: float = _FIRMWARE["takeoff_speed"]
    landing_speed: float = _FIRMWARE["landing_speed"]
    command_timeout: float = _FIRMWARE["command_timeout"]

    def __post_init__(self):
        for item in fields(self):
            if not getattr(self, item.name) > 0:
                raise ValueError(f"firmware {item.name} must be positive, got {getattr(self, item.name)}")

    @classmethod
    def from_dict(cls, values):
        """From a YAML mapping; unknown keys are an error, so a typo is not silently ignored."""
        known = {item.name for item in fields(cls)}
        unknown = set(values) - known
        if unknown:
            raise ValueError(f"unknown firmware parameters {sorted(unknown)}; known: {sorted(known)}")
        return cls(**{key: float(value) for key, value in values.items()})


@dataclass
class Actuation:
    """What the firmware does this step: attitude [rad], body rates [rad/s], force in world [N]."""

    rpy: np.ndarray
    body_rates: np.ndarray
    force: np.ndarray
    motors_on: bool


def _clip(value, limit):
    """``value`` limited to [-limit, limit] (scalar; np.clip costs ten times more per call)."""
    return min(max(value, -limit), limit)


def _toward(value, target, gain, dt):
    """Exact step of d(value)/dt = gain (target - value) over dt."""
    return target + (value - target) * exp(-gain * dt)


def body_rates_from_euler_rates(rpy, rpy_rates):
    """Angular velocity in the body frame [rad/s] from roll, pitch, yaw and their derivatives."""
    roll, pitch, _ = rpy
    droll, dpitch, dyaw = rpy_rates
    return np.array([droll - sin(pitch) * dyaw,
                     cos(roll) * dpitch + sin(roll) * cos(pitch) * dyaw,
                     -sin(roll) * dpitch + cos(roll) * cos(pitch) * dyaw])


class ArDroneFirmware:
    """The on-board loop: flight states (navdata ``state``) and the response to commands.

    ``mass`` [kg]; ``limits`` (CommandLimits) give the scale of a command; ``response``
    (FirmwareResponse) its dynamics.  Call ``takeoff``/``land``/``reset`` on the driver's topics,
    ``command`` on /cmd_vel, and ``step`` once per physics step.
    """

    def __init__(self, mass, limits=None, response=None, yaw=0.0):
        limits = CommandLimits() if limits is None else limits
        response = FirmwareResponse() if response is None else response
        if not mass > 0:
            raise ValueError(f"mass must be positive, got {mass}")
        self.mass = float(mass)
        self.limits = limits
        self.response = response
        self.state = DroneState.LANDED
        self.rpy = np.array([0.0, 0.0, float(yaw)])
        self.yaw_rate = 0.0
        self.hold_altitude = None
        self._command = HOVER
        self._command_age = 0.0
        self._landing_started = False

    # --- the driver's topics -------------------------------------------------------------
    def takeoff(self):
        """/ardrone/takeoff: only a landed drone takes off (the real driver ignores it otherwise)."""
        if self.state != DroneState.LANDED:
            return False
        self.state = DroneState.TAKING_OFF
        return True

    def land(self):
        """/ardrone/land: an airborne drone descends and stops its motors on the floor."""
        if self.state not in AIRBORNE:
            return False
        self.state = DroneState.LANDING
        return True

    def reset(self):
        """/ardrone/reset toggles the emergency state: motors cut; a second reset re-arms (landed)."""
        self.state = DroneState.LANDED if self.state == DroneState.EMERGENCY else DroneState.EMERGENCY
        self._command = HOVER
        return True

    def command(self, command):
        """/cmd_vel (a Command, already checked and clipped)."""
        self._command = command
        self._command_age = 0.0

    def battery_empty(self):
        """The firmware lands by itself when the battery is flat."""
        self.land()

    # --- one physics step ----------------------------------------------------------------
    def step(self, dt, altitude, velocity, touching):
        """Advance dt [s] given altitude above the floor [m], world velocity [m/s], and whether the
        hull touches anything (the floor, or a wall top it came down on).

        Returns an Actuation; with motors off the body is left to gravity and contacts.
        """
        self._command_age += dt
        command = self._command if self._command_age <= self.response.command_timeout else HOVER
        self._update_state(altitude, velocity, touching, command)
        if self.state in (DroneState.LANDED, DroneState.EMERGENCY):
            self.yaw_rate = 0.0
            if self.state == DroneState.LANDED:
                self.rpy[:2] = 0.0
            return Actuation(self.rpy.copy(), np.zeros(3), np.zeros(3), motors_on=False)

        roll_target, pitch_target = self._tilt_targets(command, velocity)
        yaw_rate_target = command.yaw * self.limits.control_yaw if self.state in (
            DroneState.FLYING, DroneState.HOVERING) else 0.0
        vz_target = self._vertical_speed_target(command, altitude)

        previous = self.rpy.copy()
        gain = self.response.attitude_gain
        self.rpy[0] = _toward(self.rpy[0], roll_target, gain, dt)
        self.rpy[1] = _toward(self.rpy[1], pitch_target, gain, dt)
        self.yaw_rate = _toward(self.yaw_rate, yaw_rate_target, self.response.yaw_rate_gain, dt)
        self.rpy[2] = wrap_angle(self.rpy[2] + self.yaw_rate * dt)
        rates = body_rates_from_euler_rates(self.rpy, np.array([(self.rpy[0] - previous[0]) / dt,
                                                                 (self.rpy[1] - previous[1]) / dt,
                                                                 self.yaw_rate]))
        return Actuation(self.rpy.copy(), rates, self._force(vz_target, velocity), motors_on=True)

    def _update_state(self, altitude, velocity, touching, command):
        response = self.response
        if self.state == DroneState.TAKING_OFF and altitude >= response.takeoff_altitude - 0.05:
            self.state = DroneState.HOVERING
            self.hold_altitude = response.takeoff_altitude
        elif self.state == DroneState.LANDING:
            # down when resting on something, the floor or not
            if touching and abs(velocity[2]) < 0.05:
                self.state = DroneState.LANDED
                self.hold_altitude = None
        elif self.state in (DroneState.FLYING, DroneState.HOVERING):
            self.state = DroneState.HOVERING if command.is_hover else DroneState.FLYING

    def _tilt_targets(self, command, velocity):
        """Roll and pitch set-points [rad]; hover (and the manoeuvres) brake horizontal speed."""
        limit = self.limits.euler_angle_max
        if self.state == DroneState.FLYING:
            # + left is a negative roll in REP 103 (rolling about +x lifts the left side)
            return -command.left * limit, command.forward * limit
        yaw = self.rpy[2]
        forward = cos(yaw) * velocity[0] + sin(yaw) * velocity[1]
        left = -sin(yaw) * velocity[0] + cos(yaw) * velocity[1]
        brake = self.response.hover_velocity_gain / GRAVITY
        return _clip(atan(brake * left), limit), _clip(atan(-brake * forward), limit)

    def _vertical_speed_target(self, command, altitude):
        response, limits = self.response, self.limits
        if self.state == DroneState.TAKING_OFF:
            # climb at takeoff_speed, slowing into the takeoff altitude as the altitude hold would
            approach = response.altitude_hold_gain * (response.takeoff_altitude - altitude)
            return min(response.takeoff_speed, max(approach, 0.1))
        if self.state == DroneState.LANDING:
            return -response.landing_speed
        if command.up != 0.0:
            self.hold_altitude = None
            target = command.up * limits.control_vz_max
        else:
            if self.hold_altitude is None:
                self.hold_altitude = altitude
            target = response.altitude_hold_gain * (self.hold_altitude - altitude)
        if altitude >= limits.altitude_max:
            target = min(target, 0.0)
        return _clip(target, limits.control_vz_max)

    def _force(self, vz_target, velocity):
        """Thrust along the body z axis holding the vertical-speed set-point, plus horizontal drag."""
        roll, pitch, yaw = self.rpy
        vertical_accel = (vz_target - velocity[2]) / self.response.vz_time_constant
        thrust = self.mass * (GRAVITY + vertical_accel) / max(cos(roll) * cos(pitch), 0.5)
        thrust = max(thrust, 0.0)
        body_z = np.array([cos(yaw) * sin(pitch) * cos(roll) + sin(yaw) * sin(roll),
                           sin(yaw) * sin(pitch) * cos(roll) - cos(yaw) * sin(roll),
                           cos(pitch) * cos(roll)])
        drag = -self.mass * self.response.drag * np.array([velocity[0], velocity[1], 0.0])
        return thrust * body_z + drag
