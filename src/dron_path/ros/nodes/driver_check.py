"""driver_check: whether the ardrone_autonomy driver is installed, said once at start.

roslaunch only prints "cannot launch node of type [ardrone_autonomy/ardrone_driver]" when the
package is missing, and goes on with nothing to drive.  This node, required in the launch, names
the package, where to get it and what works without it, and exits 1, which ends the launch; when
the driver is there it stays (idle) so that its exit does not end the launch.
"""
import rospkg
import rospy

from dron_path import settings
from dron_path.ros import node

DRIVER = "ardrone_autonomy"
PARAMETERS = settings.Parameters("driver_check")  # none: a parameter given is a typo
HOW = ("ardrone_autonomy is not installed: the real AR.Drone needs it.  It is not a Debian package; "
       "clone https://github.com/AutonomyLab/ardrone_autonomy into your catkin workspace's src/ and "
       "catkin_make (on ROS Noetic: apt install ros-noetic-ardrone-autonomy).  Without a drone, "
       "roslaunch dron_path simulator.launch clock:=wall ground_truth:=false stands in for it")


def driver_path():
    """The driver package's path, or None when it is not on ROS_PACKAGE_PATH."""
    try:
        return rospkg.RosPack().get_path(DRIVER)
    except rospkg.ResourceNotFound:
        return None


class DriverCheck:
    def __init__(self, _config):
        path = driver_path()
        if path is None:
            raise LookupError(HOW)
        rospy.loginfo("driver_check: %s found in %s", DRIVER, path)


def main():
    node.run("driver_check", DriverCheck, PARAMETERS)
