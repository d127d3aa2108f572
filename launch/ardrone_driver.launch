<launch>
  <!-- The real AR.Drone 2.0 through ardrone_autonomy (install it in your catkin workspace: it is not
       a Debian package), with the parameters this package assumes: config/ardrone.yaml's command
       limits (the same file pybullet_bridge reads) and config/ardrone_driver.yaml's navdata, video and
       loop settings.  Without ardrone_autonomy, driver_check says so and how to get it. -->
  <arg name="ip" default="192.168.1.1" doc="the drone's IPv4 address (its Wi-Fi access point)" />
  <arg name="ardrone" default="$(find dron_path)/config/ardrone.yaml" doc="the command limits, shared with the simulated drone" />
  <arg name="driver" default="$(find dron_path)/config/ardrone_driver.yaml" doc="the driver's navdata, video and loop settings" />

  <node pkg="dron_path" type="driver_check" name="driver_check" output="screen" required="true" />
  <node pkg="ardrone_autonomy" type="ardrone_driver" name="ardrone_driver" output="screen" clear_params="true"
        args="-ip $(arg ip)">
    <rosparam command="load" file="$(arg ardrone)" />
    <rosparam command="load" file="$(arg driver)" />
  </node>
</launch>
