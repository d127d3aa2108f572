#!/usr/bin/env python3
"""rostest: the tracker's pose of a 0.2 m code and qr_marker's fix, the model sized from the map."""
import sys
import unittest
from pathlib import Path

import numpy as np
import rospy
import rostest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from visp_auto_tracker_test import TrackerRig  # noqa: E402  (its rendering and topic helpers)


class CodeSizeTest(TrackerRig, unittest.TestCase):
    MAP = ""  # set from the launch's parameter before the test runs

    def test_a_small_code_gives_its_true_pose_and_fix(self):
        markers = {marker.payload: marker for marker in self.sim.map.qr_markers}
        self.assertEqual({m.size for m in markers.values()}, {0.2})
        for marker in self.sim.map.qr_markers[5:8]:
            stamp = self.show([marker.position[0] + 0.03, marker.position[1] - 0.02, 0.7], 0.2)
            pose, fix = self.pose.after(stamp), self.landmark.after(self.shown_from)
            self.assertIsNotNone(pose, marker.payload)
            self.assertIsNotNone(fix, marker.payload)
            t_expected, _ = self.expected(markers[self.message.after(stamp).data])
            p, f = pose.pose.position, fix.pose.pose.position
            self.assertLess(np.linalg.norm(np.array([p.x, p.y, p.z]) - t_expected), 0.02, marker.payload)
            self.assertLess(np.linalg.norm(np.array([f.x, f.y, f.z]) - self.sim.truth().position), 0.03, marker.payload)


if __name__ == "__main__":
    rospy.init_node("tracker_code_size")
    CodeSizeTest.MAP = rospy.get_param("/tracker_code_size/map")
    rostest.rosrun("dron_path", "tracker_code_size", CodeSizeTest)
