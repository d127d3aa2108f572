# simulador_odometry (§4.1.1): dead-reckoning from navdata.  The standard deviations of its inputs,
# from which the published covariances follow (x, y grow by (velocity * dt)^2 every message).
frame_id: odom
child_frame_id: ardrone_base_link
noise:
  velocity: 0.02   # [m/s] navdata vx, vy, vz (config/simulator.yaml noise.velocity)
  altitude: 0.01   # [m] altd, the downward sonar
  attitude: 0.005  # [rad] rotX, rotY
  yaw: 0.01        # [rad] rotZ
