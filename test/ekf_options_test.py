#!/usr/bin/env python3
"""rostest: robot_localization's keys doing in ekf_localization what they do there
(test/ekf_options.test).  The test drives simulated time (/clock) and feeds each instance."""
import socket
import threading
import time
import unittest
from pathlib import Path

import numpy as np
import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import (
    AccelWithCovarianceStamped,
    PoseWithCovarianceStamped,
    TransformStamped,
    Twist,
    TwistStamped,
    TwistWithCovarianceStamped,
)
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock, Log
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu
from std_srvs.srv import Empty

from dron_path.srv import SetPose, ToggleFilterProcessing


class SimClock:
    """/clock from this test: 10 ms of simulated time every 10 ms of wall time, and jumps back on demand."""

    def __init__(self, start=100.0):
        self.now, self.lock = start, threading.Lock()
        self.publisher = rospy.Publisher("/clock", Clock, queue_size=1)
        threading.Thread(target=self._run, daemon=True).start()

    def _run(self):
        while not rospy.core.is_shutdown():
            with self.lock:
                self.now += 0.01
                stamp = rospy.Time.from_sec(self.now)
            try:
                self.publisher.publish(Clock(clock=stamp))
            except (rospy.ROSException, ValueError):  # shutting down under this thread
                return
            time.sleep(0.01)

    def jump(self, seconds):
        with self.lock:
            self.now += seconds

    def wait(self, seconds):
        """Wait ``seconds`` of simulated time."""
        end = self.now + seconds
        while self.now < end:
            time.sleep(0.005)


class Latest:
    """Every message of a topic, and the newest."""

    def __init__(self, topic, kind):
        self.messages = []
        subscriber = rospy.Subscriber(topic, kind, self.messages.append, queue_size=100)
        deadline = time.monotonic() + 10.0  # connected before anything is fed, or a first output is missed
        while subscriber.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)

    @property
    def last(self):
        return self.messages[-1] if self.messages else None

    def wait(self, what, timeout=20.0):
        deadline = time.monotonic() + timeout
        while not self.messages:
            if time.monotonic() > deadline:
                raise AssertionError(f"nothing on {what} within {timeout:g} s")
            time.sleep(0.05)
        return self.messages[-1]


def odometry(x, y=0.0, frame="odom", child="", variance=1e-4, stamp=None):
    message = Odometry()
    message.header.stamp = stamp if stamp is not None else rospy.Time.now()
    message.header.frame_id, message.child_frame_id = frame, child
    message.pose.pose.position.x, message.pose.pose.position.y = x, y
    message.pose.pose.orientation.w = 1.0
    message.pose.covariance = [variance if i in (0, 7, 14, 21, 28, 35) else 0.0 for i in range(36)]
    message.twist.covariance = [variance if i in (0, 7, 14, 21, 28, 35) else 0.0 for i in range(36)]
    return message


CLOCK = None  # one /clock for both test cases
FILTERS = {"tf_wait": {"/tf_wait/ekf", "/tf_wait/ekf_no_wait"}}  # the namespaces with more than one


def sim_clock():
    global CLOCK
    if CLOCK is None:
        CLOCK = SimClock()
    return CLOCK


class EkfOptionsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.clock = sim_clock()
        cls.odom = {ns: rospy.Publisher(f"/{ns}/odom", Odometry, queue_size=10)
                    for ns in ("every", "disabled", "options", "predict", "jump", "child")}
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.diagnostics = Latest("/diagnostics", DiagnosticArray)
        for ns in ("every", "disabled", "options", "predict", "jump", "child"):
            rospy.wait_for_service(f"/{ns}/set_pose", timeout=60)  # every instance is up
        time.sleep(1.0)  # the publishers above connect

    def feed(self, ns, x, seconds=1.0, **fields):
        """Publish odometry at x on /<ns>/odom at 20 Hz for ``seconds`` of simulated time."""
        end = self.clock.now + seconds
        while self.clock.now < end:
            self.odom[ns].publish(odometry(x, frame=fields.get("frame", f"{ns}_odom" if ns != "options"
                                                                       else "robot1/odom"), **{
                k: v for k, v in fields.items() if k != "frame"}))
            self.clock.wait(0.05)

    def test_every_key_starts_the_node_and_it_publishes_odometry_and_acceleration(self):
        filtered = Latest("/every/odometry/filtered", Odometry)
        accel = Latest("/every/accel/filtered", AccelWithCovarianceStamped)
        self.feed("every", 1.0, frame="every_odom")
        self.assertAlmostEqual(filtered.wait("/every/odometry/filtered").pose.pose.position.x, 1.0, delta=0.05)
        message = accel.wait("/every/accel/filtered")
        self.assertEqual(message.header.frame_id, "every_base")
        debug = Path(rospy.get_param("/every/ekf/debug_out_file"))
        self.assertTrue(debug.exists() and "measurement odom0_pose" in debug.read_text())
        debug.unlink()

    def test_with_control_on_the_prediction_moves_toward_the_commanded_velocity(self):
        filtered = Latest("/every/odometry/filtered", Odometry)
        command = rospy.Publisher("/every/cmd_vel", Twist, queue_size=1)
        time.sleep(0.5)
        twist = Twist()
        twist.linear.x = 1.0
        end = self.clock.now + 2.0
        while self.clock.now < end:  # 10 Hz of "1 m/s forward", and a loose pose (the template's odom0)
            command.publish(twist)
            self.odom["every"].publish(odometry(0.0, frame="every_odom", variance=1e3))
            self.clock.wait(0.1)
        self.assertGreater(filtered.wait("/every/odometry/filtered").twist.twist.linear.x, 0.5)
        self.clock.wait(1.0)  # the command stops: control_timeout 0.2 s, then back toward rest
        self.feed("every", 0.0, seconds=1.0, variance=1e3)
        self.assertLess(filtered.last.twist.twist.linear.x, 0.5)

    def test_disabled_at_startup_publishes_nothing_until_enable_and_toggle_stops_it(self):
        filtered = Latest("/disabled/odometry/filtered", Odometry)
        self.feed("disabled", 2.0)
        self.assertEqual(filtered.messages, [])
        rospy.ServiceProxy("/disabled/ekf/enable", Empty)()
        self.feed("disabled", 2.0)
        self.assertAlmostEqual(filtered.wait("/disabled/odometry/filtered").pose.pose.position.x, 2.0, delta=0.05)
        toggle = rospy.ServiceProxy("/disabled/ekf/toggle", ToggleFilterProcessing)
        self.assertTrue(toggle(False).status)
        self.feed("disabled", 5.0)  # measurements while off are not processed
        self.assertAlmostEqual(filtered.last.pose.pose.position.x, 2.0, delta=0.05)
        self.assertTrue(toggle(True).status)
        self.feed("disabled", 5.0)
        self.assertAlmostEqual(filtered.last.pose.pose.position.x, 5.0, delta=0.1)

    def test_tf_options_frames_rejection_nodelay_and_no_diagnostics(self):
        filtered = Latest("/options/odometry/filtered", Odometry)
        self.feed("options", 1.0)
        message = filtered.wait("/options/odometry/filtered")
        self.assertEqual((message.header.frame_id, message.child_frame_id), ("robot1/odom", "robot1/base_out"))
        # invert_tf: base_out -> odom, future-dated by transform_time_offset
        transform = self.tf_buffer.lookup_transform("robot1/base_out", "robot1/odom", rospy.Time(0), rospy.Duration(5))
        self.assertAlmostEqual(transform.transform.translation.x, -1.0, delta=0.05)
        time.sleep(0.5)  # the odometry of the transform's cycle arrives here too
        published = [m.header.stamp.to_sec() for m in filtered.messages]
        offset = transform.header.stamp.to_sec() - 0.5
        self.assertTrue(any(abs(offset - stamp) < 1e-6 for stamp in published), (offset, published[-3:]))
        # pose0_rejection_threshold 2: a pose 50 m off is refused
        pose = rospy.Publisher("/options/pose", PoseWithCovarianceStamped, queue_size=10)
        time.sleep(0.5)
        for _ in range(10):
            far = PoseWithCovarianceStamped()
            far.header.stamp, far.header.frame_id = rospy.Time.now(), "robot1/odom"
            far.pose.pose.position.x, far.pose.pose.orientation.w = 50.0, 1.0
            far.pose.covariance = [1e-4 if i in (0, 7, 14, 21, 28, 35) else 0.0 for i in range(36)]
            pose.publish(far)
            self.clock.wait(0.05)
        self.feed("options", 1.0, seconds=0.5)
        self.assertAlmostEqual(filtered.last.pose.pose.position.x, 1.0, delta=0.05)
        # odom0_nodelay: the subscription asked for TCP_NODELAY (the template's odom0_nodelay false did not)
        self.assertEqual(nodelay(self.odom["options"]), [1])
        self.assertEqual(nodelay(self.odom["every"]), [0])
        # print_diagnostics false: no status of this instance
        names = {status.name for array in self.diagnostics.messages for status in array.status}
        self.assertTrue(any(name.startswith("every/ekf") for name in names), names)
        self.assertFalse(any(name.startswith("options/ekf") for name in names), names)

    def test_predict_to_current_time_publishes_each_cycle(self):
        with_it = Latest("/predict/odometry/filtered", Odometry)
        without = Latest("/predict/odometry/filtered_without", Odometry)
        self.odom["predict"].publish(odometry(1.0, frame="predict_odom"))
        self.clock.wait(1.0)
        stamps = [m.header.stamp.to_sec() for m in with_it.messages]
        self.assertGreater(len(stamps), 10)
        self.assertGreater(stamps[-1] - stamps[0], 0.5)  # each cycle, predicted to now
        self.assertEqual(len(without.messages), 1)      # the one measurement; silent until sensor_timeout

    def test_reset_on_time_jump(self):
        filtered = Latest("/jump/odometry/filtered", Odometry)
        self.feed("jump", 1.0, frame="jump_odom")
        self.assertAlmostEqual(filtered.wait("/jump/odometry/filtered").pose.pose.position.x, 1.0, delta=0.05)
        self.clock.jump(-10.0)  # a bag restarted
        self.clock.wait(0.3)
        self.feed("jump", 7.0, seconds=0.3, frame="jump_odom")
        self.assertAlmostEqual(filtered.last.pose.pose.position.x, 7.0, delta=0.05)  # reset: the first again
        self.clock.jump(20.0)  # past every stamp before: the other instances' measurements are new again

    def test_pose_use_child_frame(self):
        filtered = Latest("/child/odometry/filtered", Odometry)
        self.feed("child", 1.0, frame="child_odom", child="child_link")
        # the pose given is child_link's, 0.5 m ahead of child_base: the base is at 0.5
        self.assertAlmostEqual(filtered.wait("/child/odometry/filtered").pose.pose.position.x, 0.5, delta=0.05)


