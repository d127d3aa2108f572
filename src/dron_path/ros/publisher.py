"""A rospy.Publisher that is quiet once ROS shuts down."""

import rospy


class Publisher(rospy.Publisher):
    """rospy.Publisher whose publish does nothing once the node is shutting down: a callback or timer
    that races the shutdown would otherwise end the node with "topic was closed during publish()"."""

    def publish(self, *args, **kwargs):
        try:
            super().publish(*args, **kwargs)
        except rospy.ROSException:
            if not rospy.is_shutdown():
                raise
