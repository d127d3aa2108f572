"""The flight guard's failsafes (dron_path.control.flight_guard), fed by hand: no ROS, no simulator."""
import numpy as np
import pytest

from dron_path import settings
from dron_path.ardrone import DroneState
from dron_path.control.flight_guard import Action, FlightGuard, GuardConfig, Mode

BOUNDS = [[0.0, 5.0], [0.0, 4.0], [0.5, 2.5]]
CONFIG = GuardConfig(command_timeout=1.0, navdata_timeout=0.5, recovery_hover=1.0, navdata_end_after=10.0, odometry_timeout=0.5,
                     min_battery=15.0, landmark_timeout=5.0, max_position_std=0.5, reacquire_altitude=1.0,
                     descent_speed=0.35, lost_land_after=10.0, geofence_margin=0.3)
FLYING = int(DroneState.FLYING)


class Flight:
    """A guard and a clock; ``run(seconds)`` feeds 20 Hz of navdata, commands and estimates."""

    def __init__(self, config=CONFIG, position=(2.5, 2.0, 1.5), yaw=0.0, std=0.1):
        self.guard = FlightGuard(config, BOUNDS, vz_max=0.7)
        self.now, self.position, self.yaw, self.std = 0.0, np.array(position, float), yaw, std
        self.state, self.battery = FLYING, 80.0
        self.navdata = self.commands = self.landmarks = True
        self.dead_reckoning = None  # None: no dead-reckoning in this setup; True/False: publishing or not

    def run(self, seconds):
        decision = None
        for _ in range(int(round(seconds * 20))):
            self.now += 0.05
            if self.navdata:
                self.guard.navdata(self.now, self.state, self.battery)
            if self.commands:
                self.guard.command(self.now)
            if self.landmarks:
                self.guard.landmark(self.now)
            if self.dead_reckoning:
                self.guard.dead_reckoning(self.now)
            self.guard.estimate(self.now, self.position, self.yaw, np.zeros(3), self.std)
            decision = self.guard.decide(self.now)
        return decision


def test_commands_pass_while_nothing_is_wrong():
    flight = Flight()
    decision = flight.run(3.0)
    assert decision.mode == Mode.NOMINAL and decision.action == Action.FORWARD and flight.guard.forwarding


def test_a_silent_commander_means_hover_until_it_speaks_again():
    flight = Flight()
    flight.run(1.0)
    flight.commands = False
    assert flight.run(0.9).action == Action.FORWARD  # within command_timeout (1 s)
    decision = flight.run(0.3)
    assert decision.mode == Mode.COMMAND_SILENT and decision.action == Action.HOVER
    assert "silent for" in decision.reason
    flight.commands = True
    assert flight.run(0.1).mode == Mode.NOMINAL


def test_a_landed_drone_is_not_hovered():
    flight = Flight()
    flight.state, flight.commands = int(DroneState.LANDED), False
    assert flight.run(5.0).mode == Mode.NOMINAL


def test_navdata_silent_hovers_and_goes_on_hovering_a_moment_when_it_is_back():
    # hover, not silence: a silence on the guard's side (a starved process) left the drone flying
    # its last command, a descent, to the floor; and the driver resends what it was last given
    flight = Flight()
    flight.run(1.0)
    flight.navdata = False
    decision = flight.run(1.0)
    assert decision.mode == Mode.NAVDATA_SILENT and decision.action == Action.HOVER
    flight.navdata = True
    decision = flight.run(0.5)
    assert decision.mode == Mode.RECOVERING and decision.action == Action.HOVER
    assert flight.run(1.0).mode == Mode.NOMINAL


def test_a_silent_dead_reckoning_hovers_before_the_geofence_then_recovers():
    """simulador_odometry killed: the filter's velocity is a guess, and the commander (or the
    geofence, on an estimate drifting out of the bounds) would chase it: hover until it is back."""
    flight = Flight()
    flight.dead_reckoning = True
    flight.run(1.0)
    flight.dead_reckoning = False
    assert flight.run(0.4).mode == Mode.NOMINAL  # within odometry_timeout (0.5 s)
    flight.position = np.array([-1.0, 2.0, 1.5])  # the estimate drifts out of the bounds meanwhile
    decision = flight.run(1.0)
    assert decision.mode == Mode.ODOMETRY_SILENT and decision.action == Action.HOVER
    assert "dead-reckoning silent for" in decision.reason
    flight.dead_reckoning, flight.position = True, np.array([2.5, 2.0, 1.5])  # a fix set it right
    decision = flight.run(0.5)
    assert decision.mode == Mode.ODOMETRY_RECOVERING and decision.action == Action.HOVER
    assert flight.run(1.0).mode == Mode.NOMINAL


