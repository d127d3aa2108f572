<launch>
  <!-- The thesis's localization (§4.1): dead-reckoning from navdata, QR landmarks from the bottom
       camera through the ViSP tracker, and the EKF fusing them with the IMU.  Also the static
       world -> odom transform (the map's start pose), so odom starts where the drone does.  An
       argument left empty takes the nodes' defaults (config/nodes.yaml and each node's file); the
       EKF runs on the thesis's configuration, config/ekf.yaml, over robot_localization's defaults. -->
  <arg name="map" default="" doc="a shipped map (square, L, H, office) or a path; its start_pose places odom" />
  <arg name="ekf_config" default="$(find dron_path)/config/ekf.yaml" doc="ekf_localization's parameters (robot_localization's names)" />
  <arg name="odometry_config" default="" doc="simulador_odometry's parameters of your own (config/odometry.yaml's layout)" />
  <arg name="camera" default="/ardrone/bottom" doc="the camera the tracker looks through" />
  <arg name="resume" default="" doc="a results folder: odom starts where that mission's last cycle reached" />
  <arg name="select_bottom_camera" default="true" doc="call /ardrone/setcamchannel 1 at start: a real AR.Drone 2.0 streams one camera at a time" />
  <arg name="real_driver" default="false" doc="true: ardrone_autonomy's driver runs, and owns /ardrone/odometry and odom -> ardrone_base_link; ours move out of its way (docs/design.md, Frames)" />
  <!-- beside a real driver: the frame where the drone was switched on, static in world, the EKF's
       map frame, above the driver's odom (world -> odom_start -> odom -> ardrone_base_link) -->
  <arg name="start_frame" value="odom_start" />

  <node if="$(arg select_bottom_camera)" pkg="rosservice" type="rosservice" name="select_bottom_camera"
        args="call --wait /ardrone/setcamchannel 1" />

  <!-- every node here respawns (docs/design.md, "Faults"): none holds state the mission cannot give back -->
  <node pkg="dron_path" type="world_to_odom" name="world_to_odom" output="screen" respawn="true" respawn_delay="1">
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(eval resume != '')" name="resume" value="$(arg resume)" />
    <param if="$(arg real_driver)" name="odom_frame" value="$(arg start_frame)" />
  </node>
  <node pkg="dron_path" type="simulador_odometry" name="simulador_odometry" output="screen" respawn="true" respawn_delay="1">
    <rosparam if="$(eval odometry_config != '')" command="load" file="$(arg odometry_config)" />
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <!-- beside the driver, which publishes its own /ardrone/odometry: ours on a topic of its own -->
    <param if="$(arg real_driver)" name="frame_id" value="$(arg start_frame)" />
    <remap if="$(arg real_driver)" from="ardrone/odometry" to="/simulador_odometry/odometry" />
  </node>
  <node pkg="dron_path" type="visp_auto_tracker" name="visp_auto_tracker" output="screen" respawn="true" respawn_delay="1">
    <param name="model_path" value="$(find dron_path)/config/tracker" />
    <rosparam command="load" file="$(find dron_path)/config/visp_auto_tracker.yaml" />
    <!-- the map's code size [m], so a floor printed at another size just works -->
    <param name="code_size" command="rosrun dron_path map_info code_size $(arg map)" />
    <!-- our calibration of the bottom camera, for a driver whose camera_info has none -->
    <rosparam command="load" file="$(find dron_path)/config/cameras/bottom.yaml" ns="fallback_camera" />
    <remap from="/visp_auto_tracker/image_raw" to="$(arg camera)/image_raw" />
    <remap from="/visp_auto_tracker/camera_info" to="$(arg camera)/camera_info" />
  </node>
  <node pkg="dron_path" type="qr_marker" name="qr_marker" output="screen" respawn="true" respawn_delay="1">
    <param if="$(eval map != '')" name="map" value="$(arg map)" />
    <param if="$(arg real_driver)" name="odom_frame" value="$(arg start_frame)" />
    <remap if="$(arg real_driver)" from="ardrone/odometry" to="/simulador_odometry/odometry" />  <!-- the filter's, watched for outages -->
  </node>
  <!-- a restarted EKF starts at odom's origin: the optimizer places it at the last estimate (set_pose) -->
  <node pkg="dron_path" type="ekf_localization" name="ekf_localization" output="screen" clear_params="true" respawn="true" respawn_delay="1">
    <rosparam command="load" file="$(arg ekf_config)" />
    <!-- the velocity server_waypoint asks for: the control input, when the configuration's use_control is on -->
    <remap from="cmd_vel" to="/server_waypoint/velocity_setpoint" />
    <!-- beside a real driver, robot_localization's two levels: the EKF estimates in start_frame and
         publishes start_frame -> odom over the driver's odom -> ardrone_base_link -->
    <param if="$(arg real_driver)" name="map_frame" value="$(arg start_frame)" />
    <param if="$(arg real_driver)" name="world_frame" value="$(arg start_frame)" />
    <param if="$(arg real_driver)" name="odom1" value="/simulador_odometry/odometry" />
  </node>
</launch>
