"""simulador_odometry (§4.1.1): dead-reckoning from /ardrone/navdata into /ardrone/odometry.

Parameters: ~frame_id (odom), ~child_frame_id (ardrone_base_link), ~noise/{velocity, altitude,
attitude, yaw} (standard deviations behind the published covariances; config/odometry.yaml).
A navdata message with NaN, values no AR.Drone reports, an old stamp or one from the future is
dropped with a throttled warning and changes nothing.
"""
import rospy
from nav_msgs.msg import Odometry
from scipy.spatial.transform import Rotation

from dron_path import settings
from dron_path.localization.dead_reckoning import DeadReckoning, DeadReckoningNoise
from dron_path.msg import Navdata
from dron_path.ros.params import private_params
from dron_path.ros.publisher import Publisher


class SimuladorOdometry:
    def __init__(self):
        # config/odometry.yaml read strictly over the package's file (plain rosrun runs on it)
        _, config = private_params((), "odometry.yaml", tuple(settings.defaults("odometry.yaml")))
        self.frame_id, self.child_frame_id = config["frame_id"], config["child_frame_id"]
        self.dead_reckoning = DeadReckoning(DeadReckoningNoise(**config["noise"]))
        self.publisher = Publisher("ardrone/odometry", Odometry, synchronous=True)
        rospy.Subscriber("ardrone/navdata", Navdata, self.on_navdata, queue_size=50)

    def on_navdata(self, navdata):
        try:
            estimate = self.dead_reckoning.update(navdata.header.stamp.to_sec(), navdata.vx, navdata.vy, navdata.vz,
                                                  (navdata.rotX, navdata.rotY, navdata.rotZ), navdata.altd,
                                                  now=rospy.get_time())
        except ValueError as error:
            rospy.logwarn_throttle(5.0, f"simulador_odometry: dropped: {error}")
            return
        odometry = Odometry()
        odometry.header.stamp, odometry.header.frame_id = navdata.header.stamp, self.frame_id
        odometry.child_frame_id = self.child_frame_id
        pose, twist = odometry.pose.pose, odometry.twist.twist
        pose.position.x, pose.position.y, pose.position.z = estimate.position
        q = pose.orientation
        q.x, q.y, q.z, q.w = Rotation.from_euler("xyz", estimate.rpy).as_quat()
        twist.linear.x, twist.linear.y, twist.linear.z = estimate.velocity
        odometry.pose.covariance = estimate.pose_covariance.ravel().tolist()
        odometry.twist.covariance = estimate.twist_covariance.ravel().tolist()
        self.publisher.publish(odometry)


def main():
    rospy.init_node("simulador_odometry")
    try:
        SimuladorOdometry()
    except (TypeError, ValueError) as error:
        rospy.logfatal("simulador_odometry: %s", error)
        raise SystemExit(1)
    rospy.spin()

