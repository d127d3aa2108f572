"""The QR tracker's benchmark: visp_auto_tracker searching the whole frame (``search_window`` 0, as
lagadic's) against searching it in windows (config/visp_auto_tracker.yaml's), frame for frame.

Two trackers run on a master of their own and take the same rendered bottom-camera frames in turn:
the drone flies a straight line over a map's floor of codes at each height in ``--heights`` (1 cm
a frame, 0.6 m/s at the camera's 60 fps), level and with a slow yaw.  Each frame goes to one
tracker, then the other, and the next frame waits for both statuses (one per frame), so neither
queues frames.  Per height and tracker the table gives the CPU milliseconds per frame (the node's
own, from /proc), the wall milliseconds from publishing a frame to its status, and the frames with
a pose.

    rosrun dron_path tracker_bench [--map L] [--heights 1.0 1.5 2.0 2.5] [--frames 60]
"""

import argparse
import os
import subprocess
import threading
import time

import numpy as np
import rospy
import yaml
from geometry_msgs.msg import PoseStamped
from roslib.packages import find_node
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Int8

from dron_path.resources import config_path
from dron_path.ros.launching import cpu_seconds, master_env, own_master, stop_process_group
from dron_path.ros.messages import camera_info
from dron_path.sim.simulator import Simulator
from dron_path.world.maps import load_map

VARIANTS = (("whole frame", 0.0), ("windows", None))  # None: the configured search_window
STATUS_TIMEOUT = 5.0  # [s of wall time] a tracker that says nothing of a frame for this long has failed


