#!/usr/bin/env python3
"""rostest: the final filtered position over robot_localization's test2.bag (its own tolerance)."""
import math
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry

EXPECTED = (1.0206, 3.4292, 0.7419)  # robot_localization's test_ekf_localization_node_bag2
TOLERANCE = 0.1383
BAG_END = 108.78                       # the bag's last stamp [s]


class EkfBag2Test(unittest.TestCase):
    def test_final_position_matches_robot_localization(self):
        last = {}
        rospy.Subscriber("/odometry/filtered", Odometry, lambda m: last.update(message=m), queue_size=50)
        # the bag's /clock stops at its last message: wait for it in sim time, then a wall second more
        end = rospy.Time.from_sec(BAG_END - 0.2)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            time.sleep(0.2)
        time.sleep(1.0)
        self.assertIn("message", last, "no odometry/filtered")
        p = last["message"].pose.pose.position
        distance = math.dist((p.x, p.y, p.z), EXPECTED)
        rospy.loginfo("ekf_bag2: final position %.4f %.4f %.4f, %.4f m from robot_localization's", p.x, p.y, p.z, distance)
        self.assertLess(distance, TOLERANCE)


if __name__ == "__main__":
    rospy.init_node("ekf_bag2_test")
    rostest.rosrun("dron_path", "ekf_bag2", EkfBag2Test)
