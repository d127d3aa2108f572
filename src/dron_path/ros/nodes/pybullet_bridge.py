"""pybullet_bridge: a simulated AR.Drone 2.0 that speaks ardrone_autonomy (stands in for Gazebo).

Parameters (config/simulator.yaml, loaded into ~): ~map (a shipped map's name or a file), ~calibration_dir, the
simulator's keys (physics_rate, real_time_factor, navdata_demo, limits, firmware, cameras, noise,
...), ~publish_rates/{clock,ground_truth,sonar,sonar_front} [Hz] (ground_truth, sonar_front 0: none, as on a
real drone), ~front_sonar/{xyz,min_range} (the forward sonar's mount and floor; its cone and range are
config/coverage.yaml's sonar), ~clock
(sim: publish /clock and stamp with simulated time; wall: stamp with the wall clock at real time, no
/clock, standing in for the real drone behind ardrone_autonomy), ~camera_streams (both, as
tum_simulator; selected: only the camera chosen by togglecam / setcamchannel streams, as the real
drone), ~max_lead and ~lead_wait (stepping waits for odometry/filtered: dron_path.sim.pacing).  Subscribes
cmd_vel, ardrone/{takeoff,land,reset} and, with ~clock sim, odometry/filtered (only to pace itself).
Publishes ardrone/navdata, ardrone/imu, ardrone/mag, sonar_height, sonar_front (the thesis's forward
sonar, sensor_msgs/Range in ardrone_base_link: the nearest surface its cone meets), ground_truth/state, /clock,
ardrone/{front,bottom}/{image_raw,camera_info} and ardrone/{image_raw,camera_info} (the selected
camera), TF from ardrone_base_link to the camera frames.  Services ardrone/togglecam,
ardrone/setcamchannel, ardrone/flattrim, ardrone/setledanimation, ardrone/setflightanimation and
ardrone/setrecord (the driver's types: LEDs and recording answer true and change nothing a
simulation has; a flight animation answers true, as the driver does, and is not flown).  As
ardrone_autonomy, the last /cmd_vel holds until the next.
~interface: tum_simulator (Gazebo's plugins: no odometry of its own, static camera frames, the
frames named ardrone_base_*) or ardrone_autonomy (the real driver, as its ardrone_driver.cpp:
ardrone/odometry from its own dead-reckoning (dron_path.sim.ardrone_driver) and tf odom ->
ardrone_base_link at every navdata, the camera frames on /tf at 10 Hz, every frame named from
~drone_frame_id and ~tf_prefix (searched up the namespace), setcamchannel's channel taken modulo 2).
Fault injection (tests, fault_bench), what a real drone does to its user: ~drop_link (std_srvs/SetBool:
no navdata, IMU, sonar or images out and no command in; the firmware's watchdog hovers the drone),
~drop_link_for (dron_path/DropLink: the same for a while of simulated time, restored by the simulator),
~hide_codes (SetBool: the bottom camera sees a bare floor; planar renderer), ~set_battery
(dron_path/SetBattery).
"""
import threading
import time

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Twist, Vector3Stamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, Imu, Range
from std_msgs.msg import Empty
from std_srvs.srv import Empty as EmptyService
from std_srvs.srv import EmptyResponse, SetBool, SetBoolResponse

from dron_path import settings
from dron_path.ardrone import HOVER, Command
from dron_path.coverage.sonar import SonarCone
from dron_path.mission.log import start_map
from dron_path.msg import Navdata
from dron_path.ros import node
from dron_path.ros.latest_message import LatestMessage, header_stamp
from dron_path.ros.messages import camera_info, odometry_msg, transform_stamped
from dron_path.ros.publisher import Publisher, TransformBroadcaster
from dron_path.sim import simulator
from dron_path.sim.ardrone_driver import (
    CAMERA_TF_RATE,
    FLIGHT_ANIMATIONS,
    LED_ANIMATIONS,
    ODOMETRY_FRAME,
    DriverFrames,
    DriverOdometry,
)
from dron_path.sim.pacing import EstimatePacing
from dron_path.sim.simulator import CALIBRATION_DIR, CameraSelection, Periodic, Simulator
from dron_path.srv import (
    CamSelect,
    CamSelectResponse,
    DropLink,
    DropLinkResponse,
    FlightAnim,
    FlightAnimResponse,
    LedAnim,
    LedAnimResponse,
    RecordEnable,
    RecordEnableResponse,
    SetBattery,
    SetBatteryResponse,
)