class InterfacesTest(unittest.TestCase):
    """robot_localization's own interface tests (test_ekf_localization_node_interfaces.cpp), each
    input type and the differential mode, against our node on their configuration; each case
    starts from a placed filter (set_pose at the origin), as theirs reset it."""

    FRAME = "interfaces_odom"

    @classmethod
    def setUpClass(cls):
        cls.clock = sim_clock()
        rospy.wait_for_service("/interfaces/set_pose", timeout=60)
        cls.set_pose = rospy.ServiceProxy("/interfaces/set_pose", SetPose)
        cls.filtered = Latest("/interfaces/odometry/filtered", Odometry)
        cls.publishers = {}

    def setUp(self):
        self.place(1e-6)  # theirs: resetFilter(), set_pose at the origin with 1e-6

    def place(self, variance, measured=(0, 7, 14, 21, 28, 35)):
        """set_pose at the origin, ``variance`` on the ``measured`` diagonal entries, 1e-6 on the others."""
        placed = PoseWithCovarianceStamped()
        placed.header.frame_id, placed.header.stamp = self.FRAME, rospy.Time.now()
        placed.pose.pose.orientation.w = 1.0
        placed.pose.covariance = [(variance if i in measured else 1e-6) if i % 7 == 0 else 0.0 for i in range(36)]
        self.set_pose(placed)
        self.clock.wait(0.2)

    def publish(self, topic, kind, message, rate, count):
        """Publish ``message`` (stamped now each time) ``count`` times at ``rate`` [Hz] of simulated time."""
        if topic not in self.publishers:
            self.publishers[topic] = rospy.Publisher(f"/interfaces/{topic}", kind, queue_size=5)
            deadline = time.monotonic() + 20.0  # the filter connected: no message of the case is lost
            while self.publishers[topic].get_num_connections() < 1 and time.monotonic() < deadline:
                time.sleep(0.05)
            time.sleep(0.2)
        for _ in range(count):
            message.header.stamp = rospy.Time.now()
            self.publishers[topic].publish(message)
            self.clock.wait(1.0 / rate)
        # the output once the filter has used the last message (its stamp reached): not an older one
        last, deadline = message.header.stamp.to_sec(), time.monotonic() + 10.0
        while (self.filtered.last is None or self.filtered.last.header.stamp.to_sec() < last - 1e-6) \
                and time.monotonic() < deadline:
            time.sleep(0.02)
        return self.filtered.last

    def assert_travels(self, topic, kind, message, speed):
        """Fed ``speed`` [m/s] along x at 20 Hz, the estimate moves at it: its slope between the outputs
        after 2 s and after 4 s (theirs checks 100 m +- 2 after 20 s, where the first cycles' ramp of
        the velocity, worth about 2 m of position, is small; over 4 s it would be half the margin)."""
        first = self.publish(topic, kind, message, 20, 40)
        second = self.publish(topic, kind, message, 20, 40)
        span = second.header.stamp.to_sec() - first.header.stamp.to_sec()
        self.assertGreater(span, 1.5)
        slope = (second.pose.pose.position.x - first.pose.pose.position.x) / span
        self.assertLess(abs(slope - speed), 0.05 * speed, (first.pose.pose.position.x, second.pose.pose.position.x))
        self.assertLess(abs(second.twist.twist.linear.x - speed), 0.1)
        self.assertGreater(second.pose.pose.position.x, 3.5 * speed)  # it moved from the start, at about that speed

    def rpy(self, message):
        q = message.pose.pose.orientation
        return Rotation.from_quat([q.x, q.y, q.z, q.w]).as_euler("xyz")

    def test_odom_pose_basic_io(self):
        self.place(1e6, measured=(0, 14))  # theirs runs first: a fresh filter its first measurement places
        odom = odometry(20.0, 10.0, frame=self.FRAME, child="interfaces_base", variance=2.0)
        odom.pose.pose.position.z = -40.0
        out = self.publish("odom_input0", Odometry, odom, 50, 50)
        self.assertLess(abs(out.pose.pose.position.x - 20.0), 0.01)
        self.assertLess(abs(out.pose.pose.position.y), 0.01)  # not in odom0's configuration
        self.assertLess(abs(out.pose.pose.position.z + 40.0), 0.01)
        self.assertLess(out.pose.covariance[0], 0.5)
        self.assertLess(out.pose.covariance[7], 0.25)
        self.assertLess(out.pose.covariance[14], 0.5)

    def test_odom_twist_basic_io(self):
        odom = odometry(0.0, frame=self.FRAME, child="interfaces_base", variance=1e-6)
        odom.twist.twist.linear.x = 5.0
        self.assert_travels("odom_input2", Odometry, odom, 5.0)

    def test_odom_differential_integrates_the_poses(self):
        odom = odometry(0.0, frame=self.FRAME, child="interfaces_base", variance=1e-6)
        for step in range(60):  # 0.5 m/s along x, as poses: fused as the velocity between them
            odom.pose.pose.position.x = 0.025 * step
            self.publish("odom_input1", Odometry, odom, 20, 1)
        out = self.filtered.last
        self.assertLess(abs(out.twist.twist.linear.x - 0.5), 0.1)
        self.assertGreater(out.pose.pose.position.x, 1.0)

    def test_pose_basic_io(self):
        self.place(1e6, measured=(0, 14))  # as theirs: a filter its first measurement places
        pose = PoseWithCovarianceStamped()
        pose.header.frame_id = self.FRAME
        pose.pose.pose.position.x, pose.pose.pose.position.z, pose.pose.pose.orientation.w = 20.0, -40.0, 1.0
        pose.pose.pose.position.y = 10.0
        pose.pose.covariance = [2.0 if i in (0, 7, 14) else 0.0 for i in range(36)]
        out = self.publish("pose_input0", PoseWithCovarianceStamped, pose, 50, 50)
        self.assertLess(abs(out.pose.pose.position.x - 20.0), 0.1)
        self.assertLess(abs(out.pose.pose.position.y), 0.1)
        self.assertLess(abs(out.pose.pose.position.z + 40.0), 0.1)
        self.assertLess(out.pose.covariance[0], 0.5)
        self.assertLess(out.pose.covariance[7], 0.25)

    def test_twist_basic_io(self):
        twist = TwistWithCovarianceStamped()
        twist.header.frame_id = "interfaces_base"
        twist.twist.twist.linear.x = 5.0
        twist.twist.covariance = [1e-6 if i % 7 == 0 else 0.0 for i in range(36)]
        self.assert_travels("twist_input0", TwistWithCovarianceStamped, twist, 5.0)

    def test_imu_pose_basic_io(self):
        imu = turned_imu()
        out = self.publish("imu_input0", Imu, imu, 50, 50)
        np.testing.assert_allclose(self.rpy(out), [np.pi / 4, -np.pi / 4, np.pi / 2], atol=0.1)
        self.assertLess(out.pose.covariance[21], 0.5)
        self.assertLess(out.pose.covariance[28], 0.25)
        self.assertLess(out.pose.covariance[35], 0.5)

    def test_imu_differential_fuses_no_absolute_orientation(self):
        imu = turned_imu()
        out = self.publish("imu_input3", Imu, imu, 50, 50)  # a constant orientation: no turn at all
        np.testing.assert_allclose(self.rpy(out), [0.0, 0.0, 0.0], atol=1e-3)

    def test_imu_twist_basic_io(self):
        imu = Imu()
        imu.header.frame_id = "interfaces_base"
        imu.angular_velocity.x = np.pi / 2
        imu.angular_velocity_covariance = [1e-6 if i % 4 == 0 else 0.0 for i in range(9)]
        out = self.publish("imu_input1", Imu, imu, 50, 50)
        roll, pitch, yaw = self.rpy(out)
        self.assertLess(abs(roll - np.pi / 2), 0.7)  # theirs: sluggish on the tiny initial covariance
        self.assertLess(abs(pitch), 0.1)
        self.assertLess(abs(yaw), 0.1)
        self.assertLess(out.twist.covariance[21], 1e-3)


