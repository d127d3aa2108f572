#!/usr/bin/env python3
"""rostest: each failsafe of flight_guard against the simulated drone (test/flight_guard.test).

The test is the commander (it publishes flight_guard/cmd_vel, as server_waypoint does in a mission)
and the fault: the bridge drops its link, hides its codes and sets its battery; simulador_odometry
is killed by its pid (launch respawns it).  The cases share
one drone and pass in any order: each starts by making the drone hover with every fault cleared
and the guard re-armed (``ready``), whatever the case before left.
"""
import os
import signal
import threading
import time
import unittest
import xmlrpc.client

import numpy as np
import rosgraph
import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty
from std_srvs.srv import SetBool, Trigger

from dron_path.ardrone import DroneState
from dron_path.msg import Navdata
from dron_path.srv import DropLink, SetBattery

AIRBORNE = (DroneState.HOVERING, DroneState.FLYING)
FENCE_TOP = 2.7 + 0.3  # the square's flight bounds (3 m walls, 0.3 m clearance) plus the geofence margin
NODES = ("/pybullet_bridge", "/flight_guard", "/ekf_localization", "/visp_auto_tracker", "/qr_marker",
         "/simulador_odometry")


def twist(forward=0.0, left=0.0, up=0.0, yaw=0.0):
    command = Twist()
    command.linear.x, command.linear.y, command.linear.z, command.angular.z = forward, left, up, yaw
    return command


class FlightGuardTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.state = cls.truth = cls.status = None
        cls.modes = []  # (sim time, mode) of every status
        cls.command = twist()  # what the test, as the commander, sends at 20 Hz
        cls.commanding = True
        rospy.Subscriber("/ardrone/navdata", Navdata, lambda m: setattr(cls, "state", m.state), queue_size=1)
        rospy.Subscriber("/ground_truth/state", Odometry, cls._on_truth, queue_size=1)
        rospy.Subscriber("/flight_guard/status", DiagnosticStatus, cls._on_status, queue_size=10)
        cls.commander = rospy.Publisher("/flight_guard/cmd_vel", Twist, queue_size=1)
        cls.takeoff_pub = rospy.Publisher("/ardrone/takeoff", Empty, queue_size=1)
        cls.heights = []
        for name in ("/pybullet_bridge/drop_link", "/pybullet_bridge/drop_link_for", "/pybullet_bridge/hide_codes",
                     "/pybullet_bridge/set_battery",
                     "/flight_guard/reset"):
            rospy.wait_for_service(name, timeout=60)
        cls.drop_link = rospy.ServiceProxy("/pybullet_bridge/drop_link", SetBool)
        cls.drop_link_for = rospy.ServiceProxy("/pybullet_bridge/drop_link_for", DropLink)
        cls.hide_codes = rospy.ServiceProxy("/pybullet_bridge/hide_codes", SetBool)
        cls.set_battery = rospy.ServiceProxy("/pybullet_bridge/set_battery", SetBattery)
        cls.reset = rospy.ServiceProxy("/flight_guard/reset", Trigger)
        rospy.Timer(rospy.Duration(0.05), cls._command)

    @classmethod
    def _on_truth(cls, odometry):
        cls.truth = odometry
        cls.heights.append(odometry.pose.pose.position.z)

    @classmethod
    def _on_status(cls, status):
        cls.status = status
        cls.modes.append((rospy.get_time(), cls.mode_of(status)))

    @staticmethod
    def mode_of(status):
        return {pair.key: pair.value for pair in status.values}.get("mode")

    @classmethod
    def _command(cls, _event):
        if cls.commanding:
            cls.commander.publish(cls.command)

    # --- helpers ------------------------------------------------------------------------------
    def wait_for(self, condition, timeout, what):
        """Poll ``condition`` for ``timeout`` simulated seconds; fail naming ``what``."""
        deadline = rospy.get_time() + timeout
        while not condition():
            if rospy.get_time() > deadline or rospy.is_shutdown():
                status = self.status.message if self.status else "no status"
                self.fail(f"{what} not within {timeout:g} s (state {self.state}, guard: {status})")
            rospy.sleep(0.1)

    def wait_mode(self, mode, timeout):
        since = rospy.get_time()
        self.wait_for(lambda: any(t >= since and m == mode for t, m in self.modes), timeout, f"mode {mode}")

    def speed(self):
        v = self.truth.twist.twist.linear
        return float(np.linalg.norm([v.x, v.y, v.z]))

    def ready(self):
        """Hovering at take-off height with the guard re-armed and every fault cleared."""
        type(self).command, type(self).commanding = twist(), True
        self.drop_link(False)
        self.hide_codes(False)
        self.set_battery(100.0)
        final = self.status is not None and {p.key: p.value for p in self.status.values}.get("final") == "true"
        if final:  # the case before ended the mission: land, then re-arm as a user would
            self.wait_for(lambda: self.state == DroneState.LANDED, 30, "landed before re-arming")
            answer = self.reset()
            self.assertTrue(answer.success, answer.message)
        self.wait_for(lambda: self.state is not None, 30, "navdata")
        deadline = rospy.get_time() + 30
        while self.state not in AIRBORNE:
            self.assertLess(rospy.get_time(), deadline, "the drone did not take off")
            if self.state == DroneState.LANDED:
                self.takeoff_pub.publish(Empty())
            rospy.sleep(0.5)
        self.wait_for(lambda: self.truth is not None and self.speed() < 0.1, 20, "at rest after take-off")
        self.wait_mode("nominal", 20)

    # --- the failsafes, each from ready ----------------------------------------------------------------
    def test_a_silent_commander_is_hovered(self):
        self.ready()
        type(self).command = twist(forward=0.3)
        rospy.sleep(1.5)
        self.assertGreater(self.speed(), 0.3)
        type(self).commanding = False  # the commander dies with a command in flight
        self.wait_mode("command_silent", 3)
        self.wait_for(lambda: self.speed() < 0.1, 5, "hovering")
        type(self).commanding = True
        self.wait_mode("nominal", 2)

    def test_a_climb_over_the_walls_is_turned_back(self):
        self.ready()
        type(self).heights = []
        type(self).command = twist(up=1.0)  # a commander gone mad: up, for ever (the firmware allows 4 m)
        self.wait_mode("geofence", 15)
        rospy.sleep(5.0)
        type(self).command = twist()
        highest = max(self.heights)
        self.assertLess(highest, FENCE_TOP + 0.4, f"climbed to {highest:.2f} m")
        self.assertLess(self.truth.pose.pose.position.z, FENCE_TOP)
        # once the estimate is back inside the bounds (2.7 m) the commands pass again
        self.wait_mode("nominal", 40)
        self.assertLess(self.truth.pose.pose.position.z, FENCE_TOP)

    def test_hidden_codes_lose_the_position_then_land(self):
        self.ready()
        self.hide_codes(True)
        self.wait_mode("position_lost", 60)
        self.hide_codes(False)  # back in time: the codes are read again and commands pass
        self.wait_mode("nominal", 20)
        self.hide_codes(True)
        self.wait_mode("position_lost", 60)
        self.wait_mode("position_lost_landing", 20)  # lost_land_after (8 s here)
        self.assertIn("position lost", self.status.message)
        self.assertEqual(self.status.level, DiagnosticStatus.ERROR)
        self.wait_for(lambda: self.state == DroneState.LANDED, 20, "landed")

    def test_a_dropped_link_hovers_then_lands(self):
        self.ready()
        # a short drop timed by the simulator: timed here, a loaded machine stretched it until the
        # estimate had drifted past what the codes' jump gate takes, and the position was lost
        self.assertTrue(self.drop_link_for(1.0).success)
        self.wait_mode("navdata_silent", 3)
        self.wait_mode("recovering", 5)
        self.wait_mode("nominal", 5)
        self.drop_link(True)
        self.wait_mode("navdata_lost", 10)  # navdata_end_after (4 s here)
        self.assertTrue(self.status.values and self.mode_of(self.status) == "navdata_lost")
        self.drop_link(False)  # the landing request reaches the drone once the link is back
        self.wait_for(lambda: self.state == DroneState.LANDED, 20, "landed")

    def test_a_two_second_drop_recovers_every_time(self):
        """The fault bench's link drop, five times over: 2 s of simulated time down (timed by the
        simulator itself, ~drop_link_for), then back; the guard recovers to nominal each time and
        never gives the link up."""
        self.ready()
        since = rospy.get_time()
        for drop in range(5):
            self.assertTrue(self.drop_link_for(2.0).success)
            self.wait_mode("navdata_silent", 3)
            self.wait_mode("nominal", 8)
            self.assertIn(self.state, AIRBORNE, f"drop {drop + 1}")
        lost = [mode for t, mode in self.modes if t >= since and mode == "navdata_lost"]
        self.assertEqual(lost, [])

    def test_a_killed_dead_reckoning_is_hovered_until_it_is_back(self):
        """kill -9 simulador_odometry, by the pid its own XML-RPC API gives (the launch respawns it):
        the filter has no velocities meanwhile, so the guard hovers, then hands back once they return."""
        self.ready()
        type(self).command = twist(forward=0.2)
        rospy.sleep(1.0)
        api = rosnode.get_api_uri(rosgraph.Master(rospy.get_name()), "/simulador_odometry", skip_cache=True)
        _, _, pid = xmlrpc.client.ServerProxy(api).getPid(rospy.get_name())
        os.kill(pid, signal.SIGKILL)
        self.wait_mode("odometry_silent", 3)
        self.wait_for(lambda: self.speed() < 0.1, 5, "hovering")
        self.wait_mode("odometry_recovering", 30)
        type(self).command = twist()
        self.wait_mode("nominal", 5)
        self.assertIn(self.state, AIRBORNE)

    def test_a_flat_battery_lands(self):
        self.ready()
        self.set_battery(10.0)
        self.wait_mode("battery_low", 3)
        self.assertIn("battery 10 %", self.status.message)
        answer = self.reset()  # not while it is still in the air
        self.assertFalse(answer.success)
        self.assertIn("land first", answer.message)
        self.wait_for(lambda: self.state == DroneState.LANDED, 20, "landed")

    def test_a_second_node_flooding_cmd_vel_is_landed_and_nothing_dies(self):
        self.ready()
        stop = threading.Event()

        def flood():  # 1 kHz of full tilt from another node's publisher (the test's own, not the guard's)
            publisher = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
            command = twist(forward=1.0, left=0.5)
            while not stop.is_set():
                publisher.publish(command)
                time.sleep(0.001)

        flooding = threading.Thread(target=flood, daemon=True)
        flooding.start()
        try:
            self.wait_mode("foreign_commands", 5)
            self.assertIn(rospy.get_name(), self.status.message)
            self.wait_for(lambda: self.state == DroneState.LANDED, 20, "landed under the flood")
        finally:
            stop.set()
            flooding.join()
        p = self.truth.pose.pose.position
        self.assertTrue(0.0 < p.x < 5.0 and 0.0 < p.y < 5.0 and p.z < FENCE_TOP, (p.x, p.y, p.z))
        master = rosgraph.Master("/flight_guard_test")
        for node in NODES:
            master.lookupNode(node)  # raises when the node is gone


if __name__ == "__main__":
    rospy.init_node("flight_guard_test")
    rostest.rosrun("dron_path", "flight_guard", FlightGuardTest)
