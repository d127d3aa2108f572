#!/usr/bin/env python3
"""rostest: a second node's fixes on the EKF's landmark topic are refused, and it is named once."""
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log

from dron_path.ros.messages import odometry_msg

COVARIANCE = [0.01 if i in (0, 7, 14) else 0.0 for i in range(36)]


class SpoofTest(unittest.TestCase):
    def test_the_spoofers_fixes_are_refused_and_it_is_named_once(self):
        logs, diagnostics = [], []
        rospy.Subscriber("/rosout", Log, lambda m: logs.append(m.msg) if m.name == "/ekf" else None, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: diagnostics.append(m), queue_size=10)
        rospy.wait_for_message("/odometry/filtered", Odometry, timeout=60)
        spoof = rospy.Publisher("/fixes", Odometry, queue_size=10)
        stop = threading.Event()

        def send():
            while not stop.wait(0.02):  # 50 Hz, more often than the true fixes
                spoof.publish(odometry_msg(rospy.Time.now(), "spoof_odom", "spoof_base", (3.0, 2.0, 0.0),
                                           (0.0, 0.0, 0.0, 1.0), pose_covariance=COVARIANCE))
        sender = threading.Thread(target=send, daemon=True)
        sender.start()
        try:
            rospy.sleep(4.0)
            estimate = rospy.wait_for_message("/odometry/filtered", Odometry, timeout=10).pose.pose.position
        finally:
            stop.set()
            sender.join()
        self.assertAlmostEqual(estimate.x, 1.0, delta=0.05)
        self.assertAlmostEqual(estimate.y, 2.0, delta=0.05)
        named = [line for line in logs if "refusing the messages of" in line]
        self.assertEqual(len(named), 1, logs)
        self.assertIn(f"odom0 (/fixes): refusing the messages of {rospy.get_name()}: only /landmarks's", named[0])
        refused = [value for array in diagnostics for status in array.status for value in status.values
                   if value.key == "refused odom0 (another node)"]
        self.assertTrue(refused and int(refused[-1].value) > 50, refused)


if __name__ == "__main__":
    rospy.init_node("spoofer")
    rostest.rosrun("dron_path", "ekf_spoof", SpoofTest)
