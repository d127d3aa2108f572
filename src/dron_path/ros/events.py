"""The mission's events on /mission_events (dron_path/MissionEvent): a node sends its decisions,
the optimizer records everyone's into its results folder (dron_path.mission.events).

A subscriber that connects late (the optimizer starts after flight_guard has decided its first
mode; a respawned optimizer) is sent every event the node has sent so far, to it alone, like a
latched topic that keeps its whole history; the recorder skips an event it already holds (one
published while the connection was being made comes both ways), so nothing is lost or doubled.
"""

import collections
import threading

import rospy

from dron_path.mission.events import Event
from dron_path.msg import MissionEvent
from dron_path.ros.publisher import Publisher

TOPIC = "/mission_events"
HISTORY = 1000  # events a node keeps for late subscribers (a mission sends tens)


class MissionEvents:
    """This node's decisions, published; ``record(Event)`` (the optimizer's events file) hears them too."""

    def __init__(self, source, record=None):
        self.source, self.record = source, record
        self.sent = collections.deque(maxlen=HISTORY)
        self.lock = threading.Lock()
        self.publisher = Publisher(TOPIC, MissionEvent, queue_size=50, subscriber_listener=_Replay(self))

    def send(self, kind, subject, reason):
        """Publish one decision (and record it) now."""
        event = Event(rospy.get_time(), self.source, kind, subject, reason)
        message = MissionEvent(source=self.source, kind=kind, subject=subject, reason=reason)
        message.header.stamp = rospy.Time.from_sec(event.time)
        with self.lock:
            self.sent.append(message)
        self.publisher.publish(message)
        if self.record is not None:
            self.record(event)

    def history(self):
        """The messages sent so far (the last HISTORY), oldest first."""
        with self.lock:
            return list(self.sent)


class _Replay(rospy.SubscribeListener):
    """Sends a new subscriber the events its node sent before it connected."""

    def __init__(self, events):
        self.events = events

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        for message in self.events.history():
            peer_publish(message)


def event_key(event):
    """What makes an Event the same one (its time at the events file's millisecond resolution)."""
    return f"{event.time:.3f}", event.source, event.kind, event.subject, event.reason


class EventRecorder:
    """A /mission_events callback: ``record(Event)`` once for every event another node than ``own``
    sends; ``held``: the Events already recorded (a resumed mission's events file), skipped when
    sent again."""

    def __init__(self, record, own, held=()):
        self.record, self.own = record, own
        self.keys = {event_key(event) for event in held}
        self.lock = threading.Lock()

    def __call__(self, message):
        if message.source == self.own:
            return
        event = Event(message.header.stamp.to_sec(), message.source, message.kind, message.subject,
                      message.reason)
        with self.lock:
            if event_key(event) in self.keys:
                return
            self.keys.add(event_key(event))
        self.record(event)


def record_others(record, own, held=()):
    """Subscribe an EventRecorder(record, own, held) to /mission_events."""
    return rospy.Subscriber(TOPIC, MissionEvent, EventRecorder(record, own, held), queue_size=50)
