"""The newest message of a topic, decoded only when it is read.

A node that keeps the last message of a fast topic (the 200 Hz IMU, the 100 Hz ground truth, the
EKF's 50 Hz estimate) and reads it far less often would otherwise deserialize every one: this keeps
the raw bytes (rospy.AnyMsg) and decodes the newest once, at the first read after it came.  The
stamp of a message whose first field is a std_msgs/Header is read from the bytes without decoding.
"""
import struct
import threading
from collections import deque

import rospy

from dron_path.localization.estimate_history import nearest_index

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


class RecentMessages(LatestMessage):
    """LatestMessage that also keeps the raw bytes of the last ``span`` seconds (by header stamp), so
    that the message nearest a stamp can be read: the IMU's attitude when a camera image was taken,
    not when its fix came out of the tracker, which at 2.5 m up is up to 0.7 s later."""

    def __init__(self, topic, message_type, span):
        if not span > 0:
            raise ValueError(f"span must be positive [s], got {span}")
        self.span = float(span)
        self._stamps, self._raws = deque(), deque()
        self._lock = threading.Lock()  # read from the node's other callbacks' threads
        super().__init__(topic, message_type)

    def _receive(self, message):
        raw = message._buff
        try:
            stamp = header_stamp(raw)
        except ValueError:
            return
        with self._lock:
            if self._stamps and stamp < self._stamps[-1]:  # a restarted clock: start again
                self._stamps.clear()
                self._raws.clear()
            self._stamps.append(stamp)
            self._raws.append(raw)
            while self._stamps[0] < stamp - self.span:
                self._stamps.popleft()
                self._raws.popleft()
        super()._receive(message)

    def at(self, stamp, tolerance):
        """The message whose stamp is nearest ``stamp`` [s] when within ``tolerance`` [s] of it
        (decoded now), else None."""
        with self._lock:
            nearest = nearest_index(self._stamps, stamp, tolerance)
            if nearest is None:
                return None
            raw = self._raws[nearest]
        return self.message_type().deserialize(raw)
