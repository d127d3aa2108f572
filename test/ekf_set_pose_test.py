#!/usr/bin/env python3
"""rostest: ekf_localization placed by set_pose (service and topic) and /initialpose; bad poses refused."""
import math
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from scipy.spatial.transform import Rotation

from dron_path.srv import SetPose


def placement(frame, x, y, z, yaw, q=None):
    message = PoseWithCovarianceStamped()
    message.header.frame_id = frame
    p, o = message.pose.pose.position, message.pose.pose.orientation
    p.x, p.y, p.z = x, y, z
    o.x, o.y, o.z, o.w = Rotation.from_euler("z", yaw).as_quat() if q is None else q
    message.pose.covariance = np.diag([0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-3]).ravel().tolist()
    return message


class SetPoseTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.latest = None
        rospy.Subscriber("odometry/filtered", Odometry, lambda m: setattr(cls, "latest", m), queue_size=1)
        cls.topic = rospy.Publisher("set_pose", PoseWithCovarianceStamped, queue_size=1, latch=True)
        cls.initialpose = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True)
        rospy.wait_for_service("set_pose", timeout=30)
        cls.service = rospy.ServiceProxy("set_pose", SetPose)

    def estimate_near(self, x, y, z, yaw, timeout=5.0):
        """Wait for odometry/filtered (in odom) at this pose; the last estimate when it does not come."""
        deadline = rospy.get_time() + timeout
        while rospy.get_time() < deadline:
            m = self.latest
            if m is not None:
                p, q = m.pose.pose.position, m.pose.pose.orientation
                heading = Rotation.from_quat([q.x, q.y, q.z, q.w]).as_euler("xyz")[2]
                if np.hypot(p.x - x, p.y - y) < 1e-3 and abs(p.z - z) < 1e-3 and \
                        abs(math.remainder(heading - yaw, 2 * math.pi)) < 1e-3:
                    return True
            rospy.sleep(0.05)
        return False

    def test_a_service_call_in_odom_places_the_filter(self):
        self.service(placement("odom", 1.0, -0.5, 1.2, 0.5))
        self.assertTrue(self.estimate_near(1.0, -0.5, 1.2, 0.5))
        self.assertEqual(self.latest.header.frame_id, "odom")

    def test_the_topic_and_initialpose_in_world_are_brought_into_odom(self):
        # world -> odom: (2.5, 0.5), turned 90 degrees; world (3.0, 2.5) is odom (2.0, -0.5)
        self.topic.publish(placement("world", 3.0, 2.5, 0.0, math.pi / 2))
        self.assertTrue(self.estimate_near(2.0, -0.5, 0.0, 0.0))
        self.initialpose.publish(placement("world", 2.5, 0.5, 0.0, math.pi))
        self.assertTrue(self.estimate_near(0.0, 0.0, 0.0, math.pi / 2))

    def test_bad_placements_are_refused_and_the_estimate_stays(self):
        self.service(placement("odom", 0.5, 0.5, 1.0, 0.0))
        self.assertTrue(self.estimate_near(0.5, 0.5, 1.0, 0.0))
        for bad, named in ((placement("odom", 0.0, 0.0, 1.0, 0.0, q=[0.0, 0.0, 0.0, 2.0]), "unit quaternion"),
                           (placement("mars", 0.0, 0.0, 1.0, 0.0), "mars"),
                           (placement("odom", float("nan"), 0.0, 1.0, 0.0), "finite")):
            with self.assertRaises(rospy.ServiceException) as refused:
                self.service(bad)
            self.assertIn(named, str(refused.exception))
        rospy.sleep(0.3)
        self.assertTrue(self.estimate_near(0.5, 0.5, 1.0, 0.0, timeout=1.0))


if __name__ == "__main__":
    rospy.init_node("ekf_set_pose_test")
    rostest.rosrun("dron_path", "ekf_set_pose", SetPoseTest)
