<launch>
  <!-- Localization in flight: the simulator, the thesis's localization and server_waypoint on the
       EKF's estimate, and the benchmark flying a tour and printing the position errors. -->
  <arg name="duration" default="120" doc="seconds of sim time to fly" />
  <arg name="real_time_factor" default="1.0" />
  <include file="$(find dron_path)/launch/simulator.launch">
    <arg name="real_time_factor" value="$(arg real_time_factor)" />
  </include>
  <include file="$(find dron_path)/launch/localization.launch" />
  <include file="$(find dron_path)/launch/server_waypoint.launch" />
  <node pkg="dron_path" type="localization_bench" name="localization_bench" output="screen" required="true">
    <param name="duration" value="$(arg duration)" />
  </node>
</launch>
