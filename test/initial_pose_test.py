#!/usr/bin/env python3
"""rostest: /initialpose moves world -> odom to the placed pose and the estimate with it."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry

from dron_path.poses import quaternion_from_yaw


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class InitialPoseTest(unittest.TestCase):
    def setUp(self):
        self.buffer = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.pub = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True)
        rospy.wait_for_service("/set_pose", timeout=30)

    def lookup(self, parent, child):
        return self.buffer.lookup_transform(parent, child, rospy.Time(0), rospy.Duration(5.0)).transform

    def test_the_placed_pose_moves_odom_and_the_estimate(self):
        start = self.lookup("world", "odom")  # the square's start pose
        self.assertAlmostEqual(start.translation.x, 2.5, places=6)
        placed = PoseWithCovarianceStamped()
        placed.header.frame_id = "world"
        placed.pose.pose.position.x, placed.pose.pose.position.y = 3.0, 2.0
        q = placed.pose.pose.orientation
        q.x, q.y, q.z, q.w = quaternion_from_yaw(1.0)
        placed.pose.covariance = [0.01 if i in (0, 7, 14, 35) else 0.0 for i in range(36)]
        self.pub.publish(placed)
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while rospy.Time.now() < deadline:
            odom = self.lookup("world", "odom")
            if abs(odom.translation.x - 3.0) < 1e-6:
                break
            rospy.sleep(0.1)
        self.assertAlmostEqual(odom.translation.y, 2.0, places=6)
        self.assertAlmostEqual(yaw_of(odom.rotation), 1.0, places=6)
        rospy.sleep(1.0)
        estimate = rospy.wait_for_message("/odometry/filtered", Odometry, timeout=10)
        p = estimate.pose.pose.position
        self.assertLess(math.hypot(p.x, p.y), 0.05, (p.x, p.y))   # at odom's origin
        self.assertLess(abs(yaw_of(estimate.pose.pose.orientation)), 0.05)
        drone = self.lookup("world", "ardrone_base_link")           # so in world, where it was placed
        self.assertLess(math.hypot(drone.translation.x - 3.0, drone.translation.y - 2.0), 0.05)

    def test_a_bad_pose_is_refused_and_changes_nothing(self):
        before = self.lookup("world", "odom")
        bad = PoseWithCovarianceStamped()
        bad.header.frame_id = "world"
        bad.pose.pose.position.x = float("nan")
        bad.pose.pose.orientation.w = 1.0
        rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True).publish(bad)
        rospy.sleep(1.0)
        after = self.lookup("world", "odom")
        self.assertAlmostEqual(before.translation.x, after.translation.x, places=9)
        self.assertAlmostEqual(before.translation.y, after.translation.y, places=9)


if __name__ == "__main__":
    rospy.init_node("initial_pose_test")
    rostest.rosrun("dron_path", "initial_pose", InitialPoseTest)
