"""optimizer (§3.7, §4.3): each cycle plans the next pose, flies there, marks what the sonar saw.

Parameters: ~map, ~frame_id, ~results_dir (if set, the mission's cycles.csv, summary.csv and
coverage.png are written there), ~resume (a results folder: the mission goes on from its record),
~preflight (take off only once /preflight/passed is true: a real drone), in config/nodes.yaml;
~optimizer/method (any scipy method, greedy, setcover or sweep), ~optimizer/target (coverage fraction
to stop at) and ~optimizer/max_cycles, and the rest of config/coverage.yaml's sections (sonar,
optimizer, recommend, candidates, setcover, sweep, flight_margin, mission: the goal, take-off and
landing timeouts [s of ROS time], the fault timeouts [s of wall time]; sensing: at_pose, or
continuous: every sonar_front reading marks, from the estimate nearest its stamp within
stamp_tolerance, else dropped and counted in the summary), read strictly.  Uses the server_waypoint
action, points_acomulador/check_pose, odometry/filtered (the estimate the map is marked from),
sonar_front (continuous sensing), ground_truth/state (logged when present; the sonar's view is
also marked from it, the summary's coverage_truth),
ardrone/navdata (its state, listened to only while taking off and landing), ardrone/takeoff and
ardrone/land.  Goals are flown around the walls
(dron_path.planning.routes: an L's corner, an H's door) as a list of poses; a sweep's run is one
goal whose stations carry their pass speed as velocity (server_waypoint passes through them).
Publishes ~poses (MarkerArray: poses planned and reached, the path; with continuous sensing the
trace of the swept cone, its readings' axes) and ~plan (nav_msgs/Path: each
goal's route, its poses stamped with when the plan reaches them at the pass speed).  Lands and exits when done.
Faults (dron_path.ros.mission_watch): each cycle waits for its servers and a fresh estimate; a
restarted EKF is placed at the last estimate carried over the gap by the dead-reckoning
(ardrone/odometry; its set_pose service); the mission ends, its record
written with the reason, when a server stays away for server_timeout, simulated time stops or
flight_guard ends it (its status final: it is landing the drone).
"""

import threading
import time
from pathlib import Path

import actionlib
import numpy as np
import rospy
from actionlib import CommState
from geometry_msgs.msg import Point, Twist, Vector3
from nav_msgs.msg import Odometry
from nav_msgs.msg import Path as PathMsg
from sensor_msgs.msg import Range
from std_msgs.msg import Bool, ColorRGBA, Empty
from trajectory_msgs.msg import MultiDOFJointTrajectoryPoint
from visualization_msgs.msg import Marker, MarkerArray

from dron_path import settings
from dron_path.ardrone import DroneState
from dron_path.control.outcome import GoalOutcome
from dron_path.coverage.coverage import Coverage
from dron_path.localization.estimate_history import ReadingPoses
from dron_path.mission.events import DONE, GOAL, RESTORED, STOPPED, WAITED, EventsFile, read_events
from dron_path.mission.flown import BLIND, FlownMission, MissionError
from dron_path.mission.log import read_record, write_failed
from dron_path.msg import MultiDofFollowJointTrajectoryAction, MultiDofFollowJointTrajectoryGoal
from dron_path.planning.routes import pass_velocities
from dron_path.resources import source_commit
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame
from dron_path.ros.events import MissionEvents, record_others
from dron_path.ros.messages import pose_msg, pose_stamped, transform_msg
from dron_path.ros.mission_watch import SERVER_SILENCE, MissionWatch
from dron_path.ros.navdata_state import NavdataState
from dron_path.ros.publisher import Publisher
from dron_path.ros.takeoff import take_off
from dron_path.ros.waypoint import outcome_of
from dron_path.srv import CheckPose, SetSeen
from dron_path.world.maps import load_map

SECTIONS = ("sonar", "optimizer", "recommend", "candidates", "setcover", "sweep", "planner", "flight_margin", "mission",
            "sensing")
