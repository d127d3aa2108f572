"""qr_marker (§4.1.2): the drone's absolute position from a QR code the bottom camera tracks.

Subscribes /visp_auto_tracker/object_position (the code's pose in the camera frame),
/visp_auto_tracker/code_message (its payload "x,y,z", the code's position in world) and
ardrone/imu (the attitude, heading relative to the start pose, i.e. in odom).  Publishes
/landmark_odom (nav_msgs/Odometry in ~world_frame, child ~base_frame).  Parameters
(config/qr_marker.yaml): ~world_frame, ~odom_frame, ~base_frame, ~attitude_source (imu, as the
thesis uses the heading; or code, from the code's own orientation), ~imu_agreement [rad] (an IMU
attitude that is no rotation or lies this far from odometry/filtered's places the fix with the
estimate's: localization.landmarks.trusted_attitude), ~sigma_at_1m [m],
~max_message_age [s] and ~max_pair_wait [s] (a pose is paired with a payload only when the
payloads just before and just after it name the same code: localization.landmarks.PayloadPairing),
~stamp_history [s] and ~attitude_tolerance [s] (the IMU's attitude and the estimate are read at the
image's stamp, not at the fix's arrival), ~payload_tolerance [m],
~jump_gate/{base, drift_speed, agree, filter_sigmas, blind_speed, blind_after} (a fix far from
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
    PayloadPairing,
    attitude_from_code,
    base_position,
    position_variance,
    trusted_attitude,
)
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame, lookup_transform
from dron_path.ros.latest_message import RecentMessages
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
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.pairing = PayloadPairing(config["max_message_age"], config["max_pair_wait"])
        self.lock = threading.Lock()  # the two topics arrive on their own threads
        self.attitude_tolerance = float(config["attitude_tolerance"])
        # 200 Hz and 50 Hz, kept raw and read at the fixes' stamps and rate
        self.imu = RecentMessages("ardrone/imu", Imu, config["stamp_history"])
        self.gate = JumpGate(**config["jump_gate"])
        self.estimate = RecentMessages("odometry/filtered", Odometry, config["stamp_history"])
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
        payload = None  # the tracker publishes an empty message while it sees no code
        if message.data:
            try:
                payload = parse_payload(message.data)
                self.codes.check(payload)
            except ValueError as error:  # the poses beside it are that code's: none pairs with it
                rospy.logwarn_throttle(5.0, f"qr_marker: dropped: {error}")
                payload = None
        with self.lock:
            decided = self.pairing.payload(rospy.get_time(), payload)
        for stamped, code in decided:
            self._fix(stamped, code)

    def on_pose(self, stamped):
        with self.lock:  # it waits for the payload after it (PayloadPairing)
            self.pairing.pose(rospy.get_time(), stamped)

    def _near(self, history, stamp, tolerance):
        """``history``'s message nearest ``stamp`` [s] within ``tolerance``, else its newest (or None)."""
        message = history.at(stamp, tolerance)
        return history.message if message is None else message

    def _lookup(self, target, source, stamp):
        transform = lookup_transform(self.tf_buffer, target, source, stamp).transform
        t = transform.translation
        return rotation_of(transform.rotation).as_matrix(), np.array([t.x, t.y, t.z])

    def _imu_attitude(self, stamp):
        """The attitude (x, y, z, w) in odom at ``stamp`` [s] to place a fix with: the IMU's, or the
        estimate's while the IMU's is no rotation or disagrees with it by over imu_agreement
        (trusted_attitude); None: neither.  At 2.5 m up a 5 deg change of tilt between the image and
        the fix's arrival moves the fix 0.2 m."""
        def quaternion(message):
            q = None if message is None else message.orientation
            return None if q is None else [q.x, q.y, q.z, q.w]
        imu = self._near(self.imu, stamp, self.attitude_tolerance)
        estimate = self._near(self.estimate, stamp, self.attitude_tolerance)
        if estimate is not None and estimate.header.frame_id.lstrip("/") != self.odom_frame:
            estimate = None  # the IMU's heading is in odom: another frame's attitude is no reference
        chosen, source = trusted_attitude(quaternion(imu), quaternion(estimate and estimate.pose.pose),
                                          self.imu_agreement)
        if source == "estimate" and imu is not None:
            rospy.logwarn_throttle(5.0, "qr_marker: the IMU's attitude is no rotation or over %g rad from the "
                                   "estimate's: placing the fix with the estimate's", self.imu_agreement)
        return chosen

    def _estimate(self, stamp):
        """(the estimate's position in world at ``stamp`` [s], its horizontal position std [m]), or
        (None, 0) (none yet, or not in world)."""
        odometry = self._near(self.estimate, stamp, self.attitude_tolerance)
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
                quaternion = self._imu_attitude(stamped.header.stamp.to_sec())
                if quaternion is None:
                    return
                world_odom, _ = self._lookup(self.world_frame, self.odom_frame, rospy.Time(0))
                attitude = world_odom @ Rotation.from_quat(quaternion).as_matrix()
        except tf2_ros.TransformException as error:
            rospy.logwarn_throttle(5.0, f"qr_marker: {error}")
            return
        base = base_position(code_position, t_co, mount_rotation, mount_translation, attitude)
        estimate, spread = self._estimate(stamped.header.stamp.to_sec())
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
