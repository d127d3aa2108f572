<launch>
  <!-- A drone switched on elsewhere than the map's start pose: the simulated drone starts at
       (1.5, 2.5) facing +x (test/data/square_elsewhere.yaml), the mission knows the square, whose
       start pose is (2.5, 0.5) facing +y; /initialpose (rviz's 2D Pose Estimate) tells it where
       the drone stands before the optimizer takes off (it waits for the "preflight" answer, which
       this launch gives once the placement is sent). -->
  <arg name="results_dir" />
  <arg name="method" default="greedy" doc="any planner method:= names (test_mission flies test/outside_planner.py's)" />
  <param name="/use_sim_time" value="true" />
  <include file="$(find dron_path)/launch/simulator.launch">
    <arg name="map" value="$(find dron_path)/test/data/square_elsewhere.yaml" />
    <arg name="real_time_factor" value="0" />
  </include>
  <include file="$(find dron_path)/launch/localization.launch" />
  <include file="$(find dron_path)/launch/server_waypoint.launch" />
  <include file="$(find dron_path)/launch/points_acomulador.launch" />
  <include file="$(find dron_path)/launch/optimizer.launch">
    <arg name="method" value="$(arg method)" />
    <arg name="target" value="0.03" />
    <arg name="preflight" value="true" />
    <arg name="results_dir" value="$(arg results_dir)" />
  </include>
  <node pkg="dron_path" type="place_drone_test.py" name="place_drone" output="screen" />
</launch>
