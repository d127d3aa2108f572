"""The messages the package sends, built in one place: poses, transforms, odometry and camera info."""

import rospy
from geometry_msgs.msg import Pose, PoseStamped, Transform, TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo

from dron_path.poses import quaternion_from_yaw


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


def transform_stamped(stamp, frame_id, child_frame_id, translation, quaternion):
    """geometry_msgs/TransformStamped: ``child_frame_id`` at ``translation`` [m] and ``quaternion``
    (x, y, z, w) in ``frame_id``."""
    stamped = TransformStamped()
    stamped.header.stamp, stamped.header.frame_id, stamped.child_frame_id = stamp, frame_id, child_frame_id
    t, q = stamped.transform.translation, stamped.transform.rotation
    t.x, t.y, t.z = (float(v) for v in translation)
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion)
    return stamped


def odometry_msg(stamp, frame_id, child_frame_id, position, quaternion, linear=None, angular=None,
                 pose_covariance=None, twist_covariance=None):
    """nav_msgs/Odometry: the pose (position [m], quaternion x, y, z, w) in ``frame_id``, the twist
    (linear [m/s], angular [rad/s]) in ``child_frame_id`` (REP 105), covariances as 6x6 arrays or
    36 values (zeros when not given)."""
    odometry = Odometry()
    odometry.header.stamp, odometry.header.frame_id = stamp, frame_id
    odometry.child_frame_id = child_frame_id
    pose, twist = odometry.pose.pose, odometry.twist.twist
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    q = pose.orientation
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion)
    if linear is not None:
        twist.linear.x, twist.linear.y, twist.linear.z = (float(v) for v in linear)
    if angular is not None:
        twist.angular.x, twist.angular.y, twist.angular.z = (float(v) for v in angular)
    if pose_covariance is not None:
        odometry.pose.covariance = [float(v) for v in _flat(pose_covariance)]
    if twist_covariance is not None:
        odometry.twist.covariance = [float(v) for v in _flat(twist_covariance)]
    return odometry


def _flat(values):
    return values.ravel() if hasattr(values, "ravel") else values


def camera_info(calibration, frame_id):
    """A camera's sensor_msgs/CameraInfo (unstamped) from its ``sim.cameras.Calibration``."""
    info = CameraInfo(width=calibration.width, height=calibration.height,
                      distortion_model=calibration.distortion_model)
    info.header.frame_id = frame_id
    info.D, info.K = calibration.D.tolist(), calibration.K.ravel().tolist()
    info.R, info.P = calibration.R.ravel().tolist(), calibration.P.ravel().tolist()
    return info
