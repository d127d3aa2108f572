"""server_waypoint (§3.6, §4.2.4): the actionlib waypoint server flying the drone with four PIDs.

Action ``server_waypoint`` (dron_path/MultiDofFollowJointTrajectory): one pose or a list of poses
(trajectory points, first transform each) in any frame tf2 can bring into ~frame_id.  Each point is
reached and settled at, in turn, except an intermediate point whose first velocity (a Twist in
the trajectory's frame) has a non-zero linear part: that point is passed through at that speed
[m/s] (capped by velocity_stage/max_speed) without stopping, as a joint trajectory's via points are
(tolerances/pass_radius, pass_yaw).  The last point is always reached and settled at.  Follows
odometry/filtered (nav_msgs/Odometry; twist in the child frame, REP 105) and drives /cmd_vel,
/ardrone/takeoff and /ardrone/land through ardrone_tutorials' drone controller.
Parameters (config/pid.yaml): ~pid, ~tolerances, ~velocity_stage, ~rate, ~command_period,
~time_limit, ~odometry_timeout, ~auto_takeoff, ~takeoff_timeout, read strictly over the file; ~ardrone
(config/ardrone.yaml: the drone's limits and drag); ~map (its bounds limit the
goals) and ~frame_id (config/nodes.yaml).
Outcomes (dron_path.control.outcome.GoalOutcome; the status text starts with the code, then the
reason; dron_path.ros.waypoint maps them to actionlib's state and the result's error_code):
succeeded (SUCCESSFUL); invalid_goal (INVALID_GOAL: empty, NaN, non-unit quaternion, unknown frame,
outside the map or inside an obstacle; the drone does not move); time_limit (GOAL_TOLERANCE_VIOLATED: not reached within
the time limit); odometry_silent and takeoff_failed (both PATH_TOLERANCE_VIOLATED); preempted.
Preempt and cancel hover the drone where it is.  While a goal is flown, ~velocity_setpoint
(geometry_msgs/Twist) carries the velocity each step asks for (forward, left, up [m/s] in the
drone's frame, the yaw rate [rad/s]): the EKF's control input when its use_control is on.
"""
import threading

import actionlib
import numpy as np
import rospy
from geometry_msgs.msg import Point, Pose, PoseStamped, Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty
from trajectory_msgs.msg import MultiDOFJointTrajectoryPoint

from dron_path import settings
from dron_path.ardrone import DroneState
from dron_path.control.drone_commands import DroneCommander
from dron_path.control.flight_phases import FlightTolerances, Phase, VelocityStage, WaypointFollower, gains_from_config
from dron_path.control.outcome import GoalOutcome
from dron_path.msg import MultiDofFollowJointTrajectoryAction, MultiDofFollowJointTrajectoryFeedback
from dron_path.poses import require_inside
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame, pose_of
from dron_path.ros.latest_message import LatestMessage
from dron_path.ros.messages import transform_msg
from dron_path.ros.navdata_state import NavdataState
from dron_path.ros.publisher import Publisher
from dron_path.ros.takeoff import take_off
from dron_path.ros.waypoint import end_goal
from dron_path.world.maps import load_map


class DroneController:
    """ardrone_tutorials' BasicDroneController: SetCommand, sent every command_period while flying."""

    def __init__(self, command_period):
        self.commander = DroneCommander()
        self.state_changed = threading.Condition()
        self.navdata = NavdataState(on_state=self._on_state)
        self.takeoff_pub = Publisher("ardrone/takeoff", Empty, queue_size=1)
        self.land_pub = Publisher("ardrone/land", Empty, queue_size=1)
        self.reset_pub = Publisher("ardrone/reset", Empty, queue_size=1)
        self.command_pub = Publisher("cmd_vel", Twist, queue_size=1)
        rospy.Timer(rospy.Duration(command_period), self._send_command)
        rospy.on_shutdown(self.send_land)

    def _on_state(self, state):
        with self.state_changed:
            self.commander.on_navdata(state)
            self.state_changed.notify_all()

    @property
    def status(self):
        return self.commander.status

    def set_command(self, roll=0.0, pitch=0.0, yaw_velocity=0.0, z_velocity=0.0):
        self.commander.set_command(roll, pitch, yaw_velocity, z_velocity)

    def hover(self):
        self.commander.set_command()

    def send_takeoff(self):
        if self.commander.may_take_off():
            self.takeoff_pub.publish(Empty())

    def send_land(self):
        self.land_pub.publish(Empty())

    def send_emergency(self):
        self.reset_pub.publish(Empty())

    def _send_command(self, _event):
        command = self.commander.command_to_send()
        if command is not None:
            twist = Twist()
            twist.linear.x, twist.linear.y, twist.linear.z = command.forward, command.left, command.up
            twist.angular.z = command.yaw
            self.command_pub.publish(twist)


