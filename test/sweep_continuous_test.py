#!/usr/bin/env python3
"""rostest: the sweep planner with continuous sensing covers a tenth of the square from the forward
sonar's readings and lands; readings no estimate came near are dropped and counted, never marked."""
import csv
import time
import unittest
from pathlib import Path

import rospy
import rostest
from sensor_msgs.msg import Range
from std_msgs.msg import Float32

from dron_path.ardrone import DroneState
from dron_path.msg import Navdata

RESULTS = Path("/tmp/dron_path_sweep_continuous_test")
STALE = 5  # readings stamped 10 s back: the estimates of then are out of the history, none within 0.05 s


class SweepContinuousTest(unittest.TestCase):
    def test_the_sweep_marks_from_its_readings_and_drops_the_stale_ones(self):
        coverage = {"value": 0.0}
        rospy.Subscriber("/points_acomulador/coverage", Float32, lambda m: coverage.update(value=m.data))
        states = []
        rospy.Subscriber("/ardrone/navdata", Navdata, lambda m: states.append(m.state), queue_size=1)
        front = rospy.wait_for_message("/sonar_front", Range, timeout=60)
        self.assertEqual(front.radiation_type, Range.ULTRASOUND)
        stale = rospy.Publisher("/sonar_front", Range, queue_size=STALE)
        while rospy.get_time() < 12.0 or stale.get_num_connections() == 0:
            time.sleep(0.1)
        for k in range(STALE):
            stale.publish(Range(header=rospy.Header(stamp=rospy.Time.from_sec(rospy.get_time() - 10.0 - 0.01 * k),
                                                    frame_id="ardrone_base_link"), range=1.0))
        deadline = rospy.get_time() + 600.0  # sim seconds
        flew = False
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            flew = flew or any(s != DroneState.LANDED for s in states[-5:])
            if coverage["value"] >= 0.1 and flew and states and states[-1] == DroneState.LANDED:
                break
            time.sleep(0.2)  # wall time: rospy.sleep raises once that shutdown has begun
        self.assertGreaterEqual(coverage["value"], 0.1)
        self.assertTrue(flew, "the drone never took off")
        summary, rows = self.record()
        self.assertEqual((summary["sensing"], summary["method"]), ("continuous", "sweep"))
        self.assertGreaterEqual(int(summary["readings_dropped"]), STALE)
        self.assertGreater(int(summary["readings_marked"]), 10 * int(summary["cycles"]))  # 10 Hz along each flight
        self.assertEqual(len(rows), int(summary["readings_marked"]))

    @staticmethod
    def record():
        """summary.csv and readings.csv as of one cycle (the optimizer rewrites both every cycle: read
        until they agree)."""
        for _ in range(50):
            try:
                with open(RESULTS / "summary.csv", newline="") as stream:
                    summary = next(csv.DictReader(stream))
                with open(RESULTS / "readings.csv", newline="") as stream:
                    rows = list(csv.DictReader(stream))
                if summary.get("readings_marked") and len(rows) == int(summary["readings_marked"]):
                    return summary, rows
            except (OSError, StopIteration, ValueError):
                pass
            time.sleep(0.1)
        return summary, rows


if __name__ == "__main__":
    rospy.init_node("sweep_continuous_test")
    rostest.rosrun("dron_path", "sweep_continuous", SweepContinuousTest)
