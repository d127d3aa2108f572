"""simulador_odometry (§4.1.1): dead-reckoning from /ardrone/navdata into /ardrone/odometry.

Parameters: ~frame_id (odom), ~child_frame_id (ardrone_base_link), ~noise/{velocity, altitude,
attitude, yaw} (standard deviations behind the published covariances; config/odometry.yaml), ~map
(default square), ~world_frame (world).  On a map with obstacles z is altd plus the height of what
is under the estimate (odometry/filtered, brought into ~world_frame): over a table the sonar reads
its top, and the drone has not come down.
A navdata message with NaN, values no AR.Drone reports, an old stamp or one from the future is
dropped with a throttled warning and changes nothing.
"""
import rospy
from nav_msgs.msg import Odometry

from dron_path import settings
from dron_path.localization.dead_reckoning import DeadReckoning, DeadReckoningNoise
from dron_path.msg import Navdata
from dron_path.poses import quaternion_from_rpy
from dron_path.ros.conversions import PoseInFrame
from dron_path.ros.params import private_params
from dron_path.ros.publisher import Publisher
from dron_path.world.maps import MapFileError, load_map


class SimuladorOdometry:
    def __init__(self):
        # config/odometry.yaml read strictly over the package's file (plain rosrun runs on it)
        params, config = private_params(("map", "world_frame"), "odometry.yaml", tuple(settings.defaults("odometry.yaml")))
        self.frame_id, self.child_frame_id = config["frame_id"], config["child_frame_id"]
        self.dead_reckoning = DeadReckoning(DeadReckoningNoise(**config["noise"]))
        self.publisher = Publisher("ardrone/odometry", Odometry, synchronous=True)
        room = load_map(params.get("map", "square"))
        self.surfaces = room.surfaces if room.obstacles else None
        self.below = 0.0  # [m] what is under the estimate: a table's top, else the floor
        if self.surfaces is not None:  # only then is the estimate needed
            self.in_world = PoseInFrame(params.get("world_frame", "world"))
            rospy.Subscriber("odometry/filtered", Odometry, self._on_estimate, queue_size=1)
        rospy.Subscriber("ardrone/navdata", Navdata, self.on_navdata, queue_size=50)

    def _on_estimate(self, odometry):
        try:
            x, y, _, _ = self.in_world.odometry(odometry)
        except ValueError as error:  # FrameError too: keep the last height
            rospy.logwarn_throttle(10.0, f"simulador_odometry: {error}")
            return
        self.below = float(self.surfaces.height_below([[x, y]])[0])

    def on_navdata(self, navdata):
        try:
            estimate = self.dead_reckoning.update(navdata.header.stamp.to_sec(), navdata.vx, navdata.vy, navdata.vz,
                                                  (navdata.rotX, navdata.rotY, navdata.rotZ), navdata.altd,
                                                  now=rospy.get_time(), ground=self.below)
        except ValueError as error:
            rospy.logwarn_throttle(5.0, f"simulador_odometry: dropped: {error}")
            return
        odometry = Odometry()
        odometry.header.stamp, odometry.header.frame_id = navdata.header.stamp, self.frame_id
        odometry.child_frame_id = self.child_frame_id
        pose, twist = odometry.pose.pose, odometry.twist.twist
        pose.position.x, pose.position.y, pose.position.z = estimate.position
        q = pose.orientation
        q.x, q.y, q.z, q.w = quaternion_from_rpy(*estimate.rpy)
        twist.linear.x, twist.linear.y, twist.linear.z = estimate.velocity
        odometry.pose.covariance = estimate.pose_covariance.ravel().tolist()
        odometry.twist.covariance = estimate.twist_covariance.ravel().tolist()
        self.publisher.publish(odometry)


def main():
    rospy.init_node("simulador_odometry")
    try:
        SimuladorOdometry()
    except (TypeError, ValueError, MapFileError) as error:
        rospy.logfatal("simulador_odometry: %s", error)
        raise SystemExit(1)
    rospy.spin()

