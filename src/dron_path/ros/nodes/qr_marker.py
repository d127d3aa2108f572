"""qr_marker (§4.1.2): the drone's absolute position from a QR code the bottom camera tracks.

Subscribes /visp_auto_tracker/object_position (the code's pose in the camera frame),
/visp_auto_tracker/code_message (its payload "x,y,z", the code's position in world) and
ardrone/imu (the attitude, heading relative to the start pose, i.e. in odom).  Publishes
/landmark_odom (nav_msgs/Odometry in ~world_frame, child ~base_frame).  Parameters
(config/qr_marker.yaml): ~world_frame, ~odom_frame, ~base_frame, ~attitude_source (imu, as the
thesis uses the heading; or code, from the code's own orientation), ~imu_agreement [rad] (an IMU
attitude that is no rotation or lies this far from odometry/filtered's places the fix with the
estimate's: localization.landmarks.trusted_attitude), ~sigma_at_1m [m],
~max_message_age [s] (a payload and a pose are paired when they arrive within it, in either
order), ~payload_tolerance [m], ~jump_gate/{base, drift_speed, agree, filter_sigmas, blind_speed, blind_after} (a fix far from
odometry/filtered is held back until a second code agrees: localization.landmarks.JumpGate); and
~map (config/nodes.yaml): a payload that names no code of the map is refused.  An unparsable or
refused payload is dropped with a throttled warning and changes nothing.
"""
import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu
from std_msgs.msg import String

from dron_path import settings
from dron_path.localization.landmarks import (
    JumpGate,
    MapCodes,
    attitude_from_code,
    base_position,
    position_variance,
    trusted_attitude,
)
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame, lookup_transform
from dron_path.ros.latest_message import LatestMessage
from dron_path.ros.messages import odometry_msg
from dron_path.ros.publisher import Publisher
from dron_path.world.maps import load_map
from dron_path.world.qr_markers import parse_payload


def rotation_of(q):
    return Rotation.from_quat([q.x, q.y, q.z, q.w])


PARAMETERS = settings.Parameters("qr_marker", files=[("qr_marker.yaml", None)])


