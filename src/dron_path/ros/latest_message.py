"""The newest message of a topic, decoded only when it is read.

A node that keeps the last message of a fast topic (the 200 Hz IMU, the 100 Hz ground truth, the
EKF's 50 Hz estimate) and reads it far less often would otherwise deserialize every one: this keeps
the raw bytes (rospy.AnyMsg) and decodes the newest once, at the first read after it came.  The
stamp of a message whose first field is a std_msgs/Header is read from the bytes without decoding.
"""
import struct

import rospy

_STAMP = struct.Struct("<II")  # header.stamp's secs, nsecs, after header.seq (uint32)


def header_stamp(raw):
    """The header stamp [s] of a serialized message that starts with a std_msgs/Header; ValueError
    when the buffer is too short."""
    try:
        secs, nsecs = _STAMP.unpack_from(raw, 4)
    except struct.error as error:
        raise ValueError(f"no header in {len(raw)} bytes: {error}") from None
    return secs + nsecs * 1e-9


class LatestMessage:
    """The newest ``message_type`` on ``topic`` (None before the first); ``on_raw(raw bytes)`` is
    called on each arrival, in rospy's receiving thread.

    rospy gives all of a node's subscriptions to one topic the type of the first: do not use it on a
    topic the node also subscribes with a type (nor where a remapping can make two topics one).
    """

    def __init__(self, topic, message_type, on_raw=None):
        self.message_type = message_type
        self._raw = None
        self._decoded = (None, None)  # (the raw bytes it came from, the message)
        self._on_raw = on_raw
        self._subscriber = rospy.Subscriber(topic, rospy.AnyMsg, self._receive, queue_size=1)

    def _receive(self, message):
        self._raw = message._buff
        if self._on_raw is not None:
            self._on_raw(self._raw)

    @property
    def message(self):
        raw = self._raw  # one read: a message arriving meanwhile is decoded at the next read
        if raw is None:
            return None
        kept_raw, kept = self._decoded
        if kept_raw is not raw:
            kept = self.message_type().deserialize(raw)
            self._decoded = (raw, kept)
        return kept

    def close(self):
        self._subscriber.unregister()
