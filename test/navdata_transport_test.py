#!/usr/bin/env python3
"""rostest: dron_path/Navdata published on a topic reaches an ardrone_autonomy/Navdata subscriber."""
import threading
import unittest

import rospy
import rostest

from dron_path.ardrone import DroneState
from dron_path.msg import Navdata


class ArdroneAutonomyNavdata(Navdata):
    """What an existing ardrone_autonomy node subscribes with: its type name, the same md5sum."""

    _type = "ardrone_autonomy/Navdata"
    _md5sum = "e1169f766234363125ac62c9a3f87eeb"


class NavdataTransportTest(unittest.TestCase):
    def test_ardrone_autonomy_subscriber_receives_navdata(self):
        received = threading.Event()
        got = {}

        def on_navdata(message):
            got["message"] = message
            received.set()

        rospy.Subscriber("/ardrone/navdata", ArdroneAutonomyNavdata, on_navdata)
        publisher = rospy.Publisher("/ardrone/navdata", Navdata, queue_size=1)
        sent = Navdata(state=DroneState.HOVERING, altd=1000, vx=250.0, rotZ=-90.0, tags_xc=[1, 2], tm=1.5e6)
        deadline = rospy.Time.now() + rospy.Duration(20)
        while not received.is_set() and rospy.Time.now() < deadline:
            publisher.publish(sent)
            received.wait(0.1)
        self.assertTrue(received.is_set(), "no navdata received in 20 s")
        message = got["message"]
        self.assertEqual((message.state, message.altd, message.vx, message.rotZ), (4, 1000, 250.0, -90.0))
        self.assertEqual(list(message.tags_xc), [1, 2])


if __name__ == "__main__":
    rospy.init_node("navdata_transport_test")
    rostest.rosrun("dron_path", "navdata_transport", NavdataTransportTest)
