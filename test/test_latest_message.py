"""LatestMessage: the newest message kept undecoded and decoded once when read; a header's stamp read
from the raw bytes as genpy would deserialize it."""
from io import BytesIO
from types import SimpleNamespace

import pytest
import rospy
from nav_msgs.msg import Odometry

from dron_path.ros import latest_message
from dron_path.ros.latest_message import LatestMessage, header_stamp


def serialized(message):
    buffer = BytesIO()
    message.serialize(buffer)
    return buffer.getvalue()


@pytest.mark.parametrize("secs, nsecs", [(0, 0), (12, 345_000_000), (1_797_309_542, 999_999_999)])
def test_header_stamp_matches_the_decoded_message(secs, nsecs):
    odometry = Odometry()
    odometry.header.seq, odometry.header.frame_id = 77, "world"
    odometry.header.stamp = rospy.Time(secs, nsecs)
    assert header_stamp(serialized(odometry)) == pytest.approx(odometry.header.stamp.to_sec(), abs=1e-9)


def test_a_buffer_without_a_header_is_refused():
    with pytest.raises(ValueError, match=r"no header in 6 bytes"):
        header_stamp(b"\x00" * 6)


def test_the_newest_message_is_decoded_once_when_read(monkeypatch):
    subscribed = {}
    monkeypatch.setattr(latest_message.rospy, "Subscriber",
                        lambda topic, kind, callback, queue_size: subscribed.update(callback=callback))
    arrivals = []
    latest = LatestMessage("odometry/filtered", Odometry, on_raw=arrivals.append)
    assert latest.message is None
    for x in (1.0, 2.0):
        odometry = Odometry()
        odometry.pose.pose.position.x = x
        subscribed["callback"](SimpleNamespace(_buff=serialized(odometry)))
    first = latest.message
    assert first.pose.pose.position.x == 2.0 and latest.message is first  # decoded once, the newest
    assert len(arrivals) == 2
