<launch>
  <!-- optimizer (§3.7, §4.3): plans each pose, flies it through server_waypoint, marks the map. -->
  <arg name="map" default="square" doc="a shipped map (square, L, H) or a path to a map YAML" />
  <arg name="method" default="Powell" doc="a scipy method (Powell, COBYLA, Nelder-Mead, ...) or greedy / setcover" />
  <arg name="target" default="1.0" doc="coverage fraction at which the drone lands" />
  <arg name="max_cycles" default="500" doc="cycles before giving up" />
  <arg name="odometry" default="/odometry/filtered" doc="the pose estimate the map is marked from" />
  <arg name="results_dir" default="" doc="if set, the mission's CSVs and coverage plot are written there" />
  <arg name="resume" default="" doc="a results folder: go on from that mission's record (its cycles, its seen set)" />
  <arg name="config" default="$(find dron_path)/config/coverage.yaml" doc="sonar, optimizer and planner parameters" />
  <arg name="preflight" default="false" doc="take off only once /preflight/passed says true (a real drone)" />

  <!-- required: the mission is the optimizer's; its end (or death: the record survives it) ends the launch -->
  <node pkg="dron_path" type="optimizer" name="optimizer" output="screen" required="true">
    <rosparam command="load" file="$(arg config)" />
    <param name="map" value="$(arg map)" />
    <param name="method" value="$(arg method)" />
    <param name="target" value="$(arg target)" />
    <param name="max_cycles" value="$(arg max_cycles)" />
    <param name="results_dir" value="$(arg results_dir)" />
    <param name="resume" value="$(arg resume)" />
    <param name="preflight" value="$(arg preflight)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
  </node>
</launch>
