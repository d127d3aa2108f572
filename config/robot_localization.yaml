# ekf_localization's defaults: robot_localization's own (noetic-devel, src/ros_filter.cpp and
# params/ekf_template.yaml), so that the node drops in for its ekf_localization_node; the
# mission's configuration is config/ekf.yaml, loaded over these by the launch files.  Each input
# (odomN, poseN, twistN, imuN, numbered from 0 without gaps) takes the suffixes under ``inputs``.
frequency: 30.0                # [Hz] filter and output rate
sensor_timeout: null           # [s] silence after which the filter predicts alone; null: 1 / frequency
two_d_mode: false              # true holds z, roll, pitch and their rates at zero
map_frame: map                 # REP 105's world-fixed frame
odom_frame: odom               # REP 105's continuous odometry frame
base_link_frame: base_link     # the robot's body
world_frame: null              # the frame the filter estimates in; null: odom_frame
publish_tf: true               # world_frame -> base_link_frame (map -> odom when world_frame is map_frame)
gravitational_acceleration: 9.80665  # [m/s^2] removed from an IMU's acceleration when asked
initial_state: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # x y z [m], roll pitch
                               # yaw [rad], their rates [m/s, rad/s], accelerations [m/s^2]; not 15: ignored, warned
process_noise_covariance: null            # 225 values (15 x 15, row-major); null: the diagonal below
process_noise_covariance_diagonal: [0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025, 0.04, 0.01, 0.01, 0.02,
                                    0.01, 0.01, 0.015]  # robot_localization's default matrix's diagonal
                                                        # (its off-diagonal terms are zero); our short form
initial_estimate_covariance: null         # 225 values; null: the diagonal below
initial_estimate_covariance_diagonal: [1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9,
                                       1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9]
# Our own, not robot_localization's (it trusts stamps; config/ekf.yaml says why they are there):
max_future_stamp: 0.25         # [s] a measurement stamped further ahead of now is dropped
max_stamp_lag: 1.0             # [s] a measurement further behind the filter's time is dropped
initialpose: true              # listen to rviz's /initialpose as to set_pose
inputs:                        # each input's suffixes: odom0_config, imu0_queue_size, ...
  _config: [false, false, false, false, false, false, false, false, false, false, false, false, false, false,
            false]             # what it updates: x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az
  _differential: false         # fuse the change between consecutive poses, as a velocity
  _relative: false             # fuse the pose relative to the first one received
  _queue_size: 1               # [messages] the subscription's queue
  _pose_rejection_threshold: .inf             # [Mahalanobis distance] a pose this far off is refused
  _twist_rejection_threshold: .inf            # [Mahalanobis distance] a twist this far off is refused
  _remove_gravitational_acceleration: false   # imuN: subtract gravity from the acceleration
