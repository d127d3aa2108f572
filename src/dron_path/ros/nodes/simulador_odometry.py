"""simulador_odometry (§4.1.1): dead-reckoning from /ardrone/navdata into /ardrone/odometry.

Parameters: ~frame_id, ~child_frame_id, ~noise/{velocity, altitude,
attitude, yaw} (standard deviations behind the published covariances; config/odometry.yaml), ~map
and ~world_frame (config/nodes.yaml).  On a map with obstacles z is altd plus the height of what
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
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame
from dron_path.ros.messages import odometry_msg
from dron_path.ros.publisher import Publisher
from dron_path.world.maps import load_map

PARAMETERS = settings.Parameters("simulador_odometry", files=[("odometry.yaml", None)])


class SimuladorOdometry:
    def __init__(self, config):
        self.frame_id, self.child_frame_id = config["frame_id"], config["child_frame_id"]
        self.dead_reckoning = DeadReckoning(DeadReckoningNoise(**config["noise"]))
        self.publisher = Publisher("ardrone/odometry", Odometry, synchronous=True)
        room = load_map(config["map"])
        self.surfaces = room.surfaces if room.obstacles else None
        self.below = 0.0  # [m] what is under the estimate: a table's top, else the floor
        if self.surfaces is not None:  # only then is the estimate needed
            self.in_world = PoseInFrame(config["world_frame"])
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
        # on simulated time the clock reads 0 until the first /clock: a node respawned mid-flight then
        # judges no stamp "in the future" (it dropped every navdata until its clock came, and the EKF
        # ran blind meanwhile)
        try:
            estimate = self.dead_reckoning.update(navdata.header.stamp.to_sec(), navdata.vx, navdata.vy, navdata.vz,
                                                  (navdata.rotX, navdata.rotY, navdata.rotZ), navdata.altd,
                                                  now=rospy.get_time() or None, ground=self.below)
        except ValueError as error:
            rospy.logwarn_throttle(5.0, f"simulador_odometry: dropped: {error}")
            return
        self.publisher.publish(odometry_msg(navdata.header.stamp, self.frame_id, self.child_frame_id,
                                            estimate.position, quaternion_from_rpy(*estimate.rpy),
                                            linear=estimate.velocity, angular=(0.0, 0.0, 0.0),
                                            pose_covariance=estimate.pose_covariance,
                                            twist_covariance=estimate.twist_covariance))


def main():
    node.run("simulador_odometry", SimuladorOdometry, PARAMETERS)