class MoreKeysTest(unittest.TestCase):
    """permit_corrected_publication, stamped_control, transform_timeout and silent_tf_failure."""

    @classmethod
    def setUpClass(cls):
        cls.clock = sim_clock()
        for ns in ("permit", "stamped", "tf_wait"):
            rospy.wait_for_service(f"/{ns}/set_pose", timeout=60)
        cls.rosout = Latest("/rosout", Log)

    def odom_publisher(self, ns):
        """A publisher on /<ns>/odom, once every filter of the namespace is connected to it (a case may
        send one message only)."""
        publisher = rospy.Publisher(f"/{ns}/odom", Odometry, queue_size=10)
        filters, deadline = FILTERS.get(ns, {f"/{ns}/ekf"}), time.monotonic() + 30.0
        while not filters <= subscribers(publisher):
            self.assertLess(time.monotonic(), deadline, f"{filters - subscribers(publisher)} not on /{ns}/odom")
            time.sleep(0.05)
        return publisher

    def test_permit_corrected_publication_publishes_a_state_corrected_by_a_lagged_measurement(self):
        permit, every = Latest("/permit/odometry/filtered", Odometry), Latest("/every/odometry/filtered", Odometry)
        publishers = {ns: self.odom_publisher(ns) for ns in ("permit", "every")}
        for step in range(20):
            for ns, publisher in publishers.items():
                publisher.publish(odometry(1.0, frame=f"{ns}_odom"))
            self.clock.wait(0.05)
        late = rospy.Time.from_sec(self.clock.now - 0.3)  # a fix computed while the others went on
        for ns, publisher in publishers.items():
            publisher.publish(odometry(1.0, frame=f"{ns}_odom", stamp=late))
        self.clock.wait(0.5)

        def repeated(latest):
            stamps = [m.header.stamp.to_sec() for m in latest.messages]
            return sum(1 for a, b in zip(stamps, stamps[1:]) if b <= a)

        self.assertGreater(repeated(permit), 0)  # the corrected state, its stamp not newer
        self.assertEqual(repeated(every), 0)     # smoothing without it: never an older stamp again

    def test_stamped_control_takes_a_twist_stamped(self):
        filtered = Latest("/stamped/odometry/filtered", Odometry)
        publisher, command = self.odom_publisher("stamped"), rospy.Publisher("/stamped/cmd_vel", TwistStamped,
                                                                              queue_size=1)
        time.sleep(0.5)
        forward = TwistStamped()
        forward.twist.linear.x = 1.0
        end = self.clock.now + 2.0
        while self.clock.now < end:
            forward.header.stamp = rospy.Time.now()
            command.publish(forward)
            publisher.publish(odometry(0.0, frame="stamped_odom", variance=1e3))
            self.clock.wait(0.1)
        self.assertGreater(filtered.wait("/stamped/odometry/filtered").twist.twist.linear.x, 0.5)

    def test_transform_timeout_waits_for_a_late_transform_and_silent_tf_failure_says_nothing(self):
        waited, not_waited = Latest("/tf_wait/odometry/filtered", Odometry), \
            Latest("/tf_wait/odometry/filtered_no_wait", Odometry)
        publisher = self.odom_publisher("tf_wait")
        broadcaster = tf2_ros.TransformBroadcaster()
        # the one late transform is sent once: both filters' tf listeners must hear this new publisher
        # (named: every filter of the launch listens to /tf, and any two of them are not these two)
        listeners, deadline = FILTERS["tf_wait"], time.monotonic() + 30.0
        while not listeners <= subscribers(broadcaster.pub_tf):
            self.assertLess(time.monotonic(), deadline, f"{listeners - subscribers(broadcaster.pub_tf)} not on /tf")
            time.sleep(0.05)
        stamp = rospy.Time.now()
        publisher.publish(odometry(1.0, frame="late_frame", stamp=stamp))  # its frame not yet known
        self.clock.wait(0.3)
        transform = TransformStamped()
        transform.header.stamp, transform.header.frame_id = stamp, "wait_odom"
        transform.child_frame_id, transform.transform.rotation.w = "late_frame", 1.0
        transform.transform.translation.x = 2.0
        broadcaster.sendTransform(transform)  # 0.3 s late: within transform_timeout's 1 s
        self.assertAlmostEqual(waited.wait("/tf_wait/odometry/filtered").pose.pose.position.x, 3.0, delta=0.05)
        self.assertEqual(not_waited.messages, [])  # transform_timeout 0: the frame was not there, dropped
        # a frame that never comes: the silent one waits its second and says nothing, the other warns
        publisher.publish(odometry(1.0, frame="never_frame"))
        self.clock.wait(2.0)
        # (a node warns once per 5 s: the first frame's warning may be the one said)
        said = {m.name for m in self.rosout.messages if "no transform" in m.msg}
        self.assertIn("/tf_wait/ekf_no_wait", said)
        self.assertNotIn("/tf_wait/ekf", said)


