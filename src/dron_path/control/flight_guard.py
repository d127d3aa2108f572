"""The flight guard's decisions: the failsafes that hold /cmd_vel's last word (config/flight_guard.yaml).

Not in the thesis (its drone flew in Gazebo); modelled on PX4's failsafes and hector_quadrotor's
command timeout.  ardrone_autonomy resends the last /cmd_vel for ever, so a commander that dies
leaves a real drone flying its last command: the guard stands between the commander and the
driver and, by priority (the first that holds wins):

1. navdata silent for ``navdata_timeout``: hover.  With the link down nothing reaches the drone
   (its firmware hovers it), but the driver resends the last command it was given once the link is
   back, and a silence on this side (a starved guard, a stalled stream) would leave the drone
   flying its last command blind: hover covers both.  When it comes back, hover for
   ``recovery_hover`` before commands pass again; silent for ``navdata_end_after``: land (the
   request waits in the driver for the link) and end the mission.
2. battery below ``min_battery`` [%]: land and end the mission (also before take-off).
3. a second node publishing /cmd_vel: land and end the mission (``foreign_commands: land``), or
   stop commanding and end the mission, leaving the drone to it (``yield``: a manual take-over).
4. the dead-reckoning (the filter's velocities) silent for ``odometry_timeout`` while airborne:
   hover, since the estimate's velocity is then a guess the commander would chase; when it comes
   back, hover for ``recovery_hover``; silent for ``odometry_end_after``: land and end the mission.
5. position lost (airborne, no landmark for ``landmark_timeout`` and the position's standard
   deviation above ``max_position_std``): hold position and climb or descend to
   ``reacquire_altitude``, where the bottom camera reads the floor codes (lower it sees no whole
   code, higher it resolves none); it is back when the filter's std is below the bound again (a
   fix arriving is not enough: a drifted filter refuses true fixes); not back within
   ``lost_land_after``: land, end.
6. geofence (airborne, the estimate beyond the flight bounds by more than ``geofence_margin``):
   the commander's commands are dropped and the guard flies back inside the bounds.
7. the commander silent for ``command_timeout`` while airborne: hover.

Every input is stamped with the caller's clock [s]; ``decide(now)`` returns what to do now; a final
mode holds until ``reset`` with the drone landed (PX4's re-arming).  No ROS here: nodes/flight_guard
is the adapter.
"""

from dataclasses import dataclass, fields
from enum import Enum

import numpy as np

from dron_path import settings
from dron_path.ardrone import DroneState

DEFAULTS = settings.defaults("flight_guard.yaml")
# the firmware obeys /cmd_vel in these states (not while taking off or landing)
COMMANDED = (DroneState.FLYING, DroneState.HOVERING, DroneState.GOTO_FIX_POINT)
REACQUIRE_BAND = 0.15  # [m] position lost: within this of reacquire_altitude the drone holds its height


class Mode(Enum):
    """What the guard is doing; ``final`` modes end the mission and never clear."""

    NOMINAL = "nominal"                      # commands pass
    COMMAND_SILENT = "command_silent"        # hover
    GEOFENCE = "geofence"                    # fly back inside the bounds
    POSITION_LOST = "position_lost"          # hold, descend to reacquire the codes
    NAVDATA_SILENT = "navdata_silent"        # hover
    RECOVERING = "recovering"                # navdata back: hover a moment
    ODOMETRY_SILENT = "odometry_silent"      # hover
    ODOMETRY_RECOVERING = "odometry_recovering"  # the dead-reckoning back: hover a moment
    ODOMETRY_LOST = "odometry_lost"
    POSITION_LOST_LANDING = "position_lost_landing"
    NAVDATA_LOST = "navdata_lost"
    BATTERY_LOW = "battery_low"
    FOREIGN_COMMANDS = "foreign_commands"

    @property
    def final(self):
        return self in FINAL


FINAL = (Mode.POSITION_LOST_LANDING, Mode.NAVDATA_LOST, Mode.ODOMETRY_LOST, Mode.BATTERY_LOW, Mode.FOREIGN_COMMANDS)


class Action(Enum):
    FORWARD = "forward"  # pass the commander's commands
    HOVER = "hover"      # send the zero twist (ardrone_autonomy's hover)
    COMMAND = "command"  # send Decision.command
    SILENT = "silent"    # send nothing
    LAND = "land"        # request landing, send no command


@dataclass(frozen=True)
class Decision:
    mode: Mode
    action: Action
    reason: str = ""
    command: tuple = (0.0, 0.0, 0.0, 0.0)  # (linear.x, linear.y, linear.z, angular.z) with Action.COMMAND


