<launch>
  <!-- flight_guard: the failsafes between the commander (publishing flight_guard/cmd_vel) and the
       driver's /cmd_vel: hover, geofence, position lost, navdata silent, battery low (config/flight_guard.yaml). -->
  <arg name="map" default="square" doc="the map whose flight bounds are the geofence" />
  <arg name="config" default="$(find dron_path)/config/flight_guard.yaml" doc="the failsafes' thresholds" />
  <arg name="ardrone" default="$(find dron_path)/config/ardrone.yaml" doc="the drone's command limits (control_vz_max)" />
  <arg name="odometry" default="/odometry/filtered" doc="the pose estimate (nav_msgs/Odometry)" />
  <arg name="frame_id" default="world" doc="the frame of the map's flight bounds" />

  <!-- respawned: a dead guard would leave the drone on its last command (the driver resends it) -->
  <node pkg="dron_path" type="flight_guard" name="flight_guard" output="screen" respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(arg config)" />
    <rosparam command="load" file="$(arg ardrone)" ns="ardrone" />
    <param name="map" value="$(arg map)" />
    <param name="frame_id" value="$(arg frame_id)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
  </node>
</launch>
