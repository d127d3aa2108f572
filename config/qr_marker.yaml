# qr_marker (§4.1.2): the drone's absolute position from the QR code the bottom camera tracks.
world_frame: world           # the map's frame: a code's payload "x,y,z" is its centre there [m]
odom_frame: odom             # the frame of the IMU's heading (relative to the start pose)
base_frame: ardrone_base_link  # the drone, child frame of /landmark_odom
attitude_source: imu         # imu: the heading from the IMU, as the thesis; code: from the code's own orientation
imu_agreement: 0.35          # [rad] with imu: an IMU attitude further than this from the estimate's (or no unit
                             # quaternion: bad IMU data) places the fix with the estimate's attitude instead
sigma_at_1m: 0.01            # [m] the fix's standard deviation at 1 m from the code (it grows with distance)
max_message_age: 1.0         # [s] the payload before a code's pose counts when it came at most this long before it
                             # (the frame before's, when the pose comes first: at 2.5 m up, where zbar decodes
                             # dozens of codes a frame, frames come 0.2-0.7 s apart; a fix older than the EKF's
                             # max_stamp_lag, 1 s, is of no use)
max_pair_wait: 1.0           # [s] how long a code's pose waits for the payload after it: paired only when the two
                             # name the same code (a change of code between them would pair a pose with its
                             # neighbour's payload, a fix one code spacing off)
stamp_history: 2.0           # [s] the IMU's and the estimate's messages kept, to read them at an image's stamp
attitude_tolerance: 0.05     # [s] the IMU's attitude and the estimate nearest the image's stamp, when within this
                             # (else the newest): at 2.5 m up the tracker's fixes come out up to 0.7 s late
payload_tolerance: 0.05      # [m] a payload must name one of the map's codes within this: a code that lies about
                             # where it lies (a spoofed landmark) or belongs to another floor is refused
jump_gate:                   # not in the thesis: a fix further from the estimate than the dead-reckoning can have
                             # drifted since the last fix taken is held back until a second code agrees
  base: 0.5                  # [m] the jump always allowed (the fix's and the estimate's own errors; .inf: no gate)
  drift_speed: 0.05          # [m/s] how fast the estimate may drift without fixes (navdata's velocities: 0.02 m/s noise)
  agree: 0.3                 # [m] how close a second code's error of the estimate (fix - estimate) must come
                             # to a held one's to vouch for it (the error, not the position: the drone flies on)
  filter_sigmas: 0.0         # a fix may also lie this many of the estimate's own horizontal position std away (0: off).
                             # Measured with 3 (docs/missions.md, "Faults"): a lying code got in 1 run of 5 (2.4 m)
  blind_speed: 2.0           # [m/s] the dead-reckoning silent (simulador_odometry killed, navdata lost): the fixes may
                             # lie this much further per second of it, until one is taken (the filter runs on its
                             # last velocity and acceleration meanwhile: metres in seconds)
  blind_after: 1.0           # [s] ... a silence longer than this (it publishes every 5 ms; a starved process's
                             # 0.5 s of simulated time, 0.15 s of wall time flat out, is not an outage: the EKF's max_stamp_lag)
