#!/usr/bin/env python3
"""rostest: server_waypoint flies the simulated drone; every terminal state of a goal is exercised."""
import math
import unittest

import actionlib
import rospy
import rostest
from actionlib import CommState
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import Transform, Twist, Vector3
from nav_msgs.msg import Odometry
from trajectory_msgs.msg import MultiDOFJointTrajectoryPoint

from dron_path.ardrone import DroneState
from dron_path.control.outcome import GoalOutcome
from dron_path.msg import MultiDofFollowJointTrajectoryAction, MultiDofFollowJointTrajectoryGoal, Navdata
from dron_path.msg import MultiDofFollowJointTrajectoryResult as Result
from dron_path.ros.waypoint import outcome_of

TOLERANCE = 0.2


class Relay:
    """Ground truth republished as the server's odometry, until ``silent`` is set."""

    def __init__(self):
        self.silent = False
        self.latest = None
        self.pub = rospy.Publisher("/test/odometry", Odometry, queue_size=1)
        rospy.Subscriber("/ground_truth/state", Odometry, self._relay, queue_size=1)

    def _relay(self, odometry):
        self.latest = odometry
        if not self.silent:
            self.pub.publish(odometry)

    def position(self):
        p = self.latest.pose.pose.position
        return p.x, p.y, p.z

    def speed(self):
        v = self.latest.twist.twist.linear
        return math.hypot(v.x, v.y)


