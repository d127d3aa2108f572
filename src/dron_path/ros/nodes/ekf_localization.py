"""ekf_localization: robot_localization's ekf_localization_node, its parameters and outputs (§4.1.3).

Parameters (robot_localization's names and meanings): frequency [Hz], sensor_timeout [s],
two_d_mode, map_frame, odom_frame, base_link_frame, world_frame (default odom_frame), publish_tf,
odomN / poseN / twistN / imuN topics with _config (15 booleans), _differential, _relative,
_queue_size, _pose_rejection_threshold, _twist_rejection_threshold (Mahalanobis) and (imu)
_remove_gravitational_acceleration, gravitational_acceleration, and three of our own (stamp gates:
max_future_stamp, max_stamp_lag [s]; initialpose: listen to rviz's /initialpose, default true),
process_noise_covariance and initial_estimate_covariance (225 values, or 15 diagonal values under
*_diagonal), initial_state (15 values; any other length is ignored with a warning, as
robot_localization does); their defaults are robot_localization's, in config/robot_localization.yaml
(dron_path.localization.parameters reads them).  Publishes odometry/filtered (pose in world_frame, twist in
base_link_frame) and TF world_frame -> base_link_frame (or map -> odom when world_frame is map),
and diagnostics on /diagnostics.  Measurements in other frames are brought in through tf2.
Placed like robot_localization by the ``set_pose`` topic (PoseWithCovarianceStamped) and service
(dron_path/SetPose, robot_localization/SetPose's fields), and by rviz's ``/initialpose``: a pose in
any frame tf2 can bring into world_frame; a zero stamp means now.
"""
import threading
from dataclasses import replace

import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped, TwistWithCovarianceStamped
from nav_msgs.msg import Odometry
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu

from dron_path.localization import parameters
from dron_path.localization.ekf import STATE_SIZE, Ekf
from dron_path.localization.measurements import (
    IDENTITY,
    covariance_matrix,
    differential_twist,
    imu_measurement,
    map_to_odom,
    parse_config,
    pose_measurement,
    relative_to,
    twist_measurement,
)
from dron_path.localization.pipeline import LocalizationFilter
from dron_path.poses import quaternion_from_rpy
from dron_path.ros import node
from dron_path.ros.conversions import lookup_transform
from dron_path.ros.messages import odometry_msg
from dron_path.ros.publisher import Publisher
from dron_path.srv import SetPose, SetPoseResponse

KINDS = {"odom": Odometry, "pose": PoseWithCovarianceStamped, "twist": TwistWithCovarianceStamped, "imu": Imu}


def matrix(config, name):
    """A 15x15 parameter given in full (225 values) or as ``<name>_diagonal`` (15 values)."""
    full = config[name]
    return covariance_matrix(full if full is not None else config[f"{name}_diagonal"], STATE_SIZE)


class Sensor:
    """One configured input: its topic, kind, update mask and options."""

    def __init__(self, given):
        options = given.options
        self.name, self.kind, self.topic = given.name, given.kind, given.topic
        self.mask = parse_config(options["_config"])
        self.differential = options["_differential"]
        self.relative = options["_relative"]
        self.queue_size = options["_queue_size"]
        self.remove_gravity = options["_remove_gravitational_acceleration"]
        self.pose_rejection = options["_pose_rejection_threshold"]
        self.twist_rejection = options["_twist_rejection_threshold"]
        self.first_pose = None      # for _relative
        self.previous_pose = None   # for _differential