NAVDATA_RATE = {True: 15.0, False: 200.0}  # navdata_demo on / off, as the real drone sends it
# the node's own keys (config/nodes.yaml), config/simulator.yaml's and ~ardrone (config/ardrone.yaml's)
PARAMETERS = settings.Parameters("pybullet_bridge", files=simulator.PARAMETERS.files,
                                 nested=simulator.PARAMETERS.nested, whole=simulator.PARAMETERS.whole)
BASE_FRAME = "ardrone_base_link"  # tum_simulator's body frame (the driver's, under its default names)
INTERFACES = ("tum_simulator", "ardrone_autonomy")
WORLD_FRAME = "world"  # the ground truth's frame: the map's


def listened(*publishers):
    """True when any of the publishers has a subscriber."""
    return any(publisher.get_num_connections() > 0 for publisher in publishers)


class Camera:
    """One camera's publishers; renders only when the image is due and someone listens."""

    def __init__(self, name, mounted, frame_id):
        self.name, self.mounted, self.frame_id = name, mounted, frame_id
        self.info = camera_info(mounted.calibration, frame_id)
        self.image_pub = Publisher(f"ardrone/{name}/image_raw", Image, synchronous=True)
        self.info_pub = Publisher(f"ardrone/{name}/camera_info", CameraInfo, synchronous=True)
        self.schedule = Periodic(mounted.rate)