def test_a_dead_reckoning_silent_too_long_lands_and_never_one_is_not_judged():
    flight = Flight()
    flight.run(20.0)
    assert flight.run(1.0).mode == Mode.NOMINAL  # never heard: a setup without it
    flight.dead_reckoning = True
    flight.run(1.0)
    flight.dead_reckoning = False
    assert flight.run(9.0).mode == Mode.ODOMETRY_SILENT
    decision = flight.run(2.0)
    assert decision.mode == Mode.ODOMETRY_LOST and decision.action == Action.LAND and decision.mode.final


def test_a_link_drop_silences_the_dead_reckoning_without_counting_against_it():
    """navdata gone 9.5 s (the dead-reckoning with it), back with the dead-reckoning a moment later:
    navdata's recovery, never the dead-reckoning's landing."""
    flight = Flight()
    flight.dead_reckoning = True
    flight.run(1.0)
    flight.navdata = flight.dead_reckoning = False
    assert flight.run(9.5).mode == Mode.NAVDATA_SILENT
    flight.navdata = True
    assert flight.run(0.4).mode == Mode.RECOVERING
    modes = {flight.run(0.05).mode for _ in range(16)}  # recovery_hover ends, the dead-reckoning still late
    flight.dead_reckoning = True
    modes |= {flight.run(0.05).mode for _ in range(40)}
    assert Mode.ODOMETRY_LOST not in modes and flight.guard.mode == Mode.NOMINAL


def test_a_dead_reckoning_silent_on_the_floor_counts_from_take_off():
    flight = Flight()
    flight.state = int(DroneState.LANDED)
    flight.dead_reckoning = True
    flight.run(1.0)
    flight.dead_reckoning = False
    assert flight.run(30.0).mode == Mode.NOMINAL  # landed: nothing to hover
    flight.state = FLYING
    decision = flight.run(1.0)
    assert decision.mode == Mode.ODOMETRY_SILENT
    seconds = float(decision.reason.split("silent for ")[1].split(" s")[0])
    assert seconds == pytest.approx(0.95, abs=0.1)  # from take-off (a tick after it), not the floor's 30 s


def test_navdata_silent_too_long_lands_and_ends_the_mission_until_reset():
    flight = Flight()
    flight.run(1.0)
    flight.navdata = False
    assert flight.run(9.0).mode == Mode.NAVDATA_SILENT
    decision = flight.run(2.0)
    assert decision.mode == Mode.NAVDATA_LOST and decision.action == Action.LAND and decision.mode.final
    flight.navdata = True
    assert flight.run(2.0).mode == Mode.NAVDATA_LOST  # final: navdata back does not clear it
    done, why = flight.guard.reset()
    assert not done and "land first" in why
    flight.state = int(DroneState.LANDED)
    flight.run(0.1)
    done, why = flight.guard.reset()
    assert done and "navdata_lost" in why
    assert flight.run(0.5).mode == Mode.NOMINAL


@pytest.mark.parametrize("state", [DroneState.FLYING, DroneState.LANDED])
def test_low_battery_lands_even_before_take_off(state):
    flight = Flight()
    flight.state, flight.battery = int(state), 14.0
    decision = flight.run(0.1)
    assert decision.mode == Mode.BATTERY_LOW and decision.action == Action.LAND
    assert "battery 14 % below min_battery 15 %" in decision.reason


def test_a_reset_after_a_flat_battery_judges_the_battery_of_the_navdata_after_it():
    flight = Flight()
    flight.state, flight.battery = int(DroneState.LANDED), 10.0
    assert flight.run(0.5).mode == Mode.BATTERY_LOW
    flight.battery = 100.0  # a new battery, not yet in any navdata when the reset comes
    done, _ = flight.guard.reset()
    assert done and flight.guard.decide(flight.now).mode == Mode.NOMINAL
    assert flight.run(0.5).mode == Mode.NOMINAL
    flight.battery = 10.0  # re-armed on the flat one: its next navdata ends the mission again
    flight.guard.reset()
    assert flight.run(0.1).mode == Mode.BATTERY_LOW


def test_the_battery_threshold_is_a_strict_below():
    flight = Flight()
    flight.battery = 15.5
    assert flight.run(0.5).mode == Mode.NOMINAL


@pytest.mark.parametrize("policy, action", [("land", Action.LAND), ("yield", Action.SILENT)])
def test_a_second_commander_lands_or_is_yielded_to(policy, action):
    flight = Flight(GuardConfig(**{**CONFIG.__dict__, "foreign_commands": policy}))
    flight.run(0.5)
    flight.guard.foreign_command(flight.now, "/intruder")
    decision = flight.run(0.1)
    assert decision.mode == Mode.FOREIGN_COMMANDS and decision.action == action and decision.mode.final
    assert "/intruder" in decision.reason


