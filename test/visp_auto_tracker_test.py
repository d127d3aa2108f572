#!/usr/bin/env python3
"""rostest: visp_auto_tracker's pose of a rendered code, and qr_marker's fix of the drone from it."""
import math
import threading
import unittest
from pathlib import Path

import numpy as np
import rospy
import rostest
import yaml
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import CameraInfo, Image, Imu
from std_msgs.msg import Int8, String

from dron_path.localization.landmarks import OBJECT_IN_WORLD
from dron_path.sim.simulator import Simulator
from dron_path.world.maps import load_map

CONFIG = Path(__file__).resolve().parents[1] / "config" / "simulator.yaml"


class Latest:
    def __init__(self, topic, kind):
        self.messages, self.event = [], threading.Event()
        rospy.Subscriber(topic, kind, self._store, queue_size=10)

    def _store(self, message):
        self.messages.append(message)
        self.event.set()

    def after(self, stamp, timeout=5.0):
        deadline = rospy.get_time() + timeout
        while rospy.get_time() < deadline:
            for message in reversed(self.messages):
                if getattr(message, "header", None) is None or message.header.stamp >= stamp:
                    return message
            rospy.sleep(0.02)
        return None


class TrackerRig:
    """The simulator rendering the bottom camera of map ``MAP`` into the tracker, and its outputs."""

    MAP = "square"

    @classmethod
    def setUpClass(cls):
        config = yaml.safe_load(CONFIG.read_text())
        config["noise"] = {}
        cls.sim = Simulator(load_map(cls.MAP), config)
        cls.camera = cls.sim.cameras["bottom"]
        cls.image_pub = rospy.Publisher("/ardrone/bottom/image_raw", Image, queue_size=1)
        cls.info_pub = rospy.Publisher("/ardrone/bottom/camera_info", CameraInfo, queue_size=1)
        cls.imu_pub = rospy.Publisher("/ardrone/imu", Imu, queue_size=1)
        cls.pose = Latest("/visp_auto_tracker/object_position", PoseStamped)
        cls.message = Latest("/visp_auto_tracker/code_message", String)
        cls.status = Latest("/visp_auto_tracker/status", Int8)
        cls.landmark = Latest("/landmark_odom", Odometry)
        rospy.sleep(2.0)

    def show(self, position, yaw, repeat=8):
        """Render the bottom camera with the drone at ``position``, ``yaw``; publish it ``repeat`` times.
        ``shown_from`` is the second-last frame's stamp: a view that jumps is not a flight, and the
        tracker may take a few frames to find its code (its search starts at the last code's size)."""
        self.sim.place(position, yaw)
        pixels = self.sim.render("bottom")
        calibration = self.camera.calibration
        stamp = None
        for index in range(repeat):
            stamp = rospy.Time.now()
            if index == max(0, repeat - 2):
                self.shown_from = stamp  # qr_marker pairs a frame's pose once the payloads around it agree:
                # the last frame's fix may wait for a next frame that never comes, an earlier one's does not
            image = Image(height=calibration.height, width=calibration.width, encoding="rgb8",
                          step=3 * calibration.width, data=pixels.tobytes())
            image.header.stamp, image.header.frame_id = stamp, "ardrone_base_bottomcam"
            info = CameraInfo(width=calibration.width, height=calibration.height, K=calibration.K.ravel().tolist(),
                              P=calibration.P.ravel().tolist(), R=calibration.R.ravel().tolist(), D=[0.0] * 5,
                              distortion_model="plumb_bob")
            info.header = image.header
            imu = Imu()
            imu.header.stamp = stamp
            q = Rotation.from_euler("xyz", [0, 0, yaw - self.sim.map.start_pose[3]]).as_quat()
            imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = q
            self.imu_pub.publish(imu)
            self.image_pub.publish(image)
            self.info_pub.publish(info)
            rospy.sleep(0.15)
        return stamp

    def expected(self, marker):
        """The code's true pose in the camera (cMo): translation and rotation."""
        truth = self.sim.truth()
        eye, rotation = self.camera.pose_in_world(truth.position, truth.rotation)
        return rotation.T @ (np.array(marker.position) - eye), rotation.T @ OBJECT_IN_WORLD


