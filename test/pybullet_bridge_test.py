#!/usr/bin/env python3
"""rostest: the simulated AR.Drone flies through ardrone_autonomy's topics and shows QR codes."""
import math
import threading
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from pyzbar import pyzbar
from sensor_msgs.msg import CameraInfo, Image, Imu, Range
from std_msgs.msg import Empty
from std_srvs.srv import Empty as EmptyService

from dron_path.ardrone import DroneState
from dron_path.msg import Navdata
from dron_path.srv import CamSelect
from dron_path.world.qr_markers import parse_payload

LANDED, FLYING, HOVERING = DroneState.LANDED, DroneState.FLYING, DroneState.HOVERING


class ArdroneAutonomyNavdata(Navdata):
    """An existing ardrone_autonomy subscriber's view: its type name, the same md5sum."""

    _type = "ardrone_autonomy/Navdata"
    _md5sum = "e1169f766234363125ac62c9a3f87eeb"


class Latest:
    """The last message on a topic, and a way to wait for one that satisfies a condition."""

    def __init__(self, topic, kind):
        self.message, self.condition = None, threading.Condition()
        self.subscriber = rospy.Subscriber(topic, kind, self._store, queue_size=1)

    def _store(self, message):
        with self.condition:
            self.message = message
            self.condition.notify_all()

    def wait_for(self, test=lambda m: True, timeout=30.0, what="a message"):
        deadline = rospy.get_time() + timeout
        with self.condition:
            while self.message is None or not test(self.message):
                if rospy.is_shutdown() or rospy.get_time() > deadline:
                    raise AssertionError(f"timed out ({timeout} s of sim time) waiting for {what}; last: "
                                         f"{None if self.message is None else str(self.message)[:300]}")
                self.condition.wait(0.1)
            return self.message


def twist(forward=0.0, left=0.0, up=0.0, yaw=0.0):
    command = Twist()
    command.linear.x, command.linear.y, command.linear.z, command.angular.z = forward, left, up, yaw
    return command


class BridgeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.navdata = Latest("/ardrone/navdata", ArdroneAutonomyNavdata)
        cls.truth = Latest("/ground_truth/state", Odometry)
        cls.cmd_vel = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        cls.takeoff = rospy.Publisher("/ardrone/takeoff", Empty, queue_size=1)
        cls.land = rospy.Publisher("/ardrone/land", Empty, queue_size=1)
        cls.navdata.wait_for(what="navdata")

    def send(self, command, seconds):
        """Publish a command at 20 Hz of sim time for ``seconds``."""
        rate, end = rospy.Rate(20), rospy.get_time() + seconds
        while rospy.get_time() < end and not rospy.is_shutdown():
            self.cmd_vel.publish(command)
            rate.sleep()

    def event(self, publisher, until, what):
        """Publish an Empty until navdata satisfies ``until``."""
        for _ in range(10):
            publisher.publish(Empty())
            try:
                return self.navdata.wait_for(until, timeout=1.0, what=what)
            except AssertionError:
                continue
        return self.navdata.wait_for(until, timeout=20.0, what=what)

    def landed(self):
        """Each case sets up its own flight state: landed ..."""
        if self.navdata.wait_for(what="navdata").state != LANDED:
            self.event(self.land, lambda m: m.state == LANDED, "landed")

    def hovering(self):
        """... or hovering at the take-off height (1 m)."""
        if self.navdata.wait_for(what="navdata").state not in (HOVERING, FLYING):
            self.event(self.takeoff, lambda m: m.state == HOVERING, "hover after takeoff")
        self.send(twist(), 1.0)
        self.navdata.wait_for(lambda m: m.state == HOVERING and abs(m.altd - 1000) < 150, what="hover near 1 m")

    def test_flight_through_the_driver_topics(self):
        self.landed()
        start = self.navdata.wait_for(what="navdata")
        self.assertEqual(start.state, LANDED)
        self.assertAlmostEqual(start.rotZ, 0.0, delta=2.0)       # the heading counts from the start pose
        self.event(self.takeoff, lambda m: m.state == HOVERING, "hover after takeoff")
        hover = self.navdata.wait_for(lambda m: abs(m.altd - 1000) < 100, what="altd near 1000 mm")
        self.assertEqual(hover.state, HOVERING)
        self.assertAlmostEqual(self.truth.wait_for().pose.pose.position.z, 1.0, delta=0.1)

        before = self.truth.wait_for().pose.pose.position
        self.send(twist(forward=0.3), 1.5)
        moving = self.navdata.wait_for(what="navdata")
        self.assertEqual(moving.state, FLYING)
        self.assertGreater(moving.vx, 100.0)                      # mm/s, forward
        after = self.truth.wait_for().pose.pose.position
        self.assertGreater(after.y - before.y, 0.2)               # the heading is +y
        self.assertLess(abs(after.x - before.x), 0.1)

        self.send(twist(), 3.0)                                   # all zero: hover, the drone stops
        heading = self.navdata.wait_for(what="navdata").rotZ
        self.send(twist(yaw=0.5), 1.0)
        turned = self.navdata.wait_for(what="navdata").rotZ
        self.assertGreater(turned - heading, 20.0)                # counter-clockwise, degrees

        # a NaN command is refused: the drone hovers
        self.send(twist(forward=math.nan), 1.0)
        self.assertEqual(self.navdata.wait_for(what="navdata").state, HOVERING)
        # takeoff while flying is ignored
        self.takeoff.publish(Empty())
        rospy.sleep(0.5)
        self.assertEqual(self.navdata.wait_for(what="navdata").state, HOVERING)

    def test_bottom_camera_shows_a_code_zbar_decodes(self):
        self.hovering()
        info = rospy.wait_for_message("/ardrone/bottom/camera_info", CameraInfo, timeout=30)
        self.assertEqual((info.width, info.height), (320, 240))
        self.assertEqual(info.header.frame_id, "ardrone_base_bottomcam")
        position = self.truth.wait_for().pose.pose.position
        image = rospy.wait_for_message("/ardrone/bottom/image_raw", Image, timeout=30)
        self.assertEqual(image.encoding, "rgb8")
        pixels = np.frombuffer(image.data, dtype=np.uint8).reshape(image.height, image.width, 3)
        codes = [parse_payload(code.data) for code in pyzbar.decode(pixels[:, :, 0])]
        self.assertTrue(codes, "no QR code decoded from the bottom camera")
        # every code in view lies within the camera's footprint around the drone
        for x, y, _ in codes:
            self.assertLess(math.hypot(x - position.x, y - position.y), 1.0)

    def test_camera_selection_services(self):
        rospy.wait_for_service("/ardrone/togglecam", timeout=30)
        select = rospy.ServiceProxy("/ardrone/setcamchannel", CamSelect)
        self.assertTrue(select(0).result)
        front = rospy.wait_for_message("/ardrone/image_raw", Image, timeout=30)
        self.assertEqual(front.header.frame_id, "ardrone_base_frontcam")
        self.assertEqual((front.width, front.height), (640, 360))
        rospy.ServiceProxy("/ardrone/togglecam", EmptyService)()
        bottom = Latest("/ardrone/image_raw", Image)
        bottom.wait_for(lambda m: m.header.frame_id == "ardrone_base_bottomcam", what="the bottom camera")
        self.assertFalse(select(7).result)                        # no such channel

    def test_sensors_and_frames(self):
        self.hovering()  # steady: the IMU reads gravity alone
        imu = rospy.wait_for_message("/ardrone/imu", Imu, timeout=30)
        self.assertAlmostEqual(imu.linear_acceleration.z, 9.8, delta=0.5)
        sonar = rospy.wait_for_message("/sonar_height", Range, timeout=30)
        self.assertEqual(sonar.radiation_type, Range.ULTRASOUND)
        self.assertAlmostEqual(sonar.range, self.truth.wait_for().pose.pose.position.z, delta=0.1)
        # the thesis's forward sonar: the coverage model's cone (30 degrees, 3 m); a reading is the
        # nearest surface within its range, or +inf (REP 117; test_simulator.py checks the distances)
        front = rospy.wait_for_message("/sonar_front", Range, timeout=30)
        self.assertEqual((front.radiation_type, front.header.frame_id), (Range.ULTRASOUND, "ardrone_base_link"))
        self.assertAlmostEqual(front.field_of_view, math.radians(30.0), places=6)
        self.assertAlmostEqual(front.min_range, 0.03, places=6)  # float32 on the wire
        self.assertAlmostEqual(front.max_range, 3.0, places=6)
        self.assertTrue(math.isinf(front.range) or 0.03 - 1e-6 <= front.range <= 3.0 + 1e-6, front.range)
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        transform = buffer.lookup_transform("ardrone_base_link", "ardrone_base_frontcam", rospy.Time(0),
                                            rospy.Duration(10))
        self.assertAlmostEqual(transform.transform.translation.x, 0.21)

    def test_land(self):
        self.hovering()
        self.event(self.land, lambda m: m.state == LANDED, "landed")
        self.assertLess(self.truth.wait_for().pose.pose.position.z, 0.02)


if __name__ == "__main__":
    rospy.init_node("pybullet_bridge_test")
    rostest.rosrun("dron_path", "pybullet_bridge", BridgeTest)