PARAMETERS = settings.Parameters("optimizer", files=[("coverage.yaml", SECTIONS)])
SWEPT_EVERY = 5  # the swept cone's trace draws one reading in this many (10 Hz: two a second)


class Optimizer:
    def __init__(self, params):
        config = {section: params[section] for section in SECTIONS}
        self.map = load_map(params["map"])
        self.method_name = config["optimizer"]["method"]
        self.target = config["optimizer"]["target"]
        self.max_cycles = config["optimizer"]["max_cycles"]
        self.frame_id = params["frame_id"]
        timeouts = config["mission"]
        self.goal_timeout, self.takeoff_timeout = timeouts["goal_timeout"], timeouts["takeoff_timeout"]
        self.land_timeout = timeouts["land_timeout"]
        self.results_dir = params["results_dir"]
        self.in_frame = PoseInFrame(self.frame_id)
        self.odometry = self.truth = None
        self.navdata = None  # the drone's state, listened to only while taking off and landing
        self.clock_offset = 0.0  # [s] added to ROS time in the log: a resumed mission's clock goes on
        self.stop_reason = None
        # what the mission decides, on /mission_events and (everyone's) in results_dir/events.csv
        record = EventsFile(self.results_dir).append if self.results_dir else None
        self.events = MissionEvents("optimizer", record)
        if record is not None:  # a resumed mission's file holds what the others sent before
            record_others(record, "optimizer", read_events(self.results_dir))
        # continuous sensing: every /sonar_front reading, paired with the estimate at its stamp
        sensing = config["sensing"]
        # and, simulated, with the ground truth at its stamp (the coverage the sonar truly saw), row by row
        self.readings = ReadingPoses(sensing["stamp_tolerance"]) if sensing["mode"] == "continuous" else None
        self.readings_truth = None  # the ground truth beside the poses _sensed took last
        self.readings_lock = threading.Lock()
        self.watch = MissionWatch(timeouts, on_estimate=self._on_estimate,
                                  on_clock_stopped=self._clock_stopped, on_guard_final=self._guard_ended,
                                  events=self.events)
        # continuous sensing pairs each reading with the estimate of its moment: keep every estimate
        # (a queue of one drops those that come while the planner holds the interpreter)
        rospy.Subscriber("odometry/filtered", Odometry, self.watch.estimate,
                         queue_size=1 if self.readings is None else 100)
        if self.readings is not None:
            rospy.Subscriber("sonar_front", Range, self._on_reading, queue_size=50)
        # typed, not a LatestMessage: a test flies on the ground truth as odometry/filtered, and rospy
        # gives one topic's subscriptions in a node one type (the first's)
        rospy.Subscriber("ground_truth/state", Odometry, self._on_truth, queue_size=1 if self.readings is None else 100)
        self.takeoff_pub = Publisher("ardrone/takeoff", Empty, queue_size=1)
        self.land_pub = Publisher("ardrone/land", Empty, queue_size=1)
        self.poses_pub = Publisher("~poses", MarkerArray, queue_size=1, latch=True)
        self.plan_pub = Publisher("~plan", PathMsg, queue_size=1, latch=True)
        # the plain ActionClient, polled: SimpleActionClient.send_goal races its own transition callback
        # ("Got a transition callback on a goal handle that we're not tracking", ros/actionlib#206)
        self.client = actionlib.ActionClient("server_waypoint", MultiDofFollowJointTrajectoryAction)
        self.check_pose = rospy.ServiceProxy("points_acomulador/check_pose", CheckPose)
        self.set_seen = rospy.ServiceProxy("points_acomulador/set_seen", SetSeen)
        self.mission = FlownMission(Coverage.from_config(self.map, config), self.method_name, config, fly=self.fly,
                                    where=lambda: self._pose_of(self.odometry), truth=lambda: self._pose_of(self.truth),
                                    mirror=self._mirror, clock=lambda: self.clock_offset + rospy.get_time(),
                                    sensed=None if self.readings is None else self._sensed,
                                    sensed_truth=None if self.readings is None else self._sensed_truth)
        self.log = self.mission.log
        self.log.settings.update(target=self.target, commit=source_commit(),
                                 drone="simulated" if rospy.get_param("/use_sim_time", False) else "real")
        self.preflight = params["preflight"]
        self.resume_from = params["resume"]
        if self.resume_from:  # MissionRecordError (a ValueError) names the file when it cannot be used
            self.mission.resume(read_record(self.resume_from))
            rospy.loginfo("optimizer: resuming %s: %d cycles, coverage %.1f %%", self.resume_from,
                          len(self.log.cycles), 100 * self.mission.coverage.fraction)
        rospy.loginfo("optimizer: %s on map %s to %.0f %% in at most %d cycles", self.method_name, self.map.name,
                      100 * self.target, self.max_cycles)

    # --- continuous sensing ----------------------------------------------------------------------
    def _on_estimate(self, odometry):
        self.odometry = odometry
        self._pair(odometry, truth=False)

    def _on_truth(self, odometry):
        self.truth = odometry
        self._pair(odometry, truth=True)

    def _pair(self, odometry, truth):
        """Keep ``odometry``'s pose (the estimate's, or the ground truth's) for the readings whose
        stamps it may match (continuous sensing)."""
        if self.readings is not None:
            pose = self._pose_of(odometry)
            if pose is not None:
                with self.readings_lock:
                    (self.readings.truth if truth else self.readings.estimate)(odometry.header.stamp.to_sec(), pose)

    def _on_reading(self, reading):
        with self.readings_lock:
            self.readings.reading(reading.header.stamp.to_sec())

    def _sensed(self):
        """The poses of the readings decided since the last cycle (their ground truth kept for
        _sensed_truth, row by row); the dropped ones are counted in the summary (readings_dropped)."""
        with self.readings_lock:
            poses, self.readings_truth = self.readings.take_both()
            self.log.readings_marked, self.log.readings_dropped = self.readings.marked, self.readings.dropped
        return poses

    def _sensed_truth(self):
        """The ground truth at the readings _sensed took last (NaN where none came near a stamp);
        None on a real drone."""
        return self.readings_truth if self.truth is not None else None

    # --- what the mission's core calls ------------------------------------------------------------
    def _pose_of(self, odometry):
        """(x, y, z, yaw) in ~frame_id of an Odometry, or None if unavailable."""
        if odometry is None:
            return None
        try:
            return self.in_frame.odometry(odometry)
        except ValueError as error:  # FrameError too
            rospy.logwarn_throttle(5.0, f"optimizer: no pose from {odometry.header.frame_id!r}: {error}")
            return None

    def _mirror(self, poses):
        """Tell points_acomulador what was marked from ``poses`` (K, 4): a pose reached (at_pose) by
        check_pose, which marks it there too; when its count then differs from the mission's (it was
        respawned, or the mission resumed) hand it the mission's whole seen set.  With continuous
        sensing a flight's readings are handed over as that seen set, once a cycle (a respawned map
        node is so restored at the next): a check_pose for each reading marked it again and
        republished the whole cloud, 18 of the 30 simulated seconds of a flown H run's cycle."""
        seen = self.mission.coverage.seen
        try:
            if self.readings is not None:
                answer = self.set_seen(seen=seen.astype(np.uint8).tobytes())
                if not answer.success:
                    rospy.logwarn("optimizer: points_acomulador did not take the seen set: %s", answer.message)
                return
            for pose in poses:
                answer = self.check_pose(pose_stamped(pose, self.frame_id))
            if answer.seen_points != np.count_nonzero(seen):
                reason = (f"points_acomulador has {answer.seen_points} points seen, the mission "
                          f"{np.count_nonzero(seen)}: restoring its copy")
                rospy.logwarn("optimizer: %s", reason)
                self.events.send(RESTORED, "points_acomulador", reason)
                self.set_seen(seen=seen.astype(np.uint8).tobytes())
        except rospy.ServiceException as error:
            rospy.logwarn("optimizer: points_acomulador did not take the pose: %s", error)

    def fly(self, poses, pass_speeds=None):
        """Send ``poses`` (K, 4), flown in turn, to server_waypoint and wait; (GoalOutcome, reason).
        A pose with a pass speed (``pass_speeds`` [m/s], None to stop) is passed through: its point
        carries that speed along its leg as velocity, and its time_from_start the plan's timing."""
        goal = MultiDofFollowJointTrajectoryGoal()
        now = rospy.Time.now()
        goal.trajectory.header.frame_id, goal.trajectory.header.stamp = self.frame_id, now
        goal.trajectory.joint_names = ["ardrone_base_link"]
        goal.trajectory.points = [MultiDOFJointTrajectoryPoint(transforms=[transform_msg(pose)]) for pose in poses]
        times = np.zeros(len(poses))
        if pass_speeds is not None:
            here = self._pose_of(self.odometry)
            velocities, times = pass_velocities(poses[0] if here is None else here, poses, pass_speeds)
            for point, speed, velocity, time_from_start in zip(goal.trajectory.points, pass_speeds, velocities, times):
                if speed is not None:  # the last point keeps no time: server_waypoint reads it as the goal's limit
                    point.velocities = [Twist(linear=Vector3(*velocity))]
                    point.time_from_start = rospy.Duration(float(time_from_start))
        self._publish_plan(poses, now, times)
        handle = self.client.send_goal(goal)
        ended = self._wait_done(handle, self.goal_timeout)
        if ended == "stopped":
            handle.cancel()
            return GoalOutcome.PREEMPTED, f"the mission was stopped: {self.stop_reason}"
        if ended == "lost":
            return GoalOutcome.LOST, f"server_waypoint silent for {SERVER_SILENCE:g} s of wall time"
        if ended == "timeout":
            handle.cancel()
            self._wait_done(handle, 10.0)
            return GoalOutcome.TIMED_OUT, f"cancelled after {self.goal_timeout:g} s"
        result = handle.get_result()
        outcome, reason = outcome_of(handle.get_terminal_state(), None if result is None else result.error_code,
                                     handle.get_goal_status_text())
        if not outcome.succeeded:
            rospy.logwarn("optimizer: goal %s %s (%s); %s", np.round(poses[-1], 2).tolist(), outcome.value, reason,
                          "nothing marked: the estimate was stale" if outcome in BLIND
                          else "marking from where the drone is")
            self.events.send(GOAL, outcome.value, f"goal {np.round(poses[-1], 2).tolist()} {outcome.value} ({reason})")
        return outcome, reason

    def _wait_done(self, handle, timeout):
        """Wait up to ``timeout`` [s of ROS time] for the goal to end: done, timeout, or lost (the
        server went silent: a respawned server_waypoint knows nothing of the goal) or stopped (the
        mission is ending)."""
        deadline = rospy.get_time() + timeout
        while not rospy.is_shutdown() and rospy.get_time() < deadline:
            if handle.get_comm_state() == CommState.DONE:
                return "done"
            if self.stop_reason:
                return "stopped"
            if not self.watch.server_alive():
                return "lost"
            time.sleep(0.05)  # wall time: a dead simulator stops ROS time
        return "done" if handle.get_comm_state() == CommState.DONE else "timeout"

    # --- the mission ------------------------------------------------------------------------------
    def cycle(self):
        """One cycle of the mission's core, once its servers are there; False when the method has
        nothing left to propose."""
        try:
            self.watch.wait_for_servers(self.check_pose)
        except RuntimeError as error:
            raise MissionError(str(error)) from None
        cycle = self.mission.step()
        if cycle is None:
            return False
        rospy.loginfo("optimizer: cycle %d, %s pose, %d new points, coverage %.1f %%, sim time %.0f s",
                      cycle.cycle, cycle.kind, cycle.new_points, 100 * cycle.coverage, cycle.sim_time)
        if self.results_dir:
            self.log.write(Path(self.results_dir), plot=False)  # a stopped mission keeps its cycles
        self._publish_poses()
        return True

    def _publish_plan(self, poses, now, times):
        """~plan: the goal's route as a nav_msgs/Path, each pose stamped when the plan reaches it."""
        path = PathMsg()
        path.header.frame_id, path.header.stamp = self.frame_id, now
        path.poses = [pose_stamped(pose, self.frame_id, now + rospy.Duration(float(t))) for pose, t in zip(poses, times)]
        self.plan_pub.publish(path)

    def _publish_poses(self):
        markers = []
        for namespace, rgba, poses in (("planned", (0.2, 0.4, 1.0, 0.9), [c.planned for c in self.log.cycles]),
                                       ("reached", (0.1, 0.9, 0.2, 0.9), [c.reached for c in self.log.cycles])):
            for index, pose in enumerate(p for p in poses if np.all(np.isfinite(p))):
                arrow = Marker(ns=namespace, id=index, type=Marker.ARROW, action=Marker.ADD, pose=pose_msg(pose))
                arrow.header.frame_id = self.frame_id
                arrow.scale.x, arrow.scale.y, arrow.scale.z = 0.35, 0.05, 0.05
                arrow.color = ColorRGBA(*rgba)
                markers.append(arrow)
        path = Marker(ns="path", id=0, type=Marker.LINE_STRIP, action=Marker.ADD)
        path.header.frame_id = self.frame_id
        path.pose.orientation.w = 1.0
        path.scale.x = 0.03
        path.color = ColorRGBA(1.0, 1.0, 1.0, 0.8)
        path.points = [Point(*pose[:3]) for pose in [self.map.start_pose] + [c.reached for c in self.log.cycles]
                       if np.all(np.isfinite(pose))]
        markers.append(path)
        if self.log.readings:
            markers.append(self._swept_marker())
        self.poses_pub.publish(MarkerArray(markers))

    def _swept_marker(self):
        """The trace of the swept cone (continuous sensing): the axis of every SWEPT_EVERY-th reading,
        from the sonar out to the cone's range along its heading."""
        readings = np.vstack(list(self.log.readings.values()))[::SWEPT_EVERY]
        tips = readings[:, :3] + self.mission.coverage.cone.range * np.column_stack(
            [np.cos(readings[:, 3]), np.sin(readings[:, 3]), np.zeros(len(readings))])
        swept = Marker(ns="swept", id=0, type=Marker.LINE_LIST, action=Marker.ADD)
        swept.header.frame_id = self.frame_id
        swept.pose.orientation.w = 1.0
        swept.scale.x = 0.01
        swept.color = ColorRGBA(1.0, 0.67, 0.0, 0.25)
        swept.points = [Point(*p) for p in np.stack([readings[:, :3], tips], axis=1).reshape(-1, 3)]
        return swept

    @property
    def state(self):
        return None if self.navdata is None else self.navdata.state

    def _wait_for_preflight(self):
        """With ~preflight: block until /preflight/passed (latched) says whether the drone may fly."""
        if not self.preflight:
            return
        rospy.loginfo("optimizer: waiting for the preflight checks")
        self.events.send(WAITED, "preflight", "waiting for the preflight checks")
        try:
            answer = rospy.wait_for_message("/preflight/passed", Bool, timeout=self.watch.server_timeout)
        except rospy.ROSException:
            raise MissionError(f"no preflight answer within {self.watch.server_timeout:g} s; "
                               "the drone did not take off") from None
        if not answer.data:
            raise MissionError("the preflight checks failed (their lines above say why); the drone did not take off")

    def _take_off(self):
        try:
            if not take_off(lambda: self.state, lambda: self.takeoff_pub.publish(Empty()), self.takeoff_timeout,
                            stop=lambda: bool(self.stop_reason), period=0.5) \
                    and not rospy.is_shutdown() and not self.stop_reason:
                raise MissionError(f"the drone did not take off within {self.takeoff_timeout:g} s")
        finally:
            self.navdata.close()  # 200 Hz of navdata the flight itself does not need
            self.navdata = None

    def run(self):
        """Fly the mission; 0 when it ended, 1 when it failed (logged as FATAL, the drone landed)."""
        try:
            self.fly_mission()
        except MissionError as error:
            rospy.logfatal("optimizer: %s; ending the mission", error)
            self.land()
            return 1
        return 0

    def fly_mission(self):
        self.client.wait_for_server()
        self.check_pose.wait_for_service()
        self.navdata = NavdataState()
        while self.state is None and not rospy.is_shutdown():
            rospy.sleep(0.2)
        # on the ground, before the mission's clock starts: its time counts from the take-off
        self.mission.plan_ahead()
        if self.resume_from:
            self.set_seen(seen=self.mission.coverage.seen.astype(np.uint8).tobytes())
            self.clock_offset = self.log.cycles[-1].sim_time - rospy.get_time() if self.log.cycles else 0.0
        else:
            self.log.sim_start = rospy.get_time()
        self.log.wall_start = time.monotonic()
        self.watch.start_clock_watch()
        try:
            self._wait_for_preflight()
            self._take_off()
            while not rospy.is_shutdown() and not self.stop_reason \
                    and not self.mission.done(self.target, self.max_cycles):
                if not self.cycle():
                    break
            self.land()
            self.log.ended = "stopped" if rospy.is_shutdown() else "done"
        except MissionError as error:
            self.log.ended = f"failed: {error}"
            raise
        finally:  # also when the mission is stopped (Ctrl-C) or fails: the record is written
            if self.stop_reason:
                self.log.ended = f"stopped: {self.stop_reason}"
            elif self.log.ended == "interrupted":  # Ctrl-C, or ROS shut down under the mission
                self.log.ended = "stopped"
            self.finish()

    def _clock_stopped(self, reason):
        """The simulator is gone: end the mission (the main thread's sleep raises on shutdown)."""
        rospy.logerr("optimizer: %s; ending the mission", reason)
        self.stop_reason = reason
        rospy.signal_shutdown(reason)

    def _guard_ended(self, reason):
        """flight_guard is landing the drone: the mission ends after the cycle under way."""
        rospy.logerr("optimizer: flight_guard: %s; ending the mission", reason)
        self.stop_reason = f"flight_guard: {reason}"

    def finish(self):
        """Log the summary, send how the mission ended, and write the mission's record."""
        summary = self.log.summary()
        ended = summary["ended"]
        self.events.send(DONE if ended == "done" else STOPPED, ended.split(":")[0], ended)
        rospy.loginfo("optimizer: %s, %s", summary.pop("ended"), ", ".join(f"{k} {v}" for k, v in summary.items()))
        if self.results_dir:
            rospy.loginfo("optimizer: results in %s", self.log.write(Path(self.results_dir)))

    def land(self):
        self.navdata = NavdataState()
        try:
            deadline = rospy.get_time() + self.land_timeout
            while self.state != DroneState.LANDED and rospy.get_time() < deadline and not rospy.is_shutdown():
                if self.state != DroneState.LANDING:  # asked again only if the first request was lost
                    self.land_pub.publish(Empty())
                rospy.sleep(0.5)
        finally:
            self.navdata.close()
            self.navdata = None


def record_failure(error):
    """A mission that cannot start leaves its reason in results_dir (summary.csv: failed: why).  Read
    leniently: the parameters themselves may be what failed."""
    given, defaults = rospy.get_param("~", {}), PARAMETERS.defaults()
    if not isinstance(given, dict):
        return
    results_dir = given.get("results_dir") or defaults["results_dir"]
    if results_dir:
        optimizer = given.get("optimizer") if isinstance(given.get("optimizer"), dict) else {}
        write_failed(results_dir, given.get("map") or defaults["map"],
                     optimizer.get("method") or defaults["optimizer"]["method"], f"optimizer: {error}")


def main():
    node.run("optimizer", Optimizer, PARAMETERS, on_start_error=record_failure)
