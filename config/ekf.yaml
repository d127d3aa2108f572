# ekf_localization with the thesis's configuration (§4.1.3), in robot_localization's parameter names
# (see robot_localization's params/ekf_template.yaml for each key's full meaning).
frequency: 50                  # [Hz] filter and output rate; the thesis raised it from 30 (§4.1.3)
# sensor_timeout: 0.02         # [s] silence after which the filter predicts alone (default 1/frequency)
two_d_mode: false              # true holds z, roll, pitch and their rates at zero
map_frame: world               # REP 105 frames: the map (the room) ...
odom_frame: odom               # ... the continuous odometry frame (world -> odom is the start pose) ...
base_link_frame: ardrone_base_link  # ... and the drone
# world_frame: odom            # the frame the filter estimates in (default odom_frame, as the thesis leaves it)
publish_tf: true               # odom -> ardrone_base_link
# Not robot_localization's (it trusts stamps): a measurement stamped more than this ahead of the
# clock or behind the filter is dropped, so one bad stamp cannot throw the filter's time forward or
# correct it with stale data.  On simulated time "now" is the last /clock this node has read, which
# on a loaded machine lags the sensors' stamps by several /clock periods (0.05 and 0.1 s dropped
# good ones; a bad stamp is seconds or years off).
max_future_stamp: 0.25         # [s] ahead of now
max_stamp_lag: 1.0             # [s] behind the filter's time (a QR fix is ~50 ms late)
initialpose: false             # not robot_localization's: false leaves rviz's /initialpose to world_to_odom, which
                               # moves odom (the drone's switch-on pose, where the IMU's heading counts from) to it
                               # and puts this filter at odom's origin; true: this filter takes it, odom stays

# Each sensor's _config selects what it updates, in this order:
#   x, y, z, roll, pitch, yaw, vx, vy, vz, vroll, vpitch, vyaw, ax, ay, az
odom0: /landmark_odom          # qr_marker: position from the QR codes (§4.1.2)
odom0_publisher: qr_marker     # not robot_localization's: a fix from any other node is refused (a spoofer);
                               # relative: the node beside the EKF, in its namespace
odom0_config: [true,  true,  true,
               false, false, false,
               false, false, false,
               false, false, false,
               false, false, false]
odom0_pose_rejection_threshold: 5.0   # not in the thesis: a fix this many sigmas off is refused, as when
                                      # the tracker slides onto a neighbouring code (0.4 m away)
odom1: /ardrone/odometry       # simulador_odometry: height, attitude and velocities from navdata (§4.1.1)
odom1_publisher: simulador_odometry  # not robot_localization's: beside a real driver, its own odometry is refused
                               # (beside a real driver: /simulador_odometry/odometry, localization.launch)
odom1_pose_rejection_threshold: 10.0   # not in the thesis: a height or attitude this many sigmas off is a
odom1_twist_rejection_threshold: 10.0  # glitch (a burst of absurd navdata), refused whole; normal flight
                                       # stays well inside (fault_bench's bad-data cases measure it)
odom1_config: [false, false, true,     # z: not in the thesis (which takes z from the codes alone): altd,
               true,  true,  true,     #    the altimeter; above ~2 m no code is read and z integrated
               true,  true,  true,     #    from vz drifted until the z PID flew the drone over the walls
               false, false, false,
               false, false, false]
imu0: /ardrone/imu             # attitude and body rates
imu0_pose_rejection_threshold: 10.0    # the same gates for the IMU's attitude ...
imu0_twist_rejection_threshold: 10.0   # ... and body rates
imu0_config: [false, false, false,
              true,  true,  true,
              false, false, false,
              true,  true,  true,
              false, false, false]
# The thesis lists 12 values; robot_localization needs 15 and ignores the parameter with a warning,
# starting from zeros anyway (the drone starts at the origin of odom).
initial_state: [0.0, 0.0, 0.0,
                0.0, 0.0, 0.0,
                0.0, 0.0, 0.0,
                0.0, 0.0, 0.0]
