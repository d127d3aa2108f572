"""preflight: is what runs what the mission assumes?  One line per check, passed or failed with the
reason and the fix (dron_path.mission.preflight); exit 0 when every check passes, 1 otherwise.

Watches, for ~listen seconds of wall time: ardrone/navdata (rate, state, battery), the bottom
camera (~camera/image_raw and camera_info), /visp_auto_tracker/code_message and /landmark_odom (a
code read and a fix where the drone stands), odometry/filtered (inside the flight bounds of ~map)
and tf (world -> odom -> ardrone_base_link -> ardrone_base_bottomcam); reads the driver's limits
from ~driver.  Publishes ~passed (std_msgs/Bool, latched): mission.launch sim:=false runs it, and
the optimizer takes off only on true.  Parameters: config/preflight.yaml's keys, ~map, ~min_battery
(default: config/flight_guard.yaml's, plus battery_margin), ~stay (keep the node, and so its latched
answer, until ROS shuts down: a latched message goes with its publisher; mission.launch sets it).
"""
import threading
import time

import numpy as np
import rospy
import tf2_ros
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo
from std_msgs.msg import Bool, String

from dron_path import settings
from dron_path.ardrone import driver_params
from dron_path.mission import preflight
from dron_path.poses import inset_bounds
from dron_path.ros.conversions import PoseInFrame
from dron_path.ros.navdata_state import NavdataState
from dron_path.ros.publisher import Publisher
from dron_path.world.maps import MapFileError, load_map

OWN = ("map", "min_battery", "stay")
FRAMES = (("world", "odom"), ("odom", "ardrone_base_link"), ("ardrone_base_link", "ardrone_base_bottomcam"))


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


def run(given):
    """Gather, check and print; returns the list of Checks."""
    own = {key: given.pop(key) for key in OWN if key in given}
    config = settings.merged(settings.defaults("preflight.yaml"), given, "preflight")
    room = load_map(own.get("map", "square"))
    margin = settings.load("coverage.yaml", sections=("flight_margin",))["flight_margin"]
    bounds = inset_bounds(room.bounds, margin["wall_clearance"], margin["min_height"])
    threshold = float(own.get("min_battery", settings.defaults("flight_guard.yaml")["min_battery"]
                              + config["battery_margin"]))
    navdata = NavdataState()
    navdata_count = Counter("ardrone/navdata")
    images = Counter(f"{config['camera']}/image_raw")
    info = Counter(f"{config['camera']}/camera_info", CameraInfo, keep=lambda m: any(m.K))
    codes = Counter("/visp_auto_tracker/code_message", String, keep=lambda m: bool(m.data))
    fixes = Counter("/landmark_odom")
    estimate = Counter("odometry/filtered", Odometry)
    in_world = PoseInFrame("world")
    tf_buffer = tf2_ros.Buffer()  # every frame the mission needs, the EKF's dynamic one too
    tf_listener = tf2_ros.TransformListener(tf_buffer)  # noqa: F841  (listens while it lives)
    time.sleep(0.5 + float(config["settle"]))  # the subscriptions connect (and the nodes beside it start)
    counts = {name: counter.count for name, counter in (("navdata", navdata_count), ("images", images))}
    began = time.monotonic()
    time.sleep(float(config["listen"]))
    seconds = time.monotonic() - began
    position = None
    if estimate.kept is not None:
        try:
            position = np.array(in_world.odometry(estimate.kept)[:3])
        except ValueError as error:  # FrameError too
            rospy.logwarn("preflight: the estimate cannot be brought into world: %s", error)
    missing = [f"{parent} -> {child}" for parent, child in FRAMES
               if not tf_buffer.can_transform(parent, child, rospy.Time(0), rospy.Duration(0.5))]
    driver = rospy.get_param(config["driver"], {})
    return [
        preflight.navdata_rate(navdata_count.count - counts["navdata"], seconds, float(config["navdata_rate"])),
        preflight.drone_state(navdata.state),
        preflight.driver_limits(driver if isinstance(driver, dict) else {}, driver_params()),
        preflight.camera(images.count - counts["images"], seconds, float(config["camera_rate"]), info.count > 0),
        preflight.landmark(codes.count, fixes.count, bool(config["require_code"])),
        preflight.battery(navdata.battery, threshold),
        preflight.inside_bounds(position, bounds),
        preflight.transforms(missing),
    ]


def main():
    rospy.init_node("preflight")
    passed_pub = Publisher("~passed", Bool, queue_size=1, latch=True)
    given = dict(rospy.get_param("~", {}))
    stay = bool(given.get("stay", False))
    try:
        checks = run(given)
    except (MapFileError, ValueError) as error:  # settings.ConfigError too
        rospy.logfatal("preflight: %s", error)
        passed_pub.publish(Bool(False))
        raise SystemExit(1)
    for check in checks:
        (rospy.loginfo if check.passed else rospy.logerr)("preflight: %s", check.line())
    passed = preflight.all_passed(checks)
    rospy.loginfo("preflight: %s", "every check passed" if passed else "FAILED: the drone must not take off")
    passed_pub.publish(Bool(passed))
    if stay:
        rospy.spin()
    raise SystemExit(0 if passed else 1)
