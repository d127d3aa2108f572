"""server_waypoint's flight plan (§3.6, §4.2.4): four PIDs driven through four flight phases.

A target pose (x, y, z, yaw) in the world is reached in phases: turn to face it (when more than
``advance_distance`` away), advance on pitch, then move in x and y at once in the drone's frame
when near, reorient to the target's yaw once slow, and settle (hover) for ``settle_time`` before
the pose counts as reached.  A via point (a trajectory's intermediate point given a speed) is
passed instead: the drone flies at that speed straight at it, turning to its yaw on the way, and
it counts as passed within ``pass_radius`` of it, or once past the plane through it across the leg,
with the heading within ``pass_yaw``; nothing settles, so a route or a sweep is one continuous
flight.  Altitude is corrected by its PID throughout.  The commands are
ardrone_tutorials' ``SetCommand`` arguments, fractions of the driver's limits in [-1, 1].

The thesis tuned Table 4.13 on tum_simulator, whose Gazebo plugin reads cmd_vel's linear x and y
as velocity set-points [m/s] and runs its own velocity loop; the AR.Drone (and ardrone_autonomy)
read them as tilt.  So the x and y PIDs here output a velocity set-point, and ``VelocityStage``
(tum_simulator's velocity loop, with a braking limit) turns it into pitch and roll: the gains keep
the meaning they had in the thesis while the drone is flown as the real one is.
"""

from dataclasses import dataclass
from enum import Enum
from math import atan2, cos, hypot, radians, sin

import numpy as np

from dron_path import settings
from dron_path.angles import wrap_angle
from dron_path.ardrone import DRIVER_DEFAULTS, GRAVITY, CommandLimits, driver_params
from dron_path.control.pid import PID, PidGains

_STAGE = settings.defaults("pid.yaml")["velocity_stage"]
_TOLERANCES = settings.defaults("pid.yaml")["tolerances"]

AXES = ("x", "y", "z", "w")  # pitch, roll, vertical speed, yaw rate (Table 4.13's columns)


class Phase(Enum):
    TURN_TO_TARGET = "turn to target"
    ADVANCE = "advance"
    APPROACH = "move in x and y"
    REORIENT = "reorient"
    SETTLE = "settle"
    ARRIVED = "arrived"
    PASS = "pass through"
    PASSED = "passed"


@dataclass(frozen=True)
class FlightTolerances:
    """When phases change [m, rad, m/s, s] (defaults: config/pid.yaml's ``tolerances``, degrees there)."""

    position: float = _TOLERANCES["position"]                  # arrived within this distance of the target ...
    yaw: float = radians(_TOLERANCES["yaw"])                   # ... and this angle of its yaw
    advance_distance: float = _TOLERANCES["advance_distance"]  # farther: turn to the target, advance on pitch
    turn: float = radians(_TOLERANCES["turn"])                 # facing the target within this counts as facing it
    slow_speed: float = _TOLERANCES["slow_speed"]              # reorient and arrive only below this speed
    settle_time: float = _TOLERANCES["settle_time"]            # hover this long on arrival (§4.2.4), then check
    pass_radius: float = _TOLERANCES["pass_radius"]            # a via point is passed within this distance ...
    pass_yaw: float = radians(_TOLERANCES["pass_yaw"])         # ... (or past it) with the heading within this

    def __post_init__(self):
        for name, value in self.__dict__.items():
            if not value > 0:
                raise ValueError(f"tolerance {name} must be positive, got {value}")

    @classmethod
    def from_dict(cls, values):
        """``values`` (any subset of config/pid.yaml's ``tolerances``, angles in degrees) over its
        defaults; settings.ConfigError names an unknown key."""
        values = settings.merged(_TOLERANCES, values, "tolerances")
        for key in ("yaw", "turn", "pass_yaw"):
            values[key] = radians(values[key])
        return cls(**values)


