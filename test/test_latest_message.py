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


def test_recent_messages_give_the_one_nearest_a_stamp_within_the_tolerance(monkeypatch):
    subscribed = {}
    monkeypatch.setattr(latest_message.rospy, "Subscriber",
                        lambda topic, kind, callback, queue_size: subscribed.update(callback=callback))
    recent = latest_message.RecentMessages("ardrone/imu", Odometry, span=1.0)
    assert recent.at(5.0, 0.05) is None
    for step in range(40):  # 0.05 s apart: 0.0 .. 1.95 s; the span keeps the last second
        odometry = Odometry()
        odometry.header.stamp = rospy.Time.from_sec(0.05 * step)
        odometry.pose.pose.position.x = float(step)
        subscribed["callback"](SimpleNamespace(_buff=serialized(odometry)))
    assert recent.message.pose.pose.position.x == 39.0
    assert recent.at(1.5126, 0.02).pose.pose.position.x == 30.0     # nearest, either side
    assert recent.at(1.5374, 0.02).pose.pose.position.x == 31.0
    assert recent.at(0.5, 0.02) is None                              # older than the span: gone
    assert recent.at(2.5, 0.02) is None and recent.at(2.5, 1.0).pose.pose.position.x == 39.0
    odometry = Odometry()                                            # the clock restarted
    odometry.header.stamp = rospy.Time.from_sec(0.1)
    subscribed["callback"](SimpleNamespace(_buff=serialized(odometry)))
    assert recent.at(1.9, 0.1) is None and recent.at(0.1, 0.01).pose.pose.position.x == 0.0
    with pytest.raises(ValueError, match="span must be positive"):
        latest_message.RecentMessages("ardrone/imu", Odometry, span=0.0)
