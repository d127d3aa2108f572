#!/usr/bin/env python3
"""rostest: the sweep planner with continuous sensing covers a tenth of the square from the forward
sonar's readings and lands; readings no estimate came near are dropped and counted, never marked.
The sweep's run is one goal passing its stations (~plan, a nav_msgs/Path timed at the pass speed),
and ~poses draws the trace of the swept cone."""
import csv
import time
import unittest
from pathlib import Path

import rospy
import rostest
from nav_msgs.msg import Path as PathMsg
from sensor_msgs.msg import Range
from std_msgs.msg import Float32
from visualization_msgs.msg import MarkerArray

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
        plans, markers = [], []
        rospy.Subscriber("/optimizer/plan", PathMsg, plans.append)
        rospy.Subscriber("/optimizer/poses", MarkerArray, markers.append)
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
        # flown on the ground truth itself: the sonar's view from the truth is the map's
        self.assertAlmostEqual(float(summary["coverage_truth"]), float(summary["coverage"]), delta=0.02)
        self.assertTrue((RESULTS / "readings_truth.csv").exists())
        # the first goal is a run of stations: a timed path, its stamps rising along it
        self.assertTrue(plans, "no ~plan")
        stamps = [p.header.stamp.to_sec() for p in plans[0].poses]
        self.assertGreater(len(stamps), 2)
        self.assertTrue(all(b >= a for a, b in zip(stamps, stamps[1:])) and stamps[-2] > stamps[0], stamps)
        self.assertIn("swept", {m.ns for m in markers[-1].markers} if markers else set())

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
