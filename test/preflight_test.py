#!/usr/bin/env python3
"""rostest: rosrun dron_path preflight against the simulated drone in real-driver mode."""
import os
import subprocess
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty
from std_srvs.srv import SetBool

from dron_path.ardrone import DroneState
from dron_path.msg import Navdata
from dron_path.ros.messages import transform_stamped
from dron_path.srv import SetBattery

SIM = ["_driver:=/pybullet_bridge/ardrone", "_listen:=1.5"]


RUNS = iter(range(1000))


def preflight(*args):
    """Run preflight as a user would; (exit code, its PASS/FAIL lines).  Each run has a node name of
    its own: private parameters given on the command line stay on the master."""
    done = subprocess.run(["rosrun", "dron_path", "preflight", *SIM, *args, f"__name:=preflight_{next(RUNS)}"],
                          capture_output=True, text=True, timeout=60, env=dict(os.environ))
    lines = [line.split("preflight: ", 1)[1] for line in (done.stdout + done.stderr).splitlines()
             if "preflight: PASS " in line or "preflight: FAIL " in line]
    return done.returncode, lines


class PreflightTest(unittest.TestCase):
    """Each test puts the drone in the state it needs (on the floor, or hovering), so they pass in
    any order.  The rates are measured on the messages' stamps (the bridge's wall clock) and pass at
    half the nominal rate: the bridge in real-driver mode needs about a quarter of a core to keep
    real time, so only a machine more than four times oversubscribed would fail them."""

    @classmethod
    def setUpClass(cls):
        cls.state = None
        rospy.Subscriber("/ardrone/navdata", Navdata, lambda m: setattr(cls, "state", m.state), queue_size=1)
        for name in ("/pybullet_bridge/drop_link", "/pybullet_bridge/hide_codes", "/pybullet_bridge/set_battery"):
            rospy.wait_for_service(name, timeout=60)
        cls.drop_link = rospy.ServiceProxy("/pybullet_bridge/drop_link", SetBool)
        cls.hide_codes = rospy.ServiceProxy("/pybullet_bridge/hide_codes", SetBool)
        cls.set_battery = rospy.ServiceProxy("/pybullet_bridge/set_battery", SetBattery)
        cls.takeoff = rospy.Publisher("/ardrone/takeoff", Empty, queue_size=1)
        cls.land = rospy.Publisher("/ardrone/land", Empty, queue_size=1)
        rospy.wait_for_message("/odometry/filtered", rospy.AnyMsg, timeout=60)

    def reach(self, states, command, what):
        """Send ``command`` until navdata's state is one of ``states``, then let the estimate settle."""
        deadline = time.monotonic() + 60
        while self.state not in states:
            self.assertLess(time.monotonic(), deadline, what)
            command.publish(Empty())
            time.sleep(0.5)
        time.sleep(2.0)

    def on_the_floor(self):
        self.reach((DroneState.LANDED,), self.land, "the drone did not land")

    def in_the_air(self):
        self.reach((DroneState.HOVERING, DroneState.FLYING), self.takeoff, "the drone did not take off")

    def failed(self, lines, name):
        return [line for line in lines if line.startswith(f"FAIL {name}:")]

    def test_every_check_passes_on_the_floor(self):
        self.on_the_floor()
        code, lines = preflight("_require_code:=false")
        self.assertEqual(code, 0, lines)
        self.assertEqual(len(lines), 10, lines)
        self.assertTrue(all(line.startswith("PASS") for line in lines), lines)

    def test_other_limits_fail_with_the_values(self):
        self.on_the_floor()
        code, lines = preflight("_require_code:=false", "_driver:=/other_driver")
        self.assertEqual(code, 1)
        self.assertIn("euler_angle_max 0.3 (ours 0.21)", self.failed(lines, "limits")[0])
        self.assertIn("altitude_max 3000.0 (ours 4000.0)", self.failed(lines, "limits")[0])

    def test_no_camera_fails(self):
        self.on_the_floor()
        _, lines = preflight("_require_code:=false", "_camera:=/ardrone/no_camera")
        self.assertIn("0 images/s", self.failed(lines, "bottom camera")[0])

    def test_a_low_battery_fails(self):
        self.on_the_floor()
        self.set_battery(20.0)
        try:
            _, lines = preflight("_require_code:=false")
            self.assertIn("20 % (at least 25 % to take off)", self.failed(lines, "battery")[0])
        finally:
            self.set_battery(100.0)

    def test_a_required_code_fails_on_the_floor(self):
        self.on_the_floor()
        _, lines = preflight()  # the landed drone's camera sees no whole code
        self.assertIn("0 code readings", (self.failed(lines, "floor code") or lines)[0], lines)

    def test_no_navdata_fails(self):
        self.on_the_floor()
        self.drop_link(True)
        try:
            _, lines = preflight("_require_code:=false")
            self.assertIn("0 Hz (expected 200 Hz)", self.failed(lines, "navdata")[0])
        finally:
            self.drop_link(False)

    def test_in_the_air_codes_are_read_and_the_state_fails(self):
        self.in_the_air()
        _, lines = preflight()
        self.assertTrue([line for line in lines if line.startswith("PASS floor code")], lines)
        self.assertIn("HOVERING (expected LANDED)", self.failed(lines, "state")[0])

    def test_a_second_odometry_publisher_fails_by_name(self):
        """A dead-reckoning of ours beside the driver's, on its topic: both named."""
        self.on_the_floor()
        publisher = rospy.Publisher("/ardrone/odometry", Odometry, queue_size=1)
        try:
            _, lines = preflight("_require_code:=false")
            failed = self.failed(lines, "publishers")
            self.assertTrue(failed, lines)
            self.assertIn(f"/ardrone/odometry has 2 ({', '.join(sorted([rospy.get_name(), '/pybullet_bridge']))})",
                          failed[0])
        finally:
            publisher.unregister()

    def test_a_second_parent_of_the_body_fails_by_name(self):
        """The EKF's odom -> ardrone_base_link beside the driver's: the frame and both broadcasters named."""
        self.on_the_floor()
        broadcaster, stop = tf2_ros.TransformBroadcaster(), threading.Event()

        def send():
            while not stop.wait(0.05):
                broadcaster.sendTransform(transform_stamped(rospy.Time.now(), "odom", "ardrone_base_link",
                                                            (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)))
        sender = threading.Thread(target=send, daemon=True)
        sender.start()
        try:
            _, lines = preflight("_require_code:=false")
        finally:
            stop.set()
            sender.join()
        failed = self.failed(lines, "tf parents")
        self.assertTrue(failed, lines)
        senders = ", ".join(f"odom ({node})" for node in sorted([rospy.get_name(), "/pybullet_bridge"]))
        self.assertIn(f"ardrone_base_link from {senders}", failed[0])

    def test_in_the_air_hidden_codes_fail(self):
        self.in_the_air()
        self.hide_codes(True)
        try:
            time.sleep(1.0)
            _, lines = preflight()
            self.assertIn("0 code readings", (self.failed(lines, "floor code") or lines)[0], lines)
        finally:
            self.hide_codes(False)


if __name__ == "__main__":
    rospy.init_node("preflight_test")
    rostest.rosrun("dron_path", "preflight", PreflightTest)
