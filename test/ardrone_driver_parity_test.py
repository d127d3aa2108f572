#!/usr/bin/env python3
"""rostest: the simulated drone in its ardrone_autonomy interface publishes and answers as the real
driver does (its odometry, odom frame, camera frames, services, tf_prefix and drone_frame_id)."""
import threading
import unittest

import numpy as np
import rosgraph
import rospy
import rosservice
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from tf2_msgs.msg import TFMessage

from dron_path.msg import Navdata
from dron_path.poses import quaternion_from_rpy
from dron_path.srv import CamSelect, FlightAnim, LedAnim, RecordEnable

# the md5s of ardrone_autonomy's own services (its srv/*.srv): a client built against the driver calls ours
DRIVER_MD5 = {"ardrone/setcamchannel": "bbeb5212f8ee1d6da7ff0d1169124280",
              "ardrone/setflightanimation": "b67c0059d7339761bcde13f61a58763f",
              "ardrone/setledanimation": "0447d1620f8ba70a5b1fc2d89e406549",
              "ardrone/setrecord": "29d58f387352c15c4e4f5763022ae875"}


class Recorder:
    """Every message on a topic with the node that sent it, while the test lives."""

    def __init__(self, topic, kind):
        self.messages, self.lock = [], threading.Lock()
        rospy.Subscriber(topic, kind, self._on, queue_size=500)

    def _on(self, message):
        with self.lock:
            self.messages.append((message._connection_header.get("callerid"), message))

    def wait(self, count, timeout=30.0):
        deadline = rospy.get_time() + timeout
        while len(self.messages) < count:
            if rospy.get_time() > deadline:
                raise AssertionError(f"{len(self.messages)} messages of {count} in {timeout} s")
            rospy.sleep(0.05)
        with self.lock:
            return list(self.messages)


class DriverParityTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.navdata = Recorder("/ardrone/navdata", Navdata)
        cls.odometry = Recorder("/ardrone/odometry", Odometry)
        cls.tf = Recorder("/tf", TFMessage)
        cls.tf_static = Recorder("/tf_static", TFMessage)
        rospy.wait_for_message("/ardrone/odometry", Odometry, timeout=60)

    def test_odometry_is_the_drivers(self):
        """Stamped as its navdata, in odom with child ardrone_base_link, z the altitude, the attitude
        navdata's, the body velocities navdata's, no covariance."""
        odometry = self.odometry.wait(50)[-20:]
        navdata = {message.header.stamp: message for _, message in self.navdata.wait(50)}
        paired = [(message, navdata[message.header.stamp]) for _, message in odometry
                  if message.header.stamp in navdata]
        self.assertGreater(len(paired), 10)
        for message, source in paired:
            self.assertEqual((message.header.frame_id, message.child_frame_id), ("odom", "ardrone_base_link"))
            self.assertAlmostEqual(message.pose.pose.position.z, source.altd / 1000.0, delta=1e-6)
            q = message.pose.pose.orientation
            expected = quaternion_from_rpy(*np.radians([source.rotX, source.rotY, source.rotZ]))
            self.assertLess(min(np.abs(np.array([q.x, q.y, q.z, q.w]) - s * expected).max() for s in (1, -1)), 1e-6)
            self.assertAlmostEqual(message.twist.twist.linear.x, source.vx / 1000.0, delta=1e-6)
            self.assertAlmostEqual(message.twist.twist.linear.y, source.vy / 1000.0, delta=1e-6)
            self.assertEqual(set(message.pose.covariance) | set(message.twist.covariance), {0.0})

    def test_odom_frame_is_broadcast_at_every_navdata(self):
        self.odometry.wait(20)
        edges = [(t.header.frame_id, t.child_frame_id, node, t.header.stamp)
                 for node, message in self.tf.wait(100) for t in message.transforms]
        body = [edge for edge in edges if edge[:2] == ("odom", "ardrone_base_link")]
        self.assertTrue(body and {edge[2] for edge in body} == {"/pybullet_bridge"}, body[:3])
        navdata_stamps = {message.header.stamp for _, message in self.navdata.wait(50)}
        self.assertTrue(navdata_stamps & {edge[3] for edge in body})  # stamped with its navdata

    def test_camera_frames_are_on_tf_not_static(self):
        deadline = rospy.get_time() + 10.0
        while rospy.get_time() < deadline:
            cameras = {(t.header.frame_id, t.child_frame_id) for node, message in self.tf.wait(1)
                       for t in message.transforms if node == "/pybullet_bridge"}
            if {("ardrone_base_link", "ardrone_base_frontcam"),
                    ("ardrone_base_link", "ardrone_base_bottomcam")} <= cameras:
                break
            rospy.sleep(0.2)
        else:
            self.fail(f"no camera frames on /tf: {cameras}")
        static = [node for node, _ in self.tf_static.messages if node == "/pybullet_bridge"]
        self.assertEqual(static, [])

    def test_services_have_the_drivers_types_and_answer_true(self):
        for name, md5 in DRIVER_MD5.items():
            rospy.wait_for_service(name, timeout=30)
            headers = rosservice.get_service_headers(f"/{name}", rosservice.get_service_uri(f"/{name}"))
            self.assertEqual(headers["md5sum"], md5, name)
        self.assertTrue(rospy.ServiceProxy("ardrone/setledanimation", LedAnim)(1, 4.0, 5).result)
        self.assertTrue(rospy.ServiceProxy("ardrone/setflightanimation", FlightAnim)(23, 0).result)
        self.assertTrue(rospy.ServiceProxy("ardrone/setrecord", RecordEnable)(True).result)
        self.assertTrue(rospy.ServiceProxy("ardrone/setrecord", RecordEnable)(False).result)
        select = rospy.ServiceProxy("ardrone/setcamchannel", CamSelect)
        self.assertTrue(select(3).result)  # the driver's modulo: 3 is the bottom camera
        image = rospy.wait_for_message("/ardrone/image_raw", Image, timeout=30)
        self.assertEqual(image.header.frame_id, "ardrone_base_bottomcam")

    def test_tf_prefix_found_up_the_namespace_and_drone_frame_id(self):
        navdata = rospy.wait_for_message("/prefixed/ardrone/navdata", Navdata, timeout=60)
        self.assertEqual(navdata.header.frame_id, "prefixed/quad_link")
        odometry = rospy.wait_for_message("/prefixed/ardrone/odometry", Odometry, timeout=30)
        # the driver's own quirk: the header's odom is not prefixed, its tf's is
        self.assertEqual((odometry.header.frame_id, odometry.child_frame_id), ("odom", "prefixed/quad_link"))
        deadline = rospy.get_time() + 10.0
        wanted = {("prefixed/odom", "prefixed/quad_link"), ("prefixed/quad_link", "prefixed/quad_bottomcam"),
                  ("prefixed/quad_link", "prefixed/quad_frontcam")}
        seen = set()
        while not wanted <= seen and rospy.get_time() < deadline:
            seen = {(t.header.frame_id, t.child_frame_id) for node, message in self.tf.wait(1)
                    for t in message.transforms if node == "/prefixed/pybullet_bridge"}
            rospy.sleep(0.2)
        self.assertLessEqual(wanted, seen)

    def test_one_publisher_each(self):
        published = dict(rosgraph.Master("/parity").getSystemState()[0])
        for topic in ("/ardrone/odometry", "/ardrone/navdata", "/prefixed/ardrone/odometry"):
            self.assertEqual(len(published[topic]), 1, (topic, published[topic]))


if __name__ == "__main__":
    rospy.init_node("ardrone_driver_parity_test")
    rostest.rosrun("dron_path", "ardrone_driver_parity", DriverParityTest)
