"""driver_check: whether the ardrone_autonomy driver is installed, said once at start.

roslaunch only prints "cannot launch node of type [ardrone_autonomy/ardrone_driver]" when the
package is missing, and goes on with nothing to drive.  This node, required in the launch, names
the package, where to get it and what works without it, and exits 1, which ends the launch; when
the driver is there it stays (idle) so that its exit does not end the launch.
"""
import rospkg
import rospy

DRIVER = "ardrone_autonomy"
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


def main():
    rospy.init_node("driver_check")
    path = driver_path()
    if path is None:
        rospy.logfatal("driver_check: %s", HOW)
        raise SystemExit(1)
    rospy.loginfo("driver_check: %s found in %s", DRIVER, path)
    rospy.spin()