def goal(*poses, frame="world", time_from_start=0.0, quaternion=None):
    """A goal through (x, y, z, yaw) poses."""
    message = MultiDofFollowJointTrajectoryGoal()
    message.trajectory.header.frame_id = frame
    message.trajectory.joint_names = ["ardrone_base_link"]
    for x, y, z, yaw in poses:
        transform = Transform()
        transform.translation.x, transform.translation.y, transform.translation.z = x, y, z
        q = transform.rotation
        q.x, q.y, q.z, q.w = quaternion or (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
        point = MultiDOFJointTrajectoryPoint(transforms=[transform])
        point.time_from_start = rospy.Duration(time_from_start)
        message.trajectory.points.append(point)
    return message


class ServerWaypointTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.relay = Relay()
        cls.client = actionlib.SimpleActionClient("server_waypoint", MultiDofFollowJointTrajectoryAction)
        assert cls.client.wait_for_server(rospy.Duration(60)), "no server_waypoint"
        rospy.wait_for_message("/ground_truth/state", Odometry, timeout=30)

    def run_goal(self, message, timeout=200.0, feedback=None):
        self.client.send_goal(message, feedback_cb=feedback)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)), "no result in time")
        return self.client.get_state(), self.client.get_result(), self.client.get_goal_status_text()

    def assert_at(self, x, y, z):
        px, py, pz = self.relay.position()
        self.assertLess(math.dist((px, py, pz), (x, y, z)), TOLERANCE + 0.05, f"at {px:.2f} {py:.2f} {pz:.2f}")

    def outcome(self, state, result, text):
        return outcome_of(state, None if result is None else result.error_code, text)[0]

    def hover_at(self, pose):
        """Each test sets up its own flight: a goal to ``pose`` (taking off first if landed)."""
        state, result, text = self.run_goal(goal(pose))
        self.assertEqual(self.outcome(state, result, text), GoalOutcome.SUCCEEDED, text)

    def test_invalid_goals_are_refused_and_the_drone_does_not_move(self):
        before, state_before = self.relay.position(), self.navdata_state()
        cases = {"outside": goal((9.0, 2.0, 1.0, 0.0)), "nan": goal((math.nan, 2.0, 1.0, 0.0)),
                 "quaternion": goal((2.0, 2.0, 1.0, 0.0), quaternion=(0.0, 0.0, 0.0, 2.0)),
                 "frame": goal((2.0, 2.0, 1.0, 0.0), frame="mars"), "empty": goal()}
        for name, message in cases.items():
            state, result, text = self.run_goal(message, timeout=30)
            self.assertEqual(state, GoalStatus.ABORTED, name)
            self.assertEqual(result.error_code, Result.INVALID_GOAL, name)
            self.assertEqual(self.outcome(state, result, text), GoalOutcome.INVALID_GOAL, name)
            self.assertIn("invalid goal", text, name)
        self.assertEqual(self.navdata_state(), state_before)  # a landed drone did not take off
        self.assertLess(math.dist(before, self.relay.position()), 0.05)

    def navdata_state(self):
        return DroneState(rospy.wait_for_message("/ardrone/navdata", Navdata, timeout=10).state)

    def test_takeoff_and_a_3_m_goal_along_x(self):
        self.hover_at((1.0, 2.0, 1.0, 0.0))
        self.assert_at(1.0, 2.0, 1.0)
        state, result, _ = self.run_goal(goal((4.0, 2.0, 1.0, 0.0)))
        self.assertEqual((state, result.error_code), (GoalStatus.SUCCEEDED, Result.SUCCESSFUL))
        self.assert_at(4.0, 2.0, 1.0)

    def test_a_multi_pose_trajectory_in_the_odom_frame(self):
        self.hover_at((3.0, 2.0, 1.0, 0.0))
        seen = []
        # odom is the start pose (2.5, 0.5) turned 90 deg: odom (2, 1) is world (1.5, 2.5)
        message = goal((1.0, -1.0, 1.5, 0.0), (2.0, 1.0, 1.2, math.pi / 2), frame="odom")
        state, result, _ = self.run_goal(message, feedback=lambda f: seen.append(f))
        self.assertEqual((state, result.error_code), (GoalStatus.SUCCEEDED, Result.SUCCESSFUL))
        self.assert_at(1.5, 2.5, 1.2)
        self.assertTrue(seen and len(seen[-1].desired.transforms) == 1)

    def test_via_points_with_a_velocity_are_passed_through_without_stopping(self):
        self.hover_at((1.0, 2.0, 1.0, 0.0))
        message = goal((2.0, 2.0, 1.0, 0.0), (3.0, 2.0, 1.0, 0.0), (4.0, 2.0, 1.0, 0.0))
        for point in message.trajectory.points[:2]:  # the first two at 0.5 m/s along x; the last a stop
            point.velocities = [Twist(linear=Vector3(0.5, 0.0, 0.0))]
        speeds = []  # the drone's speed whenever the goal's desired point changes: at each pass

        def feedback(f):
            x = f.desired.transforms[0].translation.x
            if not speeds or speeds[-1][0] != x:
                speeds.append((x, self.relay.speed()))
        state, result, text = self.run_goal(message, feedback=feedback)
        self.assertEqual((state, result.error_code), (GoalStatus.SUCCEEDED, Result.SUCCESSFUL), text)
        self.assertIn("2 passed through", text)
        self.assert_at(4.0, 2.0, 1.0)
        self.assertEqual([x for x, _ in speeds], [2.0, 3.0, 4.0])
        self.assertGreater(min(v for _, v in speeds[1:]), 0.1, speeds)  # still moving at 2 m and 3 m
        # a velocity that is not finite is refused before anything moves
        bad = goal((2.0, 2.0, 1.0, 0.0), (3.0, 2.0, 1.0, 0.0))
        bad.trajectory.points[0].velocities = [Twist(linear=Vector3(math.nan, 0.0, 0.0))]
        state, result, text = self.run_goal(bad, timeout=30)
        self.assertEqual(result.error_code, Result.INVALID_GOAL, text)

    def test_preemption_hovers_where_it_is(self):
        self.hover_at((2.0, 2.0, 1.0, 0.0))
        self.client.send_goal(goal((4.0, 4.0, 2.0, 0.0)))
        rospy.sleep(3.0)
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertEqual(self.outcome(self.client.get_state(), self.client.get_result(),
                                      self.client.get_goal_status_text()), GoalOutcome.PREEMPTED)
        rospy.sleep(4.0)
        self.assertLess(self.relay.speed(), 0.15)

    def test_time_limit_aborts_with_goal_tolerance_violated(self):
        self.hover_at((4.0, 1.0, 1.0, 0.0))
        state, result, text = self.run_goal(goal((1.0, 4.0, 1.0, 0.0), time_from_start=1.0), timeout=60)
        self.assertEqual((state, result.error_code), (GoalStatus.ABORTED, Result.GOAL_TOLERANCE_VIOLATED))
        self.assertEqual(self.outcome(state, result, text), GoalOutcome.TIME_LIMIT)
        self.assertIn("time limit", text)

    def test_silent_odometry_hovers_and_aborts(self):
        self.hover_at((2.0, 2.0, 1.0, 0.0))
        self.client.send_goal(goal((1.0, 1.0, 1.0, 0.0)))
        rospy.sleep(1.0)
        self.relay.silent = True
        try:
            self.assertTrue(self.client.wait_for_result(rospy.Duration(30)))
            state, result = self.client.get_state(), self.client.get_result()
            self.assertEqual((state, result.error_code), (GoalStatus.ABORTED, Result.PATH_TOLERANCE_VIOLATED))
            self.assertEqual(self.outcome(state, result, self.client.get_goal_status_text()),
                             GoalOutcome.ODOMETRY_SILENT)  # told apart from a failed take-off
        finally:
            self.relay.silent = False

    def test_a_goal_right_after_a_gap_waits_for_the_estimate(self):
        # odometry silent for 1 s, then a goal, then the odometry back 0.1 s later: the goal is
        # flown (the silence counts from the goal's start), not aborted as odometry_silent at once
        self.hover_at((2.0, 2.0, 1.0, 0.0))
        self.relay.silent = True
        try:
            rospy.sleep(1.0)
            self.client.send_goal(goal((2.5, 2.0, 1.0, 0.0)))
            rospy.sleep(0.1)
        finally:
            self.relay.silent = False
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)))
        self.assertEqual(self.outcome(self.client.get_state(), self.client.get_result(),
                                      self.client.get_goal_status_text()), GoalOutcome.SUCCEEDED)

    def test_a_flood_of_goals_ends_every_one_and_the_drone_stays_in_bounds(self):
        # goals at 100 Hz from a low-level client, a fifth of them with an empty transform list or
        # a frame tf does not know: every one ends in a terminal state with its reason, the server
        # lives, and the drone stays inside the map's bounds
        self.hover_at((2.5, 2.5, 1.0, 0.0))
        client = actionlib.ActionClient("server_waypoint", MultiDofFollowJointTrajectoryAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30)))
        handles = []
        for k in range(100):
            message = goal((1.5 + (k % 5) * 0.5, 2.0 + (k % 3) * 0.5, 1.0, 0.0))
            if k % 10 == 3:
                message.trajectory.points[0].transforms = []
            elif k % 10 == 7:
                message.trajectory.header.frame_id = "nowhere"
            handles.append(client.send_goal(message))
            rospy.sleep(0.01)
            x, y, z = self.relay.position()
            self.assertTrue(0.0 <= x <= 5.0 and 0.0 <= y <= 5.0 and 0.0 <= z <= 3.0, (x, y, z))
        client.cancel_all_goals()
        deadline = rospy.get_time() + 60.0
        while rospy.get_time() < deadline and any(h.get_comm_state() != CommState.DONE for h in handles):
            rospy.sleep(0.1)
        terminal = {GoalStatus.SUCCEEDED, GoalStatus.ABORTED, GoalStatus.PREEMPTED, GoalStatus.RECALLED,
                    GoalStatus.REJECTED}
        states = [h.get_terminal_state() for h in handles]
        self.assertTrue(all(state in terminal for state in states), states)
        for k in (3, 7, 13, 17):
            self.assertIn(states[k], (GoalStatus.ABORTED, GoalStatus.RECALLED, GoalStatus.PREEMPTED), k)
        self.hover_at((2.5, 2.5, 1.0, 0.0))  # the server still flies


if __name__ == "__main__":
    rospy.init_node("server_waypoint_test")
    rostest.rosrun("dron_path", "server_waypoint", ServerWaypointTest)
