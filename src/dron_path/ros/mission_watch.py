"""What the optimizer watches so that a mission survives its nodes' faults (docs/design.md, "Faults").

Everything here runs on wall time: simulated time stops when the simulator dies.

- The estimate (odometry/filtered) and server_waypoint (its action status, 5 Hz) beat a heart;
  ``wait_for_servers`` holds the next cycle until server_waypoint, points_acomulador and a fresh
  estimate are there (a respawned node comes back within seconds), so no cycle is flown blind.
- A restarted EKF starts at the origin of odom: when the estimate comes back after ``estimate_gap``
  from a node with a new XML-RPC address (a new process), the filter is placed at the last
  estimate before the gap, carried over it by the dead-reckoning's displacement
  (``localization.placement``; the last estimate alone when the dead-reckoning is silent or
  restarted too), through its set_pose service (robot_localization's), its variance grown by the
  time it was gone; until then no pose is given out.
- Simulated time standing still for ``clock_timeout`` (the simulator died; a real driver's /clock
  does not exist and time is wall time) ends the mission: ``on_clock_stopped(reason)`` is called once.
- flight_guard's status turning final (battery low, position or navdata lost, a second node on
  /cmd_vel: the guard lands the drone) ends the mission: ``on_guard_final(reason)`` is called once.
"""

import copy
import threading
import time

import numpy as np
import rosgraph
import rospy
from actionlib_msgs.msg import GoalStatusArray
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry

from dron_path.localization.placement import carried_forward
from dron_path.mission.events import PLACED, WAITED
from dron_path.ros.conversions import pose_of
from dron_path.srv import SetPose

SERVER_SILENCE = 2.0  # [s wall] server_waypoint publishes its status at 5 Hz: this long without is gone
ESTIMATE_STALE = 0.25  # [s wall] no estimate this long holds the next cycle (it comes at 50 Hz of sim time)
DRIFT_SPEED = 0.1     # [m/s] how fast a hovering drone may drift while its EKF is gone (the placement's sigma)
TOP_SPEED = 5.0       # [m/s] the AR.Drone 2.0's: a dead-reckoning that moved faster over the gap restarted meanwhile
DEAD_RECKONING_STALE = 0.5  # [s wall] a dead-reckoning silent this long carries no placement


