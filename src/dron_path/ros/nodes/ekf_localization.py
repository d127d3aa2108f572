"""ekf_localization: robot_localization's ekf_localization_node, its parameters and outputs (§4.1.3).

Parameters: robot_localization's, every key its ekf_localization_node reads (noetic-devel), with its
defaults (config/robot_localization.yaml; dron_path.localization.parameters reads them strictly,
an unknown name refused with the closest known one), and four of our own (the ``*_diagonal`` forms
of the two covariances; the stamp gates ``max_future_stamp``, ``max_stamp_lag``; ``initialpose``).
docs/localization.md lists what each does here.  Inputs odomN, poseN, twistN, imuN; publishes
odometry/filtered (pose in world_frame, twist in base_link_frame_output), accel/filtered with
publish_acceleration, TF world_frame -> base_link_frame (map -> odom when world_frame is map_frame;
inverted with invert_tf), and, with print_diagnostics, /diagnostics.  Measurements in other frames
are brought in through tf2 (waiting up to transform_timeout).  Placed like robot_localization by the
``set_pose`` topic (PoseWithCovarianceStamped) and service (dron_path/SetPose, robot_localization/
SetPose's fields), and by rviz's ``/initialpose``: a pose in any frame tf2 can bring into
world_frame; a zero stamp means now.  Services ``~enable`` (std_srvs/Empty: start a filter that was
disabled_at_startup) and ``~toggle`` (dron_path/ToggleFilterProcessing, robot_localization's: stop
or resume processing measurements).  With use_control, the commanded velocity on ``cmd_vel``
(geometry_msgs/Twist, or TwistStamped with stamped_control) enters the prediction.
"""
import threading

import numpy as np
import rospy
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import (
    AccelWithCovarianceStamped,
    PoseWithCovarianceStamped,
    TransformStamped,
    Twist,
    TwistStamped,
    TwistWithCovarianceStamped,
)
from nav_msgs.msg import Odometry
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu
from std_srvs.srv import Empty, EmptyResponse

from dron_path import settings
from dron_path.localization import parameters
from dron_path.localization.control import ControlInput
from dron_path.localization.ekf import STATE_SIZE, Ekf
from dron_path.localization.measurements import (
    IDENTITY,
    POSE_MEMBERS,
    TWIST_MEMBERS,
    covariance_matrix,
    differential_twist,
    imu_measurement,
    imu_parts,
    map_to_odom,
    pose_measurement,
    relative_to,
    restricted,
    twist_measurement,
)
from dron_path.localization.pipeline import LocalizationFilter
from dron_path.poses import quaternion_from_rpy, quaternion_product, rotation_matrix
from dron_path.ros import node
from dron_path.ros.messages import odometry_msg
from dron_path.ros.publisher import Publisher, TransformBroadcaster
from dron_path.srv import SetPose, SetPoseResponse, ToggleFilterProcessing, ToggleFilterProcessingResponse

KINDS = {"odom": Odometry, "pose": PoseWithCovarianceStamped, "twist": TwistWithCovarianceStamped, "imu": Imu}
# each kind's rejection thresholds: (the suffix, the state members it gates, the measurement's part)
THRESHOLDS = {"odom": {"_pose": "_pose_rejection_threshold", "_twist": "_twist_rejection_threshold"},
              "pose": {"_pose": "_rejection_threshold"}, "twist": {"_twist": "_rejection_threshold"},
              "imu": {"_pose": "_pose_rejection_threshold", "_twist": "_twist_rejection_threshold",
                      "_acceleration": "_linear_acceleration_rejection_threshold"}}


def matrix(config, name):
    """A 15x15 parameter given in full (225 values) or as ``<name>_diagonal`` (15 values)."""
    full = config[name]
    return covariance_matrix(full if full is not None else config[f"{name}_diagonal"], STATE_SIZE)


def with_prefix(prefix, frame):
    """robot_localization's appendPrefix: ``prefix/frame`` (tf2 style, no leading slash)."""
    frame = frame.lstrip("/")
    prefix = prefix.strip("/")
    if not prefix or frame.startswith(prefix + "/"):
        return frame
    return f"{prefix}/{frame}"


