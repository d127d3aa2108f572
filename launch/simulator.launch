<launch>
  <!-- pybullet_bridge: the simulated AR.Drone 2.0 on the ardrone_autonomy interface, on simulated time
       (or, with clock:=wall, in real time as the drone it stands in for). -->
  <arg name="map" default="square" doc="a shipped map (square, L, H) or a path to a map YAML" />
  <arg name="real_time_factor" default="1.0" doc="simulated seconds per wall second; 0 = as fast as possible" />
  <arg name="navdata_demo" default="false" doc="true: navdata at 15 Hz; false: 200 Hz" />
  <arg name="config" default="$(find dron_path)/config/simulator.yaml" doc="the simulator's parameters" />
  <arg name="ardrone" default="$(find dron_path)/config/ardrone.yaml" doc="the drone's command limits (ardrone_autonomy's names and units) and drag, shared by the bridge and the controller" />
  <arg name="clock" default="sim" doc="sim: simulated time on /clock; wall: real time, wall-clock stamps (a stand-in for the real drone)" />
  <arg name="ground_truth" default="true" doc="publish /ground_truth/state (a real drone has none)" />
  <arg name="camera_streams" default="both" doc="both (tum_simulator) or selected (only the camera chosen by setcamchannel, as a real AR.Drone 2.0)" />
  <arg name="calibration_dir" default="$(find dron_path)/config/cameras" doc="the cameras' calibration files" />

  <arg name="resume" default="" doc="a results folder: the drone starts where that mission's last cycle reached" />
  <param name="/use_sim_time" value="$(eval clock == 'sim')" />
  <!-- neither required nor respawned, as a real drone: its death must not tear the launch down
       before the optimizer has written the mission's record (it ends the mission when /clock stops) -->
  <node pkg="dron_path" type="pybullet_bridge" name="pybullet_bridge" output="screen">
    <rosparam command="load" file="$(arg config)" />
    <rosparam command="load" file="$(arg ardrone)" ns="ardrone" />
    <param name="map" value="$(arg map)" />
    <param name="real_time_factor" value="$(arg real_time_factor)" />
    <param name="navdata_demo" value="$(arg navdata_demo)" />
    <param name="calibration_dir" value="$(arg calibration_dir)" />
    <param name="resume" value="$(arg resume)" />
    <param name="clock" value="$(arg clock)" />
    <param name="camera_streams" value="$(arg camera_streams)" />
    <param unless="$(arg ground_truth)" name="publish_rates/ground_truth" value="0" />
  </node>
</launch>
