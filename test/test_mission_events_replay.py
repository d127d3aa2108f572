"""/mission_events loses nothing to a late subscriber and doubles nothing: a new subscriber is sent
a node's earlier events, and the recorder skips what it already holds."""
from types import SimpleNamespace

import rospy

from dron_path.mission.events import GUARDED, Event
from dron_path.msg import MissionEvent
from dron_path.ros.events import EventRecorder, _Replay


def message(time, source="flight_guard", kind=GUARDED, subject="nominal"):
    event = MissionEvent(source=source, kind=kind, subject=subject, reason=subject)
    event.header.stamp = rospy.Time.from_sec(time)
    return event


def test_a_late_subscriber_is_sent_every_earlier_event_alone():
    sent = [message(1.0), message(2.5, subject="navdata_silent")]
    to_all, to_peer = [], []
    _Replay(SimpleNamespace(history=lambda: list(sent))).peer_subscribe("/mission_events", to_all.append,
                                                                         to_peer.append)
    assert to_peer == sent and to_all == []


def test_the_recorder_keeps_each_event_once_and_skips_its_own_and_the_held():
    recorded = []
    held = [Event(1.0, "flight_guard", GUARDED, "nominal", "nominal")]  # a resumed mission's file
    recorder = EventRecorder(recorded.append, "optimizer", held)
    for event in (message(1.0), message(2.5, subject="navdata_silent"),  # replayed, then live too
                  message(2.5, subject="navdata_silent"), message(3.0, source="optimizer")):
        recorder(event)
    assert [(e.time, e.source, e.subject) for e in recorded] == [(2.5, "flight_guard", "navdata_silent")]