class QrMarker:
    def __init__(self, config):
        floor = load_map(config["map"])
        self.codes = MapCodes([marker.position for marker in floor.qr_markers], config["payload_tolerance"], floor.name)
        self.world_frame, self.odom_frame = config["world_frame"], config["odom_frame"]
        self.base_frame = config["base_frame"]
        self.attitude_source = settings.choice(config["attitude_source"], ("imu", "code"), "~attitude_source")
        self.sigma_at_1m = config["sigma_at_1m"]
        self.imu_agreement = float(config["imu_agreement"])
        self.max_message_age = config["max_message_age"]
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.code = None      # (arrival [s], (x, y, z)) of the last payload that parsed
        self.pending = None   # (arrival [s], PoseStamped): a pose that came before its payload
        self.lock = threading.Lock()  # the two topics arrive on their own threads
        self.imu = LatestMessage("ardrone/imu", Imu)  # 200 Hz, read at the fixes' rate
        self.gate = JumpGate(**config["jump_gate"])
        self.estimate = LatestMessage("odometry/filtered", Odometry)  # 50 Hz, read at the fixes' rate
        # the dead-reckoning's arrivals (200 Hz): its outages widen the jump gate (JumpGate.dead_reckoning)
        rospy.Subscriber("ardrone/odometry", rospy.AnyMsg, self.on_dead_reckoning, queue_size=1)
        self.in_world = PoseInFrame(self.world_frame)
        self.publisher = Publisher("/landmark_odom", Odometry, queue_size=10)
        rospy.Subscriber("/visp_auto_tracker/code_message", String, self.on_code, queue_size=5)
        rospy.Subscriber("/visp_auto_tracker/object_position", PoseStamped, self.on_pose, queue_size=5)

    def on_dead_reckoning(self, _message):
        with self.lock:
            self.gate.dead_reckoning(rospy.get_time())

    def on_code(self, message):
        if not message.data:
            return  # the tracker publishes an empty message while it sees no code
        try:
            payload = parse_payload(message.data)
            self.codes.check(payload)
        except ValueError as error:
            rospy.logwarn_throttle(5.0, f"qr_marker: dropped: {error}")
            with self.lock:  # the pose that comes with it is that code's, not the last good one's
                self.code = self.pending = None
            return
        now = rospy.get_time()
        with self.lock:
            self.code = (now, payload)
            pending, self.pending = self.pending, None
        # the tracker publishes the pose and the payload of a frame on two topics, in either order
        if pending is not None and now - pending[0] <= self.max_message_age:
            self._fix(pending[1], payload)

    def on_pose(self, stamped):
        now = rospy.get_time()
        with self.lock:
            if self.code is None or now - self.code[0] > self.max_message_age:
                self.pending = (now, stamped)  # its payload may still be on its way
                return
            payload = self.code[1]
        self._fix(stamped, payload)

    def _lookup(self, target, source, stamp):
        transform = lookup_transform(self.tf_buffer, target, source, stamp).transform
        t = transform.translation
        return rotation_of(transform.rotation).as_matrix(), np.array([t.x, t.y, t.z])

    def _imu_attitude(self):
        """The attitude (x, y, z, w) in odom to place a fix with: the IMU's, or the estimate's while the
        IMU's is no rotation or disagrees with it by over imu_agreement (trusted_attitude); None: neither."""
        def quaternion(message):
            q = None if message is None else message.orientation
            return None if q is None else [q.x, q.y, q.z, q.w]
        imu = self.imu.message
        estimate = self.estimate.message
        if estimate is not None and estimate.header.frame_id.lstrip("/") != self.odom_frame:
            estimate = None  # the IMU's heading is in odom: another frame's attitude is no reference
        chosen, source = trusted_attitude(quaternion(imu), quaternion(estimate and estimate.pose.pose),
                                          self.imu_agreement)
        if source == "estimate" and imu is not None:
            rospy.logwarn_throttle(5.0, "qr_marker: the IMU's attitude is no rotation or over %g rad from the "
                                   "estimate's: placing the fix with the estimate's", self.imu_agreement)
        return chosen

    def _estimate(self):
        """(the estimate's position in world, its horizontal position std [m]), or (None, 0) (none
        yet, or not in world)."""
        odometry = self.estimate.message
        if odometry is None:
            return None, 0.0
        try:
            position = np.array(self.in_world.odometry(odometry)[:3])
        except ValueError:  # FrameError too: judged without it
            return None, 0.0
        covariance = odometry.pose.covariance  # x and y variances: the radial std is rotation-free
        spread = float(np.sqrt(max(covariance[0] + covariance[7], 0.0)))
        return position, spread if np.isfinite(spread) else 0.0

    def _fix(self, stamped, code_position):
        """Publish the drone's position from the code's pose ``stamped`` and its payload."""
        position = stamped.pose.position
        t_co = np.array([position.x, position.y, position.z])
        if not np.all(np.isfinite(t_co)):
            rospy.logwarn_throttle(5.0, "qr_marker: dropped a non-finite code pose")
            return
        try:
            mount_rotation, mount_translation = self._lookup(self.base_frame, stamped.header.frame_id, rospy.Time(0))
            if self.attitude_source == "code":
                attitude = attitude_from_code(rotation_of(stamped.pose.orientation).as_matrix(), mount_rotation)
            else:
                quaternion = self._imu_attitude()
                if quaternion is None:
                    return
                world_odom, _ = self._lookup(self.world_frame, self.odom_frame, rospy.Time(0))
                attitude = world_odom @ Rotation.from_quat(quaternion).as_matrix()
        except tf2_ros.TransformException as error:
            rospy.logwarn_throttle(5.0, f"qr_marker: {error}")
            return
        base = base_position(code_position, t_co, mount_rotation, mount_translation, attitude)
        estimate, spread = self._estimate()
        with self.lock:  # fixes come from both topics' threads
            taken, why = self.gate.check(stamped.header.stamp.to_sec(), code_position, base, estimate, spread)
        if not taken:
            rospy.logwarn_throttle(5.0, f"qr_marker: code {np.round(code_position, 2).tolist()}: {why}")
            return
        if why:
            rospy.loginfo(f"qr_marker: code {np.round(code_position, 2).tolist()}: {why}")
        variance = position_variance(float(np.linalg.norm(t_co)), self.sigma_at_1m)
        self.publisher.publish(odometry_msg(stamped.header.stamp, self.world_frame, self.base_frame, base,
                                            Rotation.from_matrix(attitude).as_quat(),
                                            pose_covariance=np.diag([variance] * 3 + [0.01] * 3),
                                            twist_covariance=np.diag([1e6] * 6)))


def main():
    node.run("qr_marker", QrMarker, PARAMETERS)
