<launch>
  <!-- The map of the coverage mission (§3.8, §4.4): points_acomulador alone.  An argument left empty
       takes the node's default (config/nodes.yaml, config/coverage.yaml). -->
  <arg name="map" default="" doc="a shipped map (square, L, H, office) or a path to a YAML/PLY/PCD map" />
  <arg name="frame_id" default="" doc="the map's frame" />
  <arg name="config" default="" doc="a coverage YAML of your own (config/coverage.yaml's layout), loaded over the defaults" />
  <arg name="odometry" default="/odometry/filtered" doc="the drone's pose estimate, for the live sonar cone" />

  <node pkg="dron_path" type="points_acomulador" name="points_acomulador" output="screen" respawn="true" respawn_delay="1">
    <rosparam if="$(eval config != '')" command="load" file="$(arg config)" />
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(eval frame_id != '')" name="frame_id" value="$(arg frame_id)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
  </node>
</launch>
