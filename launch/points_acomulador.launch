<launch>
  <!-- The map of the coverage mission (§3.8, §4.4): points_acomulador alone. -->
  <arg name="map" default="square" doc="a shipped map (square, L, H) or a path to a YAML/PLY/PCD map" />
  <arg name="frame_id" default="world" doc="the map's frame" />
  <arg name="config" default="$(find dron_path)/config/coverage.yaml" doc="sonar and recommend parameters" />
  <arg name="odometry" default="/odometry/filtered" doc="the drone's pose estimate, for the live sonar cone" />

  <node pkg="dron_path" type="points_acomulador" name="points_acomulador" output="screen" respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(arg config)" />
    <param name="map" value="$(arg map)" />
    <param name="frame_id" value="$(arg frame_id)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
  </node>
</launch>
