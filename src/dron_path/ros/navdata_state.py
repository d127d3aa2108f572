"""The drone's state and battery from /ardrone/navdata, without deserializing the rest of it.

Nodes that only need to know whether the drone is landed or flying (server_waypoint, the
optimizer) would otherwise build a 40-field Navdata 200 times a second.  The state and the
battery are the first fields after the header (msg/Navdata.msg, ardrone_autonomy's layout), so
they are read from the raw message.
"""
import struct

import rospy

_LENGTH = struct.Struct("<I")
_BATTERY_STATE = struct.Struct("<fI")
_FRAME_ID_AT = 12  # header: seq, stamp.secs, stamp.nsecs (uint32 each), then frame_id's length


def state_and_battery(raw):
    """(state, batteryPercent) from a serialized ardrone_autonomy/Navdata; ValueError when the
    buffer is too short to hold them."""
    try:
        (length,) = _LENGTH.unpack_from(raw, _FRAME_ID_AT)
        battery, state = _BATTERY_STATE.unpack_from(raw, _FRAME_ID_AT + 4 + length)
    except struct.error as error:
        raise ValueError(f"not a Navdata message ({len(raw)} bytes): {error}") from None
    return state, battery


class NavdataState:
    """The latest state (int, None before the first message) and battery [%] on ``topic``;
    ``on_state(state)`` is called with each message.  ``close()`` stops listening."""

    def __init__(self, topic="ardrone/navdata", on_state=None):
        self.state = self.battery = None
        self._on_state = on_state
        self._subscriber = rospy.Subscriber(topic, rospy.AnyMsg, self._receive, queue_size=1)

    def _receive(self, message):
        try:
            self.state, self.battery = state_and_battery(message._buff)
        except ValueError as error:
            rospy.logwarn_throttle(5.0, "%s: %s", self._subscriber.name, error)
            return
        if self._on_state is not None:
            self._on_state(self.state)

    def close(self):
        self._subscriber.unregister()
