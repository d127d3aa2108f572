"""world_to_odom: the static transform world -> odom, equal to the map's start pose (docs/design.md, "Frames").

Parameters: ~map (a shipped map's name or a file), ~world_frame (world), ~odom_frame (odom), ~resume
(a results folder: the drone starts where that mission's last cycle reached, and odom with it).
"""
import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from dron_path.mission.log import start_map
from dron_path.poses import quaternion_from_yaw
from dron_path.ros.params import private_params
from dron_path.world.maps import MapFileError


def main():
    rospy.init_node("world_to_odom")
    try:
        params, _ = private_params(("map", "world_frame", "odom_frame", "resume"))
        start = start_map(params.get("map", "square"), params.get("resume", "")).start_pose
    except (MapFileError, ValueError) as error:  # MissionRecordError too  # settings.ConfigError too
        rospy.logfatal("world_to_odom: %s", error)
        raise SystemExit(1)
    transform = TransformStamped()
    transform.header.stamp = rospy.Time.now()
    transform.header.frame_id = params.get("world_frame", "world")
    transform.child_frame_id = params.get("odom_frame", "odom")
    t, q = transform.transform.translation, transform.transform.rotation
    t.x, t.y, t.z = start[:3]
    q.x, q.y, q.z, q.w = quaternion_from_yaw(start[3])
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    broadcaster.sendTransform(transform)
    rospy.loginfo("world_to_odom: %s -> %s at %s", transform.header.frame_id, transform.child_frame_id,
                  start.round(3).tolist())
    rospy.spin()

