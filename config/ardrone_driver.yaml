# ardrone_autonomy's own parameters, as this package's controller, EKF and tracker assume them
# (launch/ardrone_driver.launch loads this file and config/ardrone.yaml, the command limits shared
# with the simulated drone, so the real driver and pybullet_bridge cannot drift apart).
navdata_demo: 0            # 0: full navdata at 200 Hz (simulador_odometry, the EKF); 1: 15 Hz demo navdata
realtime_navdata: true     # publish each navdata packet as it arrives (not at looprate)
realtime_video: true       # publish each camera frame as it arrives (the bottom camera's 60 fps)
looprate: 50               # [Hz] the driver's loop, at which it resends the last /cmd_vel to the drone
altitude_min: 50           # [mm] the firmware's lowest hover height
video_channel: 1           # the camera streamed: 1 the bottom one (the floor codes), 0 the front one
outdoor: 0                 # indoor flight: the indoor limits (euler_angle_max, control_vz_max, control_yaw)
flight_without_shell: 0    # the indoor hull is on (config/simulator.yaml's drone mass includes it)
