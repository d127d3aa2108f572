# pybullet_bridge: the simulated AR.Drone 2.0 (dron_path.sim.simulator).  SI units unless the key says
# otherwise.  The drone's command limits and drag are config/ardrone.yaml's (shared with server_waypoint
# and the real driver's launch); a launch file may override them under ~ardrone.
physics_rate: 200          # physics steps per simulated second [Hz]
real_time_factor: 1.0      # simulated seconds per wall second; 0 = as fast as the machine goes
clock: sim                 # sim: publish /clock, stamp with simulated time; wall: stamp with the wall clock at
                           # real time and publish no /clock (the drone as hardware, for mission.launch sim:=false)
navdata_demo: false        # true: navdata at 15 Hz (navdata_demo); false: 200 Hz, as the real drone's full navdata
heading_reference: start   # navdata rotZ and the IMU's yaw: from the start heading, like the real drone's (or world)
selected_camera: front     # /ardrone/image_raw at start (the driver starts on the front camera)
camera_streams: both       # both: front and bottom topics stream together (tum_simulator); selected: only the
                           # selected camera's topic updates, as ardrone_autonomy on a real AR.Drone 2.0
max_lead: 0.1              # [s of sim time] with clock: sim, stepping waits while the simulation is this far ahead
                           # of the newest odometry/filtered: flat out (real_time_factor 0) the drone must not outrun
                           # its own localization on a busy machine (0: never wait)
lead_wait: 0.5             # [s of wall time] a wait longer than this stops waiting until the estimate moves again
                           # (a dead or absent EKF does not freeze the simulation); meanwhile the simulation keeps
                           # the pace it had so far, not racing ahead of the nodes that watch the silence
report_period: 60.0        # [s of sim time] between the console's progress lines (sim time, real-time factor)
publish_rates:             # [Hz of sim time]; navdata and the IMU follow navdata_demo, cameras their own rate
  clock: 50.0              # /clock with clock: sim.  Every node on sim time wakes for each message, so this is
                           # the rate the nodes need (the EKF's 50 Hz; the controller's 30 Hz loop wakes on the
                           # next tick, 30 Hz on average), not the physics' 200 Hz; a message is stamped at most
                           # one clock period (20 ms) ahead of /clock, inside the nodes' max_future gates (0.25 s)
  ground_truth: 100.0      # 0: no /ground_truth/state (as with a real drone)
  sonar: 25.0              # /sonar_height, the downward sonar
  sonar_front: 10.0        # /sonar_front, the thesis's forward sonar (continuous sensing reads it); 0: none
seed: 0                    # random seed of the sensor noise (a run is repeatable)
drone:
  mass: 0.42               # [kg], with the indoor hull
  size: [0.52, 0.52, 0.13] # hull box [m]; ardrone_base_link is at its underside
firmware:                  # the on-board loop's first-order response (tum_ardrone's identified model)
  attitude_gain: 10.0      # [1/s] roll/pitch reach their set-point with tau = 0.1 s
  yaw_rate_gain: 10.0      # [1/s] yaw rate likewise
  vz_time_constant: 0.7    # [s] vertical speed
  hover_velocity_gain: 1.5 # [1/s] hover brakes horizontal speed at this rate (the optical-flow hold)
  altitude_hold_gain: 0.7  # [1/s] with linear.z = 0 the altitude is held by this P term (damping 0.7 with vz_time_constant)
  takeoff_altitude: 1.0    # [m] where takeoff ends and hover begins
  takeoff_speed: 0.7       # [m/s]
  landing_speed: 0.5       # [m/s]
  command_timeout: 0.5     # [s] the firmware's watchdog: no command for this long while flying means hover. As
                           # ardrone_autonomy, the bridge resends the last /cmd_vel at every step while the link
                           # is up (a dead commander leaves the drone flying it: flight_guard hovers it), so this
                           # fires only when the link drops (the bridge's ~drop_link)
