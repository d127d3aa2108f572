# qr_marker (§4.1.2): the drone's absolute position from the QR code the bottom camera tracks.
world_frame: world           # the map's frame: a code's payload "x,y,z" is its centre there [m]
odom_frame: odom             # the frame of the IMU's heading (relative to the start pose)
base_frame: ardrone_base_link  # the drone, child frame of /landmark_odom
attitude_source: imu         # imu: the heading from the IMU, as the thesis; code: from the code's own orientation
sigma_at_1m: 0.01            # [m] the fix's standard deviation at 1 m from the code (it grows with distance)
max_message_age: 0.2         # [s] a code's pose and payload are paired when they arrive within this, in either order
payload_tolerance: 0.05      # [m] a payload must name one of the map's codes within this: a code that lies about
                             # where it lies (a spoofed landmark) or belongs to another floor is refused
