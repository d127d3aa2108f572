"""dron_path: coverage of a room's point cloud by a drone with a forward sonar.

The modules of this package import no rospy; the ROS nodes in ``nodes/`` wire them to topics.
"""