class Silence:
    """A stream that must keep arriving: when it was last heard, since when it is silent, since when
    it is back.  Nothing is judged before its first message (a setup without it)."""

    def __init__(self):
        self.heard_at = self.silent_since = self.back_since = None

    def heard(self, now):
        self.heard_at = now

    def reset(self):
        self.silent_since = self.back_since = None

    def excuse(self, now):
        """Its silence until ``now`` does not count (what it comes from was silent itself)."""
        if self.heard_at is not None:
            self.heard_at = now
        self.reset()

    def check(self, now, timeout, recovery):
        """("silent", seconds) while silent over ``timeout``; ("back", seconds) for ``recovery`` [s]
        after it came back; (None, 0.0) otherwise."""
        if self.heard_at is None:
            return None, 0.0
        if now - self.heard_at > timeout:
            if self.silent_since is None:
                self.silent_since = self.heard_at
            return "silent", now - self.silent_since
        if self.silent_since is not None:
            self.silent_since, self.back_since = None, now
        if self.back_since is not None:
            if now - self.back_since < recovery:
                return "back", now - self.back_since
            self.back_since = None
        return None, 0.0


def _silence_decision(state, seconds, end_after, what, end_key, lost, silent, back):
    """The Decision for a watched stream's Silence.check (``state``, ``seconds``): ``lost`` and
    ``silent`` are (Mode, Action, the reason's tail), the first once silent over ``end_after`` [s]
    (config key ``end_key``); ``back`` the Mode that hovers once it came back; None otherwise."""
    if state == "silent" and seconds > end_after:
        mode, action, tail = lost
        return Decision(mode, action, f"{what} silent for {seconds:.1f} s (over {end_key} {end_after:g} s){tail}")
    if state == "silent":
        mode, action, tail = silent
        return Decision(mode, action, f"{what} silent for {seconds:.1f} s{tail}")
    if state == "back":
        return Decision(back, Action.HOVER, f"{what} back: hovering")
    return None


@dataclass(frozen=True)
class GuardConfig:
    """config/flight_guard.yaml's thresholds; every time in seconds of the caller's clock."""

    command_timeout: float = DEFAULTS["command_timeout"]
    navdata_timeout: float = DEFAULTS["navdata_timeout"]
    recovery_hover: float = DEFAULTS["recovery_hover"]
    navdata_end_after: float = DEFAULTS["navdata_end_after"]
    odometry_timeout: float = DEFAULTS["odometry_timeout"]
    odometry_end_after: float = DEFAULTS["odometry_end_after"]
    min_battery: float = DEFAULTS["min_battery"]
    foreign_commands: str = DEFAULTS["foreign_commands"]
    landmark_timeout: float = DEFAULTS["landmark_timeout"]
    max_position_std: float = DEFAULTS["max_position_std"]
    reacquire_altitude: float = DEFAULTS["reacquire_altitude"]
    descent_speed: float = DEFAULTS["descent_speed"]
    lost_land_after: float = DEFAULTS["lost_land_after"]
    geofence_margin: float = DEFAULTS["geofence_margin"]
    return_gain: float = DEFAULTS["return_gain"]
    return_damping: float = DEFAULTS["return_damping"]
    return_limit: float = DEFAULTS["return_limit"]

    def __post_init__(self):
        for field in fields(self):
            value = getattr(self, field.name)
            if field.name == "foreign_commands":
                settings.choice(value, ("land", "yield"), "foreign_commands")
            elif not (np.isfinite(value) and value >= 0):
                raise settings.ConfigError(f"{field.name} must be finite and >= 0, got {value}")
        if not 0 < self.return_limit <= 1:
            raise settings.ConfigError(f"return_limit must be in (0, 1], got {self.return_limit}")

    @classmethod
    def from_dict(cls, given=None):
        """``given`` over config/flight_guard.yaml, read strictly (settings.ConfigError names a key)."""
        values = settings.merged(DEFAULTS, given, "flight_guard")
        return cls(**{field.name: values[field.name] for field in fields(cls)})


