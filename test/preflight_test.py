#!/usr/bin/env python3
"""rostest: rosrun dron_path preflight against the simulated drone in real-driver mode."""
import os
import subprocess
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Empty
from std_srvs.srv import SetBool

from dron_path.ardrone import DroneState
from dron_path.msg import Navdata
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
    @classmethod
    def setUpClass(cls):
        cls.state = None
        rospy.Subscriber("/ardrone/navdata", Navdata, lambda m: setattr(cls, "state", m.state), queue_size=1)
        for name in ("/pybullet_bridge/drop_link", "/pybullet_bridge/hide_codes", "/pybullet_bridge/set_battery"):
            rospy.wait_for_service(name, timeout=60)
        cls.drop_link = rospy.ServiceProxy("/pybullet_bridge/drop_link", SetBool)
        cls.hide_codes = rospy.ServiceProxy("/pybullet_bridge/hide_codes", SetBool)
        cls.set_battery = rospy.ServiceProxy("/pybullet_bridge/set_battery", SetBattery)
        rospy.wait_for_message("/odometry/filtered", rospy.AnyMsg, timeout=60)
        time.sleep(2.0)

    def failed(self, lines, name):
        return [line for line in lines if line.startswith(f"FAIL {name}:")]

    def test_1_every_check_passes_on_the_floor(self):
        code, lines = preflight("_require_code:=false")
        self.assertEqual(code, 0, lines)
        self.assertEqual(len(lines), 8, lines)
        self.assertTrue(all(line.startswith("PASS") for line in lines), lines)

    def test_2_each_broken_condition_fails_with_its_reason(self):
        code, lines = preflight("_require_code:=false", "_driver:=/other_driver")
        self.assertEqual(code, 1)
        self.assertIn("euler_angle_max 0.3 (ours 0.21)", self.failed(lines, "limits")[0])
        self.assertIn("altitude_max 3000.0 (ours 4000.0)", self.failed(lines, "limits")[0])
        _, lines = preflight("_require_code:=false", "_camera:=/ardrone/no_camera")
        self.assertIn("0 images/s", self.failed(lines, "bottom camera")[0])
        self.set_battery(20.0)
        try:
            _, lines = preflight("_require_code:=false")
            self.assertIn("20 % (at least 25 % to take off)", self.failed(lines, "battery")[0])
        finally:
            self.set_battery(100.0)
        _, lines = preflight()  # a code is required, and the landed drone's camera sees none
        self.assertIn("0 code readings", (self.failed(lines, "floor code") or lines)[0], lines)
        self.drop_link(True)
        try:
            _, lines = preflight("_require_code:=false")
            self.assertIn("0 Hz (expected 200 Hz)", self.failed(lines, "navdata")[0])
        finally:
            self.drop_link(False)

    def test_3_in_the_air_codes_are_read_and_hidden_codes_fail(self):
        takeoff = rospy.Publisher("/ardrone/takeoff", Empty, queue_size=1)
        deadline = time.monotonic() + 30
        while self.state not in (DroneState.HOVERING, DroneState.FLYING):
            self.assertLess(time.monotonic(), deadline, "no take-off")
            takeoff.publish(Empty())
            time.sleep(0.5)
        time.sleep(2.0)
        _, lines = preflight()
        self.assertTrue([line for line in lines if line.startswith("PASS floor code")], lines)
        self.assertIn("HOVERING (expected LANDED)", self.failed(lines, "state")[0])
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
