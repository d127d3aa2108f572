"""(x, y, z, yaw) poses to and from geometry_msgs, and poses brought into a frame through tf2."""

import rospy
import tf2_geometry_msgs  # noqa: F401  (registers PoseStamped with tf2)
import tf2_ros
from geometry_msgs.msg import Pose, PoseStamped, Transform
from std_msgs.msg import Header

from dron_path.poses import pose_from_position_quaternion, quaternion_from_yaw

# How long a tf2 look-up may wait for a transform [s]: the static world -> odom is there at once,
# odom -> base_link comes at the EKF's 50 Hz, so a longer wait only hides a missing publisher.
TF_TIMEOUT = 0.2


def pose_msg(pose):
    """geometry_msgs/Pose of an (x, y, z [m], yaw [rad]) pose."""
    message = Pose()
    message.position.x, message.position.y, message.position.z = (float(v) for v in pose[:3])
    q = message.orientation
    q.x, q.y, q.z, q.w = quaternion_from_yaw(float(pose[3]))
    return message


def pose_stamped(pose, frame_id, stamp=None):
    """geometry_msgs/PoseStamped of a pose in ``frame_id``, stamped now unless ``stamp`` is given."""
    stamped = PoseStamped(pose=pose_msg(pose))
    stamped.header.frame_id = frame_id
    stamped.header.stamp = rospy.Time.now() if stamp is None else stamp
    return stamped


def transform_msg(pose):
    """geometry_msgs/Transform of a pose (the waypoint action's trajectory points)."""
    message = pose_msg(pose)
    transform = Transform()
    transform.translation.x, transform.translation.y, transform.translation.z = (
        message.position.x, message.position.y, message.position.z)
    transform.rotation = message.orientation
    return transform


def pose_of(message):
    """(x, y, z, yaw) of a geometry_msgs Pose or Transform; ValueError on NaN or a non-unit quaternion."""
    if isinstance(message, Transform):
        p, q = message.translation, message.rotation
    else:
        p, q = message.position, message.orientation
    return pose_from_position_quaternion((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))


class FrameError(ValueError):
    """A pose whose frame cannot be brought into the one wanted; the message says why."""


class PoseInFrame:
    """Brings PoseStamped and Odometry poses into one frame through a tf2 buffer of its own."""

    def __init__(self, frame_id, timeout=TF_TIMEOUT):
        self.frame_id = frame_id
        self.timeout = rospy.Duration(timeout)
        self.buffer = tf2_ros.Buffer()
        self.listener = tf2_ros.TransformListener(self.buffer)

    def stamped(self, stamped):
        """The (x, y, z, yaw) of a PoseStamped in ``frame_id``; FrameError or ValueError otherwise."""
        if stamped.header.frame_id not in ("", self.frame_id):
            try:
                stamped = self.buffer.transform(stamped, self.frame_id, self.timeout)
            except tf2_ros.TransformException as error:
                raise FrameError(f"frame '{stamped.header.frame_id}' cannot be brought into "
                                 f"'{self.frame_id}': {error}") from None
        return pose_of(stamped.pose)

    def odometry(self, odometry, latest=False):
        """The (x, y, z, yaw) of an Odometry's pose in ``frame_id``; FrameError or ValueError otherwise.

        ``latest``: through the newest transform rather than the one at the message's stamp."""
        stamped = PoseStamped(header=odometry.header, pose=odometry.pose.pose)
        if latest:
            stamped.header = Header(frame_id=odometry.header.frame_id, stamp=rospy.Time(0))
        return self.stamped(stamped)