class EkfLocalization:
    def __init__(self):
        # robot_localization's names over its defaults (config/robot_localization.yaml), strictly
        config, inputs = parameters.read(rospy.get_param("~", {}))
        self.frequency = config["frequency"]
        self.map_frame, self.odom_frame = config["map_frame"], config["odom_frame"]
        self.base_frame = config["base_link_frame"]
        self.world_frame = config["world_frame"] if config["world_frame"] is not None else self.odom_frame
        self.publish_tf = config["publish_tf"]
        self.gravity = config["gravitational_acceleration"]
        initial_state = np.asarray(config["initial_state"], dtype=float)
        if initial_state.shape != (STATE_SIZE,):
            rospy.logwarn("ekf_localization: initial_state must have 15 values, got %d; no initial state is "
                          "applied", initial_state.size)
            initial_state = np.zeros(STATE_SIZE)
        ekf = Ekf(matrix(config, "process_noise_covariance"), matrix(config, "initial_estimate_covariance"),
                  initial_state)
        sensor_timeout = config["sensor_timeout"]
        self.filter = LocalizationFilter(ekf, 1.0 / self.frequency if sensor_timeout is None else sensor_timeout,
                                         config["two_d_mode"], config["max_future_stamp"], config["max_stamp_lag"])
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.tf_broadcaster = tf2_ros.TransformBroadcaster()
        self.odometry_pub = Publisher("odometry/filtered", Odometry, synchronous=True)
        self.diagnostics_pub = Publisher("/diagnostics", DiagnosticArray, queue_size=1)
        self.sensors = [Sensor(given) for given in inputs]
        for sensor in self.sensors:
            rospy.Subscriber(sensor.topic, KINDS[sensor.kind], self._callback(sensor), queue_size=sensor.queue_size)
        if not self.sensors:
            rospy.logwarn("ekf_localization: no sensors configured (odom0, imu0, pose0, twist0, ...)")
        rospy.loginfo("ekf_localization: %s at %g Hz in %s -> %s", ", ".join(f"{s.name} {s.topic}" for s in self.sensors),
                      self.frequency, self.world_frame, self.base_frame)
        self.last_published = -float("inf")
        self.lock = threading.Lock()  # the filter, between the sensors' threads, set_pose and the cycle
        rospy.Subscriber("set_pose", PoseWithCovarianceStamped, self.on_set_pose, queue_size=1)
        if config["initialpose"]:  # false where world_to_odom moves odom to it instead
            rospy.Subscriber("/initialpose", PoseWithCovarianceStamped, self.on_set_pose, queue_size=1)
        rospy.Service("set_pose", SetPose, self._set_pose_service)
        rospy.Timer(rospy.Duration(1.0 / self.frequency), self.cycle)
        rospy.Timer(rospy.Duration(1.0), self.publish_diagnostics)

    # --- inputs --------------------------------------------------------------------------------
    def _rotation_translation(self, source_frame, target_frame, stamp):
        """(R, t) of ``source_frame`` in ``target_frame``, identity when they are the same."""
        if source_frame in ("", target_frame):
            return IDENTITY, np.zeros(3)
        transform = lookup_transform(self.tf_buffer, target_frame, source_frame, stamp).transform
        q, t = transform.rotation, transform.translation
        return Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix(), np.array([t.x, t.y, t.z])

    def _callback(self, sensor):
        def receive(message):
            try:
                for measurement in self._measurements(sensor, message):
                    with self.lock:
                        accepted, reason = self.filter.enqueue(measurement, now=rospy.get_time())
                    if not accepted:
                        rospy.logwarn_throttle(5.0, f"ekf_localization: dropped {reason}")
            except tf2_ros.TransformException as error:
                rospy.logwarn_throttle(5.0, f"ekf_localization: {sensor.name}: no transform: {error}")
            except ValueError as error:
                rospy.logwarn_throttle(5.0, f"ekf_localization: {sensor.name}: {error}")
        return receive

    def _measurements(self, sensor, message):
        """The Measurements one message gives (pose and twist parts are separate, as in robot_localization)."""
        stamp = message.header.stamp
        time = stamp.to_sec()
        source = sensor.name
        if sensor.kind == "imu":
            rotation, _ = self._rotation_translation(message.header.frame_id, self.base_frame, stamp)
            o, w, a = message.orientation, message.angular_velocity, message.linear_acceleration
            whole = imu_measurement(time, (o.x, o.y, o.z, o.w), message.orientation_covariance, (w.x, w.y, w.z),
                                    message.angular_velocity_covariance, (a.x, a.y, a.z),
                                    message.linear_acceleration_covariance, sensor.mask, sensor.remove_gravity,
                                    rotation, self.filter.ekf.state[3:6], self.gravity, source)
            # as robot_localization: the orientation and the rates are gated apart, each by its threshold
            for part, members, threshold in (("_pose", slice(3, 6), sensor.pose_rejection),
                                             ("_twist", slice(9, 15), sensor.twist_rejection)):
                update = np.zeros_like(whole.update)
                update[members] = whole.update[members]
                if update.any():
                    yield replace(whole, update=update, source=source + part, rejection_threshold=threshold)
            return
        if sensor.kind in ("odom", "pose") and sensor.mask[:6].any():
            pose = message.pose
            rotation, translation = self._rotation_translation(message.header.frame_id, self.world_frame, stamp)
            p, q = pose.pose.position, pose.pose.orientation
            measurement = pose_measurement(time, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w),
                                           np.reshape(pose.covariance, (6, 6)), sensor.mask, rotation, translation,
                                           source + "_pose")
            measurement.update[6:] = False
            measurement.rejection_threshold = sensor.pose_rejection
            yield from self._pose_modes(sensor, measurement)
        if sensor.kind in ("odom", "twist") and sensor.mask[6:12].any():
            twist = message.twist
            child = getattr(message, "child_frame_id", "") or message.header.frame_id
            rotation, _ = self._rotation_translation(child, self.base_frame, stamp)
            v, w = twist.twist.linear, twist.twist.angular
            measurement = twist_measurement(time, (v.x, v.y, v.z), (w.x, w.y, w.z), np.reshape(twist.covariance, (6, 6)),
                                            sensor.mask, rotation, source + "_twist")
            measurement.update[:6] = False
            measurement.update[12:] = False
            measurement.rejection_threshold = sensor.twist_rejection
            yield measurement

    def _pose_modes(self, sensor, measurement):
        """_relative: poses from the first one; _differential: consecutive poses as velocities."""
        if sensor.relative:
            if sensor.first_pose is None:
                sensor.first_pose = measurement.values[:6].copy()
            relative_to(measurement, sensor.first_pose)
        if not sensor.differential:
            yield measurement
            return
        previous, sensor.previous_pose = sensor.previous_pose, measurement
        if previous is not None:
            differential = differential_twist(previous, measurement, sensor.mask)
            if differential is not None:
                yield differential

    # --- placing the filter ------------------------------------------------------------------------
    def on_set_pose(self, message):
        """Place the filter at a PoseWithCovarianceStamped (set_pose topic, /initialpose)."""
        try:
            self.set_pose(message)
        except (tf2_ros.TransformException, ValueError) as error:
            rospy.logerr(f"ekf_localization: set_pose refused: {error}")

    def _set_pose_service(self, request):
        try:
            self.set_pose(request.pose)
        except (tf2_ros.TransformException, ValueError) as error:
            raise rospy.ServiceException(f"set_pose refused: {error}") from None
        return SetPoseResponse()

    def set_pose(self, message):
        """The pose brought into world_frame (position, orientation and covariance rotated), then
        robot_localization's set_pose; ValueError or a TransformException when it cannot be used."""
        stamp = message.header.stamp if not message.header.stamp.is_zero() else rospy.Time.now()
        rotation, translation = self._rotation_translation(message.header.frame_id, self.world_frame, rospy.Time(0))
        p, q = message.pose.pose.position, message.pose.pose.orientation
        quaternion = np.array([q.x, q.y, q.z, q.w])
        if not np.all(np.isfinite(quaternion)) or abs(np.linalg.norm(quaternion) - 1.0) > 1e-3:
            raise ValueError(f"orientation is not a unit quaternion: {quaternion.round(4).tolist()}")
        placed = pose_measurement(stamp.to_sec(), (p.x, p.y, p.z), quaternion, message.pose.covariance,
                                  np.arange(STATE_SIZE) < 6, rotation, translation, "set_pose")
        pose = placed.values[:6]
        with self.lock:
            self.filter.set_pose(placed.time, pose, placed.covariance[:6, :6])
            for sensor in self.sensors:
                sensor.first_pose = sensor.previous_pose = None
            self.last_published = -float("inf")
        rospy.loginfo("ekf_localization: set_pose to %s in %s", np.round(pose, 3).tolist(),
                      self.world_frame)

    # --- the cycle -----------------------------------------------------------------------------
    def cycle(self, _event):
        now = rospy.get_time()
        ekf = self.filter.ekf
        with self.lock:
            if not self.filter.update():
                self.filter.predict_to(now)
            if not ekf.initialized or ekf.last_time <= self.last_published:
                return  # nothing new: robot_localization does not repeat a stamp either
            self.last_published = ekf.last_time
            x, covariance = ekf.state.copy(), ekf.covariance.copy()
        stamp = rospy.Time.from_sec(self.last_published)
        odometry = odometry_msg(stamp, self.world_frame, self.base_frame, x[0:3], quaternion_from_rpy(*x[3:6]),
                                linear=x[6:9], angular=x[9:12], pose_covariance=covariance[0:6, 0:6],
                                twist_covariance=covariance[6:12, 6:12])
        self.odometry_pub.publish(odometry)
        if self.publish_tf:
            self._publish_tf(odometry)

    def _publish_tf(self, odometry):
        transform = TransformStamped()
        transform.header.stamp = odometry.header.stamp
        p, q = odometry.pose.pose.position, odometry.pose.pose.orientation
        if self.world_frame == self.odom_frame:
            transform.header.frame_id, transform.child_frame_id = self.odom_frame, self.base_frame
            transform.transform.translation.x, transform.transform.translation.y, transform.transform.translation.z = p.x, p.y, p.z
            transform.transform.rotation = q
        else:  # map -> odom = (map -> base) * (odom -> base)^-1, as REP 105 wants
            try:
                odom_base = self.tf_buffer.lookup_transform(self.odom_frame, self.base_frame, rospy.Time(0))
            except tf2_ros.TransformException as error:
                rospy.logwarn_throttle(5.0, f"ekf_localization: cannot publish {self.map_frame} -> {self.odom_frame}: {error}")
                return
            t, r = odom_base.transform.translation, odom_base.transform.rotation
            offset, (rx, ry, rz, rw) = map_to_odom((p.x, p.y, p.z), (q.x, q.y, q.z, q.w), (t.x, t.y, t.z),
                                                   (r.x, r.y, r.z, r.w))
            transform.header.frame_id, transform.child_frame_id = self.map_frame, self.odom_frame
            transform.transform.translation.x, transform.transform.translation.y, transform.transform.translation.z = offset
            transform.transform.rotation.x, transform.transform.rotation.y = rx, ry
            transform.transform.rotation.z, transform.transform.rotation.w = rz, rw
        self.tf_broadcaster.sendTransform(transform)

    def publish_diagnostics(self, _event):
        status = DiagnosticStatus(name="ekf_localization: measurements", hardware_id="none")
        dropped = sum(self.filter.dropped.values())
        status.level = DiagnosticStatus.WARN if dropped else DiagnosticStatus.OK
        status.message = self.filter.last_problem or "all measurements used"
        status.values = [KeyValue(f"dropped {source}", str(n)) for source, n in self.filter.dropped.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = rospy.Time.now()
        self.diagnostics_pub.publish(array)


def main():
    node.run("ekf_localization", EkfLocalization)
