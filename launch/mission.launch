<launch>
  <!-- The thesis's whole mission: the simulated AR.Drone (or a real one with sim:=false), its
       localization, the waypoint server, the map and the optimizer, on simulated time.  The
       mission ends (and every node with it) when the optimizer lands the drone.  An argument left
       empty takes the nodes' default (config/nodes.yaml, config/coverage.yaml, config/simulator.yaml). -->
  <arg name="map" default="" doc="a shipped map (square, L, H, office) or a path to a map YAML" />
  <arg name="method" default="" doc="a planner: a scipy method (Powell, COBYLA, Nelder-Mead, ...), greedy, setcover, sweep, an entry point's name or module:Class (rosrun dron_path planners; docs/planners.md)" />
  <arg name="sensing" default="" doc="what marks the map: at_pose (the thesis's: the cone at each pose reached) or continuous (every /sonar_front reading, from the estimate at its stamp)" />
  <arg name="target" default="" doc="coverage fraction at which the drone lands" />
  <arg name="max_cycles" default="" doc="cycles before giving up" />
  <arg name="config" default="" doc="a coverage YAML of your own for the optimizer (config/coverage.yaml's layout; planner: holds an outside planner's keys)" />
  <arg name="real_time_factor" default="" doc="simulated seconds per wall second; 0 = as fast as possible" />
  <arg name="sim" default="true" doc="start pybullet_bridge; false: a real ardrone_autonomy driver is running" />
  <arg name="rviz" default="false" doc="open rviz with config/mission.rviz" />
  <arg name="record" default="true" doc="record the mission's topics with rosbag into results_dir" />
  <arg name="results_dir" default="" doc="where the bag, cycles.csv, summary.csv and coverage.png go ('' = nowhere)" />
  <arg name="resume" default="" doc="a results folder of a stopped mission: go on from its record, the drone where it last reached" />
  <arg name="driver" default="" doc="sim:=false: the driver's parameter namespace, checked by preflight (the simulated drone's: /pybullet_bridge/ardrone)" />
  <arg name="seed" default="" doc="the seed of every random stream of the run (the simulator's sensor noise), a whole number &gt;= 0; the same seed, the same noise (the timing of the processes still varies)" />
  <arg name="require_code" default="" doc="sim:=false: false lets preflight pass with no floor code read before take-off (true: hold the drone over one)" />

  <!-- every argument checked first, at parse time: a wrong one stops the launch before anything
       starts, with one line saying what is allowed (dron_path.mission.arguments) -->
  <param name="/mission_arguments" command="rosrun dron_path check_mission map:=$(arg map) method:=$(arg method) sensing:=$(arg sensing)
         target:=$(arg target) max_cycles:=$(arg max_cycles) real_time_factor:=$(arg real_time_factor) resume:=$(arg resume) seed:=$(arg seed)" />
  <param name="/use_sim_time" value="$(arg sim)" />
  <include if="$(arg sim)" file="$(find dron_path)/launch/simulator.launch">
    <arg name="map" value="$(arg map)" />
    <arg name="real_time_factor" value="$(arg real_time_factor)" />
    <arg name="resume" value="$(arg resume)" />
    <arg name="seed" value="$(arg seed)" />
  </include>
  <include file="$(find dron_path)/launch/localization.launch">
    <arg name="map" value="$(arg map)" />
    <arg name="resume" value="$(arg resume)" />
    <arg name="real_driver" value="$(eval not sim)" />
  </include>
  <include file="$(find dron_path)/launch/server_waypoint.launch">
    <arg name="map" value="$(arg map)" />
    <!-- beside a real driver, ours is the filter's (localization.launch) -->
    <arg unless="$(arg sim)" name="dead_reckoning" value="/simulador_odometry/odometry" />
  </include>
  <include file="$(find dron_path)/launch/points_acomulador.launch">
    <arg name="map" value="$(arg map)" />
  </include>
  <!-- a real drone: the preflight checks first; the optimizer takes off only when they pass -->
  <node unless="$(arg sim)" pkg="dron_path" type="preflight" name="preflight" output="screen">
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(eval driver != '')" name="driver" value="$(arg driver)" />
    <param if="$(eval require_code != '')" name="require_code" value="$(arg require_code)" />
    <param name="stay" value="true" />  <!-- its latched answer lives as long as the node -->
    <param name="settle" value="10.0" />
  </node>
  <include file="$(find dron_path)/launch/optimizer.launch">
    <arg unless="$(arg sim)" name="preflight" value="true" />
    <arg unless="$(arg sim)" name="dead_reckoning" value="/simulador_odometry/odometry" />
    <arg name="map" value="$(arg map)" />
    <arg name="method" value="$(arg method)" />
    <arg name="sensing" value="$(arg sensing)" />
    <arg name="target" value="$(arg target)" />
    <arg name="max_cycles" value="$(arg max_cycles)" />
    <arg name="config" value="$(arg config)" />
    <arg name="results_dir" value="$(arg results_dir)" />
    <arg name="resume" value="$(arg resume)" />
  </include>
  <!-- the bag: everything but the camera images (a 60 fps stream would dominate it) and /clock
       (the bag is stamped in sim time, and rosbag play's clock option publishes it from those stamps) -->
  <node if="$(eval record and results_dir != '')" pkg="dron_path" type="record_mission" name="record"
        args="$(arg results_dir)/mission.bag /tf /tf_static /ardrone/navdata /ardrone/imu /ardrone/odometry /simulador_odometry/odometry
              /landmark_odom /odometry/filtered /ground_truth/state /cmd_vel /points_acomulador/cloud
              /points_acomulador/coverage /points_acomulador/markers /points_acomulador/drone_cone /optimizer/poses
              /server_waypoint/goal /server_waypoint/result /server_waypoint/feedback /server_waypoint/velocity_setpoint
              /visp_auto_tracker/code_message
              /visp_auto_tracker/status" />
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find dron_path)/config/mission.rviz" />
</launch>