battery:
  drain: false             # the thesis's missions outlast a battery (Powell on the square: 35 min of flight)
  start_percent: 100.0
  flight_minutes: 12.0     # with drain: a full battery lasts this long with the motors on; empty means land
sonar:                     # the downward ultrasound range finder behind altd and /sonar_height
  min_range: 0.03          # [m]
  max_range: 3.0           # [m] (the thesis's 3 m limit)
  field_of_view: 0.35      # [rad]
front_sonar:               # the thesis's forward sonar (§4.4.1; no AR.Drone has one): /sonar_front, sensor_msgs/Range.
                           # Its cone and range are config/coverage.yaml's sonar (the coverage model's); it reads
                           # the nearest surface a bundle of rays inside that cone meets (inf: none within range)
  xyz: [0.27, 0.0, 0.065]  # [m] in ardrone_base_link: on the hull's front edge, at its middle height
  min_range: 0.03          # [m]
cameras:                   # calibration files are in config/cameras/; xyz [m], rpy [rad] in ardrone_base_link
  bottom:
    calibration: bottom.yaml
    frame_id: ardrone_base_bottomcam
    xyz: [0.0, -0.02, 0.0]
    rpy: [3.141592653589793, 0.0, 1.5707963267948966]
    rate: 60.0             # [Hz], the real drone's bottom camera
    renderer: planar       # planar (faces drawn with OpenCV, ~1-2 ms) or pybullet (TinyRenderer, ~20 ms)
    pixel_step: 1          # every pixel: the QR codes need the full resolution
  front:
    calibration: front.yaml
    frame_id: ardrone_base_frontcam
    xyz: [0.21, 0.0, 0.0]
    rpy: [-1.5707963267948966, 0.0, -1.5707963267948966]
    rate: 15.0             # [Hz]
    renderer: planar
    pixel_step: 1          # 1 = every pixel; n > 1 ray-casts one sample per n x n block (a coarse preview)
camera_defaults:           # what a camera under cameras: takes for a key it does not give
  calibration: ""          # its calibration file in calibration_dir ("" = <name>.yaml)
  frame_id: ""             # its frame ("" = ardrone_base_<name>cam, tum_simulator's naming)
  xyz: [0.0, 0.0, 0.0]     # [m] its position in ardrone_base_link
  rpy: [0.0, 0.0, 0.0]     # [rad] its orientation there
  rate: 15.0               # [Hz]
  renderer: planar         # planar or pybullet
  pixel_step: 1            # 1 = every pixel; n > 1 one sample per n x n block
noise_channel_defaults: {sigma: 0.0, drift: 0.0, correlation_time: 0.0}  # a channel not under noise:, or a key
                           # it does not give: no noise
noise:                     # per channel: sigma = white noise std [unit], drift = the bias's random walk
                           # [unit/sqrt(s)], correlation_time = how fast the bias forgets [s] (0: never, a
                           # random walk without bound; else it settles at drift * sqrt(correlation_time / 2))
  velocity: {sigma: 0.02, drift: 0.003, correlation_time: 100.0}  # navdata vx vy vz [m/s]: the optical-flow
                                          # speed's bias wanders, bounded (0.021 m/s std): it measures the
                                          # floor anew every frame (unbounded, it reached 0.14 m/s in 25 min)
  attitude: {sigma: 0.002, drift: 0.0, correlation_time: 0.0}   # rotX rotY and the IMU's roll, pitch [rad]
  yaw: {sigma: 0.002, drift: 0.0005, correlation_time: 0.0}     # rotZ and the IMU's yaw [rad]: the heading
                                          # integrates the gyro, so its error does walk (0.02 rad in 25 min)
  altitude: {sigma: 0.005, drift: 0.0, correlation_time: 0.0}   # altd, /sonar_height [m]
  gyro: {sigma: 0.002, drift: 0.0, correlation_time: 0.0}       # IMU angular velocity [rad/s]
  accel: {sigma: 0.05, drift: 0.0, correlation_time: 0.0}       # IMU and navdata acceleration [m/s^2]
