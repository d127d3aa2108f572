<launch>
  <!-- flight_guard: the failsafes between the commander (publishing flight_guard/cmd_vel) and the
       driver's /cmd_vel: hover, geofence, position lost, navdata silent, battery low.  An argument
       left empty takes the node's default (config/nodes.yaml, config/flight_guard.yaml, config/ardrone.yaml). -->
  <arg name="map" default="" doc="the map whose flight bounds are the geofence" />
  <arg name="config" default="" doc="the failsafes' thresholds of your own (config/flight_guard.yaml's layout)" />
  <arg name="ardrone" default="" doc="the drone's command limits of your own (config/ardrone.yaml's layout: control_vz_max)" />
  <arg name="odometry" default="/odometry/filtered" doc="the pose estimate (nav_msgs/Odometry)" />
  <arg name="frame_id" default="" doc="the frame of the map's flight bounds" />
  <arg name="dead_reckoning" default="/ardrone/odometry" doc="the filter's velocity source (nav_msgs/Odometry), watched for silence" />

  <!-- respawned: a dead guard would leave the drone on its last command (the driver resends it) -->
  <node pkg="dron_path" type="flight_guard" name="flight_guard" output="screen" respawn="true" respawn_delay="1">
    <rosparam if="$(eval config != '')" command="load" file="$(arg config)" />
    <rosparam if="$(eval ardrone != '')" command="load" file="$(arg ardrone)" ns="ardrone" />
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(eval frame_id != '')" name="frame_id" value="$(arg frame_id)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
    <remap from="ardrone/odometry" to="$(arg dead_reckoning)" />
  </node>
</launch>