class Sensor:
    """One configured input: its topic, kind, update mask and options."""

    def __init__(self, given):
        options = given.options
        self.name, self.kind, self.topic = given.name, given.kind, given.topic
        self.mask = options["_config"]
        self.differential = options.get("_differential", False)
        self.relative = options.get("_relative", False)
        self.queue_size = options["_queue_size"]
        self.nodelay = options["_nodelay"]
        # only this node's messages are taken (ours, not robot_localization's): "" takes any node's; a
        # relative name is the EKF's neighbour (the same namespace), as a topic name would be
        self.publisher = rospy.resolve_name(options["_publisher"]) if options["_publisher"] else ""
        self.refused = set()  # the other nodes whose messages were refused, each named once
        self.use_child_frame = options.get("_pose_use_child_frame", False)
        self.remove_gravity = options.get("_remove_gravitational_acceleration", False)
        self.thresholds = {part: options[suffix] for part, suffix in THRESHOLDS[self.kind].items()}
        self.first_pose = None      # for _relative
        self.previous_pose = None   # for _differential


class DebugLog:
    """robot_localization's debug output: a readable log of the filter's steps in a file."""

    def __init__(self, path):
        self.stream = open(path, "a")  # noqa: SIM115  (open for the node's life)
        self.lock = threading.Lock()

    def __call__(self, text):
        with self.lock:
            self.stream.write(f"[{rospy.get_time():.6f}] {text}\n")
            self.stream.flush()


