"""localization_bench: fused (EKF) and dead-reckoning position error against ground truth in flight.

Run by launch/localization_bench.launch: flies a tour of waypoints over the QR-marked floor through
server_waypoint (which follows the EKF) for ~duration seconds of sim time, samples the EKF's
odometry/filtered and simulador_odometry's /ardrone/odometry (both in odom, brought into world
through tf2) against /ground_truth/state at 10 Hz, and prints RMS and max errors.  It exits 1,
naming what was missing, when it measured nothing.  Parameters: ~duration [s of sim time] and
~waypoints (a list of [x, y, z, yaw] in world), config/nodes.yaml.
"""
import actionlib
import numpy as np
import rospy
from nav_msgs.msg import Odometry
from trajectory_msgs.msg import MultiDOFJointTrajectoryPoint

from dron_path import settings
from dron_path.localization.error_stats import position_errors, summary
from dron_path.msg import MultiDofFollowJointTrajectoryAction, MultiDofFollowJointTrajectoryGoal
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame
from dron_path.ros.messages import transform_msg

PARAMETERS = settings.Parameters("localization_bench")
WORLD = settings.defaults(settings.NODES_FILE)["shared"]["world_frame"]


class Bench:
    def __init__(self, config):
        self.duration = config["duration"]
        self.waypoints = config["waypoints"]
        if not self.waypoints or any(len(w) != 4 for w in self.waypoints):
            raise settings.ConfigError(f"~waypoints must be a list of [x, y, z, yaw], got {self.waypoints!r}")
        self.in_world = PoseInFrame(WORLD)
        self.latest = {}
        for name, topic in (("fused", "/odometry/filtered"), ("dead_reckoning", "/ardrone/odometry"),
                            ("truth", "/ground_truth/state")):
            rospy.Subscriber(topic, Odometry, lambda m, n=name: self.latest.__setitem__(n, m), queue_size=1)
        self.samples = {"fused": [], "dead_reckoning": [], "truth": []}
        self.client = actionlib.SimpleActionClient("server_waypoint", MultiDofFollowJointTrajectoryAction)

    def sample(self, _event):
        if not all(name in self.latest for name in self.samples):
            return
        try:
            row = {name: list(self.in_world.odometry(self.latest[name])[:3])
                   for name in ("fused", "dead_reckoning")}
        except ValueError:  # FrameError: no transform yet
            return
        p = self.latest["truth"].pose.pose.position
        row["truth"] = [p.x, p.y, p.z]
        for name, value in row.items():
            self.samples[name].append(value)

    def run(self):
        self.client.wait_for_server()
        rospy.Timer(rospy.Duration(0.1), self.sample)
        end = rospy.get_time() + self.duration
        index = 0
        while rospy.get_time() < end and not rospy.is_shutdown():
            x, y, z, yaw = self.waypoints[index % len(self.waypoints)]
            goal = MultiDofFollowJointTrajectoryGoal()
            goal.trajectory.header.frame_id = WORLD
            goal.trajectory.points = [MultiDOFJointTrajectoryPoint(transforms=[transform_msg((x, y, z, yaw))])]
            self.client.send_goal(goal)
            self.client.wait_for_result(rospy.Duration(max(end - rospy.get_time(), 1.0)))
            index += 1
        self.client.cancel_all_goals()
        truth = np.array(self.samples["truth"])
        print(f"\nLocalization against ground truth, {len(truth)} samples over {self.duration:g} s of flight "
              f"({index} waypoints)", flush=True)
        measured = True
        for name in ("fused", "dead_reckoning"):
            stats = summary(position_errors(self.samples[name], truth)) if len(truth) else None
            if stats is None or not np.isfinite(stats["rms"]):
                print(f"  {name:<15} nothing measured", flush=True)
                measured = False
                continue
            print(f"  {name:<15} RMS {stats['rms']:.3f} m   max {stats['max']:.3f} m   mean {stats['mean']:.3f} m",
                  flush=True)
        if not measured:
            missing = [name for name in ("fused", "dead_reckoning", "truth") if name not in self.latest]
            print("localization_bench: measured nothing: " + (f"no message on {', '.join(missing)}" if missing else
                                                              "no estimate could be brought into world"), flush=True)
        rospy.signal_shutdown("done")
        return 0 if measured else 1


def main():
    node.run("localization_bench", Bench, PARAMETERS)
