#!/usr/bin/env python3
"""rostest: points_acomulador's services and latched topics on the square map."""
import math
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float32
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from dron_path.srv import CheckPose, RecommendPose, SetSeen

NODE = "/points_acomulador"


def stamped(x, y, z, yaw, frame="world"):
    pose = PoseStamped()
    pose.header.frame_id = frame
    pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = x, y, z
    pose.pose.orientation.z, pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return pose


class PointsAcomuladorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        for name in ("check_pose", "recommend_pose", "reset", "set_seen"):
            rospy.wait_for_service(f"{NODE}/{name}", timeout=60)
        cls.check = rospy.ServiceProxy(f"{NODE}/check_pose", CheckPose)
        cls.recommend = rospy.ServiceProxy(f"{NODE}/recommend_pose", RecommendPose)
        cls.reset = rospy.ServiceProxy(f"{NODE}/reset", Trigger)
        cls.set_seen = rospy.ServiceProxy(f"{NODE}/set_seen", SetSeen)

    def setUp(self):
        self.assertTrue(self.reset().success)

    def coverage(self):
        return rospy.wait_for_message(f"{NODE}/coverage", Float32, timeout=10).data

    def test_check_pose_marks_new_points_once(self):
        first = self.check(stamped(4.07, 2.98, 1.85, 4.71))
        self.assertAlmostEqual(first.coverage, 0.0338, delta=0.002)  # Figure 5.6's first pose
        self.assertEqual(first.seen_points, first.new_points)
        again = self.check(stamped(4.07, 2.98, 1.85, 4.71))
        self.assertEqual(again.new_points, 0)
        self.assertAlmostEqual(self.coverage(), first.coverage, places=5)

    def test_the_mirror_is_restored_from_the_missions_seen_set(self):
        seen = np.zeros(10000, dtype=np.uint8)
        seen[::4] = 1
        answer = self.set_seen(seen=seen.tobytes())
        self.assertTrue(answer.success, answer.message)
        self.assertEqual(answer.seen_points, 2500)
        self.assertAlmostEqual(self.coverage(), 0.25, places=5)
        marked = self.check(stamped(4.07, 2.98, 1.85, 4.71))  # marks on top of the restored set
        self.assertEqual(marked.seen_points, 2500 + marked.new_points)
        self.assertGreater(marked.new_points, 0)

    def test_a_seen_set_of_the_wrong_length_changes_nothing(self):
        before = self.check(stamped(4.07, 2.98, 1.85, 4.71)).seen_points
        answer = self.set_seen(seen=bytes(9999))
        self.assertFalse(answer.success)
        self.assertIn("9999 seen flags", answer.message)
        self.assertEqual(answer.seen_points, before)

    def test_cloud_is_coloured_by_seen(self):
        self.check(stamped(2.5, 2.0, 1.5, 3 * math.pi / 2))
        cloud = rospy.wait_for_message(f"{NODE}/cloud", PointCloud2, timeout=10)
        self.assertEqual(cloud.width, 10000)
        self.assertEqual(cloud.header.frame_id, "world")
        rows = np.frombuffer(cloud.data, dtype=np.float32).reshape(-1, 4)
        colours = rows[:, 3].view(np.uint32)
        self.assertEqual(len(np.unique(colours)), 2)
        self.assertGreater(np.count_nonzero(colours == colours.max()), 9000)  # red (unseen) dominates

    def test_markers_show_walls_poses_and_cone(self):
        self.check(stamped(2.5, 2.0, 1.5, 3 * math.pi / 2))
        markers = rospy.wait_for_message(f"{NODE}/markers", MarkerArray, timeout=10).markers
        namespaces = {m.ns for m in markers}
        self.assertEqual(namespaces, {"walls", "checked_poses", "sonar_cone"})
        cone = next(m for m in markers if m.ns == "sonar_cone")
        self.assertGreater(len(cone.points), 0)

    def test_recommend_pose_faces_unseen_points(self):
        answer = self.recommend()
        self.assertTrue(answer.found)
        self.assertGreater(answer.new_points, 0)
        self.assertEqual(answer.pose.header.frame_id, "world")
        self.assertEqual(self.coverage(), 0.0)  # recommending marks nothing
        marked = self.check(answer.pose)
        self.assertEqual(marked.new_points, answer.new_points)

    def test_bad_poses_are_refused_and_change_nothing(self):
        self.check(stamped(4.07, 2.98, 1.85, 4.71))
        before = self.coverage()
        bad = {
            "non-finite": stamped(float("nan"), 2.0, 1.0, 0.0),
            "not a unit quaternion": stamped(2.0, 2.0, 1.0, 0.0),
            "frame 'odom'": stamped(2.0, 2.0, 1.0, 0.0, frame="odom"),
            "outside the map's bounds": stamped(7.0, 2.0, 1.0, 0.0),
        }
        bad["not a unit quaternion"].pose.orientation.w = 2.0
        for reason, pose in bad.items():
            with self.assertRaises(rospy.ServiceException) as raised:
                self.check(pose)
            self.assertIn(reason, str(raised.exception))
        self.assertEqual(self.coverage(), before)

    def test_reset_clears_coverage(self):
        self.check(stamped(4.07, 2.98, 1.85, 4.71))
        self.assertGreater(self.coverage(), 0.0)
        self.reset()
        self.assertEqual(self.coverage(), 0.0)


if __name__ == "__main__":
    rospy.init_node("points_acomulador_test")
    rostest.rosrun("dron_path", "points_acomulador_services", PointsAcomuladorTest)
