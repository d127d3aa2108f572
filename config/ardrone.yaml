# The AR.Drone 2.0 as the rest of the package assumes it, in one place: the simulated drone
# (pybullet_bridge), the waypoint controller (server_waypoint) and the real driver's launch read
# these.  The command limits keep ardrone_autonomy's parameter names and units, so the values a
# driver is started with carry over unchanged: what a /cmd_vel of 1 means.
euler_angle_max: 0.21    # [rad] tilt for linear.x (pitch) and linear.y (roll) = 1
control_vz_max: 700.0    # [mm/s] vertical speed for linear.z = 1
control_yaw: 1.75        # [rad/s] yaw rate for angular.z = 1
altitude_max: 4000.0     # [mm] the firmware does not climb above it
# The airframe (tum_ardrone's identified model), not a driver parameter:
drag: 0.58               # [1/s] horizontal linear drag per unit mass: 3.6 m/s at full tilt