class FlightGuard:
    """The failsafes' state (module docstring).  ``bounds``: (3, 2) [min, max] of x, y, z [m] in the
    estimate's frame; ``vz_max`` [m/s]: what linear.z = 1 means (config/ardrone.yaml's control_vz_max)."""

    def __init__(self, config, bounds, vz_max):
        self.config = config
        self.bounds = np.asarray(bounds, dtype=float)[:3]
        self.vz_max = float(vz_max)
        self.mode, self.reason = Mode.NOMINAL, ""
        self._command_at = self._landmark_at = None
        self._navdata, self._odometry = Silence(), Silence()
        self._lost_since = None
        self._airborne_at = None  # when the drone last became commandable (silences count from there)
        self._returning = False   # the geofence flies the drone back until it is inside the bounds
        self._state = self._battery = None
        self._estimate = None  # (time, position (3,), yaw, body velocity (3,), position std)
        self._foreign = None

    # --- inputs -----------------------------------------------------------------------------------
    def command(self, now):
        """The commander sent a /cmd_vel."""
        self._command_at = now

    def navdata(self, now, state, battery):
        """One navdata: its ``state`` (DroneState value) and ``battery`` [%]."""
        self._navdata.heard(now)
        self._state, self._battery = state, battery

    def dead_reckoning(self, now):
        """The filter's velocity source (simulador_odometry) published."""
        self._odometry.heard(now)

    def landmark(self, now):
        """A position fix from the floor codes."""
        self._landmark_at = now

    def estimate(self, now, position, yaw, body_velocity, position_std):
        """The filter's estimate: position [m] and yaw [rad] in the bounds' frame, velocity [m/s] in
        the drone's frame, the horizontal position's standard deviation [m]."""
        self._estimate = (now, np.asarray(position, float), float(yaw), np.asarray(body_velocity, float),
                          float(position_std))

    def foreign_command(self, now, who):
        """Another node than the guard published /cmd_vel."""
        if self._foreign is None:
            self._foreign = who

    def reset(self):
        """Re-arm after a final mode (a new battery, the link back): refused while the drone is off the
        floor.  Returns (done, why)."""
        if self._state not in (DroneState.LANDED, None):
            state = DroneState(self._state).name if self._state in DroneState._value2member_map_ else self._state
            return False, f"the drone is not landed (state {state}): land first"
        was = self.mode
        self.mode, self.reason, self._foreign = Mode.NOMINAL, "", None
        # the battery is judged again on the navdata after the reset: the one before may be the flat
        # battery's, heard before the new one was put in (it ended the mission again at once)
        self._battery = None
        self._lost_since = None
        self._navdata.reset()
        self._odometry.reset()
        self._returning = False
        return True, f"re-armed (was {was.value})"

    @property
    def forwarding(self):
        """Whether the commander's commands pass now (as of the last ``decide``)."""
        return self.mode == Mode.NOMINAL

    # --- the decision -----------------------------------------------------------------------------
    def decide(self, now):
        """The Decision for ``now``; a final mode, once entered, is kept."""
        if self.mode.final:
            return self._final_decision()
        if not self._airborne():
            self._airborne_at = None
        elif self._airborne_at is None:
            self._airborne_at = now
        navdata = self._navdata_decision(now)
        if navdata is not None:  # the dead-reckoning integrates navdata: its silence counts once navdata is back
            self._odometry.excuse(now)
        decision = (navdata or self._battery_decision() or self._foreign_decision()
                    or self._odometry_decision(now) or self._position_decision(now) or self._geofence_decision()
                    or self._command_decision(now)
                    or Decision(Mode.NOMINAL, Action.FORWARD))
        self.mode, self.reason = decision.mode, decision.reason
        return decision

    def _final_decision(self):
        action = Action.SILENT if self.mode == Mode.FOREIGN_COMMANDS and self.config.foreign_commands == "yield" \
            else Action.LAND
        return Decision(self.mode, action, self.reason)

    def _airborne(self):
        return self._state in COMMANDED

    def _navdata_decision(self, now):
        config = self.config
        state, seconds = self._navdata.check(now, config.navdata_timeout, config.recovery_hover)
        return _silence_decision(
            state, seconds, config.navdata_end_after, "navdata", "navdata_end_after",
            lost=(Mode.NAVDATA_LOST, Action.LAND, ""), silent=(Mode.NAVDATA_SILENT, Action.HOVER, ": hovering"),
            back=Mode.RECOVERING)

    def _odometry_decision(self, now):
        config = self.config
        if not self._airborne():
            self._odometry.reset()
            return None
        state, seconds = self._odometry.check(now, config.odometry_timeout, config.recovery_hover)
        seconds = min(seconds, now - self._airborne_at)  # a silence on the floor counts from take-off
        return _silence_decision(
            state, seconds, config.odometry_end_after, "dead-reckoning", "odometry_end_after",
            lost=(Mode.ODOMETRY_LOST, Action.LAND, ": landing"),
            silent=(Mode.ODOMETRY_SILENT, Action.HOVER, ": hovering (the estimate's velocity is a guess)"),
            back=Mode.ODOMETRY_RECOVERING)

    def _battery_decision(self):
        if self._battery is not None and self._battery < self.config.min_battery:
            return Decision(Mode.BATTERY_LOW, Action.LAND,
                            f"battery {self._battery:.0f} % below min_battery {self.config.min_battery:g} %")
        return None

    def _foreign_decision(self):
        if self._foreign is None:
            return None
        if self.config.foreign_commands == "yield":
            return Decision(Mode.FOREIGN_COMMANDS, Action.SILENT,
                            f"{self._foreign} publishes /cmd_vel: handed over to it, not commanding")
        return Decision(Mode.FOREIGN_COMMANDS, Action.LAND, f"{self._foreign} publishes /cmd_vel: landing")

    def _position_decision(self, now):
        config = self.config
        if not self._airborne() or self._estimate is None:
            self._lost_since = None
            return None
        _, position, _, _, std = self._estimate
        blind = now - max(self._landmark_at if self._landmark_at is not None else -np.inf, self._airborne_at)
        # once lost, a fix only counts when the filter took it (its std comes down): a filter that has
        # drifted far refuses true fixes as outliers, and the position is still lost
        regained = std <= config.max_position_std if self._lost_since is not None \
            else blind <= config.landmark_timeout or std <= config.max_position_std
        if regained:
            self._lost_since = None
            return None
        if self._lost_since is None:
            self._lost_since = now
        if now - self._lost_since > config.lost_land_after:
            return Decision(Mode.POSITION_LOST_LANDING, Action.LAND,
                            f"position lost: no landmark for {blind:.0f} s, position std {std:.2f} m "
                            f"(over {config.max_position_std:g} m) for {now - self._lost_since:.0f} s: landing")
        reason = f"position lost: no landmark for {blind:.0f} s, position std {std:.2f} m: holding"
        offset = config.reacquire_altitude - position[2]
        if abs(offset) > REACQUIRE_BAND:  # too high to read a code, or too low to see a whole one
            speed = np.copysign(min(config.descent_speed / self.vz_max, 1.0), offset)
            return Decision(Mode.POSITION_LOST, Action.COMMAND,
                            reason + f", {'climbing' if offset > 0 else 'descending'} to {config.reacquire_altitude:g} m",
                            (0.0, 0.0, float(speed), 0.0))
        return Decision(Mode.POSITION_LOST, Action.HOVER, reason)

    def _geofence_decision(self):
        if not self._airborne() or self._estimate is None:
            return None
        _, position, yaw, velocity, _ = self._estimate
        low, high = self.bounds[:, 0], self.bounds[:, 1]
        margin = self.config.geofence_margin
        outside = np.any(position < low - margin) or np.any(position > high + margin)
        inside = np.all(position >= low) and np.all(position <= high)
        # flying back lasts until the drone is inside the bounds, whatever overrode it meanwhile
        # (a position lost on the way)
        self._returning = bool(outside or (self._returning and not inside))
        if not self._returning:
            return None
        return Decision(Mode.GEOFENCE, Action.COMMAND,
                        f"estimate {np.round(position, 2).tolist()} beyond the flight bounds: flying back",
                        self.return_command(position, yaw, velocity))

    def return_command(self, position, yaw, body_velocity):
        """A gentle PD command toward the nearest point inside the bounds (10 cm in from their edge),
        in the drone's frame, each component within return_limit."""
        config = self.config
        low, high = self.bounds[:, 0], self.bounds[:, 1]
        inset = np.minimum(0.1, (high - low) / 4)
        error = np.clip(position, low + inset, high - inset) - position
        c, s = np.cos(yaw), np.sin(yaw)
        forward, left = c * error[0] + s * error[1], -s * error[0] + c * error[1]
        command = np.array([forward, left]) * config.return_gain - body_velocity[:2] * config.return_damping
        up = error[2] * config.return_gain - body_velocity[2] * config.return_damping
        x, y, z = np.clip([command[0], command[1], up], -config.return_limit, config.return_limit)
        return (float(x), float(y), float(z), 0.0)

    def _command_decision(self, now):
        if not self._airborne():
            return None
        since = max(self._command_at if self._command_at is not None else -np.inf, self._airborne_at)
        if now - since > self.config.command_timeout:
            silent = "never heard" if self._command_at is None else f"silent for {now - self._command_at:.1f} s"
            return Decision(Mode.COMMAND_SILENT, Action.HOVER, f"the commander {silent}: hovering")
        return None
