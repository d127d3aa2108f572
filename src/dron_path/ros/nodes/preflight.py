"""preflight: is what runs what the mission assumes?  One line per check, passed or failed with the
reason and the fix (dron_path.mission.preflight); exit 0 when every check passes, 1 otherwise.

Watches, for ~listen seconds of wall time: ardrone/navdata (rate, state, battery), the bottom
camera (~camera/image_raw and camera_info), /visp_auto_tracker/code_message and /landmark_odom (a
code read and a fix where the drone stands), odometry/filtered (inside the flight bounds of ~map)
tf (~frames, the chain the mission needs: world -> odom_start -> odom -> ardrone_base_link ->
ardrone_base_bottomcam beside a real driver), the graph (each topic of ~publishers published by as
many nodes as expected, each frame on /tf and /tf_static with one parent and one broadcaster); reads
the driver's limits from ~driver.  Publishes ~passed (std_msgs/Bool, latched): mission.launch
sim:=false runs it, and the optimizer takes off only on true.  Parameters: config/preflight.yaml's keys; ~map, ~min_battery
(null: config/flight_guard.yaml's, plus battery_margin) and ~stay (keep the node, and so its latched
answer, until ROS shuts down: a latched message goes with its publisher; mission.launch sets it), in
config/nodes.yaml.
"""
import threading
import time

import numpy as np
import rosgraph
import rospy
import tf2_ros
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo
from std_msgs.msg import Bool, String
from tf2_msgs.msg import TFMessage

from dron_path import settings
from dron_path.ardrone import driver_params
from dron_path.mission import preflight
from dron_path.ros import node
from dron_path.ros.conversions import TF_TIMEOUT, PoseInFrame
from dron_path.ros.latest_message import header_stamp
from dron_path.ros.navdata_state import NavdataState
from dron_path.ros.publisher import Publisher
from dron_path.world.maps import flight_bounds, load_map

PARAMETERS = settings.Parameters("preflight", files=[("preflight.yaml", None)])


class Counter:
    """Messages counted on a topic (raw, not deserialized), and the last one's payload when asked."""

    def __init__(self, topic, kind=rospy.AnyMsg, keep=None):
        self.count, self.kept, self.keep = 0, None, keep
        self.lock = threading.Lock()
        rospy.Subscriber(topic, kind, self._on, queue_size=50)

    def _on(self, message):
        with self.lock:
            if self.keep is None or self.keep(message):
                self.count += 1
                self.kept = message


class FrameEdges:
    """Every (parent, child, broadcasting node) seen on /tf and /tf_static while it lives."""

    def __init__(self):
        self.edges, self.lock = set(), threading.Lock()
        for topic in ("/tf", "/tf_static"):
            rospy.Subscriber(topic, TFMessage, self._on, queue_size=200)

    def _on(self, message):
        node = message._connection_header.get("callerid", "?")
        with self.lock:
            self.edges.update((t.header.frame_id.lstrip("/"), t.child_frame_id.lstrip("/"), node)
                              for t in message.transforms)


def topic_publishers():
    """{topic: [node, ...]} of every published topic, from the master."""
    published, _, _ = rosgraph.Master(rospy.get_name()).getSystemState()
    return {topic: nodes for topic, nodes in published}


class Stamps:
    """The header stamps of a stream's messages while ``listening``, read from the raw bytes: its
    rate is measured on the publisher's clock (preflight.stamped_rate), not on this node's."""

    def __init__(self, topic):
        self.stamps, self.listening = [], False
        rospy.Subscriber(topic, rospy.AnyMsg, self._on, queue_size=500)

    def _on(self, message):
        if self.listening:
            try:
                self.stamps.append(header_stamp(message._buff))
            except ValueError:
                pass

    @property
    def rate(self):
        return preflight.stamped_rate(list(self.stamps))


def gather(config, bounds, threshold):
    """Watch, then check against the flight ``bounds`` and the battery ``threshold`` [%]; returns the Checks."""
    navdata = NavdataState()
    navdata_stamps = Stamps("ardrone/navdata")
    image_stamps = Stamps(f"{config['camera']}/image_raw")
    info = Counter(f"{config['camera']}/camera_info", CameraInfo, keep=lambda m: any(m.K))
    codes = Counter("/visp_auto_tracker/code_message", String, keep=lambda m: bool(m.data))
    fixes = Counter("/landmark_odom")
    estimate = Counter("odometry/filtered", Odometry)
    in_world = PoseInFrame("world")
    tf_buffer = tf2_ros.Buffer()  # every frame the mission needs, the EKF's dynamic one too
    tf_listener = tf2_ros.TransformListener(tf_buffer)  # noqa: F841  (listens while it lives)
    frame_edges = FrameEdges()
    time.sleep(0.5 + float(config["settle"]))  # the subscriptions connect (and the nodes beside it start)
    navdata_stamps.listening = image_stamps.listening = True
    time.sleep(float(config["listen"]))
    navdata_stamps.listening = image_stamps.listening = False
    position = None
    if estimate.kept is not None:
        try:
            position = np.array(in_world.odometry(estimate.kept)[:3])
        except ValueError as error:  # FrameError too
            rospy.logwarn("preflight: the estimate cannot be brought into world: %s", error)
    chain = list(config["frames"])
    missing = [f"{parent} -> {child}" for parent, child in zip(chain, chain[1:])
               if not tf_buffer.can_transform(parent, child, rospy.Time(0), rospy.Duration(TF_TIMEOUT))]
    expected = {rospy.resolve_name(topic): int(count) for topic, count in config["publishers"].items()}
    # the driver's own namespace: none there fails the limits check, naming them
    driver = rospy.get_param(config["driver"]) if rospy.has_param(config["driver"]) else {}
    return [
        preflight.navdata_rate(navdata_stamps.rate, config["navdata_rate"]),
        preflight.drone_state(navdata.state),
        preflight.driver_limits(driver if isinstance(driver, dict) else {}, driver_params()),
        preflight.camera(image_stamps.rate, config["camera_rate"], info.count > 0),
        preflight.landmark(codes.count, fixes.count, bool(config["require_code"])),
        preflight.battery(navdata.battery, threshold),
        preflight.inside_bounds(position, bounds),
        preflight.transforms(missing),
        preflight.frame_parents(frame_edges.edges),
        preflight.publishers(topic_publishers(), expected),
    ]


class Preflight:
    """The node: its answer on ~passed (latched)."""

    def __init__(self, config):
        self.config = config
        self.bounds = flight_bounds(load_map(config["map"]))
        threshold = config["min_battery"]
        if threshold is None:
            threshold = settings.defaults("flight_guard.yaml")["min_battery"] + config["battery_margin"]
        self.threshold = float(threshold)
        self.passed_pub = Publisher("~passed", Bool, queue_size=1, latch=True)

    def run(self):
        checks = gather(self.config, self.bounds, self.threshold)
        for check in checks:
            (rospy.loginfo if check.passed else rospy.logerr)("preflight: %s", check.line())
        passed = preflight.all_passed(checks)
        rospy.loginfo("preflight: %s", "every check passed" if passed else "FAILED: the drone must not take off")
        self.passed_pub.publish(Bool(passed))
        if self.config["stay"]:
            rospy.spin()
        return 0 if passed else 1


def refuse(_error):
    """A preflight that cannot start says false (latched), so the optimizer does not wait for it."""
    Publisher("~passed", Bool, queue_size=1, latch=True).publish(Bool(False))


def main():
    node.run("preflight", Preflight, PARAMETERS, on_start_error=refuse)
