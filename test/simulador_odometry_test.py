#!/usr/bin/env python3
"""rostest: /ardrone/odometry from navdata follows the ground truth's displacement in flight."""
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty

from dron_path.msg import Navdata


class SimuladorOdometryTest(unittest.TestCase):
    def test_dead_reckoning_follows_a_flight_and_ignores_bad_navdata(self):
        latest = {}
        rospy.Subscriber("/ardrone/odometry", Odometry, lambda m: latest.update(odom=m), queue_size=1)
        rospy.Subscriber("/ground_truth/state", Odometry, lambda m: latest.update(truth=m), queue_size=1)
        rospy.Subscriber("/ardrone/navdata", Navdata, lambda m: latest.update(state=m.state), queue_size=1)
        takeoff = rospy.Publisher("/ardrone/takeoff", Empty, queue_size=1)
        cmd_vel = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        bad = rospy.Publisher("/ardrone/navdata", Navdata, queue_size=1)
        rate = rospy.Rate(10)
        while latest.get("state") != 4 and not rospy.is_shutdown():  # hovering
            takeoff.publish(Empty())
            rate.sleep()
        start_odom, start_truth = latest["odom"].pose.pose.position, latest["truth"].pose.pose.position
        forward = Twist()
        forward.linear.x = 0.3
        for _ in range(30):  # 3 s forward: along +y in world, +x in odom (the start heading)
            cmd_vel.publish(forward)
            rate.sleep()
        cmd_vel.publish(Twist())
        rospy.sleep(2.0)
        nan = Navdata(vx=float("nan"), rotZ=0.0, altd=1000)
        nan.header.stamp = rospy.Time.now() + rospy.Duration(0.001)
        before = latest["odom"].pose.pose.position
        bad.publish(nan)
        rospy.sleep(0.3)
        after_bad = latest["odom"].pose.pose.position
        self.assertTrue(math.isfinite(after_bad.x) and abs(after_bad.x - before.x) < 0.1)
        odom, truth = latest["odom"].pose.pose.position, latest["truth"].pose.pose.position
        moved_odom = (odom.x - start_odom.x, odom.y - start_odom.y)
        moved_truth = (truth.y - start_truth.y, -(truth.x - start_truth.x))  # world -> odom: turned -90 deg
        self.assertGreater(moved_truth[0], 0.5)
        self.assertLess(math.dist(moved_odom, moved_truth), 0.15)
        self.assertAlmostEqual(odom.z, truth.z, delta=0.05)
        self.assertGreater(latest["odom"].pose.covariance[0], 0.0)


if __name__ == "__main__":
    rospy.init_node("simulador_odometry_test")
    rostest.rosrun("dron_path", "simulador_odometry", SimuladorOdometryTest)
