<launch>
  <!-- server_waypoint (§3.6, §4.2.4): the actionlib waypoint server and its drone controller. -->
  <arg name="map" default="square" doc="the map whose bounds limit the goals" />
  <arg name="config" default="$(find dron_path)/config/pid.yaml" doc="PID gains, flight phases, limits" />
  <arg name="ardrone" default="$(find dron_path)/config/ardrone.yaml" doc="the drone's command limits (ardrone_autonomy's names and units) and drag, shared by the bridge and the controller" />
  <arg name="odometry" default="/odometry/filtered" doc="the pose estimate to follow (nav_msgs/Odometry)" />
  <arg name="frame_id" default="world" doc="the frame goals are flown in" />
  <arg name="guard" default="true" doc="fly through flight_guard (the failsafes own /cmd_vel); false: /cmd_vel directly" />

  <node pkg="dron_path" type="server_waypoint" name="server_waypoint" output="screen" respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(arg config)" />
    <rosparam command="load" file="$(arg ardrone)" ns="ardrone" />
    <param name="map" value="$(arg map)" />
    <param name="frame_id" value="$(arg frame_id)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
    <remap if="$(arg guard)" from="cmd_vel" to="flight_guard/cmd_vel" />
  </node>
  <include if="$(arg guard)" file="$(find dron_path)/launch/flight_guard.launch">
    <arg name="map" value="$(arg map)" />
    <arg name="ardrone" value="$(arg ardrone)" />
    <arg name="odometry" value="$(arg odometry)" />
    <arg name="frame_id" value="$(arg frame_id)" />
  </include>
</launch>