class TrackerTest(TrackerRig, unittest.TestCase):
    def test_pose_of_a_code_within_2_cm_and_2_degrees(self):
        markers = {marker.payload: marker for marker in load_map("square").qr_markers}
        results = []
        for payload, height, yaw in (("1.85,1.45,0.00", 1.0, 0.3), ("2.25,2.65,0.00", 1.5, -1.0),
                                     ("3.45,4.25,0.00", 0.8, 2.0)):
            above = markers[payload]
            # a little off a code's centre, so the view is oblique; from higher up several codes are
            # in view and the tracker follows one of them
            stamp = self.show([above.position[0] + 0.05, above.position[1] - 0.04, height], yaw)
            pose = self.pose.after(stamp)
            self.assertIsNotNone(pose, f"no pose near code {payload}")
            self.assertEqual(self.status.after(stamp).data, 3)
            marker = markers[self.message.after(stamp).data]
            t_expected, r_expected = self.expected(marker)
            p, q = pose.pose.position, pose.pose.orientation
            error = np.linalg.norm(np.array([p.x, p.y, p.z]) - t_expected)
            angle = math.degrees((Rotation.from_quat([q.x, q.y, q.z, q.w]) * Rotation.from_matrix(r_expected).inv()).magnitude())
            fix = self.landmark.after(self.shown_from)
            self.assertIsNotNone(fix, "no /landmark_odom")
            self.assertEqual(fix.header.frame_id, "world")
            f = fix.pose.pose.position
            fix_error = np.linalg.norm(np.array([f.x, f.y, f.z]) - self.sim.truth().position)
            rospy.loginfo("tracker: code %s from %.1f m: %.1f mm, %.2f deg; landmark fix %.1f mm", marker.payload,
                          height, 1e3 * error, angle, 1e3 * fix_error)
            results.append((marker.payload, height, error, angle, fix_error))
        for payload, height, error, angle, fix_error in results:
            self.assertLess(error, 0.02, payload)
            self.assertLess(fix_error, 0.03, payload)
            if height <= 1.2:
                # farther up a 0.25 m symbol spans < 60 px and its tilt is ambiguous (the two planar
                # pose solutions); qr_marker takes the attitude from the IMU for that reason
                self.assertLess(angle, 2.0, payload)

    def test_a_code_followed_frame_to_frame_as_the_drone_slides(self):
        # after the first frame zbar looks in the tracked code's region first: every pose published
        # must still be a code's, to 2 cm; a code leaving the frame gives way to another (the
        # full-frame scan), and a frame whose code is cut by the edge may have no pose, never a wrong one
        markers = {marker.payload: marker for marker in load_map("square").qr_markers}
        start = markers["1.85,1.45,0.00"].position
        payloads = []
        for step in range(16):
            stamp = self.show([start[0] + 0.04 * step, start[1] + 0.02, 0.9], 0.4, repeat=1)
            pose = self.pose.after(stamp, timeout=1.0)
            if pose is None:
                continue
            payload = self.message.after(stamp).data
            t_expected, _ = self.expected(markers[payload])
            p = pose.pose.position
            error = np.linalg.norm(np.array([p.x, p.y, p.z]) - t_expected)
            rospy.loginfo("step %d: code %s, %.1f mm", step, payload, 1e3 * error)
            self.assertLess(error, 0.02, (step, payload))
            payloads.append(payload)
        self.assertGreaterEqual(len(payloads), 12, payloads)
        self.assertEqual(payloads[0], "1.85,1.45,0.00")
        self.assertGreater(len(set(payloads)), 1, "the drone slid 0.6 m: another code took over")

    def test_a_code_that_lies_about_its_place_gives_no_fix(self):
        """qr_marker refuses a payload that names no code of the map (a spoofed landmark): the same
        tracked pose with a true payload gives a fix, with one 0.2 m off the grid none."""
        payload_pub = rospy.Publisher("/visp_auto_tracker/code_message", String, queue_size=1)
        pose_pub = rospy.Publisher("/visp_auto_tracker/object_position", PoseStamped, queue_size=1)
        rospy.sleep(1.0)  # the second publishers connect
        true_payload = load_map("square").qr_markers[0].payload
        x, y, z = (float(v) for v in true_payload.split(","))
        for payload, fixes in ((true_payload, True), (f"{x + 0.2:.2f},{y:.2f},{z:.2f}", False)):
            rospy.sleep(1.2)  # beyond max_message_age: no pose pairs with the payload before
            stamp = rospy.Time.now()
            imu = Imu()
            imu.header.stamp, imu.orientation.w = stamp, 1.0
            self.imu_pub.publish(imu)
            code = PoseStamped()
            code.header.stamp, code.header.frame_id = stamp, "ardrone_base_bottomcam"
            code.pose.position.z, code.pose.orientation.x = 1.0, 1.0  # 1 m below the camera, face up
            payload_pub.publish(String(data=payload))
            rospy.sleep(0.05)  # in this order, whatever the connections' latency
            pose_pub.publish(code)
            rospy.sleep(0.05)
            payload_pub.publish(String(data=payload))  # the next frame's: the pose lies between two of one code
            fix = self.landmark.after(stamp, timeout=2.0)
            self.assertEqual(fix is not None, fixes, payload)

    def test_a_code_is_found_high_up_and_again_after_a_climb_or_a_descent(self):
        # the frame is searched by the size of the last code seen (in windows while it was small, else
        # whole): each change of height makes that size wrong by 2-3 times, and the search must
        # still find a code (its pose to 3 cm): coming down within a few frames, its sizes growing
        # after each frame that finds nothing; going up (this view from 1.5 m the whole frame does
        # not read) once the whole frame has failed kWholeFrameTries (30) times.  Meanwhile, after
        # a jump up, the tracker follows the old square by its edges for max_frames_without_code
        # (15) frames, as it would a code zbar lost for a moment: a view that jumps is no flight,
        # and those frames are not judged
        markers = {marker.payload: marker for marker in load_map("square").qr_markers}
        found, last = [], None
        for height in (1.5, 0.7, 1.5, 0.8):  # the square's 0.25 m codes are read up to about 1.5 m
            frames, settle = None, 16 if last is not None and height > last else 0
            last = height
            for frame in range(1, 41):
                stamp = self.show([2.30, 2.70, height], 0.71, repeat=1)
                pose = self.pose.after(stamp, timeout=0.5)
                if pose is None or frame <= settle:
                    continue
                t_expected, _ = self.expected(markers[self.message.after(stamp).data])
                p = pose.pose.position
                error = np.linalg.norm(np.array([p.x, p.y, p.z]) - t_expected)
                self.assertLess(error, 0.03, (height, frame))
                frames = frame
                break
            rospy.loginfo("tracker: from %.1f m a code in frame %s", height, frames)
            found.append((height, frames))
        self.assertTrue(all(frames is not None for _, frames in found), found)
        self.assertTrue(all(frames <= 8 for height, frames in found[1::2]), found)  # came down

    def test_no_code_in_view_means_detect_status_and_empty_message(self):
        stamp = self.show([2.5, 2.5, 0.03], 0.0)     # the camera almost on the floor: no whole code
        self.assertIn(self.status.after(stamp).data, (1, 3, 4))
        self.assertEqual(self.status.after(stamp).data != 3, self.message.after(stamp).data == "")


if __name__ == "__main__":
    rospy.init_node("visp_auto_tracker_test")
    rostest.rosrun("dron_path", "visp_auto_tracker", TrackerTest)
