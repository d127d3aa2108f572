#!/usr/bin/env python3
"""rostest: the optimizer covers a tenth of the square map through server_waypoint and lands."""
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Float32
from visualization_msgs.msg import MarkerArray

from dron_path.ardrone import DroneState
from dron_path.msg import Navdata

LANDED = DroneState.LANDED


class OptimizerTest(unittest.TestCase):
    def test_coverage_rises_and_the_drone_lands(self):
        coverage = {"value": 0.0}
        rospy.Subscriber("/points_acomulador/coverage", Float32, lambda m: coverage.update(value=m.data))
        states = []
        rospy.Subscriber("/ardrone/navdata", Navdata, lambda m: states.append(m.state), queue_size=1)
        poses = {}  # latched, kept as it comes: the optimizer is required, so its end shuts the launch down
        rospy.Subscriber("/optimizer/poses", MarkerArray, lambda m: poses.update(latest=m), queue_size=1)
        deadline = rospy.get_time() + 600.0  # sim seconds
        flew = False
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            flew = flew or any(s != LANDED for s in states[-5:])
            if coverage["value"] >= 0.1 and flew and states and states[-1] == LANDED and "latest" in poses:
                break
            time.sleep(0.2)  # wall time: rospy.sleep raises once that shutdown has begun
        self.assertGreaterEqual(coverage["value"], 0.1)
        self.assertTrue(flew, "the drone never took off")
        self.assertEqual(states[-1], LANDED)
        self.assertIn("latest", poses, "no /optimizer/poses")
        self.assertTrue(any(m.ns == "reached" for m in poses["latest"].markers))


if __name__ == "__main__":
    rospy.init_node("optimizer_test")
    rostest.rosrun("dron_path", "optimizer", OptimizerTest)
