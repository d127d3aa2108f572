<launch>
  <!-- mission.launch with sim:=false, as against a real AR.Drone behind ardrone_autonomy: the
       simulated drone runs here as that hardware (wall clock, real time, no /clock, no ground
       truth, one camera streaming at a time),
       started apart from the mission exactly as a driver would be. -->
  <arg name="results_dir" />
  <arg name="target" default="0.05" />
  <include file="$(find dron_path)/launch/simulator.launch">
    <arg name="clock" value="wall" />
    <arg name="ground_truth" value="false" />
    <arg name="camera_streams" value="selected" />
    <arg name="interface" value="ardrone_autonomy" />
  </include>
  <include file="$(find dron_path)/launch/mission.launch">
    <arg name="sim" value="false" />
    <arg name="driver" value="/pybullet_bridge/ardrone" />
    <arg name="require_code" value="false" />  <!-- the landed drone's camera sees no whole code -->
    <arg name="method" value="greedy" />
    <arg name="target" value="$(arg target)" />
    <arg name="results_dir" value="$(arg results_dir)" />
  </include>
</launch>