@dataclass
class Control:
    """One step's SetCommand arguments, the phase, the error (dx, dy, dz [m], dyaw [rad]) and the
    velocity the drone is asked for: forward, left, up [m/s] in its own frame and the yaw rate
    [rad/s] (the set-points behind the tilts, the vertical speed and yaw commands; what
    robot_localization's control term takes)."""

    roll: float
    pitch: float
    yaw_velocity: float
    z_velocity: float
    phase: Phase
    error: np.ndarray
    setpoint: tuple = (0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class VelocityStage:
    """Horizontal velocity set-point [m/s] -> tilt command fraction, for a tilt-commanded drone.

    max_speed [m/s] caps the set-point; braking [m/s^2] caps it further to sqrt(2 braking d) at a
    distance d from the target, so the drone can always stop in time, and approach_gain [1/s] to
    approach_gain * d, so the last centimetres are a smooth first-order approach rather than a
    bang-bang chase of the target (the thesis's x gain of 20 on a tilt-commanded drone);
    time_constant [s] is how fast the set-point is tracked; drag [1/s] and euler_angle_max [rad]
    describe the drone.  The same first-order cap holds the z and yaw PIDs' outputs near their
    targets (approach_gain and yaw_approach_gain [1/s], over the driver's control_vz_max [m/s] and
    control_yaw [rad/s]), since a command sent every 0.1 s turns their high gains into a limit cycle.
    """

    max_speed: float = _STAGE["max_speed"]
    braking: float = _STAGE["braking"]
    approach_gain: float = _STAGE["approach_gain"]
    yaw_approach_gain: float = _STAGE["yaw_approach_gain"]
    time_constant: float = _STAGE["time_constant"]
    drag: float = DRIVER_DEFAULTS["drag"]
    euler_angle_max: float = CommandLimits().euler_angle_max
    control_vz_max: float = CommandLimits().control_vz_max
    control_yaw: float = CommandLimits().control_yaw

    def __post_init__(self):
        for name, value in self.__dict__.items():
            if not value > 0:
                raise ValueError(f"velocity stage {name} must be positive, got {value}")

    @classmethod
    def from_dict(cls, values=None, driver=None):
        """``values`` (any subset of config/pid.yaml's velocity_stage) over its defaults, and the
        drone's drag and limits from ``driver`` (ardrone_autonomy's names and units, any subset of
        config/ardrone.yaml); settings.ConfigError names an unknown key."""
        stage = settings.merged(_STAGE, values, "velocity_stage")
        drone, limits = driver_params(driver), CommandLimits.from_driver_params(driver)
        return cls(**stage, drag=drone["drag"], euler_angle_max=limits.euler_angle_max,
                   control_vz_max=limits.control_vz_max, control_yaw=limits.control_yaw)

    def limit(self, setpoint, distance):
        """The set-point capped by max_speed and by the braking distance left [m/s]."""
        distance = max(distance, 0.0)
        cap = min(self.max_speed, (2.0 * self.braking * distance) ** 0.5, self.approach_gain * distance)
        return min(max(setpoint, -cap), cap)

    def limit_vertical(self, command, error):
        """A vertical-speed fraction capped to approach_gain * |error| [m] (as m/s)."""
        cap = min(1.0, self.approach_gain * abs(error) / self.control_vz_max)
        return min(max(command, -cap), cap)

    def limit_yaw(self, command, error):
        """A yaw-rate fraction capped to yaw_approach_gain * |error| [rad] (as rad/s)."""
        cap = min(1.0, self.yaw_approach_gain * abs(error) / self.control_yaw)
        return min(max(command, -cap), cap)

    def tilt(self, setpoint, velocity):
        """Command fraction in [-1, 1] that accelerates ``velocity`` toward ``setpoint`` [m/s]."""
        acceleration = (setpoint - velocity) / self.time_constant + self.drag * velocity
        fraction = atan2(acceleration, GRAVITY) / self.euler_angle_max
        return min(max(fraction, -1.0), 1.0)


def gains_from_config(config):
    """{axis: PidGains} from config/pid.yaml's ``pid`` mapping; all four axes are required."""
    missing = [axis for axis in AXES if axis not in config]
    if missing:
        raise ValueError(f"PID gains missing for axes {missing}")
    return {axis: PidGains.from_dict(config[axis]) for axis in AXES}


class WaypointFollower:
    """Flies to one target pose at a time; call ``update`` with each new odometry."""

    def __init__(self, gains, tolerances=None, velocity_stage=None):
        tolerances = FlightTolerances() if tolerances is None else tolerances
        velocity_stage = VelocityStage() if velocity_stage is None else velocity_stage
        self.stage = velocity_stage
        # x and y give velocity set-points [m/s]; z and w give command fractions directly
        limits = {"x": velocity_stage.max_speed, "y": velocity_stage.max_speed, "z": 1.0, "w": 1.0}
        self.pids = {axis: PID(gains[axis], limits[axis]) for axis in AXES}
        self.tolerances = tolerances
        self.target = None
        self.phase = None
        self._settle_start = None
        self.pass_speed = None
        self._leg_start = None

    def set_target(self, pose, pass_speed=None):
        """Aim at ``pose`` (x, y, z [m], yaw [rad]); every PID starts afresh.  With ``pass_speed``
        [m/s] (capped by the stage's max_speed) the pose is a via point, passed at that speed
        (Phase.PASSED) instead of reached and settled at."""
        if pass_speed is not None and not pass_speed > 0:
            raise ValueError(f"a via point's pass speed must be positive [m/s], got {pass_speed}")
        self.target = np.asarray(pose, dtype=float)
        self.phase = None
        self._settle_start = None
        self.pass_speed = None if pass_speed is None else min(float(pass_speed), self.stage.max_speed)
        self._leg_start = None  # where the leg to a via point began: the first pose flown from
        for pid in self.pids.values():
            pid.reset()

    def _enter(self, phase):
        if phase != self.phase:
            # the x, y and yaw errors change meaning with the phase: their PIDs restart (§4.2.4)
            for axis in ("x", "y", "w"):
                self.pids[axis].reset()
            self.phase = phase

    def error(self, pose):
        """Target minus ``pose``: dx, dy, dz [m] in the world, dyaw [rad] wrapped."""
        dx, dy, dz = self.target[:3] - pose[:3]
        return np.array([dx, dy, dz, wrap_angle(self.target[3] - pose[3])])

    def _hold(self, axis, error, velocity, stamp):
        """(tilt fraction, velocity set-point [m/s]) driving ``error`` [m] (in the drone's frame) to
        zero through the velocity stage."""
        setpoint = self.stage.limit(self.pids[axis].update(error, stamp), abs(error))
        return self.stage.tilt(setpoint, velocity), setpoint

    def _turn(self, error, stamp):
        """Yaw-rate fraction turning the heading ``error`` [rad] to zero."""
        return self.stage.limit_yaw(self.pids["w"].update(error, stamp), error)

    def update(self, pose, velocity, stamp):
        """The Control at ``stamp`` [s] for the drone at ``pose`` (x, y, z, yaw) moving at world
        ``velocity`` (vx, vy, vz) [m/s]."""
        tol = self.tolerances
        pose = np.asarray(pose, dtype=float)
        error = self.error(pose)
        dx, dy, dz, dyaw = error
        yaw = pose[3]
        c, s = cos(yaw), sin(yaw)
        forward, left = c * dx + s * dy, -s * dx + c * dy
        v_forward, v_left = c * velocity[0] + s * velocity[1], -s * velocity[0] + c * velocity[1]
        speed = hypot(velocity[0], velocity[1])
        distance, bearing = hypot(dx, dy), wrap_angle(atan2(dy, dx) - yaw)
        within = hypot(distance, dz) <= tol.position and abs(dyaw) <= tol.yaw
        if self.pass_speed is not None:
            return self._pass(pose, error, (c, s), (v_forward, v_left), stamp)

        if self._settle_start is not None:
            if stamp - self._settle_start < tol.settle_time:
                return Control(0.0, 0.0, 0.0, 0.0, Phase.SETTLE, error)
            self._settle_start = None
            if within:
                self.phase = Phase.ARRIVED
                return Control(0.0, 0.0, 0.0, 0.0, Phase.ARRIVED, error)
        if within and speed < tol.slow_speed:
            self._enter(Phase.SETTLE)
            self._settle_start = stamp
            return Control(0.0, 0.0, 0.0, 0.0, Phase.SETTLE, error)

        yaw_velocity = 0.0
        # with no x or y set-point the stage brakes, as tum_simulator's zero velocity command does
        (pitch, v_x), (roll, v_y) = (self.stage.tilt(0.0, v_forward), 0.0), (self.stage.tilt(0.0, v_left), 0.0)
        if distance > tol.advance_distance:
            if abs(bearing) > tol.turn:
                self._enter(Phase.TURN_TO_TARGET)
                if speed < tol.slow_speed:  # turn on the spot once stopped
                    yaw_velocity = self._turn(bearing, stamp)
            else:
                self._enter(Phase.ADVANCE)
                pitch, v_x = self._hold("x", forward, v_forward, stamp)
                yaw_velocity = self._turn(bearing, stamp)
        elif distance > tol.position or speed >= tol.slow_speed or abs(dyaw) <= tol.yaw:
            self._enter(Phase.APPROACH)
            pitch, v_x = self._hold("x", forward, v_forward, stamp)
            roll, v_y = self._hold("y", left, v_left, stamp)
        else:
            self._enter(Phase.REORIENT)
            yaw_velocity = self._turn(dyaw, stamp)
            pitch, v_x = self._hold("x", forward, v_forward, stamp)
            roll, v_y = self._hold("y", left, v_left, stamp)
        return self._control(roll, pitch, yaw_velocity, error, (v_x, v_y), stamp)

    def _control(self, roll, pitch, yaw_velocity, error, v_xy, stamp):
        """The step's Control, its altitude corrected by the z PID in every phase."""
        dz = error[2]
        z_velocity = self.stage.limit_vertical(self.pids["z"].update(dz, stamp), dz)
        setpoint = (*v_xy, z_velocity * self.stage.control_vz_max, yaw_velocity * self.stage.control_yaw)
        return Control(roll, pitch, yaw_velocity, z_velocity, self.phase, error, setpoint)

    def _pass(self, pose, error, heading, velocity, stamp):
        """A via point's step: at pass_speed straight at it (a velocity set-point: the x and y PIDs
        hold positions at the stops), turning to its yaw; Phase.PASSED once near it or past it."""
        tol = self.tolerances
        if self._leg_start is None:
            self._leg_start = pose[:3].copy()
        dx, dy, dz, dyaw = error
        leg = self.target[:3] - self._leg_start
        past = float(np.dot(error[:3], leg)) <= 0.0  # beyond the plane through the point across the leg
        if (hypot(dx, dy, dz) <= tol.pass_radius or past) and abs(dyaw) <= tol.pass_yaw:
            self.phase = Phase.PASSED
            return Control(0.0, 0.0, 0.0, 0.0, Phase.PASSED, error)
        self._enter(Phase.PASS)
        (c, s), (v_forward, v_left) = heading, velocity
        distance = hypot(dx, dy)
        # the last few centimetres of a leg flown toward a point still turning are slowed so the
        # drone waits at it instead of orbiting it
        speed = min(self.pass_speed, self.stage.approach_gain * distance) if abs(dyaw) > tol.pass_yaw \
            else self.pass_speed
        vx, vy = (speed * dx / distance, speed * dy / distance) if distance > 1e-9 else (0.0, 0.0)
        v_x, v_y = c * vx + s * vy, -s * vx + c * vy
        pitch, roll = self.stage.tilt(v_x, v_forward), self.stage.tilt(v_y, v_left)
        return self._control(roll, pitch, self._turn(dyaw, stamp), error, (v_x, v_y), stamp)
