# ekf_localization's defaults: robot_localization's own (noetic-devel: src/ros_filter.cpp reads each
# key, params/ekf_template.yaml documents it), so that the node drops in for its
# ekf_localization_node; the mission's configuration is config/ekf.yaml, loaded over these by the
# launch files.  Each input (odomN, poseN, twistN, imuN, numbered from 0 without gaps) takes the
# suffixes of its kind under ``inputs``.  docs/localization.md says what each does here.
frequency: 30.0                # [Hz] filter and output rate
sensor_timeout: null           # [s] silence after which the filter predicts alone; null: 1 / frequency
two_d_mode: false              # true holds z, roll, pitch and their rates at zero
transform_time_offset: 0.0     # [s] added to the stamp of the transform published (future-dating it)
transform_timeout: 0.0         # [s] how long a measurement's transform look-up may wait (0: what tf has now)
print_diagnostics: true        # publish the filter's state on /diagnostics
debug: false                   # write a readable log of the filter's steps to debug_out_file
debug_out_file: robot_localization_debug.txt  # the debug log's path (relative: to the node's working directory)
publish_tf: true               # world_frame -> base_link_frame (map -> odom when world_frame is map_frame)
publish_acceleration: false    # publish accel/filtered (geometry_msgs/AccelWithCovarianceStamped)
permit_corrected_publication: false  # publish again a state corrected by a lagged measurement, its stamp older
map_frame: map                 # REP 105's world-fixed frame
odom_frame: odom               # REP 105's continuous odometry frame
base_link_frame: base_link     # the robot's body
base_link_frame_output: null   # the child frame of the output and its tf; null: base_link_frame
world_frame: null              # the frame the filter estimates in; null: odom_frame
invert_tf: false               # publish base_link_frame -> world_frame instead (its inverse)
tf_prefix: ""                  # prepended to every frame (robot_localization searches it up the namespaces)
silent_tf_failure: false       # no warning when a measurement's transform is missing (robot_localization: /silent_tf_failure)
smooth_lagged_data: false      # a measurement older than the filter's time is re-filtered from the kept history
history_length: 0.0            # [s] how much history is kept for that (its absolute value)
reset_on_time_jump: false      # ROS time jumping back (a bag restarted) resets the filter
predict_to_current_time: false # each cycle without a measurement predicts to now and publishes
use_control: false             # use a commanded velocity (topic cmd_vel) in the prediction
stamped_control: false         # the command is a geometry_msgs/TwistStamped (false: a Twist, stamped on arrival)
control_timeout: null          # [s] a command older than this counts as zero; null: sensor_timeout
control_config: [false, false, false, false, false, false]  # the command's members used: vx vy vz vroll vpitch vyaw
acceleration_limits: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]         # [m/s^2, rad/s^2] most the command may accelerate each
acceleration_gains: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]          # [1/s] the acceleration per unit of velocity error
deceleration_limits: null      # [m/s^2, rad/s^2] the same while slowing down; null: acceleration_limits
deceleration_gains: null       # [1/s]; null: acceleration_gains
dynamic_process_noise_covariance: false  # scale the pose's process noise by the speed (none standing still)
gravitational_acceleration: 9.80665  # [m/s^2] removed from an IMU's acceleration when asked
disabled_at_startup: false     # start without processing or publishing until ~enable or ~toggle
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
inputs:                        # each kind's suffixes: odom0_config, imu0_queue_size, ...
  odom:
    _config: &config [false, false, false, false, false, false, false, false, false, false, false, false, false,
                      false, false]  # what it updates: x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az
    _differential: false       # fuse the change between consecutive poses, as a velocity
    _relative: false           # fuse the pose relative to the first one received
    _pose_use_child_frame: false  # the pose is of the message's child_frame_id, not of base_link_frame
    _pose_rejection_threshold: &threshold .inf  # [Mahalanobis distance] a pose this far off is refused
    _twist_rejection_threshold: *threshold      # [Mahalanobis distance] a twist this far off is refused
    _queue_size: &queue 1      # [messages] the subscription's queue
    _nodelay: &nodelay false   # the subscription asks for TCP_NODELAY
    _publisher: &publisher ""  # not robot_localization's: the one node whose messages it takes ("" = any node's, as
                               # robot_localization; a relative name is in the EKF's namespace); another node's are
                               # refused, and named once (a spoofer)
  pose:
    _config: *config
    _differential: false
    _relative: false
    _rejection_threshold: *threshold
    _queue_size: *queue
    _nodelay: *nodelay
    _publisher: *publisher
  twist:
    _config: *config
    _rejection_threshold: *threshold
    _queue_size: *queue
    _nodelay: *nodelay
    _publisher: *publisher
  imu:
    _config: *config
    _differential: false
    _relative: false
    _pose_rejection_threshold: *threshold      # the orientation
    _twist_rejection_threshold: *threshold     # the angular velocity
    _linear_acceleration_rejection_threshold: *threshold
    _remove_gravitational_acceleration: false  # subtract gravity from the acceleration
    _queue_size: *queue
    _nodelay: *nodelay
    _publisher: *publisher
