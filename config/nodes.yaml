# Each node's own private parameters: the ones that belong to no subsystem's file (the map, the
# frames, where results go).  A node reads its section here, plus the files its docstring names
# (config/coverage.yaml, pid.yaml, ...), strictly: an unknown key is refused by name.  A value that
# several nodes share is written once, with a YAML anchor (&name), and referred to (*name).
shared:                    # values several programs take (the benches and scripts too), referred to below
  map: &map square         # the map: a shipped one (square, L, H, office) or a path to a map YAML/PLY/PCD
  world_frame: &world world  # the map's frame (REP 105's world-fixed frame): poses are planned and marked in it
  resume: &resume ""       # a results folder of a stopped mission: go on from its record ("" = a new mission)
optimizer:
  map: *map
  frame_id: *world
  results_dir: ""          # where cycles.csv, summary.csv and coverage.png go ("" = nowhere)
  resume: *resume
  preflight: false         # take off only once /preflight/passed says true (a real drone)
points_acomulador:
  map: *map
  frame_id: *world
  cone_rate: 5.0           # [Hz] the live sonar cone's marker (~drone_cone) is redrawn this often
server_waypoint:
  map: *map                # the map whose flight bounds limit the goals
  frame_id: *world         # the frame goals are flown in
flight_guard:
  map: *map                # the map whose flight bounds are the geofence
  frame_id: *world         # the frame of the flight bounds
preflight:
  map: *map                # the map whose flight bounds the estimate must be inside
  min_battery: null        # [%] needed to take off; null: flight_guard.yaml's min_battery + battery_margin
  stay: false              # keep the node (and its latched ~passed) until ROS shuts down (mission.launch: true)
pybullet_bridge:
  map: *map
  resume: *resume          # a results folder: the drone starts where that mission's last cycle reached
  calibration_dir: ""      # the cameras' calibration files ("" = the package's config/cameras)
  interface: tum_simulator # the driver stood in for: tum_simulator (Gazebo's: no ardrone/odometry, static camera
                           # frames) or ardrone_autonomy (the real driver's: ardrone/odometry and tf odom ->
                           # ardrone_base_link from its own dead-reckoning, camera frames on /tf; docs/design.md, Frames)
  drone_frame_id: ardrone_base  # ardrone_autonomy: the frames' stem (<stem>_link, _frontcam, _bottomcam), the driver's key
  tf_prefix: ""            # ardrone_autonomy: the frames' prefix, the driver's key ("" here: searched up the namespace)
qr_marker:
  map: *map                # the map whose codes the payloads must name
simulador_odometry:
  map: *map                # the map whose floor and obstacle tops the downward sonar sees
  world_frame: *world      # the map's frame (the estimate is brought into it to know what is below)
world_to_odom:
  map: *map                # the map whose start_pose places odom
  world_frame: *world
  odom_frame: odom         # the drone's switch-on frame, where dead-reckoning and the EKF work
  resume: *resume          # a results folder: odom starts where that mission's last cycle reached
driver_check: {}
localization_bench:
  duration: 120.0          # [s of sim time] how long the tour is flown
  waypoints:               # the tour [x, y, z m, yaw rad] in the map's frame, flown in order and repeated
    - [1.0, 1.0, 1.0, 0.0]
    - [4.0, 1.0, 1.2, 1.57]
    - [4.0, 4.0, 1.0, 3.14]
    - [1.0, 4.0, 1.4, -1.57]
    - [2.5, 2.5, 1.0, 0.0]
    - [1.0, 1.0, 1.2, 0.0]
