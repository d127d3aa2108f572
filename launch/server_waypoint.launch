<launch>
  <!-- server_waypoint (§3.6, §4.2.4): the actionlib waypoint server and its drone controller.  An
       argument left empty takes the node's default (config/nodes.yaml, config/pid.yaml, config/ardrone.yaml). -->
  <arg name="map" default="" doc="the map whose bounds limit the goals" />
  <arg name="config" default="" doc="PID gains, flight phases, limits of your own (config/pid.yaml's layout)" />
  <arg name="ardrone" default="" doc="the drone's command limits and drag of your own (config/ardrone.yaml's layout), as the bridge was given" />
  <arg name="odometry" default="/odometry/filtered" doc="the pose estimate to follow (nav_msgs/Odometry)" />
  <arg name="frame_id" default="" doc="the frame goals are flown in" />
  <arg name="dead_reckoning" default="/ardrone/odometry" doc="the filter's velocity source, which flight_guard watches" />
  <arg name="guard" default="true" doc="fly through flight_guard (the failsafes own /cmd_vel); false: /cmd_vel directly" />

  <node pkg="dron_path" type="server_waypoint" name="server_waypoint" output="screen" respawn="true" respawn_delay="1">
    <rosparam if="$(eval config != '')" command="load" file="$(arg config)" />
    <rosparam if="$(eval ardrone != '')" command="load" file="$(arg ardrone)" ns="ardrone" />
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(eval frame_id != '')" name="frame_id" value="$(arg frame_id)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
    <remap if="$(arg guard)" from="cmd_vel" to="flight_guard/cmd_vel" />
  </node>
  <include if="$(arg guard)" file="$(find dron_path)/launch/flight_guard.launch">
    <arg name="map" value="$(arg map)" />
    <arg name="ardrone" value="$(arg ardrone)" />
    <arg name="odometry" value="$(arg odometry)" />
    <arg name="frame_id" value="$(arg frame_id)" />
    <arg name="dead_reckoning" value="$(arg dead_reckoning)" />
  </include>
</launch>
