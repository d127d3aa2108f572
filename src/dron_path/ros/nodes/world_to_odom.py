"""world_to_odom: the static transform world -> odom, equal to the map's start pose (docs/design.md, "Frames").

odom is where the drone was switched on: its IMU's heading counts from there.  rviz's 2D Pose
Estimate (/initialpose, in world or any frame tf2 brings there) says where a real drone stands
instead of the map's start pose: world -> odom moves to that pose (x, y and heading; odom stays on
the floor) and the EKF is put at odom's origin through its set_pose service, the pose's covariance
with it.  Place the drone before it takes off.

Parameters (config/nodes.yaml): ~map (a shipped map's name or a file), ~world_frame, ~odom_frame,
~resume (a results folder: the drone starts where that mission's last cycle reached, and odom with it).
"""
import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, TransformStamped
from scipy.spatial.transform import Rotation

from dron_path import settings
from dron_path.localization.measurements import rotate_covariance
from dron_path.mission.log import start_map
from dron_path.poses import quaternion_from_yaw
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame, pose_of
from dron_path.srv import SetPose

PARAMETERS = settings.Parameters("world_to_odom")
SET_POSE_TIMEOUT = 5.0  # [s] for the EKF's set_pose service


class WorldToOdom:
    def __init__(self, config):
        start = start_map(config["map"], config["resume"]).start_pose  # MissionRecordError names the record
        world_frame, self.odom_frame = config["world_frame"], config["odom_frame"]
        self.world_frame = world_frame
        self.broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.in_world = PoseInFrame(world_frame)
        self.set_pose = rospy.ServiceProxy("set_pose", SetPose)
        self.send(start)
        rospy.Subscriber("/initialpose", PoseWithCovarianceStamped, self.on_initial_pose, queue_size=1)

    def send(self, pose):
        """world -> odom at ``pose`` (x, y, z [m], yaw [rad])."""
        transform = TransformStamped()
        transform.header.stamp = rospy.Time.now()
        transform.header.frame_id, transform.child_frame_id = self.world_frame, self.odom_frame
        t, q = transform.transform.translation, transform.transform.rotation
        t.x, t.y, t.z = (float(v) for v in pose[:3])
        q.x, q.y, q.z, q.w = quaternion_from_yaw(float(pose[3]))
        self.broadcaster.sendTransform(transform)
        rospy.loginfo("world_to_odom: %s -> %s at %s", self.world_frame, self.odom_frame, np.round(pose, 3).tolist())

    def on_initial_pose(self, message):
        """Move odom to the placed pose and the EKF to odom's origin; a bad pose changes nothing."""
        try:
            pose_of(message.pose.pose)  # NaN, a non-unit quaternion
            x, y, z, yaw = self.in_world.stamped(PoseStamped(header=message.header, pose=message.pose.pose))
        except ValueError as error:  # FrameError too
            rospy.logerr("world_to_odom: /initialpose refused: %s", error)
            return
        covariance = np.reshape(np.asarray(message.pose.covariance, float), (6, 6)).copy()
        if message.header.frame_id in ("", self.world_frame):  # into odom, which turns with the pose
            covariance = rotate_covariance(covariance, Rotation.from_euler("z", -yaw).as_matrix())
        self.send(np.array([x, y, 0.0, yaw]))
        stamped = PoseWithCovarianceStamped()
        stamped.header.frame_id, stamped.header.stamp = self.odom_frame, rospy.Time(0)
        stamped.pose.pose.position.z = z
        stamped.pose.pose.orientation.w = 1.0
        stamped.pose.covariance = covariance.ravel().tolist()
        try:
            self.set_pose.wait_for_service(timeout=SET_POSE_TIMEOUT)
            self.set_pose(stamped)
        except (rospy.ROSException, rospy.ServiceException) as error:
            rospy.logerr("world_to_odom: odom moved, but the EKF could not be placed at its origin: %s", error)


def main():
    node.run("world_to_odom", WorldToOdom, PARAMETERS)
