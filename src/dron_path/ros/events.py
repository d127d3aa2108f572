"""The mission's events on /mission_events (dron_path/MissionEvent): a node sends its decisions,
the optimizer records everyone's into its results folder (dron_path.mission.events)."""

import rospy

from dron_path.mission.events import Event
from dron_path.msg import MissionEvent
from dron_path.ros.publisher import Publisher

TOPIC = "/mission_events"


class MissionEvents:
    """This node's decisions, published; ``record(Event)`` (the optimizer's events file) hears them too."""

    def __init__(self, source, record=None):
        self.source, self.record = source, record
        self.publisher = Publisher(TOPIC, MissionEvent, queue_size=50)

    def send(self, kind, subject, reason):
        """Publish one decision (and record it) now."""
        event = Event(rospy.get_time(), self.source, kind, subject, reason)
        message = MissionEvent(source=self.source, kind=kind, subject=subject, reason=reason)
        message.header.stamp = rospy.Time.from_sec(event.time)
        self.publisher.publish(message)
        if self.record is not None:
            self.record(event)


def record_others(record, own):
    """Call ``record(Event)`` for every event another node than ``own`` sends."""
    def receive(message):
        if message.source != own:
            record(Event(message.header.stamp.to_sec(), message.source, message.kind, message.subject,
                         message.reason))
    return rospy.Subscriber(TOPIC, MissionEvent, receive, queue_size=50)