class MissionWatch:
    """The liveness of the mission's servers and estimate; see the module docstring.

    ``on_estimate(odometry)`` is called with every estimate that may be used (not while a restarted
    EKF is being placed)."""

    def __init__(self, config, on_estimate, on_clock_stopped, on_guard_final=lambda reason: None, node_name=None,
                 events=None):
        self.events = events  # a ros.events.MissionEvents the watch's decisions go to, or None
        self.server_timeout = float(config["server_timeout"])
        self.estimate_gap = float(config["estimate_gap"])
        self.clock_timeout = float(config["clock_timeout"])
        self.on_estimate, self.on_clock_stopped, self.on_guard_final = on_estimate, on_clock_stopped, on_guard_final
        self.guard_final = None  # the reason flight_guard ended the mission with
        self._heard = {}
        self._last_estimate = None
        self._dead_reckoning = None       # (x, y, z, yaw) of the newest ardrone/odometry, in its frame
        self._dead_reckoning_then = None  # ... when the last estimate came
        self._estimator_uri = None
        self.placing = False  # a restarted EKF is being placed at the last estimate
        self._master = rosgraph.Master(node_name or rospy.get_name())
        self._set_pose = rospy.ServiceProxy("set_pose", SetPose)
        rospy.Subscriber("server_waypoint/status", GoalStatusArray, lambda _: self._beat("server_waypoint"),
                         queue_size=1)
        rospy.Subscriber("flight_guard/status", DiagnosticStatus, self._guard_status, queue_size=1)
        # the filter's dead-reckoning (simulador_odometry's; the real driver's is beside it, remapped),
        # which runs on while the EKF is gone and carries its placement over the gap
        rospy.Subscriber("ardrone/odometry", Odometry, self._on_dead_reckoning, queue_size=1)

    def _guard_status(self, status):
        values = {pair.key: pair.value for pair in status.values}
        if values.get("final") == "true" and self.guard_final is None:
            self.guard_final = status.message
            self.on_guard_final(status.message)

    # --- heartbeats --------------------------------------------------------------------------------
    def _beat(self, name):
        self._heard[name] = time.monotonic()

    def silent_for(self, name):
        """Wall seconds since ``name`` (estimate, server_waypoint) was last heard (inf: never)."""
        return time.monotonic() - self._heard.get(name, -np.inf)

    def server_alive(self):
        return self.silent_for("server_waypoint") < SERVER_SILENCE

    def estimate(self, odometry):
        """Feed one odometry/filtered message; rospy tells which node sent it (its callerid)."""
        gap = self.silent_for("estimate")
        self._beat("estimate")
        caller = getattr(odometry, "_connection_header", {}).get("callerid", "")
        uri = self._uri_of(caller) if caller and (self._estimator_uri is None or gap > self.estimate_gap) else None
        if uri is not None and self._estimator_uri is not None and uri != self._estimator_uri \
                and self._last_estimate is not None and not self.placing:
            self.placing = True
            threading.Thread(target=self._place, args=(self._last_estimate, caller), daemon=True).start()
        if uri is not None:
            self._estimator_uri = uri
        if not self.placing:
            self._last_estimate, self._dead_reckoning_then = odometry, self._dead_reckoning
            self.on_estimate(odometry)

    def _on_dead_reckoning(self, odometry):
        try:
            self._dead_reckoning = pose_of(odometry.pose.pose)
        except ValueError:  # bad navdata's pose: simulador_odometry refuses it, this keeps the last good one
            return
        self._beat("dead_reckoning")

    def _uri_of(self, node):
        try:
            return self._master.lookupNode(node)
        except (rosgraph.MasterException, OSError):
            return None

    def _place(self, last, node):
        """Put the restarted EKF back at ``last`` (an Odometry) carried over the gap by the
        dead-reckoning, the variance grown by the gap."""
        gone = max(0.0, rospy.get_time() - last.header.stamp.to_sec())
        placement = PoseWithCovarianceStamped()
        placement.header.frame_id = last.header.frame_id
        placement.pose.pose = copy.deepcopy(last.pose.pose)
        p = placement.pose.pose.position
        then, now = self._dead_reckoning_then, self._dead_reckoning
        if self.silent_for("dead_reckoning") > DEAD_RECKONING_STALE:
            now = None
        try:
            was = pose_of(placement.pose.pose)
        except ValueError:
            was = None
        carried = None if was is None else carried_forward(was, then, now, gone, TOP_SPEED)
        if carried is not None:
            moved = float(np.linalg.norm(carried - was[:3]))
            p.x, p.y, p.z = (float(v) for v in carried)
            how = f"its last estimate carried {moved:.2f} m by the dead-reckoning"
        else:
            how = "its last estimate (no dead-reckoning over the gap)"
        covariance = np.reshape(np.asarray(last.pose.covariance, float), (6, 6)).copy()
        covariance[[0, 1, 2], [0, 1, 2]] += (DRIFT_SPEED * gone) ** 2
        placement.pose.covariance = covariance.ravel().tolist()
        try:
            self._set_pose.wait_for_service(timeout=self.server_timeout)
            self._set_pose(placement)
            reason = (f"{node} restarted; placed at {how}, ({p.x:.2f}, {p.y:.2f}, {p.z:.2f}) in "
                      f"{placement.header.frame_id}, {gone:.1f} s old")
            rospy.logwarn("optimizer: %s", reason)
            self._send(PLACED, node, reason)
        except (rospy.ROSException, rospy.ServiceException) as error:
            rospy.logerr("optimizer: could not place the restarted %s: %s", node, error)
        finally:
            self.placing = False

    def _send(self, kind, subject, reason):
        if self.events is not None:
            self.events.send(kind, subject, reason)

    # --- waiting for the servers --------------------------------------------------------------------
    def missing(self, check_pose):
        """What the next cycle still waits for (empty when nothing)."""
        missing = []
        if not self.server_alive():
            missing.append("server_waypoint")
        try:
            check_pose.wait_for_service(timeout=0.2)
        except rospy.ROSException:
            missing.append("points_acomulador")
        if self.placing or self.silent_for("estimate") > ESTIMATE_STALE:
            missing.append("the estimate (odometry/filtered)")
        return missing

    def wait_for_servers(self, check_pose):
        """Return once nothing is missing; RuntimeError naming what stayed away for server_timeout,
        rospy.ROSInterruptException when ROS shuts down meanwhile."""
        waited_since, missing = time.monotonic(), self.missing(check_pose)
        if not missing:
            return
        rospy.logwarn("optimizer: waiting for %s", ", ".join(missing))
        self._send(WAITED, ", ".join(missing), f"waiting for {', '.join(missing)}")
        while missing and not rospy.is_shutdown() and self.guard_final is None:
            if time.monotonic() - waited_since > self.server_timeout:
                raise RuntimeError(f"{', '.join(missing)} gone for {self.server_timeout:g} s")
            time.sleep(0.2)
            missing = self.missing(check_pose)
        if rospy.is_shutdown():
            raise rospy.ROSInterruptException("shut down while waiting for the servers")
        rospy.loginfo("optimizer: every server is back after %.1f s", time.monotonic() - waited_since)

    # --- the clock ----------------------------------------------------------------------------------
    def start_clock_watch(self):
        """On simulated time, a thread that calls on_clock_stopped once time stands still."""
        if self.clock_timeout <= 0 or not rospy.get_param("/use_sim_time", False):
            return
        threading.Thread(target=self._watch_clock, daemon=True).start()

    def _watch_clock(self):
        last, since = rospy.get_time(), time.monotonic()
        while not rospy.is_shutdown():
            asleep = time.monotonic()
            time.sleep(0.25)
            now, awake = rospy.get_time(), time.monotonic()
            if awake - asleep > 1.0:
                # this process did not run (a long call holding the interpreter's lock, a loaded
                # machine): the clock's own thread did not either, so its silence says nothing yet
                last, since = now, awake
            elif now != last:
                last, since = now, awake
            elif awake - since > self.clock_timeout:
                self.on_clock_stopped(f"simulated time stood still at {now:.1f} s for {self.clock_timeout:g} s of "
                                      "wall time (the simulator is gone)")
                return