# config/pid.yaml's keys, ~ardrone (config/ardrone.yaml: the drone's limits and drag, shared with the bridge)
PARAMETERS = settings.Parameters("server_waypoint", files=[("pid.yaml", None)], nested=[("ardrone", "ardrone.yaml")])


class InvalidGoal(ValueError):
    pass


class ServerWaypoint:
    def __init__(self, config):
        # the velocity asked of the drone each step, for the EKF's control term (use_control)
        self.setpoint_pub = Publisher("~velocity_setpoint", Twist, queue_size=1)
        self.frame_id = config["frame_id"]
        room = load_map(config["map"])
        self.bounds, self.surfaces = room.bounds, room.surfaces
        self.gains = gains_from_config(config["pid"])
        self.tolerances = FlightTolerances.from_dict(config["tolerances"])
        self.stage = VelocityStage.from_dict(config["velocity_stage"], config["ardrone"])
        self.rate = config["rate"]
        self.time_limit = config["time_limit"]
        self.odometry_timeout = config["odometry_timeout"]
        self.auto_takeoff = config["auto_takeoff"]
        self.takeoff_timeout = config["takeoff_timeout"]
        self.controller = DroneController(config["command_period"])
        self.in_frame = PoseInFrame(self.frame_id)
        self.odometry = LatestMessage("odometry/filtered", Odometry)  # 50 Hz, read by the 30 Hz loop
        self.server = actionlib.SimpleActionServer("server_waypoint", MultiDofFollowJointTrajectoryAction,
                                                   execute_cb=self.execute, auto_start=False)
        self.server.start()
        rospy.loginfo("server_waypoint: ready, goals in %s within %s", self.frame_id, self.bounds[:3].tolist())

    # --- goals ---------------------------------------------------------------------------------
    def goal_poses(self, goal):
        """The goal's (x, y, z, yaw) poses in ~frame_id and each one's pass speed [m/s] (None: reach
        and settle); InvalidGoal with the reason otherwise."""
        trajectory = goal.trajectory
        if not trajectory.points:
            raise InvalidGoal("the trajectory has no points")
        poses, speeds = [], []
        for index, point in enumerate(trajectory.points):
            if not point.transforms:
                raise InvalidGoal(f"point {index} has no transform")
            transform = point.transforms[0]
            t, q = transform.translation, transform.rotation
            stamped = PoseStamped(pose=Pose(position=Point(t.x, t.y, t.z), orientation=q))
            stamped.header.frame_id = trajectory.header.frame_id
            try:
                pose_of(transform)  # NaN, |q| != 1, before any look-up
                pose = self.in_frame.stamped(stamped)
                require_inside(pose, self.bounds)
                if not self.surfaces.clear_of_obstacles(pose[None, :3])[0]:
                    raise ValueError(f"position {np.round(pose[:3], 3).tolist()} is inside an obstacle")
            except ValueError as error:  # FrameError too
                raise InvalidGoal(f"point {index}: {error}") from None
            poses.append(pose)
            speeds.append(None if index == len(trajectory.points) - 1 else self._pass_speed(index, point))
        return poses, speeds

    @staticmethod
    def _pass_speed(index, point):
        """[m/s] the speed to pass an intermediate point at (its first velocity's linear part), or
        None: no velocity given, or zero, reaches and settles at it."""
        if not point.velocities:
            return None
        v = point.velocities[0].linear
        speed = float(np.linalg.norm([v.x, v.y, v.z]))
        if not np.isfinite(speed):
            raise InvalidGoal(f"point {index}: its velocity is not finite")
        return speed if speed > 0 else None

    def _deadline(self, goal):
        last = goal.trajectory.points[-1].time_from_start
        limit = last.to_sec() if last.to_sec() > 0 else self.time_limit
        return rospy.get_time() + limit, limit

    # --- odometry ------------------------------------------------------------------------------
    def current(self):
        """(pose (x, y, z, yaw) in ~frame_id, world velocity [m/s], stamp [s]) or None if stale."""
        odometry = self.odometry.message
        if odometry is None or rospy.get_time() - odometry.header.stamp.to_sec() > self.odometry_timeout:
            return None
        try:
            pose = self.in_frame.odometry(odometry)
        except ValueError as error:  # FrameError too: no usable estimate is no estimate
            rospy.logwarn_throttle(5.0, f"server_waypoint: odometry unusable: {error}")
            return None
        # the twist is in the child frame: turn it by the heading into the world (level flight)
        v = odometry.twist.twist.linear
        c, s = np.cos(pose[3]), np.sin(pose[3])
        velocity = np.array([c * v.x - s * v.y, s * v.x + c * v.y, v.z])
        return pose, velocity, odometry.header.stamp.to_sec()

    def silent_for(self, since):
        """[s] how long the odometry has been silent, counted from ``since`` at the earliest: a goal
        that starts right after a gap waits up to odometry_timeout for a fresh estimate."""
        odometry = self.odometry.message
        stamp = -np.inf if odometry is None else odometry.header.stamp.to_sec()
        return rospy.get_time() - max(stamp, since)

    # --- execution -----------------------------------------------------------------------------
    def _finish(self, outcome, reason):
        self.controller.hover()
        text = end_goal(self.server, outcome, reason)
        (rospy.loginfo if outcome in (GoalOutcome.SUCCEEDED, GoalOutcome.PREEMPTED) else rospy.logwarn)(
            "server_waypoint: %s", text)

    def execute(self, goal):
        try:
            self._execute(goal)
        except rospy.ROSInterruptException:  # the node is shutting down under a sleep
            if self.server.is_active():
                try:
                    end_goal(self.server, GoalOutcome.PREEMPTED, "server_waypoint shut down during the goal")
                except rospy.ROSException:
                    pass  # its topics are already closed

    def _execute(self, goal):
        try:
            poses, speeds = self.goal_poses(goal)
        except InvalidGoal as error:
            self._finish(GoalOutcome.INVALID_GOAL, f"invalid goal: {error}")
            return
        deadline, limit = self._deadline(goal)
        if self.controller.status in (DroneState.LANDED, None) and self.auto_takeoff:
            if not take_off(lambda: self.controller.status, self.controller.send_takeoff, self.takeoff_timeout,
                            stop=self.server.is_preempt_requested):
                self._finish(GoalOutcome.TAKEOFF_FAILED, f"the drone did not take off within {self.takeoff_timeout:g} s")
                return
        started = rospy.get_time()
        follower = WaypointFollower(self.gains, self.tolerances, self.stage)
        feedback = MultiDofFollowJointTrajectoryFeedback(joint_names=list(goal.trajectory.joint_names))
        rate = rospy.Rate(self.rate)
        for index, (target, speed) in enumerate(zip(poses, speeds)):
            follower.set_target(target, speed)
            while True:
                if self.server.is_preempt_requested() or rospy.is_shutdown():
                    self._finish(GoalOutcome.PREEMPTED, f"preempted on the way to pose {index}; hovering")
                    return
                if rospy.get_time() > deadline:
                    self._finish(GoalOutcome.TIME_LIMIT, f"pose {index} not reached within the time limit of {limit:g} s")
                    return
                state = self.current()
                if state is None:
                    if self.silent_for(started) > self.odometry_timeout:
                        self._finish(GoalOutcome.ODOMETRY_SILENT, f"no odometry for {self.odometry_timeout:g} s; hovering")
                        return
                    self.controller.hover()  # stale, but not for odometry_timeout within this goal yet
                    rate.sleep()
                    continue
                pose, velocity, stamp = state
                control = follower.update(pose, velocity, stamp)
                self.controller.set_command(control.roll, control.pitch, control.yaw_velocity, control.z_velocity)
                self._publish_setpoint(control.setpoint)
                feedback.header.stamp = rospy.Time.now()
                feedback.desired = MultiDOFJointTrajectoryPoint(transforms=[transform_msg(target)])
                feedback.actual = MultiDOFJointTrajectoryPoint(transforms=[transform_msg(pose)])
                feedback.error = MultiDOFJointTrajectoryPoint(transforms=[transform_msg(control.error)])
                self.server.publish_feedback(feedback)
                if control.phase in (Phase.ARRIVED, Phase.PASSED):
                    rospy.loginfo("server_waypoint: pose %d of %d %s %s", index + 1, len(poses),
                                  control.phase.value if speed else "reached", np.round(pose, 2).tolist())
                    break
                rate.sleep()
        passed = sum(speed is not None for speed in speeds)
        self._finish(GoalOutcome.SUCCEEDED, f"{len(poses)} pose(s) reached" if not passed
                     else f"{len(poses)} pose(s) flown, {passed} passed through, the last reached")

    def _publish_setpoint(self, setpoint):
        """~velocity_setpoint (geometry_msgs/Twist): forward, left, up [m/s] in the drone's frame and
        the yaw rate [rad/s], the velocity each step asks for (robot_localization's control input)."""
        twist = Twist()
        twist.linear.x, twist.linear.y, twist.linear.z = (float(v) for v in setpoint[:3])
        twist.angular.z = float(setpoint[3])
        self.setpoint_pub.publish(twist)


def main():
    node.run("server_waypoint", ServerWaypoint, PARAMETERS)