class EkfLocalization:
    def __init__(self):
        # robot_localization's names over its defaults (config/robot_localization.yaml), strictly
        config, inputs, warnings = parameters.read(rospy.get_param("~", {}))
        for warning in warnings:
            rospy.logwarn("ekf_localization: %s", warning)
        self._frames(config)
        self.frequency = config["frequency"]
        if not self.frequency > 0:
            raise settings.ConfigError(f"~frequency must be positive, got {self.frequency}")
        self.publish_tf, self.invert_tf = config["publish_tf"], config["invert_tf"]
        self.publish_acceleration = config["publish_acceleration"]
        self.permit_corrected = config["permit_corrected_publication"]
        self.print_diagnostics = config["print_diagnostics"]
        self.tf_offset = rospy.Duration.from_sec(config["transform_time_offset"])
        self.tf_timeout = rospy.Duration.from_sec(config["transform_timeout"])
        self.silent_tf = config["silent_tf_failure"] or bool(rospy.get_param("/silent_tf_failure", False))
        self.reset_on_time_jump, self.predict_to_now = config["reset_on_time_jump"], config["predict_to_current_time"]
        self.gravity = config["gravitational_acceleration"]
        initial_state = np.asarray(config["initial_state"], dtype=float)
        if initial_state.shape != (STATE_SIZE,):
            rospy.logwarn("ekf_localization: initial_state must have 15 values, got %d; no initial state is "
                          "applied", initial_state.size)
            initial_state = np.zeros(STATE_SIZE)
        ekf = Ekf(matrix(config, "process_noise_covariance"), matrix(config, "initial_estimate_covariance"),
                  initial_state)
        ekf.dynamic_process_noise = config["dynamic_process_noise_covariance"]
        sensor_timeout = 1.0 / self.frequency if config["sensor_timeout"] is None else config["sensor_timeout"]
        if config["history_length"] and not config["smooth_lagged_data"]:
            rospy.logwarn("ekf_localization: history_length %g given, but smooth_lagged_data is false: lagged data "
                          "will not be smoothed", config["history_length"])
        if config["history_length"] < 0:
            rospy.logwarn("ekf_localization: negative history_length %g: its absolute value is used",
                          config["history_length"])
        self.filter = LocalizationFilter(ekf, sensor_timeout, config["two_d_mode"], config["max_future_stamp"],
                                         config["max_stamp_lag"], config["smooth_lagged_data"],
                                         config["history_length"])
        self.debug = DebugLog(config["debug_out_file"]) if config["debug"] else None
        self.filter.debug = self.debug
        if self.debug is not None:
            self.debug(f"configuration: {config}")
        self.lock = threading.Lock()  # the filter, between the sensors' threads, set_pose and the cycle
        self.refusals = {}  # {input: messages refused from another node than its ~<input>_publisher}
        self.enabled = not config["disabled_at_startup"]  # ~enable
        self.toggled_on = True                             # ~toggle
        self.last_published = -float("inf")
        self.last_now = None
        self.previous_rates = None  # (time, body rates) of the last output, for the angular acceleration
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.tf_broadcaster = TransformBroadcaster()
        self.odometry_pub = Publisher("odometry/filtered", Odometry, synchronous=True)
        self.accel_pub = Publisher("accel/filtered", AccelWithCovarianceStamped, queue_size=1) \
            if self.publish_acceleration else None
        self.diagnostics_pub = Publisher("/diagnostics", DiagnosticArray, queue_size=1) \
            if self.print_diagnostics else None
        self._control(config, sensor_timeout)
        self.sensors = [Sensor(given) for given in inputs]
        for sensor in self.sensors:
            rospy.Subscriber(sensor.topic, KINDS[sensor.kind], self._callback(sensor), queue_size=sensor.queue_size,
                             tcp_nodelay=sensor.nodelay)
        if not self.sensors:
            rospy.logwarn("ekf_localization: no sensors configured (odom0, imu0, pose0, twist0, ...)")
        rospy.loginfo("ekf_localization: %s at %g Hz in %s -> %s%s", ", ".join(f"{s.name} {s.topic}" for s in self.sensors),
                      self.frequency, self.world_frame, self.output_frame,
                      "" if self.enabled else " (disabled until ~enable)")
        rospy.Subscriber("set_pose", PoseWithCovarianceStamped, self.on_set_pose, queue_size=1)
        if config["initialpose"]:  # false where world_to_odom moves odom to it instead
            rospy.Subscriber("/initialpose", PoseWithCovarianceStamped, self.on_set_pose, queue_size=1)
        rospy.Service("set_pose", SetPose, self._set_pose_service)
        rospy.Service("~enable", Empty, self._enable)
        rospy.Service("~toggle", ToggleFilterProcessing, self._toggle)
        # reset: the timers go on when time jumps back (a bag restarted), as robot_localization's
        rospy.Timer(rospy.Duration(1.0 / self.frequency), self.cycle, reset=True)
        if self.print_diagnostics:
            rospy.Timer(rospy.Duration(1.0), self.publish_diagnostics, reset=True)

    def _frames(self, config):
        """REP 105's frames with tf_prefix, checked as robot_localization checks them."""
        prefix = config["tf_prefix"]
        if not prefix:  # robot_localization searches tf_prefix up from its private namespace
            found = rospy.search_param("tf_prefix")
            prefix = rospy.get_param(found) if found else ""
        if not isinstance(prefix, str):
            raise settings.ConfigError(f"tf_prefix must be a string, got {prefix!r}")
        self.map_frame = with_prefix(prefix, config["map_frame"])
        self.odom_frame = with_prefix(prefix, config["odom_frame"])
        self.base_frame = with_prefix(prefix, config["base_link_frame"])
        self.output_frame = with_prefix(prefix, config["base_link_frame_output"] or config["base_link_frame"])
        self.world_frame = with_prefix(prefix, config["world_frame"] or config["odom_frame"])
        if len({self.map_frame, self.odom_frame, self.base_frame}) < 3 or self.output_frame in (self.map_frame,
                                                                                                self.odom_frame):
            raise settings.ConfigError("map_frame, odom_frame and base_link_frame must differ, and "
                                       "base_link_frame_output must be neither map_frame nor odom_frame")
        if self.world_frame not in (self.map_frame, self.odom_frame):
            raise settings.ConfigError(f"world_frame must be map_frame or odom_frame, got {self.world_frame!r}")

    def _control(self, config, sensor_timeout):
        """robot_localization's control term, fed by cmd_vel (docs/localization.md)."""
        self.control = None
        if not config["use_control"]:
            return
        timeout = sensor_timeout if config["control_timeout"] is None else config["control_timeout"]
        deceleration_limits = config["deceleration_limits"] or config["acceleration_limits"]
        deceleration_gains = config["deceleration_gains"] or config["acceleration_gains"]
        self.control = ControlInput(np.asarray(config["control_config"], dtype=bool), timeout,
                                    config["acceleration_limits"], config["acceleration_gains"],
                                    deceleration_limits, deceleration_gains)
        self.filter.ekf.control = self.control
        if config["stamped_control"]:
            rospy.Subscriber("cmd_vel", TwistStamped, lambda m: self._on_command(m.twist, m.header.stamp.to_sec()),
                             queue_size=1)
        else:
            rospy.Subscriber("cmd_vel", Twist, lambda m: self._on_command(m, rospy.get_time()), queue_size=1)

    def _on_command(self, twist, time):
        try:
            with self.lock:
                self.control.set_command([twist.linear.x, twist.linear.y, twist.linear.z, twist.angular.x,
                                          twist.angular.y, twist.angular.z], time)
        except ValueError as error:
            rospy.logwarn_throttle(5.0, f"ekf_localization: cmd_vel: {error}")

    # --- services ------------------------------------------------------------------------------
    def _enable(self, _request):
        if self.enabled:
            rospy.logwarn("ekf_localization: ~enable called, but the filter was enabled already (disabled_at_startup)")
        else:
            rospy.loginfo("ekf_localization: enabled")
            self.enabled = True
        return EmptyResponse()

    def _toggle(self, request):
        if request.on == self.toggled_on:
            rospy.logwarn("ekf_localization: ~toggle asked for the state it is in (%s)", "on" if request.on else "off")
        else:
            rospy.loginfo("ekf_localization: processing %s", "resumed" if request.on else "stopped")
            self.toggled_on = bool(request.on)
        return ToggleFilterProcessingResponse(status=True)

    # --- inputs --------------------------------------------------------------------------------
    def _lookup(self, target_frame, source_frame, stamp):
        return self.tf_buffer.lookup_transform(target_frame, source_frame, stamp, self.tf_timeout).transform

    def _rotation_translation(self, source_frame, target_frame, stamp):
        """(R, t) of ``source_frame`` in ``target_frame``, identity when they are the same."""
        if source_frame in ("", target_frame):
            return IDENTITY, np.zeros(3)
        try:
            transform = self._lookup(target_frame, source_frame, stamp)
        except tf2_ros.ExtrapolationException:  # robot_localization falls back on the latest transform
            transform = self._lookup(target_frame, source_frame, rospy.Time(0))
        q, t = transform.rotation, transform.translation
        return Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix(), np.array([t.x, t.y, t.z])

    def _callback(self, sensor):
        def receive(message):
            if not (self.enabled and self.toggled_on):
                return
            if sensor.publisher and message._connection_header.get("callerid") != sensor.publisher:
                self._refuse(sensor, message._connection_header.get("callerid", "?"))
                return
            try:
                for measurement in self._measurements(sensor, message):
                    with self.lock:
                        accepted, reason = self.filter.enqueue(measurement, now=rospy.get_time())
                    if not accepted:
                        rospy.logwarn_throttle(5.0, f"ekf_localization: dropped {reason}")
            except tf2_ros.TransformException as error:
                if not self.silent_tf:
                    rospy.logwarn_throttle(5.0, f"ekf_localization: {sensor.name}: no transform: {error}")
            except ValueError as error:
                rospy.logwarn_throttle(5.0, f"ekf_localization: {sensor.name}: {error}")
        return receive

    def _refuse(self, sensor, caller):
        """A message on ``sensor``'s topic from another node than its ~<input>_publisher: dropped, and
        the node named the first time."""
        with self.lock:
            first = caller not in sensor.refused
            sensor.refused.add(caller)
            self.refusals[sensor.name] = self.refusals.get(sensor.name, 0) + 1
        if first:
            rospy.logerr(f"ekf_localization: {sensor.name} ({sensor.topic}): refusing the messages of {caller}: "
                         f"only {sensor.publisher}'s are taken (~{sensor.name}_publisher)")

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
            # as robot_localization: the orientation, the rates and the acceleration are gated apart
            for part, measurement in imu_parts(whole, sensor.thresholds):
                if part == "_pose":
                    yield from self._pose_modes(sensor, measurement)
                else:
                    yield measurement
            return
        if sensor.kind in ("odom", "pose") and sensor.mask[:6].any():
            pose = message.pose
            rotation, translation = self._rotation_translation(message.header.frame_id, self.world_frame, stamp)
            p, q = pose.pose.position, pose.pose.orientation
            position, quaternion = (p.x, p.y, p.z), (q.x, q.y, q.z, q.w)
            if sensor.use_child_frame and getattr(message, "child_frame_id", ""):
                position, quaternion = self._child_to_base(position, quaternion, message.child_frame_id, stamp)
            measurement = pose_measurement(time, position, quaternion, np.reshape(pose.covariance, (6, 6)),
                                           sensor.mask, rotation, translation, source + "_pose")
            yield from self._pose_modes(sensor, restricted(measurement, POSE_MEMBERS, sensor.thresholds["_pose"]))
        if sensor.kind in ("odom", "twist") and sensor.mask[6:12].any():
            twist = message.twist
            # an Odometry's twist is in its child frame, a twist message's in its header's; none
            # named means the base frame, as robot_localization reads it
            frame = message.child_frame_id if sensor.kind == "odom" else message.header.frame_id
            rotation, _ = self._rotation_translation(frame or self.base_frame, self.base_frame, stamp)
            v, w = twist.twist.linear, twist.twist.angular
            measurement = twist_measurement(time, (v.x, v.y, v.z), (w.x, w.y, w.z), np.reshape(twist.covariance, (6, 6)),
                                            sensor.mask, rotation, source + "_twist")
            yield restricted(measurement, TWIST_MEMBERS, sensor.thresholds["_twist"])

    def _child_to_base(self, position, quaternion, child_frame, stamp):
        """_pose_use_child_frame: the pose given is the child frame's; the base's follows through tf
        (the base in the child frame), as robot_localization composes them."""
        if child_frame == self.base_frame:
            return position, quaternion
        base_in_child = self._lookup(child_frame, self.base_frame, stamp)
        t, r = base_in_child.translation, base_in_child.rotation
        offset = rotation_matrix(quaternion) @ np.array([t.x, t.y, t.z])
        return (np.asarray(position) + offset, quaternion_product(quaternion, (r.x, r.y, r.z, r.w)))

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
            self._forget_inputs()
            self.last_published = -float("inf")
        rospy.loginfo("ekf_localization: set_pose to %s in %s", np.round(pose, 3).tolist(),
                      self.world_frame)

    def _forget_inputs(self):
        for sensor in self.sensors:
            sensor.first_pose = sensor.previous_pose = None

    # --- the cycle -----------------------------------------------------------------------------
    def cycle(self, _event):
        if not self.enabled:
            return  # robot_localization publishes nothing until ~enable
        now = rospy.get_time()
        ekf = self.filter.ekf
        with self.lock:
            if self.last_now is not None and now < self.last_now and self.reset_on_time_jump:
                rospy.logwarn("ekf_localization: time jumped back %.3f s: the filter is reset", self.last_now - now)
                self.filter.reset()
                self._forget_inputs()
                self.tf_buffer.clear()
                self.last_published, self.previous_rates = -float("inf"), None
            self.last_now = now
            if not self.toggled_on:
                self.filter.queue.clear()  # nothing processed while off; no jump in time on the way back on
                if ekf.initialized:
                    ekf.last_time = max(ekf.last_time, now)
            elif not self.filter.update():
                if self.predict_to_now and ekf.initialized and now > ekf.last_time:
                    ekf.predict(now - ekf.last_time, now)
                    ekf.last_time = now
                else:
                    self.filter.predict_to(now)
            corrected = self.filter.corrected
            if not ekf.initialized or (ekf.last_time <= self.last_published and not self.permit_corrected):
                return  # nothing new: robot_localization does not repeat a stamp unless permitted
            if corrected and self.debug is not None:
                self.debug(f"publishing a state corrected by a lagged measurement, at {ekf.last_time:.6f}")
            self.last_published = max(self.last_published, ekf.last_time)
            x, covariance, time = ekf.state.copy(), ekf.covariance.copy(), ekf.last_time
        stamp = rospy.Time.from_sec(time)
        odometry = odometry_msg(stamp, self.world_frame, self.output_frame, x[0:3], quaternion_from_rpy(*x[3:6]),
                                linear=x[6:9], angular=x[9:12], pose_covariance=covariance[0:6, 0:6],
                                twist_covariance=covariance[6:12, 6:12])
        self.odometry_pub.publish(odometry)
        if self.publish_tf:
            self._publish_tf(odometry)
        if self.accel_pub is not None:
            self._publish_acceleration(stamp, time, x, covariance)

    def _publish_acceleration(self, stamp, time, x, covariance):
        """accel/filtered: the state's linear acceleration, and the body rates' change since the last
        output as the angular one (robot_localization differentiates them too)."""
        accel = AccelWithCovarianceStamped()
        accel.header.stamp, accel.header.frame_id = stamp, self.output_frame
        a = accel.accel.accel
        a.linear.x, a.linear.y, a.linear.z = (float(v) for v in x[12:15])
        block = np.zeros((6, 6))
        block[:3, :3] = covariance[12:15, 12:15]
        previous, self.previous_rates = self.previous_rates, (time, x[9:12].copy())
        if previous is not None and time > previous[0]:
            dt = time - previous[0]
            a.angular.x, a.angular.y, a.angular.z = (float(v) for v in (x[9:12] - previous[1]) / dt)
            block[3:, 3:] = covariance[9:12, 9:12] * (2.0 / dt ** 2)  # two estimates' difference over dt
        accel.accel.covariance = block.ravel().tolist()
        self.accel_pub.publish(accel)

    def _publish_tf(self, odometry):
        transform = TransformStamped()
        transform.header.stamp = odometry.header.stamp + self.tf_offset
        p, q = odometry.pose.pose.position, odometry.pose.pose.orientation
        if self.world_frame == self.odom_frame or self.invert_tf:
            transform.header.frame_id, transform.child_frame_id = self.world_frame, self.output_frame
            transform.transform.translation.x, transform.transform.translation.y, transform.transform.translation.z = p.x, p.y, p.z
            transform.transform.rotation = q
            if self.invert_tf:  # base -> world, as robot_localization's invert_tf
                inverse_rotation = (-q.x, -q.y, -q.z, q.w)
                t = -(rotation_matrix(inverse_rotation) @ np.array([p.x, p.y, p.z]))
                transform.header.frame_id, transform.child_frame_id = self.output_frame, self.world_frame
                transform.transform.translation.x, transform.transform.translation.y, transform.transform.translation.z = t
                r = transform.transform.rotation
                r.x, r.y, r.z, r.w = inverse_rotation
        else:  # map -> odom = (map -> base) * (odom -> base)^-1, as REP 105 wants
            try:
                odom_base = self.tf_buffer.lookup_transform(self.odom_frame, self.base_frame, rospy.Time(0))
            except tf2_ros.TransformException as error:
                if not self.silent_tf:
                    rospy.logwarn_throttle(5.0, f"ekf_localization: cannot publish {self.map_frame} -> "
                                                f"{self.odom_frame}: {error}")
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
        status = DiagnosticStatus(name=f"{rospy.get_name().lstrip('/')}: measurements", hardware_id="none")
        dropped = sum(self.filter.dropped.values())
        status.level = DiagnosticStatus.WARN if dropped or self.refusals else DiagnosticStatus.OK
        status.message = self.filter.last_problem or "all measurements used"
        status.values = [KeyValue(f"dropped {source}", str(n)) for source, n in self.filter.dropped.items()] + \
            [KeyValue(f"refused {name} (another node)", str(n)) for name, n in self.refusals.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = rospy.Time.now()
        self.diagnostics_pub.publish(array)


def main():
    node.run("ekf_localization", EkfLocalization)