class Tracker:
    """One visp_auto_tracker node named ``name``, its frames' statuses and poses counted."""

    def __init__(self, name, search_window, env):
        if search_window is None:
            search_window = yaml.safe_load(config_path("visp_auto_tracker.yaml").read_text())["search_window"]
        self.search_window = search_window
        subprocess.run(["rosparam", "load", str(config_path("visp_auto_tracker.yaml")), f"/{name}"], env=env, check=True)
        self.process = subprocess.Popen(
            [find_node("dron_path", "visp_auto_tracker")[0], f"__name:={name}", f"_model_path:={config_path('tracker')}",
             f"_search_window:={self.search_window}", "_timing_period:=0", "_tracker_ref_frame:=ardrone_base_bottomcam"],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        self.image = rospy.Publisher(f"/{name}/image_raw", Image, queue_size=1)
        self.info = rospy.Publisher(f"/{name}/camera_info", CameraInfo, queue_size=1)
        self.statuses, self.poses, self.event = 0, 0, threading.Event()
        rospy.Subscriber(f"/{name}/status", Int8, self._status, queue_size=10)
        rospy.Subscriber(f"/{name}/object_position", PoseStamped, self._pose, queue_size=10)

    def _status(self, _):
        self.statuses += 1
        self.event.set()

    def _pose(self, _):
        self.poses += 1

    def connected(self):
        return self.image.get_num_connections() > 0 and self.info.get_num_connections() > 0

    def show(self, image, info):
        """Publish one frame; returns the wall seconds until its status came (None: none came)."""
        self.event.clear()
        before = self.statuses
        start = time.perf_counter()
        self.image.publish(image)
        self.info.publish(info)
        while self.statuses == before:
            if not self.event.wait(STATUS_TIMEOUT):
                return None
            self.event.clear()
        return time.perf_counter() - start

    def stop(self):
        stop_process_group(self.process, grace=10.0)


def frames(map_name, height, count):
    """``count`` bottom-camera frames (Image, CameraInfo) along a line over the map at ``height``: from
    the start pose along its heading, 1 cm and a little yaw a frame."""
    config = yaml.safe_load(config_path("simulator.yaml").read_text())
    config["noise"] = {}
    sim = Simulator(load_map(map_name), config)
    calibration = sim.cameras["bottom"].calibration
    x, y, _, heading = sim.map.start_pose  # inside the room, over its codes: along the start heading
    shown = []
    for index in range(count):
        sim.place([x + 0.01 * index * np.cos(heading), y + 0.01 * index * np.sin(heading), height],
                  heading + 0.3 + 0.005 * index)
        pixels = sim.render("bottom")
        image = Image(height=calibration.height, width=calibration.width, encoding="rgb8", step=3 * calibration.width,
                      data=pixels.tobytes())
        image.header.frame_id = "ardrone_base_bottomcam"
        shown.append((image, camera_info(calibration, image.header.frame_id)))
    return shown


def run(map_name, heights, count, out=print):
    """Fly both trackers over ``map_name`` at each of ``heights``; returns the table's rows."""
    rows = []
    with own_master() as port:
        env = master_env(port)
        os.environ.update(ROS_MASTER_URI=env["ROS_MASTER_URI"], ROS_IP=env["ROS_IP"])
        rospy.init_node("tracker_bench", anonymous=True, disable_signals=True)
        trackers = [Tracker(f"tracker_{index}", window, env) for index, (_, window) in enumerate(VARIANTS)]
        try:
            deadline = time.monotonic() + 30.0
            while not all(tracker.connected() for tracker in trackers):
                if time.monotonic() > deadline:
                    raise RuntimeError("the trackers did not subscribe within 30 s")
                time.sleep(0.1)
            time.sleep(1.0)
            for height in heights:
                shown = frames(map_name, height, count)
                walls = [[] for _ in trackers]
                cpu = [cpu_seconds(tracker.process.pid) for tracker in trackers]
                poses = [tracker.poses for tracker in trackers]
                for image, info in shown:
                    for tracker, wall in zip(trackers, walls):
                        image.header.stamp = info.header.stamp = rospy.Time.from_sec(time.time())
                        seconds = tracker.show(image, info)
                        if seconds is None:
                            raise RuntimeError(f"{tracker.process.args[1]} gave no status within {STATUS_TIMEOUT:g} s")
                        wall.append(seconds)
                time.sleep(0.2)  # the last poses arrive
                for (label, _), tracker, wall, cpu0, poses0 in zip(VARIANTS, trackers, walls, cpu, poses):
                    rows.append({"height_m": height, "search": label, "search_window": tracker.search_window,
                                 "cpu_ms_per_frame": 1e3 * (cpu_seconds(tracker.process.pid) - cpu0) / count,
                                 "wall_ms_median": 1e3 * float(np.median(wall)),
                                 "wall_ms_p95": 1e3 * float(np.percentile(wall, 95)),
                                 "frames_with_pose": tracker.poses - poses0, "frames": count})
                    out("| {height_m:.1f} | {search} ({search_window:g}) | {cpu_ms_per_frame:.1f} | {wall_ms_median:.1f} | "
                        "{wall_ms_p95:.1f} | {frames_with_pose} of {frames} |".format(**rows[-1]))
        finally:
            for tracker in trackers:
                tracker.stop()
            rospy.signal_shutdown("done")
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--map", default="L", help="the floor of codes flown over (default: L, 0.3 m codes)")
    parser.add_argument("--heights", type=float, nargs="+", default=[1.0, 1.5, 2.0, 2.5], help="[m] above the floor")
    parser.add_argument("--frames", type=int, default=60, help="frames per height (1 cm apart)")
    args = parser.parse_args(rospy.myargv(argv)[1:] if argv is None else argv)
    if args.frames < 1:
        parser.error("--frames must be at least 1")
    if any(height <= 0 for height in args.heights):
        parser.error("--heights must be above the floor (> 0 m)")
    print(f"tracker_bench: map {args.map}, {args.frames} frames per height, each to both trackers in turn")
    print("| height [m] | search (search_window) | CPU ms per frame | wall ms median | wall ms p95 | frames with a pose |")
    print("|---|---|---|---|---|---|")
    run(args.map, args.heights, args.frames)
