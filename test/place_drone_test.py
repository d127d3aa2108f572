#!/usr/bin/env python3
"""test/placed_mission.launch's placer: once world_to_odom and the EKF are up, /initialpose at
where the simulated drone stands, then the answer the optimizer waits for before take-off."""
import rospy
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool

rospy.init_node("place_drone")
placed = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True)
ready = rospy.Publisher("/preflight/passed", Bool, queue_size=1, latch=True)
rospy.wait_for_service("/set_pose")
rospy.wait_for_message("/odometry/filtered", Odometry)
pose = PoseWithCovarianceStamped()
pose.header.frame_id = "world"
pose.pose.pose.position.x, pose.pose.pose.position.y = 1.5, 2.5
pose.pose.pose.orientation.w = 1.0  # facing +x
pose.pose.covariance = [0.01 if i in (0, 7, 14, 21, 28, 35) else 0.0 for i in range(36)]
rospy.sleep(1.0)  # the subscribers connect
placed.publish(pose)
rospy.sleep(2.0)  # world_to_odom moves odom, the EKF is placed
ready.publish(Bool(True))
rospy.spin()
