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
