"""The mission's events as data: events.csv written and read back, the fault table's account made
from them, never from log lines (no roscore)."""
import pytest

from dron_path.mission.events import DONE, GUARDED, PLACED, RESTORED, WAITED, Event, EventsFile, account, read_events


def test_events_are_appended_and_read_back_in_order(tmp_path):
    file = EventsFile(tmp_path / "mission")
    events = [Event(1.5, "optimizer", WAITED, "server_waypoint", "waiting for server_waypoint"),
              Event(2.0, "flight_guard", GUARDED, "navdata_silent", "navdata silent for 0.6 s, as, commas"),
              Event(9.25, "optimizer", DONE, "done", "done")]
    for event in events:
        file.append(event)
    assert read_events(tmp_path / "mission") == events
    assert read_events(tmp_path / "nowhere") == []


def test_an_unknown_kind_is_refused():
    with pytest.raises(ValueError, match="event kind 'exploded' is not one of waited"):
        Event(0.0, "optimizer", "exploded", "", "")


def test_the_account_counts_waits_and_orders_the_guards_modes():
    events = [Event(0, "flight_guard", GUARDED, "nominal", ""), Event(1, "optimizer", WAITED, "a", ""),
              Event(2, "flight_guard", GUARDED, "navdata_silent", ""), Event(3, "flight_guard", GUARDED, "recovering", ""),
              Event(4, "optimizer", WAITED, "a", ""), Event(5, "flight_guard", GUARDED, "navdata_silent", ""),
              Event(6, "optimizer", PLACED, "ekf_localization", ""), Event(7, "optimizer", RESTORED, "map", ""),
              Event(8, "flight_guard", GUARDED, "reset", "")]
    assert account(events, respawns=1) == ("respawned x1, EKF placed at the last estimate, optimizer waited x2, "
                                           "seen set restored, flight_guard navdata_silent, recovering")
    assert account([], respawned=False) == "not respawned"
    assert account([]) == "-"
