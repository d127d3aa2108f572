"""The ROS layer: what every node shares (pose messages, tf2 look-ups, parameters, the waypoint
action's vocabulary).  The only part of the package besides nodes/ that imports rospy."""
