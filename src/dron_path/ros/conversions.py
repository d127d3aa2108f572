"""(x, y, z, yaw) poses read from geometry_msgs, and poses brought into a frame through tf2 (the
messages are built in ros.messages)."""

import threading

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Transform
from tf2_msgs.msg import TFMessage

from dron_path.poses import pose_from_position_quaternion, quaternion_product, rotation_matrix

# How long a tf2 look-up may wait for a transform [s]: the static world -> odom is there at once,
# so a longer wait only hides a missing publisher.
TF_TIMEOUT = 0.2


def lookup_transform(buffer, target, source, stamp):
    """tf2's transform of ``source`` into ``target`` at ``stamp``, waiting at most TF_TIMEOUT (the
    package's one tf timeout); tf2_ros.TransformException when there is none."""
    return buffer.lookup_transform(target, source, stamp, rospy.Duration(TF_TIMEOUT))


def pose_of(message):
    """(x, y, z, yaw) of a geometry_msgs Pose or Transform; ValueError on NaN or a non-unit quaternion."""
    if isinstance(message, Transform):
        p, q = message.translation, message.rotation
    else:
        p, q = message.position, message.orientation
    return pose_from_position_quaternion((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))


class FrameError(ValueError):
    """A pose whose frame cannot be brought into the one wanted; the message says why."""


class StaticTransforms:
    """The /tf_static tree alone, in a tf2 buffer of its own; each look-up is kept until it changes.

    The frames between the estimate and the room are static by design (docs/design.md, "Frames":
    world_to_odom), so a node that only brings poses from odom into world need not receive and
    decode the EKF's 50 Hz /tf, nor ask tf2 again for a transform that has not changed.
    """

    def __init__(self):
        self.buffer = tf2_ros.Buffer()
        self._kept = {}  # (target, source): (translation (3,), quaternion (x, y, z, w))
        self._generation = 0  # counts the trees seen, so a look-up older than the tree is not kept
        self._lock = threading.Lock()
        self._subscriber = rospy.Subscriber("/tf_static", TFMessage, self._on_static, queue_size=100)

    def _on_static(self, message):
        with self._lock:
            for transform in message.transforms:
                self.buffer.set_transform_static(transform, "static")
            self._kept.clear()  # a frame re-sent (an /initialpose) changes every chain through it
            self._generation += 1

    def lookup(self, target, source, timeout=TF_TIMEOUT):
        """(translation, quaternion) of ``source`` in ``target``; tf2_ros.TransformException if none."""
        key = (target, source)
        kept = self._kept.get(key)
        if kept is None:
            generation = self._generation
            transform = self.buffer.lookup_transform(target, source, rospy.Time(0), rospy.Duration(timeout))
            t, q = transform.transform.translation, transform.transform.rotation
            kept = (np.array([t.x, t.y, t.z]), (q.x, q.y, q.z, q.w))
            with self._lock:
                if generation == self._generation:
                    self._kept[key] = kept
        return kept


class PoseInFrame:
    """Brings PoseStamped and Odometry poses into one frame through the static transforms (see
    StaticTransforms: the frames between them must be static, as world -> odom is)."""

    def __init__(self, frame_id, timeout=TF_TIMEOUT):
        self.frame_id = frame_id
        self.timeout = float(timeout)
        self.transforms = StaticTransforms()

    def stamped(self, stamped):
        """The (x, y, z, yaw) of a PoseStamped in ``frame_id``; FrameError or ValueError otherwise."""
        source = stamped.header.frame_id
        pose = pose_of(stamped.pose)  # NaN, a non-unit quaternion: refused before anything else
        if source in ("", self.frame_id):
            return pose
        try:
            translation, rotation = self.transforms.lookup(self.frame_id, source, self.timeout)
        except tf2_ros.TransformException as error:
            raise FrameError(f"frame '{source}' cannot be brought into '{self.frame_id}' through the static "
                             f"transforms (/tf_static): {error}") from None
        p, q = stamped.pose.position, stamped.pose.orientation
        position = rotation_matrix(rotation) @ np.array([p.x, p.y, p.z]) + translation
        return pose_from_position_quaternion(position, quaternion_product(rotation, (q.x, q.y, q.z, q.w)))

    def odometry(self, odometry):
        """The (x, y, z, yaw) of an Odometry's pose in ``frame_id``; FrameError or ValueError otherwise."""
        return self.stamped(PoseStamped(header=odometry.header, pose=odometry.pose.pose))