class PyBulletBridge:
    def __init__(self, config):
        simulated = {key: config[key] for key in simulator.PARAMETERS.defaults()}
        self.sim = Simulator(start_map(config["map"], config["resume"]), simulated,
                             config["calibration_dir"] or CALIBRATION_DIR)
        own, config = config, self.sim.config  # the node's keys, and the simulator's as it completed them
        # the limits flown, on the master as a real driver has them in its namespace (preflight checks them)
        rospy.set_param("~ardrone", dict(config["ardrone"]))
        variance = self.sim.noise.variance  # fixed sigmas: the IMU message's covariances once
        self.imu_covariances = tuple(np.diag(v).ravel().tolist() for v in (
            np.concatenate([variance("attitude"), variance("yaw")]), variance("gyro"), variance("accel")))
        self.lock = threading.Lock()
        self.real_time_factor = float(config["real_time_factor"])
        self.clock = settings.choice(config["clock"], ("sim", "wall"), "~clock")
        if self.clock == "wall" and self.real_time_factor != 1.0:
            rospy.logwarn("pybullet_bridge: ~clock wall runs at real time; real_time_factor %g ignored",
                          self.real_time_factor)
            self.real_time_factor = 1.0
        rates = config["publish_rates"]
        self.navdata_schedule = Periodic(NAVDATA_RATE[config["navdata_demo"]])
        truth_rate = float(rates["ground_truth"])
        self.truth_schedule = Periodic(truth_rate) if truth_rate > 0 else None
        self.sonar_schedule = Periodic(float(rates["sonar"]))
        front_rate = float(rates["sonar_front"])
        self.front_sonar_schedule = Periodic(front_rate) if front_rate > 0 else None
        self.clock_schedule = Periodic(float(rates["clock"]))
        # flat out, the simulation waits for the localization (see config/simulator.yaml max_lead)
        self.pacing = EstimatePacing(float(config["max_lead"]), float(config["lead_wait"]))
        if self.clock == "sim" and self.pacing.max_lead > 0:
            # only the stamp matters: read from the raw bytes, the message is never decoded
            self.estimate = LatestMessage("odometry/filtered", Odometry, on_raw=self._on_estimate)
        self.report_schedule = Periodic(1.0 / float(config["report_period"]))
        self.selection = CameraSelection(config["selected_camera"])
        self.camera_streams = settings.choice(config["camera_streams"], ("both", "selected"), "~camera_streams")
        self.sonar_template = Range(radiation_type=Range.ULTRASOUND,
                                    field_of_view=float(config["sonar"]["field_of_view"]),
                                    min_range=self.sim.sonar_range[0], max_range=self.sim.sonar_range[1])
        self.interface = settings.choice(own["interface"], INTERFACES, "~interface")
        self.driver = self.interface == "ardrone_autonomy"
        self.frames = self._frames(own)
        self.sonar_template.header.frame_id = self.frames.base
        # the forward sonar's cone is the coverage model's (config/coverage.yaml sonar): what the
        # optimizer decides each reading saw is the cone it reports
        self.front_cone = SonarCone()
        self.front_sonar_template = Range(radiation_type=Range.ULTRASOUND, field_of_view=2 * self.front_cone.half_angle,
                                          min_range=float(config["front_sonar"]["min_range"]),
                                          max_range=self.front_cone.range)
        self.front_sonar_template.header.frame_id = self.frames.base

        self.clock_pub = Publisher("/clock", Clock, synchronous=True)
        self.navdata_pub = Publisher("ardrone/navdata", Navdata, synchronous=True)
        self.imu_pub = Publisher("ardrone/imu", Imu, synchronous=True)
        self.mag_pub = Publisher("ardrone/mag", Vector3Stamped, synchronous=True)
        self.sonar_pub = Publisher("sonar_height", Range, synchronous=True)
        self.front_sonar_pub = Publisher("sonar_front", Range, synchronous=True)
        self.truth_pub = Publisher("ground_truth/state", Odometry, synchronous=True)
        camera_frames = {"front": self.frames.front_camera, "bottom": self.frames.bottom_camera}
        self.cameras = {name: Camera(name, mounted, camera_frames.get(name, mounted.frame_id))
                        for name, mounted in self.sim.cameras.items()}
        self.selected_image_pub = Publisher("ardrone/image_raw", Image, synchronous=True)
        self.selected_info_pub = Publisher("ardrone/camera_info", CameraInfo, synchronous=True)
        if self.driver:  # what the real driver adds: its odometry, its odom frame, camera frames on /tf
            self.odometry = DriverOdometry()
            self.odometry_pub = Publisher("ardrone/odometry", Odometry, synchronous=True)
            self.tf = TransformBroadcaster()
            self.camera_tf_schedule = Periodic(CAMERA_TF_RATE)
        else:  # tum_simulator's URDF: the cameras fixed on the body, once
            self.static_tf = tf2_ros.StaticTransformBroadcaster()
            self.static_tf.sendTransform(self._camera_transforms(rospy.Time()))

        rospy.Subscriber("cmd_vel", Twist, self.on_cmd_vel, queue_size=1)
        rospy.Subscriber("ardrone/takeoff", Empty, lambda _: self._event("takeoff"), queue_size=1)
        rospy.Subscriber("ardrone/land", Empty, lambda _: self._event("land"), queue_size=1)
        rospy.Subscriber("ardrone/reset", Empty, lambda _: self._event("reset"), queue_size=1)
        rospy.Service("ardrone/togglecam", EmptyService, self.on_togglecam)
        rospy.Service("ardrone/setcamchannel", CamSelect, self.on_setcamchannel)
        rospy.Service("ardrone/flattrim", EmptyService, lambda _: EmptyResponse())  # level by construction
        rospy.Service("ardrone/setledanimation", LedAnim, self.on_led_animation)
        rospy.Service("ardrone/setflightanimation", FlightAnim, self.on_flight_animation)
        rospy.Service("ardrone/setrecord", RecordEnable, self.on_record)
        rospy.Service("~drop_link", SetBool, self.on_drop_link)
        rospy.Service("~drop_link_for", DropLink, self.on_drop_link_for)
        rospy.Service("~hide_codes", SetBool, self.on_hide_codes)
        rospy.Service("~set_battery", SetBattery, self.on_set_battery)
        rospy.loginfo("pybullet_bridge: map %s, %d QR codes, start %s, real_time_factor %g, %s clock, %s interface",
                      self.sim.map.name, len(self.sim.map.qr_markers), self.sim.map.start_pose.round(2).tolist(),
                      self.real_time_factor, self.clock, self.interface)

    def _frames(self, config):
        """The frames the drone's messages and transforms name: tum_simulator's fixed ones, or the
        driver's from ~drone_frame_id and ~tf_prefix (private, else searched up the namespace, as the
        driver's searchParam does)."""
        if not self.driver:
            named = {name: camera.frame_id for name, camera in self.sim.cameras.items()}
            return DriverFrames(BASE_FRAME, named.get("front", "ardrone_base_frontcam"),
                                named.get("bottom", "ardrone_base_bottomcam"), ODOMETRY_FRAME)
        prefix = config["tf_prefix"]
        if not rospy.has_param("~tf_prefix"):
            found = rospy.search_param("tf_prefix")
            prefix = str(rospy.get_param(found)) if found else prefix
        return DriverFrames.of(prefix, config["drone_frame_id"])

    # --- inputs ----------------------------------------------------------------------------
    def on_cmd_vel(self, twist):
        try:
            command = Command.from_twist_values(twist.linear.x, twist.linear.y, twist.linear.z, twist.angular.z)
        except ValueError as error:
            rospy.logwarn_throttle(1.0, f"pybullet_bridge: {error}; hovering")
            command = HOVER
        with self.lock:
            if self.sim.link_up:
                self.sim.driver_command = command

    def _event(self, name):
        with self.lock:
            if not self.sim.link_up:
                rospy.logwarn("pybullet_bridge: %s lost: the link is down", name)
                return
            accepted = getattr(self.sim.firmware, name)()
            state = self.sim.state.name
        if not accepted:
            rospy.logwarn("pybullet_bridge: %s ignored in state %s", name, state)

    def on_togglecam(self, _request):
        rospy.loginfo("pybullet_bridge: camera %s", self.selection.toggle())
        return EmptyResponse()

    def on_setcamchannel(self, request):
        if self.driver:  # the driver takes any channel, modulo the drone's two cameras
            rospy.loginfo("pybullet_bridge: camera %s", self.selection.select(request.channel % 2))
            return CamSelectResponse(result=True)
        try:
            rospy.loginfo("pybullet_bridge: camera %s", self.selection.select(request.channel))
            return CamSelectResponse(result=True)
        except ValueError as error:
            rospy.logwarn("pybullet_bridge: %s", error)
            return CamSelectResponse(result=False)

    def on_led_animation(self, request):
        rospy.loginfo("pybullet_bridge: LED animation %d at %.1f Hz for %d s (the simulated drone has no LEDs)",
                      request.type % LED_ANIMATIONS, abs(request.freq), request.duration)
        return LedAnimResponse(result=True)

    def on_flight_animation(self, request):
        """The driver answers true and leaves the animation to the firmware; the simulated firmware flies none."""
        rospy.logwarn("pybullet_bridge: flight animation %s not flown: the simulated drone flies none (answered "
                      "true, as the driver does)", FLIGHT_ANIMATIONS[request.type % len(FLIGHT_ANIMATIONS)])
        return FlightAnimResponse(result=True)

    def on_record(self, request):
        rospy.loginfo("pybullet_bridge: USB recording %s (the simulated drone has no USB stick)",
                      "started" if request.enable else "stopped")
        return RecordEnableResponse(result=True)

    def on_drop_link_for(self, request):
        try:
            with self.lock:
                self.sim.drop_link(request.seconds)
        except ValueError as error:
            return DropLinkResponse(success=False, message=str(error))
        rospy.logwarn("pybullet_bridge: link dropped for %.1f s of simulated time (fault injection)", request.seconds)
        return DropLinkResponse(success=True, message=f"link down until {self.sim.link_back_at:.2f} s")

    def on_drop_link(self, request):
        with self.lock:
            self.sim.link_up, self.sim.link_back_at = not request.data, None
        rospy.logwarn("pybullet_bridge: link %s (fault injection)", "dropped" if request.data else "back")
        return SetBoolResponse(success=True, message="link down" if request.data else "link up")

    def on_hide_codes(self, request):
        self.sim.codes_hidden = bool(request.data)
        rospy.logwarn("pybullet_bridge: floor codes %s (fault injection)", "hidden" if request.data else "shown")
        return SetBoolResponse(success=True, message="codes hidden" if request.data else "codes shown")

    def on_set_battery(self, request):
        if not 0.0 <= request.percent <= 100.0:  # NaN too
            return SetBatteryResponse(success=False, message=f"percent must be in [0, 100], got {request.percent}")
        with self.lock:
            self.sim.battery = float(request.percent)
        rospy.logwarn("pybullet_bridge: battery set to %.0f %% (fault injection)", request.percent)
        return SetBatteryResponse(success=True, message=f"battery {request.percent:.0f} %")

    # --- outputs ---------------------------------------------------------------------------
    def _camera_transforms(self, stamp):
        """The body -> camera transforms, at the mounts the images are rendered from."""
        return [transform_stamped(stamp, self.frames.base, camera.frame_id, camera.mounted.xyz,
                                  camera.mounted.mount_quaternion) for camera in self.cameras.values()]

    def _publish_driver_odometry(self, stamp, fields):
        """ardrone/odometry (only while someone listens, as the driver) and tf odom -> base, at every navdata."""
        position, quaternion, linear = self.odometry.update(
            stamp.to_sec(), fields["rotX"], fields["rotY"], fields["rotZ"], fields["vx"], fields["vy"], fields["vz"],
            fields["altd"])
        if self.odometry_pub.get_num_connections() > 0:
            self.odometry_pub.publish(odometry_msg(stamp, ODOMETRY_FRAME, self.frames.base, position, quaternion,
                                                   linear=linear))
        self.tf.sendTransform(transform_stamped(stamp, self.frames.odom, self.frames.base, position, quaternion))

    def publish(self, stamp):
        sim = self.sim
        if self.clock == "sim" and self.clock_schedule.due(sim.time):
            self.clock_pub.publish(Clock(clock=stamp))
        if not sim.link_up:  # the world goes on (clock, ground truth); the drone is out of reach
            if self.truth_schedule is not None and self.truth_schedule.due(sim.time):
                self._publish_truth(stamp)
            return
        if self.navdata_schedule.due(sim.time):
            sensors = sim.sensors()
            fields = sim.navdata_fields(sensors)
            navdata = Navdata(**fields)
            navdata.header.stamp, navdata.header.frame_id = stamp, self.frames.base
            self.navdata_pub.publish(navdata)
            if self.driver:
                self._publish_driver_odometry(stamp, fields)
            self._publish_imu(stamp, sensors)
            if self.sonar_schedule.due(sim.time):
                sonar = self.sonar_template
                sonar.header.stamp, sonar.range = stamp, sim.sonar_reading(sensors)
                self.sonar_pub.publish(sonar)
            if self.front_sonar_schedule is not None and self.front_sonar_schedule.due(sim.time):
                front = self.front_sonar_template
                front.header.stamp = stamp
                front.range = sim.front_sonar_reading(self.front_cone.half_angle, self.front_cone.range)
                self.front_sonar_pub.publish(front)
        if self.truth_schedule is not None and self.truth_schedule.due(sim.time):
            self._publish_truth(stamp)
        if self.driver and self.camera_tf_schedule.due(sim.time):
            self.tf.sendTransform(self._camera_transforms(stamp))
        for name, camera in self.cameras.items():
            if not camera.schedule.due(sim.time):
                continue
            selected = self.selection.selected == name
            if not selected and self.camera_streams == "selected":
                continue  # a real AR.Drone 2.0 streams one camera at a time
            if listened(camera.image_pub, camera.info_pub) or (
                    selected and listened(self.selected_image_pub, self.selected_info_pub)):
                self._publish_image(stamp, camera, selected)

    def _publish_imu(self, stamp, sensors):
        imu = Imu()
        imu.header.stamp, imu.header.frame_id = stamp, self.frames.base
        q = imu.orientation
        q.x, q.y, q.z, q.w = sensors["quaternion"]
        w, a = imu.angular_velocity, imu.linear_acceleration
        w.x, w.y, w.z = sensors["angular_velocity"]
        a.x, a.y, a.z = sensors["specific_force"]
        imu.orientation_covariance, imu.angular_velocity_covariance, imu.linear_acceleration_covariance = \
            self.imu_covariances
        self.imu_pub.publish(imu)
        mag = Vector3Stamped()
        mag.header = imu.header
        mag.vector.x, mag.vector.y, mag.vector.z = sensors["magnetic_field"]
        self.mag_pub.publish(mag)

    def _publish_truth(self, stamp):
        truth = self.sim.truth()
        # REP 105: the twist of an Odometry is in child_frame_id
        self.truth_pub.publish(odometry_msg(stamp, WORLD_FRAME, self.frames.base, truth.position, truth.quaternion,
                                            linear=truth.rotation.T @ truth.velocity,
                                            angular=truth.angular_velocity))

    def _publish_image(self, stamp, camera, selected):
        """The camera's image and camera_info; the image is rendered only when someone wants it."""
        camera.info.header.stamp = stamp
        image_pubs = [camera.image_pub] + ([self.selected_image_pub] if selected else [])
        if listened(*image_pubs):
            pixels = self.sim.render(camera.name)
            height, width = pixels.shape[:2]
            image = Image(height=height, width=width, encoding="rgb8", is_bigendian=0, step=3 * width,
                          data=pixels.tobytes())
            image.header.stamp, image.header.frame_id = stamp, camera.frame_id
            for publisher in image_pubs:
                publisher.publish(image)
        camera.info_pub.publish(camera.info)
        if selected:
            self.selected_info_pub.publish(camera.info)

    def _on_estimate(self, raw):
        try:
            stamp = header_stamp(raw)
        except ValueError as error:
            rospy.logwarn_throttle(10.0, f"pybullet_bridge: odometry/filtered: {error}")
            return
        self.pacing.estimate(stamp)

    def _wait_for_the_estimate(self):
        """Hold the simulation for the estimate (dron_path.sim.pacing)."""
        if self.pacing.before_step(self.sim.time, rospy.is_shutdown) == "silent":
            rospy.logwarn_throttle(10.0, "pybullet_bridge: the estimate is %.2f s behind; not waiting for it, keeping "
                                   "the pace so far (%.2f x real time) until it moves", self.sim.time -
                                   self.pacing.gave_up_at, self.pacing.kept_pace or float("inf"))

    # --- the loop --------------------------------------------------------------------------
    def run(self):
        """Step the physics and publish; pace simulated time at real_time_factor (0: flat out)."""
        wall_start, sim_start = time.monotonic(), self.sim.time
        while not rospy.is_shutdown():
            self._wait_for_the_estimate()
            with self.lock:
                self.sim.step()
            # a publish racing the shutdown is quiet (ros.publisher.Publisher); the loop then ends
            self.publish(rospy.Time.from_sec(self.sim.time) if self.clock == "sim" else rospy.Time.now())
            elapsed = time.monotonic() - wall_start
            if self.real_time_factor > 0:
                ahead = (self.sim.time - sim_start) / self.real_time_factor - elapsed
                if ahead > 0.002:
                    time.sleep(ahead)
            if self.report_schedule.due(self.sim.time):
                rospy.loginfo("pybullet_bridge: sim time %.0f s, real-time factor %.2f (%.0f %% of the wall time "
                              "waiting for the estimate), state %s, battery %.0f %%",
                              self.sim.time, (self.sim.time - sim_start) / max(elapsed, 1e-9),
                              100 * self.pacing.waited / max(elapsed, 1e-9), self.sim.state.name, self.sim.battery)
        self.sim.close()


def main():
    node.run("pybullet_bridge", PyBulletBridge, PARAMETERS)
