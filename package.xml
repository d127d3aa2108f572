<?xml version="1.0"?>
<package format="3">
  <name>dron_path</name>
  <version>0.1.0</version>
  <description>
    Next-best-view coverage of a point-cloud room map by a simulated Parrot AR.Drone 2.0 with a
    forward sonar: the system of "Búsqueda del camino óptimo en mapeo de habitación simulada
    utilizando drones con sonar" (Universidad de Chile, 2020) rebuilt as ROS 1 software.
  </description>
  <maintainer email="dev@dron-path.invalid">dron_path developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>actionlib_msgs</depend>
  <depend>roscpp</depend>
  <depend>message_filters</depend>
  <depend>sensor_msgs</depend>
  <depend>libvisp-dev</depend>
  <depend>libzbar-dev</depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>tf2_geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosservice</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend version_gte="1.17">python3-numpy</exec_depend>
  <!-- scipy.optimize.milp (the set-cover planner) is 1.9's: Noetic's Ubuntu 20.04 has 1.3, pip's
       requirements.txt brings a newer one there (README, "Supported platforms") -->
  <exec_depend version_gte="1.9">python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend version_gte="3.1">python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-qrcode</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-venv</exec_depend>
  <!-- pybullet and plyfile have no Debian package: `rosrun dron_path install-python-deps` puts them
       (requirements.txt) in the package's venv, which the nodes that need them find -->

  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pyzbar</test_depend>
</package>