def test_position_lost_descends_holds_then_lands():
    flight = Flight(position=(2.5, 2.0, 2.0), std=0.8)
    flight.run(1.0)
    flight.landmarks = False
    assert flight.run(4.5).mode == Mode.NOMINAL  # 5 s without a landmark is allowed
    decision = flight.run(1.0)
    assert decision.mode == Mode.POSITION_LOST and decision.action == Action.COMMAND
    assert decision.command[:2] == (0.0, 0.0) and decision.command[2] == pytest.approx(-0.5)
    flight.position[2] = 0.9  # down at the reacquiring height: hold there
    assert flight.run(1.0).action == Action.HOVER
    flight.position[2] = 0.5  # too low to see a whole code: climb
    decision = flight.run(0.1)
    assert decision.action == Action.COMMAND and decision.command[2] == pytest.approx(0.5)
    flight.position[2] = 1.0
    decision = flight.run(9.0)
    assert decision.mode == Mode.POSITION_LOST_LANDING and decision.action == Action.LAND


def test_position_comes_back_when_the_filter_takes_a_fix():
    flight = Flight(std=0.8)
    flight.landmarks = False
    assert flight.run(6.0).mode == Mode.POSITION_LOST
    flight.landmarks = True  # fixes arrive, but a drifted filter refuses them: its std stays up
    assert flight.run(1.0).mode == Mode.POSITION_LOST
    flight.std = 0.1  # a fix taken
    assert flight.run(0.1).mode == Mode.NOMINAL
    flight.landmarks = False
    flight.run(6.0)
    flight.std = 0.4  # the estimate is good without codes (below max_position_std): not lost
    assert flight.run(0.1).mode == Mode.NOMINAL


def test_time_without_codes_counts_from_take_off():
    flight = Flight(std=0.8)
    flight.state, flight.landmarks = int(DroneState.LANDED), False
    flight.run(30.0)
    flight.state = FLYING
    assert flight.run(4.5).mode == Mode.NOMINAL


@pytest.mark.parametrize("yaw", [0.0, np.pi / 2, -2.5])
def test_geofence_flies_back_inside_whatever_the_heading(yaw):
    flight = Flight(position=(5.4, 2.0, 1.5), yaw=yaw)  # 0.4 m beyond x max, over the 0.3 m margin
    decision = flight.run(0.1)
    assert decision.mode == Mode.GEOFENCE and decision.action == Action.COMMAND
    forward, left, up, turn = decision.command
    # the command in the world frame points to -x (back inside), within the limit
    world = np.array([np.cos(yaw) * forward - np.sin(yaw) * left, np.sin(yaw) * forward + np.cos(yaw) * left])
    assert world[0] < -0.1 and abs(world[1]) < 1e-9 and up == 0.0 and turn == 0.0
    assert max(abs(forward), abs(left)) <= CONFIG.return_limit + 1e-12
    flight.position[0] = 5.1  # inside the margin, not yet inside the bounds: still returning
    assert flight.run(0.1).mode == Mode.GEOFENCE
    flight.position[0] = 4.9
    assert flight.run(0.1).mode == Mode.NOMINAL


def test_within_the_margin_is_not_a_breach():
    flight = Flight(position=(5.2, -0.2, 2.7))
    assert flight.run(0.5).mode == Mode.NOMINAL


def test_geofence_brings_a_low_drone_up():
    flight = Flight(position=(2.5, 2.0, 0.1))
    decision = flight.run(0.1)
    assert decision.mode == Mode.GEOFENCE and decision.command[2] > 0


def test_config_is_read_strictly():
    assert GuardConfig.from_dict({"min_battery": 20}).min_battery == 20.0
    with pytest.raises(settings.ConfigError, match="min_batery"):
        GuardConfig.from_dict({"min_batery": 20})
    with pytest.raises(settings.ConfigError, match="foreign_commands"):
        GuardConfig(foreign_commands="shoot")
    with pytest.raises(settings.ConfigError, match="command_timeout"):
        GuardConfig(command_timeout=float("nan"))
    with pytest.raises(settings.ConfigError, match="return_limit"):
        GuardConfig(return_limit=1.5)


def test_silence_counts_from_take_off():
    flight = Flight()
    flight.state, flight.commands = int(DroneState.LANDED), False
    flight.run(5.0)
    flight.state = FLYING  # the commander's first command comes a moment after the drone hovers
    assert flight.run(0.5).mode == Mode.NOMINAL
    assert flight.run(1.0).mode == Mode.COMMAND_SILENT


def test_flying_back_inside_lasts_through_a_lost_position():
    flight = Flight(position=(2.5, 2.0, 3.1))  # above the 2.5 m bounds by more than the margin
    assert flight.run(0.1).mode == Mode.GEOFENCE
    flight.position[2] = 2.7  # back within the margin, not yet inside
    flight.std, flight.landmarks = 0.8, False
    assert flight.run(6.0).mode == Mode.POSITION_LOST
    flight.std = 0.1
    assert flight.run(0.1).mode == Mode.GEOFENCE  # still outside the bounds: flying back goes on
    flight.position[2] = 2.4
    assert flight.run(0.1).mode == Mode.NOMINAL