def turned_imu():
    """theirs: an IMU message turned (pi/4, -pi/4, pi/2), its orientation variance 1e-6."""
    imu = Imu()
    imu.header.frame_id = "interfaces_base"
    q = Rotation.from_euler("xyz", [np.pi / 4, -np.pi / 4, np.pi / 2]).as_quat()
    imu.orientation.x, imu.orientation.y, imu.orientation.z, imu.orientation.w = q
    imu.orientation_covariance = [1e-6 if i % 4 == 0 else 0.0 for i in range(9)]
    return imu


def all_tests():
    """Both cases, in one run on one /clock."""
    return unittest.TestSuite([unittest.defaultTestLoader.loadTestsFromTestCase(case)
                               for case in (InterfacesTest, MoreKeysTest, EkfOptionsTest)])  # the time jump last


def subscribers(publisher):
    """The caller ids of the nodes this publisher is connected to."""
    return {connection.endpoint_id for connection in publisher.impl.connections}


def nodelay(publisher):
    """TCP_NODELAY on each of this publisher's connections (set as its subscriber asked)."""
    return [connection.socket.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY)
            for connection in publisher.impl.connections]


if __name__ == "__main__":
    rospy.init_node("ekf_options_test")
    rostest.rosrun("dron_path", "ekf_options", "__main__.all_tests")
