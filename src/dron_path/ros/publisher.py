"""A rospy.Publisher that is quiet once ROS shuts down, and can publish without rospy's queue."""

import warnings

import rospy
import tf2_ros
from tf2_msgs.msg import TFMessage


class Publisher(rospy.Publisher):
    """rospy.Publisher whose publish does nothing once the node is shutting down: a callback or timer
    that races the shutdown would otherwise end the node with "topic was closed during publish()".

    ``synchronous=True`` writes each message to the subscribers' sockets in the calling thread.
    rospy's queued publishing hands every message to a thread per subscriber and yields the GIL
    (``time.sleep(0)``) after each one: at 200 Hz on several topics that hand-over cost the
    simulated drone more than its physics.  A subscriber too slow to read then slows the publisher
    (for the simulator: simulated time waits) instead of losing messages in a queue.
    """

    def __init__(self, name, data_class, synchronous=False, **kwargs):
        if synchronous:
            kwargs["queue_size"] = None
            with warnings.catch_warnings():  # rospy warns about queue_size=None, meant as a reminder
                warnings.simplefilter("ignore", SyntaxWarning)
                super().__init__(name, data_class, **kwargs)
        else:
            super().__init__(name, data_class, **kwargs)

    def publish(self, *args, **kwargs):
        try:
            super().publish(*args, **kwargs)
        except rospy.ROSException:
            if not rospy.is_shutdown():
                raise


class TransformBroadcaster(tf2_ros.TransformBroadcaster):
    """tf2_ros's broadcaster on the Publisher above: a timer that sends a transform while the node
    shuts down ends quietly instead of with "topic was closed during publish()"."""

    def __init__(self):  # tf2_ros's own makes the same publisher with rospy's class
        self.pub_tf = Publisher("/tf", TFMessage, queue_size=100)
