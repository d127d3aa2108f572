<launch>
  <!-- optimizer (§3.7, §4.3): plans each pose, flies it through server_waypoint, marks the map.  An
       argument left empty takes the node's default (config/nodes.yaml, config/coverage.yaml). -->
  <arg name="map" default="" doc="a shipped map (square, L, H, office) or a path to a map YAML" />
  <arg name="method" default="" doc="a planner: a scipy method (Powell, COBYLA, Nelder-Mead, ...), greedy, setcover, sweep, an entry point's name or module:Class (rosrun dron_path planners; docs/planners.md)" />
  <arg name="sensing" default="" doc="what marks the map: at_pose (the thesis's: the cone at each pose reached) or continuous (every forward-sonar reading, from the estimate at its stamp)" />
  <arg name="sonar_front" default="/sonar_front" doc="the forward sonar (sensor_msgs/Range) continuous sensing reads" />
  <arg name="target" default="" doc="coverage fraction at which the drone lands" />
  <arg name="max_cycles" default="" doc="cycles before giving up" />
  <arg name="odometry" default="/odometry/filtered" doc="the pose estimate the map is marked from" />
  <arg name="dead_reckoning" default="/ardrone/odometry" doc="the filter's dead-reckoning (nav_msgs/Odometry): a restarted EKF is placed at its last estimate carried over the gap by it" />
  <arg name="results_dir" default="" doc="if set, the mission's CSVs and coverage plot are written there" />
  <arg name="resume" default="" doc="a results folder: go on from that mission's record (its cycles, its seen set)" />
  <arg name="config" default="" doc="a coverage YAML of your own (config/coverage.yaml's layout), loaded over the defaults" />
  <arg name="preflight" default="" doc="true: take off only once /preflight/passed says true (a real drone)" />

  <!-- required: the mission is the optimizer's; its end (or death: the record survives it) ends the launch -->
  <node pkg="dron_path" type="optimizer" name="optimizer" output="screen" required="true">
    <rosparam if="$(eval config != '')" command="load" file="$(arg config)" />
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(eval method != '')" name="optimizer/method" value="$(arg method)" />
    <param if="$(eval sensing != '')" name="sensing/mode" value="$(arg sensing)" />
    <param if="$(eval target != '')" name="optimizer/target" value="$(arg target)" />
    <param if="$(eval max_cycles != '')" name="optimizer/max_cycles" value="$(arg max_cycles)" />
    <param if="$(eval results_dir != '')" name="results_dir" value="$(arg results_dir)" />
    <param if="$(eval resume != '')" name="resume" value="$(arg resume)" />
    <param if="$(eval preflight != '')" name="preflight" value="$(arg preflight)" />
    <remap from="odometry/filtered" to="$(arg odometry)" />
    <remap from="ardrone/odometry" to="$(arg dead_reckoning)" />
    <remap from="sonar_front" to="$(arg sonar_front)" />
  </node>
</launch>
