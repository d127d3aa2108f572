<launch>
  <!-- pybullet_bridge: the simulated AR.Drone 2.0 on the ardrone_autonomy interface, on simulated time
       (or, with clock:=wall interface:=ardrone_autonomy, in real time as the drone and the driver it
       stands in for).  An argument left empty takes the node's default (config/nodes.yaml,
       config/simulator.yaml, config/ardrone.yaml). -->
  <arg name="map" default="" doc="a shipped map (square, L, H, office) or a path to a map YAML" />
  <arg name="real_time_factor" default="" doc="simulated seconds per wall second; 0 = as fast as possible" />
  <arg name="navdata_demo" default="" doc="true: navdata at 15 Hz; false: 200 Hz" />
  <arg name="config" default="" doc="a simulator YAML of your own (config/simulator.yaml's layout), loaded over the defaults" />
  <arg name="ardrone" default="" doc="the drone's command limits and drag of your own (config/ardrone.yaml's layout)" />
  <arg name="clock" default="" doc="sim: simulated time on /clock; wall: real time, wall-clock stamps (a stand-in for the real drone)" />
  <arg name="ground_truth" default="true" doc="false: no /ground_truth/state (a real drone has none)" />
  <arg name="interface" default="" doc="tum_simulator (Gazebo's, the default) or ardrone_autonomy (the real driver's ardrone/odometry, odom tf and camera frames)" />
  <arg name="camera_streams" default="" doc="both (tum_simulator) or selected (only the camera chosen by setcamchannel, as a real AR.Drone 2.0)" />
  <arg name="calibration_dir" default="" doc="the cameras' calibration files (default: the package's config/cameras)" />
  <arg name="resume" default="" doc="a results folder: the drone starts where that mission's last cycle reached" />
  <arg name="seed" default="" doc="the sensor noise's random seed, a whole number &gt;= 0 (config/simulator.yaml's seed: the same seed, the same noise)" />

  <param name="/use_sim_time" value="$(eval clock != 'wall')" />
  <!-- neither required nor respawned, as a real drone: its death must not tear the launch down
       before the optimizer has written the mission's record (it ends the mission when /clock stops) -->
  <node pkg="dron_path" type="pybullet_bridge" name="pybullet_bridge" output="screen">
    <rosparam if="$(eval config != '')" command="load" file="$(arg config)" />
    <rosparam if="$(eval ardrone != '')" command="load" file="$(arg ardrone)" ns="ardrone" />
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(eval real_time_factor != '')" name="real_time_factor" value="$(arg real_time_factor)" />
    <param if="$(eval navdata_demo != '')" name="navdata_demo" value="$(arg navdata_demo)" />
    <param if="$(eval calibration_dir != '')" name="calibration_dir" value="$(arg calibration_dir)" />
    <param if="$(eval resume != '')" name="resume" value="$(arg resume)" />
    <param if="$(eval seed != '')" name="seed" value="$(arg seed)" type="int" />
    <param if="$(eval clock != '')" name="clock" value="$(arg clock)" />
    <param if="$(eval interface != '')" name="interface" value="$(arg interface)" />
    <param if="$(eval camera_streams != '')" name="camera_streams" value="$(arg camera_streams)" />
    <param unless="$(arg ground_truth)" name="publish_rates/ground_truth" value="0" />
  </node>
</launch>
