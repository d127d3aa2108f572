<launch>
  <!-- Localization in flight: the simulator, the thesis's localization and server_waypoint on the
       EKF's estimate, and the benchmark flying a tour and printing the position errors. -->
  <arg name="duration" default="" doc="seconds of sim time to fly (default: config/nodes.yaml's)" />
  <arg name="real_time_factor" default="" doc="simulated seconds per wall second; 0 = as fast as possible" />
  <include file="$(find dron_path)/launch/simulator.launch">
    <arg name="real_time_factor" value="$(arg real_time_factor)" />
  </include>
  <include file="$(find dron_path)/launch/localization.launch" />
  <include file="$(find dron_path)/launch/server_waypoint.launch" />
  <node pkg="dron_path" type="localization_bench" name="localization_bench" output="screen" required="true">
    <param if="$(eval duration != '')" name="duration" value="$(arg duration)" />
  </node>
</launch>
