# preflight: the checks before a real drone takes off (dron_path.mission.preflight).
settle: 0.0                # [s of wall time] wait before listening (mission.launch: 10, while the nodes start
                           # beside it; the planner's precompute would slow a simulated drone's streams)
listen: 3.0                # [s of wall time] how long navdata, the camera and the landmarks are watched
navdata_rate: 200.0        # [Hz] expected (navdata_demo 0); half of it passes (demo navdata's 15 Hz does not).
                           # Rates are measured on the messages' stamps (the driver's clock), not on arrival
camera_rate: 60.0          # [Hz] the bottom camera's frames expected; a quarter of it passes (it streams)
battery_margin: 10.0       # [%] above flight_guard's min_battery needed to take off
driver: /ardrone_driver    # the driver node's parameter namespace (the simulated drone's: /pybullet_bridge/ardrone)
camera: /ardrone/bottom    # the bottom camera's namespace (image_raw, camera_info)
require_code: true         # a code read and a landmark fix during the check (hold the landed drone over a code:
                           # its camera on the floor sees none); false: the first fix comes after take-off
frames: [world, odom_start, odom, ardrone_base_link, ardrone_base_bottomcam]  # the tf chain the mission needs,
                           # parent first (beside a real driver: docs/design.md, Frames)
publishers:                # [nodes] how many publish each topic the mission reads; another count fails, by name
  /ardrone/navdata: 1
  /ardrone/imu: 1
  /ardrone/odometry: 1     # the driver's own dead-reckoning: nothing of ours beside it
  /ardrone/bottom/image_raw: 1
  /simulador_odometry/odometry: 1  # ours, beside the driver's (localization.launch real_driver:=true)
  /visp_auto_tracker/code_message: 1
  /landmark_odom: 1
  /odometry/filtered: 1
