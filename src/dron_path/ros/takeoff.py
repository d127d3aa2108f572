"""Taking off a landed AR.Drone and waiting until it hovers: the one loop server_waypoint and the
optimizer share."""

import rospy

from dron_path.ardrone import DroneState

FLYING = (DroneState.HOVERING, DroneState.FLYING)


def take_off(state, send_takeoff, timeout, stop=lambda: False, period=0.2):
    """Send take-off while ``state()`` says landed, until it says hovering or flying; True then.

    False when ``timeout`` [s of ROS time] passes, ``stop()`` turns true or ROS shuts down first.
    ``send_takeoff`` is called again each ``period`` [s] while landed (a request can be lost).
    """
    deadline = rospy.get_time() + timeout
    while state() not in FLYING:
        if rospy.get_time() > deadline or rospy.is_shutdown() or stop():
            return False
        if state() == DroneState.LANDED:
            send_takeoff()
        rospy.sleep(period)
    return True
